format: jb-book
root: index
parts:
  - caption: "Chapter 3 — the method"
    chapters:
      - file: 01_scanner_simulation
      - file: 02_frames_and_flight
      - file: 03_histogram_method
  - caption: "Chapter 4 — performance"
    chapters:
      - file: 04_noise_and_update_rate
      - file: 05_filter_selection
      - file: 06_2d_vs_3d
      - file: 07_extended_run
      - file: 08_hallway_degeneracy
  - caption: "Chapter 3 — line extraction"
    chapters:
      - file: 09_line_extraction
  - caption: "Chapter 4 — real data"
    chapters:
      - file: 10_real_data
  - caption: "Beyond the thesis"
    chapters:
      - file: 11_beyond_the_thesis
