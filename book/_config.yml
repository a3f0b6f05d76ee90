# Jupyter Book 1.x configuration. `make book` executes the chapters with papermill first and
# builds from the executed notebooks, so Jupyter Book itself executes nothing.
title: "ladar-book"
author: "ladar-book contributors"
copyright: "2026"
only_build_toc_files: true

execute:
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath
    - colon_fence
    - deflist

html:
  use_issues_button: false
  use_repository_button: false
  use_edit_page_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: "jupyterlab"

sphinx:
  config:
    html_show_copyright: false
    html_last_updated_fmt: ""
    nb_merge_streams: true
