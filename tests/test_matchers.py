"""Matchers: exactness on noise-free scans, robustness, degeneracy, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ladar_core.frames import compose, relative, wrap_angle
from ladar_core.matchers import (
    HistogramMatcher,
    MatchFailure,
    MotionPrior,
    ThesisHistogramMatcher,
    make_matcher,
)
from ladar_core.scan import Scan
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

LD_OEM = get_sensor("ld-oem-1000")
LMS = get_sensor("lms-200")


def _room(width, height, box):
    """A rectangular room with one corner cut off by a long oblique wall (from 40 % of the way
    along one side to 40 % of the way along the next) and a rectangular pillar: neither a quarter
    or half turn nor a shift maps it onto itself, as the thesis's method needs (a nearly
    symmetric room ties its angle correlation between the true turn and a half turn)."""
    bx, by, bw, bh = box
    corners = [(0, 0), (width, 0), (width, 0.6 * height), (0.6 * width, height), (0, height)]
    pillar = [(bx, by), (bx + bw, by), (bx + bw, by + bh), (bx, by + bh)]
    segments = [[corners[i], corners[(i + 1) % 5]] for i in range(5)]
    segments += [[pillar[i], pillar[(i + 1) % 4]] for i in range(4)]
    return Scene2D(segments=segments, name="random room")


def _errors(result, truth):
    error = result.pose - truth
    return np.hypot(error[0], error[1]), abs(wrap_angle(error[2]))


rooms = st.tuples(
    st.floats(8.0, 20.0),
    st.floats(6.0, 15.0),
    st.floats(0.1, 0.3),
    st.floats(0.65, 0.8),
    st.floats(0.5, 1.0),
    st.floats(0.5, 1.0),
)
motions = st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-10.0, 10.0))


def _pair(room, start, motion):
    width, height, fx, fy, bw, bh = room
    scene = _room(width, height, (fx * width, fy * height, bw, bh))
    pose1 = np.array(
        [1.0 + start[0] * (0.45 * width - 1.0), 1.0 + start[1] * (0.4 * height - 1.0), start[2]]
    )
    step = np.array([motion[0], motion[1], math.radians(motion[2])])
    pose2 = compose(pose1, step)
    scans = [
        simulate_scan(scene, LD_OEM.replace(range_resolution=0.0), p, noise_sigma=0.0)
        for p in (pose1, pose2)
    ]
    return scans, step


starts = st.tuples(st.floats(0, 1), st.floats(0, 1), st.floats(-math.pi, math.pi))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rooms, starts, motions)
def test_improved_matcher_is_exact_on_noise_free_random_rooms(room, start, motion):
    (reference, current), step = _pair(room, start, motion)
    result = HistogramMatcher().match(reference, current)
    assert result.usable, result.reason
    translation, rotation = _errors(result, step)
    assert translation < 1e-3
    assert math.degrees(rotation) < 0.01


def _half_window_apart(length: float) -> bool:
    """True when two walls ``length`` apart fall half the thesis's 4 m window apart (mod 4 m):
    their distance-histogram peaks then tie under a 2 m shift (DESIGN.md's aliasing pitfall)."""
    return abs(math.fmod(length, 4.0) - 2.0) < 0.25


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rooms, starts, motions)
def test_thesis_matcher_is_within_one_bin_on_noise_free_random_rooms(room, start, motion):
    assume(not (_half_window_apart(room[0]) or _half_window_apart(room[1])))
    (reference, current), step = _pair(room, start, motion)
    result = ThesisHistogramMatcher().match(reference, current)
    if not result.usable:
        assert "equal maxima" in result.reason
        assert result.failure in (MatchFailure.TIED_ROTATION, MatchFailure.TIED_TRANSLATION)
        return
    error = result.pose - step
    assert math.degrees(abs(wrap_angle(error[2]))) <= 0.1 + 1e-9
    # Rotation to the nearest 0.1 deg, then translation to the nearest cm along the main
    # direction: one bin each, plus what a 0.1 deg rotation error moves a 2 m lever.
    bound = 0.01 * math.sqrt(2) + 2.0 * math.radians(0.1)
    assert math.hypot(error[0], error[1]) <= bound


def test_thesis_matcher_on_a_hand_computed_example():
    """Five points on two walls; the current scan is the same points seen from 0.5 m, 0.25 m
    further on, without rotation. Segment directions 90, 90, 135, 180 deg in both scans give
    theta = 0; folded into 90 deg they make bin 0 the main direction, alpha = 0.05 deg (its
    centre); the x coordinates (2, 2, 2, 1, 0) and y coordinates (-1, 0, 1, 2, 2), each put at a
    bin centre (+5 mm), shift by exactly 50 and 25 bins: aligned translation (0.50, 0.25) m,
    turned back by alpha."""
    points = np.array([[2, -1], [2, 0], [2, 1], [1, 2], [0, 2]], dtype=float) + 0.005
    moved = points - [0.5, 0.25]

    def scan_of(pts):
        return Scan(ranges=np.hypot(*pts.T), angles=np.arctan2(pts[:, 1], pts[:, 0]))

    result = ThesisHistogramMatcher().match(scan_of(points), scan_of(moved))
    assert result.usable, result.reason
    alpha = math.radians(0.05)
    assert result.diagnostics.theta == 0.0
    assert result.diagnostics.alpha == pytest.approx(alpha)
    np.testing.assert_allclose(result.diagnostics.aligned_translation, [0.50, 0.25], atol=1e-12)
    expected = [
        0.5 * math.cos(alpha) - 0.25 * math.sin(alpha),
        0.5 * math.sin(alpha) + 0.25 * math.cos(alpha),
        0.0,
    ]
    np.testing.assert_allclose(result.pose, expected, atol=1e-12)


def test_thesis_matcher_reports_ties_as_unusable():
    # A straight wall sampled every centimetre over the whole 4 m window: one point per bin of
    # the distance histogram along it, so every shift along the wall correlates the same.
    y = -2.0 + 0.005 + 0.01 * np.arange(400)
    scan = Scan(ranges=np.hypot(2.0, y), angles=np.arctan2(y, 2.0))
    result = ThesisHistogramMatcher().match(scan, scan)
    assert not result.usable
    assert result.failure is MatchFailure.TIED_TRANSLATION
    assert result.reason == "the y correlation has 400 equal maxima"
    # The steps it reached are in the diagnostics, the translation it did not find is not.
    assert result.diagnostics.y_correlation.shape == (400,)
    assert result.diagnostics.aligned_translation is None


def test_thesis_matcher_half_turn_in_a_hallway_and_the_rotation_bound():
    # A hallway looks the same turned by 180 deg: searched over the whole circle (the thesis),
    # the angle correlation picks the half turn in about half of the noisy pairs; bounded to
    # +-90 deg (vehicle dynamics, section 3.3) it never does.
    hallway = builtin_scene("hallway")
    rng = np.random.default_rng(1)
    reference_pose = np.array([50.0, 1.25, math.radians(10.0)])
    current_pose = compose(reference_pose, np.array([0.05, 0.0, math.radians(1.0)]))
    full = ThesisHistogramMatcher(filter_setting=15)
    bounded = ThesisHistogramMatcher(filter_setting=15, max_rotation_deg=90.0)
    full_turns, bounded_turns = [], []
    for _ in range(12):
        a = simulate_scan(hallway, LD_OEM, reference_pose, noise_sigma=0.04, rng=rng)
        b = simulate_scan(hallway, LD_OEM, current_pose, noise_sigma=0.04, rng=rng)
        full_turns.append(math.degrees(full.match(a, b).pose[2]))
        bounded_turns.append(math.degrees(bounded.match(a, b).pose[2]))
    half_turns = np.abs(np.abs(full_turns) - 180.0) < 2.0
    assert 3 <= half_turns.sum() <= 9
    np.testing.assert_allclose(bounded_turns, 1.0, atol=0.15)
    # Where the full search was right, the bound changes nothing.
    np.testing.assert_array_equal(
        np.array(full_turns)[~half_turns], np.array(bounded_turns)[~half_turns]
    )
    for bad in (0.0, -5.0, 200.0, math.nan):
        with pytest.raises(ValueError, match="max_rotation_deg"):
            ThesisHistogramMatcher(max_rotation_deg=bad)


def test_180_degree_scanner_in_the_ant_room():
    scene = builtin_scene("ant")
    rng = np.random.default_rng(4)
    matcher = HistogramMatcher()
    worst = [0.0, 0.0]
    for _ in range(10):
        pose = np.array([rng.uniform(1.5, 5.5), rng.uniform(2.0, 13.0), rng.uniform(-3, 3)])
        step = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1)])
        scans = [
            simulate_scan(scene, LMS, p, noise_sigma=0.01, rng=rng)
            for p in (pose, compose(pose, step))
        ]
        result = matcher.match(*scans)
        assert result.usable, result.reason
        worst = np.maximum(worst, _errors(result, step))
    assert worst[0] < 0.02
    assert math.degrees(worst[1]) < 0.3


def test_hallway_is_flagged_degenerate_along_its_length():
    scene = builtin_scene("hallway")
    short_range = LD_OEM.replace(max_range=20.0)
    rng = np.random.default_rng(5)
    pose = np.array([50.0, 1.0, 0.0])
    step = np.array([0.3, 0.05, math.radians(1.0)])
    scans = [
        simulate_scan(scene, short_range, p, noise_sigma=0.02, rng=rng)
        for p in (pose, compose(pose, step))
    ]
    prior = MotionPrior(pose=np.array([0.25, 0.0, 0.0]))
    result = HistogramMatcher().match(*scans, prior=prior)
    assert result.usable
    assert result.degenerate_x and not result.degenerate_y
    assert result.pose[1] == pytest.approx(step[1], abs=0.01)
    assert result.pose[2] == pytest.approx(step[2], abs=math.radians(0.1))
    assert result.pose[0] == pytest.approx(0.25, abs=1e-3)  # held at the prior (truth 0.3)
    assert math.isinf(result.covariance[0, 0]) and np.isfinite(result.covariance[1, 1])
    room = HistogramMatcher().match(
        *[
            simulate_scan(builtin_scene("ant"), LD_OEM, p, noise_sigma=0.02, rng=rng)
            for p in ((3.0, 5.0, 0.2), (3.2, 5.1, 0.25))
        ]
    )
    assert not room.degenerate


def test_rotation_window_keeps_a_square_room_from_turning_by_90_degrees():
    square = Scene2D(
        segments=[[(0, 0), (10, 0)], [(10, 0), (10, 10)], [(10, 10), (0, 10)], [(0, 10), (0, 0)]]
    )
    pose = np.array([5.0, 5.0, 0.0])
    step = np.array([0.05, -0.05, math.radians(3.0)])
    scans = [simulate_scan(square, LD_OEM, p, noise_sigma=0.0) for p in (pose, compose(pose, step))]
    result = HistogramMatcher().match(*scans, prior=MotionPrior(rotation_window=math.radians(20)))
    assert math.degrees(abs(wrap_angle(result.pose[2] - step[2]))) < 0.01


def test_mounted_scanner_gives_the_vehicle_motion():
    scene = builtin_scene("ant")
    mount = (0.4, -0.2, math.radians(90.0))
    pose = np.array([3.0, 6.0, 0.3])
    step = np.array([0.15, 0.05, math.radians(4.0)])
    scans = [
        simulate_scan(scene, LD_OEM, p, noise_sigma=0.0, sensor_pose=mount)
        for p in (pose, compose(pose, step))
    ]
    for name in ("histogram", "icp"):
        result = make_matcher(name).match(*scans)
        translation, rotation = _errors(result, step)
        assert translation < 2e-3, name
        assert math.degrees(rotation) < 0.02, name
    # Without the mount conversion the answer is the scanner's motion, which is far off.
    bare = [s.__class__(ranges=s.ranges, angles=s.angles) for s in scans]
    assert _errors(make_matcher("histogram").match(*bare), step)[0] > 0.02


def _good_scan():
    return simulate_scan(builtin_scene("ant"), LD_OEM, (3.0, 5.0, 0.2), noise_sigma=0.0)


@pytest.mark.parametrize("name", ["thesis", "histogram", "icp", "icp-point"])
@pytest.mark.parametrize(
    ("case", "make"),
    [
        ("all NaN", lambda s: s.with_ranges(np.full(len(s), np.nan))),
        ("all inf", lambda s: s.with_ranges(np.full(len(s), np.inf))),
        ("all zero", lambda s: s.with_ranges(np.zeros(len(s)))),
        ("two points", lambda s: s.with_ranges(np.where(np.arange(len(s)) < 2, 3.0, np.nan))),
    ],
)
def test_bad_scans_give_unusable_results_with_a_reason(name, case, make):
    good = _good_scan()
    matcher = make_matcher(name)
    for reference, current in ((make(good), good), (good, make(good))):
        result = matcher.match(reference, current)
        assert not result.usable, case
        assert result.reason
        assert result.failure is MatchFailure.TOO_FEW_POINTS
        assert np.all(np.isnan(result.pose))


@pytest.mark.parametrize("name", ["thesis", "histogram", "icp"])
def test_mismatched_geometry_is_answered_not_raised(name):
    scene = builtin_scene("ant")
    wide = simulate_scan(scene, LD_OEM, (3.0, 5.0, 0.2), noise_sigma=0.0)
    narrow = simulate_scan(scene, LMS, (3.05, 5.0, 0.2), noise_sigma=0.0)
    result = make_matcher(name).match(wide, narrow)
    assert isinstance(result.usable, bool)
    if name == "histogram":
        assert result.usable
        assert _errors(result, relative((3.0, 5.0, 0.2), (3.05, 5.0, 0.2)))[0] < 0.01
    not_a_scan = make_matcher(name).match(wide, "not a scan")
    assert not not_a_scan.usable
    assert not_a_scan.failure is MatchFailure.NOT_A_SCAN
    assert not_a_scan.diagnostics is None


def test_icp_baselines_recover_a_small_motion():
    scene = builtin_scene("ant")
    rng = np.random.default_rng(8)
    pose = np.array([3.0, 5.0, 0.3])
    step = np.array([0.1, 0.02, math.radians(1.7)])
    scans = [
        simulate_scan(scene, LD_OEM, p, noise_sigma=0.02, rng=rng)
        for p in (pose, compose(pose, step))
    ]
    for name in ("icp", "icp-point"):
        result = make_matcher(name).match(*scans)
        assert result.usable
        translation, rotation = _errors(result, step)
        assert translation < 0.02 and math.degrees(rotation) < 0.2, name


def test_unknown_matcher_name():
    with pytest.raises(KeyError, match="known matchers"):
        make_matcher("magic")


def _posts_hallway(spacing: float) -> Scene2D:
    """A 2 m wide hallway whose left wall has a 40 cm deep post every ``spacing`` metres: its
    length repeats with that period, like a row of door frames."""
    segments = [[(0.0, 0.0), (60.0, 0.0)], [(0.0, 2.0), (60.0, 2.0)]]
    for x in np.arange(5.0, 55.0, spacing):
        corners = [(x, 2.0), (x, 1.6), (x + 0.1, 1.6), (x + 0.1, 2.0)]
        segments += [[corners[i], corners[i + 1]] for i in range(3)]
    return Scene2D(segments=segments, name="hallway with posts")


@pytest.mark.parametrize("predicted", [0.1, 0.75])
def test_prior_sigma_picks_the_repeat_nearest_the_prediction(predicted):
    scene = _posts_hallway(0.7)
    sensor = LD_OEM.replace(max_range=6.0)
    pose = np.array([30.0, 1.0, 0.0])
    step = np.array([0.1, 0.02, 0.0])
    scans = [simulate_scan(scene, sensor, p, noise_sigma=0.0) for p in (pose, compose(pose, step))]
    prior = MotionPrior(pose=np.array([predicted, 0.0, 0.0]), translation_sigma=0.2)
    result = HistogramMatcher().match(*scans, prior=prior)
    assert result.usable and not result.degenerate
    # The posts repeat every 0.7 m: 0.1 and 0.8 fit equally; the prior decides which.
    nearest = 0.1 if predicted < 0.4 else 0.8
    assert result.pose[0] == pytest.approx(nearest, abs=0.01)
    assert result.pose[1] == pytest.approx(step[1], abs=0.005)


def test_prior_standard_deviations_must_be_positive():
    with pytest.raises(ValueError, match="standard deviations"):
        MotionPrior(translation_sigma=0.0)
    with pytest.raises(ValueError, match="standard deviations"):
        MotionPrior(rotation_sigma=-1.0)


@pytest.mark.parametrize("cls", [HistogramMatcher, ThesisHistogramMatcher])
def test_a_setting_the_matcher_does_not_have_is_named_with_its_settings(cls):
    with pytest.raises(ValueError, match=r"has no setting 'refin'; its settings: .*filter_setting"):
        cls(refin=False)
    with pytest.raises(ValueError, match="has no setting 'bogus'"):
        make_matcher(cls.name, bogus=1)


@pytest.mark.parametrize(
    "setting",
    [
        {"half_window": 0},
        {"refine_iterations": 0},
        {"refine_max_points": 2.5},
        {"max_extent": 0},
        # 450 bins: the main direction's fold onto 90 deg needs a whole number of bins there.
        {"angle_bin_deg": 0.8},
        {"angle_bin_deg": 0.7},
    ],
)
def test_improved_matcher_refuses_settings_its_fits_cannot_use(setting):
    name = next(iter(setting))
    with pytest.raises(ValueError, match=name):
        HistogramMatcher(**setting)


def test_a_reference_reused_as_keyframe_gives_the_match_from_scratch():
    # The reference's main direction and distance spectra are kept with it after its first
    # match; later matches against it must not depend on that.
    rng = np.random.default_rng(11)
    poses = [(3.0, 5.0, 0.2), (3.1, 5.05, 0.22), (3.25, 5.1, 0.26), (3.4, 5.2, 0.3)]
    scans = [
        simulate_scan(builtin_scene("ant"), LD_OEM, p, noise_sigma=0.02, rng=rng) for p in poses
    ]
    kept = HistogramMatcher()
    for current in scans[1:]:
        reused = kept.match(scans[0], current)
        fresh = HistogramMatcher().match(scans[0], current)
        assert reused.usable and fresh.usable
        np.testing.assert_array_equal(reused.pose, fresh.pose)
        np.testing.assert_array_equal(reused.covariance, fresh.covariance)
    # A 180 deg scanner (an open scan: the search by bearing ends instead of wrapping) the same.
    lms = [simulate_scan(builtin_scene("ant"), LMS, p, noise_sigma=0.01, rng=rng) for p in poses]
    kept = HistogramMatcher()
    kept.match(lms[0], lms[1])
    np.testing.assert_array_equal(
        kept.match(lms[0], lms[2]).pose, HistogramMatcher().match(lms[0], lms[2]).pose
    )


def test_the_closed_form_3x3_solve_inverse_and_2x2_eigen_agree_with_lapack():
    from ladar_core.kernels.refinement import _solve_damped, eigh_2x2, information_summary

    rng = np.random.default_rng(12)
    damping = np.diag([1.0, 1.0, 0.0])
    for _ in range(500):
        a = rng.normal(size=(3, 6))
        h = a @ a.T * 10 ** rng.uniform(-3, 5)
        h[2, 2] *= 10 ** rng.uniform(-4, 4)
        g = rng.normal(size=3)
        d = float(rng.choice([0.0, 1e-6 * h.trace()]))
        expected = -np.linalg.solve(h + d * damping, g)
        np.testing.assert_allclose(
            _solve_damped(h, g, d), expected, rtol=1e-9, atol=1e-12 * abs(expected).max()
        )
        values, vectors = eigh_2x2(h[0, 0], h[0, 1], h[1, 1])
        np.testing.assert_allclose(
            values, np.linalg.eigvalsh(h[:2, :2]), rtol=1e-9, atol=1e-9 * values.max()
        )
        np.testing.assert_allclose(h[:2, :2] @ vectors, vectors * values, atol=1e-9 * values.max())
        np.testing.assert_allclose(vectors.T @ vectors, np.eye(2), atol=1e-12)
        # The translation's information with the rotation marginalised, and the inverse.
        marginal, _, inverse = information_summary(h)
        schur = h[:2, :2] - np.outer(h[:2, 2], h[2, :2]) / h[2, 2]
        np.testing.assert_allclose(
            marginal, np.linalg.eigvalsh(schur), rtol=1e-7, atol=1e-9 * abs(marginal).max()
        )
        np.testing.assert_allclose(inverse @ h, np.eye(3), atol=1e-6)
    # A normal matrix (positive semi-definite) without a positive diagonal, or singular once
    # scaled, has no solution: NaN, which the refinement reports as singular.
    odd = np.array([[0.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    assert np.isnan(_solve_damped(odd, np.ones(3), 0.0)).all()
    assert np.isnan(_solve_damped(np.ones((3, 3)), np.ones(3), 0.0)).all()


def test_refinement_reports_normal_equations_without_a_rotation_as_singular():
    from ladar_core import kernels

    # Walls seen only head-on: every normal points through the sensor, so no residual changes
    # with the rotation and the normal matrix has a zero rotation row (exactly: n x q = 0).
    bearings = np.radians(np.arange(-180.0, 180.0, 30.0))
    normals = np.c_[np.cos(bearings), np.sin(bearings)]
    points = 2.0 * normals
    refined = kernels.point_to_line_refinement(
        points,
        normals,
        np.ones(len(points)),
        1000,
        points,
        normals,
        np.ones(len(points)),
        normals,
        np.array([0.01, 0.0, 0.0]),
        10,
        0.3,
        0.05,
        0.9,
        0.5,
    )
    assert refined.status == kernels.REFINE_SINGULAR
    np.testing.assert_array_equal(refined.pose, [0.01, 0.0, 0.0])  # left where it started
    assert refined.history.shape == (0, 3)


def test_refinement_result_is_named_and_its_fields_mean_what_they_say():
    from ladar_core import kernels

    # A square room 8 m across seen from inside: the current scan is the reference moved by a
    # known pose; the refinement from a seed a little off finds it, and the named fields agree.
    side = np.linspace(-4.0, 4.0, 161)[1:-1]
    walls = [(np.c_[side, np.full_like(side, y)], (0.0, -np.sign(y))) for y in (-4.0, 4.0)]
    walls += [(np.c_[np.full_like(side, x), side], (-np.sign(x), 0.0)) for x in (-4.0, 4.0)]
    target = np.concatenate([w for w, _ in walls])
    target_normal = np.concatenate([np.tile(n, (len(w), 1)) for w, n in walls])
    order = np.argsort(np.arctan2(target[:, 1], target[:, 0]))  # beam order
    target, target_normal = target[order], target_normal[order]
    truth = np.array([0.12, -0.05, 0.02])
    c, s = np.cos(truth[2]), np.sin(truth[2])
    rotation = np.array([[c, -s], [s, c]])
    source = (target - truth[:2]) @ rotation  # the reference's points in the moved sensor frame
    source_normal = target_normal @ rotation
    beam_unit = target / np.linalg.norm(target, axis=1)[:, None]
    refined = kernels.point_to_line_refinement(
        source,
        source_normal,
        np.ones(len(source)),
        300,
        target,
        target_normal,
        np.ones(len(target)),
        beam_unit,
        truth + np.array([0.03, 0.02, -0.01]),
        30,
        0.3,
        0.05,
        0.9,
        0.5,
    )
    assert isinstance(refined, kernels.Refinement)
    assert refined._fields == (
        "status",
        "n_used",
        "pose",
        "history",
        "hessian",
        "n_matched",
        "gate",
        "last_step",
        "sigma2",
        "total_weight",
        "robust_weight",
        "matched_normal",
    )
    assert refined.status == kernels.REFINE_CONVERGED
    np.testing.assert_allclose(refined.pose, truth, atol=1e-6)
    np.testing.assert_array_equal(refined.history[-1], refined.pose)
    used = len(source[:: -(-len(source) // 300)])  # an even subsample of at most 300
    assert refined.n_used == used and refined.robust_weight.shape == (used,)
    assert refined.matched_normal.shape == (used, 2)
    assert 0.9 * refined.n_used <= refined.n_matched <= refined.n_used
    assert refined.n_matched == np.count_nonzero(refined.robust_weight)
    assert refined.total_weight == pytest.approx(refined.robust_weight.sum())
    assert refined.hessian[0, 0] == pytest.approx(
        np.sum(refined.robust_weight * refined.matched_normal[:, 0] ** 2)
    )
    assert 0.05 <= refined.gate <= 0.3 and refined.last_step < 3e-4
    assert 0.0 <= refined.sigma2 < 1e-10  # noise-free walls


@pytest.mark.parametrize(
    ("n", "step_deg", "start"),
    [
        (720, 0.5, -np.pi),  # a spinning scanner
        (181, 1.0, -np.pi / 2),  # a SICK LMS
        # A spinning scanner's scan deskewed while turning: a little less than a turn, from 0.
        (710, 0.5, 0.0),
    ],
)
def test_the_walk_round_the_beams_finds_the_nearest_beam_from_any_start(n, step_deg, start):
    from ladar_core.kernels import refinement

    rng = np.random.default_rng(7)
    step = np.radians(step_deg)
    beam_index = np.flatnonzero(rng.random(n) > 0.3)  # gaps where beams had no return
    bearings = start + step * beam_index
    # Bearings all round, and exactly on beams and half-way between them (the ties).
    probes = np.r_[
        rng.uniform(-np.pi, np.pi, 2000),
        bearings,
        bearings + 0.5 * step,
        bearings - 0.5 * step,
        start + step * np.arange(n),
    ]
    beam_unit = np.c_[np.cos(bearings), np.sin(bearings)]
    for b in probes:
        off = np.abs(np.angle(np.exp(1j * (bearings - b))))
        nearest = int(np.argmin(off))
        # From the nearest beam itself, a few beams off, the first beam and anywhere: one as
        # near (the same beam, or half-way between two, the other).
        for begin in (nearest, (nearest + 5) % len(bearings), 0, int(rng.integers(len(bearings)))):
            walked = refinement._walk_to_nearest(3 * np.cos(b), 3 * np.sin(b), begin, beam_unit)
            assert off[walked] == pytest.approx(off[nearest], abs=1e-12), (b, begin)
