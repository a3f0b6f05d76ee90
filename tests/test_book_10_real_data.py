"""Chapter 10 runs headless in quick mode on the real logs and records the right numbers."""

from __future__ import annotations

import numpy as np
import pytest

from ladar_core.io import datasets
from ladar_core.io.relations import read_relations
from ladar_core.matchers import MATCHERS

QUICK_SCANS = 1200  # the chapter's default prefix in quick mode
LOGS = ("intel", "aces")


@pytest.fixture(scope="module")
def results(executed):
    for name in LOGS:
        for suffix in ("clf.bz2", "relations"):
            if datasets.find(f"radish/{name}.{suffix}") is None:
                pytest.skip(f"radish/{name}.{suffix} not found (set LADAR_DATA)")
    return executed("10_real_data")


@pytest.fixture(scope="module")
def logs(intel_log, aces_log):
    return {"intel": intel_log, "aces": aces_log}


def _expected_matchers():
    return {m for m in ("thesis", "histogram", "icp", "lines") if m in MATCHERS}


@pytest.mark.notebook
def test_quick_mode_uses_a_prefix_and_the_relations_within_it(results, logs):
    for name, log in logs.items():
        rec = results["logs"][name]
        assert rec["scans"] == len(log) and rec["scans_used"] == QUICK_SCANS
        keys = set(np.round(log.times[:QUICK_SCANS], 6))
        rel = read_relations(datasets.find(f"radish/{name}.relations"))
        inside = sum(
            round(a, 6) in keys and round(b, 6) in keys for a, b in zip(rel.t1, rel.t2, strict=True)
        )
        assert rec["relations_file"] == len(rel)
        assert rec["relations_scored"] == inside > 100


@pytest.mark.notebook
def test_every_matcher_runs_and_every_relation_is_scored(results):
    for name in LOGS:
        scored = results["logs"][name]["relations_scored"]
        estimates = results["relations"][name]
        assert set(estimates) == _expected_matchers() | {"wheel"}
        for key, rec in estimates.items():
            assert rec["all"]["missing"] == 0
            assert rec["all"]["relations"] == scored, key
            assert 0 < rec["short"]["relations"] <= scored
            if key != "wheel":
                assert rec["scans"] == QUICK_SCANS
                assert 0 <= rec["unusable"] < QUICK_SCANS
        counts = results["error_by_span"][name]["histogram"]["count"]
        assert sum(counts) == scored


@pytest.mark.notebook
def test_wheel_odometry_scores_of_the_prefixes(results):
    # Fixed by the data and the metric (the whole logs give the README's 0.023 m / 1.50 deg and
    # 0.037 m / 0.87 deg, see tests/test_metrics.py).
    expected = {"intel": (0.0162, 1.314), "aces": (0.0348, 0.721)}
    for name, (metres, degrees) in expected.items():
        short = results["relations"][name]["wheel"]["short"]
        assert short["translation_mean_m"] == pytest.approx(metres, abs=5e-4)
        assert short["rotation_mean_deg"] == pytest.approx(degrees, abs=5e-3)
        assert results["relations"][name]["wheel"]["step_length_ratio"] == pytest.approx(
            1.0, abs=0.03
        )


@pytest.mark.notebook
def test_default_matcher_accuracy_on_short_relations(results):
    # Measured in quick mode: Intel 0.022-0.049 m / 0.25 deg, ACES 0.079-0.095 m / 0.36-0.48 deg
    # (the matcher was being tuned meanwhile); bounds with margin.
    intel = results["relations"]["intel"]
    aces = results["relations"]["aces"]
    assert intel["histogram"]["short"]["translation_mean_m"] < 0.06
    assert intel["histogram"]["short"]["rotation_mean_deg"] < 0.4
    assert aces["histogram"]["short"]["translation_mean_m"] < 0.15
    assert aces["histogram"]["short"]["rotation_mean_deg"] < 0.7
    # The laser's heading beats the wheels' over short spans on Intel by far.
    assert (
        intel["histogram"]["short"]["rotation_mean_deg"]
        < 0.5 * intel["wheel"]["short"]["rotation_mean_deg"]
    )
    for name in LOGS:
        ratio = results["relations"][name]["histogram"]["step_length_ratio"]
        assert 0.85 < ratio < 1.05


@pytest.mark.notebook
def test_thesis_exact_matcher_is_coarser_and_declines_matches(results):
    for name in LOGS:
        estimates = results["relations"][name]
        thesis, improved = estimates["thesis"], estimates["histogram"]
        assert thesis["unusable"] > 20  # ties declined, counted
        assert thesis["short"]["translation_mean_m"] > 2 * improved["short"]["translation_mean_m"]
        # With no prior, it shortens the motions (corridors), more than the improved matcher.
        assert thesis["step_length_ratio"] < improved["step_length_ratio"]


@pytest.mark.notebook
def test_time_stamps(results, logs):
    stamps = results["timestamps"]
    for name, log in logs.items():
        t = log.times
        assert stamps[name]["scans"] == len(log)
        assert stamps[name]["effective_rate_hz"] == pytest.approx(
            (t.size - 1) / (t.max() - t[0]), rel=1e-9
        )
        assert stamps[name]["effective_rate_hz"] < stamps[name]["nominal_rate_hz"]
        assert stamps[name]["dropped_scans"] >= stamps[name]["gaps"] > 0
    intel, aces = stamps["intel"], stamps["aces"]
    assert intel["effective_rate_hz"] == pytest.approx(5.06, abs=0.01)
    assert intel["nominal_rate_hz"] == pytest.approx(9.48, abs=0.01)
    assert intel["reversals"] == 631
    assert 0.85 < intel["largest_step_back_s"] < 0.95
    assert 0.25 < intel["share_under_10ms"] < 0.35  # scans received in bursts
    assert aces["reversals"] == 0 and aces["largest_step_back_s"] == 0.0
    assert aces["share_under_10ms"] == 0.0
    assert aces["nominal_rate_hz"] == pytest.approx(6.25, abs=0.01)
    assert aces["effective_rate_hz"] == pytest.approx(5.40, abs=0.01)


@pytest.mark.notebook
def test_intel_file_order_is_the_true_order(results):
    rev = results["intel_reversals"]
    assert rev["reversals"] == 631
    assert rev["relations_backwards"] == 6
    assert rev["relations_touching_reversed_scans"] > 0
    # Sorting by stamp makes the wheel odometry zig-zag: a longer path.
    assert rev["odometry_path_stamp_order_m"] > 1.2 * rev["odometry_path_file_order_m"]
    assert rev["odometry_path_file_order_m"] == pytest.approx(508, abs=1)


@pytest.mark.notebook
def test_relation_spans(results):
    spans = results["spans"]
    assert spans["intel"]["relations"] == 2984 and spans["aces"]["relations"] == 1279
    assert spans["intel"]["share_le_10s"] == pytest.approx(0.593, abs=0.001)
    assert spans["aces"]["share_le_10s"] == pytest.approx(0.921, abs=0.001)
    assert spans["intel"]["share_over_300s"] == pytest.approx(0.398, abs=0.001)
    for name in LOGS:
        assert 0 <= results["error_by_span"][name]["long_share_of_error"] <= 1


@pytest.mark.notebook
def test_the_relations_own_consistency_and_the_error_directions(results):
    # Triangles of the whole files (quick mode reads them whole): counted and scored exactly.
    closures = results["relation_closures"]
    assert closures["intel"]["relations"] == 327 and closures["aces"]["relations"] == 28
    assert closures["intel"]["translation_mean_m"] == pytest.approx(0.0205, abs=0.0005)
    assert closures["aces"]["translation_mean_m"] == pytest.approx(0.0568, abs=0.0005)
    assert closures["aces"]["per_relation_m"] == pytest.approx(0.0568 / np.sqrt(3), abs=0.0005)
    assert min(c["min_span_s"] for c in closures.values()) > 60  # loop closures only
    # On the ACES prefix both estimators err mostly along the direction of travel.
    for label in ("laser (default)", "wheel odometry"):
        rec = results["short_by_direction"]["aces"][label]
        assert rec["relations"] > 100
        assert rec["along_mean_m"] > 2 * rec["across_mean_m"]


@pytest.mark.notebook
def test_the_short_relations_against_the_wheel_odometry(results):
    # Fixed by the files: about two in five of ACES's short relations carry the wheel odometry's
    # translation unchanged and as many are moved by exactly 5 cm; Intel's mostly differ.
    aces, intel = results["wheel_lattice"]["aces"], results["wheel_lattice"]["intel"]
    assert aces["equal_share"] == pytest.approx(0.392, abs=0.002)
    assert aces["five_cm_share"] == pytest.approx(0.394, abs=0.002)
    assert aces["five_cm_along_share"] > 0.5
    assert intel["equal_share"] == pytest.approx(0.214, abs=0.002)
    assert intel["five_cm_share"] < 0.05
    assert aces["relations"] == 1178 and intel["relations"] == 1770  # the relations ≤ 10 s


@pytest.mark.notebook
def test_maps_project_every_valid_return(results, logs):
    for name, log in logs.items():
        rec = results["maps"][name]
        assert rec["points"] == sum(s.n_valid for s in log.scans[:QUICK_SCANS])
        # The prefixes cover rooms and corridors some tens of metres across.
        assert all(10 < e < 80 for e in rec["extent_m"])


@pytest.mark.notebook
def test_throughput_record(results):
    tp = results["throughput"]
    assert tp["scans"] == QUICK_SCANS
    # Processor time of the default matcher: well above the thesis's 10 Hz on any machine
    # (wall-clock time on a shared machine says little; the goal of 500 is the full run's).
    assert tp["scans_per_cpu_s"] > 10
    assert tp["seconds"] > 0 and tp["cpu_seconds"] > 0


@pytest.mark.notebook
def test_rates_chosen_by_time_stamps(results):
    rates = results["rates"]
    every, five, one = rates["all"], rates["5"], rates["1"]
    assert every["scans_used"] == QUICK_SCANS
    assert one["scans_used"] < five["scans_used"] < every["scans_used"]
    assert five["median_interval_s"] >= 0.2 - 0.011  # the period less a tenth of an interval
    assert 0.98 <= one["median_interval_s"] < 1.5
    for rec in (five, one):
        assert 0 < rec["share_over_1_5_periods"] < 1  # Intel's gaps force longer steps
    short = results["relations"]["intel"]["histogram"]["short"]["relations"]
    assert (
        one["used_relations"]["relations"]
        < five["used_relations"]["relations"]
        < every["used_relations"]["relations"]
        == short
    )
    for rec in rates.values():
        assert rec["all_relations_interpolated"]["relations"] == short
        assert rec["all_relations_interpolated"]["missing"] == 0
    assert every["all_relations_interpolated"]["translation_mean_m"] == pytest.approx(
        results["relations"]["intel"]["histogram"]["short"]["translation_mean_m"]
    )


@pytest.mark.notebook
def test_goals_name_the_best_estimate_and_every_estimate_that_meets_them(results):
    goals = results["goals"]
    assert set(goals) == {
        "intel_all",
        "aces_all",
        "intel_short",
        "aces_short",
        "intel_beats_wheel",
        "aces_beats_wheel",
        "throughput",
    }
    for name in LOGS:
        goal = goals[f"{name}_short"]
        estimates = _estimates(results, name)
        meeting = [
            key
            for key, rec in estimates.items()
            if rec["short"]["translation_mean_m"] <= 0.02
            and rec["short"]["rotation_mean_deg"] <= 0.5
        ]
        assert sorted(goal["matchers_meeting"]) == sorted(meeting)
        assert goal["met"] == bool(meeting)
        assert goal["best"] in estimates
        best = estimates[goal["best"]]["short"]["translation_mean_m"]
        assert goal["value"] == pytest.approx(best)
        assert best == min(rec["short"]["translation_mean_m"] for rec in estimates.values())


def _estimates(results, name):
    """Every estimate the goals choose from: each matcher's odometry, with and without loops."""
    matchers = _expected_matchers()
    return {
        **{m: results["relations"][name][m] for m in matchers},
        **{f"{m}+loops": results["loops"][name][m] for m in matchers},
    }


@pytest.mark.notebook
def test_loop_closure_runs_on_every_matcher_and_leaves_a_run_without_loops_alone(results):
    for name in LOGS:
        scored = results["logs"][name]["relations_scored"]
        assert set(results["loops"][name]) == _expected_matchers()
        for key, rec in results["loops"][name].items():
            assert rec["all"]["relations"] == scored and rec["all"]["missing"] == 0
            assert 0 <= rec["trusted"] <= rec["consistent"] <= rec["hypotheses"] <= rec["tried"]
            assert 1 <= rec["nodes"] <= QUICK_SCANS
            if rec["consistent"] == 0:
                odometry = results["relations"][name][key]
                assert rec["all"]["translation_mean_m"] == odometry["all"]["translation_mean_m"]
        sensitivity = results["loop_sensitivity"][name]
        assert len(sensitivity) == 14  # seven settings, two values each
        for rec in sensitivity.values():
            assert rec["all"]["relations"] == scored and rec["all"]["missing"] == 0


@pytest.mark.notebook
def test_the_glued_reference_agrees_with_the_relations(results):
    for name in LOGS:
        glued = results["glued_reference"][name]
        assert glued["relations"] == results["logs"][name]["relations_scored"]
        assert glued["translation_mean_m"] < 0.01 and glued["rotation_mean_deg"] < 0.1
        drift = glued["largest_heading_drift_deg"]
        assert set(drift) == _expected_matchers() | {"wheel"}
        assert all(value >= 0 for value in drift.values())
