"""Tests for ladar_core.sim.raycast against analytic answers and the scalar reference."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ladar_core.sim.raycast import cast_ray_reference, cast_rays
from ladar_core.sim.scene import Scene2D, builtin_scene

NO_SEGMENTS = np.empty((0, 2, 2))


def walls(*segments):
    return Scene2D(segments=list(segments))


def circles(*circs):
    return Scene2D(segments=NO_SEGMENTS, circles=list(circs))


def one(scene, origin, angle, max_range=math.inf):
    """Range of one ray from both implementations, which must agree."""
    fast = float(cast_rays(scene, origin, [angle], max_range)[0])
    ref = cast_ray_reference(scene, origin, angle, max_range)
    if math.isinf(ref):
        assert math.isinf(fast), (fast, ref)
    else:
        assert fast == pytest.approx(ref, abs=1e-12)
    return fast


# --- walls -------------------------------------------------------------------------------------


def test_axis_aligned_walls():
    scene = walls([[10, -5], [10, 5]], [[-5, 3], [5, 3]])
    assert one(scene, (0, 0), 0.0) == pytest.approx(10.0, abs=1e-12)
    assert one(scene, (0, 0), math.pi / 2) == pytest.approx(3.0, abs=1e-12)
    assert one(scene, (2, -1), math.pi / 2) == pytest.approx(4.0, abs=1e-12)
    assert one(scene, (0, 0), math.pi) == math.inf
    assert one(scene, (0, 0), -math.pi / 2) == math.inf


def test_wall_hit_from_behind_counts_the_same():
    scene = walls([[10, -5], [10, 5]])
    assert one(scene, (20, 0), math.pi) == pytest.approx(10.0, abs=1e-12)


def test_oblique_wall_x_plus_y_equals_10():
    scene = walls([[10, 0], [0, 10]])
    assert one(scene, (0, 0), math.pi / 4) == pytest.approx(10 / math.sqrt(2), abs=1e-12)
    # Along +x the ray meets the wall's end point (10, 0).
    assert one(scene, (0, 0), 0.0) == pytest.approx(10.0, abs=1e-12)
    # From (2, 3) at 30 deg: x + y = 10 at t = 5 / (cos 30 + sin 30).
    t = 5.0 / (math.cos(math.pi / 6) + math.sin(math.pi / 6))
    assert one(scene, (2, 3), math.pi / 6) == pytest.approx(t, abs=1e-12)


def test_ray_misses_past_the_segment_end():
    scene = walls([[10, 0], [0, 10]])
    assert one(scene, (0, 0), -0.01) == math.inf
    assert one(scene, (0, 0), math.pi / 2 + 0.01) == math.inf


def test_hit_point_lies_on_the_wall():
    scene = walls([[3.7, -2.2], [-1.1, 8.9]])
    rng = np.random.default_rng(2)
    origins = rng.uniform(-4, 0, (200, 2))
    targets = np.array([3.7, -2.2]) + rng.uniform(0, 1, (200, 1)) * np.array([-4.8, 11.1])
    angles = np.arctan2(*(targets - origins).T[::-1])
    r = cast_rays(scene, origins, angles)
    np.testing.assert_allclose(r, np.linalg.norm(targets - origins, axis=1), atol=1e-10)


@pytest.mark.parametrize(
    ("origin", "angle"),
    [
        ((-5.0, 0.0), 0.0),  # along the wall's line, towards it
        ((15.0, 0.0), math.pi),  # along the line from the other side
        ((5.0, 0.0), 0.0),  # starting on the wall, along it
        ((-5.0, 1.0), 0.0),  # parallel, offset
        ((-5.0, -1.0), math.pi),  # parallel, offset, away
    ],
)
def test_parallel_ray_does_not_hit_horizontal_wall(origin, angle):
    assert one(walls([[0, 0], [10, 0]]), origin, angle) == math.inf


@pytest.mark.parametrize(
    ("origin", "angle"),
    [
        ((0.0, -5.0), math.pi / 2),  # cos(pi/2) is 6e-17, not 0: still no hit along the line
        ((0.0, 15.0), -math.pi / 2),
        ((1.0, -5.0), math.pi / 2),
        ((-1.0, -5.0), math.pi / 2),
    ],
)
def test_parallel_ray_does_not_hit_vertical_wall(origin, angle):
    assert one(walls([[0, 0], [0, 10]]), origin, angle) == math.inf


def test_ray_along_an_oblique_wall_does_not_hit_it():
    scene = walls([[0, 0], [10, 10]])
    assert one(scene, (-1.0, -1.0), math.pi / 4) == math.inf
    assert one(scene, (-1.0, 0.0), math.pi / 4) == math.inf


def test_parallel_wall_does_not_hide_the_wall_behind_it():
    scene = walls([[0, 0], [10, 0]], [[12, -1], [12, 1]])
    assert one(scene, (-5.0, 0.0), 0.0) == pytest.approx(17.0, abs=1e-12)


def test_origin_on_a_wall_ignores_that_wall():
    scene = walls([[0, -5], [0, 5]], [[4, -5], [4, 5]])
    assert one(scene, (0.0, 1.0), 0.0) == pytest.approx(4.0, abs=1e-12)
    assert one(scene, (0.0, 1.0), math.pi) == math.inf


# --- corners -----------------------------------------------------------------------------------


def test_nearest_wall_wins():
    scene = walls([[20, -5], [20, 5]], [[10, -5], [10, 5]], [[15, -5], [15, 5]])
    assert one(scene, (0, 0), 0.0) == pytest.approx(10.0, abs=1e-12)
    assert one(scene, (30, 0), math.pi) == pytest.approx(10.0, abs=1e-12)
    assert one(scene, (12, 0), 0.0) == pytest.approx(3.0, abs=1e-12)


def test_l_corner_nearest_wall_wins_on_each_side():
    scene = walls([[5, -5], [5, 5]], [[5, 5], [-5, 5]])
    d = 5.0 / math.cos(math.radians(30))
    assert one(scene, (0, 0), math.radians(30)) == pytest.approx(d, abs=1e-12)  # east wall
    assert one(scene, (0, 0), math.radians(60)) == pytest.approx(d, abs=1e-12)  # north wall
    assert one(scene, (0, 0), math.radians(45)) == pytest.approx(5 * math.sqrt(2), abs=1e-12)


def test_ray_aimed_at_a_shared_corner_does_not_leak():
    corner = np.array([3.0, 7.0])
    scene = walls([[3, -4], corner], [corner, [-6, 7]])
    rng = np.random.default_rng(11)
    origins = np.column_stack([rng.uniform(-5.0, 2.9, 3000), rng.uniform(-3.0, 6.9, 3000)])
    delta = corner - origins
    angles = np.arctan2(delta[:, 1], delta[:, 0])
    r = cast_rays(scene, origins, angles)
    assert np.all(np.isfinite(r))
    np.testing.assert_allclose(r, np.linalg.norm(delta, axis=1), atol=1e-10)
    for o, a, rr in zip(origins[:100], angles[:100], r[:100], strict=True):
        assert cast_ray_reference(scene, o, a) == pytest.approx(rr, abs=1e-9)


def test_rays_at_the_corners_of_a_closed_room_never_leak():
    corners = np.array([[0, 0], [12, 0], [12, 8], [0, 8]], dtype=float)
    scene = walls(*[[corners[i], corners[(i + 1) % 4]] for i in range(4)])
    rng = np.random.default_rng(12)
    origins = rng.uniform([0.5, 0.5], [11.5, 7.5], (500, 2))
    for c in corners:
        delta = c - origins
        r = cast_rays(scene, origins, np.arctan2(delta[:, 1], delta[:, 0]))
        np.testing.assert_allclose(r, np.linalg.norm(delta, axis=1), atol=1e-10)


# --- circles -----------------------------------------------------------------------------------


def test_circle_hit_is_at_the_front_surface():
    scene = circles([10.0, 0.0, 2.0])
    assert one(scene, (0, 0), 0.0) == pytest.approx(8.0, abs=1e-12)
    # Off-centre chord: the ray y = 1 meets the circle at x = 10 - sqrt(3).
    assert one(scene, (0, 1), 0.0) == pytest.approx(10.0 - math.sqrt(3.0), abs=1e-12)
    # Oblique approach along the line to the centre: distance d - r.
    d = math.hypot(6.0, 8.0)
    assert one(scene, (4, -8), math.atan2(8.0, 6.0)) == pytest.approx(d - 2.0, abs=1e-12)


def test_circle_tangent_ray_hits_at_the_tangent_point():
    scene = circles([10.0, 2.0, 2.0])
    # The ray y = 0 touches the circle at (10, 0).
    assert one(scene, (0, 0), 0.0) == pytest.approx(10.0, abs=1e-12)
    scene_v = circles([-3.0, 5.0, 3.0])
    # The ray x = 0 touches the circle at (0, 5); cos(pi/2) is not exactly 0, hence 1e-6.
    assert one(scene_v, (0.0, -1.0), math.pi / 2) == pytest.approx(6.0, abs=1e-6)


def test_ray_just_outside_the_circle_misses():
    scene = circles([10.0, 2.0 + 1e-6, 2.0])
    assert one(scene, (0, 0), 0.0) == math.inf


def test_scanner_inside_a_circle_hits_the_far_side():
    scene = circles([0.0, 0.0, 5.0])
    offset = 1.0
    origin = (offset, 0.0)
    assert one(scene, origin, 0.0) == pytest.approx(5.0 - offset, abs=1e-12)
    assert one(scene, origin, math.pi) == pytest.approx(5.0 + offset, abs=1e-12)
    assert one(scene, origin, math.pi / 2) == pytest.approx(math.sqrt(24.0), abs=1e-12)
    assert one(scene, (0.0, 0.0), 1.234) == pytest.approx(5.0, abs=1e-12)


def test_circle_behind_the_scanner_is_not_hit():
    scene = circles([10.0, 0.0, 2.0])
    assert one(scene, (0, 0), math.pi) == math.inf
    assert one(scene, (0, 0), math.pi / 2) == math.inf
    assert one(scene, (15, 0), 0.0) == math.inf


def test_circle_in_front_of_a_wall_shadows_it():
    scene = Scene2D(segments=[[[20, -10], [20, 10]]], circles=[[10.0, 0.0, 2.0]])
    assert one(scene, (0, 0), 0.0) == pytest.approx(8.0, abs=1e-12)
    assert one(scene, (0, 0), math.radians(20)) == pytest.approx(
        20 / math.cos(math.radians(20)), abs=1e-12
    )
    # Between circle and wall, looking at the wall.
    assert one(scene, (15, 0), 0.0) == pytest.approx(5.0, abs=1e-12)


# --- max range ---------------------------------------------------------------------------------


def test_beyond_max_range_is_no_return():
    scene = walls([[10, -5], [10, 5]])
    assert one(scene, (0, 0), 0.0, max_range=9.99) == math.inf
    assert one(scene, (0, 0), 0.0, max_range=10.0) == math.inf  # at max range counts as beyond
    assert one(scene, (0, 0), 0.0, max_range=10.01) == pytest.approx(10.0)
    far = circles([200.0, 0.0, 1.0])
    assert one(far, (0, 0), 0.0, max_range=100.0) == math.inf
    assert one(far, (0, 0), 0.0) == pytest.approx(199.0)


# --- shapes and bad input ----------------------------------------------------------------------


def test_shared_origin_and_per_ray_origins_agree():
    scene = builtin_scene("ant")
    angles = np.linspace(-math.pi, math.pi, 37)
    shared = cast_rays(scene, (3.0, 4.0), angles)
    per_ray = cast_rays(scene, np.tile([3.0, 4.0], (37, 1)), angles)
    assert shared.shape == (37,)
    np.testing.assert_array_equal(shared, per_ray)


def test_empty_ray_set():
    assert cast_rays(builtin_scene("hallway"), (1.0, 1.0), []).shape == (0,)


def test_does_not_modify_inputs():
    origins = np.array([[1.0, 1.0], [2.0, 1.0]])
    angles = np.array([0.0, 1.0])
    cast_rays(builtin_scene("hallway"), origins, angles)
    np.testing.assert_array_equal(origins, [[1.0, 1.0], [2.0, 1.0]])
    np.testing.assert_array_equal(angles, [0.0, 1.0])


@pytest.mark.parametrize(
    ("origins", "angles", "match"),
    [
        (np.zeros((3, 2)), np.zeros(2), r"origins with shape \(2,\) or \(2, 2\)"),
        (np.zeros((2, 3)), np.zeros(2), "origins with shape"),
        (np.zeros(3), np.zeros(2), "origins with shape"),
        ((0.0, 0.0), [0.0, math.nan], "finite ray origins and angles"),
        ((0.0, 0.0), [math.inf], "finite ray origins and angles"),
        ((math.nan, 0.0), [0.0], "finite ray origins and angles"),
    ],
)
def test_bad_input_raises(origins, angles, match):
    with pytest.raises(ValueError, match=match):
        cast_rays(builtin_scene("hallway"), origins, angles)


@pytest.mark.parametrize("max_range", [0.0, -1.0, math.nan])
def test_bad_max_range_raises(max_range):
    with pytest.raises(ValueError, match="max_range > 0"):
        cast_rays(builtin_scene("hallway"), (1.0, 1.0), [0.0], max_range)


# --- vectorized versus reference ---------------------------------------------------------------


def _compare(scene, origins, angles, max_range=math.inf):
    fast = cast_rays(scene, origins, angles, max_range)
    ref = np.array(
        [cast_ray_reference(scene, o, a, max_range) for o, a in zip(origins, angles, strict=True)]
    )
    np.testing.assert_array_equal(np.isinf(fast), np.isinf(ref))
    finite = np.isfinite(ref)
    np.testing.assert_allclose(fast[finite], ref[finite], rtol=1e-9, atol=1e-9)
    return fast


@pytest.mark.parametrize(("name", "seed"), [("room100", 1), ("ant", 2), ("hallway", 3)])
def test_vectorized_matches_reference_on_builtin_scenes(name, seed):
    scene = builtin_scene(name)
    xmin, ymin, xmax, ymax = scene.bounds()
    rng = np.random.default_rng(seed)
    n = 3000  # more than one block of 2048 rays
    origins = rng.uniform([xmin - 5, ymin - 5], [xmax + 5, ymax + 5], (n, 2))
    angles = rng.uniform(-math.pi, math.pi, n)
    fast = _compare(scene, origins, angles)
    assert np.count_nonzero(np.isfinite(fast)) > n // 4  # the test is not all misses
    _compare(scene, origins[:500], angles[:500], max_range=20.0)


def test_vectorized_matches_reference_with_grid_aligned_rays():
    scene = builtin_scene("ant")
    origins = np.array([[x, y] for x in (2.0, 10.5, 18.5, 22.5) for y in (2.0, 12.0, 14.0)])
    angles = np.radians(np.arange(0.0, 360.0, 0.5))
    o = np.repeat(origins, angles.size, axis=0)
    a = np.tile(angles, len(origins))
    _compare(scene, o, a)


# Coordinates on a micrometre grid and angles on a nanoradian grid (plus the exact special
# directions): exact alignments, shared end points and parallel walls still come up, but not
# absurd magnitudes such as 1e-308 m, which only probe float overflow.
coord = st.floats(min_value=-20.0, max_value=20.0).map(lambda v: round(v, 6))
point = st.tuples(coord, coord)
segment = st.tuples(point, point).filter(
    lambda s: math.hypot(s[1][0] - s[0][0], s[1][1] - s[0][1]) > 1e-3
)
circle = st.tuples(coord, coord, st.floats(min_value=0.05, max_value=8.0))
angle = st.one_of(
    st.floats(min_value=-math.pi, max_value=math.pi).map(lambda a: round(a, 9)),
    st.sampled_from([k * math.pi / 4 for k in range(-4, 5)]),
)


@given(
    segs=st.lists(segment, min_size=1, max_size=8),
    circs=st.lists(circle, max_size=3),
    rays=st.lists(st.tuples(point, angle), min_size=1, max_size=20),
    max_range=st.sampled_from([math.inf, 5.0, 25.0]),
)
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
def test_vectorized_matches_reference_on_random_scenes(segs, circs, rays, max_range):
    scene = Scene2D(segments=segs, circles=np.array(circs, dtype=float).reshape(-1, 3))
    origins = np.array([r[0] for r in rays])
    angles = np.array([r[1] for r in rays])
    # A hit within a hair of the origin sits on the t > 1e-9 cut-off, where the two
    # implementations' last-bit rounding may legitimately disagree; keep origins off the walls.
    assume(np.all(scene.distance_to_walls(origins) > 1e-6))
    fast = _compare(scene, origins, angles, max_range)
    # Every reported hit lies on the scene, inside max range.
    hit = np.isfinite(fast)
    assert np.all(fast[hit] < max_range)
    pts = origins[hit] + fast[hit, None] * np.column_stack([np.cos(angles), np.sin(angles)])[hit]
    assert np.all(scene.distance_to_walls(pts) < 1e-6)
