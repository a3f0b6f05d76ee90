"""The compiled point-to-line refinement of the histogram matcher (numba), and the closed-form
linear algebra of the refined pose's information.

:mod:`ladar_core.matchers.histogram` checks the inputs and gives the results their meaning;
these functions take float64 arrays of the documented shapes and do not check them (numba does
not check indices either). Every compiled function calls only functions of this module: numba
keys a cached compilation by its own source file, so a call into another module would not
recompile when that module changes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

__all__ = [
    "REFINE_CONVERGED",
    "REFINE_NOT_CONVERGED",
    "REFINE_SINGULAR",
    "REFINE_TOO_FEW",
    "Refinement",
    "eigh_2x2",
    "information_summary",
    "point_to_line_refinement",
]

TWO_PI = 2.0 * math.pi

REFINE_CONVERGED = 0
REFINE_TOO_FEW = 1
REFINE_NOT_CONVERGED = 2
REFINE_SINGULAR = 3


class Refinement(NamedTuple):
    """What :func:`point_to_line_refinement` returns (a named tuple, built in compiled code).

    Attributes
    ----------
    status : int
        ``REFINE_CONVERGED``, ``REFINE_TOO_FEW`` (too few correspondences),
        ``REFINE_NOT_CONVERGED`` or ``REFINE_SINGULAR``.
    n_used : int
        The source points used, ``n``.
    pose : numpy.ndarray, shape (3,)
        The refined pose (x, y, psi), metres and radians.
    history : numpy.ndarray, shape (k, 3)
        The pose after each of the ``k`` iterations done.
    hessian : numpy.ndarray, shape (3, 3)
        Weighted normal matrix of the last iteration (1/m², 1/m, dimensionless).
    n_matched : int
        Correspondences of the last iteration.
    gate : float
        The gate of the last iteration, metres.
    last_step : float
        Translation of the last iteration, metres (NaN before the first).
    sigma2 : float
        Weighted mean squared residual, square metres (0 unless converged).
    total_weight : float
        Summed robust weight of the last iteration.
    robust_weight : numpy.ndarray, shape (n,)
        Robust weight per used source point (0 for no correspondence).
    matched_normal : numpy.ndarray, shape (n, 2)
        Unit normal of each used source point's target line.
    """

    status: int
    n_used: int
    pose: np.ndarray
    history: np.ndarray
    hessian: np.ndarray
    n_matched: int
    gate: float
    last_step: float
    sigma2: float
    total_weight: float
    robust_weight: np.ndarray
    matched_normal: np.ndarray


@njit(cache=True, nogil=True, inline="always")
def _walk_to_nearest(px, py, j, beam_unit):
    """From beam ``j``, the neighbouring beams (unit vectors ``beam_unit``, in increasing bearing)
    nearer in bearing to the point, followed while they are nearer: the nearest beam.

    The beams are taken round the circle (the last one followed by the first, across the gap of
    a scan of less than a turn): the cosine of the angle to the point then has one maximum along
    them, so the walk finds it from any start, in as many steps as the start is beams away.
    """
    m = beam_unit.shape[0]
    best = px * beam_unit[j, 0] + py * beam_unit[j, 1]
    start = j
    while True:  # up
        k = j + 1 if j + 1 < m else 0
        value = px * beam_unit[k, 0] + py * beam_unit[k, 1]
        if not value > best:
            break
        j, best = k, value
    if j != start:
        return j
    while True:  # down
        k = j - 1 if j > 0 else m - 1
        value = px * beam_unit[k, 0] + py * beam_unit[k, 1]
        if not value > best:
            break
        j, best = k, value
    return j


@njit(cache=True, nogil=True)
def _solve_damped(h, g, damping):
    """``-(h + damping * diag(1, 1, 0))^-1 g`` for a symmetric 3 x 3 ``h`` by Cramer's rule on
    its unit-diagonal scaling; all NaN when the diagonal is not positive or the scaled matrix is
    singular."""
    a, e, i = h[0, 0] + damping, h[1, 1] + damping, h[2, 2]
    delta = np.full(3, np.nan)
    if not (a > 0 and e > 0 and i > 0):
        return delta
    da, de, di = 1.0 / math.sqrt(a), 1.0 / math.sqrt(e), 1.0 / math.sqrt(i)
    b, c, f = h[0, 1] * da * de, h[0, 2] * da * di, h[1, 2] * de * di
    g0, g1, g2 = g[0] * da, g[1] * de, g[2] * di
    m00, m01, m02 = 1.0 - f * f, c * f - b, b * f - c  # cofactors of the scaled matrix
    m11, m12, m22 = 1.0 - c * c, b * c - f, 1.0 - b * b
    det = m00 + b * m01 + c * m02
    if not abs(det) > 1e-15:
        return delta
    delta[0] = -da * (m00 * g0 + m01 * g1 + m02 * g2) / det
    delta[1] = -de * (m01 * g0 + m11 * g1 + m12 * g2) / det
    delta[2] = -di * (m02 * g0 + m12 * g1 + m22 * g2) / det
    return delta


@njit(cache=True, nogil=True)
def eigh_2x2(a, b, c):
    """Eigenvalues (ascending) and unit eigenvectors (columns) of the symmetric matrix
    ``[[a, b], [b, c]]``, as :func:`numpy.linalg.eigh` gives them (up to the vectors' signs), in
    closed form.

    Returns
    -------
    values : numpy.ndarray, shape (2,)
    vectors : numpy.ndarray, shape (2, 2)
    """
    mean, radius = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    theta = 0.5 * math.atan2(2.0 * b, a - c)  # direction of the larger eigenvalue
    ct, st = math.cos(theta), math.sin(theta)
    values = np.array([mean - radius, mean + radius])
    vectors = np.array([[-st, ct], [ct, st]])
    return values, vectors


@njit(cache=True, nogil=True)
def information_summary(hessian):
    """What a pose's 3 x 3 information matrix says of its translation, and its inverse.

    Returns
    -------
    values, vectors : numpy.ndarray, shapes (2,) and (2, 2)
        :func:`eigh_2x2` of the translation's information with the rotation marginalised (the
        Schur complement of the rotation block).
    inverse : numpy.ndarray, shape (3, 3)
        Inverse of ``hessian`` by cofactors; not finite when it is singular.
    """
    h = hessian
    r = max(h[2, 2], 1e-12)
    values, vectors = eigh_2x2(
        h[0, 0] - h[0, 2] * h[2, 0] / r,
        h[0, 1] - h[0, 2] * h[2, 1] / r,
        h[1, 1] - h[1, 2] * h[2, 1] / r,
    )
    inverse = np.empty((3, 3))
    inverse[0, 0] = h[1, 1] * h[2, 2] - h[1, 2] * h[2, 1]
    inverse[0, 1] = h[0, 2] * h[2, 1] - h[0, 1] * h[2, 2]
    inverse[0, 2] = h[0, 1] * h[1, 2] - h[0, 2] * h[1, 1]
    inverse[1, 0] = h[1, 2] * h[2, 0] - h[1, 0] * h[2, 2]
    inverse[1, 1] = h[0, 0] * h[2, 2] - h[0, 2] * h[2, 0]
    inverse[1, 2] = h[0, 2] * h[1, 0] - h[0, 0] * h[1, 2]
    inverse[2, 0] = h[1, 0] * h[2, 1] - h[1, 1] * h[2, 0]
    inverse[2, 1] = h[0, 1] * h[2, 0] - h[0, 0] * h[2, 1]
    inverse[2, 2] = h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]
    det = h[0, 0] * inverse[0, 0] + h[0, 1] * inverse[1, 0] + h[0, 2] * inverse[2, 0]
    return values, vectors, inverse / det


@njit(cache=True, nogil=True)
def point_to_line_refinement(
    source,
    source_normal,
    source_weight,
    max_points,
    target,
    target_normal,
    target_weight,
    beam_unit,
    seed,
    iterations,
    gate,
    min_gate,
    cos_normal,
    min_inlier_share,
):
    """Gauss–Newton on the distances of the moved ``source`` points to ``target``'s local lines.

    Correspondences are by bearing (the target beam nearest in bearing to the moved point:
    walked to from the previous point's beam, the first point's from the first beam, and later
    from the last correspondence), kept while the pose stays within 5 mm and 1 mrad of where
    they were found; a correspondence counts
    when its lines agree within ``acos(cos_normal)`` and it lies within the gate, which shrinks
    with the residuals to ``min_gate``. Residuals are weighed by the target's linearity and a
    Cauchy function of 3 robust scales.

    Parameters
    ----------
    source, source_normal : numpy.ndarray, shape (p, 2)
        Current points and their unit normals, sensor frame.
    source_weight : numpy.ndarray, shape (p,)
        The points with a positive weight (those on lines) are used, an even subsample of
        ``n <= max_points`` of them.
    max_points : int
    target, target_normal : numpy.ndarray, shape (m, 2)
        Target points in beam order (increasing bearing), and their unit normals.
    target_weight : numpy.ndarray, shape (m,)
    beam_unit : numpy.ndarray, shape (m, 2)
        Unit vectors of the target points' beams.
    seed : numpy.ndarray, shape (3,)
        Starting pose (x, y, psi), metres and radians.
    iterations : int
        Most Gauss–Newton iterations.
    gate : float
        Largest distance of a moved point from its correspondence at the start, metres.
    min_gate : float
        Smallest gate the residuals shrink it to, metres.
    cos_normal : float
        Least ``|cos|`` of the angle between a point's normal and its correspondence's.
    min_inlier_share : float
        Fewest correspondences for a match, as a share of the ``n`` points (at least 10).

    Returns
    -------
    Refinement
        The status, the pose, its iterations and what the pose's uncertainty is computed from
        (see :class:`Refinement`).
    """
    on_lines = np.flatnonzero(source_weight > 0)
    stride = max(1, -(-on_lines.size // max_points))
    used = on_lines[::stride]
    n = used.size
    min_inliers = max(10.0, min_inlier_share * n)
    pose = seed.copy()
    history = np.empty((iterations, 3))
    hessian = np.zeros((3, 3))
    gradient = np.zeros(3)
    match = np.zeros(n, dtype=np.int64)
    candidate = np.zeros(n, dtype=np.bool_)
    matched_normal = np.zeros((n, 2))
    qx, qy, residual, robust = np.empty(n), np.empty(n), np.empty(n), np.zeros(n)
    at_x, at_y, at_psi = math.nan, math.nan, math.nan
    n_ok, last_step, total, sigma2 = 0, math.nan, 0.0, 0.0
    status = REFINE_NOT_CONVERGED
    done = 0
    searched = False
    for _ in range(iterations):
        c, s = math.cos(pose[2]), math.sin(pose[2])
        moved = not (
            math.hypot(pose[0] - at_x, pose[1] - at_y) <= 0.005 and abs(pose[2] - at_psi) <= 1e-3
        )
        if moved:
            at_x, at_y, at_psi = pose[0], pose[1], pose[2]
        n_ok = 0
        abs_sum = 0.0
        for k in range(n):
            i = used[k]
            qx[k] = c * source[i, 0] - s * source[i, 1]
            qy[k] = s * source[i, 0] + c * source[i, 1]
            mx, my = qx[k] + pose[0], qy[k] + pose[1]
            if moved:
                if searched:
                    j = match[k]
                else:  # the previous point's beam, a beam or two away (the first: any beam)
                    j = match[k - 1] if k > 0 else 0
                j = _walk_to_nearest(mx, my, j, beam_unit)
                match[k] = j
                nx, ny = target_normal[j, 0], target_normal[j, 1]
                matched_normal[k, 0], matched_normal[k, 1] = nx, ny
                snx = c * source_normal[i, 0] - s * source_normal[i, 1]
                sny = s * source_normal[i, 0] + c * source_normal[i, 1]
                candidate[k] = target_weight[j] > 0 and abs(nx * snx + ny * sny) >= cos_normal
            j = match[k]
            dx, dy = mx - target[j, 0], my - target[j, 1]
            residual[k] = matched_normal[k, 0] * dx + matched_normal[k, 1] * dy
            if candidate[k] and dx * dx + dy * dy < gate * gate:
                robust[k] = 1.0
                n_ok += 1
                abs_sum += abs(residual[k])
            else:
                robust[k] = 0.0
        searched = searched or moved
        if n_ok < min_inliers:
            status = REFINE_TOO_FEW
            break
        scale = max(1.2533 * abs_sum / n_ok, 1e-4)
        hessian[:, :] = 0.0
        gradient[:] = 0.0
        total = 0.0
        for k in range(n):
            if robust[k] == 0.0:
                continue
            scaled = residual[k] / (3.0 * scale)
            w = target_weight[match[k]] / (1.0 + scaled * scaled)
            robust[k] = w
            nx, ny = matched_normal[k, 0], matched_normal[k, 1]
            jz = ny * qx[k] - nx * qy[k]
            hessian[0, 0] += w * nx * nx
            hessian[0, 1] += w * nx * ny
            hessian[0, 2] += w * nx * jz
            hessian[1, 1] += w * ny * ny
            hessian[1, 2] += w * ny * jz
            hessian[2, 2] += w * jz * jz
            gradient[0] += w * nx * residual[k]
            gradient[1] += w * ny * residual[k]
            gradient[2] += w * jz * residual[k]
            total += w
        hessian[1, 0], hessian[2, 0], hessian[2, 1] = hessian[0, 1], hessian[0, 2], hessian[1, 2]
        delta = _solve_damped(hessian, gradient, 1e-6 * total)
        if not math.isfinite(delta[0] + delta[1] + delta[2]):
            status = REFINE_SINGULAR
            break
        pose[0] += delta[0]
        pose[1] += delta[1]
        psi = (pose[2] + delta[2] + math.pi) % TWO_PI - math.pi  # as frames.wrap_angle
        pose[2] = -math.pi if psi >= math.pi else psi
        history[done] = pose
        done += 1
        gate = max(min_gate, min(gate, 6.0 * scale + 0.01))
        last_step = math.hypot(delta[0], delta[1])
        if last_step < 3e-4 and abs(delta[2]) < 3e-5:
            status = REFINE_CONVERGED
            break
    if status == REFINE_CONVERGED:
        weighted_square = 0.0
        for k in range(n):
            weighted_square += robust[k] * residual[k] * residual[k]
        sigma2 = weighted_square / max(total, 1e-12)
    return Refinement(
        status,
        n,
        pose,
        history[:done].copy(),
        hessian,
        n_ok,
        gate,
        last_step,
        sigma2,
        total,
        robust,
        matched_normal,
    )
