"""Loop closure: a drifted simulated run pulled back, runs without loops left alone, bad input."""

import collections
import dataclasses
import itertools
import math

import numpy as np
import pytest

from ladar_core.frames import compose, relative
from ladar_core.navigation.loops import LoopClosureConfig, close_loops, range_descriptor
from ladar_core.navigation.odometry import OdometryResult
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

SENSOR = get_sensor("ld-oem-1000")


def _path(corners, spacing=0.25):
    """Poses every ``spacing`` metres along straight legs between corners, heading along each."""
    poses = []
    for start, end in itertools.pairwise(corners):
        start, end = np.asarray(start, float), np.asarray(end, float)
        length = np.hypot(*(end - start))
        heading = math.atan2(*(end - start)[::-1])
        for s in np.arange(0.0, length, spacing):
            poses.append([*(start + (end - start) * s / length), heading])
    return np.array(poses)


def _drifted_run(corners, turn_bias_deg, seed):
    """Scans along a path in the ANT room and odometry whose every step turns a little too far."""
    rng = np.random.default_rng(seed)
    scene = builtin_scene("ant")
    true = _path(corners)
    # Each scan is taken standing still, in an instant: nothing for the deskewing to undo.
    scans = [
        dataclasses.replace(
            simulate_scan(scene, SENSOR, pose, time=0.1 * k, noise_sigma=0.01, rng=rng),
            scan_period=0.0,
        )
        for k, pose in enumerate(true)
    ]
    steps = relative(true[:-1], true[1:]) + np.array([0.0, 0.0, math.radians(turn_bias_deg)])
    odometry = [relative(true[0], true[0])]
    for step in steps:
        odometry.append(compose(odometry[-1], step))
    n = len(true)
    result = OdometryResult(
        indices=np.arange(n),
        times=0.1 * np.arange(n),
        poses=np.array(odometry),
        usable=np.ones(n, bool),
        keyframe=np.ones(n, bool),
        revisited=np.zeros(n, bool),
        results=(None,) * n,
        failures=collections.Counter(),
    )
    return scans, result, relative(true[0], true)


def _worst(poses, truth):
    return float(np.hypot(*(poses[:, :2] - truth[:, :2]).T).max())


def test_a_drifted_out_and_back_run_is_pulled_back_onto_the_truth():
    out = [(3.5, 3.0), (3.5, 11.5), (17.5, 11.5), (17.5, 3.0)]
    scans, odometry, truth = _drifted_run(out + out[::-1][1:], turn_bias_deg=0.1, seed=4)
    result = close_loops(scans, odometry)
    before, after = _worst(odometry.poses, truth), _worst(result.poses, truth)
    assert before > 3.0
    assert after < 0.15
    assert result.n_loops >= 20
    assert result.graph is not None and result.graph.converged
    # every kept loop joins nodes at least min_travel of path apart, the older one first
    assert np.all(result.loops[:, 0] < result.loops[:, 1])
    assert len(result.nodes) < len(scans)


def test_the_consistency_tolerances_decide_which_hypotheses_are_kept():
    out = [(3.5, 3.0), (3.5, 11.5), (17.5, 11.5), (17.5, 3.0)]
    scans, odometry, _ = _drifted_run(out + out[::-1][1:], turn_bias_deg=0.1, seed=4)
    default = close_loops(scans, odometry)
    # Tolerances far below the loop matches' own errors: no two hypotheses agree.
    strict = close_loops(
        scans,
        odometry,
        LoopClosureConfig(
            consistency_tolerance=1e-6,
            consistency_tolerance_per_metre=0.0,
            consistency_tolerance_rotation_deg=1e-6,
            consistency_tolerance_rotation_per_metre_deg=0.0,
        ),
    )
    assert default.n_loops >= 20
    assert strict.hypotheses > 0  # the matches were found, and not one of them confirmed
    assert strict.n_loops == 0
    np.testing.assert_array_equal(strict.poses, odometry.poses)


def test_a_run_that_never_comes_back_is_left_as_it_is():
    scans, odometry, _ = _drifted_run([(3.5, 3.0), (3.5, 11.5), (17.5, 11.5)], 0.1, seed=5)
    result = close_loops(scans, odometry)
    assert result.graph is None and len(result.loops) == 0
    np.testing.assert_array_equal(result.poses, odometry.poses)


def test_the_descriptor_ignores_the_pose_and_changes_with_the_place():
    scene = builtin_scene("ant")
    here = simulate_scan(scene, SENSOR, (3.5, 5.0, 0.0), noise_sigma=0.0)
    turned = simulate_scan(scene, SENSOR, (3.5, 5.0, 2.0), noise_sigma=0.0)
    elsewhere = simulate_scan(scene, SENSOR, (17.0, 12.0, 0.0), noise_sigma=0.0)
    d_here, d_turned, d_else = (range_descriptor(s) for s in (here, turned, elsewhere))
    assert d_here.sum() == pytest.approx(1.0)
    assert np.abs(d_here - d_turned).sum() < 0.1
    assert np.abs(d_here - d_else).sum() > 0.5
    empty = here.with_ranges(np.full(len(here), np.nan))
    np.testing.assert_array_equal(range_descriptor(empty), 0.0)


def test_odometry_from_another_sequence_or_with_bad_poses_is_refused():
    scans, odometry, _ = _drifted_run([(3.5, 3.0), (3.5, 6.0)], 0.0, seed=6)
    with pytest.raises(ValueError, match="scan indices"):
        close_loops(scans[:5], odometry)
    broken = odometry.poses.copy()
    broken[3, 2] = np.nan
    with pytest.raises(ValueError, match="finite pose"):
        close_loops(scans, dataclasses.replace(odometry, poses=broken))
    with pytest.raises(ValueError, match="one finite pose per scan"):
        close_loops(scans, dataclasses.replace(odometry, poses=odometry.poses[:-1]))


def test_a_single_scan_has_no_loop():
    scans, odometry, _ = _drifted_run([(3.5, 3.0), (3.5, 3.3)], 0.0, seed=8)
    one = dataclasses.replace(
        odometry,
        indices=odometry.indices[:1],
        times=odometry.times[:1],
        poses=odometry.poses[:1],
        usable=odometry.usable[:1],
        keyframe=odometry.keyframe[:1],
        revisited=odometry.revisited[:1],
        results=odometry.results[:1],
    )
    result = close_loops(scans, one)
    assert result.graph is None and result.tried == 0 and len(result.nodes) == 1
    np.testing.assert_array_equal(result.poses, one.poses)


@pytest.mark.parametrize(
    "setting",
    [
        dict(candidates=0),
        dict(min_partners=-1),
        dict(search_radius=0.0),
        dict(radius_growth=-0.1),
        dict(min_quality=1.5),
        dict(robust_scales=()),
        dict(loop_sigma=float("nan")),
        dict(consistency_tolerance=0.0),
        dict(consistency_tolerance_per_metre=-0.01),
        dict(consistency_tolerance_rotation_deg=float("inf")),
        dict(consistency_tolerance_rotation_per_metre_deg=-1.0),
    ],
)
def test_bad_settings_are_refused(setting):
    with pytest.raises(ValueError):
        LoopClosureConfig(**setting)


@pytest.mark.parametrize(
    ("log_name", "full_limit"), [("intel", 0.22), ("aces", 0.17)], ids=["intel", "aces"]
)
def test_the_whole_real_logs_reach_the_scan_matching_row_with_their_loops_closed(
    request, log_name, full_limit
):
    """Kümmerle's "scan matching" row on all relations (issue 5), odometry alone far above it."""
    from ladar_core.evaluation.metrics import relation_errors
    from ladar_core.io import datasets
    from ladar_core.io.relations import read_relations
    from ladar_core.matchers import make_matcher
    from ladar_core.navigation.odometry import run_odometry

    log = request.getfixturevalue(f"{log_name}_log")
    relations = read_relations(datasets.find(f"radish/{log_name}.relations"))
    odometry = run_odometry(log.scans, make_matcher("histogram"))
    closure = close_loops(log.scans, odometry)
    before = relation_errors(odometry.times, odometry.poses, relations)
    after = relation_errors(odometry.times, closure.poses, relations)
    assert after.missing == 0
    assert before.summary()["translation_mean_m"] > 1.0
    assert after.summary()["translation_mean_m"] < full_limit
    # the short spans stay the odometry's, within a millimetre
    short_before = before.within(10.0).summary()["translation_mean_m"]
    short_after = after.within(10.0).summary()["translation_mean_m"]
    assert abs(short_after - short_before) < 0.0015
    assert closure.n_loops > 30


def test_a_simulated_loop_of_a_spinning_scanner_is_closed_on_deskewed_scans():
    """The ANT room's loop at 10 Hz with in-scan motion: the odometry compensates the sweep,
    and so must the loop matches, or their bias pulls the graph off."""
    from ladar_core.matchers import make_matcher
    from ladar_core.navigation.odometry import OdometryConfig, run_odometry
    from ladar_core.sim.simulate import simulate_run
    from ladar_core.sim.trajectory import builtin_trajectory

    run = simulate_run(
        builtin_scene("ant"),
        builtin_trajectory("ant-loop"),
        SENSOR,
        noise_sigma=0.02,
        rng=np.random.default_rng(0),
    )
    assert run.scans[0].scan_period > 0
    odometry = run_odometry(run.scans, make_matcher("histogram"), OdometryConfig(revisit="never"))
    closure = close_loops(run.scans, odometry)
    truth = relative(run.truth.poses[0], run.truth.poses)[odometry.indices]
    before, after = _worst(odometry.poses, truth), _worst(closure.poses, truth)
    assert closure.n_loops > 20
    # 3.0 cm -> 2.6 cm; the loops matched on scans as taken, not deskewed, give 14.9 cm.
    assert before > 0.02 and after < 0.9 * before
    heading = [
        np.abs(np.angle(np.exp(1j * (p[:, 2] - truth[:, 2])))).max()
        for p in (odometry.poses, closure.poses)
    ]
    assert heading[1] < heading[0] + math.radians(0.1)


def test_steps_the_odometry_was_unsure_of_are_weak_where_it_was():
    from ladar_core.matchers.base import MatchFailure, MatchResult
    from ladar_core.navigation.loops import _weak_axes

    def match(usable=True, along_x=False, along_y=False):
        failure = None if usable else MatchFailure.NOT_CONVERGED
        return MatchResult(
            np.zeros(3), usable, degenerate_x=along_x, degenerate_y=along_y, failure=failure
        )

    results = (None, match(), match(along_x=True), match(), match(usable=False), match(), match())
    n = len(results)
    odometry = OdometryResult(
        indices=np.arange(n),
        times=np.arange(n, dtype=float),
        poses=np.c_[np.arange(n, dtype=float), np.zeros((n, 2))],
        usable=np.array([r is None or r.usable for r in results]),
        keyframe=np.ones(n, bool),
        revisited=np.zeros(n, bool),
        results=results,
        failures=collections.Counter(),
    )
    weak = _weak_axes(odometry, np.array([0, 1, 3, 5, 6]))
    # steps 0->1, 1->3 (scan 2 degenerate along x), 3->5 (scan 4 unusable), 5->6
    np.testing.assert_array_equal(
        weak, [[False] * 3, [True, False, False], [True] * 3, [False] * 3]
    )
