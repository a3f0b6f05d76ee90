"""book/support/real_data.py: the computations of chapter 10 on small made-up logs (no real data,
no chapter run)."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest

from ladar_core.evaluation.metrics import RelationErrors
from ladar_core.io.relations import Relations
from support import real_data as ch


def straight_run(n=21, step=0.1, dt=0.5):
    """A robot driving along x at ``step`` m per scan, stamps ``dt`` apart."""
    times = 100.0 + dt * np.arange(n)
    poses = np.column_stack([step * np.arange(n), np.zeros(n), np.zeros(n)])
    return times, poses


def relations_of(times, poses, pairs):
    from ladar_core.frames import relative

    a, b = np.array(pairs).T
    return Relations(times[a], times[b], relative(poses[a], poses[b]))


def test_relations_among_keeps_those_with_both_stamps_to_the_microsecond():
    times, poses = straight_run()
    rel = relations_of(times, poses, [(0, 1), (1, 5), (5, 20)])
    kept = ch.relations_among(rel, times[:6] + 4e-7)  # within rounding to the microsecond
    assert len(kept) == 2
    np.testing.assert_array_equal(kept.t2, times[[1, 5]])
    assert len(ch.relations_among(rel, times[:6] + 2e-6)) == 0


def test_motions_between_are_the_relative_poses_and_refuse_missing_stamps():
    times, poses = straight_run()
    rel = relations_of(times, poses, [(0, 4), (3, 9)])
    motion = ch.motions_between(times, poses, rel, np.ones(2, dtype=bool))
    np.testing.assert_allclose(motion, [[0.4, 0, 0], [0.6, 0, 0]], atol=1e-12)
    with pytest.raises(ValueError, match="among the times"):
        ch.motions_between(times[:5], poses[:5], rel, np.ones(2, dtype=bool))


def test_step_length_ratio_measures_shrunk_motion():
    times, poses = straight_run()
    rel = relations_of(times, poses, [(i, i + 2) for i in range(18)] + [(0, 20)])  # last: 10 s
    assert ch.step_length_ratio(times, poses, rel) == pytest.approx(1.0)
    shrunk = poses * np.array([0.8, 1, 1])
    assert ch.step_length_ratio(times, shrunk, rel) == pytest.approx(0.8)


def test_along_across_splits_the_error_by_the_direction_of_travel():
    times, poses = straight_run()
    rel = relations_of(times, poses, [(i, i + 1) for i in range(20)])
    estimate = poses + np.column_stack(
        [0.01 * np.arange(21), 0.002 * np.arange(21), 0 * poses[:, 2]]
    )
    along, across = ch.along_across(times, estimate, rel)
    np.testing.assert_allclose(along, 0.01, atol=1e-12)
    np.testing.assert_allclose(across, 0.002, atol=1e-12)
    # Relations with no motion (5 cm or less) are left out.
    still = relations_of(times, np.zeros_like(poses), [(0, 1)])
    assert ch.along_across(times, poses, still)[0].size == 0


def test_wheel_lattice_finds_relations_on_a_five_centimetre_grid():
    times, wheel = straight_run()
    log = types.SimpleNamespace(times=times, robot_poses=wheel)
    pairs = [(i, i + 1) for i in range(10)]
    rel = relations_of(times, wheel, pairs)
    motion = rel.motion.copy()
    motion[:4, 0] += 0.05  # four moved forward by one 5 cm step
    motion[4:6, 1] += 0.013  # two off the grid sideways
    lattice = ch.wheel_lattice(log, Relations(rel.t1, rel.t2, motion))
    assert lattice["relations"] == 10
    assert lattice["equal_share"] == pytest.approx(0.4)
    assert lattice["five_cm_share"] == pytest.approx(0.4)
    assert lattice["five_cm_along_share"] == pytest.approx(1.0)
    assert lattice["lattice_component_share"] == pytest.approx(0.9)  # 2 of 20 components off


def test_error_by_span_bins_means_counts_and_the_long_share():
    span = np.array([0.5, 0.7, 3.0, 60.0, 400.0])
    translation = np.array([0.01, 0.03, 0.02, 0.1, 1.0])
    e = RelationErrors(translation, np.zeros(5), span, 0)
    by_span = ch.error_by_span({name: {ch.DEFAULT: e, "wheel": e} for name in ch.LOGS})
    rec = by_span["intel"][ch.DEFAULT]
    assert rec["count"] == [2, 0, 1, 0, 0, 1, 1]
    assert rec["mean_m"][0] == pytest.approx(0.02)
    assert math.isnan(rec["mean_m"][1])
    assert by_span["intel"]["long_share_of_error"] == pytest.approx(1.1 / 1.16)
    analogue = ch.one_minute_analogue(by_span)["aces"]
    assert analogue["mean_m"] == pytest.approx(0.1) and analogue["relations"] == 1


def test_path_length_and_the_gap_in_a_turn():
    assert ch.path_length([[0, 0, 0], [3, 4, 0], [3, 0, 0]]) == pytest.approx(9.0)
    times = np.array([0.0, 0.2, 0.4, 2.4, 2.6, 5.6, 5.8])
    heading = np.radians([0, 0, 0, 30, 31, 32, 32])  # the 2 s gap turns 30°, the 3 s one 1°
    log = types.SimpleNamespace(
        times=times, robot_poses=np.column_stack([0 * times, 0 * times, heading])
    )
    gap = ch.largest_gap_in_turn(log)
    assert gap == pytest.approx({"start_s": 0.4, "gap_s": 2.0, "turn_deg": 30.0})


def test_drift_between_reads_the_curve_around_an_event_or_says_it_is_not_covered():
    curves = {"aces": {"seconds": np.arange(0.0, 20.0), "drift": {"x": -np.arange(20.0)}}}
    assert ch.drift_between(curves, "aces", "x", 5.5, 9.5) == (5.0, 10.0)
    assert ch.drift_between(curves, "aces", "x", 15, 25) is None
