"""A 2D pose graph and its least-squares solution.

Nodes are poses ``(x, y, psi)`` in the world frame; each edge ``(i, j)`` is a measured motion
``z_ij`` from node ``i`` to node ``j`` in node ``i``'s frame (what :func:`frames.relative` gives
and a matcher measures), weighted by a 3×3 information matrix (the inverse of its covariance).
:func:`optimize_pose_graph` finds the poses that minimise

    sum over edges of  rho( e_ij^T Omega_ij e_ij ),   e_ij = z_ij^-1 o (x_i^-1 o x_j)

by Gauss–Newton on the sparse normal equations, one node held fixed. Edges marked robust (loop
closures, which can be wrong) are down-weighted by dynamic covariance scaling (Agarwal et al.,
"Robust map optimization using dynamic covariance scaling", ICRA 2013): an edge whose squared
error ``chi2`` exceeds ``robust_scale`` keeps the share ``(2 s / (s + chi2))^2`` of its weight, so
a false loop pulls little while a true one, once the graph agrees with it, counts in full.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from ..frames import check_poses, relative, wrap_angle

__all__ = ["GraphSolution", "diagonal_information", "optimize_pose_graph"]


@dataclasses.dataclass(frozen=True)
class GraphSolution:
    """The result of :func:`optimize_pose_graph`.

    Attributes
    ----------
    poses : numpy.ndarray, shape (n, 3)
        Optimised node poses (metres, radians), the fixed node unchanged.
    chi2 : numpy.ndarray, shape (m,)
        Each edge's squared Mahalanobis error ``e^T Omega e`` at the solution.
    weights : numpy.ndarray, shape (m,)
        Each edge's robust weight at the solution (1 for edges that are not robust).
    iterations : int
        Gauss–Newton steps taken.
    converged : bool
        Whether the last step moved no pose by more than the tolerance.
    """

    poses: np.ndarray
    chi2: np.ndarray
    weights: np.ndarray
    iterations: int
    converged: bool


def diagonal_information(sigma, sigma_rotation) -> np.ndarray:
    """Information matrices of measurements with independent errors: ``diag(1/sigma^2,
    1/sigma^2, 1/sigma_rotation^2)``.

    Parameters
    ----------
    sigma : float or array_like, shape (m,)
        Standard deviation of each translation coordinate, metres.
    sigma_rotation : float or array_like, shape (m,)
        Standard deviation of the heading, radians.

    Returns
    -------
    numpy.ndarray, shape (3, 3) for scalars, or (m, 3, 3)
    """
    sigma, sigma_rotation = np.broadcast_arrays(
        np.asarray(sigma, dtype=float), np.asarray(sigma_rotation, dtype=float)
    )
    information = np.zeros((*sigma.shape, 3, 3))
    information[..., 0, 0] = information[..., 1, 1] = sigma**-2
    information[..., 2, 2] = sigma_rotation**-2
    return information


def _errors_and_jacobians(poses, first, second, measured):
    """Edge errors (m, 3) and their Jacobians (m, 3, 3) with respect to both nodes."""
    start, end = poses[first], poses[second]
    errors = relative(measured, relative(start, end))
    cos_i, sin_i = np.cos(start[:, 2]), np.sin(start[:, 2])
    cos_z, sin_z = np.cos(measured[:, 2]), np.sin(measured[:, 2])
    delta = end[:, :2] - start[:, :2]
    rot_i_t = np.stack([np.stack([cos_i, sin_i], -1), np.stack([-sin_i, cos_i], -1)], -2)
    rot_z_t = np.stack([np.stack([cos_z, sin_z], -1), np.stack([-sin_z, cos_z], -1)], -2)
    d_rot_i_t = np.stack([np.stack([-sin_i, cos_i], -1), np.stack([-cos_i, -sin_i], -1)], -2)
    rotation = rot_z_t @ rot_i_t
    jac_first = np.zeros((len(measured), 3, 3))
    jac_second = np.zeros((len(measured), 3, 3))
    jac_first[:, :2, :2] = -rotation
    jac_first[:, :2, 2] = (rot_z_t @ (d_rot_i_t @ delta[..., None]))[..., 0]
    jac_first[:, 2, 2] = -1.0
    jac_second[:, :2, :2] = rotation
    jac_second[:, 2, 2] = 1.0
    return errors, jac_first, jac_second


def _robust_weights(chi2, robust, scale):
    """Dynamic covariance scaling: the share of each edge's information it keeps."""
    share = np.minimum(1.0, 2.0 * scale / (scale + chi2))
    return np.where(robust, share**2, 1.0)


def _check_graph(poses, edges, measurements, information, robust, fixed):
    poses = check_poses(poses, "poses")
    if poses.ndim != 2 or len(poses) < 1:
        raise ValueError(f"poses must have shape (n, 3) with n >= 1, got {poses.shape}")
    edges = np.asarray(edges)
    if edges.ndim != 2 or edges.shape[1] != 2 or not np.issubdtype(edges.dtype, np.integer):
        if edges.size == 0:
            edges = np.zeros((0, 2), dtype=np.int64)
        else:
            raise ValueError(f"edges must be integer pairs of shape (m, 2), got {edges.shape}")
    n_edges = len(edges)
    if n_edges and (edges.min() < 0 or edges.max() >= len(poses)):
        raise ValueError(f"edges name nodes outside 0..{len(poses) - 1}")
    if n_edges and np.any(edges[:, 0] == edges[:, 1]):
        raise ValueError("an edge joins a node to itself")
    measurements = np.asarray(measurements, dtype=float).reshape(-1, 3)
    if len(measurements) != n_edges or not np.isfinite(measurements).all():
        raise ValueError(f"measurements must be {n_edges} finite poses, one per edge")
    information = np.asarray(information, dtype=float)
    if information.shape != (n_edges, 3, 3) or not np.isfinite(information).all():
        raise ValueError(f"information must be {n_edges} finite 3x3 matrices, one per edge")
    if (
        n_edges
        and np.linalg.eigvalsh(0.5 * (information + information.transpose(0, 2, 1)))[:, 0].min() < 0
    ):
        raise ValueError("every information matrix must be positive semi-definite")
    robust = np.zeros(n_edges, bool) if robust is None else np.asarray(robust, dtype=bool)
    if robust.shape != (n_edges,):
        raise ValueError(f"robust must have one flag per edge ({n_edges}), got {robust.shape}")
    if not 0 <= int(fixed) < len(poses):
        raise ValueError(f"fixed must name a node in 0..{len(poses) - 1}, got {fixed}")
    return poses, edges.astype(np.int64), measurements, information, robust


def optimize_pose_graph(
    poses,
    edges,
    measurements,
    information,
    *,
    robust=None,
    robust_scale: float = 1.0,
    fixed: int = 0,
    iterations: int = 20,
    tolerance: float = 1e-6,
) -> GraphSolution:
    """Least-squares poses of a 2D pose graph.

    Parameters
    ----------
    poses : array_like, shape (n, 3)
        Initial node poses (x, y in metres, heading in radians), e.g. from odometry.
    edges : array_like of int, shape (m, 2)
        Node pairs ``(i, j)``: each edge measures the motion from node ``i`` to node ``j``.
    measurements : array_like, shape (m, 3)
        The measured motions, in the frame of the edge's first node.
    information : array_like, shape (m, 3, 3)
        Information matrix (inverse covariance) of each measurement, symmetric positive
        semi-definite, in the order x, y, heading.
    robust : array_like of bool, shape (m,), optional
        Edges down-weighted by dynamic covariance scaling when they disagree with the rest
        (loop closures). Default: none.
    robust_scale : float
        The squared error, in units of the edge's own covariance, above which a robust edge
        loses weight.
    fixed : int
        The node held at its initial pose (the graph is otherwise free to move as a whole).
    iterations : int
        Most Gauss–Newton steps.
    tolerance : float
        Stop when no pose coordinate moves by more than this (metres or radians).

    Returns
    -------
    GraphSolution

    Raises
    ------
    ValueError
        For poses, edges, measurements or information of the wrong shape, non-finite values,
        edges that name missing nodes or a node twice, information that is not positive
        semi-definite, or settings out of range.
    """
    poses, edges, measured, information, robust = _check_graph(
        poses, edges, measurements, information, robust, fixed
    )
    if not (np.isfinite(robust_scale) and robust_scale > 0):
        raise ValueError(f"robust_scale must be positive, got {robust_scale}")
    if int(iterations) < 1 or not (np.isfinite(tolerance) and tolerance > 0):
        raise ValueError("iterations must be at least 1 and tolerance positive")
    n = len(poses)
    poses = poses.astype(float).copy()
    first, second = edges[:, 0], edges[:, 1]
    blocks = np.arange(3)
    rows = np.concatenate(
        [
            np.broadcast_to((3 * p)[:, None, None] + blocks[None, :, None], (len(edges), 3, 3))
            for p in (first, first, second, second)
        ]
    ).ravel()
    cols = np.concatenate(
        [
            np.broadcast_to((3 * q)[:, None, None] + blocks[None, None, :], (len(edges), 3, 3))
            for q in (first, second, first, second)
        ]
    ).ravel()
    anchor = np.zeros(3 * n)
    anchor[3 * int(fixed) : 3 * int(fixed) + 3] = 1.0
    converged = False
    steps = 0
    for steps in range(1, int(iterations) + 1):  # noqa: B007
        errors, jac_first, jac_second = _errors_and_jacobians(poses, first, second, measured)
        chi2 = np.einsum("ki,kij,kj->k", errors, information, errors)
        weighted = information * _robust_weights(chi2, robust, robust_scale)[:, None, None]
        h_ii = np.einsum("kai,kab,kbj->kij", jac_first, weighted, jac_first)
        h_ij = np.einsum("kai,kab,kbj->kij", jac_first, weighted, jac_second)
        h_jj = np.einsum("kai,kab,kbj->kij", jac_second, weighted, jac_second)
        values = np.concatenate([h_ii, h_ij, h_ij.transpose(0, 2, 1), h_jj]).ravel()
        hessian = sparse.coo_matrix((values, (rows, cols)), shape=(3 * n, 3 * n)).tocsc()
        hessian = hessian + sparse.diags(anchor * 1e12 + 1e-9)
        gradient = np.zeros(3 * n)
        np.add.at(
            gradient,
            (3 * first)[:, None] + blocks,
            np.einsum("kai,kab,kb->ki", jac_first, weighted, errors),
        )
        np.add.at(
            gradient,
            (3 * second)[:, None] + blocks,
            np.einsum("kai,kab,kb->ki", jac_second, weighted, errors),
        )
        step = sparse_linalg.spsolve(hessian, -gradient).reshape(n, 3)
        if not np.isfinite(step).all():
            break
        poses += step
        poses[:, 2] = wrap_angle(poses[:, 2])
        if np.abs(step).max() < tolerance:
            converged = True
            break
    errors, _, _ = _errors_and_jacobians(poses, first, second, measured)
    chi2 = np.einsum("ki,kij,kj->k", errors, information, errors)
    return GraphSolution(
        poses=poses,
        chi2=chi2,
        weights=_robust_weights(chi2, robust, robust_scale),
        iterations=steps,
        converged=converged,
    )
