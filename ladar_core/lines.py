"""Line extraction from a laser scan: the CAS toolbox's method (thesis section 3.4), vectorized.

The thesis tried the line extractor of the CAS Robot Navigation Toolbox (Arras) and dropped it
because it took over half a second per scan in MATLAB. The steps, as the thesis lists them, and
how they are done here:

1. The scan is cut where consecutive points jump apart (a range gap, an occlusion, a grazing
   surface: :func:`~ladar_core.matchers.features.split_runs`).
2. A **sliding window** of ``window`` points moves along each stretch; a total-least-squares line
   is fitted in every window at once from cumulative sums of the point moments.
3. The **model fidelity** of a window is the chi-square of its fit: the sum of squared
   perpendicular residuals over the variance the range noise gives them. A window whose fidelity
   is below the ``fidelity_level`` quantile of chi-square with ``window - 2`` degrees of freedom
   lies on a line.
4. Consecutive line windows form a **segment**. A segment is checked as a whole by the same test
   (short windows cannot see a blunt corner through the noise): one that fails is split at its
   point farthest from the chord between its end points, until every segment passes.
5. **Collinear segments are fused** (agglomeratively, closest pair first) while the difference of
   their ``(rho, theta)`` passes a chi-square test at the significance level ``fusion_alpha``;
   the points of a fused group are fitted again as one line.

Lines are in the Hough normal form of eq 3.8, ``x cos(theta) + y sin(theta) = rho`` in the
sensor frame, with ``rho >= 0`` and ``theta`` in ``[-pi, pi)``; each comes with its end points,
its number of points and the covariance of ``(rho, theta)``, propagated from the range noise
through the fit. The per-point noise across a line is the range noise projected on the line's
normal, ``range_sigma * |cos(incidence)|``, with a floor ``min_sigma`` for surface roughness and
range quantization; where a fit's residuals are larger than that noise explains (real walls),
the covariance is scaled up by its reduced chi-square.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy.special import chdtri, ndtri

from .scan import Scan

__all__ = [
    "LineConfig",
    "LineSet",
    "check_fields",
    "chi2_quantile",
    "extract_lines",
    "hough_votes",
]

TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True)
class LineConfig:
    """Settings of :func:`extract_lines`; the defaults suit both the LD-OEM 1000 (360 deg at
    0.5 deg, 2 cm noise) and the SICK LMS of the Intel log (180 deg at 1 deg, 1 cm steps).

    Attributes
    ----------
    window : int
        Points in the sliding window (at least 3).
    range_sigma : float
        Assumed 1-sigma range noise, metres.
    min_sigma : float
        Floor of the per-point noise across a line, metres (roughness, quantization, beam width).
    fidelity_level : float
        Quantile of chi-square a window's or segment's fit must stay below to be a line, in (0, 1).
    fusion_alpha : float
        Significance level of the collinearity test: two segments are fused unless their
        ``(rho, theta)`` differ by more than the ``1 - fusion_alpha`` quantile of chi-square with
        2 degrees of freedom, in (0, 1).
    gap_factor : float
        Consecutive points farther apart than ``gap_factor`` times the beam spacing at their range
        (and than ``min_gap``) start a new stretch; dimensionless.
    min_gap : float
        Smallest distance between consecutive points that starts a new stretch, metres.
    min_segment_points : int
        Fewest points of a segment.
    min_line_points : int
        Fewest points of a line.
    min_line_length : float
        Shortest line (its end points apart), metres.
    max_split_rounds : int
        Most rounds of splitting segments that fail the whole-segment test.
    """

    window: int = 7
    range_sigma: float = 0.02
    min_sigma: float = 0.005
    fidelity_level: float = 0.99
    fusion_alpha: float = 0.01
    gap_factor: float = 6.0
    min_gap: float = 0.1
    min_segment_points: int = 7
    min_line_points: int = 10
    min_line_length: float = 0.3
    max_split_rounds: int = 12

    def __post_init__(self):
        check_fields(self, ("range_sigma", "min_sigma", "gap_factor", "min_gap", "min_line_length"))
        check_fields(self, ("fidelity_level", "fusion_alpha"), low=0.0, high=1.0, strict=True)
        check_fields(self, ("window", "min_segment_points", "min_line_points"), low=3, integer=True)
        check_fields(self, ("max_split_rounds",), integer=True)
        if not self.range_sigma > 0 and not self.min_sigma > 0:
            raise ValueError("Expected range_sigma or min_sigma to be positive")


def check_fields(config, names, *, low=0.0, high=math.inf, strict=False, integer=False) -> None:
    """Check numeric fields of a settings object.

    Parameters
    ----------
    config : object
    names : iterable of str
        Attributes to check.
    low, high : float
        Bounds; each value must be finite (unless ``high`` is infinite and the value is) and in
        ``[low, high]``, or in ``(low, high)`` when ``strict``.
    integer : bool
        The values must be whole numbers.

    Raises
    ------
    ValueError
        Naming the first field out of range.
    """
    for name in names:
        value = getattr(config, name)
        ok = isinstance(value, int | float | np.integer | np.floating) and not isinstance(
            value, bool
        )
        ok = ok and not math.isnan(value) and (math.isfinite(value) or math.isinf(high))
        if ok and integer:
            ok = float(value).is_integer()
        if ok:
            above = low < value if strict else low <= value
            below = value <= high if math.isinf(high) or not strict else value < high
            ok = above and below
        if not ok:
            kind = "a whole number" if integer else "a number"
            bounds = f"({low}, {high})" if strict else f"[{low}, {high}]"
            raise ValueError(f"Expected {name} to be {kind} in {bounds}, got {value!r}")


def chi2_quantile(level: float, dof) -> np.ndarray:
    """Quantile of chi-square with ``dof`` degrees of freedom.

    Parameters
    ----------
    level : float
        Probability in (0, 1).
    dof : array_like
        Degrees of freedom (positive).

    Returns
    -------
    numpy.ndarray
        Same shape as ``dof``.
    """
    k = np.asarray(dof, dtype=float)
    whole = k.astype(np.intp)
    if k.size and np.all(whole == k) and whole.min() >= 1 and whole.max() <= _TABLE_DOF:
        return _chi2_table(float(level))[whole - 1]
    return chdtri(k, 1.0 - level)


_TABLE_DOF = 4096


@functools.lru_cache(maxsize=16)
def _chi2_table(level: float) -> np.ndarray:
    """Quantiles for 1 to ``_TABLE_DOF`` degrees of freedom (the iterative inverse is slow)."""
    return chdtri(np.arange(1.0, _TABLE_DOF + 1.0), 1.0 - level)


def _outlier_limit(level: float, count) -> np.ndarray:
    """Bound on the largest of ``count`` squared standard normal residuals at ``level``
    (Bonferroni): the chi-square (1 degree of freedom) quantile at ``1 - (1 - level) / count``."""
    return ndtri(1.0 - 0.5 * (1.0 - level) / np.asarray(count, dtype=float)) ** 2


@dataclasses.dataclass(frozen=True, eq=False)
class LineSet:
    """The lines of one scan (``k`` lines, fused from ``s`` segments, ``m`` valid points).

    Attributes
    ----------
    rho : numpy.ndarray, shape (k,)
        Distance of each line from the sensor, metres (``>= 0``).
    theta : numpy.ndarray, shape (k,)
        Direction of each line's normal from the sensor's x axis, radians in ``[-pi, pi)``.
    covariance : numpy.ndarray, shape (k, 2, 2)
        Covariance of ``(rho, theta)``: m², m·rad, rad².
    start, end : numpy.ndarray, shape (k, 2)
        End points: the extreme points of the line projected onto it, metres, in scan order.
    n_points : numpy.ndarray, shape (k,)
        Points fitted to each line.
    chi2 : numpy.ndarray, shape (k,)
        Sum of squared residuals over the modelled variances (about ``n_points - 2`` on a flat
        wall with the modelled noise).
    segment_start, segment_end : numpy.ndarray, shape (s, 2)
        End points of the segments (before fusion), projected onto their own fits, metres.
    segment_line : numpy.ndarray, shape (s,)
        Index of the line each segment was fused into (-1: its group was too short to be a line).
    points : numpy.ndarray, shape (m, 2)
        The scan's valid points, sensor frame, metres.
    point_line : numpy.ndarray, shape (m,)
        Line of each point (-1: none).
    """

    rho: np.ndarray
    theta: np.ndarray
    covariance: np.ndarray
    start: np.ndarray
    end: np.ndarray
    n_points: np.ndarray
    chi2: np.ndarray
    segment_start: np.ndarray
    segment_end: np.ndarray
    segment_line: np.ndarray
    points: np.ndarray
    point_line: np.ndarray

    def __len__(self) -> int:
        return int(self.rho.shape[0])

    @property
    def normal(self) -> np.ndarray:
        """Unit normals ``(cos theta, sin theta)``, shape (k, 2)."""
        return np.column_stack([np.cos(self.theta), np.sin(self.theta)])

    @property
    def length(self) -> np.ndarray:
        """Distance between the end points, metres, shape (k,)."""
        return np.hypot(*(self.end - self.start).T)

    @property
    def sigma_rho(self) -> np.ndarray:
        """1-sigma of ``rho``, metres, shape (k,)."""
        return np.sqrt(self.covariance[:, 0, 0])

    @property
    def sigma_theta(self) -> np.ndarray:
        """1-sigma of ``theta``, radians, shape (k,)."""
        return np.sqrt(self.covariance[:, 1, 1])

    @classmethod
    def empty(cls, points: np.ndarray | None = None) -> LineSet:
        """No lines (of a scan with the given valid points)."""
        points = np.zeros((0, 2)) if points is None else points
        none2 = np.zeros((0, 2))
        return cls(
            rho=np.zeros(0),
            theta=np.zeros(0),
            covariance=np.zeros((0, 2, 2)),
            start=none2,
            end=none2,
            n_points=np.zeros(0, dtype=np.intp),
            chi2=np.zeros(0),
            segment_start=none2,
            segment_end=none2,
            segment_line=np.zeros(0, dtype=np.intp),
            points=points,
            point_line=np.full(len(points), -1, dtype=np.intp),
        )


@dataclasses.dataclass(frozen=True, eq=False)
class _Points:
    """The valid points of a scan on separate arrays (metres) with their beams' unit vectors."""

    x: np.ndarray
    y: np.ndarray
    ux: np.ndarray
    uy: np.ndarray

    def __len__(self) -> int:
        return self.x.size


@dataclasses.dataclass(frozen=True, eq=False)
class _Fits:
    """Total-least-squares fits of groups of points, one entry per group (shape (g,) each)."""

    count: np.ndarray
    cx: np.ndarray  # centroid
    cy: np.ndarray
    cxx: np.ndarray  # scatter of the centred points
    cyy: np.ndarray
    cxy: np.ndarray
    nx: np.ndarray  # unit normal, oriented so that rho >= 0
    ny: np.ndarray
    rho: np.ndarray
    spread: np.ndarray  # sum of squared positions along the line about the centroid

    @property
    def theta(self) -> np.ndarray:
        return np.arctan2(self.ny, self.nx)

    @property
    def t_c(self) -> np.ndarray:
        """Position of the centroid along the line (direction (-ny, nx)) from the foot."""
        return self.nx * self.cy - self.ny * self.cx


def _tls(count, cx, cy, cxx, cyy, cxy) -> _Fits:
    """Line fits from the centroids and the scatter of groups of points."""
    along = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)  # direction of the largest scatter
    nx, ny = -np.sin(along), np.cos(along)
    rho = nx * cx + ny * cy
    flip = np.where(rho < 0, -1.0, 1.0)
    spread = 0.5 * (cxx + cyy) + np.hypot(0.5 * (cxx - cyy), cxy)
    return _Fits(count, cx, cy, cxx, cyy, cxy, nx * flip, ny * flip, rho * flip, spread)


def _group_fits(pts: _Points, label: np.ndarray, groups: int) -> _Fits:
    """Fits of the points with each label in ``range(groups)`` (labels < 0 are left out; every
    group must have points), from the centred points for accuracy far from the sensor."""
    keep = label >= 0
    lab, x, y = label[keep], pts.x[keep], pts.y[keep]
    count = np.bincount(lab, minlength=groups).astype(float)
    cx = np.bincount(lab, x, minlength=groups) / count
    cy = np.bincount(lab, y, minlength=groups) / count
    dx, dy = x - cx[lab], y - cy[lab]
    cxx = np.bincount(lab, dx * dx, minlength=groups)
    cyy = np.bincount(lab, dy * dy, minlength=groups)
    cxy = np.bincount(lab, dx * dy, minlength=groups)
    return _tls(count, cx, cy, cxx, cyy, cxy)


def _noise_variance(cfg: LineConfig, nx, ny, ux, uy):
    """Variance of points across a line with normal ``(nx, ny)`` seen along the beams
    ``(ux, uy)``: the range noise projected on the normal, plus the floor."""
    return (cfg.range_sigma * (nx * ux + ny * uy)) ** 2 + cfg.min_sigma**2


def _windows(cfg: LineConfig, pts: _Points, run: np.ndarray) -> np.ndarray:
    """Mask of the windows (by first point, shape (m - window + 1,)) that lie on a line."""
    w = cfg.window
    m = len(pts)
    x = pts.x - pts.x.mean()
    y = pts.y - pts.y.mean()
    moments = np.zeros((5, m + 1))
    np.cumsum(np.stack([x, y, x * x, y * y, x * y]), axis=1, out=moments[:, 1:])
    sx, sy, sxx, syy, sxy = moments[:, w:] - moments[:, :-w]
    cxx = sxx - sx * sx / w
    cyy = syy - sy * sy / w
    cxy = sxy - sx * sy / w
    residual = 0.5 * (cxx + cyy) - np.hypot(0.5 * (cxx - cyy), cxy)  # smallest eigenvalue
    along = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)
    mid = slice(w // 2, m - w + 1 + w // 2)  # the middle beam of each window
    variance = _noise_variance(cfg, -np.sin(along), np.cos(along), pts.ux[mid], pts.uy[mid])
    same_run = run[w - 1 :] == run[: m - w + 1]
    return same_run & (residual <= float(chi2_quantile(cfg.fidelity_level, w - 2)) * variance)


def _true_runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First and one-past-last index of each run of True in ``mask``."""
    padded = np.zeros(mask.size + 2, dtype=np.int8)
    padded[1:-1] = mask
    edges = padded[1:] - padded[:-1]
    return np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)


def _segment_labels(starts: np.ndarray, stops: np.ndarray, m: int) -> np.ndarray:
    """Label per point (-1 outside) of disjoint, sorted index ranges ``[starts, stops)``."""
    marks = np.zeros(m + 1, dtype=np.intp)
    marks[starts] += 1
    marks[stops] -= 1
    ordinal = np.cumsum(np.bincount(starts, minlength=m + 1)[:-1]) - 1
    return np.where(np.cumsum(marks[:-1]) > 0, ordinal, -1)


def _residual_chi2(cfg, pts: _Points, label, fits: _Fits):
    """Mask of the labelled points, their modelled variances across their lines, their squared
    residuals over those, and the sums per group."""
    keep = label >= 0
    lab = label[keep]
    nx, ny = fits.nx[lab], fits.ny[lab]
    residual = nx * pts.x[keep] + ny * pts.y[keep] - fits.rho[lab]
    variance = _noise_variance(cfg, nx, ny, pts.ux[keep], pts.uy[keep])
    ratio = residual * residual / variance
    return keep, variance, ratio, np.bincount(lab, ratio, minlength=fits.rho.size)


def _passes(cfg, chi2, count) -> np.ndarray:
    """The fidelity test of fits of ``count`` points with total ``chi2``."""
    return chi2 <= chi2_quantile(cfg.fidelity_level, np.maximum(count - 2, 1))


def _split_failing(cfg: LineConfig, pts: _Points, starts, stops):
    """Split segments that fail as a whole at the point farthest from their chord, until all
    pass (or ``max_split_rounds``).

    A segment fails when the chi-square of its fit exceeds the ``fidelity_level`` quantile, or
    when its worst point does (squared residual over variance beyond the quantile of chi-square
    with one degree of freedom at ``1 - (1 - fidelity_level) / n``, a Bonferroni bound over its
    ``n`` points): the sum alone misses a few points of another wall at the end of a long
    segment, where short windows cannot see a blunt corner through the noise.

    Returns the surviving ranges, their labels per point and their fits (None when no segment
    survives).
    """
    m = len(pts)
    for round_ in range(cfg.max_split_rounds + 1):
        keep = (stops - starts) >= cfg.min_segment_points
        starts, stops = starts[keep], stops[keep]
        if starts.size == 0:
            return starts, stops, None, None
        label = _segment_labels(starts, stops, m)
        fits = _group_fits(pts, label, starts.size)
        _, _, ratio, chi2 = _residual_chi2(cfg, pts, label, fits)
        count = stops - starts
        worst = np.maximum.reduceat(ratio, np.cumsum(count) - count)
        fail = ~_passes(cfg, chi2, fits.count) | (worst > _outlier_limit(cfg.fidelity_level, count))
        if not fail.any() or round_ == cfg.max_split_rounds:
            return starts, stops, label, fits
        # Distance of every point of a failing segment to the chord between its end points.
        failing = np.flatnonzero(fail)
        index = np.flatnonzero(fail[label] & (label >= 0))
        group = label[index]
        ax, ay = pts.x[starts[group]], pts.y[starts[group]]
        bx, by = pts.x[stops[group] - 1] - ax, pts.y[stops[group] - 1] - ay
        distance = np.abs(bx * (pts.y[index] - ay) - by * (pts.x[index] - ax))
        interior = (index > starts[group]) & (index < stops[group] - 1)
        distance = np.where(interior, distance / np.maximum(np.hypot(bx, by), 1e-12), -1.0)
        order = np.lexsort((-distance, group))
        first = np.concatenate([[True], group[order][1:] != group[order][:-1]])
        split_at = index[order][first]  # one per failing segment, in segment order
        new_starts = np.concatenate([starts[~fail], starts[failing], split_at + 1])
        new_stops = np.concatenate([stops[~fail], split_at, stops[failing]])
        order = np.argsort(new_starts, kind="stable")
        starts, stops = new_starts[order], new_stops[order]
    raise AssertionError("unreachable")


def _line_covariance(cfg, pts: _Points, label, fits: _Fits):
    """Covariance of ``(rho, theta)`` of each group's fit and its chi-square, shapes (g, 2, 2)
    and (g,).

    With each point displaced by ``e_i`` along the normal, a total-least-squares fit moves by
    ``d theta = -sum(t_i e_i) / S`` and ``d rho = mean(e) - t_c sum(t_i e_i) / S``, where ``t_i``
    is the point's position along the line from the centroid, ``t_c`` the centroid's from the
    foot of the normal and ``S = sum(t_i^2)``. Where the residuals exceed what the modelled noise
    explains, the covariance is scaled by the reduced chi-square.
    """
    g = fits.rho.size
    keep, variance, _, chi2 = _residual_chi2(cfg, pts, label, fits)
    lab = label[keep]
    t = fits.nx[lab] * (pts.y[keep] - fits.cy[lab]) - fits.ny[lab] * (pts.x[keep] - fits.cx[lab])
    s0 = np.bincount(lab, variance, minlength=g)
    s1 = np.bincount(lab, variance * t, minlength=g)
    s2 = np.bincount(lab, variance * t * t, minlength=g)
    n, spread, t_c = fits.count, np.maximum(fits.spread, 1e-300), fits.t_c
    scale = np.maximum(1.0, chi2 / np.maximum(n - 2.0, 1.0))
    cov = np.empty((g, 2, 2))
    cov[:, 0, 0] = s0 / n**2 - 2.0 * t_c * s1 / (n * spread) + t_c**2 * s2 / spread**2
    cov[:, 0, 1] = -s1 / (n * spread) + t_c * s2 / spread**2
    cov[:, 1, 0] = cov[:, 0, 1]
    cov[:, 1, 1] = s2 / spread**2
    cov *= scale[:, None, None]
    return cov, chi2


def _refine_boundaries(cfg, pts: _Points, run, starts, stops, label, distance, core: _Fits):
    """Label per point after moving each boundary between neighbouring, non-collinear segments
    of a stretch to where the two fits explain the points best.

    Near a corner the windows cannot tell within the noise which wall the last few points belong
    to, and a point of the other wall at a segment's end tilts its fit. Around each boundary
    (``window`` points to either side, and the gap between the segments) the split that minimises
    the summed squared residuals over their variances is taken, the residuals from the
    segments' ``core`` fits (without their end points); points there that fit neither
    line (beyond the ``fidelity_level`` quantile of chi-square with one degree of freedom) are
    left out. Boundaries between segments that pass the collinearity test (``distance``, the
    squared Mahalanobis distances of the segments' lines) are left alone: they will be fused, and
    moving them would only fit the noise.
    """
    m = len(pts)
    w = cfg.window
    collinear = np.diagonal(distance, offset=1) <= -2.0 * math.log(cfg.fusion_alpha)
    left = np.flatnonzero(
        (run[starts[1:]] == run[stops[:-1] - 1]) & (starts[1:] - stops[:-1] <= w) & ~collinear
    )
    if left.size == 0:
        return label
    label = label.copy()
    right = left + 1
    fits = core
    lo = np.maximum(stops[left] - w, (starts[left] + stops[left]) // 2)
    hi = np.minimum(starts[right] + w, (starts[right] + stops[right] + 1) // 2)
    width = int((hi - lo).max())
    inside = np.arange(width) < (hi - lo)[:, None]
    index = np.minimum(lo[:, None] + np.arange(width), m - 1)
    x, y, ux, uy = pts.x[index], pts.y[index], pts.ux[index], pts.uy[index]

    def misfit(segment):
        nx, ny = fits.nx[segment][:, None], fits.ny[segment][:, None]
        residual = nx * x + ny * y - fits.rho[segment][:, None]
        return np.where(inside, residual**2 / _noise_variance(cfg, nx, ny, ux, uy), 0.0)

    r_left, r_right = misfit(left), misfit(right)
    cost = np.zeros((left.size, width + 1))
    np.cumsum(r_left - r_right, axis=1, out=cost[:, 1:])
    cost = np.where(np.arange(width + 1) <= (hi - lo)[:, None], cost, np.inf)
    split = np.argmin(cost, axis=1)  # the common term, the sum of r_right, is left out
    to_left = np.arange(width) < split[:, None]
    own = np.where(to_left, r_left, r_right)
    limit = float(chi2_quantile(cfg.fidelity_level, 1))
    new = np.where(own <= limit, np.where(to_left, left[:, None], right[:, None]), -1)
    label[index[inside]] = new[inside]
    return label


def _trim_ends(cfg, pts: _Points, label, core_label, core: _Fits, core_chi2) -> np.ndarray:
    """Leave out the end points of segments that do not fit the rest of their segment.

    A point of another wall at the end of a segment (at a corner whose other side has too few
    points for a segment of its own, or after a range jump) is within the noise for the windows
    but tilts the segment's fit. Every point of a segment outside its core (``core_label``, the
    segment without its ``window // 2`` end points) is compared with the core's fit: it is left
    out when its squared residual over its modelled variance exceeds the ``fidelity_level``
    quantile of chi-square with one degree of freedom times the core's own reduced chi-square
    (so that on noise-free data any point off the line goes, and on noisy data about
    ``1 - fidelity_level`` of the end points).
    """
    zone = np.flatnonzero((label >= 0) & (label != core_label))
    if zone.size == 0:
        return label
    g = label[zone]
    nx, ny = core.nx[g], core.ny[g]
    residual = nx * pts.x[zone] + ny * pts.y[zone] - core.rho[g]
    ratio = residual**2 / _noise_variance(cfg, nx, ny, pts.ux[zone], pts.uy[zone])
    scale = np.maximum(core_chi2 / np.maximum(core.count - 2.0, 1.0), 1e-8)
    drop = zone[ratio > float(chi2_quantile(cfg.fidelity_level, 1)) * scale[g]]
    if drop.size == 0:
        return label
    label = label.copy()
    label[drop] = -1
    return label


def _pair_distances(rho, theta, cov, rows, cols) -> np.ndarray:
    """Squared Mahalanobis distances between lines ``rows`` and ``cols``, shape
    (len(rows), len(cols)); a line seen with its normal reversed counts as the same line."""
    d_theta = np.mod(theta[rows][:, None] - theta[cols][None, :] + math.pi, TWO_PI) - math.pi
    d_rho = rho[rows][:, None] - rho[cols][None, :]
    flipped = np.abs(d_theta) > 0.5 * math.pi
    if flipped.any():
        d_theta = np.where(flipped, np.mod(d_theta, TWO_PI) - math.pi, d_theta)
        d_rho = np.where(flipped, rho[rows][:, None] + rho[cols][None, :], d_rho)
    c = cov[rows][:, None] + cov[cols][None, :]
    a, b, d = c[..., 0, 0], c[..., 0, 1], c[..., 1, 1]
    det = a * d - b * b
    q = (d * d_rho**2 - 2.0 * b * d_rho * d_theta + a * d_theta**2) / np.where(det > 0, det, 1.0)
    return np.where(det > 0, q, np.inf)


def _components(adjacent: np.ndarray) -> np.ndarray:
    """Connected components of a small symmetric boolean graph, numbered 0, 1, ... by their
    first node."""
    reach = (adjacent | np.eye(len(adjacent), dtype=bool)).astype(np.int32)
    while True:
        grown = ((reach @ reach) > 0).astype(np.int32)
        if np.array_equal(grown, reach):
            break
        reach = grown
    root = np.argmax(reach, axis=1)
    return np.unique(root, return_inverse=True)[1]


def _fuse(cfg, pts: _Points, label, fits: _Fits, cov, distance):
    """Fuse collinear segments. Returns the line of each segment (numbered 0, 1, ...), the label
    of each point by line and the fits of the lines.

    Two segments are collinear when their ``(rho, theta)`` differ by less than the
    ``1 - fusion_alpha`` quantile of chi-square with 2 degrees of freedom (``distance`` holds
    the squared Mahalanobis distances, shape (s, s)), or when the points of the shorter one fit
    the longer one's line within the same quantile of chi-square with as many degrees of freedom
    as it has points (a short, noisy segment is judged by its points rather than by its poorly
    known direction). Collinear segments are joined (connected components); a joined group
    whose common fit fails the fidelity test is fused again closest pair first, each fusion
    checked on the common fit so far.
    """
    s = fits.rho.size
    if s < 2:
        return np.arange(s), label, fits
    limit = -2.0 * math.log(cfg.fusion_alpha)  # chi-square quantile, 2 degrees of freedom
    # chi2[i, j]: the points of segment i against the line of segment j.
    inside = np.flatnonzero(label >= 0)
    x, y, ux, uy = (
        pts.x[inside, None],
        pts.y[inside, None],
        pts.ux[inside, None],
        pts.uy[inside, None],
    )
    residual = fits.nx * x + fits.ny * y - fits.rho
    ratio = residual**2 / _noise_variance(cfg, fits.nx, fits.ny, ux, uy)
    lab = label[inside]
    heads = np.flatnonzero(np.concatenate([[True], lab[1:] != lab[:-1]]))
    chi2 = np.add.reduceat(ratio, heads, axis=0)
    longer = fits.count[None, :] >= fits.count[:, None]
    fits_line = longer & (chi2 <= chi2_quantile(1.0 - cfg.fusion_alpha, fits.count)[:, None])
    group = _components((distance <= limit) | fits_line | fits_line.T)
    n_groups = int(group.max()) + 1
    if n_groups == s:
        return group, label, fits
    point_group = np.where(label >= 0, group[label], -1)
    joined = _group_fits(pts, point_group, n_groups)
    members = np.bincount(group, minlength=n_groups)
    bad = (members > 1) & ~_passes(
        cfg, _residual_chi2(cfg, pts, point_group, joined)[3], joined.count
    )
    if not bad.any():
        return group, point_group, joined
    group = group.copy()
    for g in np.flatnonzero(bad):
        segments = np.flatnonzero(group == g)
        group[segments] = s + _fuse_greedily(cfg, pts, label, fits, cov, segments, limit)
    group = np.unique(group, return_inverse=True)[1]
    point_group = np.where(label >= 0, group[label], -1)
    return group, point_group, _group_fits(pts, point_group, int(group.max()) + 1)


def _fuse_greedily(cfg, pts, label, fits, cov, segments, limit) -> np.ndarray:
    """Closest-pair-first fusion of a few segments, each fusion kept only when the common fit
    passes the fidelity test. Returns a group index (a segment number) per segment."""
    group = segments.copy()
    rho, theta, cov = fits.rho.copy(), fits.theta.copy(), cov.copy()
    while True:
        roots = np.unique(group)
        distance = _pair_distances(rho, theta, cov, roots, roots)
        np.fill_diagonal(distance, np.inf)
        order = np.argsort(distance, axis=None)
        for flat in order[distance.ravel()[order] <= limit]:
            i, j = roots[flat // roots.size], roots[flat % roots.size]
            trial = np.where(group == j, i, group)
            sub = np.where(np.isin(label, segments[trial == i]), 0, -1)
            fit = _group_fits(pts, sub, 1)
            one_cov, chi2 = _line_covariance(cfg, pts, sub, fit)
            if _passes(cfg, chi2, fit.count)[0]:
                group, rho[i], theta[i], cov[i] = trial, fit.rho[0], fit.theta[0], one_cov[0]
                break
        else:
            return group


def _end_points(pts: _Points, label, fits: _Fits):
    """End points of each group's points projected onto its line, in scan order, and the
    extent along it; shapes (g, 2), (g, 2), (g,)."""
    inside = np.flatnonzero(label >= 0)
    lab = label[inside]
    t = fits.nx[lab] * (pts.y[inside] - fits.cy[lab]) - fits.ny[lab] * (
        pts.x[inside] - fits.cx[lab]
    )
    order = np.argsort(lab, kind="stable")  # by group, then in scan order
    lab_sorted, t_sorted = lab[order], t[order]
    heads = np.flatnonzero(np.concatenate([[True], lab_sorted[1:] != lab_sorted[:-1]]))
    tails = np.concatenate([heads[1:], [lab_sorted.size]]) - 1
    t_lo = np.minimum.reduceat(t_sorted, heads)
    t_hi = np.maximum.reduceat(t_sorted, heads)
    forward = t_sorted[tails] >= t_sorted[heads]
    along = fits.t_c[:, None] + np.stack(
        [np.where(forward, t_lo, t_hi), np.where(forward, t_hi, t_lo)], axis=1
    )
    ends_x = fits.nx[:, None] * fits.rho[:, None] - fits.ny[:, None] * along
    ends_y = fits.ny[:, None] * fits.rho[:, None] + fits.nx[:, None] * along
    ends = np.stack([ends_x, ends_y], axis=2)  # (g, 2 ends, 2 coordinates)
    return ends[:, 0], ends[:, 1], t_hi - t_lo


def _compact(label: np.ndarray) -> tuple[np.ndarray, int]:
    """Labels renumbered 0, 1, ... in order (-1 kept), and how many there are."""
    present = np.zeros(int(label.max()) + 1 if label.size else 0, dtype=bool)
    present[label[label >= 0]] = True
    renumber = np.cumsum(present) - 1
    return np.where(label >= 0, renumber[np.maximum(label, 0)], -1), int(present.sum())


def extract_lines(scan: Scan, config: LineConfig | None = None) -> LineSet:
    """Extract the lines of a scan (see the module docstring for the steps).

    Parameters
    ----------
    scan : Scan
    config : LineConfig, optional

    Returns
    -------
    LineSet
        Empty when the scan has too few valid points or no stretch of wall.

    Raises
    ------
    ValueError
        If ``scan`` is not a :class:`~ladar_core.scan.Scan`.
    """
    if not isinstance(scan, Scan):
        raise ValueError(f"Expected a Scan, got {type(scan).__name__}")
    cfg = config or LineConfig()
    valid = scan.valid
    angles, ranges = scan.angles[valid], scan.ranges[valid]
    ux, uy = np.cos(angles), np.sin(angles)
    pts = _Points(ranges * ux, ranges * uy, ux, uy)
    points = np.column_stack([pts.x, pts.y])
    m = len(pts)
    if m < max(cfg.window, cfg.min_segment_points):
        return LineSet.empty(points)
    # Imported here: the line matcher imports this module, and the matchers package it.
    from .matchers.features import split_runs

    run = split_runs(points, angles, gap_factor=cfg.gap_factor, min_gap=cfg.min_gap)
    first, last = _true_runs(_windows(cfg, pts, run))
    starts, stops = first, last - 1 + cfg.window
    stops[:-1] = np.minimum(stops[:-1], starts[1:])  # neighbouring segments share no point
    starts, stops, label, range_fits = _split_failing(cfg, pts, starts, stops)
    if range_fits is None:
        return LineSet.empty(points)
    # Each segment's core: without its window // 2 end points, where a corner can hide.
    end = cfg.window // 2
    trim = np.where(stops - starts >= 2 * end + cfg.min_segment_points, end, 0)
    core_label = _segment_labels(starts + trim, stops - trim, m)
    core = _group_fits(pts, core_label, starts.size)
    core_cov, core_chi2 = _line_covariance(cfg, pts, core_label, core)
    every = np.arange(starts.size)
    distance = _pair_distances(core.rho, core.theta, core_cov, every, every)
    seg_label = _refine_boundaries(cfg, pts, run, starts, stops, label, distance, core)
    seg_label = _trim_ends(cfg, pts, seg_label, core_label, core, core_chi2)
    if seg_label is label:
        seg_fits = range_fits
        seg_cov, _ = _line_covariance(cfg, pts, label, range_fits)
        distance = _pair_distances(seg_fits.rho, seg_fits.theta, seg_cov, every, every)
    else:
        # Drop segments that the moved boundaries and trimmed ends left too short, and number
        # the rest again.
        count = np.bincount(seg_label[seg_label >= 0], minlength=starts.size)
        short = count[np.maximum(seg_label, 0)] < cfg.min_segment_points
        seg_label, n_seg = _compact(np.where(short, -1, seg_label))
        if n_seg == 0:
            return LineSet.empty(points)
        seg_fits = _group_fits(pts, seg_label, n_seg)
        seg_cov, _ = _line_covariance(cfg, pts, seg_label, seg_fits)
        every = np.arange(n_seg)
        distance = _pair_distances(seg_fits.rho, seg_fits.theta, seg_cov, every, every)
    group, label, fits = _fuse(cfg, pts, seg_label, seg_fits, seg_cov, distance)
    start, end, extent = _end_points(pts, label, fits)
    keep = (fits.count >= cfg.min_line_points) & (extent >= cfg.min_line_length)
    if not keep.any():
        return LineSet.empty(points)
    renumber = np.where(keep, np.cumsum(keep) - 1, -1)
    cov, chi2 = _line_covariance(cfg, pts, label, fits)
    seg_start, seg_end, _ = _end_points(pts, seg_label, seg_fits)
    theta = fits.theta[keep]
    return LineSet(
        rho=fits.rho[keep],
        theta=np.where(theta >= math.pi, -math.pi, theta),
        covariance=cov[keep],
        start=start[keep],
        end=end[keep],
        n_points=fits.count[keep].astype(np.intp),
        chi2=chi2[keep],
        segment_start=seg_start,
        segment_end=seg_end,
        segment_line=renumber[group],
        points=points,
        point_line=np.where(label >= 0, renumber[np.maximum(label, 0)], -1),
    )


def hough_votes(
    points, *, theta_bins: int = 720, rho_bin: float = 0.05, max_rho: float | None = None
):
    """The Hough space of a set of points (Fig 3.14): each point votes, at every normal direction
    ``theta``, for the line ``x cos(theta) + y sin(theta) = rho`` through it (``rho >= 0``).

    Parameters
    ----------
    points : array_like, shape (m, 2)
        Metres; non-finite rows are left out.
    theta_bins : int
        Bins of ``theta`` over ``[-pi, pi)``.
    rho_bin : float
        Width of a ``rho`` bin, metres.
    max_rho : float, optional
        Largest ``rho`` counted, metres (default: the farthest point).

    Returns
    -------
    votes : numpy.ndarray, shape (theta_bins, n_rho)
        Points voting for each cell.
    theta_edges : numpy.ndarray, shape (theta_bins + 1,)
        Radians.
    rho_edges : numpy.ndarray, shape (n_rho + 1,)
        Metres.

    Raises
    ------
    ValueError
        On a bad shape or non-positive bin settings.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"Expected points with shape (m, 2), got {pts.shape}")
    if not (theta_bins >= 1 and rho_bin > 0):
        raise ValueError("Expected theta_bins >= 1 and rho_bin > 0")
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if max_rho is None:
        max_rho = float(np.hypot(pts[:, 0], pts[:, 1]).max()) if len(pts) else 1.0
    n_rho = max(1, math.ceil(max_rho / rho_bin))
    theta_edges = np.linspace(-math.pi, math.pi, theta_bins + 1)
    centres = 0.5 * (theta_edges[:-1] + theta_edges[1:])
    rho = pts[:, :1] * np.cos(centres) + pts[:, 1:] * np.sin(centres)  # (m, theta_bins)
    cell = np.floor(rho / rho_bin).astype(np.intp)
    ok = (rho >= 0) & (cell < n_rho)
    flat = (np.broadcast_to(np.arange(theta_bins), rho.shape)[ok] * n_rho + cell[ok]).ravel()
    votes = np.bincount(flat, minlength=theta_bins * n_rho).reshape(theta_bins, n_rho)
    return votes, theta_edges, np.arange(n_rho + 1) * rho_bin
