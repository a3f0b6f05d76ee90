"""Compiled line fits of a scan's points (numba): the stretches between range gaps, the valid
points, and a total-least-squares line through each point's neighbours.

:mod:`ladar_core.prep.features` checks the inputs and gives the results their meaning; these
functions take float64 arrays of the documented shapes and do not check them (numba does not
check indices either). Every compiled function calls only functions of this module: numba keys a
cached compilation by its own source file, so a call into another module would not recompile
when that module changes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["line_fits", "stretches", "valid_points"]

TWO_PI = 2.0 * math.pi


@njit(cache=True, nogil=True)
def stretches(points, ranges, bearings, gap_factor, min_gap):
    """Stretch index per point and the distance from each point to the next (see
    :func:`ladar_core.prep.features.split_runs`).

    Parameters
    ----------
    points : numpy.ndarray, shape (m, 2)
        Points in scan order, metres.
    ranges, bearings : numpy.ndarray, shape (m,)
        Their ranges (metres) and beam angles (radians).

    Returns
    -------
    run : numpy.ndarray of int64, shape (m,)
    steps : numpy.ndarray, shape (max(m - 1, 0),), metres
    """
    m = points.shape[0]
    run = np.zeros(m, dtype=np.int64)
    steps = np.empty(max(m - 1, 0))
    for i in range(m - 1):
        dx, dy = points[i + 1, 0] - points[i, 0], points[i + 1, 1] - points[i, 1]
        step = math.sqrt(dx * dx + dy * dy)
        steps[i] = step
        near = min(ranges[i], ranges[i + 1])
        limit = max(min_gap, gap_factor * near * abs(bearings[i + 1] - bearings[i]))
        run[i + 1] = run[i] + (1 if step > limit else 0)
    return run, steps


@njit(cache=True, nogil=True)
def valid_points(ranges, cos, sin, angles, valid):
    """The points of a scan's valid beams, in beam order.

    Parameters
    ----------
    ranges, cos, sin, angles : numpy.ndarray, shape (n,)
        Ranges (metres), the beams' direction cosines and sines, and their angles (radians).
    valid : numpy.ndarray of bool, shape (n,)

    Returns
    -------
    points : numpy.ndarray, shape (m, 2)
    valid_ranges, bearings : numpy.ndarray, shape (m,)
    beam_unit : numpy.ndarray, shape (m, 2)
        Unit vector of each point's beam.
    """
    m = 0
    for i in range(valid.size):
        m += 1 if valid[i] else 0
    points, beam_unit = np.empty((m, 2)), np.empty((m, 2))
    valid_ranges, bearings = np.empty(m), np.empty(m)
    k = 0
    for i in range(valid.size):
        if valid[i]:
            r = ranges[i]
            points[k, 0], points[k, 1] = r * cos[i], r * sin[i]
            beam_unit[k, 0], beam_unit[k, 1] = cos[i], sin[i]
            valid_ranges[k], bearings[k] = r, angles[i]
            k += 1
    return points, valid_ranges, bearings, beam_unit


@njit(cache=True, nogil=True)
def line_fits(
    points,
    ranges,
    bearings,
    half_window,
    max_extent,
    gap_factor,
    min_gap,
    min_neighbours,
    min_linearity,
    reach_beams=0.0,
):
    """Total-least-squares line through each point's neighbours (see
    :func:`ladar_core.prep.features.local_geometry`).

    Returns
    -------
    direction : numpy.ndarray, shape (m,), radians in [0, 2 pi)
    normal : numpy.ndarray, shape (m, 2)
    weight : numpy.ndarray, shape (m,)
    run : numpy.ndarray of int64, shape (m,)
    """
    m = points.shape[0]
    x, y = np.empty(m), np.empty(m)
    for i in range(m):
        x[i], y[i] = points[i, 0], points[i, 1]
    run, steps = stretches(points, ranges, bearings, gap_factor, min_gap)
    # Arc length along the scan, with a jump between stretches larger than any fit's reach, so
    # that a neighbourhood never crosses into the next stretch.
    arc = np.empty(m)
    if m > 0:
        arc[0] = 0.0
    for i in range(m - 1):
        arc[i + 1] = arc[i] + steps[i]
    for i in range(m):
        arc[i] += run[i] * (2.0 * max_extent + 1.0 if reach_beams <= 0.0 else 1e6)
    # First pass: each neighbourhood's scatter matrix, and the chord from its first point to its
    # last (whether a line's orientation runs along the scan or against it). The neighbourhoods
    # [lo, hi) only move forward, so their sums are kept as points enter and leave, about an
    # origin moved to the current point every 16 points (the sums then start afresh) so that
    # they stay as exact as sums about the point itself. The second pass, the orientations, is
    # a loop without neighbours that the compiler can overlap.
    cxx, cyy, cxy = np.empty(m), np.empty(m), np.empty(m)
    chord_x, chord_y = np.empty(m), np.empty(m)
    count = np.empty(m, dtype=np.int64)
    lo = hi = 0
    ox = oy = sx = sy = sxx = syy = sxy = 0.0
    for i in range(m):
        reach = max_extent
        if reach_beams > 0.0 and m > 1:
            a, b = max(i - 1, 0), min(i + 1, m - 1)
            spacing = ranges[i] * abs(bearings[b] - bearings[a]) / (b - a)
            reach = max(max_extent, reach_beams * spacing)
        new_lo = max(lo, i - half_window)
        while arc[new_lo] < arc[i] - reach:
            new_lo += 1
        new_hi = max(hi, i + 1)
        end = min(i + half_window + 1, m)
        while new_hi < end and arc[new_hi] <= arc[i] + reach:
            new_hi += 1
        if i % 16 == 0:
            ox, oy = x[i], y[i]
            lo = hi = new_lo
            sx = sy = sxx = syy = sxy = 0.0
        for j in range(lo, min(new_lo, hi)):
            u, v = x[j] - ox, y[j] - oy
            sx -= u
            sy -= v
            sxx -= u * u
            syy -= v * v
            sxy -= u * v
        for j in range(max(hi, new_lo), new_hi):
            u, v = x[j] - ox, y[j] - oy
            sx += u
            sy += v
            sxx += u * u
            syy += v * v
            sxy += u * v
        lo, hi = new_lo, new_hi
        count[i] = hi - lo
        cxx[i] = sxx - sx * sx / count[i]
        cyy[i] = syy - sy * sy / count[i]
        cxy[i] = sxy - sx * sy / count[i]
        chord_x[i], chord_y[i] = x[hi - 1] - x[lo], y[hi - 1] - y[lo]
    direction = np.zeros(m)
    normal = np.zeros((m, 2))
    weight = np.zeros(m)
    for i in range(m):
        half_trace = 0.5 * (cxx[i] + cyy[i])
        half_difference = 0.5 * (cxx[i] - cyy[i])
        spread = math.sqrt(half_difference * half_difference + cxy[i] * cxy[i])
        linearity = spread / half_trace if half_trace > 0 else 0.0
        # The major axis at orientation 0.5 * atan2(2 cxy, cxx - cyy), in [-pi/2, pi/2]; its
        # cosine and sine from those of the double angle (stable half-angle formulas).
        orientation = 0.5 * math.atan2(2.0 * cxy[i], cxx[i] - cyy[i])
        if spread > 0:
            cos_double, sin_double = half_difference / spread, cxy[i] / spread
        else:
            cos_double, sin_double = 1.0, 0.0
        if cos_double >= 0.0:
            cos_o = math.sqrt(0.5 * (1.0 + cos_double))
            sin_o = 0.5 * sin_double / cos_o
        else:
            sin_o = math.copysign(math.sqrt(0.5 * (1.0 - cos_double)), sin_double)
            cos_o = 0.5 * sin_double / sin_o
        # Orient the line along the scan order (from the first neighbour to the last).
        sign = 1.0
        angle = orientation
        if cos_o * chord_x[i] + sin_o * chord_y[i] < 0:
            sign = -1.0
            angle += math.pi
        if angle < 0.0:
            angle += TWO_PI
        direction[i] = angle
        normal[i, 0] = -sign * sin_o
        normal[i, 1] = sign * cos_o
        if count[i] >= min_neighbours and linearity >= min_linearity:
            weight[i] = min(linearity, 1.0)
    return direction, normal, weight, run
