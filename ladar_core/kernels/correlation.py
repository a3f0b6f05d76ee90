"""Compiled histograms, spectra and correlations of the histogram matcher (numba): the soft
histograms of directions and distances, their FFTs, the circular correlations of two scans'
histograms, and the search for their peaks.

The FFTs are numpy.fft's, made available to compiled code by rocket-fft (the same DUCC0
transforms as scipy.fft). :mod:`ladar_core.matchers.correlation` and
:mod:`ladar_core.matchers.histogram` check the inputs and give the results their meaning; these
functions take float64 arrays of the documented shapes and do not check them (numba does not
check indices either). Every compiled function calls only functions of this module: numba keys a
cached compilation by its own source file, so a call into another module would not recompile
when that module changes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "angle_spectrum",
    "axis_histograms",
    "axis_spectra",
    "folded_peak",
    "parabolic_offset",
    "rotation_peak",
    "rotation_search",
    "soft_histograms",
    "translation_peaks",
    "translation_search",
]

TWO_PI = 2.0 * math.pi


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
    runs across that axis (see ``ladar_core.matchers.histogram.HistogramMatcher._translation``).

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
