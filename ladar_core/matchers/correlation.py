"""Histograms and circular cross-correlation, the two operations histogram matching is made of."""

from __future__ import annotations

import math

import numpy as np

from .. import kernels

__all__ = [
    "circular_correlation",
    "circular_histogram",
    "gaussian_spectrum",
    "parabolic_offset",
    "soft_circular_histogram",
    "unique_argmax",
]


def circular_histogram(values, period: float, bins: int, weights=None) -> np.ndarray:
    """Histogram of ``values`` taken modulo ``period`` into ``bins`` equal bins.

    Parameters
    ----------
    values : array_like, shape (m,) or (rows, m)
        Several rows give one histogram each, computed together.
    period : float
        The histogram covers ``[0, period)``; values wrap around.
    bins : int
    weights : array_like, same shape as ``values``, optional

    Returns
    -------
    numpy.ndarray, shape (bins,) or (rows, bins)
    """
    values = np.asarray(values, dtype=float)
    index = np.floor(np.mod(values, period) * (bins / period)).astype(np.intp)
    np.minimum(index, bins - 1, out=index)
    if values.ndim <= 1:
        return np.bincount(index.ravel(), weights=weights, minlength=bins).astype(float)
    rows = values.shape[0]
    index += (np.arange(rows) * bins)[:, None]
    w = None if weights is None else np.asarray(weights, float).ravel()
    hist = np.bincount(index.ravel(), weights=w, minlength=rows * bins).astype(float)
    return hist.reshape(rows, bins)


def soft_circular_histogram(values, period: float, bins: int, weights=None) -> np.ndarray:
    """Histogram modulo ``period`` with linear interpolation between bins.

    Bin ``k`` is centred on ``k * period / bins``; a value between two centres splits its weight
    between them in proportion to its closeness, so the histogram (and its correlation) moves
    continuously with the values and a correlation peak can be located to a fraction of a bin.

    Parameters
    ----------
    values : array_like, shape (m,) or (rows, m)
        Several rows give one histogram each, computed together.
    period : float
    bins : int
    weights : array_like, same shape as ``values``, optional

    Returns
    -------
    numpy.ndarray, shape (bins,) or (rows, bins)

    Raises
    ------
    ValueError
        For values or weights that are not finite, weights of another shape, no bins, or a
        period that is not positive.
    """
    if not (isinstance(bins, int | np.integer) and bins >= 1):
        raise ValueError(f"Expected a whole number of bins, at least 1, got {bins!r}")
    if not (math.isfinite(period) and period > 0):
        raise ValueError(f"Expected a positive period, got {period!r}")
    values = np.asarray(values, dtype=np.float64)
    rows = values.reshape(-1, values.shape[-1]) if values.ndim else values.reshape(1, 1)
    if weights is None:
        w = np.ones_like(rows)
    else:
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != values.shape:
            raise ValueError(f"Expected weights of shape {values.shape}, got {w.shape}")
        w = w.reshape(rows.shape)
    hist, non_finite = kernels.soft_histograms(
        np.ascontiguousarray(rows), float(period), int(bins), np.ascontiguousarray(w)
    )
    if non_finite:
        raise ValueError(f"Expected finite values and weights, got {non_finite} that are not")
    return hist[0] if values.ndim <= 1 else hist


def gaussian_spectrum(bins: int, sigma_bins: float) -> np.ndarray:
    """Real FFT of a circular Gaussian kernel of ``sigma_bins`` (multiply a spectrum to smooth).

    Returns
    -------
    numpy.ndarray, shape (bins // 2 + 1,)
    """
    freq = np.fft.rfftfreq(bins)
    return np.exp(-2.0 * (np.pi * sigma_bins * freq) ** 2)


def circular_correlation(reference, current) -> np.ndarray:
    """``c[k] = sum_i reference[i + k] * current[i]`` (indices modulo the length), by FFT.

    The maximum is at the shift ``k`` that carries ``current`` onto ``reference``: if
    ``reference(a) = current(a - s)`` then ``argmax c = s``.

    Parameters
    ----------
    reference, current : array_like, shape (n,)

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    n = len(reference)
    return np.fft.irfft(np.fft.rfft(reference) * np.conj(np.fft.rfft(current)), n)


def unique_argmax(values) -> tuple[int, int]:
    """Index of the maximum and how many entries share it.

    Returns
    -------
    index : int
        First index of the maximum.
    count : int
        Number of entries equal to the maximum (1 for a single maximum).
    """
    values = np.asarray(values)
    top = values.max()
    ties = np.flatnonzero(values == top)
    return int(ties[0]), int(ties.size)


def parabolic_offset(left: float, centre: float, right: float) -> float:
    """Sub-bin offset in [-0.5, 0.5] of the vertex of the parabola through three samples (0
    when they are not convex down)."""
    return kernels.parabolic_offset(float(left), float(centre), float(right))
