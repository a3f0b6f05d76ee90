"""Every matcher says per axis whether to trust it, and a usable match is right within its σ."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ladar_core.evaluation.metrics import match_sigma_check
from ladar_core.frames import compose
from ladar_core.matchers import HistogramMatcher, MatchFailure, MotionPrior, make_matcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

LD_OEM = get_sensor("ld-oem-1000")


def _hallway_pair(rng):
    scene = builtin_scene("hallway")
    sensor = LD_OEM.replace(max_range=20.0)
    pose = np.array([50.0, 1.0, 0.0])
    step = np.array([0.3, 0.05, math.radians(1.0)])
    return [
        simulate_scan(scene, sensor, p, noise_sigma=0.02, rng=rng)
        for p in (pose, compose(pose, step))
    ]


def _room_pair(rng, step=(0.1, 0.05, 0.02), noise=0.01):
    ant = builtin_scene("ant")
    pose = (3.0, 5.0, 0.2)
    return [
        simulate_scan(ant, LD_OEM, p, noise_sigma=noise, rng=rng)
        for p in (pose, compose(pose, step))
    ]


@pytest.mark.parametrize("name", ["icp", "thesis", "histogram"])
def test_every_matcher_flags_the_hallway_along_its_length_and_not_a_room(name):
    rng = np.random.default_rng(11)
    prior = MotionPrior(pose=np.array([0.25, 0.0, 0.0]))
    hallway = make_matcher(name).match(*_hallway_pair(rng), prior=prior)
    assert hallway.usable
    assert hallway.degenerate_x and not hallway.degenerate_y
    assert math.isinf(hallway.covariance[0, 0])
    # Without noise: the thesis's 0.1 deg angle histogram ties its rotation peak on noisy scans.
    room = make_matcher(name).match(*_room_pair(rng, noise=0.0))
    assert room.usable and not room.degenerate


def test_icp_reports_a_covariance_that_covers_its_error():
    rng = np.random.default_rng(12)
    prior = MotionPrior(pose=np.array([0.25, 0.0, 0.0]))
    hallway = make_matcher("icp").match(*_hallway_pair(rng), prior=prior)
    across = math.sqrt(hallway.covariance[1, 1])
    assert 0 < across < 0.05 and abs(hallway.pose[1] - 0.05) < 3 * across
    room = make_matcher("icp").match(*_room_pair(rng))
    sd = np.sqrt(np.diag(room.covariance))
    assert np.all(np.isfinite(sd)) and np.all(sd > 0)
    assert np.all(np.abs(room.pose - (0.1, 0.05, 0.02)) < 3 * sd)


@pytest.mark.parametrize("predicted_x", [0.3, 0.45])
def test_a_refined_match_outside_the_window_searched_is_not_taken(predicted_x):
    # The truth (0.8 m) lies beyond the 0.3 m window about the prediction: the histogram step
    # searched nothing there, so the refinement's answer is not one of its candidates.
    rng = np.random.default_rng(3)
    scans = _room_pair(rng, step=(0.8, 0.1, 0.05))
    prior = MotionPrior(pose=np.array([predicted_x, 0.1, 0.05]), translation_window=0.3)
    result = HistogramMatcher().match(*scans, prior=prior)
    assert not result.usable
    assert result.failure is MatchFailure.OUTSIDE_SEARCH_WINDOW
    inside = HistogramMatcher().match(
        *scans, prior=dataclasses.replace(prior, pose=np.array([0.7, 0.1, 0.05]))
    )
    assert inside.usable and inside.pose[0] == pytest.approx(0.8, abs=0.01)


@pytest.fixture(scope="module")
def ant_run():
    from ladar_core.sim.simulate import simulate_run
    from ladar_core.sim.trajectory import builtin_trajectory

    trajectory = builtin_trajectory("ant-loop")
    return simulate_run(
        builtin_scene("ant"), trajectory, LD_OEM, noise_sigma=0.02, rng=np.random.default_rng(4)
    )


def test_the_default_matcher_is_right_within_its_sigma_and_the_check_catches_a_small_sigma(ant_run):
    od = run_odometry(ant_run.scans[:120], HistogramMatcher(), OdometryConfig())
    truth = ant_run.truth.poses[od.indices]
    check = match_sigma_check(od, truth)
    assert check.checked.sum() >= 3 * 100
    assert check.share <= 0.01
    overconfident = dataclasses.replace(
        od,
        results=tuple(
            r if r is None else dataclasses.replace(r, covariance=r.covariance * 1e-4)
            for r in od.results
        ),
    )
    assert match_sigma_check(overconfident, truth).share > 0.2


def test_a_near_tie_of_rotation_peaks_is_settled_by_the_points():
    # Family member 2 (an open area, 240° at 5 Hz turning at 63°/s): between its scans 72 and 73
    # the rotation correlation has two near-equal peaks, 4.4° (true) and 7.6°, the second a
    # little higher. Refined from the higher peak alone the fit does not converge; refined from
    # both, the better fit is usable and right within its σ.
    from ladar_core.frames import relative
    from ladar_core.sim.scene_family import family_member
    from ladar_core.sim.simulate import simulate_run

    member = family_member(2)
    run = simulate_run(
        member.scene,
        member.trajectory,
        member.sensor,
        noise_sigma=member.noise_sigma,
        rng=np.random.default_rng([2, 1]),
        in_scan_motion=False,
    )
    truth = relative(run.truth.poses[72], run.truth.poses[73])
    scans, prior = (run.scans[72], run.scans[73]), MotionPrior(pose=np.zeros(3))
    assert not HistogramMatcher(rotation_rival_share=0.0).match(*scans, prior).usable
    result = HistogramMatcher().match(*scans, prior)
    assert result.usable
    error = np.abs(result.pose - truth)
    assert np.all(error < 3 * np.sqrt(np.diag(result.covariance)))
    assert math.degrees(error[2]) < 1.0


def test_the_sigma_check_refuses_truths_or_flags_that_do_not_fit_the_run(ant_run):
    od = run_odometry(ant_run.scans[:20], HistogramMatcher(), OdometryConfig())
    truth = ant_run.truth.poses[od.indices]
    with pytest.raises(ValueError, match="one true pose per scan used"):
        match_sigma_check(od, truth[:-1])
    with pytest.raises(ValueError, match="one select flag per scan used"):
        match_sigma_check(od, truth, select=np.ones(5, dtype=bool))
