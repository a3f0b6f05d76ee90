"""Every chapter reads as a page of a book (issue 19): no more code lines than prose lines, no
code cell over 25 lines, at most two ``def``s. Measured by tests/book_form.py; the front page
(book/index.py) is not a chapter and keeps its table code."""

from __future__ import annotations

import pytest
from book_form import CHAPTER_TARGETS, chapters, measure


def _misses(form) -> list[str]:
    misses = []
    if form.code > form.prose * CHAPTER_TARGETS["max_code_to_prose"]:
        misses.append(
            f"code {form.code} > prose {form.prose} lines (ratio {form.ratio:.1f}, "
            f"target ≤ {CHAPTER_TARGETS['max_code_to_prose']:.1f})"
        )
    if form.longest_cell > CHAPTER_TARGETS["max_cell_lines"]:
        misses.append(
            f"longest code cell {form.longest_cell} lines "
            f"(target ≤ {CHAPTER_TARGETS['max_cell_lines']})"
        )
    if form.defs > CHAPTER_TARGETS["max_defs"]:
        misses.append(f"{form.defs} defs (target ≤ {CHAPTER_TARGETS['max_defs']})")
    return misses


def test_there_are_chapters_to_measure():
    assert len(chapters()) >= 11


def test_every_chapter_meets_the_targets():
    report = {path.stem: _misses(measure(path)) for path in chapters()}
    failing = {chapter: misses for chapter, misses in report.items() if misses}
    lines = [f"{chapter}: " + "; ".join(misses) for chapter, misses in failing.items()]
    if failing:
        pytest.fail(f"{len(failing)} chapters miss the targets:\n" + "\n".join(lines))
