"""Chapter 5's support module (book/support/filter_selection.py): fast, no chapter run."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ladar_core.evaluation.experiments import Trial
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import Trajectory2D
from support import filter_selection as ch


def _path(x_start: float, x_end: float, seconds: float, y: float = 5.0) -> Trajectory2D:
    t = np.linspace(0.0, seconds, int(seconds * 10) + 1)
    x = np.linspace(x_start, x_end, t.size)
    return Trajectory2D(t, np.column_stack([x, np.full_like(t, y), np.zeros_like(t)]))


def _frame(finals: dict, *, n: int = 20, turns=()) -> pd.DataFrame:
    """A sweep-like frame: trials of ``finals[(label, filter)] = [final x error (m), ...]``
    growing linearly along ``n`` scans 1 s apart; ``turns`` the (label, filter, replicate)
    that take a quarter turn at 15 s."""
    parts = []
    for (label, f), errors in finals.items():
        for replicate, final in enumerate(errors):
            time = np.arange(n, dtype=float)
            ex = np.linspace(0.0, final, n)
            turned = (label, f, replicate) in turns
            parts.append(
                pd.DataFrame(
                    {
                        "label": label,
                        "filter_setting": f,
                        "replicate": replicate,
                        "seed": replicate,
                        "time": time,
                        "ex": ex,
                        "ey": 0.0,
                        "epos": np.abs(ex),
                        "eheading": np.where(turned & (time >= 15), math.pi / 2, 0.0),
                        "usable": True,
                        "x_est": 3.0 + ex,
                        "y_est": 5.0,
                        "x_true": 3.0,
                        "y_true": 5.0,
                    }
                )
            )
    return pd.concat(parts, ignore_index=True)


def test_settings_sweep_the_filters_of_both_matchers():
    base = Trial(trajectory="profile3", noise=0.02, in_scan_motion=False, duration=5.0)
    thesis, improved = ch.settings(base, [0, 5, 10], [0, 15])
    assert [t.filter_setting for t in thesis] == [0, 5, 10]
    assert {t.label for t in thesis} == {"thesis"} and {t.label for t in improved} == {"improved"}
    assert [t.filter_setting for t in improved] == [0, 15]
    assert all(t.matcher == "histogram" and t.odometry.deskew_passes == 0 for t in improved)


def test_enters_hallway_counts_from_the_start():
    path = Trajectory2D(
        np.array([2.0, 3.0, 4.0, 5.0]),
        np.array([[19.0, 5.0, 0.0], [20.5, 5.0, 0.0], [21.5, 5.0, 0.0], [23.0, 5.0, 0.0]]),
    )
    assert ch.enters_hallway(path) == pytest.approx(2.0)


@pytest.mark.filterwarnings("ignore:Mean of empty slice", "ignore:invalid value encountered")
def test_the_filter_raises_the_angle_histograms_peak():
    path = _path(3.0, 5.0, 2.0)  # in the room: no hallway scans, whose median is NaN
    run = simulate_run(
        builtin_scene("ant"),
        path,
        get_sensor("ld-oem-1000"),
        noise_sigma=0.02,
        rng=np.random.default_rng(5),
        in_scan_motion=False,
    )
    table, record = ch.peak_counts(run, path, [0, 15])
    assert record["scans"] == len(run.scans[::10]) and record["hallway_scans"] == 0
    # Section 3.3.3: a handful of points in the fullest bin without the filter, many with it.
    assert table.loc[0, "median"] <= 6
    assert table.loc[15, "median"] > 2 * table.loc[0, "median"]
    assert record["filter_of_highest_median"] == 15
    assert record["by_filter"]["15"]["median"] == table.loc[15, "median"]


def test_stats_split_the_flight_at_the_hallway_and_count_wrong_turns():
    finals = {("thesis", 0): [0.1, 0.2, 0.9], ("thesis", 10): [0.05, 0.05, 0.08]}
    frame = _frame(finals, turns={("thesis", 0, 2)})
    # The vehicle enters the hallway 12 s in: the room part is the first 12 scans.
    path = Trajectory2D(
        np.arange(20.0), np.column_stack([np.arange(20.0) + 9.5, *[np.zeros(20)] * 2])
    )
    stats = ch.Stats.of(frame, path)
    assert stats.enters_hallway == pytest.approx(12.0)
    whole, room = stats.table("thesis"), stats.table("thesis", "room")
    assert whole.loc[0, "position median (cm)"] == pytest.approx(20.0)
    assert room.loc[0, "position median (cm)"] == pytest.approx(20.0 * 11 / 19)
    # The quarter turn comes at 15 s: in the whole flight, not in the room part.
    assert whole.loc[0, ch.WRONG_TURNS] == 1 and room.loc[0, ch.WRONG_TURNS] == 0
    assert whole.loc[10, ch.WRONG_TURNS] == 0
    assert whole.loc[0, "heading σ (°)"] == pytest.approx(np.std([0, 0, 90], ddof=1))
    record, table = ch.best_filter(stats, whole, room)
    assert record["room_part_rms"] == 10 and record["whole_run_median"] == 10
    rms = 100 * math.sqrt(np.mean(np.square(np.array([0.05, 0.05, 0.08]) * 11 / 19)))
    assert record["room_part_rms_cm"] == pytest.approx(rms)
    assert list(table.index) == [0, 10]


def test_paths_count_the_trials_that_end_in_view():
    frame = _frame({("thesis", 5): [0.5, 40.0, -1.0], ("thesis", 15): [0.1, 0.2, 0.3]})
    counts = ch.paths(frame, [0, 5, 15])
    assert counts["5"] == {"trials": 3, "ending_in_view": 2, "final_position_median_cm": 100.0}
    assert counts["15"]["ending_in_view"] == 3
    assert counts["15"]["final_position_median_cm"] == pytest.approx(20.0)
