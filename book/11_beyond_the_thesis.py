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

# %% tags=["parameters"]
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
WORKERS = 2
RESULTS_DIR = "../build/full/results"

# %%
import concurrent.futures
import dataclasses
import math
import time

import matplotlib.pyplot as plt
import matplotlib.ticker as ticker
import numpy as np
import pandas as pd
from IPython.display import Markdown, display

from ladar_core.evaluation.experiments import (
    THESIS_ODOMETRY,
    Trial,
    final_errors,
    heading_failures,
    summarize,
    sweep,
)
from ladar_core.evaluation.metrics import relation_errors
from ladar_core.evaluation.results import write_results
from ladar_core.io import datasets, read_carmen
from ladar_core.io.relations import read_relations
from ladar_core.matchers import MATCHERS, make_matcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.plotting import use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import builtin_trajectory
from ladar_core.vehicle import builtin_profile

use_book_style()
chapter_start = time.perf_counter()
results = {"seed": SEED, "quick": QUICK, "matchers": list(MATCHERS)}
seeds = 1 if QUICK else SEEDS
hallway_seeds = 1 if QUICK else HALLWAY_SEEDS
ablation_seeds = 1 if QUICK else ABLATION_SEEDS
duration = QUICK_DURATION if QUICK else None
hallway_duration = QUICK_HALLWAY_DURATION if QUICK else None
ablation_scenes = ("profile1",) if QUICK else ("profile1", "profile3")
log_scans = QUICK_LOG_SCANS if QUICK else LOG_SCANS
ablation_log_scans = QUICK_LOG_SCANS if QUICK else ABLATION_LOG_SCANS
SHORT_SPAN = 10.0  # seconds: the relations that measure how well each step is matched
LABELS = {
    "thesis": "thesis-exact",
    "histogram": "improved histogram",
    "icp": "ICP point-to-plane",
    "icp-point": "ICP point-to-point",
    "lines": "line features",
}
matchers = list(MATCHERS)  # whatever is registered when the chapter runs
MARKERS = ("o", "s", "^", "v", "D", "P", "X")
print("matchers:", ", ".join(matchers))


def simulated_filter(matcher: str) -> int:
    """The thesis's filter for its own matcher on simulated flights; the others take none."""
    return 10 if matcher == "thesis" else 0


def timed_odometry(scans, matcher, config) -> tuple[float, float]:
    """Run the odometry with a clock on every scan of its first pass.

    Returns the median milliseconds of one scan of the first pass, and the milliseconds per
    scan of the whole run (every de-skewing pass included).
    """
    matcher.match(scans[0], scans[1])  # warm-up: imports (Open3D) and caches
    stamps = []
    start = time.perf_counter()
    result = run_odometry(
        scans, matcher, config, progress=lambda _: stamps.append(time.perf_counter())
    )
    total = time.perf_counter() - start
    return 1e3 * float(np.median(np.diff(stamps))), 1e3 * total / result.indices.size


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
# The trials run in two worker processes (`experiments.sweep` on a
# `concurrent.futures.ProcessPoolExecutor`) with common random numbers: trial *i* of every
# setting sees the same noise draws, so that differences between matchers are not blurred by
# different noise. Each trial is cached under `build/cache/experiments`, keyed by its settings
# and the package's sources.

# %%
SCENES = {
    "profile1": ("ANT-like room, Profile 1", Trial(scene="ant", trajectory="profile1")),
    "profile3": ("ANT-like room, Profile 3", Trial(scene="ant", trajectory="profile3")),
    "hallway": ("hallway, 1 m/s walk", Trial(scene="hallway", trajectory="hallway-walk")),
}


def simulated(scene: str, matcher: str, label: str, **changes) -> Trial:
    """One setting of a scene: 2 cm, 10 Hz, the matcher with its filter, and any changes."""
    base = SCENES[scene][1]
    return dataclasses.replace(
        base,
        noise=0.02,
        rate=10.0,
        matcher=matcher,
        filter_setting=simulated_filter(matcher),
        duration=hallway_duration if scene == "hallway" else duration,
        label=label,
        **changes,
    )


table_trials = [simulated(s, m, f"{s}|{m}") for s in ("profile1", "profile3") for m in matchers]
# The thesis appears to have simulated snapshot scans, every beam from one pose (see
# `Trial.in_scan_motion`): its matcher once more that way, for the comparison with its numbers.
snapshot_trials = [
    simulated(s, "thesis", f"{s}|thesis-snapshot", in_scan_motion=False)
    for s in ("profile1", "profile3")
]
hallway_trials = [simulated("hallway", m, f"hallway|{m}") for m in matchers]

# %% [markdown]
# ### The ablation variants
#
# The improved histogram matcher differs from the thesis's in five ways inside the matcher
# (`ladar_core/matchers/histogram.py`) and in six in the odometry around it
# (`ladar_core/navigation/odometry.py`). Each variant below switches one of them off with a
# setting that exists; where an improvement has no switch, the table says so rather than the
# library being changed for this chapter.

# %%
INF = math.inf


def changed_settings(config: OdometryConfig) -> str:
    """The fields of an odometry config that differ from the defaults, as name=value."""
    default = OdometryConfig()
    return ", ".join(
        f"{f.name}={getattr(config, f.name)!r}"
        for f in dataclasses.fields(OdometryConfig)
        if getattr(config, f.name) != getattr(default, f.name)
    )


ABLATION = {
    # key: (what is switched off, matcher settings, odometry settings, runs on real logs)
    "full": ("nothing: the improved matcher as it is", {}, OdometryConfig(), True),
    "short_fits": (
        "line-fit directions: fits over 2 neighbours a side (not 5), no linearity gate",
        {"half_window": 2, "min_linearity": 0.0},
        OdometryConfig(),
        True,
    ),
    "no_smoothing": (
        "smoothing of the angle and distance correlations (soft binning stays: no switch)",
        {"angle_smoothing_deg": 0.0, "distance_smoothing": 0.0},
        OdometryConfig(),
        True,
    ),
    "no_rotation_window": (
        "the rotation window: all turns searched (the translation window has no switch)",
        {"max_rotation_deg": 180.0},
        OdometryConfig(),
        True,
    ),
    "no_axis_evidence": (
        "per-axis evidence: every line point counts for both translation axes",
        {"across_tolerance_deg": 0.0},
        OdometryConfig(),
        True,
    ),
    "no_refine": ("point-to-line refinement", {"refine": False}, OdometryConfig(), True),
    "no_keyframes": (
        "keyframes: every scan against the one before",
        {},
        OdometryConfig(keyframes=False),
        True,
    ),
    "no_prediction": (
        "prediction: the search centred on zero motion",
        {},
        OdometryConfig(predict=False),
        True,
    ),
    "last_step_prediction": (
        "the prediction's smoothing: the last step alone, not the mean of the last two",
        {},
        OdometryConfig(prediction_steps=1),
        True,
    ),
    "no_prediction_weight": (
        "the prediction's weight on the peaks (windows still centred on it)",
        {},
        OdometryConfig(prediction_sigma=INF, prediction_sigma_rotation_deg=INF),
        True,
    ),
    "no_deskew": (
        "de-skewing of the in-scan motion",
        {},
        OdometryConfig(deskew_passes=0),
        False,  # CARMEN logs record no sweep time: nothing to de-skew, the run is the full one
    ),
    "no_revisits": (
        "keyframe revisits: a new keyframe whenever one is due",
        {},
        OdometryConfig(revisit="never"),
        False,  # half-circle scans revisit no keyframes by default: the run is the full one
    ),
    "thesis_odometry": (
        "all six odometry improvements (the thesis's odometry, improved matcher)",
        {},
        THESIS_ODOMETRY,
        True,
    ),
}
NAMES = {  # what each variant switches off, in a few words
    "short_fits": "the line-fit directions",
    "no_smoothing": "the smoothing",
    "no_rotation_window": "the rotation window",
    "no_axis_evidence": "the per-axis evidence",
    "no_refine": "the refinement",
    "no_keyframes": "the keyframes",
    "no_prediction": "the prediction",
    "last_step_prediction": "the prediction's smoothing",
    "no_prediction_weight": "the prediction's weight",
    "no_deskew": "the de-skewing",
    "no_revisits": "the keyframe revisits",
    "thesis_odometry": "all the odometry's improvements",
}
ablation_trials = [
    simulated(
        s,
        "histogram",
        f"{s}|{key}",
        matcher_settings=settings,
        # The default odometry as None, so that the full variant is the table's trial (cached).
        odometry=None if config == OdometryConfig() else config,
    )
    for s in ablation_scenes
    for key, (_, settings, config, _) in ABLATION.items()
]
pd.DataFrame(
    [
        [key, text, settings or "—", changed_settings(config) or "—"]
        for key, (text, settings, config, _) in ABLATION.items()
    ],
    columns=["variant", "switched off", "matcher settings", "odometry settings"],
).set_index("variant")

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
# The Intel Research Lab and ACES logs (180° at 1°, 180 beams, SICK LMS) with the reference
# relations of Kümmerle et al. (2009), as in chapter 10. Each matcher runs over the first
# `LOG_SCANS` scans of each log (in quick mode `QUICK_LOG_SCANS`) and is scored on the relations
# whose two scans both lie in that prefix and that span at most 10 s. The ablation's variants run
# on the Intel prefix the same way. The whole logs, scored on every relation, are chapter 10's
# business.

# %%
LOGS = {"intel": "Intel Research Lab", "aces": "ACES building"}


def load_log(name: str):
    """The log's scans and relations, or None when the files cannot be found or fetched."""
    try:
        log = read_carmen(datasets.fetch(f"radish/{name}.clf.bz2"))
        relations = read_relations(datasets.fetch(f"radish/{name}.relations"))
    except datasets.DataNotFoundError as exc:
        print(f"{LOGS[name]}: skipped ({exc})")
        return None
    return log, relations


def log_settings(matcher: str):
    """Filter 15 and the thesis's odometry for the thesis's matcher; defaults for the others."""
    if matcher == "thesis":
        return {"filter_setting": 15}, THESIS_ODOMETRY
    return {}, OdometryConfig()


def scored_run(scans, relations, matcher, config) -> dict:
    """One estimate scored on the relations of up to 10 s within the scans, and its failures."""
    result = run_odometry(scans, matcher, config)
    short = relation_errors(result.times, result.poses, relations).within(SHORT_SPAN).summary()
    n = result.indices.size
    return {
        "translation_m": short["translation_mean_m"],
        "translation_std_m": short["translation_std_m"],
        "rotation_deg": short["rotation_mean_deg"],
        "rotation_std_deg": short["rotation_std_deg"],
        "relations": short["relations"],
        "scans": n,
        "unusable": result.n_unusable,
        "unusable_share": result.n_unusable / n,
        "degenerate_share": result.n_degenerate / n,
    }


def log_run(name: str, matcher: str, settings: dict, config: OdometryConfig, n_scans: int):
    """:func:`scored_run` of a matcher on the first ``n_scans`` scans of a log read below (run
    in a worker process, which has the logs from its parent)."""
    log, relations = data[name]
    scans = log.scans[: min(n_scans, len(log))]
    return scored_run(scans, relations, make_matcher(matcher, **settings), config)


data = {name: loaded for name in LOGS if (loaded := load_log(name)) is not None}

# %% [markdown]
# The runs on the logs and the simulated trials share one pool of two worker processes, forked
# from this one now that the logs are read and the profiles replayed (the workers inherit both).
# The runs on the logs are handed to it first, then the sweeps of trials (from two threads of
# this process: the table's and then the ablation's in one, the hallway's in the other); the next
# cells collect them.

# %%
started = time.perf_counter()
builtin_profile("profile1")  # replays the four profiles once (5 s); forked workers inherit them
pool = concurrent.futures.ProcessPoolExecutor(WORKERS)
# Start both workers from this thread, before any other thread exists (they are forked).
list(pool.map(abs, range(WORKERS)))
real_jobs = {
    (name, m): pool.submit(log_run, name, m, *log_settings(m), log_scans)
    for name in data
    for m in matchers
}
ablation_jobs = {}
if "intel" in data:
    n_intel = len(data["intel"][0])
    for key, (_, settings, config, on_logs) in ABLATION.items():
        same_run = key == "full" and min(ablation_log_scans, n_intel) == min(log_scans, n_intel)
        if on_logs and not same_run:  # the full variant is the table's run when the prefixes match
            job = pool.submit(log_run, "intel", "histogram", settings, config, ablation_log_scans)
            ablation_jobs[key] = job
common = {"root_seed": SEED, "executor": pool, "common_seeds": True, "progress": False}


def table_then_ablation():
    """The table's sweep, then the ablation's: its full variant is the table's trial of the
    improved matcher, which the second sweep reads back from the cache instead of running again."""
    table = sweep(table_trials + snapshot_trials, trials_per_setting=seeds, **common)
    return table, sweep(ablation_trials, trials_per_setting=ablation_seeds, **common)


background = concurrent.futures.ThreadPoolExecutor(2)
simulations = background.submit(table_then_ablation)
hallway_sweep = background.submit(sweep, hallway_trials, trials_per_setting=hallway_seeds, **common)

# %%
real = {name: {m: real_jobs[name, m].result() for m in matchers} for name in data}
ablation_real = {}
if "intel" in data:
    for key in ABLATION:
        if key in ablation_jobs:
            ablation_real[key] = ablation_jobs[key].result()
        elif key == "full":
            ablation_real[key] = real["intel"]["histogram"]  # the same run
results["timings"] = {"real_s": time.perf_counter() - started}
print(
    f"real logs and the ablation on Intel: {results['timings']['real_s']:.0f} s on {WORKERS} "
    "processes"
)

# %% [markdown]
# The simulated trials, collected (cached ones come back at once):

# %%
(runs, ablation_runs), hallway_runs = simulations.result(), hallway_sweep.result()
sweeps = (runs, hallway_runs, ablation_runs)
background.shutdown()
pool.shutdown()
results["timings"].update(
    pool_s=time.perf_counter() - started,
    trials=sum(f.attrs["trials"] for f in sweeps),
    trials_computed=sum(f.attrs["computed"] for f in sweeps),
    trials_cached=sum(f.attrs["cached"] for f in sweeps),
)
t = results["timings"]
print(
    f"{t['trials']} simulated trials ({t['trials_computed']} computed, {t['trials_cached']} from "
    f"the cache) and the runs on the real logs: {t['pool_s']:.0f} s on {WORKERS} processes"
)


# %%
def drift_by_label(frame: pd.DataFrame) -> dict:
    """Per setting (label): drift per minute, failures and the trials behind them."""
    per_trial, over = final_errors(frame, by=["label"])
    per_trial = per_trial.set_index(["label", "replicate"])
    counts = frame.groupby(["label", "replicate"]).agg(
        scans=("usable", "size"), degenerate=("degenerate", "sum")
    )
    per_trial = per_trial.join(counts)
    wrong_turns = heading_failures(frame, by=["label"]).groupby("label")["failed"].sum()
    out = {}
    for row in over.itertuples():
        trials = per_trial.loc[row.label]
        out[row.label] = {
            "wrong_turn_trials": int(wrong_turns[row.label]),
            "trials": int(row.trials),
            "duration_s": 60.0 * row.duration_min,
            "drift_cm_per_min": 100.0 * row.epos_per_min_mean,
            "drift_cm_per_min_std": 100.0 * float(trials["epos_per_min"].std()),
            "heading_drift_deg_per_min": math.degrees(row.eheading_per_min_mean),
            "heading_drift_deg_per_min_std": math.degrees(float(trials["eheading_per_min"].std())),
            "final_error_cm": 100.0 * row.epos_abs_mean,
            "unusable": float(trials["unusable"].mean()),
            "unusable_share": float(trials["unusable"].sum() / trials["scans"].sum()),
            "degenerate_share": float(trials["degenerate"].sum() / trials["scans"].sum()),
            "scans": float(trials["scans"].mean()),
        }
    return out


drift = drift_by_label(pd.concat(sweeps, ignore_index=True))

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
timing_seconds = QUICK_TIMING_SECONDS if QUICK else TIMING_SECONDS
timing_scans = QUICK_TIMING_SCANS if QUICK else TIMING_SCANS
ld_oem = get_sensor("ld-oem-1000")
timing_sets = {}
for key, (scene_name, trajectory_name) in {
    "ant": ("ant", "ant-loop"),
    "hallway": ("hallway", "hallway-walk"),
}.items():
    trajectory = builtin_trajectory(trajectory_name)
    trajectory = trajectory.resample(trajectory.times[trajectory.times <= timing_seconds])
    rng = np.random.default_rng([SEED, 11])
    sim = simulate_run(builtin_scene(scene_name), trajectory, ld_oem, noise_sigma=0.02, rng=rng)
    timing_sets[key] = (sim.scans, True)
for name, (log, _) in data.items():
    timing_sets[name] = (log.scans[:timing_scans], False)
speed = {}
for key, (scans, simulated_scans) in timing_sets.items():
    speed[key] = {}
    for m in matchers:
        if simulated_scans:
            settings = {"filter_setting": simulated_filter(m)} if m == "thesis" else {}
            config = THESIS_ODOMETRY if m == "thesis" else OdometryConfig()
        else:
            settings, config = log_settings(m)
        median_ms, all_ms = timed_odometry(scans, make_matcher(m, **settings), config)
        speed[key][m] = {"median_ms": median_ms, "ms_per_scan_all_passes": all_ms}
results["speed"] = speed
pd.DataFrame(
    {
        (key, column): {LABELS.get(m, m): rec[m][field] for m in matchers}
        for key, rec in speed.items()
        for column, field in (("median", "median_ms"), ("all passes", "ms_per_scan_all_passes"))
    }
).round(2)

# %% [markdown]
# ## Every matcher on every scene and log


# %%
def mean_sd(mean: float, sd: float, digits: int, unit: str) -> str:
    """``mean ± sd unit``, without the ± when there is no spread to show (one trial)."""
    spread = f" ± {sd:.{digits}f}" if sd is not None and math.isfinite(sd) else ""
    return f"{mean:.{digits}f}{spread} {unit}"


rows, records = [], {}
for scene, (scene_label, _) in SCENES.items():
    timing = speed["hallway" if scene == "hallway" else "ant"]
    records[scene] = {}
    for m in matchers:
        rec = {**drift[f"{scene}|{m}"], **timing[m]}
        records[scene][m] = rec
        rows.append(
            [
                f"{scene_label} ({rec['trials']} × {rec['duration_s']:.0f} s)",
                LABELS.get(m, m),
                mean_sd(rec["drift_cm_per_min"], rec["drift_cm_per_min_std"], 1, "cm/min"),
                mean_sd(
                    rec["heading_drift_deg_per_min"],
                    rec["heading_drift_deg_per_min_std"],
                    2,
                    "°/min",
                ),
                f"{rec['median_ms']:.2f}",
                f"{rec['unusable']:.0f} ({100 * rec['unusable_share']:.1f} %)",
                f"{100 * rec['degenerate_share']:.1f} %",
                f"{rec['wrong_turn_trials']} of {rec['trials']}",
            ]
        )
for name, estimates in real.items():
    records[name] = {}
    for m in matchers:
        rec = {**estimates[m], **speed[name][m]}
        records[name][m] = rec
        rows.append(
            [
                f"{LOGS[name]} ({rec['scans']} scans, {rec['relations']} relations)",
                LABELS.get(m, m),
                mean_sd(100 * rec["translation_m"], 100 * rec["translation_std_m"], 1, "cm"),
                mean_sd(rec["rotation_deg"], rec["rotation_std_deg"], 2, "°"),
                f"{rec['median_ms']:.2f}",
                f"{rec['unusable']} ({100 * rec['unusable_share']:.1f} %)",
                f"{100 * rec['degenerate_share']:.1f} %",
                "—",
            ]
        )
results["table"] = records
table = pd.DataFrame(
    rows,
    columns=[
        "scene or log",
        "matcher",
        "position: drift / relation error",
        "heading: drift / relation error",
        "ms per scan (median)",
        "unusable matches",
        "degenerate",
        "trials with a wrong turn",
    ],
).set_index(["scene or log", "matcher"])
table

# %% [markdown]
# Read the table by blocks. On the simulated flights the accuracy is the final error divided by
# the flight's minutes (mean ± σ over the trials); on the logs it is the mean ± σ error of the
# relations of up to 10 s (each at most a few metres of travel), so the two blocks are not on
# one scale. The unusable count is per trial (simulations) or per log prefix; the degenerate
# share is of all scans; a wrong turn is a trial whose heading error passed 90° at some scan
# (`experiments.heading_failures`: a quarter or half turn picked from a look-alike peak).
#
# Only the improved histogram and the line matcher report degeneracy at all: the thesis-exact
# matcher and ICP have no such test. In the hallway none of them can measure the motion along
# the walls once the far end is out of sight, and each fails in its own way: the thesis-exact
# matcher, searching around zero motion, finds the vehicle standing still (its drift is the
# walking speed, 60 m/min); ICP slides along the walls; the improved histogram and the line
# matcher flag the axis and hold it at the constant-velocity prediction, which keeps them
# nearer the truth without making them right.

# %%
fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
panels = [
    ("profile1", "drift_cm_per_min", "position drift (cm/min)", "Profile 1, 2 cm, 10 Hz"),
    ("profile3", "drift_cm_per_min", "position drift (cm/min)", "Profile 3, 2 cm, 10 Hz"),
    ("intel", "translation_m", "relation error ≤ 10 s (cm)", "Intel log prefix"),
]
for ax, (key, field, ylabel, title) in zip(axes, panels, strict=True):
    if key not in records:
        ax.set_axis_off()
        continue
    for i, m in enumerate(matchers):
        rec = records[key][m]
        value = rec[field] * (100.0 if field == "translation_m" else 1.0)
        ax.plot(rec["median_ms"], value, MARKERS[i % len(MARKERS)], color=f"C{i}", markersize=9)
        ax.plot([], [], MARKERS[i % len(MARKERS)], color=f"C{i}", label=LABELS.get(m, m))
    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_minor_locator(ticker.LogLocator(subs=(2.0, 5.0)))
        axis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        axis.set_minor_formatter(ticker.FormatStrFormatter("%g"))
    ax.tick_params(axis="both", which="minor", labelsize=8)
    ax.set_xlabel("time per scan, median (ms)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
axes[-1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
fig.suptitle("Accuracy against speed: lower is more accurate, further left is faster")
fig.tight_layout()
plt.show()

# %% [markdown]
# Look at the lower left of each panel: that is where a matcher is both fast and accurate. The
# thesis-exact matcher is the fastest on the flights (on the logs' 180-point scans the ICP
# matchers are about as fast) and the least accurate, by two orders of magnitude or more on the
# flights and several times on the log. Point-to-point ICP drifts tens of centimetres a minute on
# the flights: it pulls each point to a point of the other scan's sampled wall, not to the wall.
# The improved histogram matcher, point-to-plane ICP and the line matcher share the bottom of the
# flight panels, within a factor of five of one another at half a millisecond to two milliseconds
# per scan; on the log's 180° scans at 1° the line matcher falls back and declines more matches
# (the table's unusable column).

# %%
bands = summarize(runs, by=["label"])
fig, ax = plt.subplots(figsize=(9, 4.2))
for i, m in enumerate(matchers):
    part = bands[bands["label"] == f"profile3|{m}"]
    ax.plot(part["time"], 100 * part["epos_mean"], color=f"C{i}", label=LABELS.get(m, m))
ax.set_yscale("log")
ax.set_ylim(0.05, None)  # the first scans are exact: no error to draw on a log scale
ax.set_xlabel("time since the first scan (s)")
ax.set_ylabel("position error, mean over trials (cm)")
ax.set_title("Profile 3: position error along the flight, every matcher")
ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
plt.show()

# %% [markdown]
# Look at how early each curve leaves the bottom of the plot. The thesis-exact matcher's error
# grows from the first seconds, in steps where single matches go wrong, and by metres once a
# trial has picked a wrong turn; point-to-point ICP grows steadily; the other three stay at
# centimetres, the improved histogram matcher with a rise where the flight turns into the
# hallway (about 18 s into the full flight) that its keyframe revisits take back on the way home
# through the room.

# %% [markdown]
# ## The ablation: each improvement switched off in turn
#
# Each variant runs on Profile 1 and Profile 3 (2 cm, 10 Hz; in quick mode on Profile 1 only)
# and on the Intel prefix, scored as above; the ratios are to the full improved matcher on the
# same runs (same noise draws, same scans). A ratio above 1 is what the improvement was worth;
# about 1, it did nothing on these runs; below 1, the run was better without it.

# %%
WHERE = {s: SCENES[s][0].split(", ")[-1] for s in ablation_scenes} | {"intel": "Intel"}
ablation = {}
for key in ABLATION:
    ablation[key] = {s: drift[f"{s}|{key}"] for s in ablation_scenes}
    if key in ablation_real:
        ablation[key]["intel"] = ablation_real[key]
full = ablation["full"]


def worth(key: str, where: str) -> float:
    """Error of a variant over the full matcher's: drift on a flight, relation error on Intel."""
    field = "translation_m" if where == "intel" else "drift_cm_per_min"
    return ablation[key][where][field] / full[where][field]


NOT_ON_LOGS = {  # why a variant is the full run on the log
    "no_deskew": "no sweep time in the log",
    "no_revisits": "half-circle scans: no revisits by default",
}
cells = {}
for key, rec in ablation.items():
    row = {"switched off": ABLATION[key][0]}
    for where, label in WHERE.items():
        if where not in rec:
            row[f"{label} error"], row[f"{label} × full"] = f"— ({NOT_ON_LOGS[key]})", ""
        elif where == "intel":
            r = rec[where]
            row[f"{label} error"] = f"{100 * r['translation_m']:.2f} cm, {r['rotation_deg']:.3f} °"
            row[f"{label} × full"] = f"× {worth(key, where):.2f}"
        else:
            r = rec[where]
            row[f"{label} error"] = (
                f"{r['drift_cm_per_min']:.1f} cm/min, {r['heading_drift_deg_per_min']:.2f} °/min"
            )
            row[f"{label} × full"] = f"× {worth(key, where):.2f}"
    cells[key] = row
results["ablation"] = ablation
results["ablation_settings"] = {
    key: {"off": text, "matcher": settings, "odometry": changed_settings(config)}
    for key, (text, settings, config, _) in ABLATION.items()
}
pd.DataFrame.from_dict(cells, orient="index")

# %%
fig, ax = plt.subplots(figsize=(9, 5.5))
variants = [k for k in ABLATION if k != "full"]
y = np.arange(len(variants))
present = [w for w in WHERE if w in full]
height = 0.8 / len(present)
for j, where in enumerate(present):
    ratios = [worth(k, where) if where in ablation[k] else np.nan for k in variants]
    label = "Intel relation error ≤ 10 s" if where == "intel" else f"{WHERE[where]} drift"
    offset = (j - (len(present) - 1) / 2) * height
    ax.barh(y + offset, ratios, height=height, color=f"C{j}", label=label)
ax.axvline(1.0, color="k", linewidth=0.8)
ax.set_xscale("log")
ax.set_yticks(y, variants)
ax.invert_yaxis()
ax.set_xlabel("error with the improvement switched off ÷ error of the full matcher")
ax.set_title("What each improvement is worth (right of the line: it helps)")
ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
plt.show()

# %% [markdown]
# Look at the bars that reach far to the right: those improvements carry the matcher. Bars at
# the line are improvements these runs never needed; bars to its left mark runs that went
# better without one, which the text below names.

# %%
for title, test in (
    ("Worth more than a factor 2 on", lambda r: r > 2.0),
    ("Within 10 % either way on", lambda r: 0.9 <= r <= 1.1),
    ("Better without it (by more than 10 %) on", lambda r: r < 0.9),
):
    print(title + ":")
    for key in variants:
        chosen = [
            f"{WHERE[w]} (× {worth(key, w):.2f})"
            for w in present
            if w in ablation[key] and test(worth(key, w))
        ]
        if chosen:
            print(f"  {key}: {', '.join(chosen)}")

# %% [markdown]
# ## Set against the thesis's own numbers
#
# This chapter goes beyond the thesis, so few of its numbers have a counterpart in the thesis.
# Three do, roughly: the thesis's drift on its four-minute extended run (Fig 4.13), its error
# after a minute of the real cart run (Fig 4.19–4.22), and its speed (section 4.2.2).

# %%
p1, p3 = records["profile1"], records["profile3"]
snap1, snap3 = drift["profile1|thesis-snapshot"], drift["profile3|thesis-snapshot"]
results["thesis_snapshot"] = {"profile1": snap1, "profile3": snap3}
context = pd.DataFrame(
    [
        [
            "drift, simulated, 2 cm, 10 Hz (Fig 4.13)",
            "about 10 cm/min per axis (±15), 1 °/min heading (P1+P3+P1+P3, 3 min 56 s)",
            f"thesis-exact: {p1['thesis']['drift_cm_per_min']:.0f} / "
            f"{p3['thesis']['drift_cm_per_min']:.0f} cm/min, "
            f"{p1['thesis']['heading_drift_deg_per_min']:.1f} / "
            f"{p3['thesis']['heading_drift_deg_per_min']:.1f} °/min (P1 / P3); snapshot scans "
            f"{snap1['drift_cm_per_min']:.0f} / {snap3['drift_cm_per_min']:.0f} cm/min; improved "
            f"{p1['histogram']['drift_cm_per_min']:.1f} / "
            f"{p3['histogram']['drift_cm_per_min']:.1f} cm/min",
            "ours is the position error per minute of one flight, not per axis of the extended "
            "run; the in-scan motion of real scanning, which the thesis's simulation appears to "
            "have left out, is part of the gap (snapshot scans give the smaller numbers); on "
            f"Profile 3 the thesis-exact matcher also picks a wrong turn in "
            f"{p3['thesis']['wrong_turn_trials']} of {p3['thesis']['trials']} trials "
            f"({snap3['wrong_turn_trials']} with snapshot scans). The chapters on Fig 4.3–4.13 "
            "look at the rest",
        ],
        [
            "real data (Fig 4.19–4.22)",
            "about 40 cm after 1 minute (10 Hz, filter 15, total station)",
            (
                f"Intel, relations ≤ 10 s: thesis-exact "
                f"{100 * real['intel']['thesis']['translation_m']:.1f} cm, improved "
                f"{100 * real['intel']['histogram']['translation_m']:.1f} cm"
                if "intel" in real
                else "Intel log not available"
            ),
            "different scanner, building and reference; a relation error over ≤ 10 s is a "
            "local error, not the thesis's error after a minute",
        ],
        [
            "speed (sec 4.2.2)",
            "MATLAB did not reach 10 Hz (over 100 ms per scan)",
            f"thesis-exact {speed['ant']['thesis']['median_ms']:.2f} ms, improved "
            f"{speed['ant']['histogram']['median_ms']:.2f} ms per simulated scan (median)",
            "NumPy FFTs against MATLAB with a live display",
        ],
    ],
    columns=["quantity", "thesis", "ours", "why they differ"],
)
context

# %%
results["timings"]["chapter_s"] = time.perf_counter() - chapter_start
print(f"chapter ran in {results['timings']['chapter_s']:.0f} s")
write_results(RESULTS_DIR, "11_beyond_the_thesis", results)

# %% [markdown]
# ## Recap
#
# The numbers below are this run's (quick mode: shorter flights, one trial, short log prefixes).


# %% tags=["remove-input"]
def drift_text(m: str) -> str:
    return " / ".join(f"{records[s][m]['drift_cm_per_min']:.1f}" for s in ("profile1", "profile3"))


flight_matchers = [m for m in ("histogram", "icp", "lines") if m in matchers]
thesis_runs = [records[s]["thesis"] for s in ("profile1", "profile3")]
wrong = sum(r["wrong_turn_trials"] for r in thesis_runs)
bullets = [
    "On the simulated flights (Profile 1 / Profile 3, cm/min) the improved histogram matcher, "
    "point-to-plane ICP and the line matcher drift "
    + ", ".join(f"{drift_text(m)} ({LABELS[m]})" for m in flight_matchers)
    + f"; the thesis-exact matcher {drift_text('thesis')}, with {wrong} of its "
    f"{sum(r['trials'] for r in thesis_runs)} trials picking a wrong turn somewhere.",
]
for name in real:
    best = min(real[name], key=lambda m: real[name][m]["translation_m"])
    bullets.append(
        f"On the {LOGS[name]} log's relations of up to 10 s the most accurate is the "
        f"{LABELS.get(best, best)} matcher ({100 * real[name][best]['translation_m']:.1f} cm, "
        f"{real[name][best]['rotation_deg']:.2f}°), against "
        f"{100 * real[name]['thesis']['translation_m']:.1f} cm for the thesis-exact one."
    )
fastest = min(matchers, key=lambda m: speed["ant"][m]["median_ms"])
slowest = max(matchers, key=lambda m: speed["ant"][m]["median_ms"])
bullets.append(
    f"Every matcher is far below the thesis's 100 ms per scan: from "
    f"{speed['ant'][fastest]['median_ms']:.2f} ms ({LABELS.get(fastest, fastest)}) to "
    f"{speed['ant'][slowest]['median_ms']:.2f} ms ({LABELS.get(slowest, slowest)}) per 720-beam "
    "scan, and the default odometry's two de-skewing passes about triple that."
)
hall = records["hallway"]
bullets.append(
    f"In the hallway the improved histogram matcher flags "
    f"{100 * hall['histogram']['degenerate_share']:.0f} % of its matches degenerate and drifts "
    f"{hall['histogram']['drift_cm_per_min']:.0f} cm/min, the line matcher "
    f"{hall['lines']['drift_cm_per_min']:.0f}; the thesis-exact matcher, which sees no motion "
    f"along the walls, {hall['thesis']['drift_cm_per_min']:.0f} and point-to-plane ICP "
    f"{hall['icp']['drift_cm_per_min']:.0f}."
    if "lines" in hall and "icp" in hall
    else "The hallway walk is in the table above."
)
single = [k for k in variants if k != "thesis_odometry"]  # one improvement each
mean_worth = {  # geometric mean of the ratios over the runs
    k: float(np.exp(np.mean([np.log(worth(k, w)) for w in present if w in ablation[k]])))
    for k in single
}
ranked = sorted(single, key=mean_worth.get, reverse=True)
idle = [k for k in single if all(0.9 <= worth(k, w) <= 1.1 for w in present if w in ablation[k])]
bullets.append(
    "Switched off one at a time, the improvements worth most here are "
    + ", ".join(f"{NAMES[k]} (× {mean_worth[k]:.1f}, geometric mean)" for k in ranked[:3])
    + ("; " + " and ".join(NAMES[k] for k in idle) + " changed nothing" if idle else "")
    + ". Three have no switch (the five points a line fit needs, the soft binning, the width of "
    "the translation window); the variants go as near as the settings allow."
)
display(Markdown("\n".join(f"* {b}" for b in bullets)))
