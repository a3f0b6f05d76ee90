"""Reference frames and planar rigid motions.

Conventions, stated once for the whole package:

* Angles are in radians. Headings and beam angles increase counter-clockwise.
* A 2D pose is ``(x, y, psi)``: position in metres in the navigation frame (x east, y north,
  the thesis's ENU frame seen from above) and heading ``psi`` counter-clockwise from +x.
* A pose ``T_a_b`` maps coordinates in frame ``b`` into frame ``a``: a point ``p_b`` seen in
  frame ``b`` is ``R(psi) @ p_b + (x, y)`` in frame ``a``. ``compose(T_a_b, T_b_c) = T_a_c``.
* ``relative(T_w_a, T_w_b) = T_a_b`` is the motion from ``a`` to ``b`` expressed in frame ``a``;
  this is what a scan matcher estimates between a reference scan ``a`` and a current scan ``b``.
* In 3D the navigation frame is East-North-Up and the body frame is x forward (the nose), y left,
  z up. Attitude is roll ``phi`` about x, pitch ``theta`` about y, yaw ``psi`` about z, applied
  as ``C_nav_body = Rz(psi) Ry(theta) Rx(phi)`` — the matrix of the thesis's eq 3.4. The thesis
  draws its body y axis to the right and z down; with y left and z up instead, yaw is the same
  counter-clockwise heading as in 2D and a level vehicle's scan plane is the nav x-y plane. A
  positive roll lowers the right side; a positive pitch lowers the nose.

All functions accept a single pose of shape ``(3,)`` or a stack of shape ``(..., 3)`` and
broadcast.
"""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi

__all__ = [
    "beam_end_points_nav",
    "check_attitudes",
    "check_poses",
    "compose",
    "inverse",
    "nav_from_body_dcm",
    "relative",
    "rotation_2d",
    "transform_points",
    "wrap_angle",
]


def wrap_angle(angle):
    """Wrap angles to the interval [-pi, pi).

    Parameters
    ----------
    angle : array_like
        Angles in radians, any shape.

    Returns
    -------
    numpy.ndarray or float
        The same angles in [-pi, pi).
    """
    if isinstance(angle, (float, int)):  # one angle (NumPy's float64 included): plain floats
        wrapped = (angle + math.pi) % TWO_PI - math.pi
        return -math.pi if wrapped >= math.pi else float(wrapped)
    wrapped = np.mod(np.asarray(angle, dtype=float) + np.pi, 2.0 * np.pi) - np.pi
    # np.mod can round a tiny negative sum up to exactly 2 pi, which would give +pi.
    wrapped = np.where(wrapped >= np.pi, -np.pi, wrapped)
    return wrapped if wrapped.ndim else float(wrapped)


def check_poses(poses, name="pose"):
    """Validate 2D poses and return them as a float array.

    Parameters
    ----------
    poses : array_like, shape (..., 3)
        Poses ``(x, y, psi)`` in metres and radians.
    name : str
        Name used in the error message.

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If the last axis is not of length 3 or any entry is not finite.
    """
    arr = np.asarray(poses, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"Expected {name} with shape (..., 3) as (x, y, psi), got {arr.shape}")
    finite = all(map(math.isfinite, arr.tolist())) if arr.ndim == 1 else np.isfinite(arr).all()
    if not finite:
        raise ValueError(f"Expected finite {name}, got non-finite values")
    return arr


def rotation_2d(psi):
    """Rotation matrices for headings ``psi``: the 2D DCM of the thesis's eq 3.6.

    Parameters
    ----------
    psi : array_like, shape (...)
        Angles in radians.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 2)
        ``[[cos, -sin], [sin, cos]]``: rotates body-frame vectors into the navigation frame.
    """
    psi = np.asarray(psi, dtype=float)
    if psi.ndim == 0:
        c, s = math.cos(psi), math.sin(psi)
        return np.array([[c, -s], [s, c]])
    c, s = np.cos(psi), np.sin(psi)
    return np.stack([np.stack([c, -s], axis=-1), np.stack([s, c], axis=-1)], axis=-2)


def compose(a_from_b, b_from_c):
    """Compose two poses: ``a_from_c = a_from_b o b_from_c``.

    Parameters
    ----------
    a_from_b, b_from_c : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    a = check_poses(a_from_b, "a_from_b")
    b = check_poses(b_from_c, "b_from_c")
    if a.ndim == 1 and b.ndim == 1:  # one pose each: the odometry loop's case, in plain floats
        (ax, ay, ap), (bx, by, bp) = a.tolist(), b.tolist()
        c, s = math.cos(ap), math.sin(ap)
        return np.array([ax + c * bx - s * by, ay + s * bx + c * by, wrap_angle(ap + bp)])
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = a[..., 0] + c * b[..., 0] - s * b[..., 1]
    y = a[..., 1] + s * b[..., 0] + c * b[..., 1]
    psi = wrap_angle(a[..., 2] + b[..., 2])
    return np.stack(np.broadcast_arrays(x, y, psi), axis=-1)


def inverse(a_from_b):
    """Invert poses: ``b_from_a``.

    Parameters
    ----------
    a_from_b : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    p = check_poses(a_from_b, "a_from_b")
    if p.ndim == 1:
        x, y, psi = p.tolist()
        c, s = math.cos(psi), math.sin(psi)
        return np.array([-c * x - s * y, s * x - c * y, wrap_angle(-psi)])
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    x = -c * p[..., 0] - s * p[..., 1]
    y = s * p[..., 0] - c * p[..., 1]
    return np.stack([x, y, wrap_angle(-p[..., 2])], axis=-1)


def relative(world_from_a, world_from_b):
    """Motion from pose ``a`` to pose ``b`` expressed in frame ``a``: ``a_from_b``.

    Parameters
    ----------
    world_from_a, world_from_b : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    return compose(inverse(world_from_a), world_from_b)


def transform_points(a_from_b, points_b):
    """Map points from frame ``b`` into frame ``a``.

    Parameters
    ----------
    a_from_b : array_like, shape (3,)
        One pose.
    points_b : array_like, shape (n, 2)
        Points in metres in frame ``b``.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
    """
    pose = check_poses(a_from_b, "a_from_b")
    if pose.shape != (3,):
        raise ValueError(f"Expected one pose with shape (3,), got {pose.shape}")
    pts = np.asarray(points_b, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"Expected points with shape (n, 2), got {pts.shape}")
    return pts @ rotation_2d(pose[2]).T + pose[:2]


def check_attitudes(attitudes, name="attitude"):
    """Validate attitudes ``(roll, pitch, yaw)`` in radians, shape (..., 3).

    Raises
    ------
    ValueError
        If the last axis is not of length 3 or any entry is not finite.
    """
    arr = np.asarray(attitudes, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(
            f"Expected {name} with shape (..., 3) as (roll, pitch, yaw), got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"Expected finite {name}, got non-finite values")
    return arr


def nav_from_body_dcm(roll, pitch, yaw):
    """Direction cosine matrix from the body to the navigation frame (thesis eq 3.4).

    ``C = Rz(yaw) @ Ry(pitch) @ Rx(roll)``; a body-frame vector ``v_b`` is ``C @ v_b`` in the
    navigation frame.

    Parameters
    ----------
    roll, pitch, yaw : array_like, shape (...)
        Radians; broadcast together.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    phi, theta, psi = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (roll, pitch, yaw)))
    check_attitudes(np.stack([phi, theta, psi], axis=-1))
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    rows = [
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def beam_end_points_nav(positions, attitudes, body_points) -> np.ndarray:
    """Body-frame points in the navigation frame (thesis eq 3.5).

    ``X_n = C_nav_body(roll, pitch, yaw) @ X_b1 + X_b0``: the DCM of eq 3.4 at the vehicle's
    attitude applied to the point ``X_b1`` (a beam's end point, or the scanner's mounting
    point) in the body frame, plus the body origin ``X_b0`` in the navigation frame.

    Parameters
    ----------
    positions : array_like, shape (..., 3)
        Body origins ``X_b0`` in metres, navigation frame (East, North, Up).
    attitudes : array_like, shape (..., 3)
        ``(roll, pitch, yaw)`` in radians.
    body_points : array_like, shape (..., 3)
        Points ``X_b1`` in metres, body frame (x forward, y left, z up).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        Metres, navigation frame; the three inputs broadcast together.

    Raises
    ------
    ValueError
        If a last axis is not of length 3 or any value is not finite.
    """
    origin = np.asarray(positions, dtype=float)
    point = np.asarray(body_points, dtype=float)
    for name, arr in (("positions", origin), ("body_points", point)):
        if arr.ndim == 0 or arr.shape[-1] != 3:
            raise ValueError(f"Expected {name} with shape (..., 3) as (x, y, z), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"Expected finite {name}, got non-finite values")
    att = check_attitudes(attitudes, "attitudes")
    dcm = nav_from_body_dcm(att[..., 0], att[..., 1], att[..., 2])
    return np.einsum("...ij,...j->...i", dcm, point) + origin
