"""Tests for ladar_core.frames: angle wrapping, pose algebra and point transforms."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ladar_core.frames import (
    check_poses,
    compose,
    inverse,
    relative,
    rotation_2d,
    transform_points,
    wrap_angle,
)

coord = st.floats(min_value=-100.0, max_value=100.0, allow_nan=False, allow_subnormal=False)
heading = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False, allow_subnormal=False)
poses = st.tuples(coord, coord, heading).map(np.array)


def assert_pose_close(actual, expected, tol=1e-9):
    """Positions equal to ``tol`` and headings equal modulo 2 pi."""
    actual, expected = np.asarray(actual), np.asarray(expected)
    np.testing.assert_allclose(actual[..., :2], expected[..., :2], atol=tol, rtol=0)
    np.testing.assert_allclose(np.cos(actual[..., 2]), np.cos(expected[..., 2]), atol=tol, rtol=0)
    np.testing.assert_allclose(np.sin(actual[..., 2]), np.sin(expected[..., 2]), atol=tol, rtol=0)


# --- wrap_angle ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("angle", "expected"),
    [
        (0.0, 0.0),
        (math.pi, -math.pi),
        (-math.pi, -math.pi),
        (1.5 * math.pi, -0.5 * math.pi),
        (-1.5 * math.pi, 0.5 * math.pi),
        (2.0 * math.pi, 0.0),
        (7.0, 7.0 - 2.0 * math.pi),
        (-7.0, -7.0 + 2.0 * math.pi),
        (3.0 * math.pi, -math.pi),
    ],
)
def test_wrap_angle_known_values(angle, expected):
    assert wrap_angle(angle) == pytest.approx(expected, abs=1e-12)


def test_wrap_angle_scalar_gives_float_and_array_keeps_shape():
    assert isinstance(wrap_angle(4.0), float)
    out = wrap_angle(np.array([[4.0, -4.0], [0.5, 10.0]]))
    assert isinstance(out, np.ndarray)
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out[0], [4.0 - 2 * math.pi, -4.0 + 2 * math.pi])


@given(st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_subnormal=False))
def test_wrap_angle_is_equivalent_modulo_two_pi_and_in_range(angle):
    w = wrap_angle(angle)
    assert -math.pi <= w <= math.pi
    # Same direction: equal modulo 2 pi.
    assert math.cos(w) == pytest.approx(math.cos(angle), abs=1e-9)
    assert math.sin(w) == pytest.approx(math.sin(angle), abs=1e-9)


@pytest.mark.parametrize("as_array", [False, True])
def test_wrap_angle_never_returns_plus_pi(as_array):
    """The documented interval is half-open, [-pi, pi): +pi itself must never come out.

    Angles a hair below -pi make ``np.mod(angle + pi, 2 pi)`` round up to exactly 2 pi, so the
    result is +pi (package bug at the time of writing).
    """
    angle = np.nextafter(-math.pi, -math.inf)  # -3.1415926535897936, the float just below -pi
    w = wrap_angle(np.array([angle]) if as_array else float(angle))
    w = float(np.asarray(w).reshape(-1)[0])
    assert -math.pi <= w < math.pi, f"wrap_angle({angle!r}) = {w!r} is outside [-pi, pi)"


def test_wrap_angle_leaves_angles_in_range_unchanged():
    angles = np.linspace(-math.pi, math.pi, 101)[:-1]
    np.testing.assert_allclose(wrap_angle(angles), angles, atol=1e-15)


# --- check_poses and rotation_2d ---------------------------------------------------------------


def test_check_poses_returns_float_array():
    out = check_poses([1, 2, 3])
    assert out.dtype == float
    np.testing.assert_array_equal(out, [1.0, 2.0, 3.0])
    assert check_poses(np.zeros((4, 5, 3))).shape == (4, 5, 3)


@pytest.mark.parametrize("bad", [[1.0, 2.0], 3.0, np.zeros((3, 2))])
def test_check_poses_rejects_wrong_shape(bad):
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        check_poses(bad, "thing")


@pytest.mark.parametrize("bad", [[1.0, math.nan, 0.0], [0.0, 0.0, math.inf]])
def test_check_poses_rejects_non_finite(bad):
    with pytest.raises(ValueError, match="finite thing"):
        check_poses(bad, "thing")


def test_rotation_2d_quarter_turn_and_shape():
    r = rotation_2d(math.pi / 2)
    np.testing.assert_allclose(r, [[0.0, -1.0], [1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(r @ [1.0, 0.0], [0.0, 1.0], atol=1e-15)
    stack = rotation_2d(np.zeros((4, 2)))
    assert stack.shape == (4, 2, 2, 2)


@given(heading)
def test_rotation_2d_is_a_proper_rotation(psi):
    r = rotation_2d(psi)
    np.testing.assert_allclose(r @ r.T, np.eye(2), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)


# --- hand-worked examples ----------------------------------------------------------------------


def test_transform_points_hand_worked():
    pose = (1.0, 2.0, math.radians(90.0))
    out = transform_points(pose, [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [2.0, 3.0]])
    # Body x axis points north, body y axis points west.
    np.testing.assert_allclose(out, [[1.0, 3.0], [0.0, 2.0], [1.0, 2.0], [-2.0, 4.0]], atol=1e-12)


def test_compose_hand_worked():
    # Drive 3 m forward while heading north from (1, 2), then turn 90 deg left.
    out = compose((1.0, 2.0, math.pi / 2), (3.0, 0.0, math.pi / 2))
    np.testing.assert_allclose(out, [1.0, 5.0, -math.pi], atol=1e-12)


def test_inverse_hand_worked():
    # b_from_a for a_from_b = (1, 2, 90 deg): the origin of a seen from b is R(-90)(-1, -2).
    np.testing.assert_allclose(inverse((1.0, 2.0, math.pi / 2)), [-2.0, 1.0, -math.pi / 2])


def test_relative_hand_worked():
    # b is 1 m ahead of a along a's heading (north): 1 m forward in a's frame.
    np.testing.assert_allclose(
        relative((0.0, 0.0, math.pi / 2), (0.0, 1.0, math.pi / 2)), [1.0, 0.0, 0.0], atol=1e-15
    )
    np.testing.assert_allclose(
        relative((1.0, 0.0, 0.0), (2.0, 1.0, math.pi / 2)), [1.0, 1.0, math.pi / 2], atol=1e-15
    )


def test_compose_wraps_heading():
    out = compose((0.0, 0.0, 3.0), (0.0, 0.0, 3.0))
    assert out[2] == pytest.approx(6.0 - 2 * math.pi)


def test_compose_broadcasts_a_stack_against_one_pose():
    rng = np.random.default_rng(1)
    stack = np.column_stack([rng.uniform(-5, 5, (6, 2)), rng.uniform(-3, 3, 6)])
    one = np.array([0.5, -1.5, 0.7])
    out = compose(stack, one)
    assert out.shape == (6, 3)
    for row, res in zip(stack, out, strict=True):
        np.testing.assert_allclose(res, compose(row, one), atol=1e-12)
    assert compose(one, stack).shape == (6, 3)


def test_transform_points_rejects_bad_shapes():
    with pytest.raises(ValueError, match="one pose"):
        transform_points(np.zeros((2, 3)), [[0.0, 0.0]])
    with pytest.raises(ValueError, match=r"points with shape \(n, 2\)"):
        transform_points((0.0, 0.0, 0.0), [1.0, 2.0])
    with pytest.raises(ValueError, match=r"points with shape \(n, 2\)"):
        transform_points((0.0, 0.0, 0.0), np.zeros((4, 3)))


# --- identities (property tests) ---------------------------------------------------------------


@given(poses)
def test_compose_with_inverse_is_identity(p):
    assert_pose_close(compose(p, inverse(p)), [0.0, 0.0, 0.0])
    assert_pose_close(compose(inverse(p), p), [0.0, 0.0, 0.0])


@given(poses)
def test_inverse_is_an_involution(p):
    assert_pose_close(inverse(inverse(p)), p)


@given(poses, poses, poses)
@settings(max_examples=50)
def test_compose_is_associative(a, b, c):
    assert_pose_close(compose(compose(a, b), c), compose(a, compose(b, c)), tol=1e-8)


@given(poses, poses)
def test_inverse_of_composition_reverses_order(a, b):
    assert_pose_close(inverse(compose(a, b)), compose(inverse(b), inverse(a)), tol=1e-8)


@given(poses, poses)
def test_relative_undoes_compose(world_from_a, a_from_b):
    world_from_b = compose(world_from_a, a_from_b)
    assert_pose_close(relative(world_from_a, world_from_b), a_from_b, tol=1e-8)
    assert_pose_close(compose(world_from_a, relative(world_from_a, world_from_b)), world_from_b)


@given(poses, poses)
def test_relative_of_swapped_poses_is_the_inverse(a, b):
    assert_pose_close(relative(b, a), inverse(relative(a, b)), tol=1e-8)


@given(poses, poses)
@settings(max_examples=50)
def test_transform_points_respects_composition(a, b):
    pts = np.random.default_rng(7).uniform(-10, 10, (5, 2))
    direct = transform_points(compose(a, b), pts)
    chained = transform_points(a, transform_points(b, pts))
    np.testing.assert_allclose(direct, chained, atol=1e-9)
    np.testing.assert_allclose(
        transform_points(inverse(a), transform_points(a, pts)), pts, atol=1e-9
    )


@given(poses)
def test_transform_points_preserves_distances(p):
    pts = np.random.default_rng(3).uniform(-10, 10, (4, 2))
    out = transform_points(p, pts)
    d_in = np.linalg.norm(pts[:, None] - pts[None], axis=-1)
    d_out = np.linalg.norm(out[:, None] - out[None], axis=-1)
    np.testing.assert_allclose(d_out, d_in, atol=1e-9)


@given(poses)
def test_outputs_have_wrapped_headings(p):
    for out in (inverse(p), compose(p, p), relative(p, np.zeros(3))):
        assert -math.pi <= out[2] <= math.pi


def test_one_pose_gives_what_the_batched_poses_give():
    rng = np.random.default_rng(3)
    a = np.column_stack([rng.normal(0, 5, (50, 2)), rng.uniform(-4, 4, 50)])
    b = np.column_stack([rng.normal(0, 5, (50, 2)), rng.uniform(-4, 4, 50)])
    batched, inverted = compose(a, b), inverse(a)
    for i in range(50):
        np.testing.assert_allclose(compose(a[i], b[i]), batched[i], atol=1e-12)
        np.testing.assert_allclose(inverse(a[i]), inverted[i], atol=1e-12)
        assert -math.pi <= compose(a[i], b[i])[2] < math.pi
    np.testing.assert_allclose(rotation_2d(0.7), rotation_2d(np.array([0.7]))[0], atol=1e-15)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_one_non_finite_pose_is_refused(bad):
    with pytest.raises(ValueError, match="finite"):
        compose((0.0, bad, 0.0), (1.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="finite"):
        inverse((0.0, 0.0, bad))
