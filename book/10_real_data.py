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
# # Real data: the Intel and ACES logs
#
# Thesis section 4.2 takes the LD-OEM 1000 off the simulator: hundreds of real scans saved in
# MATLAB show dropped frames (Fig 4.14, 9–9.5 scans per second instead of 10), and a cart run
# through the ANT Center, tracked by a Trimble S6 total station, ends "about 40 cm" off "after 1
# minute" with the best settings, 10 Hz and filter 15 (Fig 4.19–4.22). We have neither the
# scanner, the room nor the total station. This chapter runs the package's laser odometry on two
# public logs instead, scored by a published metric, and reads their time stamps the way the
# thesis read its own.
#
# What stands in for what:
#
# * **The cart run in the ANT Center** is the Intel Research Lab log (Seattle, D. Hähnel;
#   {glue:text}`ch10_intel_scans` scans over {glue:text}`ch10_intel_minutes:.0f` min) and the
#   ACES building log (Austin, P. Beeson; {glue:text}`ch10_aces_scans` scans over
#   {glue:text}`ch10_aces_minutes:.0f` min). Both are SICK LMS scanners: 180° at 1°, 180 beams,
#   against the LD-OEM's 360° at 0.5°.
# * **The Trimble S6** is the set of reference relations of Kümmerle et al. (2009), "On
#   measuring the accuracy of SLAM algorithms": true relative motions between pairs of scan time
#   stamps. The metric takes, for each relation, the estimated motion between the same two scans
#   and reports the mean ± σ of the translational and rotational error of the one against the
#   other (`ladar_core.evaluation.metrics.relation_errors`).
# * **The thesis's estimator** is run as pure laser odometry: each matcher of the package over
#   the scans in file order, the log's wheel odometry never an input
#   (`ladar_core.navigation.odometry`). The wheel odometry is scored with the same metric for
#   reference.
#
# The logs are not part of the repository; `ladar_core.io.datasets` finds them (or downloads
# them) and checks their SHA-256. The plumbing of this chapter (the runs, the tables, the
# figures) is in `book/support/real_data.py`; the cells below state each experiment and show
# its result.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
QUICK_SCANS = 1200
MAP_POINTS = 60000
RATES_HZ = (5.0, 1.0)
WORKERS = 2  # odometry runs side by side, one per process
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import numpy as np
from myst_nb import glue

from ladar_core.evaluation.jobs import run_jobs
from ladar_core.evaluation.results import write_results
from ladar_core.plotting import use_book_style
from support import real_data as ch

use_book_style()
rng = np.random.default_rng(SEED)
results = {"seed": SEED, "quick": QUICK}
LOGS, DEFAULT, CONFIGS = ch.LOGS, ch.DEFAULT, ch.configs()

# %% [markdown]
# ## The logs and their relations
#
# Both logs are read whole. In quick mode the odometry runs on the first `QUICK_SCANS` scans of
# each log only, and is scored on the relations whose two stamps both fall among those scans
# (matched to the microsecond, as the metric matches them); the time stamps and the relations'
# spans are always those of the whole files. The matchers run here:
# {glue:text}`ch10_matchers`.

# %%
data = ch.read_logs(QUICK, QUICK_SCANS)
results["logs"] = ch.log_records(data)
ch.overview_table(data)

# %% tags=["remove-cell"]
glue("ch10_matchers", ", ".join(CONFIGS), display=False)
for name, rec in results["logs"].items():
    glue(f"ch10_{name}_scans", rec["scans"], display=False)
    glue(f"ch10_{name}_minutes", rec["duration_s"] / 60, display=False)

# %% [markdown]
# ## Time stamps and dropped scans (Fig 4.14)
#
# The thesis found its 10 Hz scanner delivering 9–9.5 scans per second: some frames started
# 200 ms after the one before instead of 100 ms.
# `ladar_core.evaluation.timestamps.analyse_timestamps` measures the same on any log: the
# typical (median) interval between forward-going stamps gives the nominal rate, a gap of k
# typical intervals counts k − 1 dropped scans, and the effective rate is the number of scans
# over the time they span.

# %%
reports, results["timestamps"] = ch.timestamp_summaries(data)
ch.stamp_table(results["timestamps"])

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.14: the scan time stamps of the Intel and ACES logs. Top: intervals between consecutive stamps (log scale); bottom: the first 200 stamps, steps back marked.", "name": "fig-10-timestamps"}}
fig = ch.plot_timestamps(data, reports)

# %% [markdown]
# Look at the two histograms of {numref}`fig-10-timestamps`. ACES's intervals take a handful of
# discrete values (its stamps fall on a fixed tick); the median one is the nominal period, and
# the intervals of 1.5 medians or more are the gaps where scans went missing, the counterpart of
# the thesis's 200 ms gaps at a 100 ms period. Its effective rate,
# {glue:text}`ch10_aces_effective_hz:.2f` Hz of {glue:text}`ch10_aces_nominal_hz:.2f` nominal,
# sits below the nominal one for the same reason as the thesis's 9–9.5 Hz. Intel is different:
# {glue:text}`ch10_intel_under_10ms_pct:.0f` % of its intervals are under 10 ms, the rest spread
# over a second, and a few are negative. Its stamps (`ipc_timestamp`) are the times at which
# the logging process received the scans, which came in bursts; the "dropped scans" count of a
# log like that counts waiting, not loss, and only the effective rate
# ({glue:text}`ch10_intel_effective_hz:.2f` Hz) means what it says.
#
# ### Intel's backward time stamps: flagged, not an error
#
# The issue that asked for this chapter wanted a log whose time stamps go backwards to be
# refused (exit status 2) or to have the offending scans skipped and counted. Intel's stamps do
# go backwards, and its file order is nevertheless the true one: the wheel odometry logged with
# each scan runs smoothly in file order and zig-zags when the scans are sorted by stamp;
# dropping the scans would throw away good data. So the package departs from that goal on
# purpose and documents it (`ladar_core.scan.ScanSequence`): scans stay in file order, each
# keeps its own stamp, `ScanSequence.time_reversals` lists the steps back, `ladar odometry`
# says how many there are, and choosing scans by rate never counts a step back as time passing.

# %%
results["intel_reversals"] = ch.intel_reversals(data)
results["intel_reversals"]

# %% tags=["remove-cell"]
for name, s in results["timestamps"].items():
    glue(f"ch10_{name}_effective_hz", s["effective_rate_hz"], display=False)
    glue(f"ch10_{name}_nominal_hz", s["nominal_rate_hz"], display=False)
    glue(f"ch10_{name}_under_10ms_pct", 100 * s["share_under_10ms"], display=False)
for key, value in results["intel_reversals"].items():
    glue(f"ch10_rev_{key}", value, display=False)
glue(
    "ch10_largest_step_back_s", results["timestamps"]["intel"]["largest_step_back_s"], display=False
)

# %% [markdown]
# Intel has {glue:text}`ch10_rev_reversals` scans stamped earlier than the scan before them, by
# up to {glue:text}`ch10_largest_step_back_s:.2f` s. The wheel odometry's path is
# {glue:text}`ch10_rev_odometry_path_file_order_m:.0f` m in file order and
# {glue:text}`ch10_rev_odometry_path_stamp_order_m:.0f` m in stamp order: the sorted order jumps
# back and forth. {glue:text}`ch10_rev_relations_touching_reversed_scans` reference relations
# use such a scan and {glue:text}`ch10_rev_relations_backwards` run from a later stamp to an
# earlier one; all are kept.
#
# ## Pure laser odometry with every matcher
#
# Each matcher runs over the scans in file order (all of them, or the quick-mode prefix); the
# poses start at the identity. The thesis-exact matcher matches every scan against the one
# before with filter 15, the thesis's best setting on real data; the improved histogram matcher
# (the default of `ladar odometry`) and the others use the package's odometry defaults: a
# constant-velocity prior, keyframes held while they still match.
#
# The runs are independent and give the same numbers in whichever process they run (Open3D's
# ICP differs in its last digits from one run to the next, in any process: it sums over
# threads). They run two at a time, one in each of `WORKERS` worker processes, the longest log
# first and the runs at other rates of the section "Rates chosen by time stamps" last. Each run
# is timed inside its worker: the seconds and scans per second below are those of one run on
# one core, with another run beside it on the other core.

# %%
jobs = ch.odometry_jobs(data, RATES_HZ)
runs, rate_runs = ch.split_runs(jobs, run_jobs(ch.odometry_job, jobs, workers=WORKERS))
ch.speed_lines(data, runs)

# %% [markdown]
# ## The error tables
#
# Each row below scores one estimate on the relations (all of them, and those spanning at most
# 10 s), as mean ± σ of the translational (m) and rotational (deg) error. Kümmerle's "scan
# matching" row is the published anchor (the data README gives its translational numbers only);
# the wheel-odometry rows score the `x y θ` fields of the logs' own `FLASER` lines with the same
# code, which reproduces the README's numbers for the whole logs (tests/test_metrics.py). The
# scans/s column is each run's own speed on one core, measured in its worker process while
# another run used the other core. In quick mode every row is scored on the prefixes.

# %%
errors, results["relations"] = ch.score_runs(data, runs)
ch.error_table(results["relations"])

# %% [markdown]
# Read the two halves of the table separately. On relations spanning up to 10 s, which measure
# how well each step is matched, compare the laser rows with the wheel odometry's; on all
# relations, which add those joining times minutes apart, compare them with Kümmerle's row. The
# section after next shows why the two halves tell such different stories for pure odometry.
#
# ### Where the short-span error comes from
#
# Two things are counted along each run: matches the odometry declined (the scan then gets the
# predicted pose) and usable matches that a matcher flagged degenerate (one direction of the
# translation not pinned down by the walls, as along a corridor). A third number says whether
# the motions come out too long or too short: the step-length ratio, the least-squares slope of
# the estimated distance between the two scans of each relation up to 10 s against the
# reference distance. A ratio below 1 is what a matcher does along a corridor: where the walls
# say nothing about the motion along it, its prior fills in — the constant-velocity prediction
# for the package's odometry, no motion at all for the thesis-exact matcher — the hallway
# failure mode of the thesis's Fig 4.23–4.26.

# %%
ch.diagnosis_table(results["relations"])

# %% [markdown]
# ## What the full relation metric measures
#
# A relation between two scans minutes apart scores everything the estimate did in between.
# Pure odometry, laser or wheel, has nothing that pulls it back when the robot returns to a
# place it has seen: its error over a relation grows with the path travelled between the two
# stamps. The relations' spans are far from uniform ({numref}`fig-10-spans`).

# %%
results["spans"] = ch.span_records(data)
results["error_by_span"] = ch.error_by_span(errors)
results["error_by_span_bins_s"] = list(ch.BINS)
ch.span_table(results["error_by_span"])

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: left, the spans of the reference relations of both files; right, the translational error of each relation scored in this run against its span, default matcher and wheel odometry.", "name": "fig-10-spans"}}
fig = ch.plot_spans(data, errors)

# %% tags=["remove-cell"]
for name in LOGS:
    spans, by_span = results["spans"][name], results["error_by_span"][name]
    glue(f"ch10_{name}_short_pct", 100 * spans["share_le_10s"], display=False)
    glue(f"ch10_{name}_long_pct", 100 * spans["share_over_300s"], display=False)
    glue(f"ch10_{name}_long_error_pct", 100 * by_span["long_share_of_error"], display=False)

# %% [markdown]
# Look at the left panel first: the relations of each file fall into two groups, a steep rise
# below a few seconds (consecutive stretches of the run) and a second one at hundreds to
# thousands of seconds (the robot back at a place it saw long before: loop closures); little
# lies between. Of Intel's relations {glue:text}`ch10_intel_short_pct:.0f` % span at most 10 s
# and {glue:text}`ch10_intel_long_pct:.0f` % more than 5 minutes; of ACES's
# {glue:text}`ch10_aces_short_pct:.0f` % and {glue:text}`ch10_aces_long_pct:.0f` %. In the right
# panel each point is one relation scored in this run; compare the height of the clouds left and
# right of the dashed line (errors under 0.1 mm are drawn at 0.1 mm, spans under 1 ms at 1 ms),
# and read the mean per span class in the table. Where the long relations are scored, they
# dominate the mean: here the relations over 10 s carry
# {glue:text}`ch10_intel_long_error_pct:.1f` % (Intel) and
# {glue:text}`ch10_aces_long_error_pct:.1f` % (ACES) of the default matcher's summed
# translational error. The full relation metric of a pure odometry is mostly its drift over the
# longest loops. A method that reaches Kümmerle's "scan matching" row on all relations must keep
# its drift over those loops to decimetres; the data README does not say how that matcher was
# run (the paper's point was to compare SLAM systems, which close loops), and for an odometry
# without loop closure the comparison with that row is the hard one by construction. The
# relations up to 10 s are the fair test of the matching itself; the section "Closing the loops"
# below makes the comparison on all relations with the loops closed.
#
# ## How exact are the relations themselves?
#
# A reference has errors of its own; Kümmerle's relations were derived from a SLAM solution and
# checked by hand, and the paper gives no figure for their precision. Checks from the files:
#
# * **Triangles.** Where the relations hold a → b, b → c and a → c, true relations compose
#   exactly: (a → b) ∘ (b → c) = a → c. `ladar_core.evaluation.metrics.relation_closures`
#   scores each such chain against the direct relation, as an estimate would be scored. If the
#   three relations' errors are independent and alike, one relation carries about the mean
#   closure error over √3.
# * **Direction.** For the relations up to 10 s along which the robot moved (more than 5 cm),
#   the error of each estimate is split into its component along the reference motion and
#   across it.

# %%
results["relation_closures"] = ch.closure_records(data)
ch.closure_table(results["relation_closures"])

# %%
split, results["short_by_direction"] = ch.direction_split(data, runs)
ch.direction_table(results["short_by_direction"])

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the error of the relations up to 10 s with motion, split along and across the reference motion, default matcher and wheel odometry.", "name": "fig-10-directions"}}
fig = ch.plot_directions(split)

# %% [markdown]
# A third check explains the floor that {numref}`fig-10-directions` shows. Compare each short
# relation with the logs' own wheel odometry over the same two stamps, in the robot's frame at
# the first one: how many relations carry exactly the wheel odometry's translation (within
# 0.1 mm), how many differ from it by exactly 5 cm (within 0.1 mm), and how many of the
# differences' components, forward and sideways, lie within 1 mm of a whole multiple of 5 cm.

# %%
results["wheel_lattice"] = {
    name: ch.wheel_lattice(data.logs[name], data.relations_all[name]) for name in LOGS
}
ch.lattice_table(results["wheel_lattice"])

# %% tags=["remove-cell"]
for name in LOGS:
    closure, lattice = results["relation_closures"][name], results["wheel_lattice"][name]
    glue(f"ch10_{name}_closure_cm", 100 * closure["translation_mean_m"], display=False)
    glue(f"ch10_{name}_per_relation_cm", 100 * closure["per_relation_m"], display=False)
    glue(f"ch10_{name}_closure_min_span_s", closure["min_span_s"], display=False)
    glue(f"ch10_{name}_equal_pct", 100 * lattice["equal_share"], display=False)
    glue(f"ch10_{name}_five_pct", 100 * lattice["five_cm_share"], display=False)
    wheel_made = lattice["equal_share"] + lattice["five_cm_share"]
    glue(f"ch10_{name}_wheel_made_pct", 100 * wheel_made, display=False)

# %% [markdown]
# The triangles all join times minutes apart (loop closures; the shortest span a → c is
# {glue:text}`ch10_intel_closure_min_span_s:.0f` s on Intel and
# {glue:text}`ch10_aces_closure_min_span_s:.0f` s on ACES), so they speak for the long
# relations: there the reference disagrees with itself by
# {glue:text}`ch10_intel_closure_cm:.1f` cm on Intel and {glue:text}`ch10_aces_closure_cm:.1f` cm
# on ACES, an implied {glue:text}`ch10_intel_per_relation_cm:.1f` cm and
# {glue:text}`ch10_aces_per_relation_cm:.1f` cm per relation. The short relations form no
# triangles, but the other two checks show where ACES's floor comes from.
# {glue:text}`ch10_aces_wheel_made_pct:.0f` % of its short relations are the log's wheel
# odometry, either unchanged ({glue:text}`ch10_aces_equal_pct:.0f` %) or moved by one 5 cm step
# ({glue:text}`ch10_aces_five_pct:.0f` %), that step mostly forward or backward: the reference
# behind them looks like the odometry corrected on a 5 cm grid (as a grid-search scan matcher
# would), not a free estimate. On such relations the wheel odometry scores zero or exactly 5 cm,
# and any other estimate, however good, differs from the reference by its rounding, along the
# direction of travel, which is what the direction split and the span table show for the laser
# (its error hardly grows from 0–1 s to 1–2 s and 2–5 s). Intel's short relations carry the
# wheel odometry's translation unchanged in {glue:text}`ch10_intel_equal_pct:.0f` % of the cases
# and differ from it by exactly 5 cm in {glue:text}`ch10_intel_five_pct:.0f` %. The 2 cm goal on
# ACES therefore asks for less than the reference's own resolution, and "beating the wheel
# odometry" there means beating relations partly made from it. We leave the goals as they are,
# report ACES's missed, and give this as the reason we found.
#
# ## The maps
#
# Every scan of the default matcher's run is put into the world at its estimated pose (the
# laser pose is the vehicle pose composed with the scanner's mounting, zero in both logs), and
# `MAP_POINTS` of the returns are drawn, chosen at random with the chapter's seeded generator
# ({numref}`fig-10-maps`).

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart (the thesis drew no map of its cart run): the Intel and ACES maps drawn from the default matcher's odometry poses, with its path.", "name": "fig-10-maps"}}
poses = {name: runs[name][DEFAULT]["result"].poses for name in LOGS}
fig, drawn = ch.draw_maps(data, runs, poses, rng, MAP_POINTS, "map from the default matcher")
results["maps"] = ch.map_records(drawn)

# %% [markdown]
# Look at the walls: where they are drawn once, sharp, the odometry held; where they are drawn
# twice, slightly turned or shifted, the robot came back after drift had set in — the long
# relations of the previous section, seen in the map. Laser odometry gives locally sharp maps;
# closing the loops (the section "Closing the loops" below) makes them globally consistent.
#
# ## The trajectories
#
# Every matcher's path and the wheel odometry's, all from the identity, are drawn in
# {numref}`fig-10-paths`.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Stand-in for thesis Fig 4.19–4.22 (the cart run's estimated path): every matcher's path and the wheel odometry's on the Intel and ACES logs.", "name": "fig-10-paths"}}
fig = ch.plot_trajectories(data, runs)

# %% [markdown]
# All paths start at the identity. Look at where they part: a heading error bends a path for
# good (compare the rotational columns of the error table), a run of failed or degenerate
# matches shifts it at one place, and a step-length ratio below 1 shrinks it.
#
# ## Closing the loops
#
# Why do the laser rows score metres on all relations when each step is right to centimetres?
# The relations are relative motions only, but they can be glued into a trajectory: the default
# matcher's steps form a weak chain, every relation among the scans used is a strong edge, and
# the pose graph of both is solved (`metrics.relation_trajectory`). Against that glued
# reference the heading of each estimate can be followed along the whole run
# ({numref}`fig-10-heading`; the thesis-exact matcher's turns by whole multiples of 90° and the
# wheel odometry's steady turn would hide the others, so only their largest drifts are listed).

# %%
curves, results["glued_reference"] = ch.heading_drift(data, runs)
{name: rec["largest_heading_drift_deg"] for name, rec in results["glued_reference"].items()}

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: each laser matcher's heading minus that of the relations glued into a trajectory, along the run, Intel and ACES.", "name": "fig-10-heading"}}
fig = ch.plot_heading_drift(curves)

# %% tags=["remove-cell"]
for name in LOGS:
    rec = results["glued_reference"][name]
    glue(f"ch10_{name}_glued_cm", 100 * rec["translation_mean_m"], display=False)
    glue(f"ch10_{name}_glued_deg", rec["rotation_mean_deg"], display=False)
    for key, value in rec["largest_heading_drift_deg"].items():
        glue(f"ch10_{name}_{key}_drift_deg", value, display=False)
gap = ch.largest_gap_in_turn(data.logs["aces"])
start, end = round(gap["start_s"] - 5), round(gap["start_s"] + gap["gap_s"] + 2)
glue("ch10_aces_gap_min", gap["start_s"] / 60, display=False)
glue("ch10_aces_gap_s", gap["gap_s"], display=False)
jump = {key: ch.drift_between(curves, "aces", key, start, end) for key in (DEFAULT, "wheel")}
if jump[DEFAULT] is None:
    ends = curves["aces"]["seconds"][-1]
    text = f"is not measured here: this run ends {ends:.0f} s into the log"
    glue("ch10_aces_jump", text, display=False)
    glue("ch10_aces_wheel_jump", "is not measured here either", display=False)
else:
    (a, b), (c, d) = jump[DEFAULT], jump["wheel"]
    glue("ch10_aces_jump", f"goes from {a:.0f}° at {start} s to {b:.0f}° at {end} s", display=False)
    glue("ch10_aces_wheel_jump", f"changes by {abs(d - c):.0f}° there", display=False)

# %% [markdown]
# Read the curves as the error of each estimate's heading at each moment, relative to its
# start. The glued reference itself agrees with the relations to
# {glue:text}`ch10_intel_glued_cm:.1f` cm and {glue:text}`ch10_intel_glued_deg:.2f`° on Intel
# and {glue:text}`ch10_aces_glued_cm:.1f` cm and {glue:text}`ch10_aces_glued_deg:.2f`° on ACES.
# On relations up to 10 s the default matcher's turns are a little too far on average, and of
# the same sign: over thousands of matches that adds up, to
# {glue:text}`ch10_intel_histogram_drift_deg:.0f`° on Intel and
# {glue:text}`ch10_aces_histogram_drift_deg:.0f`° on ACES at the largest. The wheel odometry
# turns steadily too far, by up to {glue:text}`ch10_intel_wheel_drift_deg:.0f`° on Intel; the
# thesis-exact matcher's heading jumps by whole multiples of 90° where a rectangular room's
# symmetric histograms fooled it. A heading error of 30° moves the far side of a 30 m building
# by 15 m, which is what the long relations measure.
#
# Not all of it is slow. On ACES, {glue:text}`ch10_aces_gap_min:.0f` minutes in, the robot turns
# fast and the log drops {glue:text}`ch10_aces_gap_s:.0f` s of scans in mid-turn (the longest
# gap of the file over which the wheel odometry turns by 10° or more). In the full run every
# laser matcher's heading jumps there by tens of degrees within ten seconds: the default
# matcher's drift {glue:text}`ch10_aces_jump`. The matchers turn too little at each of those
# steps. No relation of 10 s or less spans that gap; the long relations and the glue say how
# far the robot really turned. The wheel odometry, logged through the gap, does not lose that
# turn: its drift {glue:text}`ch10_aces_wheel_jump`.
#
# Better matching alone cannot remove an error that grows with every step; recognising a place
# seen before can. `ladar_core.navigation.loops.close_loops` does that for a finished odometry
# run (`ladar odometry --loops`). It takes a node every 0.3 m or 10° of the run, and gives each
# node a descriptor that does not depend on the pose: the histogram of its ranges. For each node
# it takes the five older nodes with the nearest descriptors among those at least 5 m of path
# back and within 2 m + 25 % of that path in the odometry. It matches each with the histogram
# matcher over the whole circle of rotation and ±4 m of translation (a window of 8 m, twice the
# odometry's), so that the drift does not matter within those bounds. Scans of a spinning
# scanner are first compensated for the motion during their sweep, as the odometry compensates
# them. A match is a loop hypothesis when it is usable, not degenerate, has an inlier share of
# at least 70 %, and its turn differs from the odometry's by no more than 10° + 0.3° per metre
# of path. It is kept when a hypothesis between nearby nodes agrees with it through the
# odometry. Odometry steps and kept loops then form a pose graph. A step keeps a tenth of its
# weight along an axis where one of its matches was flagged degenerate (along a corridor), and
# on every axis where a match was unusable, so that the loops move the odometry most where it
# was least sure. Loops are robust edges (dynamic covariance scaling) and the graph is solved
# five times with a falling robust scale, so that loops the rest of the graph does not support
# lose their weight. Then the search runs a second time, around the corrected poses and with
# bounds that grow five times slower, on node pairs not tried before, and the graph is solved
# again with the old and new hypotheses. None of this uses the reference.
#
# The experiment: close the loops of every matcher's run with the default settings, and of the
# default matcher's run with each setting of `ch.SENSITIVITY` changed in turn, forked two at a
# time as above.

# %%
loop_items = ch.loop_jobs(data, runs)
loop_runs = run_jobs(ch.loop_job, loop_items, workers=WORKERS)
results["loops"], results["loop_sensitivity"], closed = ch.score_loops(
    data, runs, loop_items, loop_runs
)
ch.loop_table(results["relations"], results["loops"])

# %% tags=["remove-cell"]
below = ch.below_kummerle(results["loops"])
for name in LOGS:
    glue(f"ch10_{name}_below_kummerle", ", ".join(below[name]) or "none", display=False)
    for key in (DEFAULT, "wheel"):
        glue(
            f"ch10_{name}_{key}_short_m",
            results["relations"][name][key]["short"]["translation_mean_m"],
            display=False,
        )
    glue(
        f"ch10_{name}_loops_short_m",
        results["loops"][name][DEFAULT]["short"]["translation_mean_m"],
        display=False,
    )
glue("ch10_intel_path_m", results["intel_reversals"]["odometry_path_file_order_m"], display=False)

# %% [markdown]
# Compare the two numbers in each cell. Below Kümmerle's scan-matching row with their loops
# closed, in this run: on Intel {glue:text}`ch10_intel_below_kummerle`, on ACES
# {glue:text}`ch10_aces_below_kummerle`. In the full run closing the loops takes every laser
# odometry on Intel from metres on all relations to decimetres or centimetres. On ACES the
# improved histogram matcher's run gets there as well; ICP's does in some runs and not in
# others. Open3D's ICP differs a little from one run to the next, and whether the loop search
# finds ACES's largest loop after that run's drift differs with it: in the runs made while
# writing this chapter ICP's error on all relations ranged from about a decimetre to about 2 m
# (when that loop is missed). ACES's long corridors look alike for tens of metres, and its
# largest loop closes only after hundreds of metres of path; by then the odometry puts the two
# ends tens of metres apart and turned by tens of degrees: within the default bounds, but with
# most of the building's nodes inside them too. The line-feature run's hypotheses mostly fail
# the consistency check, and the thesis-exact run's 90° jumps leave almost none that agrees
# with its odometry.
#
# The short-span errors stay near the odometry's, within about a millimetre for the improved
# histogram matcher, while most of the others rise a little. Each loop holds its node with a
# match error of a centimetre or two, and hundreds of loops jitter neighbouring nodes against
# each other. On Intel the default matcher's short-span error goes from
# {glue:text}`ch10_intel_histogram_short_m:.4f` m to {glue:text}`ch10_intel_loops_short_m:.4f` m
# with the loops closed, on ACES from {glue:text}`ch10_aces_histogram_short_m:.4f` m to
# {glue:text}`ch10_aces_loops_short_m:.4f` m; the goals table below lists both estimates against
# the 2 cm goal. The seconds are those of the loop closure alone (both rounds), in a worker
# beside another.
#
# How much do these numbers depend on the settings? Each row below changes one of them, the
# rest at their defaults, on the default matcher's runs:

# %%
ch.sensitivity_table(results["loop_sensitivity"])

# %% [markdown]
# Most settings move the full metric by a few centimetres, and several do better than the
# defaults on one log or both (more candidates, for one): the defaults were not tuned to these
# two logs, and they are not the best for them. Two bounds matter more, and for a reason: the
# search radius and the turn bound must grow at least as fast as the odometry's own drift, or
# the loops that would correct it are never tried. Intel's whole path is
# {glue:text}`ch10_intel_path_m:.0f` m (its wheel odometry's length), and over it the odometry's
# heading drifts by tens of degrees in the full run (up to
# {glue:text}`ch10_intel_histogram_drift_deg:.0f`° for the default matcher in this run): a turn
# growth of 0.15° per metre is below a drift like that, and in the full run both logs then keep
# metres of error. A radius growth of
# 0.1 leaves ACES's largest loop out of reach. A log whose odometry drifts faster needs wider
# bounds. Wider bounds have a price, because the five candidates are the nearest descriptors
# among all the nodes inside the bounds, and a range histogram is a weak signature once there
# are hundreds of them. In a test while writing this chapter (not rerun here), widening both
# growths (to 0.5 and 0.6° per metre) took an ICP run that had missed ACES's largest loop from
# metres to decimetres on all relations, and the default matcher's run from centimetres to more
# than half a metre. That is why the defaults stay where they are. The second round, whose
# bounds grow five times slower, finds what the first one missed once the graph has taken most
# of the drift out.
#
# The maps from the loop-closed poses of the default matcher, drawn as before, are in
# {numref}`fig-10-maps-closed`.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the Intel and ACES maps drawn from the default matcher's poses after loop closure, with the corrected path.", "name": "fig-10-maps-closed"}}
fig, _ = ch.draw_maps(data, runs, closed, rng, MAP_POINTS, "map after loop closure")

# %% [markdown]
# The walls that were drawn twice in the maps above are drawn once. Where a long stretch of
# corridor passes with no loop found along it, the map can still bend (look at the corridors
# along the edge of the ACES map): the graph spreads the correction over the odometry steps
# between two loops as evenly as their uncertainties say, not where the error was made. The
# glued reference agrees with the relations to about a centimetre; the loop-closed estimates
# miss them by more on average, and by metres on the few relations that end in such a stretch
# (the standard deviations of the table).
#
# ## Throughput
#
# The goal: the whole Intel log processed at 500 scans per second or more, with the default
# matcher, in one process (wall-clock time of `run_odometry`, reading excluded). The run above
# was timed in its worker process, on one core, while another run used the other core. The
# machine that builds the book may be busy with other work, which stretches the wall-clock time
# and not the processor time the process itself used; both are given. The thesis's MATLAB did
# "not quite" reach the scanner's 10 Hz with its 0.1° and 1 cm bins.

# %%
results["throughput"] = ch.throughput(results["relations"], QUICK)
results["throughput"]

# %% tags=["remove-cell"]
tp = results["throughput"]
glue("ch10_tp_scans", tp["scans"], display=False)
glue("ch10_tp_scans_per_s", tp["scans_per_s"], display=False)
glue("ch10_tp_times_10hz", tp["scans_per_s"] / 10, display=False)
glue("ch10_tp_scans_per_cpu_s", tp["scans_per_cpu_s"], display=False)
glue("ch10_tp_which", "the whole" if tp["whole_log"] else "a prefix of the", display=False)

# %% [markdown]
# The default matcher did {glue:text}`ch10_tp_which` Intel log ({glue:text}`ch10_tp_scans`
# scans) at {glue:text}`ch10_tp_scans_per_s:.0f` scans per second of wall-clock time,
# {glue:text}`ch10_tp_times_10hz:.0f` times the thesis's target rate of 10 Hz, and
# {glue:text}`ch10_tp_scans_per_cpu_s:.0f` scans per processor-second.
#
# ## Rates chosen by time stamps
#
# The thesis compared 10, 5 and 1 Hz updates by picking scans by their time tags, taking the
# next available scan where one was missing (section 4.2.1). `run_odometry` does that with
# `OdometryConfig(rate=...)`: a scan is used once 1/rate seconds (less a tenth of the typical
# interval) have passed since the last one, and a step back in time never counts. Intel, whose
# stamps come in bursts, is the stress case. The estimate of the default matcher is scored
# twice: on the relations between two used scans only, and on all relations with every scan's
# pose interpolated between the used ones (what `ladar odometry --rate` writes). The runs at the
# lower rates (`RATES_HZ`) ran on the worker processes with the others, above.

# %%
results["rates"] = ch.rate_records(data, rate_runs)
ch.rate_table(results["rates"])

# %% tags=["remove-cell"]
used = {k: v["used_relations"]["translation_mean_m"] for k, v in results["rates"].items()}
best = min(used, key=used.get)
glue("ch10_best_rate", "every scan" if best == "all" else f"{best} Hz", display=False)
glue("ch10_best_rate_cm", 100 * used[best], display=False)

# %% [markdown]
# Fewer scans means longer steps to match and fewer relations whose both scans are used; the
# interpolated poses pay for the robot's turns between used scans. The thesis found 10 Hz best
# on its cart run (and 1 or 5 Hz better in some simulated flights, the thesis's Fig 4.3):
# compare the rows on the relations between used scans. Here {glue:text}`ch10_best_rate` scored
# best on them ({glue:text}`ch10_best_rate_cm:.1f` cm on average), and the reproduction table of
# the front page records that against the thesis's "10 Hz best".
#
# ## Against the thesis: "about 40 cm after 1 minute"
#
# The thesis's one number on real data is the position error of its best setting after a
# minute of cart run against the total station. The closest quantity the relations give is the
# translational error of relations spanning half a minute to five minutes.

# %%
results["one_minute_analogue"] = ch.one_minute_analogue(results["error_by_span"])
ch.differences_table(results)

# %% [markdown]
# ## The goals
#
# The issue that asked for this chapter set goals for the estimates (every matcher's odometry,
# with and without loops): on all relations, below Kümmerle's scan-matching row; on relations
# up to 10 s, 2 cm and 0.5° and below the wheel odometry; and the throughput above. In quick
# mode every number is from the prefixes, and the goals on all relations and on the whole log
# are decided by the full run only.

# %%
results["goals"], goal_table = ch.goals(results, QUICK)
goal_table

# %% tags=["remove-cell"]
results["reproduction"] = ch.reproduction(results)
_ = write_results(RESULTS_DIR, "10_real_data", results)  # no path in the output

# %% [markdown]
# ## Recap
#
# * The logs' time stamps tell two stories: ACES drops scans the way the thesis's scanner did
#   (gaps of several periods, an effective rate below the nominal one); Intel's stamps are
#   receive times in bursts, some stepping back by up to
#   {glue:text}`ch10_largest_step_back_s:.1f` s, while the file order is the true one. The
#   package keeps file order and flags the reversals instead of refusing the log.
# * Pure laser odometry is scored with Kümmerle's relation metric. On relations spanning up to
#   10 s it measures how well each step is matched, and the laser matchers are compared with the
#   log's own wheel odometry there; on all relations it is dominated by the long loop-closing
#   relations, whose error for any odometry is its accumulated drift.
# * The reference is not exact either: its triangles of loop-closing relations fail to close by
#   {glue:text}`ch10_intel_closure_cm:.0f` cm (Intel) and {glue:text}`ch10_aces_closure_cm:.0f` cm
#   (ACES), and {glue:text}`ch10_aces_wheel_made_pct:.0f` % of ACES's short relations are the
#   wheel odometry unchanged or moved by exactly 5 cm. Against a reference on a 5 cm grid the
#   laser's error stays flat with the span and lies along the direction of travel; the 2 cm goal
#   on ACES asks for less than that grid.
# * The maps drawn from the estimated poses are sharp locally and doubled where the robot came
#   back after drift had set in; the trajectories of the matchers and the wheel odometry part
#   where one of them drifts or fails.
# * Glued into a trajectory, the relations show where the full-metric error comes from: the
#   heading of every odometry drifts by tens of degrees over the run. Closing the loops
#   (`ladar_core.navigation.loops`: places found again by their range histograms, matched over
#   the whole circle, checked against each other, a robust pose graph, a second round) takes the
#   default matcher's full relation error from metres to centimetres on both logs in the full
#   run, below Kümmerle's scan-matching row, and keeps its short-span error within about a
#   millimetre of the odometry's. Two of its bounds must outgrow the odometry's drift; the
#   settings table shows what happens when they do not.
# * Rates chosen by time stamps work on bursty, reversing stamps; fewer scans mean longer steps.
# * The thesis's "about 40 cm after 1 minute" has no exact counterpart here; the relations of
#   half a minute to five minutes are the nearest, measured on different scanners, buildings and
#   references, and the goals table above says which of the goals the current code
#   meets.
