"""Benchmarks: `make bench` runs this and writes build/bench.json.

Each case is timed as the median of repeated runs; every ratio is against a baseline timed in
the same run, since the machines are shared and noisy.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from ladar_core import __version__
from ladar_core.frames import relative, wrap_angle
from ladar_core.io import datasets, read_carmen
from ladar_core.matchers import make_matcher
from ladar_core.prep.lines import extract_lines
from ladar_core.sim.open3d_support import cast_rays_open3d, scene_to_open3d
from ladar_core.sim.raycast import cast_ray_reference, cast_rays
from ladar_core.sim.raycast3d import beam_directions, cast_rays_3d
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.scene3d import builtin_scene_3d
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import builtin_trajectory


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


MATCHER_CASES = {
    "thesis (filter 0)": ("thesis", {}),
    "thesis (filter 15)": ("thesis", {"filter_setting": 15}),
    "histogram (no refinement)": ("histogram", {"refine": False}),
    "histogram": ("histogram", {}),
    "icp point-to-plane": ("icp", {}),
    "icp point-to-point": ("icp-point", {}),
    "lines": ("lines", {}),
}


@functools.lru_cache(maxsize=2)
def _simulated_pairs(n_pairs: int):
    """Consecutive scans of a 10 Hz run of the ant-loop in the ANT-like room, 2 cm noise, each
    scan taken in an instant (a matcher benchmark, not one of in-scan motion)."""
    loop = builtin_trajectory("ant-loop")
    run = simulate_run(
        builtin_scene("ant"),
        loop,
        get_sensor("ld-oem-1000"),
        noise_sigma=0.02,
        rng=np.random.default_rng(2011),
        in_scan_motion=False,
    )
    truth = relative(run.truth.poses[:-1], run.truth.poses[1:])
    count = min(n_pairs, len(run.scans) - 1)
    return [(run.scans[k], run.scans[k + 1]) for k in range(count)], truth[:count]


@functools.lru_cache(maxsize=2)
def _intel_pairs(n_pairs: int):
    path = datasets.find("radish/intel.clf.bz2")
    if path is None:
        return []
    scans = read_carmen(path).scans
    start = 1000
    return [(scans[k], scans[k + 1]) for k in range(start, start + n_pairs)]


def _fresh(scan):
    """A new Scan with the same beams: what a scan computes of itself once (its valid mask, beam
    spacing) is then computed again, in the timing, by the matcher timed on it."""
    return dataclasses.replace(scan)


def _time_pairs(matcher, pairs):
    """Median seconds per pair, each matched from scratch (both scans prepared in the timing),
    and the results."""
    seconds, results = [], []
    for reference, current in pairs:
        reference, current = _fresh(reference), _fresh(current)
        matcher.clear_cache()
        start = time.perf_counter()
        results.append(matcher.match(reference, current))
        seconds.append(time.perf_counter() - start)
    return float(np.median(seconds)), results


def _time_sequence(matcher, pairs) -> float:
    """Median seconds per pair of consecutive pairs matched in order, as odometry does: each
    scan is prepared once, as the current scan, and reused as the next pair's reference."""
    matcher.clear_cache()
    fresh = {id(scan): _fresh(scan) for pair in pairs for scan in pair}
    seconds = []
    for reference, current in pairs:
        reference, current = fresh[id(reference)], fresh[id(current)]
        start = time.perf_counter()
        matcher.match(reference, current)
        seconds.append(time.perf_counter() - start)
    return float(np.median(seconds[1:]))


def _rounds(timings: list[list[float]]) -> list[float]:
    """Per matcher, the median over rounds of its per-round medians."""
    return [float(np.median(column)) for column in zip(*timings, strict=True)]


def bench_lines(quick: bool) -> dict:
    """Line extraction per scan: each scan timed once, cold, the median over the scans."""
    n_scans = 100 if quick else 500
    sim_pairs, _ = _simulated_pairs(n_scans)
    simulated = [reference for reference, _ in sim_pairs]
    intel = [reference for reference, _ in _intel_pairs(n_scans)]

    def per_scan(scans):
        seconds, counts = [], []
        extract_lines(scans[0])
        for scan in scans:
            start = time.perf_counter()
            lines = extract_lines(scan)
            seconds.append(time.perf_counter() - start)
            counts.append(len(lines))
        return 1e3 * float(np.median(seconds)), float(np.median(counts))

    sim_ms, sim_lines = per_scan(simulated)
    case = {
        "case": f"extract the lines of a 720-point scan ({len(simulated)} simulated, 2 cm)",
        "median_ms": sim_ms,
        "lines_per_scan_median": sim_lines,
        "goal_ms": 2.0,
    }
    if intel:
        case["intel_median_ms"], case["intel_lines_per_scan_median"] = per_scan(intel)
        case["intel_scans"] = len(intel)
    return case


def bench_matchers(quick: bool) -> dict:
    """Every matcher on the same pairs. The matchers take turns in rounds (each round times
    every matcher on all the pairs), and a matcher's time is the median over the rounds of its
    median per pair: a slow spell of a shared machine then spoils one round, not the ratio."""
    n_pairs, n_rounds = (100, 1) if quick else (500, 3)
    sim_pairs, truth = _simulated_pairs(n_pairs)
    intel = _intel_pairs(n_pairs)
    labels = list(MATCHER_CASES)
    matchers = [make_matcher(name, **settings) for name, settings in MATCHER_CASES.values()]
    sim_rounds, sequence_rounds, intel_rounds = [], [], []
    for _ in range(n_rounds):
        timed = [_time_pairs(matcher, sim_pairs) for matcher in matchers]
        sim_rounds.append([seconds for seconds, _ in timed])
        sim_results = [results for _, results in timed]
        sequence_rounds.append([_time_sequence(matcher, sim_pairs) for matcher in matchers])
        if intel:
            timed = [_time_pairs(matcher, intel) for matcher in matchers]
            intel_rounds.append([seconds for seconds, _ in timed])
            intel_results = [results for _, results in timed]
    sim_s, sequence_s = _rounds(sim_rounds), _rounds(sequence_rounds)
    if intel:
        intel_s = _rounds(intel_rounds)
    rows = {}
    for k, label in enumerate(labels):
        usable = np.array([r.usable for r in sim_results[k]])
        poses = np.array([r.pose for r in sim_results[k]])
        error = poses - truth
        translation = np.hypot(error[:, 0], error[:, 1])[usable]
        rotation = np.degrees(np.abs(wrap_angle(error[:, 2][usable])))
        row = {
            "sim_median_ms": 1e3 * sim_s[k],
            "sim_sequence_median_ms": 1e3 * sequence_s[k],
            "sim_unusable": int((~usable).sum()),
            "sim_translation_error_mm_median": 1e3 * float(np.median(translation)),
            "sim_translation_error_mm_p95": 1e3 * float(np.percentile(translation, 95)),
            "sim_rotation_error_deg_median": float(np.median(rotation)),
            "sim_rotation_error_deg_p95": float(np.percentile(rotation, 95)),
        }
        if intel:
            row["intel_median_ms"] = 1e3 * intel_s[k]
            row["intel_unusable"] = sum(not r.usable for r in intel_results[k])
        rows[label] = row
    icp = rows["icp point-to-plane"]
    for row in rows.values():
        row["sim_ratio_to_icp"] = row["sim_median_ms"] / icp["sim_median_ms"]
        if "intel_median_ms" in row:
            row["intel_ratio_to_icp"] = row["intel_median_ms"] / icp["intel_median_ms"]
    return {
        "case": f"match {len(sim_pairs)} simulated pairs (360 deg, 0.5 deg, 2 cm) and "
        f"{len(intel)} Intel pairs (180 deg, 1 deg), per pair from scratch (in seq: consecutive "
        f"pairs in order, each scan prepared once, as in odometry); median of {n_rounds} "
        "rounds",
        "pairs": {"simulated": len(sim_pairs), "intel": len(intel)},
        "rounds": n_rounds,
        "matchers": rows,
        "goals": {"thesis_ms": 0.5, "histogram_ms": 1.0, "speedup_over_icp": 3.0},
    }


def _print_matchers(case: dict) -> None:
    print(case["case"])
    print(
        f"  {'matcher':<26} {'sim ms':>7} {'x ICP':>6} {'in seq':>7} {'Intel ms':>9} {'x ICP':>6} "
        f"{'err mm':>7} {'p95 mm':>7} {'err deg':>8} {'p95 deg':>8} {'unusable':>8}"
    )
    for label, row in case["matchers"].items():
        print(
            f"  {label:<26} {row['sim_median_ms']:>7.3f} {row['sim_ratio_to_icp']:>6.2f} "
            f"{row['sim_sequence_median_ms']:>7.3f} "
            f"{row.get('intel_median_ms', float('nan')):>9.3f} "
            f"{row.get('intel_ratio_to_icp', float('nan')):>6.2f} "
            f"{row['sim_translation_error_mm_median']:>7.2f} "
            f"{row['sim_translation_error_mm_p95']:>7.2f} "
            f"{row['sim_rotation_error_deg_median']:>8.4f} "
            f"{row['sim_rotation_error_deg_p95']:>8.4f} {row['sim_unusable']:>8d}"
        )
    goals, rows = case["goals"], case["matchers"]
    thesis, improved = rows["thesis (filter 0)"], rows["histogram"]
    icp = rows["icp point-to-plane"]
    speedup = icp["sim_median_ms"] / improved["sim_median_ms"]
    as_accurate = (
        improved["sim_translation_error_mm_median"] <= icp["sim_translation_error_mm_median"]
        and improved["sim_rotation_error_deg_median"] <= icp["sim_rotation_error_deg_median"]
    )
    for text, met in (
        (
            f"thesis-exact {thesis['sim_median_ms']:.3f} ms <= {goals['thesis_ms']} ms",
            thesis["sim_median_ms"] <= goals["thesis_ms"],
        ),
        (
            f"improved {improved['sim_median_ms']:.3f} ms <= {goals['histogram_ms']} ms",
            improved["sim_median_ms"] <= goals["histogram_ms"],
        ),
        (
            f"improved {speedup:.2f}x faster than ICP point-to-plane (goal "
            f"{goals['speedup_over_icp']:g}x), {'as' if as_accurate else 'less'} accurate",
            speedup >= goals["speedup_over_icp"] and as_accurate,
        ),
    ):
        print(f"  goal {'met' if met else 'not met'}: {text}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", type=Path, default=Path("build/bench.json"))
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    cases = [
        bench_raycast(args.quick),
        bench_simulate_run(args.quick),
        bench_raycast_3d(args.quick),
        bench_lines(args.quick),
    ]
    matchers = bench_matchers(args.quick)
    report = {
        "ladar_core": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "cases": cases,
        "matchers": matchers,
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
        if "intel_median_ms" in case:
            print(
                f"    {case['intel_median_ms']:.3f} ms per Intel scan (180 points, median of "
                f"{case['intel_scans']}); lines per scan {case['lines_per_scan_median']:.0f} "
                f"simulated, {case['intel_lines_per_scan_median']:.0f} Intel (medians)"
            )
        if "ratio_to_open3d" in case:
            print(
                f"    {case['ratio_to_open3d']:.2f}x the time of the {case['baseline']}: "
                f"{case['baseline_median_ms']:.3f} ms; {case['ratio_to_open3d_one_thread']:.2f}x "
                f"its time on one thread: {case['open3d_one_thread_median_ms']:.3f} ms"
            )
    _print_matchers(matchers)
    print(f"written to {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
