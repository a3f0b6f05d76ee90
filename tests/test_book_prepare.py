"""book/prepare_notebooks.py, the step of make book that hides the parameter cells, and the
built book: no page shows one."""

from __future__ import annotations

import copy
import json
import re

import pytest
from conftest import ROOT
from prepare_notebooks import prepare, tag_parameter_cells


def _cell(tags: list[str]) -> dict:
    return {"cell_type": "code", "metadata": {"tags": tags}, "source": ""}


def _notebook() -> dict:
    cell = _cell
    markdown = {"cell_type": "markdown", "metadata": {}, "source": "# A chapter"}
    cells = [markdown, cell(["parameters"]), cell(["injected-parameters"]), cell(["hide-input"])]
    return {"cells": [*cells, cell(["parameters", "remove-cell"])], "metadata": {}}


def test_parameter_cells_are_tagged_remove_cell_and_only_they():
    notebook = _notebook()
    assert tag_parameter_cells(notebook) == 2
    tags = [cell["metadata"]["tags"] for cell in notebook["cells"]]
    assert tags == [
        [],
        ["parameters", "remove-cell"],
        ["injected-parameters", "remove-cell"],
        ["hide-input"],
        ["parameters", "remove-cell"],
    ]


def test_preparing_twice_changes_nothing(tmp_path):
    path = tmp_path / "chapter.ipynb"
    path.write_text(json.dumps(_notebook()))
    assert prepare(path) == 2
    once = path.read_text()
    assert prepare(path) == 0
    assert path.read_text() == once
    tagged = copy.deepcopy(json.loads(once))
    assert tag_parameter_cells(tagged) == 0 and tagged == json.loads(once)


def test_no_page_of_the_book_shows_a_parameter_cell():
    html = ROOT / "build" / "html"
    if not (html / "index.html").is_file():
        pytest.skip("no book in build/html: run make book first")
    # myst-nb gives every cell it renders its tags as classes (tag_parameters, ...).
    shown = re.compile(r'class="cell [^"]*\btag_(?:injected-)?parameters\b')
    pages = [p.name for p in sorted(html.glob("*.html")) if shown.search(p.read_text())]
    assert not pages, f"pages showing a parameter cell: {pages}"
