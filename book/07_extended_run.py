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
#   turn). With three transits the run lasts {glue:text}`ch07_duration_s:.0f` s, the thesis's
#   236 s; the thesis does not say how it joined the profiles.
# * **Two numbers the transcription lost.** The filter setting of Fig 4.13 and the final x error
#   fall on a page break of our copy of the thesis. We use filter 10, the thesis's setting for
#   2 cm noise in Fig 4.3 and 4.12 (and inside its best range, 10–15). If 50.1 cm is the length
#   of the mean x and y errors, the x error was √(50.1² − 42²) = 27.3 cm.
# * **Scans and the rotation search**, as in chapter 6: the thesis's figure is reproduced with
#   snapshot scans (each cast from one pose, as the thesis's simulation most likely was), and
#   Profile 3's visits to the hallway need the rotation search bounded to ±45° per scan:
#   searched over the whole circle, as the thesis wrote it, {glue:text}`ch07_exact_wrong` of our
#   {glue:text}`ch07_trials` trials pick a half turn there (shown below). Realistic scans (beams
#   along the 0.1 s revolution) are run too.
# * **The improved matcher** runs beside it, on realistic scans, at fewer trials: one trial of the
#   236 s run costs it several times what it costs the thesis's matcher.
# * **Errors** are along the room's axes (the navigation frame), as the thesis's figures give
#   them.

# %% tags=["parameters", "remove-cell"]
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

# %% tags=["hide-input"]
import time
from concurrent.futures import ProcessPoolExecutor

import matplotlib.pyplot as plt
from myst_nb import glue

from ladar_core.evaluation.experiments import sweeps
from ladar_core.evaluation.results import write_results
from ladar_core.plotting import use_book_style
from ladar_core.vehicle import builtin_profile
from support import extended_run as ch

use_book_style()
if QUICK:  # the thesis's matcher flies the whole run; the improved one its first 30 s
    TRIALS, REALISTIC_TRIALS, IMPROVED_TRIALS = 3, 2, 2
IMPROVED_DURATION = 30.0 if QUICK else None
results = dict(seed=SEED, quick=QUICK, trials=TRIALS, filter_setting=FILTER, thesis=ch.THESIS)
results.update(realistic_trials=REALISTIC_TRIALS, improved_trials=IMPROVED_TRIALS)
results["improved_duration_s"] = IMPROVED_DURATION

# %% [markdown]
# ## The flight

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart (the thesis describes the run in words): the extended run P1+P3+P1+P3 in the ANT-Center-like room, the hallway visits in red.", "name": "fig-07-flight"}}
started = time.perf_counter()
flight = ch.Flight([builtin_profile(name).trajectory for name in ch.PARTS])  # before the fork
results["flight"] = flight.record()
flight.plot()
plt.show()

# %% [markdown]
# Each profile flies from the west end of the room north of the office to its east end and back
# (Profile 3 from 3 m further east, and through the door into the hallway, red); the transits
# between them are the short links in the west of the room. The same stretch of room is flown
# four times, the hallway twice; the path is {glue:text}`ch07_path_length_m:.0f` m long.
#
# ## Running the trials
#
# Four settings: the thesis's matcher as written (rotation searched over the whole circle) and
# bounded to ±45°, both on snapshot scans, the bounded one on realistic scans, and the improved
# matcher on realistic scans. They run side by side on one pool of two worker processes, the
# improved matcher's long trials first; every trial is cached under `build/cache`, so that a
# second run of the chapter reads them back. Trial *i* of every setting gets the same seed
# (`common_seeds=True`).

# %%
groups = ch.settings(TRIALS, REALISTIC_TRIALS, IMPROVED_TRIALS, FILTER, IMPROVED_DURATION)
with ProcessPoolExecutor(WORKERS) as pool:
    swept = sweeps(groups, root_seed=SEED, executor=pool, progress=PROGRESS,
                   cache_dir=CACHE_DIR, common_seeds=True)  # fmt: skip
runs = ch.Outcome(swept, flight)  # errors in the room's axes, their bands and final errors
results["sweep"] = runs.sweep_record(time.perf_counter() - started)
results["settings"] = stats = {key: runs.growth(key) for key in ch.NAMES}
print("{trials} trials ({computed} computed, {cached} from the cache)".format(**results["sweep"]))

# %% [markdown]
# ## The whole-circle search in the hallway
#
# First the thesis's matcher exactly as written, its rotation searched over the whole circle;
# the heading error of every trial:

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the heading error of every trial of the thesis's matcher with its rotation searched over the whole circle along the extended run (unwrapped; grey: in the hallway).", "name": "fig-07-wrong-turns"}}
results["wrong_turns"] = runs.wrong_turns()
runs.plot_heading_traces()
plt.show()

# %% [markdown]
# Each trace in {numref}`fig-07-wrong-turns` is one trial's heading error, unwrapped so that a
# half turn is a step of 180°. The traces leave 0° inside the first grey band, Profile 3's first
# visit to the hallway ({glue:text}`ch07_first_in_hallway` of the
# {glue:text}`ch07_exact_wrong` first wrong turns fall inside a visit), and step again in the
# second: the hallway's two walls look the same turned by a half turn (chapter 6), and with 2 cm
# of noise the whole-circle search picks the wrong one. Between the visits each trace stays at
# its multiple of 180°: in the room the search finds the right turn, but the path is already
# turned. An even number of half turns leaves the heading right, not the path flown meanwhile:
# the median final position error of these trials is {glue:text}`ch07_exact_median_m:.0f` m.
# The mean and σ of such trials describe nothing, and the thesis's Fig 4.13 shows no such jumps,
# so Fig 4.13 is reproduced with the rotation search bounded to ±45° per scan — a bound a
# quadrotor turning a few degrees per tenth of a second never meets.
#
# ## Fig 4.13: the error along the run

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.13: x, y and heading error along the extended run P1+P3+P1+P3 (10 Hz, 2 cm), mean ± σ over the trials, of the thesis's matcher (rotation ≤ 45°, snapshot scans) and the improved matcher (realistic scans); grey: in the hallway, purple: the transits.", "name": "fig-07-extended-run"}}
runs.plot_errors(FILTER)
plt.show()

# %% [markdown]
# Blue: the thesis's matcher (rotation ≤ 45°, snapshot scans); green: the improved matcher
# (realistic scans, fewer trials); x, y and heading from top to bottom. Grey bands mark the
# hallway visits, faint purple ones the three 20 s transits. Three things to look at:
#
# * the heading band (bottom) widens steadily, by {glue:text}`ch07_heading_std_deg_per_min:.1f`°
#   of σ per minute against the thesis's ±2° per minute, while the mean ends
#   {glue:text}`ch07_heading_mean_deg:+.1f`° from zero;
# * the position bands do not widen steadily: the y band balloons in each hallway visit and
#   on the second pass along the room, and shrinks again afterwards — the thesis's "periodic
#   growth and decay of the standard deviations ... according to what portion of the profile is
#   being flown". A heading error of a trial swings its position error one way while the
#   vehicle flies out and back the other way on its return;
# * the green band hugs zero on this scale.
#
# The spread of the position error, √(σx² + σy²), peaks at
# {glue:text}`ch07_spread_max_cm:.0f` cm at {glue:text}`ch07_spread_max_at_s:.0f` s and ends at
# {glue:text}`ch07_spread_final_cm:.0f` cm; its largest fall below the largest value reached
# so far is {glue:text}`ch07_spread_largest_fall_cm:.0f` cm (at
# {glue:text}`ch07_spread_at_s:.0f` s).

# %% tags=["remove-input"]
results["spread_decay"] = runs.spread_decay()

# %% [markdown]
# ## Thesis vs ours: the end of the run and the growth per minute
#
# "Average error" can be read two ways: the mean of the signed errors over the trials (errors
# of opposite sign cancel) or the mean of their magnitudes (section 4.1 speaks of "the mean and
# standard deviation of the magnitude in the X and Y directions"). The table gives both.
# "Growth per minute" is a final error divided by the run's {glue:text}`ch07_minutes:.2f`
# minutes: the mean magnitude for the average growth, the σ over trials for the "uncertainty
# growth".

# %%
ch.thesis_table(stats, IMPROVED_DURATION)

# %% [markdown]
# Read the first two columns against each other. Our signed means end at
# {glue:text}`ch07_x_mean_cm:.0f` cm in x and {glue:text}`ch07_y_mean_cm:.0f` cm in y (a length
# of {glue:text}`ch07_position_of_means_cm:.0f` cm against the thesis's 50.1 cm) and
# {glue:text}`ch07_heading_mean_deg:+.2f`° in heading against its 1.03°; the larger mean
# magnitude is {glue:text}`ch07_abs_over_thesis:.1f` times the thesis's 42 cm, and our growth
# per minute is up to {glue:text}`ch07_growth_ratio:.1f` times its 10 cm. The likeliest reasons
# for what differs lie in the flight rather than the method: our profiles, flown by our
# quadrotor model to the thesis's description, brake and turn where the thesis's need not have,
# and each of our transits turns the vehicle by half a turn in 20 s, which the thesis's joins
# may not have done. The thesis's own heading numbers do not agree with each other: 1.03° after
# 3.93 min is 0.26° per minute, not the "one degree per minute" it reads off the figure; our
# mean magnitude is {glue:text}`ch07_heading_abs_mean_deg:.2f`°. The realistic scans, taken
# along the revolution, drift by {glue:text}`ch07_realistic_position_m:.1f` m and
# {glue:text}`ch07_realistic_heading_deg:.0f`° (mean magnitudes), as in chapter 6; the improved
# matcher ends within {glue:text}`ch07_improved_position_cm:.1f` cm and
# {glue:text}`ch07_improved_heading_deg:.2f`° after {glue:text}`ch07_improved_duration_s:.0f`
# s: the flight comes back through the room again and again, and the odometry takes up the
# keyframes it stored on the earlier passes (its revisits) instead of adding new links to its
# chain.

# %%
ch.comparison_table(results)

# %% tags=["remove-input"]
ratio, growth_ratio = ch.ratios_to_thesis(stats["bounded_snapshot"])
results["position_of_means_ratio_to_thesis"] = ratio
results["growth_ratio_to_thesis"] = growth_ratio
results["reproduction"] = ch.reproduction(results)
for key, value in ch.glue_values(results).items():
    glue(key, value, display=False)
_ = write_results(RESULTS_DIR, "07_extended_run", results)

# %% [markdown]
# ## Recap
#
# * Flown for four minutes, P1+P3+P1+P3, the thesis's histogram correlation accumulates error
#   without bound: the heading spread grows steadily,
#   {glue:text}`ch07_heading_std_deg_per_min:.1f`° per minute against the thesis's 2°, and the
#   position spread grows and shrinks with the part of the flight, as the thesis noted.
# * As written, its whole-circle rotation search takes a half turn in the hallway in
#   {glue:text}`ch07_exact_wrong` of our {glue:text}`ch07_trials` trials; bounded to ±45° per
#   scan the runs keep their heading, and the length of the final mean error is
#   {glue:text}`ch07_position_of_means_cm:.0f` cm against the thesis's 50.1 cm (the reproduction
#   table says whether that is within a factor 1.5), the growth per minute up to
#   {glue:text}`ch07_growth_ratio:.1f` times its 10 cm.
# * The thesis's heading numbers disagree with each other (1.03° after 3.93 min is 0.26°/min,
#   not 1°/min); the table gives ours both ways.
# * On realistic scans the thesis's matcher drifts by metres; the improved matcher, with
#   prediction, keyframes (revisited on every later pass through the room) and de-skewing, ends
#   within centimetres.
