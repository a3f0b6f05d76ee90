"""book/support/extended_run.py (chapter 7) on small synthetic sweeps: no chapter run."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from synthetic_sweeps import StillStart, swept, trial_frame

from support import extended_run as ch

TIMES = np.round(np.arange(0.0, 120.05, 0.5), 10)  # two minutes
TRAJECTORY = "+".join(ch.PARTS)


def _trial(label, replicate, ex, ey, eheading):
    return trial_frame(label, TRAJECTORY, replicate, TIMES, ex, ey, eheading)


def _outcome(frames, hallway_s=((40.0, 50.0),)):
    flight = SimpleNamespace(trajectory=StillStart(), hallway_s=list(hallway_s))
    return ch.Outcome(swept(frames), flight)


def test_thesis_x_error_inferred_from_its_length_and_y():
    assert ch.THESIS["x_cm_inferred"] == pytest.approx(27.3, abs=0.05)
    assert math.hypot(ch.THESIS["x_cm_inferred"], ch.THESIS["y_cm"]) == pytest.approx(50.1)


def test_settings_long_trials_first_and_what_each_changes():
    groups = ch.settings(25, 8, 5, 10, improved_duration=30.0)
    trials = {t.label: (t, n) for (t, n) in groups}
    assert groups[0][0].label == "improved_realistic"
    assert set(trials) == set(ch.NAMES)
    improved, n = trials["improved_realistic"]
    assert (improved.matcher, improved.filter_setting, improved.duration, n) == (
        "histogram",
        0,
        30.0,
        5,
    )
    exact, n = trials["exact_snapshot"]
    assert (exact.in_scan_motion, exact.filter_setting, exact.noise, n) == (False, 10, 0.02, 25)
    assert not exact.matcher_settings
    bounded, _ = trials["bounded_snapshot"]
    assert dict(bounded.matcher_settings) == {"max_rotation_deg": 45.0}
    realistic, n = trials["bounded_realistic"]
    assert realistic.in_scan_motion and n == 8
    assert all(t.trajectory == TRAJECTORY and t.rate == 10.0 for t, _ in groups)


def test_growth_is_the_final_error_over_the_minutes():
    # Two trials: x = ±0.1 m/min · t, y = 0.2 m/min · t, heading = 0.5°/min · t (the second 1.5).
    frames = []
    for replicate, (sign, turn) in enumerate(((1.0, 0.5), (-1.0, 1.5))):
        minutes = TIMES / 60
        heading = np.radians(turn * minutes)
        frames.append(
            _trial("bounded_snapshot", replicate, sign * 0.1 * minutes, 0.2 * minutes, heading)
        )
    stats = _outcome(frames).growth("bounded_snapshot")
    assert stats["trials"] == 2 and stats["duration_s"] == pytest.approx(120.0)
    assert stats["x_mean_cm"] == pytest.approx(0.0, abs=1e-9)
    assert stats["x_abs_mean_cm"] == pytest.approx(20.0)
    assert stats["x_cm_per_min"] == pytest.approx(10.0)
    assert stats["y_cm_per_min"] == pytest.approx(20.0)
    assert stats["x_std_cm_per_min"] == pytest.approx(20.0 * math.sqrt(2) / 2)  # σ 28.3 cm / 2 min
    assert stats["position_of_means_cm"] == pytest.approx(40.0)
    assert stats["heading_mean_deg"] == pytest.approx(2.0)
    assert stats["heading_deg_per_min"] == pytest.approx(1.0)
    assert stats["wrong_turns"] == 0


def test_wrong_turns_inside_and_outside_the_hallway():
    frames = []
    for replicate, turn_at in enumerate((45.0, 70.0, None)):
        heading = (
            np.zeros_like(TIMES) if turn_at is None else np.where(TIMES >= turn_at, math.pi, 0.0)
        )
        ex = np.where(heading > 0, 10.0 * (replicate + 1), 0.01)
        frames.append(_trial("exact_snapshot", replicate, ex, 0.0, heading))
        frames.append(_trial("bounded_snapshot", replicate, 0.01 * replicate, 0.0, 0.0))
    wrong = _outcome(frames).wrong_turns()
    assert (wrong["exact"], wrong["bounded"]) == (2, 0)
    assert wrong["first_in_a_hallway_visit"] == 1  # 45 s is in (40, 50); 70 s is not
    assert wrong["first_time_min_s"] == pytest.approx(45.0)
    assert wrong["exact_final_position_median_cm"] == pytest.approx(1000.0)  # 10, 20 m and 1 cm


def test_spread_decay_finds_the_fall_below_the_running_maximum():
    # σx grows to 60 s, falls back to a third by 90 s, grows again to the end.
    shape = np.interp(TIMES, [0, 60, 90, 120], [0.0, 0.3, 0.1, 0.2])
    frames = [_trial("bounded_snapshot", r, s * shape, 0.0, 0.0) for r, s in enumerate((1.0, -1.0))]
    decay = _outcome(frames).spread_decay()
    sigma = math.sqrt(2)  # σ of ±shape over two trials is √2 · shape
    assert decay["max_cm"] == pytest.approx(100 * sigma * 0.3)
    assert decay["max_at_s"] == pytest.approx(60.0)
    assert decay["final_cm"] == pytest.approx(100 * sigma * 0.2)
    assert decay["largest_fall_cm"] == pytest.approx(100 * sigma * 0.2)
    assert decay["at_s"] == pytest.approx(90.0)


def test_ratios_to_thesis_and_the_reproduction_rule():
    bounded = {"position_of_means_cm": 75.15, "x_cm_per_min": 12.0, "y_cm_per_min": 25.0}
    ratio, growth = ch.ratios_to_thesis(bounded)
    assert (ratio, growth) == pytest.approx((1.5, 2.5))
    keys = ("x_mean_cm", "y_mean_cm", "heading_mean_deg", "x_std_cm_per_min", "y_std_cm_per_min")
    keys += ("heading_deg_per_min", "heading_std_deg_per_min")
    for length, status in (
        (50.1, "reproduced"),
        (75.0, "reproduced"),
        (80.0, "differs"),
        (30.0, "differs"),
    ):
        b = dict(bounded, position_of_means_cm=length, **dict.fromkeys(keys, 1.0))
        results = {"settings": {"bounded_snapshot": b}, "wrong_turns": {"exact": 3}, "trials": 3}
        assert ch.reproduction(results)[0]["status"] == status, length
