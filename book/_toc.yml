format: jb-book
root: intro
parts:
  - caption: "Chapter 3 — the method"
    chapters:
      - file: 01_scanner_simulation
      - file: 02_frames_and_flight
      - file: 03_histogram_method
