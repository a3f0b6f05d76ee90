"""The generality benchmark: ``make bench`` runs :mod:`ladar_core.evaluation.generality` over
100 members of the scene family and writes build/generality.json, with the summary per matcher
over all runs and over the runs the scene constrains, and the worst runs' parameters."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from ladar_core.evaluation.generality import (
    MATCHERS,
    constrained_runs,
    family_run,
    summarize,
)
from ladar_core.evaluation.jobs import run_jobs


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
    runs = run_jobs(family_run, seeds, workers=args.workers)
    observable = constrained_runs(runs)
    report = {
        "runs": len(runs),
        "seeds": [seeds.start, seeds.stop - 1],
        "observable_runs": len(observable),
        "matchers": {name: summarize(runs, name, args.worst) for name in MATCHERS},
        "matchers_observable_runs": {
            name: summarize(observable, name, args.worst) for name in MATCHERS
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
