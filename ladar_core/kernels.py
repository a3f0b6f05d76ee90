"""Compiled inner loops of the histogram matcher (numba, compiled on first use and cached).

Each function here is one step of the method that numpy could only express as many whole-array
passes (tens of calls of a few microseconds each on 720 points): the local line fits, the soft
histograms, the correlations and the search for their peaks, and the point-to-line Gauss–Newton
loop. Compiled, each is one pass over the points; the FFTs inside them are numpy.fft's, made
available to compiled code by rocket-fft (the same DUCC0 transforms as scipy.fft).
The callers in :mod:`.features`, :mod:`.correlation` and :mod:`.histogram` check their inputs and
give the results their meaning; these functions take float64 arrays of the documented shapes and
do not check them (numba does not check indices either).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "REFINE_CONVERGED",
    "REFINE_NOT_CONVERGED",
    "REFINE_SINGULAR",
    "REFINE_TOO_FEW",
    "angle_spectrum",
    "axis_histograms",
    "axis_spectra",
    "eigh_2x2",
    "folded_peak",
    "information_summary",
    "line_fits",
    "parabolic_offset",
    "point_to_line_refinement",
    "rotation_peak",
    "rotation_search",
    "soft_histograms",
    "stretches",
    "translation_peaks",
    "translation_search",
    "valid_points",
]

TWO_PI = 2.0 * math.pi

REFINE_CONVERGED = 0
REFINE_TOO_FEW = 1
REFINE_NOT_CONVERGED = 2
REFINE_SINGULAR = 3


@njit(cache=True, nogil=True)
def stretches(points, ranges, bearings, gap_factor, min_gap):
    """Stretch index per point and the distance from each point to the next (see
    :func:`.features.split_runs`).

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
):
    """Total-least-squares line through each point's neighbours (see
    :func:`.features.local_geometry`).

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
        arc[i] += run[i] * (2.0 * max_extent + 1.0)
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
        new_lo = max(lo, i - half_window)
        while arc[new_lo] < arc[i] - max_extent:
            new_lo += 1
        new_hi = max(hi, i + 1)
        end = min(i + half_window + 1, m)
        while new_hi < end and arc[new_hi] <= arc[i] + max_extent:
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


@njit(cache=True, nogil=True)
def soft_histograms(values, period, bins, weights):
    """Soft (linearly interpolated) histograms modulo ``period``, one per row.

    Parameters
    ----------
    values, weights : numpy.ndarray, shape (rows, m)

    Returns
    -------
    hist : numpy.ndarray, shape (rows, bins)
    non_finite : int
        Values or weights that are NaN or infinite (they are left out).
    """
    rows, m = values.shape
    hist = np.zeros((rows, bins))
    scale = bins / period
    non_finite = 0
    for r in range(rows):
        for i in range(m):
            value, w = values[r, i], weights[r, i]
            if not (math.isfinite(value) and math.isfinite(w)):
                non_finite += 1
                continue
            _add_soft(hist, r, value * scale, w, bins)
    return hist, non_finite


@njit(cache=True, nogil=True, inline="always")
def _add_soft(hist, row, position, w, bins):
    """Split weight ``w`` at ``position`` (in bins, any real) between its two nearest bins."""
    lower = math.floor(position)
    frac = position - lower
    lower -= bins * math.floor(lower / bins)
    k = int(lower)
    upper_weight = w * frac
    hist[row, k] += w - upper_weight
    hist[row, k + 1 if k + 1 < bins else 0] += upper_weight


@njit(cache=True, nogil=True, inline="always")
def parabolic_offset(left, centre, right):
    """Sub-bin offset in [-0.5, 0.5] of the vertex of the parabola through three samples (0
    when they are not convex down)."""
    denom = left - 2.0 * centre + right
    if not denom < 0:
        return 0.0
    return min(0.5, max(-0.5, 0.5 * (left - right) / denom))


@njit(cache=True, nogil=True, inline="always")
def _peak_offset(curve, k):
    """:func:`parabolic_offset` about bin ``k`` of a circular curve."""
    n = curve.size
    return parabolic_offset(curve[(k - 1) % n], curve[k], curve[(k + 1) % n])


@njit(cache=True, nogil=True)
def angle_spectrum(direction, weight, bins):
    """Real FFT of the soft histogram of directions (radians, modulo 2 pi) into ``bins`` bins.

    Parameters
    ----------
    direction, weight : numpy.ndarray, shape (m,)
        Points of weight 0, or with a direction that is not finite, are left out.
    bins : int

    Returns
    -------
    spectrum : numpy.ndarray of complex128, shape (bins // 2 + 1,)
    total : float
        The summed weight of the points taken.
    """
    hist = np.zeros((1, bins))
    scale = bins / TWO_PI
    total = 0.0
    for i in range(direction.size):
        w = weight[i]
        if w > 0.0 and math.isfinite(direction[i]):
            _add_soft(hist, 0, direction[i] * scale, w, bins)
            total += w
    return np.fft.rfft(hist[0]), total


@njit(cache=True, nogil=True)
def rotation_search(reference, current, smoothing, bins, start, reach, bin_width, sigma, lobe):
    """The smoothed circular correlation of two direction histograms from their spectra, and
    its peak within the window (see :func:`rotation_peak`).

    Parameters
    ----------
    reference, current : numpy.ndarray of complex128, shape (bins // 2 + 1,)
        Spectra of the two histograms (:func:`angle_spectrum`).
    smoothing : numpy.ndarray, shape (bins // 2 + 1,)
        Spectrum of the smoothing kernel.

    Returns
    -------
    curve : numpy.ndarray, shape (bins,)
        ``curve[k]``: the correlation at a turn of ``k`` bins.
    k : int
    offset : float
        Sub-bin offset of the peak.
    second : float
    """
    curve = np.fft.irfft(reference * np.conj(current) * smoothing, bins)
    k, second = rotation_peak(curve, start, reach, bin_width, sigma, lobe)
    return curve, k, _peak_offset(curve, k), second


@njit(cache=True, nogil=True)
def folded_peak(spectrum, smoothing, quarter):
    """The peak of a direction histogram folded onto a quarter turn and smoothed, bins.

    The folded histogram (its four quarters summed) has as its spectrum every fourth frequency
    of the whole histogram's ``spectrum``.

    Parameters
    ----------
    spectrum : numpy.ndarray of complex128, shape (4 * quarter // 2 + 1,)
    smoothing : numpy.ndarray, shape (quarter // 2 + 1,)
    quarter : int
        Bins in a quarter turn.

    Returns
    -------
    float
        Position of the peak in ``[-0.5, quarter + 0.5]``, bins.
    """
    smooth = np.fft.irfft(spectrum[::4] * smoothing, quarter)
    k = int(np.argmax(smooth))
    return k + _peak_offset(smooth, k)


@njit(cache=True, nogil=True)
def axis_histograms(points, normals, weights, onto, turn, across, period, bins):
    """Soft distance histograms of the points along two axes, each from the points whose wall
    runs across that axis (see ``HistogramMatcher._translation``).

    Parameters
    ----------
    points, normals : numpy.ndarray, shape (m, 2)
    weights : numpy.ndarray, shape (m,)
    onto : numpy.ndarray, shape (2, 2)
        Rows: the two axes, in the points' frame (a rotation folded in).
    turn : float
        Angle by which the normals are turned before they are compared with the axes, radians.
    across : float
        Least ``|cos|`` between a turned normal and an axis for the point to count for it.
    period : float
    bins : int

    Returns
    -------
    hist : numpy.ndarray, shape (2, bins)
    support : numpy.ndarray, shape (2,)
        Summed weight of the points counted per axis.
    """
    hist = np.zeros((2, bins))
    support = np.zeros(2)
    scale = bins / period
    c, s = math.cos(turn), math.sin(turn)
    for i in range(points.shape[0]):
        w = weights[i]
        if w == 0.0:
            continue
        nx, ny = normals[i, 0], normals[i, 1]
        px, py = points[i, 0], points[i, 1]
        if abs(s * ny - c * nx) >= across:
            _add_soft(hist, 0, (onto[0, 0] * px + onto[0, 1] * py) * scale, w, bins)
            support[0] += w
        if abs(s * nx + c * ny) >= across:
            _add_soft(hist, 1, (onto[1, 0] * px + onto[1, 1] * py) * scale, w, bins)
            support[1] += w
    return hist, support


@njit(cache=True, nogil=True, inline="always")
def _prior_score(value, deviation, sigma):
    """A correlation value weighed by the prior's Gaussian (to choose a peak, not to place it)."""
    if not math.isfinite(sigma):
        return value
    ratio = deviation / sigma
    return max(value, 0.0) * math.exp(-0.5 * ratio * ratio)


@njit(cache=True, nogil=True)
def rotation_peak(curve, start, reach, bin_width, sigma, lobe):
    """The best bin of a circular correlation within ``[start, start + 2 reach]`` (bins, taken
    modulo its length), weighed by the prior, and the highest value outside its lobe.

    Returns
    -------
    k : int
        Bin of the peak, in ``[0, n)``.
    second : float
        Largest value in the window more than ``lobe`` bins from the peak (0 when none).
    """
    n = curve.size
    size = 2 * reach + 1
    best, best_score = 0, -math.inf
    for i in range(size):
        score = _prior_score(curve[(start + i) % n], (i - reach) * bin_width, sigma)
        if score > best_score:
            best, best_score = i, score
    second = -math.inf
    for i in range(size):
        if i < best - lobe or i > best + lobe:
            second = max(second, curve[(start + i) % n])
    return (start + best) % n, (second if math.isfinite(second) else 0.0)


@njit(cache=True, nogil=True)
def translation_peaks(curves, shifts, expected, window, half_width, sigma):
    """Per row, the best shift of a distance correlation within ``half_width`` of the expected
    one (modulo the window), weighed by the prior.

    Returns
    -------
    best : numpy.ndarray of int64, shape (rows,)
    deviation : numpy.ndarray, shape (rows,)
        The best shift's distance from the expected one, metres, in ``[-window/2, window/2)``.
    """
    rows, n = curves.shape
    best = np.zeros(rows, dtype=np.int64)
    deviation = np.zeros(rows)
    for r in range(rows):
        best_score = -math.inf
        for k in range(n):
            offset = shifts[k] - expected[r]
            dev = offset - window * math.floor(offset / window + 0.5)
            if k == 0:
                deviation[r] = dev
            if abs(dev) <= half_width:
                score = _prior_score(curves[r, k], dev, sigma)
                if score > best_score:
                    best[r], best_score, deviation[r] = k, score, dev
    return best, deviation


@njit(cache=True, nogil=True)
def axis_spectra(points, normals, weights, onto, turn, across, period, bins):
    """:func:`axis_histograms` and their real FFTs, shape (2, bins // 2 + 1)."""
    hist, support = axis_histograms(points, normals, weights, onto, turn, across, period, bins)
    return hist, support, np.fft.rfft(hist, axis=1)


@njit(cache=True, nogil=True)
def translation_search(
    reference,
    reference_support,
    alpha,
    points,
    normals,
    weights,
    psi,
    across,
    window,
    bins,
    smoothing,
    shifts,
    prior_xy,
    half_width,
    sigma,
    min_support,
):
    """The translation along the reference's main direction ``u`` (at ``alpha``) and across it
    (``v``): the current scan's distance histograms along both, their smoothed correlations with
    the reference's, and each correlation's peak near the prior's shift.

    Parameters
    ----------
    reference : numpy.ndarray of complex128, shape (2, bins // 2 + 1)
        Spectra of the reference's histograms along u and v (:func:`axis_spectra`).
    reference_support : numpy.ndarray, shape (2,)
    alpha : float
        The reference's main direction, radians.
    points, normals, weights
        The current scan, as for :func:`axis_histograms`.
    psi : float
        The rotation, radians: the current points are turned by it onto the reference's frame.
    across : float
    window : float
        Period of the histograms, metres.
    bins : int
    smoothing : numpy.ndarray, shape (bins // 2 + 1,)
    shifts : numpy.ndarray, shape (bins,)
    prior_xy : numpy.ndarray, shape (2,)
        The prior's translation, reference frame, metres.
    half_width, sigma
        As for :func:`translation_peaks`.
    min_support : float
        An axis with less support (the smaller of the two scans') is degenerate and keeps the
        prior's value.

    Returns
    -------
    hist : numpy.ndarray, shape (2, bins)
    curves : numpy.ndarray, shape (2, bins)
    support : numpy.ndarray, shape (2,)
    degenerate : numpy.ndarray of bool, shape (2,)
    aligned : numpy.ndarray, shape (2,)
        The translation along u and v, metres.
    translation : numpy.ndarray, shape (2,)
        The same in the reference frame.
    """
    ca, sa = math.cos(alpha), math.sin(alpha)
    c, s = math.cos(psi), math.sin(psi)
    # The current points turned by psi, then onto the reference's axes (rows u, v).
    onto = np.array([[ca * c + sa * s, -ca * s + sa * c], [-sa * c + ca * s, sa * s + ca * c]])
    hist, support = axis_histograms(
        points, normals, weights, onto, psi - alpha, across, window, bins
    )
    spectra = reference * np.conj(np.fft.rfft(hist, axis=1))
    for r in range(2):
        spectra[r] *= smoothing
    curves = np.fft.irfft(spectra, bins, axis=1)
    expected = np.array([ca * prior_xy[0] + sa * prior_xy[1], -sa * prior_xy[0] + ca * prior_xy[1]])
    best, deviation = translation_peaks(curves, shifts, expected, window, half_width, sigma)
    bin_width = window / bins
    degenerate = np.zeros(2, dtype=np.bool_)
    aligned = expected.copy()
    for r in range(2):
        support[r] = min(support[r], reference_support[r])
        degenerate[r] = support[r] < min_support
        if not degenerate[r]:
            aligned[r] += deviation[r] + _peak_offset(curves[r], best[r]) * bin_width
    translation = np.array([ca * aligned[0] - sa * aligned[1], sa * aligned[0] + ca * aligned[1]])
    return hist, curves, support, degenerate, aligned, translation


@njit(cache=True, nogil=True, inline="always")
def _walk_to_nearest(px, py, j, beam_unit):
    """From beam ``j``, the neighbouring beams (unit vectors ``beam_unit``, in increasing bearing)
    nearer in bearing to the point, followed while they are nearer: the nearest beam.

    The beams are taken round the circle (the last one followed by the first, across the gap of
    a scan of less than a turn): the cosine of the angle to the point then has one maximum along
    them, so the walk finds it from any start, in as many steps as the start is beams away.
    """
    m = beam_unit.shape[0]
    best = px * beam_unit[j, 0] + py * beam_unit[j, 1]
    start = j
    while True:  # up
        k = j + 1 if j + 1 < m else 0
        value = px * beam_unit[k, 0] + py * beam_unit[k, 1]
        if not value > best:
            break
        j, best = k, value
    if j != start:
        return j
    while True:  # down
        k = j - 1 if j > 0 else m - 1
        value = px * beam_unit[k, 0] + py * beam_unit[k, 1]
        if not value > best:
            break
        j, best = k, value
    return j


@njit(cache=True, nogil=True)
def _solve_damped(h, g, damping):
    """``-(h + damping * diag(1, 1, 0))^-1 g`` for a symmetric 3 x 3 ``h`` by Cramer's rule on
    its unit-diagonal scaling; all NaN when the diagonal is not positive or the scaled matrix is
    singular."""
    a, e, i = h[0, 0] + damping, h[1, 1] + damping, h[2, 2]
    delta = np.full(3, np.nan)
    if not (a > 0 and e > 0 and i > 0):
        return delta
    da, de, di = 1.0 / math.sqrt(a), 1.0 / math.sqrt(e), 1.0 / math.sqrt(i)
    b, c, f = h[0, 1] * da * de, h[0, 2] * da * di, h[1, 2] * de * di
    g0, g1, g2 = g[0] * da, g[1] * de, g[2] * di
    m00, m01, m02 = 1.0 - f * f, c * f - b, b * f - c  # cofactors of the scaled matrix
    m11, m12, m22 = 1.0 - c * c, b * c - f, 1.0 - b * b
    det = m00 + b * m01 + c * m02
    if not abs(det) > 1e-15:
        return delta
    delta[0] = -da * (m00 * g0 + m01 * g1 + m02 * g2) / det
    delta[1] = -de * (m01 * g0 + m11 * g1 + m12 * g2) / det
    delta[2] = -di * (m02 * g0 + m12 * g1 + m22 * g2) / det
    return delta


@njit(cache=True, nogil=True)
def eigh_2x2(a, b, c):
    """Eigenvalues (ascending) and unit eigenvectors (columns) of the symmetric matrix
    ``[[a, b], [b, c]]``, as :func:`numpy.linalg.eigh` gives them (up to the vectors' signs), in
    closed form.

    Returns
    -------
    values : numpy.ndarray, shape (2,)
    vectors : numpy.ndarray, shape (2, 2)
    """
    mean, radius = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    theta = 0.5 * math.atan2(2.0 * b, a - c)  # direction of the larger eigenvalue
    ct, st = math.cos(theta), math.sin(theta)
    values = np.array([mean - radius, mean + radius])
    vectors = np.array([[-st, ct], [ct, st]])
    return values, vectors


@njit(cache=True, nogil=True)
def information_summary(hessian):
    """What a pose's 3 x 3 information matrix says of its translation, and its inverse.

    Returns
    -------
    values, vectors : numpy.ndarray, shapes (2,) and (2, 2)
        :func:`eigh_2x2` of the translation's information with the rotation marginalised (the
        Schur complement of the rotation block).
    inverse : numpy.ndarray, shape (3, 3)
        Inverse of ``hessian`` by cofactors; not finite when it is singular.
    """
    h = hessian
    r = max(h[2, 2], 1e-12)
    values, vectors = eigh_2x2(
        h[0, 0] - h[0, 2] * h[2, 0] / r,
        h[0, 1] - h[0, 2] * h[2, 1] / r,
        h[1, 1] - h[1, 2] * h[2, 1] / r,
    )
    inverse = np.empty((3, 3))
    inverse[0, 0] = h[1, 1] * h[2, 2] - h[1, 2] * h[2, 1]
    inverse[0, 1] = h[0, 2] * h[2, 1] - h[0, 1] * h[2, 2]
    inverse[0, 2] = h[0, 1] * h[1, 2] - h[0, 2] * h[1, 1]
    inverse[1, 0] = h[1, 2] * h[2, 0] - h[1, 0] * h[2, 2]
    inverse[1, 1] = h[0, 0] * h[2, 2] - h[0, 2] * h[2, 0]
    inverse[1, 2] = h[0, 2] * h[1, 0] - h[0, 0] * h[1, 2]
    inverse[2, 0] = h[1, 0] * h[2, 1] - h[1, 1] * h[2, 0]
    inverse[2, 1] = h[0, 1] * h[2, 0] - h[0, 0] * h[2, 1]
    inverse[2, 2] = h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]
    det = h[0, 0] * inverse[0, 0] + h[0, 1] * inverse[1, 0] + h[0, 2] * inverse[2, 0]
    return values, vectors, inverse / det


@njit(cache=True, nogil=True)
def point_to_line_refinement(
    source,
    source_normal,
    source_weight,
    max_points,
    target,
    target_normal,
    target_weight,
    beam_unit,
    seed,
    iterations,
    gate,
    min_gate,
    cos_normal,
    min_inlier_share,
):
    """Gauss–Newton on the distances of the moved ``source`` points to ``target``'s local lines.

    Correspondences are by bearing (the target beam nearest in bearing to the moved point:
    walked to from the previous point's beam, the first point's from the first beam, and later
    from the last correspondence), kept while the pose stays within 5 mm and 1 mrad of where
    they were found; a correspondence counts
    when its lines agree within ``acos(cos_normal)`` and it lies within the gate, which shrinks
    with the residuals to ``min_gate``. Residuals are weighed by the target's linearity and a
    Cauchy function of 3 robust scales.

    Parameters
    ----------
    source, source_normal : numpy.ndarray, shape (p, 2)
        Current points and their unit normals, sensor frame.
    source_weight : numpy.ndarray, shape (p,)
        The points with a positive weight (those on lines) are used, an even subsample of
        ``n <= max_points`` of them.
    max_points : int
    target, target_normal : numpy.ndarray, shape (m, 2)
        Target points in beam order (increasing bearing), and their unit normals.
    target_weight : numpy.ndarray, shape (m,)
    beam_unit : numpy.ndarray, shape (m, 2)
        Unit vectors of the target points' beams.
    seed : numpy.ndarray, shape (3,)
        Starting pose (x, y, psi).

    min_inlier_share : float
        Fewest correspondences for a match, as a share of the ``n`` points (at least 10).

    Returns
    -------
    status : int
        ``REFINE_CONVERGED``, ``REFINE_TOO_FEW`` (too few correspondences),
        ``REFINE_NOT_CONVERGED`` or ``REFINE_SINGULAR``.
    n : int
        The source points used.
    pose : numpy.ndarray, shape (3,)
    history : numpy.ndarray, shape (k, 3)
        The pose after each iteration.
    hessian : numpy.ndarray, shape (3, 3)
        Weighted normal matrix of the last iteration.
    n_ok : int
        Correspondences of the last iteration.
    gate : float
        The gate of the last iteration, metres.
    last_step : float
        Translation of the last iteration, metres.
    sigma2 : float
        Weighted mean squared residual, square metres.
    total : float
        Summed robust weight.
    robust : numpy.ndarray, shape (n,)
        Robust weight per used source point (0 for no correspondence).
    matched_normal : numpy.ndarray, shape (n, 2)
        Normal of each used source point's target line.
    """
    on_lines = np.flatnonzero(source_weight > 0)
    stride = max(1, -(-on_lines.size // max_points))
    used = on_lines[::stride]
    n = used.size
    min_inliers = max(10.0, min_inlier_share * n)
    pose = seed.copy()
    history = np.empty((iterations, 3))
    hessian = np.zeros((3, 3))
    gradient = np.zeros(3)
    match = np.zeros(n, dtype=np.int64)
    candidate = np.zeros(n, dtype=np.bool_)
    matched_normal = np.zeros((n, 2))
    qx, qy, residual, robust = np.empty(n), np.empty(n), np.empty(n), np.zeros(n)
    at_x, at_y, at_psi = math.nan, math.nan, math.nan
    n_ok, last_step, total, sigma2 = 0, math.nan, 0.0, 0.0
    status = REFINE_NOT_CONVERGED
    done = 0
    searched = False
    for _ in range(iterations):
        c, s = math.cos(pose[2]), math.sin(pose[2])
        moved = not (
            math.hypot(pose[0] - at_x, pose[1] - at_y) <= 0.005 and abs(pose[2] - at_psi) <= 1e-3
        )
        if moved:
            at_x, at_y, at_psi = pose[0], pose[1], pose[2]
        n_ok = 0
        abs_sum = 0.0
        for k in range(n):
            i = used[k]
            qx[k] = c * source[i, 0] - s * source[i, 1]
            qy[k] = s * source[i, 0] + c * source[i, 1]
            mx, my = qx[k] + pose[0], qy[k] + pose[1]
            if moved:
                if searched:
                    j = match[k]
                else:  # the previous point's beam, a beam or two away (the first: any beam)
                    j = match[k - 1] if k > 0 else 0
                j = _walk_to_nearest(mx, my, j, beam_unit)
                match[k] = j
                nx, ny = target_normal[j, 0], target_normal[j, 1]
                matched_normal[k, 0], matched_normal[k, 1] = nx, ny
                snx = c * source_normal[i, 0] - s * source_normal[i, 1]
                sny = s * source_normal[i, 0] + c * source_normal[i, 1]
                candidate[k] = target_weight[j] > 0 and abs(nx * snx + ny * sny) >= cos_normal
            j = match[k]
            dx, dy = mx - target[j, 0], my - target[j, 1]
            residual[k] = matched_normal[k, 0] * dx + matched_normal[k, 1] * dy
            if candidate[k] and dx * dx + dy * dy < gate * gate:
                robust[k] = 1.0
                n_ok += 1
                abs_sum += abs(residual[k])
            else:
                robust[k] = 0.0
        searched = searched or moved
        if n_ok < min_inliers:
            status = REFINE_TOO_FEW
            break
        scale = max(1.2533 * abs_sum / n_ok, 1e-4)
        hessian[:, :] = 0.0
        gradient[:] = 0.0
        total = 0.0
        for k in range(n):
            if robust[k] == 0.0:
                continue
            scaled = residual[k] / (3.0 * scale)
            w = target_weight[match[k]] / (1.0 + scaled * scaled)
            robust[k] = w
            nx, ny = matched_normal[k, 0], matched_normal[k, 1]
            jz = ny * qx[k] - nx * qy[k]
            hessian[0, 0] += w * nx * nx
            hessian[0, 1] += w * nx * ny
            hessian[0, 2] += w * nx * jz
            hessian[1, 1] += w * ny * ny
            hessian[1, 2] += w * ny * jz
            hessian[2, 2] += w * jz * jz
            gradient[0] += w * nx * residual[k]
            gradient[1] += w * ny * residual[k]
            gradient[2] += w * jz * residual[k]
            total += w
        hessian[1, 0], hessian[2, 0], hessian[2, 1] = hessian[0, 1], hessian[0, 2], hessian[1, 2]
        delta = _solve_damped(hessian, gradient, 1e-6 * total)
        if not math.isfinite(delta[0] + delta[1] + delta[2]):
            status = REFINE_SINGULAR
            break
        pose[0] += delta[0]
        pose[1] += delta[1]
        psi = (pose[2] + delta[2] + math.pi) % TWO_PI - math.pi  # as frames.wrap_angle
        pose[2] = -math.pi if psi >= math.pi else psi
        history[done] = pose
        done += 1
        gate = max(min_gate, min(gate, 6.0 * scale + 0.01))
        last_step = math.hypot(delta[0], delta[1])
        if last_step < 3e-4 and abs(delta[2]) < 3e-5:
            status = REFINE_CONVERGED
            break
    if status == REFINE_CONVERGED:
        weighted_square = 0.0
        for k in range(n):
            weighted_square += robust[k] * residual[k] * residual[k]
        sigma2 = weighted_square / max(total, 1e-12)
    return (
        status,
        n,
        pose,
        history[:done].copy(),
        hessian,
        n_ok,
        gate,
        last_step,
        sigma2,
        total,
        robust,
        matched_normal,
    )
