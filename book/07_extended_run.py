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
# # The extended run: error growth over four minutes
#
# Thesis section 4.1.6 flies Profile 1, then Profile 3, then both again — "a simulation of four
# times the length of the original profiles", 3 min 56 s — to see how the histogram
# correlation's error grows when nothing bounds it (Fig 4.13; 10 Hz, 2 cm noise). It reports the
# average error at the end, "a Y position error of 42 cm", "a total positioning error of 50.1
# cm", and "the average heading angle error at the end was 1.03 degrees"; it reads off the
# figure an average growth of "10 cm per minute" in x and in y "with an uncertainty growth of
# ±15 cm per minute", and of "one degree per minute with an uncertainty of ±2 degrees per
# minute" in heading; and it notes that the performance "is trajectory dependent", the standard
# deviations growing and shrinking with the part of the profile being flown.
#
# What stands in for what, and what had to be chosen:
#
# * **The flight** is our Profiles 1 and 3 (chapter 2) joined by
#   `ladar_core.sim.trajectory.concatenate`: Profile 3 starts 4 m east of where Profile 1 ends and
#   half a turn from its heading, so each join is a 20 s transit (a smooth rest-to-rest move and
#   turn). With three transits the run lasts the thesis's 236 s; the thesis does not say how it
#   joined the profiles.
# * **Two numbers the transcription lost.** The filter setting of Fig 4.13 and the final x error
#   fall on a page break of our copy of the thesis. We use filter 10, the thesis's setting for
#   2 cm noise in Fig 4.3 and 4.12 (and inside its best range, 10–15). If 50.1 cm is the length
#   of the mean x and y errors, the x error was √(50.1² − 42²) = 27.3 cm.
# * **Scans and the rotation search**, as in chapter 6: the thesis's figure is reproduced with
#   snapshot scans (each cast from one pose, as the thesis's simulation most likely was), and
#   Profile 3's visits to the hallway need the rotation search bounded to ±45° per scan:
#   searched over the whole circle, as the thesis wrote it, every one of our trials picks a half
#   turn there (shown below). Realistic scans (beams along the 0.1 s revolution) are run too.
# * **The improved matcher** runs beside it, on realistic scans, at fewer trials: one trial of the
#   236 s run costs it about 15 s of one core against 2–3 s for the thesis's matcher.
# * **Errors** are along the room's axes (the navigation frame), as the thesis's figures give
#   them.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
TRIALS = 25
REALISTIC_TRIALS = 8
IMPROVED_TRIALS = 5
FILTER = 10
WORKERS = 2
PROGRESS = False
CACHE_DIR = None  # None: $LADAR_CACHE_DIR/experiments, else the user cache (make: build/cache)
RESULTS_DIR = "../build/full/results"

# %%
import concurrent.futures
import dataclasses
import math
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.experiments import (
    Trial,
    final_errors,
    heading_failures,
    in_navigation_frame,
    summarize,
    sweeps,
)
from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.plotting import plot_error_bands, plot_scene, use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.trajectory import concatenate
from ladar_core.vehicle import builtin_profile

use_book_style()
if QUICK:  # the thesis's matcher flies the whole run; the improved one its first 30 s
    TRIALS, REALISTIC_TRIALS, IMPROVED_TRIALS = 3, 2, 2
IMPROVED_DURATION = 30.0 if QUICK else None
PARTS = ("profile1", "profile3", "profile1", "profile3")
THESIS = {  # Fig 4.13 and the text around it
    "x_cm_inferred": math.sqrt(50.1**2 - 42.0**2),
    "y_cm": 42.0,
    "position_cm": 50.1,
    "heading_deg": 1.03,
    "growth_cm_per_min": 10.0,
    "spread_growth_cm_per_min": 15.0,
    "heading_growth_deg_per_min": 1.0,
    "heading_spread_growth_deg_per_min": 2.0,
    "duration_s": 236.0,
}
results = {
    "seed": SEED,
    "quick": QUICK,
    "trials": TRIALS,
    "realistic_trials": REALISTIC_TRIALS,
    "improved_trials": IMPROVED_TRIALS,
    "improved_duration_s": IMPROVED_DURATION,
    "filter_setting": FILTER,
    "thesis": THESIS,
}
BASE = Trial(trajectory="+".join(PARTS), noise=0.02, filter_setting=FILTER, rate=10.0)
BOUND = {"max_rotation_deg": 45.0}
SETTINGS = {  # key: (name in the tables, trials, setting)
    "exact_snapshot": (
        "thesis-exact, snapshot scans",
        TRIALS,
        dataclasses.replace(BASE, in_scan_motion=False),
    ),
    "bounded_snapshot": (
        "rotation ≤ 45°, snapshot scans",
        TRIALS,
        dataclasses.replace(BASE, in_scan_motion=False, matcher_settings=BOUND),
    ),
    "bounded_realistic": (
        "rotation ≤ 45°, realistic scans",
        REALISTIC_TRIALS,
        dataclasses.replace(BASE, matcher_settings=BOUND),
    ),
    "improved_realistic": (
        "improved, realistic scans",
        IMPROVED_TRIALS,
        dataclasses.replace(
            BASE, matcher="histogram", filter_setting=0, duration=IMPROVED_DURATION
        ),
    ),
}
NAMES = {key: name for key, (name, _, _) in SETTINGS.items()}

# %% [markdown]
# ## The flight

# %%
started = time.perf_counter()
segments = [builtin_profile(name).trajectory for name in PARTS]  # replayed before the pool
# starts: the forked workers inherit them
flight = concatenate(segments, transit=20.0)
inside = flight.positions[:, 0] > 21.0  # east of the room's east wall: in the hallway
edges = np.flatnonzero(np.diff(inside.astype(int))) + 1
HALLWAY_S = [tuple(float(t) for t in flight.times[pair]) for pair in edges.reshape(-1, 2)]
segment_starts = np.cumsum([0.0] + [s.duration + 20.0 for s in segments[:-1]])
results["flight"] = {
    "duration_s": flight.duration,
    "path_length_m": float(np.linalg.norm(np.diff(flight.positions[:, :2], axis=0), axis=1).sum()),
    "segment_starts_s": segment_starts,
    "hallway_s": HALLWAY_S,
}
ax = plot_scene(builtin_scene("ant"))
room_path = np.where(inside[:, None], np.nan, flight.positions[:, :2])
hall_path = np.where(inside[:, None], flight.positions[:, :2], np.nan)
ax.plot(*room_path.T, color="tab:blue", linewidth=1, label="in the room")
ax.plot(*hall_path.T, color="tab:red", linewidth=2, label="in the hallway")
ax.plot(*flight.positions[0, :2], "k^", label="start and end")
ax.set_xlim(-1, 25)
ax.set_ylim(-1, 16)
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.legend(loc="lower left", bbox_to_anchor=(0.0, 0.05))
ax.set_title(
    f"P1 + P3 + P1 + P3: {flight.duration:.0f} s, {results['flight']['path_length_m']:.0f} m"
)
plt.show()
print(
    "segments start at "
    + ", ".join(f"{t:.0f}" for t in segment_starts)
    + " s; in the hallway "
    + ", ".join(f"{a:.1f}–{b:.1f} s" for a, b in HALLWAY_S)
)

# %% [markdown]
# Each profile flies from the west end of the room north of the office to its east end and back
# (Profile 3 from 3 m further east, and through the door into the hallway, red); the transits
# between them are the short links in the west of the room. The same stretch of room is flown
# four times, the hallway twice.
#
# ## Running the trials
#
# The four settings run side by side on one pool of two worker processes, the improved
# matcher's long trials first; every trial is cached under `build/cache`, so that a second run
# of the chapter reads them back. Trial *i* of every setting gets the same seed
# (`common_seeds=True`).

# %%
order = sorted(SETTINGS, key=lambda key: key != "improved_realistic")  # long trials first
groups = [(dataclasses.replace(SETTINGS[key][2], label=key), SETTINGS[key][1]) for key in order]
with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    swept = sweeps(
        groups,
        root_seed=SEED,
        executor=pool,
        progress=PROGRESS,
        cache_dir=CACHE_DIR,
        common_seeds=True,
    )
start_pose = flight.to_2d().interpolate(flight.start)
frame = in_navigation_frame(swept, {BASE.trajectory: start_pose})
results["sweep"] = {
    **{key: swept.attrs[key] for key in ("trials", "computed", "cached")},
    "seconds": time.perf_counter() - started,
}
bands = summarize(frame, by="label")
per_trial, finals = final_errors(frame, by="label")
finals = finals.set_index("label")
turns = heading_failures(frame, by="label", threshold_deg=45.0)
print(
    "{trials} trials ({computed} computed, {cached} from the cache) in {seconds:.0f} s".format(
        **results["sweep"]
    )
)


def band(key):
    return bands[bands["label"] == key]


def growth(key):
    """Final errors over the trials of a setting and their growth per minute (cm, deg)."""
    row = finals.loc[key]
    return {
        "trials": int(row["trials"]),
        "duration_s": 60 * row["duration_min"],
        "x_abs_mean_cm": 100 * row["ex_abs_mean"],
        "y_abs_mean_cm": 100 * row["ey_abs_mean"],
        "position_of_abs_means_cm": 100 * math.hypot(row["ex_abs_mean"], row["ey_abs_mean"]),
        "x_mean_cm": 100 * row["ex_mean"],
        "y_mean_cm": 100 * row["ey_mean"],
        "position_of_means_cm": 100 * math.hypot(row["ex_mean"], row["ey_mean"]),
        "x_std_cm": 100 * row["ex_std"],
        "y_std_cm": 100 * row["ey_std"],
        "heading_abs_mean_deg": math.degrees(row["eheading_abs_mean"]),
        "heading_mean_deg": math.degrees(row["eheading_mean"]),
        "heading_std_deg": math.degrees(row["eheading_std"]),
        "x_cm_per_min": 100 * row["ex_per_min_mean"],
        "y_cm_per_min": 100 * row["ey_per_min_mean"],
        "x_std_cm_per_min": 100 * row["ex_std_per_min"],
        "y_std_cm_per_min": 100 * row["ey_std_per_min"],
        "heading_deg_per_min": math.degrees(row["eheading_per_min_mean"]),
        "heading_std_deg_per_min": math.degrees(row["eheading_std_per_min"]),
        "wrong_turns": int(turns.loc[turns["label"] == key, "failed"].sum()),
    }


stats = {key: growth(key) for key in SETTINGS}
results["settings"] = stats

# %% [markdown]
# ## The whole-circle search in the hallway
#
# First the thesis's matcher exactly as written, its rotation searched over the whole circle;
# the heading error of every trial:

# %%
runs = frame[frame["label"] == "exact_snapshot"].pivot(
    index="time", columns="replicate", values="eheading"
)
fig, ax = plt.subplots(figsize=(11, 3.8))
for start, end in HALLWAY_S:
    ax.axvspan(start, end, color="0.85")
ax.plot(runs.index, np.degrees(np.unwrap(runs.to_numpy(), axis=0)), color="tab:red", lw=0.6)
ax.set_xlabel("time (s)")
ax.set_ylabel("heading error (deg)")
wrong = turns[(turns["label"] == "exact_snapshot") & turns["failed"]]
ax.set_title(
    f"Whole-circle rotation search: {len(wrong)} of {runs.shape[1]} trials take a wrong turn "
    "(grey: in the hallway)"
)
plt.show()
first_turn = wrong["first_time"].to_numpy()
in_a_visit = np.zeros(first_turn.size, dtype=bool)
for start, end in HALLWAY_S:
    in_a_visit |= (first_turn >= start) & (first_turn <= end)
results["wrong_turns"] = {
    "exact": len(wrong),
    "bounded": stats["bounded_snapshot"]["wrong_turns"],
    "first_in_a_hallway_visit": int(in_a_visit.sum()),
    "first_time_min_s": float(first_turn.min()) if first_turn.size else None,
    "exact_final_position_median_cm": 100
    * float(per_trial.loc[per_trial["label"] == "exact_snapshot", "epos"].median()),
}
print(
    f"{in_a_visit.sum()} of {len(wrong)} first wrong turns fall inside a hallway visit; final "
    "position error of the whole-circle trials: median "
    f"{results['wrong_turns']['exact_final_position_median_cm'] / 100:.0f} m"
)

# %% [markdown]
# Each trace is one trial's heading error, unwrapped so that a half turn is a step of 180°. All
# of them leave 0° inside the first grey band, Profile 3's first visit to the hallway, and step
# again in the second: the hallway's two walls look the same turned by a half turn (chapter 6),
# and with 2 cm of noise the whole-circle search picks the wrong one. Between the visits each
# trace stays at its multiple of 180°: in the room the search finds the right turn, but the path
# is already turned. An even number of half turns leaves the heading right, not the path flown
# meanwhile: the final position errors are tens of metres. The mean and σ of such trials
# describe nothing, and the thesis's Fig 4.13 shows no such jumps, so Fig 4.13 is reproduced
# with the rotation search bounded to ±45° per scan — a bound a quadrotor turning a few degrees
# per tenth of a second never meets.
#
# ## Fig 4.13: the error along the run

# %%
COLOURS = {"bounded_snapshot": "tab:blue", "improved_realistic": "tab:green"}
fig, axes = plt.subplots(3, 1, figsize=(11, 8.5), sharex=True)
for key, colour in COLOURS.items():
    plot_error_bands(band(key), axes, label=NAMES[key], color=colour)
for ax in axes:
    for start, end in HALLWAY_S:
        ax.axvspan(start, end, color="0.9", zorder=0)
    for start in segment_starts[1:]:
        ax.axvspan(start - 20.0, start, color="tab:purple", alpha=0.07, zorder=0)
axes[0].legend(loc="upper left", ncols=2, fontsize=8)
fig.suptitle(f"Fig 4.13 — P1+P3+P1+P3, 10 Hz, 2 cm, filter {FILTER}: mean ± σ over the trials")
fig.tight_layout()
plt.show()

# %% [markdown]
# Blue: the thesis's matcher (rotation ≤ 45°, snapshot scans); green: the improved matcher
# (realistic scans, fewer trials); x, y and heading from top to bottom. Grey bands mark the
# hallway visits, faint purple ones the three 20 s transits. Three things to look at:
#
# * the heading band (bottom) widens steadily, close to the thesis's ±2° per minute, while the
#   mean stays within a degree or two of zero;
# * the position bands do not widen steadily: the y band balloons in each hallway visit and
#   on the second pass along the room, and shrinks again afterwards — the thesis's "periodic
#   growth and decay of the standard deviations ... according to what portion of the profile is
#   being flown". A heading error of a trial swings its position error one way while the
#   vehicle flies out and back the other way on its return;
# * the green band hugs zero on this scale.

# %%
b = band("bounded_snapshot")
sigma = np.hypot(b["ex_std"].to_numpy(), b["ey_std"].to_numpy())
falls = np.maximum.accumulate(sigma) - sigma
results["spread_decay"] = {
    "largest_fall_cm": 100 * float(falls.max()),
    "at_s": float(b["time"].to_numpy()[np.argmax(falls)]),
    "final_cm": 100 * float(sigma[-1]),
    "max_cm": 100 * float(sigma.max()),
    "max_at_s": float(b["time"].to_numpy()[np.argmax(sigma)]),
}
print(
    "position spread √(σx² + σy²): largest {max_cm:.0f} cm at {max_at_s:.0f} s, final "
    "{final_cm:.0f} cm; largest fall below its running maximum {largest_fall_cm:.0f} cm "
    "(at {at_s:.0f} s)".format(**results["spread_decay"])
)

# %% [markdown]
# ## Thesis vs ours: the end of the run and the growth per minute
#
# "Average error" can be read two ways: the mean of the signed errors over the trials (errors
# of opposite sign cancel) or the mean of their magnitudes (section 4.1 speaks of "the mean and
# standard deviation of the magnitude in the X and Y directions"). The table gives both.
# "Growth per minute" is a final error divided by the run's 3.93 minutes: the mean magnitude
# for the average growth, the σ over trials for the "uncertainty growth".

# %%
QUANTITIES = {  # row: (key of growth(), thesis value)
    "x mean (cm)": ("x_mean_cm", THESIS["x_cm_inferred"]),
    "y mean (cm)": ("y_mean_cm", THESIS["y_cm"]),
    "length of the mean (cm)": ("position_of_means_cm", THESIS["position_cm"]),
    "heading mean (°)": ("heading_mean_deg", THESIS["heading_deg"]),
    "x mean magnitude (cm)": ("x_abs_mean_cm", np.nan),
    "y mean magnitude (cm)": ("y_abs_mean_cm", np.nan),
    "heading mean magnitude (°)": ("heading_abs_mean_deg", np.nan),
    "x growth (cm/min)": ("x_cm_per_min", THESIS["growth_cm_per_min"]),
    "y growth (cm/min)": ("y_cm_per_min", THESIS["growth_cm_per_min"]),
    "x σ growth (cm/min)": ("x_std_cm_per_min", THESIS["spread_growth_cm_per_min"]),
    "y σ growth (cm/min)": ("y_std_cm_per_min", THESIS["spread_growth_cm_per_min"]),
    "heading growth (°/min)": ("heading_deg_per_min", THESIS["heading_growth_deg_per_min"]),
    "heading σ growth (°/min)": (
        "heading_std_deg_per_min",
        THESIS["heading_spread_growth_deg_per_min"],
    ),
    "run (s)": ("duration_s", THESIS["duration_s"]),
    "trials": ("trials", 25),
}
table = pd.DataFrame(
    {
        "thesis": {row: value for row, (_, value) in QUANTITIES.items()},
        **{
            NAMES[key]: {row: stats[key][field] for row, (field, _) in QUANTITIES.items()}
            for key in ("bounded_snapshot", "bounded_realistic", "improved_realistic")
        },
    }
)
table.style.format("{:.1f}", na_rep="—").set_caption(
    "After the run: final errors and growth per minute (the thesis's x inferred from 50.1 and "
    "42 cm; its means read as signed means)"
    + (f"; improved: its first {IMPROVED_DURATION:.0f} s only" if QUICK else "")
)

# %% [markdown]
# Read the first two columns against each other. At full scale our signed means land near the
# thesis's numbers (a few decimetres in x and y, about a degree in heading), and so does the
# growth of the heading spread; the magnitudes, and the position spreads of single trials, are
# up to about twice the thesis's. The likeliest reasons lie in the flight rather than the
# method: our profiles, flown by our quadrotor model to the thesis's description, brake and turn
# where the thesis's need not have, and each of our transits turns the vehicle by half a turn in
# 20 s, which the thesis's joins may not have done. The thesis's own heading numbers do not agree
# with each other: 1.03° after 3.93 min is 0.26° per minute, not the "one degree per minute" it
# reads off the figure; as a signed mean ours is close to the first, as a magnitude to the
# second. The realistic scans, taken along the revolution, drift by metres and tens of degrees,
# as in chapter 6; the improved matcher ends within a few centimetres and hundredths of a degree:
# the flight comes back through the room again and again, and the odometry takes up the keyframes
# it stored on the earlier passes (its revisits) instead of adding new links to its chain.

# %%
bounded = stats["bounded_snapshot"]
improved = stats["improved_realistic"]
realistic = stats["bounded_realistic"]
wt = results["wrong_turns"]
comparison = pd.DataFrame(
    [
        [
            "run length",
            "3 min 56 s (P1+P3+P1+P3)",
            f"{flight.duration:.0f} s, last scan at {bounded['duration_s']:.1f} s",
            "our joins are 20 s transits; the thesis does not say how it joined the profiles",
        ],
        [
            "final mean error x, y; length",
            f"{THESIS['x_cm_inferred']:.1f} cm (inferred), 42 cm; 50.1 cm",
            f"{bounded['x_mean_cm']:.0f} cm, {bounded['y_mean_cm']:.0f} cm; "
            f"{bounded['position_of_means_cm']:.0f} cm (magnitudes {bounded['x_abs_mean_cm']:.0f}, "
            f"{bounded['y_abs_mean_cm']:.0f} cm)",
            "rotation ≤ 45°, snapshot scans, filter 10; our flight turns and brakes where the "
            "thesis's need not have",
        ],
        [
            "final heading error",
            "1.03°",
            f"{bounded['heading_mean_deg']:+.2f}° signed, {bounded['heading_abs_mean_deg']:.2f}° "
            "magnitude",
            "the heading turns every later step into position error",
        ],
        [
            "growth x, y (cm/min)",
            "about 10 each, ±15",
            f"{bounded['x_cm_per_min']:.0f}, {bounded['y_cm_per_min']:.0f}; σ "
            f"{bounded['x_std_cm_per_min']:.0f}, {bounded['y_std_cm_per_min']:.0f}",
            "mean magnitude and σ at the end over the run's length",
        ],
        [
            "growth heading (°/min)",
            "about 1, ±2",
            f"{bounded['heading_deg_per_min']:.2f}, σ {bounded['heading_std_deg_per_min']:.2f}",
            "the thesis's 1.03° after 3.93 min would be 0.26°/min",
        ],
        [
            "wrong turns in the hallway",
            "none shown",
            f"{wt['exact']} of {TRIALS} trials (whole-circle search), {wt['bounded']} bounded "
            "to ±45°",
            "our hallway looks the same turned by 180°",
        ],
        [
            "realistic scans (beams along the revolution)",
            "not simulated (most likely)",
            f"{realistic['position_of_abs_means_cm']:.0f} cm, "
            f"{realistic['heading_abs_mean_deg']:.1f}° ({REALISTIC_TRIALS} trials)",
            "the thesis's matcher assumes one pose per scan",
        ],
        [
            "improved matcher (realistic scans)",
            "—",
            f"{improved['position_of_abs_means_cm']:.0f} cm, "
            f"{improved['heading_abs_mean_deg']:.2f}° after {improved['duration_s']:.0f} s "
            f"({IMPROVED_TRIALS} trials)",
            "prediction, keyframes, de-skewing, refinement",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison.style.hide(axis="index")

# %%
ratio = bounded["position_of_means_cm"] / THESIS["position_cm"]
growth_ratio = max(bounded["x_cm_per_min"], bounded["y_cm_per_min"]) / THESIS["growth_cm_per_min"]
results["position_of_means_ratio_to_thesis"] = ratio
results["growth_ratio_to_thesis"] = growth_ratio
results["reproduction"] = [
    reproduction_row(
        "Fig 4.13",
        "extended run P1+P3+P1+P3 (236 s), 10 Hz, 2 cm: final error and growth per minute",
        "50.1 cm (y 42 cm), 1.03°; about 10 cm/min (±15) per axis, 1°/min (±2)",
        f"mean {bounded['position_of_means_cm']:.0f} cm (x {bounded['x_mean_cm']:.0f}, y "
        f"{bounded['y_mean_cm']:.0f}), {bounded['heading_mean_deg']:+.2f}°; growth "
        f"{bounded['x_cm_per_min']:.0f}/{bounded['y_cm_per_min']:.0f} cm/min (σ "
        f"{bounded['x_std_cm_per_min']:.0f}/{bounded['y_std_cm_per_min']:.0f}), "
        f"{bounded['heading_deg_per_min']:.2f}°/min (σ {bounded['heading_std_deg_per_min']:.2f})",
        "reproduced" if 2 / 3 <= ratio <= 1.5 else "differs",
        "snapshot scans and the rotation search bounded to ±45° (the whole-circle search takes "
        f"a half turn in our hallway in {wt['exact']} of {TRIALS} trials); filter 10 assumed; "
        f"our growth per minute is up to {growth_ratio:.1f} times the thesis's",
    )
]
write_results(RESULTS_DIR, "07_extended_run", results)

# %% [markdown]
# ## Recap
#
# * Flown for four minutes, P1+P3+P1+P3, the thesis's histogram correlation accumulates error
#   without bound: the heading spread grows steadily, about 2° per minute as in the thesis, and
#   the position spread grows and shrinks with the part of the flight, as the thesis noted.
# * As written, its whole-circle rotation search takes a half turn in the hallway in every one
#   of our trials; bounded to ±45° per scan the runs keep their heading, and the final mean
#   errors land near the thesis's 50.1 cm and 1.03°, the growth per minute at up to about twice
#   its 10 cm.
# * The thesis's heading numbers disagree with each other (1.03° after 3.93 min is 0.26°/min,
#   not 1°/min); the table gives ours both ways.
# * On realistic scans the thesis's matcher drifts by metres; the improved matcher, with
#   prediction, keyframes (revisited on every later pass through the room) and de-skewing, ends
#   within centimetres.
