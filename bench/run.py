"""Benchmarks: `make bench` runs this and writes build/bench.json.

Each case is timed as the median of repeated runs; every ratio is against a baseline timed in
the same run, since the machines are shared and noisy.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from ladar_core import __version__
from ladar_core.open3d_support import cast_rays_open3d, scene_to_open3d
from ladar_core.raycast import cast_ray_reference, cast_rays
from ladar_core.raycast3d import beam_directions, cast_rays_3d
from ladar_core.scene import builtin_scene
from ladar_core.scene3d import builtin_scene_3d
from ladar_core.sensors import get_sensor
from ladar_core.simulate import simulate_run
from ladar_core.trajectory import builtin_trajectory


def median_seconds(fn, *, repeat: int, number: int = 1) -> float:
    """Median over ``repeat`` runs of the mean time of ``number`` calls, seconds."""
    fn()
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - start) / number)
    return statistics.median(samples)


def bench_raycast(quick: bool) -> dict:
    scene = builtin_scene("ant")
    sensor = get_sensor("ld-oem-1000")
    origin = np.array([3.5, 6.0])
    angles = 0.3 + sensor.beam_angles()
    ours = median_seconds(
        lambda: cast_rays(scene, origin, angles, sensor.max_range),
        repeat=7 if quick else 21,
        number=50,
    )
    reference = median_seconds(
        lambda: [cast_ray_reference(scene, origin, a, sensor.max_range) for a in angles],
        repeat=3 if quick else 7,
    )
    return {
        "case": "ray-cast one 720-beam scan, ANT-like scene",
        "median_ms": 1e3 * ours,
        "baseline": "scalar reference (one ray, one primitive at a time)",
        "baseline_median_ms": 1e3 * reference,
        "speedup": reference / ours,
        "goal_ms": 0.2,
    }


def bench_simulate_run(quick: bool) -> dict:
    scene = builtin_scene("ant")
    sensor = get_sensor("ld-oem-1000")
    loop = builtin_trajectory("ant-loop")
    flight = loop.resample(loop.times[loop.times <= 44.0])
    n_scans = len(simulate_run(scene, flight, sensor, noise_sigma=0.0).scans)
    ours = median_seconds(
        lambda: simulate_run(scene, flight, sensor, noise_sigma=0.02, rng=np.random.default_rng(0)),
        repeat=3 if quick else 9,
    )
    return {
        "case": f"simulate a 44 s, 10 Hz run ({n_scans} scans of 720 beams, in-scan motion, noise)",
        "median_ms": 1e3 * ours,
        "per_scan_ms": 1e3 * ours / n_scans,
        "goal_ms": 100.0,
    }


def bench_raycast_3d(quick: bool) -> dict:
    scene = builtin_scene_3d("ant")
    sensor = get_sensor("ld-oem-1000")
    origin = np.array([3.5, 6.0, 1.5])
    attitude = np.radians([3.0, -2.0, 17.0])
    angles = sensor.beam_angles()
    o3d_scene = scene_to_open3d(scene)  # built once, outside the timing
    repeat, number = (7, 50) if quick else (21, 50)

    def ours():
        return cast_rays_3d(scene, origin, beam_directions(attitude, angles), sensor.max_range)

    def theirs(nthreads=0):
        directions = beam_directions(attitude, angles)
        return cast_rays_open3d(o3d_scene, origin, directions, sensor.max_range, nthreads=nthreads)

    ours_s = median_seconds(ours, repeat=repeat, number=number)
    theirs_s = median_seconds(theirs, repeat=repeat, number=number)
    single_s = median_seconds(lambda: theirs(1), repeat=repeat, number=number)
    return {
        "case": "ray-cast one tilted 720-beam 3D scan, ANT-like scene extruded",
        "median_ms": 1e3 * ours_s,
        "baseline": "Open3D RaycastingScene (Embree, float32, all cores)",
        "baseline_median_ms": 1e3 * theirs_s,
        "open3d_one_thread_median_ms": 1e3 * single_s,
        "ratio_to_open3d": ours_s / theirs_s,
        "ratio_to_open3d_one_thread": ours_s / single_s,
        "goal_ms": 2e3 * theirs_s,
        "goal": "within 2x of Open3D; both times include making the beam directions",
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", type=Path, default=Path("build/bench.json"))
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    cases = [
        bench_raycast(args.quick),
        bench_simulate_run(args.quick),
        bench_raycast_3d(args.quick),
    ]
    report = {
        "ladar_core": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "cases": cases,
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(report, indent=2) + "\n")
    print(f"{'case':<72} {'median':>11} {'goal':>9}")
    for case in cases:
        print(f"{case['case']:<72} {case['median_ms']:>8.3f} ms {case['goal_ms']:>6.1f} ms")
        if "speedup" in case:
            print(
                f"    {case['speedup']:.0f}x faster than the {case['baseline']}: "
                f"{case['baseline_median_ms']:.2f} ms"
            )
        if "ratio_to_open3d" in case:
            print(
                f"    {case['ratio_to_open3d']:.2f}x the time of the {case['baseline']}: "
                f"{case['baseline_median_ms']:.3f} ms; {case['ratio_to_open3d_one_thread']:.2f}x "
                f"its time on one thread: {case['open3d_one_thread_median_ms']:.3f} ms"
            )
    print(f"written to {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
