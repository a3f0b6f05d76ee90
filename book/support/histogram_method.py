"""Chapter 3 (the histogram correlation method): its experiments, figures and tables.

Every function takes its random generator from the chapter (one stream per section), so the
chapter decides the seeds and this module draws in the order the chapter's results depend on.
"""

from __future__ import annotations

import math
import time
import timeit
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.metrics import PAIR_ERROR_LABELS, pair_error_summary
from ladar_core.evaluation.results import reproduction_row
from ladar_core.frames import compose, relative, rotation_2d, wrap_angle
from ladar_core.matchers import HistogramMatcher, ThesisHistogramMatcher
from ladar_core.matchers.correlation import circular_histogram
from ladar_core.matchers.thesis import segment_angles
from ladar_core.plotting import centred_correlation, plot_scan, plot_scene, plot_thesis_match
from ladar_core.prep.filters import moving_average
from ladar_core.sim.free_space import free_poses
from ladar_core.sim.scene import Scene2D
from ladar_core.sim.simulate import simulate_scan

__all__ = [
    "EXPLORER_DEFAULTS",
    "FILTER_SETTINGS",
    "KINDS",
    "LABELS",
    "NOISE",
    "REAL_NOISE",
    "Explorer",
    "Pair",
    "accuracy",
    "accuracy_table",
    "box_room",
    "comparison_table",
    "failure_kind",
    "filter_effect",
    "glue_values",
    "match_directly",
    "noise_draws",
    "pair_methods",
    "peak_counts",
    "pitfall_cases",
    "pitfalls",
    "plot_fig_3_9",
    "plot_filter_effect",
    "plot_pair",
    "plot_peak_example",
    "plot_pitfalls",
    "plot_rotation_peaks",
    "plot_segment_angles",
    "plot_steps_1_3",
    "plot_steps_6_9",
    "random_pairs",
    "reproduction",
    "segment_angle_scans",
    "segment_angle_spread",
    "the_pair",
    "time_matchers",
    "timing_table",
]

NOISE = 0.02
"""Range noise of the simulated LD-OEM 1000 (m, σ)."""
REAL_NOISE = 0.0091
"""The range noise the thesis measured on its real scanner (m, σ; chapter 1)."""
FILTER_SETTINGS = (0, 5, 10, 15, 20)
"""Moving-average lengths the thesis tried (0: no filter)."""
LABELS = {  # results keys and the names the tables show
    "thesis_f0": "thesis-exact, filter 0",
    "thesis_f15": "thesis-exact, filter 15",
    "improved_norefine": "improved, no refinement",
    "improved": "improved",
    "icp_plane": "ICP point-to-plane",
    "icp_point": "ICP point-to-point",
}
KINDS = {
    "right": "right",
    "rotation_90k": "rotation off by 90°·k",
    "translation_2m": "translation off by 2 m",
    "other": "other",
    "unusable": "unusable",
}
EXPLORER_DEFAULTS = {"dx_cm": 10.0, "dy_cm": 56.0, "dpsi_deg": -4.1, "filter_setting": 15}
"""The explorer's sliders at the chapter's pair motion (cm, cm, degrees, points)."""

FIG38_POSE = np.array([2.0, 11.0, 0.0])  # 2 m east of the west wall, looking east
FIG38_BEHIND = np.arange(357, 364)  # seven beams around 180 deg, on the west wall
FIG38_WALL = np.arange(340, 381)  # forty segments of the same wall
PAIR_POSE = np.array([3.5, 11.0, math.radians(20.0)])
PAIR_MOTION = np.array([0.10, 0.56, math.radians(-4.1)])  # reference_from_current, body frame


def _pose_errors(estimate, truth):
    """Errors (x cm, y cm, heading deg) of an estimated reference_from_current motion."""
    e = np.asarray(estimate, dtype=float) - truth
    return 100 * e[0], 100 * e[1], math.degrees(wrap_angle(e[2]))


# --- Fig 3.8 -----------------------------------------------------------------------------------


def segment_angle_scans(scene, sensor, rng):
    """A scan without noise and one with :data:`NOISE`, 2 m east of the west wall, looking east.

    Parameters
    ----------
    scene : Scene2D
        The ``ant`` room.
    sensor : Sensor
        The LD-OEM 1000.
    rng : numpy.random.Generator
        Draws the noise.

    Returns
    -------
    tuple of Scan
        ``(clean, noisy)``.
    """
    clean = simulate_scan(scene, sensor, FIG38_POSE, noise_sigma=0.0)
    noisy = simulate_scan(scene, sensor, FIG38_POSE, noise_sigma=NOISE, rng=rng)
    return clean, noisy


def segment_angle_spread(clean, noisy) -> dict:
    """How far the segment angles along forty beams of the west wall deviate from the wall's 270°.

    Returns
    -------
    dict
        ``noise_free_max_deg`` (largest deviation without noise, degrees), ``noisy_sigma_deg``
        (standard deviation with noise) and ``wall_distance_m``.
    """

    def deviation(scan):
        angles = segment_angles(scan.points(valid_only=False)[FIG38_WALL], closed=False)
        return np.degrees(np.angle(np.exp(1j * (angles - 1.5 * math.pi))))

    return {
        "noise_free_max_deg": float(np.abs(deviation(clean)).max()),
        "noisy_sigma_deg": float(np.std(deviation(noisy))),
        "wall_distance_m": 2.0,
    }


def plot_segment_angles(clean, noisy):
    """Fig 3.8: seven consecutive points on the wall behind the scanner, each segment's angle."""
    fig, ax = plt.subplots(figsize=(6, 5))
    for scan, colour, label, text_x in (
        (clean, "0.4", "no noise", -2.075),
        (noisy, "tab:blue", "2 cm noise", -1.955),
    ):
        pts = scan.points(valid_only=False)[FIG38_BEHIND]
        angles = np.degrees(segment_angles(pts, closed=False))
        ax.plot(pts[:, 0], pts[:, 1], "o-", color=colour, label=label, markersize=5)
        for a, b, angle in zip(pts[:-1], pts[1:], angles, strict=True):
            ax.annotate(f"{angle:.0f}°", (text_x, 0.5 * (a[1] + b[1])), fontsize=8, color=colour)
    ax.set_xlim(-2.08, -1.93)
    ax.set_aspect("equal")
    ax.set_xlabel("x of the body frame (m)")
    ax.set_ylabel("y of the body frame (m)")
    ax.legend(loc="upper center", ncols=2, bbox_to_anchor=(0.5, -0.12))
    ax.set_title("Segment angles between consecutive points\non a wall 2 m behind the scanner")
    return fig


# --- the pair of Fig 3.9 -----------------------------------------------------------------------


@dataclass(frozen=True)
class Pair:
    """Two scans of a known motion: poses in the map, the true ``reference_from_current``."""

    scene: Scene2D
    pose_ref: np.ndarray
    pose_cur: np.ndarray
    truth: np.ndarray
    scan_ref: object
    scan_cur: object


def the_pair(scene, sensor, rng) -> Pair:
    """The chapter's pair: the vehicle 20° off the walls in the north-west arm, then the motion
    the thesis found on its pair of Fig 3.9 (−4.1°, 10 cm forward, 56 cm left), 2 cm noise."""
    pose_cur = compose(PAIR_POSE, PAIR_MOTION)
    scan_ref = simulate_scan(scene, sensor, PAIR_POSE, noise_sigma=NOISE, rng=rng)
    scan_cur = simulate_scan(scene, sensor, pose_cur, noise_sigma=NOISE, rng=rng)
    return Pair(scene, PAIR_POSE, pose_cur, relative(PAIR_POSE, pose_cur), scan_ref, scan_cur)


def plot_pair(pair: Pair):
    """The two scans of the pair drawn in the room."""
    ax = plot_scene(pair.scene)
    plot_scan(pair.scan_ref, pair.pose_ref, ax, color="tab:blue", label="reference scan (1)")
    plot_scan(pair.scan_cur, pair.pose_cur, ax, color="tab:orange", label="current scan (2)")
    ax.plot(*pair.pose_ref[:2], "k^", label="vehicle at scan 1")
    ax.set_xlim(-1, 22)
    ax.set_ylim(-1, 16)
    ax.legend(loc="upper left", bbox_to_anchor=(0.45, 0.88), fontsize=8, markerscale=3)
    ax.set_title("The pair in the ant room: turn −4.1°, move (10, 56) cm, 2 cm noise")
    return ax.figure


def plot_steps_1_3(result):
    """Steps 1–3 of a thesis-exact match: angle histograms, their correlation, the fold by 90°."""
    d = result.diagnostics
    angle_bin = math.degrees(d.angle_bin)
    h1, h2 = d.angle_histograms
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), width_ratios=[1.3, 1, 1])
    bins_deg = (np.arange(h1.size) + 0.5) * angle_bin
    axes[0].plot(bins_deg, h1, color="tab:blue", linewidth=0.7, label="scan 1")
    axes[0].plot(bins_deg, -h2, color="tab:orange", linewidth=0.7, label="scan 2 (drawn downwards)")
    axes[0].set(xlabel="segment angle (deg)", ylabel="points per 0.1° bin")
    axes[0].set_title("step 1: angle histograms (filter 15)")
    axes[0].legend(loc="lower right", fontsize=8)
    shift, curve = centred_correlation(d.rotation_correlation, angle_bin)
    axes[1].plot(shift, curve, color="k", linewidth=0.8)
    theta = math.degrees(result.pose[2])
    axes[1].axvline(theta, color="tab:red", linestyle="--", label="θ found")
    axes[1].set(xlim=(-180, 180), xlabel="rotation of scan 2 (deg)")
    axes[1].set(ylabel="correlation (points²)", title=f"step 2: θ = {theta:.1f}°")
    axes[1].legend(loc="upper right", fontsize=8)
    folded = d.folded_histogram
    axes[2].plot((np.arange(folded.size) + 0.5) * angle_bin, folded, color="tab:blue", lw=0.8)
    axes[2].axvline(math.degrees(d.alpha) % 90, color="tab:red", linestyle="--", label="α")
    axes[2].set(xlabel="segment angle modulo 90° (deg)", ylabel="points per 0.1° bin")
    axes[2].set_title(f"step 3: α = {math.degrees(d.alpha):.2f}°")
    axes[2].legend(loc="upper right", fontsize=8)
    fig.suptitle("Steps 1–3 on the pair: angle histograms, their correlation, the main direction")
    return fig


def plot_fig_3_9(pair: Pair, result):
    """Fig 3.9: the scans of the pair as the thesis-exact matcher turns and shifts them."""
    d = result.diagnostics
    q1, q2 = d.aligned_points
    raw1, raw2 = pair.scan_ref.points(), pair.scan_cur.points()
    panels = [
        ("the two scans, each in its own body frame", raw1, raw2),
        ("scan 2 rotated by θ onto scan 1", raw1, raw2 @ rotation_2d(result.pose[2]).T),
        ("both rotated by −α onto the axes (filtered points)", q1, q2),
        ("scan 2 shifted by the correlated (Δx, Δy)", q1, q2 + d.aligned_translation),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True, sharey=True)
    for ax, (title, a, b) in zip(axes.flat, panels, strict=True):
        ax.plot(a[:, 0], a[:, 1], ".", color="tab:blue", markersize=2, label="scan 1")
        ax.plot(b[:, 0], b[:, 1], ".", color="tab:orange", markersize=2, label="scan 2")
        ax.plot(0, 0, "k^")
        ax.set_aspect("equal")
        ax.set_title(title)
    for ax in axes[1]:
        ax.set_xlabel("x (m)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (m)")
    axes[0, 0].legend(loc="upper right", markerscale=4)
    fig.suptitle("Matching the pair, thesis-exact with filter 15")
    fig.tight_layout()
    return fig


def plot_steps_6_9(pair: Pair, result):
    """Steps 6–9: the x and y histograms modulo the 4 m window and their correlations."""
    d = result.diagnostics
    t_aligned = d.aligned_translation
    truth_aligned = rotation_2d(-d.alpha) @ pair.truth[:2]
    fig, axes = plt.subplots(2, 2, figsize=(12, 6.5))
    for row, (label, true_shift) in enumerate(zip("xy", truth_aligned, strict=True)):
        hr, hc = getattr(d, f"{label}_histograms")
        positions = np.arange(hr.size)  # 1 cm bins over the 4 m window
        ax = axes[row, 0]
        ax.plot(positions, hr, color="tab:blue", linewidth=0.7, label="scan 1")
        ax.plot(positions, -hc, color="tab:orange", linewidth=0.7, label="scan 2 (downwards)")
        ax.set(xlabel=f"{label} of the aligned frame modulo 4 m (cm)", ylabel="points per 1 cm bin")
        ax.set_title(f"step {6 + 2 * row}: {label} histograms")
        ax.legend(loc="lower right", fontsize=8)
        ax = axes[row, 1]
        shift, curve = centred_correlation(getattr(d, f"{label}_correlation"), 1.0)
        ax.plot(shift, curve, color="k", linewidth=0.8)
        ax.axvline(100 * t_aligned[row], color="tab:red", linestyle="--", label="found")
        ax.axvline(100 * true_shift, color="tab:green", linestyle=":", label="truth")
        ax.set(xlabel=f"shift along {label} (cm)", ylabel="correlation (points²)")
        ax.set_title(f"step {7 + 2 * row}: Δ{label} = {100 * t_aligned[row]:.0f} cm")
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle("Steps 6–9: distance histograms modulo the 4 m window and their correlations")
    fig.tight_layout()
    return fig


def pair_methods(pair: Pair, matchers: dict) -> tuple[dict, dict, pd.DataFrame]:
    """Every matcher on the pair.

    Parameters
    ----------
    pair : Pair
    matchers : dict
        Results key to matcher; ``"thesis_f15"`` among them (its diagnostics give α).

    Returns
    -------
    matches : dict
        Results key to the match result.
    record : dict
        The chapter's ``results["pair"]``: the truth, α and the aligned translation of the
        thesis-exact match, and each matcher's pose and errors (cm, degrees).
    table : pandas.DataFrame
        One row for the truth and one per matcher.
    """
    matches = {key: m.match(pair.scan_ref, pair.scan_cur) for key, m in matchers.items()}
    d = matches["thesis_f15"].diagnostics
    record = {
        "truth": pair.truth,
        "thesis_f15_alpha_deg": math.degrees(d.alpha),
        "thesis_f15_aligned_translation_cm": 100 * d.aligned_translation,
        "truth_aligned_cm": 100 * (rotation_2d(-d.alpha) @ pair.truth[:2]),
        "methods": {},
    }
    truth = pair.truth
    rows = [["truth", 100 * truth[0], 100 * truth[1], math.degrees(truth[2]), 0.0, 0.0, 0.0, True]]
    for key, r in matches.items():
        ex, ey, epsi = _pose_errors(r.pose, truth)
        x, y, psi = r.pose
        rows.append([LABELS[key], 100 * x, 100 * y, math.degrees(psi), ex, ey, epsi, r.usable])
        record["methods"][key] = {
            "pose": r.pose,
            "usable": r.usable,
            "error_x_cm": ex,
            "error_y_cm": ey,
            "error_translation_cm": math.hypot(ex, ey),
            "error_heading_deg": epsi,
        }
    columns = ["", "x (cm)", "y (cm)", "ψ (deg)", "x error (cm)", "y error (cm)", "ψ error (deg)"]
    table = pd.DataFrame(rows, columns=[*columns, "usable"]).set_index("")
    return matches, record, table


def plot_rotation_peaks(matches: dict, truth):
    """The rotation correlation near its peak: thesis-exact without and with the filter, and the
    improved matcher's."""
    fig, ax = plt.subplots(figsize=(8, 4))
    angle_bin = math.degrees(matches["thesis_f15"].diagnostics.angle_bin)
    for key, colour in {
        "thesis_f0": "0.5",
        "thesis_f15": "tab:blue",
        "improved": "tab:green",
    }.items():
        shift, curve = centred_correlation(matches[key].diagnostics.rotation_correlation, angle_bin)
        ax.plot(shift, curve / curve.max(), color=colour, linewidth=0.9, label=LABELS[key])
    ax.axvline(math.degrees(truth[2]), color="tab:red", linestyle=":", label="truth −4.1°")
    ax.set(xlim=(-14, 6), xlabel="rotation of scan 2 (deg)", ylabel="correlation / its maximum")
    ax.set_title("The rotation correlation near its peak, without and with the filter")
    ax.legend(loc="lower left", fontsize=8)
    return fig


def noise_draws(pair: Pair, sensor, improved, count: int, rng) -> tuple[dict, pd.DataFrame]:
    """The pair repeated with ``count`` fresh draws of noise, matched thesis-exact at every
    filter setting of :data:`FILTER_SETTINGS` and by ``improved``.

    Returns
    -------
    record : dict
        ``draws`` and, per matcher, ``unusable``, ``rotation_off_over_1_bin`` (|ψ error| above
        0.15°), ``rotation_median_deg``, ``translation_median_cm``, ``translation_p95_cm``.
    table : pandas.DataFrame
        The same, one row per matcher.
    """
    matchers = {f"thesis_f{f}": ThesisHistogramMatcher(filter_setting=f) for f in FILTER_SETTINGS}
    matchers["improved"] = improved
    draws = [
        (
            simulate_scan(pair.scene, sensor, pair.pose_ref, noise_sigma=NOISE, rng=rng),
            simulate_scan(pair.scene, sensor, pair.pose_cur, noise_sigma=NOISE, rng=rng),
        )
        for _ in range(count)
    ]
    record = {"draws": count}
    for key, m in matchers.items():
        outcomes = [m.match(a, b) for a, b in draws]
        errs = np.array([_pose_errors(r.pose, pair.truth) for r in outcomes if r.usable])
        trans = np.hypot(errs[:, 0], errs[:, 1])
        record[key] = {
            "unusable": sum(not r.usable for r in outcomes),
            "rotation_off_over_1_bin": int(np.sum(np.abs(errs[:, 2]) > 0.15)),
            "rotation_median_deg": np.median(np.abs(errs[:, 2])),
            "translation_median_cm": np.median(trans),
            "translation_p95_cm": np.percentile(trans, 95),
        }
    table = pd.DataFrame({k: v for k, v in record.items() if k != "draws"}).T
    table.index = [
        LABELS.get(k, k.replace("thesis_f", "thesis-exact, filter ")) for k in table.index
    ]
    table.columns = [
        "unusable",
        "rotation off by > 1 bin",
        "median |ψ error| (deg)",
        "median translation error (cm)",
        "95th pct translation error (cm)",
    ]
    return record, table.astype({"unusable": int, "rotation off by > 1 bin": int})


# --- the smoothing filter (Fig 3.12–3.13) ------------------------------------------------------


@dataclass(frozen=True)
class FilterEffect:
    """Points of the two filter scenes, measured and filtered (15 points), in the map frame
    (corner) or the body frame (wall), and what the chapter records of them."""

    wall_raw: np.ndarray
    wall_filtered: np.ndarray
    near: np.ndarray
    scene_pole: Scene2D
    corner_raw: np.ndarray
    corner_filtered: np.ndarray
    record: dict


def filter_effect(scene, sensor, rng) -> FilterEffect:
    """A scan 0.6 m from the west wall and one near a corner with a pole (8 cm radius) at
    (1, 0.8) m, measured and filtered over 15 points.

    The record: ``near_wall_rms_cm`` (RMS distance to the wall of the points within 0.4 m of the
    foot of the perpendicular), ``corner_pole_max_offset_cm`` (farthest point from any surface
    around the corner) and ``corner_pole_points_over_10cm``, each ``measured`` and ``filtered``.
    """
    pose_wall = np.array([0.6, 5.0, math.radians(90.0)])  # west wall 0.6 m to the left (body +y)
    wall_raw = simulate_scan(scene, sensor, pose_wall, noise_sigma=NOISE, rng=rng).points()
    wall_filtered = moving_average(wall_raw, 15, closed=True)
    near = (np.abs(wall_raw[:, 0]) < 0.4) & (wall_raw[:, 1] > 0)
    scene_pole = Scene2D(
        segments=scene.segments, circles=[[1.0, 0.8, 0.08]], name="ant with a pole"
    )
    pose_corner = np.array([3.0, 3.0, 0.0])
    corner_scan = simulate_scan(scene_pole, sensor, pose_corner, noise_sigma=NOISE, rng=rng)
    corner_raw = corner_scan.points() + pose_corner[:2]  # heading 0: body axes are the map's
    corner_filtered = moving_average(corner_scan.points(), 15, closed=True) + pose_corner[:2]
    wall_rms = {
        name: 100 * float(np.sqrt(np.mean((pts[near, 1] - 0.6) ** 2)))
        for name, pts in (("measured", wall_raw), ("filtered", wall_filtered))
    }
    zoom = (corner_raw[:, 0] < 2.6) & (corner_raw[:, 1] < 2.2)  # the corner drawn
    off = {
        name: 100 * scene_pole.distance_to_walls(pts[zoom])
        for name, pts in (("measured", corner_raw), ("filtered", corner_filtered))
    }
    record = {
        "near_wall_rms_cm": wall_rms,
        "corner_pole_max_offset_cm": {k: float(v.max()) for k, v in off.items()},
        "corner_pole_points_over_10cm": {k: int(np.sum(v > 10)) for k, v in off.items()},
    }
    return FilterEffect(
        wall_raw, wall_filtered, near, scene_pole, corner_raw, corner_filtered, record
    )


def plot_filter_effect(effect: FilterEffect):
    """Fig 3.12 and 3.13: the wall measured and filtered, and the pole near a corner."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), width_ratios=[1, 1, 1.1])
    for ax, pts, title in (
        (axes[0], effect.wall_raw[effect.near], "(Fig 3.12) measured, 0.6 m from a wall"),
        (axes[1], effect.wall_filtered[effect.near], "(Fig 3.13a) filtered (15 points)"),
    ):
        ax.axhline(0.6, color="k", linewidth=1.0, label="the wall")
        ax.plot(pts[:, 0], pts[:, 1], ".-", color="tab:blue", markersize=3, linewidth=0.4)
        ax.set(ylim=(0.5, 0.7), xlabel="x of the body frame (m)", ylabel="y of the body frame (m)")
        ax.set_title(title)
    axes[0].legend(loc="lower right")
    ax = axes[2]
    plot_scene(effect.scene_pole, ax)
    ax.plot(*effect.corner_raw.T, ".", color="tab:gray", markersize=3, label="measured")
    ax.plot(*effect.corner_filtered.T, ".", color="tab:red", markersize=3, label="filtered (15)")
    ax.set(xlim=(-0.3, 2.6), ylim=(-0.3, 2.2))
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("(Fig 3.13b) a pole standing near a corner")
    return fig


def _top_bin(scan, setting: int) -> float:
    pts = moving_average(scan.points(), setting, closed=True)
    return circular_histogram(segment_angles(pts, closed=True), 2 * math.pi, 3600).max()


def peak_counts(scene, sensor, poses, rng) -> tuple[dict, pd.DataFrame]:
    """The highest 0.1° angle-histogram bin of scans at ``poses``, at :data:`NOISE` and
    :data:`REAL_NOISE`, for every filter setting.

    Returns
    -------
    record : dict
        ``noise_2cm`` and ``noise_0.91cm``, each filter setting (str) to ``mean, min, max``;
        ``positions``; ``thesis``, the thesis's counts.
    table : pandas.DataFrame
        One row per filter setting, the thesis's counts beside.
    """
    record, rows = {}, []
    for sigma in (NOISE, REAL_NOISE):
        scans = [simulate_scan(scene, sensor, p, noise_sigma=sigma, rng=rng) for p in poses]
        key = "noise_2cm" if sigma == NOISE else "noise_0.91cm"
        for setting in FILTER_SETTINGS:
            tops = [_top_bin(s, setting) for s in scans]
            row = {"mean": np.mean(tops), "min": np.min(tops), "max": np.max(tops)}
            rows.append({"noise (cm)": 100 * sigma, "filter": setting, **row})
            record.setdefault(key, {})[str(setting)] = row
    record["positions"] = len(poses)
    record["thesis"] = {"0": 3, "15": [15, 20]}
    table = pd.DataFrame(rows).pivot(index="filter", columns="noise (cm)")
    table.columns = [f"{stat}, σ = {sigma:g} cm" for stat, sigma in table.columns]
    table["thesis"] = ["3 (also '3 or 4')", "", "", "15–20", ""]
    return record, table


def plot_peak_example(scan):
    """The angle histogram of one scan, without the filter and with 15 points."""
    fig, ax = plt.subplots(figsize=(9, 3.5))
    bins_deg = (np.arange(3600) + 0.5) * 0.1
    for setting, colour in ((0, "tab:gray"), (15, "tab:blue")):
        pts = moving_average(scan.points(), setting, closed=True)
        hist = circular_histogram(segment_angles(pts, closed=True), 2 * math.pi, 3600)
        label = f"filter {setting}: max {hist.max():.0f}"
        ax.plot(bins_deg, hist, color=colour, linewidth=0.7, label=label)
    ax.set(xlabel="segment angle (deg)", ylabel="points per 0.1° bin")
    ax.set_title("Angle histogram of one scan (720 points, 3600 bins), 2 cm noise")
    ax.legend(loc="upper right")
    return fig


# --- the pitfalls ------------------------------------------------------------------------------


def box_room(width: float, depth: float, name: str) -> Scene2D:
    """A rectangular room of four walls, its corner at the origin (m)."""
    c = [[0.0, 0.0], [width, 0.0], [width, depth], [0.0, depth]]
    return Scene2D(segments=[[c[i], c[(i + 1) % 4]] for i in range(4)], name=name)


def pitfall_cases() -> dict:
    """The two rooms where the method fails by construction: key to (label, room, start pose,
    motion as (m, m, rad))."""
    return {
        "square": (
            "square room 6 m × 6 m",
            box_room(6, 6, "square"),
            [2.8, 3.1, 0.3],
            [0.1, 0.05, 2],
        ),
        "narrow": ("room 9 m × 2 m", box_room(9, 2, "narrow"), [3.0, 1.0, 0.0], [0.1, 0.05, 1]),
    }


def failure_kind(r, move) -> str:
    """Classify a match against the true motion: a key of :data:`KINDS`.

    ``rotation_90k`` when the heading is off by more than 1° and within 1° of a multiple of 90°;
    ``right`` when both translation errors are under 5 cm; ``translation_2m`` when the larger
    one is between 1.8 and 2.2 m; otherwise ``other`` (``unusable`` for a declined match).
    """
    if not r.usable:
        return "unusable"
    ex, ey, epsi = _pose_errors(r.pose, move)
    if abs(epsi) > 1.0:
        quarter = round(epsi / 90.0)
        return "rotation_90k" if quarter and abs(epsi - 90 * quarter) < 1.0 else "other"
    if max(abs(ex), abs(ey)) < 5:
        return "right"
    return "translation_2m" if 180 < max(abs(ex), abs(ey)) < 220 else "other"


def pitfalls(sensor, matchers: dict, count: int, rng) -> tuple[dict, dict, pd.DataFrame]:
    """Each case of :func:`pitfall_cases` matched ``count`` times with fresh noise.

    Returns
    -------
    record : dict
        ``draws``; per case and matcher, the count of each kind of :data:`KINDS`.
    examples : dict
        (case, matcher, kind) to the first match of that kind.
    table : pandas.DataFrame
    """
    record, examples, rows = {"draws": count}, {}, []
    for case, (case_label, scene, start, move) in pitfall_cases().items():
        start = np.array(start)
        move = np.array([move[0], move[1], math.radians(move[2])])
        end = compose(start, move)
        pairs = [
            (
                simulate_scan(scene, sensor, start, noise_sigma=NOISE, rng=rng),
                simulate_scan(scene, sensor, end, noise_sigma=NOISE, rng=rng),
            )
            for _ in range(count)
        ]
        for key, m in matchers.items():
            counts = dict.fromkeys(KINDS, 0)
            for a, b in pairs:
                r = m.match(a, b)
                kind = failure_kind(r, move)
                counts[kind] += 1
                examples.setdefault((case, key, kind), r)
            record.setdefault(case, {})[key] = counts
            rows.append({"case": case_label, "matcher": LABELS[key], **counts})
    table = pd.DataFrame(rows).set_index(["case", "matcher"]).rename(columns=KINDS)
    return record, examples, table


def plot_pitfalls(examples: dict):
    """The rival peaks: the square room's rotation correlation, the narrow room's translation."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    example = examples.get(("square", "thesis_f15", "rotation_90k"))
    ax = axes[0]
    if example is not None:
        d = example.diagnostics
        shift, curve = centred_correlation(d.rotation_correlation, math.degrees(d.angle_bin))
        ax.plot(shift, curve, color="k", linewidth=0.8, label="thesis-exact correlation")
        ax.axvline(math.degrees(example.pose[2]), color="tab:red", ls="--", label="its pick")
    ax.axvspan(-30, 30, color="tab:green", alpha=0.15, label="improved: ±30° window")
    ax.set(xlim=(-180, 180), xlabel="rotation of scan 2 (deg)", ylabel="correlation (points²)")
    ax.set_title("square room: four near-equal rotation peaks")
    ax.legend(loc="upper right", fontsize=8)
    example = examples.get(("narrow", "thesis_f15", "translation_2m"))
    ax = axes[1]
    if example is not None:
        t = example.diagnostics.aligned_translation
        axis = int(np.argmax(np.abs(t)))
        label = "xy"[axis]
        shift, curve = centred_correlation(
            getattr(example.diagnostics, f"{label}_correlation"), 1.0
        )
        periodic = np.concatenate([shift - 400, shift, shift + 400])  # repeats every 4 m
        ax.plot(periodic, np.tile(curve, 3), color="k", lw=0.8, label=f"thesis-exact {label} corr.")
        ax.axvline(100 * t[axis], color="tab:red", linestyle="--", label="its pick", zorder=0)
        ax.set_xlim(-260, 140)
    ax.axvspan(-100, 100, color="tab:green", alpha=0.15, label="improved: ±1 m window")
    ax.set(xlabel="shift across the room (cm; the curve repeats every 400 cm)")
    ax.set(ylabel="correlation (points²)", title="2 m wide room: two equal peaks, 2 m apart")
    ax.legend(loc="upper right", fontsize=8)
    fig.suptitle("Where the thesis-exact matcher goes wrong, and the improved matcher's windows")
    return fig


# --- accuracy and speed ------------------------------------------------------------------------


def random_pairs(scene, sensor, count: int, rng) -> list:
    """``count`` pairs of scans: a pose drawn on the free floor (:func:`free_poses`), a motion of
    up to 20 cm (uniform over the disc) and 5° drawn for each pair in turn, 2 cm noise.

    Returns
    -------
    list of tuple
        ``(scan_1, scan_2, reference_from_current)``.
    """
    pairs = []
    for start in free_poses(scene, count, rng):
        radius, direction = 0.2 * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
        turn = math.radians(rng.uniform(-5, 5))
        end = compose(start, [radius * math.cos(direction), radius * math.sin(direction), turn])
        pairs.append(
            (
                simulate_scan(scene, sensor, start, noise_sigma=NOISE, rng=rng),
                simulate_scan(scene, sensor, end, noise_sigma=NOISE, rng=rng),
                relative(start, end),
            )
        )
    return pairs


def accuracy(matchers: dict, pairs: list) -> dict:
    """Errors of every matcher over ``pairs`` (:func:`~ladar_core.evaluation.metrics.pair_error_summary`
    per results key); ``pairs``, their number."""
    record = {"pairs": len(pairs)}
    truths = [t for _, _, t in pairs]
    for key, m in matchers.items():
        results = [m.match(a, b) for a, b, _ in pairs]
        poses = [r.pose if r.usable else t for r, t in zip(results, truths, strict=True)]
        record[key] = pair_error_summary(poses, truths, [r.usable for r in results])
    return record


def accuracy_table(record: dict) -> pd.DataFrame:
    """:func:`accuracy`'s record as a table, one row per matcher."""
    table = pd.DataFrame({LABELS[k]: v for k, v in record.items() if k != "pairs"}).T
    return table.rename(columns=PAIR_ERROR_LABELS)


def time_matchers(matchers: dict, pairs: list, repeats: int) -> tuple[dict, dict]:
    """Milliseconds per pair of every matcher, from scratch: the median over ``repeats`` of the
    wall time over all but the last pair (the last one warms up FFT plans and Open3D).

    Returns
    -------
    timing_ms : dict
    ratio_to_icp : dict
        Each time over ``icp_plane``'s.
    """
    timing = {}
    for key, m in matchers.items():
        m.match(*pairs[-1])  # warm up on a pair not timed
        runs = timeit.repeat(
            lambda m=m: [m.match(a, b) for a, b in pairs[:-1]],
            number=1,
            repeat=repeats,
            timer=time.perf_counter,
        )
        timing[key] = 1000 * float(np.median(runs)) / (len(pairs) - 1)
    return timing, {k: v / timing["icp_plane"] for k, v in timing.items()}


def timing_table(timing_ms: dict, ratio: dict) -> pd.DataFrame:
    """Milliseconds per pair, the ratio to ICP, pairs per second and the share of a 10 Hz
    update."""
    return pd.DataFrame(
        {
            "ms per pair": timing_ms,
            "ratio to ICP point-to-plane": ratio,
            "pairs per second": {k: 1000 / v for k, v in timing_ms.items()},
            "share of a 10 Hz update (100 ms)": {k: v / 100 for k, v in timing_ms.items()},
        }
    ).rename(index=LABELS)


# --- the explorer ------------------------------------------------------------------------------


class Explorer:
    """The real-time display of section 4.2.2 for the chapter's pair.

    Scan 2 is simulated at a motion from the pair's first pose (always with the same draw of
    noise from ``noise``, so that only the motion changes), matched thesis-exact at a filter
    setting and by ``improved``, and drawn in the room beside every histogram and correlation.

    Parameters
    ----------
    pair : Pair
        Its scene, first pose and first scan.
    sensor : Sensor
    improved : Matcher
        The improved matcher (its correlations are drawn over the thesis-exact ones).
    noise : numpy.random.SeedSequence
        The one noise draw for every motion.
    """

    def __init__(self, pair: Pair, sensor, improved, noise):
        self.pair, self.sensor, self.improved, self.noise = pair, sensor, improved, noise

    def __call__(self, dx_cm=10.0, dy_cm=56.0, dpsi_deg=-4.1, filter_setting=15, draw=True):
        """Match scan 2 after the motion (cm along the first scan's body axes, degrees).

        Returns
        -------
        dict
            ``truth`` (the ``reference_from_current`` motion), ``thesis`` and ``improved`` (the
            estimates, m, m, rad) and ``thesis_usable``, ``improved_usable``.
        """
        motion = np.array([dx_cm / 100.0, dy_cm / 100.0, math.radians(dpsi_deg)])
        pose = compose(self.pair.pose_ref, motion)
        noise = np.random.default_rng(self.noise)
        scan = simulate_scan(self.pair.scene, self.sensor, pose, noise_sigma=NOISE, rng=noise)
        thesis = ThesisHistogramMatcher(filter_setting=int(filter_setting))
        thesis = thesis.match(self.pair.scan_ref, scan)
        improved = self.improved.match(self.pair.scan_ref, scan)
        if draw:
            self._draw(scan, pose, motion, int(filter_setting), thesis, improved)
        return {
            "truth": motion,
            "thesis": thesis.pose,
            "thesis_usable": thesis.usable,
            "improved": improved.pose,
            "improved_usable": improved.usable,
        }

    def _draw(self, scan, pose, motion, setting, thesis, improved):
        fig = plt.figure(figsize=(15, 8.5))
        grid = fig.add_gridspec(3, 3, width_ratios=[1.3, 1.1, 1])
        ax = fig.add_subplot(grid[:, 0])
        plot_scene(self.pair.scene, ax)
        plot_scan(self.pair.scan_ref, self.pair.pose_ref, ax, color="tab:blue", label="scan 1")
        plot_scan(scan, pose, ax, color="tab:orange", label="scan 2")
        ax.plot(*self.pair.pose_ref[:2], "k^", label="pose 1")
        ax.plot(*pose[:2], "ko", mfc="none", markersize=9, label="pose 2 (true)")
        ax.set(xlim=(-1, 25), ylim=(-1, 16))
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncols=2, fontsize=8)
        x, y, psi = motion
        lines = [f"truth          {100 * x:6.1f} {100 * y:6.1f} cm {math.degrees(psi):7.2f}°"]
        for name, r in ((f"thesis f{setting}", thesis), ("improved", improved)):
            if r.usable:
                x, y, psi = r.pose
                lines.append(
                    f"{name:<14} {100 * x:6.1f} {100 * y:6.1f} cm {math.degrees(psi):7.2f}°"
                )
            else:
                lines.append(f"{name:<14} unusable: {r.reason}")
        ax.set_title("\n".join(lines), family="monospace", fontsize=9, loc="left")
        axes = np.array([[fig.add_subplot(grid[r, c]) for c in (1, 2)] for r in range(3)])
        plot_thesis_match(thesis, axes, truth=motion, overlay=improved)
        fig.tight_layout()
        return fig

    def widget(self, defaults: dict = EXPLORER_DEFAULTS):
        """Sliders for Δx, Δy, Δψ and the filter setting above an output area that the display is
        redrawn into whenever a slider moves (nothing is drawn until then).

        Returns
        -------
        ipywidgets.VBox
            The sliders and the output area, for the notebook to display.
        """
        import ipywidgets as widgets

        controls = {
            "dx_cm": widgets.FloatSlider(min=-100.0, max=100.0, step=1.0, description="Δx (cm)"),
            "dy_cm": widgets.FloatSlider(min=-100.0, max=100.0, step=1.0, description="Δy (cm)"),
            "dpsi_deg": widgets.FloatSlider(min=-60.0, max=60.0, step=0.1, description="Δψ (deg)"),
            "filter_setting": widgets.IntSlider(min=0, max=20, step=1, description="filter"),
        }
        for key, control in controls.items():
            control.value = defaults[key]
            control.continuous_update = False
        area = widgets.Output()

        def redraw(change):
            with area:
                area.clear_output(wait=True)
                self(**{key: control.value for key, control in controls.items()})
                plt.show()

        for control in controls.values():
            control.observe(redraw, names="value")
        return widgets.VBox([widgets.HBox(list(controls.values())), area])


def match_directly(pair: Pair, sensor, motion, noise) -> dict:
    """Scan 2 simulated at ``motion`` from the pair's first pose with the explorer's noise draw
    and matched by new matchers, without the explorer: ``thesis`` (filter 15) and ``improved``
    poses."""
    scan = simulate_scan(
        pair.scene,
        sensor,
        compose(pair.pose_ref, motion),
        noise_sigma=NOISE,
        rng=np.random.default_rng(noise),
    )
    return {
        "thesis": ThesisHistogramMatcher(filter_setting=15).match(pair.scan_ref, scan).pose,
        "improved": HistogramMatcher().match(pair.scan_ref, scan).pose,
    }


def explorer_table(moved: dict, direct: dict, truth) -> pd.DataFrame:
    """The explorer's and the direct estimates beside the truth (cm, cm, degrees)."""
    table = pd.DataFrame(
        {
            f"{name} ({how})": [100 * pose[0], 100 * pose[1], math.degrees(pose[2])]
            for name in ("thesis", "improved")
            for how, pose in (("explorer", moved[name]), ("direct", direct[name]))
        },
        index=["x (cm)", "y (cm)", "ψ (deg)"],
    )
    table.insert(0, "truth", [100 * truth[0], 100 * truth[1], math.degrees(truth[2])])
    return table


# --- thesis vs ours ----------------------------------------------------------------------------


def comparison_table(results: dict) -> pd.DataFrame:
    """Thesis against ours, one row per quantity, from the chapter's results."""
    m15 = results["pair"]["methods"]["thesis_f15"]
    mimp = results["pair"]["methods"]["improved"]
    p2 = results["peak_counts"]["noise_2cm"]
    p09 = results["peak_counts"]["noise_0.91cm"]
    timing = results["timing_ms"]
    corner = results["filter_effect"]["corner_pole_max_offset_cm"]["filtered"]
    rows = [
        [
            "Fig 3.9: rotation θ of the pair",
            "−4.1° (estimated, real scans)",
            f"truth −4.10°; thesis-exact f15 {math.degrees(m15['pose'][2]):.2f}°, improved "
            f"{math.degrees(mimp['pose'][2]):.3f}°",
            "we set the thesis's estimate as our truth; the thesis's own error is unknown",
        ],
        [
            "Fig 3.9: Δx, Δy of the pair",
            "10 cm, 56 cm (after rotating by α)",
            f"truth (10, 56) cm in the body frame; errors {m15['error_translation_cm']:.1f} cm "
            f"(thesis-exact f15), {mimp['error_translation_cm']:.2f} cm (improved)",
            "we put the motion in the body frame, the thesis read it off the α-aligned frame",
        ],
        [
            "max angle-histogram bin, no filter (720 points, 3600 bins)",
            "3 ('3 or 4')",
            f"{p2['0']['mean']:.1f} (range {p2['0']['min']:.0f}–{p2['0']['max']:.0f}) at 2 cm",
            "same: the raw segment directions scatter by tens of degrees",
        ],
        [
            "max angle-histogram bin, filter 15",
            "15–20 depending on the location",
            f"{p2['15']['mean']:.1f} ({p2['15']['min']:.0f}–{p2['15']['max']:.0f}) at 2 cm, "
            f"{p09['15']['mean']:.1f} ({p09['15']['min']:.0f}–{p09['15']['max']:.0f}) at 0.91 cm",
            "the thesis looked at real scans, whose noise lies between our two simulated levels",
        ],
        [
            "filter near isolated objects and corners",
            "skews the wall toward the object; worst near a corner",
            f"filtered points up to {corner:.0f} cm off any surface around a pole near a corner",
            "same effect, now measured",
        ],
        [
            "real time",
            "MATLAB 'not quite' 10 Hz (> 100 ms per update)",
            f"{timing['thesis_f15']:.2f} ms per pair (thesis-exact), "
            f"{timing['improved']:.2f} ms (improved)",
            "NumPy FFTs and numba-compiled loops on one core versus non-optimised MATLAB "
            "with a live display; we time the matching only",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction(results: dict) -> list:
    """The chapter's rows of the reproduction summary, from its results."""
    m15 = results["pair"]["methods"]["thesis_f15"]
    mimp = results["pair"]["methods"]["improved"]
    p2 = results["peak_counts"]["noise_2cm"]
    p09 = results["peak_counts"]["noise_0.91cm"]
    timing = results["timing_ms"]
    fig38 = results["fig3_8"]
    corner = results["filter_effect"]["corner_pole_max_offset_cm"]["filtered"]
    return [
        reproduction_row(
            "Fig 3.8",
            "the angle of the segment between consecutive points",
            "drawn; needs the filter",
            f"spread {fig38['segment_angle_sigma_deg']:.0f}° on a wall "
            f"{fig38['wall_distance_m']:.0f} m away at 2 cm noise",
            "reproduced",
        ),
        reproduction_row(
            "Fig 3.9",
            "one matched pair: θ, Δx, Δy",
            "−4.1°, 10 cm, 56 cm",
            f"thesis-exact {math.degrees(m15['pose'][2]):.1f}°, error "
            f"{m15['error_translation_cm']:.1f} cm; improved error "
            f"{mimp['error_translation_cm']:.2f} cm",
            "stand-in",
            "two simulated scans in our layout moved by the thesis's estimate, so that the "
            "estimate can be scored",
        ),
        reproduction_row(
            "Fig 3.12–3.13",
            "max angle-histogram bin of 720 points (3600 bins), no filter / filter 15",
            "3 / 15–20",
            f"{p2['0']['mean']:.1f} / {p2['15']['mean']:.1f} at 2 cm noise, "
            f"{p09['15']['mean']:.1f} at 0.91 cm",
            "reproduced" if p2["0"]["max"] <= 5 and p09["15"]["mean"] >= 12 else "differs",
            f"without the filter our top bin ranges {p2['0']['min']:.0f}–{p2['0']['max']:.0f} "
            f"over {results['peak_counts']['positions']} poses at 2 cm noise; the thesis's real "
            "scans lie between our two simulated noise levels",
        ),
        reproduction_row(
            "Fig 3.12–3.13",
            "the filter near isolated objects and corners",
            "skews walls toward objects, worst at corners",
            f"filtered points up to {corner:.0f} cm off any surface",
            "reproduced",
        ),
        reproduction_row(
            "sec 3.3",
            "the ten steps: 0.1° bins, 90° fold, 1 cm bins, 4 m window",
            "as written",
            f"ThesisHistogramMatcher; pair within {m15['error_translation_cm']:.1f} cm and "
            f"{abs(m15['error_heading_deg']):.2f}° of the truth",
            "reproduced",
        ),
        reproduction_row(
            "sec 4.2.2",
            "real-time matching",
            "MATLAB did not reach 10 Hz (> 100 ms per update)",
            f"{timing['thesis_f15']:.2f} ms per pair thesis-exact, "
            f"{timing['improved']:.2f} ms improved",
            "differs",
            "NumPy and numba on one core against MATLAB with a live display: over 100 times faster",
        ),
    ]


def glue_values(results: dict) -> dict:
    """The run-derived numbers the chapter's prose cites, as plain Python numbers keyed
    ``ch03_...``."""
    pair = results["pair"]
    methods = pair["methods"]
    p2, p09 = results["peak_counts"]["noise_2cm"], results["peak_counts"]["noise_0.91cm"]
    acc, timing = results["accuracy"], results["timing_ms"]
    draws = results["pair_noise_draws"]
    effect = results["filter_effect"]
    pit = results["pitfalls"]
    values = {
        "fig38_sigma_deg": results["fig3_8"]["segment_angle_sigma_deg"],
        "alpha_deg": pair["thesis_f15_alpha_deg"],
        "aligned_dx_cm": pair["thesis_f15_aligned_translation_cm"][0],
        "aligned_dy_cm": pair["thesis_f15_aligned_translation_cm"][1],
        "truth_aligned_dx_cm": pair["truth_aligned_cm"][0],
        "truth_aligned_dy_cm": pair["truth_aligned_cm"][1],
        "f15_error_cm": methods["thesis_f15"]["error_translation_cm"],
        "f15_error_deg": abs(methods["thesis_f15"]["error_heading_deg"]),
        "f0_error_deg": abs(methods["thesis_f0"]["error_heading_deg"]),
        "improved_error_mm": 10 * methods["improved"]["error_translation_cm"],
        "improved_error_deg": abs(methods["improved"]["error_heading_deg"]),
        "draws": draws["draws"],
        "draws_f0_off": draws["thesis_f0"]["rotation_off_over_1_bin"],
        "draws_f15_off": draws["thesis_f15"]["rotation_off_over_1_bin"],
        "draws_f0_unusable": draws["thesis_f0"]["unusable"],
        "wall_rms_measured_cm": effect["near_wall_rms_cm"]["measured"],
        "wall_rms_filtered_mm": 10 * effect["near_wall_rms_cm"]["filtered"],
        "corner_measured_cm": effect["corner_pole_max_offset_cm"]["measured"],
        "corner_filtered_cm": effect["corner_pole_max_offset_cm"]["filtered"],
        "corner_over_10cm": effect["corner_pole_points_over_10cm"]["filtered"],
        "peak_positions": results["peak_counts"]["positions"],
        "peak_f0_mean": p2["0"]["mean"],
        "peak_f0_min": p2["0"]["min"],
        "peak_f0_max": p2["0"]["max"],
        "peak_f15_2cm": p2["15"]["mean"],
        "peak_f15_091cm": p09["15"]["mean"],
        "peak_gain_2cm": p2["15"]["mean"] / p2["0"]["mean"],
        "peak_gain_091cm": p09["15"]["mean"] / p09["0"]["mean"],
        "pitfall_draws": pit["draws"],
        "square_90k": pit["square"]["thesis_f15"]["rotation_90k"],
        "narrow_2m": pit["narrow"]["thesis_f15"]["translation_2m"],
        "pairs": acc["pairs"],
        "f0_rotation_median_deg": acc["thesis_f0"]["rotation_median_deg"],
        "f0_translation_max_cm": acc["thesis_f0"]["translation_max_cm"],
        "f0_translation_p95_cm": acc["thesis_f0"]["translation_p95_cm"],
        "f15_translation_median_cm": acc["thesis_f15"]["translation_median_cm"],
        "f15_rotation_median_deg": acc["thesis_f15"]["rotation_median_deg"],
        "f15_unusable": acc["thesis_f15"]["unusable"],
        "improved_translation_median_mm": 10 * acc["improved"]["translation_median_cm"],
        "improved_rotation_median_deg": acc["improved"]["rotation_median_deg"],
        "icp_plane_translation_median_mm": 10 * acc["icp_plane"]["translation_median_cm"],
        "icp_point_over_plane": acc["icp_point"]["translation_median_cm"]
        / acc["icp_plane"]["translation_median_cm"],
        "thesis_f15_ms": timing["thesis_f15"],
        "improved_ms": timing["improved"],
        "improved_over_icp": results["timing_ratio_to_icp"]["improved"],
        "improved_over_thesis": timing["improved"] / timing["thesis_f15"],
        "thesis_share_of_update": timing["thesis_f15"] / 100,
    }
    return {
        f"ch03_{key}": int(v) if isinstance(v, (int, np.integer)) else float(v)
        for key, v in values.items()
    }
