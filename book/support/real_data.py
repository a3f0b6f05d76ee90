"""What chapter 10 (``10_real_data.py``) needs and no other chapter: the Intel and ACES logs with
their reference relations, the odometry and loop-closure runs on them, and the tables and figures
that score those runs.

The runs go through :func:`ladar_core.evaluation.jobs.run_jobs`; their functions
(:func:`odometry_job`, :func:`loop_job`) are defined here so that worker processes can import
them. A worker reads a log once (or inherits it from the chapter's process, which read it with
:func:`read_logs` before the workers were forked).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation import metrics
from ladar_core.evaluation.metrics import relation_closures, relation_errors, relation_trajectory
from ladar_core.evaluation.results import format_mean_sd
from ladar_core.evaluation.timestamps import analyse_timestamps
from ladar_core.frames import compose, relative
from ladar_core.io import datasets, read_carmen
from ladar_core.io.relations import Relations, read_relations
from ladar_core.matchers import MATCHERS, make_matcher
from ladar_core.navigation.loops import LoopClosureConfig, close_loops
from ladar_core.navigation.odometry import OdometryConfig, run_odometry

LOGS = {"intel": "Intel Research Lab", "aces": "ACES building"}
"""The two logs: file stem and name."""
DEFAULT = "histogram"
"""The matcher ``ladar odometry`` uses unless told otherwise."""
SHORT_SPAN = 10.0
"""Seconds: the relations that measure local accuracy span at most this."""
KUMMERLE_SCAN_MATCHING = {"intel": (0.220, 0.296), "aces": (0.173, 0.614)}
"""Kümmerle et al. (2009), "scan matching" row, translational error (m): mean, sigma."""
BINS = (0, 1, 2, 5, 10, 30, 300, math.inf)
"""Relation span classes (s) of the error-by-span table."""
SENSITIVITY = {
    "candidates": (3, 8),
    "radius_growth": (0.1, 0.5),
    "turn_growth_deg": (0.15, 0.6),
    "min_quality": (0.6, 0.8),
    "min_partners": (0, 2),
    "rounds": (1, 3),
    "later_round_growth": (0.1, 0.4),
}
"""Loop-closure settings changed one at a time around the defaults."""
WHEEL = "the log's wheel odometry"
LASER, ODOMETRY = "laser (default)", "wheel odometry"

_LOGS: dict = {}


def configs() -> dict:
    """The matchers run, ``{key: (label, matcher settings, OdometryConfig)}``.

    The thesis-exact matcher runs as the thesis ran it: filter 15, every scan against the one
    before, no motion prediction, no keyframes. The others use the package's odometry defaults.
    Matchers the installation lacks (ICP without Open3D) are left out.
    """
    every = {
        "thesis": ("thesis-exact, filter 15", {"filter_setting": 15}),
        "histogram": ("improved histogram (default)", {}),
        "icp": ("ICP point-to-plane (Open3D)", {}),
        "lines": ("line features", {}),
    }
    return {
        key: (label, settings, OdometryConfig.for_matcher(key))
        for key, (label, settings) in every.items()
        if key in MATCHERS
    }


def _log(name: str):
    if name not in _LOGS:
        _LOGS[name] = read_carmen(datasets.fetch(f"radish/{name}.clf.bz2"))
    return _LOGS[name]


# --------------------------------------------------------------------------- the logs


def relations_among(relations: Relations, times) -> Relations:
    """The relations whose two stamps are both among ``times`` (matched as the metric matches
    them, to the microsecond)."""
    i1, i2 = metrics.relation_indices(times, relations)
    keep = (i1 >= 0) & (i2 >= 0)
    return Relations(relations.t1[keep], relations.t2[keep], relations.motion[keep])


def motions_between(times, poses, relations: Relations, keep) -> np.ndarray:
    """The motions ``(dx, dy, dtheta)`` of ``poses`` between the two stamps of each relation
    selected by the mask ``keep``, shape (K, 3); every such stamp must be among ``times``."""
    i1, i2 = metrics.relation_indices(times, relations)
    a, b = i1[keep], i2[keep]
    if np.any(a < 0) or np.any(b < 0):
        raise ValueError("Expected every selected relation's stamps among the times")
    return relative(np.asarray(poses)[a], np.asarray(poses)[b])


@dataclasses.dataclass(frozen=True)
class RealData:
    """Both logs, their relations and the scans used.

    Attributes
    ----------
    logs : dict
        ``{name: CarmenLog}``, whole files.
    relations_all : dict
        ``{name: Relations}``, whole files.
    relations : dict
        ``{name: Relations}`` whose two stamps are among the scans used.
    n_used : dict
        ``{name: int}``: the odometry runs on the first ``n_used[name]`` scans.
    """

    logs: dict
    relations_all: dict
    relations: dict
    n_used: dict

    def wheel(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Stamps and wheel-odometry poses of the scans used of log ``name``."""
        n = self.n_used[name]
        return self.logs[name].times[:n], self.logs[name].robot_poses[:n]


def read_logs(quick: bool, quick_scans: int) -> RealData:
    """Read both logs and their relations whole; in quick mode use the first ``quick_scans``
    scans of each and the relations among them."""
    logs = {name: _log(name) for name in LOGS}
    rel = {name: read_relations(datasets.fetch(f"radish/{name}.relations")) for name in LOGS}
    n_used = {name: min(len(log), quick_scans) if quick else len(log) for name, log in logs.items()}
    among = {name: relations_among(rel[name], logs[name].times[: n_used[name]]) for name in LOGS}
    return RealData(logs, rel, among, n_used)


def log_records(data: RealData) -> dict:
    """``results["logs"]``: scans, relations and duration of each log."""
    return {
        name: {
            "scans": len(log),
            "scans_used": data.n_used[name],
            "relations_file": len(data.relations_all[name]),
            "relations_scored": len(data.relations[name]),
            "duration_s": float(log.times.max() - log.times[0]),
        }
        for name, log in data.logs.items()
    }


def overview_table(data: RealData) -> pd.DataFrame:
    """The logs side by side."""
    return pd.DataFrame(
        {
            LOGS[name]: {
                "scans": len(log),
                "duration (min)": (log.times.max() - log.times[0]) / 60,
                "beams per scan": len(log.scans[0]),
                "no-return range (m)": log.scans[0].max_range,
                "relations in the file": len(data.relations_all[name]),
                "scans used here": data.n_used[name],
                "relations scored here": len(data.relations[name]),
            }
            for name, log in data.logs.items()
        }
    ).round(1)


def per_log_table(records: dict, rows, first: dict | None = None) -> pd.DataFrame:
    """A table with one column per log of ``records`` (``{log: record}``) and one row per
    ``(label, format)`` of ``rows`` (``format`` turns a record into the cell); ``first``, an
    optional ``{title: cells}``, goes before the logs' columns."""
    columns = dict(first or {})
    columns.update({LOGS[name]: [cell(rec) for _, cell in rows] for name, rec in records.items()})
    return pd.DataFrame(columns, index=[label for label, _ in rows])


# --------------------------------------------------------------------------- time stamps


def timestamp_summaries(data: RealData) -> tuple[dict, dict]:
    """``analyse_timestamps`` of each log, and ``results["timestamps"]``: its summary with the
    share of intervals under 10 ms and the largest step back (s)."""
    reports = {name: analyse_timestamps(log.times) for name, log in data.logs.items()}
    summaries = {}
    for name, report in reports.items():
        summary = report.summary()
        intervals = report.intervals
        summary["share_under_10ms"] = float(np.mean((intervals >= 0) & (intervals < 0.01)))
        summary["largest_step_back_s"] = float(-intervals.min()) if report.reversals else 0.0
        summaries[name] = summary
    return reports, summaries


def plot_timestamps(data: RealData, reports: dict, first: int = 200):
    """Histograms of the intervals and the first ``first`` stamps of each log (cf. Fig 4.14)."""
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    for column, (name, report) in enumerate(reports.items()):
        ax = axes[0, column]
        ax.hist(report.intervals, bins=np.arange(-1.0, 2.0, 0.01), color="tab:blue")
        ax.axvline(report.median_interval, color="tab:red", linestyle="--", label="median interval")
        ax.axvline(
            1 / report.effective_rate, color="tab:green", linestyle=":", label="1 / effective rate"
        )
        ax.set(yscale="log", xlim=(-1.0, 2.0), ylabel="intervals per 10 ms bin")
        ax.set_xlabel("interval between consecutive scan stamps (s)")
        ax.set_title(
            f"{LOGS[name]}: nominal {report.nominal_rate:.2f} Hz, "
            f"effective {report.effective_rate:.2f} Hz"
        )
        ax.legend(loc="upper right", fontsize=8)
        ax = axes[1, column]
        t = data.logs[name].times[:first]
        ax.plot(np.arange(first), t - t[0], ".-", markersize=3, linewidth=0.6)
        back = np.flatnonzero(np.diff(t) < 0) + 1
        ax.plot(back, t[back] - t[0], "rv", markersize=6, label="stamp earlier than the one before")
        ax.set(xlabel="scan number", ylabel="scan time stamp − first (s)")
        ax.set_title(f"{LOGS[name]}: the first {first} stamps (cf. Fig 4.14)")
        ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return fig


def stamp_table(summaries: dict) -> pd.DataFrame:
    """The time-stamp summaries beside the thesis's LD-OEM 1000."""
    return per_log_table(
        summaries,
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


def path_length(poses) -> float:
    """Length (m) of the polyline through the poses' positions."""
    return float(np.hypot(*np.diff(np.asarray(poses)[:, :2], axis=0).T).sum())


def intel_reversals(data: RealData) -> dict:
    """``results["intel_reversals"]``: Intel's stamps that step back, the wheel odometry's path
    in file and in stamp order, and the relations that touch such scans or run backwards."""
    intel, rel = data.logs["intel"], data.relations_all["intel"]
    order = np.argsort(intel.times, kind="stable")
    reversed_at = intel.scans.time_reversals
    keys = np.round(intel.times[reversed_at], 6)
    touching = np.isin(np.round(rel.t1, 6), keys) | np.isin(np.round(rel.t2, 6), keys)
    return {
        "reversals": int(reversed_at.size),
        "odometry_path_file_order_m": path_length(intel.robot_poses),
        "odometry_path_stamp_order_m": path_length(intel.robot_poses[order]),
        "relations_backwards": int(np.sum(rel.t2 < rel.t1)),
        "relations_touching_reversed_scans": int(touching.sum()),
    }


# --------------------------------------------------------------------------- odometry runs


def odometry_job(item: tuple) -> dict:
    """One odometry run: ``item = (name, key, rate, n)`` runs matcher ``key`` of
    :func:`configs` on the first ``n`` scans of log ``name`` (at ``rate`` Hz unless ``None``).

    Returns ``{"result", "seconds", "cpu_seconds"}``, the seconds those of ``run_odometry`` in
    the process that ran it. The matches' diagnostics (tens of MB per thousand scans) are
    dropped before the result goes back to the parent process.
    """
    name, key, rate, n = item
    _, settings, config = configs()[key]
    if rate is not None:
        config = dataclasses.replace(config, rate=rate)
    matcher = make_matcher(key, **settings)
    scans = _log(name).scans[:n]
    started, cpu_started = time.perf_counter(), time.process_time()
    result = run_odometry(scans, matcher, config)
    seconds = time.perf_counter() - started
    cpu = time.process_time() - cpu_started
    matches = tuple(
        None if m is None else dataclasses.replace(m, diagnostics=None) for m in result.results
    )
    result = dataclasses.replace(result, results=matches)
    return {"result": result, "seconds": seconds, "cpu_seconds": cpu}


def odometry_jobs(data: RealData, rates) -> list[tuple]:
    """The items of :func:`odometry_job`: every matcher on both logs, the longest log first,
    then the default matcher on Intel at each of ``rates`` (fewer scans matched: last)."""
    jobs = [(name, key, None) for name in LOGS for key in configs()]
    jobs = sorted(jobs, key=lambda job: -data.n_used[job[0]])
    jobs += [("intel", DEFAULT, rate) for rate in rates]
    return [(*job, data.n_used[job[0]]) for job in jobs]


def split_runs(items: list[tuple], outcomes: list[dict]) -> tuple[dict, dict]:
    """``{name: {key: run}}`` of the runs at every scan, and ``{rate: run}`` of the default
    matcher on Intel (``None`` for every scan, then each rate)."""
    runs: dict = {name: {} for name in LOGS}
    rates = {}
    for (name, key, rate, _), run in zip(items, outcomes, strict=True):
        if rate is None:
            runs[name][key] = run
        if name == "intel" and key == DEFAULT:
            rates[rate] = run
    runs = {name: {key: runs[name][key] for key in configs()} for name in LOGS}
    return runs, dict(sorted(rates.items(), key=lambda item: item[0] is not None))


def speed_lines(data: RealData, runs: dict) -> pd.DataFrame:
    """Each run's scans, seconds, scans per second and unusable matches."""
    rows = {}
    for name in LOGS:
        for key, run in runs[name].items():
            n = data.n_used[name]
            rows[(LOGS[name], key)] = {
                "scans": n,
                "seconds": round(run["seconds"], 1),
                "scans/s": round(n / run["seconds"]),
                "unusable matches": run["result"].n_unusable,
            }
    return pd.DataFrame(rows).T


# --------------------------------------------------------------------------- error tables


def scores(errors) -> dict:
    """Full and short-span summaries of a ``RelationErrors``."""
    return {"all": errors.summary(), "short": errors.within(SHORT_SPAN).summary()}


def step_length_ratio(times, poses, relations: Relations) -> float:
    """Least-squares slope of estimated against reference step length over the relations up to
    ``SHORT_SPAN`` s whose two stamps are in ``times`` (1: no bias, < 1: too short)."""
    short = relations.span <= SHORT_SPAN
    estimated = np.hypot(*motions_between(times, poses, relations, short)[:, :2].T)
    reference = np.hypot(*relations.motion[short, :2].T)
    return float(estimated @ reference / (reference @ reference))


def score_runs(data: RealData, runs: dict) -> tuple[dict, dict]:
    """Relation errors of every run and of the wheel odometry, and ``results["relations"]``:
    their scores, counts, seconds and step-length ratios."""
    errors = {name: {} for name in LOGS}
    records = {name: {} for name in LOGS}
    for name in LOGS:
        rel = data.relations[name]
        for key, run in runs[name].items():
            result = run["result"]
            errors[name][key] = relation_errors(result.times, result.poses, rel)
            records[name][key] = {
                **scores(errors[name][key]),
                "scans": int(result.indices.size),
                "unusable": result.n_unusable,
                "degenerate": result.n_degenerate,
                "seconds": run["seconds"],
                "cpu_seconds": run["cpu_seconds"],
                "scans_per_s": result.indices.size / run["seconds"],
            }
        times, poses = data.wheel(name)
        errors[name]["wheel"] = relation_errors(times, poses, rel)
        records[name]["wheel"] = scores(errors[name]["wheel"])
        for key, run in runs[name].items():
            result = run["result"]
            ratio = step_length_ratio(result.times, result.poses, rel)
            records[name][key]["step_length_ratio"] = ratio
        records[name]["wheel"]["step_length_ratio"] = step_length_ratio(times, poses, rel)
    return errors, records


def _mean_sd(summary: dict, what: str, unit: str, digits: int) -> str:
    mean, sd = summary[f"{what}_mean_{unit}"], summary[f"{what}_std_{unit}"]
    return format_mean_sd(mean, sd, digits=digits)


def labels() -> dict:
    """``{key: label}`` of every estimate: the matchers and the wheel odometry."""
    return {**{key: label for key, (label, _, _) in configs().items()}, "wheel": WHEEL}


def error_table(records: dict) -> pd.DataFrame:
    """Mean ± σ of every estimate on all relations and on those up to ``SHORT_SPAN`` s, beside
    Kümmerle's scan-matching row."""
    rows = []
    for name in LOGS:
        mean, sd = KUMMERLE_SCAN_MATCHING[name]
        row = [LOGS[name], "Kümmerle et al. 2009: scan matching"]
        rows.append([*row, format_mean_sd(mean, sd, digits=3), *["—"] * 5])
        for key, label in labels().items():
            rec = records[name][key]
            rows.append(
                [
                    LOGS[name],
                    label,
                    _mean_sd(rec["all"], "translation", "m", 3),
                    _mean_sd(rec["all"], "rotation", "deg", 2),
                    _mean_sd(rec["short"], "translation", "m", 4),
                    _mean_sd(rec["short"], "rotation", "deg", 3),
                    f"{rec['all']['relations']} ({rec['all']['missing']} missing)",
                    f"{rec['scans_per_s']:.0f}" if "scans_per_s" in rec else "—",
                ]
            )
    columns = ["log", "estimate", "all: translation (m)", "all: rotation (deg)"]
    columns += [f"≤ {SHORT_SPAN:g} s: translation (m)", f"≤ {SHORT_SPAN:g} s: rotation (deg)"]
    columns += ["relations", "scans/s"]
    return pd.DataFrame(rows, columns=columns).set_index(["log", "estimate"])


def diagnosis_table(records: dict) -> pd.DataFrame:
    """Declined and degenerate matches and the step-length ratio of every estimate."""
    rows = {}
    for name in LOGS:
        for key, label in labels().items():
            rec = records[name][key]
            counts = [rec["unusable"], rec["degenerate"]] if key != "wheel" else ["—", "—"]
            rows[(LOGS[name], label)] = [*counts, f"{rec['step_length_ratio']:.3f}"]
    index = ["declined matches", "degenerate matches"]
    return pd.DataFrame(rows, index=[*index, f"step-length ratio (≤ {SHORT_SPAN:g} s)"]).T


# --------------------------------------------------------------------------- spans


def span_records(data: RealData) -> dict:
    """``results["spans"]``: how the whole files' relations spread over their spans."""
    return {
        name: {
            "relations": len(rel),
            "share_le_10s": float(np.mean(rel.span <= SHORT_SPAN)),
            "share_over_300s": float(np.mean(rel.span > 300)),
            "median_span_s": float(np.median(rel.span)),
        }
        for name, rel in data.relations_all.items()
    }


def plot_spans(data: RealData, errors: dict):
    """The spans of the relations (left) and each relation's error against its span (right)."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.2))
    for name, rel in data.relations_all.items():
        span = np.sort(rel.span)
        left.step(span, np.arange(1, span.size + 1) / span.size, where="post", label=LOGS[name])
    left.axvline(SHORT_SPAN, color="0.4", linestyle="--", label=f"{SHORT_SPAN:g} s")
    left.set(xscale="log", xlabel="relation span |t2 − t1| (s)")
    left.set(ylabel="share of the relations up to this span")
    left.set_title("The spans of the reference relations (whole files)")
    left.legend(loc="lower right")
    for name, colour in zip(LOGS, ("tab:blue", "tab:orange"), strict=True):
        for key, marker, alpha in ((DEFAULT, ".", 0.6), ("wheel", "x", 0.3)):
            e = errors[name][key]
            what = LASER if key == DEFAULT else ODOMETRY
            right.scatter(
                np.maximum(e.span, 1e-3),
                np.maximum(e.translation, 1e-4),
                s=8,
                marker=marker,
                color=colour,
                alpha=alpha,
                label=f"{LOGS[name]}, {what}",
            )
    right.axvline(SHORT_SPAN, color="0.4", linestyle="--")
    right.set(xscale="log", yscale="log", xlabel="relation span |t2 − t1| (s)")
    right.set(ylabel="translational error (m)", title="Error of each relation against its span")
    right.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return fig


def error_by_span(errors: dict) -> dict:
    """``results["error_by_span"]``: mean translational error and count per span class of
    ``BINS``, for the default matcher and the wheel odometry, and the share of the default
    matcher's summed error carried by the relations over ``SHORT_SPAN``."""
    out = {}
    for name in LOGS:
        for key in (DEFAULT, "wheel"):
            e = errors[name][key]
            which = np.digitize(e.span, BINS[1:-1], right=True)
            means = [
                float(e.translation[which == b].mean()) if np.any(which == b) else math.nan
                for b in range(len(BINS) - 1)
            ]
            counts = [int(np.sum(which == b)) for b in range(len(BINS) - 1)]
            out.setdefault(name, {})[key] = {"mean_m": means, "count": counts}
        e = errors[name][DEFAULT]
        long = e.span > SHORT_SPAN
        share = float(e.translation[long].sum() / e.translation.sum()) if long.any() else 0.0
        out[name]["long_share_of_error"] = share
    return out


def span_table(by_span: dict) -> pd.DataFrame:
    """Mean translational error (m) per span class, (number of relations)."""
    rows = {}
    for name in LOGS:
        for key in (DEFAULT, "wheel"):
            rec = by_span[name][key]
            rows[(LOGS[name], LASER if key == DEFAULT else ODOMETRY)] = [
                f"{m:.3f} ({c})" if c else "—"
                for m, c in zip(rec["mean_m"], rec["count"], strict=True)
            ]
    return pd.DataFrame(rows, index=[f"{a:g}–{b:g} s" for a, b in itertools.pairwise(BINS)]).T


# --------------------------------------------------------------------------- the reference


def along_across(times, poses, relations: Relations) -> tuple[np.ndarray, np.ndarray]:
    """Errors (m) of the relations up to ``SHORT_SPAN`` s with a reference motion over 5 cm,
    along that motion and across it, shape (K,) each; the stamps must all be in ``times``."""
    keep = (relations.span <= SHORT_SPAN) & (np.hypot(*relations.motion[:, :2].T) > 0.05)
    reference = relations.motion[keep, :2]
    error = motions_between(times, poses, relations, keep)[:, :2] - reference
    direction = reference / np.hypot(*reference.T)[:, None]
    along = np.einsum("ij,ij->i", error, direction)
    across = direction[:, 0] * error[:, 1] - direction[:, 1] * error[:, 0]
    return along, across


def closure_records(data: RealData) -> dict:
    """``results["relation_closures"]``: the triangles of each file's relations scored, the
    error implied for one relation (mean over √3) and the shortest span a → c."""
    out = {}
    for name in LOGS:
        closures = relation_closures(data.relations_all[name])
        summary = closures.summary()
        out[name] = {
            **summary,
            "per_relation_m": summary["translation_mean_m"] / math.sqrt(3),
            "min_span_s": float(closures.span.min()) if len(closures) else math.nan,
        }
    return out


def closure_table(closures: dict) -> pd.DataFrame:
    """The triangles of relations: how well the reference agrees with itself."""
    return per_log_table(
        closures,
        [
            ("triangles in the file", lambda r: r["relations"]),
            ("shortest span a → c (s)", lambda r: f"{r['min_span_s']:.0f}"),
            (
                "closure error (cm), mean ± σ",
                lambda r: format_mean_sd(
                    100 * r["translation_mean_m"], 100 * r["translation_std_m"]
                ),
            ),
            ("closure error (deg), mean", lambda r: f"{r['rotation_mean_deg']:.2f}"),
            ("implied error of one relation (cm)", lambda r: f"{100 * r['per_relation_m']:.1f}"),
        ],
    )


def direction_split(data: RealData, runs: dict) -> tuple[dict, dict]:
    """Errors along and across the motion of the default matcher and the wheel odometry,
    ``{(name, label): (along, across)}``, and ``results["short_by_direction"]``."""
    split, records = {}, {name: {} for name in LOGS}
    for name in LOGS:
        run = runs[name][DEFAULT]["result"]
        for label, (times, poses) in (
            (LASER, (run.times, run.poses)),
            (ODOMETRY, data.wheel(name)),
        ):
            along, across = along_across(times, poses, data.relations[name])
            split[(name, label)] = (along, across)
            records[name][label] = {
                "relations": int(along.size),
                "along_mean_m": float(np.abs(along).mean()),
                "across_mean_m": float(np.abs(across).mean()),
                "along_median_m": float(np.median(np.abs(along))),
                "across_median_m": float(np.median(np.abs(across))),
            }
    return split, records


def plot_directions(split: dict):
    """Box plots of |error| along and across the motion, both logs."""
    fig, axes = plt.subplots(1, len(LOGS), figsize=(12, 3.8), sharey=True)
    for ax, name in zip(axes, LOGS, strict=True):
        groups, names = [], []
        for label in (LASER, ODOMETRY):
            along, across = split[(name, label)]
            groups += [100 * np.abs(along), 100 * np.abs(across)]
            names += [f"{label}\nalong", f"{label}\nacross"]
        ax.boxplot([np.maximum(g, 1e-3) for g in groups], showfliers=False)
        ax.set_xticks(range(1, len(names) + 1), names, fontsize=8)
        ax.set_yscale("log")
        ax.set_title(f"{LOGS[name]}: relations ≤ {SHORT_SPAN:g} s with motion")
    axes[0].set_ylabel("|error| (cm), quartiles and 1.5 IQR")
    fig.tight_layout()
    return fig


def direction_table(records: dict) -> pd.DataFrame:
    """Mean (median) |error| along and across the motion, cm."""
    rows = {}
    for name in LOGS:
        for label, rec in records[name].items():
            rows[(LOGS[name], label)] = [
                rec["relations"],
                f"{100 * rec['along_mean_m']:.1f} ({100 * rec['along_median_m']:.1f})",
                f"{100 * rec['across_mean_m']:.1f} ({100 * rec['across_median_m']:.1f})",
            ]
    return pd.DataFrame(rows, index=["relations", "along (cm)", "across (cm)"]).T


def wheel_lattice(log, relations: Relations) -> dict:
    """How the relations up to ``SHORT_SPAN`` s differ from the log's wheel odometry: shares of
    equal translations (0.1 mm), of differences of exactly 5 cm (0.1 mm), and of difference
    components (robot frame at ``t1``) within 1 mm of a multiple of 5 cm; and the direction of
    the 5 cm differences (share within 20° of the robot's forward or backward axis)."""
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


def lattice_table(lattice: dict) -> pd.DataFrame:
    """The short relations against the wheel odometry, shares in %."""

    def share(key):
        return lambda r: f"{100 * r[key]:.0f} %"

    return per_log_table(
        lattice,
        [
            (f"relations ≤ {SHORT_SPAN:g} s (whole file)", lambda r: r["relations"]),
            ("translation equal to the wheel odometry's", share("equal_share")),
            ("translation 5 cm from the wheel odometry's", share("five_cm_share")),
            ("… of those, along the robot's forward axis", share("five_cm_along_share")),
            ("difference components on a 5 cm lattice", share("lattice_component_share")),
        ],
    )


# --------------------------------------------------------------------------- maps and paths


def world_points(scans, poses) -> np.ndarray:
    """All valid returns of ``scans`` in the world frame, shape (M, 2); ``poses`` (N, 3)."""
    ranges = np.stack([s.ranges for s in scans])
    valid = np.stack([s.valid for s in scans])
    angles = np.stack([s.angles for s in scans])
    laser = compose(poses, np.stack([s.sensor_pose for s in scans]))
    heading = laser[:, 2:3] + angles
    x = laser[:, 0:1] + ranges * np.cos(heading)
    y = laser[:, 1:2] + ranges * np.sin(heading)
    return np.column_stack([x[valid], y[valid]])


def draw_maps(data: RealData, runs: dict, poses_of: dict, rng, map_points: int, title: str):
    """Both logs' maps side by side: every scan of the default matcher's run put into the world
    at its pose in ``poses_of[name]``, ``map_points`` returns drawn at random with ``rng``, and
    the path. Returns the figure and ``{name: (all points, points drawn)}``."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.5))
    drawn = {}
    for ax, name in zip(axes, LOGS, strict=True):
        result, poses = runs[name][DEFAULT]["result"], poses_of[name]
        points = world_points([data.logs[name].scans[i] for i in result.indices], poses)
        shown = points[rng.choice(len(points), size=min(map_points, len(points)), replace=False)]
        ax.scatter(*shown.T, s=0.05, color="k", alpha=0.5, rasterized=True)
        ax.plot(*poses[:, :2].T, color="tab:red", linewidth=0.6, label="path")
        ax.set(aspect="equal", xlabel="x (m), first pose's frame", ylabel="y (m)")
        ax.set_title(f"{LOGS[name]}: {title}")
        ax.legend(loc="upper right", fontsize=8)
        drawn[name] = (points, shown)
    fig.tight_layout()
    return fig, drawn


def map_records(drawn: dict) -> dict:
    """``results["maps"]``: points projected, points drawn, and the extent (m) between the 1st
    and 99th percentiles of x and y."""
    return {
        name: {
            "points": len(points),
            "shown": len(shown),
            "extent_m": np.percentile(points, 99, axis=0) - np.percentile(points, 1, axis=0),
        }
        for name, (points, shown) in drawn.items()
    }


def plot_trajectories(data: RealData, runs: dict):
    """Every matcher's path and the wheel odometry's, from the identity."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.2))
    for ax, name in zip(axes, LOGS, strict=True):
        wheel = data.wheel(name)[1]
        wheel = relative(wheel[0], wheel)
        ax.plot(*wheel[:, :2].T, color="0.5", linestyle="--", linewidth=1.0, label=ODOMETRY)
        for key, (label, _, _) in configs().items():
            ax.plot(*runs[name][key]["result"].poses[:, :2].T, linewidth=0.9, label=label)
        ax.plot(0, 0, "k^", label="start")
        ax.set(aspect="equal", xlabel="x (m), first pose's frame", ylabel="y (m)")
        ax.set_title(f"{LOGS[name]}: estimated paths")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncols=3, fontsize=7)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- heading drift


def heading_drift(data: RealData, runs: dict) -> tuple[dict, dict]:
    """Every estimate's heading against the relations glued into a trajectory
    (``metrics.relation_trajectory`` around the default matcher's run).

    Returns ``{name: {"minutes", "drift": {key: degrees along the run}}}`` and
    ``results["glued_reference"]``: the glued trajectory's agreement with the relations and
    each estimate's largest |drift| (deg).
    """
    curves, records = {}, {}
    for name in LOGS:
        base, rel = runs[name][DEFAULT]["result"], data.relations[name]
        glued = relation_trajectory(base.times, base.poses, rel)
        records[name] = relation_errors(base.times, glued, rel).summary()
        reference = np.unwrap(glued[:, 2])
        estimates = {key: runs[name][key]["result"].poses for key in configs()}
        estimates["wheel"] = data.logs[name].robot_poses[base.indices]
        drift = {}
        for key, poses in estimates.items():
            heading = np.unwrap(poses[:, 2]) - reference
            drift[key] = np.degrees(heading - heading[0])
        records[name]["largest_heading_drift_deg"] = {
            key: float(np.abs(d).max()) for key, d in drift.items()
        }
        curves[name] = {"seconds": base.times - base.times[0], "drift": drift}
    return curves, records


def plot_heading_drift(curves: dict):
    """Heading drift along the run of the matchers but the thesis-exact one (whose 90° jumps,
    like the wheel odometry's hundreds of degrees, would hide the others)."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.2))
    for ax, name in zip(axes, LOGS, strict=True):
        minutes = curves[name]["seconds"] / 60.0
        for key, label in labels().items():
            if key not in ("thesis", "wheel"):
                ax.plot(minutes, curves[name]["drift"][key], linewidth=0.9, label=label)
        ax.axhline(0, color="k", linewidth=0.5)
        ax.set(xlabel="time into the log (min)", ylabel="heading minus the glued reference's (deg)")
        ax.set_title(f"{LOGS[name]}: heading drift along the run")
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


def drift_between(curves: dict, name: str, key: str, start: float, end: float) -> tuple:
    """|drift| (deg) of estimate ``key`` on log ``name`` at the last pose up to ``start`` and
    the first from ``end`` seconds into the log; ``None`` when the run ends before ``end``."""
    seconds, drift = curves[name]["seconds"], curves[name]["drift"][key]
    if seconds[-1] < end:
        return None
    before = np.flatnonzero(seconds <= start)[-1]
    after = np.flatnonzero(seconds >= end)[0]
    return float(abs(drift[before])), float(abs(drift[after]))


def largest_gap_in_turn(log, min_turn_deg: float = 10.0) -> dict:
    """The longest gap between consecutive scans of ``log`` over which its wheel odometry
    turned by at least ``min_turn_deg``: start (s into the log), length (s) and turn (deg)."""
    times = log.times
    steps = np.diff(times)
    turn = np.degrees(np.abs(np.diff(np.unwrap(log.robot_poses[:, 2]))))
    candidates = np.flatnonzero(turn >= min_turn_deg)
    i = candidates[np.argmax(steps[candidates])]
    return {
        "start_s": float(times[i] - times[0]),
        "gap_s": float(steps[i]),
        "turn_deg": float(turn[i]),
    }


# --------------------------------------------------------------------------- loop closure


def loop_job(item: tuple) -> dict:
    """Loop closure on one odometry run: ``item = (name, key, n, result, settings)`` closes the
    loops of ``result`` (an ``OdometryResult`` on the first ``n`` scans of log ``name``, matcher
    ``key``) with ``LoopClosureConfig(**settings)``; the seconds are those of ``close_loops``
    alone."""
    name, _, n, result, settings = item
    started = time.perf_counter()
    closure = close_loops(_log(name).scans[:n], result, LoopClosureConfig(**settings))
    return {
        "poses": closure.poses,
        "nodes": len(closure.nodes),
        "tried": closure.tried,
        "hypotheses": closure.hypotheses,
        "consistent": len(closure.loops),
        "trusted": closure.n_loops,
        "seconds": time.perf_counter() - started,
    }


def loop_jobs(data: RealData, runs: dict) -> list[tuple]:
    """The items of :func:`loop_job`: every matcher's run with the default settings, then the
    default matcher's runs with each setting of ``SENSITIVITY`` changed."""
    items = [
        (name, key, data.n_used[name], runs[name][key]["result"], {})
        for name in LOGS
        for key in configs()
    ]
    items += [
        (name, DEFAULT, data.n_used[name], runs[name][DEFAULT]["result"], {setting: value})
        for name in LOGS
        for setting, values in SENSITIVITY.items()
        for value in values
    ]
    return items


def score_loops(data: RealData, runs: dict, items: list[tuple], outcomes: list[dict]):
    """``results["loops"]`` (every matcher, default settings), ``results["loop_sensitivity"]``
    (``"setting=value"``) and the closed poses of the default runs, ``{name: poses}``."""
    loops = {name: {} for name in LOGS}
    sensitivity = {name: {} for name in LOGS}
    closed = {}
    for (name, key, _, result, settings), run in zip(items, outcomes, strict=True):
        rec = scores(relation_errors(result.times, run["poses"], data.relations[name]))
        if settings:
            ((setting, value),) = settings.items()
            sensitivity[name][f"{setting}={value}"] = {**rec, "trusted": run["trusted"]}
            continue
        rec.update({k: v for k, v in run.items() if k != "poses"})
        loops[name][key] = rec
        if key == DEFAULT:
            closed[name] = run["poses"]
    return loops, sensitivity, closed


def loop_table(records: dict, loops: dict) -> pd.DataFrame:
    """Each matcher's errors without → with its loops closed, and its loop counts."""
    before_after = (
        ("all", "translation_mean_m", 3),
        ("all", "rotation_mean_deg", 2),
        ("short", "translation_mean_m", 4),
        ("short", "rotation_mean_deg", 3),
    )
    rows = []
    for name in LOGS:
        for key, (label, _, _) in configs().items():
            before, rec = records[name][key], loops[name][key]
            cells = [
                f"{before[part][field]:.{digits}f} → {rec[part][field]:.{digits}f}"
                for part, field, digits in before_after
            ]
            counts = f"{rec['hypotheses']} / {rec['consistent']} / {rec['trusted']}"
            rows.append([LOGS[name], label, *cells, counts, f"{rec['seconds']:.1f}"])
        mean, sd = KUMMERLE_SCAN_MATCHING[name]
        anchor = [LOGS[name], "Kümmerle et al. 2009: scan matching"]
        rows.append([*anchor, format_mean_sd(mean, sd, digits=3), *["—"] * 5])
    columns = ["log", "odometry", "all: translation (m), without → with loops"]
    columns += ["all: rotation (deg)", f"≤ {SHORT_SPAN:g} s: translation (m)"]
    columns += [f"≤ {SHORT_SPAN:g} s: rotation (deg)", "loops: hypotheses / consistent / trusted"]
    return pd.DataFrame(rows, columns=[*columns, "loop closure (s)"]).set_index(["log", "odometry"])


def below_kummerle(loops: dict) -> dict:
    """``{name: [keys]}``: the loop-closed estimates below Kümmerle's scan-matching row."""
    return {
        name: [
            key
            for key, rec in loops[name].items()
            if rec["all"]["translation_mean_m"] <= KUMMERLE_SCAN_MATCHING[name][0]
        ]
        for name in LOGS
    }


def sensitivity_table(sensitivity: dict) -> pd.DataFrame:
    """One row per setting changed: full and short-span error and trusted loops per log."""
    default = LoopClosureConfig()
    rows = {}
    for name in LOGS:
        for setting, values in SENSITIVITY.items():
            for value in values:
                rec = sensitivity[name][f"{setting}={value}"]
                row = rows.setdefault(
                    (setting, f"{value:g} (default {getattr(default, setting):g})"), {}
                )
                row[f"{LOGS[name]}: all (m)"] = f"{rec['all']['translation_mean_m']:.3f}"
                row[f"{LOGS[name]}: ≤ {SHORT_SPAN:g} s (m)"] = (
                    f"{rec['short']['translation_mean_m']:.4f}"
                )
                row[f"{LOGS[name]}: trusted loops"] = rec["trusted"]
    return pd.DataFrame(rows).T


# --------------------------------------------------------------------------- rates, speed


def throughput(records: dict, quick: bool) -> dict:
    """``results["throughput"]``: the default matcher's speed on Intel."""
    rec = records["intel"][DEFAULT]
    return {
        "matcher": DEFAULT,
        "scans": rec["scans"],
        "seconds": rec["seconds"],
        "cpu_seconds": rec["cpu_seconds"],
        "scans_per_s": rec["scans_per_s"],
        "scans_per_cpu_s": rec["scans"] / rec["cpu_seconds"],
        "whole_log": not quick,
    }


def rate_records(data: RealData, rate_runs: dict) -> dict:
    """``results["rates"]``: the default matcher on Intel at every scan (``"all"``) and at each
    rate, scored on the relations between used scans and on all relations with every scan's
    pose interpolated, relations up to ``SHORT_SPAN`` s."""
    scans = data.logs["intel"].scans[: data.n_used["intel"]]
    rel = data.relations["intel"]
    out = {}
    for rate, run in rate_runs.items():
        result = run["result"]
        used = relation_errors(result.times, result.poses, rel).within(SHORT_SPAN)
        every = relation_errors(scans.times, result.poses_at_all_scans(len(scans)), rel)
        steps = np.diff(result.times)
        out["all" if rate is None else f"{rate:g}"] = {
            "rate_hz": rate,
            "scans_used": int(result.indices.size),
            "median_interval_s": float(np.median(steps)),
            "share_over_1_5_periods": float(np.mean(steps > 1.5 / rate)) if rate else math.nan,
            "unusable": result.n_unusable,
            "used_relations": used.summary(),
            "all_relations_interpolated": every.within(SHORT_SPAN).summary(),
        }
    return out


def rate_table(rates: dict) -> pd.DataFrame:
    """The rates side by side: scans, intervals, and mean errors m / deg (relations)."""

    def cell(s):
        return f"{s['translation_mean_m']:.4f} / {s['rotation_mean_deg']:.3f} ({s['relations']})"

    rows = {
        "every scan" if key == "all" else f"{key} Hz": [
            rec["scans_used"],
            f"{rec['median_interval_s']:.3f}",
            "—" if key == "all" else f"{100 * rec['share_over_1_5_periods']:.1f} %",
            rec["unusable"],
            cell(rec["used_relations"]),
            cell(rec["all_relations_interpolated"]),
        ]
        for key, rec in rates.items()
    }
    index = ["scans used", "median interval (s)", "intervals over 1.5 periods"]
    index += ["unusable matches", f"≤ {SHORT_SPAN:g} s, used scans: m / deg (relations)"]
    index += [f"≤ {SHORT_SPAN:g} s, every scan interpolated: m / deg (relations)"]
    return pd.DataFrame(rows, index=index).T


# --------------------------------------------------------------------------- against the thesis


def one_minute_analogue(by_span: dict) -> dict:
    """``results["one_minute_analogue"]``: the default matcher's mean translational error over
    the relations of 30 s to 5 min, the nearest the relations come to the thesis's "after 1
    minute"."""
    b = BINS.index(30)
    return {
        name: {
            "mean_m": by_span[name][DEFAULT]["mean_m"][b],
            "relations": by_span[name][DEFAULT]["count"][b],
            "span_s": [30, 300],
        }
        for name in LOGS
    }


def _minute_text(analogue: dict, relations: str) -> str:
    return "; ".join(
        f"{LOGS[n]} {100 * r['mean_m']:.0f} cm {relations.format(r['relations'])}"
        if r["relations"]
        else f"{LOGS[n]}: no relation of 30 s–5 min among the scans used"
        for n, r in analogue.items()
    )


def differences_table(results: dict) -> pd.DataFrame:
    """The thesis's real-data experiment against this chapter's, quantity by quantity."""
    short = {name: results["relations"][name][DEFAULT]["short"] for name in LOGS}
    thesis = {n: results["relations"][n]["thesis"]["short"] for n in LOGS if "thesis" in configs()}
    rates = {n: results["timestamps"][n]["effective_rate_hz"] for n in LOGS}
    minutes = {n: results["logs"][n]["duration_s"] / 60 for n in LOGS}
    files = {n: results["logs"][n]["relations_file"] for n in LOGS}
    rows = [
        [
            "position error after ~1 minute",
            "about 40 cm (one cart run, 10 Hz, filter 15)",
            _minute_text(results["one_minute_analogue"], "over {} relations of 30 s–5 min"),
            "our number is a mean over many relations of a few minutes through corridors and "
            "rooms, the thesis's a single end point of a run around one room",
        ],
        [
            "reference",
            "Trimble S6: positions every second, 4 mm + 2 ppm, no heading",
            f"Kümmerle's relations: {files['intel']} (Intel) and {files['aces']} (ACES) "
            "relative motions between scan stamps",
            "relations score motions between two scans, so no alignment of start pose or clock "
            "is needed, and they score the heading too",
        ],
        [
            "scanner",
            "LD-OEM 1000: 360°, 0.5°, 10 Hz",
            f"SICK LMS: 180°, 1°, {rates['intel']:.1f} Hz (Intel) and {rates['aces']:.1f} Hz "
            "(ACES) effective",
            "half the field of view and half the angular resolution leave fewer walls and "
            "fewer points per wall to correlate, and the lower rate means longer steps",
        ],
        [
            "environment and duration",
            "the ANT Center, one room with temporary walls; about a minute",
            f"an office floor with corridors (Intel, {minutes['intel']:.0f} min) and a large "
            f"building (ACES, {minutes['aces']:.0f} min)",
            "long corridors give the along-corridor axis little to match, the thesis's "
            "hallway failure mode (Fig 4.23–4.26), which its room run did not meet",
        ],
        [
            "local accuracy (≤ 10 s)",
            "not measured",
            "default matcher "
            + ", ".join(
                f"{100 * s['translation_mean_m']:.1f} cm / {s['rotation_mean_deg']:.2f}° "
                f"({'Intel' if n == 'intel' else 'ACES'})"
                for n, s in short.items()
            ),
            "the total station's one-second, one-second-precision fixes could not resolve "
            "errors over a few seconds, which the relations do",
        ],
        [
            "the thesis's matcher on these logs",
            "filter 15 best",
            "; ".join(
                f"{LOGS[n]} {100 * r['translation_mean_m']:.1f} cm / "
                f"{r['rotation_mean_deg']:.2f}° over ≤ 10 s"
                for n, r in thesis.items()
            ),
            "its 0.1° and 1 cm bins, no prior and no keyframes make it coarser than the "
            "improved matcher step by step, and 180° scans give its angle histogram fewer walls",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def goals(results: dict, quick: bool) -> tuple[dict, pd.DataFrame]:
    """``results["goals"]`` and its table: the issue's goals, each with the estimates (every
    matcher's odometry, with and without loops) that meet it and the best one. The goals on
    all relations and on the whole log are left undecided (``met: None``) in quick mode."""
    estimates = {
        name: {
            **{key: results["relations"][name][key] for key in configs()},
            **{f"{key}+loops": results["loops"][name][key] for key in configs()},
        }
        for name in LOGS
    }

    def full(rec):
        return rec["all"]["translation_mean_m"]

    def short(rec):
        return rec["short"]["translation_mean_m"]

    def verdict(name, meets, order):
        recs = estimates[name]
        return [key for key, rec in recs.items() if meets(rec)], min(
            recs, key=lambda k: order(recs[k])
        )

    rows = []
    for name, limit in (("intel", 0.22), ("aces", 0.17)):
        meeting, best = verdict(name, lambda rec, limit=limit: full(rec) <= limit, full)
        value = full(estimates[name][best])
        text = f"{LOGS[name]}: all relations, translation ≤ {limit} m"
        rows.append((f"{name}_all", text, value, best, f"{value:.3f} m", meeting, not quick))
    for name in LOGS:
        w = results["relations"][name]["wheel"]["short"]
        tests = {
            "short": (
                "≤ 10 s: ≤ 0.02 m and ≤ 0.5°",
                lambda rec: short(rec) <= 0.02 and rec["short"]["rotation_mean_deg"] <= 0.5,
            ),
            "beats_wheel": (
                f"≤ 10 s: below the wheel odometry ({w['translation_mean_m']:.4f} m, "
                f"{w['rotation_mean_deg']:.3f}°)",
                lambda rec, w=w: (
                    short(rec) < w["translation_mean_m"]
                    and rec["short"]["rotation_mean_deg"] < w["rotation_mean_deg"]
                ),
            ),
        }
        for suffix, (text, meets) in tests.items():
            meeting, best = verdict(name, meets, short)
            s = estimates[name][best]["short"]
            measured = f"{s['translation_mean_m']:.4f} m, {s['rotation_mean_deg']:.3f}°"
            rows.append(
                (
                    f"{name}_{suffix}",
                    f"{LOGS[name]}: {text}",
                    short(estimates[name][best]),
                    best,
                    measured,
                    meeting,
                    True,
                )
            )
    tp = results["throughput"]
    rows.append(
        (
            "throughput",
            "whole Intel log at ≥ 500 scans/s (default matcher)",
            tp["scans_per_s"],
            DEFAULT,
            f"{tp['scans_per_s']:.0f} scans/s ({tp['scans_per_cpu_s']:.0f} per processor-s)",
            [DEFAULT] if tp["scans_per_s"] >= 500 else [],
            not quick,
        )
    )
    records, table = {}, []
    for key, text, value, best, measured, meeting, decided in rows:
        records[key] = {
            "met": bool(meeting) if decided else None,
            "matchers_meeting": meeting,
            "best": best,
            "value": value,
        }
        met = ("yes: " + ", ".join(meeting) if meeting else "no") if decided else "not decided"
        table.append([text, f"{measured} ({best})", met])
    return records, pd.DataFrame(table, columns=["goal", "best measured (matcher)", "met"])


def reproduction(results: dict) -> list[dict]:
    """``results["reproduction"]``: the thesis's real-data items and what stands in for them."""
    from ladar_core.evaluation.results import reproduction_row

    ts = results["timestamps"]
    errors = {k: v["used_relations"]["translation_mean_m"] for k, v in results["rates"].items()}
    best_rate = min(errors, key=errors.get)
    return [
        reproduction_row(
            "Fig 4.14",
            "dropped frames seen in the scan time stamps",
            "9–9.5 Hz on average instead of 10",
            f"Intel {ts['intel']['effective_rate_hz']:.2f} Hz of "
            f"{ts['intel']['nominal_rate_hz']:.2f} nominal ({ts['intel']['reversals']} stamps "
            f"step back); ACES {ts['aces']['effective_rate_hz']:.2f} Hz of "
            f"{ts['aces']['nominal_rate_hz']:.2f}",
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
                for k, v in errors.items()
            )
            + " (Intel, relations ≤ 10 s)",
            "reproduced" if best_rate == "all" else "differs",
            "" if best_rate == "all" else "a lower rate scored better on the relations",
        ),
        reproduction_row(
            "Fig 4.19–4.22",
            "position error after about a minute on a real run",
            "about 40 cm (total station)",
            _minute_text(results["one_minute_analogue"], "({} relations of 30 s–5 min)"),
            "stand-in",
            "public logs scored by Kümmerle's relations instead of a total station: corridors "
            "and rooms over minutes, not one run around one room",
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
