"""book/support/sim_2d_vs_3d.py (chapter 6) on small synthetic sweeps: no chapter run."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from synthetic_sweeps import StillStart, swept, trial_frame

from support import sim_2d_vs_3d as ch

TIMES = np.round(np.arange(0.0, 3.05, 0.1), 10)


def _trial(label, replicate, ex, ey, eheading, usable=None):
    trajectory = "profile4" if label.startswith("P4") else "profile1"
    return trial_frame(
        label, trajectory, replicate, TIMES, ex, ey, eheading, True if usable is None else usable
    )


def _outcome(frames):
    flights = {name: SimpleNamespace(trajectory=StillStart()) for name in ("profile1", "profile4")}
    return ch.Outcome(swept(frames), flights)


def test_settings_label_and_change_what_they_name():
    figures = ch.figure_settings(24.0)
    assert (figures["P4"].noise, figures["P4"].filter_setting) == (0.04, 15)
    assert (figures["P1"].noise, figures["P1"].filter_setting) == (0.02, 10)
    bounded = ch.setting(figures, "P4", "bounded", "realistic", "3D")
    assert bounded.label == "P4 bounded realistic 3D"
    assert (bounded.mode, bounded.in_scan_motion) == ("3d", True)
    assert dict(bounded.matcher_settings) == {"max_rotation_deg": 45.0}
    exact = ch.setting(figures, "P1", "exact", "snapshot", "2D")
    assert (exact.mode, exact.in_scan_motion, exact.matcher) == ("2d", False, "thesis")
    assert not exact.matcher_settings
    levelled = ch.setting(figures, "P1", "improved", "realistic", "3D levelled")
    assert (levelled.matcher, levelled.filter_setting, levelled.level) == ("histogram", 0, True)
    assert levelled.mode == "3d" and levelled.duration == 24.0


def test_setting_groups_long_trials_first_and_all_distinct():
    groups = ch.setting_groups(ch.figure_settings(), 25, 5, 3)
    assert [(len(trials), count) for trials, count in groups] == [(6, 3), (8, 25), (4, 5)]
    labels = [t.label for trials, _ in groups for t in trials]
    assert len(set(labels)) == len(labels) == 18
    assert all(t.matcher == "histogram" for t in groups[0][0])


def test_hallway_window_and_tilt_peak():
    times = np.arange(0.0, 10.0, 0.5)
    x = np.where((times >= 3.0) & (times <= 6.0), 22.0, 10.0)
    attitudes = np.zeros((times.size, 3))
    attitudes[4, 0], attitudes[4, 1] = math.radians(3.0), math.radians(4.0)  # 5° at 2 s
    attitudes[15, 1] = math.radians(9.0)  # 9° at 7.5 s
    flight = SimpleNamespace(times=times, positions=np.c_[x, x, x], attitudes=attitudes)
    assert ch.hallway_window(flight) == (3.0, 6.0)
    assert ch.tilt_peak(flight) == pytest.approx({"deg": 9.0, "at_s": 7.5})
    assert ch.tilt_peak(flight, duration=5.0) == pytest.approx({"deg": 5.0, "at_s": 2.0})


def test_sigma_uncertainty_and_verdict():
    assert ch.sigma_uncertainty_percent(25) == pytest.approx(14.4, abs=0.05)
    assert ch.sigma_uncertainty_percent(3) == pytest.approx(50.0)
    assert [ch.verdict(r) for r in (1.3, 1.0, 0.81, 0.79)] == [
        "wider",
        "about equal",
        "about equal",
        "narrower",
    ]


@pytest.mark.filterwarnings("error")
def test_final_stats_and_spread_ratio_on_known_trials():
    # Two trials per setting whose x errors grow linearly: ±a·t in 2D, ±2a·t in 3D.
    frames = []
    for mode, slope in (("2D", 0.1), ("3D", 0.2)):
        for replicate, sign in ((0, 1.0), (1, -1.0)):
            label = f"P1 bounded snapshot {mode}"
            frames.append(
                _trial(
                    label,
                    replicate,
                    sign * slope * TIMES,
                    0.03 + 0.01 * replicate,
                    0.001 * replicate,
                )
            )
    runs = _outcome(frames)
    stats = runs.final_stats("P1 bounded snapshot 3D")
    assert stats["trials"] == 2 and stats["wrong_turns"] == 0
    assert stats["x_mean_cm"] == pytest.approx(0.0, abs=1e-9)
    assert stats["x_std_cm"] == pytest.approx(100 * math.sqrt(2) * 0.2 * 3.0)  # ddof 1
    assert stats["y_mean_cm"] == pytest.approx(3.5)
    assert stats["position_worst_cm"] == pytest.approx(100 * math.hypot(0.6, 0.04))
    ratio = runs.spread_ratio("P1 bounded snapshot 3D", "P1 bounded snapshot 2D")
    assert ratio["x_final"] == pytest.approx(2.0)
    assert ratio["x_mean_over_run"] == pytest.approx(2.0)
    gap = runs.spread_gap("P1", around_s=2.0, half_width_s=1.0)

    # σx = √2·a·t (two trials at ±a·t), σy = 0.01/√2 in both: the gap of √(σx² + σy²).
    def gap_cm(t):
        sy = 0.01 / math.sqrt(2)
        return 100 * (
            math.hypot(math.sqrt(2) * 0.2 * t, sy) - math.hypot(math.sqrt(2) * 0.1 * t, sy)
        )

    assert gap["gain_cm"] == pytest.approx(gap_cm(3.0) - gap_cm(1.0), rel=1e-6)
    assert gap["final_cm"] == pytest.approx(gap_cm(3.0), rel=1e-6)


def test_wrong_turns_and_bounded_twins():
    turn = np.where(TIMES >= 1.5, math.pi, 0.0)  # a half turn at 1.5 s
    frames = []
    for profile in ("P4", "P1"):
        for mode in ch.MODES:
            for replicate in (0, 1):
                ex = 0.01 * (replicate + 1) * TIMES
                exact_heading = turn if profile == "P4" and replicate == 0 else 0.0
                frames.append(
                    _trial(f"{profile} exact snapshot {mode}", replicate, ex, 0.0, exact_heading)
                )
                # The bounded twin follows its whole-circle trial up to the turn, then differs.
                bounded_x = np.where(TIMES >= 1.5, ex + 0.5, ex) if exact_heading is turn else ex
                frames.append(
                    _trial(f"{profile} bounded snapshot {mode}", replicate, bounded_x, 0.0, 0.0)
                )
    runs = _outcome(frames)
    wrong = runs.wrong_turns(hallway=(1.0, 2.0))
    assert wrong["p4_exact_2d"] == wrong["p4_exact_3d"] == 1
    assert wrong["p1_exact_2d"] == wrong["p4_bounded_2d"] == 0
    assert wrong["p4_first_time_s"] == pytest.approx([1.5, 1.5])
    assert wrong["p4_in_hallway"] == 2
    assert runs.wrong_turns(hallway=(2.0, 3.0))["p4_in_hallway"] == 0
    pairs = runs.bounded_vs_exact()
    assert pairs["identical"].all()
    assert pairs.loc["P4 2D", "trials split by a wrong turn"] == 1
    # Trial 0 is compared up to its turn (15 scans), trial 1 all along (31 scans).
    assert pairs.loc["P4 2D", "scans compared before the split"] == 15 + TIMES.size
    assert pairs.loc["P1 3D", "scans compared before the split"] == 2 * TIMES.size


def test_bounded_twin_that_differs_before_the_split_is_caught():
    frames = []
    for profile in ("P4", "P1"):
        for mode in ch.MODES:
            for method in ("exact", "bounded"):
                ex = 0.01 * TIMES + (
                    0.001 if (profile, mode, method) == ("P1", "3D", "bounded") else 0
                )
                frames.append(_trial(f"{profile} {method} snapshot {mode}", 0, ex, 0.0, 0.0))
    pairs = _outcome(frames).bounded_vs_exact()
    assert not pairs.loc["P1 3D", "identical"]
    assert pairs.drop(index="P1 3D")["identical"].all()


def test_reproduction_follows_the_thesis_trend():
    def figure(x, y):
        return {
            "sigma_ratio_3d_over_2d": {
                f"{a}_{k}": v
                for a, v in (("x", x), ("y", y), ("heading", 1.0))
                for k in ("final", "mean_over_run")
            }
        }

    wrong = {"p4_exact_2d": 25, "p4_exact_3d": 25}
    rows = ch.reproduction(
        {"fig4_11": figure(1.0, 1.6), "fig4_12": figure(0.5, 0.9), "wrong_turns": wrong}, 25
    )
    assert [r["status"] for r in rows] == ["reproduced", "differs"]
    rows = ch.reproduction(
        {"fig4_11": figure(3.0, 1.1), "fig4_12": figure(1.4, 0.2), "wrong_turns": wrong}, 25
    )
    assert [r["status"] for r in rows] == ["differs", "reproduced"]
