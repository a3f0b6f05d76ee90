"""Tests for ladar_core.sim.simulate: range errors, scan timing, single scans and whole runs."""

import math

import numpy as np
import pytest

from ladar_core.scan import Scan, ScanSequence
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import (
    SimulatedRun,
    apply_range_errors,
    scan_times,
    simulate_run,
    simulate_scan,
)
from ladar_core.sim.trajectory import Trajectory2D, builtin_trajectory, stationary

LD = get_sensor("ld-oem-1000")
LD_EXACT = LD.replace(range_resolution=0.0)  # no quantization: exact geometry
RES = 0.0039


def room_with_pole():
    """A closed 20 m x 20 m room with a pole: every beam from inside returns."""
    c = [[0, 0], [20, 0], [20, 20], [0, 20]]
    return Scene2D(
        segments=[[c[i], c[(i + 1) % 4]] for i in range(4)],
        circles=[[14.0, 6.0, 1.5]],
        name="box",
    )


def world_points(scan: Scan, vehicle_poses, mount=None):
    """Beam end points in the navigation frame, NaN for invalid beams.

    ``vehicle_poses`` is one pose (3,) or one per beam (n, 3); the sensor's pose is
    ``vehicle o mount`` (written out here rather than with ladar_core.frames).
    """
    v = np.broadcast_to(np.asarray(vehicle_poses, dtype=float), (len(scan), 3))
    m = scan.sensor_pose if mount is None else np.asarray(mount, dtype=float)
    c, s = np.cos(v[:, 2]), np.sin(v[:, 2])
    ox = v[:, 0] + c * m[0] - s * m[1]
    oy = v[:, 1] + s * m[0] + c * m[1]
    heading = v[:, 2] + m[2]
    p = scan.points(valid_only=False)
    ch, sh = np.cos(heading), np.sin(heading)
    return np.column_stack([ox + ch * p[:, 0] - sh * p[:, 1], oy + sh * p[:, 0] + ch * p[:, 1]])


def residuals(scene, scan, vehicle_poses, mount=None):
    pts = world_points(scan, vehicle_poses, mount)
    return scene.distance_to_walls(pts[scan.valid])


# --- apply_range_errors: noise -----------------------------------------------------------------


def test_noise_statistics():
    sigma, true_range, n = 0.038, 10.0, 100_000
    r = apply_range_errors(
        np.full(n, true_range),
        LD_EXACT,
        noise_sigma=sigma,
        rng=np.random.default_rng(2011),
    )
    assert np.all(np.isfinite(r))
    err = r - true_range
    assert abs(err.std() / sigma - 1.0) < 0.02
    assert abs(err.mean()) < 4 * sigma / math.sqrt(n)
    # Gaussian: about 68.3 % of the draws within one sigma (binomial SD 0.15 %).
    assert np.mean(np.abs(err) < sigma) == pytest.approx(0.6827, abs=0.006)


def test_noise_is_reproducible_with_a_seed():
    ranges = np.linspace(1.0, 50.0, 1000)
    a = apply_range_errors(ranges, LD, noise_sigma=0.025, rng=np.random.default_rng(7))
    b = apply_range_errors(ranges, LD, noise_sigma=0.025, rng=np.random.default_rng(7))
    c = apply_range_errors(ranges, LD, noise_sigma=0.025, rng=np.random.default_rng(8))
    np.testing.assert_array_equal(a, b)
    assert np.count_nonzero(a != c) > 900


def test_noise_leaves_no_returns_alone_and_input_unchanged():
    ranges = np.array([5.0, math.inf, 7.0, math.inf])
    out = apply_range_errors(ranges, LD_EXACT, noise_sigma=0.05, rng=np.random.default_rng(1))
    assert np.isinf(out[1]) and np.isinf(out[3])
    assert np.all(np.isfinite(out[[0, 2]]))
    assert np.all(out[[0, 2]] != ranges[[0, 2]])
    np.testing.assert_array_equal(ranges, [5.0, math.inf, 7.0, math.inf])


def test_no_noise_and_no_resolution_is_the_identity_within_limits():
    ranges = np.array([[0.5, 3.0], [99.999, math.inf]])
    out = apply_range_errors(ranges, LD_EXACT, noise_sigma=0.0)
    assert out.shape == (2, 2)
    np.testing.assert_array_equal(out, ranges)


# --- apply_range_errors: resolution, limits, dropouts ------------------------------------------


def test_resolution_rounding_without_noise():
    true = np.random.default_rng(3).uniform(0.6, 99.0, 100_000)
    out = apply_range_errors(true, LD, noise_sigma=0.0)
    assert np.all(np.isfinite(out))
    k = np.round(out / RES)
    np.testing.assert_array_less(np.abs(out - k * RES), 1e-12 * out)
    assert np.max(np.abs(out - true)) <= RES / 2 + 1e-12
    # The rounding really happens: reported ranges differ from the true ones.
    assert np.mean(np.abs(out - true)) == pytest.approx(RES / 4, rel=0.02)


def test_resolution_rounding_after_noise():
    true = np.full(1000, 12.3456)
    out = apply_range_errors(true, LD, noise_sigma=0.025, rng=np.random.default_rng(4))
    k = np.round(out / RES)
    np.testing.assert_array_less(np.abs(out - k * RES), 1e-12 * out)
    assert np.unique(out).size > 10


@pytest.mark.parametrize(
    ("true", "expected"),
    [
        (150.0, math.inf),  # beyond max range (100 m)
        (100.5, math.inf),
        (0.3, math.inf),  # below min range (0.5 m)
        (0.0, math.inf),
        (math.inf, math.inf),
        (0.6, round(0.6 / RES) * RES),
        (99.0, round(99.0 / RES) * RES),
    ],
)
def test_range_limits(true, expected):
    out = apply_range_errors([true], LD, noise_sigma=0.0)
    if math.isinf(expected):
        assert math.isinf(out[0])
    else:
        assert out[0] == pytest.approx(expected, abs=1e-12)


def test_range_limits_of_a_short_range_sensor():
    urg = get_sensor("urg-04lx")  # 0.02 m to 4 m
    out = apply_range_errors([0.01, 0.5, 3.9994, 4.2], urg, noise_sigma=0.0)
    assert np.isinf(out[0])
    assert out[1] == pytest.approx(0.5)
    assert out[2] == pytest.approx(3.999)
    assert np.isinf(out[3])


def test_dropout_rate():
    n = 100_000
    out = apply_range_errors(
        np.full(n, 10.0), LD, noise_sigma=0.0, dropout=0.3, rng=np.random.default_rng(5)
    )
    dropped = np.mean(np.isinf(out))
    assert dropped == pytest.approx(0.3, abs=0.01)
    assert np.all(out[np.isfinite(out)] == pytest.approx(round(10.0 / RES) * RES))


def test_dropout_is_reproducible():
    ranges = np.full(2000, 10.0)
    a = apply_range_errors(ranges, LD, noise_sigma=0.0, dropout=0.3, rng=np.random.default_rng(9))
    b = apply_range_errors(ranges, LD, noise_sigma=0.0, dropout=0.3, rng=np.random.default_rng(9))
    c = apply_range_errors(ranges, LD, noise_sigma=0.0, dropout=0.3, rng=np.random.default_rng(10))
    np.testing.assert_array_equal(np.isinf(a), np.isinf(b))
    assert np.any(np.isinf(a) != np.isinf(c))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"noise_sigma": 0.01}, "seeded generator"),
        ({"noise_sigma": 0.0, "dropout": 0.1}, "seeded generator"),
        ({"noise_sigma": 0.01, "rng": np.random.RandomState(0)}, "seeded generator"),
        ({"noise_sigma": 0.01, "rng": 42}, "seeded generator"),
        ({"noise_sigma": -0.01}, "noise_sigma >= 0"),
        ({"noise_sigma": math.nan}, "noise_sigma >= 0"),
        ({"noise_sigma": math.inf}, "noise_sigma >= 0"),
        ({"noise_sigma": 0.0, "dropout": 1.0}, r"dropout probability in \[0, 1\)"),
        ({"noise_sigma": 0.0, "dropout": -0.1}, "dropout probability"),
    ],
)
def test_apply_range_errors_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        apply_range_errors([1.0, 2.0], LD, **kwargs)


# --- scan_times --------------------------------------------------------------------------------


def test_scan_times_at_the_sensor_rate():
    traj = stationary((0, 0, 0), 2.0)
    t = scan_times(traj, LD, 10.0)
    np.testing.assert_allclose(np.diff(t), 0.1, atol=1e-12)
    assert t[0] == 0.0
    last = LD.beam_time_offsets()[-1]
    assert np.all(t + last <= traj.end + 1e-9)  # every scan fits
    assert t[-1] + LD.scan_period + last > traj.end  # and no further scan would
    assert t.size == 20
    np.testing.assert_array_equal(scan_times(traj, LD), t)  # default: every revolution


def test_scan_times_at_half_the_rate():
    traj = stationary((0, 0, 0), 2.0)
    t = scan_times(traj, LD, 5.0)
    np.testing.assert_allclose(np.diff(t), 0.2, atol=1e-12)
    assert t.size == 10


def test_scan_times_at_a_rate_that_does_not_divide_the_scan_rate():
    t = scan_times(stationary((0, 0, 0), 2.0), LD, 3.0)
    # Revolutions nearest 0, 1/3, 2/3, 1, 4/3, 5/3 s.
    np.testing.assert_allclose(t, [0.0, 0.3, 0.7, 1.0, 1.3, 1.7], atol=1e-12)


def test_scan_times_follow_the_trajectory_start():
    traj = Trajectory2D([5.0, 6.0], [[0, 0, 0], [1, 0, 0]])
    t = scan_times(traj, LD)
    np.testing.assert_allclose(t, 5.0 + 0.1 * np.arange(10), atol=1e-12)


def test_scan_times_other_sensor():
    lms100 = get_sensor("lms-100")  # 50 Hz, 270 deg: a scan lasts 0.015 s of a 0.02 s period
    traj = stationary((0, 0, 0), 1.0)
    t = scan_times(traj, lms100)
    assert t.size == 50
    np.testing.assert_allclose(np.diff(t), 0.02, atol=1e-12)
    assert t[-1] + lms100.beam_time_offsets()[-1] <= 1.0 + 1e-9


@pytest.mark.parametrize("rate", [20.0, 10.5, 0.0, -5.0, math.nan, math.inf])
def test_scan_times_bad_rate_raises(rate):
    with pytest.raises(ValueError, match=r"output rate in \(0, 10\] Hz for ld-oem-1000"):
        scan_times(stationary((0, 0, 0), 2.0), LD, rate)


def test_scan_times_trajectory_shorter_than_a_scan_raises():
    traj = Trajectory2D([0.0, 0.05], [[0, 0, 0], [0, 0, 0]], name="blip")
    with pytest.raises(ValueError, match=r"'blip'.*shorter than one scan"):
        scan_times(traj, LD)


# --- simulate_scan -----------------------------------------------------------------------------


def test_simulate_scan_room100_fig_3_2():
    scene = builtin_scene("room100")
    scan = simulate_scan(scene, LD_EXACT, (10.0, 10.0, math.radians(-45.0)), noise_sigma=0.0)
    assert len(scan) == 720
    # Sensor angle = world angle + 45 deg; beam i is at i / 2 deg.
    assert scan.ranges[450] == pytest.approx(10.0, abs=1e-9)  # world 180 deg: west wall
    assert scan.ranges[270] == pytest.approx(90.0, abs=1e-9)  # world 90 deg: north wall
    assert scan.ranges[180] == pytest.approx(40 * math.sqrt(2) - 10, abs=1e-9)  # the circle
    assert scan.ranges[360] == pytest.approx(10 * math.sqrt(2), abs=1e-9)  # world 135 deg
    assert np.isinf(scan.ranges[0])  # world -45 deg: open side
    # World 225 deg passes exactly through the west wall's end point (0, 0): it hits.
    assert scan.ranges[540] == pytest.approx(10 * math.sqrt(2), abs=1e-9)
    assert np.isinf(scan.ranges[541])  # just south of it: open


def test_simulate_scan_beam_135_hits_the_west_wall():
    scene = builtin_scene("room100")
    scan = simulate_scan(scene, LD_EXACT, (10.0, 10.0, 0.0), noise_sigma=0.0)
    assert scan.ranges[270] == pytest.approx(10 * math.sqrt(2), abs=1e-9)  # 135 deg -> (0, 20)
    assert np.isinf(scan.ranges[540])  # 270 deg: open south side
    assert np.isinf(scan.ranges[0])  # 0 deg: open east side


def test_simulate_scan_metadata():
    scan = simulate_scan(
        builtin_scene("hallway"), LD, (50.0, 1.25, 0.0), time=3.5, rng=np.random.default_rng(0)
    )
    assert scan.time == 3.5
    assert scan.max_range == 100.0
    assert scan.min_range == 0.5
    assert scan.scan_period == pytest.approx(0.1)
    np.testing.assert_array_equal(scan.angles, LD.beam_angles())
    np.testing.assert_array_equal(scan.sensor_pose, [0.0, 0.0, 0.0])


def test_simulate_scan_yaw_offset_equals_turning_the_vehicle():
    scene = builtin_scene("ant")
    a = simulate_scan(scene, LD_EXACT, (4.0, 5.0, 0.2), noise_sigma=0.0, sensor_pose=(0, 0, 0.5))
    b = simulate_scan(scene, LD_EXACT, (4.0, 5.0, 0.7), noise_sigma=0.0)
    np.testing.assert_allclose(a.ranges, b.ranges, atol=1e-12)
    np.testing.assert_array_equal(a.sensor_pose, [0.0, 0.0, 0.5])


def test_simulate_scan_lever_arm_is_in_the_vehicle_frame():
    scene = builtin_scene("ant")
    # Heading north, a lever arm 1 m forward and 2 m left puts the scanner 2 m west, 1 m north.
    a = simulate_scan(
        scene, LD_EXACT, (5.0, 5.0, math.pi / 2), noise_sigma=0.0, sensor_pose=(1.0, 2.0, 0.0)
    )
    b = simulate_scan(scene, LD_EXACT, (3.0, 6.0, math.pi / 2), noise_sigma=0.0)
    np.testing.assert_allclose(a.ranges, b.ranges, atol=1e-9)


def test_simulate_scan_min_and_max_range():
    hallway = builtin_scene("hallway")
    near_wall = simulate_scan(hallway, LD_EXACT, (50.0, 0.3, 0.0), noise_sigma=0.0)
    assert np.isinf(near_wall.ranges[540])  # 0.3 m to the south wall < 0.5 m
    assert near_wall.ranges[180] == pytest.approx(2.2, abs=1e-9)  # 2.2 m to the north wall
    lms100 = get_sensor("lms-100").replace(range_resolution=0.0)  # 18 m, beams -135..135 deg
    scan = simulate_scan(hallway, lms100, (10.0, 1.25, 0.0), noise_sigma=0.0)
    assert np.isinf(scan.ranges[270])  # straight ahead: 90 m > 18 m
    assert scan.ranges[90] == pytest.approx(1.25, abs=1e-9)  # -90 deg: the south wall


def test_simulate_scan_needs_rng_for_default_noise():
    with pytest.raises(ValueError, match="seeded generator"):
        simulate_scan(builtin_scene("hallway"), LD, (50.0, 1.25, 0.0))


def test_simulate_scan_rejects_a_stack_of_poses():
    with pytest.raises(ValueError, match="one pose"):
        simulate_scan(builtin_scene("hallway"), LD_EXACT, np.zeros((2, 3)), noise_sigma=0.0)


def test_simulate_scan_seeded_noise():
    scene, pose = builtin_scene("ant"), (3.0, 4.0, 0.0)
    a = simulate_scan(scene, LD, pose, rng=np.random.default_rng(21))
    b = simulate_scan(scene, LD, pose, rng=np.random.default_rng(21))
    c = simulate_scan(scene, LD, pose, rng=np.random.default_rng(22))
    np.testing.assert_array_equal(a.ranges, b.ranges)
    assert np.count_nonzero(a.ranges != c.ranges) > 600


# --- simulate_run ------------------------------------------------------------------------------


def test_simulate_run_structure():
    traj = builtin_trajectory("ant-loop").resample(np.arange(0.0, 3.0 + 1e-9, 0.01))
    run = simulate_run(builtin_scene("ant"), traj, LD, rng=np.random.default_rng(0))
    assert isinstance(run, SimulatedRun)
    assert isinstance(run.scans, ScanSequence)
    times = scan_times(traj, LD)
    assert len(run.scans) == times.size == 30
    np.testing.assert_allclose(run.scans.times, times)
    np.testing.assert_allclose(run.truth.times, times)
    np.testing.assert_allclose(run.truth.poses, traj.interpolate(times), atol=1e-12)
    assert run.truth.name == traj.name
    assert run.scans.has_common_geometry
    assert run.scans.ranges_matrix().shape == (30, 720)
    assert all(s.scan_period == pytest.approx(0.1) for s in run.scans)
    # Inside the closed room every beam returns.
    assert all(s.n_valid == 720 for s in run.scans)


def test_simulate_run_rate():
    traj = stationary((3.0, 4.0, 0.0), 2.0)
    run = simulate_run(builtin_scene("ant"), traj, LD, rate=5.0, noise_sigma=0.0)
    np.testing.assert_allclose(np.diff(run.scans.times), 0.2, atol=1e-12)
    with pytest.raises(ValueError, match="output rate"):
        simulate_run(builtin_scene("ant"), traj, LD, rate=11.0, noise_sigma=0.0)


def test_simulate_run_default_noise_is_the_sensor_sigma():
    scene, traj = builtin_scene("ant"), stationary((3.0, 4.0, 0.3), 3.0)
    clean = simulate_run(scene, traj, LD_EXACT, noise_sigma=0.0)
    noisy = simulate_run(scene, traj, LD_EXACT, rng=np.random.default_rng(1))
    err = noisy.scans.ranges_matrix() - clean.scans.ranges_matrix()
    assert err.size == 30 * 720
    assert err.std() == pytest.approx(LD.range_sigma, rel=0.03)
    assert abs(err.mean()) < 4 * LD.range_sigma / math.sqrt(err.size)


def test_simulate_run_needs_rng_for_noise_or_dropout():
    scene, traj = builtin_scene("ant"), stationary((3.0, 4.0, 0.0), 1.0)
    with pytest.raises(ValueError, match="seeded generator"):
        simulate_run(scene, traj, LD)
    with pytest.raises(ValueError, match="seeded generator"):
        simulate_run(scene, traj, LD, noise_sigma=0.0, dropout=0.1)


def test_simulate_run_is_reproducible():
    scene, traj = builtin_scene("ant"), stationary((3.0, 4.0, 0.0), 1.0)

    def ranges(seed):
        run = simulate_run(scene, traj, LD, dropout=0.05, rng=np.random.default_rng(seed))
        return run.scans.ranges_matrix()

    a, b, c = ranges(100), ranges(100), ranges(101)
    np.testing.assert_array_equal(a, b)
    assert np.count_nonzero(a != c) > a.size // 2
    assert np.mean(np.isinf(a)) == pytest.approx(0.05, abs=0.01)


def test_simulate_run_quantizes_to_the_ld_oem_resolution():
    scene = room_with_pole()
    traj = Trajectory2D([0.0, 1.0], [[5.0, 5.0, 0.0], [7.0, 5.0, 0.5]])
    run = simulate_run(scene, traj, LD, noise_sigma=0.0)
    r = run.scans.ranges_matrix()
    assert np.all(np.isfinite(r))
    np.testing.assert_array_less(np.abs(r - np.round(r / RES) * RES), 1e-12 * r)
    for scan in run.scans:
        res = residuals(scene, scan, traj.interpolate(scan.beam_times))
        assert res.max() <= RES / 2 + 1e-9


# --- in-scan motion ----------------------------------------------------------------------------

TIMES = np.arange(0.0, 1.1 + 1e-9, 0.01)


def translating():
    """2 m/s straight at heading 30 deg."""
    psi = math.radians(30.0)
    poses = np.column_stack(
        [5 + 2 * TIMES * math.cos(psi), 5 + 2 * TIMES * math.sin(psi), np.full(TIMES.size, psi)]
    )
    return Trajectory2D(TIMES, poses, name="translating")


def rotating():
    """Standing at (8, 9), turning 90 deg/s (9 deg during one scan)."""
    poses = np.column_stack(
        [np.full(TIMES.size, 8.0), np.full(TIMES.size, 9.0), 0.5 * np.pi * TIMES]
    )
    return Trajectory2D(TIMES, poses, name="rotating")


def translating_and_rotating():
    poses = np.column_stack([5 + 2 * TIMES, np.full(TIMES.size, 12.0), -0.5 * np.pi * TIMES])
    return Trajectory2D(TIMES, poses, name="both")


@pytest.mark.parametrize("make", [translating, rotating, translating_and_rotating])
def test_in_scan_motion_each_beam_uses_its_own_pose(make):
    scene, traj = room_with_pole(), make()
    run = simulate_run(scene, traj, LD_EXACT, noise_sigma=0.0)
    assert len(run.scans) == 11
    worst_frozen = 0.0
    for scan, first_pose in zip(run.scans, run.truth.poses, strict=True):
        assert scan.n_valid == 720
        np.testing.assert_allclose(scan.beam_times, scan.time + LD.beam_time_offsets())
        per_beam = traj.interpolate(scan.beam_times)
        assert residuals(scene, scan, per_beam).max() < 1e-9
        worst_frozen = max(worst_frozen, residuals(scene, scan, first_pose).max())
    # Placing every beam at the first beam's pose would be wrong by centimetres to metres.
    assert worst_frozen > 0.05


@pytest.mark.parametrize("make", [translating, rotating])
def test_without_in_scan_motion_every_beam_uses_the_first_pose(make):
    scene, traj = room_with_pole(), make()
    run = simulate_run(scene, traj, LD_EXACT, noise_sigma=0.0, in_scan_motion=False)
    np.testing.assert_allclose(run.truth.poses, traj.interpolate(run.scans.times), atol=1e-12)
    worst_moving = 0.0
    for scan, first_pose in zip(run.scans, run.truth.poses, strict=True):
        assert scan.scan_period == 0.0
        np.testing.assert_array_equal(scan.beam_times, scan.time)
        assert scan.n_valid == 720
        assert residuals(scene, scan, first_pose).max() < 1e-9
        moving = traj.interpolate(scan.time + LD.beam_time_offsets())
        worst_moving = max(worst_moving, residuals(scene, scan, moving).max())
    assert worst_moving > 0.05


def test_in_scan_motion_changes_the_ranges():
    scene, traj = room_with_pole(), rotating()
    moving = simulate_run(scene, traj, LD_EXACT, noise_sigma=0.0).scans.ranges_matrix()
    frozen = simulate_run(scene, traj, LD_EXACT, noise_sigma=0.0, in_scan_motion=False)
    diff = np.abs(moving - frozen.scans.ranges_matrix())
    assert np.all(diff[:, 0] < 1e-12)  # the first beam is cast from the same pose
    assert diff.max() > 0.1


MOUNT = (0.3, -0.1, math.radians(20.0))


@pytest.mark.parametrize("make", [translating, rotating, translating_and_rotating])
def test_mounted_scanner_points_land_on_the_walls(make):
    scene, traj = room_with_pole(), make()
    run = simulate_run(scene, traj, LD_EXACT, noise_sigma=0.0, sensor_pose=MOUNT)
    np.testing.assert_allclose(run.truth.poses, traj.interpolate(run.scans.times), atol=1e-12)
    worst_unmounted = 0.0
    for scan in run.scans:
        np.testing.assert_allclose(scan.sensor_pose, MOUNT)
        assert scan.n_valid == 720
        per_beam = traj.interpolate(scan.beam_times)
        assert residuals(scene, scan, per_beam).max() < 1e-9  # vehicle o sensor_pose
        worst_unmounted = max(
            worst_unmounted, residuals(scene, scan, per_beam, mount=(0, 0, 0)).max()
        )
    # Ignoring the lever arm and yaw offset misplaces points by far more than the tolerance.
    assert worst_unmounted > 0.05


def test_mounted_scanner_frozen_motion():
    scene, traj = room_with_pole(), translating_and_rotating()
    run = simulate_run(
        scene, traj, LD_EXACT, noise_sigma=0.0, sensor_pose=MOUNT, in_scan_motion=False
    )
    for scan, first_pose in zip(run.scans, run.truth.poses, strict=True):
        assert residuals(scene, scan, first_pose).max() < 1e-9
