"""The improved histogram-correlation matcher (the package's default).

Still the thesis's method at heart — an angle histogram correlated for the rotation, distance
histograms along the main direction and across it correlated for the translation — with these
changes, each a switch in :class:`HistogramConfig`:

1. **Directions from local line fits** (:mod:`.features`) instead of the segment between two
   consecutive points: the noise that made the thesis's 0.1 deg histogram flat (max bin 3 of 720)
   averages out over a stretch of wall, and points that lie on no line get no weight.
2. **Soft binning and smoothing**: each direction splits its weight between the two nearest bins
   and the correlation is smoothed by a small Gaussian, so the peak moves continuously with the
   motion and is located to a fraction of a bin (parabolic interpolation).
3. **A search window from the prior**: the rotation is searched within ``max_rotation_deg`` of the
   predicted turn (a gyro, or zero), so the 90 deg ambiguity of a rectangular room cannot win; the
   translation within ``max_translation`` of the predicted one (at most a quarter of the modulo
   window, so that features half a window apart cannot alias).
4. **Per-axis evidence**: the translation along an axis is taken only from walls *across* that
   axis (walls along it carry no information about it and only blur the histogram). An axis with
   too little such wall is **degenerate** — a hallway — and keeps the prior's value.
5. **Point-to-line refinement** (optional, on by default), seeded by the histogram result:
   Gauss–Newton on the distances of the current points to the reference's local lines, with
   correspondences by bearing (the reference scan's own beam order), a shrinking gate and
   Cauchy weights. Its normal matrix gives the covariance and confirms degeneracy: a direction
   whose information is a negligible share of the total is flagged and held at the seed.

The matcher works with 180 deg scanners at 1 deg as well as 360 deg at 0.5 deg.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import kernels
from ..checks import check_integer_fields, check_real_fields, expected
from ..frames import wrap_angle
from ..prep.features import DEFAULT_HALF_WINDOW, LocalGeometry, local_geometry
from ..prep.filters import check_filter_setting, moving_average
from ..scan import Scan
from .base import Matcher, MatchFailure, MatchResult, MotionPrior, configured
from .constraints import MIN_CONSTRAINT_SHARE, MIN_DIRECTION_SUPPORT, summarize_constraints
from .correlation import gaussian_spectrum
from .diagnostics import HistogramDiagnostics

__all__ = ["HistogramConfig", "HistogramMatcher"]

TWO_PI = 2.0 * math.pi

# The kind of failure of each status the point-to-line refinement can fail with.
_REFINE_FAILURES = {
    kernels.REFINE_TOO_FEW: MatchFailure.TOO_FEW_CORRESPONDENCES,
    kernels.REFINE_NOT_CONVERGED: MatchFailure.NOT_CONVERGED,
    kernels.REFINE_SINGULAR: MatchFailure.SINGULAR,
}


@dataclasses.dataclass(frozen=True)
class HistogramConfig:
    """Settings of the improved histogram matcher.

    Attributes
    ----------
    angle_bin_deg : float
        Angle histogram bin, degrees.
    angle_smoothing_deg : float
        Standard deviation of the Gaussian smoothing of the angle correlation, degrees.
    max_rotation_deg : float
        Rotation search half-width about the prior's turn (zero without a prior), degrees.
    distance_bin : float
        Distance histogram bin, metres.
    distance_smoothing : float
        Standard deviation of the smoothing of the distance correlations, metres.
    window : float
        Modulo window of the distance histograms, metres.
    max_translation : float
        Translation search half-width per axis about the prior's, metres (capped at
        ``window / 4``).
    across_tolerance_deg : float
        A point counts for an axis when its wall is at least this angle away from parallel to
        the axis, degrees: a wall along an axis says nothing of the motion along it (0: every
        point counts for both axes; 90: none does).
    min_axis_support : float
        Least summed weight of such points in each scan for an axis not to be degenerate.
    filter_setting : int
        Optional moving-average filter (the thesis's), points; 0 (default) for none.
    half_window, max_extent, reach_beams, min_linearity
        Local line fits, see :func:`.features.local_geometry`.
    refine : bool
        Point-to-line refinement after the histogram step.
    refine_iterations : int
        Most Gauss–Newton iterations.
    refine_max_points : int
        The current scan's line points used by the refinement, at most (an even subsample).
    refine_gate : float
        Initial correspondence gate, metres; it shrinks with the residuals to ``min_gate``.
    min_gate : float
        Smallest gate, metres.
    max_normal_angle_deg : float
        Correspondences whose local lines differ by more than this are rejected.
    min_constraint_share : float
        A translation direction whose information (after the rotation is marginalised) is below
        this share of the total correspondence weight, and ...
    min_direction_support : float
        ... that fewer than this (summed weight) of correspondences face (normal within 60 deg of
        the direction), is degenerate: flagged, infinite in the covariance, and held at the
        prior.
    min_inlier_share : float
        Fewest correspondences, as a share of the current scan's line points, for a usable match.
        With refinement the match quality is that share (the overlap of the two scans); without,
        the distinctness of the rotation peak.
    correlated_points : float, optional
        How many of the refinement's residuals share one local line fit, by which the covariance
        from the residuals is scaled up (default ``2 * half_window + 1``, a fit's points).
    motion_sigma_share : float
        Share of the matched translation (turn) added in quadrature to the translation (rotation)
        σ: what the residuals do not see, in-scan motion left after compensation and walls
        sampled at other places from the moved scanner.
    ambiguity_distance : float
        A refined match further than this from the prior's translation, metres, is checked
        against the refinement run from the prior itself; a fit there as good (its inlier share
        within ``ambiguity_margin``) and further than this from the first makes the match
        ambiguous: not taken.
    ambiguity_margin : float
        See ``ambiguity_distance``.
    rotation_rival_share : float
        When the rotation peak stands less than this share above the highest turn outside its
        lobe (its distinctness), that turn is refined as well and the fit with more of the
        points on lines wins: two near-equal peaks are told apart by the points, not by height.

    A refined match that ends outside the search windows about the prior is not taken: the
    histogram step searched nothing there.
    """

    angle_bin_deg: float = 0.1
    angle_smoothing_deg: float = 0.25
    max_rotation_deg: float = 30.0
    distance_bin: float = 0.01
    distance_smoothing: float = 0.02
    window: float = 4.0
    max_translation: float = 1.0
    across_tolerance_deg: float = 20.0
    min_axis_support: float = 8.0
    filter_setting: int = 0
    half_window: int = DEFAULT_HALF_WINDOW
    max_extent: float = 0.5
    reach_beams: float = 0.0
    min_linearity: float = 0.8
    refine: bool = True
    refine_iterations: int = 10
    refine_gate: float = 0.3
    refine_max_points: int = 1000
    min_gate: float = 0.05
    max_normal_angle_deg: float = 30.0
    min_constraint_share: float = MIN_CONSTRAINT_SHARE
    min_direction_support: float = MIN_DIRECTION_SUPPORT
    min_inlier_share: float = 0.25
    correlated_points: float | None = None
    motion_sigma_share: float = 0.05
    ambiguity_distance: float = 0.05
    ambiguity_margin: float = 0.05
    rotation_rival_share: float = 0.1

    def __post_init__(self):
        positive = (
            "angle_bin_deg",
            "distance_bin",
            "window",
            "max_translation",
            "max_rotation_deg",
            "refine_gate",
            "min_gate",
            "max_extent",
        )
        check_real_fields(self, positive, low=0.0, low_open=True)
        non_negative = (
            "angle_smoothing_deg",
            "distance_smoothing",
            "min_axis_support",
            "max_normal_angle_deg",
            "min_direction_support",
            "motion_sigma_share",
            "ambiguity_distance",
            "ambiguity_margin",
            "reach_beams",
        )
        check_real_fields(self, non_negative, low=0.0)
        if self.correlated_points is not None:
            check_real_fields(self, ("correlated_points",), low=1.0)
        check_real_fields(self, ("across_tolerance_deg",), low=0.0, high=90.0)
        check_real_fields(
            self,
            ("min_linearity", "min_constraint_share", "min_inlier_share", "rotation_rival_share"),
            low=0.0,
            high=1.0,
        )
        check_integer_fields(self, ("half_window", "refine_iterations", "refine_max_points"), low=1)
        object.__setattr__(
            self,
            "filter_setting",
            check_filter_setting(self.filter_setting, "HistogramConfig.filter_setting"),
        )
        if abs(90.0 / self.angle_bin_deg - round(90.0 / self.angle_bin_deg)) > 1e-6:
            # The main direction is found in the histogram folded onto 90 deg.
            raise expected("HistogramConfig.angle_bin_deg", "a divisor of 90", self.angle_bin_deg)
        if abs(self.window / self.distance_bin - round(self.window / self.distance_bin)) > 1e-6:
            raise expected(
                "HistogramConfig.distance_bin",
                f"a divisor of window ({self.window!r})",
                self.distance_bin,
            )


@dataclasses.dataclass(frozen=True, eq=False)
class _Prepared:
    geometry: LocalGeometry
    angle_spectrum: np.ndarray
    support: float
    # What a scan contributes as the reference (its main direction and distance histograms),
    # computed at its first match as one and kept while it is the keyframe.
    as_reference: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True, eq=False)
class _ReferenceSide:
    alpha: float
    support: np.ndarray
    histograms: np.ndarray
    spectra: np.ndarray


class HistogramMatcher(Matcher):
    """Improved histogram correlation with prior windows, per-axis degeneracy and refinement.

    Parameters
    ----------
    config : HistogramConfig, optional
    **settings
        Overrides of :class:`HistogramConfig` fields, e.g. ``refine=False``.
    """

    name = "histogram"

    def __init__(self, config: HistogramConfig | None = None, **settings):
        self.config = configured(HistogramConfig, config, settings, self.name)
        cfg = self.config
        self._angle_bins = round(360.0 / cfg.angle_bin_deg)
        self._distance_bins = round(cfg.window / cfg.distance_bin)
        self._angle_kernel = gaussian_spectrum(
            self._angle_bins, cfg.angle_smoothing_deg / cfg.angle_bin_deg
        )
        self._distance_kernel = gaussian_spectrum(
            self._distance_bins, cfg.distance_smoothing / cfg.distance_bin
        )
        self._fold_kernel = gaussian_spectrum(
            self._angle_bins // 4, 4.0 * cfg.angle_smoothing_deg / cfg.angle_bin_deg
        )
        shifts = np.arange(self._distance_bins) * cfg.distance_bin
        self._shifts = np.where(shifts >= cfg.window / 2, shifts - cfg.window, shifts)
        self._across = math.cos(math.radians(90.0 - cfg.across_tolerance_deg))
        self._cos_normal_angle = math.cos(math.radians(cfg.max_normal_angle_deg))
        # The rotation peak's lobe, bins: a rival peak lies beyond it.
        self._rotation_lobe = round((4.0 * cfg.angle_smoothing_deg + 1.0) / cfg.angle_bin_deg)
        self._correlated_points = (
            2.0 * cfg.half_window + 1.0
            if cfg.correlated_points is None
            else float(cfg.correlated_points)
        )

    def __repr__(self) -> str:
        return f"HistogramMatcher({self.config})"

    def prepare(self, scan: Scan) -> _Prepared:
        """Local line geometry and the spectrum of the direction histogram of one scan."""
        cfg = self.config
        points = None
        if cfg.filter_setting > 1:
            points = moving_average(scan.points(), cfg.filter_setting, closed=scan.is_full_turn)
        geometry = local_geometry(
            scan,
            half_window=cfg.half_window,
            max_extent=cfg.max_extent,
            min_linearity=cfg.min_linearity,
            points=points,
            reach_beams=cfg.reach_beams,
        )
        spectrum, support = kernels.angle_spectrum(
            geometry.direction, geometry.weight, self._angle_bins
        )
        return _Prepared(geometry, spectrum, support)

    def match_points(self, reference: Scan, current: Scan, prior: MotionPrior | None):
        cfg = self.config
        ref = self.prepared(reference)
        cur = self.prepared(current)
        for label, prep in (("reference", ref), ("current", cur)):
            if prep.support < cfg.min_axis_support:
                return MatchResult.unusable(
                    MatchFailure.TOO_FEW_LINE_POINTS,
                    f"{label} scan has too few points on lines (weight {prep.support:.1f})",
                )
        prior_pose = np.zeros(3) if prior is None else prior.pose
        rotation_window = math.radians(cfg.max_rotation_deg)
        translation_window = min(cfg.max_translation, cfg.window / 4)
        rotation_sigma = translation_sigma = math.inf
        if prior is not None:
            rotation_window = min(rotation_window, prior.rotation_window)
            translation_window = min(translation_window, prior.translation_window)
            rotation_sigma, translation_sigma = prior.rotation_sigma, prior.translation_sigma

        psi, rotation_curve, distinctness = self._rotation(
            ref, cur, prior_pose[2], rotation_window, rotation_sigma
        )
        searched = (prior_pose[2], rotation_window)
        if psi is None:
            return MatchResult.unusable(
                MatchFailure.FLAT_ROTATION,
                "the direction histograms share nothing within the rotation window",
                HistogramDiagnostics(
                    rotation_correlation=rotation_curve,
                    angle_bin=math.radians(cfg.angle_bin_deg),
                    rotation_window=searched,
                ),
            )
        side = self._reference_side(ref)
        alpha = side.alpha
        translation, axis_info = self._translation(
            side, cur, psi, prior_pose[:2], translation_window, translation_sigma
        )
        diagnostics = HistogramDiagnostics(
            rotation_correlation=rotation_curve,
            angle_bin=math.radians(cfg.angle_bin_deg),
            rotation_window=searched,
            alpha=alpha,
            histogram_pose=np.array([*translation, psi]),
            **axis_info,
        )
        pose = diagnostics.histogram_pose.copy()
        if not cfg.refine:
            flags = _flags_from_aligned(diagnostics.degenerate_aligned, alpha)
            return MatchResult(
                pose=pose,
                usable=True,
                quality=distinctness,
                degenerate_x=flags[0],
                degenerate_y=flags[1],
                covariance=np.full((3, 3), np.nan),
                diagnostics=diagnostics,
            )
        refined = self._refine(ref, cur, pose, prior_pose)
        if distinctness < cfg.rotation_rival_share:
            psi2 = self._runner_up(rotation_curve, psi, prior_pose[2], rotation_window)
            if psi2 is not None:
                translation2, _ = self._translation(
                    side, cur, psi2, prior_pose[:2], translation_window, translation_sigma
                )
                rival = self._refine(ref, cur, np.array([*translation2, psi2]), prior_pose)
                if not rival["failure"] and (
                    refined["failure"] or rival["inlier_share"] > refined["inlier_share"]
                ):
                    refined = rival
        diagnostics = dataclasses.replace(diagnostics, **refined.pop("diagnostics"))
        if refined["failure"]:
            return MatchResult.unusable(refined["code"], refined["failure"], diagnostics)
        outside = _outside_windows(refined["pose"], prior_pose, translation_window, rotation_window)
        if outside:
            return MatchResult.unusable(MatchFailure.OUTSIDE_SEARCH_WINDOW, outside, diagnostics)
        if prior is not None:
            ambiguity = self._rival(ref, cur, refined, prior_pose)
            if ambiguity:
                return MatchResult.unusable(MatchFailure.AMBIGUOUS, ambiguity, diagnostics)
        return MatchResult(
            pose=refined["pose"],
            usable=True,
            quality=float(refined["inlier_share"]),
            degenerate_x=refined["degenerate"][0],
            degenerate_y=refined["degenerate"][1],
            covariance=refined["covariance"],
            diagnostics=diagnostics,
        )

    def _rotation(self, ref: _Prepared, cur: _Prepared, centre: float, half_width: float, sigma):
        n = self._angle_bins
        bin_width = TWO_PI / n
        reach = min(int(half_width / bin_width), n // 2)
        curve, k, offset, second = kernels.rotation_search(
            ref.angle_spectrum,
            cur.angle_spectrum,
            self._angle_kernel,
            n,
            round(centre / bin_width) - reach,
            reach,
            bin_width,
            sigma,
            self._rotation_lobe,
        )
        peak = float(curve[k])
        if not peak > 1e-9 * max(ref.support, 1.0):
            return None, curve, 0.0
        psi = wrap_angle((k + offset) * bin_width)
        distinctness = min(1.0, max(0.0, 1.0 - max(second, 0.0) / peak))
        return psi, curve, distinctness

    def _runner_up(self, curve, psi: float, centre: float, half_width: float) -> float | None:
        """The highest turn of the correlation ``curve`` within the window about ``centre``
        that lies outside the peak's lobe about ``psi`` (radians), or None."""
        n = self._angle_bins
        bin_width = TWO_PI / n
        reach = min(int(half_width / bin_width), n // 2)
        turns = round(centre / bin_width) + np.arange(-reach, reach + 1)
        values = curve[turns % n]
        apart = np.abs(wrap_angle(turns * bin_width - psi)) / bin_width
        values = np.where(apart > self._rotation_lobe, values, -np.inf)
        best = int(np.argmax(values))
        if not np.isfinite(values[best]):
            return None
        return float(wrap_angle(turns[best] * bin_width))

    def _main_direction(self, ref: _Prepared) -> float:
        """Main wall direction alpha of the reference, radians in [-pi/4, pi/4)."""
        quarter = self._angle_bins // 4
        peak = kernels.folded_peak(ref.angle_spectrum, self._fold_kernel, quarter)
        alpha = peak * (math.pi / 2) / quarter
        return alpha - math.pi / 2 if alpha >= math.pi / 4 else alpha

    def _reference_side(self, ref: _Prepared) -> _ReferenceSide:
        """The reference's main direction and distance histograms (cached on the scan)."""
        side = ref.as_reference.get("side")
        if side is None:
            alpha = self._main_direction(ref)
            ca, sa = math.cos(alpha), math.sin(alpha)
            axes = np.array([[ca, sa], [-sa, ca]])
            geometry = ref.geometry
            histograms, support, spectra = kernels.axis_spectra(
                geometry.points,
                geometry.normal,
                geometry.weight,
                axes,
                -alpha,
                self._across,
                self.config.window,
                self._distance_bins,
            )
            side = _ReferenceSide(alpha, support, histograms, spectra)
            ref.as_reference["side"] = side
        return side

    def _translation(self, side: _ReferenceSide, cur, psi, prior_xy, half_width, sigma):
        """Translation along the main direction (u) and across it (v), both axes at once.

        Each axis takes only the points whose wall runs across it: a wall across u runs along v,
        so its direction turned onto the reference's axes has a large ``|sin|``; across v, a
        large ``|cos|``.
        """
        cfg = self.config
        geometry = cur.geometry
        h_cur, curves, support, degenerate, aligned, translation = kernels.translation_search(
            side.spectra,
            side.support,
            side.alpha,
            geometry.points,
            geometry.normal,
            geometry.weight,
            psi,
            self._across,
            cfg.window,
            self._distance_bins,
            self._distance_kernel,
            self._shifts,
            prior_xy,
            half_width,
            sigma,
            cfg.min_axis_support,
        )
        # Fields of HistogramDiagnostics.
        info: dict = {"degenerate_aligned": tuple(degenerate.tolist())}
        for i, label in enumerate("uv"):
            info[f"{label}_histograms"] = (side.histograms[i], h_cur[i])
            info[f"{label}_correlation"] = curves[i]
            info[f"{label}_support"] = float(support[i])
        info["aligned_translation"] = aligned
        return translation, info

    def _rival(self, ref: _Prepared, cur: _Prepared, refined: dict, prior_pose: np.ndarray) -> str:
        """Why the refined match is ambiguous ("" when it is not): when it lies more than
        ``ambiguity_distance`` from the prediction, the refinement is run again from the
        prediction, and a second, different fit about as good (its inlier share within
        ``ambiguity_margin``) means the scans fit two motions: the histogram peak chose one by
        height alone."""
        cfg = self.config
        pose = refined["pose"]
        if math.hypot(*(pose[:2] - prior_pose[:2])) <= cfg.ambiguity_distance:
            return ""
        rival = self._refine(ref, cur, prior_pose.copy(), prior_pose)
        if rival["failure"]:
            return ""
        apart = math.hypot(*(rival["pose"][:2] - pose[:2]))
        if apart <= cfg.ambiguity_distance:
            return ""
        if rival["inlier_share"] < refined["inlier_share"] - cfg.ambiguity_margin:
            return ""
        return (
            f"two fits {apart:.2f} m apart: the histogram peak's ({refined['inlier_share']:.2f} "
            f"of the points fit) and the prediction's ({rival['inlier_share']:.2f})"
        )

    def _refine(self, ref: _Prepared, cur: _Prepared, seed: np.ndarray, prior_pose: np.ndarray):
        cfg = self.config
        geo_r, geo_c = ref.geometry, cur.geometry
        refined = kernels.point_to_line_refinement(
            geo_c.points,
            geo_c.normal,
            geo_c.weight,
            cfg.refine_max_points,
            geo_r.points,
            geo_r.normal,
            geo_r.weight,
            geo_r.beam_unit,
            seed,
            cfg.refine_iterations,
            cfg.refine_gate,
            cfg.min_gate,
            self._cos_normal_angle,
            cfg.min_inlier_share,
        )
        pose, total = refined.pose, refined.total_weight
        if refined.status != kernels.REFINE_CONVERGED:
            if refined.status == kernels.REFINE_TOO_FEW:
                failure = (
                    f"point-to-line refinement found {refined.n_matched} correspondences of "
                    f"{refined.n_used} line points (gate {refined.gate:.3f} m)"
                )
            elif refined.status == kernels.REFINE_NOT_CONVERGED:
                # Still moving after every iteration: sliding along a weakly constrained
                # direction (a hallway whose few cross features the correspondences lose).
                failure = (
                    f"point-to-line refinement did not converge in {cfg.refine_iterations} "
                    f"iterations (last step {1e3 * refined.last_step:.1f} mm)"
                )
            else:
                failure = "point-to-line refinement met singular normal equations"
            return {
                "failure": failure,
                "code": _REFINE_FAILURES[refined.status],
                "diagnostics": {"refine_history": refined.history},
            }
        summary = summarize_constraints(
            refined.hessian,
            total,
            refined.matched_normal,
            refined.robust_weight,
            sigma2=refined.sigma2,
            min_constraint_share=cfg.min_constraint_share,
            min_direction_support=cfg.min_direction_support,
            correlated_points=self._correlated_points,
            pose=pose,
            motion_share=cfg.motion_sigma_share,
        )
        # The slight tilt of noisy normals along a hallway's walls adds up to a little
        # information that is noise, not a measurement: such a direction keeps the prior.
        pose = summary.hold_weak(pose, prior_pose[:2])
        return dict(
            failure="",
            pose=pose,
            covariance=summary.covariance,
            degenerate=summary.degenerate,
            inlier_share=refined.n_matched / max(refined.n_used, 1),
            diagnostics={
                "refine_history": refined.history,
                "refine_inliers": refined.n_matched,
                "refine_sigma": math.sqrt(refined.sigma2),
                "information_eigenvalues": summary.eigenvalues / max(total, 1e-12),
                "direction_support": summary.support,
            },
        )


def _outside_windows(pose, prior_pose, translation_window: float, rotation_window: float) -> str:
    """Why ``pose`` lies outside the search windows about ``prior_pose`` ("" when inside)."""
    offset = pose[:2] - prior_pose[:2]
    turn = abs(wrap_angle(pose[2] - prior_pose[2]))
    if np.any(np.abs(offset) > translation_window):
        return (
            f"the refined match is {np.abs(offset).max():.3f} m from the prediction, outside "
            f"the {translation_window:.3f} m translation window searched"
        )
    if turn > rotation_window:
        return (
            f"the refined match turns {math.degrees(turn):.1f} deg from the prediction, outside "
            f"the {math.degrees(rotation_window):.1f} deg rotation window searched"
        )
    return ""


def _flags_from_aligned(degenerate_aligned, alpha: float) -> tuple[bool, bool]:
    """Per-axis flags of the scan frame from flags along the main direction and across it."""
    flags = [False, False]
    for flag, axis_angle in zip(degenerate_aligned, (alpha, alpha + math.pi / 2), strict=True):
        if flag:
            flags[0] |= abs(math.cos(axis_angle)) >= 0.5
            flags[1] |= abs(math.sin(axis_angle)) >= 0.5
    return flags[0], flags[1]
