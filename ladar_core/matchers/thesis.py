"""The thesis's histogram correlation, exactly as section 3.3 writes it.

The ten steps, on two scans (reference 1, current 2):

1. angle histograms of both scans — the angle of the segment between consecutive points,
   in 0.1 deg bins over 360 deg (3600 bins);
2. circular cross-correlation of the two histograms; its maximum is the rotation theta;
3. the main direction alpha: the highest bin of scan 1's angle histogram folded into a 90 deg
   window (perpendicular walls fall together), mapped to [-45, 45) deg;
4. rotate scan 1 by -alpha (its main direction onto the x axis);
5. rotate scan 2 by theta - alpha (onto scan 1, then onto the axis);
6. histogram of the x coordinates, modulo a 4 m window, in 1 cm bins;
7. circular correlation for the x translation (within +-2 m);
8. the same for y;
9. correlation for y;
10. the translation turned back by alpha into scan 1's frame (and by the heading into the
    navigation frame, which :mod:`ladar_core.navigation.odometry` does with eq 3.6).

A correlation whose maximum is not unique is an unusable match (section 3.3: "it does not
always determine a single value for the maximum correlation. When this occurs the result is not
appropriate to include as an update"). The moving-average smoothing filter of section 3.3.3 is
applied to both scans first (setting 0: none). Every setting is a parameter with the thesis's value
as its default; the result is quantized to the bins, as the thesis's was. The prior is not used:
the thesis had none.

Beyond the thesis, a match says which axes the scans do not constrain (a hallway): from the
normals of both scans' local line fits (:func:`.constraints.line_constraints`), as the improved
matcher's refinement does from its correspondences; the covariance is not estimated (NaN),
infinite along such an axis. The pose is the thesis's either way.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_real_fields, expected
from ..frames import rotation_2d, wrap_angle
from ..prep.features import local_geometry
from ..prep.filters import check_filter_setting, moving_average
from ..scan import Scan
from .base import Matcher, MatchFailure, MatchResult, MotionPrior, configured
from .constraints import line_constraints
from .correlation import circular_histogram, unique_argmax
from .diagnostics import ThesisDiagnostics

__all__ = ["ThesisConfig", "ThesisHistogramMatcher", "segment_angles"]


@dataclasses.dataclass(frozen=True)
class ThesisConfig:
    """Settings of the thesis's algorithm (defaults: the thesis's values).

    Attributes
    ----------
    angle_bin_deg : float
        Angle histogram bin, degrees (0.1).
    fold_deg : float
        Window the angle histogram is folded into for the main direction, degrees (90).
    distance_bin : float
        Distance histogram bin, metres (0.01).
    window : float
        Modulo window of the distance histograms, metres (4); translations up to half of it are
        found.
    filter_setting : int
        Moving-average filter length in points, 0–20 (0: none; chapter 4 uses 10 and 15).
    max_rotation_deg : float
        Largest rotation between two scans that step 2 searches, degrees (180: the whole
        circle, as the thesis). A smaller bound is the "additional knowledge such as vehicle
        dynamic limits" that section 3.3 suggests for harsher environments; it removes the
        half-turn ambiguity of a hallway, whose two walls look the same turned by 180 deg.
    """

    angle_bin_deg: float = 0.1
    fold_deg: float = 90.0
    distance_bin: float = 0.01
    window: float = 4.0
    filter_setting: int = 0
    max_rotation_deg: float = 180.0

    def __post_init__(self):
        check_real_fields(
            self, ("angle_bin_deg", "fold_deg", "distance_bin", "window"), low=0.0, low_open=True
        )
        n_angle = 360.0 / self.angle_bin_deg
        n_fold = self.fold_deg / self.angle_bin_deg
        n_dist = self.window / self.distance_bin
        for label, n in (
            ("360 / angle_bin_deg", n_angle),
            ("fold_deg / angle_bin_deg", n_fold),
            ("window / distance_bin", n_dist),
        ):
            if not (n >= 2 and abs(n - round(n)) < 1e-6):
                raise expected(f"ThesisConfig {label}", "a whole number >= 2", n)
        if abs(360.0 / self.fold_deg - round(360.0 / self.fold_deg)) > 1e-9:
            raise expected("ThesisConfig.fold_deg", "a divisor of 360", self.fold_deg)
        object.__setattr__(
            self,
            "filter_setting",
            check_filter_setting(self.filter_setting, "ThesisConfig.filter_setting"),
        )
        check_real_fields(self, ("max_rotation_deg",), low=0.0, high=180.0, low_open=True)

    @property
    def angle_bins(self) -> int:
        return round(360.0 / self.angle_bin_deg)

    @property
    def distance_bins(self) -> int:
        return round(self.window / self.distance_bin)


def segment_angles(points: np.ndarray, *, closed: bool) -> np.ndarray:
    """Direction of the segment from each point to the next (Fig 3.8), radians in [0, 2 pi).

    Parameters
    ----------
    points : numpy.ndarray, shape (m, 2)
        Points in scan order.
    closed : bool
        Include the segment from the last point back to the first (a full revolution).

    Returns
    -------
    numpy.ndarray, shape (m,) if closed else (m - 1,)
    """
    nxt = np.roll(points, -1, axis=0) if closed else points[1:]
    d = nxt - points[: len(nxt)]
    angle = np.arctan2(d[:, 1], d[:, 0])
    return np.where(angle < 0.0, angle + 2.0 * math.pi, angle)


def _closes_turn(scan: Scan) -> bool:
    return scan.is_full_turn


class ThesisHistogramMatcher(Matcher):
    """Histogram correlation as written in the thesis (section 3.3).

    Parameters
    ----------
    config : ThesisConfig, optional
    **settings
        Overrides of :class:`ThesisConfig` fields, e.g. ``filter_setting=15``.
    """

    name = "thesis"
    min_points = 3

    def __init__(self, config: ThesisConfig | None = None, **settings):
        self.config = configured(ThesisConfig, config, settings, self.name)
        cfg = self.config
        self._outside_bound = None  # rotation bins beyond max_rotation_deg
        if cfg.max_rotation_deg < 180.0:
            n = cfg.angle_bins
            offset = (np.arange(n) + n // 2) % n - n // 2  # signed rotation of each bin, bins
            self._outside_bound = np.abs(offset) * cfg.angle_bin_deg > cfg.max_rotation_deg + 1e-9

    def __repr__(self) -> str:
        return f"ThesisHistogramMatcher({self.config})"

    def prepare(self, scan: Scan):
        """Filtered points, their angle histogram and its spectrum (for the correlation), and the
        normals and weights of the raw scan's local line fits (for the degeneracy report)."""
        closed = _closes_turn(scan)
        pts = moving_average(scan.points(), self.config.filter_setting, closed=closed)
        angles = segment_angles(pts, closed=closed)
        hist = circular_histogram(angles, 2.0 * math.pi, self.config.angle_bins)
        geometry = local_geometry(scan)
        on_lines = geometry.weight > 0
        return pts, hist, np.fft.rfft(hist), geometry.normal[on_lines], geometry.weight[on_lines]

    def match_points(self, reference: Scan, current: Scan, prior: MotionPrior | None):
        cfg = self.config
        p1, h1, s1, n1, w1 = self.prepared(reference)
        p2, h2, s2, n2, w2 = self.prepared(current)
        # The circular correlation (as correlation.circular_correlation) from the spectra kept
        # with the scans. Integer counts correlate to integers; rounding makes ties exact.
        rotation_curve = np.rint(np.fft.irfft(s1 * np.conj(s2), h1.size))
        searched = rotation_curve
        if self._outside_bound is not None:
            searched = np.where(self._outside_bound, -1.0, rotation_curve)  # counts are >= 0
        k, ties = unique_argmax(searched)
        diagnostics = ThesisDiagnostics(
            angle_histograms=(h1, h2),
            rotation_correlation=rotation_curve,
            angle_bin=math.radians(cfg.angle_bin_deg),
        )
        if ties > 1:
            return MatchResult.unusable(
                MatchFailure.TIED_ROTATION,
                f"the angle correlation has {ties} equal maxima",
                diagnostics,
            )
        theta = wrap_angle(k * math.radians(cfg.angle_bin_deg))
        n_fold = round(cfg.fold_deg / cfg.angle_bin_deg)
        folded = h1.reshape(-1, n_fold).sum(axis=0)
        alpha_bin, _ = unique_argmax(folded)
        alpha = math.radians((alpha_bin + 0.5) * cfg.angle_bin_deg)
        if alpha >= math.radians(cfg.fold_deg / 2):
            alpha -= math.radians(cfg.fold_deg)
        q1 = p1 @ rotation_2d(-alpha).T
        q2 = p2 @ rotation_2d(theta - alpha).T
        diagnostics = dataclasses.replace(
            diagnostics, theta=theta, folded_histogram=folded, alpha=alpha, aligned_points=(q1, q2)
        )
        shifts = []
        n_dist = cfg.distance_bins
        # Rows: the distances along x and along y, both histograms and correlations at once.
        h_ref = circular_histogram(q1.T, cfg.window, n_dist)
        h_cur = circular_histogram(q2.T, cfg.window, n_dist)
        spectra = np.fft.rfft(h_ref, axis=1) * np.conj(np.fft.rfft(h_cur, axis=1))
        curves = np.rint(np.fft.irfft(spectra, n_dist, axis=1))
        for axis, label in ((0, "x"), (1, "y")):
            curve = curves[axis]
            kd, ties = unique_argmax(curve)
            pair = (h_ref[axis], h_cur[axis])
            step = {f"{label}_histograms": pair, f"{label}_correlation": curve}
            diagnostics = dataclasses.replace(diagnostics, **step)
            if ties > 1:
                return MatchResult.unusable(
                    MatchFailure.TIED_TRANSLATION,
                    f"the {label} correlation has {ties} equal maxima",
                    diagnostics,
                )
            shift = kd * cfg.distance_bin
            shifts.append(shift - cfg.window if shift >= cfg.window / 2 else shift)
        aligned_translation = np.array(shifts)
        translation = rotation_2d(alpha) @ aligned_translation
        diagnostics = dataclasses.replace(diagnostics, aligned_translation=aligned_translation)
        # Quality: how far the peak stands above the best rival outside its own lobe (1 deg).
        lobe = round(1.0 / cfg.angle_bin_deg)
        rivals = searched.copy()
        rivals[np.arange(k - lobe, k + lobe + 1) % rivals.size] = -np.inf
        second = rivals.max()
        quality = (
            float(1.0 - max(second, 0.0) / rotation_curve[k]) if rotation_curve[k] > 0 else 0.0
        )
        constraints = line_constraints(
            np.concatenate([n1, n2 @ rotation_2d(theta).T]), np.concatenate([w1, w2])
        )
        return MatchResult(
            pose=np.array([translation[0], translation[1], theta]),
            usable=True,
            quality=quality,
            degenerate_x=constraints.degenerate[0],
            degenerate_y=constraints.degenerate[1],
            covariance=constraints.covariance,
            diagnostics=diagnostics,
        )
