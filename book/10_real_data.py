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
# * **The cart run in the ANT Center** is the Intel Research Lab log (Seattle, D. Hähnel; 13631
#   scans over 45 min) and the ACES building log (Austin, P. Beeson; 7374 scans over 23 min).
#   Both are SICK LMS scanners: 180° at 1°, 180 beams, against the LD-OEM's 360° at 0.5°.
# * **The Trimble S6** is the set of reference relations of Kümmerle et al. (2009), "On
#   measuring the accuracy of SLAM algorithms": true relative motions between pairs of scan time
#   stamps. The metric takes, for each relation, the estimated motion between the same two scans
#   and reports the mean ± σ of the translational and rotational error of the one against the
#   other (`ladar_core.evaluation.metrics.relation_errors`).
# * **The thesis's estimator** is run as pure laser odometry: each matcher of the package over
#   the scans in file order, the log's wheel odometry never an input
#   (`ladar_core.navigation.odometry`).
#   The wheel odometry is scored with the same metric for reference.
#
# The logs are not part of the repository; `ladar_core.io.datasets` finds them (or downloads them)
# and checks their SHA-256.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
QUICK_SCANS = 1200
MAP_POINTS = 60000
RATES_HZ = (5.0, 1.0)
WORKERS = 2  # odometry runs side by side, one per process
RESULTS_DIR = "../build/full/results"

# %%
import concurrent.futures
import dataclasses
import itertools
import math
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.metrics import (
    relation_closures,
    relation_errors,
    relation_trajectory,
)
from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.evaluation.timestamps import analyse_timestamps
from ladar_core.frames import compose, relative
from ladar_core.io import datasets, read_carmen
from ladar_core.io.relations import Relations, read_relations
from ladar_core.matchers import MATCHERS, make_matcher
from ladar_core.navigation.loops import LoopClosureConfig, close_loops
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.plotting import use_book_style

use_book_style()
rng = np.random.default_rng(SEED)
results = {"seed": SEED, "quick": QUICK}
LOGS = {"intel": "Intel Research Lab", "aces": "ACES building"}
DEFAULT = "histogram"  # what `ladar odometry` uses unless told otherwise
# The thesis-exact matcher runs as the thesis ran it: filter 15, every scan against the one
# before, no motion prediction, no keyframes. The others use the package's odometry defaults.
CONFIGS = {
    "thesis": (
        "thesis-exact, filter 15",
        {"filter_setting": 15},
        OdometryConfig.for_matcher("thesis"),
    ),
    "histogram": ("improved histogram (default)", {}, OdometryConfig.for_matcher("histogram")),
    "icp": ("ICP point-to-plane (Open3D)", {}, OdometryConfig.for_matcher("icp")),
    "lines": ("line features", {}, OdometryConfig.for_matcher("lines")),
}
CONFIGS = {key: value for key, value in CONFIGS.items() if key in MATCHERS}
# Kümmerle et al. (2009), "scan matching" row, translational error (m): mean, sigma.
KUMMERLE_SCAN_MATCHING = {"intel": (0.220, 0.296), "aces": (0.173, 0.614)}
SHORT_SPAN = 10.0  # seconds: the relations that measure local accuracy


def stamp_keys(times):
    """Time stamps as the relation metric matches them: to the microsecond."""
    return np.round(np.asarray(times, dtype=float), 6)


def relations_among(relations, times):
    """The relations whose two stamps are both among ``times``."""
    keys = stamp_keys(times)
    keep = np.isin(stamp_keys(relations.t1), keys) & np.isin(stamp_keys(relations.t2), keys)
    return Relations(relations.t1[keep], relations.t2[keep], relations.motion[keep])


def motions_between(times, poses, relations, keep):
    """The motions ``(dx, dy, dtheta)`` of ``poses`` between the two stamps of each relation
    selected by ``keep``, shape (K, 3), as the relations give theirs; every stamp must be among
    ``times``."""
    keys, first = np.unique(stamp_keys(times), return_index=True)
    a = first[np.searchsorted(keys, stamp_keys(relations.t1[keep]))]
    b = first[np.searchsorted(keys, stamp_keys(relations.t2[keep]))]
    return relative(poses[a], poses[b])


def scores(errors):
    """Full and short-span summaries of a RelationErrors."""
    return {"all": errors.summary(), "short": errors.within(SHORT_SPAN).summary()}


def per_log_table(records, rows, first=None):
    """A table with one column per log of ``records`` ({log: record}) and one row per
    ``(label, format)`` of ``rows`` (``format`` turns a record into the cell); ``first``, an
    optional ``{title: cells}``, goes before the logs' columns."""
    columns = dict(first or {})
    columns.update({LOGS[name]: [cell(rec) for _, cell in rows] for name, rec in records.items()})
    return pd.DataFrame(columns, index=[label for label, _ in rows])


print("matchers run:", ", ".join(CONFIGS))

# %% [markdown]
# ## The logs and their relations
#
# Both logs are read whole. In quick mode the odometry runs on the first `QUICK_SCANS` scans of
# each log only, and is scored on the relations whose two stamps both fall among those scans;
# the time stamps and the relations' spans are always those of the whole files.

# %%
logs, relations_all, relations = {}, {}, {}
for name in LOGS:
    logs[name] = read_carmen(datasets.fetch(f"radish/{name}.clf.bz2"))
    relations_all[name] = read_relations(datasets.fetch(f"radish/{name}.relations"))
n_used = {name: min(len(log), QUICK_SCANS) if QUICK else len(log) for name, log in logs.items()}
for name, log in logs.items():
    relations[name] = relations_among(relations_all[name], log.times[: n_used[name]])
overview = pd.DataFrame(
    {
        LOGS[name]: {
            "scans": len(log),
            "duration (min)": (log.times.max() - log.times[0]) / 60,
            "beams per scan": len(log.scans[0]),
            "no-return range (m)": log.scans[0].max_range,
            "relations in the file": len(relations_all[name]),
            "scans used here": n_used[name],
            "relations scored here": len(relations[name]),
        }
        for name, log in logs.items()
    }
)
results["logs"] = {
    name: {
        "scans": len(log),
        "scans_used": n_used[name],
        "relations_file": len(relations_all[name]),
        "relations_scored": len(relations[name]),
        "duration_s": float(log.times.max() - log.times[0]),
    }
    for name, log in logs.items()
}
overview.round(1)

# %% [markdown]
# ## Time stamps and dropped scans (Fig 4.14)
#
# The thesis found its 10 Hz scanner delivering 9–9.5 scans per second: some frames started
# 200 ms after the one before instead of 100 ms.
# `ladar_core.evaluation.timestamps.analyse_timestamps`
# measures the same on any log: the typical (median) interval between forward-going stamps gives
# the nominal rate, a gap of k typical intervals counts k − 1 dropped scans, and the effective
# rate is the number of scans over the time they span.

# %%
stamps = {name: analyse_timestamps(log.times) for name, log in logs.items()}
fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
for column, (name, report) in enumerate(stamps.items()):
    ax = axes[0, column]
    intervals = report.intervals
    ax.hist(intervals, bins=np.arange(-1.0, 2.0, 0.01), color="tab:blue")
    ax.axvline(report.median_interval, color="tab:red", linestyle="--", label="median interval")
    ax.axvline(
        1 / report.effective_rate, color="tab:green", linestyle=":", label="1 / effective rate"
    )
    ax.set_yscale("log")
    ax.set_xlim(-1.0, 2.0)
    ax.set_xlabel("interval between consecutive scan stamps (s)")
    ax.set_ylabel("intervals per 10 ms bin")
    ax.set_title(
        f"{LOGS[name]}: nominal {report.nominal_rate:.2f} Hz, "
        f"effective {report.effective_rate:.2f} Hz"
    )
    ax.legend(loc="upper right", fontsize=8)
    ax = axes[1, column]
    first = 200
    t = logs[name].times[:first]
    ax.plot(np.arange(first), t - t[0], ".-", markersize=3, linewidth=0.6)
    back = np.flatnonzero(np.diff(t) < 0) + 1
    ax.plot(back, t[back] - t[0], "rv", markersize=6, label="stamp earlier than the one before")
    ax.set_xlabel("scan number")
    ax.set_ylabel("scan time stamp − first (s)")
    ax.set_title(f"{LOGS[name]}: the first {first} stamps (cf. Fig 4.14)")
    ax.legend(loc="upper left", fontsize=8)
fig.tight_layout()
plt.show()
results["timestamps"] = {}
for name, report in stamps.items():
    summary = report.summary()
    intervals = report.intervals
    summary["share_under_10ms"] = float(np.mean((intervals >= 0) & (intervals < 0.01)))
    summary["largest_step_back_s"] = float(-intervals.min()) if report.reversals else 0.0
    results["timestamps"][name] = summary
stamp_table = per_log_table(
    results["timestamps"],
    [
        ("nominal rate (Hz)", lambda s: f"{s['nominal_rate_hz']:.2f}"),
        ("effective rate (Hz)", lambda s: f"{s['effective_rate_hz']:.2f}"),
        ("dropped scans", lambda s: f"{s['dropped_scans']} in {s['gaps']} gaps"),
        ("intervals under 10 ms", lambda s: f"{100 * s['share_under_10ms']:.1f} %"),
        (
            "stamps stepping back",
            lambda s: f"{s['reversals']} (up to {s['largest_step_back_s']:.2f} s)",
        ),
    ],
    first={"thesis (LD-OEM 1000)": ["10", "9–9.5", "gaps of 200 ms", "—", "—"]},
)
stamp_table

# %% [markdown]
# Look at the two histograms. ACES's intervals take a handful of discrete values (its stamps
# fall on a fixed tick); the median one is the nominal period, and the intervals of 1.5 medians
# or more are the gaps where scans went missing, the counterpart of the thesis's 200 ms gaps at a
# 100 ms period. Its effective rate sits below the nominal one for the same reason as the
# thesis's 9–9.5 Hz. Intel is different: a large share of its intervals are a millisecond
# long, the rest spread over a second, and a few are negative. Its stamps (`ipc_timestamp`) are
# the times at which the logging process received the scans, which came in bursts; the "dropped
# scans" count of a log like that counts waiting, not loss, and only the effective rate means
# what it says.
#
# ### Intel's backward time stamps: flagged, not an error
#
# The issue that asked for this chapter wanted a log whose time stamps go backwards to be
# refused (exit status 2) or to have the offending scans skipped and counted. Intel's stamps do
# go backwards, and its file order is nevertheless the true one: the wheel odometry logged with
# each scan runs smoothly in file order and zig-zags when the scans are sorted by stamp;
# dropping the scans would throw away good data. So the package departs from that goal on
# purpose and documents it
# (`ladar_core.scan.ScanSequence`): scans stay in file order, each keeps its own stamp,
# `ScanSequence.time_reversals` lists the steps back, `ladar odometry` says how many there are,
# and choosing scans by rate never counts a step back as time passing.

# %%
intel = logs["intel"]
order = np.argsort(intel.times, kind="stable")


def path_length(poses):
    return float(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum())


reversed_at = intel.scans.time_reversals
touching = np.isin(stamp_keys(relations_all["intel"].t1), stamp_keys(intel.times[reversed_at]))
touching |= np.isin(stamp_keys(relations_all["intel"].t2), stamp_keys(intel.times[reversed_at]))
results["intel_reversals"] = {
    "reversals": int(reversed_at.size),
    "odometry_path_file_order_m": path_length(intel.robot_poses),
    "odometry_path_stamp_order_m": path_length(intel.robot_poses[order]),
    "relations_backwards": int(np.sum(relations_all["intel"].t2 < relations_all["intel"].t1)),
    "relations_touching_reversed_scans": int(touching.sum()),
}
r = results["intel_reversals"]
print(
    f"Intel: {r['reversals']} scans stamped earlier than the scan before them. The wheel "
    f"odometry's path is {r['odometry_path_file_order_m']:.0f} m in file order and "
    f"{r['odometry_path_stamp_order_m']:.0f} m in stamp order (the sorted order jumps back and "
    f"forth). {r['relations_touching_reversed_scans']} reference relations use such a scan, "
    f"{r['relations_backwards']} run from a later stamp to an earlier one; all are kept."
)

# %% [markdown]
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
# threads). They run two at a time, one in each of `WORKERS` worker processes forked from this
# one (so that they share the logs read above), the longest log first, and the runs at other
# rates of the section "Rates chosen by time stamps" last. Each run is timed inside its worker:
# the seconds and scans per second below are those of one run on one core, with another run
# beside it on the other core.


# %%
def timed_run(name: str, key: str, rate: float | None = None) -> dict:
    """One odometry run of ``CONFIGS[key]`` on the scans used of log ``name`` (at ``rate`` Hz if
    given), with the wall-clock and processor seconds of ``run_odometry`` in this process.

    The matches' diagnostics (correlation curves and the like, tens of MB per thousand scans)
    are dropped before the result goes back to the parent process; nothing below reads them.
    """
    _, settings, config = CONFIGS[key]
    if rate is not None:
        config = dataclasses.replace(config, rate=rate)
    matcher = make_matcher(key, **settings)
    started, cpu_started = time.perf_counter(), time.process_time()
    result = run_odometry(logs[name].scans[: n_used[name]], matcher, config)
    seconds = time.perf_counter() - started
    cpu = time.process_time() - cpu_started
    matches = tuple(
        None if m is None else dataclasses.replace(m, diagnostics=None) for m in result.results
    )
    result = dataclasses.replace(result, results=matches)
    return {"result": result, "seconds": seconds, "cpu_seconds": cpu}


jobs = sorted(((name, key, None) for name in LOGS for key in CONFIGS), key=lambda j: -n_used[j[0]])
jobs += [("intel", DEFAULT, rate) for rate in RATES_HZ]  # fewer scans matched: last
pool = concurrent.futures.ProcessPoolExecutor(WORKERS)
futures = {job: pool.submit(timed_run, *job) for job in jobs}
runs = {name: {key: futures[name, key, None].result() for key in CONFIGS} for name in LOGS}
for name in LOGS:
    for key, run in runs[name].items():
        result, seconds, n = run["result"], run["seconds"], n_used[name]
        print(
            f"{LOGS[name]:<19} {key:<10} {n} scans in {seconds:5.1f} s "
            f"({n / seconds:5.0f} scans/s), {result.n_unusable} unusable matches"
        )

# %% [markdown]
# ## The error tables
#
# Each row below scores one estimate on the relations (all of them, and those spanning at most
# 10 s), as mean ± σ of the translational (m) and rotational (deg) error. Kümmerle's "scan
# matching" row is the published anchor (the data README gives its translational numbers only);
# the wheel-odometry rows score the `x y θ` fields of the logs' own `FLASER` lines with the same
# code, which reproduces the README's numbers for the whole logs (tests/test_metrics.py). The
# scans/s column is each run's own speed on one core, measured in its worker process while
# another run used the other core.

# %%
errors = {name: {} for name in LOGS}
results["relations"] = {name: {} for name in LOGS}
for name, log in logs.items():
    for key, run in runs[name].items():
        result = run["result"]
        errors[name][key] = relation_errors(result.times, result.poses, relations[name])
        results["relations"][name][key] = {
            **scores(errors[name][key]),
            "scans": int(result.indices.size),
            "unusable": result.n_unusable,
            "degenerate": result.n_degenerate,
            "seconds": run["seconds"],
            "cpu_seconds": run["cpu_seconds"],
            "scans_per_s": result.indices.size / run["seconds"],
        }
    n = n_used[name]
    errors[name]["wheel"] = relation_errors(log.times[:n], log.robot_poses[:n], relations[name])
    results["relations"][name]["wheel"] = scores(errors[name]["wheel"])


def mean_sd(summary, what, unit, digits):
    mean, sd = summary[f"{what}_mean_{unit}"], summary[f"{what}_std_{unit}"]
    return f"{mean:.{digits}f} ± {sd:.{digits}f}"


rows = []
for name in LOGS:
    mean, sd = KUMMERLE_SCAN_MATCHING[name]
    rows.append([LOGS[name], "Kümmerle et al. 2009: scan matching", f"{mean:.3f} ± {sd:.3f}"])
    rows[-1] += ["—", "—", "—", "—", "—"]
    labels = {key: label for key, (label, _, _) in CONFIGS.items()}
    labels["wheel"] = "the log's wheel odometry"
    for key, label in labels.items():
        rec = results["relations"][name][key]
        rows.append(
            [
                LOGS[name],
                label,
                mean_sd(rec["all"], "translation", "m", 3),
                mean_sd(rec["all"], "rotation", "deg", 2),
                mean_sd(rec["short"], "translation", "m", 4),
                mean_sd(rec["short"], "rotation", "deg", 3),
                f"{rec['all']['relations']} ({rec['all']['missing']} missing)",
                f"{rec['scans_per_s']:.0f}" if "scans_per_s" in rec else "—",
            ]
        )
error_table = pd.DataFrame(
    rows,
    columns=[
        "log",
        "estimate",
        "all: translation (m)",
        "all: rotation (deg)",
        f"≤ {SHORT_SPAN:g} s: translation (m)",
        f"≤ {SHORT_SPAN:g} s: rotation (deg)",
        "relations",
        "scans/s",
    ],
).set_index(["log", "estimate"])
if QUICK:
    print(f"quick mode: the first {QUICK_SCANS} scans of each log and the relations among them")
error_table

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
def step_length_ratio(times, poses, relations):
    """Least-squares slope of estimated against reference step length, relations up to
    ``SHORT_SPAN`` seconds whose two stamps are in ``times`` (1: no bias, < 1: too short)."""
    short = relations.span <= SHORT_SPAN
    estimated = np.hypot(*motions_between(times, poses, relations, short)[:, :2].T)
    reference = np.hypot(*relations.motion[short, :2].T)
    return float(estimated @ reference / (reference @ reference))


diagnosis = {}
for name, log in logs.items():
    n = n_used[name]
    for key, run in runs[name].items():
        result = run["result"]
        ratio = step_length_ratio(result.times, result.poses, relations[name])
        results["relations"][name][key]["step_length_ratio"] = ratio
        diagnosis[(LOGS[name], CONFIGS[key][0])] = [
            result.n_unusable,
            result.n_degenerate,
            f"{ratio:.3f}",
        ]
    ratio = step_length_ratio(log.times[:n], log.robot_poses[:n], relations[name])
    results["relations"][name]["wheel"]["step_length_ratio"] = ratio
    diagnosis[(LOGS[name], "the log's wheel odometry")] = ["—", "—", f"{ratio:.3f}"]
pd.DataFrame(
    diagnosis,
    index=["declined matches", "degenerate matches", f"step-length ratio (≤ {SHORT_SPAN:g} s)"],
).T

# %% [markdown]
# ## What the full relation metric measures
#
# A relation between two scans minutes apart scores everything the estimate did in between.
# Pure odometry, laser or wheel, has nothing that pulls it back when the robot returns to a
# place it has seen: its error over a relation grows with the path travelled between the two
# stamps. The relations' spans are far from uniform:

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
ax = axes[0]
results["spans"] = {}
for name, rel in relations_all.items():
    span = np.sort(rel.span)
    ax.step(span, np.arange(1, span.size + 1) / span.size, where="post", label=LOGS[name])
    results["spans"][name] = {
        "relations": len(rel),
        "share_le_10s": float(np.mean(rel.span <= SHORT_SPAN)),
        "share_over_300s": float(np.mean(rel.span > 300)),
        "median_span_s": float(np.median(rel.span)),
    }
ax.axvline(SHORT_SPAN, color="0.4", linestyle="--", label=f"{SHORT_SPAN:g} s")
ax.set_xscale("log")
ax.set_xlabel("relation span |t2 − t1| (s)")
ax.set_ylabel("share of the relations up to this span")
ax.set_title("The spans of the reference relations (whole files)")
ax.legend(loc="lower right")
ax = axes[1]
for name, colour in zip(LOGS, ("tab:blue", "tab:orange"), strict=True):
    for key, marker, alpha in ((DEFAULT, ".", 0.6), ("wheel", "x", 0.3)):
        e = errors[name][key]
        what = "laser (default)" if key == DEFAULT else "wheel odometry"
        ax.scatter(
            np.maximum(e.span, 1e-3),
            np.maximum(e.translation, 1e-4),
            s=8,
            marker=marker,
            color=colour,
            alpha=alpha,
            label=f"{LOGS[name]}, {what}",
        )
ax.axvline(SHORT_SPAN, color="0.4", linestyle="--")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("relation span |t2 − t1| (s)")
ax.set_ylabel("translational error (m)")
ax.set_title("Error of each relation against its span")
ax.legend(loc="upper left", fontsize=7)
fig.tight_layout()
plt.show()
BINS = (0, 1, 2, 5, 10, 30, 300, math.inf)
span_rows = {}
results["error_by_span"] = {}
for name in LOGS:
    for key in (DEFAULT, "wheel"):
        e = errors[name][key]
        which = np.digitize(e.span, BINS[1:-1], right=True)
        means = [
            float(e.translation[which == b].mean()) if np.any(which == b) else math.nan
            for b in range(len(BINS) - 1)
        ]
        counts = [int(np.sum(which == b)) for b in range(len(BINS) - 1)]
        results["error_by_span"].setdefault(name, {})[key] = {"mean_m": means, "count": counts}
        span_rows[(LOGS[name], "laser (default)" if key == DEFAULT else "wheel odometry")] = [
            f"{m:.3f} ({c})" if c else "—" for m, c in zip(means, counts, strict=True)
        ]
results["error_by_span_bins_s"] = list(BINS)
span_table = pd.DataFrame(
    span_rows,
    index=[f"{a:g}–{b:g} s" for a, b in itertools.pairwise(BINS)],
).T
for name in LOGS:
    e = errors[name][DEFAULT]
    long = e.span > SHORT_SPAN
    share = float(e.translation[long].sum() / e.translation.sum()) if long.any() else 0.0
    results["error_by_span"][name]["long_share_of_error"] = share
    print(
        f"{LOGS[name]}: {100 * results['spans'][name]['share_le_10s']:.0f} % of the file's "
        f"relations span ≤ {SHORT_SPAN:g} s and "
        f"{100 * results['spans'][name]['share_over_300s']:.0f} % more than 5 minutes; here "
        f"the {int(long.sum())} relations over {SHORT_SPAN:g} s carry {100 * share:.0f} % of "
        "the default matcher's summed translational error"
    )
print("mean translational error (m) by relation span, (number of relations):")
span_table

# %% [markdown]
# Look at the left panel first: the relations of each file fall into two groups, a steep rise
# below a few seconds (consecutive stretches of the run) and a second one at hundreds to
# thousands of seconds (the robot back at a place it saw long before: loop closures); little
# lies between. In the right panel each point is one relation scored in this run; compare the
# height of the clouds left and right of the dashed line (errors under 0.1 mm are drawn at
# 0.1 mm, spans under 1 ms at 1 ms), and read the mean per span class in
# the table. Where the long relations are scored (the full run), they dominate the mean: the
# full relation metric of a pure odometry is mostly its drift over the longest loops, the
# printed shares say how much. A method that reaches Kümmerle's "scan matching" row on all
# relations must keep its drift over those loops to decimetres; the data README does not say how
# that matcher was run (the paper's point was to compare SLAM systems, which close loops), and for
# an odometry without loop closure the comparison with that row is the hard one by construction.
# The relations up to 10 s are the fair test of the matching itself; the section "Closing the
# loops" below makes the comparison on all relations with the loops closed.

# %% [markdown]
# ## How exact are the relations themselves?
#
# A reference has errors of its own; Kümmerle's relations were derived from a SLAM solution and
# checked by hand, and the paper gives no figure for their precision. Checks from the files:
#
# * **Triangles.** Where the relations hold a → b, b → c and a → c, true relations compose
#   exactly: (a → b) ∘ (b → c) = a → c. `ladar_core.evaluation.metrics.relation_closures` scores
#   each such
#   chain against the direct relation, as an estimate would be scored. If the three relations'
#   errors are independent and alike, one relation carries about the mean closure error over √3.
# * **Direction.** For the relations up to 10 s along which the robot moved (more than 5 cm), the
#   error of each estimate is split into its component along the reference motion and across it.


# %%
def along_across(times, poses, relations):
    """Errors (metres) of the relations up to ``SHORT_SPAN`` s with a reference motion over 5 cm,
    along that motion and across it, shape (K,) each; the stamps must all be in ``times``."""
    keep = (relations.span <= SHORT_SPAN) & (np.hypot(*relations.motion[:, :2].T) > 0.05)
    reference = relations.motion[keep, :2]
    error = motions_between(times, poses, relations, keep)[:, :2] - reference
    direction = reference / np.hypot(*reference.T)[:, None]
    along = np.einsum("ij,ij->i", error, direction)
    across = direction[:, 0] * error[:, 1] - direction[:, 1] * error[:, 0]
    return along, across


results["relation_closures"], direction_rows, direction_errors = {}, {}, {}
results["short_by_direction"] = {name: {} for name in LOGS}
for name in LOGS:
    closures = relation_closures(relations_all[name])
    summary = closures.summary()
    results["relation_closures"][name] = {
        **summary,
        "per_relation_m": summary["translation_mean_m"] / math.sqrt(3),
        "min_span_s": float(closures.span.min()) if len(closures) else math.nan,
    }
    n = n_used[name]
    default_run = runs[name][DEFAULT]["result"]
    estimates = {
        "laser (default)": (default_run.times, default_run.poses),
        "wheel odometry": (logs[name].times[:n], logs[name].robot_poses[:n]),
    }
    for label, (times, poses) in estimates.items():
        along, across = along_across(times, poses, relations[name])
        direction_errors[(name, label)] = (along, across)
        record = {
            "relations": int(along.size),
            "along_mean_m": float(np.abs(along).mean()),
            "across_mean_m": float(np.abs(across).mean()),
            "along_median_m": float(np.median(np.abs(along))),
            "across_median_m": float(np.median(np.abs(across))),
        }
        results["short_by_direction"][name][label] = record
        direction_rows[(LOGS[name], label)] = [
            record["relations"],
            f"{100 * record['along_mean_m']:.1f} ({100 * record['along_median_m']:.1f})",
            f"{100 * record['across_mean_m']:.1f} ({100 * record['across_median_m']:.1f})",
        ]
closure_table = per_log_table(
    results["relation_closures"],
    [
        ("triangles in the file", lambda r: r["relations"]),
        ("shortest span a → c (s)", lambda r: f"{r['min_span_s']:.0f}"),
        (
            "closure error (cm), mean ± σ",
            lambda r: f"{100 * r['translation_mean_m']:.1f} ± {100 * r['translation_std_m']:.1f}",
        ),
        ("closure error (deg), mean", lambda r: f"{r['rotation_mean_deg']:.2f}"),
        ("implied error of one relation (cm)", lambda r: f"{100 * r['per_relation_m']:.1f}"),
    ],
)
closure_table

# %%
fig, axes = plt.subplots(1, len(LOGS), figsize=(12, 3.8), sharey=True)
for ax, name in zip(axes, LOGS, strict=True):
    groups, labels = [], []
    for label in ("laser (default)", "wheel odometry"):
        along, across = direction_errors[(name, label)]
        groups += [100 * np.abs(along), 100 * np.abs(across)]
        labels += [f"{label}\nalong", f"{label}\nacross"]
    ax.boxplot([np.maximum(g, 1e-3) for g in groups], showfliers=False)
    ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=8)
    ax.set_yscale("log")
    ax.set_title(f"{LOGS[name]}: relations ≤ {SHORT_SPAN:g} s with motion")
axes[0].set_ylabel("|error| (cm), quartiles and 1.5 IQR")
fig.tight_layout()
plt.show()
print("relations ≤ 10 s with motion: mean (median) |error| along and across the motion, cm")
pd.DataFrame(direction_rows, index=["relations", "along", "across"]).T

# %% [markdown]
# A third check explains that floor. Compare each short relation with the logs' own wheel
# odometry over the same two stamps, in the robot's frame at the first one: how many relations
# carry exactly the wheel odometry's translation (within 0.1 mm), how many differ from it by
# exactly 5 cm (within 0.1 mm), and how many of the differences' components, forward and
# sideways, lie within 1 mm of a whole multiple of 5 cm.


# %%
def wheel_lattice(log, relations):
    """How the relations up to ``SHORT_SPAN`` s differ from the log's wheel odometry: shares of
    equal translations (0.1 mm), of differences of exactly 5 cm (0.1 mm), and of difference
    components (robot frame at ``t1``) within 1 mm of a multiple of 5 cm; and the direction of
    the 5 cm differences (share within 20 deg of the robot's forward or backward axis)."""
    short = relations.span <= SHORT_SPAN
    wheel = motions_between(log.times, log.robot_poses, relations, short)
    difference = relations.motion[short, :2] - wheel[:, :2]
    size = np.hypot(*difference.T)
    five = np.abs(size - 0.05) < 1e-4
    steps = difference / 0.05
    heading = np.degrees(np.abs(np.arctan2(difference[five, 1], difference[five, 0])))
    along = (heading < 20) | (heading > 160)
    return {
        "relations": int(short.sum()),
        "equal_share": float(np.mean(size < 1e-4)),
        "five_cm_share": float(np.mean(five)),
        "lattice_component_share": float(np.mean(np.abs(steps - np.round(steps)) < 0.02)),
        "five_cm_along_share": float(np.mean(along)) if five.any() else 0.0,
    }


results["wheel_lattice"] = {name: wheel_lattice(logs[name], relations_all[name]) for name in LOGS}
per_log_table(
    results["wheel_lattice"],
    [
        (f"relations ≤ {SHORT_SPAN:g} s (whole file)", lambda r: r["relations"]),
        ("translation equal to the wheel odometry's", lambda r: f"{100 * r['equal_share']:.0f} %"),
        (
            "translation 5 cm from the wheel odometry's",
            lambda r: f"{100 * r['five_cm_share']:.0f} %",
        ),
        (
            "… of those, along the robot's forward axis",
            lambda r: f"{100 * r['five_cm_along_share']:.0f} %",
        ),
        (
            "difference components on a 5 cm lattice",
            lambda r: f"{100 * r['lattice_component_share']:.0f} %",
        ),
    ],
)

# %% [markdown]
# The triangles all join times minutes apart (loop closures; the shortest span is printed), so they
# speak for the long relations: there the reference disagrees with itself by about 2 cm on Intel and
# about 6 cm on ACES, an implied 1 cm and 3 cm per relation. The short relations form no triangles,
# but the other two checks show where ACES's floor comes from. Four in five of its short relations
# are the log's wheel odometry, either unchanged (39 %) or moved by one 5 cm step (39 %), that step
# mostly forward or backward: the reference behind them looks like the odometry corrected on a 5 cm
# grid (as a grid-search scan matcher would), not a free estimate. On such relations the wheel
# odometry scores zero or exactly 5 cm, and any other estimate, however good, differs from the
# reference by its rounding, along the direction of travel, which is what the direction split and
# the flat span table show for the laser (its error hardly grows from 0–1 s to 1–2 s and 2–5 s).
# Intel's short relations carry the wheel odometry's translation unchanged in a fifth of the cases
# and seldom differ from it by exactly 5 cm. The 2 cm goal on ACES therefore asks for less than the
# reference's own resolution, and "beating the wheel odometry" there means beating relations partly
# made from it. We leave the goals as they are, report ACES's missed, and give this as the reason we
# found.


# %% [markdown]
# ## The maps
#
# Every scan of the default matcher's run is put into the world at its estimated pose (the laser
# pose is the vehicle pose composed with the scanner's mounting, zero in both logs), and
# `MAP_POINTS` of the returns are drawn, chosen at random with the chapter's seeded generator.


# %%
def world_points(scans, poses):
    """All valid returns of ``scans`` in the world frame, shape (M, 2); ``poses`` (N, 3)."""
    ranges = np.stack([s.ranges for s in scans])
    valid = np.stack([s.valid for s in scans])
    angles = np.stack([s.angles for s in scans])
    laser = compose(poses, np.stack([s.sensor_pose for s in scans]))
    heading = laser[:, 2:3] + angles
    x = laser[:, 0:1] + ranges * np.cos(heading)
    y = laser[:, 1:2] + ranges * np.sin(heading)
    return np.column_stack([x[valid], y[valid]])


def draw_maps(poses_of: dict, path_label: str, title: str) -> dict:
    """Both logs' maps side by side: every scan of the default matcher's run put into the world
    at its pose in ``poses_of[name]``, `MAP_POINTS` returns drawn at random, and the path.
    Returns ``{name: (all points, points drawn)}``."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.5))
    drawn = {}
    for ax, name in zip(axes, LOGS, strict=True):
        result = runs[name][DEFAULT]["result"]
        poses = poses_of[name]
        points = world_points([logs[name].scans[i] for i in result.indices], poses)
        shown = points[rng.choice(len(points), size=min(MAP_POINTS, len(points)), replace=False)]
        ax.scatter(*shown.T, s=0.05, color="k", alpha=0.5, rasterized=True)
        ax.plot(*poses[:, :2].T, color="tab:red", linewidth=0.6, label=path_label)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m), first pose's frame")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{LOGS[name]}: {title}")
        ax.legend(loc="upper right", fontsize=8)
        drawn[name] = (points, shown)
    fig.tight_layout()
    plt.show()
    return drawn


maps = draw_maps(
    {name: runs[name][DEFAULT]["result"].poses for name in LOGS},
    "estimated path",
    "map from the default matcher's poses",
)
results["maps"] = {
    name: {
        "points": len(points),
        "shown": len(shown),
        "extent_m": np.percentile(points, 99, axis=0) - np.percentile(points, 1, axis=0),
    }
    for name, (points, shown) in maps.items()
}

# %% [markdown]
# Look at the walls: where they are drawn once, sharp, the odometry held; where they are drawn
# twice, slightly turned or shifted, the robot came back after drift had set in — the long
# relations of the previous section, seen in the map. Laser odometry gives locally sharp maps;
# closing the loops (the section "Closing the loops" below) makes them globally consistent.
#
# ## The trajectories

# %%
fig, axes = plt.subplots(1, 2, figsize=(13, 6.2))
for ax, name in zip(axes, LOGS, strict=True):
    n = n_used[name]
    wheel = relative(logs[name].robot_poses[0], logs[name].robot_poses[:n])
    ax.plot(*wheel[:, :2].T, color="0.5", linestyle="--", linewidth=1.0, label="wheel odometry")
    for key, (label, _, _) in CONFIGS.items():
        poses = runs[name][key]["result"].poses
        ax.plot(*poses[:, :2].T, linewidth=0.9, label=label)
    ax.plot(0, 0, "k^", label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), first pose's frame")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{LOGS[name]}: estimated paths")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncols=3, fontsize=7)
fig.tight_layout()
plt.show()

# %% [markdown]
# All paths start at the identity. Look at where they part: a heading error bends a path for
# good (compare the rotational columns of the error table), a run of failed or degenerate
# matches shifts it at one place, and a step-length ratio below 1 shrinks it.

# %% [markdown]
# ## Closing the loops
#
# Why do the laser rows score metres on all relations when each step is right to 2 cm? The
# relations are relative motions only, but they can be glued into a trajectory: the default
# matcher's steps form a weak chain, every relation among the scans used is a strong edge, and
# the pose graph of both is solved (`metrics.relation_trajectory`). Against that glued reference
# the heading of each estimate can be followed along the whole run:

# %%
# The thesis-exact matcher's turns by whole multiples of 90° and the wheel odometry's steady
# turn (hundreds of degrees) would hide the others: their largest drifts are printed below.
DRAWN = [key for key in CONFIGS if key != "thesis"]
glued, results["glued_reference"] = {}, {}
fig, axes = plt.subplots(1, 2, figsize=(13, 4.2))
for ax, name in zip(axes, LOGS, strict=True):
    base = runs[name][DEFAULT]["result"]
    glued[name] = relation_trajectory(base.times, base.poses, relations[name])
    agreement = relation_errors(base.times, glued[name], relations[name]).summary()
    results["glued_reference"][name] = agreement
    minutes = (base.times - base.times[0]) / 60.0
    reference_heading = np.unwrap(glued[name][:, 2])
    drift = {}
    wheel_poses = logs[name].robot_poses[base.indices]
    for key, label, poses in [
        *((k, lab, runs[name][k]["result"].poses) for k, (lab, _, _) in CONFIGS.items()),
        ("wheel", "the log's wheel odometry", wheel_poses),
    ]:
        heading = np.unwrap(poses[:, 2]) - reference_heading
        heading = np.degrees(heading - heading[0])
        drift[key] = float(np.abs(heading).max())
        if key not in DRAWN:
            continue
        ax.plot(minutes, heading, linewidth=0.9, label=label)
    results["glued_reference"][name]["largest_heading_drift_deg"] = drift
    ax.axhline(0, color="k", linewidth=0.5)
    ax.set_xlabel("time into the log (min)")
    ax.set_ylabel("heading minus the glued reference's (deg)")
    ax.set_title(f"{LOGS[name]}: heading drift along the run")
    ax.legend(fontsize=7, loc="upper left")
fig.tight_layout()
plt.show()
for name in LOGS:
    rec = results["glued_reference"][name]
    largest = ", ".join(
        f"{'wheel odometry' if key == 'wheel' else key} {value:.0f}°"
        for key, value in rec["largest_heading_drift_deg"].items()
    )
    print(
        f"{LOGS[name]}: the glued reference agrees with the {rec['relations']} relations to "
        f"{100 * rec['translation_mean_m']:.1f} cm and {rec['rotation_mean_deg']:.2f}° on "
        f"average; largest heading drift: {largest}"
    )

# %% [markdown]
# Read the curves as the error of each estimate's heading at each moment, relative to its
# start. On relations up to 10 s the default matcher's turns are a few hundredths of a degree
# too far on average, and of the same sign: over thousands of matches that adds up to tens of
# degrees (the printed largest drifts). The wheel odometry turns steadily too far, by hundreds of
# degrees on Intel; the thesis-exact matcher's heading jumps by whole multiples of 90° where
# a rectangular room's symmetric histograms fooled it. A heading error of 30° moves the far side
# of a 30 m building by 15 m, which is what the long relations measure.
#
# Not all of it is slow. On ACES, about 9 minutes in, every laser matcher's heading jumps by
# tens of degrees or more within ten seconds (the default matcher's drift goes from 2° at 535 s
# to 53° at 545 s). The robot
# turns fast there, up to about 140° per second against the relations (35° between two scans
# 0.24 s apart), and then the log drops 3 s of scans in mid-turn. The matchers turn too little
# at each of those steps. No relation of 10 s or less spans that gap; the long relations and
# the glue say how far the robot really turned. The wheel odometry, logged through the gap,
# does not lose that turn (its drift changes by 16° there).
#
# Better matching alone cannot remove an error that grows with every step; recognising a place
# seen before can.
#
# `ladar_core.navigation.loops.close_loops` does that for a finished odometry run (`ladar odometry
# --loops`). It takes a node every 0.3 m or 10° of the run, and gives each node a descriptor that
# does not depend on the pose: the histogram of its ranges. For each node it takes the five
# older nodes with the nearest descriptors among those at least 5 m of path back and within
# 2 m + 25 % of that path in the odometry. It matches each with the histogram matcher over the
# whole circle of rotation and ±4 m of translation (a window of 8 m, twice the odometry's), so
# that the drift does not matter within those bounds. Scans of a spinning scanner are first
# compensated for the motion during their sweep, as the odometry compensates them. A match is
# a loop hypothesis when it is usable, not degenerate, has an inlier share of at least 70 %, and
# its turn differs from the odometry's by no more than 10° + 0.3° per metre of path. It is
# kept when a hypothesis between nearby nodes agrees with it through the odometry. Odometry
# steps and kept loops then form a pose graph. A step keeps a tenth of its weight along an axis
# where one of its matches was flagged degenerate (along a corridor), and on every axis where a
# match was unusable, so that the loops move the odometry most where it was least sure. Loops
# are robust edges (dynamic covariance scaling) and the graph is solved five times with a
# falling robust scale, so that loops the rest of the graph does not support lose their weight.
# Then the search runs a second time, around the corrected poses and with bounds that grow five
# times slower, on node pairs not tried before, and the graph is solved again with the old and
# new hypotheses. None of this uses the reference. The runs are forked two at a time, as above.


# %%
def closed_run(name: str, key: str, settings: dict | None = None) -> dict:
    """Loop closure on the odometry of matcher ``key`` on log ``name``, timed in the worker."""
    result = runs[name][key]["result"]
    started = time.perf_counter()
    closure = close_loops(
        logs[name].scans[: n_used[name]], result, LoopClosureConfig(**(settings or {}))
    )
    return {
        "poses": closure.poses,
        "nodes": len(closure.nodes),
        "tried": closure.tried,
        "hypotheses": closure.hypotheses,
        "consistent": len(closure.loops),
        "trusted": closure.n_loops,
        "seconds": time.perf_counter() - started,
    }


# One setting at a time around the defaults, on the default matcher's runs.
SENSITIVITY = {
    "candidates": (3, 8),
    "radius_growth": (0.1, 0.5),
    "turn_growth_deg": (0.15, 0.6),
    "min_quality": (0.6, 0.8),
    "min_partners": (0, 2),
    "rounds": (1, 3),
    "later_round_growth": (0.1, 0.4),
}
loop_pool = concurrent.futures.ProcessPoolExecutor(WORKERS)
loop_jobs = {
    (name, key): loop_pool.submit(closed_run, name, key) for name in LOGS for key in CONFIGS
}
sensitivity_jobs = {
    (name, setting, value): loop_pool.submit(closed_run, name, DEFAULT, {setting: value})
    for name in LOGS
    for setting, values in SENSITIVITY.items()
    for value in values
}
closed = {name: {key: loop_jobs[name, key].result() for key in CONFIGS} for name in LOGS}
results["loops"] = {name: {} for name in LOGS}
# The table's columns: (which relations, which error, digits), without and with loops.
BEFORE_AFTER = (
    ("all", "translation_mean_m", 3),
    ("all", "rotation_mean_deg", 2),
    ("short", "translation_mean_m", 4),
    ("short", "rotation_mean_deg", 3),
)
loop_rows = []
for name in LOGS:
    for key, (label, _, _) in CONFIGS.items():
        run, before = closed[name][key], results["relations"][name][key]
        errors[name][f"{key}+loops"] = relation_errors(
            runs[name][key]["result"].times, run["poses"], relations[name]
        )
        rec = scores(errors[name][f"{key}+loops"])
        rec.update({k: v for k, v in run.items() if k != "poses"})
        results["loops"][name][key] = rec
        loop_rows.append(
            [
                LOGS[name],
                label,
                *(
                    f"{before[part][field]:.{digits}f} → {rec[part][field]:.{digits}f}"
                    for part, field, digits in BEFORE_AFTER
                ),
                f"{rec['hypotheses']} / {rec['consistent']} / {rec['trusted']}",
                f"{rec['seconds']:.1f}",
            ]
        )
    mean, sd = KUMMERLE_SCAN_MATCHING[name]
    loop_rows.append(
        [LOGS[name], "Kümmerle et al. 2009: scan matching", f"{mean:.3f} ± {sd:.3f}"] + ["—"] * 5
    )
for name in LOGS:
    limit = KUMMERLE_SCAN_MATCHING[name][0]
    below = [
        f"{key} ({rec['all']['translation_mean_m']:.3f} m)"
        for key, rec in results["loops"][name].items()
        if rec["all"]["translation_mean_m"] <= limit
    ]
    print(
        f"{LOGS[name]}: with loops closed, below Kümmerle's scan-matching row ({limit} m): "
        + (", ".join(below) if below else "none")
    )
loop_table = pd.DataFrame(
    loop_rows,
    columns=[
        "log",
        "odometry",
        "all: translation (m), without → with loops",
        "all: rotation (deg)",
        f"≤ {SHORT_SPAN:g} s: translation (m)",
        f"≤ {SHORT_SPAN:g} s: rotation (deg)",
        "loops: hypotheses / consistent / trusted",
        "loop closure (s)",
    ],
).set_index(["log", "odometry"])
loop_table

# %% [markdown]
# Compare the two numbers in each cell (the printed lines say which estimates end below
# Kümmerle's row). In the full run, closing the loops takes every laser odometry on Intel from
# metres on all relations to decimetres or centimetres: the improved histogram matcher's, ICP's
# and the line matcher's below the scan-matching row. On ACES the improved histogram matcher's
# run gets there as well; ICP's does in some runs and not in others. Open3D's ICP differs a
# little from one run to the next, and whether the loop search finds ACES's largest loop after
# that run's drift differs with it: from 0.11 m to 2.1 m on all relations in the runs made
# while writing this chapter (about 2 m when that loop is missed). ACES's long corridors look
# alike for tens of metres, and its largest loop closes only after about 280 m of path. By
# then the default matcher's odometry puts the two ends 59 m apart and turned by 66°: within
# the default bounds (72 m and 94°), but with most of the building's nodes inside them too. The
# line-feature run's hypotheses mostly fail the consistency check, and the thesis-exact run's
# 90° jumps leave almost none that agrees with its odometry; on ACES its error even grows a
# little.
#
# The short-span errors stay near the odometry's: within about a millimetre for the improved
# histogram matcher, which on ACES even gains a little, while most of the others rise a little.
# Each loop holds its node with a match error of a centimetre or two, and hundreds of loops
# jitter neighbouring nodes against each other. On Intel this takes the default matcher's
# short-span error from just under the 2 cm goal to just over it; the goals table below lists
# both estimates. The seconds are those of the loop closure alone (both rounds), in a worker
# beside another.
#
# How much do these numbers depend on the settings? Each row below changes one of them, the
# rest at their defaults, on the default matcher's runs:

# %%
sensitivity_rows = {}
results["loop_sensitivity"] = {name: {} for name in LOGS}
for (name, setting, value), job in sensitivity_jobs.items():
    run = job.result()
    rec = scores(
        relation_errors(runs[name][DEFAULT]["result"].times, run["poses"], relations[name])
    )
    results["loop_sensitivity"][name][f"{setting}={value}"] = {**rec, "trusted": run["trusted"]}
    default = LoopClosureConfig()
    row = sensitivity_rows.setdefault(
        (setting, f"{value:g} (default {getattr(default, setting):g})"), {}
    )
    row[f"{LOGS[name]}: all (m)"] = f"{rec['all']['translation_mean_m']:.3f}"
    row[f"{LOGS[name]}: ≤ {SHORT_SPAN:g} s (m)"] = f"{rec['short']['translation_mean_m']:.4f}"
    row[f"{LOGS[name]}: trusted loops"] = run["trusted"]
loop_pool.shutdown()
pd.DataFrame(sensitivity_rows).T

# %% [markdown]
# Most settings move the full metric by a few centimetres, and several do better than the
# defaults on one log or both (more candidates, for one): the defaults were not tuned to these
# two logs, and they are not the best for them. Two bounds matter more, and for a reason: the
# search radius and the turn bound must grow at least as fast as the odometry's own drift, or
# the loops that would correct it are never tried. A turn growth of 0.15° per metre is below
# Intel's drift (up to about 100° over 500 m of path, 0.2° per metre), and below ACES's at its
# largest loop (66° after 280 m): both logs keep metres of error. A radius growth of 0.1 leaves
# ACES's largest loop out of reach, its two ends being 59 m apart after 280 m. The defaults
# leave margins of 1.2 to 2 over what these logs need. A log whose odometry drifts faster needs
# wider bounds. Wider bounds have a price, because the five candidates are the nearest
# descriptors among all the nodes inside the bounds, and a range histogram is a weak signature
# once there are hundreds of them. In a test while writing this chapter, widening both
# growths (to 0.5 and 0.6° per metre) took an ICP run that had missed ACES's largest loop
# from 2.06 to 0.42 m on all relations, and the default matcher's run from 0.054 to 0.61 m.
# That is why the defaults stay where they are. The second round, whose bounds
# grow five times slower, finds what the first one missed once the graph has taken most of
# the drift out.
#
# The maps from the loop-closed poses of the default matcher, drawn as before:

# %%
_ = draw_maps(
    {name: closed[name][DEFAULT]["poses"] for name in LOGS},
    "path with loops closed",
    "map after loop closure",
)

# %% [markdown]
# The walls that were drawn twice in the maps above are drawn once. Where a long stretch of
# corridor passes with no loop found along it, the map can still bend (look at the corridors
# along the edge of the ACES map): the graph spreads the correction over the odometry steps
# between two loops as evenly as their uncertainties say, not where the error was made. The
# glued reference agrees with the relations to about a centimetre; the loop-closed estimates
# miss them by several on average, and by metres on the few relations that end in such a
# stretch (the standard deviations of the table).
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
intel_default = results["relations"]["intel"][DEFAULT]
results["throughput"] = {
    "matcher": DEFAULT,
    "scans": intel_default["scans"],
    "seconds": intel_default["seconds"],
    "cpu_seconds": intel_default["cpu_seconds"],
    "scans_per_s": intel_default["scans_per_s"],
    "scans_per_cpu_s": intel_default["scans"] / intel_default["cpu_seconds"],
    "whole_log": not QUICK,
}
print(
    f"{DEFAULT} matcher on {'the whole' if not QUICK else 'a prefix of the'} Intel log: "
    f"{intel_default['scans']} scans in {intel_default['seconds']:.1f} s = "
    f"{intel_default['scans_per_s']:.0f} scans/s "
    f"({intel_default['scans_per_s'] / 10:.0f} times the thesis's target rate of 10 Hz); "
    f"processor time {intel_default['cpu_seconds']:.1f} s = "
    f"{results['throughput']['scans_per_cpu_s']:.0f} scans per processor-second"
)

# %% [markdown]
# ## Rates chosen by time stamps
#
# The thesis compared 10, 5 and 1 Hz updates by picking scans by their time tags, taking the
# next available scan where one was missing (section 4.2.1). `run_odometry` does that with
# `OdometryConfig(rate=...)`: a scan is used once 1/rate seconds (less a tenth of the typical
# interval) have passed since the last one, and a step back in time never counts. Intel, whose
# stamps come in bursts, is the stress case. The estimate is scored twice: on the relations
# between two used scans only, and on all relations with every scan's pose interpolated between
# the used ones (what `ladar odometry --rate` writes). The runs at the lower rates
# (`RATES_HZ`) were started on the worker processes with the others, above.

# %%
intel_scans = intel.scans[: n_used["intel"]]
label = CONFIGS[DEFAULT][0]
rate_rows = {}
results["rates"] = {}
for rate in (None, *RATES_HZ):
    result = futures["intel", DEFAULT, rate].result()["result"]
    used = relation_errors(result.times, result.poses, relations["intel"]).within(SHORT_SPAN)
    every = relation_errors(
        intel_scans.times, result.poses_at_all_scans(len(intel_scans)), relations["intel"]
    ).within(SHORT_SPAN)
    steps = np.diff(result.times)
    rec = {
        "rate_hz": rate,
        "scans_used": int(result.indices.size),
        "median_interval_s": float(np.median(steps)),
        "share_over_1_5_periods": float(np.mean(steps > 1.5 / rate)) if rate else math.nan,
        "unusable": result.n_unusable,
        "used_relations": used.summary(),
        "all_relations_interpolated": every.summary(),
    }
    results["rates"]["all" if rate is None else f"{rate:g}"] = rec
    rate_rows["every scan" if rate is None else f"{rate:g} Hz"] = [
        rec["scans_used"],
        f"{rec['median_interval_s']:.3f}",
        "—" if rate is None else f"{100 * rec['share_over_1_5_periods']:.1f} %",
        rec["unusable"],
        f"{used.summary()['translation_mean_m']:.4f} / {used.summary()['rotation_mean_deg']:.3f}"
        f" ({len(used)})",
        f"{every.summary()['translation_mean_m']:.4f} / "
        f"{every.summary()['rotation_mean_deg']:.3f} ({len(every)})",
    ]
pool.shutdown()
rate_table = pd.DataFrame(
    rate_rows,
    index=[
        "scans used",
        "median interval (s)",
        "intervals over 1.5 periods",
        "unusable matches",
        f"≤ {SHORT_SPAN:g} s, used scans: m / deg (relations)",
        f"≤ {SHORT_SPAN:g} s, every scan interpolated: m / deg (relations)",
    ],
).T
print(f"Intel, {label}")
rate_table

# %% [markdown]
# Fewer scans means longer steps to match and fewer relations whose both scans are used; the
# interpolated poses pay for the robot's turns between used scans. The thesis found 10 Hz best on
# its cart run (and 1 or 5 Hz better in some simulated flights, the thesis's Fig 4.3): compare
# the rows on the relations between used scans.
#
# ## Against the thesis: "about 40 cm after 1 minute"
#
# The thesis's one number on real data is the position error of its best setting after a minute
# of cart run against the total station. The closest quantity the relations give is the
# translational error of relations spanning half a minute to five minutes.

# %%
mid = {}
for name in LOGS:
    b = BINS.index(30)
    rec = results["error_by_span"][name][DEFAULT]
    mid[name] = (rec["mean_m"][b], rec["count"][b])
results["one_minute_analogue"] = {
    name: {"mean_m": m, "relations": c, "span_s": [30, 300]} for name, (m, c) in mid.items()
}
intel_short = results["relations"]["intel"][DEFAULT]["short"]
aces_short = results["relations"]["aces"][DEFAULT]["short"]
thesis_rec = {
    name: results["relations"][name]["thesis"]["short"] for name in LOGS if "thesis" in CONFIGS
}
differences = pd.DataFrame(
    [
        [
            "position error after ~1 minute",
            "about 40 cm (one cart run, 10 Hz, filter 15)",
            "; ".join(
                f"{LOGS[n]} {100 * m:.0f} cm over {c} relations of 30 s–5 min"
                if c
                else f"{LOGS[n]}: no relation of 30 s–5 min among the scans used"
                for n, (m, c) in mid.items()
            ),
            "our number is a mean over many relations of a few minutes through corridors and "
            "rooms, the thesis's a single end point of a run around one room",
        ],
        [
            "reference",
            "Trimble S6: positions every second, 4 mm + 2 ppm, no heading",
            f"Kümmerle's relations: {len(relations_all['intel'])} (Intel) and "
            f"{len(relations_all['aces'])} (ACES) relative motions between scan stamps",
            "relations score motions between two scans, so no alignment of start pose or clock "
            "is needed, and they score the heading too",
        ],
        [
            "scanner",
            "LD-OEM 1000: 360°, 0.5°, 10 Hz",
            "SICK LMS: 180°, 1°, "
            f"{results['timestamps']['intel']['effective_rate_hz']:.1f} Hz (Intel) and "
            f"{results['timestamps']['aces']['effective_rate_hz']:.1f} Hz (ACES) effective",
            "half the field of view and half the angular resolution leave fewer walls and "
            "fewer points per wall to correlate, and the lower rate means longer steps",
        ],
        [
            "environment and duration",
            "the ANT Center, one room with temporary walls; about a minute",
            "an office floor with corridors (Intel, "
            f"{results['logs']['intel']['duration_s'] / 60:.0f} min) and a large building "
            f"(ACES, {results['logs']['aces']['duration_s'] / 60:.0f} min)",
            "long corridors give the along-corridor axis little to match, the thesis's "
            "hallway failure mode (Fig 4.23–4.26), which its room run did not meet",
        ],
        [
            "local accuracy (≤ 10 s)",
            "not measured",
            f"default matcher {100 * intel_short['translation_mean_m']:.1f} cm / "
            f"{intel_short['rotation_mean_deg']:.2f}° (Intel), "
            f"{100 * aces_short['translation_mean_m']:.1f} cm / "
            f"{aces_short['rotation_mean_deg']:.2f}° (ACES)",
            "the total station's one-second, one-second-precision fixes could not resolve "
            "errors over a few seconds, which the relations do",
        ],
        [
            "the thesis's matcher on these logs",
            "filter 15 best",
            "; ".join(
                f"{LOGS[n]} {100 * r['translation_mean_m']:.1f} cm / "
                f"{r['rotation_mean_deg']:.2f}° over ≤ 10 s"
                for n, r in thesis_rec.items()
            ),
            "its 0.1° and 1 cm bins, no prior and no keyframes make it coarser than the "
            "improved matcher step by step, and 180° scans give its angle histogram fewer walls",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
differences

# %% [markdown]
# ## The goals

# %%
wheel = {name: results["relations"][name]["wheel"]["short"] for name in LOGS}


# Every estimate of each log: each matcher's odometry, and the same with its loops closed.
estimates = {
    name: {
        **{key: results["relations"][name][key] for key in CONFIGS},
        **{f"{key}+loops": results["loops"][name][key] for key in CONFIGS},
    }
    for name in LOGS
}


def best_of(name, meets, order):
    """The estimates of one log that meet a goal, and the one ranked first by ``order``."""
    recs = estimates[name]
    best = min(recs, key=lambda key: order(recs[key]))
    return [key for key, rec in recs.items() if meets(rec)], best


goal_rows, results["goals"] = [], {}
for name, limit in (("intel", 0.22), ("aces", 0.17)):
    meeting, best = best_of(
        name,
        lambda rec, limit=limit: rec["all"]["translation_mean_m"] <= limit,
        lambda rec: rec["all"]["translation_mean_m"],
    )
    value = estimates[name][best]["all"]["translation_mean_m"]
    goal = (f"{name}_all", f"{LOGS[name]}: all relations, translation ≤ {limit} m", value)
    goal_rows.append((*goal, best, f"{value:.3f} m", meeting, not QUICK))
for name in LOGS:
    w = wheel[name]
    for suffix, text, meets in (
        (
            "short",
            "≤ 10 s: ≤ 0.02 m and ≤ 0.5°",
            lambda rec: (
                rec["short"]["translation_mean_m"] <= 0.02
                and rec["short"]["rotation_mean_deg"] <= 0.5
            ),
        ),
        (
            "beats_wheel",
            f"≤ 10 s: below the wheel odometry ({w['translation_mean_m']:.4f} m, "
            f"{w['rotation_mean_deg']:.3f}°)",
            lambda rec, w=w: (
                rec["short"]["translation_mean_m"] < w["translation_mean_m"]
                and rec["short"]["rotation_mean_deg"] < w["rotation_mean_deg"]
            ),
        ),
    ):
        meeting, best = best_of(name, meets, lambda rec: rec["short"]["translation_mean_m"])
        short = estimates[name][best]["short"]
        measured = f"{short['translation_mean_m']:.4f} m, {short['rotation_mean_deg']:.3f}°"
        goal = (f"{name}_{suffix}", f"{LOGS[name]}: {text}", short["translation_mean_m"])
        goal_rows.append((*goal, best, measured, meeting, True))
rate = results["throughput"]["scans_per_s"]
goal_rows.append(
    (
        "throughput",
        "whole Intel log at ≥ 500 scans/s (default matcher)",
        rate,
        DEFAULT,
        f"{rate:.0f} scans/s ({results['throughput']['scans_per_cpu_s']:.0f} per processor-s)",
        [DEFAULT] if rate >= 500 else [],
        not QUICK,
    )
)
table_rows = []
for key, text, value, best, measured, meeting, decided in goal_rows:
    results["goals"][key] = {
        "met": bool(meeting) if decided else None,
        "matchers_meeting": meeting,
        "best": best,
        "value": value,
    }
    verdict = ("yes: " + ", ".join(meeting) if meeting else "no") if decided else "not decided"
    table_rows.append([text, f"{measured} ({best})", verdict])
goals = pd.DataFrame(table_rows, columns=["goal", "best measured (matcher)", "met"])
if QUICK:
    print(
        "quick mode: every number is from the prefixes; the goals on all relations and on the "
        "whole log are decided by the full run only"
    )
goals

# %%
ts, rates = results["timestamps"], results["rates"]
rate_errors = {k: v["used_relations"]["translation_mean_m"] for k, v in rates.items()}
best_rate = min(rate_errors, key=rate_errors.get)
results["reproduction"] = [
    reproduction_row(
        "Fig 4.14",
        "dropped frames seen in the scan time stamps",
        "9–9.5 Hz on average instead of 10",
        f"Intel {ts['intel']['effective_rate_hz']:.2f} Hz of {ts['intel']['nominal_rate_hz']:.2f}"
        f" nominal ({ts['intel']['reversals']} stamps step back); ACES "
        f"{ts['aces']['effective_rate_hz']:.2f} Hz of {ts['aces']['nominal_rate_hz']:.2f}",
        "stand-in",
        "other scanners and loggers: the public logs drop far more scans than the thesis's "
        "laser, and Intel's stamps arrive in bursts",
    ),
    reproduction_row(
        "Fig 4.19–4.22",
        "update rate on a real run",
        "10 Hz best",
        ", ".join(
            f"{'every scan' if k == 'all' else k + ' Hz'} {100 * v:.1f} cm"
            for k, v in rate_errors.items()
        )
        + " (Intel, relations ≤ 10 s)",
        "reproduced" if best_rate == "all" else "differs",
        "" if best_rate == "all" else "a lower rate scored better on the relations",
    ),
    reproduction_row(
        "Fig 4.19–4.22",
        "position error after about a minute on a real run",
        "about 40 cm (total station)",
        "; ".join(
            f"{LOGS[n]} {100 * m:.0f} cm ({c} relations of 30 s–5 min)"
            if c
            else f"{LOGS[n]}: no relation of 30 s–5 min among the scans used"
            for n, (m, c) in mid.items()
        ),
        "stand-in",
        "public logs scored by Kümmerle's relations instead of a total station: corridors and "
        "rooms over minutes, not one run around one room",
    ),
    reproduction_row(
        "Fig 4.27–4.30",
        "simulated vs experimental trajectory, 2 cm and 4 cm noise estimates",
        "pages missing from the transcription",
        "—",
        "not reproduced",
        "the thesis's pages with these figures are missing from the text we have",
    ),
]
write_results(RESULTS_DIR, "10_real_data", results)

# %% [markdown]
# ## Recap
#
# * The logs' time stamps tell two stories: ACES drops scans the way the thesis's scanner did
#   (gaps of several periods, an effective rate below the nominal one); Intel's stamps
#   are receive times in bursts, some stepping back by up to a second, while the file order is the
#   true one. The package keeps file order and flags the reversals instead of refusing the log.
# * Pure laser odometry is scored with Kümmerle's relation metric. On relations spanning up to
#   10 s it measures how well each step is matched, and the laser matchers are compared with the
#   log's own wheel odometry there; on all relations it is dominated by the long loop-closing
#   relations, whose error for any odometry is its accumulated drift.
# * The reference is not exact either: its triangles of loop-closing relations fail to close by
#   about 2 cm (Intel) and 6 cm (ACES), and four in five of ACES's short relations are the
#   wheel odometry unchanged or moved by exactly 5 cm. Against a reference on a 5 cm grid the
#   laser's error stays flat with the span and lies along the direction of travel; the 2 cm goal
#   on ACES asks for less than that grid.
# * The maps drawn from the estimated poses are sharp locally and doubled where the robot came
#   back after drift had set in; the trajectories of the matchers and the wheel odometry part
#   where one of them drifts or fails.
# * Glued into a trajectory, the relations show where the full-metric error comes from: the
#   heading of every odometry drifts by tens of degrees over the run. Closing the loops
#   (`ladar_core.navigation.loops`: places found again by their range histograms, matched over the
#   whole
#   circle, checked against each other, a robust pose graph, a second round) takes the default
#   matcher's full relation error from metres to centimetres on both logs, below Kümmerle's
#   scan-matching row, and keeps its short-span error within about a millimetre of the
#   odometry's. Two of its bounds must outgrow the odometry's drift; the settings table shows
#   what happens when they do not.
# * Rates chosen by time stamps work on bursty, reversing stamps; fewer scans mean longer steps.
# * The thesis's "about 40 cm after 1 minute" has no exact counterpart here; the relations of
#   half a minute to five minutes are the nearest, measured on different scanners, buildings and
#   references, and the goals table above says which of the goals the current code meets.
