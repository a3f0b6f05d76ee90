"""Histograms and correlation helpers of the histogram matchers, against their definitions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.matchers.correlation import (
    circular_histogram,
    parabolic_offset,
    soft_circular_histogram,
)


def _soft_by_definition(values, period, bins, weights):
    """Each value splits its weight between the bins whose centres k * period / bins enclose it."""
    hist = np.zeros(bins)
    for v, w in zip(values, weights, strict=True):
        position = (v % period) * bins / period
        k = math.floor(position)
        frac = position - k
        hist[k % bins] += w * (1.0 - frac)
        hist[(k + 1) % bins] += w * frac
    return hist


@pytest.mark.parametrize(("period", "bins"), [(4.0, 400), (2.0 * math.pi, 3600), (1.0, 7)])
def test_soft_histogram_wraps_negative_and_far_values(period, bins):
    rng = np.random.default_rng(5)
    values = np.concatenate([rng.normal(0.0, 30.0, 300), [0.0, period, -period, 3 * period]])
    weights = rng.random(values.size)
    np.testing.assert_allclose(
        soft_circular_histogram(values, period, bins, weights),
        _soft_by_definition(values, period, bins, weights),
        atol=1e-9,
    )


def test_soft_histogram_rows_are_the_histograms_of_each_row():
    rng = np.random.default_rng(6)
    values, weights = rng.normal(0.0, 5.0, (2, 200)), rng.random((2, 200))
    rows = soft_circular_histogram(values, 4.0, 400, weights)
    assert rows.shape == (2, 400)
    for i in range(2):
        np.testing.assert_allclose(
            rows[i], soft_circular_histogram(values[i], 4.0, 400, weights[i])
        )
    # The total weight is kept, whatever the wrapping.
    np.testing.assert_allclose(rows.sum(axis=1), weights.sum(axis=1))


def test_hard_histogram_rows_are_the_histograms_of_each_row():
    rng = np.random.default_rng(7)
    values = rng.normal(0.0, 5.0, (2, 300))
    rows = circular_histogram(values, 4.0, 400)
    assert rows.shape == (2, 400)
    for i in range(2):
        np.testing.assert_array_equal(rows[i], circular_histogram(values[i], 4.0, 400))
    expected = np.bincount(np.floor(np.mod(values[1], 4.0) * 100).astype(int), minlength=400)
    np.testing.assert_array_equal(rows[1], expected)


def test_parabolic_offset_on_a_parabola_and_its_bounds():
    # Samples of -(x - 0.3)^2 at -1, 0, 1: the vertex is 0.3 bins right of the centre.
    left, centre, right = (-((x - 0.3) ** 2) for x in (-1.0, 0.0, 1.0))
    assert parabolic_offset(left, centre, right) == pytest.approx(0.3)
    assert parabolic_offset(np.float64(1.0), np.float64(1.0), np.float64(1.0)) == 0.0  # flat
    assert parabolic_offset(0.0, 1.0, 10.0) == 0.0  # no maximum at the centre: not convex down
    assert parabolic_offset(2.0, 1.0, -1.0) == -0.5  # vertex 1.5 bins left: clipped to half a bin
    assert parabolic_offset(-1.0, 1.0, 2.0) == 0.5


def test_soft_histogram_refuses_non_finite_values_and_mismatched_weights():
    with pytest.raises(ValueError, match="2 that are not"):
        soft_circular_histogram([0.5, np.nan, np.inf, 1.0], 4.0, 400)
    with pytest.raises(ValueError, match="1 that are not"):
        soft_circular_histogram([0.5, 1.0], 4.0, 400, [1.0, np.nan])
    with pytest.raises(ValueError, match="weights of shape"):
        soft_circular_histogram([0.5, 1.0], 4.0, 400, [1.0, 2.0, 3.0])


def test_rotation_peak_searches_its_window_across_the_wrap_and_reports_the_runner_up():
    from ladar_core.kernels import rotation_peak

    curve = np.zeros(360)
    curve[[358, 3, 10, 180]] = [5.0, 4.0, 2.0, 9.0]  # the 180 is outside every window below
    # Window 350..10 (start -10, reach 10): the peak at 358 wins, the next best outside its
    # lobe of 2 bins is the 4 at bin 3.
    k, second = rotation_peak(curve, -10, 10, 1.0, math.inf, 2)
    assert (k, second) == (358, 4.0)
    # A narrow prior around bin 3 (sigma 2 bins) prefers it to the higher but farther 358.
    k, _ = rotation_peak(curve, -7, 10, 1.0, 2.0, 2)
    assert k == 3
    # Nothing outside the lobe: the runner-up is 0.
    assert rotation_peak(np.r_[1.0, np.zeros(9)], 0, 1, 1.0, math.inf, 5)[1] == 0.0


def test_translation_peaks_take_the_deviation_from_the_expected_shift_modulo_the_window():
    from ladar_core.kernels import translation_peaks

    window, n = 4.0, 400
    shifts = np.arange(n) * window / n
    shifts = np.where(shifts >= window / 2, shifts - window, shifts)
    curves = np.zeros((2, n))
    curves[0, 395] = 1.0  # shift -0.05 m
    curves[0, 150] = 3.0  # shift 1.5 m: higher, but beyond the 1 m half-width
    curves[1, 10] = 1.0  # shift 0.10 m
    best, deviation = translation_peaks(
        curves, shifts, np.array([1.98, 0.0]), window, 1.0, math.inf
    )
    # Row 0 expects 1.98 m: the -0.05 m shift is 1.97 m away (modulo 4 m), beyond the 1 m
    # half-width; the 1.5 m shift is 0.48 m away and wins.
    assert best[0] == 150 and deviation[0] == pytest.approx(-0.48)
    assert best[1] == 10 and deviation[1] == pytest.approx(0.10)
    best, deviation = translation_peaks(curves, shifts, np.array([-1.98, 0.0]), window, 1.0, 0.1)
    # Expecting -1.98 m: the -0.05 m shift is 1.93 m away; the 1.5 m one is 0.52 m away across
    # the wrap of the window.
    assert best[0] == 150 and deviation[0] == pytest.approx(-0.52)


@pytest.mark.parametrize(("period", "bins"), [(4.0, 0), (4.0, 2.5), (0.0, 10), (np.inf, 10)])
def test_soft_histogram_refuses_a_bad_period_or_bin_count(period, bins):
    with pytest.raises(ValueError, match=r"bins|period"):
        soft_circular_histogram([0.5, 1.0], period, bins)
