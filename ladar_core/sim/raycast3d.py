"""Vectorized 3D ray casting against bounded planes, the floor, the ceiling and cylinders.

Every ray is ``origin + t d`` with ``d`` a unit vector and ``t > 0``; its range is the smallest
``t`` at which it meets a bounded plane (its plane inside its box), the floor, the ceiling or a
vertical cylinder between them, or ``inf`` when it meets nothing closer than the maximum range.
As in :mod:`ladar_core.sim.raycast`, the computation is vectorized over rays *and* primitives, in
blocks of rays small enough for a block against all primitives to stay in cache.

The scan plane is the body x-y plane: beam ``a`` points along ``(cos a, sin a, 0)`` in the body
frame, turned into the navigation frame by the attitude's DCM (eq 3.4), so that a tilted
vehicle's beams go up on one side and down on the other and, far enough, reach the floor or the
ceiling (:func:`beam_directions`).

Edge cases, by definition (as in 2D):

* a ray parallel to a plane (``|n . d| <= 1e-12``, including one lying in it) does not hit it;
  a vertical ray does not hit a cylinder's side;
* a ray through a plane's boundary hits it: the box is tested with a 1e-9 m tolerance, so two
  walls meeting at a corner leave no crack;
* a ray tangent to a cylinder hits it; a ray starting inside one hits it from inside;
* a ray starting on a surface does not see it: a plane passing within 1e-9 m of the origin is
  ignored for that ray, and so are cylinder hits at ``t <= 1e-9`` m.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from ..frames import check_attitudes, check_poses, nav_from_body_dcm
from .scene3d import Scene3D

__all__ = ["beam_directions", "cast_rays_3d"]

_MIN_T = 1e-9
_BOX_TOLERANCE = 1e-9
_PARALLEL = 1e-12
_UNIT_TOLERANCE = 1e-6
_BLOCK_PAIRS = 1 << 14
"""Ray-primitive pairs per block: 128 kB per (P, b) temporary, a few of them in cache at once."""


def beam_directions(
    attitudes, beam_angles, sensor_pose=(0.0, 0.0, 0.0), *, per_beam: bool = False
) -> np.ndarray:
    """Navigation-frame unit directions of the beams of a line scanner.

    Beam ``a`` of a scanner mounted with yaw offset ``psi_s`` points along
    ``(cos(a + psi_s), sin(a + psi_s), 0)`` in the body frame (the scan plane is the body x-y
    plane); the attitude's DCM ``C = Rz(yaw) Ry(pitch) Rx(roll)`` (eq 3.4) turns it into the
    navigation frame.

    Parameters
    ----------
    attitudes : array_like, shape (..., 3)
        ``(roll, pitch, yaw)`` in radians: one attitude, or one per scan. With
        ``per_beam=True``, shape ``(..., n, 3)``: one attitude per beam (the attitude changing
        during the scan).
    beam_angles : array_like, shape (n,)
        Beam angles in the sensor frame, radians.
    sensor_pose : array_like, shape (3,)
        Scanner pose in the body frame ``(x, y, psi)``; only the yaw offset ``psi`` matters
        for directions.
    per_beam : bool
        Whether ``attitudes`` holds one attitude per beam along its second-to-last axis.

    Returns
    -------
    numpy.ndarray, shape (..., n, 3)
        Unit vectors.

    Raises
    ------
    ValueError
        On non-finite attitudes or angles, or wrong shapes.
    """
    att = check_attitudes(attitudes, "attitudes")
    angles = np.asarray(beam_angles, dtype=float)
    if angles.ndim != 1 or not np.all(np.isfinite(angles)):
        raise ValueError(f"Expected finite beam angles with shape (n,), got {angles.shape}")
    mount = check_poses(sensor_pose, "sensor_pose")
    if mount.shape != (3,):
        raise ValueError(f"Expected sensor_pose with shape (3,), got {mount.shape}")
    if per_beam and (att.ndim < 2 or att.shape[-2] != angles.size):
        raise ValueError(
            f"Expected per-beam attitudes with shape (..., {angles.size}, 3), got {att.shape}"
        )
    dcm = nav_from_body_dcm(att[..., 0], att[..., 1], att[..., 2])
    return _directions_from_dcm(dcm if per_beam else dcm[..., None, :, :], angles + mount[2])


def _directions_from_dcm(dcm: np.ndarray, body_angles: np.ndarray) -> np.ndarray:
    """``C @ (cos a, sin a, 0)`` for DCMs (..., n or 1, 3, 3) and body-frame angles (n,)."""
    return (
        dcm[..., :, 0] * np.cos(body_angles)[:, None]
        + dcm[..., :, 1] * np.sin(body_angles)[:, None]
    )


class _PlaneTerms:
    """Per-plane constants of the ray-plane intersection, computed once per scene.

    A ray ``o + t d`` meets the plane ``n . x = k`` at ``t = (k - n . o) / (n . d)``; the
    hit counts when ``o + t d`` lies in the plane's box, widened by the tolerance. Arrays are
    laid out as columns (P, 1) so that a block of rays lies along the second, contiguous axis.

    For one origin shared by all rays, every condition is linear in ``d``. With ``q = n / num``
    (``num = k - n . o``) the hit is at ``t = 1 / s``, ``s = q . d``, and the box bound
    ``lo <= o_i + t d_i`` becomes ``((lo - o_i) q - e_i) . d <= 0`` (``s > 0``), likewise
    ``(e_i - (hi - o_i) q) . d <= 0`` for ``hi``. One matrix product then evaluates all of
    them. Bounds across which a plane is perpendicular (a wall's own axis) always hold and are
    left out: ``bound_index`` lists each plane's remaining ones (of lower x, y, z, upper x, y,
    z), padded by repeating the first.
    """

    def __init__(self, scene: Scene3D):
        planes = scene.bounded_planes
        self.count = len(planes)
        self.normals = planes.normals  # (P, 3)
        self.offsets = planes.offsets
        lower = planes.boxes[:, 0, :] - _BOX_TOLERANCE
        upper = planes.boxes[:, 1, :] + _BOX_TOLERANCE
        self.lower_cols = lower.T[:, :, None]  # (3, P, 1)
        self.upper_cols = upper.T[:, :, None]
        needed = np.tile(np.abs(planes.normals) < 1.0, 2)  # (P, 6)
        width = int(needed.sum(axis=1).max())
        order = np.argsort(~needed, axis=1, kind="stable")[:, :width]
        taken = np.take_along_axis(needed, order, axis=1)
        self.bound_index = np.where(taken, order, order[:, :1])  # (P, R)
        self.bound_axis = self.bound_index % 3
        sign = np.where(self.bound_index < 3, 1.0, -1.0)
        self.signed_bounds = sign * np.take_along_axis(
            np.concatenate([lower, upper], axis=1), self.bound_index, axis=1
        )
        self.sign = sign
        self.signed_axes = sign[..., None] * np.eye(3)[self.bound_axis]  # (P, R, 3)


class _CylinderTerms:
    """Vertical cylinders ``(cx, cy, r)`` as columns (C, 1), between the floor and the ceiling
    widened by the tolerance."""

    def __init__(self, scene: Scene3D):
        self.count = len(scene.cylinders)
        self.cx, self.cy, self.radius = scene.cylinders.T[:, :, None]
        self.r2 = self.radius * self.radius
        self.zmin = scene.floor - _BOX_TOLERANCE
        self.zmax = scene.ceiling + _BOX_TOLERANCE


_TERMS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _terms(scene: Scene3D) -> tuple[_PlaneTerms, _CylinderTerms]:
    """The constants of ``scene``, computed on first use (scenes are immutable)."""
    terms = _TERMS.get(scene)
    if terms is None:
        terms = _TERMS[scene] = (_PlaneTerms(scene), _CylinderTerms(scene))
    return terms


def _check_rays(origins, directions):
    d = np.asarray(directions, dtype=float)
    if d.ndim != 2 or d.shape[1] != 3:
        raise ValueError(f"Expected directions with shape (B, 3), got {d.shape}")
    o = np.asarray(origins, dtype=float)
    if o.shape != (3,) and o.shape != d.shape:
        raise ValueError(f"Expected origins with shape (3,) or {d.shape}, got {o.shape}")
    if not (np.all(np.isfinite(o)) and np.all(np.isfinite(d))):
        raise ValueError("Expected finite ray origins and directions")
    d_t = np.ascontiguousarray(d.T)  # (3, B): each coordinate a contiguous row
    if d.size and np.max(np.abs(d_t[0] ** 2 + d_t[1] ** 2 + d_t[2] ** 2 - 1.0)) > _UNIT_TOLERANCE:
        raise ValueError("Expected unit ray directions (|d| = 1)")
    o_t = o if o.ndim == 1 else np.ascontiguousarray(o.T)
    return o_t, d_t


def cast_rays_3d(scene: Scene3D, origins, directions, max_range: float = math.inf) -> np.ndarray:
    """Ranges from ``origins`` along ``directions`` to the nearest surface of ``scene``.

    Parameters
    ----------
    scene : Scene3D
    origins : array_like, shape (3,) or (B, 3)
        Ray origins in metres, navigation frame; one origin is shared by all rays.
    directions : array_like, shape (B, 3)
        Unit ray directions in the navigation frame (see :func:`beam_directions`).
    max_range : float
        Hits at or beyond this range (metres) are "no return".

    Returns
    -------
    numpy.ndarray, shape (B,)
        Ranges in metres; ``inf`` where the ray hits nothing within ``max_range``.

    Raises
    ------
    ValueError
        On mismatched shapes, non-finite origins or directions, directions that are not unit
        vectors, or a non-positive ``max_range``.
    """
    o_t, d_t = _check_rays(origins, directions)
    if not max_range > 0:
        raise ValueError(f"Expected max_range > 0, got {max_range!r}")
    planes, cylinders = _terms(scene)
    count = d_t.shape[1]
    block = max(64, _BLOCK_PAIRS // (planes.count + cylinders.count))
    shared = o_t.ndim == 1
    if shared:
        rows, lower_s = _shared_origin_rows(planes, o_t)
    out = np.empty(count)
    with np.errstate(divide="ignore", invalid="ignore"):
        for lo in range(0, count, block):
            hi = min(lo + block, count)
            d = d_t[:, lo:hi]
            if shared:
                best = _cast_planes_shared(rows, lower_s, planes.count, d)
            else:
                best = _cast_planes(planes, o_t[:, lo:hi], d)
            if cylinders.count:
                o = o_t if shared else o_t[:, lo:hi]
                np.minimum(best, _cast_cylinders(cylinders, o, d), out=best)
            out[lo:hi] = best
    out[out >= max_range] = math.inf
    return out


def _shared_origin_rows(planes: _PlaneTerms, o):
    """The linear forms of :class:`_PlaneTerms` for origin ``o`` (3,): rows ``(1 + R) P`` by 3
    (first the ``q`` of every plane, then bound ``r`` of every plane for each ``r``), and the
    smallest ``s`` (P, 1) that is a hit (``n . d`` beyond the parallel threshold)."""
    num = planes.offsets - planes.normals @ o
    off_plane = np.abs(num) > _MIN_T  # the origin on a plane: that plane is ignored
    inv = np.divide(1.0, num, out=np.zeros_like(num), where=off_plane)
    q = planes.normals * inv[:, None]
    bounds = planes.signed_bounds - planes.sign * o[planes.bound_axis]  # (P, R)
    bound_rows = bounds[..., None] * q[:, None, :] - planes.signed_axes  # (P, R, 3)
    rows = np.concatenate([q[None], bound_rows.transpose(1, 0, 2)]).reshape(-1, 3)
    lower_s = np.where(off_plane, _PARALLEL * np.abs(inv), math.inf)[:, None]
    return rows, lower_s


def _cast_planes_shared(rows, lower_s, count: int, d) -> np.ndarray:
    """Nearest bounded-plane hit per ray from one origin, shape (b,); ``d`` is (3, b)."""
    forms = (rows @ d).reshape(-1, count, d.shape[1])  # (1 + R, P, b)
    s = forms[0]
    hit = forms[1:].max(axis=0) <= 0.0
    hit &= s > lower_s
    return 1.0 / np.where(hit, s, 0.0).max(axis=0)


def _cast_planes(planes: _PlaneTerms, o, d) -> np.ndarray:
    """Nearest bounded-plane hit per ray, one origin per ray, shape (b,); ``o`` and ``d`` are
    (3, b)."""
    num = planes.offsets[:, None] - planes.normals @ o  # (P, b)
    denom = planes.normals @ d
    hit = np.abs(num) > _MIN_T  # the origin on a plane: that plane is ignored
    hit &= np.abs(denom) > _PARALLEL
    t = num / denom
    hit &= t > 0.0
    coordinate = np.empty_like(t)
    for axis in range(3):  # over the three coordinates, not over primitives
        np.multiply(t, d[axis], out=coordinate)
        coordinate += o[axis]
        hit &= coordinate >= planes.lower_cols[axis]
        hit &= coordinate <= planes.upper_cols[axis]
    return np.where(hit, t, math.inf).min(axis=0)


def _cast_cylinders(cyl: _CylinderTerms, o, d) -> np.ndarray:
    """Nearest cylinder hit per ray, shape (b,).

    In the horizontal plane the ray is ``f + t h`` relative to the axis (``h = (dx, dy)``,
    not unit): ``|f + t h|^2 = r^2`` gives ``t = (-b -+ sqrt(b^2 - a c)) / a`` with
    ``a = h . h``, ``b = f . h``, ``c = f . f - r^2``; a root counts when its height lies
    between the floor and the ceiling.
    """
    dx, dy, dz = d
    a = dx * dx + dy * dy  # (b,)
    fx = o[0] - cyl.cx  # (C, 1) or (C, b)
    fy = o[1] - cyl.cy
    b = dx * fx + dy * fy  # (C, b)
    disc = b * b - a * (fx * fx + fy * fy - cyl.r2)
    root = np.sqrt(np.maximum(disc, 0.0))
    inv_a = np.where(a > _PARALLEL * _PARALLEL, 1.0 / a, math.nan)
    best = np.full(b.shape, math.inf)
    for sign in (1.0, -1.0):  # the far root first: the near one overrides it when both count
        t = (sign * root - b) * inv_a
        z = o[2] + t * dz
        ok = (t > _MIN_T) & (disc >= 0) & (z >= cyl.zmin) & (z <= cyl.zmax)
        best = np.where(ok, t, best)
    return best.min(axis=0)
