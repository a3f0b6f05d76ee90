"""Generality: every matcher with its default odometry on a seeded family of scenes, scanners and
paths that no default was tuned on (:mod:`ladar_core.sim.scene_family`); ``make bench`` runs it
over 100 members (``bench/generality.py`` -> build/generality.json) and chapter 11 over a few.

Per run and matcher (:func:`score_run`):

* **drift**, cm/min and °/min: the largest position (heading) error along the run, both paths
  anchored at the first scan, over the run's minutes (the largest, not the final error: a path
  that comes back and revisits a keyframe can pull its final pose back);
* **worst 10 s**, cm/min: the largest error of the motion over any 10 s stretch (estimated
  against true, from each used scan to the first one 10 s later), times six;
* **3σ share**: of the usable matches, per axis that the match does not flag degenerate, the
  share whose error (against the true motion between the two scans it matched) is beyond three
  times the σ it reports (:func:`.metrics.match_sigma_check`): "usable" should mean right within
  that σ, so ~0.3 % for a Gaussian.

The summary per matcher (:func:`summarize`) gives the median, 90th percentile and worst drift,
the runs above 10 cm/min, the 3σ shares, and the worst runs' parameters (replay one with
``family_member(seed)``). Each run also says which share of its scans the scene constrains
(:mod:`.observability`: noise-free scans at the true poses that fix both axes): in a featureless
corridor with its end out of range no matcher can measure the motion along it, and the right
answer there is the degenerate flag, which the 3σ share checks; summaries are given over all runs
and over the runs the scene constrains (:data:`OBSERVABLE`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..frames import compose, relative, wrap_angle
from ..matchers import make_matcher
from ..matchers.registry import REGISTRY
from ..navigation.odometry import OdometryConfig, run_odometry
from ..sim.scene_family import family_member
from .metrics import match_sigma_check
from .observability import observable_scans

__all__ = ["MATCHERS", "OBSERVABLE", "constrained_runs", "family_run", "score_run", "summarize"]

MATCHERS = tuple(REGISTRY)
WINDOW_S = 10.0
SIGMAS = 3.0
# A run counts as one the scene constrains when at least this share of its scans, taken without
# noise at the true poses, fix both axes (ladar_core.evaluation.observability).
OBSERVABLE = 0.95


def score_run(result, truth_poses: np.ndarray) -> dict:
    """Drift, worst 10 s stretch and 3σ counts of one odometry result against the true poses
    of its scans (K, 3), anchored at the first."""
    truth = relative(truth_poses[0], truth_poses)
    error = result.poses - truth
    error[:, 2] = wrap_angle(error[:, 2])
    minutes = max((result.times[-1] - result.times[0]) / 60.0, 1e-9)
    position = np.hypot(error[:, 0], error[:, 1])
    ends = np.searchsorted(result.times, result.times + WINDOW_S)
    starts = np.flatnonzero(ends < len(result.times))
    if starts.size:
        est = relative(result.poses[starts], result.poses[ends[starts]])
        true = relative(truth[starts], truth[ends[starts]])
        stretch = float(np.max(np.hypot(*(est - true)[:, :2].T))) * 60.0 / WINDOW_S
    else:
        stretch = float(position.max()) / minutes
    check = match_sigma_check(result, truth, sigmas=SIGMAS)
    return {
        "drift_cm_per_min": 100 * float(position.max()) / minutes,
        "final_cm_per_min": 100 * float(position[-1]) / minutes,
        "heading_deg_per_min": math.degrees(float(np.abs(error[:, 2]).max())) / minutes,
        "worst_10s_cm_per_min": 100 * stretch,
        "unusable": result.n_unusable,
        "degenerate": result.n_degenerate,
        "axes_checked": int(check.checked.sum()),
        "axes_beyond_3sigma": int(check.beyond.sum()),
    }


def family_run(seed: int, matchers=None, *, keep_poses: bool = False) -> dict:
    """Simulate family member ``seed`` and score every matcher on it.

    Parameters
    ----------
    seed : int
        The member (:func:`~ladar_core.sim.scene_family.family_member`).
    matchers : sequence of str, optional
        Matcher names (default every registered one), each with its default odometry
        (:meth:`OdometryConfig.for_matcher`).
    keep_poses : bool
        Also keep each matcher's estimated poses and the true ones (``"poses"`` and
        ``"truth"``, (K, 3), in the scene's frame: the estimate starts at the true first pose),
        for maps.

    Returns
    -------
    dict
        ``parameters`` (the member's draw), ``scans``, ``observable_share`` and per matcher
        its :func:`score_run` with ``ms_per_scan``.
    """
    member = family_member(seed)
    run = member.simulate()
    # The family's scanners sit at the vehicle's origin.
    observable = observable_scans(member.scene, member.sensor, run.truth.poses)
    out = {
        "parameters": member.parameters(),
        "scans": len(run.scans),
        "observable_share": float(observable.mean()),
        "matchers": {},
    }
    for name in MATCHERS if matchers is None else matchers:
        start = time.perf_counter()
        result = run_odometry(run.scans, make_matcher(name), OdometryConfig.for_matcher(name))
        seconds = time.perf_counter() - start
        truth = run.truth.poses[result.indices]
        scored = score_run(result, truth)
        scored["ms_per_scan"] = 1e3 * seconds / len(run.scans)
        if keep_poses:
            scored["poses"] = compose(truth[0], result.poses)
            scored["truth"] = truth
        out["matchers"][name] = scored
    return out


def summarize(runs: list[dict], name: str, worst: int = 5) -> dict:
    """One matcher's drift over runs of :func:`family_run` (which must include ``icp``, the
    comparison): median, 90th percentile and worst, runs above 10 cm/min and above three times
    ICP's, the 3σ share, the unusable share, and the ``worst`` runs' parameters."""
    if not runs:
        return {"runs": 0}
    rows = [r["matchers"][name] for r in runs]
    drift = np.array([r["drift_cm_per_min"] for r in rows])
    heading = np.array([r["heading_deg_per_min"] for r in rows])
    checked = sum(r["axes_checked"] for r in rows)
    beyond = sum(r["axes_beyond_3sigma"] for r in rows)
    icp = np.array([r["matchers"]["icp"]["drift_cm_per_min"] for r in runs])
    order = np.argsort(-drift)[:worst]
    return {
        "runs": len(rows),
        "drift_cm_per_min": _quantiles(drift),
        "heading_deg_per_min": _quantiles(heading),
        "worst_10s_cm_per_min": _quantiles(np.array([r["worst_10s_cm_per_min"] for r in rows])),
        "runs_above_10_cm_per_min": int(np.count_nonzero(drift > 10.0)),
        "runs_worse_than_3x_icp": int(np.count_nonzero(drift > 3 * np.maximum(icp, 1e-9))),
        "share_beyond_3sigma": beyond / checked if checked else math.nan,
        "axes_checked": checked,
        "unusable_share": sum(r["unusable"] for r in rows) / sum(x["scans"] for x in runs),
        "ms_per_scan_median": float(np.median([r["ms_per_scan"] for r in rows])),
        "worst_runs": [
            {**runs[i]["parameters"], "drift_cm_per_min": float(drift[i])} for i in order
        ],
    }


def constrained_runs(runs: list[dict]) -> list[dict]:
    """The runs of :func:`family_run` whose scenes constrain the motion: at least
    :data:`OBSERVABLE` of their scans fix both axes."""
    return [r for r in runs if r["observable_share"] >= OBSERVABLE]


def _quantiles(values: np.ndarray) -> dict:
    return {
        "median": float(np.median(values)),
        "p90": float(np.percentile(values, 90)),
        "worst": float(values.max()),
    }
