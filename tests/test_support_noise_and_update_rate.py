"""Chapter 4's support module (book/support/noise_and_update_rate.py): fast, no chapter run."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from ladar_core.evaluation.experiments import Trial, final_errors, heading_failures
from ladar_core.sim.trajectory import Trajectory2D
from support import noise_and_update_rate as ch


def _trials(errors: dict, *, setting=None, step=1.0) -> pd.DataFrame:
    """A sweep-like frame: ``errors[replicate] = (ex, ey, eheading)`` arrays along the run."""
    setting = setting or {"label": "thesis", "trajectory": "profile1", "noise": 0.02, "rate": 1.0}
    parts = []
    for replicate, (ex, ey, eh) in errors.items():
        n = len(ex)
        parts.append(
            pd.DataFrame(
                {
                    **{key: [value] * n for key, value in setting.items()},
                    "replicate": replicate,
                    "seed": 100 + replicate,
                    "time": step * np.arange(n),
                    "ex": ex,
                    "ey": ey,
                    "epos": np.hypot(ex, ey),
                    "eheading": eh,
                    "usable": True,
                }
            )
        )
    return pd.concat(parts, ignore_index=True)


def _flat(n, value=0.0):
    return np.full(n, value, dtype=float)


def test_settings_make_the_chapters_three_groups():
    thesis = Trial(noise=0.02, filter_setting=10, in_scan_motion=False, duration=5.0)
    improved = Trial(noise=0.02, matcher="histogram", duration=5.0)
    faster = Trajectory2D([0.0, 1.0], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], name="fast")
    groups = ch.settings(thesis, improved, faster)
    # 2 profiles x 3 rates + 3.8 cm + 3 rates with in-scan motion + the faster flight.
    assert len(groups["thesis"]) == 6 + 1 + 3 + 1
    assert len(groups["improved"]) == 6 + 1
    assert [t.noise for t in groups["noise_free"]] == [0.0, 0.0]
    moving = [t for t in groups["thesis"] if t.label == "thesis, in-scan motion"]
    assert sorted(t.rate for t in moving) == [1.0, 5.0, 10.0]
    assert all(t.in_scan_motion for t in moving)
    (fast,) = [t for t in groups["thesis"] if t.label == "thesis, faster flight"]
    assert fast.rate == 1.0 and fast.trajectory is faster
    assert {t.matcher for t in groups["improved"]} == {"histogram"}


def test_faster_flight_keeps_the_path_and_shortens_the_time():
    path = Trajectory2D(
        np.linspace(0.0, 13.0, 14), np.column_stack([np.arange(14.0), *[_flat(14)] * 2])
    )
    flight = SimpleNamespace(trajectory=SimpleNamespace(to_2d=lambda: path))
    fast = ch.faster_flight(flight, 1.3)
    assert fast.end == pytest.approx(10.0)
    np.testing.assert_allclose(fast.poses, path.poses)


def test_flight_facts_of_a_steady_turn():
    # 2 m/s along x while turning at 30 deg/s: 20 cm and 3 deg per 0.1 s revolution.
    t = np.linspace(0.0, 10.0, 1001)
    path = Trajectory2D(t, np.column_stack([2.0 * t, _flat(t.size), np.radians(30.0) * t]))
    facts = ch.flight_facts(
        {"profile1": SimpleNamespace(trajectory=SimpleNamespace(to_2d=lambda: path))}
    )
    assert facts["cruise_m_s"] == pytest.approx(2.0)
    assert facts["in_scan_shift_cm"] == pytest.approx(20.0)
    assert facts["turn_rate_deg_s"] == pytest.approx(30.0)
    assert facts["in_scan_turn_deg"] == pytest.approx(3.0)
    assert facts["largest_1Hz_turn_deg"] == pytest.approx(30.0)


def test_window_aliases_find_a_jump_of_four_metres_only():
    n = 12
    drift = np.linspace(0.0, 0.5, n)  # 0.5 m over the run: no jump
    jumped = np.where(np.arange(n) >= 6, -4.0, 0.0) + drift
    frame = _trials({0: (drift, drift, _flat(n)), 1: (jumped, drift, _flat(n))})
    aliases = ch.window_aliases(frame)
    assert aliases.set_index("replicate")["alias"].to_dict() == {0: False, 1: True}


def test_each_trial_counts_at_nine_and_ten_seconds():
    n = 14
    at = np.arange(n)
    x_at_9 = np.where(at >= 9, -4.0, 0.0)
    x_at_10 = np.where(at >= 10, -4.0, 0.0)
    turn_at_9 = np.where(at >= 9, math.radians(2.0), 0.0)
    part = _trials(
        {
            0: (x_at_9, _flat(n), _flat(n)),
            1: (x_at_10, _flat(n), _flat(n)),
            2: (_flat(n), _flat(n), turn_at_9),
        }
    )
    counts = ch.each_trial_counts(part)
    assert counts["trials"] == 3
    assert counts["9s"] == {"x_wrong": 1, "heading_wrong": 1}
    assert counts["10s"] == {"x_wrong": 1, "heading_wrong": 0}
    assert counts["x_right_at_9_and_10s"] == 1  # only the trial that turned
    assert counts["trials_with_x_jump"] == 2
    assert counts["x_wrong_times_s"] == []  # never more than one trial at the same match


def test_runs_summary_counts_wrong_turns_and_takes_the_median():
    n = 10
    quarter_turn = np.where(np.arange(n) >= 5, math.pi / 2, 0.0)
    finals = [0.03, 0.05, 0.30]  # final x errors (m): median 5 cm
    errors = {i: (np.linspace(0.0, e, n), _flat(n), _flat(n)) for i, e in enumerate(finals)}
    errors[2] = (errors[2][0], errors[2][1], quarter_turn)
    frame = _trials(errors, step=0.1)
    per_trial, over = final_errors(frame, by=ch.KEYS)
    flips = heading_failures(frame, by=ch.KEYS, threshold_deg=45.0)
    runs = ch.Runs(frame, frame, frame, per_trial, over, flips, ch.window_aliases(frame))
    summary = runs.summary("thesis", rate=1.0)
    assert summary["trials"] == 3
    assert summary["position_median_cm"] == pytest.approx(5.0)
    assert summary["x_mean_cm"] == pytest.approx(100 * np.mean(finals))
    assert summary["heading_failures"] == 1 and summary["window_aliases"] == 0
    assert set(ch.SUMMARY_KEYS) <= set(summary)
    assert runs.band_label("1 Hz", "thesis", rate=1.0) == "1 Hz (without 1 wrong turns)"
    with pytest.raises(KeyError):
        runs.summary("thesis", rate=5.0)


def test_rate_trend_compares_medians_and_spreads():
    rates = {
        "10Hz": {"position_median_cm": 20.0, "x_std_cm": 9.0},
        "5Hz": {"position_median_cm": 12.0, "x_std_cm": 10.0},
        "1Hz": {"position_median_cm": 25.0, "x_std_cm": 30.0},
    }
    assert ch.rate_trend(rates) == {
        "5Hz_beats_10Hz_median": True,
        "1Hz_beats_10Hz_median": False,
        "5Hz_sigma_below_10Hz": False,
    }
