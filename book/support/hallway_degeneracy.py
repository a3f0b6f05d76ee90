"""Chapter 8, down a hallway: the cart walk, the numbers of a run, the pair's correlations, the
filter comparison's jobs, and the chapter's figures and tables.

The walks and scans are the ``ant`` layout's (chapter 1) seen by the LD-OEM 1000 with 2 cm range
noise; the thesis's estimator is :class:`~ladar_core.matchers.ThesisHistogramMatcher` with the
thesis's odometry, the improved one :class:`~ladar_core.matchers.HistogramMatcher` with the
package's default odometry.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.metrics import match_sigma_check, run_errors
from ladar_core.evaluation.results import reproduction_row
from ladar_core.frames import compose, relative, rotation_2d, wrap_angle
from ladar_core.matchers import HistogramMatcher, ThesisHistogramMatcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.plotting import centred_correlation, plot_scene, plot_thesis_match
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run, simulate_scan
from ladar_core.sim.trajectory import Trajectory2D, builtin_trajectory

NOISE = 0.02
"""Range noise of every simulated scan (m, 1-σ)."""
LANE_X = 22.2
"""The walk's lane: 1.2 m from the hallway's west wall (x = 21 m), 1.8 m from its east wall."""
JUMP = 0.3
"""A step along the path this far (m) from the true one, either way, is a jump."""
HALLWAY_Y = 11.0
"""South of this (m) the walk is round the turn and in the hallway (the plain ``hallway`` scene
lies wholly south of it)."""
POSE_PAIR = np.array([LANE_X, -1.0, -0.5 * math.pi])
"""The pair's first pose: 12 m down the hallway from the door, facing south."""
MOTION_PAIR = np.array([0.10, 0.0, math.radians(0.3)])
"""The pair's motion: one 10 Hz step of the walk and a turn of the cart's waver."""
THESIS_ODOMETRY = OdometryConfig.for_matcher("thesis")

LABELS = {
    "thesis_f10": "thesis-exact, filter 10",
    "thesis_f15": "thesis-exact, filter 15",
    "improved": "improved",
}
COLOURS = {"thesis_f10": "tab:orange", "thesis_f15": "tab:red", "improved": "tab:green"}
SCORE_COLUMNS = {
    "true_progress_m": "true progress (m)",
    "progress_m": "estimated progress (m)",
    "max_backward_m": "largest backward movement (m)",
    "jump_share_hallway": "jumps > 30 cm (share of hallway steps)",
    "backward_jump_share": "… of them backwards",
    "flipped_share_hallway": "heading turned round (share of hallway time)",
    "final_position_m": "final position error (m)",
    "unusable": "unusable matches",
}
FILTER_COLUMNS = [
    "progress_m",
    "max_backward_m",
    "jump_share_hallway",
    "flipped_share_hallway",
    "final_position_m",
    "rms_position_m",
]


@functools.cache
def ant():
    """The ``ant`` layout (room, door and hallway)."""
    return builtin_scene("ant")


@functools.cache
def ld_oem():
    """The LD-OEM 1000 scanner."""
    return get_sensor("ld-oem-1000")


def walk_end_y(quick: bool) -> float:
    """Where the walk ends (m): 20 m (quick) or 35 m down the hallway from the door's centre."""
    return -8.0 if quick else -23.0


def hallway_walk(
    weave_deg: float = 3.0,
    end_y: float = -23.0,
    speed: float = 1.0,
    radius: float = 1.0,
    rate: float = 100.0,
) -> Trajectory2D:
    """The cart walk: east along y = 12 m through the door, a quarter turn, south down the hallway.

    Parameters
    ----------
    weave_deg
        Amplitude of the heading's waver about the direction of travel (degrees, period 3 s).
    end_y
        Where the walk ends down the hallway (m).
    speed
        Walking speed (m/s).
    radius
        Radius of the turn into the hallway (m).
    rate
        Samples per second of the trajectory.

    Returns
    -------
    Trajectory2D
        The walk, named "ant hallway walk".
    """
    x0, y0 = 17.0, 12.0
    legs = np.array([LANE_X - radius - x0, 0.5 * math.pi * radius, y0 - radius - end_y])
    t = np.arange(0.0, legs.sum() / speed, 1.0 / rate)
    s = speed * t
    s1, s2 = legs[0], legs[0] + legs[1]
    phi = np.clip((s - s1) / radius, 0.0, 0.5 * math.pi)  # how far round the turn
    x = np.where(s < s1, x0 + s, np.where(s < s2, LANE_X - radius + radius * np.sin(phi), LANE_X))
    y = np.where(s < s2, y0 - radius + radius * np.cos(phi), y0 - radius - (s - s2))
    heading = -phi + math.radians(weave_deg) * np.sin(2 * math.pi * t / 3.0)
    return Trajectory2D(t, np.column_stack([x, y, heading]), name="ant hallway walk")


def door_time(walk: Trajectory2D) -> float:
    """The time (s) at which the walk is round the turn and heading south down the hallway."""
    return float(walk.times[np.argmax(walk.poses[:, 1] < HALLWAY_Y)])


def thesis_run(run, setting: int):
    """The thesis-exact matcher at filter ``setting`` with the thesis's odometry on ``run``."""
    return run_odometry(run.scans, ThesisHistogramMatcher(filter_setting=setting), THESIS_ODOMETRY)


def improved_run(run):
    """The improved matcher with the package's default odometry on ``run``."""
    return run_odometry(run.scans, HistogramMatcher())


def along_track(estimate: np.ndarray, truth: np.ndarray):
    """Progress of an estimate along the true path.

    Parameters
    ----------
    estimate, truth
        Poses (n, 3), in the same frame and at the same times.

    Returns
    -------
    progress : ndarray (n,)
        Each estimated step projected on the true step's direction, summed (m).
    steps : ndarray (n - 1,)
        The projected steps (m).
    drop : ndarray (n,)
        How far the progress is below the best progress so far (m).
    """
    true_steps = np.diff(truth[:, :2], axis=0)
    direction = true_steps / np.maximum(np.linalg.norm(true_steps, axis=1, keepdims=True), 1e-12)
    steps = np.sum(np.diff(estimate[:, :2], axis=0) * direction, axis=1)
    progress = np.concatenate([[0.0], np.cumsum(steps)])
    return progress, steps, np.maximum.accumulate(progress) - progress


def score(od, run) -> dict:
    """The numbers of one odometry run ``od`` on the simulated ``run``.

    Returns
    -------
    dict
        ``true_progress_m`` and ``progress_m`` (along the true path), ``max_backward_m`` and
        ``max_backward_at_s`` (the largest drop of the progress and when it ends),
        ``jump_share_hallway`` (share of hallway steps more than :data:`JUMP` from the true step),
        ``backward_jump_share`` (of those, the share going backwards), ``heading_flips`` and
        ``flipped_share_hallway`` (the heading turned round), ``final_position_m``,
        ``rms_position_m``, ``final_heading_deg`` and ``unusable`` (matches).
    """
    truth = relative(run.truth.poses[0], run.truth.poses)  # both start at the identity
    progress, steps, drop = along_track(od.poses, truth)
    true_progress, true_steps, _ = along_track(truth, truth)
    heading_error = wrap_angle(od.poses[:, 2] - truth[:, 2])
    hall = run.truth.poses[1:, 1] < HALLWAY_Y
    worst = int(np.argmax(drop))
    position_error = np.hypot(*(od.poses[:, :2] - truth[:, :2]).T)
    jumps = np.abs(steps - true_steps) > JUMP
    return {
        "true_progress_m": true_progress[-1],
        "progress_m": progress[-1],
        "max_backward_m": drop[worst],
        "max_backward_at_s": od.times[worst] - od.times[0],
        "jump_share_hallway": float(jumps[hall].mean()),
        "backward_jump_share": float(np.mean(steps[jumps & hall] < 0))
        if np.any(jumps & hall)
        else 0,
        "heading_flips": int(np.sum(np.abs(wrap_angle(np.diff(heading_error))) > math.pi / 2)),
        "flipped_share_hallway": float(np.mean(np.abs(heading_error[1:][hall]) > math.pi / 2)),
        "final_position_m": position_error[-1],
        "rms_position_m": float(np.sqrt(np.mean(position_error**2))),
        "final_heading_deg": math.degrees(heading_error[-1]),
        "unusable": od.n_unusable,
    }


def _share(mask: np.ndarray) -> float:
    return float(mask.mean())


def flag_stats(od, run) -> dict:
    """The improved matcher's degeneracy flags along a run, and the speed the odometry carries
    while the axis along the hallway is flagged.

    Returns
    -------
    dict
        ``flag_along_share_hallway`` / ``flag_across_share_hallway`` (shares of usable hallway
        steps flagged along / across), ``flag_along_share_room``, ``flag_along_share_by_distance``
        (by distance down the hallway past the turn), ``held_speed_median_mps`` and
        ``held_speed_spread_mps`` (the estimated speed while flagged), ``unusable`` and
        ``unusable_failures`` (counts by failure code).
    """
    used = od.results[1:]
    usable = np.array([r.usable for r in used])
    flag_x = np.array([r.usable and r.degenerate_x for r in used])
    flag_y = np.array([r.usable and r.degenerate_y for r in used])
    down = HALLWAY_Y - run.truth.poses[1:, 1]  # m down the hallway past the turn
    hall = down > 0
    speed = np.hypot(*np.diff(od.poses[:, :2], axis=0).T) / np.diff(od.times)
    held = flag_x & hall
    bands = {"0-5 m": (0, 5), "5-10 m": (5, 10), "beyond 10 m": (10, np.inf)}
    return {
        "flag_along_share_hallway": _share(flag_x[hall & usable]),
        "flag_across_share_hallway": _share(flag_y[hall & usable]),
        "flag_along_share_room": _share(flag_x[~hall & usable])
        if np.any(~hall & usable)
        else math.nan,
        "flag_along_share_by_distance": {
            label: _share(flag_x[(down >= lo) & (down < hi) & usable])
            if np.any((down >= lo) & (down < hi) & usable)
            else math.nan
            for label, (lo, hi) in bands.items()
        },
        "held_speed_median_mps": float(np.median(speed[held])) if held.any() else math.nan,
        "held_speed_spread_mps": float(np.std(speed[held])) if held.any() else math.nan,
        "unusable": od.n_unusable,
        "unusable_failures": {code.value: n for code, n in od.failures.most_common()},
    }


def _sigmas(od) -> np.ndarray:
    """1-σ (m) along and across of each step's match (NaN where unusable), (n - 1, 2)."""
    return np.array(
        [np.sqrt(np.diag(r.covariance))[:2] if r.usable else [np.nan] * 2 for r in od.results[1:]]
    )


def improved_flags(od, run, hallway_from: float) -> dict:
    """:func:`flag_stats` of the improved run ``od``, with the median 1-σ across the hallway
    (mm, steps after ``hallway_from`` s), the share of those steps whose error across is beyond
    3σ, and the final errors (m, degrees)."""
    t = run.truth.times[1:] - run.truth.times[0]
    usable = np.array([r.usable for r in od.results[1:]])
    in_hall = (t >= hallway_from) & usable
    errors = run_errors(od.times, od.poses, run.truth.times, run.truth.poses).summary()
    check = match_sigma_check(
        od, run.truth.poses[od.indices], select=np.concatenate([[False], in_hall])
    )
    return {
        **flag_stats(od, run),
        "sigma_across_median_mm": float(np.nanmedian(1000 * _sigmas(od)[in_hall, 1])),
        "across_beyond_3sigma_share": float(check.beyond[1] / max(check.checked[1], 1)),
        "final_position_m": errors["final_position_m"],
        "final_heading_deg": errors["final_heading_deg"],
    }


# --- the pair of Fig 4.23-4.25 -----------------------------------------------------------------


def peak_shape(curve: np.ndarray, bin_width: float, away: float) -> tuple[float, float, float]:
    """Of a circular correlation's highest peak: its width, contrast and best rival.

    Parameters
    ----------
    curve
        The correlation, one value per bin (circular).
    bin_width
        Width of a bin, in the unit the width is wanted in.
    away
        How far from the peak a rival must be (same unit).

    Returns
    -------
    width : float
        Width at half the peak's height above the median.
    contrast : float
        1 - median / maximum (0: flat).
    rival : float
        The highest value more than ``away`` from the peak, as a share of the peak.
    """
    shifts, values = centred_correlation(curve, bin_width)
    top, floor = values.max(), np.median(values)
    k = int(np.argmax(values))
    below = np.flatnonzero(values < 0.5 * (top + floor))
    left = below[below < k].max(initial=-1)
    right = below[below > k].min(initial=values.size)
    span = shifts[-1] - shifts[0] + bin_width
    distance = np.abs((shifts - shifts[k] + span / 2) % span - span / 2)
    return (right - left - 1) * bin_width, 1.0 - floor / top, values[distance > away].max() / top


def pair_scans(rng: np.random.Generator):
    """One noisy draw of the pair's two scans, at :data:`POSE_PAIR` and one step on."""
    return (
        simulate_scan(ant(), ld_oem(), POSE_PAIR, noise_sigma=NOISE, rng=rng),
        simulate_scan(ant(), ld_oem(), compose(POSE_PAIR, MOTION_PAIR), noise_sigma=NOISE, rng=rng),
    )


@dataclass
class Pair:
    """The pair of Fig 4.23–4.25: the noise draw used, its scans and both matchers' results."""

    draw: int
    scans: tuple
    thesis: object
    improved: object


def first_complete_pair(rng: np.random.Generator, max_draws: int = 20) -> Pair:
    """Draw the pair's noise until the thesis-exact match (filter 15) completes its ten steps
    (no tied maxima), at most ``max_draws`` times; match that draw with the improved matcher too."""
    thesis15 = ThesisHistogramMatcher(filter_setting=15)
    draw, result, scans = 0, None, None
    while draw < max_draws and (result is None or not result.usable):
        draw += 1
        scans = pair_scans(rng)
        result = thesis15.match(*scans)
    return Pair(draw, scans, result, HistogramMatcher().match(*scans))


def plot_pair(pair: Pair):
    """Fig 4.23–4.25: the thesis-exact match's ten steps, the improved correlations over them."""
    axes = plot_thesis_match(pair.thesis, truth=MOTION_PAIR, overlay=pair.improved)
    axes[0, 0].set_title("Fig 4.23 — angle histograms (filter 15)")
    axes[1, 0].set_title("Fig 4.24 — x histograms: along the hallway")
    axes[2, 0].set_title("Fig 4.25 — y histograms: across the hallway")
    axes[0, 0].figure.suptitle(
        "A pair 12 m down the hallway, 10 cm and 0.3° apart: the thesis-exact steps"
    )
    axes[0, 0].figure.tight_layout()
    return axes


def _pair_shapes(pair: Pair) -> dict:
    d = pair.thesis.diagnostics
    angle_bin = math.degrees(d.angle_bin)
    return {
        "rotation": peak_shape(d.rotation_correlation, angle_bin, 10.0),
        "along": peak_shape(d.x_correlation, 1.0, 10.0),
        "across": peak_shape(d.y_correlation, 1.0, 10.0),
    }


def pair_record(pair: Pair) -> dict:
    """The results of the pair: the thesis-exact correlations' shapes, both matchers' poses, the
    improved matcher's flags, 1-σ (mm) and support along and across."""
    d = pair.thesis.diagnostics
    shifts_deg, rotation = centred_correlation(d.rotation_correlation, math.degrees(d.angle_bin))
    shape = _pair_shapes(pair)
    sigma = np.sqrt(np.diag(pair.improved.covariance))
    return {
        "truth": MOTION_PAIR,
        "noise_draw": pair.draw,
        "thesis_pose": pair.thesis.pose,
        "alpha_deg": math.degrees(d.alpha),
        "rotation_half_width_deg": shape["rotation"][0],
        "rotation_twin_ratio": rotation[np.abs(shifts_deg) > 170].max() / rotation.max(),
        "along_contrast": shape["along"][1],
        "across_contrast": shape["across"][1],
        "along_half_width_cm": shape["along"][0],
        "across_half_width_cm": shape["across"][0],
        "along_rival_ratio": shape["along"][2],
        "across_rival_ratio": shape["across"][2],
        "improved_pose": pair.improved.pose,
        "improved_degenerate": [pair.improved.degenerate_x, pair.improved.degenerate_y],
        "improved_sigma_mm": 1000 * sigma[:2],
        "improved_support": {
            "along": pair.improved.diagnostics.u_support,
            "across": pair.improved.diagnostics.v_support,
        },
    }


def pair_table(pair: Pair) -> pd.DataFrame:
    """The three thesis-exact correlations' shapes and what the match found, against the truth."""
    d = pair.thesis.diagnostics
    shape = _pair_shapes(pair)
    truth_aligned = 100 * rotation_2d(-d.alpha) @ MOTION_PAIR[:2]
    return pd.DataFrame(
        {
            "correlation": ["rotation (Fig 4.23)", "along, x (Fig 4.24)", "across, y (Fig 4.25)"],
            "half-height width": [
                f"{shape['rotation'][0]:.1f}°",
                f"{shape['along'][0]:.0f} cm",
                f"{shape['across'][0]:.0f} cm",
            ],
            "contrast (1 − median / max)": [round(shape[k][1], 3) for k in shape],
            "best rival (10° or 10 cm away) / peak": [round(shape[k][2], 3) for k in shape],
            "thesis-exact found": [
                f"{math.degrees(pair.thesis.pose[2]):.1f}°",
                f"{100 * d.aligned_translation[0]:.0f} cm",
                f"{100 * d.aligned_translation[1]:.0f} cm",
            ],
            "truth": [
                f"{math.degrees(MOTION_PAIR[2]):.1f}°",
                f"{truth_aligned[0]:.0f} cm",
                f"{truth_aligned[1]:.0f} cm",
            ],
        }
    ).set_index("correlation")


def improved_pair_table(pair: Pair) -> pd.DataFrame:
    """What the improved matcher reports on the pair, along and across the hallway."""
    r = pair.improved
    sigma = np.sqrt(np.diag(r.covariance))

    def mm(value):
        return "∞" if not np.isfinite(value) else f"{1000 * value:.2f}"

    return pd.DataFrame(
        {
            "along the hallway (body x)": [
                f"{r.diagnostics.u_support:.1f}",
                r.degenerate_x,
                mm(sigma[0]),
                f"{100 * r.pose[0]:.1f}",
            ],
            "across it (body y)": [
                f"{r.diagnostics.v_support:.1f}",
                r.degenerate_y,
                mm(sigma[1]),
                f"{100 * r.pose[1]:.2f}",
            ],
        },
        index=[
            "points on walls across the axis (weight)",
            "flagged degenerate",
            "1-σ from the covariance (mm)",
            "estimate (cm; truth 10 and 0)",
        ],
    )


def pair_draws(rng: np.random.Generator, draws: int) -> tuple[dict, pd.DataFrame]:
    """The pair repeated with ``draws`` fresh noise draws, matched by both matchers.

    Returns
    -------
    record : dict
        Counts of the thesis-exact outcomes (unusable, half turn, turn right to a bin), its along
        and across errors when the turn is right (cm), the improved matcher's flags and its
        median across error (cm).
    table : DataFrame
        The same for the page.
    """
    thesis15, improved = ThesisHistogramMatcher(filter_setting=15), HistogramMatcher()
    scans = [pair_scans(rng) for _ in range(draws)]
    outcome = []
    for a, b in scans:
        rt, ri = thesis15.match(a, b), improved.match(a, b)
        outcome.append(
            {
                "thesis_usable": rt.usable,
                "thesis_turn_error_deg": math.degrees(wrap_angle(rt.pose[2] - MOTION_PAIR[2])),
                "thesis_dx_cm": 100 * rt.pose[0],
                "thesis_dy_cm": 100 * rt.pose[1],
                "improved_flag_x": ri.usable and ri.degenerate_x,
                "improved_flag_y": ri.usable and ri.degenerate_y,
                "improved_dy_cm": 100 * ri.pose[1] if ri.usable else math.nan,
            }
        )
    outcome = pd.DataFrame(outcome)
    half_turn = np.abs(np.abs(outcome["thesis_turn_error_deg"]) - 180.0) < 1.0
    right_turn = np.abs(outcome["thesis_turn_error_deg"]) <= 0.15
    along_error = np.abs(outcome["thesis_dx_cm"][right_turn] - 10.0)
    record = {
        "draws": draws,
        "thesis_unusable": int((~outcome["thesis_usable"]).sum()),
        "thesis_half_turn": int(half_turn.sum()),
        "thesis_right_turn": int(right_turn.sum()),
        "thesis_along_error_median_cm": float(np.median(along_error)),
        "thesis_along_error_over_30cm": int(np.sum(along_error > 100 * JUMP)),
        "thesis_across_error_median_cm": float(
            np.median(np.abs(outcome["thesis_dy_cm"][right_turn]))
        ),
        "improved_flag_x": int(outcome["improved_flag_x"].sum()),
        "improved_flag_y": int(outcome["improved_flag_y"].sum()),
        "improved_across_error_median_cm": float(np.nanmedian(np.abs(outcome["improved_dy_cm"]))),
    }
    table = pd.Series(
        {
            "thesis-exact: unusable (tied maxima)": record["thesis_unusable"],
            "thesis-exact: turned by half a turn": record["thesis_half_turn"],
            "thesis-exact: turn right to a bin": record["thesis_right_turn"],
            "… of those: median |along error| (cm)": round(along_error.median(), 1),
            "… of those: along error over 30 cm": record["thesis_along_error_over_30cm"],
            "… of those: median |across error| (cm)": round(
                record["thesis_across_error_median_cm"], 1
            ),
            "improved: along flagged": record["improved_flag_x"],
            "improved: across flagged": record["improved_flag_y"],
            "improved: median |across error| (cm)": round(
                record["improved_across_error_median_cm"], 3
            ),
        }
    ).to_frame(f"of {draws} noise draws")
    return record, table


# --- the walk ----------------------------------------------------------------------------------


def simulate_walk(walk: Trajectory2D, rng: np.random.Generator):
    """The walk scanned at 10 Hz by the LD-OEM 1000 in the ``ant`` layout."""
    return simulate_run(ant(), walk, ld_oem(), noise_sigma=NOISE, rng=rng)


def walk_estimates(run) -> dict:
    """The walk matched by the thesis-exact matcher at filters 10 and 15 and by the improved one."""
    return {
        "thesis_f10": thesis_run(run, 10),
        "thesis_f15": thesis_run(run, 15),
        "improved": improved_run(run),
    }


def _shade_hallway(axes, start: float, end: float) -> None:
    for ax in np.ravel(axes):
        ax.axvspan(start, end, color="0.9", zorder=0)


def plot_walk_map(walk: Trajectory2D, end_y: float):
    """The ``ant`` layout's hallway, the walk down it and the pair's pose."""
    ax = plot_scene(ant())
    ax.plot(walk.poses[:, 0], walk.poses[:, 1], color="tab:blue", label="the cart walk")
    ax.plot(*walk.poses[0, :2], "o", color="tab:blue", label="start")
    ax.plot(*POSE_PAIR[:2], "v", color="tab:red", label="the pair of Fig 4.23–4.25")
    ax.set_xlim(12, 27)
    ax.set_ylim(end_y - 3, 16)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title("The ant layout's hallway (x 21–24 m) and the walk down it")
    return ax


def plot_progress(run, estimates: dict, hallway_from: float):
    """Progress along the true path and heading error of each estimate, the largest backward
    movement of filter 15 marked, the hallway shaded (from ``hallway_from`` s)."""
    truth = relative(run.truth.poses[0], run.truth.poses)
    t = run.truth.times - run.truth.times[0]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    axes[0].plot(t, along_track(truth, truth)[0], color="k", linewidth=2, label="truth")
    for key, od in estimates.items():
        axes[0].plot(t, along_track(od.poses, truth)[0], color=COLOURS[key], label=LABELS[key])
        heading_error = np.degrees(wrap_angle(od.poses[:, 2] - truth[:, 2]))
        axes[1].plot(t, heading_error, ".", color=COLOURS[key], markersize=2, label=LABELS[key])
    progress15, _, drop15 = along_track(estimates["thesis_f15"].poses, truth)
    end = int(np.argmax(drop15))
    peak = int(np.argmax(progress15[: end + 1]))
    axes[0].annotate(
        "",
        (t[end], progress15[end]),
        xytext=(t[end], progress15[peak]),
        arrowprops={"arrowstyle": "->", "color": "tab:red"},
    )
    axes[0].text(
        t[end],
        progress15[peak] + 1.5,
        f"backwards {drop15[end]:.1f} m",
        color="tab:red",
        ha="right",
        fontsize=9,
    )
    _shade_hallway(axes, hallway_from, t[-1])
    axes[0].set_ylabel("progress along the true path (m)")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[0].set_title("How far along the walk each estimate gets (grey: in the hallway)")
    axes[1].set_ylabel("heading error (deg)")
    axes[1].set_xlabel("time (s)")
    axes[1].set_yticks([-180, -90, 0, 90, 180])
    axes[1].legend(loc="center left", fontsize=8, markerscale=4)
    return fig


def score_table(scores: dict, columns=None) -> pd.DataFrame:
    """One row per estimate of ``scores`` (keys of :data:`LABELS`), the score columns labelled."""
    table = pd.DataFrame(scores).T.rename(index=LABELS)
    return table[list(columns or SCORE_COLUMNS)].rename(columns=SCORE_COLUMNS).round(2)


def plot_flags(run, od, hallway_from: float):
    """The improved matcher along the walk: its flags, 1-σ along and across, the weight of points
    on walls across the hallway (against the matcher's threshold) and the estimated speed."""
    truth = relative(run.truth.poses[0], run.truth.poses)
    t = run.truth.times - run.truth.times[0]
    used, step_t = od.results[1:], t[1:]
    usable = np.array([r.usable for r in used])
    flag_x = np.array([r.usable and r.degenerate_x for r in used])
    flag_y = np.array([r.usable and r.degenerate_y for r in used])
    sigma = _sigmas(od)
    support = np.array(
        [
            np.nan
            if r.diagnostics is None or r.diagnostics.u_support is None
            else r.diagnostics.u_support
            for r in used
        ]
    )
    speed = np.hypot(*np.diff(od.poses[:, :2], axis=0).T) / np.diff(od.times)
    true_speed = np.hypot(*np.diff(truth[:, :2], axis=0).T) / np.diff(od.times)
    fig, axes = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    axes[0].fill_between(
        step_t, 0, flag_x, step="mid", color="tab:red", alpha=0.5, label="along (x)"
    )
    axes[0].fill_between(
        step_t,
        0,
        -flag_y.astype(float),
        step="mid",
        color="tab:blue",
        alpha=0.5,
        label="across (y)",
    )
    axes[0].plot(step_t[~usable], np.zeros((~usable).sum()), "kx", label="unusable match")
    axes[0].set_yticks([-1, 0, 1], ["across", "", "along"])
    axes[0].set_ylabel("flagged")
    axes[0].legend(loc="center left", fontsize=8)
    axes[0].set_title("The improved matcher along the walk: degeneracy flags (body axes)")
    for column, colour, label in ((0, "tab:red", "along (x)"), (1, "tab:blue", "across (y)")):
        finite = np.isfinite(sigma[:, column])
        axes[1].semilogy(
            step_t[finite],
            1000 * sigma[finite, column],
            ".",
            color=colour,
            markersize=3,
            label=label,
        )
        infinite = usable & ~finite
        axes[1].semilogy(
            step_t[infinite],
            np.full(infinite.sum(), 30.0),
            "|",
            color=colour,
            label=f"{label}: σ = ∞ (drawn at 30 mm)",
        )
    axes[1].set_ylabel("1-σ (mm)")
    axes[1].legend(loc="upper left", fontsize=8, ncols=2)
    axes[2].plot(step_t, support, ".", color="tab:red", markersize=3)
    threshold = HistogramMatcher().config.min_axis_support
    axes[2].axhline(threshold, color="k", linestyle=":", label="threshold")
    axes[2].set_ylabel("weight of points on\nwalls across x")
    axes[2].set_yscale("symlog", linthresh=1.0)
    axes[2].set_ylim(0, None)
    axes[2].legend(loc="upper right", fontsize=8)
    axes[3].plot(step_t, true_speed, color="k", linewidth=2, label="truth")
    axes[3].plot(step_t, speed, ".", color="tab:green", markersize=3, label="improved")
    axes[3].set_ylim(0, 2)
    axes[3].set_ylabel("speed (m/s)")
    axes[3].set_xlabel("time (s)")
    axes[3].legend(loc="upper right", fontsize=8)
    _shade_hallway(axes, hallway_from, t[-1])
    return fig


def flags_table(flags: dict) -> pd.DataFrame:
    """The improved matcher's flags on the walk (:func:`improved_flags`) for the page."""
    return (
        pd.Series(
            {
                "along flagged, in the hallway (share of steps)": flags["flag_along_share_hallway"],
                **{
                    f"… {band} down the hallway": share
                    for band, share in flags["flag_along_share_by_distance"].items()
                },
                "along flagged, in the room": flags["flag_along_share_room"],
                "across flagged, in the hallway": flags["flag_across_share_hallway"],
                "median 1-σ across, in the hallway (mm)": flags["sigma_across_median_mm"],
                "speed while flagged: median (m/s; truth 1.0)": flags["held_speed_median_mps"],
                "speed while flagged: σ (m/s)": flags["held_speed_spread_mps"],
                "unusable matches": flags["unusable"],
                "final position error (m)": flags["final_position_m"],
            }
        )
        .round(3)
        .to_frame("improved matcher, the walk")
    )


def plot_errors(run, estimates: dict, hallway_from: float):
    """Position and heading errors of each estimate along the walk, the hallway shaded."""
    t = run.truth.times - run.truth.times[0]
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for key, od in estimates.items():
        e = run_errors(od.times, od.poses, run.truth.times, run.truth.poses)
        axes[0].plot(
            t, np.hypot(e.error[:, 0], e.error[:, 1]), color=COLOURS[key], label=LABELS[key]
        )
        axes[1].plot(t, np.degrees(np.abs(e.error[:, 2])), color=COLOURS[key], label=LABELS[key])
    _shade_hallway(axes, hallway_from, t[-1])
    axes[0].set_ylabel("position error (m)")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[0].set_title("Errors along the walk (both paths start at the true first pose)")
    axes[1].set_ylabel("|heading error| (deg)")
    axes[1].set_yscale("symlog", linthresh=1.0)
    axes[1].set_xlabel("time (s)")
    return fig


# --- the filter settings (Fig 4.26) and the steady heading ---------------------------------------


@dataclass(frozen=True)
class WalkJob:
    """One walk of the filter comparison: the chapter's seed, the walk's number, where it ends,
    the filter settings and the heading's waver (degrees)."""

    seed: int
    trial: int
    end_y: float
    filters: tuple[int, ...] = (5, 10, 15, 20)
    weave_deg: float = 3.0


def walk_summary(run, estimates: dict) -> dict:
    """The scores and the path in the room's frame of each estimate of ``run``, and the speed the
    improved matcher carried while flagged."""
    return {
        "scores": {key: score(od, run) for key, od in estimates.items()},
        "paths": {key: compose(run.truth.poses[0], od.poses) for key, od in estimates.items()},
        "held_speed": flag_stats(estimates["improved"], run)["held_speed_median_mps"],
    }


def filter_estimates(run, filters, reuse: dict | None = None) -> dict:
    """Every filter setting and the improved matcher on ``run``; runs in ``reuse`` are taken as
    they are."""
    reuse = reuse or {}
    estimates = {}
    for setting in filters:
        key = f"thesis_f{setting}"
        estimates[key] = reuse[key] if key in reuse else thesis_run(run, setting)
    estimates["improved"] = reuse["improved"] if "improved" in reuse else improved_run(run)
    return estimates


def walk_trial(job: WalkJob) -> dict:
    """One worker's job: walk ``job.trial`` with fresh noise (stream ``[seed, 3, trial]``), every
    filter and the improved matcher on it; :func:`walk_summary` of the estimates."""
    walk = hallway_walk(weave_deg=job.weave_deg, end_y=job.end_y)
    run = simulate_walk(walk, np.random.default_rng([job.seed, 3, job.trial]))
    return walk_summary(run, filter_estimates(run, job.filters))


def filter_summary(walks: list[dict], filters) -> tuple[dict, pd.DataFrame, dict]:
    """The filter comparison over the walks (:func:`walk_summary` each, walk 0 first).

    Returns
    -------
    record : dict
        Mean and σ over walks of each :data:`FILTER_COLUMNS` score per estimate, the true
        progress, the improved matcher's carried speeds and final heading errors, and the filter
        settings ranked by RMS position error and by share of jumps.
    table : DataFrame
        Mean and σ per estimate, labelled.
    paths : dict
        The estimated paths in the room's frame per estimate, one per walk.
    """
    rows, paths = [], {}
    for trial, walk in enumerate(walks):
        for key, rec in walk["scores"].items():
            rows.append({"matcher": key, "trial": trial, **rec})
            paths.setdefault(key, []).append(walk["paths"][key])
    trials = pd.DataFrame(rows)
    keys = [f"thesis_f{s}" for s in filters] + ["improved"]
    summary = trials.groupby("matcher", sort=False)[FILTER_COLUMNS].agg(["mean", "std"])
    record = {
        key: {
            column: {
                "mean": float(summary.loc[key, (column, "mean")]),
                "std": float(summary.loc[key, (column, "std")]),
            }
            for column in FILTER_COLUMNS
        }
        for key in keys
    }
    record["true_progress_m"] = float(trials["true_progress_m"].mean())
    record["improved_held_speed_mps"] = [walk["held_speed"] for walk in walks]
    record["improved_final_heading_deg"] = trials.loc[
        trials["matcher"] == "improved", "final_heading_deg"
    ].tolist()
    for column in ("rms_position_m", "jump_share_hallway"):
        order = summary.loc[keys[:-1], (column, "mean")].sort_values().index
        record[f"ranking_by_{column}"] = [int(k.removeprefix("thesis_f")) for k in order]
    table = summary.rename(
        index=LABELS | {f"thesis_f{s}": f"thesis-exact, filter {s}" for s in filters}
    ).rename(columns=SCORE_COLUMNS | {"rms_position_m": "RMS position error (m)"}, level=0)
    return record, table.round(2), paths


def plot_filter_paths(walk: Trajectory2D, paths: dict, end_y: float):
    """Fig 4.26: the estimated paths of every walk per setting, in the room's frame."""
    keys = list(paths)
    trials = len(paths[keys[0]])
    fig, axes = plt.subplots(1, len(keys), figsize=(3.0 * len(keys), 6.5), sharey=True)
    for ax, key in zip(axes, keys, strict=True):
        plot_scene(ant(), ax, linewidth=1.0)
        ax.plot(walk.poses[:, 0], walk.poses[:, 1], color="k", linewidth=2, label="truth")
        for i, p in enumerate(paths[key]):
            ax.plot(
                p[:, 0],
                p[:, 1],
                color="tab:red",
                linewidth=0.8,
                label="estimates" if i == 0 else None,
            )
        ax.set_xlim(12, 30)
        ax.set_ylim(end_y - 4, 20)
        ax.set_title(key.replace("thesis_f", "thesis-exact, filter ") if key != "improved" else key)
    axes[0].legend(loc="lower left", fontsize=8)
    fig.suptitle(
        "Fig 4.26 — estimated paths down the hallway, "
        f"{trials} walk{'s' * (trials > 1)} per setting"
    )
    return fig


def steady_trial(job: WalkJob) -> list[dict]:
    """One worker's job: filters 10 and 15 on steady walk ``job.trial`` (stream
    ``[seed, 4, trial]``), their scores."""
    walk = hallway_walk(weave_deg=job.weave_deg, end_y=job.end_y)
    run = simulate_walk(walk, np.random.default_rng([job.seed, 4, job.trial]))
    return [{"matcher": f"thesis_f{s}", **score(thesis_run(run, s), run)} for s in (10, 15)]


def steady_summary(rows_per_walk: list[list[dict]]) -> pd.DataFrame:
    """Mean over the steady walks of progress, largest backward movement and share of jumps."""
    rows = [row for rows in rows_per_walk for row in rows]
    return (
        pd.DataFrame(rows)
        .groupby("matcher")[["progress_m", "max_backward_m", "jump_share_hallway"]]
        .mean()
    )


# --- the plain hallway -------------------------------------------------------------------------


def plain_hallway(rng: np.random.Generator, quick: bool) -> dict:
    """The built-in ``hallway`` scene and ``hallway-walk`` (its first 20 s when ``quick``),
    matched by the thesis-exact matcher at filters 10 and 15 and the improved one.

    Returns
    -------
    dict
        :func:`score` of each estimate; the improved one's with its share of flagged hallway
        steps and the speed it carried while flagged (:func:`flag_stats`).
    """
    walk = builtin_trajectory("hallway-walk")
    if quick:
        walk = walk.resample(walk.times[walk.times <= 20.0])
    run = simulate_run(builtin_scene("hallway"), walk, ld_oem(), noise_sigma=NOISE, rng=rng)
    estimates = walk_estimates(run)
    scores = {key: score(od, run) for key, od in estimates.items()}
    flags = flag_stats(estimates["improved"], run)
    scores["improved"].update(
        {key: flags[key] for key in ("flag_along_share_hallway", "held_speed_median_mps")}
    )
    return scores


def plain_table(scores: dict) -> pd.DataFrame:
    """The plain hallway's scores (:func:`plain_hallway`) for the page."""
    columns = [
        "true_progress_m",
        "progress_m",
        "flipped_share_hallway",
        "final_position_m",
        "flag_along_share_hallway",
        "held_speed_median_mps",
    ]
    names = SCORE_COLUMNS | {
        "flag_along_share_hallway": "along flagged (share of steps)",
        "held_speed_median_mps": "speed while flagged (m/s; truth 1.0)",
    }
    return pd.DataFrame(scores).T.rename(index=LABELS)[columns].rename(columns=names).round(2)


# --- thesis vs ours ----------------------------------------------------------------------------


def _low_note(filters_record: dict, filters) -> tuple[int, str]:
    worst = filters_record["ranking_by_jump_share_hallway"][-1]
    return worst, ", as the thesis found the low settings worst" if worst == min(filters) else ""


def comparison_table(results: dict, trials: int, filters) -> pd.DataFrame:
    """Thesis against ours, one row per figure of the hallway section and one for the improved
    matcher, from the chapter's ``results`` (keys ``pair``, ``filters``, ``improved_flags``)."""
    p, f, flags = results["pair"], results["filters"], results["improved_flags"]
    worst, low_note = _low_note(f, filters)
    rows = [
        [
            "Fig 4.23: angle correlation in a hallway",
            "'an excellent correlation spike'",
            f"half-height width {p['rotation_half_width_deg']:.1f}°; a twin at "
            f"180° of {100 * p['rotation_twin_ratio']:.0f}% of its height",
            "the thesis does not mention the twin; searching every rotation, the thesis-exact "
            f"matcher has its heading turned round for "
            f"{100 * f['thesis_f15']['flipped_share_hallway']['mean']:.0f}% of the hallway "
            "(filter 15)",
        ],
        [
            "Fig 4.24: translation along the hallway",
            "'the bad direction'",
            f"flat: contrast {p['along_contrast']:.2f}; the maximum lands anywhere in ±2 m",
            "same",
        ],
        [
            "Fig 4.25: translation across the hallway",
            "'the good direction'",
            f"contrast {p['across_contrast']:.2f}, half-height width "
            f"{p['across_half_width_cm']:.0f} cm, rivals at ±1 m",
            "same; the rivals are the 3 m hallway wrapped in the 4 m window",
        ],
        [
            "Fig 4.26: best filter settings",
            "10 and 15",
            "fewest jumps: "
            + ", ".join(str(v) for v in f["ranking_by_jump_share_hallway"])
            + "; lowest RMS error: "
            + ", ".join(str(v) for v in f["ranking_by_rms_position_m"])
            + f" ({trials} walks)",
            f"{worst} jumps most{low_note}; the others differ by less than their spread over walks",
        ],
        [
            "Fig 4.26: a backwards movement",
            "'a backwards movement' in part of the first hallway",
            f"largest backward movement {f['thesis_f15']['max_backward_m']['mean']:.1f} m "
            f"(filter 15) and {f['thesis_f10']['max_backward_m']['mean']:.1f} m (filter 10), "
            f"mean of {trials} walks",
            "reproduced: jumps of the flat correlation's maximum, either way, and a heading turned "
            "round; none with a steady heading",
        ],
        [
            "(beyond the thesis) the improved matcher",
            "—",
            f"along flagged on {100 * flags['flag_along_share_hallway']:.0f}% of hallway steps, "
            f"across on {100 * flags['flag_across_share_hallway']:.0f}%; final error "
            f"{f['improved']['final_position_m']['mean']:.1f} m vs "
            f"{f['thesis_f15']['final_position_m']['mean']:.1f} m (thesis-exact, filter 15)",
            "the along-hallway position is extrapolated at the last measured speed, not measured",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction_rows(results: dict, walk_length: float, trials: int, filters) -> list[dict]:
    """The chapter's rows of the book's reproduction table (Fig 4.23–4.26), from ``results``
    (keys ``pair`` and ``filters``) and the walk's length (m)."""
    ref = "Fig 4.23–4.26"
    p, fr = results["pair"], results["filters"]
    worst, low_note = _low_note(fr, filters)
    return [
        reproduction_row(
            ref,
            "the ANT Center's hallways, walked with a cart",
            "real scans along four hallways",
            f"a simulated {walk_length:.0f} m walk down the ant layout's hallway, ±3° heading "
            "waver, 2 cm noise",
            "stand-in",
            "our layout has one hallway; the walk goes down it",
        ),
        reproduction_row(
            ref,
            "angle correlation in a hallway (Fig 4.23)",
            "an excellent correlation spike",
            f"half-height width {p['rotation_half_width_deg']:.1f}°; a twin half a turn away at "
            f"{100 * p['rotation_twin_ratio']:.0f}% of its height",
            "reproduced",
            "the thesis does not mention the twin, which a search over every rotation can take",
        ),
        reproduction_row(
            ref,
            "translation correlation along the hallway (Fig 4.24)",
            "the bad direction: nothing to correlate",
            f"flat: contrast {p['along_contrast']:.2f}, best rival "
            f"{100 * p['along_rival_ratio']:.0f}% of the peak",
            "reproduced",
        ),
        reproduction_row(
            ref,
            "translation correlation across the hallway (Fig 4.25)",
            "the good direction: a clear peak",
            f"contrast {p['across_contrast']:.2f}, "
            f"half-height width {p['across_half_width_cm']:.0f} cm",
            "reproduced",
        ),
        reproduction_row(
            ref,
            "best filter settings on the hallway walk (Fig 4.26)",
            "10 and 15",
            "fewest jumps: "
            + ", ".join(str(v) for v in fr["ranking_by_jump_share_hallway"])
            + f" (of {len(filters)} settings, {trials} walks)",
            "reproduced" if set(fr["ranking_by_jump_share_hallway"][:2]) == {10, 15} else "differs",
            f"{worst} jumps most{low_note}, but the others differ by less than their spread "
            "over walks, and all of them stall in the hallway",
        ),
        reproduction_row(
            ref,
            "a backwards movement down the hallway (Fig 4.26)",
            "a backwards movement while the cart moved steadily forward",
            f"{fr['thesis_f15']['max_backward_m']['mean']:.1f} m back (filter 15), "
            f"{fr['thesis_f10']['max_backward_m']['mean']:.1f} m (filter 10), "
            f"mean of {trials} walks",
            "reproduced",
            "from jumps of the flat correlation's maximum and headings turned round by the twin "
            "spike; with a steady heading it shrinks to centimetres",
        ),
    ]
