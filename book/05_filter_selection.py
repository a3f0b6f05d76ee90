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
# snapshot scans (every beam of a scan from one pose), for the reasons chapter 4 measured. Errors
# are along the room's axes (x east, y north), as the thesis's navigation frame. The improved
# matcher (line-fit directions instead of the filter) runs beside it on the same kind of scans,
# with fewer trials.

# %% tags=["parameters", "remove-cell"]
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

# %% tags=["hide-input"]
from concurrent.futures import ProcessPoolExecutor

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from myst_nb import glue

from ladar_core.evaluation.experiments import Trial, in_navigation_frame, sweeps
from ladar_core.evaluation.results import write_results
from ladar_core.plotting import use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.vehicle import builtin_profile
from support import filter_selection as ch

use_book_style()
if QUICK:
    TRIALS, IMPROVED_TRIALS = 3, 1
    FILTERS, IMPROVED_FILTERS = [0, 5, 10, 15, 20], [0, 15]
DURATION = 12.0 if QUICK else None  # quick runs fly the first 12 s of Profile 3
results = {"seed": SEED, "quick": QUICK, "trials": TRIALS, "improved_trials": IMPROVED_TRIALS}
results.update(filters=FILTERS, duration_s=DURATION)

# %% [markdown]
# ## The runs
#
# One sweep of the thesis-exact matcher over the filter settings (`TRIALS` trials each) and one
# of the improved matcher at a few settings (`IMPROVED_TRIALS` each: it costs several times as
# much per trial). At full scale the thesis-exact sweep takes 10 of the 21 settings 0–20 — 0, 2,
# 3, 5 and 7, then every second or third — to keep the chapter within about two minutes on two
# cores (`FILTERS = list(range(21))` runs them all). The improved matcher runs without in-scan
# motion compensation here, since snapshot scans have no in-scan motion to undo. The two sweeps
# run side by side (`sweeps`) on one pool of worker processes, every trial cached under
# `build/cache/experiments`.

# %%
BASE = Trial(trajectory="profile3", noise=0.02, rate=10.0, in_scan_motion=False, duration=DURATION)
thesis_settings, improved_settings = ch.settings(BASE, FILTERS, IMPROVED_FILTERS)
with ProcessPoolExecutor(WORKERS) as pool:
    flight_job = pool.submit(builtin_profile, "profile3")
    groups = [(improved_settings, IMPROVED_TRIALS), (thesis_settings, TRIALS)]
    frame = sweeps(groups, root_seed=SEED, executor=pool, progress=False, cache_dir=CACHE_DIR)
    p3 = flight_job.result().trajectory.to_2d()
frame = in_navigation_frame(frame, {"profile3": p3.interpolate(p3.start)})
results["sweep"] = dict(frame.attrs)
print(
    "{trials} trials ({computed} computed, {cached} cached), {seconds:.0f} s".format(**frame.attrs)
)

# %% [markdown]
# ## The angle-histogram peaks (section 3.3.3)
#
# The thesis looked at single scans and the highest bin of their 0.1° angle histograms. We take
# a scan every second along Profile 3 ({glue:text}`ch05_scans:d` scans: the room, the door, the
# hallway; {glue:text}`ch05_hallway_scans:d` of them in the hallway), smooth it at each setting
# from 0 to 30 points, and read the highest bin of the histogram the thesis-exact matcher itself
# builds from it (`ThesisHistogramMatcher.prepare`: the filtered points and their 3600-bin
# histogram).

# %%
ant, ld_oem, rng = builtin_scene("ant"), get_sensor("ld-oem-1000"), np.random.default_rng([SEED, 1])
run = simulate_run(ant, p3, ld_oem, noise_sigma=0.02, rng=rng, in_scan_motion=False)
peak_table, results["peak_counts"] = ch.peak_counts(run, p3, PEAK_FILTERS)
peak_table.loc[ch.PEAK_ROWS].round(1)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.12–3.13 (section 3.3.3): points in the fullest 0.1° bin of the thesis-exact matcher's angle histogram against the filter setting, over a scan every second of Profile 3 with 2 cm noise (band: min–max); black: the thesis's 3 without the filter and 15–20 at filter 15.", "name": "fig-05-peaks"}}
ch.plot_peaks(peak_table)
plt.show()

# %% [markdown]
# In the room, without the filter, the fullest bin holds a median of
# {glue:text}`ch05_peak_room_0:.0f` of the scan's {glue:text}`ch05_points_per_scan:.0f` points,
# as the thesis found ({numref}`fig-05-peaks`): consecutive points a centimetre or two apart
# along a wall, with 2 cm of noise across it, point in every direction. The peak rises steeply
# up to about 10 points and then more slowly; at 15 it reaches {glue:text}`ch05_peak_room_15:.0f`
# in the room, against the thesis's 15–20 (the thesis's real scans had less noise than our 2 cm,
# chapter 1). In the hallway the peak is high even without the filter
# ({glue:text}`ch05_peak_hallway_0:.0f`): most of its points lie along two long walls seen at a
# grazing angle, where neighbouring points are tens of centimetres apart and the noise across
# the wall hardly turns the segment between them. Beyond 20 the thesis saw the spikes fall as
# "significant portions of walls were mixing with adjacent walls"; in our layout of long walls
# the median peak keeps growing slowly, from {glue:text}`ch05_peak_20:.0f` at 20 to
# {glue:text}`ch05_peak_30:.0f` at 30 — the price of long filters is paid in the rounded corners
# of chapter 3, not in the peak height.
#
# ## Statistics over the trials (Fig 4.6)
#
# The thesis judged each setting by "the statistics of the X and Y error and standard deviation
# at the end of the simulated profile, along with the average X and Y error and standard
# deviation across the entire run". Each dot below is one trial; the line joins the means.

# %%
stats = ch.Stats.of(frame, p3)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.6: x and y error of each thesis-exact trial at the end of Profile 3 (top) and averaged over the run (bottom) against the filter setting, 2 cm, 10 Hz; black: the mean over the trials.", "name": "fig-05-trials"}}
ch.plot_trials(stats, TRIALS)
plt.show()

# %% [markdown]
# Read the columns of dots from left to right ({numref}`fig-05-trials`). The low settings
# scatter the trials over metres even in the run average; from 5 on the run averages gather,
# more and more of them within tens of centimetres. But at the end of the full flight most dots
# of every setting lie metres away: these are the trials whose heading took a half turn in the
# hallway (chapter 4: between two long parallel walls the half-turn peak of the angle
# correlation is within a few per cent of the true one, and the thesis-exact matcher searches
# the whole circle). Our Profile 3 stops and turns round inside the hallway; the thesis does not
# report that failure. To see the filter's own effect, the tables give every statistic twice:
# over the whole flight ({glue:text}`ch05_flight_s:.0f` s here), as the thesis did, and over the
# part of it in the room, the first {glue:text}`ch05_enters_hallway_s:.1f` s, before the vehicle
# enters the hallway.

# %%
whole, room = stats.table("thesis"), stats.table("thesis", "room")
results["thesis_whole_run"] = ch.as_record(whole)
results["thesis_room_part"] = ch.as_record(room)
results["enters_hallway_s"] = stats.enters_hallway
pd.concat({"whole flight": whole, "room part": room}).round(2)

# %% [markdown]
# In the room part the filter's effect stands out as the thesis describes it. Without the
# filter the heading σ reaches {glue:text}`ch05_room_sigma_0_deg:.0f`°
# ({glue:text}`ch05_room_turns_0:d` of {glue:text}`ch05_trials:d` trials take a wrong turn):
# raw segment directions give a flat angle histogram, whose correlation peak the noise moves,
# now and then to one of the room's quarter turns; every heading error then turns all later
# translations the wrong way, which is what the x and y σ show. The wrong turns become rarer as
# the filter grows (last column) and stop at {glue:text}`ch05_first_filter_without_turns:d`
# points; from 10 on the heading σ stays within {glue:text}`ch05_room_sigma_good_max_deg:.1f`°
# and the positions within tens of centimetres. Over the whole flight the hallway's half turns
# dominate every setting ({glue:text}`ch05_whole_turns_min:d`–{glue:text}`ch05_whole_turns_max:d`
# wrong turns per setting), and the means are no guide.
#
# ## Mean and σ along the run (Fig 4.7–4.9)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.7–4.9: mean (left) and σ (right) over the thesis-exact trials of the x, y and heading error along Profile 3, 2 cm, 10 Hz, at filter settings 0, 5, 10, 15 and 20 (linear near zero, logarithmic beyond; dotted: the vehicle enters the hallway).", "name": "fig-05-bands"}}
ch.plot_bands(stats, FILTERS)
plt.show()

# %% [markdown]
# Left of the dotted line in {numref}`fig-05-bands` the order of the settings is the thesis's:
# filter 0 (red) picks up heading error within seconds and its σ in x and y grows with it; 5
# (orange) later and less; 15 and 20 keep the heading σ near a degree, and 10 does too unless a
# trial takes a quarter turn early on. Right of it, in the hallway, the σ of every setting jumps
# to the size of a half turn.
#
# ## The estimated paths for filters 5 and 15 (Fig 4.10)

# %%
results["paths"] = ch.paths(stats.frame, FILTERS)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.10: the estimated paths of every thesis-exact trial on Profile 3 (2 cm, 10 Hz) with filter 5 (left) and filter 15 (right), and the true path.", "name": "fig-05-paths"}}
ch.plot_paths(stats.frame, ant, results["paths"], TRIALS)
plt.show()

# %% [markdown]
# With filter 5 the estimated paths fan out from the first turn on, each bent by its own heading
# error ({glue:text}`ch05_paths_5_in_view:d` of {glue:text}`ch05_trials:d` end within the view,
# median end error {glue:text}`ch05_paths_5_cm:.0f` cm); with filter 15 they follow the true
# path through the room and the door ({glue:text}`ch05_paths_15_in_view:d` in view, median end
# error {glue:text}`ch05_paths_15_cm:.0f` cm), and those that leave it do so in the hallway,
# where a half turn sends them down the hallway instead of back into the room. "Both are able
# to estimate the approximate trajectory, however the setting of 15 is much closer to truth", in
# the thesis's words — here with the hallway's exception.
#
# ## The improved matcher beside it

# %%
improved_whole = stats.table("improved", wrong_turns=False)
improved_room = stats.table("improved", "room", wrong_turns=False)
results["improved_whole_run"] = ch.as_record(improved_whole)
results["improved_room_part"] = ch.as_record(improved_room)
pd.concat({"whole flight": improved_whole, "room part": improved_room}).round(2)

# %% [markdown]
# The improved matcher takes its directions from line fits over neighbouring points, which do
# the filter's work without its side effects; without the filter its median final error over
# the whole flight, hallway included, is {glue:text}`ch05_improved_0_cm:.1f` cm, and a
# moving-average filter on top makes it worse (rounded corners are not walls). Its search window
# of ±30° about the predicted turn keeps the half turn out.
#
# ## The best setting

# %%
results["best_filter"], best = ch.best_filter(stats, whole, room)
best.round(2)

# %% [markdown]
# In the room part the smallest RMS final error is filter {glue:text}`ch05_best_room:d`'s
# ({glue:text}`ch05_best_room_cm:.0f` cm); over the whole flight the smallest median is filter
# {glue:text}`ch05_best_whole:d`'s ({glue:text}`ch05_best_whole_cm:.0f` cm). The thesis's
# verdict was "between 10 and 15".
#
# ## Thesis vs ours

# %%
tables = {"whole": whole, "room": room, "improved": improved_whole}
comparison = ch.comparison(results, tables, FILTERS, IMPROVED_FILTERS, TRIALS, IMPROVED_TRIALS)
comparison

# %% tags=["remove-input"]
results["comparison"] = comparison.to_dict(orient="records")
results["reproduction"] = ch.reproduction(results, room, FILTERS)
write_results(RESULTS_DIR, "05_filter_selection", results)
flight_s = float(frame["time"].max())
for name, value in ch.prose_numbers(results, tables, FILTERS, flight_s).items():
    glue(name, value, display=False)

# %% [markdown]
# ## Recap
#
# * Without smoothing the 0.1° angle histogram of a 2 cm-noise scan peaks at a handful of its
#   720 points, as the thesis's did; a moving average of 10–20 points raises the peak several
#   times, to about the thesis's 15–20 at filter 15.
# * In the room, the thesis-exact matcher's errors follow the filter as the thesis says: low
#   settings pick up heading error and with it large x and y errors; the best setting in the
#   room part is {glue:text}`ch05_best_room:d` points, against the thesis's 10–15.
# * In our Profile 3's hallway the whole-circle rotation search takes half turns at every filter
#   setting, which the thesis did not report; over the whole flight this swamps the filter's
#   effect.
# * The improved matcher's line-fit directions make the filter unnecessary, and its bounded
#   rotation search keeps it out of the hallway's trap: centimetres over the whole flight.
