"""3D ray casting, the 3D simulator and attitude compensation.

Analytic cases (floor, ceiling, walls at a tilt: eq 3.7; parallel rays; boundaries), then the
three equalities that tie 3D to 2D: a level 3D scan of an extruded layout is its 2D scan, a
level 3D run is the 2D run, and a tilted scan levelled with its roll and pitch is the level scan.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.frames import beam_end_points_nav, nav_from_body_dcm
from ladar_core.prep.levelling import level_scan, tilted_range
from ladar_core.scan import Scan
from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.raycast3d import beam_directions, cast_rays_3d
from ladar_core.sim.scene import BUILTIN_SCENES, Scene2D, builtin_scene
from ladar_core.sim.scene3d import Scene3D, builtin_scene_3d, extrude
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run, simulate_run_3d
from ladar_core.sim.trajectory import Trajectory3D, builtin_trajectory

DEG = math.pi / 180.0
LD_OEM = get_sensor("ld-oem-1000")
EXACT = LD_OEM.replace(range_resolution=0.0)  # no quantisation: ranges comparable to 1e-9 m

#: A closed 12 m x 9 m room, walls 3 m high: no beam of a small tilt from 1.5 m reaches the floor.
ROOM = extrude(
    Scene2D(
        segments=[[[0, 0], [12, 0]], [[12, 0], [12, 9]], [[12, 9], [0, 9]], [[0, 9], [0, 0]]],
        name="room",
    )
)
#: A 100 m square hall: at the centre, walls 50 m away, floor and ceiling 1.5 m.
HALL = extrude(
    Scene2D(
        segments=[
            [[-50, -50], [50, -50]],
            [[50, -50], [50, 50]],
            [[50, 50], [-50, 50]],
            [[-50, 50], [-50, -50]],
        ],
        name="hall",
    )
)


def one_ray(scene, origin, direction, max_range=math.inf):
    d = np.asarray(direction, dtype=float)
    return float(cast_rays_3d(scene, origin, (d / np.linalg.norm(d))[None], max_range)[0])


def beam(scene, origin, attitude_deg, angle_deg):
    """Range of one beam at body angle ``angle_deg`` from a vehicle at ``attitude_deg``."""
    d = beam_directions(np.radians(attitude_deg), [math.radians(angle_deg)])
    return float(cast_rays_3d(scene, origin, d)[0])


# --- beam directions ---------------------------------------------------------------------------


def test_beam_directions_are_unit_vectors_in_the_tilted_body_plane():
    rng = np.random.default_rng(0)
    attitudes = rng.uniform(-0.5, 0.5, (4, 3))
    angles = LD_OEM.beam_angles()
    d = beam_directions(attitudes, angles, (0.1, 0.2, 0.3))
    assert d.shape == (4, angles.size, 3)
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 1.0, atol=1e-15)
    # every beam is perpendicular to the body z axis (the scan plane's normal)
    body_z = nav_from_body_dcm(*attitudes.T)[:, :, 2]
    np.testing.assert_allclose(np.einsum("snj,sj->sn", d, body_z), 0.0, atol=1e-15)


def test_level_beam_directions_are_the_2d_angles():
    angles = LD_OEM.beam_angles()
    d = beam_directions([0.0, 0.0, 0.4], angles, (0.0, 0.0, 0.1))
    np.testing.assert_allclose(d[:, 0], np.cos(0.5 + angles), atol=1e-15)
    np.testing.assert_allclose(d[:, 1], np.sin(0.5 + angles), atol=1e-15)
    np.testing.assert_array_equal(d[:, 2], 0.0)


def test_per_beam_attitudes_give_one_direction_per_beam():
    angles = np.radians([0.0, 90.0])
    attitudes = np.radians([[0.0, 30.0, 0.0], [30.0, 0.0, 0.0]])
    d = beam_directions(attitudes, angles, per_beam=True)
    np.testing.assert_allclose(
        d, [[math.cos(30 * DEG), 0, -0.5], [0, math.cos(30 * DEG), 0.5]], atol=1e-15
    )
    with pytest.raises(ValueError, match=r"per-beam attitudes with shape \(..., 2, 3\)"):
        beam_directions(attitudes[:1], angles, per_beam=True)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_beam_directions_reject_non_finite_attitudes(bad):
    with pytest.raises(ValueError, match="finite attitudes"):
        beam_directions([0.0, bad, 0.0], [0.0])


# --- analytic cases ----------------------------------------------------------------------------


@pytest.mark.parametrize("pitch_deg", [5.0, 10.0, 30.0])
def test_a_pitched_down_nose_beam_hits_the_floor(pitch_deg):
    # positive pitch lowers the nose: the forward beam descends 1.5 m to the floor
    expected = 1.5 / math.sin(math.radians(pitch_deg))
    assert beam(HALL, [0, 0, 1.5], (0, pitch_deg, 0), 0.0) == pytest.approx(expected, abs=1e-12)
    # the backward beam rises to the ceiling
    assert beam(HALL, [0, 0, 1.5], (0, pitch_deg, 0), 180.0) == pytest.approx(expected, abs=1e-12)


def test_a_rolled_vehicle_sees_the_ceiling_on_its_left_and_the_floor_on_its_right():
    # positive roll lowers the right side: the left beam (90 deg) goes up 1 m to the ceiling
    roll = 20.0
    up = 1.0 / math.sin(math.radians(roll))
    down = 2.0 / math.sin(math.radians(roll))
    assert beam(HALL, [0, 0, 2.0], (roll, 0, 0), 90.0) == pytest.approx(up, abs=1e-12)
    assert beam(HALL, [0, 0, 2.0], (roll, 0, 0), -90.0) == pytest.approx(down, abs=1e-12)
    # the nose beam lies on the roll axis and still meets the east wall square on
    assert beam(HALL, [0, 0, 2.0], (roll, 0, 0), 0.0) == pytest.approx(50.0, abs=1e-12)


@pytest.mark.parametrize("tilt_deg", [1.0, 2.0, 5.0, 10.0])
def test_a_tilted_beam_meets_a_wall_at_true_over_cos_tilt(tilt_deg):
    # eq 3.7: 5 m from the east wall of ROOM (x = 12), pitched by the tilt
    origin = [7.0, 4.5, 1.5]
    measured = beam(ROOM, origin, (0, tilt_deg, 0), 0.0)
    assert measured == pytest.approx(tilted_range(5.0, math.radians(tilt_deg)), abs=1e-12)
    assert measured == pytest.approx(5.0 / math.cos(math.radians(tilt_deg)), abs=1e-12)
    # rolled instead, the left beam meets the north wall (4.5 m away) the same way
    rolled = beam(ROOM, origin, (tilt_deg, 0, 0), 90.0)
    assert rolled == pytest.approx(tilted_range(4.5, math.radians(tilt_deg)), abs=1e-12)


def test_eq_3_7_at_the_thesis_scale():
    # 10 m from a wall at 5 deg: about 4 cm farther; "approximately 10 cm in the worst case"
    assert tilted_range(10.0, 5 * DEG) - 10.0 == pytest.approx(0.03820, abs=1e-5)
    np.testing.assert_allclose(tilted_range([0.0, 2.0], 0.0), [0.0, 2.0])


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((-1.0, 0.1), "true ranges >= 0"),
        ((1.0, math.pi / 2), r"\|tilt\| < pi/2"),
        ((1.0, math.nan), "finite tilts"),
        ((math.inf, 0.1), "finite true ranges"),
    ],
)
def test_tilted_range_validates(args, match):
    with pytest.raises(ValueError, match=match):
        tilted_range(*args)


def test_rays_parallel_to_a_plane_miss_it():
    # two walls, x = 0 and x = 10 for y in [0, 10]; the floor and ceiling span the same square
    scene = extrude(Scene2D(segments=[[[0, 0], [0, 10]], [[10, 0], [10, 10]]]))
    # lying in a wall's plane, and parallel to it 1 m away; the floor and ceiling are parallel
    assert one_ray(scene, [0.0, -5.0, 1.5], [0, 1, 0]) == math.inf
    assert one_ray(scene, [1.0, -5.0, 1.5], [0, 1, 0]) == math.inf
    assert one_ray(scene, [1.0, 5.0, 1.5], [0, 0, 1]) == pytest.approx(1.5)  # up: the ceiling
    assert one_ray(scene, [1.0, 5.0, 1.5], [-1, 0, 0]) == pytest.approx(1.0)


def test_plane_boundaries_are_inclusive_and_tight():
    # a 2 m high panel at x = 5 before a 3 m wall at x = 10, under a 3 m ceiling; rays from
    # (0, 0, 1) at the panel's top edge and its side
    scene = Scene3D(
        normals=[[1, 0, 0], [1, 0, 0]],
        offsets=[5.0, 10.0],
        boxes=[[[5, -1, 0], [5, 1, 2]], [[10, -1, 0], [10, 1, 3]]],
    )
    assert one_ray(scene, [0, 0, 1], [5, 0, 1]) == pytest.approx(math.sqrt(26), abs=1e-12)
    assert one_ray(scene, [0, 0, 1], [5, 1, 1]) == pytest.approx(math.sqrt(27), abs=1e-12)
    over = one_ray(scene, [0, 0, 1], [5, 0, 1 + 1e-6])  # just over: on to the ceiling
    assert over == pytest.approx(2.0 / (1 + 1e-6) * math.sqrt(25 + (1 + 1e-6) ** 2), abs=1e-9)
    beside = one_ray(scene, [0, 0, 1], [5, 1 + 1e-6, 0])  # just beside: past both walls
    assert beside == math.inf


def test_corners_do_not_leak():
    rng = np.random.default_rng(4)
    origin = np.array([6.0, 4.5, 1.5])
    corners = np.array([[0, 0], [12, 0], [12, 9], [0, 9]], dtype=float)
    for cx, cy in corners:
        for z in rng.uniform(0.0, 3.0, 20):
            d = np.array([cx, cy, z]) - origin
            r = one_ray(ROOM, origin, d)
            assert r == pytest.approx(np.linalg.norm(d), abs=1e-9)


def test_a_ray_from_a_surface_does_not_see_it():
    # from the floor itself, beams pointing down see nothing, beams up see the ceiling
    assert one_ray(HALL, [0, 0, 0.0], [1, 0, -0.1]) == math.inf
    assert one_ray(HALL, [0, 0, 0.0], [0, 0, 1]) == pytest.approx(3.0)
    assert one_ray(ROOM, [12.0, 4.5, 1.5], [1, 0, 0]) == math.inf
    assert one_ray(ROOM, [12.0, 4.5, 1.5], [-1, 0, 0]) == pytest.approx(12.0)


def test_cylinders_are_hit_on_their_side_between_floor_and_ceiling():
    scene = extrude(Scene2D(segments=np.empty((0, 2, 2)), circles=[[10.0, 0.0, 2.0]]))
    assert one_ray(scene, [0, 0, 1.5], [1, 0, 0]) == pytest.approx(8.0, abs=1e-12)
    elevation = 5 * DEG  # rising 8 tan(5 deg) = 0.70 m over the 8 m: still below the ceiling
    d = [math.cos(elevation), 0.0, math.sin(elevation)]
    assert one_ray(scene, [0, 0, 1.5], d) == pytest.approx(8.0 / math.cos(elevation), abs=1e-12)
    steep = 20 * DEG  # rises 2.9 m over 8 m: above the ceiling, so the cylinder is not hit
    assert one_ray(scene, [0, 0, 1.5], [math.cos(steep), 0, math.sin(steep)]) == math.inf
    assert one_ray(scene, [10, 0, 1.5], [0, 1, 0.2]) == pytest.approx(
        2.0 * math.sqrt(1.04), abs=1e-12
    )  # from the axis: hits from inside
    assert one_ray(scene, [0, 2, 1.5], [1, 0, 0]) == pytest.approx(10.0, abs=1e-7)  # tangent
    assert one_ray(scene, [10, 0, 1.5], [0, 0, 1]) == pytest.approx(1.5)  # along the axis


def test_max_range_and_no_return():
    assert one_ray(HALL, [0, 0, 1.5], [1, 0, 0], max_range=50.0) == math.inf
    assert one_ray(HALL, [0, 0, 1.5], [1, 0, 0], max_range=50.0 + 1e-9) == pytest.approx(50.0)
    outward = [1, 0, 0]
    assert one_ray(HALL, [60, 0, 1.5], outward) == math.inf


@pytest.mark.parametrize(
    ("origins", "directions", "match"),
    [
        ([0, 0], [[1, 0, 0]], "origins with shape"),
        ([0, 0, 0], [1, 0, 0], r"directions with shape \(B, 3\)"),
        ([[0, 0, 0]] * 2, [[1, 0, 0]], "origins with shape"),
        ([0, 0, math.nan], [[1, 0, 0]], "finite ray origins"),
        ([0, 0, 0], [[math.inf, 0, 0]], "finite ray origins and directions"),
        ([0, 0, 0], [[2, 0, 0]], "unit ray directions"),
    ],
)
def test_cast_rays_3d_validates(origins, directions, match):
    with pytest.raises(ValueError, match=match):
        cast_rays_3d(ROOM, origins, directions)
    with pytest.raises(ValueError, match="max_range > 0"):
        cast_rays_3d(ROOM, [1, 1, 1], [[1, 0, 0]], max_range=0.0)


def test_shared_and_per_ray_origins_and_any_block_size_agree():
    rng = np.random.default_rng(5)
    scene = builtin_scene_3d("room100")  # walls, floor, ceiling and a cylinder
    angles = np.linspace(0, 2 * np.pi, 5000, endpoint=False)
    returns = []
    for _ in range(5):
        origin = rng.uniform([5, 5, 0.5], [45, 95, 2.5])
        d = beam_directions(np.r_[rng.uniform(-0.2, 0.2, 2), rng.uniform(-3, 3)], angles)
        shared = cast_rays_3d(scene, origin, d, 100.0)
        per_ray = cast_rays_3d(scene, np.tile(origin, (len(d), 1)), d, 100.0)
        singles = np.array(
            [cast_rays_3d(scene, origin, d[i : i + 1], 100.0)[0] for i in range(0, len(d), 97)]
        )
        np.testing.assert_array_equal(np.isinf(shared), np.isinf(per_ray))
        finite = np.isfinite(shared)
        np.testing.assert_allclose(shared[finite], per_ray[finite], atol=1e-9, rtol=0)
        np.testing.assert_allclose(singles, shared[::97], atol=1e-9, rtol=0)
        returns.append(finite)
    returns = np.concatenate(returns)
    assert 0 < returns.sum() < returns.size  # some beams reach past 100 m: both cases tested


# --- a level 3D scan is the 2D scan ------------------------------------------------------------

POSES = {
    "room100": [(10.0, 10.0, -45 * DEG), (30.0, 80.0, 2.0), (70.0, 20.0, -2.5)],
    "ant": [(3.5, 6.0, 30 * DEG), (18.5, 12.5, 0.0), (22.5, 12.0, 1.0), (22.5, -60.0, -1.0)],
    "hallway": [(10.0, 1.25, 0.0), (50.0, 0.3, 3.0), (99.0, 2.0, -1.5)],
}


@pytest.mark.parametrize("name", sorted(BUILTIN_SCENES))
@pytest.mark.parametrize("height", [0.3, 1.5, 2.9])
def test_horizontal_3d_scan_equals_the_2d_scan(name, height):
    scene2d, scene = builtin_scene(name), builtin_scene_3d(name)
    angles = LD_OEM.beam_angles()
    for x, y, yaw in POSES[name]:
        expected = cast_rays(scene2d, [x, y], yaw + angles, LD_OEM.max_range)
        d = beam_directions([0.0, 0.0, yaw], angles)
        for origins in ([x, y, height], np.tile([x, y, height], (angles.size, 1))):
            got = cast_rays_3d(scene, origins, d, LD_OEM.max_range)
            np.testing.assert_array_equal(np.isinf(got), np.isinf(expected))
            hit = np.isfinite(expected)
            np.testing.assert_allclose(got[hit], expected[hit], atol=1e-9, rtol=0)


# --- simulate_run_3d ---------------------------------------------------------------------------


def _flight(duration=6.0, height=1.5, roll=None, pitch=None, trajectory="ant-loop"):
    planar = builtin_trajectory(trajectory)
    planar = planar.resample(planar.times[planar.times <= duration])
    n = len(planar)
    zeros = np.zeros(n)
    attitudes = np.column_stack(
        [
            zeros if roll is None else roll(planar.times),
            zeros if pitch is None else pitch(planar.times),
            planar.poses[:, 2],
        ]
    )
    positions = np.column_stack([planar.poses[:, :2], np.full(n, height)])
    return planar, Trajectory3D(planar.times, positions, attitudes, name=planar.name)


@pytest.mark.parametrize("in_scan_motion", [True, False])
@pytest.mark.parametrize("mount", [(0.0, 0.0, 0.0), (0.12, -0.05, 0.3)])
def test_level_3d_run_equals_the_2d_run(in_scan_motion, mount):
    planar, flight = _flight()
    kwargs = {"noise_sigma": 0.0, "sensor_pose": mount, "in_scan_motion": in_scan_motion}
    run2d = simulate_run(builtin_scene("ant"), planar, EXACT, **kwargs)
    run3d = simulate_run_3d(builtin_scene_3d("ant"), flight, EXACT, **kwargs)
    a, b = run2d.scans.ranges_matrix(), run3d.scans.ranges_matrix()
    assert a.shape == b.shape == (60, 720)
    np.testing.assert_array_equal(np.isinf(a), np.isinf(b))
    np.testing.assert_allclose(b[np.isfinite(a)], a[np.isfinite(a)], atol=1e-9, rtol=0)
    np.testing.assert_array_equal(run3d.scans.times, run2d.scans.times)
    assert run3d.scans[0].same_geometry(run2d.scans[0])
    np.testing.assert_allclose(run3d.truth.positions[:, :2], run2d.truth.poses[:, :2], atol=1e-12)
    np.testing.assert_allclose(run3d.truth.attitudes[:, 2], run2d.truth.poses[:, 2], atol=1e-12)


def test_level_3d_run_with_noise_equals_the_2d_run_with_the_same_seed():
    planar, flight = _flight(duration=2.0)
    kwargs = {"noise_sigma": 0.025, "dropout": 0.01}
    run2d = simulate_run(
        builtin_scene("ant"), planar, EXACT, rng=np.random.default_rng(9), **kwargs
    )
    run3d = simulate_run_3d(
        builtin_scene_3d("ant"), flight, EXACT, rng=np.random.default_rng(9), **kwargs
    )
    a, b = run2d.scans.ranges_matrix(), run3d.scans.ranges_matrix()
    np.testing.assert_array_equal(np.isinf(a), np.isinf(b))
    np.testing.assert_allclose(b[np.isfinite(a)], a[np.isfinite(a)], atol=1e-9, rtol=0)


def test_a_pitched_flight_sees_the_floor_ahead_and_the_ceiling_behind():
    pitch = 10 * DEG
    flight = Trajectory3D([0.0, 0.5], [[0, 0, 1.5]] * 2, [[0.0, pitch, 0.3]] * 2, name="hover")
    run = simulate_run_3d(HALL, flight, EXACT, noise_sigma=0.0)
    scan, truth = run.scans[0], run.truth
    attitude = truth.attitudes[0]
    d = beam_directions(attitude, scan.angles)
    ends = truth.positions[0] + scan.ranges[:, None] * d
    on_floor = np.abs(ends[:, 2]) < 1e-9
    on_ceiling = np.abs(ends[:, 2] - 3.0) < 1e-9
    forward = np.abs(scan.angles) < 10 * DEG
    backward = np.abs(scan.angles - math.pi) < 10 * DEG
    assert np.all(on_floor[forward]) and np.all(on_ceiling[backward])
    expected = 1.5 / (math.sin(pitch) * np.abs(np.cos(scan.angles)))
    np.testing.assert_allclose(
        scan.ranges[forward | backward], expected[forward | backward], atol=1e-9
    )
    assert len(run.scans) == 5


def test_lever_arm_is_turned_by_the_attitude():
    _, flight = _flight(duration=1.0, roll=lambda t: np.full(t.shape, 20 * DEG))
    mount = (0.0, 0.5, 0.0)  # 0.5 m to the left: rolled 20 deg, 0.17 m higher
    run = simulate_run_3d(
        builtin_scene_3d("ant"),
        flight,
        EXACT,
        noise_sigma=0.0,
        sensor_pose=mount,
        in_scan_motion=False,
    )
    scan, truth = run.scans[0], run.truth
    origin = beam_end_points_nav(truth.positions[0], truth.attitudes[0], [0.0, 0.5, 0.0])
    assert origin[2] == pytest.approx(1.5 + 0.5 * math.sin(20 * DEG))
    d = beam_directions(truth.attitudes[0], scan.angles)
    np.testing.assert_allclose(
        scan.ranges, cast_rays_3d(builtin_scene_3d("ant"), origin, d, EXACT.max_range), atol=1e-12
    )


@pytest.mark.parametrize(
    ("height", "match"),
    [
        (-0.2, r"below the floor \(z = -0.200 m < 0 m\)"),
        (3.4, r"above the ceiling \(z = 3.400 m > 3 m\)"),
    ],
)
def test_a_flight_through_the_floor_or_ceiling_is_rejected(height, match):
    _, flight = _flight(duration=1.0, height=height)
    with pytest.raises(
        ValueError,
        match=rf"trajectory 'ant-loop' leaves scene 'ant' at t = 0\.0+ s"
        rf": the vehicle is {match}",
    ):
        simulate_run_3d(builtin_scene_3d("ant"), flight, EXACT, noise_sigma=0.0)


def test_a_flight_out_of_the_scene_names_the_time():
    times = np.arange(0.0, 3.01, 0.5)
    positions = np.column_stack(
        [np.linspace(20.0, 26.0, times.size), np.full(times.size, 12.0), np.full(times.size, 1.5)]
    )
    flight = Trajectory3D(times, positions, np.zeros((times.size, 3)), name="escape")
    with pytest.raises(
        ValueError,
        match=r"'escape' leaves scene 'ant' at t = 2\.500000 s.*"
        r"outside the scene's bounds",
    ):
        simulate_run_3d(builtin_scene_3d("ant"), flight, EXACT, noise_sigma=0.0)


def test_a_scanner_pushed_out_by_its_lever_arm_is_rejected():
    _, flight = _flight(duration=1.0, height=2.9, roll=lambda t: np.full(t.shape, 30 * DEG))
    with pytest.raises(ValueError, match="the scanner is above the ceiling"):
        simulate_run_3d(
            builtin_scene_3d("ant"), flight, EXACT, noise_sigma=0.0, sensor_pose=(0.0, 0.5, 0.0)
        )


def test_bad_3d_trajectories_are_rejected():
    with pytest.raises(ValueError, match="finite attitudes"):
        Trajectory3D([0.0, 1.0], [[1, 1, 1]] * 2, [[0.0, math.nan, 0.0], [0, 0, 0]])
    with pytest.raises(ValueError, match="must increase"):
        Trajectory3D([0.0, 1.0, 0.5], [[1, 1, 1]] * 3, [[0, 0, 0]] * 3)


# --- attitude compensation ---------------------------------------------------------------------


def _tilted_scan(roll, pitch, yaw=0.4, origin=(5.0, 3.0, 1.5), mount=(0.0, 0.0, 0.0)):
    """A tilted scan of ROOM (roll, pitch scalars or per-beam arrays) and its hit points."""
    angles = LD_OEM.beam_angles()
    n = angles.size
    attitudes = np.column_stack(np.broadcast_arrays(roll, pitch, yaw, np.zeros(n))[:3])
    d = beam_directions(attitudes, angles, mount, per_beam=True)
    ranges = cast_rays_3d(ROOM, origin, d, LD_OEM.max_range)
    hit_z = origin[2] + ranges * d[:, 2]
    scan = Scan.from_sensor(LD_OEM, ranges, sensor_pose=mount)
    return scan, hit_z


@pytest.mark.parametrize(("roll_deg", "pitch_deg"), [(3.0, -2.0), (-5.0, 4.0), (6.0, -4.0)])
@pytest.mark.parametrize("mount_yaw", [0.0, 0.7])
def test_levelled_scan_is_the_level_scan(roll_deg, pitch_deg, mount_yaw):
    roll, pitch, yaw = math.radians(roll_deg), math.radians(pitch_deg), 0.4
    mount = (0.0, 0.0, mount_yaw)
    scan, hit_z = _tilted_scan(roll, pitch, yaw, mount=mount)
    assert np.all((hit_z > 1e-6) & (hit_z < 3.0 - 1e-6))  # every beam ends on a wall
    level = cast_rays(ROOM_2D, [5.0, 3.0], yaw + mount_yaw + scan.angles, LD_OEM.max_range)
    assert np.max(np.abs(scan.ranges - level)) > 1e-3  # the tilt matters ...
    levelled = level_scan(scan, roll, pitch)
    truth = cast_rays(ROOM_2D, [5.0, 3.0], yaw + mount_yaw + levelled.angles, LD_OEM.max_range)
    np.testing.assert_allclose(levelled.ranges, truth, atol=1e-9, rtol=0)  # ... and is undone
    assert np.all(np.diff(levelled.angles) > 0)
    np.testing.assert_allclose(levelled.angles, scan.angles, atol=math.radians(1.0))
    assert levelled.n_valid == scan.n_valid == len(scan)
    assert (levelled.time, levelled.max_range) == (scan.time, scan.max_range)
    np.testing.assert_array_equal(levelled.sensor_pose, scan.sensor_pose)


ROOM_2D = Scene2D(
    segments=[[[0, 0], [12, 0]], [[12, 0], [12, 9]], [[12, 9], [0, 9]], [[0, 9], [0, 0]]],
    name="room",
)


def test_levelling_with_attitude_changing_during_the_scan():
    n = LD_OEM.n_beams
    phase = np.linspace(0.0, 1.0, n)
    roll = math.radians(6.0) * np.sin(2 * math.pi * phase)
    pitch = math.radians(-4.0) + math.radians(3.0) * phase
    scan, hit_z = _tilted_scan(roll, pitch)
    assert np.all((hit_z > 1e-6) & (hit_z < 3.0 - 1e-6))
    levelled = level_scan(scan, roll, pitch)
    truth = cast_rays(ROOM_2D, [5.0, 3.0], 0.4 + levelled.angles, LD_OEM.max_range)
    np.testing.assert_allclose(levelled.ranges, truth, atol=1e-9, rtol=0)
    assert np.all(np.diff(levelled.angles) > 0)


def test_levelling_a_level_scan_changes_nothing_and_invalid_beams_stay_invalid():
    ranges = np.full(LD_OEM.n_beams, 5.0)
    ranges[[0, 10, 20, 30]] = [math.inf, math.nan, 0.2, 150.0]  # no return, below/above limits
    scan = Scan.from_sensor(LD_OEM, ranges)
    same = level_scan(scan, 0.0, 0.0)
    np.testing.assert_array_equal(same.angles, scan.angles)
    np.testing.assert_array_equal(same.valid, scan.valid)
    np.testing.assert_allclose(same.ranges[scan.valid], scan.ranges[scan.valid], rtol=1e-15)
    tilted = level_scan(scan, 0.15, -0.1)
    np.testing.assert_array_equal(tilted.valid, scan.valid)
    assert np.all(np.isinf(tilted.ranges[~scan.valid]))
    assert np.all(tilted.ranges[scan.valid] <= 5.0)
    assert tilted.min_range <= scan.min_range


@pytest.mark.parametrize(
    ("roll", "pitch", "match"),
    [
        (math.nan, 0.0, "finite roll"),
        (0.0, math.pi / 2, r"\|pitch\| < pi/2"),
        (np.zeros(3), 0.0, r"roll as a scalar or with shape \(720,\)"),
    ],
)
def test_level_scan_validates(roll, pitch, match):
    scan = Scan.from_sensor(LD_OEM, np.full(LD_OEM.n_beams, 5.0))
    with pytest.raises(ValueError, match=match):
        level_scan(scan, roll, pitch)
