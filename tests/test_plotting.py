"""Figure helpers: the centred correlation and the thesis-match panels."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from ladar_core.frames import compose
from ladar_core.matchers import HistogramMatcher, ThesisHistogramMatcher
from ladar_core.matchers.base import MatchFailure, MatchResult
from ladar_core.matchers.diagnostics import ThesisDiagnostics
from ladar_core.plotting import (
    centred_correlation,
    plot_correlation,
    plot_histogram_pair,
    plot_thesis_match,
)
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_centred_correlation_puts_negative_shifts_first():
    curve = np.array([10.0, 11.0, 12.0, 13.0, 14.0])
    shifts, values = centred_correlation(curve, 0.5)
    np.testing.assert_allclose(shifts, [-1.0, -0.5, 0.0, 0.5, 1.0])
    np.testing.assert_allclose(values, [13.0, 14.0, 10.0, 11.0, 12.0])
    shifts, values = centred_correlation(np.arange(4.0), 1.0)
    np.testing.assert_allclose(shifts, [-2, -1, 0, 1])
    np.testing.assert_allclose(values, [2, 3, 0, 1])


def test_histogram_pair_and_correlation_draw_what_they_are_given():
    _, ax = plt.subplots()
    plot_histogram_pair([1.0, 2.0, 0.0], [0.0, 3.0, 1.0], 2.0, ax)
    up, down = ax.get_lines()
    np.testing.assert_allclose(up.get_xdata(), [1.0, 3.0, 5.0])
    np.testing.assert_allclose(down.get_ydata(), [0.0, -3.0, -1.0])
    plot_correlation([4.0, 2.0, 1.0, 2.0], 1.0, ax, label="c")
    line = ax.get_lines()[-1]
    np.testing.assert_allclose(line.get_xdata(), [-2, -1, 0, 1])
    np.testing.assert_allclose(line.get_ydata(), [0.25, 0.5, 1.0, 0.5])


def _pair():
    rng = np.random.default_rng(5)
    ant, sensor = builtin_scene("ant"), get_sensor("ld-oem-1000")
    pose = np.array([3.5, 11.0, math.radians(20.0)])
    motion = np.array([0.2, -0.1, math.radians(3.0)])
    end = compose(pose, motion)
    a = simulate_scan(ant, sensor, pose, noise_sigma=0.02, rng=rng)
    b = simulate_scan(ant, sensor, end, noise_sigma=0.02, rng=rng)
    return a, b, motion


def test_thesis_match_panels_mark_found_and_truth():
    a, b, motion = _pair()
    result = ThesisHistogramMatcher(filter_setting=15).match(a, b)
    assert result.usable
    axes = plot_thesis_match(result, truth=motion, overlay=HistogramMatcher().match(a, b))
    assert axes.shape == (3, 2)
    rotation = axes[0, 1]
    found, true = (
        line.get_xdata()[0]
        for line in rotation.get_lines()
        if line.get_label() in ("found", "truth")
    )
    assert found == pytest.approx(math.degrees(result.pose[2]))
    assert true == pytest.approx(3.0)
    labels = [line.get_label() for line in axes[1, 1].get_lines()]
    assert labels[:2] == ["thesis-exact", "improved"]
    x_found = next(line for line in axes[1, 1].get_lines() if line.get_label() == "found")
    assert x_found.get_xdata()[0] == pytest.approx(100 * result.diagnostics.aligned_translation[0])


def test_thesis_match_draws_a_failed_match_up_to_its_failure():
    a, b, _ = _pair()
    full = ThesisHistogramMatcher(filter_setting=15).match(a, b)
    keep = ("angle_histograms", "rotation_correlation", "angle_bin")
    failed = MatchResult.unusable(
        MatchFailure.TIED_ROTATION,
        "the angle correlation has 2 equal maxima",
        ThesisDiagnostics(**{k: getattr(full.diagnostics, k) for k in keep}),
    )
    axes = plot_thesis_match(failed)
    assert "2 equal maxima" in axes[0, 1].get_title()
    assert "not reached" in axes[1, 0].texts[0].get_text()


def test_thesis_match_rejects_other_matchers():
    a, b, _ = _pair()
    with pytest.raises(ValueError, match="thesis-exact match"):
        plot_thesis_match(HistogramMatcher().match(a, b))


def test_thesis_match_overlays_only_the_histogram_matcher():
    a, b, _ = _pair()
    thesis = ThesisHistogramMatcher(filter_setting=15).match(a, b)
    with pytest.raises(ValueError, match="overlay from the histogram matcher"):
        plot_thesis_match(thesis, overlay=thesis)
    # An overlay that failed before the matcher's work has no curves to draw.
    failed = HistogramMatcher().match(a, "not a scan")
    axes = plot_thesis_match(thesis, overlay=failed)
    labels = [line.get_label() for line in axes[0, 1].get_lines()]
    assert "thesis-exact" in labels and "improved" not in labels
