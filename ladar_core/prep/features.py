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

from .. import kernels
from ..scan import Scan, beam_directions

__all__ = ["DEFAULT_HALF_WINDOW", "LocalGeometry", "local_geometry", "split_runs"]


DEFAULT_HALF_WINDOW = 5
"""Neighbours a side of each point's line fit by default (a fit spans ``2 * 5 + 1`` points)."""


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
    beam_unit : numpy.ndarray, shape (m, 2)
        Unit vector of each point's beam.
    """

    points: np.ndarray
    bearings: np.ndarray
    direction: np.ndarray
    normal: np.ndarray
    weight: np.ndarray
    run: np.ndarray
    closed: bool
    beam_unit: np.ndarray


def split_runs(points: np.ndarray, bearings: np.ndarray, *, gap_factor: float, min_gap: float):
    """Label stretches of consecutive points that are close to each other.

    Two neighbours in scan order are in one stretch when their distance is at most
    ``max(min_gap, gap_factor * r * dtheta)`` (``r`` the nearer range, ``dtheta`` their angular
    spacing), i.e. when the surface between them is not seen at a grazing angle or through a gap.

    Parameters
    ----------
    points : numpy.ndarray, shape (m, 2)
        Points in scan order, sensor frame, metres.
    bearings : numpy.ndarray, shape (m,)
        Their beam angles, radians.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Stretch index per point.
    """
    points = np.ascontiguousarray(points, dtype=np.float64)
    bearings = np.ascontiguousarray(bearings, dtype=np.float64)
    if points.ndim != 2 or points.shape[1:] != (2,) or bearings.shape != points.shape[:1]:
        raise ValueError(
            f"Expected points of shape (m, 2) and bearings of shape (m,), got {points.shape} "
            f"and {bearings.shape}"
        )
    ranges = np.hypot(points[:, 0], points[:, 1])
    run, _ = kernels.stretches(points, ranges, bearings, float(gap_factor), float(min_gap))
    return run.astype(np.intp, copy=False)


def local_geometry(
    scan: Scan,
    *,
    half_window: int = DEFAULT_HALF_WINDOW,
    max_extent: float = 0.5,
    gap_factor: float = 6.0,
    min_gap: float = 0.1,
    min_neighbours: int = 5,
    min_linearity: float = 0.8,
    points: np.ndarray | None = None,
    reach_beams: float = 0.0,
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
    reach_beams : float
        When positive, a point's neighbours reach at least this many beam spacings at its range
        (``reach_beams * r * dtheta``) along the scan, beyond ``max_extent``: a far wall, whose
        points lie farther apart, still gets a line through ``min_neighbours`` of them. 0: the
        reach is ``max_extent`` at every range.

    Returns
    -------
    LocalGeometry

    Raises
    ------
    ValueError
        For ``points`` that are not one row per valid beam, or settings the fits cannot use.
    """
    if not (isinstance(half_window, int | np.integer) and half_window >= 1):
        raise ValueError(f"Expected a half_window of at least 1 point, got {half_window!r}")
    if not (isinstance(min_neighbours, int | np.integer) and min_neighbours >= 1):
        raise ValueError(f"Expected min_neighbours of at least 1, got {min_neighbours!r}")
    for name, value in (("max_extent", max_extent), ("gap_factor", gap_factor)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"Expected a positive {name}, got {value!r}")
    if not (
        isinstance(reach_beams, int | float | np.number)
        and math.isfinite(reach_beams)
        and reach_beams >= 0
    ):
        raise ValueError(f"Expected a finite reach_beams >= 0 beam spacings, got {reach_beams!r}")
    cos, sin = beam_directions(scan.angles)
    pts, ranges, bearings, beam_unit = kernels.valid_points(
        scan.ranges, cos, sin, scan.angles, scan.valid
    )
    if points is not None:
        pts = np.ascontiguousarray(points, dtype=np.float64)
        if pts.shape != (bearings.size, 2):
            raise ValueError(
                f"Expected points of shape ({bearings.size}, 2), one per valid beam, got "
                f"{pts.shape}"
            )
        ranges = np.hypot(pts[:, 0], pts[:, 1])
    direction, normal, weight, run = kernels.line_fits(
        pts,
        ranges,
        bearings,
        int(half_window),
        float(max_extent),
        float(gap_factor),
        float(min_gap),
        int(min_neighbours),
        float(min_linearity),
        float(reach_beams),
    )
    return LocalGeometry(
        pts,
        bearings,
        direction,
        normal,
        weight,
        run.astype(np.intp, copy=False),
        scan.is_full_turn,
        beam_unit,
    )
