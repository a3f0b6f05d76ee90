"""Generality: every matcher with its default odometry on a seeded family of scenes, scanners and
paths that no default was tuned on (:mod:`ladar_core.sim.scene_family`). `make bench` runs this and
writes build/generality.json.

Per run and matcher:

* **drift**, cm/min and °/min: the largest position (heading) error along the run, both paths
  anchored at the first scan, over the run's minutes (the largest, not the final error: a path
  that comes back and revisits a keyframe can pull its final pose back);
* **worst 10 s**, cm/min: the largest error of the motion over any 10 s stretch (estimated
  against true, from each used scan to the first one 10 s later), times six;
* **3σ share**: of the usable matches, per axis that the match does not flag degenerate, the
  share whose error (against the true motion between the two scans it matched) is beyond three
  times the σ it reports: "usable" should mean right within that σ, so ~0.3 % for a Gaussian.

The summary per matcher gives the median, 90th percentile and worst drift, the runs above
10 cm/min, the 3σ shares, and the worst runs' parameters (replay one with
``family_member(seed)``); over all runs, and over the runs whose scenes constrain the motion
(at least 95 % of the scans, taken without noise at the true poses, fix both axes:
:mod:`ladar_core.evaluation.observability`). In a featureless corridor with its end out of range
no matcher can measure the motion along it; there the right answer is the degenerate flag, which
the 3σ share checks.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from ladar_core.evaluation.jobs import run_jobs
from ladar_core.evaluation.metrics import match_sigma_check
from ladar_core.evaluation.observability import observable_scans
from ladar_core.frames import relative, wrap_angle
from ladar_core.matchers import make_matcher
from ladar_core.matchers.registry import REGISTRY
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.sim.scene_family import family_member

MATCHERS = tuple(REGISTRY)
WINDOW_S = 10.0
SIGMAS = 3.0
# A run counts as one the scene constrains when at least this share of its scans, taken without
# noise at the true poses, fix both axes (ladar_core.evaluation.observability).
OBSERVABLE = 0.95


def score(result, truth_poses: np.ndarray) -> dict:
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


def one_run(seed: int) -> dict:
    """Simulate family member ``seed`` and score every matcher on it."""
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
    for name in MATCHERS:
        start = time.perf_counter()
        result = run_odometry(run.scans, make_matcher(name), OdometryConfig.for_matcher(name))
        seconds = time.perf_counter() - start
        scored = score(result, run.truth.poses[result.indices])
        scored["ms_per_scan"] = 1e3 * seconds / len(run.scans)
        out["matchers"][name] = scored
    return out


def summary(runs: list[dict], name: str, worst: int) -> dict:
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


def _quantiles(values: np.ndarray) -> dict:
    return {
        "median": float(np.median(values)),
        "p90": float(np.percentile(values, 90)),
        "worst": float(values.max()),
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=Path("build/generality.json"))
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--worst", type=int, default=5, help="worst runs listed per matcher")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    seeds = range(args.first_seed, args.first_seed + args.runs)
    runs = run_jobs(one_run, seeds, workers=args.workers)
    observable = [r for r in runs if r["observable_share"] >= OBSERVABLE]
    report = {
        "runs": len(runs),
        "seeds": [seeds.start, seeds.stop - 1],
        "observable_runs": len(observable),
        "matchers": {name: summary(runs, name, args.worst) for name in MATCHERS},
        "matchers_observable_runs": {
            name: summary(observable, name, args.worst) for name in MATCHERS
        },
        "per_run": runs,
        "seconds": time.perf_counter() - start,
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(report, indent=2) + "\n")
    for key, label in (
        ("matchers", f"all {len(runs)} runs"),
        ("matchers_observable_runs", f"the {len(observable)} runs the scene constrains"),
    ):
        print(
            f"{'matcher':10} {'median':>7} {'p90':>7} {'worst':>8} {'>10':>4} {'>3xICP':>6} "
            f"{'°/min p90':>9} {'3σ share':>8}   cm/min drift over {label}"
        )
        for name, s in report[key].items():
            if not s["runs"]:
                continue
            d = s["drift_cm_per_min"]
            print(
                f"{name:10} {d['median']:7.2f} {d['p90']:7.2f} {d['worst']:8.1f} "
                f"{s['runs_above_10_cm_per_min']:4d} {s['runs_worse_than_3x_icp']:6d} "
                f"{s['heading_deg_per_min']['p90']:9.3f} {100 * s['share_beyond_3sigma']:7.2f}%"
            )
    worst = report["matchers"]["histogram"]["worst_runs"]
    print("worst runs of the default matcher (replay: family_member(seed)):")
    for w in worst:
        print("  " + json.dumps(w))
    print(f"{report['seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
