"""Line extraction from a laser scan: the CAS toolbox's method (thesis section 3.4), vectorized.

The thesis tried the line extractor of the CAS Robot Navigation Toolbox (Arras) and dropped it
because it took over half a second per scan in MATLAB. The steps, as the thesis lists them, and
how they are done here:

1. The scan is cut where consecutive points jump apart (a range gap, an occlusion, a grazing
   surface: :func:`~ladar_core.prep.features.split_runs`).
2. A **sliding window** of ``window`` points moves along each stretch; a total-least-squares line
   is fitted in every window at once. Every fit here, of a window, a segment or a line, comes
   from moments of the points (sums of ``1, x, y, x^2, x y, y^2``, and of the same weighted by
   the beams' directions for the noise model), and the moments of any run of consecutive points
   from one cumulative sum over the scan: no fit loops over points.
3. The **model fidelity** of a window is the chi-square of its fit: the sum of squared
   perpendicular residuals over the variance the range noise gives them. A window whose fidelity
   is below the ``fidelity_level`` quantile of chi-square with ``window - 2`` degrees of freedom
   lies on a line.
4. Consecutive line windows form a **segment**. A segment is checked as a whole, by its
   chi-square and by its worst point (short windows cannot see a blunt corner through the
   noise): one that fails is split at its point farthest from the chord between its end
   points, until every segment passes. The boundary between neighbouring segments of different
   walls is moved to where the two fits explain the points best, and end points that do not fit
   the rest of their segment are cut off, so that no point of one wall tilts another's line.
5. **Collinear segments are fused** when their ``(rho, theta)`` differ by less than the
   chi-square quantile at the significance level ``fusion_alpha`` (or the points of the shorter
   fit the longer's line at that level); a fused group whose common fit fails the fidelity test
   is fused again pair by pair. The points of each group are fitted again as one line.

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

from ..scan import Scan

__all__ = [
    "LineConfig",
    "LineSet",
    "check_fields",
    "chi2_quantile",
    "extract_lines",
    "hough_votes",
    "window_fidelity",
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


_DEFAULT = LineConfig()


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


def _quantiles(level: float, dof: np.ndarray) -> np.ndarray:
    """:func:`chi2_quantile` for whole, positive degrees of freedom, by table look-up."""
    table = _chi2_table(float(level))
    if dof.size and dof.max() > _TABLE_DOF:
        return chdtri(dof, 1.0 - level)
    return table[dof.astype(np.intp) - 1]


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
        Sum of squared residuals over the mean modelled variance of the line's points (about
        ``n_points - 2`` on a flat wall with the modelled noise).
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
    """The valid points of a scan and the prefix sums of their moments.

    ``prefix[k, i]`` sums moment ``k`` (of the first nine) over the first ``i`` points, so that
    the moments of any run of consecutive points are a difference of two columns; ``rows`` holds
    all 24 per point (and a column of zeros). The 24 moments are the products
    of the weights ``(1, ux^2, ux uy, uy^2)`` (the beams' unit vectors, for the noise model) with
    ``(1, x, y, x^2, x y, y^2)`` of the points about their mean ``origin``, in the order: the
    six with weight 1, the three weights alone, then the three weights times the five others
    (the first nine suffice for a fit and its chi-square, the rest serve the covariance).
    """

    x: np.ndarray
    y: np.ndarray
    ux: np.ndarray
    uy: np.ndarray
    origin: np.ndarray
    prefix: np.ndarray
    rows: np.ndarray

    def __len__(self) -> int:
        return self.x.size

    @classmethod
    def of(cls, x, y, ux, uy) -> _Points:
        origin = np.array([x.mean(), y.mean()])
        xc, yc = x - origin[0], y - origin[1]
        rows = np.zeros((24, x.size + 1))  # a last column of zeros, see moments
        rows[0, :-1], rows[1, :-1], rows[2, :-1] = 1.0, xc, yc
        rows[3, :-1], rows[4, :-1], rows[5, :-1] = xc * xc, xc * yc, yc * yc
        rows[6, :-1], rows[7, :-1], rows[8, :-1] = ux * ux, ux * uy, uy * uy
        rows[9:24] = (rows[6:9, None, :] * rows[None, 1:6, :]).reshape(15, -1)
        prefix = np.zeros((9, x.size + 1))
        np.cumsum(rows[:9, :-1], axis=1, out=prefix[:, 1:])
        return cls(x, y, ux, uy, origin, prefix, rows)

    def moments(self, starts, stops, rows: int = 24) -> np.ndarray:
        """The first ``rows`` (9 or 24) moments of the runs ``[starts, stops)``, shape
        (rows, g); the runs must be disjoint and sorted for all 24."""
        head = self.prefix[:, stops] - self.prefix[:, starts]
        if rows == 9:
            return head
        # The covariance moments are summed only when asked for, run by run.
        bounds = np.column_stack([starts, stops]).ravel()
        tail = np.add.reduceat(self.rows[9:], bounds, axis=1)[:, ::2]
        return np.concatenate([head, tail])


@dataclasses.dataclass(frozen=True, eq=False)
class _Fits:
    """Total-least-squares fits of groups of points, from their moments (shapes (g,))."""

    count: np.ndarray
    cx: np.ndarray  # centroid, sensor frame
    cy: np.ndarray
    nx: np.ndarray  # unit normal, oriented so that rho >= 0
    ny: np.ndarray
    rho: np.ndarray
    spread: np.ndarray  # sum of squared positions along the line about the centroid
    chi2: np.ndarray  # sum of squared residuals over the mean modelled variance
    covariance: np.ndarray | None  # (g, 2, 2) of (rho, theta)

    @property
    def theta(self) -> np.ndarray:
        return np.arctan2(self.ny, self.nx)


def _variance_sum(cfg, moments, nx, ny):
    """Sum of the modelled variance across a line of normal ``(nx, ny)`` over each group: the
    range noise projected on the normal, ``range_sigma^2 (n . u)^2``, plus ``min_sigma^2``."""
    r2 = cfg.range_sigma**2
    return (
        r2 * (nx * nx * moments[6] + 2.0 * nx * ny * moments[7] + ny * ny * moments[8])
        + cfg.min_sigma**2 * moments[0]
    )


def _variance_moments(cfg, moments, nx, ny) -> np.ndarray:
    """The same times ``(x, y, x^2, x y, y^2)``, shape (5, g)."""
    r2 = cfg.range_sigma**2
    return (
        r2 * (nx * nx * moments[9:14] + 2.0 * nx * ny * moments[14:19] + ny * ny * moments[19:24])
        + cfg.min_sigma**2 * moments[1:6]
    )


def _fits(cfg: LineConfig, moments: np.ndarray, origin, covariance: bool = True) -> _Fits:
    """Line fits of groups of points from their moments (24, g).

    With each point displaced by ``e_i`` along the normal, a total-least-squares fit moves by
    ``d theta = -sum(t_i e_i) / S`` and ``d rho = mean(e) - t_c sum(t_i e_i) / S``, where ``t_i``
    is the point's position along the line from the centroid, ``t_c`` the centroid's from the
    foot of the normal and ``S = sum(t_i^2)``; the covariance follows from the modelled variances
    of the ``e_i``, scaled up by the reduced chi-square where the residuals exceed them.
    """
    n = moments[0]
    mx, my = moments[1] / n, moments[2] / n
    cxx = moments[3] - moments[1] * mx
    cxy = moments[4] - moments[1] * my
    cyy = moments[5] - moments[2] * my
    half, deviation = 0.5 * (cxx + cyy), np.hypot(0.5 * (cxx - cyy), cxy)
    along = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)  # direction of the largest scatter
    nx, ny = -np.sin(along), np.cos(along)
    cx, cy = mx + origin[0], my + origin[1]
    rho = nx * cx + ny * cy
    flip = np.where(rho < 0, -1.0, 1.0)
    nx, ny, rho = nx * flip, ny * flip, rho * flip
    spread = half + deviation
    s0 = _variance_sum(cfg, moments, nx, ny)
    chi2 = np.maximum(half - deviation, 0.0) * n / s0
    cov = None
    if covariance:
        v = _variance_moments(cfg, moments, nx, ny)  # times x, y, x^2, x y, y^2
        dx, dy = -ny, nx
        tau = dx * mx + dy * my
        linear = dx * v[0] + dy * v[1]
        s1 = linear - tau * s0
        s2 = dx * dx * v[2] + 2.0 * dx * dy * v[3] + dy * dy * v[4] - 2.0 * tau * linear
        s2 += tau * tau * s0
        t_c = dx * cx + dy * cy
        big_s = np.maximum(spread, 1e-300)
        scale = np.maximum(1.0, chi2 / np.maximum(n - 2.0, 1.0))
        cov = np.empty((n.size, 2, 2))
        cov[:, 0, 0] = s0 / n**2 - 2.0 * t_c * s1 / (n * big_s) + t_c**2 * s2 / big_s**2
        cov[:, 0, 1] = -s1 / (n * big_s) + t_c * s2 / big_s**2
        cov[:, 1, 0] = cov[:, 0, 1]
        cov[:, 1, 1] = s2 / big_s**2
        cov *= scale[:, None, None]
    return _Fits(n, cx, cy, nx, ny, rho, spread, chi2, cov)


def _passes(cfg, fits: _Fits) -> np.ndarray:
    """The fidelity test: chi-square of each fit below the ``fidelity_level`` quantile."""
    return fits.chi2 <= _quantiles(cfg.fidelity_level, np.maximum(fits.count - 2, 1))


def _point_ratios(cfg, pts: _Points, index, group, fits: _Fits) -> np.ndarray:
    """Squared residuals over modelled variances of the points ``index`` against the lines
    ``group`` of ``fits``."""
    nx, ny = fits.nx[group], fits.ny[group]
    residual = nx * pts.x[index] + ny * pts.y[index] - fits.rho[group]
    across = nx * pts.ux[index] + ny * pts.uy[index]
    return residual * residual / (cfg.range_sigma**2 * across * across + cfg.min_sigma**2)


def _window_chi2(cfg: LineConfig, pts: _Points) -> np.ndarray:
    """Chi-square of the fit in every window (by first point), shape (m - window + 1,)."""
    w, m = cfg.window, len(pts)
    return _fits(cfg, pts.prefix[:, w:] - pts.prefix[:, : m - w + 1], pts.origin, False).chi2


def _windows(cfg: LineConfig, pts: _Points, run: np.ndarray) -> np.ndarray:
    """Mask of the windows (by first point, shape (m - window + 1,)) that lie on a line."""
    w, m = cfg.window, len(pts)
    same_run = run[w - 1 :] == run[: m - w + 1]
    return same_run & (_window_chi2(cfg, pts) <= _chi2_table(float(cfg.fidelity_level))[w - 3])


def window_fidelity(scan: Scan, config: LineConfig | None = None):
    """The model fidelity of every window of the scan's valid points (step 3 of the module
    docstring), for plotting.

    Parameters
    ----------
    scan : Scan
    config : LineConfig, optional

    Returns
    -------
    chi2 : numpy.ndarray, shape (m - window + 1,)
        Chi-square of each window's fit (about ``window - 2`` on a wall with the modelled noise).
    middle : numpy.ndarray, shape (m - window + 1,)
        Index among the valid points of each window's middle point.
    threshold : float
        The ``fidelity_level`` quantile a window's chi-square must stay below.

    Raises
    ------
    ValueError
        If ``scan`` is not a Scan or has fewer valid points than a window.
    """
    if not isinstance(scan, Scan):
        raise ValueError(f"Expected a Scan, got {type(scan).__name__}")
    cfg = _DEFAULT if config is None else config
    if scan.n_valid < cfg.window:
        raise ValueError(f"Expected at least {cfg.window} valid returns, got {scan.n_valid}")
    pts = _Points.of(*_valid_points(scan))
    chi2 = _window_chi2(cfg, pts)
    middle = np.arange(chi2.size) + cfg.window // 2
    return chi2, middle, float(chi2_quantile(cfg.fidelity_level, cfg.window - 2))


def _valid_points(scan: Scan):
    """``x, y, ux, uy`` of the valid returns: the points and their beams' unit vectors."""
    valid = scan.valid
    angles, ranges = scan.angles[valid], scan.ranges[valid]
    ux, uy = np.cos(angles), np.sin(angles)
    return ranges * ux, ranges * uy, ux, uy


def _true_runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First and one-past-last index of each run of True in ``mask``."""
    padded = np.zeros(mask.size + 2, dtype=np.int8)
    padded[1:-1] = mask
    edges = padded[1:] - padded[:-1]
    return np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)


def _members(starts: np.ndarray, stops: np.ndarray):
    """Indices of the points of disjoint, sorted runs ``[starts, stops)`` and the run of each."""
    count = stops - starts
    group = np.repeat(np.arange(starts.size), count)
    index = np.arange(group.size) + np.repeat(starts - (np.cumsum(count) - count), count)
    return index, group


def _split_failing(cfg: LineConfig, pts: _Points, starts, stops):
    """Split segments that fail as a whole at the point farthest from their chord, until all
    pass (or ``max_split_rounds``).

    A segment fails when the chi-square of its fit exceeds the ``fidelity_level`` quantile, or
    when its worst point does (squared residual over variance beyond the quantile of chi-square
    with one degree of freedom at ``1 - (1 - fidelity_level) / n``, a Bonferroni bound over its
    ``n`` points): the sum alone misses a few points of another wall at the end of a long
    segment, where short windows cannot see a blunt corner through the noise.
    """
    for round_ in range(cfg.max_split_rounds + 1):
        keep = (stops - starts) >= cfg.min_segment_points
        starts, stops = starts[keep], stops[keep]
        if starts.size == 0:
            break
        fits = _fits(cfg, pts.moments(starts, stops, 9), pts.origin, False)
        index, group = _members(starts, stops)
        count = stops - starts
        ratio = _point_ratios(cfg, pts, index, group, fits)
        worst = np.maximum.reduceat(ratio, np.cumsum(count) - count)
        fail = ~_passes(cfg, fits) | (worst > _outlier_limit(cfg.fidelity_level, count))
        if not fail.any() or round_ == cfg.max_split_rounds:
            break
        # Distance of every point of a failing segment to the chord between its end points.
        failing = np.flatnonzero(fail)
        inside = fail[group]
        index, group = index[inside], group[inside]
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
    return starts, stops


def _refine_boundaries(cfg, pts: _Points, run, starts, stops, core: _Fits, distance):
    """Move each boundary between neighbouring, non-collinear segments of a stretch to where
    the two fits explain the points best; returns the new ``starts, stops``.

    Near a corner the windows cannot tell within the noise which wall the last few points belong
    to, and a point of the other wall at a segment's end tilts its fit. Around each boundary
    (``window`` points to either side, and the gap between the segments) the split that minimises
    the summed squared residuals over their variances is taken, the residuals from the
    segments' ``core`` fits (without their end points). Boundaries between segments that pass
    the collinearity test (``distance``, the squared Mahalanobis distances of the segments'
    lines) are left alone: they will be fused, and moving them would only fit the noise.
    """
    w = cfg.window
    collinear = np.diagonal(distance, offset=1) <= -2.0 * math.log(cfg.fusion_alpha)
    left = np.flatnonzero(
        (run[starts[1:]] == run[stops[:-1] - 1]) & (starts[1:] - stops[:-1] <= w) & ~collinear
    )
    if left.size == 0:
        return starts, stops
    right = left + 1
    lo = np.maximum(stops[left] - w, (starts[left] + stops[left]) // 2)
    hi = np.minimum(starts[right] + w, (starts[right] + stops[right] + 1) // 2)
    width = int((hi - lo).max())
    inside = np.arange(width) < (hi - lo)[:, None]
    index = np.minimum(lo[:, None] + np.arange(width), len(pts) - 1)
    shape = index.shape
    r_left = _point_ratios(cfg, pts, index.ravel(), np.repeat(left, width), core).reshape(shape)
    r_right = _point_ratios(cfg, pts, index.ravel(), np.repeat(right, width), core).reshape(shape)
    cost = np.zeros((left.size, width + 1))
    np.cumsum(np.where(inside, r_left - r_right, 0.0), axis=1, out=cost[:, 1:])
    cost = np.where(np.arange(width + 1) <= (hi - lo)[:, None], cost, np.inf)
    split = lo + np.argmin(cost, axis=1)  # the common term, the sum of r_right, is left out
    starts, stops = starts.copy(), stops.copy()
    stops[left], starts[right] = split, split
    return starts, stops


def _trim_ends(cfg, pts: _Points, starts, stops, core: _Fits, trim):
    """Cut segments short where their end points do not fit the rest; the new ``starts, stops``.

    A point of another wall at the end of a segment (at a corner whose other side has too few
    points for a segment of its own, or after a range jump) is within the noise for the windows
    but tilts the segment's fit. The ``trim`` points at either end of a segment are compared with
    the ``core`` fit of the segment without them: the segment ends before the outermost point
    whose squared residual over its modelled variance exceeds the ``fidelity_level`` quantile of
    chi-square with one degree of freedom times the core's own reduced chi-square (so that on
    noise-free data any point off the line goes, and on noisy data about ``1 - fidelity_level``
    of the end points).
    """
    end = int(trim.max()) if trim.size else 0
    if end == 0:
        return starts, stops
    scale = np.maximum(core.chi2 / np.maximum(core.count - 2.0, 1.0), 1e-8)
    limit = _chi2_table(float(cfg.fidelity_level))[0] * scale
    step = np.arange(end)
    group = np.repeat(np.arange(starts.size), end)
    cut = []
    for index in (starts[:, None] + step, stops[:, None] - 1 - step):  # outward in, each end
        index = np.clip(index, 0, len(pts) - 1)
        bad = _point_ratios(cfg, pts, index.ravel(), group, core).reshape(index.shape)
        bad = (bad > limit[:, None]) & (step < trim[:, None])
        # Points up to the innermost bad one go.
        cut.append(np.where(bad.any(axis=1), end - np.argmax(bad[:, ::-1], axis=1), 0))
    return starts + cut[0], stops - cut[1]


def _pair_distances(rho, theta, cov) -> np.ndarray:
    """Squared Mahalanobis distances between all pairs of lines, shape (g, g); a line seen with
    its normal reversed counts as the same line."""
    d_theta = np.mod(theta[:, None] - theta[None, :] + math.pi, TWO_PI) - math.pi
    d_rho = rho[:, None] - rho[None, :]
    flipped = np.abs(d_theta) > 0.5 * math.pi
    if flipped.any():
        d_theta = np.where(flipped, np.mod(d_theta, TWO_PI) - math.pi, d_theta)
        d_rho = np.where(flipped, rho[:, None] + rho[None, :], d_rho)
    c = cov[:, None] + cov[None, :]
    a, b, d = c[..., 0, 0], c[..., 0, 1], c[..., 1, 1]
    det = a * d - b * b
    q = (d * d_rho**2 - 2.0 * b * d_rho * d_theta + a * d_theta**2) / np.where(det > 0, det, 1.0)
    return np.where(det > 0, q, np.inf)


def _points_fit_lines(cfg, moments, origin, fits: _Fits) -> np.ndarray:
    """Chi-square of the points of each group ``a`` (moments (24, g)) against the line of each
    group ``b``, shape (g, g): the squared residuals over the mean modelled variance."""
    nx, ny = fits.nx[None, :], fits.ny[None, :]
    rho = fits.rho[None, :] - nx * origin[0] - ny * origin[1]  # about the moments' origin
    m = moments[:, :, None]  # (24, g, 1)
    squares = (
        nx * nx * m[3]
        + 2.0 * nx * ny * m[4]
        + ny * ny * m[5]
        - 2.0 * rho * (nx * m[1] + ny * m[2])
        + rho * rho * m[0]
    )
    variance = _variance_sum(cfg, m, nx, ny) / m[0]
    return np.maximum(squares, 0.0) / variance


def _components(adjacent: np.ndarray) -> np.ndarray:
    """Connected components of a small symmetric boolean graph, numbered 0, 1, ... by their
    first node."""
    reach = (adjacent | np.eye(len(adjacent), dtype=bool)).astype(np.int32)
    while True:
        grown = ((reach @ reach) > 0).astype(np.int32)
        if np.array_equal(grown, reach):
            break
        reach = grown
    return np.unique(np.argmax(reach, axis=1), return_inverse=True)[1]


def _group_moments(moments, group, groups: int) -> np.ndarray:
    """Moments (24, s) summed by ``group`` (s,), shape (24, groups)."""
    one_hot = np.zeros((moments.shape[1], groups))
    one_hot[np.arange(group.size), group] = 1.0
    return moments @ one_hot


def _fuse(cfg, pts: _Points, moments, fits: _Fits):
    """Fuse collinear segments; the line of each segment (numbered 0, 1, ...) and the lines'
    fits.

    Two segments are collinear when their ``(rho, theta)`` differ by less than the
    ``1 - fusion_alpha`` quantile of chi-square with 2 degrees of freedom, or when the points of
    the shorter one fit the longer one's line within the same quantile of chi-square with as
    many degrees of freedom as it has points (a short, noisy segment is judged by its points
    rather than by its poorly known direction). Collinear segments are joined (connected
    components); a joined group whose common fit fails the fidelity test is fused again closest
    pair first, each fusion checked on the common fit so far.
    """
    s = fits.rho.size
    if s < 2:
        return np.zeros(s, dtype=np.intp), fits
    limit = -2.0 * math.log(cfg.fusion_alpha)  # chi-square quantile, 2 degrees of freedom
    distance = _pair_distances(fits.rho, fits.theta, fits.covariance)
    chi2 = _points_fit_lines(cfg, moments, pts.origin, fits)
    longer = fits.count[None, :] >= fits.count[:, None]
    fits_line = longer & (chi2 <= _quantiles(1.0 - cfg.fusion_alpha, fits.count)[:, None])
    group = _components((distance <= limit) | fits_line | fits_line.T)
    n_groups = int(group.max()) + 1
    if n_groups == s:
        return group, fits
    joined = _fits(cfg, _group_moments(moments, group, n_groups), pts.origin)
    members = np.bincount(group, minlength=n_groups)
    bad = np.flatnonzero((members > 1) & ~_passes(cfg, joined))
    if bad.size == 0:
        return group, joined
    group = group.copy()
    for g in bad:
        segments = np.flatnonzero(group == g)
        group[segments] = s + segments[_fuse_greedily(cfg, pts, moments[:, segments], limit)]
    group = np.unique(group, return_inverse=True)[1]
    return group, _fits(cfg, _group_moments(moments, group, int(group.max()) + 1), pts.origin)


def _fuse_greedily(cfg, pts: _Points, moments, limit) -> np.ndarray:
    """Closest-pair-first fusion of a few segments (moments (24, k)), each fusion kept only when
    the common fit passes the fidelity test. Returns a group (a segment number) per segment."""
    group = np.arange(moments.shape[1])
    while True:
        roots = np.unique(group)
        merged = _group_moments(moments, np.searchsorted(roots, group), roots.size)
        fits = _fits(cfg, merged, pts.origin)
        distance = _pair_distances(fits.rho, fits.theta, fits.covariance)
        np.fill_diagonal(distance, np.inf)
        order = np.argsort(distance, axis=None)
        for flat in order[distance.ravel()[order] <= limit]:
            i, j = divmod(int(flat), roots.size)
            trial = _fits(cfg, merged[:, i : i + 1] + merged[:, j : j + 1], pts.origin, False)
            if _passes(cfg, trial)[0]:
                group = np.where(group == roots[j], roots[i], group)
                break
        else:
            return group


def _exact_fits(pts: _Points, label: np.ndarray, groups: int):
    """Centroids and normals (oriented to ``rho >= 0``) of the points with each label, from the
    points centred on their group's mean (for full accuracy on noise-free scans)."""
    keep = label >= 0
    lab, x, y = label[keep], pts.x[keep], pts.y[keep]
    count = np.bincount(lab, minlength=groups)
    cx = np.bincount(lab, x, minlength=groups) / count
    cy = np.bincount(lab, y, minlength=groups) / count
    dx, dy = x - cx[lab], y - cy[lab]
    cxx = np.bincount(lab, dx * dx, minlength=groups)
    cyy = np.bincount(lab, dy * dy, minlength=groups)
    cxy = np.bincount(lab, dx * dy, minlength=groups)
    along = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)
    nx, ny = -np.sin(along), np.cos(along)
    rho = nx * cx + ny * cy
    flip = np.where(rho < 0, -1.0, 1.0)
    return nx * flip, ny * flip, rho * flip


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
    cfg = _DEFAULT if config is None else config
    x, y, ux, uy = _valid_points(scan)
    points = np.column_stack([x, y])
    m = x.size
    if m < max(cfg.window, cfg.min_segment_points):
        return LineSet.empty(points)
    # Imported here: the line matcher imports this module, and the matchers package it.
    from .features import split_runs

    angles = scan.angles[scan.valid]
    run = split_runs(points, angles, gap_factor=cfg.gap_factor, min_gap=cfg.min_gap)
    pts = _Points.of(x, y, ux, uy)
    first, last = _true_runs(_windows(cfg, pts, run))
    starts, stops = first, last - 1 + cfg.window
    stops[:-1] = np.minimum(stops[:-1], starts[1:])  # neighbouring segments share no point
    starts, stops = _split_failing(cfg, pts, starts, stops)
    if starts.size == 0:
        return LineSet.empty(points)
    # Each segment's core: without its window // 2 end points, where a corner can hide.
    end = cfg.window // 2
    trim = np.where(stops - starts >= 2 * end + cfg.min_segment_points, end, 0)
    core = _fits(cfg, pts.moments(starts + trim, stops - trim), pts.origin)
    distance = _pair_distances(core.rho, core.theta, core.covariance)
    starts, stops = _refine_boundaries(cfg, pts, run, starts, stops, core, distance)
    starts, stops = _trim_ends(cfg, pts, starts, stops, core, trim)
    keep = stops - starts >= cfg.min_segment_points
    starts, stops = starts[keep], stops[keep]
    if starts.size == 0:
        return LineSet.empty(points)
    seg_moments = pts.moments(starts, stops)
    seg_fits = _fits(cfg, seg_moments, pts.origin)
    group, fits = _fuse(cfg, pts, seg_moments, seg_fits)
    n_lines = fits.rho.size
    # Extents: the extreme positions of the points along their segment's and their line's fit
    # (not the first and last points: a stretch can wrap around the end of the scan).
    index, member = _members(starts, stops)
    offsets = np.cumsum(stops - starts) - (stops - starts)
    t_seg = seg_fits.nx[member] * pts.y[index] - seg_fits.ny[member] * pts.x[index]
    seg_lo, seg_hi = np.minimum.reduceat(t_seg, offsets), np.maximum.reduceat(t_seg, offsets)
    owner = group[member]
    t = fits.nx[owner] * pts.y[index] - fits.ny[owner] * pts.x[index]
    t_lo = np.full(n_lines, np.inf)
    t_hi = np.full(n_lines, -np.inf)
    np.minimum.at(t_lo, owner, t)
    np.maximum.at(t_hi, owner, t)
    keep = (fits.count >= cfg.min_line_points) & (t_hi - t_lo >= cfg.min_line_length)
    if not keep.any():
        return LineSet.empty(points)
    renumber = np.where(keep, np.cumsum(keep) - 1, -1)
    label = np.full(m, -1, dtype=np.intp)
    label[index] = renumber[owner]
    nx, ny, rho = _exact_fits(pts, label, int(keep.sum()))

    def in_scan_order(lo, hi, first):
        """The extremes ordered so that the one nearer the first point comes first."""
        forward = np.abs(first - lo) <= np.abs(first - hi)
        return np.where(forward, lo, hi), np.where(forward, hi, lo)

    def on_line(nx_, ny_, rho_, t_):
        return np.stack([nx_ * rho_ - ny_ * t_, ny_ * rho_ + nx_ * t_], axis=-1)

    _, earliest = np.unique(owner, return_index=True)  # each line's first point
    line_from, line_to = in_scan_order(t_lo[keep], t_hi[keep], t[earliest][keep])
    seg_from, seg_to = in_scan_order(seg_lo, seg_hi, t_seg[offsets])
    theta = np.arctan2(ny, nx)
    return LineSet(
        rho=rho,
        theta=np.where(theta >= math.pi, -math.pi, theta),
        covariance=fits.covariance[keep],
        start=on_line(nx, ny, rho, line_from),
        end=on_line(nx, ny, rho, line_to),
        n_points=fits.count[keep].astype(np.intp),
        chi2=fits.chi2[keep],
        segment_start=on_line(seg_fits.nx, seg_fits.ny, seg_fits.rho, seg_from),
        segment_end=on_line(seg_fits.nx, seg_fits.ny, seg_fits.rho, seg_to),
        segment_line=renumber[group],
        points=points,
        point_line=label,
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
