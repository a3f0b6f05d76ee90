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
# # 2D against 3D simulation
#
# Thesis section 4.1.5 asks what the quadrotor's roll and pitch cost. It simulates the same
# flights twice: in 2D, scans cast from the vehicle's x, y and heading only; in 3D, from its
# full attitude and altitude, so that the scan plane tilts and the scans "skew and change".
# Fig 4.11 (Profile 4, 4 cm noise, 10 Hz, filter 15) finds "the average errors often
# coinciding", but "the 3D simulated results are more spread out than the 2D case, especially
# towards the end in the Y direction"; Fig 4.12 (Profile 1, 2 cm, 10 Hz, filter 10) again
# "perform[s] similarly with the 3D having a larger ending standard deviation". The thesis gives
# the figures only, no numbers: what can be reproduced is the trend.
#
# What stands in for what, and three choices this chapter has to make:
#
# * **The thesis's simulator** is `ladar_core.evaluation.experiments`: the ANT-Center-like room
#   `ant`
#   (extruded to 3 m for 3D), the simulated LD-OEM 1000 (360°, 0.5°, 10 Hz), our Profiles 1 and
#   4 flown by our quadrotor model (chapter 2), 25 Monte Carlo trials per setting. The x and y
#   errors are given along the room's axes (the navigation frame), as the thesis's figures give
#   them.
# * **Snapshot scans.** A real scanner takes its 720 beams over the 0.1 s of a revolution while
#   the vehicle moves; the thesis's matcher assumes one pose per scan. On such realistic scans it
#   drifts several times more than on scans cast from one pose (measured below). We believe the
#   thesis's scans were cast from one pose each — its section 4.1 speaks of "the perfect scan
#   measurements for the selected flight profile" and says nothing of the beams' times — so its
#   figures are reproduced with *snapshot* scans (`Trial(in_scan_motion=False)`), and the
#   realistic scans are shown beside them.
# * **Wrong turns.** Step 2 of the thesis's method searches the rotation over the whole circle.
#   A hallway looks the same turned by 180°, a rectangular room almost the same turned by 90°,
#   and the search sometimes picks such a turn: on Profile 4, which flies into the hallway, it
#   does so in every one of our trials (shown below); the thesis reports nothing of the kind.
#   The figures are therefore reproduced with the rotation search bounded to ±45° per scan
#   (`ThesisConfig.max_rotation_deg`), the "additional knowledge such as vehicle dynamic limits"
#   that the thesis's own section 3.3 suggests; nothing else of the method changes, and the
#   whole-circle runs are counted beside them.
# * **The improved matcher** (`matcher="histogram"`: prediction, keyframes, de-skewing, line-fit
#   directions, refinement) runs on the realistic scans, with and without levelling by the true
#   attitude (an ideal INS, `Trial(level=True)`), at fewer trials: a trial costs it about seven
#   times as much.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
TRIALS = 25
REALISTIC_TRIALS = 5
IMPROVED_TRIALS = 3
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
from ladar_core.plotting import plot_error_bands, use_book_style
from ladar_core.vehicle import builtin_profile

use_book_style()
if QUICK:  # the first 24 s of each flight (Profile 4 is in the hallway from 17 s to 29 s)
    TRIALS, REALISTIC_TRIALS, IMPROVED_TRIALS = 3, 2, 2
DURATION = 24.0 if QUICK else None
results = {
    "seed": SEED,
    "quick": QUICK,
    "trials": TRIALS,
    "realistic_trials": REALISTIC_TRIALS,
    "improved_trials": IMPROVED_TRIALS,
    "duration_s": DURATION,
}
BOUND_DEG = 45.0
FIGURES = {  # the thesis's two settings
    "P4": Trial(trajectory="profile4", noise=0.04, filter_setting=15, duration=DURATION),
    "P1": Trial(trajectory="profile1", noise=0.02, filter_setting=10, duration=DURATION),
}
MODES = ("2D", "3D")


def setting(profile, method, scans, mode):
    """One labelled setting. method: "exact" (whole-circle search), "bounded" (±45°) or
    "improved"; scans: "snapshot" or "realistic"; mode: "2D", "3D" or "3D levelled"."""
    changes = {"mode": mode[:2].lower(), "in_scan_motion": scans == "realistic"}
    if method == "bounded":
        changes["matcher_settings"] = {"max_rotation_deg": BOUND_DEG}
    if method == "improved":
        changes.update(matcher="histogram", filter_setting=0, level=mode.endswith("levelled"))
    label = f"{profile} {method} {scans} {mode}"
    return dataclasses.replace(FIGURES[profile], label=label, **changes)


IMPROVED_MODES = ("2D", "3D", "3D levelled")
groups = [  # (settings, trials per setting); the long trials first
    (
        [setting(p, "improved", "realistic", mode) for p in FIGURES for mode in IMPROVED_MODES],
        IMPROVED_TRIALS,
    ),
    (
        [
            setting(p, m, "snapshot", mode)
            for p in FIGURES
            for m in ("exact", "bounded")
            for mode in MODES
        ],
        TRIALS,
    ),
    (
        [setting(p, "bounded", "realistic", mode) for p in FIGURES for mode in MODES],
        REALISTIC_TRIALS,
    ),
]

# %% [markdown]
# The three groups of settings run side by side on one pool of two worker processes
# (`concurrent.futures`; any executor works, a Dask cluster's included, see
# `ladar_core.evaluation.experiments`), and every trial is cached under `build/cache`, so that a
# second run
# of the chapter reads them back. Trial *i* of every setting gets the same seed
# (`common_seeds=True`): the 2D and the 3D run of a trial draw the same range noise, so that
# what differs between them is the tilt, and a bounded trial is the whole-circle trial of the
# same index until that one's first wrong turn (or rejected tie, see below).

# %%
started = time.perf_counter()
flights = {"profile1": builtin_profile("profile1"), "profile4": builtin_profile("profile4")}
# (replayed before the pool starts: the forked workers inherit them)
with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    swept = sweeps(
        groups,
        root_seed=SEED,
        executor=pool,
        progress=PROGRESS,
        cache_dir=CACHE_DIR,
        common_seeds=True,
    )
starts = {name: f.trajectory.to_2d().interpolate(f.trajectory.start) for name, f in flights.items()}
frame = in_navigation_frame(swept, starts)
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


def band(label):
    return bands[bands["label"] == label]


def final_stats(label):
    """Final errors over the trials of a setting (cm, degrees) and its wrong turns."""
    row = finals.loc[label]
    trials = per_trial[per_trial["label"] == label]
    return {
        "trials": int(row["trials"]),
        "x_mean_cm": 100 * row["ex_mean"],
        "x_std_cm": 100 * row["ex_std"],
        "y_mean_cm": 100 * row["ey_mean"],
        "y_std_cm": 100 * row["ey_std"],
        "position_mean_cm": 100 * row["epos_mean"],
        "position_worst_cm": 100 * float(trials["epos"].max()),
        "heading_mean_deg": math.degrees(row["eheading_mean"]),
        "heading_std_deg": math.degrees(row["eheading_std"]),
        "wrong_turns": int(turns.loc[turns["label"] == label, "failed"].sum()),
    }


COLUMNS = {
    "trials": "trials",
    "x_mean_cm": "x mean (cm)",
    "x_std_cm": "x σ (cm)",
    "y_mean_cm": "y mean (cm)",
    "y_std_cm": "y σ (cm)",
    "position_mean_cm": "|position| mean (cm)",
    "position_worst_cm": "|position| worst (cm)",
    "heading_mean_deg": "heading mean (°)",
    "heading_std_deg": "heading σ (°)",
    "wrong_turns": "wrong turns",
    "degenerate_per_trial": "degenerate matches per trial",
}


def stats_table(rows, caption):
    """A display table of final_stats dicts, one row per entry."""
    table = pd.DataFrame(rows).T.rename(columns=COLUMNS)
    counts = [c for c in ("trials", "wrong turns") if c in table.columns]
    return table.style.format("{:.1f}").format("{:.0f}", subset=counts).set_caption(caption)


def spread_ratio(label_3d, label_2d):
    """σ of 3D over σ of 2D: at the end, and averaged over the run (after its first 2 s)."""
    a, b = band(label_3d), band(label_2d)
    late = b["time"].to_numpy() >= 2.0
    out = {}
    for e, name in (("ex", "x"), ("ey", "y"), ("eheading", "heading")):
        sa, sb = a[f"{e}_std"].to_numpy(), b[f"{e}_std"].to_numpy()
        out[f"{name}_final"] = sa[-1] / sb[-1]
        out[f"{name}_mean_over_run"] = sa[late].mean() / sb[late].mean()
    return out


hallway = flights["profile4"].trajectory
in_hallway = hallway.times[hallway.positions[:, 0] > 21.0]  # east of the room's east wall
HALLWAY_S = (float(in_hallway.min()), float(in_hallway.max()))
results["profile4_hallway_s"] = HALLWAY_S

# %% [markdown]
# ## The whole-circle search picks wrong turns
#
# Profile 4 starts at the east end of the room, flies through the door into the hallway and
# back, round the office and home (Profile 3 reversed). The heading error of every trial of the
# thesis's matcher as written, rotation searched over the whole circle, 2D and 3D:

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), sharey=True)
for ax, mode in zip(axes, MODES, strict=True):
    label = f"P4 exact snapshot {mode}"
    runs = frame[frame["label"] == label].pivot(
        index="time", columns="replicate", values="eheading"
    )
    ax.axvspan(*HALLWAY_S, color="0.85", label="in the hallway")
    unwrapped = np.degrees(np.unwrap(runs.to_numpy(), axis=0))  # jumps as steps, not wraps
    ax.plot(runs.index, unwrapped, color="tab:red", linewidth=0.6)
    ax.set_title(f"{mode}: {final_stats(label)['wrong_turns']} of {runs.shape[1]} trials turn")
    ax.set_xlabel("time (s)")
axes[0].set_ylabel("heading error (deg)")
axes[0].legend(loc="upper left")
fig.suptitle("Profile 4, 4 cm, filter 15, whole-circle rotation search: every trial's heading")
plt.show()
wrong = turns[turns["label"].str.contains(" exact ") & turns["failed"]]
results["wrong_turns"] = {
    label.replace(" snapshot", "").replace(" ", "_").lower(): final_stats(label)["wrong_turns"]
    for label in (
        f"{p} {m} snapshot {mode}" for p in FIGURES for m in ("exact", "bounded") for mode in MODES
    )
}
p4_first = wrong.loc[wrong["label"].str.startswith("P4"), "first_time"]
results["wrong_turns"]["p4_first_time_s"] = [float(p4_first.min()), float(p4_first.max())]
results["wrong_turns"]["p4_in_hallway"] = int(p4_first.between(*HALLWAY_S).sum())
print(
    f"first wrong turns on Profile 4 between {p4_first.min():.1f} and {p4_first.max():.1f} s, "
    f"{results['wrong_turns']['p4_in_hallway']} of {len(p4_first)} in the hallway "
    f"({HALLWAY_S[0]:.1f}–{HALLWAY_S[1]:.1f} s); on Profile 1: "
    + ", ".join(
        f"{mode} {results['wrong_turns'][f'p1_exact_{mode.lower()}']} of {TRIALS}" for mode in MODES
    )
)

# %% [markdown]
# Look at the grey band (the heading errors are unwrapped, so that a half turn is a step of 180°):
# every trace steps while the vehicle is in the hallway, most of them several times, and none after
# it has left. In the hallway the scanner sees two long parallel walls and, through the door, a
# wedge of the room. Directions along the two walls fill the angle histogram at ψ and ψ + 180°, so
# the histogram turned by a half turn lies on itself except for the few points through the door;
# with 4 cm of noise those few points do not always win, and the whole-circle search picks the half
# turn (`tests/test_matchers.py` shows it on pairs of scans in a plain hallway: about half of them).
# With the heading 180° off, every later translation is turned the wrong way, and the final errors
# are tens of metres. On Profile 1 the room's rectangle offers the quarter turn instead, which the
# search takes far more rarely (the counts printed above).
#
# A half turn in 0.1 s is not a motion a quadrotor makes; bounding the search to ±45° per scan
# removes every wrong turn. It changes one other thing: where the whole circle holds two equal
# maxima, the right turn and a wrong one, the thesis's rule rejects the match as ambiguous,
# while the bounded search sees only the right one and keeps it. Up to the first scan where one
# of the two happens, a bounded trial is its whole-circle twin (common seeds), to the last digit:

# %%
pairs = []
for profile in FIGURES:
    for mode in MODES:
        exact = frame[frame["label"] == f"{profile} exact snapshot {mode}"]
        bounded = frame[frame["label"] == f"{profile} bounded snapshot {mode}"]
        both = exact.merge(bounded, on=["replicate", "time"], suffixes=("", "_b"))
        first = turns[turns["label"] == f"{profile} exact snapshot {mode}"].set_index("replicate")
        rescued = both.loc[~both["usable"] & both["usable_b"]].groupby("replicate")["time"].min()
        split = pd.concat([first["first_time"], rescued], axis=1).min(axis=1)
        before = both["time"] < both["replicate"].map(split).fillna(np.inf)
        columns = ["ex", "ey", "eheading"]
        same = np.array_equal(
            both.loc[before, columns].to_numpy(),
            both.loc[before, [f"{c}_b" for c in columns]].to_numpy(),
        )
        pairs.append(
            {
                "setting": f"{profile} {mode}",
                "trials split by a wrong turn": int(first["failed"].sum()),
                "trials split by a rescued tie first": int(
                    (rescued.reindex(first.index) < first["first_time"].fillna(np.inf)).sum()
                ),
                "scans compared before the split": int(before.sum()),
                "identical": bool(same),
            }
        )
pairs = pd.DataFrame(pairs).set_index("setting")
results["bounded_equals_exact_before_split"] = bool(pairs["identical"].all())
results["bounded_vs_exact"] = pairs.reset_index().to_dict(orient="list")
pairs

# %% [markdown]
# ## Fig 4.11: Profile 4, 4 cm noise, filter 15
#
# The thesis's matcher with the rotation search bounded to ±45°, snapshot scans, mean ± σ over
# the trials at each scan, errors along the room's axes:

# %%
COLOURS = {"2D": "tab:blue", "3D": "tab:orange", "3D levelled": "tab:green"}


def figure_2d_3d(profile, title):
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for mode in MODES:
        plot_error_bands(
            band(f"{profile} bounded snapshot {mode}"), axes, label=mode, color=COLOURS[mode]
        )
    axes[0].legend(loc="upper left", ncols=2)
    fig.suptitle(title)
    fig.tight_layout()
    return axes


def record_figure(profile, thesis):
    entry = {mode.lower(): final_stats(f"{profile} bounded snapshot {mode}") for mode in MODES}
    entry["sigma_ratio_3d_over_2d"] = spread_ratio(
        f"{profile} bounded snapshot 3D", f"{profile} bounded snapshot 2D"
    )
    entry["thesis"] = thesis
    return entry


axes = figure_2d_3d("P4", "Fig 4.11 — 2D vs 3D, Profile 4, 4 cm, 10 Hz, filter 15")
for ax in axes:
    ax.axvspan(*HALLWAY_S, color="0.9", zorder=0)
plt.show()
results["fig4_11"] = record_figure(
    "P4", "similar means; 3D more spread out, especially towards the end in y"
)
stats_table(
    {mode: results["fig4_11"][mode.lower()] for mode in MODES},
    "Fig 4.11: errors at the end of Profile 4 over the trials (rotation ≤ 45°)",
)

# %% [markdown]
# From top to bottom: x, y and heading error along the room's axes; the line is the mean over
# trials, the shaded band ± one σ, the grey stretch the time in the hallway. The means of 2D and
# 3D run close together, well inside each other's bands, as the thesis found. Now follow the
# width of the bands: they grow alike until about 25 s, where the 3D band in y suddenly widens
# (and its mean dips for a moment) and stays wider to the end — the thesis's "more spread out
# ... especially towards the end in the Y direction". The ratios below put numbers on it.

# %% [markdown]
# ## Fig 4.12: Profile 1, 2 cm noise, filter 10

# %%
figure_2d_3d("P1", "Fig 4.12 — 2D vs 3D, Profile 1, 2 cm, 10 Hz, filter 10")
plt.show()
results["fig4_12"] = record_figure("P1", "similar; 3D with a larger ending standard deviation")
stats_table(
    {mode: results["fig4_12"][mode.lower()] for mode in MODES},
    "Fig 4.12: errors at the end of Profile 1 over the trials (rotation ≤ 45°)",
)

# %% [markdown]
# Again x, y and heading from top to bottom. The means stay together; at about 19 s the 3D band
# in y widens in one step and stays wider to the end, while in x the 2D band ends the wider one.
# So the thesis's "larger ending standard deviation" of 3D holds here for y, not for x. Each σ
# rests on 25 trials and is uncertain by about ±14 %; a ratio of two of them by more, and
# ratios within about 0.8–1.25 say "about equal".

# %%
ratios = pd.DataFrame(
    {
        "Fig 4.11 (Profile 4)": results["fig4_11"]["sigma_ratio_3d_over_2d"],
        "Fig 4.12 (Profile 1)": results["fig4_12"]["sigma_ratio_3d_over_2d"],
    },
    dtype=float,
).T
ratios.columns = [c.replace("_", " ") for c in ratios.columns]
ratios.style.format("{:.2f}").set_caption(
    "σ of 3D over σ of 2D (above 1: 3D more spread out), at the end and averaged over the run"
)

# %% [markdown]
# ## Why the 3D runs spread more
#
# Chapter 2 measured what tilt does to a scan (eq 3.7, Fig 3.11): a beam in a plane tilted by θ
# meets a wall at D / cos θ instead of D, so every wall seems a little further away, more so the
# further it is and the more the vehicle leans; and a tilted beam's horizontal direction shifts
# as well, which moves beams that graze a wall by much more. During a braking manoeuvre of 5–8°
# the walls of the room stretch by centimetres, unevenly across the scan. The matcher takes the
# stretched distances at face value: the translation it correlates is off by that amount, and
# the walls' directions, hence the heading, slightly. The error comes and goes with the
# attitude, so most of it cancels over a manoeuvre, but what is left accumulates, and its
# heading part turns every later step. Below, the tilt of the two profiles over time and the
# spread of the position error over the trials, √(σx² + σy²), in 2D and 3D:

# %%
fig, axes = plt.subplots(2, 2, figsize=(12, 5.5), sharex="col", height_ratios=[1, 1.4])
for col, (profile, name) in enumerate((("P4", "profile4"), ("P1", "profile1"))):
    flight = flights[name].trajectory
    tilt = np.degrees(np.hypot(flight.attitudes[:, 0], flight.attitudes[:, 1]))
    axes[0, col].plot(flight.times, tilt, color="k", linewidth=0.8)
    axes[0, col].set_ylabel("tilt (deg)")
    axes[0, col].set_title(f"{name}: roll and pitch combined")
    for mode in MODES:
        b = band(f"{profile} bounded snapshot {mode}")
        spread = 100 * np.hypot(b["ex_std"], b["ey_std"])
        axes[1, col].plot(b["time"], spread, color=COLOURS[mode], label=mode)
    axes[1, col].set_ylabel("position spread (cm)")
    axes[1, col].set_xlabel("time (s)")
    axes[1, col].legend(loc="upper left")
    if DURATION is not None:
        axes[0, col].set_xlim(0, DURATION)
fig.suptitle("Tilt along the profiles (top) and the spread of the position error over trials")
fig.tight_layout()
plt.show()

# %% [markdown]
# Compare the top and the bottom panels: the 3D spread (orange) leaves the 2D one (blue) in
# steps, and the largest steps sit where the tilt peaks — at 25 s on Profile 4 and at 19 s on
# Profile 1, both the 8° of a hard braking manoeuvre. Between the peaks the two curves grow
# alike. The same noise draws enter the 2D and the 3D run of a trial, so the gap is the tilt's
# doing: a few scans matched while the vehicle leans hardest are enough to set some trials off
# by decimetres, and those offsets stay. The thesis's verdict that these effects do "not
# severely hinder the performance" holds as well: the gap is a fraction of the spread that both
# have anyway.
#
# ## Realistic scans: the thesis's matcher with in-scan motion
#
# The same settings on scans whose beams are taken along the 0.1 s revolution, as a real
# scanner takes them (fewer trials):

# %%
realistic = {}
for profile in FIGURES:
    for mode in MODES:
        snap = final_stats(f"{profile} bounded snapshot {mode}")
        real = final_stats(f"{profile} bounded realistic {mode}")
        realistic[f"{profile} {mode}"] = {
            "snapshot_position_mean_cm": snap["position_mean_cm"],
            "snapshot_heading_std_deg": snap["heading_std_deg"],
            "realistic_position_mean_cm": real["position_mean_cm"],
            "realistic_heading_mean_deg": real["heading_mean_deg"],
            "realistic_heading_std_deg": real["heading_std_deg"],
            "position_ratio": real["position_mean_cm"] / snap["position_mean_cm"],
            "realistic_trials": real["trials"],
        }
results["realistic_scans"] = {k.replace(" ", "_").lower(): v for k, v in realistic.items()}
table = pd.DataFrame(realistic).T
table.columns = [
    "snapshot |position| (cm)",
    "snapshot heading σ (°)",
    "realistic |position| (cm)",
    "realistic heading mean (°)",
    "realistic heading σ (°)",
    "ratio of |position|",
    "realistic trials",
]
table.style.format("{:.1f}").format("{:.0f}", subset=["realistic trials"]).set_caption(
    f"Final errors: snapshot scans ({TRIALS} trials) vs realistic scans, thesis matcher "
    "(rotation ≤ 45°)"
)

# %% [markdown]
# With the beams spread over the revolution a scan taken while moving and turning is bent, and
# matched as if taken from one pose every pair adds an error that does not cancel: the final
# position errors are 1.5–3 times those of snapshot scans at full scale, and the heading drifts
# by several degrees in one direction (the mean, not only the σ, moves). The thesis's figures
# show nothing of this size, which is one reason to think its simulator cast snapshot scans; a
# real vehicle would need the scans de-skewed, as the improved matcher does.
#
# ## The improved matcher, and levelling with an attitude source
#
# The improved matcher on the realistic scans: 2D, 3D, and 3D with every scan levelled by the
# true roll and pitch before matching (an ideal INS; chapter 2 shows that levelling removes the
# stretch of eq 3.7 up to rounding).

# %%
fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex="col")
for col, profile in enumerate(FIGURES):
    for mode in IMPROVED_MODES:
        plot_error_bands(
            band(f"{profile} improved realistic {mode}"),
            axes[:, col],
            label=mode,
            color=COLOURS[mode],
        )
    axes[0, col].set_title(f"{FIGURES[profile].trajectory}, improved matcher")
axes[0, 0].legend(loc="upper left", fontsize=8)
for ax in axes[:, 0]:
    ax.axvspan(*HALLWAY_S, color="0.9", zorder=0)
fig.suptitle(f"Improved matcher, realistic scans, {IMPROVED_TRIALS} trials per setting")
fig.tight_layout()
plt.show()
improved = {}
for profile in FIGURES:
    for mode in IMPROVED_MODES:
        label = f"{profile} improved realistic {mode}"
        entry = final_stats(label)
        entry["degenerate_per_trial"] = (
            float(frame.loc[frame["label"] == label, "degenerate"].sum()) / entry["trials"]
        )
        improved[f"{profile} {mode}"] = entry
results["improved"] = {k.replace(" ", "_").lower(): v for k, v in improved.items()}
results["improved_sigma_ratio"] = {
    f"{p}_{name}".lower(): spread_ratio(
        f"{p} improved realistic {mode}", f"{p} improved realistic 2D"
    )
    for p in FIGURES
    for name, mode in (("3d", "3D"), ("levelled", "3D levelled"))
}
stats_table(improved, "Improved matcher: errors at the end over the trials")

# %% [markdown]
# Left column Profile 4, right column Profile 1; from top to bottom x, y and heading (note the
# scales: centimetres and tenths of a degree). In the room (Profile 1) the improved matcher ends
# within a centimetre and 0.2° in 2D and 3D alike: de-skewing and the refinement against
# line fits take out most of what in-scan motion and tilt put in. What tilt leaves shows in the
# x panel: in 3D (orange) the error wanders 1–2 cm off while the vehicle leans, and levelled
# by the attitude (green) it follows the 2D run (blue) again — levelling removes the stretch of
# eq 3.7. Profile 4 is harder for another reason: in the hallway the walls run along one axis
# only, the matcher flags those matches degenerate and holds the direction along the hallway at
# the predicted motion. When the vehicle brakes hard at 25 s, the prediction is wrong by the
# change of velocity, and the y error (along the hallway) jumps by decimetres in a scan or two,
# in 2D as in 3D; levelling cannot help, since the weakness is the hallway's geometry, not the
# tilt. Chapter 8 looks at the hallway in detail.
#
# ## Thesis vs ours

# %%
f11, f12 = results["fig4_11"], results["fig4_12"]
r11, r12 = f11["sigma_ratio_3d_over_2d"], f12["sigma_ratio_3d_over_2d"]
wt = results["wrong_turns"]
real_p1 = results["realistic_scans"]["p1_2d"]


WIDER = 1.25  # σ ratios within 0.8–1.25 are "about equal" at 25 trials


def verdict(ratio):
    return "wider" if ratio > WIDER else ("narrower" if ratio < 1 / WIDER else "about equal")


def means(entry):
    return (
        f"x {entry['2d']['x_mean_cm']:.0f} / {entry['3d']['x_mean_cm']:.0f} cm, "
        f"y {entry['2d']['y_mean_cm']:.0f} / {entry['3d']['y_mean_cm']:.0f} cm, heading "
        f"{entry['2d']['heading_mean_deg']:.1f} / {entry['3d']['heading_mean_deg']:.1f}° (2D / 3D)"
    )


def spreads(ratio):
    return (
        f"σ 3D/2D at the end: x {ratio['x_final']:.2f}, y {ratio['y_final']:.2f}, heading "
        f"{ratio['heading_final']:.2f}; over the run: x {ratio['x_mean_over_run']:.2f}, "
        f"y {ratio['y_mean_over_run']:.2f}"
    )


sigma_error = 100 / math.sqrt(2 * (TRIALS - 1))
comparison = pd.DataFrame(
    [
        [
            "Fig 4.11 (P4, 4 cm, f15): final means",
            "very similar, often coinciding",
            means(f11),
            "means differ by less than the spread of single trials",
        ],
        [
            "Fig 4.11: spread",
            "3D more spread out, especially y at the end",
            spreads(r11),
            f"y at the end {verdict(r11['y_final'])} in 3D; σ from {TRIALS} trials is uncertain "
            f"by about ±{sigma_error:.0f} %",
        ],
        [
            "Fig 4.12 (P1, 2 cm, f10): final means",
            "similar",
            means(f12),
            "means differ by less than the spread of single trials",
        ],
        [
            "Fig 4.12: spread",
            "3D larger ending σ",
            spreads(r12),
            f"x at the end {verdict(r12['x_final'])}, y {verdict(r12['y_final'])} in 3D",
        ],
        [
            "wrong turns of the whole-circle search",
            "none reported",
            f"P4: {wt['p4_exact_2d']} (2D), {wt['p4_exact_3d']} (3D) of {TRIALS}; P1: "
            f"{wt['p1_exact_2d']}, {wt['p1_exact_3d']}; bounded to ±45°: none",
            "our hallway is symmetric under a half turn; the figures use the bounded search",
        ],
        [
            "scans with in-scan motion",
            "not simulated (most likely)",
            f"P1 2D: |position| {real_p1['realistic_position_mean_cm']:.0f} cm vs "
            f"{real_p1['snapshot_position_mean_cm']:.0f} cm with snapshot scans "
            f"(× {real_p1['position_ratio']:.1f})",
            "a real scanner's beams span the 0.1 s revolution; the thesis's matcher assumes "
            "one pose per scan",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison.style.hide(axis="index")

# %%
note = (
    "snapshot scans and the rotation search bounded to ±45° (the whole-circle search takes "
    f"wrong turns: P4 {wt['p4_exact_2d'] + wt['p4_exact_3d']} of {2 * TRIALS} trials)"
)
results["reproduction"] = [
    reproduction_row(
        "Fig 4.11",
        "2D vs 3D on Profile 4 (4 cm, 10 Hz, filter 15)",
        "similar means; 3D more spread out, especially y at the end",
        spreads(r11),
        "reproduced" if r11["y_final"] > WIDER else "differs",
        note,
    ),
    reproduction_row(
        "Fig 4.12",
        "2D vs 3D on Profile 1 (2 cm, 10 Hz, filter 10)",
        "similar; 3D larger ending σ",
        spreads(r12),
        "reproduced" if max(r12["x_final"], r12["y_final"]) > WIDER else "differs",
        note,
    ),
]
write_results(RESULTS_DIR, "06_2d_vs_3d", results)

# %% [markdown]
# ## Recap
#
# * Simulated with the full attitude, the quadrotor's scans stretch and shift where it leans
#   (eq 3.7, chapter 2); the thesis's matcher takes that as motion. The 2D and 3D means stay
#   together and the 3D trials spread more in y at the end of both profiles — the trend of the
#   thesis's Fig 4.11 and 4.12 — with the widening concentrated at the 8° braking manoeuvres.
#   In x the 3D spread is no larger.
# * As written, with its rotation searched over the whole circle, the thesis's matcher picks a
#   half turn in the hallway in every trial of Profile 4, and now and then a quarter turn in the
#   room; bounding the search to ±45° per scan, as the thesis's section 3.3 suggests for harsher
#   scenes, removes that and changes nothing else until a wrong turn or a rejected tie.
# * On realistic scans, beams spread over the revolution, the thesis's matcher drifts 1.5–3 times
#   further and its heading drifts one way: the thesis's simulation was most likely of snapshot
#   scans.
# * The improved matcher is within centimetres in the room in 2D and 3D; levelling by the
#   attitude removes the little that tilt leaves. In the hallway its degenerate matches hold one
#   direction at the predicted motion, which a hard brake turns into a jump of decimetres.
