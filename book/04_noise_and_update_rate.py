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
# runs the same Monte Carlo experiments with `ladar_core.evaluation.experiments`, the
# thesis-exact matcher reproducing the thesis's figures and the package's improved matcher
# beside it.
#
# The errors are the thesis's: estimate minus truth in x, y and heading, both paths starting
# from the true first pose, with x and y along the room's axes (x east, y north: the thesis's
# navigation frame).
#
# What stands in for what:
#
# * **The thesis's MATLAB simulation** is `ladar_core.evaluation.experiments`: the `ant` layout
#   of chapter 1, the quadrotor Profiles 1 and 3 of chapter 2, the LD-OEM 1000 (720 beams,
#   10 Hz), and 25 trials per setting, each with its own seeded noise.
# * **The thesis's estimator** is `ThesisHistogramMatcher` (chapter 3), each scan matched
#   against the previous one with no prediction (`THESIS_ODOMETRY`), filter setting 10 as in
#   Fig 4.3–4.5. The improved matcher (`matcher="histogram"`: line-fit directions, prediction,
#   keyframes, in-scan motion compensation) runs on the same flights with fewer trials, because
#   it costs an order of magnitude more per trial.
# * **Snapshot scans.** A real spinning scanner takes its 720 beams over 0.1 s while the vehicle
#   flies on (in-scan motion); the thesis's text says nothing of it ("the simulation is provided
#   with the perfect scan measurements for the selected flight profile") and its estimator has
#   no compensation. Its figures are reproduced here with every beam of a scan taken from one
#   pose (`Trial(in_scan_motion=False)`); a section below measures what real in-scan motion
#   does to the thesis's estimator, and why that makes snapshots the likely form of the thesis's
#   simulated scans.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
TRIALS = 25
IMPROVED_TRIALS = 4
WORKERS = 2
SPEEDUP = 1.3
CACHE_DIR = None
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
from concurrent.futures import ProcessPoolExecutor

import matplotlib.pyplot as plt
import numpy as np
from myst_nb import glue

from ladar_core.evaluation.experiments import Trial, sweeps
from ladar_core.evaluation.results import write_results
from ladar_core.plotting import use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from support import noise_and_update_rate as ch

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

# %% [markdown]
# ## The experiments
#
# Every setting is a `Trial`; a label names the estimator and the kind of scan. The thesis-exact
# estimator runs on snapshot scans with the moving-average filter of 10 points; the improved one
# runs on scans with in-scan motion, as a real scanner gives them, with its own defaults (no
# moving-average filter: its line fits replace it). From these two, `ch.settings` makes three
# groups: both profiles at every rate and 3.8 cm of noise for each estimator, and for the
# thesis-exact one also in-scan motion at every rate and, last, the setting that explains
# Fig 4.5: Profile 3 flown `SPEEDUP` times faster, at 1 Hz. The thesis-exact settings run
# `TRIALS` trials (25, as the thesis), the improved matcher `IMPROVED_TRIALS` (it matches each
# flight three times, twice more to compensate in-scan motion), the noise-free settings one
# trial (without noise every trial is the same).
#
# The three sweeps share one pool of worker processes (`sweeps` runs them side by side, so that
# no worker waits for the end of a sweep), and every trial is cached under
# `build/cache/experiments`: a second run of this chapter reads them back in seconds. The
# flights themselves are replayed by the workers, which need them anyway.

# %%
THESIS = Trial(noise=0.02, filter_setting=10, in_scan_motion=False, duration=DURATION)
IMPROVED = Trial(noise=0.02, matcher="histogram", duration=DURATION)
with ProcessPoolExecutor(WORKERS) as pool:
    flights = ch.fly(pool)
    faster = ch.faster_flight(flights["profile3"], SPEEDUP)
    plan = ch.settings(THESIS, IMPROVED, faster)
    groups = [
        (plan["improved"], IMPROVED_TRIALS),
        (plan["thesis"], TRIALS),
        (plan["noise_free"], 1),
    ]
    frame = sweeps(groups, root_seed=SEED, executor=pool, progress=False, cache_dir=CACHE_DIR)
runs = ch.Runs.of(frame, flights)
results["sweep"] = dict(frame.attrs)
print(
    "{trials} trials ({computed} computed, {cached} cached) in {seconds:.0f} s".format(
        **frame.attrs
    )
)

# %% [markdown]
# `runs` holds the trials' errors along the run in the navigation frame and their statistics:
# mean and σ over the trials along the run, the final errors, and per trial whether it took a
# wrong turn (a heading jump of more than 45° between two scans) or a jump of more than 2 m
# between two scans (a translation outside the ±2 m the 4 m modulo window can show; see Fig 4.5
# below). The bands in the figures leave out the trials that took a wrong turn; the tables count
# them and give the statistics over all trials.
#
# ## Noise levels (section 4.1.2)
#
# The thesis processed "a noise level of 2 cm, and no noise" beside the 3.8 cm its scanner's
# data sheet suggests (section 3.2.1), and reports no numbers for them. Here they are, on
# Profile 1 at 10 Hz, filter 10: the final errors after the flight, over the trials.

# %%
results["noise"] = ch.noise_summaries(runs)
ch.table({name.replace("_", ", "): entry for name, entry in results["noise"].items()})

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart (section 4.1.2 gives no numbers): x, y and heading error along Profile 1 at 10 Hz, thesis-exact, filter 10, at 0, 2 and 3.8 cm of range noise; mean and ±σ over the trials without a wrong turn.", "name": "fig-04-noise-levels"}}
ch.plot_noise(runs)
plt.show()

# %% [markdown]
# Look at the grey curve first ({numref}`fig-04-noise-levels`): without noise the thesis-exact
# estimate still ends {glue:text}`ch04_noise_free_cm:.0f` cm and
# {glue:text}`ch04_noise_free_deg:.1f`° off — the 1 cm and 0.1° bins round every one of the
# flight's matches, and the rounding errors add up. Noise adds a random walk on top: the band
# widens steadily with 2 cm and faster with 3.8 cm, mostly through the heading, which turns every
# later step's translation the wrong way. The improved matcher (table above) ends
# {glue:text}`ch04_improved_noise_free_cm:.2f` cm off without noise and
# {glue:text}`ch04_improved_3_8cm:.1f` cm with 3.8 cm of noise.
#
# ## Update rate on Profile 1 (Fig 4.3)
#
# The thesis's hypothesis: "A slower update rate benefits in that the small accumulation of
# errors that occur every time data scans are correlated by rounding to the nearest centimeter
# are minimized". At 5 Hz each scan is matched with the one 0.2 s before (every second scan), at
# 1 Hz with the one 1 s before (every tenth).

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.3: x, y and heading error along Profile 1 at 10, 5 and 1 Hz, 2 cm noise, filter 10; mean and ±σ over the trials without a wrong turn. Left the thesis-exact matcher on snapshot scans, right the improved matcher on scans with in-scan motion (10 and 5 Hz).", "name": "fig-04-rates-profile1"}}
ch.plot_rates(runs, "profile1", TRIALS, IMPROVED_TRIALS)
plt.show()

# %%
results["rates_profile1"] = ch.rate_summaries(runs, "profile1")
results["rates_profile1_trend"] = ch.rate_trend(results["rates_profile1"]["thesis"])
ch.table(ch.flatten(results["rates_profile1"]))

# %% [markdown]
# Left in {numref}`fig-04-rates-profile1`, the thesis-exact reproduction: 5 Hz (orange) ends
# with a median final error of {glue:text}`ch04_p1_5hz_cm:.0f` cm against
# {glue:text}`ch04_p1_10hz_cm:.0f` cm at 10 Hz (blue) — half the matches, half the rounding —
# as the thesis found. 1 Hz (green) ends at a median of {glue:text}`ch04_p1_1hz_cm:.0f` cm, but
# {glue:text}`ch04_p1_1hz_turns:d` of its trials take a quarter turn and are left out of its
# band (legend; "trials with a wrong turn" in the table): the vehicle turns by up to
# {glue:text}`ch04_largest_1hz_turn_deg:.0f`° between two 1 Hz scans (the turn-round in the
# east arm), and in a room of perpendicular walls a turn near 90° looks like one near 0°. With
# them, the 1 Hz mean and σ over all trials (table) are the worst of the three. The thesis's
# Profile 1 evidently turned more gently. What widens the 1 Hz band in x later in the flight is
# another failure, counted in the column "trials with a 2 m jump"
# ({glue:text}`ch04_p1_1hz_aliases:d` at 1 Hz): when a 1 Hz match at cruising speed comes out
# with tied maxima (the thesis drops such matches), the next one spans 2 s and
# {glue:text}`ch04_two_second_step_m:.1f` m, beyond the ±2 m the 4 m window can show, and comes
# out 4 m short — the mechanism of Fig 4.5 below. Right, the improved matcher: at 10 Hz its
# median final error is {glue:text}`ch04_p1_improved_10hz_cm:.1f` cm, well below the
# thesis-exact ones at any rate; at 1 Hz (table only) it fails outright
# ({glue:text}`ch04_p1_improved_1hz_cm:.0f` cm), because it searches only ±30° and ±1 m around
# the predicted motion — windows made for 10 Hz, which a 1 Hz step of
# {glue:text}`ch04_cruise_m_s:.1f` m and up to {glue:text}`ch04_largest_1hz_turn_deg:.0f`°
# leaves.
#
# ## What in-scan motion does to the thesis's estimator
#
# The same Profile 1 flights with every beam taken at its own time, as the LD-OEM's rotating
# head takes them: at its top speed of {glue:text}`ch04_cruise_m_s:.1f` m/s the vehicle moves
# {glue:text}`ch04_in_scan_shift_cm:.0f` cm during one revolution, and when it turns at its
# fastest, {glue:text}`ch04_turn_rate_deg_s:.0f`°/s, the last beam is taken
# {glue:text}`ch04_in_scan_turn_deg:.0f`° later than the first. The thesis-exact matcher assumes
# one pose per scan.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: x, y and heading error along Profile 1 at 10 Hz, 2 cm noise, for the thesis-exact matcher on snapshot scans and on scans with in-scan motion, and the improved matcher on scans with in-scan motion; mean and ±σ over the trials.", "name": "fig-04-in-scan-motion"}}
ch.plot_in_scan(runs)
plt.show()

# %%
results["in_scan_motion"] = ch.in_scan_summaries(runs)
ch.in_scan_table(results["in_scan_motion"])

# %% [markdown]
# With in-scan motion (red in {numref}`fig-04-in-scan-motion`) the thesis-exact estimate leaves
# the snapshot one (blue) behind within seconds: every scan of a moving vehicle is sheared by
# its own motion, the shear differs from scan to scan as the vehicle speeds up and turns, and
# the matcher reads the difference as motion — a bias, the same sign trial after trial, so the
# mean moves and not only the band. At every rate its heading ends at least
# {glue:text}`ch04_in_scan_min_heading_deg:.1f`° off in the mean, against the thesis's 1.03°
# after 3 min 56 s (section 4.1.6) on a flight of {glue:text}`ch04_minutes:.2f` min here, and
# at 10 Hz its position error grows by {glue:text}`ch04_in_scan_growth_cm_min:.0f` cm a minute.
# Snapshot scans shrink the bias to at most {glue:text}`ch04_snapshot_max_heading_deg:.1f`° and
# cut the median position error at 10 Hz by a factor of
# {glue:text}`ch04_in_scan_factor:.1f`; they do not bring the thesis-exact matcher down to the
# thesis's own drift (its only figure: about 10 cm a minute, against
# {glue:text}`ch04_snapshot_growth_cm_min:.0f` cm a minute here), which our flight, with three
# corners and a turn-round in 3 s, may simply not match — the text does not say how much the
# thesis's profile turned. Either way the thesis's estimator had no in-scan compensation and
# reports errors below ours, so its simulated scans were most likely taken from one pose each,
# and its figures are reproduced here that way. The improved matcher (green), which estimates
# each scan's velocity and undoes the shear, ends {glue:text}`ch04_p1_improved_10hz_cm:.1f` cm
# off on the real kind of scan.
#
# ## Update rate on Profile 3 (Fig 4.4)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.4: x, y and heading error along Profile 3 at 10, 5 and 1 Hz, 2 cm noise, filter 10; mean and ±σ over all trials. Left the thesis-exact matcher (linear within ±10, logarithmic beyond), right the improved matcher (10 and 5 Hz).", "name": "fig-04-rates-profile3"}}
ch.plot_rates(runs, "profile3", TRIALS, IMPROVED_TRIALS)
plt.show()

# %%
results["rates_profile3"] = ch.rate_summaries(runs, "profile3")
ch.table(ch.flatten(results["rates_profile3"]))

# %% [markdown]
# On the left of {numref}`fig-04-rates-profile3` the vertical scale is linear within ±10 and
# logarithmic beyond, because at full scale the thesis-exact curves leave the metre range at
# every rate. The cause is not the update rate but the hallway: our Profile 3 flies through the
# door, stops in the 3 m wide hallway and turns round there. Two long parallel walls look the
# same turned by a half turn — each wall's segment directions are the other wall's plus 180° —
# and the thesis's rotation search covers the full circle, so the half-turn peak of the angle
# correlation competes with the true one. The column "trials with a wrong turn" counts the
# trials whose heading error jumped by more than 45° between two scans
# ({glue:text}`ch04_p3_10hz_turns:d` and {glue:text}`ch04_p3_5hz_turns:d` of
# {glue:text}`ch04_trials:d` at 10 and 5 Hz); the next cell measures how close the two peaks
# are. The thesis reports no such failure at 10 or 5 Hz: its hallway had doors and fittings
# that break the symmetry, or its profile did not turn inside it; the text does not say. The
# improved matcher searches ±30° about the predicted turn and is not affected at 10 and 5 Hz
# (right, linear scale).
#
# Every 2 s in the hallway, two scans 0.1 s apart are matched by the thesis-exact matcher, and
# the rotation correlation's peak near the true turn is compared with its peak near the true
# turn plus 180°:

# %%
p3 = flights["profile3"].trajectory.to_2d()
ant, ld_oem = builtin_scene("ant"), get_sensor("ld-oem-1000")
hallway = ch.hallway_peaks(ant, ld_oem, p3, np.random.default_rng([SEED, 4]))
results["hallway"] = ch.hallway_summary(hallway, p3, runs)
hallway.describe().loc[["count", "50%", "min"], ["true_peak", "half_turn_peak", "ratio"]]

# %% [markdown]
# Over the {glue:text}`ch04_hall_pairs:d` pairs the half-turn peak is, in the median,
# {glue:text}`ch04_hall_ratio_pct:.1f` % of the true one (lowest
# {glue:text}`ch04_hall_min_ratio_pct:.0f` %), well inside what 2 cm of noise moves the peaks
# by, so every hallway pair is close to a coin toss between the truth and its half turn;
# {glue:text}`ch04_hall_picked:d` of the pairs took the half turn. The vehicle enters the
# hallway at {glue:text}`ch04_enters_hallway_s:.1f` s.
#
# ## 1 Hz on Profile 3, every trial (Fig 4.5)
#
# The thesis draws each of the 25 trials at 1 Hz and finds the failure "not tied to traversing
# the doorway": it occurs "at 8 seconds into the profile which is when the vehicle traverses
# through the middle of the room", and at the matches of 9 and 10 s every trial's x translation
# is wrong, while the heading is right. A failure in every one of 25 trials, at cruising speed,
# in x only, is no matter of noise: it is the modulo window. The distance histograms are taken
# modulo 4 m, so the correlation sees shifts within ±2 m only; a vehicle that moves more than
# 2 m between two scans is found 4 m short, and the rotation, which the angle histograms find,
# is untouched. Our Profile 3 moves at most {glue:text}`ch04_p3_step_m:.2f` m between 1 Hz
# scans; the same flight flown {glue:text}`ch04_speedup:.1f` times faster moves up to
# {glue:text}`ch04_faster_step_m:.2f` m. Both are drawn below, trial by trial.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.5: x, y and heading error of each trial at 1 Hz, filter 10, 2 cm noise, on Profile 3 as flown here (left) and flown faster (right); grey: the matches of 9 and 10 s.", "name": "fig-04-each-trial"}}
ch.plot_each_trial(runs, TRIALS, SPEEDUP)
plt.show()

# %%
results["fig4_5"] = ch.each_trial(runs, flights, faster)
ch.each_trial_table(results["fig4_5"])

# %% [markdown]
# Left in {numref}`fig-04-each-trial`, our flight: in the grey band the trials carry on as
# before — the steps are inside the window
# ({glue:text}`ch04_p3_right_at_9_10:d` of {glue:text}`ch04_trials:d` trials right in x at both
# matches; {glue:text}`ch04_p3_x_jump_trials:d` trial jumps somewhere in the flight, after a
# match dropped just before, so that its next one spanned 2 s) — and what goes wrong later is
# the hallway's half turn of the previous section. Right, the faster flight: from the first
# 1 Hz step longer than 2 m, every trial's x error jumps by 4 m at every match (a "significant
# jump in the magnitude of the error in all cases": {glue:text}`ch04_faster_x_wrong_9s:d` of
# {glue:text}`ch04_trials:d` wrong in x at 9 s), the heading traces stay flat through it
# ({glue:text}`ch04_faster_heading_wrong:d` wrong in heading at 9–10 s), and y is right in most
# trials — the thesis's Fig 4.5, feature for feature. The thesis's Profile 1 thus cruised at
# more than 2 m/s through the middle of the room (we cannot tell its speed from the text), and
# its 1 Hz failure is the 4 m window, not the doorway and not the noise.
#
# ## Thesis vs ours

# %%
comparison = ch.comparison(results, SPEEDUP, IMPROVED_TRIALS)
comparison

# %% tags=["remove-input"]
results["thesis"] = ch.THESIS
results["comparison"] = comparison.to_dict(orient="records")
results["reproduction"] = ch.reproduction(results, TRIALS, IMPROVED_TRIALS, SPEEDUP)
write_results(RESULTS_DIR, "04_noise_and_update_rate", results)
for name, value in ch.prose_numbers(results, ch.flight_facts(flights), SPEEDUP).items():
    glue(name, value, display=False)

# %% [markdown]
# ## Recap
#
# * The thesis's Monte Carlo experiments of section 4.1.2–4.1.3 run here as sweeps of seeded,
#   cached trials on a pool of processes: 25 trials per setting for the thesis-exact matcher,
#   fewer for the improved one.
# * With snapshot scans (one pose per scan) 5 Hz beats 10 Hz on Profile 1, as Fig 4.3 says;
#   1 Hz does too, in the median, except in the trials where one of our turns looks like a
#   quarter turn. The thesis-exact matcher still drifts faster than the thesis reports
#   ({glue:text}`ch04_snapshot_growth_cm_min:.0f` against 10 cm a minute).
# * With real in-scan motion the same matcher's median final error grows by a factor of
#   {glue:text}`ch04_in_scan_factor:.1f` at 10 Hz, by a heading bias the rates do not cure; the
#   thesis's simulation most likely drew snapshot scans. The improved matcher, which
#   compensates in-scan motion, ends within {glue:text}`ch04_improved_worst_cm:.1f` cm at 10
#   and 5 Hz.
# * The 1 Hz failure of Fig 4.5 is the 4 m modulo window: steps over 2 m come out 4 m short in
#   every trial while the heading stays right; our flight does not show it, the same flight
#   {glue:text}`ch04_speedup:.1f` times faster does, at the thesis's 9–10 s.
# * The thesis-exact matcher's full-circle rotation search flips by 180° in our hallway at
#   every rate — a failure the thesis did not meet, and one that bounding the search removes.
