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
# # Beyond the thesis: every matcher, and what each improvement is worth
#
# The thesis built one estimator and tuned its one knob, the moving-average filter. The package
# holds several: the thesis's histogram correlation exactly as written, the improved histogram
# matcher that `ladar odometry` uses by default, Open3D's ICP in its point-to-plane and
# point-to-point forms, and a matcher on extracted lines. This chapter puts all of them in one
# table, on every simulated scene and on both real logs, with three kinds of column:
#
# * **accuracy** — on simulated runs the final error per minute of flight (position drift in
#   cm/min, heading drift in deg/min, mean over Monte Carlo trials); on the real logs the mean
#   relation error of Kümmerle et al. (2009) over the reference relations spanning at most 10 s
#   (metres and degrees);
# * **speed** — the median time one scan costs the odometry, in milliseconds;
# * **failures** — how many matches the odometry had to throw away (unusable: the scan got the
#   predicted pose instead) and how many usable matches were flagged degenerate along an axis.
#
# The second half takes the improved matcher apart: each of its improvements over the thesis is
# switched off in turn, and the drift and relation error say what it was worth.
#
# The matchers run as they are meant to run. The thesis-exact matcher runs with the thesis's
# odometry — every scan against the one before, the search centred on zero motion, no in-scan
# motion compensation (`ladar_core.evaluation.experiments.THESIS_ODOMETRY`) — and its filter at the
# thesis's recommendations: 10 points on the simulated flights (the setting of its Fig 4.3 and
# 4.12), 15 on real scans (its best on the lab runs, Fig 4.19–4.22). Every other matcher runs
# with the package's odometry defaults: a constant-velocity prior (the mean of the last two
# steps), keyframes held while they still match (and, with full-circle scans, stored keyframes
# within 3 m taken up again when they match), and two de-skewing passes where the scans have a
# sweep time.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
SEEDS = 3  # Monte Carlo trials of each simulated flight in the ANT-like room
HALLWAY_SEEDS = 1  # trials of the hallway walk (60 s, 600 scans each)
ABLATION_SEEDS = 2  # trials of each ablation variant on each profile
LOG_SCANS = 2000  # scans of each real log used (a prefix; the whole logs take minutes)
ABLATION_LOG_SCANS = 2000  # scans of the Intel log used by the ablation
TIMING_SECONDS = 10.0  # seconds of simulated scans the speed is measured on
TIMING_SCANS = 400  # scans of each log the speed is measured on
QUICK_DURATION = 15.0  # seconds of each simulated flight in quick mode
QUICK_HALLWAY_DURATION = 30.0  # the hallway's far end stops being seen after about 20 s
QUICK_LOG_SCANS = 500
QUICK_TIMING_SECONDS = 3.0
QUICK_TIMING_SCANS = 100
FAMILY_RUNS = 12  # members of the scene family every matcher runs on (make bench runs 100)
QUICK_FAMILY_RUNS = 3
WORKERS = 2
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import concurrent.futures
import time

import matplotlib.pyplot as plt
from IPython.display import Markdown
from myst_nb import glue

from ladar_core.evaluation.experiments import sweep, sweeps
from ladar_core.evaluation.jobs import run_jobs
from ladar_core.evaluation.results import write_results
from ladar_core.matchers import MATCHERS
from ladar_core.plotting import use_book_style
from ladar_core.vehicle import builtin_profile
from support import beyond_the_thesis as ch
from support import generality as family

use_book_style()
chapter_start = time.perf_counter()
matchers = list(MATCHERS)  # whatever is registered when the chapter runs
results = {"seed": SEED, "quick": QUICK, "matchers": matchers}
seeds, hallway_seeds = (1, 1) if QUICK else (SEEDS, HALLWAY_SEEDS)
ablation_seeds = 1 if QUICK else ABLATION_SEEDS
duration, hallway_duration = (QUICK_DURATION, QUICK_HALLWAY_DURATION) if QUICK else (None, None)
ablation_scenes = ("profile1",) if QUICK else ("profile1", "profile3")
log_scans, ablation_log_scans = (QUICK_LOG_SCANS,) * 2 if QUICK else (LOG_SCANS, ABLATION_LOG_SCANS)
timing_seconds = QUICK_TIMING_SECONDS if QUICK else TIMING_SECONDS
timing_scans = QUICK_TIMING_SCANS if QUICK else TIMING_SCANS
print("matchers:", ", ".join(matchers))

# %% [markdown]
# ## The simulated runs
#
# Three simulated scenes, all with the LD-OEM 1000 (360° at 0.5°, 10 Hz), 2 cm of range noise,
# every scan used (10 Hz), each beam taken from the pose at its own time:
#
# * the quadrotor's **Profile 1** in the ANT-like room (44 s around the room and back);
# * its **Profile 3** (the same flight shifted 3 m, out into the hallway and back), which the
#   thesis found the harder one;
# * the built-in **hallway** scene walked straight down the middle at 1 m/s for a minute
#   (`hallway-walk`): two parallel walls and nothing across them, the degenerate case of the
#   thesis's Fig 4.23–4.26.
#
# The built-in `room100` scene with `room100-point` is left out: that trajectory is one second
# of standing still (ten scans, the pose of Fig 3.2 and 3.3), and a drift per minute
# extrapolated from it would mean nothing.
#
# Every matcher flies both profiles and walks the hallway. The thesis appears to have simulated
# snapshot scans, every beam from one pose (see `Trial.in_scan_motion`), so its matcher flies
# the profiles once more that way, for the comparison with its numbers.

# %%
table_trials, snapshot_trials, hallway_trials = ch.flight_trials(
    matchers, duration=duration, hallway_duration=hallway_duration
)

# %% [markdown]
# ### The ablation variants
#
# The improved histogram matcher differs from the thesis's in five ways inside the matcher
# (`ladar_core/matchers/histogram.py`) and in six in the odometry around it
# (`ladar_core/navigation/odometry.py`). Each variant below switches one of them off with a
# setting that exists; where an improvement has no switch, the table says so rather than the
# library being changed for this chapter. Every variant flies the profiles as the improved
# matcher does in the table, so that the full variant is the table's own trial.

# %%
ablation_trials = ch.ablation_trials(ablation_scenes, duration=duration)
variants, results["ablation_settings"] = ch.ablation_settings()
variants

# %% [markdown]
# Three improvements have no switch of their own, and the variants above go round them:
#
# * a line fit needs at least five points (`features.local_geometry`'s `min_neighbours`, not a
#   matcher setting), so the thesis's direction of the segment between two consecutive points
#   cannot be had; the shortest fit the matcher allows (two neighbours a side) with no
#   linearity gate is as near as it gets;
# * the soft binning (each direction split between its two nearest bins) has no switch; only
#   the smoothing that follows it is switched off;
# * the translation window is capped in the code at a quarter of the 4 m modulo window, and the
#   default (1 m) already sits at the cap: it cannot be widened, only the rotation window can.
#
# Per-axis evidence is switched off with `across_tolerance_deg=0`: a point counts for an axis
# when its wall makes at least this angle with the axis, so 0 lets every point count for both
# (the docstring's reading, "within this angle of perpendicular", would want 90°, which in the
# code makes every axis degenerate).

# %% [markdown]
# ## The real logs
#
# The Intel Research Lab and ACES logs (`radish/intel.clf.bz2`, `radish/aces.clf.bz2`: 180° at
# 1°, 180 beams, SICK LMS) with the reference relations of Kümmerle et al. (2009), as in
# chapter 10. Each matcher runs over the first `LOG_SCANS` scans of each log (in quick mode
# `QUICK_LOG_SCANS`) and is scored on the relations whose two scans both lie in that prefix and
# that span at most 10 s. The ablation's variants run on the Intel prefix the same way. The
# whole logs, scored on every relation, are chapter 10's business.

# %%
data, skipped = ch.load_logs()
for name in skipped:
    print(f"{ch.LOGS[name]}: skipped, not found (set LADAR_DATA)")

# %% [markdown]
# All of it runs on one pool of two worker processes, forked from this one once the logs are
# read and the profiles replayed (the workers inherit both): first the runs on the logs, then
# the simulated trials with common random numbers (trial *i* of every setting sees the same
# noise draws, so that differences between matchers are not blurred by different noise). The
# table's sweep and the hallway's run side by side; the ablation's follows the table's, whose
# trial of the improved matcher it reads back from the cache (`build/cache/experiments`, keyed
# by the settings and the package's sources) as its full variant.

# %%
builtin_profile("profile1")  # replays the four profiles once (5 s); forked workers inherit them
started = time.perf_counter()
with concurrent.futures.ProcessPoolExecutor(WORKERS) as pool:
    pool.submit(int).result()  # the workers are forked now, before the sweeps' threads exist
    jobs = ch.log_jobs(data, matchers, log_scans, ablation_log_scans)
    log_runs = dict(zip(jobs, run_jobs(ch.log_run, jobs.values(), executor=pool), strict=True))
    real_s = time.perf_counter() - started
    common = {"root_seed": SEED, "executor": pool, "common_seeds": True, "progress": False}
    groups = [(table_trials + snapshot_trials, seeds), (hallway_trials, hallway_seeds)]
    runs = sweeps(groups, **common)
    ablation_runs = sweep(ablation_trials, trials_per_setting=ablation_seeds, **common)

# %% [markdown]
# The simulated trials come back as one frame of scans per sweep; the drift of every setting is
# taken from them, and the runs on the logs are sorted into the table's and the ablation's.

# %%
drift = ch.drift_by_label(runs, ablation_runs)
real = {name: {m: log_runs[name, m] for m in matchers} for name in data}
ablation_real = ch.ablation_log_runs(log_runs, real)
results["timings"] = {"real_s": real_s, "pool_s": time.perf_counter() - started}
results["timings"].update(ch.sweep_counts(runs, ablation_runs))
print(
    "{trials} simulated trials ({trials_computed} computed, {trials_cached} from the cache) and "
    "the runs on the real logs: {pool_s:.0f} s on the pool".format(**results["timings"])
)

# %% [markdown]
# ## Speed
#
# Neither the simulated trials (partly from the cache) nor the runs on the logs, two at a time on
# the pool, were timed fairly. The speed is measured here instead, with nothing else of this
# chapter running, on short runs: the first `TIMING_SECONDS` of two simulated runs — the 1 m/s
# loop of the ANT-like room (`ant-loop`: the same room and scanner as the profiles) and the
# hallway walk — and the first `TIMING_SCANS` scans of each log. The first column is the median
# time of one scan in the odometry's first pass (its matching, and the retries of a failed
# match); the second is the whole run's time per scan, which on simulated scans includes the
# default odometry's two de-skewing passes (three matchings per scan in all; CARMEN logs record
# no sweep time, so there is nothing to de-skew and one pass).

# %%
speed = ch.measure_speed(matchers, data, seed=SEED, seconds=timing_seconds, scans=timing_scans)
results["speed"] = speed
ch.speed_frame(speed, matchers)

# %% [markdown]
# ## Every matcher on every scene and log

# %%
records = ch.matcher_records(drift, real, speed, matchers)
results["table"] = records
ch.matcher_table(records, matchers)

# %% [markdown]
# Read the table by blocks. On the simulated flights the accuracy is the final error divided by
# the flight's minutes (mean ± σ over the trials); on the logs it is the mean ± σ error of the
# relations of up to 10 s (each at most a few metres of travel), so the two blocks are not on
# one scale. The unusable count is per trial (simulations) or per log prefix; the degenerate
# share is of all scans; a wrong turn is a trial whose heading error passed 90° at some scan
# (`experiments.heading_failures`: a quarter or half turn picked from a look-alike peak).
#
# Every matcher says which axes it cannot measure: the improved histogram and the line matcher
# from their refinements, ICP from its final correspondences and the thesis-exact matcher from the
# two scans' line normals (`ladar_core.matchers.constraints`); ICP's and the thesis-exact
# matcher's poses stay their own. In the hallway none of them can measure the motion along the
# walls once the far end is out of sight, and all flag the axis (the thesis-exact matcher
# {glue:text}`ch11_hallway_thesis_degenerate:.0f` % of the scans, ICP
# {glue:text}`ch11_hallway_icp_degenerate:.0f` %, the improved histogram
# {glue:text}`ch11_hallway_histogram_degenerate:.0f` %, the line matcher
# {glue:text}`ch11_hallway_lines_degenerate:.0f` %); what they do with it differs. The
# thesis-exact matcher, searching around zero motion, finds the vehicle standing still (it drifts
# {glue:text}`ch11_hallway_thesis_m_per_min:.0f` m/min, near the walking speed of 60 m/min);
# ICP slides along the walls ({glue:text}`ch11_hallway_icp_drift:.0f` cm/min point-to-plane);
# the improved histogram and the line matcher hold the axis at the constant-velocity
# prediction, which keeps them nearer the truth
# ({glue:text}`ch11_hallway_histogram_drift:.0f` and {glue:text}`ch11_hallway_lines_drift:.0f`
# cm/min) without making them right.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: accuracy against the median time per scan of every matcher, on Profile 1 and Profile 3 (drift per minute, 2 cm, 10 Hz) and on the Intel log prefix (relation error over at most 10 s).", "name": "fig-11-accuracy-speed"}}
ch.plot_accuracy_speed(records, matchers)
plt.show()

# %% [markdown]
# Look at the lower left of each panel of {numref}`fig-11-accuracy-speed`: that is where a
# matcher is both fast and accurate. The thesis-exact matcher takes
# {glue:text}`ch11_ant_thesis_ms:.2f` ms a scan on the flights (the improved histogram
# {glue:text}`ch11_ant_histogram_ms:.2f` ms) and is the least accurate: on both flights it
# drifts at least {glue:text}`ch11_thesis_over_three:.0f` times as far as any of the three
# matchers below, and on the Intel log its relation error is
# {glue:text}`ch11_intel_thesis_over_histogram:.1f` times the improved histogram's.
# Point-to-point ICP drifts {glue:text}`ch11_profile1_icp_point_drift:.0f` and
# {glue:text}`ch11_profile3_icp_point_drift:.0f` cm/min on the two flights: it pulls each point to
# a point of the other scan's sampled wall, not to the wall. The improved histogram matcher,
# point-to-plane ICP and the line matcher share the bottom of the flight panels, within a factor
# of {glue:text}`ch11_three_spread:.0f` of one another at {glue:text}`ch11_three_ms_min:.1f` to
# {glue:text}`ch11_three_ms_max:.1f` ms per scan; on the log's 180° scans at 1° the line matcher
# falls back and declines more matches (the table's unusable column).

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: mean position error along Profile 3 (2 cm, 10 Hz) of every matcher, on a log scale.", "name": "fig-11-profile3"}}
ch.plot_profile3(runs, matchers)
plt.show()

# %% [markdown]
# Look at how early each curve of {numref}`fig-11-profile3` leaves the bottom of the plot. The
# thesis-exact matcher's error grows from the first seconds, in steps where single matches go
# wrong, and by metres once a trial has picked a wrong turn; point-to-point ICP grows steadily;
# the other three stay at centimetres. On the full flight (not in quick mode, which flies its
# first 15 s) the improved histogram matcher's error rises where the flight turns into the
# hallway, about 18 s in, and its keyframe revisits take that back on the way home through the
# room.

# %% [markdown]
# ## The ablation: each improvement switched off in turn
#
# Each variant runs on Profile 1 and Profile 3 (2 cm, 10 Hz; in quick mode on Profile 1 only)
# and on the Intel prefix, scored as above; the ratios are to the full improved matcher on the
# same runs (same noise draws, same scans). A ratio above 1 is what the improvement was worth;
# about 1, it did nothing on these runs; below 1, the run was better without it.

# %%
ablation = ch.ablation_results(drift, ablation_real, ablation_scenes)
results["ablation"] = ablation
ch.ablation_frame(ablation)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the error of the improved matcher with one improvement switched off, over the full matcher's, per flight (drift) and on the Intel prefix (relation error).", "name": "fig-11-ablation"}}
ch.plot_ablation(ablation)
plt.show()

# %% [markdown]
# Look at the bars of {numref}`fig-11-ablation` that reach far to the right: those improvements
# carry the matcher. Bars at the line are improvements these runs never needed; bars to its left
# mark runs that went better without one. Sorted by their ratios:

# %% tags=["hide-input"]
Markdown(ch.ablation_verdicts(ablation))

# %% [markdown]
# ## On scenes and scanners no default was tuned on
#
# Every scene above is one the package's defaults were developed on. The scene family
# (`ladar_core.sim.scene_family`) is not: each member, drawn from its seed, is a room, a room
# with a corridor off it, a corridor (its end closed, open, or beyond range), or an open area
# with a few walls, with chamfers, curved walls, notches, pillars and boxes; its scanner sees
# 180°, 240°, 270° or 360° at 0.25–1° and 5–40 Hz with 0.5–3 cm of noise; its path runs at up to
# 2 m/s, turns in place at up to 120°/s and wobbles in yaw. Every matcher runs with its default
# odometry, and the drift is the largest position error over the run's minutes. The family's
# first `FAMILY_RUNS` members run here (in quick mode `QUICK_FAMILY_RUNS`); `make bench` runs
# 100 (`bench/generality.py`, `build/generality.json`).
#
# Some members cannot be measured by any matcher: in a featureless corridor whose end is out of
# range, nothing in view tells how far the scanner moved along it. The truth says which
# (`ladar_core.evaluation.observability`: noise-free scans at the true poses, and whether their
# walls fix both axes); a run counts as *constrained* when at least 95 % of its scans do. On the
# others the right answer is the degenerate flag, and what the table's last column checks:
# of the usable matches, per axis not flagged, the share whose error is beyond 3σ of what the
# match reports (a Gaussian leaves 0.3 %).

# %%
family_runs = family.family_runs(QUICK_FAMILY_RUNS if QUICK else FAMILY_RUNS, matchers, WORKERS)
results["family"] = family.for_results(family_runs)
family.family_table(family_runs, matchers)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the first members of the scene family, each scene's walls and its true path.", "name": "fig-11-family"}}
family.plot_family(family_runs)
plt.show()

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: every member's drift per matcher, filled where the scene constrains the motion, open where it does not; the bar is the median, the dotted line 10 cm/min.", "name": "fig-11-family-drift"}}
family.plot_drift(family_runs, matchers)
plt.show()

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the default matcher's worst constrained members, its path and ICP's against the truth.", "name": "fig-11-family-worst"}}
family.plot_worst(family.worst_runs(family_runs))
plt.show()

# %% tags=["remove-input"]
for key, value in family.prose_values(family_runs, matchers).items():
    glue(key, value, display=False)

# %% [markdown]
# Over the {glue:text}`ch11_family_runs` members ({glue:text}`ch11_family_constrained` of them
# constrained) the default matcher drifts {glue:text}`ch11_family_all_histogram_median:.1f`
# cm/min at the median and {glue:text}`ch11_family_all_histogram_p90:.0f` at the 90th
# percentile, point-to-plane ICP {glue:text}`ch11_family_all_icp_median:.1f` and
# {glue:text}`ch11_family_all_icp_p90:.0f`; on the constrained members the default matcher's
# median is {glue:text}`ch11_family_constrained_histogram_median:.1f` cm/min. That is far from
# the 0.1 cm/min of the 360° flights above, and from the goals set for the family (a median of
# 1 cm/min, a 90th percentile of 5): the family's short, fast runs with 180° scanners at 5 Hz
# are harder than anything the defaults were tuned on, and {numref}`fig-11-family-worst` shows
# where it breaks (the worst constrained member, {glue:text}`ch11_family_worst_seed`, a
# {glue:text}`ch11_family_worst_kind` scanned at {glue:text}`ch11_family_worst_rate` Hz).
#
# What holds is the self-check: of its usable, unflagged axes the default matcher has
# {glue:text}`ch11_family_all_histogram_sigma_pct:.1f` % beyond 3σ, ICP
# {glue:text}`ch11_family_all_icp_sigma_pct:.1f` % (the thesis-exact matcher reports no σ):
# near, though not yet within, the 1 % that "usable" should allow. Their covariance counts the
# residuals that share one line fit as one measurement, and adds a share of the motion for what
# the residuals do not see (`ladar_core.matchers.constraints`).

# %% [markdown]
# ## Set against the thesis's own numbers
#
# This chapter goes beyond the thesis, so few of its numbers have a counterpart in the thesis.
# Three do, roughly: the thesis's drift on its four-minute extended run (Fig 4.13), its error
# after a minute of the real cart run (Fig 4.19–4.22), and its speed (section 4.2.2).

# %%
snapshot = {s: drift[f"{s}|thesis-snapshot"] for s in ("profile1", "profile3")}
results["thesis_snapshot"] = snapshot
ch.context_frame(records, snapshot, real, speed)

# %% tags=["remove-input"]
for key, value in ch.prose_values(records, speed, ablation).items():
    glue(key, value, display=False)
results["timings"]["chapter_s"] = time.perf_counter() - chapter_start
write_results(RESULTS_DIR, "11_beyond_the_thesis", results)

# %% [markdown]
# ## Recap
#
# The numbers below are this run's (in quick mode: shorter flights, one trial, short log
# prefixes).
#
# * On the simulated flights (Profile 1 / Profile 3) the improved histogram matcher drifts
#   {glue:text}`ch11_profile1_histogram_drift:.1f` / {glue:text}`ch11_profile3_histogram_drift:.1f`
#   cm/min, point-to-plane ICP {glue:text}`ch11_profile1_icp_drift:.1f` /
#   {glue:text}`ch11_profile3_icp_drift:.1f` and the line matcher
#   {glue:text}`ch11_profile1_lines_drift:.1f` / {glue:text}`ch11_profile3_lines_drift:.1f`; the
#   thesis-exact matcher {glue:text}`ch11_profile1_thesis_drift:.0f` /
#   {glue:text}`ch11_profile3_thesis_drift:.0f`, with {glue:text}`ch11_thesis_wrong_turns` of its
#   {glue:text}`ch11_thesis_trials` trials picking a wrong turn somewhere.
# * On the relations of up to 10 s the most accurate matcher is the
#   {glue:text}`ch11_intel_best` on the Intel log ({glue:text}`ch11_intel_best_cm:.1f` cm,
#   {glue:text}`ch11_intel_best_deg:.2f`°, against {glue:text}`ch11_intel_thesis_cm:.1f` cm for
#   the thesis-exact one) and the {glue:text}`ch11_aces_best` on ACES
#   ({glue:text}`ch11_aces_best_cm:.1f` cm, {glue:text}`ch11_aces_best_deg:.2f`°, against
#   {glue:text}`ch11_aces_thesis_cm:.1f` cm).
# * Every matcher is far below the thesis's 100 ms per scan: from
#   {glue:text}`ch11_fastest_ms:.2f` ms ({glue:text}`ch11_fastest`) to
#   {glue:text}`ch11_slowest_ms:.2f` ms ({glue:text}`ch11_slowest`) per 720-beam scan, and the
#   default odometry's two de-skewing passes make a scan of the improved matcher
#   {glue:text}`ch11_deskew_factor:.1f` times as long.
# * In the hallway the improved histogram matcher flags
#   {glue:text}`ch11_hallway_histogram_degenerate:.0f` % of its matches degenerate and drifts
#   {glue:text}`ch11_hallway_histogram_drift:.0f` cm/min, the line matcher
#   {glue:text}`ch11_hallway_lines_drift:.0f`; the thesis-exact matcher, which sees no motion
#   along the walls, {glue:text}`ch11_hallway_thesis_drift:.0f` and point-to-plane ICP
#   {glue:text}`ch11_hallway_icp_drift:.0f`.
# * Switched off one at a time, the improvements worth most here (geometric mean of the ratios)
#   are {glue:text}`ch11_ablation_top`; those that changed nothing by more than 10 % on any run:
#   {glue:text}`ch11_ablation_idle`. Three have no switch (the five points a line fit needs, the
#   soft binning, the width of the translation window); the variants go as near as the settings
#   allow.
