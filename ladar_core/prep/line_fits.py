"""Total-least-squares line fits from the moments of points, and their chi-square statistics:
the numbers behind :func:`ladar_core.prep.lines.extract_lines`.

Every fit, of a window, a segment or a line, comes from moments of the points (sums of
``1, x, y, x^2, x y, y^2``, and of the same weighted by the beams' directions for the noise
model, :class:`_Points`); the moments of any run of consecutive points are a difference of two
columns of one cumulative sum over the scan, so no fit loops over points. A fit (:class:`_Fits`)
is in the Hough normal form ``x cos(theta) + y sin(theta) = rho`` with ``rho >= 0``, with its
chi-square (squared perpendicular residuals over the variance the range noise gives them) and
the covariance of ``(rho, theta)`` propagated from the noise. The per-point noise across a line
is the range noise projected on the line's normal, ``range_sigma * |cos(incidence)|``, with a
floor ``min_sigma``; where a fit's residuals are larger than that noise explains (real walls),
the covariance is scaled up by its reduced chi-square. Settings (``range_sigma``, ``min_sigma``,
``fidelity_level``) come from a :class:`ladar_core.prep.lines.LineConfig`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.special import chdtri, ndtri

if TYPE_CHECKING:
    from .lines import LineConfig

__all__ = ["chi2_quantile"]

TWO_PI = 2.0 * math.pi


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


def _group_moments(moments, group, groups: int) -> np.ndarray:
    """Moments (24, s) summed by ``group`` (s,), shape (24, groups)."""
    one_hot = np.zeros((moments.shape[1], groups))
    one_hot[np.arange(group.size), group] = 1.0
    return moments @ one_hot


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
