"""Chapter 11's support module (book/support/beyond_the_thesis.py): fast, no chapter run."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from ladar_core.evaluation.experiments import THESIS_ODOMETRY
from ladar_core.navigation.odometry import OdometryConfig
from support import beyond_the_thesis as ch


def _flight_frame() -> pd.DataFrame:
    """Two settings, two trials each, 61 scans over one minute; known final errors."""
    time = np.linspace(0.0, 60.0, 61)
    rows = []
    final = {("a", 0): 0.10, ("a", 1): 0.30, ("b", 0): 2.0, ("b", 1): 4.0}
    for (label, replicate), epos in final.items():
        heading = np.linspace(0.0, math.radians(2.0), time.size)
        if (label, replicate) == ("b", 1):
            heading[30:] += math.pi / 2  # a quarter turn picked at 30 s: a wrong turn
        frame = pd.DataFrame(
            {
                "label": label,
                "replicate": replicate,
                "time": time,
                "ex": np.linspace(0.0, epos, time.size),
                "ey": 0.0,
                "epos": np.linspace(0.0, epos, time.size),
                "eheading": heading,
                "usable": np.arange(time.size) % 20 != 5,  # 3 of 61 unusable
                "degenerate": np.arange(time.size) < (10 if label == "a" else 0),
            }
        )
        rows.append(frame)
    return pd.concat(rows, ignore_index=True)


def test_drift_by_label_is_the_final_error_per_minute_over_trials():
    frame = _flight_frame()
    half = len(frame) // 2
    drift = ch.drift_by_label(frame.iloc[:half], frame.iloc[half:])  # frames taken together
    a, b = drift["a"], drift["b"]
    assert a["trials"] == b["trials"] == 2
    assert a["duration_s"] == pytest.approx(60.0)
    assert a["drift_cm_per_min"] == pytest.approx(20.0)  # (10 + 30) / 2 cm in one minute
    assert a["drift_cm_per_min_std"] == pytest.approx(np.std([10.0, 30.0], ddof=1))
    assert b["drift_cm_per_min"] == pytest.approx(300.0)
    assert a["final_error_cm"] == pytest.approx(20.0)
    assert a["heading_drift_deg_per_min"] == pytest.approx(2.0)
    assert a["unusable"] == pytest.approx(3.0) and a["unusable_share"] == pytest.approx(3 / 61)
    assert a["degenerate_share"] == pytest.approx(10 / 61) and b["degenerate_share"] == 0.0
    assert a["scans"] == pytest.approx(61.0)
    assert (a["wrong_turn_trials"], b["wrong_turn_trials"]) == (0, 1)


def test_changed_settings_names_only_what_differs():
    assert ch.changed_settings(OdometryConfig()) == ""
    assert ch.changed_settings(OdometryConfig(keyframes=False)) == "keyframes=False"
    assert "predict=False" in ch.changed_settings(THESIS_ODOMETRY)


def test_every_ablation_variant_switches_something_off_but_the_full_one():
    frame, settings = ch.ablation_settings()
    assert list(frame.index) == list(settings)
    for key, rec in settings.items():
        assert (key == "full") == (not rec["matcher"] and not rec["odometry"]), key
    assert set(ch.NAMES) == set(settings) - {"full"}


def test_flight_and_ablation_trials():
    matchers = ["thesis", "histogram"]
    table, snapshot, hallway = ch.flight_trials(matchers, duration=15.0, hallway_duration=30.0)
    assert [t.label for t in table] == [
        "profile1|thesis",
        "profile1|histogram",
        "profile3|thesis",
        "profile3|histogram",
    ]
    assert all(t.noise == 0.02 and t.rate == 10.0 and t.duration == 15.0 for t in table)
    assert [t.filter_setting for t in table[:2]] == [10, 0]
    assert all(not t.in_scan_motion and t.matcher == "thesis" for t in snapshot)
    assert all(t.scene == "hallway" and t.duration == 30.0 for t in hallway)
    trials = ch.ablation_trials(["profile1"], duration=15.0)
    assert len(trials) == len(ch.ABLATION)
    full = next(t for t in trials if t.label == "profile1|full")
    assert not full.matcher_settings and full.odometry is None
    same = dataclasses.replace(
        full, label=table[1].label, matcher_settings=table[1].matcher_settings
    )
    assert same == table[1]  # the full variant is the table's trial of the improved matcher


def test_log_jobs_leave_out_the_full_variant_when_it_is_the_table_run():
    class Log:
        def __len__(self):
            return 1000

    data = {"intel": (Log(), None), "aces": (Log(), None)}
    jobs = ch.log_jobs(data, ["thesis", "histogram"], 500, 500)
    on_logs = {k for k, (_, _, _, on) in ch.ABLATION.items() if on}
    assert {k for kind, k in jobs if kind == "ablation"} == on_logs - {"full"}
    assert jobs["intel", "thesis"][2] == {"filter_setting": 15}
    assert jobs["intel", "thesis"][3] == THESIS_ODOMETRY
    longer = ch.log_jobs(data, ["histogram"], 500, 800)
    assert ("ablation", "full") in longer and longer["ablation", "full"][4] == 800
    assert not any(kind == "ablation" for kind, _ in ch.log_jobs({"aces": data["aces"]}, [], 5, 5))


def _log_rec(cm: float, deg: float = 1.0) -> dict:
    return {
        "translation_m": cm / 100,
        "translation_std_m": 0.01,
        "rotation_deg": deg,
        "rotation_std_deg": 0.1,
        "relations": 30,
        "scans": 500,
        "unusable": 5,
        "unusable_share": 0.01,
        "degenerate_share": 0.2,
        "median_ms": 1.0,
        "ms_per_scan_all_passes": 1.0,
    }


def _flight_rec(drift: float, wrong: int = 0) -> dict:
    return {
        "wrong_turn_trials": wrong,
        "trials": 3,
        "duration_s": 44.0,
        "drift_cm_per_min": drift,
        "drift_cm_per_min_std": 1.0,
        "heading_drift_deg_per_min": 0.5,
        "heading_drift_deg_per_min_std": math.nan,
        "final_error_cm": drift * 44 / 60,
        "unusable": 0.0,
        "unusable_share": 0.0,
        "degenerate_share": 0.25,
        "scans": 441.0,
        "median_ms": 1.0,
    }


def _ablation() -> dict:
    full = {"profile1": _flight_rec(2.0), "intel": _log_rec(4.0)}
    return {
        "full": full,
        "no_deskew": {"profile1": _flight_rec(20.0)},  # × 10, not run on the log
        "no_refine": {"profile1": _flight_rec(1.0), "intel": _log_rec(16.0)},  # × 0.5 and × 4
        "no_rotation_window": {"profile1": _flight_rec(2.0), "intel": _log_rec(4.2)},  # × 1
        "thesis_odometry": {"profile1": _flight_rec(100.0), "intel": _log_rec(8.0)},
    }


def test_worth_and_its_geometric_mean():
    ablation = _ablation()
    assert ch.worth(ablation, "no_deskew", "profile1") == pytest.approx(10.0)
    assert ch.worth(ablation, "no_refine", "intel") == pytest.approx(4.0)
    mean = ch.geometric_worth(ablation)
    assert set(mean) == {"no_deskew", "no_refine", "no_rotation_window"}  # single switches
    assert mean["no_refine"] == pytest.approx(math.sqrt(0.5 * 4.0))
    assert mean["no_deskew"] == pytest.approx(10.0)


def test_ablation_table_and_verdicts():
    ablation = _ablation()
    frame = ch.ablation_frame(ablation)
    assert frame.loc["no_deskew", "Profile 1 × full"] == "× 10.00"
    assert frame.loc["no_deskew", "Intel error"].startswith("—")
    assert frame.loc["no_refine", "Intel error"] == "16.00 cm, 1.000 °"
    verdicts = ch.ablation_verdicts(ablation).splitlines()
    assert len(verdicts) == 3
    assert "no_deskew" in verdicts[0] and "no_refine" in verdicts[0]  # × 10; × 4 on Intel
    assert "no_rotation_window" in verdicts[1] and "full" not in verdicts[1]
    assert "no_refine" in verdicts[2] and "no_deskew" not in verdicts[2]  # × 0.5 on Profile 1


def test_ablation_log_runs_take_the_full_run_from_the_table():
    real = {"intel": {"histogram": _log_rec(4.0)}}
    runs = {("ablation", "no_refine"): _log_rec(9.0), ("intel", "histogram"): real["intel"]}
    out = ch.ablation_log_runs(runs, real)
    assert list(out) == ["full", "no_refine"]
    assert out["full"] is real["intel"]["histogram"]
    assert ch.ablation_log_runs({}, {}) == {}


def test_sweep_counts_add_the_frames_attrs():
    a, b = pd.DataFrame(), pd.DataFrame()
    a.attrs = {"trials": 4, "computed": 3, "cached": 1}
    b.attrs = {"trials": 2, "computed": 0, "cached": 2}
    assert ch.sweep_counts(a, b) == {"trials": 6, "trials_computed": 3, "trials_cached": 3}


def _records():
    matchers = ("thesis", "histogram", "icp", "lines")
    drifts = {"thesis": 500.0, "histogram": 2.0, "icp": 1.0, "lines": 4.0}
    records = {
        s: {m: _flight_rec(drifts[m], wrong=1 if m == "thesis" else 0) for m in matchers}
        for s in ("profile1", "profile3", "hallway")
    }
    records["intel"] = {
        m: _log_rec({"thesis": 30.0, "histogram": 4.0}.get(m, 6.0)) for m in matchers
    }
    speed = {
        "ant": {
            m: {"median_ms": ms, "ms_per_scan_all_passes": 3 * ms}
            for m, ms in zip(matchers, (0.5, 0.4, 1.2, 3.0), strict=True)
        }
    }
    return records, speed


def test_matcher_table_one_row_per_scene_and_matcher():
    records, _ = _records()
    table = ch.matcher_table(records, ["thesis", "histogram"])
    assert len(table) == 4 * 2
    row = table.loc[("ANT-like room, Profile 1 (3 × 44 s)", "improved histogram")]
    assert row["position: drift / relation error"] == "2.0 ± 1.0 cm/min"
    assert row["heading: drift / relation error"] == "0.50 °/min"  # no spread with a NaN σ
    log = table.loc[("Intel Research Lab (500 scans, 30 relations)", "thesis-exact")]
    assert log["position: drift / relation error"] == "30.0 ± 1.0 cm"


def test_prose_values_are_plain_and_consistent():
    records, speed = _records()
    values = ch.prose_values(records, speed, _ablation())
    assert all(type(v) in (int, float, str) for v in values.values())
    assert values["ch11_thesis_over_three"] == pytest.approx(500.0 / 4.0)
    assert values["ch11_three_spread"] == pytest.approx(4.0)
    assert values["ch11_thesis_wrong_turns"] == 2 and values["ch11_thesis_trials"] == 6
    assert values["ch11_fastest"] == "improved histogram" and values["ch11_slowest_ms"] == 3.0
    assert values["ch11_deskew_factor"] == pytest.approx(3.0)
    assert values["ch11_intel_best"] == "improved histogram"
    assert values["ch11_intel_thesis_over_histogram"] == pytest.approx(7.5)
    assert math.isnan(values["ch11_aces_best_cm"])  # a missing log glues NaN, not an error
    assert values["ch11_ablation_top"].startswith("the de-skewing (× 10.0)")
    assert values["ch11_ablation_idle"] == "the rotation window"
