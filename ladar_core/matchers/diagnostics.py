"""What each matcher reports besides its pose: its intermediate results, typed.

A :class:`~ladar_core.matchers.base.MatchResult` carries one of these as ``diagnostics`` (or
``None``, when the match failed before the matcher's own work began: a scan that is no
:class:`~ladar_core.scan.Scan`, too few valid returns, an invalid prior). A match that failed at a
step has the fields of the steps it reached; those of later steps are ``None``.

=========================  ==================================================
matcher                    diagnostics
=========================  ==================================================
``thesis``                 :class:`ThesisDiagnostics`
``histogram``              :class:`HistogramDiagnostics`
``icp``, ``icp-point``     :class:`IcpDiagnostics`
``lines``                  :class:`LineDiagnostics`
=========================  ==================================================

They are for plotting and for the book's chapters; nothing in the pipeline decides by them.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, TypeAlias

import numpy as np

if TYPE_CHECKING:
    from ..prep.lines import LineSet

__all__ = [
    "Diagnostics",
    "HistogramDiagnostics",
    "IcpDiagnostics",
    "LineDiagnostics",
    "ThesisDiagnostics",
]


@dataclasses.dataclass(frozen=True, eq=False)
class ThesisDiagnostics:
    """The steps of the thesis-exact histogram correlation (section 3.3) on one pair.

    Attributes
    ----------
    angle_histograms : tuple of two numpy.ndarray, shape (A,) each
        Segment-angle histograms of the reference and the current scan: points per bin, ``A``
        bins of ``angle_bin`` over the full circle.
    rotation_correlation : numpy.ndarray, shape (A,)
        Their circular correlation (points²); entry ``k`` is the rotation of the current scan by
        ``k * angle_bin``.
    angle_bin : float
        Angle bin, radians.
    theta : float or None
        The rotation found, radians in [-pi, pi) (None: the angle correlation tied).
    folded_histogram : numpy.ndarray, shape (F,), or None
        The reference's angle histogram folded onto the fold angle (``F`` bins of ``angle_bin``),
        points per bin.
    alpha : float or None
        Main wall direction of the reference, radians in [-fold / 2, fold / 2).
    aligned_points : tuple of two numpy.ndarray, shapes (m1, 2) and (m2, 2), or None
        The filtered points of both scans turned onto the main direction (the current also by
        ``theta``), metres.
    x_histograms, y_histograms : tuple of two numpy.ndarray, shape (D,) each, or None
        Distance histograms of the aligned points along the aligned x (y) axis, modulo the
        window: points per bin, ``D`` bins.
    x_correlation, y_correlation : numpy.ndarray, shape (D,), or None
        Their circular correlations (points²); entry ``k`` is the shift ``k`` distance bins.
    aligned_translation : numpy.ndarray, shape (2,), or None
        The translation found along the aligned x and y axes, metres.
    """

    angle_histograms: tuple[np.ndarray, np.ndarray]
    rotation_correlation: np.ndarray
    angle_bin: float
    theta: float | None = None
    folded_histogram: np.ndarray | None = None
    alpha: float | None = None
    aligned_points: tuple[np.ndarray, np.ndarray] | None = None
    x_histograms: tuple[np.ndarray, np.ndarray] | None = None
    x_correlation: np.ndarray | None = None
    y_histograms: tuple[np.ndarray, np.ndarray] | None = None
    y_correlation: np.ndarray | None = None
    aligned_translation: np.ndarray | None = None


@dataclasses.dataclass(frozen=True, eq=False)
class HistogramDiagnostics:
    """The steps of the improved histogram matcher on one pair.

    The translation is searched along the reference's main direction (``u``) and across it
    (``v``).

    Attributes
    ----------
    rotation_correlation : numpy.ndarray, shape (A,)
        Smoothed circular correlation of the direction histograms (summed weights²); entry ``k``
        is the rotation of the current scan by ``k * angle_bin``.
    angle_bin : float
        Angle bin, radians.
    rotation_window : tuple of two float
        Centre and half-width of the rotation searched, radians.
    alpha : float or None
        Main wall direction of the reference, radians in [-pi/4, pi/4) (None: the direction
        histograms shared nothing within the rotation window).
    histogram_pose : numpy.ndarray, shape (3,), or None
        The motion of the histogram step ``(x, y, psi)``, metres and radians: the refinement's
        seed.
    degenerate_aligned : tuple of two bool, or None
        Whether the ``u`` and ``v`` axes had too little wall across them.
    u_histograms, v_histograms : tuple of two numpy.ndarray, shape (D,) each, or None
        Distance histograms of the reference and the current scan along ``u`` (``v``), modulo
        the window: summed weight per bin, ``D`` bins.
    u_correlation, v_correlation : numpy.ndarray, shape (D,), or None
        Their smoothed circular correlations; entry ``k`` is the shift ``k`` distance bins.
    u_support, v_support : float or None
        Summed weight of the points whose wall runs across ``u`` (``v``), the smaller of the two
        scans'.
    aligned_translation : numpy.ndarray, shape (2,), or None
        The translation of the histogram step along ``u`` and ``v``, metres.
    refine_history : numpy.ndarray, shape (k, 3), or None
        The pose after each of the refinement's ``k`` iterations, metres and radians (None
        without refinement).
    refine_inliers : int or None
        The refinement's correspondences at its last iteration (None unless it converged).
    refine_sigma : float or None
        Root of its weighted mean squared point-to-line residual, metres.
    information_eigenvalues : numpy.ndarray, shape (2,), or None
        Eigenvalues of the translation information (the rotation marginalised), ascending, as
        shares of the total correspondence weight.
    direction_support : numpy.ndarray, shape (2,), or None
        Summed robust weight of the correspondences facing each eigenvector's direction (inf
        when no direction was weak enough to be checked).
    """

    rotation_correlation: np.ndarray
    angle_bin: float
    rotation_window: tuple[float, float]
    alpha: float | None = None
    histogram_pose: np.ndarray | None = None
    degenerate_aligned: tuple[bool, bool] | None = None
    u_histograms: tuple[np.ndarray, np.ndarray] | None = None
    u_correlation: np.ndarray | None = None
    u_support: float | None = None
    v_histograms: tuple[np.ndarray, np.ndarray] | None = None
    v_correlation: np.ndarray | None = None
    v_support: float | None = None
    aligned_translation: np.ndarray | None = None
    refine_history: np.ndarray | None = None
    refine_inliers: int | None = None
    refine_sigma: float | None = None
    information_eigenvalues: np.ndarray | None = None
    direction_support: np.ndarray | None = None


@dataclasses.dataclass(frozen=True, eq=False)
class IcpDiagnostics:
    """Open3D's account of an ICP registration.

    Attributes
    ----------
    fitness : float
        Share of the current scan's line points with a correspondence, 0 to 1.
    inlier_rmse : float
        Root mean square distance of the correspondences, metres.
    """

    fitness: float
    inlier_rmse: float


@dataclasses.dataclass(frozen=True, eq=False)
class LineDiagnostics:
    """The lines of both scans and how the line matcher paired them.

    Attributes
    ----------
    reference_lines, current_lines : LineSet
        The lines of each scan, Hough form ``(rho, theta)`` in its sensor frame.
    pose_history : numpy.ndarray, shape (k, 3), or None
        The pose after each of the ``k`` pairing rounds, metres and radians (None: the match
        failed before the refinement).
    pairs : numpy.ndarray of int, shape (P, 2), or None
        The pairs of the final round: reference line index, current line index (None unless the
        refinement finished).
    chi2 : float or None
        Chi-square of the pairs' ``rho`` and ``theta`` residuals (dimensionless).
    information_eigenvalues : numpy.ndarray, shape (2,), or None
        Eigenvalues of the translation information (the rotation marginalised), ascending,
        1/m².
    """

    reference_lines: LineSet
    current_lines: LineSet
    pose_history: np.ndarray | None = None
    pairs: np.ndarray | None = None
    chi2: float | None = None
    information_eigenvalues: np.ndarray | None = None


Diagnostics: TypeAlias = ThesisDiagnostics | HistogramDiagnostics | IcpDiagnostics | LineDiagnostics
"""Any matcher's diagnostics."""
