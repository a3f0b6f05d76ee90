"""Tests for ladar_core.sim.trajectory: interpolation, constructors and the built-in paths."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ladar_core.frames import wrap_angle
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.trajectory import (
    BUILTIN_TRAJECTORIES,
    Trajectory2D,
    Trajectory3D,
    builtin_trajectory,
    concatenate,
    stationary,
    trajectory_from_waypoints,
)


def angle_diff(a, b):
    return np.abs(wrap_angle(np.asarray(a) - np.asarray(b)))


# --- construction ------------------------------------------------------------------------------


def test_trajectory_stores_wrapped_headings_and_read_only_arrays():
    traj = Trajectory2D([0.0, 1.0], [[0, 0, 1.5 * math.pi], [1, 0, -4.0]])
    np.testing.assert_allclose(traj.poses[:, 2], [-0.5 * math.pi, 2 * math.pi - 4.0])
    assert len(traj) == 2
    with pytest.raises(ValueError, match="read-only"):
        traj.times[0] = 5.0


@pytest.mark.parametrize("times", [[0.0, 1.0, 1.0], [0.0, 2.0, 1.0]])
def test_non_increasing_times_raise(times):
    with pytest.raises(ValueError, match=r"must increase: t\[2\]"):
        Trajectory2D(times, np.zeros((3, 3)))


@pytest.mark.parametrize(
    ("times", "poses", "match"),
    [
        ([0.0, 1.0], np.zeros((3, 3)), "one pose per time stamp"),
        ([], np.zeros((0, 3)), "at least one"),
        ([0.0, math.nan], np.zeros((2, 3)), "finite time stamps"),
        ([0.0, 1.0], [[0, 0, 0], [0, math.inf, 0]], "finite poses"),
        ([0.0, 1.0], np.zeros((2, 2)), r"shape \(\.\.\., 3\)"),
    ],
)
def test_bad_trajectories_raise(times, poses, match):
    with pytest.raises(ValueError, match=match):
        Trajectory2D(times, poses)


def test_start_end_duration_path_length():
    traj = Trajectory2D([2.0, 3.0, 5.0], [[0, 0, 0], [3, 4, 0], [3, 0, 0]])
    assert traj.start == 2.0
    assert traj.end == 5.0
    assert traj.duration == 3.0
    assert traj.path_length == pytest.approx(9.0)


# --- interpolation -----------------------------------------------------------------------------


def test_interpolation_is_linear_in_position():
    traj = Trajectory2D([0.0, 2.0], [[0, 0, 0], [4, -2, 0]])
    np.testing.assert_allclose(traj.interpolate(0.5), [1.0, -0.5, 0.0])
    out = traj.interpolate([[0.0, 1.0], [1.5, 2.0]])
    assert out.shape == (2, 2, 3)
    np.testing.assert_allclose(out[1, 0], [3.0, -1.5, 0.0])


def test_interpolate_scalar_returns_one_pose():
    traj = Trajectory2D([0.0, 1.0], [[0, 0, 0], [1, 0, 0]])
    assert traj.interpolate(0.25).shape == (3,)


def test_heading_interpolation_across_the_wrap_takes_the_short_way():
    # From 3.0 rad to -3.0 rad the short turn is +0.283 rad through pi, not -6 rad through 0.
    traj = Trajectory2D([0.0, 1.0], [[0, 0, 3.0], [0, 0, -3.0]])
    short = 2 * math.pi - 6.0
    psi = traj.interpolate([0.25, 0.5, 0.75])[:, 2]
    expected = 3.0 + short * np.array([0.25, 0.5, 0.75])
    assert np.all(angle_diff(psi, expected) < 1e-12)
    assert np.all(np.abs(psi) > 3.0)  # never near heading 0
    assert np.all((psi >= -math.pi) & (psi <= math.pi))


def test_heading_interpolation_across_the_wrap_clockwise():
    traj = Trajectory2D([0.0, 1.0], [[0, 0, math.radians(-170)], [0, 0, math.radians(170)]])
    psi = traj.interpolate(0.25)[2]
    assert math.degrees(angle_diff(psi, math.radians(-175.0))) < 1e-9


def test_heading_interpolation_through_many_turns():
    # A vehicle turning 90 deg/s sampled every 0.5 s: the interpolated heading keeps turning.
    times = np.arange(0.0, 8.01, 0.5)
    traj = Trajectory2D(times, np.column_stack([0 * times, 0 * times, 0.5 * math.pi * times]))
    t = np.linspace(0.0, 8.0, 161)
    assert np.all(angle_diff(traj.interpolate(t)[:, 2], 0.5 * math.pi * t) < 1e-12)


@pytest.mark.parametrize("t", [-0.01, 1.01, [0.5, 2.0]])
def test_interpolate_outside_the_time_span_raises(t):
    traj = Trajectory2D([0.0, 1.0], [[0, 0, 0], [1, 0, 0]], name="short")
    with pytest.raises(ValueError, match="outside trajectory 'short'"):
        traj.interpolate(t)


@pytest.mark.parametrize("t", [[0.5, math.nan], math.nan, [math.inf]])
def test_interpolate_non_finite_times_raises(t):
    traj = Trajectory2D([0.0, 1.0], [[0, 0, 0], [1, 0, 0]], name="short")
    with pytest.raises(ValueError, match="Expected finite times to interpolate trajectory 'short'"):
        traj.interpolate(t)


def test_interpolate_at_the_ends_within_tolerance():
    traj = Trajectory2D([0.0, 1.0], [[0, 0, 0], [1, 0, 0]])
    np.testing.assert_allclose(traj.interpolate([0.0, 1.0 + 1e-10])[:, 0], [0.0, 1.0])


def test_single_pose_trajectory():
    traj = Trajectory2D([3.0], [[1.0, 2.0, 0.5]])
    assert traj.duration == 0.0
    assert traj.path_length == 0.0
    np.testing.assert_array_equal(traj.interpolate([3.0, 3.0]), [[1.0, 2.0, 0.5]] * 2)
    with pytest.raises(ValueError, match="outside"):
        traj.interpolate(3.5)


@given(st.floats(min_value=0.0, max_value=4.0))
def test_interpolate_stays_within_the_sample_bounds(t):
    traj = Trajectory2D([0.0, 1.0, 3.0, 4.0], [[0, 0, 0], [1, 1, 1], [3, -1, 2], [4, 0, 3]])
    p = traj.interpolate(t)
    # Piecewise-linear interpolation never leaves the range spanned by the samples.
    assert -1e-12 <= p[0] <= 4.0 + 1e-12
    assert -1.0 - 1e-12 <= p[1] <= 1.0 + 1e-12
    assert 0.0 - 1e-12 <= p[2] <= 3.0 + 1e-12


def test_resample():
    traj = Trajectory2D([0.0, 10.0], [[0, 0, 0], [10, 20, 1.0]], name="line")
    r = traj.resample([1.0, 2.0, 5.0])
    assert r.name == "line"
    np.testing.assert_allclose(r.poses, [[1, 2, 0.1], [2, 4, 0.2], [5, 10, 0.5]])
    with pytest.raises(ValueError, match="outside"):
        traj.resample([5.0, 11.0])


# --- constructors ------------------------------------------------------------------------------


def test_stationary():
    traj = stationary((1.0, 2.0, 0.3), 2.0, rate=10.0, name="still")
    assert traj.name == "still"
    assert traj.duration == pytest.approx(2.0)
    assert len(traj) == 21
    np.testing.assert_allclose(np.diff(traj.times), 0.1)
    np.testing.assert_allclose(traj.poses, np.tile([1.0, 2.0, 0.3], (21, 1)), atol=1e-15)
    assert traj.path_length == 0.0


@pytest.mark.parametrize("duration", [0.0, -1.0])
def test_stationary_needs_positive_duration(duration):
    with pytest.raises(ValueError, match="positive duration"):
        stationary((0, 0, 0), duration)


def test_waypoints_constant_speed_straight_line():
    traj = trajectory_from_waypoints([(0, 0), (3, 4)], speed=2.0, rate=50.0, corner_rounding=0)
    assert traj.duration == pytest.approx(2.5)
    assert traj.path_length == pytest.approx(5.0)
    np.testing.assert_allclose(traj.poses[-1, :2], [3.0, 4.0])
    steps = np.linalg.norm(np.diff(traj.poses[:, :2], axis=0), axis=1)
    np.testing.assert_allclose(steps / np.diff(traj.times), 2.0, rtol=1e-9)
    np.testing.assert_allclose(traj.poses[:, 2], math.atan2(4, 3))


def test_waypoints_fixed_heading():
    traj = trajectory_from_waypoints([(0, 0), (5, 0), (5, 5)], speed=1.0, heading=0.7)
    np.testing.assert_allclose(traj.poses[:, 2], 0.7, atol=1e-15)
    np.testing.assert_allclose(traj.poses[-1, :2], [5.0, 5.0], atol=0.005)


def test_waypoints_heading_follows_travel_and_unwraps():
    # Heading west then turning south: headings go pi -> -pi/2 through -pi, not through 0.
    traj = trajectory_from_waypoints([(10, 0), (0, 0), (0, -10)], speed=1.0, corner_rounding=3)
    psi = traj.poses[:, 2]
    assert angle_diff(psi[0], math.pi) < 1e-9
    assert angle_diff(psi[-1], -0.5 * math.pi) < 1e-9
    assert np.all(np.abs(psi) >= 0.5 * math.pi - 1e-9)
    velocity = np.diff(traj.poses[:, :2], axis=0)
    travel = np.arctan2(velocity[:, 1], velocity[:, 0])
    assert np.median(angle_diff(psi[1:], travel)) < 0.05


def test_corner_rounding_cuts_the_corner_but_keeps_ends():
    sharp = trajectory_from_waypoints([(0, 0), (10, 0), (10, 10)], speed=1.0, corner_rounding=0)
    round_ = trajectory_from_waypoints([(0, 0), (10, 0), (10, 10)], speed=1.0, corner_rounding=4)
    assert sharp.path_length == pytest.approx(20.0, abs=1e-6)
    assert round_.path_length < 19.0
    np.testing.assert_allclose(round_.poses[0, :2], [0, 0])
    # Within half a sample (0.5 / 100 Hz at 1 m/s) of the last waypoint.
    np.testing.assert_allclose(round_.poses[-1, :2], [10, 10], atol=0.005)
    # The corner (10, 0) itself is cut off.
    assert np.min(np.linalg.norm(round_.poses[:, :2] - [10, 0], axis=1)) > 1.0


@pytest.mark.parametrize("length", [2.4, 2.6])
def test_waypoints_end_at_the_last_waypoint_at_constant_speed(length):
    """The path goes *through* the waypoints at constant speed, so it ends at the last one.

    The sample times are ``arange(0, duration + 0.5 / rate, 1 / rate)``: when the duration is
    not a whole number of samples the path either stops short of the last waypoint (2.4 m at
    1 Hz ends at 2.0 m) or its last step is slower than ``speed`` (2.6 m at 1 Hz: a last step of
    0.6 m in 1 s). Package bug at the time of writing.
    """
    traj = trajectory_from_waypoints([(0, 0), (0, length)], speed=1.0, rate=1.0, corner_rounding=0)
    np.testing.assert_allclose(traj.poses[-1, :2], [0.0, length], atol=1e-9)
    speeds = np.linalg.norm(np.diff(traj.poses[:, :2], axis=0), axis=1) / np.diff(traj.times)
    np.testing.assert_allclose(speeds, 1.0, rtol=1e-9)


@pytest.mark.parametrize(
    ("waypoints", "speed", "match"),
    [
        ([(0, 0)], 1.0, r"shape \(K >= 2, 2\)"),
        ([(0, 0, 0), (1, 1, 1)], 1.0, r"shape \(K >= 2, 2\)"),
        ([(0, 0), (math.nan, 1)], 1.0, "finite waypoints"),
        ([(0, 0), (1, 1)], 0.0, "positive speed"),
        ([(0, 0), (1, 1)], -1.0, "positive speed"),
        ([(2, 2), (2, 2), (2, 2)], 1.0, "not all at one place"),
    ],
)
def test_waypoint_errors(waypoints, speed, match):
    with pytest.raises(ValueError, match=match):
        trajectory_from_waypoints(waypoints, speed)


# --- built-ins ---------------------------------------------------------------------------------


def test_builtin_trajectory_lookup():
    assert set(BUILTIN_TRAJECTORIES) == {"ant-loop", "ant-hover", "hallway-walk", "room100-point"}
    assert builtin_trajectory(" Ant-Loop ").name == "ant-loop"
    with pytest.raises(KeyError, match="ant-loop, ant-hover"):
        builtin_trajectory("figure-eight")


def test_ant_loop_stays_clear_of_the_walls():
    traj = builtin_trajectory("ant-loop")
    scene = builtin_scene("ant")
    assert scene.distance_to_walls(traj.poses[:, :2]).min() >= 1.0
    # Inside the room (not in the hallway): x in (0, 21), y in (0, 15), outside the office.
    x, y = traj.poses[:, 0], traj.poses[:, 1]
    assert np.all((x > 0) & (x < 21) & (y > 0) & (y < 15))
    assert not np.any((x > 7) & (x < 14) & (y < 8))


def test_ant_loop_returns_near_its_start_at_1_m_per_s():
    traj = builtin_trajectory("ant-loop")
    assert np.linalg.norm(traj.poses[-1, :2] - traj.poses[0, :2]) <= 3.0
    assert traj.duration == pytest.approx(traj.path_length / 1.0, abs=0.05)
    speeds = np.linalg.norm(np.diff(traj.poses[:, :2], axis=0), axis=1) / np.diff(traj.times)
    assert np.median(speeds) == pytest.approx(1.0, abs=1e-6)
    assert speeds.max() <= 1.0 + 1e-9


def test_ant_loop_heads_along_travel():
    traj = builtin_trajectory("ant-loop")
    velocity = np.diff(traj.poses[:, :2], axis=0)
    moving = np.linalg.norm(velocity, axis=1) > 1e-6
    travel = np.arctan2(velocity[:, 1], velocity[:, 0])
    err = angle_diff(traj.poses[1:, 2][moving], travel[moving])
    assert np.median(err) < math.radians(1.0)
    assert np.percentile(err, 95) < math.radians(4.0)
    assert err.max() < math.radians(12.0)  # lags a little in the tight U-turn


def test_ant_loop_length_is_the_documented_56_m():
    """trajectory.py documents ``ant-loop`` as 56.1 m in 56.1 s once the corners are rounded."""
    traj = builtin_trajectory("ant-loop")
    assert traj.path_length == pytest.approx(56.1, abs=0.05)
    assert traj.duration == pytest.approx(56.1, abs=0.05)


def test_ant_hover():
    traj = builtin_trajectory("ant-hover")
    assert traj.duration == pytest.approx(10.0)
    np.testing.assert_allclose(traj.poses, np.tile([3.5, 6.0, math.radians(30)], (len(traj), 1)))


def test_hallway_walk():
    traj = builtin_trajectory("hallway-walk")
    assert traj.duration == pytest.approx(60.0)
    np.testing.assert_allclose(traj.poses[0], [10.0, 1.25, 0.0])
    np.testing.assert_allclose(traj.poses[-1], [70.0, 1.25, 0.0], atol=1e-9)
    np.testing.assert_allclose(traj.interpolate(30.0), [40.0, 1.25, 0.0])
    assert builtin_scene("hallway").distance_to_walls(traj.poses[:, :2]).min() == pytest.approx(
        1.25
    )


def test_room100_point():
    traj = builtin_trajectory("room100-point")
    assert traj.duration == pytest.approx(1.0)
    np.testing.assert_allclose(traj.interpolate(0.5), [10.0, 10.0, math.radians(-45)])


# --- concatenation -----------------------------------------------------------------------------


def test_concatenate_joins_directly_where_segments_meet():
    a = trajectory_from_waypoints([(0, 0), (2, 0)], speed=1.0, corner_rounding=0, name="a")
    b = trajectory_from_waypoints([(2, 0), (4, 0)], speed=1.0, corner_rounding=0, name="b")
    both = concatenate([a, b], transit=0.0)
    assert both.name == "a+b" and both.duration == pytest.approx(4.0)
    np.testing.assert_allclose(both.interpolate(3.0), [3.0, 0.0, 0.0], atol=1e-9)
    assert len(both) == len(a) + len(b) - 1


def test_concatenate_flies_a_min_jerk_transit_between_segments_apart():
    a = stationary((0.0, 0.0, 0.0), 1.0, name="a")
    b = stationary((4.0, 0.0, math.pi / 2), 1.0, name="b")
    both = concatenate([a, b], transit=10.0)
    assert both.duration == pytest.approx(12.0)
    np.testing.assert_allclose(both.interpolate(6.0), [2.0, 0.0, math.pi / 4], atol=1e-9)
    np.testing.assert_allclose(both.interpolate(11.5), [4.0, 0.0, math.pi / 2], atol=1e-9)
    speed = np.diff(both.poses[:, 0]) / np.diff(both.times)
    assert speed.max() == pytest.approx(1.875 * 4.0 / 10.0, rel=1e-3)  # min-jerk peak
    with pytest.raises(ValueError, match=r"starts 4.000 m and 90.0 deg from where 'a' ends"):
        concatenate([a, b], transit=0.0)
    with pytest.raises(ValueError, match="of one kind"):
        concatenate([a, Trajectory3D([0.0, 1.0], np.zeros((2, 3)), np.zeros((2, 3)))])
    with pytest.raises(ValueError, match="at least one"):
        concatenate([])
