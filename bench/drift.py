"""Odometry drift on simulated flights: `make bench` runs this and writes build/drift.json.

Each run: the ANT-like room, the LD-OEM 1000 model at 10 Hz with 2 cm range noise and in-scan
motion, along the built-in ant-loop and the four quadrotor profiles flown level (their x, y and
yaw; the 3D attitude effects are the subject of chapter 6). Drift is the final position and
heading error, anchored at the first pose, divided by the run's duration in minutes; the worst
position error along the run is given beside it, since keyframe revisits (which the default
odometry makes with these full-circle scans, and the second row does not) can pull the final
pose back towards the first.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from ladar_core.frames import relative, wrap_angle
from ladar_core.matchers import make_matcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import builtin_trajectory
from ladar_core.vehicle import PROFILE_NAMES, builtin_profile

CONFIGS = {
    "histogram": ("histogram", {}, OdometryConfig()),
    "histogram, no revisits": ("histogram", {}, OdometryConfig(revisit="never")),
    "thesis (filter 10)": (
        "thesis",
        {"filter_setting": 10},
        OdometryConfig.for_matcher("thesis"),
    ),
}


def drift(name: str, trajectory, seeds) -> dict:
    scene = builtin_scene("ant")
    sensor = get_sensor("ld-oem-1000")
    rows = {}
    for label, (matcher_name, settings, config) in CONFIGS.items():
        finals, headings, worst, seconds = [], [], [], []
        for seed in seeds:
            run = simulate_run(
                scene, trajectory, sensor, noise_sigma=0.02, rng=np.random.default_rng(seed)
            )
            start = time.perf_counter()
            result = run_odometry(run.scans, make_matcher(matcher_name, **settings), config)
            seconds.append((time.perf_counter() - start) / len(run.scans))
            truth = relative(run.truth.poses[0], run.truth.poses)[result.indices]
            error = result.poses - truth
            error[:, 2] = wrap_angle(error[:, 2])
            minutes = (result.times[-1] - result.times[0]) / 60.0
            finals.append(math.hypot(*error[-1, :2]) / minutes)
            headings.append(math.degrees(abs(error[-1, 2])) / minutes)
            worst.append(float(np.hypot(error[:, 0], error[:, 1]).max()))
        rows[label] = {
            "position_drift_cm_per_min_mean": 100 * float(np.mean(finals)),
            "position_drift_cm_per_min_max": 100 * float(np.max(finals)),
            "heading_drift_deg_per_min_mean": float(np.mean(headings)),
            "heading_drift_deg_per_min_max": float(np.max(headings)),
            "worst_position_error_cm": 100 * float(np.max(worst)),
            "ms_per_scan": 1e3 * float(np.median(seconds)),
        }
    return {"run": name, "duration_s": trajectory.duration, "seeds": list(seeds), **rows}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", type=Path, default=Path("build/drift.json"))
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args(argv)
    seeds = range(args.seeds)
    runs = [drift("ant-loop", builtin_trajectory("ant-loop"), seeds)]
    for profile in PROFILE_NAMES:
        runs.append(drift(profile, builtin_profile(profile).trajectory.to_2d(), seeds))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({"runs": runs}, indent=2) + "\n")
    print(
        f"{'run':<10} {'matcher':<24} {'cm/min mean':>11} {'max':>6} {'deg/min mean':>12} "
        f"{'max':>6} {'worst cm':>8} {'ms/scan':>8}"
    )
    for run in runs:
        for label in CONFIGS:
            r = run[label]
            print(
                f"{run['run']:<10} {label:<24} {r['position_drift_cm_per_min_mean']:>11.2f} "
                f"{r['position_drift_cm_per_min_max']:>6.2f} "
                f"{r['heading_drift_deg_per_min_mean']:>12.3f} "
                f"{r['heading_drift_deg_per_min_max']:>6.3f} "
                f"{r['worst_position_error_cm']:>8.2f} {r['ms_per_scan']:>8.2f}"
            )
    print(f"written to {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
