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
#   `ant` (extruded to 3 m for 3D), the simulated LD-OEM 1000 (360°, 0.5°, 10 Hz), our Profiles
#   1 and 4 flown by our quadrotor model (chapter 2), 25 Monte Carlo trials per setting. The x
#   and y errors are given along the room's axes (the navigation frame), as the thesis's figures
#   give them.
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
#   does so in {glue:text}`ch06_p4_wrong_exact` of our {glue:text}`ch06_p4_trials_exact` trials
#   (shown below); the thesis reports nothing of the kind. The figures are therefore reproduced
#   with the rotation search bounded to ±45° per scan (`ThesisConfig.max_rotation_deg`), the
#   "additional knowledge such as vehicle dynamic limits" that the thesis's own section 3.3
#   suggests; nothing else of the method changes, and the whole-circle runs are counted beside
#   them.
# * **The improved matcher** (`matcher="histogram"`: prediction, keyframes, de-skewing, line-fit
#   directions, refinement) runs on the realistic scans, with and without levelling by the true
#   attitude (an ideal INS, `Trial(level=True)`), at fewer trials: a trial costs it several
#   times as much.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
TRIALS = 25
REALISTIC_TRIALS = 5
IMPROVED_TRIALS = 3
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
from support import sim_2d_vs_3d as ch

use_book_style()
if QUICK:  # the first 24 s of each flight (Profile 4 is in the hallway from 17 s to 29 s)
    TRIALS, REALISTIC_TRIALS, IMPROVED_TRIALS = 3, 2, 2
DURATION = 24.0 if QUICK else None
results = dict(seed=SEED, quick=QUICK, trials=TRIALS, duration_s=DURATION)
results.update(realistic_trials=REALISTIC_TRIALS, improved_trials=IMPROVED_TRIALS)

# %% [markdown]
# The chapter's settings are the thesis's two, Profile 4 at 4 cm and filter 15 (Fig 4.11) and
# Profile 1 at 2 cm and filter 10 (Fig 4.12), each flown in 2D and 3D by the thesis's matcher
# with the whole-circle and the bounded rotation search on snapshot scans, by the bounded one on
# realistic scans, and by the improved matcher. The three groups of settings run side by side on
# one pool of two worker processes (`concurrent.futures`; any executor works, a Dask cluster's
# included, see `ladar_core.evaluation.experiments`), and every trial is cached under
# `build/cache`, so that a second run of the chapter reads them back. Trial *i* of every
# setting gets the same seed (`common_seeds=True`): the 2D and the 3D run of a trial draw the
# same range noise, so that what differs between them is the tilt, and a bounded trial is the
# whole-circle trial of the same index until that one's first wrong turn (or rejected tie, see
# below).

# %%
started = time.perf_counter()
FIGURES = ch.figure_settings(DURATION)  # "P4" (Fig 4.11) and "P1" (Fig 4.12)
groups = ch.setting_groups(FIGURES, TRIALS, REALISTIC_TRIALS, IMPROVED_TRIALS)
flights = {name: builtin_profile(name) for name in ("profile1", "profile4")}  # before the fork
with ProcessPoolExecutor(WORKERS) as pool:
    swept = sweeps(groups, root_seed=SEED, executor=pool, progress=PROGRESS,
                   cache_dir=CACHE_DIR, common_seeds=True)  # fmt: skip
runs = ch.Outcome(swept, flights)  # errors in the room's axes, their bands and final errors
results["sweep"] = runs.sweep_record(time.perf_counter() - started)
HALLWAY_S = results["profile4_hallway_s"] = ch.hallway_window(flights["profile4"].trajectory)
print("{trials} trials ({computed} computed, {cached} from the cache)".format(**results["sweep"]))

# %% [markdown]
# ## The whole-circle search picks wrong turns
#
# Profile 4 starts at the east end of the room, flies through the door into the hallway and
# back, round the office and home (Profile 3 reversed). The heading error of every trial of the
# thesis's matcher as written, rotation searched over the whole circle, 2D and 3D:

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the heading error of every trial of the thesis's matcher with its rotation searched over the whole circle, Profile 4, 4 cm, filter 15, 2D and 3D (unwrapped; grey: in the hallway).", "name": "fig-06-wrong-turns"}}
results["wrong_turns"] = runs.wrong_turns(HALLWAY_S)
runs.plot_heading_traces("P4", HALLWAY_S)
plt.show()

# %% [markdown]
# Look at the grey band of {numref}`fig-06-wrong-turns`, the vehicle in the hallway from
# {glue:text}`ch06_hallway_from_s:.1f` to {glue:text}`ch06_hallway_to_s:.1f` s (the heading
# errors are unwrapped, so that a half turn is a step of 180°): the traces step while the
# vehicle is in the hallway, the first steps between {glue:text}`ch06_p4_first_turn_from_s:.1f`
# and {glue:text}`ch06_p4_first_turn_to_s:.1f` s, and none after it has left. In the hallway the
# scanner sees two long parallel walls and, through the door, a wedge of the room. Directions
# along the two walls fill the angle histogram at ψ and ψ + 180°, so the histogram turned by a
# half turn lies on itself except for the few points through the door; with 4 cm of noise those
# few points do not always win, and the whole-circle search picks the half turn
# (`tests/test_matchers.py` shows it on pairs of scans in a plain hallway: about half of them).
# With the heading 180° off, every later translation is turned the wrong way: the median final
# position error of the 2D trials is {glue:text}`ch06_p4_exact_median_m:.0f` m. On Profile 1
# the room's rectangle offers the quarter turn instead, which the search takes far more rarely
# ({glue:text}`ch06_p1_wrong_exact` of {glue:text}`ch06_p4_trials_exact` trials).
#
# A half turn in 0.1 s is not a motion a quadrotor makes; bounding the search to ±45° per scan
# removes every wrong turn. It changes one other thing: where the whole circle holds two equal
# maxima, the right turn and a wrong one, the thesis's rule rejects the match as ambiguous,
# while the bounded search sees only the right one and keeps it. Up to the first scan where one
# of the two happens, a bounded trial is its whole-circle twin (common seeds), to the last digit:

# %%
pairs = runs.bounded_vs_exact()
results["bounded_equals_exact_before_split"] = bool(pairs["identical"].all())
results["bounded_vs_exact"] = pairs.reset_index().to_dict(orient="list")
pairs

# %% [markdown]
# ## Fig 4.11: Profile 4, 4 cm noise, filter 15
#
# The thesis's matcher with the rotation search bounded to ±45°, snapshot scans, mean ± σ over
# the trials at each scan, errors along the room's axes:

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.11: x, y and heading error on Profile 4 (4 cm, 10 Hz, filter 15), 2D against 3D, mean ± σ over the trials (rotation search bounded to ±45°, snapshot scans; grey: in the hallway).", "name": "fig-06-profile4"}}
runs.plot_2d_3d("P4", "Fig 4.11 — 2D vs 3D, Profile 4, 4 cm, 10 Hz, filter 15", HALLWAY_S)
plt.show()

# %%
thesis = "similar means; 3D more spread out, especially towards the end in y"
results["fig4_11"] = runs.record_figure("P4", thesis)
ch.stats_table(results["fig4_11"], "Fig 4.11: errors at the end of Profile 4 (rotation ≤ 45°)")

# %% [markdown]
# From top to bottom: x, y and heading error along the room's axes; the line is the mean over
# trials, the shaded band ± one σ, the grey stretch the time in the hallway. The means of 2D and
# 3D run close together, well inside each other's bands, as the thesis found. Now follow the
# width of the bands: they grow alike for a while, then the 3D band widens in a step and stays
# wider — where, the tilt below shows. The thesis's "more spread out ... especially towards the
# end in the Y direction" is a statement about the end: there the 3D σ in y is
# {glue:text}`ch06_p4_ratio_y_final:.2f` times the 2D one, in x
# {glue:text}`ch06_p4_ratio_x_final:.2f` times; the ratios below put numbers on the rest.
#
# ## Fig 4.12: Profile 1, 2 cm noise, filter 10

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.12: x, y and heading error on Profile 1 (2 cm, 10 Hz, filter 10), 2D against 3D, mean ± σ over the trials (rotation search bounded to ±45°, snapshot scans).", "name": "fig-06-profile1"}}
runs.plot_2d_3d("P1", "Fig 4.12 — 2D vs 3D, Profile 1, 2 cm, 10 Hz, filter 10")
plt.show()

# %%
thesis = "similar; 3D with a larger ending standard deviation"
results["fig4_12"] = runs.record_figure("P1", thesis)
ch.stats_table(results["fig4_12"], "Fig 4.12: errors at the end of Profile 1 (rotation ≤ 45°)")

# %% [markdown]
# Again x, y and heading from top to bottom. The means stay together; at the end the 3D σ is
# {glue:text}`ch06_p1_ratio_y_final:.2f` times the 2D one in y and
# {glue:text}`ch06_p1_ratio_x_final:.2f` times in x. Whether the thesis's "larger ending
# standard deviation" of 3D holds is a matter of these ratios: each σ rests on
# {glue:text}`ch06_trials` trials and is uncertain by about
# ±{glue:text}`ch06_sigma_uncertainty_pct:.0f` %, a ratio of two of them by more, and ratios
# within about 0.8–1.25 say "about equal".

# %%
ch.ratio_table(results)

# %% [markdown]
# ## Why the 3D runs spread more
#
# Chapter 2 measured what tilt does to a scan (eq 3.7, Fig 3.11): a beam in a plane tilted by θ
# meets a wall at D / cos θ instead of D, so every wall seems a little further away, more so the
# further it is and the more the vehicle leans; and a tilted beam's horizontal direction shifts
# as well, which moves beams that graze a wall by much more. During a hard braking manoeuvre
# the walls of the room stretch by centimetres, unevenly across the scan. The matcher takes the
# stretched distances at face value: the translation it correlates is off by that amount, and
# the walls' directions, hence the heading, slightly. The error comes and goes with the
# attitude, so most of it cancels over a manoeuvre, but what is left accumulates, and its
# heading part turns every later step. Below, the tilt of the two profiles over time and the
# spread of the position error over the trials, √(σx² + σy²), in 2D and 3D:

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the tilt (roll and pitch combined) along Profiles 4 and 1 (top) and the spread of the position error over the trials in 2D and 3D (bottom).", "name": "fig-06-tilt-and-spread"}}
runs.plot_tilt_and_spread(DURATION)
plt.show()

# %% [markdown]
# Compare the top and the bottom panels of {numref}`fig-06-tilt-and-spread`: the 3D spread
# (orange) leaves the 2D one (blue) in steps, and the steps sit where the tilt peaks. The tilt
# peaks at {glue:text}`ch06_p4_tilt_peak_deg:.0f`° at {glue:text}`ch06_p4_tilt_peak_s:.1f` s
# on Profile 4 and at {glue:text}`ch06_p1_tilt_peak_deg:.0f`° at
# {glue:text}`ch06_p1_tilt_peak_s:.1f` s on Profile 1, a hard braking manoeuvre each; in the
# two seconds around these peaks the 3D spread gains {glue:text}`ch06_p4_gap_gain_cm:.0f` cm
# and {glue:text}`ch06_p1_gap_gain_cm:.0f` cm on the 2D one, and it ends
# {glue:text}`ch06_p4_gap_final_cm:.0f` cm and {glue:text}`ch06_p1_gap_final_cm:.0f` cm above
# it (a negative number: below). Between the
# peaks the two curves grow alike. The same noise draws enter the 2D and the 3D run of a trial,
# so the gap is the tilt's doing: a few scans matched while the vehicle leans hardest are enough
# to set some trials off by decimetres, and those offsets stay. The thesis's verdict that these
# effects do "not severely hinder the performance" holds as well: the gap is a fraction of the
# spread that both have anyway.
#
# ## Realistic scans: the thesis's matcher with in-scan motion
#
# The same settings on scans whose beams are taken along the 0.1 s revolution, as a real
# scanner takes them (fewer trials):

# %%
results["realistic_scans"] = runs.realistic_scans()
ch.realistic_table(results["realistic_scans"], TRIALS)

# %% [markdown]
# With the beams spread over the revolution a scan taken while moving and turning is bent, and
# matched as if taken from one pose every pair adds an error that does not cancel: the final
# position errors are
# {glue:text}`ch06_realistic_ratio_min:.1f`–{glue:text}`ch06_realistic_ratio_max:.1f` times
# those of snapshot scans, and the heading drifts by several degrees in one direction (the
# mean, not only the σ, moves). The thesis's figures show nothing of this size, which is one
# reason to think its simulator cast snapshot scans; a real vehicle would need the scans
# de-skewed, as the improved matcher does.
#
# ## The improved matcher, and levelling with an attitude source
#
# The improved matcher on the realistic scans: 2D, 3D, and 3D with every scan levelled by the
# true roll and pitch before matching (an ideal INS; chapter 2 shows that levelling removes the
# stretch of eq 3.7 up to rounding).

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the improved matcher on realistic scans, 2D, 3D and 3D levelled by the true attitude, Profile 4 (left) and Profile 1 (right), mean ± σ over the trials.", "name": "fig-06-improved"}}
runs.plot_improved(HALLWAY_S, IMPROVED_TRIALS)
plt.show()

# %%
results["improved"] = runs.improved()
results["improved_sigma_ratio"] = runs.improved_sigma_ratio()
ch.stats_table(results["improved"], "Improved matcher: errors at the end over the trials")

# %% [markdown]
# Left column Profile 4, right column Profile 1; from top to bottom x, y and heading (note the
# scales: centimetres and tenths of a degree). In the room (Profile 1) the improved matcher ends
# within {glue:text}`ch06_improved_p1_position_cm:.1f` cm and
# {glue:text}`ch06_improved_p1_heading_deg:.2f`° (mean final errors) in 2D and 3D alike:
# de-skewing and the refinement against line fits take out most of what in-scan motion and tilt
# put in. What tilt leaves shows in the x panel: in 3D (orange) the mean error wanders up to
# {glue:text}`ch06_improved_p1_x_offset_3d_cm:.1f` cm off the 2D run's (blue) while the vehicle
# leans, and levelled by the attitude (green) by
# {glue:text}`ch06_improved_p1_x_offset_levelled_cm:.1f` cm — levelling removes the stretch of
# eq 3.7. Profile 4 is harder for another reason: in the hallway the walls run along one axis
# only, the matcher flags those matches degenerate and holds the direction along the hallway at
# the predicted motion. When the vehicle brakes hard, the prediction is wrong by the change of
# velocity, and the y error (along the hallway) jumps in a scan or two, in 2D as in 3D (the
# worst trial ends {glue:text}`ch06_improved_p4_worst_cm:.0f` cm off); levelling cannot help,
# since the weakness is the hallway's geometry, not the tilt. Chapter 8 looks at the hallway in
# detail.
#
# ## Thesis vs ours

# %%
ch.comparison_table(results, TRIALS)

# %% tags=["remove-input"]
results["reproduction"] = ch.reproduction(results, TRIALS)
for key, value in ch.glue_values(runs, results, DURATION).items():
    glue(key, value, display=False)
_ = write_results(RESULTS_DIR, "06_2d_vs_3d", results)

# %% [markdown]
# ## Recap
#
# * Simulated with the full attitude, the quadrotor's scans stretch and shift where it leans
#   (eq 3.7, chapter 2); the thesis's matcher takes that as motion. The 2D and 3D means stay
#   together, and at the end the 3D σ in y is {glue:text}`ch06_p4_ratio_y_final:.2f` (Profile 4)
#   and {glue:text}`ch06_p1_ratio_y_final:.2f` (Profile 1) times the 2D one, in x
#   {glue:text}`ch06_p4_ratio_x_final:.2f` and {glue:text}`ch06_p1_ratio_x_final:.2f`: the
#   thesis's Fig 4.11 and 4.12 found 3D more spread out, especially in y at the end; where our
#   ratios are within 0.8–1.25 they say "about equal", and the reproduction table says which
#   figure's trend held. The widening is concentrated at the hard braking manoeuvres.
# * As written, with its rotation searched over the whole circle, the thesis's matcher picks a
#   half turn in the hallway in {glue:text}`ch06_p4_wrong_exact` of
#   {glue:text}`ch06_p4_trials_exact` trials of Profile 4, and now and then a quarter turn in the
#   room; bounding the search to ±45° per scan, as the thesis's section 3.3 suggests for harsher
#   scenes, removes that and changes nothing else until a wrong turn or a rejected tie.
# * On realistic scans, beams spread over the revolution, the thesis's matcher drifts
#   {glue:text}`ch06_realistic_ratio_min:.1f`–{glue:text}`ch06_realistic_ratio_max:.1f` times
#   further and its heading drifts one way: the thesis's simulation was most likely of snapshot
#   scans.
# * The improved matcher is within centimetres in the room in 2D and 3D; levelling by the
#   attitude removes the little that tilt leaves. In the hallway its degenerate matches hold one
#   direction at the predicted motion, which a hard brake turns into a jump.
