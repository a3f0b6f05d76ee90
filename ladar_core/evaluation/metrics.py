"""Accuracy of an estimated trajectory: the relation metric of Kümmerle et al. (2009), errors along
a run against a true trajectory, drift per minute, and the relative pose error over a time span.

The relation metric (R. Kümmerle, B. Steder, C. Dornhege, M. Ruhnke, G. Grisetti, C. Stachniss,
A. Kleiner, "On measuring the accuracy of SLAM algorithms", Autonomous Robots 27(4), 2009): for
each reference relation between the scans at ``t1`` and ``t2``, the estimated relation is
``d_est = P(t1)^-1 o P(t2)`` and the error ``E = d_ref^-1 o d_est``; the translational error is
``|E.xy|``, the rotational ``|E.theta|``, each reported as mean and standard deviation over the
relations.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ..frames import check_poses, compose, relative, wrap_angle
from ..navigation.posegraph import diagonal_information, optimize_pose_graph

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "PAIR_ERROR_LABELS",
    "RelationErrors",
    "RelationSet",
    "RunErrors",
    "SigmaCheck",
    "match_sigma_check",
    "pair_error_summary",
    "relation_closures",
    "relation_errors",
    "relation_indices",
    "relation_trajectory",
    "run_errors",
]

_STAMP_DECIMALS = 6


class RelationSet(Protocol):
    """What the relation metric reads of reference relations: the
    :class:`~ladar_core.io.relations.Relations` that :func:`ladar_core.io.read_relations` returns
    (this module reads no files).

    Attributes
    ----------
    t1, t2 : numpy.ndarray, shape (R,)
        Time stamps, seconds.
    motion : numpy.ndarray, shape (R, 3)
        True motion ``(dx, dy, dtheta)`` from the pose at ``t1`` to the pose at ``t2`` (metres,
        radians), in the frame at ``t1``.
    span : numpy.ndarray, shape (R,)
        ``|t2 - t1|``, seconds.
    """

    t1: np.ndarray
    t2: np.ndarray
    motion: np.ndarray

    @property
    def span(self) -> np.ndarray: ...


@dataclasses.dataclass(frozen=True, eq=False)
class RelationErrors:
    """Per-relation errors of an estimate.

    Attributes
    ----------
    translation : numpy.ndarray, shape (K,)
        ``|E.xy|``, metres, for the relations whose two stamps the estimate has.
    rotation : numpy.ndarray, shape (K,)
        ``|E.theta|``, radians.
    span : numpy.ndarray, shape (K,)
        ``|t2 - t1|`` of those relations, seconds.
    missing : int
        Relations whose stamps are not in the estimate (not evaluated, and said so).
    t1 : numpy.ndarray or None, shape (K,)
        First stamp of each of those relations, seconds (``None`` when not known).
    """

    translation: np.ndarray
    rotation: np.ndarray
    span: np.ndarray
    missing: int
    t1: np.ndarray | None = None

    def __len__(self) -> int:
        return self.translation.size

    def within(self, max_span: float) -> RelationErrors:
        """The relations spanning at most ``max_span`` seconds."""
        keep = self.span <= max_span
        return RelationErrors(
            self.translation[keep],
            self.rotation[keep],
            self.span[keep],
            self.missing,
            None if self.t1 is None else self.t1[keep],
        )

    def summary(self) -> dict:
        """Mean and standard deviation of both errors (metres and degrees) and the counts.

        With no relations, the means and deviations are ``None`` (JSON ``null``), never NaN.
        """
        if len(self) == 0:
            return {
                "relations": 0,
                "missing": self.missing,
                "translation_mean_m": None,
                "translation_std_m": None,
                "rotation_mean_deg": None,
                "rotation_std_deg": None,
            }
        rotation = np.degrees(self.rotation)
        return {
            "relations": len(self),
            "missing": self.missing,
            "translation_mean_m": float(self.translation.mean()),
            "translation_std_m": float(self.translation.std()),
            "rotation_mean_deg": float(rotation.mean()),
            "rotation_std_deg": float(rotation.std()),
        }


def _repeated_stamps(times: np.ndarray, poses: np.ndarray, what: str, decimals=None):
    """The rows to keep of an estimate whose stamps must be distinct: all of them, less the
    repeats of a row with the same stamp (to ``decimals``, when given) and the same pose.

    Raises
    ------
    ValueError
        When a stamp repeats with a different pose, naming the first such stamp and how many.
    """
    key = times if decimals is None else np.round(times, decimals)
    stamps, first, inverse, counts = np.unique(
        key, return_index=True, return_inverse=True, return_counts=True
    )
    if stamps.size == key.size:
        return np.arange(key.size)
    inverse = inverse.reshape(-1)
    differs = np.any(poses != poses[first[inverse]], axis=1)
    if np.any(differs):
        bad = np.unique(inverse[differs])
        worst = bad[np.argmin(first[bad])]
        raise ValueError(
            f"{what} has {bad.size} time stamp(s) repeated with different poses, the first "
            f"{times[first[worst]]:.6f} s ({counts[worst]} rows); its stamps must be distinct"
        )
    return np.sort(first)


def _distinct_rows(times, poses, what: str):
    """``times`` and ``poses`` less the rows that repeat an earlier row's stamp and pose
    (unchanged when they are not finite arrays of matching shapes, for the trajectory to say
    so); raises on a stamp repeated with a different pose."""
    times = np.asarray(times, dtype=float)
    poses = np.asarray(poses, dtype=float)
    usable = (
        times.ndim == 1
        and poses.shape == (times.size, 3)
        and np.all(np.isfinite(times))
        and np.all(np.isfinite(poses))
    )
    if not usable:
        return times, poses
    keep = _repeated_stamps(times, poses, what)
    return (times, poses) if keep.size == times.size else (times[keep], poses[keep])


def _stamp_index(times: np.ndarray) -> dict:
    index = {}
    for i, t in enumerate(np.round(times, _STAMP_DECIMALS)):
        index.setdefault(float(t), i)
    return index


def relation_indices(times: ArrayLike, relations: RelationSet) -> tuple[np.ndarray, np.ndarray]:
    """Where each relation's two stamps are among ``times``.

    Parameters
    ----------
    times : array_like, shape (N,)
        Scan time stamps, seconds; matched to the relations' stamps to the microsecond (the
        first of repeated stamps).
    relations : RelationSet

    Returns
    -------
    i1, i2 : numpy.ndarray of intp, shape (len(relations),)
        The positions in ``times`` of each relation's ``t1`` and ``t2``; -1 where a stamp is not
        there.
    """
    index = _stamp_index(np.asarray(times, dtype=float))

    def positions(stamps):
        rounded = np.round(stamps, _STAMP_DECIMALS)
        return np.array([index.get(float(t), -1) for t in rounded], dtype=np.intp)

    return positions(relations.t1), positions(relations.t2)


def pair_error_summary(estimates: ArrayLike, truths: ArrayLike, usable: ArrayLike) -> dict:
    """Errors of pair matches against their true motions, over the usable ones.

    Parameters
    ----------
    estimates, truths : array_like, shape (P, 3)
        Estimated and true ``reference_from_current`` motions ``(x, y, psi)``, metres and radians.
    usable : array_like of bool, shape (P,)
        Which estimates count (an unusable match's pose is not an estimate).

    Returns
    -------
    dict
        ``translation_median_cm``, ``translation_p95_cm``, ``translation_max_cm`` (the length
        of the x, y error), ``rotation_median_deg``, ``rotation_p95_deg`` (|heading error|) over
        the usable matches (NaN when there are none), and ``unusable``, their count.
    """
    estimates, truths = check_poses(estimates, "estimates"), check_poses(truths, "truths")
    usable = np.asarray(usable, dtype=bool).reshape(-1)
    if not (estimates.shape == truths.shape and usable.shape == estimates.shape[:1]):
        raise ValueError(
            f"expected as many estimates, truths and usable flags, got {estimates.shape[0]}, "
            f"{truths.shape[0]} and {usable.size}"
        )
    error = estimates[usable] - truths[usable]
    translation = 100 * np.hypot(error[:, 0], error[:, 1])
    rotation = np.abs(np.degrees(wrap_angle(error[:, 2])))

    def stat(values, function):
        return float(function(values)) if values.size else math.nan

    return {
        "translation_median_cm": stat(translation, np.median),
        "translation_p95_cm": stat(translation, lambda v: np.percentile(v, 95)),
        "translation_max_cm": stat(translation, np.max),
        "rotation_median_deg": stat(rotation, np.median),
        "rotation_p95_deg": stat(rotation, lambda v: np.percentile(v, 95)),
        "unusable": int(np.count_nonzero(~usable)),
    }


@dataclasses.dataclass(frozen=True)
class SigmaCheck:
    """How often matches are wrong by more than the σ they report, per axis ``(x, y, psi)``.

    Attributes
    ----------
    checked : numpy.ndarray of int, shape (3,)
        Axes checked: of the usable matches, those not flagged degenerate along the axis and with
        a finite, positive σ (ψ is never flagged).
    beyond : numpy.ndarray of int, shape (3,)
        Of those, how many have an error beyond ``sigmas`` times their σ.
    sigmas : float
    """

    checked: np.ndarray
    beyond: np.ndarray
    sigmas: float

    @property
    def share(self) -> float:
        """Share of all checked axes beyond ``sigmas`` σ (NaN when none was checked)."""
        total = int(self.checked.sum())
        return int(self.beyond.sum()) / total if total else math.nan


def match_sigma_check(result, truth_poses: ArrayLike, *, sigmas: float = 3.0, select=None):
    """Check an odometry run's matches against the true motion between the scans each matched.

    "Usable" should mean right within the σ reported: for Gaussian errors about 0.3 % of the
    axes are beyond 3σ.

    Parameters
    ----------
    result : OdometryResult
        With ``results`` and ``references`` (the scan each match was made against).
    truth_poses : array_like, shape (K, 3)
        True poses of the scans ``result`` used (``truth.poses[result.indices]``).
    sigmas : float
    select : array_like of bool, shape (K,), optional
        Which scans' matches to check (default all).

    Returns
    -------
    SigmaCheck

    Raises
    ------
    ValueError
        When there is not one true pose (one select flag) per scan used.
    """
    truth = check_poses(truth_poses, "truth poses")
    if truth.shape[0] != len(result.results):
        raise ValueError(
            f"expected one true pose per scan used ({len(result.results)}), got {truth.shape[0]}"
        )
    keep = np.ones(truth.shape[0], dtype=bool) if select is None else np.asarray(select, bool)
    if keep.shape != (truth.shape[0],):
        raise ValueError(
            f"expected one select flag per scan used ({truth.shape[0]}), got shape {keep.shape}"
        )
    checked = np.zeros(3, dtype=int)
    beyond = np.zeros(3, dtype=int)
    for k, match in enumerate(result.results):
        if match is None or not match.usable or not keep[k]:
            continue
        motion = relative(truth[result.references[k]], truth[k])
        error = match.pose - motion
        error[2] = wrap_angle(error[2])
        with np.errstate(invalid="ignore"):
            sd = np.sqrt(np.diag(match.covariance))
        trusted = np.array([not match.degenerate_x, not match.degenerate_y, True])
        trusted &= np.isfinite(sd) & (sd > 0)
        checked += trusted
        beyond += trusted & (np.abs(error) > sigmas * np.where(trusted, sd, 0.0))
    return SigmaCheck(checked=checked, beyond=beyond, sigmas=sigmas)


PAIR_ERROR_LABELS = {
    "translation_median_cm": "translation median (cm)",
    "translation_p95_cm": "translation p95 (cm)",
    "translation_max_cm": "translation max (cm)",
    "rotation_median_deg": "rotation median (deg)",
    "rotation_p95_deg": "rotation p95 (deg)",
    "unusable": "unusable",
}
"""Column labels, with units, for the keys of :func:`pair_error_summary`."""


def relation_errors(times: ArrayLike, poses: ArrayLike, relations: RelationSet) -> RelationErrors:
    """The relation metric of an estimated trajectory.

    Parameters
    ----------
    times : array_like, shape (N,)
        Time stamps of the estimate (in any order; matched to the relations' stamps to the
        microsecond, as CARMEN prints them). Distinct to the microsecond: a row that repeats
        another's stamp and pose counts once.
    poses : array_like, shape (N, 3)
        Estimated poses ``(x, y, theta)``.
    relations : ladar_core.io.relations.Relations

    Returns
    -------
    RelationErrors

    Raises
    ------
    ValueError
        On poses of the wrong shape, or a stamp repeated with a different pose (which of the
        two poses to score would depend on the order of the rows).
    """
    times = np.asarray(times, dtype=float)
    poses = check_poses(poses, "poses")
    if poses.shape != (times.size, 3):
        raise ValueError(f"Expected poses with shape ({times.size}, 3), got {poses.shape}")
    if not np.all(np.isfinite(times)):
        raise ValueError("Expected finite time stamps of the estimate")
    _repeated_stamps(times, poses, "the estimate", _STAMP_DECIMALS)
    i1, i2 = relation_indices(times, relations)
    found = (i1 >= 0) & (i2 >= 0)
    a, b = i1[found], i2[found]
    estimated = relative(poses[a], poses[b]) if a.size else np.zeros((0, 3))
    error = relative(relations.motion[found], estimated) if a.size else np.zeros((0, 3))
    return RelationErrors(
        translation=np.hypot(error[:, 0], error[:, 1]),
        rotation=np.abs(wrap_angle(error[:, 2])) if a.size else np.zeros(0),
        span=relations.span[found],
        missing=int((~found).sum()),
        t1=relations.t1[found],
    )


def relation_closures(relations: RelationSet) -> RelationErrors:
    """How well the reference relations agree with each other: every triangle of relations.

    Where the relations hold ``a -> b``, ``b -> c`` and ``a -> c`` (by time stamp), the chain
    ``(a -> b) o (b -> c)`` is scored as an estimate of ``a -> c``, as :func:`relation_errors`
    scores an estimate. True relations close exactly; the closure errors measure the reference's
    own errors. If the three relations' errors are independent and alike, one relation's mean
    error is about the mean closure error over sqrt(3).

    Parameters
    ----------
    relations : ladar_core.io.relations.Relations
        Repeated relations (the same two stamps) count once, the first.

    Returns
    -------
    RelationErrors
        One entry per triangle; ``span`` is that of ``a -> c``.
    """
    stamps, ids = np.unique(
        np.round(np.concatenate([relations.t1, relations.t2]), _STAMP_DECIMALS),
        return_inverse=True,
    )
    start, end = np.split(ids, 2)
    key = start * stamps.size + end
    _, first = np.unique(key, return_index=True)
    first = np.sort(first)  # one relation per pair of stamps, in file order
    start, end, key = start[first], end[first], key[first]
    # Chains a -> b -> c: each relation followed by every relation that starts where it ends.
    by_start = np.argsort(start, kind="stable")
    lo = np.searchsorted(start[by_start], end, side="left")
    hi = np.searchsorted(start[by_start], end, side="right")
    counts = hi - lo
    ab = np.repeat(np.arange(end.size), counts)
    within = np.arange(ab.size) - np.repeat(np.cumsum(counts) - counts, counts)
    bc = by_start[lo[ab] + within]
    # ... closed by a relation a -> c.
    by_key = np.argsort(key)
    wanted = start[ab] * stamps.size + end[bc]
    slot = np.minimum(np.searchsorted(key[by_key], wanted), key.size - 1)
    closed = (key[by_key][slot] == wanted) & (start[ab] != end[bc])
    ab, bc, ac = ab[closed], bc[closed], by_key[slot[closed]]
    motion = relations.motion[first]
    if ab.size == 0:
        return RelationErrors(np.zeros(0), np.zeros(0), np.zeros(0), 0, np.zeros(0))
    error = relative(motion[ac], compose(motion[ab], motion[bc]))
    return RelationErrors(
        translation=np.hypot(error[:, 0], error[:, 1]),
        rotation=np.abs(wrap_angle(error[:, 2])),
        span=relations.span[first][ac],
        missing=0,
        t1=relations.t1[first][ac],
    )


def relation_trajectory(
    times,
    poses,
    relations: RelationSet,
    *,
    relation_sigma: float = 0.01,
    relation_sigma_rotation_deg: float = 0.2,
) -> np.ndarray:
    """A trajectory that agrees with the reference relations, to look at errors along a run.

    The relations are relative motions only; this glues them into poses. The estimate's own
    steps form a weak chain (standard deviation 1 cm plus 5 % of each step, 0.5° plus 5 % of
    each turn), every relation whose two stamps are in ``times`` is a strong edge, and the
    pose graph of both is solved (:func:`ladar_core.navigation.posegraph.optimize_pose_graph`).
    Where
    relations join the scans, the result follows them; between them, the estimate's local
    shape fills in. On the Intel and ACES logs it agrees with every relation to 8 and 9 mm on
    average (the relations' own disagreement, :func:`relation_closures`, is of that order), so
    an estimate's heading against it shows the heading drift along the run.

    Parameters
    ----------
    times : array_like, shape (N,)
        Time stamps of the estimate, matched to the relations' stamps as in
        :func:`relation_errors`.
    poses : array_like, shape (N, 3)
        The estimate, in time order, that fills in between relations.
    relations : ladar_core.io.relations.Relations
    relation_sigma, relation_sigma_rotation_deg : float
        Standard deviation given to each relation (metres, degrees).

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        Poses that start at ``poses[0]``.

    Raises
    ------
    ValueError
        For poses of the wrong shape, a stamp repeated with a different pose, non-positive
        sigmas, or when no relation joins two of the stamps (nothing to glue).
    """
    times = np.asarray(times, dtype=float)
    poses = check_poses(poses, "poses")
    if poses.shape != (times.size, 3) or times.size < 2:
        raise ValueError(
            f"Expected at least 2 poses with shape ({times.size}, 3), got {poses.shape}"
        )
    if not np.all(np.isfinite(times)):
        raise ValueError("Expected finite time stamps of the estimate")
    _repeated_stamps(times, poses, "the estimate", _STAMP_DECIMALS)
    if not (relation_sigma > 0 and relation_sigma_rotation_deg > 0):
        raise ValueError("relation_sigma and relation_sigma_rotation_deg must be positive")
    i1, i2 = relation_indices(times, relations)
    keep = (i1 >= 0) & (i2 >= 0) & (i1 != i2)
    if not keep.any():
        raise ValueError("no relation joins two of the estimate's stamps")
    steps = relative(poses[:-1], poses[1:])
    chain_information = diagonal_information(
        0.01 + 0.05 * np.hypot(steps[:, 0], steps[:, 1]),
        math.radians(0.5) + 0.05 * np.abs(steps[:, 2]),
    )
    relation_information = diagonal_information(
        relation_sigma, math.radians(relation_sigma_rotation_deg)
    )
    edges = np.r_[np.c_[np.arange(len(steps)), np.arange(1, len(poses))], np.c_[i1, i2][keep]]
    information = np.r_[
        chain_information, np.broadcast_to(relation_information, (int(keep.sum()), 3, 3))
    ]
    solution = optimize_pose_graph(
        poses, edges, np.r_[steps, relations.motion[keep]], information, iterations=30
    )
    return solution.poses


@dataclasses.dataclass(frozen=True, eq=False)
class RunErrors:
    """Errors along a run against the true trajectory, both anchored at their first pose.

    Attributes
    ----------
    times : numpy.ndarray, shape (N,)
    error : numpy.ndarray, shape (N, 3)
        Estimated minus true ``(x, y, heading)`` in the frame of the first pose (metres,
        radians; heading wrapped).
    rpe_translation, rpe_rotation : numpy.ndarray, shape (M,)
        Relative pose error over ``rpe_span`` seconds: for each pose, the error of the motion to
        the first pose at least that much later (metres, radians).
    rpe_span : float
        Seconds.
    """

    times: np.ndarray
    error: np.ndarray
    rpe_translation: np.ndarray
    rpe_rotation: np.ndarray
    rpe_span: float

    def summary(self) -> dict:
        """Final, largest and RMS errors per axis, drift per minute and the relative pose error.

        What a run cannot tell is ``None`` (JSON ``null``), never NaN: the drift of a run of one
        pose (no duration), the relative pose error when no pose has one ``rpe_span`` later
        (``rpe_..._pairs`` counts the pairs it is averaged over).
        """
        minutes = (self.times[-1] - self.times[0]) / 60.0
        pairs = int(self.rpe_translation.size)
        position = np.hypot(self.error[:, 0], self.error[:, 1])
        heading = np.degrees(np.abs(self.error[:, 2]))
        final = self.error[-1]
        out = {
            "poses": int(self.times.size),
            "duration_s": float(self.times[-1] - self.times[0]),
            "final_x_m": float(final[0]),
            "final_y_m": float(final[1]),
            "final_position_m": float(position[-1]),
            "final_heading_deg": float(math.degrees(final[2])),
            "max_position_m": float(position.max()),
            "max_heading_deg": float(heading.max()),
            "rms_x_m": float(np.sqrt(np.mean(self.error[:, 0] ** 2))),
            "rms_y_m": float(np.sqrt(np.mean(self.error[:, 1] ** 2))),
            "rms_heading_deg": float(np.sqrt(np.mean(heading**2))),
            "position_drift_m_per_min": float(position[-1] / minutes) if minutes > 0 else None,
            "heading_drift_deg_per_min": float(heading[-1] / minutes) if minutes > 0 else None,
            f"rpe_{self.rpe_span:g}s_pairs": pairs,
            f"rpe_{self.rpe_span:g}s_translation_mean_m": float(np.mean(self.rpe_translation))
            if pairs
            else None,
            f"rpe_{self.rpe_span:g}s_rotation_mean_deg": float(
                np.degrees(np.mean(self.rpe_rotation))
            )
            if pairs
            else None,
        }
        return out


def run_errors(
    times: ArrayLike,
    poses: ArrayLike,
    truth_times: ArrayLike,
    truth_poses: ArrayLike,
    *,
    rpe_span: float = 1.0,
) -> RunErrors:
    """Compare an estimate with the true trajectory at the estimate's time stamps.

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing estimate stamps within the truth's span, seconds.
    poses : array_like, shape (N, 3)
    truth_times : array_like, shape (M,)
        Strictly increasing, seconds.
    truth_poses : array_like, shape (M, 3)
        Interpolated to ``times``.
    rpe_span : float
        Seconds of the relative pose error.

    Returns
    -------
    RunErrors

    Raises
    ------
    ValueError
        If the stamps do not increase (a row that repeats another's stamp and pose counts
        once; a stamp repeated with a different pose is refused, naming it), or the estimate
        reaches outside the truth (saying both spans and how many estimate stamps have no
        truth).
    """
    from ..sim.trajectory import _TIME_TOLERANCE, Trajectory2D

    estimate = Trajectory2D(*_distinct_rows(times, poses, "the estimate"), name="estimate")
    truth = Trajectory2D(*_distinct_rows(truth_times, truth_poses, "the truth"), name="truth")
    early = estimate.times < truth.start - _TIME_TOLERANCE
    late = estimate.times > truth.end + _TIME_TOLERANCE
    if np.any(early | late):
        raise ValueError(
            f"the estimate ({len(estimate)} poses, {estimate.start:.6f}-{estimate.end:.6f} s) "
            f"reaches outside the truth ({len(truth)} poses, {truth.start:.6f}-{truth.end:.6f} "
            f"s): {int(np.sum(early | late))} estimate stamps have no truth "
            f"({int(early.sum())} before it, {int(late.sum())} after it)"
        )
    truth = truth.interpolate(estimate.times)
    anchored_truth = relative(truth[0], truth)
    anchored_estimate = relative(estimate.poses[0], estimate.poses)
    error = anchored_estimate - anchored_truth
    error[:, 2] = wrap_angle(error[:, 2])
    later = np.searchsorted(estimate.times, estimate.times + rpe_span - 1e-9)
    has = later < estimate.times.size
    a, b = np.flatnonzero(has), later[has]
    if a.size:
        e = relative(relative(truth[a], truth[b]), relative(estimate.poses[a], estimate.poses[b]))
        rpe_t, rpe_r = np.hypot(e[:, 0], e[:, 1]), np.abs(wrap_angle(e[:, 2]))
    else:
        rpe_t = rpe_r = np.zeros(0)
    return RunErrors(estimate.times, error, rpe_t, rpe_r, float(rpe_span))
