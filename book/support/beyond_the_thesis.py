"""Chapter 11 (beyond the thesis): the settings of every matcher's runs, the ablation's variants,
the runs on the real logs, the speed measurement, and the chapter's tables and figures.

The chapter states each experiment in a few lines; this module holds what those lines call.
:func:`log_run` is the function the chapter hands to :func:`ladar_core.evaluation.jobs.start_jobs`:
it runs in worker processes forked after :func:`load_logs` has read the logs, so the workers find
them in this module's cache instead of reading them again.
"""

from __future__ import annotations

import dataclasses
import math
import time
from functools import cache

import matplotlib.pyplot as plt
import matplotlib.ticker as ticker
import numpy as np
import pandas as pd

from ladar_core.evaluation.experiments import (
    THESIS_ODOMETRY,
    Trial,
    final_errors,
    heading_failures,
    summarize,
)
from ladar_core.evaluation.metrics import relation_errors
from ladar_core.evaluation.results import format_mean_sd
from ladar_core.io import datasets, read_carmen
from ladar_core.io.relations import read_relations
from ladar_core.matchers import make_matcher
from ladar_core.navigation.odometry import OdometryConfig, run_odometry
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import builtin_trajectory

__all__ = [
    "ABLATION",
    "LABELS",
    "LOGS",
    "NAMES",
    "SCENES",
    "SHORT_SPAN",
    "ablation_frame",
    "ablation_log_runs",
    "ablation_results",
    "ablation_settings",
    "ablation_trials",
    "ablation_verdicts",
    "changed_settings",
    "context_frame",
    "drift_by_label",
    "flight_trials",
    "geometric_worth",
    "load_logs",
    "log_jobs",
    "log_run",
    "log_settings",
    "matcher_records",
    "matcher_table",
    "measure_speed",
    "plot_ablation",
    "plot_accuracy_speed",
    "plot_profile3",
    "prose_values",
    "scored_run",
    "simulated_filter",
    "simulated_trial",
    "speed_frame",
    "sweep_counts",
    "worth",
]

SHORT_SPAN = 10.0
"""Seconds: the reference relations that measure how well each step is matched."""

LABELS = {
    "thesis": "thesis-exact",
    "histogram": "improved histogram",
    "icp": "ICP point-to-plane",
    "icp-point": "ICP point-to-point",
    "lines": "line features",
}
LOGS = {"intel": "Intel Research Lab", "aces": "ACES building"}
SCENES = {
    "profile1": ("ANT-like room, Profile 1", Trial(scene="ant", trajectory="profile1")),
    "profile3": ("ANT-like room, Profile 3", Trial(scene="ant", trajectory="profile3")),
    "hallway": ("hallway, 1 m/s walk", Trial(scene="hallway", trajectory="hallway-walk")),
}
MARKERS = ("o", "s", "^", "v", "D", "P", "X")
_INF = math.inf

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
        OdometryConfig(prediction_sigma=_INF, prediction_sigma_rotation_deg=_INF),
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
"""The ablation's variants of the improved matcher, each switching one improvement off."""

NAMES = {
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
"""What each variant switches off, in a few words."""

_NOT_ON_LOGS = {
    "no_deskew": "no sweep time in the log",
    "no_revisits": "half-circle scans: no revisits by default",
}


def simulated_filter(matcher: str) -> int:
    """The moving-average filter of a matcher on the simulated flights.

    Parameters
    ----------
    matcher : str
        A registered matcher name.

    Returns
    -------
    int
        10 for the thesis's matcher (its recommendation, Fig 4.3 and 4.12); 0 for the others.
    """
    return 10 if matcher == "thesis" else 0


def simulated_trial(
    scene: str, matcher: str, label: str, *, duration=None, hallway_duration=None, **changes
) -> Trial:
    """One setting of a simulated scene: 2 cm of noise, 10 Hz, the matcher with its filter.

    Parameters
    ----------
    scene : str
        A key of :data:`SCENES`.
    matcher, label : str
        The matcher's name and the setting's label (``"scene|what"``).
    duration, hallway_duration : float, optional
        Seconds of the flights and of the hallway walk (None: the whole trajectory).
    **changes
        Further :class:`Trial` fields.

    Returns
    -------
    Trial
    """
    return dataclasses.replace(
        SCENES[scene][1],
        noise=0.02,
        rate=10.0,
        matcher=matcher,
        filter_setting=simulated_filter(matcher),
        duration=hallway_duration if scene == "hallway" else duration,
        label=label,
        **changes,
    )


def flight_trials(matchers, *, duration=None, hallway_duration=None):
    """The settings of the big table: every matcher on both profiles and on the hallway walk.

    Parameters
    ----------
    matchers : sequence of str
    duration, hallway_duration : float, optional
        As :func:`simulated_trial`.

    Returns
    -------
    table, snapshot, hallway : list of Trial
        Every matcher on Profile 1 and 3; the thesis's matcher on both with snapshot scans
        (every beam from one pose, as the thesis appears to have simulated); every matcher on
        the hallway walk.
    """
    kw = {"duration": duration, "hallway_duration": hallway_duration}
    profiles = ("profile1", "profile3")
    table = [simulated_trial(s, m, f"{s}|{m}", **kw) for s in profiles for m in matchers]
    snapshot = [
        simulated_trial(s, "thesis", f"{s}|thesis-snapshot", in_scan_motion=False, **kw)
        for s in profiles
    ]
    hallway = [simulated_trial("hallway", m, f"hallway|{m}", **kw) for m in matchers]
    return table, snapshot, hallway


def changed_settings(config: OdometryConfig) -> str:
    """The fields of an odometry config that differ from the defaults, as ``name=value``.

    Parameters
    ----------
    config : OdometryConfig

    Returns
    -------
    str
        Comma-separated; empty for the default config.
    """
    default = OdometryConfig()
    return ", ".join(
        f"{f.name}={getattr(config, f.name)!r}"
        for f in dataclasses.fields(OdometryConfig)
        if getattr(config, f.name) != getattr(default, f.name)
    )


def ablation_settings() -> tuple[pd.DataFrame, dict]:
    """The ablation's variants as a table and as the results' ``ablation_settings``.

    Returns
    -------
    frame : pandas.DataFrame
        One row per variant: what is switched off, its matcher and odometry settings.
    settings : dict
        Per variant ``{"off", "matcher", "odometry"}``.
    """
    frame = pd.DataFrame(
        [
            [key, text, settings or "—", changed_settings(config) or "—"]
            for key, (text, settings, config, _) in ABLATION.items()
        ],
        columns=["variant", "switched off", "matcher settings", "odometry settings"],
    ).set_index("variant")
    settings = {
        key: {"off": text, "matcher": matcher, "odometry": changed_settings(config)}
        for key, (text, matcher, config, _) in ABLATION.items()
    }
    return frame, settings


def ablation_trials(scenes, *, duration=None) -> list[Trial]:
    """Every ablation variant of the improved matcher on each of ``scenes``.

    The default odometry is given as None, so that the full variant is the table's trial (and
    comes from the cache).

    Parameters
    ----------
    scenes : sequence of str
        Keys of :data:`SCENES` (the profiles).
    duration : float, optional
        Seconds of each flight.

    Returns
    -------
    list of Trial
        Labelled ``"scene|variant"``.
    """
    return [
        simulated_trial(
            s,
            "histogram",
            f"{s}|{key}",
            duration=duration,
            matcher_settings=settings,
            odometry=None if config == OdometryConfig() else config,
        )
        for s in scenes
        for key, (_, settings, config, _) in ABLATION.items()
    ]


@cache
def _read_log(name: str):
    log = read_carmen(datasets.fetch(f"radish/{name}.clf.bz2"))
    relations = read_relations(datasets.fetch(f"radish/{name}.relations"))
    return log, relations


def load_logs(names=tuple(LOGS)) -> tuple[dict, dict]:
    """Read the real logs and their reference relations (kept for :func:`log_run`).

    Parameters
    ----------
    names : sequence of str
        Keys of :data:`LOGS`.

    Returns
    -------
    data : dict
        Per log found, ``(log, relations)``.
    skipped : dict
        Per log not found or not fetched, the reason.
    """
    data, skipped = {}, {}
    for name in names:
        try:
            data[name] = _read_log(name)
        except datasets.DataNotFoundError as exc:
            skipped[name] = str(exc)
    return data, skipped


def log_settings(matcher: str) -> tuple[dict, OdometryConfig]:
    """Matcher settings and odometry of a matcher on real scans.

    Parameters
    ----------
    matcher : str

    Returns
    -------
    settings : dict
        Filter 15 for the thesis's matcher (its best on the lab runs); none for the others.
    config : OdometryConfig
        The thesis's odometry for its matcher; the defaults for the others.
    """
    if matcher == "thesis":
        return {"filter_setting": 15}, THESIS_ODOMETRY
    return {}, OdometryConfig()


def scored_run(scans, relations, matcher, config: OdometryConfig) -> dict:
    """Run the odometry and score it on the relations of up to :data:`SHORT_SPAN` seconds.

    Parameters
    ----------
    scans : sequence of Scan
    relations : Relations
        The log's reference relations.
    matcher : Matcher
    config : OdometryConfig

    Returns
    -------
    dict
        Mean and σ of the translation (m) and rotation (deg) errors, the relations scored, the
        scans, the unusable matches and the unusable and degenerate shares.
    """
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


def log_run(item) -> dict:
    """:func:`scored_run` of one job on a log prefix (the function handed to the job runner).

    Parameters
    ----------
    item : tuple
        ``(log, matcher, matcher settings, odometry config, scans)``: the first ``scans`` scans
        of the log (read by :func:`load_logs`, or here when this process has not read it).

    Returns
    -------
    dict
        As :func:`scored_run`.
    """
    name, matcher, settings, config, n_scans = item
    log, relations = _read_log(name)
    scans = log.scans[: min(n_scans, len(log))]
    return scored_run(scans, relations, make_matcher(matcher, **settings), config)


def log_jobs(data: dict, matchers, log_scans: int, ablation_log_scans: int) -> dict:
    """The runs on the real logs: every matcher on every log, the ablation on Intel.

    Parameters
    ----------
    data : dict
        From :func:`load_logs`.
    matchers : sequence of str
    log_scans, ablation_log_scans : int
        Scans of each log's prefix for the table and for the ablation.

    Returns
    -------
    dict
        ``(log, matcher)`` or ``("ablation", variant)`` to a :func:`log_run` item. The full
        variant is left out when its prefix is the table's (the same run).
    """
    jobs = {(name, m): (name, m, *log_settings(m), log_scans) for name in data for m in matchers}
    if "intel" in data:
        n_intel = len(data["intel"][0])
        same = min(ablation_log_scans, n_intel) == min(log_scans, n_intel)
        for key, (_, settings, config, on_logs) in ABLATION.items():
            if on_logs and not (key == "full" and same):
                jobs["ablation", key] = ("intel", "histogram", settings, config, ablation_log_scans)
    return jobs


def drift_by_label(*frames: pd.DataFrame) -> dict:
    """Per setting (label) of simulated trials: drift per minute, failures, trials behind them.

    Parameters
    ----------
    *frames : pandas.DataFrame
        Per-scan rows of :func:`~ladar_core.evaluation.sweeps.sweep` (with ``label``), taken
        together.

    Returns
    -------
    dict
        Per label: ``wrong_turn_trials``, ``trials``, ``duration_s``, ``drift_cm_per_min`` (mean
        final position error per minute) and its σ over trials, the same for the heading
        (deg/min), ``final_error_cm``, ``unusable`` (per trial), ``unusable_share``,
        ``degenerate_share`` and ``scans`` (per trial).
    """
    frame = pd.concat(frames, ignore_index=True)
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


def sweep_counts(*frames: pd.DataFrame) -> dict:
    """The sweeps' trials in all, computed and read from the cache (from ``frame.attrs``).

    Returns
    -------
    dict
        ``trials``, ``trials_computed``, ``trials_cached`` (ints).
    """
    return {
        "trials": int(sum(f.attrs["trials"] for f in frames)),
        "trials_computed": int(sum(f.attrs["computed"] for f in frames)),
        "trials_cached": int(sum(f.attrs["cached"] for f in frames)),
    }


def ablation_log_runs(log_runs: dict, real: dict) -> dict:
    """The ablation's runs on Intel from the job results, the full one taken from the table's.

    Parameters
    ----------
    log_runs : dict
        :func:`log_jobs`'s keys to :func:`log_run`'s results.
    real : dict
        Per log and matcher, the table's results.

    Returns
    -------
    dict
        Per variant run on Intel, its :func:`scored_run` dict, in :data:`ABLATION`'s order.
    """
    out = {}
    for key in ABLATION:
        if ("ablation", key) in log_runs:
            out[key] = log_runs["ablation", key]
        elif key == "full" and "intel" in real:
            out[key] = real["intel"]["histogram"]  # the same run
    return out


def _timed_odometry(scans, matcher, config) -> tuple[float, float]:
    """Median ms of one scan of the odometry's first pass, and ms per scan of the whole run."""
    matcher.match(scans[0], scans[1])  # warm-up: imports (Open3D) and caches
    stamps = []
    start = time.perf_counter()
    result = run_odometry(
        scans, matcher, config, progress=lambda _: stamps.append(time.perf_counter())
    )
    total = time.perf_counter() - start
    return 1e3 * float(np.median(np.diff(stamps))), 1e3 * total / result.indices.size


def measure_speed(matchers, data: dict, *, seed: int, seconds: float, scans: int) -> dict:
    """Time every matcher in this process on short simulated runs and log prefixes.

    Parameters
    ----------
    matchers : sequence of str
    data : dict
        From :func:`load_logs`.
    seed : int
        The simulated scans' noise is drawn from ``default_rng([seed, 11])``.
    seconds : float
        Seconds of the ``ant-loop`` flight and of the hallway walk.
    scans : int
        Scans of each log.

    Returns
    -------
    dict
        Per run (``ant``, ``hallway``, each log) and matcher: ``median_ms`` (one scan of the
        first pass) and ``ms_per_scan_all_passes`` (the whole run, de-skewing passes included).
    """
    sensor = get_sensor("ld-oem-1000")
    runs = {}
    for key, (scene, name) in {
        "ant": ("ant", "ant-loop"),
        "hallway": ("hallway", "hallway-walk"),
    }.items():
        trajectory = builtin_trajectory(name)
        trajectory = trajectory.resample(trajectory.times[trajectory.times <= seconds])
        rng = np.random.default_rng([seed, 11])
        sim = simulate_run(builtin_scene(scene), trajectory, sensor, noise_sigma=0.02, rng=rng)
        runs[key] = (sim.scans, True)
    for name, (log, _) in data.items():
        runs[name] = (log.scans[:scans], False)
    speed = {}
    for key, (run_scans, simulated) in runs.items():
        speed[key] = {}
        for m in matchers:
            if simulated:
                settings = {"filter_setting": simulated_filter(m)} if m == "thesis" else {}
                config = THESIS_ODOMETRY if m == "thesis" else OdometryConfig()
            else:
                settings, config = log_settings(m)
            median_ms, all_ms = _timed_odometry(run_scans, make_matcher(m, **settings), config)
            speed[key][m] = {"median_ms": median_ms, "ms_per_scan_all_passes": all_ms}
    return speed


def speed_frame(speed: dict, matchers) -> pd.DataFrame:
    """The speed as a table: per run, the median and the all-passes ms per scan, per matcher."""
    return pd.DataFrame(
        {
            (key, column): {LABELS.get(m, m): rec[m][field] for m in matchers}
            for key, rec in speed.items()
            for column, field in (("median", "median_ms"), ("all passes", "ms_per_scan_all_passes"))
        }
    ).round(2)


def matcher_records(drift: dict, real: dict, speed: dict, matchers) -> dict:
    """The big table's numbers: per scene or log and matcher, accuracy, failures and speed.

    Parameters
    ----------
    drift : dict
        From :func:`drift_by_label`.
    real : dict
        Per log and matcher, :func:`scored_run`'s dict.
    speed : dict
        From :func:`measure_speed` (the flights take the ``ant`` timing).
    matchers : sequence of str

    Returns
    -------
    dict
        Per scene (``profile1``, ``profile3``, ``hallway``) and log, per matcher, the merged dict.
    """
    records = {}
    for scene in SCENES:
        timing = speed["hallway" if scene == "hallway" else "ant"]
        records[scene] = {m: {**drift[f"{scene}|{m}"], **timing[m]} for m in matchers}
    for name, estimates in real.items():
        records[name] = {m: {**estimates[m], **speed[name][m]} for m in matchers}
    return records


def matcher_table(records: dict, matchers) -> pd.DataFrame:
    """:func:`matcher_records` as the chapter's table, one row per scene or log and matcher."""
    rows = []
    for key, recs in records.items():
        for m in matchers:
            rec = recs[m]
            if key in SCENES:
                where = f"{SCENES[key][0]} ({rec['trials']} × {rec['duration_s']:.0f} s)"
                position = format_mean_sd(
                    rec["drift_cm_per_min"], rec["drift_cm_per_min_std"], unit="cm/min"
                )
                heading = format_mean_sd(
                    rec["heading_drift_deg_per_min"],
                    rec["heading_drift_deg_per_min_std"],
                    digits=2,
                    unit="°/min",
                )
                unusable, wrong = (
                    f"{rec['unusable']:.0f}",
                    f"{rec['wrong_turn_trials']} of {rec['trials']}",
                )
            else:
                where = f"{LOGS[key]} ({rec['scans']} scans, {rec['relations']} relations)"
                position = format_mean_sd(
                    100 * rec["translation_m"], 100 * rec["translation_std_m"], unit="cm"
                )
                heading = format_mean_sd(
                    rec["rotation_deg"], rec["rotation_std_deg"], digits=2, unit="°"
                )
                unusable, wrong = f"{rec['unusable']}", "—"
            rows.append(
                [
                    where,
                    LABELS.get(m, m),
                    position,
                    heading,
                    f"{rec['median_ms']:.2f}",
                    f"{unusable} ({100 * rec['unusable_share']:.1f} %)",
                    f"{100 * rec['degenerate_share']:.1f} %",
                    wrong,
                ]
            )
    columns = [
        "scene or log",
        "matcher",
        "position: drift / relation error",
        "heading: drift / relation error",
        "ms per scan (median)",
        "unusable matches",
        "degenerate",
        "trials with a wrong turn",
    ]
    return pd.DataFrame(rows, columns=columns).set_index(["scene or log", "matcher"])


def _log_axes(ax) -> None:
    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_minor_locator(ticker.LogLocator(subs=(2.0, 5.0)))
        axis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        axis.set_minor_formatter(ticker.FormatStrFormatter("%g"))
    ax.tick_params(axis="both", which="minor", labelsize=8)


def plot_accuracy_speed(records: dict, matchers):
    """Accuracy against speed on Profile 1, Profile 3 and the Intel prefix, one marker a matcher.

    Returns
    -------
    matplotlib.figure.Figure
    """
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
            marker = MARKERS[i % len(MARKERS)]
            ax.plot(rec["median_ms"], value, marker, color=f"C{i}", markersize=9)
            ax.plot([], [], marker, color=f"C{i}", label=LABELS.get(m, m))
        _log_axes(ax)
        ax.set_xlabel("time per scan, median (ms)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle("Accuracy against speed: lower is more accurate, further left is faster")
    fig.tight_layout()
    return fig


def plot_profile3(runs: pd.DataFrame, matchers):
    """Mean position error along Profile 3 over the trials, one line a matcher.

    Returns
    -------
    matplotlib.figure.Figure
    """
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
    return fig


def ablation_results(drift: dict, real: dict, scenes) -> dict:
    """The ablation's numbers: per variant, per profile (:func:`drift_by_label`) and Intel.

    Parameters
    ----------
    drift : dict
        From :func:`drift_by_label` (labels ``"scene|variant"``).
    real : dict
        Per variant run on Intel, :func:`scored_run`'s dict (the full one included).
    scenes : sequence of str

    Returns
    -------
    dict
        Per variant, per ``scene`` and ``"intel"`` (where run).
    """
    out = {}
    for key in ABLATION:
        out[key] = {s: drift[f"{s}|{key}"] for s in scenes}
        if key in real:
            out[key]["intel"] = real[key]
    return out


def worth(ablation: dict, key: str, where: str) -> float:
    """A variant's error over the full matcher's: drift on a flight, relation error on Intel."""
    field = "translation_m" if where == "intel" else "drift_cm_per_min"
    return ablation[key][where][field] / ablation["full"][where][field]


def _where(ablation: dict) -> dict:
    """The runs of the ablation, in order, with their short names."""
    return {
        w: ("Intel" if w == "intel" else SCENES[w][0].split(", ")[-1]) for w in ablation["full"]
    }


def ablation_frame(ablation: dict) -> pd.DataFrame:
    """The ablation as a table: each variant's error and its ratio to the full matcher's."""
    cells = {}
    for key, rec in ablation.items():
        row = {"switched off": ABLATION[key][0]}
        for where, label in _where(ablation).items():
            r = rec.get(where)
            if r is None:
                row[f"{label} error"], row[f"{label} × full"] = f"— ({_NOT_ON_LOGS[key]})", ""
                continue
            if where == "intel":
                row[f"{label} error"] = (
                    f"{100 * r['translation_m']:.2f} cm, {r['rotation_deg']:.3f} °"
                )
            else:
                row[f"{label} error"] = (
                    f"{r['drift_cm_per_min']:.1f} cm/min, "
                    f"{r['heading_drift_deg_per_min']:.2f} °/min"
                )
            row[f"{label} × full"] = f"× {worth(ablation, key, where):.2f}"
        cells[key] = row
    return pd.DataFrame.from_dict(cells, orient="index")


def plot_ablation(ablation: dict):
    """One bar per variant and run: its error over the full matcher's, on a log axis.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(9, 5.5))
    variants = [k for k in ablation if k != "full"]
    y = np.arange(len(variants))
    where = _where(ablation)
    height = 0.8 / len(where)
    for j, w in enumerate(where):
        ratios = [worth(ablation, k, w) if w in ablation[k] else np.nan for k in variants]
        label = "Intel relation error ≤ 10 s" if w == "intel" else f"{where[w]} drift"
        offset = (j - (len(where) - 1) / 2) * height
        ax.barh(y + offset, ratios, height=height, color=f"C{j}", label=label)
    ax.axvline(1.0, color="k", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_yticks(y, variants)
    ax.invert_yaxis()
    ax.set_xlabel("error with the improvement switched off ÷ error of the full matcher")
    ax.set_title("What each improvement is worth (right of the line: it helps)")
    ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    return fig


def ablation_verdicts(ablation: dict) -> str:
    """The variants sorted by their ratios: worth a factor 2, within 10 %, better without.

    Returns
    -------
    str
        Markdown: one bullet per verdict, naming the variants and runs with their ratios.
    """
    where = _where(ablation)
    lines = []
    for title, test in (
        ("worth more than a factor 2", lambda r: r > 2.0),
        ("within 10 % either way", lambda r: 0.9 <= r <= 1.1),
        ("better without it (by more than 10 %)", lambda r: r < 0.9),
    ):
        chosen = []
        for key in ablation:
            runs = [
                f"{where[w]} × {worth(ablation, key, w):.2f}"
                for w in where
                if key != "full" and w in ablation[key] and test(worth(ablation, key, w))
            ]
            if runs:
                chosen.append(f"`{key}` ({', '.join(runs)})")
        lines.append(f"* **{title}**: " + ("; ".join(chosen) or "none"))
    return "\n".join(lines)


def geometric_worth(ablation: dict) -> dict:
    """Per single-improvement variant, the geometric mean of its ratios over the runs."""
    return {
        k: float(np.exp(np.mean([np.log(worth(ablation, k, w)) for w in ablation[k]])))
        for k in ablation
        if k not in ("full", "thesis_odometry")
    }


def context_frame(records: dict, snapshot: dict, real: dict, speed: dict) -> pd.DataFrame:
    """The three quantities with a counterpart in the thesis: drift, real-data error, speed.

    Parameters
    ----------
    records : dict
        From :func:`matcher_records`.
    snapshot : dict
        Per profile, the thesis matcher's :func:`drift_by_label` entry with snapshot scans.
    real : dict
        Per log and matcher, :func:`scored_run`'s dict.
    speed : dict
        From :func:`measure_speed`.

    Returns
    -------
    pandas.DataFrame
        Columns quantity, thesis, ours, why they differ.
    """
    p1, p3 = records["profile1"], records["profile3"]
    snap1, snap3 = snapshot["profile1"], snapshot["profile3"]
    ours_drift = (
        f"thesis-exact: {p1['thesis']['drift_cm_per_min']:.0f} / "
        f"{p3['thesis']['drift_cm_per_min']:.0f} cm/min, "
        f"{p1['thesis']['heading_drift_deg_per_min']:.1f} / "
        f"{p3['thesis']['heading_drift_deg_per_min']:.1f} °/min (P1 / P3); snapshot scans "
        f"{snap1['drift_cm_per_min']:.0f} / {snap3['drift_cm_per_min']:.0f} cm/min; improved "
        f"{p1['histogram']['drift_cm_per_min']:.1f} / "
        f"{p3['histogram']['drift_cm_per_min']:.1f} cm/min"
    )
    why_drift = (
        "ours is the position error per minute of one flight, not per axis of the extended "
        "run; the in-scan motion of real scanning, which the thesis's simulation appears to "
        "have left out, is part of the gap (snapshot scans give the smaller numbers); on "
        f"Profile 3 the thesis-exact matcher also picks a wrong turn in "
        f"{p3['thesis']['wrong_turn_trials']} of {p3['thesis']['trials']} trials "
        f"({snap3['wrong_turn_trials']} with snapshot scans). The chapters on Fig 4.3–4.13 "
        "look at the rest"
    )
    ours_real = (
        f"Intel, relations ≤ 10 s: thesis-exact "
        f"{100 * real['intel']['thesis']['translation_m']:.1f} cm, improved "
        f"{100 * real['intel']['histogram']['translation_m']:.1f} cm"
        if "intel" in real
        else "Intel log not available"
    )
    ours_speed = (
        f"thesis-exact {speed['ant']['thesis']['median_ms']:.2f} ms, improved "
        f"{speed['ant']['histogram']['median_ms']:.2f} ms per simulated scan (median)"
    )
    rows = [
        [
            "drift, simulated, 2 cm, 10 Hz (Fig 4.13)",
            "about 10 cm/min per axis (±15), 1 °/min heading (P1+P3+P1+P3, 3 min 56 s)",
            ours_drift,
            why_drift,
        ],
        [
            "real data (Fig 4.19–4.22)",
            "about 40 cm after 1 minute (10 Hz, filter 15, total station)",
            ours_real,
            "different scanner, building and reference; a relation error over ≤ 10 s is a "
            "local error, not the thesis's error after a minute",
        ],
        [
            "speed (sec 4.2.2)",
            "MATLAB did not reach 10 Hz (over 100 ms per scan)",
            ours_speed,
            "NumPy FFTs against MATLAB with a live display",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "why they differ"])


def _key(matcher: str) -> str:
    """A matcher's name as part of a glue key (``icp-point`` as ``icp_point``)."""
    return matcher.replace("-", "_")


def prose_values(records: dict, speed: dict, ablation: dict) -> dict:
    """The run's numbers the chapter's prose cites, as plain Python values keyed for glue.

    Parameters
    ----------
    records : dict
        From :func:`matcher_records` (the flights, the hallway and the logs found).
    speed : dict
        From :func:`measure_speed`.
    ablation : dict
        From :func:`ablation_results`.

    Returns
    -------
    dict
        Keys ``ch11_…``: drifts per flight and matcher (cm/min), the thesis matcher's wrong
        turns, ratios between matchers, speeds (ms), the hallway's degenerate shares (%) and
        drifts, per log the most accurate matcher and its errors (NaN when a log is missing),
        and the ablation's three most valuable improvements and those that changed nothing.
    """
    out = {}
    flights = ("profile1", "profile3")
    three = ("histogram", "icp", "lines")
    for s in flights:
        for m, rec in records[s].items():
            out[f"ch11_{s}_{_key(m)}_drift"] = float(rec["drift_cm_per_min"])
    out["ch11_thesis_wrong_turns"] = sum(
        int(records[s]["thesis"]["wrong_turn_trials"]) for s in flights
    )
    out["ch11_thesis_trials"] = sum(int(records[s]["thesis"]["trials"]) for s in flights)
    drifts = {s: [records[s][m]["drift_cm_per_min"] for m in three] for s in flights}
    out["ch11_thesis_over_three"] = float(
        min(records[s]["thesis"]["drift_cm_per_min"] / max(drifts[s]) for s in flights)
    )
    out["ch11_three_spread"] = float(max(max(d) / min(d) for d in drifts.values()))
    ant = speed["ant"]
    out["ch11_three_ms_min"] = float(min(ant[m]["median_ms"] for m in three))
    out["ch11_three_ms_max"] = float(max(ant[m]["median_ms"] for m in three))
    for m in ant:
        out[f"ch11_ant_{_key(m)}_ms"] = float(ant[m]["median_ms"])
    fastest, slowest = (
        min(ant, key=lambda m: ant[m]["median_ms"]),
        max(ant, key=lambda m: ant[m]["median_ms"]),
    )
    out["ch11_fastest_ms"] = float(ant[fastest]["median_ms"])
    out["ch11_slowest_ms"] = float(ant[slowest]["median_ms"])
    out["ch11_fastest"], out["ch11_slowest"] = (
        LABELS.get(fastest, fastest),
        LABELS.get(slowest, slowest),
    )
    out["ch11_deskew_factor"] = float(
        ant["histogram"]["ms_per_scan_all_passes"] / ant["histogram"]["median_ms"]
    )
    hall = records["hallway"]
    for m, rec in hall.items():
        out[f"ch11_hallway_{_key(m)}_drift"] = float(rec["drift_cm_per_min"])
        out[f"ch11_hallway_{_key(m)}_degenerate"] = float(100 * rec["degenerate_share"])
    out["ch11_hallway_thesis_m_per_min"] = float(hall["thesis"]["drift_cm_per_min"] / 100)
    for name in LOGS:
        recs = records.get(name)
        best = min(recs, key=lambda m: recs[m]["translation_m"]) if recs else None
        out[f"ch11_{name}_best"] = LABELS.get(best, best) if recs else "n/a"
        for label, m in (("best", best), ("thesis", "thesis"), ("histogram", "histogram")):
            rec = recs[m] if recs else {"translation_m": math.nan, "rotation_deg": math.nan}
            out[f"ch11_{name}_{label}_cm"] = float(100 * rec["translation_m"])
            out[f"ch11_{name}_{label}_deg"] = float(rec["rotation_deg"])
        out[f"ch11_{name}_thesis_over_histogram"] = (
            out[f"ch11_{name}_thesis_cm"] / out[f"ch11_{name}_histogram_cm"]
        )
    mean_worth = geometric_worth(ablation)
    ranked = sorted(mean_worth, key=mean_worth.get, reverse=True)
    out["ch11_ablation_top"] = ", ".join(f"{NAMES[k]} (× {mean_worth[k]:.1f})" for k in ranked[:3])
    idle = [k for k in mean_worth if all(0.9 <= worth(ablation, k, w) <= 1.1 for w in ablation[k])]
    out["ch11_ablation_idle"] = " and ".join(NAMES[k] for k in idle) if idle else "none"
    return out
