"""Chapter results and the reproduction summary the front page collects."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import ROOT

from ladar_core.evaluation.results import (
    collect_reproduction,
    read_results,
    reproduction_row,
    target_refs,
    write_results,
)


def test_results_round_trip_numpy_values_and_non_finite_numbers(tmp_path):
    write_results(tmp_path, "01_x", {"a": np.float64(1.5), "b": np.arange(3), "c": math.inf})
    assert read_results(tmp_path, "01_x") == {"a": 1.5, "b": [0, 1, 2], "c": None}


def test_reproduction_rows_are_collected_in_chapter_order(tmp_path):
    row = reproduction_row("Fig 4.13", "final error", "50.1 cm", "48 cm", "reproduced")
    other = reproduction_row("Fig 3.1", "walls", "2", "2", "reproduced")
    write_results(tmp_path, "07_b", {"reproduction": [row]})
    write_results(tmp_path, "01_a", {"reproduction": [other]})
    write_results(tmp_path, "index", {"reproduction": [row]})  # the front page's own: ignored
    write_results(tmp_path, "03_c", {"no": "rows"})
    rows = collect_reproduction(tmp_path)
    assert [(r["chapter"], r["ref"]) for r in rows] == [("01_a", "Fig 3.1"), ("07_b", "Fig 4.13")]


@pytest.mark.parametrize(
    ("status", "note", "match"),
    [("fine", "", "Expected a status"), ("differs", "", "needs a note"), ("stand-in", " ", "note")],
)
def test_bad_reproduction_rows_are_refused(status, note, match):
    with pytest.raises(ValueError, match=match):
        reproduction_row("Fig 3.1", "walls", "2", "2", status, note)
    with pytest.raises(ValueError, match="empty"):
        reproduction_row(" ", "walls", "2", "2", "reproduced")


def test_target_refs_read_every_table_row_of_the_targets_file():
    refs = target_refs(ROOT / "data" / "thesis_targets.md")
    assert len(refs) == 29 and len(set(refs)) == 29
    assert refs[0] == "Fig 3.1" and refs[-1] == "Fig 4.27–4.30"
    assert "Fig 3.11, eq 3.7" in refs and "sec 4.2.3, Fig 4.15" in refs
    assert "ref" not in refs and not any(set(r) <= set("-: ") for r in refs)
