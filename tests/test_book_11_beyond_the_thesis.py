"""Chapter 11 runs headless in quick mode and records every matcher and the ablation."""

from __future__ import annotations

import pytest

from ladar_core.io import datasets
from ladar_core.matchers import MATCHERS

SIMULATED = ("profile1", "profile3", "hallway")
LOGS = ("intel", "aces")


def _logs_available() -> bool:
    return all(
        datasets.find(f"radish/{name}.{suffix}") is not None
        for name in LOGS
        for suffix in ("clf.bz2", "relations")
    )


@pytest.fixture(scope="module")
def results(executed):
    return executed("11_beyond_the_thesis")


@pytest.fixture(scope="module")
def logs(results):
    if not _logs_available():
        pytest.skip("radish logs not found (set LADAR_DATA)")
    return results


@pytest.mark.notebook
def test_every_registered_matcher_has_a_row_on_every_scene(results):
    for scene in SIMULATED:
        rows = results["table"][scene]
        assert set(rows) == set(MATCHERS), scene
        for rec in rows.values():
            assert rec["trials"] >= 1 and 0 <= rec["wrong_turn_trials"] <= rec["trials"]
            # Every scan of the 10 Hz scanner is used: one scan each 0.1 s of the flight.
            assert rec["duration_s"] == pytest.approx((rec["scans"] - 1) / 10.0, abs=0.02)
            assert rec["unusable_share"] == pytest.approx(rec["unusable"] / rec["scans"])
            assert 0.0 <= rec["degenerate_share"] <= 1.0
            assert rec["drift_cm_per_min"] >= 0 and rec["heading_drift_deg_per_min"] >= 0
            assert rec["drift_cm_per_min"] == pytest.approx(
                rec["final_error_cm"] / (rec["duration_s"] / 60.0)
            )
            assert 0 < rec["median_ms"] <= rec["ms_per_scan_all_passes"] * 1.5


@pytest.mark.notebook
def test_every_registered_matcher_has_a_row_on_every_log(logs):
    for name in LOGS:
        rows = logs["table"][name]
        assert set(rows) == set(MATCHERS), name
        for matcher, rec in rows.items():
            assert rec["scans"] == rows["thesis"]["scans"]  # every matcher on the same prefix
            # The relations of up to 10 s within the prefix (measured: 34 Intel, 78 ACES).
            assert rec["relations"] == {"intel": 34, "aces": 78}[name], (name, matcher)
            assert 0 <= rec["unusable"] < rec["scans"]
            assert rec["unusable_share"] == pytest.approx(rec["unusable"] / rec["scans"])
            assert 0 < rec["median_ms"] < 200


@pytest.mark.notebook
def test_improved_matcher_beats_the_thesis_matcher_on_the_simulated_flights(results):
    # Measured in quick mode: Profile 1 thesis-exact 710 cm/min, improved 1.8 cm/min;
    # Profile 3 365 against 1.1 cm/min.
    for scene in ("profile1", "profile3"):
        thesis = results["table"][scene]["thesis"]
        improved = results["table"][scene]["histogram"]
        assert improved["drift_cm_per_min"] < 15.0
        assert improved["drift_cm_per_min"] < thesis["drift_cm_per_min"] / 10
        assert improved["unusable"] == 0 and thesis["unusable"] > 0
    p1 = results["table"]["profile1"]
    assert p1["histogram"]["heading_drift_deg_per_min"] < 1.0
    assert p1["histogram"]["heading_drift_deg_per_min"] < p1["thesis"]["heading_drift_deg_per_min"]
    # Point-to-plane ICP is near the improved matcher; point-to-point drifts (measured 66).
    assert p1["icp"]["drift_cm_per_min"] < 25.0
    assert p1["icp-point"]["drift_cm_per_min"] > 3 * p1["icp"]["drift_cm_per_min"]


@pytest.mark.notebook
def test_in_scan_motion_explains_much_of_the_thesis_matchers_drift(results):
    for scene in ("profile1", "profile3"):
        snapshot = results["thesis_snapshot"][scene]
        moving = results["table"][scene]["thesis"]
        assert snapshot["drift_cm_per_min"] < moving["drift_cm_per_min"]


@pytest.mark.notebook
def test_every_matcher_flags_the_hallway(results):
    hallway = results["table"]["hallway"]
    # Once the far end of the hallway is out of sight (about 20 s into the walk) every matcher
    # flags its matches (the improved one measured 36 % of 30 s, the line matcher 43 %).
    for matcher in hallway:
        assert hallway[matcher]["degenerate_share"] > 0.2, matcher
    assert hallway["histogram"]["drift_cm_per_min"] < hallway["thesis"]["drift_cm_per_min"] / 10
    # Searching around zero motion, the thesis-exact matcher sees the cart stand still: its
    # drift is about the walking speed, 1 m/s = 6000 cm/min (measured 5874).
    assert hallway["thesis"]["drift_cm_per_min"] == pytest.approx(6000.0, rel=0.25)


@pytest.mark.notebook
def test_improved_matcher_beats_the_thesis_matcher_on_the_logs(logs):
    # Measured: Intel 4.5 cm against 30 cm, ACES 7.1 cm against 31 cm (relations <= 10 s).
    for name in LOGS:
        thesis, improved = logs["table"][name]["thesis"], logs["table"][name]["histogram"]
        assert improved["translation_m"] < thesis["translation_m"] / 2
        assert improved["rotation_deg"] < thesis["rotation_deg"]
    assert logs["table"]["intel"]["histogram"]["translation_m"] < 0.08


@pytest.mark.notebook
def test_ablation_covers_every_variant_and_its_baseline_is_the_table_row(results):
    ablation = results["ablation"]
    assert set(ablation) == set(results["ablation_settings"])
    assert {"full", "no_refine", "no_deskew", "no_keyframes", "no_prediction"} <= set(ablation)
    # Quick mode runs the ablation on Profile 1 only; its baseline is the table's trial.
    assert set(ablation["no_refine"]) == {"profile1"} | ({"intel"} if _logs_available() else set())
    table_row = results["table"]["profile1"]["histogram"]
    for key, value in ablation["full"]["profile1"].items():
        assert table_row[key] == value, key
    # De-skewing has nothing to do on CARMEN logs (no sweep time): not run there.
    assert "intel" not in ablation["no_deskew"]
    timings = results["timings"]
    n = len(MATCHERS)
    assert timings["trials"] == 2 * n + 2 + n + len(ablation)
    assert timings["trials_computed"] + timings["trials_cached"] == timings["trials"]


@pytest.mark.notebook
def test_deskewing_and_the_odometry_carry_the_improved_matcher(results):
    # Measured in quick mode on Profile 1 (its first 15 s, the way out only): without de-skewing
    # x 15, with the thesis's odometry x 44 the full matcher's drift. Without the revisits
    # x 0.31. Refinement is not worth it on this short leg (without it x 0.71), which the Intel
    # log does need (the next test).
    ablation = {key: rec["profile1"] for key, rec in results["ablation"].items()}
    full = ablation["full"]["drift_cm_per_min"]
    assert ablation["no_deskew"]["drift_cm_per_min"] > 3 * full
    assert ablation["thesis_odometry"]["drift_cm_per_min"] > 5 * full
    heading = ablation["full"]["heading_drift_deg_per_min"]
    assert ablation["thesis_odometry"]["heading_drift_deg_per_min"] > 5 * heading
    assert ablation["no_revisits"]["drift_cm_per_min"] != full  # the switch does something
    # The rotation window changes nothing here: the prediction's weight already keeps the search
    # near the predicted turn (measured: identical to the digit).
    assert ablation["no_rotation_window"]["drift_cm_per_min"] == pytest.approx(full, rel=0.2)


@pytest.mark.notebook
def test_refinement_is_worth_it_on_the_intel_log_too(logs):
    ablation = logs["ablation"]
    full = ablation["full"]["intel"]
    table_row = logs["table"]["intel"]["histogram"]
    for key, value in full.items():
        assert table_row[key] == value, key
    # Measured: 9.3 cm without refinement against 4.5 cm.
    assert ablation["no_refine"]["intel"]["translation_m"] > 1.5 * full["translation_m"]
    # De-skewing and revisits do nothing on the log's half-circle scans without a sweep time.
    assert {key for key, rec in ablation.items() if "intel" not in rec} == {
        "no_deskew",
        "no_revisits",
    }
    for rec in ablation.values():
        if "intel" in rec:
            assert rec["intel"]["relations"] == full["relations"]


@pytest.mark.notebook
def test_the_scene_family_runs_every_matcher_and_the_default_is_right_within_its_sigma(results):
    runs = results["family"]
    assert len(runs) >= 3
    checked = beyond = 0
    for run in runs:
        assert set(run["matchers"]) == set(MATCHERS)
        assert 0.0 <= run["observable_share"] <= 1.0
        scored = run["matchers"]["histogram"]
        checked += scored["axes_checked"]
        beyond += scored["axes_beyond_3sigma"]
    # Before its covariance counted the residuals of one line fit as one measurement, a fifth of
    # the default matcher's axes were beyond 3σ on these members (measured 20 % over 30).
    assert checked > 1000 and beyond / checked < 0.05
