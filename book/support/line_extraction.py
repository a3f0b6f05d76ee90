"""Chapter 9 (line extraction): the Hough space, the extractor's steps, its calibration, real
scans of the Intel log, speed, and the line matcher beside the others.

The chapter passes in its random streams; what is drawn, and in which order, is as it was when
the chapter did it itself.
"""

from __future__ import annotations

import math
import time
import timeit

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.metrics import PAIR_ERROR_LABELS, pair_error_summary
from ladar_core.evaluation.results import reproduction_row
from ladar_core.frames import compose, relative, wrap_angle
from ladar_core.prep.hough import hough_votes
from ladar_core.prep.lines import extract_lines, window_fidelity
from ladar_core.sim.free_space import free_poses
from ladar_core.sim.simulate import simulate_scan

__all__ = [
    "NOISE",
    "accuracy",
    "accuracy_table",
    "agreement",
    "calibration",
    "comparison_table",
    "corresponding",
    "fig_3_15",
    "fig_4_15",
    "glue_values",
    "hough_peaks",
    "nearest",
    "pick_wall_pair",
    "plot_fidelity",
    "plot_fig_3_15",
    "plot_fig_4_15",
    "plot_hough",
    "plot_lines",
    "random_pairs",
    "reproduction",
    "timing",
    "timing_table",
    "wall_lines",
    "window_share",
]

NOISE = 0.02
"""Range noise of the simulated LD-OEM 1000 (m, σ)."""
NOISE_FREE_POSES = ([3.5, 11.0, 0.3], [17.0, 4.0, -2.0], [10.0, 12.0, 1.0], [19.5, 13.0, 2.6])
"""Poses of the noise-free check, every wall of the ant room in view of one of them."""
THESIS_DTHETA_DEG, THESIS_DRHO_CM = 0.2, 1.0
"""Section 4.2.3: corresponding lines "within an angle of 0.2 degrees and distance of 1 cm"."""


def wall_lines(scene, pose) -> pd.DataFrame:
    """(rho, theta) of every wall's infinite line in the sensor frame of a scan taken at
    ``pose``: columns ``rho`` (m, >= 0) and ``theta`` (rad), indexed by the walls' names."""
    a, b = scene.segments[:, 0], scene.segments[:, 1]
    d = b - a
    normal = np.column_stack([-d[:, 1], d[:, 0]]) / np.hypot(d[:, 0], d[:, 1])[:, None]
    rho = np.einsum("ij,ij->i", normal, a - pose[:2])
    normal[rho < 0] *= -1
    theta = wrap_angle(np.arctan2(normal[:, 1], normal[:, 0]) - pose[2])
    return pd.DataFrame({"rho": np.abs(rho), "theta": theta}, index=list(scene.segment_names))


def nearest(lines, rho, theta):
    """For each extracted line, the index into (rho, theta) of the nearest line (by |Δρ| in m
    plus |Δθ| in rad) and the errors to it: ``(index, d_rho m, d_theta rad)``."""
    d_theta = wrap_angle(lines.theta[:, None] - np.asarray(theta)[None, :])
    d_rho = lines.rho[:, None] - np.asarray(rho)[None, :]
    j = np.argmin(np.abs(d_rho) + np.abs(d_theta), axis=1)
    k = np.arange(len(lines))
    return j, d_rho[k, j], d_theta[k, j]


def plot_lines(lines, ax, *, title="", numbers=True):
    """Scan points (grey dots), segments (solid, x at their ends) and the lines they were fused
    into (dashed, numbered), in the sensor frame: the style of the thesis's Fig 4.15."""
    ax.plot(*lines.points.T, ".", color="0.6", markersize=2.5, label="scan points")
    colours = plt.cm.tab10(np.arange(max(len(lines), 1)) % 10)
    for s in range(len(lines.segment_line)):
        k = lines.segment_line[s]
        if k < 0:
            continue
        ends = np.array([lines.segment_start[s], lines.segment_end[s]])
        ax.plot(*ends.T, "-", color=colours[k], linewidth=2.2)
        ax.plot(*ends.T, "x", color="k", markersize=6, markeredgewidth=1.2)
    for k in range(len(lines)):
        ends = np.array([lines.start[k], lines.end[k]])
        ax.plot(*ends.T, "--", color=colours[k], linewidth=1.0)
        if numbers:
            ax.annotate(
                str(k + 1),
                ends.mean(axis=0),
                xytext=(4, 4),
                textcoords="offset points",
                fontsize=9,
                color=colours[k],
                fontweight="bold",
            )
    ax.plot(0, 0, "k^", markersize=8, label="scanner")
    ax.set_aspect("equal")
    ax.set(xlabel="x of the sensor frame (m)", ylabel="y of the sensor frame (m)", title=title)
    return ax


# --- Hough space and the steps (Fig 3.14) ------------------------------------------------------


def hough_peaks(scan, lines) -> tuple[tuple, dict]:
    """The scan's Hough votes (0.5° × 5 cm cells out to 22 m) and, for every extracted line, the
    highest count in the 3 × 3 cells around it over the line's number of points.

    Returns
    -------
    votes : tuple
        ``(votes, theta_edges, rho_edges)`` of :func:`ladar_core.prep.hough.hough_votes`.
    record : dict
        ``points``, ``theta_bin_deg``, ``rho_bin_m``, ``lines``, ``peak_share_of_line_points``.
    """
    votes, theta_edges, rho_edges = hough_votes(
        scan.points(), theta_bins=720, rho_bin=0.05, max_rho=22.0
    )
    theta_centres = 0.5 * (theta_edges[:-1] + theta_edges[1:])
    rho_centres = 0.5 * (rho_edges[:-1] + rho_edges[1:])
    share = []
    for k in range(len(lines)):
        i = int(np.argmin(np.abs(wrap_angle(theta_centres - lines.theta[k]))))
        j = int(np.argmin(np.abs(rho_centres - lines.rho[k])))
        rows = np.arange(i - 1, i + 2) % votes.shape[0]
        share.append(votes[rows][:, max(j - 1, 0) : j + 2].max() / lines.n_points[k])
    record = {
        "points": scan.n_valid,
        "theta_bin_deg": 0.5,
        "rho_bin_m": 0.05,
        "lines": len(lines),
        "peak_share_of_line_points": share,
    }
    return (votes, theta_edges, rho_edges), record


def plot_hough(votes, lines):
    """The Hough space (log colour) with the extracted lines circled and numbered."""
    counts, theta_edges, rho_edges = votes
    fig, ax = plt.subplots(figsize=(9, 4.8))
    mesh = ax.pcolormesh(
        np.degrees(theta_edges), rho_edges, counts.T, cmap="magma", norm="log", shading="flat"
    )
    fig.colorbar(mesh, ax=ax, label="points voting for the (ρ, θ) cell")
    ax.plot(
        np.degrees(lines.theta),
        lines.rho,
        "o",
        markersize=11,
        markerfacecolor="none",
        markeredgecolor="tab:cyan",
        markeredgewidth=1.6,
        label="extracted lines",
    )
    for k in range(len(lines)):
        xy = (math.degrees(lines.theta[k]), lines.rho[k])
        ax.annotate(str(k + 1), xy, xytext=(7, 5), textcoords="offset points", color="tab:cyan")
    ax.set(xlabel="θ, direction of the line's normal (deg)")
    ax.set(ylabel="ρ, distance of the line from the scanner (m)")
    ax.set_title("Hough space of one simulated scan (720 points, 2 cm noise)")
    ax.legend(loc="upper right")
    return fig


def window_share(scan) -> dict:
    """How many 7-point windows of the scan pass the fidelity test: ``windows``,
    ``share_passing`` and the ``threshold`` (the 99 % quantile of chi-square(5))."""
    fidelity, _, threshold = window_fidelity(scan)
    return {
        "windows": int(fidelity.size),
        "share_passing": float(np.mean(fidelity <= threshold)),
        "threshold": threshold,
    }


def plot_fidelity(scan, lines):
    """The fidelity of every window along the scan, the threshold, and ticks marking the points
    of each extracted line."""
    fidelity, middle, threshold = window_fidelity(scan)
    beam = scan.angles[scan.valid][middle]
    fig, ax = plt.subplots(figsize=(10, 3.6))
    ax.semilogy(np.degrees(beam), fidelity, color="0.3", linewidth=0.8, label="window fidelity")
    ax.axhline(threshold, color="tab:red", linestyle="--", label="99 % quantile of χ²(5)")
    on_line = lines.point_line[middle]
    for k in range(len(lines)):
        mark = on_line == k
        ax.plot(np.degrees(beam[mark]), np.full(mark.sum(), 3e-3), "|", markersize=8)
    ax.set(xlabel="beam angle of the window's middle point (deg)", ylabel="χ² of the window's fit")
    ax.set_ylim(1e-3, 1e4)
    ax.set_title("Model fidelity of every 7-point window; ticks below: the points of each line")
    ax.legend(loc="upper right", ncols=2)
    return fig


# --- the lines of a simulated scan (Fig 3.15) and their calibration ----------------------------


def fig_3_15(lines, walls: pd.DataFrame) -> tuple[dict, pd.DataFrame]:
    """Every extracted line against its nearest wall: the chapter's ``results["fig3_15"]`` and a
    table of points, segments, length, (ρ, θ), their σ and errors."""
    j, e_rho, e_theta = nearest(lines, walls["rho"], walls["theta"])
    segments = np.bincount(lines.segment_line[lines.segment_line >= 0], minlength=len(lines))
    table = pd.DataFrame(
        {
            "wall": walls.index[j],
            "points": lines.n_points,
            "segments": segments,
            "length (m)": lines.length,
            "ρ (m)": lines.rho,
            "σ_ρ (mm)": 1e3 * lines.sigma_rho,
            "ρ error (mm)": 1e3 * e_rho,
            "θ (deg)": np.degrees(lines.theta),
            "σ_θ (deg)": np.degrees(lines.sigma_theta),
            "θ error (deg)": np.degrees(e_theta),
        },
        index=pd.RangeIndex(1, len(lines) + 1, name="line"),
    )
    record = {
        "lines": len(lines),
        "segments": len(lines.segment_line),
        "walls": list(walls.index[j]),
        "abs_error_over_sigma_rho": np.abs(e_rho) / lines.sigma_rho,
        "abs_error_over_sigma_theta": np.abs(e_theta) / lines.sigma_theta,
        "max_rho_error_mm": 1e3 * float(np.abs(e_rho).max()),
        "max_theta_error_deg": float(np.degrees(np.abs(e_theta)).max()),
    }
    return record, table


def plot_fig_3_15(lines):
    """Fig 3.15: the segments and lines of the simulated scan."""
    fig, ax = plt.subplots(figsize=(9, 7))
    plot_lines(lines, ax, title="Lines of a simulated LD-OEM scan of the ant room")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


def calibration(scene, sensor, pose, count: int, rng) -> tuple[dict, pd.DataFrame]:
    """Noise-free scans (no range resolution either) from :data:`NOISE_FREE_POSES` must give
    the walls exactly; ``count`` scans from ``pose`` with :data:`NOISE` must give errors that
    match the stated σ.

    Returns
    -------
    record : dict
        ``noise_free_max_rho_error_m``, ``noise_free_max_theta_error_rad``, ``draws``,
        ``lines``, ``within_2_sigma_rho``, ``within_2_sigma_theta``, ``z_std`` (the standard
        deviation of error over σ, ρ and θ).
    table : pandas.DataFrame
    """
    exact_sensor = sensor.replace(range_resolution=0.0)
    worst = []
    for p in NOISE_FREE_POSES:
        p = np.array(p)
        lines = extract_lines(simulate_scan(scene, exact_sensor, p, noise_sigma=0.0))
        truth = wall_lines(scene, p)
        _, er, et = nearest(lines, truth["rho"], truth["theta"])
        worst.append((np.abs(er).max(), np.abs(et).max()))
    worst = np.max(worst, axis=0)
    walls = wall_lines(scene, pose)
    z = []
    for _ in range(count):
        scan = simulate_scan(scene, exact_sensor, pose, noise_sigma=NOISE, rng=rng)
        lines = extract_lines(scan)
        _, er, et = nearest(lines, walls["rho"], walls["theta"])
        z.append(np.column_stack([er / lines.sigma_rho, et / lines.sigma_theta]))
    z = np.vstack(z)
    within = np.mean(np.abs(z) <= 2.0, axis=0)
    record = {
        "noise_free_max_rho_error_m": float(worst[0]),
        "noise_free_max_theta_error_rad": float(worst[1]),
        "draws": count,
        "lines": len(z),
        "within_2_sigma_rho": float(within[0]),
        "within_2_sigma_theta": float(within[1]),
        "z_std": z.std(axis=0),
    }
    table = pd.DataFrame(
        {
            "noise-free: largest error": [f"{worst[0]:.1e} m", f"{worst[1]:.1e} rad"],
            "2 cm noise: share within 2σ": [f"{within[0]:.1%}", f"{within[1]:.1%}"],
            "error / σ: standard deviation": [f"{z[:, 0].std():.2f}", f"{z[:, 1].std():.2f}"],
            "expected": ["95.4 %, 1.00", "95.4 %, 1.00"],
        },
        index=["ρ", "θ"],
    )
    return record, table


# --- real scans (Fig 4.15) ---------------------------------------------------------------------


def corresponding(lines_1, lines_2, motion, *, max_theta_deg=3.0, max_rho=0.1):
    """Pairs of lines of two scans after moving the second scan's lines by ``motion`` (its pose
    in the first scan's frame): lines that are each other's nearest in (rho, theta), within the
    gates. Returns indices into each, and |Δθ| (deg), |Δρ| (cm)."""
    theta = lines_2.theta + motion[2]
    rho = lines_2.rho + motion[0] * np.cos(theta) + motion[1] * np.sin(theta)
    j, d_rho, d_theta = nearest(lines_1, rho, theta)
    cost = np.abs(lines_1.rho[:, None] - rho[None, :]) + np.abs(
        wrap_angle(lines_1.theta[:, None] - theta[None, :])
    )
    mutual = np.argmin(cost, axis=0)[j] == np.arange(len(lines_1))
    ok = mutual & (np.abs(d_theta) <= math.radians(max_theta_deg)) & (np.abs(d_rho) <= max_rho)
    i = np.flatnonzero(ok)
    return i, j[ok], np.degrees(np.abs(d_theta[ok])), 100 * np.abs(d_rho[ok])


def _wall_pairs(scans, k, matcher) -> int:
    """Corresponding lines of at least 1 m in scans k and k + 1 (0 when the match fails or the
    robot moved less than 5 cm)."""
    la, lb = extract_lines(scans[k]), extract_lines(scans[k + 1])
    step = matcher.match(scans[k], scans[k + 1])
    if not step.usable or len(la) == 0 or len(lb) == 0 or math.hypot(*step.pose[:2]) < 0.05:
        return 0
    i, jj, _, _ = corresponding(la, lb, step.pose)
    return int(np.count_nonzero((la.length[i] >= 1.0) & (lb.length[jj] >= 1.0)))


def pick_wall_pair(scans, candidates, matcher) -> int:
    """Among the scans ``candidates`` (each with the scan after it), the first with the most
    corresponding lines of at least 1 m, the robot having moved at least 5 cm."""
    return int(candidates[np.argmax([_wall_pairs(scans, k, matcher) for k in candidates])])


def fig_4_15(scans, pick: int, matcher) -> tuple[dict, dict, pd.DataFrame]:
    """Scans ``pick`` and ``pick + 1``: their lines and the corresponding ones.

    Returns
    -------
    record : dict
        The chapter's ``results["fig4_15"]``.
    drawn : dict
        ``lines_a``, ``lines_b``, ``pick``, ``seconds`` apart, ``motion`` (the matcher's), for
        :func:`plot_fig_4_15` and the prose.
    table : pandas.DataFrame
        The corresponding lines.
    """
    lines_a, lines_b = extract_lines(scans[pick]), extract_lines(scans[pick + 1])
    step = matcher.match(scans[pick], scans[pick + 1])
    i, jj, dth, drh = corresponding(lines_a, lines_b, step.pose)
    record = {
        "scans": [pick, pick + 1],
        "lines": [len(lines_a), len(lines_b)],
        "corresponding": int(i.size),
        "d_theta_deg": dth,
        "d_rho_cm": drh,
        "motion_between_scans": step.pose,
    }
    drawn = {
        "lines_a": lines_a,
        "lines_b": lines_b,
        "pick": pick,
        "seconds": scans[pick + 1].time - scans[pick].time,
        "motion": step.pose,
    }
    table = pd.DataFrame(
        {
            "line in scan 1": i + 1,
            "line in scan 2": jj + 1,
            "length (m)": lines_a.length[i],
            "points": lines_a.n_points[i],
            "|Δθ| (deg)": dth,
            "|Δρ| (cm)": drh,
        }
    )
    return record, drawn, table


def plot_fig_4_15(drawn: dict):
    """Fig 4.15: the two consecutive scans side by side with their segments and lines."""
    lines_a, lines_b, pick = drawn["lines_a"], drawn["lines_b"], drawn["pick"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 6), sharex=True, sharey=True)
    plot_lines(lines_a, axes[0], title=f"(a) scan 1 (Intel log, scan {pick})")
    plot_lines(lines_b, axes[1], title=f"(b) scan 2 (scan {pick + 1})")
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ends = np.vstack([lines_a.start, lines_a.end, lines_b.start, lines_b.end, [[0.0, 0.0]]])
    axes[0].set_xlim(ends[:, 0].min() - 1.0, ends[:, 0].max() + 1.0)
    axes[0].set_ylim(ends[:, 1].min() - 1.0, ends[:, 1].max() + 1.0)
    fig.suptitle("Two consecutive real scans with their extracted lines")
    return fig


def _agreement_summary(frame: pd.DataFrame) -> dict:
    both = (frame["d_theta_deg"] <= THESIS_DTHETA_DEG) & (frame["d_rho_cm"] <= THESIS_DRHO_CM)
    return {
        "line_pairs": len(frame),
        "median_dtheta_deg": frame["d_theta_deg"].median(),
        "p90_dtheta_deg": frame["d_theta_deg"].quantile(0.9),
        "median_drho_cm": frame["d_rho_cm"].median(),
        "p90_drho_cm": frame["d_rho_cm"].quantile(0.9),
        "within_thesis": both.mean(),
    }


def agreement(scans, starts, matcher) -> tuple[dict, pd.DataFrame]:
    """Corresponding lines of scans k and k + 1 for every k of ``starts``, with the motion
    between them taken out by ``matcher`` (``compensated``) and not (``uncompensated``).

    Returns
    -------
    record : dict
        ``scan_pairs`` (pairs with a usable match and lines in both) and the summaries
        ``compensated_all``, ``compensated_long`` (lines of at least 1 m in both scans) and
        ``uncompensated_all``: line pairs, median and 90th percentile |Δθ| (deg) and |Δρ| (cm),
        the share within the thesis's 0.2° and 1 cm.
    table : pandas.DataFrame
    """
    rows = []
    for k in starts:
        la, lb = extract_lines(scans[k]), extract_lines(scans[k + 1])
        motion = matcher.match(scans[k], scans[k + 1])
        if not motion.usable or len(la) == 0 or len(lb) == 0:
            continue
        for label, m in (("compensated", motion.pose), ("uncompensated", np.zeros(3))):
            i, jj, dth, drh = corresponding(la, lb, m)
            long = (la.length[i] >= 1.0) & (lb.length[jj] >= 1.0)
            rows += [
                {"pair": k, "kind": label, "d_theta_deg": t, "d_rho_cm": r, "long": g}
                for t, r, g in zip(dth, drh, long, strict=True)
            ]
    frame = pd.DataFrame(rows)
    compensated = frame[frame.kind == "compensated"]
    record = {
        "scan_pairs": int(frame["pair"].nunique()),
        "compensated_all": _agreement_summary(compensated),
        "compensated_long": _agreement_summary(compensated[compensated.long]),
        "uncompensated_all": _agreement_summary(frame[frame.kind == "uncompensated"]),
    }
    labels = {
        "compensated_all": "compensated, all lines",
        "compensated_long": "compensated, lines ≥ 1 m",
        "uncompensated_all": "uncompensated, all lines",
    }
    table = pd.DataFrame({label: record[key] for key, label in labels.items()}).T.rename(
        columns={
            "line_pairs": "line pairs",
            "median_dtheta_deg": "median |Δθ| (deg)",
            "p90_dtheta_deg": "90th pct |Δθ| (deg)",
            "median_drho_cm": "median |Δρ| (cm)",
            "p90_drho_cm": "90th pct |Δρ| (cm)",
            "within_thesis": "within 0.2° and 1 cm",
        }
    )
    return record, table


# --- speed and accuracy ------------------------------------------------------------------------


def random_pairs(scene, sensor, count: int, rng) -> list:
    """``count`` pairs of scans: poses on the free floor (:func:`free_poses`), then motions of
    up to 20 cm in any direction (uniform over the disc) and up to 5° of turn, then the scans
    (2 cm noise), each pair's two in turn.

    Returns
    -------
    list of tuple
        ``(scan_1, scan_2, reference_from_current)``.
    """
    starts = free_poses(scene, count, rng)
    radius = 0.2 * np.sqrt(rng.uniform(size=count))
    direction = rng.uniform(-math.pi, math.pi, size=count)
    turn = np.radians(rng.uniform(-5, 5, count))
    moves = np.column_stack([radius * np.cos(direction), radius * np.sin(direction), turn])
    return [
        (
            simulate_scan(scene, sensor, start, noise_sigma=NOISE, rng=rng),
            simulate_scan(scene, sensor, compose(start, move), noise_sigma=NOISE, rng=rng),
            relative(start, compose(start, move)),
        )
        for start, move in zip(starts, moves, strict=True)
    ]


def _per_call_ms(fn, items, repeats: int) -> float:
    """Median over repeats of the CPU time per call, milliseconds (one call to warm up)."""
    fn(items[0])
    runs = timeit.repeat(
        lambda: [fn(item) for item in items], number=1, repeat=repeats, timer=time.process_time
    )
    return 1e3 * float(np.median(runs)) / len(items)


def timing(sim_scans, sim_pairs, intel_scans, intel_pairs, matcher, repeats: int) -> dict:
    """CPU milliseconds to extract the lines of a scan and for ``matcher`` to match a pair from
    scratch (its cache cleared), on simulated and on Intel scans: ``extract_sim_ms``,
    ``extract_intel_ms``, ``match_sim_ms``, ``match_intel_ms``."""

    def from_scratch(pair):
        matcher.clear_cache()
        return matcher.match(pair[0], pair[1])

    return {
        "extract_sim_ms": _per_call_ms(extract_lines, sim_scans, repeats),
        "extract_intel_ms": _per_call_ms(extract_lines, intel_scans, repeats),
        "match_sim_ms": _per_call_ms(from_scratch, sim_pairs, repeats),
        "match_intel_ms": _per_call_ms(from_scratch, intel_pairs, repeats),
    }


def timing_table(timing_ms: dict) -> pd.DataFrame:
    """The times beside the thesis's half second."""
    ours = [timing_ms[k] for k in ("extract_sim_ms", "extract_intel_ms")]
    ours += [timing_ms[k] for k in ("match_sim_ms", "match_intel_ms")]
    return pd.DataFrame(
        {
            "thesis (MATLAB, LD-OEM scans)": ["over 500 ms", "—", "—", "—"],
            "ours (ms)": ours,
            "ours: times faster than 500 ms": [500 / t for t in ours],
        },
        index=[
            "extract the lines of a 720-point scan (simulated)",
            "extract the lines of a 180-point scan (Intel)",
            "line matcher, one pair from scratch (simulated)",
            "line matcher, one pair from scratch (Intel)",
        ],
    )


def accuracy(matchers: dict, pairs: list) -> dict:
    """Every matcher over ``pairs``, each pair from scratch (cache cleared) and timed (CPU).

    Returns
    -------
    dict
        ``pairs`` and, per results key, the median, 95th percentile and largest translation
        error (cm), median and 95th percentile |heading error| (deg) of the usable matches,
        ``unusable``, ``ms_per_pair`` (median) and ``ratio_to_icp`` (over ``icp``'s).
    """
    record = {"pairs": len(pairs)}
    for key, matcher in matchers.items():
        seconds, results = [], []
        matcher.match(*pairs[-1][:2])  # warm up
        for a, b, _ in pairs:
            matcher.clear_cache()
            started = time.process_time()
            results.append(matcher.match(a, b))
            seconds.append(time.process_time() - started)
        truths = [t for _, _, t in pairs]
        poses = [r.pose if r.usable else t for r, t in zip(results, truths, strict=True)]
        record[key] = {
            **pair_error_summary(poses, truths, [r.usable for r in results]),
            "ms_per_pair": 1e3 * float(np.median(seconds)),
        }
    icp_ms = record["icp"]["ms_per_pair"]
    for key in matchers:
        record[key]["ratio_to_icp"] = record[key]["ms_per_pair"] / icp_ms
    return record


def accuracy_table(record: dict, labels: dict) -> pd.DataFrame:
    """:func:`accuracy`'s record as a table, rows named by ``labels`` (results key to name)."""
    table = pd.DataFrame({labels[k]: record[k] for k in labels}).T
    return table.rename(
        columns={**PAIR_ERROR_LABELS, "ms_per_pair": "ms per pair", "ratio_to_icp": "time / ICP"}
    )


# --- thesis vs ours ----------------------------------------------------------------------------


def comparison_table(results: dict) -> pd.DataFrame:
    """Thesis against ours, one row per quantity, from the chapter's results."""
    comp = results["agreement"]["compensated_all"]
    comp_long = results["agreement"]["compensated_long"]
    lines_acc = results["accuracy"]["lines"]
    fig = results["fig3_15"]
    timing_ms = results["timing_ms"]
    rows = [
        [
            "Fig 3.14: Hough space",
            "(ρ, θ) of eq 3.8, drawn",
            f"votes of a 720-point scan; each of its {fig['lines']} lines at a peak",
            "same representation; our lines are fitted, not voted",
        ],
        [
            "Fig 3.15: lines of one LD-OEM scan",
            "ANT Center scan, lines drawn",
            f"{fig['lines']} lines from {fig['segments']} segments on a simulated "
            f"scan, each on a wall, errors ≤ {fig['max_rho_error_mm']:.1f} mm, "
            f"{fig['max_theta_error_deg']:.2f}°",
            "simulated scan of our ANT-like layout",
        ],
        [
            "Fig 4.15: corresponding lines of two consecutive real scans",
            "within 0.2° and 1 cm",
            f"median {comp['median_dtheta_deg']:.2f}° and {comp['median_drho_cm']:.2f} cm "
            f"({comp['within_thesis']:.0%} of {comp['line_pairs']:.0f} line pairs within "
            f"both; {comp_long['within_thesis']:.0%} of lines ≥ 1 m)",
            "Intel log (SICK LMS, clutter) instead of the ANT Center; motion between the scans "
            "removed with the histogram matcher's estimate",
        ],
        [
            "sec 4.2.3: time per scan",
            "over 0.5 s (MATLAB)",
            f"{timing_ms['extract_sim_ms']:.2f} ms (720 points), "
            f"{timing_ms['extract_intel_ms']:.2f} ms (180 points)",
            "vectorized NumPy fits from cumulative sums; MATLAB fitted every window separately",
        ],
        [
            "sec 4.2.3: motion from paired lines",
            "proposed, not carried out",
            f"{lines_acc['translation_median_cm']:.2f} cm, {lines_acc['rotation_median_deg']:.3f}° "
            f"median error, {lines_acc['ms_per_pair']:.1f} ms per pair",
            "the thesis stopped before building it",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction(results: dict) -> list:
    """The chapter's rows of the reproduction summary, from its results."""
    comp = results["agreement"]["compensated_all"]
    fig = results["fig3_15"]
    extract_ms = results["timing_ms"]["extract_sim_ms"]
    return [
        reproduction_row(
            "Fig 3.14–3.15",
            "Hough (ρ, θ) space and the lines of one scan",
            "drawn for an LD-OEM scan of the ANT Center",
            f"drawn: {fig['lines']} lines from {fig['segments']} segments, each on a "
            f"wall within {fig['max_rho_error_mm']:.1f} mm and "
            f"{fig['max_theta_error_deg']:.2f}°",
            "stand-in",
            "a simulated scan of our ANT-like layout stands in for the LD-OEM scan of the ANT "
            "Center",
        ),
        reproduction_row(
            "sec 4.2.3, Fig 4.15",
            "agreement of corresponding lines in two consecutive real scans",
            "within 0.2° and 1 cm",
            f"median {comp['median_dtheta_deg']:.2f}° and {comp['median_drho_cm']:.2f} cm, "
            f"{comp['within_thesis']:.0%} of line pairs within both",
            "stand-in",
            "consecutive Intel log scans (SICK LMS, cluttered lab), their motion removed with "
            "the histogram matcher; short furniture lines make the tail",
        ),
        reproduction_row(
            "sec 4.2.3, Fig 4.15",
            "time to extract the lines of a scan",
            "over 0.5 s",
            f"{extract_ms:.2f} ms per 720-point scan",
            "differs",
            "vectorized fits from cumulative sums instead of a MATLAB fit per window",
        ),
    ]


def glue_values(results: dict) -> dict:
    """The run-derived numbers the chapter's prose cites, as plain Python numbers keyed
    ``ch09_...``."""
    hough, fig, cal = results["hough"], results["fig3_15"], results["calibration"]
    fig415, agree = results["fig4_15"], results["agreement"]
    comp, long, raw = (
        agree[k] for k in ("compensated_all", "compensated_long", "uncompensated_all")
    )
    acc, timing_ms = results["accuracy"], results["timing_ms"]
    motion = fig415["motion_between_scans"]
    values = {
        "hough_share_min": min(hough["peak_share_of_line_points"]),
        "hough_share_max": max(hough["peak_share_of_line_points"]),
        "windows": results["windows"]["windows"],
        "windows_passing": results["windows"]["share_passing"],
        "lines": fig["lines"],
        "segments": fig["segments"],
        "max_rho_error_mm": fig["max_rho_error_mm"],
        "max_theta_error_deg": fig["max_theta_error_deg"],
        "cal_draws": cal["draws"],
        "cal_lines": cal["lines"],
        "cal_within_rho": cal["within_2_sigma_rho"],
        "cal_within_theta": cal["within_2_sigma_theta"],
        "fig415_scan": fig415["scans"][0],
        "fig415_corresponding": fig415["corresponding"],
        "fig415_dx_cm": 100 * motion[0],
        "fig415_dy_cm": 100 * motion[1],
        "fig415_dpsi_deg": math.degrees(motion[2]),
        "scan_pairs": agree["scan_pairs"],
        "comp_median_dtheta_deg": comp["median_dtheta_deg"],
        "comp_median_drho_mm": 10 * comp["median_drho_cm"],
        "comp_within": comp["within_thesis"],
        "long_within": long["within_thesis"],
        "raw_median_dtheta_deg": raw["median_dtheta_deg"],
        "raw_within": raw["within_thesis"],
        "extract_sim_ms": timing_ms["extract_sim_ms"],
        "extract_intel_ms": timing_ms["extract_intel_ms"],
        "match_sim_ms": timing_ms["match_sim_ms"],
        "speedup_sim": 500 / timing_ms["extract_sim_ms"],
        "pairs": acc["pairs"],
        "lines_translation_median_mm": 10 * acc["lines"]["translation_median_cm"],
        "lines_rotation_median_deg": acc["lines"]["rotation_median_deg"],
        "histogram_translation_median_mm": 10 * acc["histogram"]["translation_median_cm"],
        "icp_translation_median_mm": 10 * acc["icp"]["translation_median_cm"],
        "thesis_over_lines_translation": acc["thesis_f15"]["translation_median_cm"]
        / acc["lines"]["translation_median_cm"],
        "thesis_over_lines_rotation": acc["thesis_f15"]["rotation_median_deg"]
        / acc["lines"]["rotation_median_deg"],
        "lines_over_icp_time": acc["lines"]["ratio_to_icp"],
    }
    return {
        f"ch09_{key}": int(v) if isinstance(v, (int, np.integer)) else float(v)
        for key, v in values.items()
    }
