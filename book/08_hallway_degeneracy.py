# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Down a hallway: degeneracy
#
# The last experiment of the thesis's chapter 4 ("Hallway Data Collection and Results") walks the
# scanner on a cart through the hallways outside the ANT Center. A hallway is the classic hard
# case of scan matching: "a laser scanner is able to measure numerous points in the walls parallel
# to its movement while traversing the hallway positioning the vehicle between these walls well,
# but it is unable to measure the wall perpendicular providing the movement information of
# movement down the hallway". The thesis shows three things on one pair of hallway scans — an
# angle correlation with "an excellent correlation spike" (Fig 4.23), a translation correlation
# along the hallway with nothing to go on (Fig 4.24, "the bad direction") and one across it that
# is sharp (Fig 4.25, "the good direction") — and then the estimated path for four filter
# settings (Fig 4.26): "as expected the filter settings of 10 and 15 perform the best", and "at
# one portion of the first hallway traveled the scans estimated a backwards movement when a
# fairly consistent forward motion was used for the duration of the hallway". The transcription
# stops in the middle of the next sentence ("This coincides with a portion of the ..."), so the
# thesis's own explanation of the backwards movement is not available to us.
#
# This chapter repeats the pair and the walk, finds where the backwards movement comes from, and
# shows what the improved matcher does instead: it flags the direction along the hallway as
# degenerate, reports an infinite uncertainty there, and the odometry carries the last velocity
# through (a constant-velocity extrapolation) rather than believing a flat correlation.
#
# What stands in for what:
#
# * **The ANT Center's hallways** are the hallway of the `ant` layout (chapter 1): 3 m wide,
#   outside the room's 2 m door, running 100 m both ways; its far ends lie at the LD-OEM 1000's
#   100 m range, so once the door is behind, nothing but the two long walls is in view. The thesis
#   walked around four hallways; our layout has one, so the walk goes down it.
# * **The cart walk** is a simulated walk at 1 m/s from the room's north arm through the door and
#   35 m down the hallway, 1.2 m from its west wall, with the cart's heading wavering by ±3°
#   (period 3 s) about the direction of travel, as a cart pushed by hand does; 2 cm range noise,
#   10 Hz, each beam cast from the pose at its own time (as a real scanner on a moving cart).
# * **The thesis's estimator** is `ThesisHistogramMatcher` with the thesis's odometry (each scan
#   against the previous one, no prediction); the improved one is `HistogramMatcher` with the
#   package's default odometry (prediction, keyframes, in-scan motion compensation).
# * **A hallway with its ends in view**: the plain `hallway` scene (100 m × 2.5 m) with the
#   built-in `hallway-walk`, where both end walls stay within range.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
TRIALS = 6
PAIR_DRAWS = 60
FILTERS = [5, 10, 15, 20]
WORKERS = 2  # the walks run side by side, one per process
RESULTS_DIR = "../build/full/results"

# %%
import concurrent.futures
import math
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.metrics import run_errors
from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.frames import compose, relative, rotation_2d, wrap_angle
from ladar_core.matchers import HistogramMatcher, ThesisHistogramMatcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.plotting import centred_correlation, plot_scene, plot_thesis_match, use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run, simulate_scan
from ladar_core.sim.trajectory import Trajectory2D, builtin_trajectory

use_book_style()
started = time.perf_counter()
if QUICK:
    TRIALS, PAIR_DRAWS = 1, 10
results = {"seed": SEED, "quick": QUICK, "trials": TRIALS, "filters": FILTERS}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")
NOISE = 0.02
LANE_X = 22.2  # 1.2 m from the hallway's west wall (x = 21), 1.8 m from its east wall
WALK_END_Y = -8.0 if QUICK else -23.0  # 20 m or 35 m down the hallway from the door's centre
THESIS_ODOMETRY = OdometryConfig.for_matcher("thesis")
JUMP = 0.3  # m: a step along the path this far from the true 0.10 m (either way) is a jump
HALLWAY_Y = 11.0  # m: south of this the walk is round the turn and in the hallway (the plain
#                   hallway scene lies wholly south of it)


def seeded(*key):
    """An independent seeded stream per use, so that QUICK in one place changes no other."""
    return np.random.default_rng([SEED, *key])


def hallway_walk(weave_deg=3.0, end_y=WALK_END_Y, speed=1.0, radius=1.0, rate=100.0):
    """The cart walk: east along y = 12 through the door, a quarter turn, south down the hallway.

    The heading wavers by ``weave_deg`` (period 3 s) about the direction of travel.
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


def along_track(estimate, truth):
    """Progress of an estimate along the true path: each estimated step projected on the true
    step's direction, summed (m). Also the steps and the drop below the best progress so far."""
    true_steps = np.diff(truth[:, :2], axis=0)
    direction = true_steps / np.maximum(np.linalg.norm(true_steps, axis=1, keepdims=True), 1e-12)
    steps = np.sum(np.diff(estimate[:, :2], axis=0) * direction, axis=1)
    progress = np.concatenate([[0.0], np.cumsum(steps)])
    return progress, steps, np.maximum.accumulate(progress) - progress


def score(od, run):
    """The numbers of one run: progress, backward movement, jumps, heading flips, errors."""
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


def flag_stats(od, run):
    """The improved matcher's flags along a run, and the speed the odometry carries while the
    axis along the hallway is flagged."""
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
        "flag_along_share_hallway": float(flag_x[hall & usable].mean()),
        "flag_across_share_hallway": float(flag_y[hall & usable].mean()),
        "flag_along_share_room": float(flag_x[~hall & usable].mean())
        if np.any(~hall & usable)
        else math.nan,
        "flag_along_share_by_distance": {
            label: float(flag_x[(down >= lo) & (down < hi) & usable].mean())
            if np.any((down >= lo) & (down < hi) & usable)
            else math.nan
            for label, (lo, hi) in bands.items()
        },
        "held_speed_median_mps": float(np.median(speed[held])) if held.any() else math.nan,
        "held_speed_spread_mps": float(np.std(speed[held])) if held.any() else math.nan,
        "unusable": od.n_unusable,
        "unusable_failures": {code.value: n for code, n in od.failures.most_common()},
    }


def shade_hallway(axes):
    """Grey the time the walk spends in the hallway on axes whose x axis is time."""
    for ax in np.ravel(axes):
        ax.axvspan(door_time, walk.duration, color="0.9", zorder=0)


def thesis_run(run, setting):
    return run_odometry(run.scans, ThesisHistogramMatcher(filter_setting=setting), THESIS_ODOMETRY)


walk = hallway_walk()
door_time = float(walk.times[np.argmax(walk.poses[:, 1] < 11.0)])  # round the turn, heading south
print(
    f"the walk: {walk.path_length:.1f} m in {walk.duration:.1f} s, "
    f"in the hallway heading south from t = {door_time:.1f} s"
)

# %% [markdown]
# ## The hallway and the walk

# %%
pose_pair = np.array([LANE_X, -1.0, -0.5 * math.pi])  # 12 m down the hallway, facing south
ax = plot_scene(ant)
ax.plot(walk.poses[:, 0], walk.poses[:, 1], color="tab:blue", label="the cart walk")
ax.plot(*walk.poses[0, :2], "o", color="tab:blue", label="start")
ax.plot(*pose_pair[:2], "v", color="tab:red", label="the pair of Fig 4.23–4.25")
ax.set_xlim(12, 27)
ax.set_ylim(WALK_END_Y - 3, 16)
ax.legend(loc="lower left", fontsize=8)
ax.set_title("The ant layout's hallway (x 21–24 m) and the walk down it")
plt.show()

# %% [markdown]
# The walk leaves the room through the door in its east wall (y 11–13 m), turns south and goes
# down the hallway. For the first few metres the door and the room behind it stay in view behind
# the cart; farther on the scanner sees two parallel walls and nothing across them.
#
# ## One pair in the hallway (Fig 4.23–4.25)
#
# Two scans 12 m south of the door, one 10 Hz step apart: 10 cm down the hallway and a turn of
# 0.3° (the cart's waver). The thesis-exact matcher with filter 15 draws its ten steps; the
# improved matcher's correlations (green) are drawn over them. The improved matcher gets no prior
# here, so its search is centred on zero motion. On a flat correlation two samples often tie for
# the maximum, which the thesis-exact matcher rejects as unusable ("not appropriate to include as
# an update"); we draw the noise until a match completes, and count the ties further below.

# %%
motion_pair = np.array([0.10, 0.0, math.radians(0.3)])
thesis15 = ThesisHistogramMatcher(filter_setting=15)
improved = HistogramMatcher()
rng = seeded(1)
pair_draw, pair_thesis = 0, None
while pair_draw < 20 and (pair_thesis is None or not pair_thesis.usable):
    pair_draw += 1  # the first draw whose thesis-exact match completes (no tied maxima)
    scan_a = simulate_scan(ant, ld_oem, pose_pair, noise_sigma=NOISE, rng=rng)
    scan_b = simulate_scan(ant, ld_oem, compose(pose_pair, motion_pair), noise_sigma=NOISE, rng=rng)
    pair_thesis = thesis15.match(scan_a, scan_b)
pair_improved = improved.match(scan_a, scan_b)
print(f"noise draw {pair_draw}: the first on which the thesis-exact match completes its ten steps")
axes = plot_thesis_match(pair_thesis, truth=motion_pair, overlay=pair_improved)
axes[0, 0].set_title("Fig 4.23 — angle histograms (filter 15)")
axes[1, 0].set_title("Fig 4.24 — x histograms: along the hallway")
axes[2, 0].set_title("Fig 4.25 — y histograms: across the hallway")
axes[0, 0].figure.suptitle(
    "A pair 12 m down the hallway, 10 cm and 0.3° apart: the thesis-exact steps"
)
axes[0, 0].figure.tight_layout()
plt.show()


def peak_shape(curve, bin_width, away):
    """Of a correlation's highest peak: its width at half its height above the median (in the
    unit of ``bin_width``), its contrast 1 - median / maximum (0: flat), and the highest value
    more than ``away`` from it as a share of the peak (the best rival)."""
    shifts, values = centred_correlation(curve, bin_width)
    top, floor = values.max(), np.median(values)
    k = int(np.argmax(values))
    below = np.flatnonzero(values < 0.5 * (top + floor))
    left = below[below < k].max(initial=-1)
    right = below[below > k].min(initial=values.size)
    span = shifts[-1] - shifts[0] + bin_width
    distance = np.abs((shifts - shifts[k] + span / 2) % span - span / 2)
    return (right - left - 1) * bin_width, 1.0 - floor / top, values[distance > away].max() / top


d = pair_thesis.diagnostics
angle_bin = math.degrees(d.angle_bin)
shifts_deg, rotation = centred_correlation(d.rotation_correlation, angle_bin)
twin = rotation[np.abs(shifts_deg) > 170].max() / rotation.max()
shape = {
    "rotation": peak_shape(d.rotation_correlation, angle_bin, 10.0),
    "along": peak_shape(d.x_correlation, 1.0, 10.0),
    "across": peak_shape(d.y_correlation, 1.0, 10.0),
}
sigma_pair = np.sqrt(np.diag(pair_improved.covariance))
results["pair"] = {
    "truth": motion_pair,
    "noise_draw": pair_draw,
    "thesis_pose": pair_thesis.pose,
    "alpha_deg": math.degrees(d.alpha),
    "rotation_half_width_deg": shape["rotation"][0],
    "rotation_twin_ratio": twin,
    "along_contrast": shape["along"][1],
    "across_contrast": shape["across"][1],
    "along_half_width_cm": shape["along"][0],
    "across_half_width_cm": shape["across"][0],
    "along_rival_ratio": shape["along"][2],
    "across_rival_ratio": shape["across"][2],
    "improved_pose": pair_improved.pose,
    "improved_degenerate": [pair_improved.degenerate_x, pair_improved.degenerate_y],
    "improved_sigma_mm": 1000 * sigma_pair[:2],
    "improved_support": {
        "along": pair_improved.diagnostics.u_support,
        "across": pair_improved.diagnostics.v_support,
    },
}
truth_aligned = 100 * rotation_2d(-d.alpha) @ motion_pair[:2]
pd.DataFrame(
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
            f"{math.degrees(pair_thesis.pose[2]):.1f}°",
            f"{100 * d.aligned_translation[0]:.0f} cm",
            f"{100 * d.aligned_translation[1]:.0f} cm",
        ],
        "truth": [
            f"{math.degrees(motion_pair[2]):.1f}°",
            f"{truth_aligned[0]:.0f} cm",
            f"{truth_aligned[1]:.0f} cm",
        ],
    }
).set_index("correlation")

# %% [markdown]
# Top: nearly all points lie on the two long walls, so the angle histograms are two spikes 180°
# apart, and their correlation is the sharp spike of Fig 4.23 — at the true turn and, almost as
# tall (the table's best rival), half a turn away: a hallway looks much the same turned round.
# Middle: along the hallway the wall points spread evenly over the 4 m window, the histograms are
# flat and so is their correlation (a contrast of a few per cent, a rival as tall as the peak):
# its maximum is wherever the noise puts it. Bottom: across the hallway each wall is one spike,
# and the correlation has a sharp peak on the truth, with rivals of about half its height at
# ±1 m, where the 3 m wide hallway wraps round the 4 m window (scan 2's east wall falls on scan
# 1's west wall).
#
# The improved matcher's green curves agree on the rotation and across the hallway. Along it, it
# uses only points on walls *across* that direction and finds almost none: the axis is
# degenerate. It says so instead of guessing:

# %%
pd.DataFrame(
    {
        "along the hallway (body x)": [
            f"{pair_improved.diagnostics.u_support:.1f}",
            pair_improved.degenerate_x,
            "∞" if not np.isfinite(sigma_pair[0]) else f"{1000 * sigma_pair[0]:.2f}",
            f"{100 * pair_improved.pose[0]:.1f}",
        ],
        "across it (body y)": [
            f"{pair_improved.diagnostics.v_support:.1f}",
            pair_improved.degenerate_y,
            "∞" if not np.isfinite(sigma_pair[1]) else f"{1000 * sigma_pair[1]:.2f}",
            f"{100 * pair_improved.pose[1]:.2f}",
        ],
    },
    index=[
        "points on walls across the axis (weight)",
        "flagged degenerate",
        "1-σ from the covariance (mm)",
        "estimate (cm; truth 10 and 0)",
    ],
)

# %% [markdown]
# Across the hallway the improved matcher is good to a fraction of a millimetre. Along it, it
# reports no information (σ = ∞) and keeps the prior's value — zero motion here, 10 cm off — but
# it says it does not know, and in the odometry below the prior is the last velocity. Repeating
# the pair with fresh noise shows how often each outcome happens:

# %%
rng = seeded(2)
draws = [
    (
        simulate_scan(ant, ld_oem, pose_pair, noise_sigma=NOISE, rng=rng),
        simulate_scan(ant, ld_oem, compose(pose_pair, motion_pair), noise_sigma=NOISE, rng=rng),
    )
    for _ in range(PAIR_DRAWS)
]
outcome = []
for a, b in draws:
    rt, ri = thesis15.match(a, b), improved.match(a, b)
    outcome.append(
        {
            "thesis_usable": rt.usable,
            "thesis_turn_error_deg": math.degrees(wrap_angle(rt.pose[2] - motion_pair[2])),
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
results["pair_draws"] = {
    "draws": PAIR_DRAWS,
    "thesis_unusable": int((~outcome["thesis_usable"]).sum()),
    "thesis_half_turn": int(half_turn.sum()),
    "thesis_right_turn": int(right_turn.sum()),
    "thesis_along_error_median_cm": float(np.median(along_error)),
    "thesis_along_error_over_30cm": int(np.sum(along_error > 100 * JUMP)),
    "thesis_across_error_median_cm": float(np.median(np.abs(outcome["thesis_dy_cm"][right_turn]))),
    "improved_flag_x": int(outcome["improved_flag_x"].sum()),
    "improved_flag_y": int(outcome["improved_flag_y"].sum()),
    "improved_across_error_median_cm": float(np.nanmedian(np.abs(outcome["improved_dy_cm"]))),
}
pd.Series(
    {
        "thesis-exact: unusable (tied maxima)": results["pair_draws"]["thesis_unusable"],
        "thesis-exact: turned by half a turn": results["pair_draws"]["thesis_half_turn"],
        "thesis-exact: turn right to a bin": results["pair_draws"]["thesis_right_turn"],
        "… of those: median |along error| (cm)": round(along_error.median(), 1),
        "… of those: along error over 30 cm": results["pair_draws"]["thesis_along_error_over_30cm"],
        "… of those: median |across error| (cm)": round(
            results["pair_draws"]["thesis_across_error_median_cm"], 1
        ),
        "improved: along flagged": results["pair_draws"]["improved_flag_x"],
        "improved: across flagged": results["pair_draws"]["improved_flag_y"],
        "improved: median |across error| (cm)": round(
            results["pair_draws"]["improved_across_error_median_cm"], 3
        ),
    }
).to_frame(f"of {PAIR_DRAWS} noise draws")

# %% [markdown]
# Whenever the thesis-exact matcher gets the turn right it gets the shift across the hallway to
# about its 1 cm bin, and along the hallway it is off by the table's median, now and then by tens
# of centimetres, in either direction: the flat correlation's highest sample can be anywhere in
# the ±2 m window. The half turn is a real candidate (the twin peak); the table counts how often
# the noise lets it win on this pair. The improved matcher flags the along-hallway axis in most
# draws (in the others its refinement found a trace of information along the hallway and used
# it) and never the cross axis, and its rotation search is held to ±30° about the prior, so the
# half turn is never a candidate.
#
# ## Down the hallway: the backwards movement
#
# The whole walk, matched scan by scan by the thesis-exact matcher at filters 10 and 15, and by
# the improved matcher with the package's odometry. The first figure shows how far along the
# true path each estimate has got (each estimated step projected on the direction of the true
# one, summed): the truth rises at 1 m/s throughout.

# %%
run = simulate_run(ant, walk, ld_oem, noise_sigma=NOISE, rng=seeded(3, 0))
truth = relative(run.truth.poses[0], run.truth.poses)
t = run.truth.times - run.truth.times[0]
main = {
    "thesis_f10": thesis_run(run, 10),
    "thesis_f15": thesis_run(run, 15),
    "improved": run_odometry(run.scans, improved),
}
LABELS = {
    "thesis_f10": "thesis-exact, filter 10",
    "thesis_f15": "thesis-exact, filter 15",
    "improved": "improved",
}
COLOURS = {"thesis_f10": "tab:orange", "thesis_f15": "tab:red", "improved": "tab:green"}
main_scores = {key: score(od, run) for key, od in main.items()}
fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
axes[0].plot(t, along_track(truth, truth)[0], color="k", linewidth=2, label="truth")
for key, od in main.items():
    axes[0].plot(t, along_track(od.poses, truth)[0], color=COLOURS[key], label=LABELS[key])
    heading_error = np.degrees(wrap_angle(od.poses[:, 2] - truth[:, 2]))
    axes[1].plot(t, heading_error, ".", color=COLOURS[key], markersize=2, label=LABELS[key])
progress15, _, drop15 = along_track(main["thesis_f15"].poses, truth)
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
shade_hallway(axes)
axes[0].set_ylabel("progress along the true path (m)")
axes[0].legend(loc="upper left", fontsize=8)
axes[0].set_title("How far along the walk each estimate gets (grey: in the hallway)")
axes[1].set_ylabel("heading error (deg)")
axes[1].set_xlabel("time (s)")
axes[1].set_yticks([-180, -90, 0, 90, 180])
axes[1].legend(loc="center left", fontsize=8, markerscale=4)
plt.show()
results["walk"] = {
    "duration_s": float(t[-1]),
    "door_time_s": door_time,
    "scans": len(run.scans),
    **main_scores,
}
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
pd.DataFrame(main_scores).T.rename(index=LABELS)[list(SCORE_COLUMNS)].rename(
    columns=SCORE_COLUMNS
).round(2)

# %% [markdown]
# Read the top panel from the left. In the room all three estimates follow the truth. Past the
# door (grey) the thesis-exact estimates stop following it: their along-hallway correlation is
# the flat curve of Fig 4.24, and each step's estimate is wherever its noisy maximum falls — most
# often near zero motion, now and then tens of centimetres to two metres away, in either
# direction and on this walk mostly backwards (the table's jumps). The estimates stall, metres
# into the hallway, and wander; a run
# of backward jumps carries them back up the hallway (the red arrow) while the cart keeps walking
# forward — the thesis's "backwards movement when a fairly consistent forward motion was used".
# The lower panel adds the second effect: at times the heading error is 180°, because the
# thesis-exact matcher, searching every rotation, took the half-turn peak of Fig 4.23; while it
# is turned round, every step is added to the path backwards.
#
# The improved matcher never takes the half turn (its rotation search is bounded by what a cart
# can turn between two scans), and down the hallway its progress rises at a constant rate: it is
# not measuring the motion along the hallway there, it is carrying a velocity forward. How close
# that rate is to the truth depends on the last steps it measured as the door receded. The next
# figure shows the flags that decide this.
#
# ## What the improved matcher reports, and what the odometry does

# %%
od = main["improved"]
used = od.results[1:]
step_t = t[1:]
usable = np.array([r.usable for r in used])
flag_x = np.array([r.usable and r.degenerate_x for r in used])
flag_y = np.array([r.usable and r.degenerate_y for r in used])
sigma = np.array([np.sqrt(np.diag(r.covariance))[:2] if r.usable else [np.nan] * 2 for r in used])


def u_support(result):
    """The weight of walls across the main direction behind a match (NaN for a match that
    stopped before the translation step)."""
    d = result.diagnostics
    return np.nan if d is None or d.u_support is None else d.u_support


support = np.array([u_support(r) for r in used])
speed = np.hypot(*np.diff(od.poses[:, :2], axis=0).T) / np.diff(od.times)
true_speed = np.hypot(*np.diff(truth[:, :2], axis=0).T) / np.diff(od.times)

fig, axes = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
axes[0].fill_between(step_t, 0, flag_x, step="mid", color="tab:red", alpha=0.5, label="along (x)")
axes[0].fill_between(
    step_t, 0, -flag_y.astype(float), step="mid", color="tab:blue", alpha=0.5, label="across (y)"
)
axes[0].plot(step_t[~usable], np.zeros((~usable).sum()), "kx", label="unusable match")
axes[0].set_yticks([-1, 0, 1], ["across", "", "along"])
axes[0].set_ylabel("flagged")
axes[0].legend(loc="center left", fontsize=8)
axes[0].set_title("The improved matcher along the walk: degeneracy flags (body axes)")
for column, colour, label in ((0, "tab:red", "along (x)"), (1, "tab:blue", "across (y)")):
    finite = np.isfinite(sigma[:, column])
    axes[1].semilogy(
        step_t[finite], 1000 * sigma[finite, column], ".", color=colour, markersize=3, label=label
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
axes[2].axhline(improved.config.min_axis_support, color="k", linestyle=":", label="threshold")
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
shade_hallway(axes)
plt.show()

in_hall = (step_t >= door_time) & usable
errors = run_errors(od.times, od.poses, run.truth.times, run.truth.poses).summary()
results["improved_flags"] = {
    **flag_stats(od, run),
    "sigma_across_median_mm": float(np.nanmedian(1000 * sigma[in_hall, 1])),
    "final_position_m": errors["final_position_m"],
    "final_heading_deg": errors["final_heading_deg"],
}
flags = results["improved_flags"]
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
).round(3).to_frame("improved matcher, the walk")

# %% [markdown]
# From the top: the flag along the hallway comes on near the door and, a few metres further
# down, stays on; the flag across never does. The uncertainty along the hallway (red, second
# panel) grows while the door recedes — the matcher knows its along-hallway number is getting
# worse — and becomes infinite with the flag; across the hallway it stays near a millimetre. The
# third panel is the reason: the weight of points on walls *across* the x axis, which falls below
# the matcher's threshold. In the last panel, while the flag is on, the estimated speed is
# constant: each flagged match keeps the prior along the hallway, the prior is the odometry's
# constant-velocity prediction, and so the velocity of the last steps measured before the flag is
# carried on. Those steps were measured on the last, weakest evidence (their σ is the largest of
# the walk), so the carried speed is off by the table's amount, and the error grows with it for
# as long as the hallway lasts. (Matches listed as unusable got the prediction as well; their
# reasons are in the results.) Had the cart slowed down in the hallway the estimate would not
# have noticed either: the flag and the infinite σ are what a filter fusing another sensor (a
# wheel odometer, an INS) needs in order to take the along-track position from it instead.
#
# ## Errors along the run

# %%
fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
for key, od_ in main.items():
    e = run_errors(od_.times, od_.poses, run.truth.times, run.truth.poses)
    axes[0].plot(t, np.hypot(e.error[:, 0], e.error[:, 1]), color=COLOURS[key], label=LABELS[key])
    axes[1].plot(t, np.degrees(np.abs(e.error[:, 2])), color=COLOURS[key], label=LABELS[key])
shade_hallway(axes)
axes[0].set_ylabel("position error (m)")
axes[0].legend(loc="upper left", fontsize=8)
axes[0].set_title("Errors along the walk (both paths start at the true first pose)")
axes[1].set_ylabel("|heading error| (deg)")
axes[1].set_yscale("symlog", linthresh=1.0)
axes[1].set_xlabel("time (s)")
plt.show()

# %% [markdown]
# The thesis-exact position errors grow at about the walking speed once the estimates stall, and
# their heading error sits at 180° for part of the hallway; the improved matcher's heading stays
# within a fraction of a degree, and its position error grows only with the difference between
# the carried speed and the true one.
#
# ## Filter settings compared (Fig 4.26)
#
# Fig 4.26 processes one hallway walk at four filter settings. We walk the same path with fresh
# noise several times, run the thesis-exact matcher at filters 5, 10, 15 and 20 on each, and the
# improved matcher beside them; the paths are drawn in the room's frame. The walks, here and in
# the next section, are independent: they run side by side in `WORKERS` worker processes forked
# from this one.


# %%
def walk_trial(trial: int) -> dict:
    """Every filter and the improved matcher on walk ``trial`` (one worker's job): the scores and
    the path in the room's frame of each, and the speed the improved matcher carried. Walk 0 is
    the one above; its runs at filters 10 and 15 and with the improved matcher are reused."""
    r_ = (
        run
        if trial == 0
        else simulate_run(ant, walk, ld_oem, noise_sigma=NOISE, rng=seeded(3, trial))
    )
    estimates = {}
    for setting in FILTERS:
        key = f"thesis_f{setting}"
        estimates[key] = main[key] if trial == 0 and key in main else thesis_run(r_, setting)
    estimates["improved"] = main["improved"] if trial == 0 else run_odometry(r_.scans, improved)
    return {
        "scores": {key: score(od_, r_) for key, od_ in estimates.items()},
        "paths": {key: compose(r_.truth.poses[0], od_.poses) for key, od_ in estimates.items()},
        "held_speed": flag_stats(estimates["improved"], r_)["held_speed_median_mps"],
    }


order = [*range(1, TRIALS), 0]  # walk 0 reuses three runs: the shortest job, last
with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    walks = dict(zip(order, pool.map(walk_trial, order), strict=True))
rows, paths, held_speeds = [], {}, []
for trial in range(TRIALS):
    for key, rec in walks[trial]["scores"].items():
        rows.append({"matcher": key, "trial": trial, **rec})
        paths.setdefault(key, []).append(walks[trial]["paths"][key])
    held_speeds.append(walks[trial]["held_speed"])
trials = pd.DataFrame(rows)
keys = [f"thesis_f{s}" for s in FILTERS] + ["improved"]
fig, axes = plt.subplots(1, len(keys), figsize=(3.0 * len(keys), 6.5), sharey=True)
for ax, key in zip(axes, keys, strict=True):
    plot_scene(ant, ax, linewidth=1.0)
    ax.plot(walk.poses[:, 0], walk.poses[:, 1], color="k", linewidth=2, label="truth")
    for i, p in enumerate(paths[key]):
        ax.plot(
            p[:, 0], p[:, 1], color="tab:red", linewidth=0.8, label="estimates" if i == 0 else None
        )
    ax.set_xlim(12, 30)
    ax.set_ylim(WALK_END_Y - 4, 20)
    ax.set_title(key.replace("thesis_f", "thesis-exact, filter ") if key != "improved" else key)
axes[0].legend(loc="lower left", fontsize=8)
fig.suptitle(
    f"Fig 4.26 — estimated paths down the hallway, {TRIALS} walk{'s' * (TRIALS > 1)} per setting"
)
plt.show()
FILTER_COLUMNS = [
    "progress_m",
    "max_backward_m",
    "jump_share_hallway",
    "flipped_share_hallway",
    "final_position_m",
    "rms_position_m",
]
summary = trials.groupby("matcher", sort=False)[FILTER_COLUMNS].agg(["mean", "std"])
results["filters"] = {
    key: {
        column: {
            "mean": float(summary.loc[key, (column, "mean")]),
            "std": float(summary.loc[key, (column, "std")]),
        }
        for column in FILTER_COLUMNS
    }
    for key in keys
}
results["filters"]["true_progress_m"] = float(trials["true_progress_m"].mean())
results["filters"]["improved_held_speed_mps"] = held_speeds
results["filters"]["improved_final_heading_deg"] = trials.loc[
    trials["matcher"] == "improved", "final_heading_deg"
].tolist()
thesis_keys = [f"thesis_f{s}" for s in FILTERS]
for column in ("rms_position_m", "jump_share_hallway"):
    order = summary.loc[thesis_keys, (column, "mean")].sort_values().index
    results["filters"][f"ranking_by_{column}"] = [int(k.removeprefix("thesis_f")) for k in order]
print(
    f"{TRIALS} walks of {results['filters']['true_progress_m']:.1f} m; improved: speed carried "
    "while flagged " + ", ".join(f"{v:.2f}" for v in held_speeds) + " m/s (truth 1.0), "
    "final heading error "
    + ", ".join(f"{v:.2f}" for v in results["filters"]["improved_final_heading_deg"])
    + "°"
)
summary.rename(
    index=LABELS | {f"thesis_f{s}": f"thesis-exact, filter {s}" for s in FILTERS}
).rename(columns=SCORE_COLUMNS | {"rms_position_m": "RMS position error (m)"}, level=0).round(2)

# %% [markdown]
# At every filter setting the thesis-exact estimates stall a few metres down the hallway and
# wander; the estimated paths (red) bunch up near the door, and some run back up the hallway or
# out of it. What the filter changes is how often the along-hallway estimate jumps and how far it
# goes back: the shortest filter, 5, jumps most often and goes back farthest; the longer filters
# jump less. The thesis found 10 and 15 best; here 5 is the worst, as in the thesis, but between
# 10, 15 and 20 the differences are of the order of their spread over walks, and none of them
# gets far down the hallway. The improved matcher's paths run straight down the hallway and end
# short of or past the truth's end by the error of the speed it carried (printed above the
# table). A path that runs diagonally, through a wall, is one that entered the hallway with a
# heading error of a degree or two picked up in the turn at the door (the final heading errors
# are printed too): the walls fix the rotation from scan to scan, not the absolute heading, and
# with the motion along the hallway extrapolated in the wrong direction the path leaves it.
#
# ### The same walk with a steady heading
#
# Does the cart's ±3° waver matter? The same walk with the heading held exactly along the path:

# %%
steady = hallway_walk(weave_deg=0.0)


def steady_trial(trial: int) -> list[dict]:
    """Filters 10 and 15 on steady walk ``trial`` (one worker's job): their scores."""
    r_ = simulate_run(ant, steady, ld_oem, noise_sigma=NOISE, rng=seeded(4, trial))
    return [{"matcher": f"thesis_f{s}", **score(thesis_run(r_, s), r_)} for s in (10, 15)]


with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    steady_rows = [row for rows_ in pool.map(steady_trial, range(TRIALS)) for row in rows_]
steady_summary = (
    pd.DataFrame(steady_rows)
    .groupby("matcher")[["progress_m", "max_backward_m", "jump_share_hallway"]]
    .mean()
)
results["steady_heading"] = steady_summary.to_dict(orient="index")
steady_summary.rename(columns=SCORE_COLUMNS).round(3)

# %% [markdown]
# With a steady heading the thesis-exact estimates stall just the same, but cleanly: they hardly
# jump, and they go back by centimetres, not metres. Down an endless hallway every scan taken at
# the same heading is the same picture — the beams hit the walls at the same places relative to the
# scanner — so the along-hallway correlation's highest point is exactly at zero shift: "no
# motion", every time. A cart that turns by a fraction of a degree between scans puts its beams
# on different places of the walls; the two pictures no longer coincide at any shift, and the
# flat correlation's maximum lands anywhere. A walk pushed by hand has that waver, and so,
# presumably, had the thesis's.
#
# ## A hallway whose ends are in view
#
# The built-in `hallway` scene is 100 m long and 2.5 m wide, closed at both ends, and
# `hallway-walk` goes down its middle from 10 m to 70 m at 1 m/s with a steady heading: the end
# walls, 10–90 m away, stay within the scanner's range throughout, as strips of a few beams.

# %%
plain = builtin_scene("hallway")
plain_walk = builtin_trajectory("hallway-walk")
if QUICK:
    plain_walk = plain_walk.resample(plain_walk.times[plain_walk.times <= 20.0])
plain_run = simulate_run(plain, plain_walk, ld_oem, noise_sigma=NOISE, rng=seeded(5))
plain_results = {
    "thesis_f10": thesis_run(plain_run, 10),
    "thesis_f15": thesis_run(plain_run, 15),
    "improved": run_odometry(plain_run.scans, improved),
}
plain_scores = {key: score(od_, plain_run) for key, od_ in plain_results.items()}
plain_scores["improved"].update(
    {
        key: value
        for key, value in flag_stats(plain_results["improved"], plain_run).items()
        if key in ("flag_along_share_hallway", "held_speed_median_mps")
    }
)
results["plain_hallway"] = plain_scores
plain_table = pd.DataFrame(plain_scores).T.rename(index=LABELS)
plain_table[
    [
        "true_progress_m",
        "progress_m",
        "flipped_share_hallway",
        "final_position_m",
        "flag_along_share_hallway",
        "held_speed_median_mps",
    ]
].rename(
    columns=SCORE_COLUMNS
    | {
        "flag_along_share_hallway": "along flagged (share of steps)",
        "held_speed_median_mps": "speed while flagged (m/s; truth 1.0)",
    }
).round(2)

# %% [markdown]
# The end walls do not rescue the thesis-exact matcher: a handful of points tens of metres away
# make a small bump in the along-hallway histogram that some 700 wall points bury, and with the
# steady heading of this walk the estimates stall at zero motion; down the exact middle of a
# hallway the half-turn peak is as tall as the true one, and the heading spends much of the walk
# turned round. The improved matcher does see the end walls: where enough of their points are
# across the axis it measures the motion, where not it flags and extrapolates; with a steady walk
# the extrapolated speed is close, and the error after 60 m is the table's.
#
# ## Thesis vs ours

# %%
f = results["filters"]
worst_filter = f["ranking_by_jump_share_hallway"][-1]
low_note = ", as the thesis found the low settings worst" if worst_filter == min(FILTERS) else ""
comparison = pd.DataFrame(
    [
        [
            "Fig 4.23: angle correlation in a hallway",
            "'an excellent correlation spike'",
            f"half-height width {results['pair']['rotation_half_width_deg']:.1f}°; a twin at "
            f"180° of {100 * results['pair']['rotation_twin_ratio']:.0f}% of its height",
            "the thesis does not mention the twin; searching every rotation, the thesis-exact "
            f"matcher has its heading turned round for "
            f"{100 * f['thesis_f15']['flipped_share_hallway']['mean']:.0f}% of the hallway "
            "(filter 15)",
        ],
        [
            "Fig 4.24: translation along the hallway",
            "'the bad direction'",
            f"flat: contrast {results['pair']['along_contrast']:.2f}; the maximum lands "
            "anywhere in ±2 m",
            "same",
        ],
        [
            "Fig 4.25: translation across the hallway",
            "'the good direction'",
            f"contrast {results['pair']['across_contrast']:.2f}, half-height width "
            f"{results['pair']['across_half_width_cm']:.0f} cm, rivals at ±1 m",
            "same; the rivals are the 3 m hallway wrapped in the 4 m window",
        ],
        [
            "Fig 4.26: best filter settings",
            "10 and 15",
            "fewest jumps: "
            + ", ".join(str(v) for v in f["ranking_by_jump_share_hallway"])
            + "; lowest RMS error: "
            + ", ".join(str(v) for v in f["ranking_by_rms_position_m"])
            + f" ({TRIALS} walks)",
            f"{worst_filter} jumps most{low_note}; the others differ by less than their spread "
            "over walks",
        ],
        [
            "Fig 4.26: a backwards movement",
            "'a backwards movement' in part of the first hallway",
            f"largest backward movement {f['thesis_f15']['max_backward_m']['mean']:.1f} m "
            f"(filter 15) and {f['thesis_f10']['max_backward_m']['mean']:.1f} m (filter 10), "
            f"mean of {TRIALS} walks",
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
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
ref = "Fig 4.23–4.26"
p, fr = results["pair"], results["filters"]
results["reproduction"] = [
    reproduction_row(
        ref,
        "the ANT Center's hallways, walked with a cart",
        "real scans along four hallways",
        f"a simulated {walk.path_length:.0f} m walk down the ant layout's hallway, ±3° heading "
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
        f"flat: contrast {p['along_contrast']:.2f}, best rival {100 * p['along_rival_ratio']:.0f}% "
        "of the peak",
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
        + f" (of {len(FILTERS)} settings, {TRIALS} walks)",
        "reproduced" if set(fr["ranking_by_jump_share_hallway"][:2]) == {10, 15} else "differs",
        f"{worst_filter} jumps most{low_note}, but the others differ by less than their spread "
        "over walks, and all of them stall in the hallway",
    ),
    reproduction_row(
        ref,
        "a backwards movement down the hallway (Fig 4.26)",
        "a backwards movement while the cart moved steadily forward",
        f"{fr['thesis_f15']['max_backward_m']['mean']:.1f} m back (filter 15), "
        f"{fr['thesis_f10']['max_backward_m']['mean']:.1f} m (filter 10), mean of {TRIALS} walks",
        "reproduced",
        "from jumps of the flat correlation's maximum and headings turned round by the twin "
        "spike; with a steady heading it shrinks to centimetres",
    ),
]

# %%
results["runtime_s"] = time.perf_counter() - started
write_results(RESULTS_DIR, "08_hallway_degeneracy", results)
print(f"chapter run time {results['runtime_s']:.0f} s")

# %% [markdown]
# ## Recap
#
# * In a hallway the angle correlation is sharp, the translation across it is sharp, and the
#   translation along it is flat: Fig 4.23–4.25 reproduce as the thesis describes them. The
#   angle correlation has a second, nearly equal spike half a turn away.
# * Past the door the thesis-exact estimates stall. With a wavering heading the flat
#   correlation's maximum jumps by tens of centimetres to metres, either way, and a heading turned
#   round by the twin spike adds steps backwards: the backwards movement of Fig 4.26, reproduced
#   at every filter setting; filter 5 jumps most, as the thesis found it worst.
# * The improved matcher flags the along-hallway axis as degenerate (and only that axis), reports
#   an infinite σ along it and keeps its rotation search near the prediction (no half turns). The
#   odometry then extrapolates the last velocity: right for a steady walk from a good start, off
#   when the last measured steps were already weak, blind to a change of speed. The flag is what
#   lets another sensor take over along the hallway.
