"""Our 3D ray caster against Open3D's (Embree) on the same scenes and rays.

Open3D casts in float32. Two roundings separate its answer from ours:

* the rays: Open3D receives float32 origins and directions. At grazing incidence the rounding of
  a direction (6e-8 rad) or an origin (1e-6 m) moves the hit by up to ``(|do| + t |dd|) / sin``
  of the incidence angle, which reaches 4.5e-5 m in the samples below. The strict comparison
  therefore casts, with our caster, the very rays Open3D casts
  (:func:`~ladar_core.sim.open3d_support.float32_rays`); a second test checks that, for the
  original float64 rays, the rays' rounding is all that separates the two;
* Embree's own float32 arithmetic: up to about 2.3e-7 of the range (4 float32 ulps) in the
  samples below. The mesh is built relative to the centre of the scene
  (:func:`~ladar_core.sim.open3d_support.scene_to_open3d`) so that the vertices, on a metre grid,
  are exact in float32.

With both accounted for, the rays from inside the ANT room (all shorter than 30 m) agree within
1e-5 m (measured: 3.9e-6 m) and the rays that hit nothing are the same. A float32 caster cannot
promise 1e-5 m beyond about 40 m (2.3e-7 of 100 m is 2.3e-5 m): the rays cast from outside the
building, up to 120 m long (measured: 1.4e-5 m at 120 m), are held to 1e-5 m or 4e-7 of the
range, whichever is larger (the latter beyond 25 m).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.sim.open3d_support import cast_rays_open3d, float32_rays, scene_to_open3d
from ladar_core.sim.raycast3d import beam_directions, cast_rays_3d
from ladar_core.sim.scene import Scene2D
from ladar_core.sim.scene3d import Scene3D, builtin_scene_3d, extrude
from ladar_core.sim.sensors import get_sensor

DEG = math.pi / 180.0
ANGLES = get_sensor("ld-oem-1000").beam_angles()  # 720 beams per pose
TOLERANCE = 1e-5  # metres
FLOAT32_RELATIVE = 4e-7  # about 7 float32 ulps of the range


def float32_tolerance(ranges):
    """1e-5 m, or 4e-7 of the range beyond 25 m: what a float32 ray caster can be held to."""
    return np.maximum(TOLERANCE, FLOAT32_RELATIVE * ranges)


def random_attitudes(rng, n, max_tilt=10 * DEG):
    return np.column_stack(
        [rng.uniform(-max_tilt, max_tilt, (n, 2)), rng.uniform(-math.pi, math.pi, n)]
    )


def ant_room_positions(rng, n, margin=0.2):
    """Positions in the free horseshoe of the ANT room (not in the office), z in the room."""
    out = np.empty((0, 3))
    while len(out) < n:
        p = rng.uniform([margin, margin, margin], [21 - margin, 15 - margin, 3 - margin], (n, 3))
        in_office = (p[:, 0] > 7 - margin) & (p[:, 0] < 14 + margin) & (p[:, 1] < 8 + margin)
        out = np.concatenate([out, p[~in_office]])
    return out[:n]


def pose_rays(positions, attitudes):
    """One 720-beam scan per pose: origins (P * 720, 3), directions (P * 720, 3)."""
    directions = beam_directions(attitudes, ANGLES).reshape(-1, 3)
    return np.repeat(positions, ANGLES.size, axis=0), directions


def compare(scene, o3d_scene, origins, directions, shared_blocks=0):
    """Ours on Open3D's own (float32) rays against Open3D: (ours, theirs), no-hit sets equal."""
    theirs = cast_rays_open3d(o3d_scene, origins, directions)
    o32, d32 = float32_rays(o3d_scene, origins, directions)
    ours = cast_rays_3d(scene, o32, d32)
    if shared_blocks:  # also through the one-origin path, one scan at a time
        shared = np.concatenate(
            [
                cast_rays_3d(scene, o[0], d)
                for o, d in zip(
                    np.split(o32, shared_blocks), np.split(d32, shared_blocks), strict=True
                )
            ]
        )
        np.testing.assert_array_equal(np.isinf(shared), np.isinf(ours))
        hit = np.isfinite(ours)
        np.testing.assert_allclose(shared[hit], ours[hit], atol=1e-9, rtol=0)
    np.testing.assert_array_equal(np.isinf(ours), np.isinf(theirs), "different no-hit rays")
    return ours, theirs


@pytest.fixture(scope="module")
def ant():
    scene = builtin_scene_3d("ant")
    return scene, scene_to_open3d(scene)


@pytest.fixture(scope="module")
def ant_rays():
    """140 poses inside the room (100,800 rays) and 20 outside the building (14,400 rays)."""
    rng = np.random.default_rng(2011)
    inside = ant_room_positions(rng, 140)
    outside = rng.uniform([-25, -30, 0.2], [-1, 45, 2.8], (20, 3))
    positions = np.concatenate([inside, outside])
    return pose_rays(positions, random_attitudes(rng, len(positions)))


def test_open3d_scene_of_the_ant_room_is_exact(ant):
    _, o3d_scene = ant
    assert o3d_scene.exact
    assert o3d_scene.n_triangles == 2 * (12 + 2)  # twelve walls, the floor and the ceiling
    np.testing.assert_array_equal(o3d_scene.origin, [12.0, 12.0, 2.0])


def test_ranges_equal_open3d_from_random_tilted_poses_in_the_ant_room(ant, ant_rays):
    scene, o3d_scene = ant
    origins, directions = ant_rays
    assert len(origins) >= 100_000
    ours, theirs = compare(scene, o3d_scene, origins, directions, shared_blocks=160)
    inside = np.arange(len(ours)) < 140 * ANGLES.size
    assert np.all(np.isfinite(ours[inside]))  # a closed room: every beam from inside returns
    misses = np.count_nonzero(np.isinf(ours[~inside]))
    assert 1000 < misses < np.count_nonzero(~inside)  # outside: some hit the building
    diff = np.abs(ours[inside] - theirs[inside])
    worst = int(np.argmax(diff))
    assert diff[worst] <= TOLERANCE, (
        f"max |ours - Open3D| = {diff[worst]:.3g} m at range {ours[inside][worst]:.2f} m "
        f"(longest hit {ours[inside].max():.1f} m)"
    )
    hit = np.isfinite(ours)
    np.testing.assert_array_less(np.abs(ours[hit] - theirs[hit]), float32_tolerance(ours[hit]))


def test_the_rays_rounding_is_all_that_separates_float64_rays(ant, ant_rays):
    scene, o3d_scene = ant
    origins, directions = ant_rays
    ours64 = cast_rays_3d(scene, origins, directions)
    theirs = cast_rays_open3d(o3d_scene, origins, directions)
    o32, d32 = float32_rays(o3d_scene, origins, directions)
    ours32 = cast_rays_3d(scene, o32, d32)
    hit = np.isfinite(ours64) & np.isfinite(theirs) & np.isfinite(ours32)
    np.testing.assert_array_equal(np.isinf(ours64), np.isinf(theirs))
    rounding = np.abs(ours64[hit] - ours32[hit])
    np.testing.assert_array_less(
        np.abs(ours64[hit] - theirs[hit]), rounding + float32_tolerance(ours64[hit])
    )
    assert rounding.max() > TOLERANCE  # grazing rays: the rounding alone exceeds 1e-5 m


def test_no_hit_rays_agree_in_an_open_scene():
    # two walls of a 20 m square room: beams leaving through the open sides between floor and
    # ceiling hit nothing
    scene = extrude(Scene2D(segments=[[[0, 0], [0, 20]], [[0, 20], [20, 20]]], name="open"))
    o3d_scene = scene_to_open3d(scene)
    rng = np.random.default_rng(7)
    positions = rng.uniform([1, 1, 0.2], [19, 19, 2.8], (40, 3))
    origins, directions = pose_rays(positions, random_attitudes(rng, 40))
    ours, theirs = compare(scene, o3d_scene, origins, directions, shared_blocks=40)
    assert 1000 < np.count_nonzero(np.isinf(ours)) < len(ours) - 1000
    hit = np.isfinite(ours)
    assert np.max(np.abs(ours[hit] - theirs[hit])) <= TOLERANCE


def test_tilted_planes_agree_with_open3d():
    # a ramp, a plane cutting a cube in a hexagon and one cutting a corner in a triangle
    scene = Scene3D(
        normals=[[-1.0, 0.0, 2.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]],
        offsets=[0.0, 6.5, 4.0],  # normals are scaled to unit length with their offsets
        boxes=[[[0, 0, 0], [4, 2, 2]], [[5, 0, 0], [6, 1, 1]], [[0, 3, 0], [2, 5, 2]]],
        floor=-0.5,
        ceiling=3.0,
    )
    o3d_scene = scene_to_open3d(scene)
    assert o3d_scene.n_triangles == 2 + 4 + 1 + 2 + 2
    rng = np.random.default_rng(8)
    origins = rng.uniform([-1, -1, -0.4], [7, 6, 2.9], (100_000, 3))
    directions = rng.normal(size=(100_000, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    ours, theirs = compare(scene, o3d_scene, origins, directions)
    assert 1000 < np.count_nonzero(np.isinf(ours)) < len(ours) - 1000
    hit = np.isfinite(ours)
    assert np.max(np.abs(ours[hit] - theirs[hit])) <= TOLERANCE


def test_cylinders_agree_within_their_tessellation():
    # cylinders are inscribed prisms in Open3D: beams aimed at the axis land on a facet at most
    # r (1 - cos(pi / n)) short of the circle, measured along the beam's horizontal part
    scene = builtin_scene_3d("room100")
    segments = 256
    o3d_scene = scene_to_open3d(scene, cylinder_segments=segments)
    assert not o3d_scene.exact
    rng = np.random.default_rng(9)
    centre, radius = scene.cylinders[0, :2], scene.cylinders[0, 2]
    bearing = rng.uniform(-math.pi, math.pi, 2000)
    distance = rng.uniform(12.0, 40.0, 2000)
    origins = np.column_stack(
        [
            centre[0] + distance * np.cos(bearing),
            centre[1] + distance * np.sin(bearing),
            np.full(2000, 1.5),
        ]
    )
    elevation = rng.uniform(-2 * DEG, 2 * DEG, 2000)
    directions = np.column_stack(
        [
            -np.cos(bearing) * np.cos(elevation),
            -np.sin(bearing) * np.cos(elevation),
            np.sin(elevation),
        ]
    )
    theirs = cast_rays_open3d(o3d_scene, origins, directions)
    ours = cast_rays_3d(scene, origins, directions)
    np.testing.assert_allclose(ours, (distance - radius) / np.cos(elevation), atol=1e-9)
    sagitta = radius * (1.0 - math.cos(math.pi / segments))
    excess = (theirs - ours) * np.cos(elevation)
    assert np.all(excess >= -TOLERANCE)
    assert np.all(excess <= sagitta + TOLERANCE)
