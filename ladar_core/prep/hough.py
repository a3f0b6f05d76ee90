"""The Hough space of a set of points (thesis Fig 3.14): the votes of every point for the lines
through it, in the normal form ``x cos(theta) + y sin(theta) = rho`` of eq 3.8 with ``rho >= 0``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hough_votes"]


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
