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
#
# The simulation, the scores of a run and the figures are in `book/support/hallway_degeneracy.py`
# (imported as `ch`); the cells below state each experiment and show its result.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
TRIALS = 6
PAIR_DRAWS = 60
FILTERS = [5, 10, 15, 20]
WORKERS = 2  # the walks run side by side, one per process
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import time

import matplotlib.pyplot as plt
import numpy as np
from myst_nb import glue

from ladar_core.evaluation.jobs import run_jobs, start_jobs
from ladar_core.evaluation.results import write_results
from ladar_core.plotting import use_book_style
from support import hallway_degeneracy as ch

use_book_style()
started = time.perf_counter()
if QUICK:
    TRIALS, PAIR_DRAWS = 1, 10
results = {"seed": SEED, "quick": QUICK, "trials": TRIALS, "filters": FILTERS}
END_Y = ch.walk_end_y(QUICK)  # 20 m (quick) or 35 m down the hallway


def glue_numbers(**values):
    """Glue each value for the prose as ``ch08_<name>`` (numbers as plain floats)."""
    for name, value in values.items():
        glue(f"ch08_{name}", value if isinstance(value, str) else float(value), display=False)


# %% [markdown]
# ## The hallway and the walk

# %%
walk = ch.hallway_walk(end_y=END_Y)
door_time = ch.door_time(walk)  # round the turn, heading south
glue_numbers(walk_length=walk.path_length, walk_duration=walk.duration, door_time=door_time)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart (the thesis shows no map of its hallways): the ant layout's hallway, the simulated cart walk down it and the pose of the pair of Fig 4.23–4.25.", "name": "fig-08-walk-map"}}
ch.plot_walk_map(walk, END_Y)
plt.show()

# %% [markdown]
# The walk ({glue:text}`ch08_walk_length:.1f` m in {glue:text}`ch08_walk_duration:.1f` s) leaves
# the room through the door in its east wall (y 11–13 m), turns south and goes down the hallway,
# heading south from t = {glue:text}`ch08_door_time:.1f` s on ({numref}`fig-08-walk-map`). For
# the first few metres the door and the room behind it stay in view behind the cart; farther on
# the scanner sees two parallel walls and nothing across them.
#
# ## One pair in the hallway (Fig 4.23–4.25)
#
# Two scans 12 m south of the door, one 10 Hz step apart: 10 cm down the hallway and a turn of
# 0.3° (the cart's waver). The thesis-exact matcher with filter 15 draws its ten steps; the
# improved matcher's correlations (green) are drawn over them. The improved matcher gets no prior
# here, so its search is centred on zero motion. On a flat correlation two samples often tie for
# the maximum, which the thesis-exact matcher rejects as unusable ("not appropriate to include as
# an update"); we draw the noise until a match completes — here on draw
# {glue:text}`ch08_pair_draw:.0f` — and count the ties further below.

# %%
pair = ch.first_complete_pair(np.random.default_rng([SEED, 1]))
results["pair"] = p = ch.pair_record(pair)
glue_numbers(
    pair_draw=p["noise_draw"],
    twin_pct=100 * p["rotation_twin_ratio"],
    along_contrast_pct=100 * p["along_contrast"],
    along_rival_pct=100 * p["along_rival_ratio"],
    across_rival_pct=100 * p["across_rival_ratio"],
    across_sigma_mm=p["improved_sigma_mm"][1],
    improved_along_cm=100 * p["improved_pose"][0],
)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.23–4.25: a pair of scans 12 m down the hallway matched by the thesis-exact matcher (filter 15): angle histograms and their correlation (Fig 4.23), along the hallway (Fig 4.24, the bad direction) and across it (Fig 4.25, the good direction); the improved matcher's correlations in green.", "name": "fig-08-pair"}}
ch.plot_pair(pair)
plt.show()

# %%
ch.pair_table(pair)

# %% [markdown]
# Top of {numref}`fig-08-pair`: nearly all points lie on the two long walls, so the angle
# histograms are two spikes 180° apart, and their correlation is the sharp spike of Fig 4.23 — at
# the true turn and, {glue:text}`ch08_twin_pct:.0f` % as tall, half a turn away: a hallway looks
# much the same turned round. Middle: along the hallway the wall points spread evenly over the
# 4 m window, the histograms are flat and so is their correlation (a contrast of
# {glue:text}`ch08_along_contrast_pct:.0f` %, a rival {glue:text}`ch08_along_rival_pct:.0f` % as
# tall as the peak): its maximum is wherever the noise puts it. Bottom: across the hallway each
# wall is one spike, and the correlation has a sharp peak on the truth, with rivals of
# {glue:text}`ch08_across_rival_pct:.0f` % of its height at ±1 m, where the 3 m wide hallway wraps
# round the 4 m window (scan 2's east wall falls on scan 1's west wall).
#
# The improved matcher's green curves agree on the rotation and across the hallway. Along it, it
# uses only points on walls *across* that direction and finds almost none: the axis is
# degenerate. It says so instead of guessing:

# %%
ch.improved_pair_table(pair)

# %% [markdown]
# Across the hallway the improved matcher is good to a fraction of a millimetre (σ =
# {glue:text}`ch08_across_sigma_mm:.2f` mm). Along it, it reports no information (σ = ∞) and
# keeps the prior's value — zero motion here ({glue:text}`ch08_improved_along_cm:.1f` cm against
# the true 10 cm) — but it says it does not know, and in the odometry below the prior is the last
# velocity. Repeating the pair with fresh noise shows how often each outcome happens:

# %%
results["pair_draws"], draws_table = ch.pair_draws(np.random.default_rng([SEED, 2]), PAIR_DRAWS)
glue_numbers(**{f"draws_{key}": value for key, value in results["pair_draws"].items()})
draws_table

# %% [markdown]
# Whenever the thesis-exact matcher gets the turn right (on
# {glue:text}`ch08_draws_thesis_right_turn:.0f` of {glue:text}`ch08_draws_draws:.0f` draws) it gets
# the shift across the hallway to about its 1 cm bin, and along the hallway it is off by a median
# {glue:text}`ch08_draws_thesis_along_error_median_cm:.0f` cm, by more than 30 cm on
# {glue:text}`ch08_draws_thesis_along_error_over_30cm:.0f` draws, in either direction: the flat
# correlation's highest sample can be anywhere in the ±2 m window. The half turn is a real candidate
# (the twin peak); the noise let it win on {glue:text}`ch08_draws_thesis_half_turn:.0f` draws of
# this pair. The improved matcher flags the along-hallway axis on
# {glue:text}`ch08_draws_improved_flag_x:.0f` draws (in the others its refinement found a trace of
# information along the hallway and used it) and the cross axis on
# {glue:text}`ch08_draws_improved_flag_y:.0f`, and its rotation search is held to ±30° about the
# prior, so the half turn is never a candidate.
#
# ## Down the hallway: the backwards movement
#
# The whole walk, matched scan by scan by the thesis-exact matcher at filters 10 and 15, and by
# the improved matcher with the package's odometry. The first figure shows how far along the
# true path each estimate has got (each estimated step projected on the direction of the true
# one, summed): the truth rises at 1 m/s throughout.

# %%
run = ch.simulate_walk(walk, np.random.default_rng([SEED, 3, 0]))
main = ch.walk_estimates(run)  # thesis-exact at filters 10 and 15, improved
scores = {key: ch.score(od, run) for key, od in main.items()}
duration = float(run.truth.times[-1] - run.truth.times[0])
results["walk"] = {"duration_s": duration, "door_time_s": door_time, "scans": len(run.scans)}
results["walk"].update(scores)
glue_numbers(**{f"walk_{m}_{k}": v for m, s in scores.items() for k, v in s.items()})

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.26 (its backwards movement): progress along the true path and heading error of the thesis-exact matcher (filters 10 and 15) and the improved one on the walk; the hallway shaded.", "name": "fig-08-progress"}}
ch.plot_progress(run, main, door_time)
plt.show()

# %%
ch.score_table(scores)

# %% [markdown]
# Read the top panel of {numref}`fig-08-progress` from the left. In the room all three estimates
# follow the truth. Past the door (grey) the thesis-exact estimates stop following it: their
# along-hallway correlation is the flat curve of Fig 4.24, and each step's estimate is wherever its
# noisy maximum falls — most often near zero motion, now and then tens of centimetres to metres
# away, in either direction (with filter 15,
# {glue:text}`ch08_walk_thesis_f15_jump_share_hallway:.2f` of the hallway steps jump,
# {glue:text}`ch08_walk_thesis_f15_backward_jump_share:.2f` of those backwards). The estimates stall
# — filter 15 gets {glue:text}`ch08_walk_thesis_f15_progress_m:.1f` m of the true
# {glue:text}`ch08_walk_thesis_f15_true_progress_m:.1f` m — and wander; a run of backward jumps
# carries them back up the hallway (the red arrow,
# {glue:text}`ch08_walk_thesis_f15_max_backward_m:.1f` m) while the cart keeps walking forward — the
# thesis's "backwards movement when a fairly consistent forward motion was used". The lower panel
# adds the second effect: at times the heading error is 180°, because the thesis-exact matcher,
# searching every rotation, took the half-turn peak of Fig 4.23; while it is turned round, every
# step is added to the path backwards.
#
# The improved matcher never takes the half turn (its rotation search is bounded by what a cart
# can turn between two scans), and down the hallway its progress rises at a constant rate: it is
# not measuring the motion along the hallway there, it is carrying a velocity forward. How close
# that rate is to the truth depends on the last steps it measured as the door receded. The next
# figure shows the flags that decide this.
#
# ## What the improved matcher reports, and what the odometry does

# %%
results["improved_flags"] = flags = ch.improved_flags(main["improved"], run, door_time)
near, far = (flags["flag_along_share_by_distance"][band] for band in ("0-5 m", "beyond 10 m"))
across = flags["flag_across_share_hallway"]
glue_numbers(flag_near_pct=100 * near, flag_far_pct=100 * far, flag_across_pct=100 * across)
glue_numbers(**{f"flags_{k}": v for k, v in flags.items() if np.isscalar(v)})

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the improved matcher along the walk — its degeneracy flags, 1-σ along and across the hallway, the weight of points on walls across the hallway against its threshold, and the estimated speed.", "name": "fig-08-flags"}}
ch.plot_flags(run, main["improved"], door_time)
plt.show()

# %%
ch.flags_table(flags)

# %% [markdown]
# From the top of {numref}`fig-08-flags`: the flag along the hallway comes on near the door and, a
# few metres further down, stays on (on {glue:text}`ch08_flag_near_pct:.0f` % of the steps in the
# first 5 m, {glue:text}`ch08_flag_far_pct:.0f` % beyond 10 m); the flag across is on for
# {glue:text}`ch08_flag_across_pct:.0f` % of the hallway's steps. The uncertainty along the hallway
# (red, second panel) grows while the door recedes — the matcher knows its along-hallway number is
# getting worse — and becomes infinite with the flag; across the hallway its median is
# {glue:text}`ch08_flags_sigma_across_median_mm:.1f` mm. The third panel is the reason: the weight
# of points on walls *across* the x axis, which falls below the matcher's threshold. In the last
# panel, while the flag is on, the estimated speed is constant (σ
# {glue:text}`ch08_flags_held_speed_spread_mps:.2f` m/s): each flagged match keeps the prior along
# the hallway, the prior is the odometry's constant-velocity prediction, and so the velocity of the
# last steps measured before the flag is carried on. Those steps were measured on the last, weakest
# evidence (their σ is the largest of the walk), so the carried speed,
# {glue:text}`ch08_flags_held_speed_median_mps:.2f` m/s against the true 1 m/s, is off, and the
# error grows with it for as long as the hallway lasts (to
# {glue:text}`ch08_flags_final_position_m:.1f` m at the end). The
# {glue:text}`ch08_flags_unusable:.0f` matches listed as unusable got the prediction as well; their
# reasons are in the results. Had the cart slowed down in the hallway the estimate would not have
# noticed either: the flag and the infinite σ are what a filter fusing another sensor (a wheel
# odometer, an INS) needs in order to take the along-track position from it instead.
#
# ## Errors along the run

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: position and heading errors along the walk of the thesis-exact matcher (filters 10 and 15) and the improved one; the hallway shaded.", "name": "fig-08-errors"}}
ch.plot_errors(run, main, door_time)
plt.show()

# %% [markdown]
# The thesis-exact position errors grow at about the walking speed once the estimates stall, and
# their heading error sits at 180° for part of the hallway; the improved matcher's heading error
# at the end of the walk is {glue:text}`ch08_flags_final_heading_deg:.2f`°, and its position
# error grows only with the difference between the carried speed and the true one.
#
# ## Filter settings compared (Fig 4.26)
#
# Fig 4.26 processes one hallway walk at four filter settings. We walk the same path with fresh
# noise several times, run the thesis-exact matcher at filters 5, 10, 15 and 20 on each, and the
# improved matcher beside them; the paths are drawn in the room's frame. The walks, here and in
# the next section, are independent: they run side by side in `WORKERS` worker processes, while
# this one finishes walk 0 (the walk above, whose runs at filters 10 and 15 and with the improved
# matcher it reuses).

# %%
jobs = [ch.WalkJob(SEED, trial, END_Y, tuple(FILTERS)) for trial in range(1, TRIALS)]
pending = start_jobs(ch.walk_trial, jobs, workers=WORKERS)
walk0 = ch.walk_summary(run, ch.filter_estimates(run, FILTERS, reuse=main))
results["filters"], filter_table, paths = ch.filter_summary([walk0, *pending.results()], FILTERS)
f = results["filters"]
ranking = f["ranking_by_jump_share_hallway"]
farthest = max(FILTERS, key=lambda s: f[f"thesis_f{s}"]["max_backward_m"]["mean"])
glue_numbers(
    ranking_jumps=", ".join(map(str, ranking)),
    ranking_rms=", ".join(map(str, f["ranking_by_rms_position_m"])),
    worst_filter=ranking[-1],
    farthest_filter=farthest,
    held_speeds=", ".join(f"{v:.2f}" for v in f["improved_held_speed_mps"]),
    final_headings=", ".join(f"{v:.2f}" for v in f["improved_final_heading_deg"]),
)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.26: estimated paths down the hallway at filter settings 5, 10, 15 and 20 (thesis-exact) and with the improved matcher, one line per walk, against the true walk.", "name": "fig-08-filter-paths"}}
ch.plot_filter_paths(walk, paths, END_Y)
plt.show()

# %%
filter_table

# %% [markdown]
# At every filter setting the thesis-exact estimates stall a few metres down the hallway and wander;
# the estimated paths of {numref}`fig-08-filter-paths` (red) bunch up near the door, and some run
# back up the hallway or out of it. What the filter changes is how often the along-hallway estimate
# jumps and how far it goes back: ranked by the share of jumps, from fewest to most, the settings
# are {glue:text}`ch08_ranking_jumps`; by RMS position error {glue:text}`ch08_ranking_rms`. Filter
# {glue:text}`ch08_worst_filter:.0f` jumps most often and filter
# {glue:text}`ch08_farthest_filter:.0f` goes back farthest. The thesis found 10 and 15 best and the
# low settings worst. Taking the two settings that jump least as the best, the verdict on the
# thesis's 10 and 15 is "{glue:text}`ch08_filters_status`" (the reproduction table's status), and
# the differences between the settings are to be read against their spread over walks (σ in the
# table; none with a single walk). None of the settings gets far down the hallway. The improved matcher's paths run straight down the hallway and end
# short of or past the truth's end by the error of the speed it carried
# ({glue:text}`ch08_held_speeds` m/s, one per walk; truth 1.0). A path that runs diagonally, through
# a wall, is one that entered the hallway with a heading error of a degree or two picked up in the
# turn at the door (final heading errors {glue:text}`ch08_final_headings`°): the walls fix the
# rotation from scan to scan, not the absolute heading, and with the motion along the hallway
# extrapolated in the wrong direction the path leaves it.
#
# ### The same walk with a steady heading
#
# Does the cart's ±3° waver matter? The same walk with the heading held exactly along the path:

# %%
steady_jobs = [ch.WalkJob(SEED, trial, END_Y, weave_deg=0.0) for trial in range(TRIALS)]
steady = ch.steady_summary(run_jobs(ch.steady_trial, steady_jobs, workers=WORKERS))
results["steady_heading"] = steady.to_dict(orient="index")
glue_numbers(
    steady_jump_share=steady["jump_share_hallway"].max(),
    steady_backward_cm=100 * steady["max_backward_m"].max(),
)
steady.rename(columns=ch.SCORE_COLUMNS).round(3)

# %% [markdown]
# With a steady heading the thesis-exact estimates stall just the same, but cleanly: they hardly
# jump (at most {glue:text}`ch08_steady_jump_share:.3f` of the hallway steps), and they go back by
# at most {glue:text}`ch08_steady_backward_cm:.0f` cm. Down an endless hallway every scan taken at
# the same heading is the same picture — the beams hit the walls at the same places relative to
# the scanner — so the along-hallway correlation's highest point is exactly at zero shift: "no
# motion", every time. A cart that turns by a fraction of a degree between scans puts its beams
# on different places of the walls; the two pictures no longer coincide at any shift, and the
# flat correlation's maximum lands anywhere. A walk pushed by hand has that waver, and so,
# presumably, had the thesis's.
#
# ## A hallway whose ends are in view
#
# The built-in `hallway` scene is 100 m long and 2.5 m wide, closed at both ends, and
# `hallway-walk` goes down its middle from 10 m to 70 m at 1 m/s with a steady heading (the
# first 20 s of it in quick mode): the end walls, 10–90 m away, stay within the scanner's range
# throughout, as strips of a few beams.

# %%
results["plain_hallway"] = plain = ch.plain_hallway(np.random.default_rng([SEED, 5]), QUICK)
glue_numbers(**{f"plain_{m}_{k}": v for m, s in plain.items() for k, v in s.items()})
ch.plain_table(plain)

# %% [markdown]
# The end walls do not rescue the thesis-exact matcher (filter 15 gets
# {glue:text}`ch08_plain_thesis_f15_progress_m:.1f` m of
# {glue:text}`ch08_plain_thesis_f15_true_progress_m:.1f` m): a handful of points tens of metres away
# make a small bump in the along-hallway histogram that the hundreds of points on the long walls
# bury, and with the steady heading of this walk the estimates stall at zero motion; down the exact
# middle of a hallway the half-turn peak is as tall as the true one, and the heading spends
# {glue:text}`ch08_plain_thesis_f15_flipped_share_hallway:.2f` of the walk turned round. The
# improved matcher does see the end walls: where enough of their points are across the axis it
# measures the motion, where not (on {glue:text}`ch08_plain_improved_flag_along_share_hallway:.2f`
# of the steps) it flags and extrapolates; with a steady walk the extrapolated speed
# ({glue:text}`ch08_plain_improved_held_speed_median_mps:.2f` m/s) is close, and the error after
# {glue:text}`ch08_plain_improved_true_progress_m:.0f` m is
# {glue:text}`ch08_plain_improved_final_position_m:.2f` m.
#
# ## Thesis vs ours

# %%
ch.comparison_table(results, TRIALS, FILTERS)

# %% tags=["remove-input"]
results["reproduction"] = ch.reproduction_rows(results, walk.path_length, TRIALS, FILTERS)
results["runtime_s"] = time.perf_counter() - started
write_results(RESULTS_DIR, "08_hallway_degeneracy", results)
glue_numbers(filters_status=results["reproduction"][4]["status"])  # best filters (Fig 4.26)

# %% [markdown]
# ## Recap
#
# * In a hallway the angle correlation is sharp, the translation across it is sharp, and the
#   translation along it is flat: Fig 4.23–4.25 reproduce as the thesis describes them. The
#   angle correlation has a second, nearly equal spike half a turn away.
# * Past the door the thesis-exact estimates stall. With a wavering heading the flat
#   correlation's maximum jumps by tens of centimetres to metres, either way, and a heading turned
#   round by the twin spike adds steps backwards: the backwards movement of Fig 4.26, reproduced
#   at every filter setting; filter {glue:text}`ch08_worst_filter:.0f` jumps most (the thesis
#   found the low settings worst).
# * The improved matcher flags the along-hallway axis as degenerate (and only that axis), reports
#   an infinite σ along it and keeps its rotation search near the prediction (no half turns). The
#   odometry then extrapolates the last velocity: right for a steady walk from a good start, off
#   when the last measured steps were already weak, blind to a change of speed. The flag is what
#   lets another sensor take over along the hallway.
