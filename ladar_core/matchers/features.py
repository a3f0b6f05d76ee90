"""Local line geometry of a scan: per-point orientation, normal and linearity.

The thesis takes the direction of the segment between consecutive points (Fig 3.8); with 2 cm of
noise and points a few centimetres apart those directions scatter by tens of degrees, which is why
it needed the moving-average filter. A total-least-squares line through each point's neighbours
(within the same stretch of wall: the scan is cut where consecutive points jump apart) gives a
direction whose error shrinks with the length of the fitted stretch, and a linearity score that
says whether the point lies on a wall at all.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..scan import Scan

__all__ = ["LocalGeometry", "local_geometry", "split_runs"]


@dataclasses.dataclass(frozen=True, eq=False)
class LocalGeometry:
    """Per-point line geometry of one scan.

    Attributes
    ----------
    points : numpy.ndarray, shape (m, 2)
        Valid points in scan order, sensor frame, metres.
    bearings : numpy.ndarray, shape (m,)
        Beam angles of the points, radians, increasing.
    direction : numpy.ndarray, shape (m,)
        Direction of the local line, radians in [0, 2 pi), oriented along the scan order.
    normal : numpy.ndarray, shape (m, 2)
        Unit normal of the local line.
    weight : numpy.ndarray, shape (m,)
        Linearity in [0, 1] of the neighbourhood (0: not on a line or too few neighbours).
    run : numpy.ndarray, shape (m,)
        Index of the stretch of consecutive, close points each point belongs to.
    closed : bool
        The scan covers a full revolution.
    """

    points: np.ndarray
    bearings: np.ndarray
    direction: np.ndarray
    normal: np.ndarray
    weight: np.ndarray
    run: np.ndarray
    closed: bool


def split_runs(points: np.ndarray, bearings: np.ndarray, *, gap_factor: float, min_gap: float):
    """Label stretches of consecutive points that are close to each other.

    Two neighbours in scan order are in one stretch when their distance is at most
    ``max(min_gap, gap_factor * r * dtheta)`` (``r`` the nearer range, ``dtheta`` their angular
    spacing), i.e. when the surface between them is not seen at a grazing angle or through a gap.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Stretch index per point.
    """
    return _runs(points, bearings, _steps(points), gap_factor, min_gap)


def _steps(points: np.ndarray) -> np.ndarray:
    """Distances between consecutive points, shape (m - 1,)."""
    d = points[1:] - points[:-1]
    dx, dy = d[:, 0], d[:, 1]
    return np.sqrt(dx * dx + dy * dy)


def _runs(points, bearings, steps, gap_factor, min_gap, ranges=None) -> np.ndarray:
    if len(points) == 0:
        return np.zeros(0, dtype=np.intp)
    if ranges is None:
        x, y = points[:, 0], points[:, 1]
        ranges = np.sqrt(x * x + y * y)
    near = np.minimum(ranges[:-1], ranges[1:])
    limit = np.maximum(min_gap, gap_factor * near * np.abs(np.diff(bearings)))
    run = np.zeros(len(points), dtype=np.intp)
    np.cumsum(steps > limit, out=run[1:])
    return run


def local_geometry(
    scan: Scan,
    *,
    half_window: int = 5,
    max_extent: float = 0.5,
    gap_factor: float = 6.0,
    min_gap: float = 0.1,
    min_neighbours: int = 5,
    min_linearity: float = 0.8,
    points: np.ndarray | None = None,
) -> LocalGeometry:
    """Fit a line through each point's neighbours.

    Parameters
    ----------
    scan : Scan
    half_window : int
        Neighbours considered on each side in scan order.
    max_extent : float
        Neighbours farther than this from the point along the scan (metres of arc length) are
        left out, so that a fit spans at most ``2 * max_extent`` of wall.
    gap_factor, min_gap : float
        Stretch splitting, see :func:`split_runs`.
    min_neighbours : int
        Fewest points (the point included) a fit needs; fewer give weight 0.
    min_linearity : float
        Linearity ``(l1 - l2) / (l1 + l2)`` of the neighbourhood's scatter below which a point is
        not taken to lie on a line (weight 0).
    points : numpy.ndarray, shape (m, 2), optional
        Points to use instead of the scan's valid points (for instance after smoothing); they must
        correspond to the valid beams in order.

    Returns
    -------
    LocalGeometry
    """
    valid = scan.valid
    pts = scan.points() if points is None else np.asarray(points, dtype=float)
    bearings = scan.angles[valid]
    m = len(pts)
    closed = scan.is_full_turn
    steps = _steps(pts)
    ranges = scan.ranges[valid] if points is None else None
    run = _runs(pts, bearings, steps, gap_factor, min_gap, ranges)
    if m == 0:
        empty = np.zeros(0)
        return LocalGeometry(pts, bearings, empty, np.zeros((0, 2)), empty, run, closed)
    # Each point's neighbourhood is a contiguous index range [lo, hi): at most half_window points
    # on each side, in the same stretch, within max_extent of arc length. Sums over the ranges
    # come from cumulative sums, so the fits cost O(m) whatever the window.
    index = np.arange(m)
    arc = np.zeros(m)
    np.cumsum(steps, out=arc[1:])
    arc += run * (2.0 * max_extent + 1.0)
    lo = np.maximum(np.searchsorted(arc, arc - max_extent, side="left"), index - half_window)
    hi = np.minimum(np.searchsorted(arc, arc + max_extent, side="right"), index + half_window + 1)
    count = hi - lo
    x = pts[:, 0] - pts[:, 0].mean()
    y = pts[:, 1] - pts[:, 1].mean()
    moments = np.zeros((5, m + 1))
    moments[0, 1:] = x
    moments[1, 1:] = y
    np.multiply(x, x, out=moments[2, 1:])
    np.multiply(y, y, out=moments[3, 1:])
    np.multiply(x, y, out=moments[4, 1:])
    np.cumsum(moments, axis=1, out=moments)
    sx, sy, sxx, syy, sxy = np.take(moments, hi, axis=1) - np.take(moments, lo, axis=1)
    cxx = sxx - sx * sx / count
    cyy = syy - sy * sy / count
    cxy = sxy - sx * sy / count
    orientation = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)
    half_trace = 0.5 * (cxx + cyy)
    half_difference = 0.5 * (cxx - cyy)
    spread = np.sqrt(half_difference * half_difference + cxy * cxy)
    linearity = np.divide(spread, half_trace, out=np.zeros(m), where=half_trace > 0)
    # Orient each line along the scan order (from its first neighbour to its last).
    cos_o, sin_o = np.cos(orientation), np.sin(orientation)
    last = hi - 1
    forward = cos_o * (np.take(x, last) - np.take(x, lo)) + sin_o * (
        np.take(y, last) - np.take(y, lo)
    )
    backward = forward < 0
    sign = np.where(backward, -1.0, 1.0)
    angle = orientation + np.where(backward, math.pi, 0.0)
    angle = np.where(angle < 0.0, angle + 2.0 * math.pi, angle)
    on_line = (count >= min_neighbours) & (linearity >= min_linearity)
    weight = np.where(on_line, np.minimum(linearity, 1.0), 0.0)
    normal = np.column_stack([-sign * sin_o, sign * cos_o])
    return LocalGeometry(pts, bearings, angle, normal, weight, run, closed)
