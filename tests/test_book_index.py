"""The front page runs after every chapter and answers every target of the thesis."""

from __future__ import annotations

import pytest
from conftest import ROOT
from test_book import CHAPTERS

from ladar_core.evaluation.results import STATUSES, target_refs


@pytest.fixture(scope="module")
def front_page(executed):
    chapters = {chapter: executed(chapter) for chapter in CHAPTERS}
    # The front page writes its own results (index.json) beside the chapters' it collects.
    return chapters, executed("index")


@pytest.mark.notebook
def test_every_target_of_the_thesis_has_a_row(front_page):
    chapters, index = front_page
    assert index["targets"] == len(target_refs(ROOT / "data" / "thesis_targets.md")) == 29
    assert index["unanswered"] == []
    assert index["unknown_refs"] == []
    rows = [row for results in chapters.values() for row in results.get("reproduction", [])]
    assert index["rows"] == len(rows) >= 29
    assert sum(index["status_counts"].values()) == len(rows)
    assert set(index["status_counts"]) == set(STATUSES)


@pytest.mark.notebook
def test_rows_say_why_when_they_differ(front_page):
    chapters, _ = front_page
    for chapter, results in chapters.items():
        for row in results.get("reproduction", []):
            assert row["status"] in STATUSES, (chapter, row)
            assert row["ours"].strip() and row["thesis"].strip(), (chapter, row)
            if row["status"] != "reproduced":
                assert row["note"].strip(), (chapter, row)
