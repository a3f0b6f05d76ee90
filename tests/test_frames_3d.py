"""The 3D frames of the thesis: the DCM of eq 3.4, beam end points of eq 3.5, the 2D DCM of eq 3.6.

Conventions (ladar_core.frames): navigation frame East-North-Up, body x forward, y left, z up;
``C = Rz(yaw) Ry(pitch) Rx(roll)``; positive roll lowers the right side, positive pitch lowers
the nose. The expected vectors below are worked out by hand from those statements.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.frames import beam_end_points_nav, nav_from_body_dcm, rotation_2d

X, Y, Z = np.eye(3)
DEG = math.pi / 180.0


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# --- eq 3.4: hand-worked rotations -------------------------------------------------------------


@pytest.mark.parametrize(
    ("attitude_deg", "body", "nav"),
    [
        # yaw 90 deg turns the nose from east to north; the left side then points west
        ((0, 0, 90), X, Y),
        ((0, 0, 90), Y, -X),
        ((0, 0, 90), Z, Z),
        # roll 90 deg: the left side goes up, the right side down, the top points right (-y)
        ((90, 0, 0), Y, Z),
        ((90, 0, 0), -Y, -Z),
        ((90, 0, 0), Z, -Y),
        ((90, 0, 0), X, X),
        # pitch 90 deg: the nose goes down, the top points forward
        ((0, 90, 0), X, -Z),
        ((0, 90, 0), Z, X),
        ((0, 90, 0), Y, Y),
        # roll first, then yaw: the top (rolled to -y) is yawed to +x
        ((90, 0, 90), Z, X),
        ((90, 0, 90), Y, Z),
        # pitch first, then yaw: the nose stays down, the top (pitched to +x) yawed to +y
        ((0, 90, 90), X, -Z),
        ((0, 90, 90), Z, Y),
        # roll then pitch (Ry Rx, not Rx Ry): the left side, rolled up to +z, is pitched to +x
        ((90, 90, 0), Y, X),
        # yaw 180 deg: nose west, left side south
        ((0, 0, 180), X, -X),
        ((0, 0, 180), Y, -Y),
    ],
)
def test_dcm_maps_body_axes_as_worked_by_hand(attitude_deg, body, nav):
    roll, pitch, yaw = (a * DEG for a in attitude_deg)
    np.testing.assert_allclose(nav_from_body_dcm(roll, pitch, yaw) @ body, nav, atol=1e-15)


def test_pitch_30_deg_tilts_the_nose_down_by_30_deg():
    forward = nav_from_body_dcm(0.0, 30 * DEG, 0.0) @ X
    np.testing.assert_allclose(forward, [math.sqrt(3) / 2, 0.0, -0.5], atol=1e-15)


def test_roll_30_deg_lowers_the_right_side_by_30_deg():
    right = nav_from_body_dcm(30 * DEG, 0.0, 0.0) @ -Y
    np.testing.assert_allclose(right, [0.0, -math.sqrt(3) / 2, -0.5], atol=1e-15)


def test_dcm_is_the_product_of_elementary_rotations():
    rng = np.random.default_rng(1)
    for roll, pitch, yaw in rng.uniform(-math.pi, math.pi, (20, 3)):
        expected = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
        np.testing.assert_allclose(nav_from_body_dcm(roll, pitch, yaw), expected, atol=1e-15)


def test_dcm_matches_the_entries_printed_as_eq_3_4():
    phi, theta, psi = 7 * DEG, -4 * DEG, 123 * DEG
    cf, sf, ct, st, cp, sp = (
        math.cos(phi),
        math.sin(phi),
        math.cos(theta),
        math.sin(theta),
        math.cos(psi),
        math.sin(psi),
    )
    thesis = np.array(
        [
            [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf],
        ]
    )
    np.testing.assert_allclose(nav_from_body_dcm(phi, theta, psi), thesis, atol=1e-15)


def test_dcm_is_a_proper_rotation_and_broadcasts():
    rng = np.random.default_rng(2)
    att = rng.uniform(-math.pi, math.pi, (4, 5, 3))
    dcm = nav_from_body_dcm(att[..., 0], att[..., 1], att[..., 2])
    assert dcm.shape == (4, 5, 3, 3)
    np.testing.assert_allclose(
        dcm @ np.swapaxes(dcm, -1, -2), np.broadcast_to(np.eye(3), dcm.shape), atol=1e-14
    )
    np.testing.assert_allclose(np.linalg.det(dcm), 1.0, atol=1e-14)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_dcm_rejects_non_finite_attitudes(bad):
    with pytest.raises(ValueError, match="finite"):
        nav_from_body_dcm(0.0, bad, 0.0)


# --- eq 3.5: beam end points in the navigation frame -------------------------------------------


def test_beam_end_point_of_a_yawed_vehicle():
    # yaw 90 deg: a 10 m beam along the nose ends 10 m north of the body origin
    end = beam_end_points_nav([1.0, 2.0, 3.0], [0.0, 0.0, 90 * DEG], [10.0, 0.0, 0.0])
    np.testing.assert_allclose(end, [1.0, 12.0, 3.0], atol=1e-14)


def test_beam_end_point_of_a_pitched_and_yawed_vehicle():
    # pitch 30 deg then yaw 90 deg: forward 10 m becomes 8.66 m north and 5 m down
    end = beam_end_points_nav([1.0, 2.0, 3.0], [0.0, 30 * DEG, 90 * DEG], [10.0, 0.0, 0.0])
    np.testing.assert_allclose(end, [1.0, 2.0 + 5 * math.sqrt(3), -2.0], atol=1e-14)


def test_beam_end_point_of_a_rolled_vehicle():
    # roll 90 deg: a point 2 m to the left ends up 2 m above the body origin
    end = beam_end_points_nav([0.0, 0.0, 1.0], [90 * DEG, 0.0, 0.0], [0.0, 2.0, 0.0])
    np.testing.assert_allclose(end, [0.0, 0.0, 3.0], atol=1e-15)


def test_beam_end_points_broadcast_and_equal_the_dcm_product():
    rng = np.random.default_rng(3)
    positions = rng.normal(0, 10, (6, 3))
    attitudes = rng.uniform(-0.5, 0.5, (6, 3))
    body = rng.normal(0, 5, (6, 3))
    ends = beam_end_points_nav(positions, attitudes, body)
    for p, a, b, e in zip(positions, attitudes, body, ends, strict=True):
        np.testing.assert_allclose(e, nav_from_body_dcm(*a) @ b + p, atol=1e-12)
    one_point = beam_end_points_nav(positions, attitudes, [1.0, 0.0, 0.0])
    assert one_point.shape == (6, 3)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"positions": [0, 0], "attitudes": [0, 0, 0], "body_points": [1, 0, 0]}, "positions"),
        ({"positions": [0, 0, 0], "attitudes": [0, 0, 0], "body_points": [1, 0]}, "body_points"),
        (
            {"positions": [0, 0, 0], "attitudes": [0, math.nan, 0], "body_points": [1, 0, 0]},
            "finite attitudes",
        ),
        (
            {"positions": [0, math.inf, 0], "attitudes": [0, 0, 0], "body_points": [1, 0, 0]},
            "finite positions",
        ),
    ],
)
def test_beam_end_points_validate(kwargs, match):
    with pytest.raises(ValueError, match=match):
        beam_end_points_nav(**kwargs)


# --- eq 3.6: the 2D DCM ------------------------------------------------------------------------


def test_rotation_2d_is_the_yaw_block_of_eq_3_4():
    for psi in np.linspace(-math.pi, math.pi, 13):
        np.testing.assert_allclose(
            rotation_2d(psi), nav_from_body_dcm(0.0, 0.0, psi)[:2, :2], atol=1e-15
        )


def test_rotation_2d_turns_body_x_to_north_at_90_deg():
    # eq 3.6: [x_n, y_n] = [[cos, -sin], [sin, cos]] [x_b, y_b]
    np.testing.assert_allclose(rotation_2d(math.pi / 2) @ [1.0, 0.0], [0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(rotation_2d(math.pi / 2) @ [0.0, 1.0], [-1.0, 0.0], atol=1e-15)
