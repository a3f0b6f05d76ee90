"""Vectorized 2D ray casting against wall segments and circles.

Every ray is ``origin + t (cos a, sin a)`` with ``t > 0``; its range is the smallest ``t`` at
which it meets a segment or a circle of the scene, or ``inf`` when it meets nothing closer than
the maximum range. The computation is vectorized over rays *and* primitives (one array
operation for a block of rays against all segments), in blocks small enough to stay in cache.

Edge cases, by definition:

* a ray parallel to a wall (including one lying along it) does not hit it;
* a ray through a segment's end point hits it (corners cannot leak);
* a ray tangent to a circle hits it at the tangent point;
* a ray starting inside a circle hits the circle from inside;
* hits at ``t <= 1e-9`` m (the origin on a wall) are ignored.
"""

from __future__ import annotations

import math

import numpy as np

from .scene import Scene2D

__all__ = ["cast_ray_reference", "cast_rays"]

_MIN_T = 1e-9
_END_TOLERANCE = 1e-12
_BLOCK = 2048


def cast_rays(scene: Scene2D, origins, angles, max_range: float = math.inf) -> np.ndarray:
    """Ranges from ``origins`` along ``angles`` to the nearest primitive of ``scene``.

    Parameters
    ----------
    scene : Scene2D
    origins : array_like, shape (2,) or (B, 2)
        Ray origins in metres, navigation frame; one origin is shared by all rays.
    angles : array_like, shape (B,)
        Ray directions in radians in the navigation frame.
    max_range : float
        Hits at or beyond this range (metres) are "no return".

    Returns
    -------
    numpy.ndarray, shape (B,)
        Ranges in metres; ``inf`` where the ray hits nothing within ``max_range``.

    Raises
    ------
    ValueError
        On mismatched shapes or non-finite origins or angles.
    """
    angles = np.asarray(angles, dtype=float).reshape(-1)
    origins = np.asarray(origins, dtype=float)
    if origins.shape == (2,):
        origins = np.broadcast_to(origins, (angles.size, 2))
    if origins.shape != (angles.size, 2):
        raise ValueError(
            f"Expected origins with shape (2,) or ({angles.size}, 2), got {origins.shape}"
        )
    if not (np.all(np.isfinite(origins)) and np.all(np.isfinite(angles))):
        raise ValueError("Expected finite ray origins and angles")
    if not max_range > 0:
        raise ValueError(f"Expected max_range > 0, got {max_range!r}")
    segments = _SegmentTerms(scene.segments)
    out = np.empty(angles.size)
    for lo in range(0, angles.size, _BLOCK):
        hi = min(lo + _BLOCK, angles.size)
        out[lo:hi] = _cast_block(segments, scene.circles, origins[lo:hi], angles[lo:hi])
    out[out >= max_range] = math.inf
    return out


class _SegmentTerms:
    """Per-segment constants of the ray-segment intersection, shape (S,) each.

    A ray ``o + t d`` meets the segment ``p + u e`` where
    ``t = (p x e - o x e) / (d x e)`` and ``u = (p x d - o x d) / (d x e)``
    (``x`` the 2D cross product); ``p x e`` depends on the segment alone.
    """

    def __init__(self, segments: np.ndarray):
        self.count = len(segments)
        self.px, self.py = segments[:, 0, 0], segments[:, 0, 1]
        self.ex = segments[:, 1, 0] - self.px
        self.ey = segments[:, 1, 1] - self.py
        self.p_cross_e = self.px * self.ey - self.py * self.ex


def _cast_block(seg: _SegmentTerms, circles: np.ndarray, origins, angles) -> np.ndarray:
    dx = np.cos(angles)[:, None]
    dy = np.sin(angles)[:, None]
    ox = origins[:, 0:1]
    oy = origins[:, 1:2]
    best = np.full(angles.size, math.inf)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if seg.count:
            inv_denom = dx * seg.ey
            inv_denom -= dy * seg.ex
            np.divide(1.0, inv_denom, out=inv_denom)
            t = ox * seg.ey
            t -= oy * seg.ex
            np.subtract(seg.p_cross_e, t, out=t)
            t *= inv_denom
            u = seg.px * dy
            u -= seg.py * dx
            u -= ox * dy - oy * dx
            u *= inv_denom
            hit = u >= -_END_TOLERANCE
            hit &= u <= 1.0 + _END_TOLERANCE
            hit &= t > _MIN_T
            np.minimum(best, np.where(hit, t, math.inf).min(axis=1), out=best)
        if len(circles):
            cx, cy, r = circles.T
            fx = ox - cx
            fy = oy - cy
            b = dx * fx + dy * fy
            disc = b * b - (fx * fx + fy * fy - r * r)
            root = np.sqrt(np.maximum(disc, 0.0))
            near = -b - root
            far = -b + root
            t = np.where(near > _MIN_T, near, np.where(far > _MIN_T, far, math.inf))
            t[disc < 0] = math.inf
            np.minimum(best, t.min(axis=1), out=best)
    return best


def cast_ray_reference(scene: Scene2D, origin, angle: float, max_range: float = math.inf) -> float:
    """One ray, one primitive at a time: the readable reference for :func:`cast_rays`.

    Used by the tests as an independent oracle and by the benchmark as the baseline.

    Parameters
    ----------
    scene : Scene2D
    origin : array_like, shape (2,)
        Metres.
    angle : float
        Radians, navigation frame.
    max_range : float
        Metres.

    Returns
    -------
    float
        Range in metres, ``inf`` for no return.
    """
    ox, oy = float(origin[0]), float(origin[1])
    dx, dy = math.cos(angle), math.sin(angle)
    best = math.inf
    for (px, py), (qx, qy) in scene.segments:
        ex, ey = qx - px, qy - py
        denom = dx * ey - dy * ex
        if denom == 0.0:
            continue
        wx, wy = px - ox, py - oy
        t = (wx * ey - wy * ex) / denom
        u = (wx * dy - wy * dx) / denom
        if -_END_TOLERANCE <= u <= 1.0 + _END_TOLERANCE and t > _MIN_T:
            best = min(best, t)
    for cx, cy, r in scene.circles:
        fx, fy = ox - cx, oy - cy
        b = dx * fx + dy * fy
        disc = b * b - (fx * fx + fy * fy - r * r)
        if disc < 0:
            continue
        for t in (-b - math.sqrt(disc), -b + math.sqrt(disc)):
            if t > _MIN_T:
                best = min(best, t)
                break
    return best if best < max_range else math.inf
