# Jupyter Book 1.x configuration. `make book` executes the chapters with papermill first and
# builds from the executed notebooks, so Jupyter Book itself executes nothing. It copies this
# file, _toc.yml, _ext/ (a Sphinx extension) and _static/ (the book's CSS, which Jupyter Book adds to html_css_files) beside
# the notebooks, after book/prepare_notebooks.py has tagged their parameter cells remove-cell.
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
  # _ext/book_page.py: every page lists its scripts once (see there).
  local_extensions:
    book_page: _ext
  config:
    # Figures numbered ("Figure 3"); their captions and names come from the cells' metadata
    # (mystnb: figure: caption, name), cited in the prose with {numref}.
    numfig: true
    # The theme's light/dark mode before a reader picks one (else a console error on first visit).
    html_context:
      default_mode: auto
    html_show_copyright: false
    html_last_updated_fmt: ""
    nb_merge_streams: true
