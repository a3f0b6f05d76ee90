"""Typed match results: the kind of failure of an unusable match, each matcher's diagnostics."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ladar_core.frames import compose, rotation_2d
from ladar_core.matchers import (
    MATCHERS,
    HistogramDiagnostics,
    IcpDiagnostics,
    LineDiagnostics,
    MatchFailure,
    MatchResult,
    MotionPrior,
    ThesisDiagnostics,
    make_matcher,
)
from ladar_core.scan import Scan
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

LD_OEM = get_sensor("ld-oem-1000")

DIAGNOSTICS = {
    "thesis": ThesisDiagnostics,
    "histogram": HistogramDiagnostics,
    "icp": IcpDiagnostics,
    "icp-point": IcpDiagnostics,
    "lines": LineDiagnostics,
}


def _pair(seed=3):
    """Two noisy scans of the ant room 10 cm and 1.7 deg apart."""
    rng = np.random.default_rng(seed)
    pose = np.array([3.0, 5.0, 0.3])
    step = np.array([0.1, 0.02, math.radians(1.7)])
    scene = builtin_scene("ant")
    poses = (pose, compose(pose, step))
    return tuple(simulate_scan(scene, LD_OEM, p, noise_sigma=0.02, rng=rng) for p in poses)


def _square_scan():
    """200 points on the sides of a 4 m square about the scanner, 50 a side at equal spacing,
    turned by half a 0.1 deg bin: four sides of equal segment counts at 0, 90, 180 and 270 deg,
    whose angle histogram repeats every quarter turn exactly."""
    t = -2.0 + 4.0 * (np.arange(50) + 0.5) / 50
    two = np.full(50, 2.0)
    points = np.vstack([np.c_[two, t], np.c_[-t, two], np.c_[-two, -t], np.c_[t, -two]])
    points = points @ rotation_2d(math.radians(0.05)).T
    points = points[np.argsort(np.arctan2(points[:, 1], points[:, 0]))]
    return Scan(ranges=np.hypot(*points.T), angles=np.arctan2(points[:, 1], points[:, 0]))


def test_the_failure_codes_are_distinct_short_names():
    values = [code.value for code in MatchFailure]
    assert len(set(values)) == len(values)
    assert all(v == v.lower() and " " not in v for v in values)
    assert MatchFailure.NOT_CONVERGED == "refinement-not-converged"  # a StrEnum


def test_a_result_has_a_failure_exactly_when_it_is_unusable():
    with pytest.raises(ValueError, match="no failure for a usable match"):
        MatchResult(np.zeros(3), usable=True, failure=MatchFailure.SINGULAR)
    with pytest.raises(ValueError, match="a MatchFailure for an unusable match"):
        MatchResult(np.zeros(3), usable=False)
    with pytest.raises(ValueError, match="a MatchFailure for an unusable match"):
        MatchResult(np.zeros(3), usable=False, failure="refinement-not-converged")
    failed = MatchResult.unusable(MatchFailure.SINGULAR, "singular")
    assert not failed.usable and failed.failure is MatchFailure.SINGULAR
    assert failed.reason == "singular" and failed.diagnostics is None
    assert np.all(np.isnan(failed.pose))


@pytest.mark.parametrize("name", MATCHERS)
def test_every_matcher_answers_with_its_own_frozen_diagnostics(name):
    settings = {"filter_setting": 15} if name == "thesis" else {}  # the thesis's, for noise
    result = make_matcher(name, **settings).match(*_pair())
    assert result.usable, result.reason
    assert result.failure is None
    assert type(result.diagnostics) is DIAGNOSTICS[name]
    field = dataclasses.fields(result.diagnostics)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(result.diagnostics, field, None)


@pytest.mark.parametrize("name", MATCHERS)
def test_failures_before_the_matchers_own_work_have_a_code_and_no_diagnostics(name):
    a, b = _pair()
    matcher = make_matcher(name)
    few = b.with_ranges(np.where(np.arange(len(b)) < 2, b.ranges, np.nan))
    cases = {
        MatchFailure.NOT_A_SCAN: (a, "not a scan", None),
        MatchFailure.TOO_FEW_POINTS: (a, few, None),
        MatchFailure.INVALID_PRIOR: (a, b, np.zeros(2)),
    }
    for code, (reference, current, prior) in cases.items():
        result = matcher.match(reference, current, prior)
        assert result.failure is code, result.reason
        assert result.diagnostics is None


@pytest.mark.parametrize(
    ("name", "code"),
    [
        ("thesis", None),  # no line fits: clutter is matched, however badly
        ("histogram", MatchFailure.TOO_FEW_LINE_POINTS),
        ("icp", MatchFailure.TOO_FEW_LINE_POINTS),
        ("icp-point", MatchFailure.TOO_FEW_LINE_POINTS),
        ("lines", MatchFailure.TOO_FEW_LINES),
    ],
)
def test_clutter_is_too_few_lines_or_line_points(name, code):
    a, _ = _pair()
    clutter = Scan(np.random.default_rng(3).uniform(1, 10, len(a)), a.angles)
    result = make_matcher(name).match(clutter, a)
    assert result.failure is code, result.reason


def test_thesis_ties_are_named_by_their_step():
    square = _square_scan()
    result = make_matcher("thesis").match(square, square)
    assert result.failure is MatchFailure.TIED_ROTATION
    assert result.reason == "the angle correlation has 4 equal maxima"
    d = result.diagnostics
    assert d.rotation_correlation.shape == (3600,) and d.angle_bin == pytest.approx(
        math.radians(0.1)
    )
    assert d.theta is None and d.alpha is None and d.x_correlation is None
    # Along a wall sampled at every 1 cm bin of the 4 m window every shift ties.
    y = -2.0 + 0.005 + 0.01 * np.arange(400)
    wall = Scan(ranges=np.hypot(2.0, y), angles=np.arctan2(y, 2.0))
    result = make_matcher("thesis").match(wall, wall)
    assert result.failure is MatchFailure.TIED_TRANSLATION
    assert result.diagnostics.theta == 0.0 and result.diagnostics.aligned_translation is None


def test_a_rotation_outside_the_window_is_a_flat_rotation_correlation():
    box = Scene2D(segments=[[[0, 0], [8, 0]], [[8, 0], [8, 5]], [[8, 5], [0, 5]], [[0, 5], [0, 0]]])
    first = simulate_scan(box, LD_OEM, (3.0, 2.0, 0.0), noise_sigma=0.0)
    turned = simulate_scan(box, LD_OEM, (3.0, 2.0, math.radians(45.0)), noise_sigma=0.0)
    prior = MotionPrior(rotation_window=math.radians(5.0))
    result = make_matcher("histogram").match(first, turned, prior)
    assert result.failure is MatchFailure.FLAT_ROTATION
    assert result.diagnostics.rotation_window == (0.0, math.radians(5.0))
    assert result.diagnostics.alpha is None and result.diagnostics.histogram_pose is None
    lines = make_matcher("lines").match(first, turned, prior)
    assert lines.failure is MatchFailure.OUTSIDE_SEARCH_WINDOW
    assert lines.diagnostics.pose_history is None


@pytest.mark.parametrize(
    ("settings", "code", "words"),
    [
        ({"refine_iterations": 1}, MatchFailure.NOT_CONVERGED, "did not converge in 1"),
        ({"min_inlier_share": 1.0}, MatchFailure.TOO_FEW_CORRESPONDENCES, "correspondences of"),
    ],
)
def test_refinement_failures_have_their_codes_and_the_histogram_steps(settings, code, words):
    result = make_matcher("histogram", **settings).match(*_pair())
    assert result.failure is code
    assert words in result.reason
    d = result.diagnostics
    assert d.histogram_pose.shape == (3,) and d.u_support > 0 and d.v_support > 0
    assert d.refine_history.shape[1] == 3
    assert d.refine_inliers is None and d.direction_support is None


def test_every_refinement_status_but_convergence_has_a_code():
    from ladar_core import kernels
    from ladar_core.matchers.histogram import _REFINE_FAILURES

    assert _REFINE_FAILURES == {
        kernels.REFINE_TOO_FEW: MatchFailure.TOO_FEW_CORRESPONDENCES,
        kernels.REFINE_NOT_CONVERGED: MatchFailure.NOT_CONVERGED,
        kernels.REFINE_SINGULAR: MatchFailure.SINGULAR,
    }
    assert kernels.REFINE_CONVERGED not in _REFINE_FAILURES


def test_a_converged_refinement_fills_its_diagnostics():
    d = make_matcher("histogram").match(*_pair()).diagnostics
    assert d.degenerate_aligned == (False, False)
    assert d.refine_inliers > 0 and 0 < d.refine_sigma < 0.05
    assert d.information_eigenvalues.shape == (2,) and d.direction_support.shape == (2,)
    no_refine = make_matcher("histogram", refine=False).match(*_pair()).diagnostics
    assert no_refine.refine_history is None and no_refine.aligned_translation.shape == (2,)


@pytest.mark.parametrize("name", ["icp", "icp-point"])
def test_low_icp_fitness_keeps_the_fitness(name):
    result = make_matcher(name, max_correspondence_distance=0.002).match(*_pair())
    assert result.failure is MatchFailure.LOW_FITNESS
    assert result.diagnostics.fitness < 0.3
    assert f"{result.diagnostics.fitness:.2f}" in result.reason


def test_line_diagnostics_hold_the_lines_and_the_pairs():
    a, b = _pair()
    d = make_matcher("lines").match(a, b).diagnostics
    assert len(d.reference_lines) >= 2 and len(d.current_lines) >= 2
    assert d.pairs.ndim == 2 and d.pairs.shape[1] == 2
    assert d.pose_history.shape[1] == 3 and d.information_eigenvalues.shape == (2,)
    assert d.chi2 >= 0
