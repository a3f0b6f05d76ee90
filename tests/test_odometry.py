"""Odometry: scan selection by stride and rate, keyframes, unusable matches, accuracy."""

from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np
import pytest

from ladar_core.frames import compose, relative, transform_points, wrap_angle
from ladar_core.matchers import HistogramMatcher, MatchFailure, MatchResult, ThesisHistogramMatcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry, select_scans
from ladar_core.prep.deskew import deskew, pose_after
from ladar_core.scan import ScanSequence
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import Trajectory2D, builtin_trajectory

LD_OEM = get_sensor("ld-oem-1000")


def test_select_by_stride_and_by_rate():
    times = np.arange(0.0, 10.0, 0.1)
    np.testing.assert_array_equal(select_scans(times, stride=3), np.arange(0, 100, 3))
    np.testing.assert_array_equal(select_scans(times, rate=5.0), np.arange(0, 100, 2))
    np.testing.assert_array_equal(select_scans(times, rate=1.0), np.arange(0, 100, 10))


def test_a_dropped_frame_means_the_next_available_scan():
    times = np.delete(np.arange(0.0, 3.0, 0.1), [10, 20])  # scans at 1.0 s and 2.0 s missing
    chosen = times[select_scans(times, rate=1.0)]
    np.testing.assert_allclose(chosen, [0.0, 1.1, 2.1])


def test_backward_time_stamps_do_not_count_as_time_passing():
    times = np.array([0.0, 0.5, 1.2, 0.9, 1.4, 2.3, 2.6])
    np.testing.assert_array_equal(select_scans(times, rate=1.0), [0, 2, 5])


def test_config_rejects_both_stride_and_rate():
    with pytest.raises(ValueError, match="either a stride or a rate"):
        OdometryConfig(stride=2, rate=5.0)


def _run(duration=12.0, noise=0.02, seed=1):
    loop = builtin_trajectory("ant-loop")
    part = loop.resample(loop.times[loop.times <= duration])
    return simulate_run(
        builtin_scene("ant"), part, LD_OEM, noise_sigma=noise, rng=np.random.default_rng(seed)
    )


def _final_error(result, run):
    truth = relative(run.truth.poses[0], run.truth.poses)[result.indices]
    error = result.poses - truth
    return math.hypot(error[-1, 0], error[-1, 1]), abs(wrap_angle(error[-1, 2]))


def test_improved_odometry_on_a_simulated_run():
    run = _run()
    result = run_odometry(run.scans, HistogramMatcher())
    assert result.n_unusable == 0
    np.testing.assert_array_equal(result.poses[0], 0.0)
    position, heading = _final_error(result, run)
    assert position < 0.03
    assert math.degrees(heading) < 0.2
    assert 1 < result.keyframe.sum() < len(result.indices)


def test_in_scan_motion_compensation_pays_off():
    run = _run(noise=0.0)
    with_it = _final_error(run_odometry(run.scans, HistogramMatcher()), run)
    without = _final_error(
        run_odometry(
            run.scans, HistogramMatcher(), OdometryConfig(deskew_passes=0, keyframe_translation=1.0)
        ),
        run,
    )
    assert with_it[1] < without[1] / 3


def test_thesis_odometry_matches_consecutive_scans_at_the_rate_asked():
    run = _run(noise=0.0)
    config = OdometryConfig(rate=5.0, keyframes=False, predict=False, deskew_passes=0)
    result = run_odometry(run.scans, ThesisHistogramMatcher(), config)
    np.testing.assert_allclose(np.diff(result.times), 0.2, atol=1e-9)
    assert result.keyframe.all()
    position, heading = _final_error(result, run)
    assert position < 0.3 and math.degrees(heading) < 1.5


def test_unusable_matches_are_skipped_counted_and_bridged():
    run = _run(duration=4.0)
    scans = list(run.scans)
    for k in (10, 11):
        scans[k] = scans[k].with_ranges(np.full(len(scans[k]), np.nan))
    result = run_odometry(ScanSequence(scans), HistogramMatcher())
    np.testing.assert_array_equal(np.flatnonzero(~result.usable), [10, 11])
    assert result.n_unusable == 2
    # Counted by kind of failure; the words, with the numbers, stay with each match.
    assert result.failures == collections.Counter({MatchFailure.TOO_FEW_POINTS: 2})
    assert "valid returns" in result.results[10].reason
    position, _ = _final_error(result, run)
    assert position < 0.02


def test_poses_for_every_input_scan_interpolate_between_used_ones():
    run = _run(duration=4.0, noise=0.0)
    result = run_odometry(run.scans, HistogramMatcher(), OdometryConfig(stride=4))
    every = result.poses_at_all_scans(len(run.scans))
    assert every.shape == (len(run.scans), 3)
    np.testing.assert_allclose(every[result.indices], result.poses)
    middle = every[2]
    np.testing.assert_allclose(middle[:2], 0.5 * (result.poses[0, :2] + result.poses[1, :2]))


def test_deskew_undoes_in_scan_motion():
    velocity = np.array([1.0, 0.3, 0.8])
    times = np.linspace(0.0, 0.3, 3001)
    start = np.array([3.0, 5.0, 0.4])
    path = Trajectory2D(times, compose(start, pose_after(velocity, times)))
    exact = LD_OEM.replace(range_resolution=0.0)
    scan = simulate_run(builtin_scene("ant"), path, exact, noise_sigma=0.0).scans[0]
    scene = builtin_scene("ant")
    raw = scene.distance_to_walls(transform_points(start, scan.points()))
    fixed = deskew(scan, velocity)
    assert fixed.scan_period == 0.0 and fixed.n_valid == scan.n_valid
    assert np.all(np.diff(fixed.angles) > 0)
    after = scene.distance_to_walls(transform_points(start, fixed.points()))
    assert raw.max() > 0.2
    assert after.max() < 1e-6


def test_no_scans_is_an_error():
    with pytest.raises(ValueError, match="at least one scan"):
        run_odometry([], HistogramMatcher())


def test_levelling_with_an_ins_removes_the_tilt_error():
    from ladar_core.sim.scene3d import builtin_scene_3d
    from ladar_core.sim.simulate import simulate_run_3d
    from ladar_core.vehicle import builtin_profile

    flight = builtin_profile("profile1").trajectory
    keep = flight.times <= 20.0
    part = flight.__class__(flight.times[keep], flight.positions[keep], flight.attitudes[keep])
    worst = {"tilted": [], "levelled": []}
    for seed in (3, 4, 5):
        run = simulate_run_3d(
            builtin_scene_3d("ant"), part, LD_OEM, noise_sigma=0.02, rng=np.random.default_rng(seed)
        )
        planar = run.truth.to_2d().poses
        truth = relative(planar[0], planar)
        for label, ins in (("tilted", None), ("levelled", part)):
            result = run_odometry(run.scans, HistogramMatcher(), ins=ins)
            error = result.poses - truth[result.indices]
            worst[label].append(float(np.hypot(error[:, 0], error[:, 1]).max()))
    # Measured: about 10 cm tilted and 5 cm levelled, averaged over the seeds (the rest is
    # matching and in-scan motion).
    assert np.mean(worst["levelled"]) < 0.06
    assert np.mean(worst["levelled"]) < 0.6 * np.mean(worst["tilted"])


class _Scripted:
    """A stand-in matcher: every scan moves 10 cm along x, except that the match into scan
    ``bad`` fails unless it is asked from the previous scan with no motion predicted; then it
    answers 5 cm (flagged degenerate if ``degenerate``). Records every prior it is asked with."""

    def __init__(self, times, bad, degenerate=False):
        self.times, self.bad, self.degenerate, self.asked = list(times), bad, degenerate, []

    def match(self, reference, current, prior):
        i, j = self.times.index(current.time), self.times.index(reference.time)
        self.asked.append((i, j, prior.pose.copy()))
        if i != self.bad:
            return MatchResult(pose=np.array([0.1 * (i - j), 0.0, 0.0]), usable=True, quality=1.0)
        if j == i - 1 and not np.any(prior.pose):
            return MatchResult(
                pose=np.array([0.05, 0.0, 0.0]),
                usable=True,
                quality=1.0,
                degenerate_x=self.degenerate,
            )
        return MatchResult.unusable(MatchFailure.NOT_CONVERGED, "scripted failure")


@pytest.mark.parametrize("degenerate", [False, True])
def test_a_failed_match_is_retried_from_the_previous_scan_with_no_motion_predicted(degenerate):
    scans = _run(duration=1.0, noise=0.0).scans[:8]
    matcher = _Scripted([s.time for s in scans], bad=5, degenerate=degenerate)
    result = run_odometry(scans, matcher, OdometryConfig(deskew_passes=0, keyframe_translation=1.0))
    asked_for_5 = [(j, pose) for i, j, pose in matcher.asked if i == 5]
    # From the keyframe (scan 0) with the prediction, from scan 4 with it, from scan 4 with none.
    assert [j for j, _ in asked_for_5] == [0, 4, 4]
    np.testing.assert_allclose(asked_for_5[0][1], [0.5, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(asked_for_5[1][1], [0.1, 0.0, 0.0], atol=1e-12)
    np.testing.assert_array_equal(asked_for_5[2][1], np.zeros(3))
    if degenerate:
        # Held at zero along its free axis, the rescue is refused: the prediction stands.
        assert not result.usable[5] and result.n_unusable == 1
        assert result.failures == collections.Counter({MatchFailure.NOT_CONVERGED: 1})
        np.testing.assert_allclose(result.poses[5], [0.5, 0.0, 0.0], atol=1e-12)
        assert not result.keyframe[4]
    else:
        assert result.usable.all()
        np.testing.assert_allclose(result.poses[5], [0.45, 0.0, 0.0], atol=1e-12)
        assert result.keyframe[4]  # the previous scan became the reference


def test_a_rescue_from_the_keyframe_itself_stores_it_once():
    scans = _run(duration=1.0, noise=0.0).scans[:8]
    matcher = _Scripted([s.time for s in scans], bad=5)
    # Every step renews the keyframe, so the previous scan is the keyframe when scan 5 fails
    # (before the fix it was stored twice, one more keyframe than there are scans).
    config = OdometryConfig(deskew_passes=0, keyframe_translation=0.04, revisit="never")
    result = run_odometry(scans, matcher, config)
    assert [j for i, j, _ in matcher.asked if i == 5] == [4, 4]  # the keyframe, then no motion
    assert result.usable.all() and result.keyframe.all() and not result.revisited.any()
    np.testing.assert_allclose(result.poses[5], [0.45, 0.0, 0.0], atol=1e-12)


def test_without_a_prediction_the_fallback_already_predicts_no_motion_and_is_not_repeated():
    scans = _run(duration=1.0, noise=0.0).scans[:8]
    matcher = _Scripted([s.time for s in scans], bad=5)
    config = OdometryConfig(deskew_passes=0, keyframe_translation=1.0, predict=False)
    result = run_odometry(scans, matcher, config)
    assert [j for i, j, _ in matcher.asked if i == 5] == [0, 4]
    assert result.usable[5] and result.keyframe[4]
    np.testing.assert_allclose(result.poses[5], [0.45, 0.0, 0.0], atol=1e-12)


class _Jumping:
    """A stand-in matcher: every scan moves 10 cm along x, but the match into scan 3 jumps to
    50 cm. Records the prior of every match."""

    def __init__(self, times):
        self.times, self.asked = list(times), {}

    def match(self, reference, current, prior):
        i = self.times.index(current.time)
        self.asked[i] = prior.pose.copy()
        return MatchResult(pose=np.array([0.5 if i == 3 else 0.1, 0.0, 0.0]), usable=True)


@pytest.mark.parametrize(("steps", "predicted"), [(1, 0.5), (2, 0.3), (3, 0.1)])
def test_the_prediction_is_the_median_of_the_last_steps(steps, predicted):
    scans = _run(duration=1.0, noise=0.0).scans[:8]
    matcher = _Jumping([s.time for s in scans])
    config = OdometryConfig(deskew_passes=0, keyframes=False, prediction_steps=steps)
    run_odometry(scans, matcher, config)
    # The jump into scan 3 is extrapolated into scan 4's search whole, halved, or not at all.
    np.testing.assert_allclose(matcher.asked[4], [predicted, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(matcher.asked[7], [0.1, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("steps", [0, 51, 2.0, True])
def test_config_rejects_prediction_steps_out_of_range(steps):
    with pytest.raises(ValueError, match="prediction_steps"):
        OdometryConfig(prediction_steps=steps)


class _Shuttle:
    """A stand-in matcher for a scanner that goes 1 m out along x and comes back in 10 cm steps:
    every match is right but 5 mm off to the left (so that the error adds up), except that a
    revisit, a match from one of the way out's keyframes before the turn (scans 0, 3 and 6) into
    a scan on the way back, is also ``revisit_error`` metres off along x. Records which scans
    were matched."""

    OUT = np.round(np.concatenate([np.arange(0.0, 1.05, 0.1), np.arange(0.9, -0.05, -0.1)]), 9)

    def __init__(self, times, revisit_error=0.0):
        self.times, self.revisit_error, self.asked = list(times), revisit_error, []

    def match(self, reference, current, prior):
        i, j = self.times.index(current.time), self.times.index(reference.time)
        self.asked.append((i, j))
        x = self.OUT[i] - self.OUT[j]
        if j < 9 and i > 10:
            pose = np.array([x + self.revisit_error, 0.005, 0.0])
            return MatchResult(pose=pose, usable=True, quality=1.0)
        return MatchResult(pose=np.array([x, 0.005, 0.0]), usable=True, quality=1.0)


def _shuttle(revisit="full-turn", revisit_error=0.0):
    scans = _run(duration=3.0, noise=0.0).scans[: _Shuttle.OUT.size]
    matcher = _Shuttle([s.time for s in scans], revisit_error)
    return run_odometry(scans, matcher, _shuttle_config(revisit)), matcher


def _shuttle_config(revisit):
    return OdometryConfig(
        deskew_passes=0,
        keyframe_translation=0.25,
        revisit=revisit,
        revisit_radius=0.35,
        revisit_loop_factor=2.0,
    )


def test_a_way_back_revisits_the_keyframes_of_the_way_out():
    held, _ = _shuttle(revisit="never")
    back, matcher = _shuttle()
    assert not held.revisited.any() and back.revisited.any()
    # Each keyframe taken adds 5 mm to the left; on the way back, the way out's keyframes are
    # taken up again and no new ones are made.
    assert held.keyframe.sum() == 7 and back.keyframe.sum() == 4
    assert held.poses[-1, 1] == pytest.approx(0.03) and back.poses[-1, 1] == pytest.approx(0.005)
    np.testing.assert_allclose(back.poses[:, 0], _Shuttle.OUT, atol=1e-12)
    assert any(j < 9 and i > 10 for i, j in matcher.asked)


def test_a_revisit_that_disagrees_with_the_odometry_is_not_used():
    held, _ = _shuttle(revisit="never")
    refused, matcher = _shuttle(revisit_error=0.3)
    assert any(j < 9 and i > 10 for i, j in matcher.asked)  # tried, and refused
    assert not refused.revisited.any()
    np.testing.assert_array_equal(refused.poses, held.poses)
    np.testing.assert_array_equal(refused.keyframe, held.keyframe)


def test_half_circle_scans_revisit_only_when_asked():
    scans = [
        dataclasses.replace(
            s, angles=s.angles[: s.angles.size // 2], ranges=s.ranges[: s.ranges.size // 2]
        )
        for s in _run(duration=3.0, noise=0.0).scans[: _Shuttle.OUT.size]
    ]
    assert not scans[0].is_full_turn
    for mode, expected in [("full-turn", False), ("always", True)]:
        matcher = _Shuttle([s.time for s in scans])
        assert run_odometry(scans, matcher, _shuttle_config(mode)).revisited.any() == expected


@pytest.mark.parametrize(
    "settings",
    [
        {"revisit": True},
        {"revisit": "sometimes"},
        {"revisit_radius": -1.0},
        {"revisit_correction": 0.0},
        {"revisit_loop_factor": -0.5},
    ],
)
def test_config_rejects_bad_revisit_settings(settings):
    with pytest.raises(ValueError, match="revisit"):
        OdometryConfig(**settings)


def test_for_matcher_gives_the_thesis_its_odometry_and_the_others_the_defaults():
    from ladar_core.matchers import MATCHERS
    from ladar_core.navigation.odometry import THESIS_SETTINGS

    thesis = OdometryConfig.for_matcher("thesis")
    assert thesis == OdometryConfig(keyframes=False, predict=False, deskew_passes=0)
    assert dict(THESIS_SETTINGS) == {"keyframes": False, "predict": False, "deskew_passes": 0}
    assert OdometryConfig.for_matcher(" Thesis ", rate=5.0) == dataclasses.replace(thesis, rate=5.0)
    for name in MATCHERS:
        if name != "thesis":
            assert OdometryConfig.for_matcher(name) == OdometryConfig(), name
    # Overrides win over the thesis's settings.
    assert OdometryConfig.for_matcher("thesis", keyframes=True).keyframes
    assert OdometryConfig.for_matcher("histogram", revisit="never").revisit == "never"


def test_for_matcher_refuses_an_unknown_matcher_or_setting():
    with pytest.raises(KeyError, match="known matchers"):
        OdometryConfig.for_matcher("magic")
    with pytest.raises(ValueError, match="no setting 'keyframe'"):
        OdometryConfig.for_matcher("thesis", keyframe=False)
