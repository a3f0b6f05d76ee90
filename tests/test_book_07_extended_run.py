"""Chapter 7 (the extended run) runs headless in quick mode; its numbers against the thesis's run
and against what the definitions of its statistics imply."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ladar_core.evaluation.results import STATUSES, target_refs

TARGETS = Path(__file__).resolve().parents[1] / "data" / "thesis_targets.md"


@pytest.fixture(scope="module")
def results(executed):
    return executed("07_extended_run")


@pytest.mark.notebook
def test_every_trial_is_counted_once(results):
    sweep = results["sweep"]
    assert sweep["computed"] + sweep["cached"] == sweep["trials"]
    assert sweep["trials"] == sum(s["trials"] for s in results["settings"].values())


@pytest.mark.notebook
def test_the_flight_is_p1_p3_p1_p3_over_236_s(results):
    flight = results["flight"]
    assert flight["duration_s"] == pytest.approx(236.0)  # the thesis's 3 min 56 s
    # Four 44 s profiles, joined by 20 s transits.
    assert flight["segment_starts_s"] == pytest.approx([0.0, 64.0, 128.0, 192.0])
    # Profile 3 enters the hallway about 15 s after its start, twice.
    visits = flight["hallway_s"]
    assert len(visits) == 2
    assert visits[0] == pytest.approx([79.2, 91.0], abs=0.1)
    assert visits[1] == pytest.approx([207.2, 219.0], abs=0.1)
    assert 150.0 < flight["path_length_m"] < 250.0
    settings = results["settings"]
    for key in ("exact_snapshot", "bounded_snapshot", "bounded_realistic"):
        assert 235.5 <= settings[key]["duration_s"] <= 236.0  # the last scan at 10 Hz
    # Quick mode flies the improved matcher over the first 30 s only (its last scan at 29.9 s).
    assert settings["improved_realistic"]["duration_s"] == pytest.approx(29.9, abs=0.15)


@pytest.mark.notebook
def test_growth_per_minute_is_the_final_error_over_the_run(results):
    for key, s in results["settings"].items():
        minutes = s["duration_s"] / 60.0
        for axis in ("x", "y"):
            # Every trial of a setting lasts the same, so the mean of |e| / T is mean |e| / T.
            assert s[f"{axis}_cm_per_min"] == pytest.approx(s[f"{axis}_abs_mean_cm"] / minutes), key
            assert s[f"{axis}_std_cm_per_min"] == pytest.approx(s[f"{axis}_std_cm"] / minutes)
            assert s[f"{axis}_abs_mean_cm"] >= abs(s[f"{axis}_mean_cm"]) - 1e-9
        assert s["heading_deg_per_min"] == pytest.approx(s["heading_abs_mean_deg"] / minutes)
        assert s["heading_std_deg_per_min"] == pytest.approx(s["heading_std_deg"] / minutes)
        assert s["position_of_means_cm"] == pytest.approx(
            math.hypot(s["x_mean_cm"], s["y_mean_cm"])
        )
        assert s["position_of_abs_means_cm"] == pytest.approx(
            math.hypot(s["x_abs_mean_cm"], s["y_abs_mean_cm"])
        )


@pytest.mark.notebook
def test_whole_circle_search_turns_in_the_hallway(results):
    wrong = results["wrong_turns"]
    trials = results["settings"]["exact_snapshot"]["trials"]
    assert wrong["exact"] >= trials - 1  # (nearly) every trial
    assert wrong["bounded"] == 0
    assert wrong["first_in_a_hallway_visit"] == wrong["exact"]
    assert 79.2 <= wrong["first_time_min_s"] <= 91.0  # in Profile 3's first visit
    assert wrong["exact_final_position_median_cm"] > 500.0  # metres off after a half turn
    assert results["settings"]["exact_snapshot"]["wrong_turns"] == wrong["exact"]


@pytest.mark.notebook
def test_bounded_thesis_matcher_near_the_thesis_realistic_scans_and_improved(results):
    s = results["settings"]
    bounded = s["bounded_snapshot"]
    # The thesis: 50.1 cm and 1.03° after the run; ours within a few times that.
    assert 50.1 / 4 < bounded["position_of_means_cm"] < 50.1 * 4
    assert bounded["heading_abs_mean_deg"] < 10 * 1.03
    # Beams along the revolution: the thesis's matcher turns its heading by tens of degrees.
    realistic = s["bounded_realistic"]
    assert realistic["heading_abs_mean_deg"] > 10.0
    assert realistic["heading_abs_mean_deg"] > 3 * bounded["heading_abs_mean_deg"]
    improved = s["improved_realistic"]
    assert improved["position_of_abs_means_cm"] < 5.0
    assert improved["heading_abs_mean_deg"] < 0.5
    # The thesis's "periodic growth and decay of the standard deviations": the position spread
    # falls by decimetres below its largest value somewhere along the run.
    assert results["spread_decay"]["largest_fall_cm"] > 10.0


@pytest.mark.notebook
def test_reproduction_row(results):
    (row,) = results["reproduction"]
    assert row["ref"] == "Fig 4.13" and row["ref"] in target_refs(TARGETS)
    assert row["status"] in STATUSES
    bounded = results["settings"]["bounded_snapshot"]
    ratio = results["position_of_means_ratio_to_thesis"]
    assert ratio == pytest.approx(bounded["position_of_means_cm"] / 50.1)
    assert row["status"] == ("reproduced" if 2 / 3 <= ratio <= 1.5 else "differs")
    growth = max(bounded["x_cm_per_min"], bounded["y_cm_per_min"]) / 10.0
    assert results["growth_ratio_to_thesis"] == pytest.approx(growth)
