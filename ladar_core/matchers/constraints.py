"""What a match's point-to-line correspondences fix of the motion: per-axis trust and covariance.

The histogram matcher's refinement and the ICP baseline both end with correspondences, each a
current point on a reference line (its unit normal ``n``). Linearised about the pose, a
correspondence's residual changes by ``n . dt + (n x R p) dpsi``; summed with the weights, these
rows give the normal (information) matrix of the pose. From it:

* **weak directions**: a translation direction whose information (after the rotation is
  marginalised) is a negligible share of the total, and that hardly any correspondence faces, is
  not measured by the scans (a hallway along it): flagged degenerate, infinite in the covariance,
  and held at the prior by the matcher. A direction that some correspondences do face keeps the
  weight those give it, however small.
* **covariance**: the residuals' variance over the information, scaled up by the number of points
  that share one local line fit (their residuals are not independent: the line's own error is in
  each of them), plus a share of the motion itself for what the residuals do not see (in-scan
  motion left after compensation, the sampling of the walls moving with the scanner).

The thesis matcher has no correspondences; :func:`line_constraints` gives the same weak-direction
test from the two scans' local line normals (and, on one scan, says whether the scene around the
scanner constrains both axes at all).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import kernels

# The weak-direction test's defaults (HistogramConfig's and IcpConfig's).
MIN_CONSTRAINT_SHARE = 0.01
MIN_DIRECTION_SUPPORT = 3.0

__all__ = [
    "MIN_CONSTRAINT_SHARE",
    "MIN_DIRECTION_SUPPORT",
    "ConstraintSummary",
    "line_constraints",
    "point_to_line_information",
    "scan_information",
    "summarize_constraints",
]


@dataclasses.dataclass(frozen=True)
class ConstraintSummary:
    """What the information matrix of a match says.

    Attributes
    ----------
    eigenvalues : numpy.ndarray, shape (2,)
        Translation information after the rotation is marginalised, ascending (weight units).
    eigenvectors : numpy.ndarray, shape (2, 2)
        Their unit directions, as columns.
    support : numpy.ndarray, shape (2,)
        Summed weight of the correspondences that face each eigenvector (normal within 60 deg);
        ``inf`` when no direction is weak (not computed).
    weak : numpy.ndarray of bool, shape (2,)
        Which eigenvectors are unconstrained.
    degenerate : tuple of bool
        Whether the x and the y axis are unconstrained (an axis within 60 deg of a weak
        direction).
    covariance : numpy.ndarray, shape (3, 3)
        Covariance of ``(x, y, psi)`` (m², m·rad, rad²); infinite in the rows and columns of
        degenerate axes.
    """

    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    support: np.ndarray
    weak: np.ndarray
    degenerate: tuple[bool, bool]
    covariance: np.ndarray

    def hold_weak(self, pose: np.ndarray, prior_xy: np.ndarray) -> np.ndarray:
        """``pose`` (3,) with its weak directions moved to the prior's translation ``prior_xy``
        (2,): an unconstrained direction keeps what was predicted, not what noise made of it."""
        held = np.array(pose, dtype=float)
        for value_is_weak, vector in zip(self.weak, self.eigenvectors.T, strict=True):
            if value_is_weak:
                held[:2] += vector * float(vector @ (prior_xy - held[:2]))
        return held


def point_to_line_information(rotated: np.ndarray, normal: np.ndarray, weight: np.ndarray):
    """Normal matrix of point-to-line correspondences.

    Parameters
    ----------
    rotated : numpy.ndarray, shape (n, 2)
        Current points turned by the pose's rotation (not moved), metres.
    normal : numpy.ndarray, shape (n, 2)
        Unit normals of their reference lines.
    weight : numpy.ndarray, shape (n,)

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        ``sum w J^T J`` with ``J = (nx, ny, ny qx - nx qy)``.
    """
    jacobian = np.column_stack(
        [normal, normal[:, 1] * rotated[:, 0] - normal[:, 0] * rotated[:, 1]]
    )
    return (jacobian * weight[:, None]).T @ jacobian


def scan_information(normal: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """Translation normal matrix of one scan's line points, ``sum w n n^T``, shape (2, 2)."""
    return (normal * weight[:, None]).T @ normal


def line_constraints(
    normal: np.ndarray,
    weight: np.ndarray,
    *,
    min_constraint_share: float = MIN_CONSTRAINT_SHARE,
    min_direction_support: float = MIN_DIRECTION_SUPPORT,
) -> ConstraintSummary:
    """The weak-direction test on line normals alone, without correspondences.

    Parameters
    ----------
    normal : numpy.ndarray, shape (n, 2)
        Unit normals of line points (of one scan, or of two turned into one frame).
    weight : numpy.ndarray, shape (n,)
    min_constraint_share, min_direction_support : float
        As :func:`summarize_constraints`.

    Returns
    -------
    ConstraintSummary
        Its covariance is NaN (no residuals), infinite along degenerate axes.
    """
    total = float(weight.sum())
    information = np.zeros((3, 3))
    information[:2, :2] = scan_information(normal, weight)
    information[2, 2] = max(total, 1e-12)  # the rotation: not coupled, not examined
    return summarize_constraints(
        information,
        total,
        normal,
        weight,
        sigma2=math.nan,
        min_constraint_share=min_constraint_share,
        min_direction_support=min_direction_support,
        correlated_points=1.0,
        pose=np.zeros(3),
        motion_share=0.0,
    )


def summarize_constraints(
    hessian: np.ndarray,
    total: float,
    matched_normal: np.ndarray,
    weight: np.ndarray,
    *,
    sigma2: float,
    min_constraint_share: float,
    min_direction_support: float,
    correlated_points: float,
    pose: np.ndarray,
    motion_share: float,
) -> ConstraintSummary:
    """Weak directions and covariance of a match from its normal matrix.

    Parameters
    ----------
    hessian : numpy.ndarray, shape (3, 3)
        Normal matrix of ``(x, y, psi)`` (:func:`point_to_line_information`); with ``total``
        weight in all.
    total : float
    matched_normal : numpy.ndarray, shape (n, 2)
        Reference normals of the correspondences, for which direction they face.
    weight : numpy.ndarray, shape (n,)
        Their weights (0 for points without a correspondence).
    sigma2 : float
        Weighted mean squared residual, m².
    min_constraint_share, min_direction_support : float
        A translation direction is weak when its information is below ``min_constraint_share``
        of ``total`` and the correspondences facing it weigh less than
        ``min_direction_support``.
    correlated_points : float
        How many residuals share one line fit (the covariance from the residuals is scaled up by
        it).
    pose : numpy.ndarray, shape (3,)
        The match's motion ``(x, y, psi)``; ``motion_share`` of its translation (of its turn) is
        added in quadrature to each translation (the rotation) σ.
    motion_share : float
    """
    eigenvalues, eigenvectors, inverse = kernels.information_summary(hessian)
    support = np.full(2, np.inf)
    weak = np.zeros(2, dtype=bool)
    if eigenvalues[0] < min_constraint_share * total:  # the smaller one
        weak = eigenvalues < min_constraint_share * total
        facing = np.abs(eigenvectors.T @ matched_normal.T) >= 0.5
        support = facing.astype(float) @ weight
        weak &= support < min_direction_support
    degenerate = [False, False]
    for value_is_weak, vector in zip(weak, eigenvectors.T, strict=True):
        if value_is_weak:
            degenerate[0] |= abs(vector[0]) >= 0.5
            degenerate[1] |= abs(vector[1]) >= 0.5
    # A singular matrix has no finite entry in its cofactor inverse (all are over det = 0).
    if weak.any() or not math.isfinite(inverse[0, 0]):
        inverse = np.linalg.pinv(hessian)
    covariance = correlated_points * sigma2 * inverse
    step = math.hypot(pose[0], pose[1])
    covariance[0, 0] += (motion_share * step) ** 2
    covariance[1, 1] += (motion_share * step) ** 2
    covariance[2, 2] += (motion_share * pose[2]) ** 2
    for axis, flag in enumerate(degenerate):
        if flag:
            covariance[axis, :] = np.inf
            covariance[:, axis] = np.inf
    return ConstraintSummary(
        eigenvalues=eigenvalues,
        eigenvectors=eigenvectors,
        support=support,
        weak=weak,
        degenerate=(degenerate[0], degenerate[1]),
        covariance=covariance,
    )
