"""Chapter 11's scene-family section (book/support/generality.py), on one quick member."""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
import pytest

from support import generality as family

MATCHERS = ("histogram", "icp")


@pytest.fixture(scope="module")
def runs():
    return family.family_runs(1, MATCHERS, workers=1)  # member 0


def test_the_table_has_a_block_for_all_runs_and_for_the_constrained_ones(runs):
    table = family.family_table(runs, MATCHERS)
    blocks = table.index.get_level_values("runs").unique().tolist()
    constrained = len(family.constrained_runs(runs))
    assert blocks[0] == "all runs (1)"
    assert len(blocks) == (2 if constrained else 1)
    drift = runs[0]["matchers"]["histogram"]["drift_cm_per_min"]
    assert table.loc[("all runs (1)", "histogram"), "drift median (cm/min)"] == round(drift, 2)
    assert table["runs > 10 cm/min"].dtype.kind == "i"


def test_the_figures_draw_one_panel_per_member_and_the_worst_runs(runs):
    assert len(family.plot_family(runs).axes) == 4  # one row of four, three left empty
    assert len(family.plot_drift(runs, MATCHERS).axes) == 1
    worst = family.worst_runs(runs)
    assert len(family.plot_worst(worst or runs).axes) == len(worst or runs)
    plt.close("all")


def test_the_results_keep_the_numbers_and_drop_the_paths(runs):
    stored = family.for_results(runs)
    assert "poses" not in stored[0]["matchers"]["histogram"]
    assert "poses" in runs[0]["matchers"]["histogram"]  # the runs themselves keep them
    json.dumps(stored, default=float)
    values = family.prose_values(runs, MATCHERS)
    assert values["ch11_family_runs"] == 1
    assert values["ch11_family_all_histogram_median"] == pytest.approx(
        runs[0]["matchers"]["histogram"]["drift_cm_per_min"]
    )
