format: jb-book
root: intro
parts:
  - caption: "Chapter 3 — the method"
    chapters:
      - file: 01_scanner_simulation
