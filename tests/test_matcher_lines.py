"""The line-based matcher: exact without noise, accurate with it, degenerate in a hallway,
unusable with a reason on bad input; in odometry and on the command line."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from ladar_core.cli import main
from ladar_core.frames import compose, relative, wrap_angle
from ladar_core.io import read_tum
from ladar_core.matchers import MATCHERS, LineMatcher, MatchFailure, MotionPrior, make_matcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.scan import Scan
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run, simulate_scan
from ladar_core.sim.trajectory import builtin_trajectory

LD_OEM = get_sensor("ld-oem-1000")
EXACT = LD_OEM.replace(range_resolution=0.0)
ANT = builtin_scene("ant")


def errors(result, truth) -> np.ndarray:
    """|x|, |y| errors (m) and |heading| error (rad) of a match."""
    e = np.abs(np.asarray(result.pose) - truth)
    e[2] = abs(wrap_angle(result.pose[2] - truth[2]))
    return e


def l_room(rng):
    """A random L-shaped room and a pose inside it, away from the walls."""
    w, h = rng.uniform(4, 15, 2)
    nx, ny = rng.uniform(0.3, 0.6) * w, rng.uniform(0.3, 0.6) * h
    c = np.array([[0, 0], [w, 0], [w, h - ny], [w - nx, h - ny], [w - nx, h], [0, h]])
    room = Scene2D(segments=[[c[i], c[(i + 1) % 6]] for i in range(6)], name="L")
    while True:
        pose = np.array([*rng.uniform(0.8, [w - 0.8, h - 0.8]), rng.uniform(-math.pi, math.pi)])
        if not (pose[0] > w - nx - 0.8 and pose[1] > h - ny - 0.8):
            return room, pose


def ant_pose(rng, margin=0.6):
    """A random pose on the ant room's free floor."""
    while True:
        x, y = rng.uniform([margin, margin], [21.0 - margin, 15.0 - margin])
        if not (7.0 - margin < x < 14.0 + margin and y < 8.0 + margin):
            return np.array([x, y, rng.uniform(-math.pi, math.pi)])


def small_motion(rng, radius=0.2, turn_deg=5.0):
    r, d = radius * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
    return np.array(
        [r * math.cos(d), r * math.sin(d), math.radians(rng.uniform(-turn_deg, turn_deg))]
    )


def test_registered_by_name():
    assert "lines" in MATCHERS
    matcher = make_matcher("lines", range_sigma=0.01, max_translation=0.5)
    assert isinstance(matcher, LineMatcher)
    assert matcher.config.lines.range_sigma == 0.01
    assert matcher.config.max_translation == 0.5
    with pytest.raises(ValueError, match="no setting filter_setting"):
        make_matcher("lines", filter_setting=15)
    with pytest.raises(ValueError, match="max_translation"):
        make_matcher("lines", max_translation=-1.0)


def test_noise_free_random_rooms_give_the_motion_exactly():
    rng = np.random.default_rng(11)
    matcher = make_matcher("lines")
    for _ in range(20):
        room, start = l_room(rng)
        motion = small_motion(rng)
        end = compose(start, motion)
        a = simulate_scan(room, EXACT, start, noise_sigma=0.0)
        b = simulate_scan(room, EXACT, end, noise_sigma=0.0)
        result = matcher.match(a, b)
        assert result.usable, result.reason
        assert not result.degenerate
        np.testing.assert_allclose(errors(result, relative(start, end)), 0.0, atol=1e-8)
        assert result.quality > 0.9


def test_noisy_pairs_in_the_ant_room_are_accurate_and_their_covariance_is_honest():
    rng = np.random.default_rng(2011)
    matcher = make_matcher("lines")
    trans, rot, normalised = [], [], []
    for _ in range(30):
        start = ant_pose(rng)
        end = compose(start, small_motion(rng))
        truth = relative(start, end)
        result = matcher.match(
            simulate_scan(ANT, LD_OEM, start, noise_sigma=0.02, rng=rng),
            simulate_scan(ANT, LD_OEM, end, noise_sigma=0.02, rng=rng),
        )
        assert result.usable, result.reason
        e = errors(result, truth)
        trans.append(math.hypot(e[0], e[1]))
        rot.append(math.degrees(e[2]))
        normalised.append(e / np.sqrt(np.diag(result.covariance)))
    # Measured: median 1.6 mm and 0.009 deg, worst 5 mm and 0.03 deg.
    assert np.median(trans) < 0.004 and max(trans) < 0.015
    assert np.median(rot) < 0.025 and max(rot) < 0.1
    # The covariance propagated from the 2 cm noise: errors mostly within 3 sigma.
    assert np.mean(np.vstack(normalised) <= 3.0) > 0.9


def test_hallway_is_degenerate_along_its_length():
    rng = np.random.default_rng(5)
    hallway = builtin_scene("hallway")  # 100 m along x, 2.5 m wide
    matcher = make_matcher("lines")
    motion = np.array([0.15, 0.03, 0.02])
    for heading, along in ((0.0, "x"), (math.pi / 2, "y")):
        start = np.array([50.0, 1.2, heading])
        end = compose(start, motion)
        result = matcher.match(
            simulate_scan(hallway, LD_OEM, start, noise_sigma=0.02, rng=rng),
            simulate_scan(hallway, LD_OEM, end, noise_sigma=0.02, rng=rng),
        )
        assert result.usable, result.reason
        assert result.degenerate_x is (along == "x")
        assert result.degenerate_y is (along == "y")
        axis = 0 if along == "x" else 1
        assert np.isinf(result.covariance[axis, axis])
        assert np.isfinite(result.covariance[1 - axis, 1 - axis])
        e = errors(result, motion)
        # Across the hallway and in heading: accurate. Along it: held at the prior (zero).
        assert e[1 - axis] < 0.005 and math.degrees(e[2]) < 0.05
        assert result.pose[axis] == pytest.approx(0.0, abs=1e-4)


def test_180_degree_scans():
    rng = np.random.default_rng(6)
    lms = get_sensor("lms-200")
    matcher = make_matcher("lines")
    for _ in range(10):
        start = ant_pose(rng, margin=1.0)
        end = compose(start, small_motion(rng))
        result = matcher.match(
            simulate_scan(ANT, lms, start, noise_sigma=0.01, rng=rng),
            simulate_scan(ANT, lms, end, noise_sigma=0.01, rng=rng),
        )
        assert result.usable, result.reason
        assert not result.degenerate
        e = errors(result, relative(start, end))
        # Measured: at most 3 mm and 0.03 deg with 1 cm noise.
        assert math.hypot(e[0], e[1]) < 0.01 and math.degrees(e[2]) < 0.1


def test_the_prior_centres_the_search():
    rng = np.random.default_rng(7)
    start = np.array([4.0, 11.0, 0.2])
    motion = np.array([1.4, -0.6, math.radians(40.0)])  # far beyond the default windows
    end = compose(start, motion)
    a = simulate_scan(ANT, LD_OEM, start, noise_sigma=0.02, rng=rng)
    b = simulate_scan(ANT, LD_OEM, end, noise_sigma=0.02, rng=rng)
    matcher = make_matcher("lines")
    guided = matcher.match(a, b, MotionPrior(pose=motion + np.array([0.2, -0.1, 0.05])))
    assert guided.usable, guided.reason
    assert np.all(errors(guided, motion) < [0.01, 0.01, math.radians(0.1)])
    blind = matcher.match(a, b)
    assert not blind.usable or np.any(errors(blind, motion) > [0.1, 0.1, math.radians(1.0)])


def test_a_mounted_scanner_gives_the_vehicles_motion():
    rng = np.random.default_rng(8)
    mount = (0.3, -0.1, 0.5)
    start = np.array([4.0, 11.0, 0.2])
    motion = np.array([0.12, 0.05, math.radians(3.0)])
    end = compose(start, motion)
    a = simulate_scan(ANT, LD_OEM, start, noise_sigma=0.01, rng=rng, sensor_pose=mount)
    b = simulate_scan(ANT, LD_OEM, end, noise_sigma=0.01, rng=rng, sensor_pose=mount)
    result = make_matcher("lines").match(a, b)
    assert result.usable, result.reason
    assert np.all(errors(result, motion) < [0.005, 0.005, math.radians(0.05)])


@pytest.mark.parametrize(
    "case, reason, code",
    [
        ("all invalid", "valid returns", MatchFailure.TOO_FEW_POINTS),
        ("a handful of points", "valid returns", MatchFailure.TOO_FEW_POINTS),
        ("one wall", "1 lines", MatchFailure.TOO_FEW_LINES),
        ("clutter", "0 lines", MatchFailure.TOO_FEW_LINES),
        ("collinear clutter", "lines", MatchFailure.TOO_FEW_LINES),
        ("mostly nan and inf", "lines", MatchFailure.TOO_FEW_LINES),
        ("not a scan", "not a Scan", MatchFailure.NOT_A_SCAN),
    ],
)
def test_bad_input_gives_an_unusable_match_with_its_reason(case, reason, code):
    rng = np.random.default_rng(9)
    angles = LD_OEM.beam_angles()
    good = simulate_scan(ANT, LD_OEM, [4.0, 11.0, 0.2], noise_sigma=0.02, rng=rng)
    if case == "all invalid":
        bad = Scan(np.full(720, np.nan), angles)
    elif case == "a handful of points":
        bad = Scan(np.where(np.arange(720) < 6, 3.0, np.inf), angles)
    elif case == "one wall":
        wall = Scene2D(segments=[[[3, -20], [3, 20]]], name="wall")
        bad = simulate_scan(wall, LD_OEM, [0, 0, 0], noise_sigma=0.01, rng=rng)
    elif case == "clutter":
        bad = Scan(rng.uniform(1, 10, 720), angles)
    elif case == "collinear clutter":
        # Short bits of one line scattered by half a metre, in no order.
        wall = Scene2D(segments=[[[3, -20], [3, 20]]], name="wall")
        ranges = simulate_scan(wall, LD_OEM, [0, 0, 0], noise_sigma=0.0).ranges.copy()
        ranges[np.isfinite(ranges)] += rng.uniform(-0.5, 0.5, np.isfinite(ranges).sum())
        bad = Scan(ranges, angles)
    elif case == "mostly nan and inf":
        ranges = good.ranges.copy()
        ranges[rng.random(720) < 0.9] = np.nan
        ranges[rng.random(720) < 0.7] = np.inf
        bad = Scan(ranges, angles)
    else:
        bad = "not a scan"
    result = make_matcher("lines").match(bad, good)
    assert not result.usable
    assert reason in result.reason
    assert result.failure is code
    assert np.all(np.isnan(result.pose))


def test_scattered_invalid_returns_are_skipped():
    rng = np.random.default_rng(10)
    start = np.array([4.0, 11.0, 0.2])
    motion = np.array([0.1, -0.05, math.radians(2.0)])
    a = simulate_scan(ANT, LD_OEM, start, noise_sigma=0.02, rng=rng)
    b = simulate_scan(ANT, LD_OEM, compose(start, motion), noise_sigma=0.02, rng=rng)
    ranges = b.ranges.copy()
    ranges[rng.random(720) < 0.2] = np.nan
    ranges[rng.random(720) < 0.2] = -1.0
    ranges[rng.random(720) < 0.2] = np.inf
    result = make_matcher("lines").match(a, b.with_ranges(ranges))
    assert result.usable, result.reason
    assert np.all(errors(result, motion) < [0.01, 0.01, math.radians(0.1)])


def test_odometry_over_a_simulated_run():
    loop = builtin_trajectory("ant-loop")
    flight = loop.resample(loop.times[loop.times <= 20.0])
    run = simulate_run(
        ANT, flight, LD_OEM, noise_sigma=0.02, rng=np.random.default_rng(12), rate=5.0
    )
    result = run_odometry(run.scans, make_matcher("lines"), OdometryConfig())
    truth = relative(run.truth.poses[0], run.truth.poses)
    assert result.n_unusable == 0
    final = result.poses[-1] - truth[result.indices[-1]]
    assert math.hypot(final[0], final[1]) < 0.05
    assert abs(math.degrees(wrap_angle(final[2]))) < 0.5


def test_cli_odometry_with_lines(tmp_path):
    log, truth = tmp_path / "sim.clf", tmp_path / "truth.tum"
    status = main(
        [
            "simulate",
            "--scene",
            "ant",
            "--trajectory",
            "ant-loop",
            "--noise",
            "0.02",
            "--seed",
            "3",
            "--rate",
            "2",
            "-o",
            str(log),
            "--truth",
            str(truth),
        ]
    )
    assert status == 0
    out = tmp_path / "lines.tum"
    result = subprocess.run(
        [sys.executable, "-m", "ladar_core.cli", "odometry", log, "-o", out, "--method", "lines"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert "matched with lines" in result.stderr
    estimate, true = read_tum(out), read_tum(truth)
    assert len(estimate) == len(true)
    np.testing.assert_array_equal(estimate.poses_2d()[0], 0.0)
    true_rel = relative(true.poses_2d()[0], true.poses_2d())
    assert np.hypot(*(estimate.poses_2d()[-1, :2] - true_rel[-1, :2])) < 0.1
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "ladar_core.cli",
            "odometry",
            log,
            "-o",
            out,
            "--method",
            "lines",
            "--filter",
            "5",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2
    assert "no setting filter_setting" in bad.stderr and "Traceback" not in bad.stderr


def test_scans_of_different_scanners_match():
    """Lines do not care about beam geometry: a 360 deg scan against a 180 deg one."""
    start = np.array([3.0, 5.0, 0.2])
    end = np.array([3.05, 5.0, 0.2])
    wide = simulate_scan(ANT, EXACT, start, noise_sigma=0.0)
    lms = get_sensor("lms-200").replace(range_resolution=0.0)
    narrow = simulate_scan(ANT, lms, end, noise_sigma=0.0)
    result = make_matcher("lines").match(wide, narrow)
    assert result.usable, result.reason
    np.testing.assert_allclose(errors(result, relative(start, end)), 0.0, atol=1e-8)
