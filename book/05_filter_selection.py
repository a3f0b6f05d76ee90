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
# # Choosing the smoothing filter
#
# The thesis's estimator smooths each scan with a moving average of 1 to 20 consecutive points
# before it takes the directions between neighbours (section 3.3.3): without it, "out of 720
# measurements occupying 3600 bins, the maximum value in any bin was 3", and the angle histogram
# has nothing to correlate; with a filter of 15 "the maximum values ranged between 15 and 20
# depending on the location in the room", and "increasing the filter setting beyond 20 reduced
# the spikes". Section 4.1.4 then picks the filter length by Monte Carlo: Profile 3, 2 cm of
# noise, 10 Hz, 25 trials per setting, the mean and σ of the x, y and heading errors at the end
# and along the run (Fig 4.6–4.9), and the 25 estimated paths for filters 5 and 15 (Fig 4.10).
# Its verdict: "the best filter would be at a setting between 10 and 15"; the low settings pick
# up "a heading error throughout the run which greatly impacts the algorithms accuracy to compute
# X and Y translation". This chapter measures the peak counts on simulated scans of the flight
# and repeats the selection.
#
# What stands in for what: the `ant` layout and Profile 3 of chapters 1–2, the thesis-exact
# matcher of chapter 3 with the thesis's odometry (each scan against the previous one), and
# snapshot scans (every beam of a scan from one pose), for the reasons chapter 4 measured: with
# them the thesis-exact matcher drifts at the thesis's rates. Errors are along the room's axes
# (x east, y north), as the thesis's navigation frame. The improved matcher (line-fit directions
# instead of the filter) runs beside it on the same kind of scans, with fewer trials.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
TRIALS = 25
IMPROVED_TRIALS = 4
FILTERS = [0, 2, 3, 5, 7, 10, 12, 15, 17, 20]
IMPROVED_FILTERS = [0, 10, 20]
PEAK_FILTERS = list(range(31))
WORKERS = 2
CACHE_DIR = None
RESULTS_DIR = "../build/full/results"

# %%
import concurrent.futures
import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.experiments import (
    Trial,
    final_errors,
    grid,
    heading_failures,
    in_navigation_frame,
    summarize,
    sweeps,
)
from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.matchers import ThesisHistogramMatcher
from ladar_core.navigation.odometry import OdometryConfig
from ladar_core.plotting import plot_scene, use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.vehicle import builtin_profile

use_book_style()
if QUICK:
    TRIALS, IMPROVED_TRIALS = 3, 1
    FILTERS, IMPROVED_FILTERS = [0, 5, 10, 15, 20], [0, 15]
DURATION = 12.0 if QUICK else None  # quick runs fly the first 12 s of Profile 3
results = {
    "seed": SEED,
    "quick": QUICK,
    "trials": TRIALS,
    "improved_trials": IMPROVED_TRIALS,
    "filters": FILTERS,
    "duration_s": DURATION,
}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")

# %% [markdown]
# ## The runs
#
# One sweep of the thesis-exact matcher over the filter settings (`TRIALS` trials each) and one
# of the improved matcher at a few settings (`IMPROVED_TRIALS` each: it costs about five times as
# much per trial). At full scale the thesis-exact sweep takes 10 of the 21 settings 0–20 — 0, 2,
# 3, 5 and 7, then every second or third — to keep the chapter within about two minutes on two
# cores (`FILTERS = list(range(21))` runs them all). The improved matcher runs without in-scan
# motion compensation here, since snapshot scans have no in-scan motion to undo. The two sweeps
# run side by side (`sweeps`) on one pool of worker processes, every trial cached under
# `build/cache/experiments`.

# %%
BASE = Trial(trajectory="profile3", noise=0.02, rate=10.0, in_scan_motion=False, duration=DURATION)
thesis_settings = [
    dataclasses.replace(t, label="thesis") for t in grid(BASE, filter_setting=FILTERS)
]
improved_settings = [
    dataclasses.replace(t, label="improved")
    for t in grid(
        dataclasses.replace(BASE, matcher="histogram", odometry=OdometryConfig(deskew_passes=0)),
        filter_setting=IMPROVED_FILTERS,
    )
]
with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    flight_job = pool.submit(builtin_profile, "profile3")
    frame = sweeps(
        [(improved_settings, IMPROVED_TRIALS), (thesis_settings, TRIALS)],
        root_seed=SEED,
        executor=pool,
        progress=False,
        cache_dir=CACHE_DIR,
    )
    flight = flight_job.result()
results["sweep"] = dict(frame.attrs)
print(
    "{trials} trials ({computed} computed, {cached} cached), {seconds:.0f} s".format(**frame.attrs)
)
p3 = flight.trajectory.to_2d()
frame = in_navigation_frame(frame, {"profile3": p3.interpolate(p3.start)})

# %% [markdown]
# ## The angle-histogram peaks (section 3.3.3)
#
# The thesis looked at single scans and the highest bin of their 0.1° angle histograms. We take
# a scan every second along Profile 3 (44 scans: the room, the door, the hallway), smooth it at
# each setting from 0 to 30 points, and read the highest bin of the histogram the thesis-exact
# matcher itself builds from it (`ThesisHistogramMatcher.prepare`: the filtered points and their
# 3600-bin histogram).

# %%
run = simulate_run(
    ant, p3, ld_oem, noise_sigma=0.02, rng=np.random.default_rng([SEED, 1]), in_scan_motion=False
)
peak_scans = run.scans[::10]
peak_at = np.array([s.time for s in peak_scans]) - run.scans[0].time
peaks = np.array(
    [
        [ThesisHistogramMatcher(filter_setting=f).prepare(s)[1].max() for s in peak_scans]
        for f in PEAK_FILTERS
    ]
)  # (filters, scans): points in the fullest 0.1 deg bin
in_hallway = p3.interpolate(peak_at + p3.start)[:, 0] > 21.0
peak_table = pd.DataFrame(
    {
        "median": np.median(peaks, axis=1),
        "min": peaks.min(axis=1),
        "max": peaks.max(axis=1),
        "median in the room": np.median(peaks[:, ~in_hallway], axis=1),
        "median in the hallway": np.median(peaks[:, in_hallway], axis=1),
    },
    index=pd.Index(PEAK_FILTERS, name="filter"),
)
results["peak_counts"] = {
    "scans": len(peak_scans),
    "hallway_scans": int(in_hallway.sum()),
    "points_per_scan_median": float(np.median([s.n_valid for s in peak_scans])),
    "by_filter": {
        str(f): {k: float(v) for k, v in peak_table.loc[f].items()} for f in PEAK_FILTERS
    },
    "filter_of_highest_median": int(peak_table["median"].idxmax()),
    "thesis": {"0": 3, "15": [15, 20]},
}
fig, ax = plt.subplots(figsize=(8, 4))
ax.fill_between(PEAK_FILTERS, peak_table["min"], peak_table["max"], color="tab:blue", alpha=0.2)
ax.plot(PEAK_FILTERS, peak_table["median"], "o-", color="tab:blue", label="median of 44 scans")
ax.plot(PEAK_FILTERS, peak_table["median in the room"], "--", color="tab:green", label="room")
ax.plot(PEAK_FILTERS, peak_table["median in the hallway"], ":", color="tab:red", label="hallway")
ax.errorbar([0, 15], [3, 17.5], yerr=[[0, 2.5], [0, 2.5]], fmt="ks", label="thesis")
ax.set_xlabel("filter setting (points averaged)")
ax.set_ylabel("points in the fullest 0.1° bin")
ax.set_title("Peak of the angle histogram along Profile 3 (2 cm noise; band: min–max)")
ax.legend(loc="upper left", fontsize=8)
plt.show()
peak_table.loc[[0, 1, 2, 3, 5, 10, 15, 20, 25, 30]].round(1)

# %% [markdown]
# In the room, without the filter, the fullest bin holds a handful of the scan's points, as the
# thesis found: consecutive points a centimetre or two apart along a wall, with 2 cm of noise
# across it, point in every direction. The peak rises steeply up to about 10 points and then
# more slowly; at 15 it lies just under the thesis's 15–20 (the thesis's real scans had less
# noise than our 2 cm, chapter 1). In the hallway the peak is high even without the filter:
# most of its points lie along two long walls seen at a grazing angle, where neighbouring points
# are tens of centimetres apart and the noise across the wall hardly turns the segment between
# them. Beyond 20 the thesis saw the spikes fall as "significant portions of walls were mixing
# with adjacent walls"; in our layout of long walls the peak keeps growing slowly to 30 — the
# price of long filters is paid in the rounded corners of chapter 3, not in the peak height.
#
# ## Statistics over the trials (Fig 4.6)
#
# The thesis judged each setting by "the statistics of the X and Y error and standard deviation
# at the end of the simulated profile, along with the average X and Y error and standard
# deviation across the entire run". Each dot below is one trial; the line joins the means.

# %%
KEYS = ["label", "filter_setting"]
per_trial, over = final_errors(frame, by=KEYS)
run_mean = frame.groupby([*KEYS, "replicate"])[["ex", "ey"]].mean().reset_index()
flips = heading_failures(frame, by=KEYS, threshold_deg=45.0)
enters_hallway = float(p3.times[p3.poses[:, 0] > 21.0][0] - p3.start)
room_part = frame[frame["time"] < enters_hallway]
room_trials, room_over = final_errors(room_part, by=KEYS)
thesis_trials = per_trial[per_trial["label"] == "thesis"]
fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
for row, (table, what) in enumerate(
    ((thesis_trials, "at the end"), (run_mean[run_mean["label"] == "thesis"], "run average"))
):
    for col, axis in enumerate(("ex", "ey")):
        ax = axes[row, col]
        ax.plot(table["filter_setting"], 100 * table[axis], ".", color="tab:blue", alpha=0.5)
        means = table.groupby("filter_setting")[axis].mean()
        ax.plot(means.index, 100 * means, "o-", color="k", label="mean")
        ax.set_yscale("symlog", linthresh=50.0)
        ax.set_ylabel(f"{axis[1]} error {what} (cm)")
        ax.legend(loc="lower right", fontsize=8)
for ax in axes[1]:
    ax.set_xlabel("filter setting (points)")
fig.suptitle(
    f"Fig 4.6 — each of the {TRIALS} trials per filter, Profile 3, 2 cm, 10 Hz, thesis-exact "
    "(linear within ±50 cm, logarithmic beyond)"
)
fig.tight_layout()
plt.show()

# %% [markdown]
# Read the columns of dots from left to right. Up to 3 points the trials scatter over metres
# even in the run average; from 5 on the run averages gather, more and more of them within tens
# of centimetres. But at the end of the flight most dots of every setting lie metres away: these
# are the trials whose heading took a half turn in the hallway (chapter 4: between two long
# parallel walls the half-turn peak of the angle correlation is within a few per cent of the
# true one, and the thesis-exact matcher searches the whole circle). Our Profile 3 stops and
# turns round inside the hallway; the thesis does not report that failure. To see the filter's
# own effect, the tables give every statistic twice: over the whole flight, as the thesis did,
# and over the part of it in the room, before the vehicle enters the hallway.


# %%
def filter_stats(over_table, trials, label):
    """cm and degrees per filter setting of one matcher, from final_errors()."""
    rows = over_table[over_table["label"] == label].set_index("filter_setting")
    med = trials[trials["label"] == label].groupby("filter_setting")["epos"].median()
    return pd.DataFrame(
        {
            "x mean (cm)": 100 * rows["ex_mean"],
            "x σ (cm)": 100 * rows["ex_std"],
            "y mean (cm)": 100 * rows["ey_mean"],
            "y σ (cm)": 100 * rows["ey_std"],
            "heading mean (°)": np.degrees(rows["eheading_mean"]),
            "heading σ (°)": np.degrees(rows["eheading_std"]),
            "position median (cm)": 100 * med,
        }
    )


flip_count = flips.groupby(KEYS)["failed"].sum()
whole = filter_stats(over, per_trial, "thesis")
whole["trials with a wrong turn"] = flip_count.loc["thesis"]
room = filter_stats(room_over, room_trials, "thesis")
room["trials with a wrong turn"] = (
    heading_failures(room_part, by=KEYS, threshold_deg=45.0)
    .groupby(KEYS)["failed"]
    .sum()
    .loc["thesis"]
)
results["thesis_whole_run"] = {str(f): row.to_dict() for f, row in whole.iterrows()}
results["thesis_room_part"] = {str(f): row.to_dict() for f, row in room.iterrows()}
results["enters_hallway_s"] = enters_hallway
print(f"whole flight ({frame['time'].max():.0f} s)")
whole.round(2)

# %%
print(f"the room part: the first {enters_hallway:.1f} s, up to the door")
room.round(2)

# %% [markdown]
# In the room part the filter's effect stands out as the thesis describes it. Without the
# filter, or with two or three points, the heading σ reaches tens of degrees: raw segment
# directions give a flat angle histogram, whose correlation peak the noise moves, now and then
# to one of the room's quarter turns; every heading error then turns all later translations the
# wrong way, which is what the x and y σ show. The wrong turns become rarer as the filter grows
# (last column) and stop at 12 points; from there the heading σ stays near a degree and the
# positions within tens of centimetres, smallest at 12–15 and growing slowly to 20. Over the
# whole flight the hallway's half turns dominate every setting, and the means are no guide.
#
# ## Mean and σ along the run (Fig 4.7–4.9)

# %%
SHOWN = [f for f in (0, 5, 10, 15, 20) if f in FILTERS]
colours = dict(
    zip(
        SHOWN,
        ["tab:red", "tab:orange", "tab:green", "tab:blue", "tab:purple"][: len(SHOWN)],
        strict=True,
    )
)
bands = summarize(frame, by=KEYS)
fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
for f in SHOWN:
    b = bands[(bands["label"] == "thesis") & (bands["filter_setting"] == f)]
    for row, (axis, scale) in enumerate((("ex", 100), ("ey", 100), ("eheading", 180 / math.pi))):
        axes[row, 0].plot(b["time"], scale * b[f"{axis}_mean"], color=colours[f], label=f"{f}")
        axes[row, 1].plot(b["time"], scale * b[f"{axis}_std"], color=colours[f], label=f"{f}")
for row, name in enumerate(("x error (cm)", "y error (cm)", "heading error (deg)")):
    axes[row, 0].set_ylabel(f"mean {name}")
    axes[row, 1].set_ylabel(f"σ of {name}")
for ax in axes.flat:
    ax.set_yscale("symlog", linthresh=10.0 if ax not in axes[2] else 1.0)
    ax.axvline(enters_hallway, color="0.5", linestyle=":")
for ax in axes[:, 1]:
    ax.set_ylim(bottom=0.0)
for ax in axes[2]:
    ax.set_xlabel("time (s)")
fig.legend(
    *axes[0, 0].get_legend_handles_labels(),
    title="filter setting",
    loc="lower center",
    ncols=len(SHOWN),
    bbox_to_anchor=(0.5, -0.04),
)
axes[0, 0].set_title("Fig 4.7 and 4.9 (left): mean over the trials")
axes[0, 1].set_title("Fig 4.8 and 4.9 (right): σ over the trials")
fig.suptitle("Profile 3, 2 cm, 10 Hz, thesis-exact; dotted: the vehicle enters the hallway")
fig.tight_layout()
plt.show()

# %% [markdown]
# Left of the dotted line the order of the settings is the thesis's: filter 0 (red) picks up
# heading error within seconds and its σ in x and y grows with it; 5 (orange) later and less; 15
# and 20 keep the heading σ near a degree, and 10 does too but for the one trial that takes a
# quarter turn early on. Right of it, in the hallway, the σ of every setting jumps to the size of
# a half turn. (Vertical scales are linear near zero and logarithmic beyond.)
#
# ## 25 estimated paths for filters 5 and 15 (Fig 4.10)

# %%
path_filters = [f for f in (5, 15) if f in FILTERS]
fig, axes = plt.subplots(1, len(path_filters), figsize=(13, 6), sharey=True, squeeze=False)
results["paths"] = {}
for ax, f in zip(axes[0], path_filters, strict=True):
    plot_scene(ant, ax)
    part = frame[(frame["label"] == "thesis") & (frame["filter_setting"] == f)]
    for _, trial in part.groupby("replicate"):
        ax.plot(trial["x_est"], trial["y_est"], color="tab:blue", linewidth=0.6, alpha=0.6)
    first = part[part["replicate"] == part["replicate"].min()]
    ax.plot(first["x_true"], first["y_true"], color="k", linewidth=1.5, label="true path")
    ax.plot([], [], color="tab:blue", label="estimated paths")
    end = part.sort_values("time").groupby("replicate").last()
    inside = (end["x_est"].between(-1, 26)) & (end["y_est"].between(-2, 17))
    results["paths"][str(f)] = {
        "trials": len(end),
        "ending_in_view": int(inside.sum()),
        "final_position_median_cm": float(100 * np.median(np.hypot(end["ex"], end["ey"]))),
    }
    ax.set_xlim(-1, 26)
    ax.set_ylim(-2, 17)
    ax.set_aspect("equal")
    ax.set_title(
        f"filter {f}: {inside.sum()} of {len(end)} paths end within this view, "
        f"median end error {results['paths'][str(f)]['final_position_median_cm']:.0f} cm"
    )
    ax.set_xlabel("x, east (m)")
    ax.legend(loc="upper right", fontsize=8)
axes[0, 0].set_ylabel("y, north (m)")
for ax in axes[0, 1:]:
    ax.set_ylabel("")
fig.suptitle(f"Fig 4.10 — the {TRIALS} estimated paths of Profile 3, thesis-exact, 2 cm, 10 Hz")
fig.tight_layout()
plt.show()

# %% [markdown]
# With filter 5 the estimated paths fan out from the first turn on, each bent by its own heading
# error; with filter 15 they follow the true path through the room and the door, and those that
# leave it do so in the hallway, where a half turn sends them down the hallway instead of back
# into the room. "Both are able to estimate the approximate trajectory, however the setting of 15
# is much closer to truth", in the thesis's words — here with the hallway's exception.
#
# ## The improved matcher beside it

# %%
improved_whole = filter_stats(over, per_trial, "improved")
improved_room = filter_stats(room_over, room_trials, "improved")
results["improved_whole_run"] = {str(f): r.to_dict() for f, r in improved_whole.iterrows()}
results["improved_room_part"] = {str(f): r.to_dict() for f, r in improved_room.iterrows()}
pd.concat({"whole flight": improved_whole, "room part": improved_room}).round(2)

# %% [markdown]
# The improved matcher takes its directions from line fits over neighbouring points, which do
# the filter's work without its side effects; without the filter its errors over the whole
# flight, hallway included, are a centimetre or two, and a moving-average filter on top makes
# them worse (rounded corners are not walls). Its search window of ±30° about the predicted turn
# keeps the half turn out.
#
# ## The best setting

# %%
room_rms = (
    room_trials[room_trials["label"] == "thesis"]
    .groupby("filter_setting")["epos"]
    .agg(lambda e: float(np.sqrt(np.mean(np.square(e)))))
)
whole_median = whole["position median (cm)"]
results["best_filter"] = {
    "room_part_rms": int(room_rms.idxmin()),
    "room_part_rms_cm": float(100 * room_rms.min()),
    "whole_run_median": int(whole_median.idxmin()),
    "whole_run_median_cm": float(whole_median.min()),
    "room_heading_sigma_deg": {str(f): float(v) for f, v in room["heading σ (°)"].items()},
    "room_rms_cm": {str(f): float(100 * v) for f, v in room_rms.items()},
    "thesis": [10, 15],
}
best = pd.DataFrame(
    {
        "room part: RMS final position error (cm)": 100 * room_rms,
        "room part: heading σ (°)": room["heading σ (°)"],
        "whole flight: median final position error (cm)": whole_median,
    }
)
best.round(2)

# %% [markdown]
# ## Thesis vs ours

# %%
pc = results["peak_counts"]["by_filter"]
b = results["best_filter"]
low = [f for f in FILTERS if f <= 3]
good = [f for f in FILTERS if 10 <= f <= 15]
comparison = pd.DataFrame(
    [
        [
            "max angle-histogram bin, no filter (720 points, 3600 bins)",
            "3 ('3 or 4')",
            f"{pc['0']['median']:.0f} (range {pc['0']['min']:.0f}–{pc['0']['max']:.0f}) over "
            f"{results['peak_counts']['scans']} scans of Profile 3",
            "same: raw directions scatter over tens of degrees",
        ],
        [
            "max bin, filter 15",
            "15–20 depending on the location",
            f"{pc['15']['median']:.0f} ({pc['15']['min']:.0f}–{pc['15']['max']:.0f}); room "
            f"{pc['15']['median in the room']:.0f}, "
            f"hallway {pc['15']['median in the hallway']:.0f}",
            "the thesis's real scans had less noise than our 2 cm (chapter 1: 0.91 cm measured)",
        ],
        [
            "max bin beyond filter 20",
            "falls (walls mix with adjacent walls)",
            f"{pc['20']['median']:.0f} at 20, {pc['30']['median']:.0f} at 30",
            "our layout's walls are long; its corners are few, so mixing costs little peak",
        ],
        [
            "low filter settings",
            "pick up heading error, large σ in x and y",
            "room part, heading σ "
            + ", ".join(f"{room.loc[f, 'heading σ (°)']:.0f}° (filter {f})" for f in low)
            + " vs "
            + ", ".join(f"{room.loc[f, 'heading σ (°)']:.1f}° ({f})" for f in good),
            "holds",
        ],
        [
            "best filter",
            "between 10 and 15",
            f"{b['room_part_rms']} (room part, RMS {b['room_part_rms_cm']:.0f} cm); "
            f"{b['whole_run_median']} (whole flight, median {b['whole_run_median_cm']:.0f} cm)",
            "holds in the room; the hallway's half turns add noise to the whole-flight ranking",
        ],
        [
            "Profile 3, whole flight",
            "no failure reported at 10 Hz",
            f"{int(whole['trials with a wrong turn'].min())}–"
            f"{int(whole['trials with a wrong turn'].max())} of {TRIALS} trials per setting take "
            "a wrong turn (a heading jump over 45°), most in the hallway",
            "our Profile 3 turns round inside a symmetric hallway (chapter 4)",
        ],
        [
            "improved matcher (not in the thesis)",
            "—",
            "whole flight, median "
            + ", ".join(
                f"{improved_whole.loc[f, 'position median (cm)']:.1f} cm (filter {f})"
                for f in IMPROVED_FILTERS
            ),
            f"{IMPROVED_TRIALS} trials per setting; line fits replace the filter",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
results["comparison"] = comparison.to_dict(orient="records")
best_in_range = 10 <= b["room_part_rms"] <= 15
low_worse = min(room.loc[f, "heading σ (°)"] for f in low) > max(
    room.loc[f, "heading σ (°)"] for f in good
)
results["reproduction"] = [
    reproduction_row(
        "Fig 4.6–4.10",
        "best filter setting, Profile 3, 2 cm, 10 Hz",
        "between 10 and 15",
        f"{b['room_part_rms']} (room part, RMS {b['room_part_rms_cm']:.0f} cm); "
        f"{b['whole_run_median']} over the whole flight",
        "reproduced" if best_in_range else "differs",
        "the hallway's half turns swamp the whole-flight ranking, so the room part decides"
        if best_in_range
        else "another setting ranked first in the room part",
    ),
    reproduction_row(
        "Fig 4.6–4.10",
        "low filter settings pick up heading error",
        "large heading error and σ at low settings",
        "heading σ "
        + ", ".join(f"{room.loc[f, 'heading σ (°)']:.0f}° ({f})" for f in low)
        + " vs "
        + ", ".join(f"{room.loc[f, 'heading σ (°)']:.1f}° ({f})" for f in good),
        "reproduced" if low_worse else "differs",
        "" if low_worse else "low settings were not worse in heading",
    ),
    reproduction_row(
        "Fig 3.12–3.13",
        "max angle-histogram bin on the scans of Profile 3, no filter / filter 15",
        "3 / 15–20",
        f"{pc['0']['median']:.0f} / {pc['15']['median']:.0f} "
        f"(room {pc['15']['median in the room']:.0f}, "
        f"hallway {pc['15']['median in the hallway']:.0f})",
        "reproduced" if pc["0"]["median"] <= 5 and pc["15"]["median"] >= 10 else "differs",
        "our 2 cm noise is above the thesis's real scans' 0.91 cm",
    ),
]
write_results(RESULTS_DIR, "05_filter_selection", results)

# %% [markdown]
# ## Recap
#
# * Without smoothing the 0.1° angle histogram of a 2 cm-noise scan peaks at a handful of its
#   720 points, as the thesis's did; a moving average of 10–20 points raises the peak several
#   times, to about the thesis's 15–20 at filter 15.
# * In the room, the thesis-exact matcher's errors follow the filter as the thesis says: low
#   settings pick up heading error and with it large x and y errors; the best settings are 12–15
#   points, inside the thesis's 10–15 (at 10 one trial in 25 still takes a quarter turn).
# * In our Profile 3's hallway the whole-circle rotation search takes half turns at every filter
#   setting, which the thesis did not report; over the whole flight this swamps the filter's
#   effect.
# * The improved matcher's line-fit directions make the filter unnecessary, and its bounded
#   rotation search keeps it out of the hallway's trap: centimetres over the whole flight.
