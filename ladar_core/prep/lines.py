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

The fits and their statistics are in :mod:`~ladar_core.prep.line_fits`, the Hough space of
Fig 3.14 in :mod:`~ladar_core.prep.hough`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_integer_fields, check_real_fields, expected
from ..scan import Scan
from .line_fits import (
    _chi2_table,
    _exact_fits,
    _Fits,
    _fits,
    _group_moments,
    _outlier_limit,
    _pair_distances,
    _passes,
    _point_ratios,
    _Points,
    _points_fit_lines,
    _quantiles,
    chi2_quantile,
)

__all__ = [
    "LineConfig",
    "LineSet",
    "extract_lines",
    "window_fidelity",
]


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
        check_real_fields(
            self, ("range_sigma", "min_sigma", "gap_factor", "min_gap", "min_line_length"), low=0.0
        )
        check_real_fields(
            self,
            ("fidelity_level", "fusion_alpha"),
            low=0.0,
            high=1.0,
            low_open=True,
            high_open=True,
        )
        check_integer_fields(self, ("window", "min_segment_points", "min_line_points"), low=3)
        check_integer_fields(self, ("max_split_rounds",), low=0)
        if not self.range_sigma > 0 and not self.min_sigma > 0:
            raise expected(
                "LineConfig.range_sigma or .min_sigma",
                "positive",
                (self.range_sigma, self.min_sigma),
            )


_DEFAULT = LineConfig()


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
