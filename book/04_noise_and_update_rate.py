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
# # Noise and update rate
#
# Thesis sections 4.1.2–4.1.3 fly the simulated quadrotor through the ANT Center 25 times per
# setting, estimate its path with histogram correlation, and compare the errors in x, y and
# heading over the trials: at range noise of 0, 2 and 3.8 cm, and at update rates of 10, 5 and
# 1 Hz. Two claims come out of it. On Profile 1 (around the room and back) "a slower update rate
# provides a more accurate solution. Both 1 and 5 Hz perform similar, and better than the 10 Hz"
# (Fig 4.3). On Profile 3 (the same 3 m further east, into the hallway) 1 Hz performs poorly
# (Fig 4.4): "As the scans are matched at 9 and 10 seconds none of the 25 trials estimates a
# correct translation", while "the heading angle still performed well" (Fig 4.5). This chapter
# runs the same Monte Carlo experiments with `ladar_core.evaluation.experiments`, the thesis-exact
# matcher
# reproducing the thesis's figures and the package's improved matcher beside it.
#
# The errors are the thesis's: estimate minus truth in x, y and heading, both paths starting
# from the true first pose, with x and y along the room's axes (x east, y north: the thesis's
# navigation frame).
#
# What stands in for what:
#
# * **The thesis's MATLAB simulation** is `ladar_core.evaluation.experiments`: the `ant` layout of
#   chapter 1,
#   the quadrotor Profiles 1 and 3 of chapter 2, the LD-OEM 1000 (720 beams, 10 Hz), and 25
#   trials per setting, each with its own seeded noise.
# * **The thesis's estimator** is `ThesisHistogramMatcher` (chapter 3), each scan matched against
#   the previous one with no prediction (`THESIS_ODOMETRY`), filter setting 10 as in Fig 4.3–4.5.
#   The improved matcher (`matcher="histogram"`: line-fit directions, prediction, keyframes,
#   in-scan motion compensation) runs on the same flights with fewer trials, because it costs
#   about fifteen times as much per trial.
# * **Snapshot scans.** A real spinning scanner takes its 720 beams over 0.1 s while the vehicle
#   flies on (in-scan motion); the thesis's text says nothing of it ("the simulation is provided
#   with the perfect scan measurements for the selected flight profile") and its estimator has
#   no compensation. Its figures are reproduced here with every beam of a scan taken from one
#   pose (`Trial(in_scan_motion=False)`); a section below measures what real in-scan motion does
#   to the thesis's estimator, and why that makes snapshots the likely form of the thesis's
#   simulated scans.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
TRIALS = 25
IMPROVED_TRIALS = 4
WORKERS = 2
SPEEDUP = 1.3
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
from ladar_core.frames import wrap_angle
from ladar_core.matchers import ThesisHistogramMatcher
from ladar_core.plotting import plot_error_bands, use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan
from ladar_core.sim.trajectory import Trajectory2D
from ladar_core.vehicle import builtin_profile

use_book_style()
if QUICK:
    TRIALS, IMPROVED_TRIALS = 3, 1
DURATION = 12.0 if QUICK else None  # quick runs fly the first 12 s of every profile
results = {
    "seed": SEED,
    "quick": QUICK,
    "trials": TRIALS,
    "improved_trials": IMPROVED_TRIALS,
    "duration_s": DURATION,
}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")
RATES = [10.0, 5.0, 1.0]
RATE_COLOURS = {10.0: "tab:blue", 5.0: "tab:orange", 1.0: "tab:green"}

# %% [markdown]
# ## The experiments
#
# Every setting is a `Trial`; a label names the estimator and the kind of scan. The thesis-exact
# settings run `TRIALS` trials (25, as the thesis), the improved matcher `IMPROVED_TRIALS` (4 at
# full scale; it costs about 7 s of one core per 10 Hz trial against the thesis-exact 0.5 s, because
# it matches each flight three times, twice more to compensate in-scan motion), the noise-free
# settings one trial (without noise every trial is the same). The improved matcher runs on scans
# with in-scan motion, as a real scanner gives them, with its own defaults (no moving-average
# filter: its line fits replace it). Last, the setting that explains Fig 4.5: Profile 3 flown
# `SPEEDUP` = 1.3 times faster (its 44 s in 33.8 s, cruising at 2.1 m/s instead of 1.6 m/s), at 1
# Hz.
#
# The three sweeps share one pool of worker processes (`sweeps` runs them side by side, so that
# no worker waits for the end of a sweep), and every trial is cached under
# `build/cache/experiments`: a second run of this chapter reads them back in seconds. The flights
# themselves are replayed by the workers, which need them anyway (the quadrotor simulation costs
# each process about 5 s).

# %%
THESIS = Trial(noise=0.02, filter_setting=10, in_scan_motion=False, duration=DURATION)
IMPROVED = Trial(noise=0.02, matcher="histogram", duration=DURATION)


def labelled(trials, label):
    return [dataclasses.replace(t, label=label) for t in trials]


with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    flights = dict(
        zip(
            ("profile1", "profile3"),
            pool.map(builtin_profile, ["profile1", "profile3"]),
            strict=True,
        )
    )
    p3_planar = flights["profile3"].trajectory.to_2d()
    faster = Trajectory2D(
        p3_planar.times / SPEEDUP, p3_planar.poses, name=f"profile3, {SPEEDUP:g}x faster"
    )
    thesis_settings = [
        *labelled(grid(THESIS, trajectory=["profile1", "profile3"], rate=RATES), "thesis"),
        *labelled([dataclasses.replace(THESIS, noise=0.038)], "thesis"),
        *labelled(
            grid(dataclasses.replace(THESIS, in_scan_motion=True), rate=RATES),
            "thesis, in-scan motion",
        ),
        *labelled(
            [dataclasses.replace(THESIS, trajectory=faster, rate=1.0)], "thesis, faster flight"
        ),
    ]
    improved_settings = labelled(
        [
            *grid(IMPROVED, trajectory=["profile1", "profile3"], rate=RATES),
            dataclasses.replace(IMPROVED, noise=0.038),
        ],
        "improved",
    )
    noise_free = [
        *labelled([dataclasses.replace(THESIS, noise=0.0)], "thesis"),
        *labelled([dataclasses.replace(IMPROVED, noise=0.0)], "improved"),
    ]
    frame = sweeps(
        [(improved_settings, IMPROVED_TRIALS), (thesis_settings, TRIALS), (noise_free, 1)],
        root_seed=SEED,
        executor=pool,
        progress=False,
        cache_dir=CACHE_DIR,
    )
results["sweep"] = dict(frame.attrs)
print(
    "{trials} trials ({computed} computed, {cached} cached) in {seconds:.0f} s".format(
        **frame.attrs
    )
)
frame["trajectory"] = frame["trajectory"].where(
    frame["label"] != "thesis, faster flight", "profile3 faster"
)
start_poses = {
    name: flights[name].trajectory.to_2d().interpolate(flights[name].trajectory.start)
    for name in flights
}
start_poses["profile3 faster"] = start_poses["profile3"]
frame = in_navigation_frame(frame, start_poses)
KEYS = ["label", "trajectory", "noise", "rate"]
bands = summarize(frame, by=KEYS)
per_trial, over = final_errors(frame, by=KEYS)
flips = heading_failures(frame, by=KEYS, threshold_deg=45.0)
# Bands over the trials that took no wrong turn (a heading jump of more than 45 deg between two
# scans); the tables count the others and give the statistics over all trials.
kept = flips.loc[~flips["failed"], [*KEYS, "replicate"]]
# A jump of the position error by more than 2 m between two scans: a translation outside the
# +-2 m the 4 m modulo window can show (see Fig 4.5 below).
ordered = frame.sort_values([*KEYS, "replicate", "time"], kind="stable")
step_jump = ordered.groupby([*KEYS, "replicate"])[["ex", "ey"]].diff().abs().max(axis=1)
aliases = (
    ordered.assign(jump=step_jump.fillna(0.0))
    .groupby([*KEYS, "replicate"])["jump"]
    .max()
    .gt(2.0)
    .rename("alias")
    .reset_index()
)
clean_bands = summarize(frame.merge(kept, on=[*KEYS, "replicate"]), by=KEYS)


def pick(table, label, trajectory="profile1", noise=0.02, rate=10.0):
    """Rows of one setting of a frame with the KEYS columns."""
    rows = table[
        (table["label"] == label)
        & (table["trajectory"] == trajectory)
        & np.isclose(table["noise"], noise)
        & np.isclose(table["rate"], rate)
    ]
    if rows.empty:
        raise KeyError(f"no setting {label}, {trajectory}, {noise} m, {rate} Hz")
    return rows


def final_summary(label, trajectory="profile1", noise=0.02, rate=10.0) -> dict:
    """Final errors over the trials of one setting: cm and degrees, as the tables show them."""
    row = pick(over, label, trajectory, noise, rate).iloc[0]
    trials = pick(per_trial, label, trajectory, noise, rate)
    failed = pick(flips, label, trajectory, noise, rate)
    aliased = pick(aliases, label, trajectory, noise, rate)
    return {
        "trials": int(row["trials"]),
        "x_mean_cm": 100 * row["ex_mean"],
        "x_std_cm": 100 * row["ex_std"],
        "y_mean_cm": 100 * row["ey_mean"],
        "y_std_cm": 100 * row["ey_std"],
        "position_mean_cm": 100 * row["epos_mean"],
        "position_median_cm": 100 * float(trials["epos"].median()),
        "position_std_cm": 100 * row["epos_std"],
        "heading_mean_deg": math.degrees(row["eheading_mean"]),
        "heading_std_deg": math.degrees(row["eheading_std"]),
        "heading_abs_mean_deg": math.degrees(row["eheading_abs_mean"]),
        "growth_cm_per_min": 100 * row["epos_per_min_mean"],
        "heading_growth_deg_per_min": math.degrees(row["eheading_per_min_mean"]),
        "minutes": row["duration_min"],
        "heading_failures": int(failed["failed"].sum()),
        "window_aliases": int(aliased["alias"].sum()),
        "unusable_per_trial": float(trials["unusable"].mean()),
    }


def band_label(text, label, trajectory="profile1", noise=0.02, rate=10.0) -> str:
    """A legend label with the count of trials a clean band leaves out."""
    failed = int(pick(flips, label, trajectory, noise, rate)["failed"].sum())
    return f"{text} (without {failed} wrong turns)" if failed else text


def table_of(entries: dict) -> pd.DataFrame:
    """A display table from {row name: final_summary(...)}."""
    columns = {
        "trials": "trials",
        "x_mean_cm": "x mean (cm)",
        "x_std_cm": "x σ (cm)",
        "y_mean_cm": "y mean (cm)",
        "y_std_cm": "y σ (cm)",
        "position_median_cm": "position median (cm)",
        "heading_mean_deg": "heading mean (°)",
        "heading_std_deg": "heading σ (°)",
        "growth_cm_per_min": "growth (cm/min)",
        "heading_failures": "trials with a wrong turn",
        "window_aliases": "trials with a 2 m jump",
    }
    table = pd.DataFrame(entries).T[list(columns)].rename(columns=columns)
    return table.astype(float).round(2)


# %% [markdown]
# ## Noise levels (section 4.1.2)
#
# The thesis processed "a noise level of 2 cm, and no noise" beside the 3.8 cm its scanner's
# data sheet suggests (section 3.2.1), and reports no numbers for them. Here they are, on
# Profile 1 at 10 Hz, filter 10: the final errors after the 44 s flight, over the trials.

# %%
results["noise"] = {}
for label in ("thesis", "improved"):
    for noise in (0.0, 0.02, 0.038):
        results["noise"][f"{label}_{100 * noise:g}cm"] = final_summary(label, noise=noise)
noise_table = table_of(
    {
        f"{name.split('_')[0]}, {name.split('_')[1]}": entry
        for name, entry in results["noise"].items()
    }
)
noise_table

# %%
fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharex=True)
for noise, colour in ((0.0, "0.3"), (0.02, "tab:blue"), (0.038, "tab:red")):
    plot_error_bands(
        pick(clean_bands, "thesis", noise=noise),
        axes,
        label=band_label(f"{100 * noise:g} cm", "thesis", noise=noise),
        color=colour,
    )
for ax in axes:
    ax.set_xlabel("time (s)")
axes[0].legend(loc="upper left", fontsize=8, ncols=2)
fig.suptitle("Profile 1, 10 Hz, filter 10, thesis-exact: mean and ±σ over the trials by noise")
fig.tight_layout()
plt.show()

# %% [markdown]
# Look at the grey curve first: without noise the thesis-exact estimate still drifts by about
# 10 cm and half a degree over the flight — the 1 cm and 0.1° bins round every one of the 440
# matches, and the rounding errors add up. Noise adds a random walk on top: the band widens
# steadily with 2 cm and faster with 3.8 cm, mostly through the heading, which turns every later
# step's translation the wrong way. (Trials that took a wrong turn, a heading jump of more than
# 45° between two scans, are left out of the bands and counted in the table's last column.) The
# improved matcher (table above) is millimetres off without noise and stays within centimetres
# with it.
#
# ## Update rate on Profile 1 (Fig 4.3)
#
# The thesis's hypothesis: "A slower update rate benefits in that the small accumulation of
# errors that occur every time data scans are correlated by rounding to the nearest centimeter
# are minimized". At 5 Hz each scan is matched with the one 0.2 s before (every second scan), at
# 1 Hz with the one 1 s before (every tenth).

# %%
fig, axes = plt.subplots(3, 2, figsize=(12, 8.5), sharex=True)
for col, label in enumerate(("thesis", "improved")):
    for rate in RATES if label == "thesis" else RATES[:2]:  # improved at 1 Hz: table only
        plot_error_bands(
            pick(clean_bands, label, rate=rate),
            axes[:, col],
            label=band_label(f"{rate:g} Hz", label, rate=rate),
            color=RATE_COLOURS[rate],
        )
axes[0, 0].set_title(f"thesis-exact, snapshot scans ({TRIALS} trials)")
axes[0, 1].set_title(f"improved, scans with in-scan motion ({IMPROVED_TRIALS} trials)")
axes[0, 0].legend(loc="upper left", fontsize=8, ncols=3)
fig.suptitle("Fig 4.3 — update rates on Profile 1, 2 cm noise, filter 10: mean and ±σ")
fig.tight_layout()
plt.show()
results["rates_profile1"] = {
    label: {f"{rate:g}Hz": final_summary(label, rate=rate) for rate in RATES}
    for label in ("thesis", "improved")
}
table_of(
    {
        f"{label}, {rate}": entry
        for label, entries in results["rates_profile1"].items()
        for rate, entry in entries.items()
    }
)

# %% [markdown]
# Left, the thesis-exact reproduction: 5 Hz (orange) ends tighter around zero than 10 Hz (blue)
# in x, y and heading — half the matches, half the rounding — as the thesis found. 1 Hz (green)
# is tighter still in most trials (see the median in the table), but a few of its trials take a
# quarter turn and are left out of its band (legend; "trials with a wrong turn" in the table):
# the vehicle turns by up to 95° between two 1 Hz scans (the turn-round in the east arm) and by
# 36° in the corners, and in a room of perpendicular walls a turn of 95° looks like one of 5°.
# With them, the 1 Hz mean and σ over all trials (table) are the worst of the three. The
# thesis's Profile 1 evidently turned more gently. What widens the 1 Hz band in x from 13 s on
# is another failure, counted in the column "trials with a 2 m jump": when a 1 Hz match at
# cruising speed comes out with tied maxima (the thesis drops such matches), the next one spans
# 2 s and 3.2 m, beyond the ±2 m the 4 m window can show, and comes out 4 m short — the
# mechanism of Fig 4.5 below. Right, the improved matcher: at 10 and 5 Hz
# its errors are a few centimetres, well below the thesis-exact ones at any rate; at 1 Hz (table
# only) it fails outright, because it searches only ±30° and ±1 m around the predicted motion —
# windows made for 10 Hz, which a 1.6 m, 95° step leaves.

# %%
p1_rate_rank = {
    label: {
        rate: results["rates_profile1"][label][f"{rate:g}Hz"]["position_median_cm"]
        for rate in RATES
    }
    for label in ("thesis",)
}
results["rates_profile1_trend"] = {
    "5Hz_beats_10Hz_median": p1_rate_rank["thesis"][5.0] < p1_rate_rank["thesis"][10.0],
    "1Hz_beats_10Hz_median": p1_rate_rank["thesis"][1.0] < p1_rate_rank["thesis"][10.0],
    "5Hz_sigma_below_10Hz": results["rates_profile1"]["thesis"]["5Hz"]["x_std_cm"]
    < results["rates_profile1"]["thesis"]["10Hz"]["x_std_cm"],
}
results["rates_profile1_trend"]

# %% [markdown]
# ## What in-scan motion does to the thesis's estimator
#
# The same Profile 1 flights with every beam taken at its own time, as the LD-OEM's rotating
# head takes them: at 1.6 m/s the vehicle moves 16 cm during one revolution, and when it turns
# at 60°/s the last beam is taken 6° later than the first. The thesis-exact matcher assumes one
# pose per scan.

# %%
results["in_scan_motion"] = {
    f"{rate:g}Hz": {
        "snapshot": final_summary("thesis", rate=rate),
        "in_scan": final_summary("thesis, in-scan motion", rate=rate),
    }
    for rate in RATES
}
results["in_scan_motion"]["improved_10Hz"] = final_summary("improved", rate=10.0)
fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharex=True)
for label, colour in (
    ("thesis", "tab:blue"),
    ("thesis, in-scan motion", "tab:red"),
    ("improved", "tab:green"),
):
    plot_error_bands(pick(clean_bands, label), axes, label=band_label(label, label), color=colour)
for ax in axes:
    ax.set_xlabel("time (s)")
axes[0].legend(loc="upper left", fontsize=8)
fig.suptitle("Profile 1, 10 Hz, 2 cm: snapshot scans vs scans with in-scan motion")
fig.tight_layout()
plt.show()
table_of(
    {
        f"{kind}, {rate}": entry
        for rate, pair in results["in_scan_motion"].items()
        if rate != "improved_10Hz"
        for kind, entry in pair.items()
    }
    | {"improved (in-scan motion), 10Hz": results["in_scan_motion"]["improved_10Hz"]}
)

# %% [markdown]
# With in-scan motion (red) the thesis-exact estimate leaves the snapshot one (blue) behind
# within seconds: every scan of a moving vehicle is sheared by its own motion, the shear differs
# from scan to scan as the vehicle speeds up and turns, and the matcher reads the difference as
# motion — a bias, the same sign trial after trial, so the mean moves and not only the band. At
# every rate its heading ends 5° or more off in the mean, five times what the thesis reports
# after four times as long (1.03° after 3 min 56 s, section 4.1.6), and its position error grows
# by metres a minute. Snapshot scans shrink the bias to under 2° and cut the position error about
# threefold at 10 and 5 Hz;
# they do not bring the thesis-exact matcher down to the thesis's own drift (its only figure:
# about 10 cm a minute), which our flight, with three corners and a turn-round in 3 s, may
# simply not match — the text does not say how much the thesis's profile turned. Either way the
# thesis's estimator had no in-scan compensation and reports errors below ours, so its simulated
# scans were most likely taken from one pose each, and its figures are reproduced here that way.
# The rate trend of Fig 4.3 holds on both kinds of scan at 5 Hz. The improved matcher (green),
# which estimates each scan's velocity and undoes the shear, stays within a centimetre on the
# real kind of scan.
#
# ## Update rate on Profile 3 (Fig 4.4)

# %%
fig, axes = plt.subplots(3, 2, figsize=(12, 8.5), sharex=True)
for col, label in enumerate(("thesis", "improved")):
    for rate in RATES if label == "thesis" else RATES[:2]:
        plot_error_bands(
            pick(bands, label, trajectory="profile3", rate=rate),
            axes[:, col],
            label=f"{rate:g} Hz",
            color=RATE_COLOURS[rate],
        )
axes[0, 0].set_title(f"thesis-exact, snapshot scans ({TRIALS} trials)")
axes[0, 1].set_title(f"improved, scans with in-scan motion ({IMPROVED_TRIALS} trials)")
axes[0, 0].legend(loc="upper left", fontsize=8, ncols=3)
for ax in axes[:, 0]:
    ax.set_yscale("symlog", linthresh=10.0)
fig.suptitle(
    "Fig 4.4 — update rates on Profile 3, 2 cm noise, filter 10 (left: symmetric log scale)"
)
fig.tight_layout()
plt.show()
results["rates_profile3"] = {
    label: {f"{rate:g}Hz": final_summary(label, "profile3", rate=rate) for rate in RATES}
    for label in ("thesis", "improved")
}
p3_flips = pick(flips, "thesis", "profile3", rate=10.0)
table_of(
    {
        f"{label}, {rate}": entry
        for label, entries in results["rates_profile3"].items()
        for rate, entry in entries.items()
    }
)

# %% [markdown]
# On the left the vertical scale is linear within ±10 and logarithmic beyond, because here the
# thesis-exact curves leave the metre range at every rate. The cause is not the update rate but
# the hallway: our Profile 3 flies through the door, stops in the 3 m wide hallway and turns
# round there. Two long parallel walls look the same turned by a half turn — each wall's segment
# directions are the other wall's plus 180° — and the thesis's rotation search covers the full
# circle, so the half-turn peak of the angle correlation competes with the true one. The column
# "trials with a wrong turn" counts the trials whose heading error jumped by more than 45°
# between two scans; the next cell measures how close the two peaks are. The thesis reports no
# such failure at 10 or 5 Hz: its hallway had doors and fittings that break the symmetry, or its
# profile did not turn inside it; the text does not say. The improved matcher searches ±30°
# about the predicted turn and is not affected at 10 and 5 Hz (right, linear scale).

# %%
rng = np.random.default_rng([SEED, 4])
matcher10 = ThesisHistogramMatcher(filter_setting=10)
hall_times = p3_planar.times[
    (p3_planar.poses[:, 0] > 21.0) & (p3_planar.times < p3_planar.end - 0.1)
][::20]
peak_rows = []
for t0 in hall_times:
    first, second = p3_planar.interpolate([t0, t0 + 0.1])
    a = simulate_scan(ant, ld_oem, first, noise_sigma=0.02, rng=rng)
    b = simulate_scan(ant, ld_oem, second, noise_sigma=0.02, rng=rng)
    m = matcher10.match(a, b)
    curve = m.diagnostics.rotation_correlation
    n = curve.size
    true_bin = round(math.degrees(wrap_angle(second[2] - first[2])) / 0.1) % n
    near = (true_bin + np.arange(-10, 11)) % n  # within 1 deg of the true turn
    half = (near + n // 2) % n  # and of the half turn
    peak_rows.append(
        {
            "time": t0,
            "true_peak": curve[near].max(),
            "half_turn_peak": curve[half].max(),
            "picked_half_turn": m.usable and abs(wrap_angle(m.pose[2] - math.pi)) < 0.1,
        }
    )
hall_peaks = pd.DataFrame(peak_rows)
hall_peaks["ratio"] = hall_peaks["half_turn_peak"] / hall_peaks["true_peak"]
results["hallway"] = {
    "pairs": len(hall_peaks),
    "median_half_turn_ratio": float(hall_peaks["ratio"].median()),
    "min_half_turn_ratio": float(hall_peaks["ratio"].min()),
    "pairs_picking_half_turn": int(hall_peaks["picked_half_turn"].sum()),
    "enters_hallway_s": float(p3_planar.times[p3_planar.poses[:, 0] > 21.0][0]),
    "flip_first_times_10Hz": p3_flips["first_time"].dropna().round(1).tolist(),
}
print(
    f"{len(hall_peaks)} pairs 0.1 s apart in the hallway: the half-turn peak is "
    f"{100 * results['hallway']['median_half_turn_ratio']:.1f} % of the true one (median; "
    f"lowest {100 * results['hallway']['min_half_turn_ratio']:.1f} %); "
    f"{results['hallway']['pairs_picking_half_turn']} pairs took the half turn. The vehicle "
    f"enters the hallway at {results['hallway']['enters_hallway_s']:.1f} s."
)

# %% [markdown]
# The two peaks are within a few per cent of each other, well inside what 2 cm of noise moves
# them by, so every hallway pair is close to a coin toss between the truth and its half turn.
#
# ## 1 Hz on Profile 3, every trial (Fig 4.5)
#
# The thesis draws each of the 25 trials at 1 Hz and finds the failure "not tied to traversing
# the doorway": it occurs "at 8 seconds into the profile which is when the vehicle traverses
# through the middle of the room", and at the matches of 9 and 10 s every trial's x translation
# is wrong, while the heading is right. A failure in every one of 25 trials, at cruising speed,
# in x only, is no matter of noise: it is the modulo window. The distance histograms are taken
# modulo 4 m, so the correlation sees shifts within ±2 m only; a vehicle that moves more than 2 m
# between two scans is found 4 m short, and the rotation, which the angle histograms find, is
# untouched. Our Profile 3 cruises at 1.6 m/s, 1.6 m between 1 Hz scans; the same flight flown
# 1.3 times faster cruises at 2.1 m/s. Both are drawn below, trial by trial.


# %%
def x_jumps(part: pd.DataFrame, threshold: float = 0.10) -> pd.DataFrame:
    """Per trial and match time: did the x error jump by more than ``threshold`` metres?"""
    ordered = part.sort_values(["replicate", "time"])
    jump = ordered.groupby("replicate")["ex"].diff().abs() > threshold
    return ordered.assign(x_wrong=jump)[["replicate", "time", "x_wrong"]]


fig, axes = plt.subplots(3, 2, figsize=(12, 8.5), sharex="col")
results["fig4_5"] = {}
for col, (label, trajectory, title) in enumerate(
    (
        ("thesis", "profile3", "Profile 3 as flown here (1.6 m/s cruise)"),
        ("thesis, faster flight", "profile3 faster", f"Profile 3 flown {SPEEDUP:g}× faster"),
    )
):
    part = pick(frame, label, trajectory, rate=1.0)
    for _, trial in part.groupby("replicate"):
        for row, (column, scale) in enumerate(
            (("ex", 100.0), ("ey", 100.0), ("eheading", 180.0 / math.pi))
        ):
            axes[row, col].plot(
                trial["time"], scale * trial[column], color="tab:green", linewidth=0.7, alpha=0.6
            )
    axes[0, col].set_title(title)
    jumps = x_jumps(part)
    ordered = part.sort_values(["replicate", "time"])
    heading_jump = np.abs(
        wrap_angle(ordered.groupby("replicate")["eheading"].diff().fillna(0.0).to_numpy())
    )
    at = {}
    for t in (9.0, 10.0):
        rows = np.isclose(jumps["time"].to_numpy(), t)
        at[f"{t:g}s"] = {
            "x_wrong": int(jumps["x_wrong"].to_numpy()[rows].sum()),
            "heading_wrong": int((np.degrees(heading_jump[rows]) > 1.0).sum()),
        }
    per = jumps.groupby("replicate")["x_wrong"].agg(lambda w: bool(w.any()))
    results["fig4_5"][trajectory.replace(" ", "_")] = {
        "trials": int(part["replicate"].nunique()),
        **at,
        "x_right_at_9_and_10s": int(
            (
                ~jumps[np.isclose(jumps["time"], 9.0) | np.isclose(jumps["time"], 10.0)]
                .groupby("replicate")["x_wrong"]
                .any()
            ).sum()
        ),
        "x_wrong_times_s": sorted(
            jumps.loc[jumps["x_wrong"], "time"].value_counts().loc[lambda c: c > 1].index
        ),
        "trials_with_x_jump": int(per.sum()),
    }
for ax, ylabel in zip(
    axes[:, 0], ("x error (cm)", "y error (cm)", "heading error (deg)"), strict=True
):
    ax.set_ylabel(ylabel)
for ax in axes[2]:
    ax.set_xlabel("time (s)")
for ax in axes.flat:
    ax.axvspan(8.5, 10.5, color="0.85", zorder=0)
fig.suptitle(
    f"Fig 4.5 — each of the {TRIALS} trials at 1 Hz, filter 10, 2 cm (grey: matches of 9 and 10 s)"
)
fig.tight_layout()
plt.show()
step = {
    name: float(
        np.max(
            np.hypot(
                *np.diff(traj.interpolate(np.arange(traj.start, traj.end, 1.0))[:, :2], axis=0).T
            )
        )
    )
    for name, traj in (("profile3", p3_planar), ("profile3_faster", faster))
}
results["fig4_5"]["largest_1Hz_step_m"] = step
pd.DataFrame(
    {
        name: {
            "largest step between 1 Hz scans (m)": step[name],
            "trials wrong in x at 9 s": entry["9s"]["x_wrong"],
            "trials wrong in x at 10 s": entry["10s"]["x_wrong"],
            "trials right in x at both": entry["x_right_at_9_and_10s"],
            "trials wrong in heading at 9–10 s": entry["9s"]["heading_wrong"]
            + entry["10s"]["heading_wrong"],
        }
        for name, entry in results["fig4_5"].items()
        if name != "largest_1Hz_step_m"
    }
).T

# %% [markdown]
# Left, our flight: in the grey band the trials carry on as before — the 1.6 m steps are inside
# the window (the one trial that jumps there had a match dropped just before, so that its next
# one spanned 2 s) — and what goes wrong later is the hallway's half turn of the previous
# section.
# Right, the faster flight: from the first 1 Hz step longer than 2 m, every trial's x error
# jumps by 4 m at every match (a "significant jump in the magnitude of the error in all cases"),
# the heading traces stay flat through it, and y is right in most trials — the thesis's Fig 4.5,
# feature for feature. The thesis's Profile 1 thus cruised at more than 2 m/s through the middle
# of the room (we cannot tell its speed from the text), and its 1 Hz failure is the 4 m window,
# not the doorway and not the noise.
#
# ## Thesis vs ours

# %%
r1, r3 = results["rates_profile1"]["thesis"], results["rates_profile3"]["thesis"]
ism = results["in_scan_motion"]
f45 = results["fig4_5"]
comparison = pd.DataFrame(
    [
        [
            "noise 0 / 2 / 3.8 cm (Profile 1, 10 Hz, filter 10)",
            "processed; no numbers given",
            "final position error, median "
            + " / ".join(
                f"{results['noise'][f'thesis_{n}cm']['position_median_cm']:.0f}"
                for n in ("0", "2", "3.8")
            )
            + " cm (thesis-exact), "
            + " / ".join(
                f"{results['noise'][f'improved_{n}cm']['position_median_cm']:.1f}"
                for n in ("0", "2", "3.8")
            )
            + " cm (improved)",
            "no thesis numbers to compare; the noise-free error is the bins' rounding",
        ],
        [
            "Fig 4.3: 5 Hz vs 10 Hz on Profile 1",
            "5 Hz more accurate, tighter σ",
            f"median {r1['5Hz']['position_median_cm']:.0f} vs "
            f"{r1['10Hz']['position_median_cm']:.0f} cm; σx {r1['5Hz']['x_std_cm']:.0f} vs "
            f"{r1['10Hz']['x_std_cm']:.0f} cm",
            "holds: half the matches, half the rounding and noise steps",
        ],
        [
            "Fig 4.3: 1 Hz vs 10 Hz on Profile 1",
            "1 Hz similar to 5 Hz, better than 10 Hz",
            f"median {r1['1Hz']['position_median_cm']:.0f} cm; "
            f"{r1['1Hz']['heading_failures']} of {r1['1Hz']['trials']} trials take a quarter "
            f"turn, {r1['1Hz']['window_aliases']} jump by 4 m after a dropped match",
            "holds in the median; our turns (up to 95° between 1 Hz scans) alias with 90°, and "
            "2 s spans at 1.6 m/s leave the ±2 m window",
        ],
        [
            "drift of the thesis-exact matcher, Profile 1, 10 Hz",
            "about 10 cm/min, 1°/min (the only rate given, Fig 4.13)",
            f"{ism['10Hz']['snapshot']['growth_cm_per_min']:.0f} cm/min, "
            f"{ism['10Hz']['snapshot']['heading_growth_deg_per_min']:.1f}°/min snapshot; "
            f"{ism['10Hz']['in_scan']['growth_cm_per_min']:.0f} cm/min, "
            f"{ism['10Hz']['in_scan']['heading_growth_deg_per_min']:.1f}°/min with in-scan "
            "motion",
            "both above the thesis; in-scan motion adds a heading bias the thesis does not show",
        ],
        [
            "Fig 4.4: Profile 3 at 10 and 5 Hz",
            "good (only 1 Hz poor)",
            f"{r3['10Hz']['heading_failures']} and {r3['5Hz']['heading_failures']} of "
            f"{r3['10Hz']['trials']} trials take a wrong turn (mostly half turns)",
            "our flight turns round inside a symmetric hallway, where a half turn competes "
            f"(peaks within {100 * (1 - results['hallway']['median_half_turn_ratio']):.0f} %)",
        ],
        [
            "Fig 4.5: 1 Hz on Profile 3, matches at 9 and 10 s",
            "0 of 25 trials right in x; heading right",
            f"{f45['profile3']['x_right_at_9_and_10s']} of {f45['profile3']['trials']} right at "
            f"1.6 m/s; {f45['profile3_faster']['x_right_at_9_and_10s']} of "
            f"{f45['profile3_faster']['trials']} right flown {SPEEDUP:g}× faster, heading wrong "
            f"in {f45['profile3_faster']['9s']['heading_wrong']}",
            "the failure is a step over 2 m (the 4 m window); the thesis's flight was faster",
        ],
        [
            "improved matcher (not in the thesis), Profile 1, 10 Hz, in-scan motion",
            "—",
            f"median {ism['improved_10Hz']['position_median_cm']:.1f} cm, "
            f"heading σ {ism['improved_10Hz']['heading_std_deg']:.2f}°",
            f"{IMPROVED_TRIALS} trials; fails at 1 Hz, its ±30°/±1 m windows are for 10 Hz",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
results["thesis"] = {
    "trials": 25,
    "fig4_3": "1 and 5 Hz perform similar, and better than the 10 Hz",
    "fig4_4": "poor performance at the 1 Hz rate",
    "fig4_5_x_right_at_9_and_10s": 0,
    "fig4_5_heading": "still performed well",
    "drift_cm_per_min": 10.0,
    "drift_sigma_cm_per_min": 15.0,
    "drift_deg_per_min": 1.0,
}
results["comparison"] = comparison.to_dict(orient="records")
noise_thesis = [results["noise"][f"thesis_{n}cm"]["position_median_cm"] for n in ("0", "2", "3.8")]
better_5 = r1["5Hz"]["position_median_cm"] < r1["10Hz"]["position_median_cm"]
better_1 = r1["1Hz"]["position_median_cm"] < r1["10Hz"]["position_median_cm"]
fast = f45["profile3_faster"]
fails_like_thesis = fast["x_right_at_9_and_10s"] == 0 and fast["9s"]["heading_wrong"] == 0
results["reproduction"] = [
    reproduction_row(
        "sec 4.1",
        "Monte Carlo trials per setting; x, y and heading errors, mean and σ along the run",
        "25 trials",
        f"{TRIALS} trials per setting (thesis-exact), {IMPROVED_TRIALS} (improved); seeded, "
        "on any executor",
        "reproduced",
    ),
    reproduction_row(
        "sec 4.1.2",
        "noise levels 0, 2, 3.8 cm (Profile 1, 10 Hz, filter 10)",
        "processed; no numbers given",
        "median final error " + " / ".join(f"{v:.0f}" for v in noise_thesis) + " cm",
        "reproduced" if noise_thesis[0] <= noise_thesis[1] <= noise_thesis[2] else "differs",
        ""
        if noise_thesis[0] <= noise_thesis[1] <= noise_thesis[2]
        else "error not rising with noise",
    ),
    reproduction_row(
        "Fig 4.3",
        "update rate on Profile 1: 5 Hz against 10 Hz",
        "5 Hz more accurate than 10 Hz",
        f"median final error {r1['5Hz']['position_median_cm']:.0f} vs "
        f"{r1['10Hz']['position_median_cm']:.0f} cm",
        "reproduced" if better_5 else "differs",
        "" if better_5 else "10 Hz ended closer in our trials",
    ),
    reproduction_row(
        "Fig 4.3",
        "update rate on Profile 1: 1 Hz against 10 Hz",
        "1 Hz more accurate than 10 Hz",
        f"median {r1['1Hz']['position_median_cm']:.0f} vs {r1['10Hz']['position_median_cm']:.0f} "
        f"cm; {r1['1Hz']['heading_failures']} of {r1['1Hz']['trials']} trials take a quarter turn",
        "reproduced" if better_1 else "differs",
        "holds in the median; some of our 1 Hz steps turn by more than 45° and alias with 90°"
        if better_1
        else "our turns between 1 Hz scans alias with the 90° ambiguity",
    ),
    reproduction_row(
        "Fig 4.4–4.5",
        "Profile 3 at 10 and 5 Hz",
        "good (only 1 Hz poor)",
        f"{r3['10Hz']['heading_failures']} and {r3['5Hz']['heading_failures']} of "
        f"{r3['10Hz']['trials']} trials take a wrong turn",
        "reproduced" if r3["10Hz"]["heading_failures"] == 0 else "differs",
        "our Profile 3 turns round inside a symmetric hallway, where the half turn's peak is "
        "nearly as high as the true one"
        if r3["10Hz"]["heading_failures"]
        else "",
    ),
    reproduction_row(
        "Fig 4.4–4.5",
        "1 Hz on Profile 3: trials right in x at 9–10 s; heading",
        "0 of 25 right in x; heading right",
        f"{fast['x_right_at_9_and_10s']} of {fast['trials']} right, heading wrong in "
        f"{fast['9s']['heading_wrong']} (flown {SPEEDUP:g}× faster); "
        f"{f45['profile3']['x_right_at_9_and_10s']} of {f45['profile3']['trials']} at our speed",
        "reproduced" if fails_like_thesis else "differs",
        f"only on a flight {SPEEDUP:g}× faster than ours: the failure is a step over 2 m, half "
        "the 4 m window",
    ),
]
write_results(RESULTS_DIR, "04_noise_and_update_rate", results)

# %% [markdown]
# ## Recap
#
# * The thesis's Monte Carlo experiments of section 4.1.2–4.1.3 run here as sweeps of seeded,
#   cached trials on a pool of processes: 25 trials per setting for the thesis-exact matcher,
#   fewer for the improved one.
# * With snapshot scans (one pose per scan) 5 Hz beats 10 Hz on Profile 1, as Fig 4.3 says; 1 Hz
#   does too, in the median, except in the trials where one of our turns looks like a quarter
#   turn. The thesis-exact matcher still drifts several times faster than the thesis reports.
# * With real in-scan motion the same matcher drifts about three times more again, by a heading
#   bias the rates do not cure; the thesis's simulation most likely drew snapshot scans. The
#   improved matcher, which compensates in-scan motion, stays within a centimetre at 10 and
#   5 Hz.
# * The 1 Hz failure of Fig 4.5 is the 4 m modulo window: steps over 2 m come out 4 m short in
#   every trial while the heading stays right; our 1.6 m/s flight does not show it, the same
#   flight 1.3 times faster does, at the thesis's 9–10 s.
# * The thesis-exact matcher's full-circle rotation search flips by 180° in our hallway at every
#   rate — a failure the thesis did not meet, and one that bounding the search removes.
