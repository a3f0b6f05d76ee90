format: jb-book
root: index
parts:
  - caption: "The method (thesis chapter 3)"
    chapters:
      - file: 01_scanner_simulation
      - file: 02_frames_and_flight
      - file: 03_histogram_method
  - caption: "Simulated performance (thesis section 4.1)"
    chapters:
      - file: 04_noise_and_update_rate
      - file: 05_filter_selection
      - file: 06_2d_vs_3d
      - file: 07_extended_run
      - file: 08_hallway_degeneracy
  - caption: "Line extraction (thesis sections 3.4 and 4.2.3)"
    chapters:
      - file: 09_line_extraction
  - caption: "Real data (thesis section 4.2)"
    chapters:
      - file: 10_real_data
  - caption: "Beyond the thesis"
    chapters:
      - file: 11_beyond_the_thesis
