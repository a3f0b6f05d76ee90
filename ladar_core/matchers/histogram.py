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

from ..filters import check_filter_setting, moving_average
from ..frames import wrap_angle
from ..scan import Scan
from .base import Matcher, MatchResult, MotionPrior, configured
from .correlation import gaussian_spectrum, parabolic_offset, soft_circular_histogram
from .features import LocalGeometry, local_geometry

__all__ = ["HistogramConfig", "HistogramMatcher"]

TWO_PI = 2.0 * math.pi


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
    half_window, max_extent, min_linearity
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
    half_window: int = 5
    max_extent: float = 0.5
    min_linearity: float = 0.8
    refine: bool = True
    refine_iterations: int = 10
    refine_gate: float = 0.3
    refine_max_points: int = 1000
    min_gate: float = 0.05
    max_normal_angle_deg: float = 30.0
    min_constraint_share: float = 0.01
    min_direction_support: float = 3.0
    min_inlier_share: float = 0.25

    def __post_init__(self):
        for name in (
            "angle_bin_deg",
            "distance_bin",
            "window",
            "max_translation",
            "max_rotation_deg",
            "refine_gate",
            "min_gate",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"Expected a positive {name}, got {value!r}")
        check_filter_setting(self.filter_setting)
        if abs(360.0 / self.angle_bin_deg - round(360.0 / self.angle_bin_deg)) > 1e-6:
            raise ValueError(f"Expected angle_bin_deg to divide 360, got {self.angle_bin_deg!r}")
        if abs(self.window / self.distance_bin - round(self.window / self.distance_bin)) > 1e-6:
            raise ValueError("Expected distance_bin to divide window")


@dataclasses.dataclass(frozen=True, eq=False)
class _Prepared:
    geometry: LocalGeometry
    angle_spectrum: np.ndarray
    folded: np.ndarray
    support: float
    # What a scan contributes as the reference (its main direction and distance histograms),
    # computed at its first match as one and kept while it is the keyframe.
    as_reference: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True, eq=False)
class _ReferenceSide:
    alpha: float
    axes: np.ndarray
    weights: np.ndarray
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
        )
        hist = soft_circular_histogram(
            geometry.direction, TWO_PI, self._angle_bins, geometry.weight
        )
        fold = round(self._angle_bins / 4)
        folded = hist.reshape(4, fold).sum(axis=0)
        return _Prepared(geometry, np.fft.rfft(hist), folded, float(geometry.weight.sum()))

    def match_points(self, reference: Scan, current: Scan, prior: MotionPrior | None):
        cfg = self.config
        ref = self.prepared(reference)
        cur = self.prepared(current)
        for label, prep in (("reference", ref), ("current", cur)):
            if prep.support < cfg.min_axis_support:
                return MatchResult.failure(
                    f"{label} scan has too few points on lines (weight {prep.support:.1f})"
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
        if psi is None:
            return MatchResult.failure(
                "the direction histograms share nothing within the rotation window",
                rotation_correlation=rotation_curve,
            )
        side = self._reference_side(ref)
        alpha = side.alpha
        translation, axis_info = self._translation(
            side, cur, psi, prior_pose[:2], translation_window, translation_sigma
        )
        diagnostics = {
            "rotation_correlation": rotation_curve,
            "angle_bin": math.radians(cfg.angle_bin_deg),
            "rotation_window": (prior_pose[2], rotation_window),
            "alpha": alpha,
            "histogram_pose": np.array([*translation, psi]),
            **axis_info,
        }
        degenerate_aligned = axis_info["degenerate_aligned"]
        pose = np.array([translation[0], translation[1], psi])
        covariance = np.full((3, 3), np.nan)
        if not cfg.refine:
            flags = _flags_from_aligned(degenerate_aligned, alpha)
            return MatchResult(
                pose=pose,
                usable=True,
                quality=distinctness,
                degenerate_x=flags[0],
                degenerate_y=flags[1],
                covariance=covariance,
                diagnostics=diagnostics,
            )
        refined = self._refine(ref, cur, pose, prior_pose)
        diagnostics.update(refined.pop("diagnostics"))
        if refined["failure"]:
            return dataclasses.replace(
                MatchResult.failure(refined["failure"]), diagnostics=diagnostics
            )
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
        cfg = self.config
        n = self._angle_bins
        bin_width = TWO_PI / n
        spectrum = ref.angle_spectrum * np.conj(cur.angle_spectrum) * self._angle_kernel
        curve = np.fft.irfft(spectrum, n)
        reach = min(int(half_width / bin_width), n // 2)
        start = round(centre / bin_width) - reach
        values = np.take(curve, np.arange(start, start + 2 * reach + 1), mode="wrap")
        best = int(
            np.argmax(_prior_weighted(values, (np.arange(values.size) - reach) * bin_width, sigma))
        )
        k = (start + best) % n
        peak = float(curve[k])
        if not peak > 1e-9 * max(ref.support, 1.0):
            return None, curve, 0.0
        offset = parabolic_offset(curve[(k - 1) % n], peak, curve[(k + 1) % n])
        psi = wrap_angle((k + offset) * bin_width)
        lobe = round(math.radians(4.0 * cfg.angle_smoothing_deg + 1.0) / bin_width)
        outside = [
            part for part in (values[: max(best - lobe, 0)], values[best + lobe + 1 :]) if part.size
        ]
        second = max(float(part.max()) for part in outside) if outside else 0.0
        distinctness = min(1.0, max(0.0, 1.0 - max(second, 0.0) / peak))
        return psi, curve, distinctness

    def _main_direction(self, ref: _Prepared) -> float:
        """Main wall direction alpha of the reference, radians in [-pi/4, pi/4)."""
        folded = ref.folded
        n = folded.size
        spectrum = np.fft.rfft(folded) * self._fold_kernel
        smooth = np.fft.irfft(spectrum, n)
        k = int(np.argmax(smooth))
        offset = parabolic_offset(smooth[(k - 1) % n], smooth[k], smooth[(k + 1) % n])
        alpha = (k + offset) * (math.pi / 2) / n
        return alpha - math.pi / 2 if alpha >= math.pi / 4 else alpha

    def _reference_side(self, ref: _Prepared) -> _ReferenceSide:
        """The reference's main direction and distance histograms (cached on the scan)."""
        side = ref.as_reference.get("side")
        if side is None:
            alpha = self._main_direction(ref)
            ca, sa = math.cos(alpha), math.sin(alpha)
            axes = np.array([[ca, sa], [-sa, ca]])
            weights = self._axis_weights(ref.geometry, -alpha)
            histograms = soft_circular_histogram(
                axes @ ref.geometry.points.T, self.config.window, self._distance_bins, weights
            )
            spectra = np.fft.rfft(histograms, axis=1)
            side = _ReferenceSide(alpha, axes, weights, histograms, spectra)
            ref.as_reference["side"] = side
        return side

    def _axis_weights(self, geometry: LocalGeometry, turn: float) -> np.ndarray:
        """Weights, shape (2, m), of the points whose wall (turned by ``turn``) runs across the
        main direction u (first row) and across v (second row).

        A wall across u runs along v: ``|sin(direction + turn)|`` is large; across v, ``|cos|``.
        Both come from the normals ``(-sin, cos)`` of the directions with one product.
        """
        c, s = math.cos(turn), math.sin(turn)
        trig = np.abs(geometry.normal @ np.array([[-c, s], [s, c]]))
        return (trig >= self._across).T * geometry.weight

    def _translation(self, side: _ReferenceSide, cur, psi, prior_xy, half_width, sigma):
        """Translation along the main direction (u) and across it (v), both axes at once."""
        cfg = self.config
        c, s = math.cos(psi), math.sin(psi)
        # The current points turned by psi, then onto the reference's main axes.
        onto_axes = side.axes @ np.array([[c, -s], [s, c]])
        w_cur = self._axis_weights(cur.geometry, psi - side.alpha)
        n = self._distance_bins
        h_cur = soft_circular_histogram(onto_axes @ cur.geometry.points.T, cfg.window, n, w_cur)
        spectrum = side.spectra * np.conj(np.fft.rfft(h_cur, axis=1))
        curves = np.fft.irfft(spectrum * self._distance_kernel, n, axis=1)
        support = np.minimum(side.weights.sum(axis=1), w_cur.sum(axis=1))
        expected = side.axes @ prior_xy
        offset_from_prior = self._shifts[None, :] - expected[:, None]
        deviation = offset_from_prior - cfg.window * np.floor(offset_from_prior / cfg.window + 0.5)
        weighted = _prior_weighted(curves, deviation, sigma)
        best = np.argmax(np.where(np.abs(deviation) <= half_width, weighted, -np.inf), axis=1)
        aligned = np.zeros(2)
        info: dict = {"degenerate_aligned": [False, False]}
        for i, label in enumerate("uv"):
            info[f"{label}_histograms"] = (side.histograms[i], h_cur[i])
            info[f"{label}_correlation"] = curves[i]
            info[f"{label}_support"] = float(support[i])
            if support[i] < cfg.min_axis_support:
                info["degenerate_aligned"][i] = True
                aligned[i] = expected[i]
                continue
            k, curve = int(best[i]), curves[i]
            offset = parabolic_offset(curve[(k - 1) % n], curve[k], curve[(k + 1) % n])
            aligned[i] = expected[i] + deviation[i, k] + offset * cfg.distance_bin
        info["aligned_translation"] = aligned
        translation = side.axes.T @ aligned
        return translation, info

    def _refine(self, ref: _Prepared, cur: _Prepared, seed: np.ndarray, prior_pose: np.ndarray):
        cfg = self.config
        geo_r, geo_c = ref.geometry, cur.geometry
        usable_cur = np.flatnonzero(geo_c.weight > 0)
        stride = max(1, -(-usable_cur.size // cfg.refine_max_points))
        usable_cur = usable_cur[::stride]
        sx, sy = (np.ascontiguousarray(v) for v in geo_c.points[usable_cur].T)
        snx, sny = (np.ascontiguousarray(v) for v in geo_c.normal[usable_cur].T)
        rx, ry = (np.ascontiguousarray(v) for v in geo_r.points.T)
        rnx, rny = (np.ascontiguousarray(v) for v in geo_r.normal.T)
        rw = geo_r.weight
        n_src = sx.size
        bearings = geo_r.bearings
        neighbours = ref.as_reference.get("neighbours")
        if neighbours is None:
            neighbours = _bearing_neighbours(bearings, geo_r.closed)
            ref.as_reference["neighbours"] = neighbours
        pose = seed.copy()
        gate = cfg.refine_gate
        cos_normal = math.cos(math.radians(cfg.max_normal_angle_deg))
        min_inliers = max(10, cfg.min_inlier_share * n_src)
        jacobian = np.empty((3, n_src))
        history = []
        out = {"failure": "", "diagnostics": {}}

        def failed(reason: str) -> dict:
            return {"failure": reason, "diagnostics": {"refine_history": np.array(history)}}

        converged = False
        associated_at = None
        for _ in range(cfg.refine_iterations):
            c, s = math.cos(pose[2]), math.sin(pose[2])
            qx = c * sx - s * sy
            qy = s * sx + c * sy
            mx = qx + pose[0]
            my = qy + pose[1]
            moved = (
                associated_at is None
                or math.hypot(pose[0] - associated_at[0], pose[1] - associated_at[1]) > 0.005
                or abs(pose[2] - associated_at[2]) > 1e-3
            )
            if moved:
                # Correspondences: the reference point nearest in bearing (one of the two beams
                # around the moved point's bearing). Kept while the pose moves by less than
                # 5 mm and 0.06 deg from where they were found.
                associated_at = pose.copy()
                match = _nearest_in_bearing(np.arctan2(my, mx), bearings, neighbours)
                tx, ty = rx[match], ry[match]
                jacobian[0], jacobian[1] = rnx[match], rny[match]
                nx, ny = jacobian[0], jacobian[1]
                wm = rw[match]
                normal_agreement = np.abs(nx * (c * snx - s * sny) + ny * (s * snx + c * sny))
                candidate = (wm > 0) & (normal_agreement >= cos_normal)
            dx, dy = mx - tx, my - ty
            residual = nx * dx + ny * dy
            ok = candidate & (dx * dx + dy * dy < gate * gate)
            n_ok = int(np.count_nonzero(ok))
            if n_ok < min_inliers:
                return failed(
                    f"point-to-line refinement found {n_ok} correspondences of {n_src} "
                    f"line points (gate {gate:.3f} m)"
                )
            inlier = ok.astype(float)
            abs_res = np.abs(residual)
            scale = max(1.2533 * float(abs_res @ inlier) / n_ok, 1e-4)
            scaled = residual / (3.0 * scale)
            robust = inlier * wm / (1.0 + scaled * scaled)
            np.subtract(ny * qx, nx * qy, out=jacobian[2])
            weighted = jacobian * robust
            hessian = weighted @ jacobian.T
            gradient = weighted @ residual
            total = float(robust.sum())
            delta = -_solve_3x3(hessian + 1e-6 * total * _TRANSLATION_DAMPING, gradient)
            pose = pose + delta
            pose[2] = wrap_angle(float(pose[2]))
            history.append(pose.copy())
            gate = max(cfg.min_gate, min(gate, 6.0 * scale + 0.01))
            if math.hypot(delta[0], delta[1]) < 3e-4 and abs(delta[2]) < 3e-5:
                converged = True
                break
        if not converged:
            # Still moving after every iteration: sliding along a weakly constrained direction
            # (a hallway whose few cross features the correspondences lose), not converging.
            return failed(
                f"point-to-line refinement did not converge in {cfg.refine_iterations} "
                f"iterations (last step {1e3 * math.hypot(delta[0], delta[1]):.1f} mm)"
            )
        sigma2 = float(robust @ (residual * residual) / max(total, 1e-12))
        schur = hessian[:2, :2] - np.outer(hessian[:2, 2], hessian[2, :2]) / max(
            hessian[2, 2], 1e-12
        )
        eigenvalues, eigenvectors = _eigh_2x2(schur)
        # A direction is unconstrained when its information is a negligible share of the total
        # and no correspondence faces it: the slight tilt of noisy normals along a hallway's
        # walls adds up to a little information that is noise, not a measurement.
        weak = eigenvalues < cfg.min_constraint_share * total
        support = np.full(2, np.inf)
        if np.any(weak):
            facing = np.abs(np.outer(eigenvectors[0], nx) + np.outer(eigenvectors[1], ny)) >= 0.5
            support = facing.astype(float) @ robust
            weak &= support < cfg.min_direction_support
        degenerate = [False, False]
        for value_is_weak, vector in zip(weak, eigenvectors.T, strict=True):
            if value_is_weak:
                degenerate[0] |= abs(vector[0]) >= 0.5
                degenerate[1] |= abs(vector[1]) >= 0.5
                # Hold the unconstrained direction at the prior, not at what noise made of it.
                pose[:2] += vector * float(vector @ (prior_pose[:2] - pose[:2]))
        covariance = sigma2 * (np.linalg.pinv(hessian) if np.any(weak) else np.linalg.inv(hessian))
        for axis, flag in enumerate(degenerate):
            if flag:
                covariance[axis, :] = np.inf
                covariance[:, axis] = np.inf
        out.update(
            pose=pose,
            covariance=covariance,
            degenerate=degenerate,
            inlier_share=n_ok / max(n_src, 1),
            diagnostics={
                "refine_history": np.array(history),
                "refine_inliers": n_ok,
                "refine_sigma": math.sqrt(sigma2),
                "information_eigenvalues": eigenvalues / max(total, 1e-12),
                "direction_support": support,
            },
        )
        return out


_TRANSLATION_DAMPING = np.diag([1.0, 1.0, 0.0])


def _solve_3x3(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve a symmetric 3 x 3 system with a positive diagonal (Gauss-Newton's normal equations)
    by Cramer's rule on its unit-diagonal scaling; several times cheaper than a LAPACK call at
    this size. Falls back to :func:`numpy.linalg.solve` when the diagonal is not positive."""
    (a, b, c), (_, e, f), (_, _, i) = matrix.tolist()
    if not (a > 0 and e > 0 and i > 0):
        return np.linalg.solve(matrix, rhs)
    da, de, di = 1.0 / math.sqrt(a), 1.0 / math.sqrt(e), 1.0 / math.sqrt(i)
    b, c, f = b * da * de, c * da * di, f * de * di
    g0, g1, g2 = float(rhs[0]) * da, float(rhs[1]) * de, float(rhs[2]) * di
    m00, m01, m02 = 1.0 - f * f, c * f - b, b * f - c  # cofactors of the scaled matrix
    m11, m12, m22 = 1.0 - c * c, b * c - f, 1.0 - b * b
    det = m00 + b * m01 + c * m02
    if not abs(det) > 1e-15:
        return np.linalg.solve(matrix, rhs)
    return np.array(
        [
            da * (m00 * g0 + m01 * g1 + m02 * g2) / det,
            de * (m01 * g0 + m11 * g1 + m12 * g2) / det,
            di * (m02 * g0 + m12 * g1 + m22 * g2) / det,
        ]
    )


def _eigh_2x2(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (ascending) and unit eigenvectors (columns) of a symmetric 2 x 2 matrix, as
    :func:`numpy.linalg.eigh` gives them (up to the vectors' signs), in closed form."""
    (a, b), (_, c) = matrix.tolist()
    mean, radius = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    theta = 0.5 * math.atan2(2.0 * b, a - c)  # direction of the larger eigenvalue
    ct, st = math.cos(theta), math.sin(theta)
    return np.array([mean - radius, mean + radius]), np.array([[-st, ct], [ct, st]])


def _bearing_neighbours(bearings: np.ndarray, closed: bool):
    """For each slot ``j`` of ``searchsorted(bearings, b)``: the bearings just above and below
    and their beam indices, shape (m + 1,) each (a closed scan wraps round; an open one ends)."""
    m = bearings.size
    above, below = np.empty(m + 1), np.empty(m + 1)
    above[:m], below[1:] = bearings, bearings
    above_index, below_index = np.empty(m + 1, np.intp), np.empty(m + 1, np.intp)
    above_index[:m] = below_index[1:] = np.arange(m)
    if closed:
        above[m], above_index[m] = bearings[0] + TWO_PI, 0
        below[0], below_index[0] = bearings[-1] - TWO_PI, m - 1
    else:
        above[m], above_index[m] = np.inf, m - 1
        below[0], below_index[0] = -np.inf, 0
    return (above, above_index), (below, below_index), closed


def _nearest_in_bearing(bearing: np.ndarray, bearings: np.ndarray, neighbours) -> np.ndarray:
    """Index of the beam of ``bearings`` nearest to each ``bearing`` (radians, from arctan2)."""
    (above, above_index), (below, below_index), closed = neighbours
    if closed:  # into [bearings[0], bearings[0] + 2 pi)
        bearing = np.where(bearing < bearings[0], bearing + TWO_PI, bearing)
        bearing = np.where(bearing >= bearings[0] + TWO_PI, bearing - TWO_PI, bearing)
    slot = np.searchsorted(bearings, bearing)
    upper = np.take(above, slot) - bearing < bearing - np.take(below, slot)
    return np.where(upper, np.take(above_index, slot), np.take(below_index, slot))


def _prior_weighted(curve: np.ndarray, deviation: np.ndarray, sigma: float) -> np.ndarray:
    """A correlation curve weighed by the prior's Gaussian, to choose its peak (not to place it)."""
    if not math.isfinite(sigma):
        return curve
    return np.maximum(curve, 0.0) * np.exp(-0.5 * (deviation / sigma) ** 2)


def _flags_from_aligned(degenerate_aligned, alpha: float) -> tuple[bool, bool]:
    """Per-axis flags of the scan frame from flags along the main direction and across it."""
    flags = [False, False]
    for flag, axis_angle in zip(degenerate_aligned, (alpha, alpha + math.pi / 2), strict=True):
        if flag:
            flags[0] |= abs(math.cos(axis_angle)) >= 0.5
            flags[1] |= abs(math.sin(axis_angle)) >= 0.5
    return flags[0], flags[1]
