"""Chapter 11's section on the scene family: every matcher on scenes, scanners and paths that no
default was tuned on (:mod:`ladar_core.evaluation.generality`), its table, the family drawn, the
drift of every run, and the default matcher's worst runs drawn on their scenes."""

from __future__ import annotations

import functools

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.generality import constrained_runs, family_run, summarize
from ladar_core.evaluation.jobs import run_jobs
from ladar_core.plotting import plot_path, plot_scene
from ladar_core.sim.scene_family import family_member

DEFAULT = "histogram"
COLOURS = {
    "thesis": "tab:gray",
    "histogram": "tab:red",
    "icp": "tab:blue",
    "icp-point": "tab:cyan",
    "lines": "tab:green",
}
TABLE_COLUMNS = {
    "median": "drift median (cm/min)",
    "p90": "drift p90 (cm/min)",
    "worst": "drift worst (cm/min)",
    "heading_p90": "heading p90 (°/min)",
    "above_10": "runs > 10 cm/min",
    "above_3x_icp": "runs > 3× ICP",
    "beyond_3sigma": "axes beyond 3σ (%)",
}


def family_runs(count: int, matchers, workers: int) -> list[dict]:
    """:func:`family_run` (with poses) of members ``0 .. count - 1`` — the first of the members
    ``make bench`` runs — on ``workers`` processes."""
    run = functools.partial(family_run, matchers=tuple(matchers), keep_poses=True)
    return run_jobs(run, range(count), workers=workers)


def for_results(runs: list[dict]) -> list[dict]:
    """The runs without their poses, for the chapter's results JSON."""
    return [
        {
            **run,
            "matchers": {
                name: {k: v for k, v in m.items() if k not in ("poses", "truth")}
                for name, m in run["matchers"].items()
            },
        }
        for run in runs
    ]


def family_table(runs: list[dict], matchers) -> pd.DataFrame:
    """Per matcher the summary over all runs and over the runs the scene constrains (the two
    blocks of rows)."""
    blocks = {}
    for label, subset in (("all runs", runs), ("constrained runs", constrained_runs(runs))):
        rows = {}
        for name in matchers:
            s = summarize(subset, name)
            if not s["runs"]:
                continue
            rows[name] = {
                **{k: s["drift_cm_per_min"][k] for k in ("median", "p90", "worst")},
                "heading_p90": s["heading_deg_per_min"]["p90"],
                "above_10": s["runs_above_10_cm_per_min"],
                "above_3x_icp": s["runs_worse_than_3x_icp"],
                "beyond_3sigma": 100 * s["share_beyond_3sigma"],
            }
        frame = pd.DataFrame(rows).T
        frame[["above_10", "above_3x_icp"]] = frame[["above_10", "above_3x_icp"]].astype(int)
        blocks[f"{label} ({len(subset)})"] = frame.rename(columns=TABLE_COLUMNS)
    return pd.concat(blocks, names=["runs", "matcher"]).round(2)


def plot_family(runs: list[dict], count: int = 8):
    """The first ``count`` members: scene walls and true path, titled by kind and scanner."""
    columns = 4
    rows = -(-min(count, len(runs)) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(12, 3.2 * rows), squeeze=False)
    for ax, run in zip(axes.flat, runs[:count], strict=False):
        p = run["parameters"]
        plot_scene(family_member(p["seed"]).scene, ax, linewidth=1.0)
        plot_path(
            run["matchers"][DEFAULT]["truth"],
            ax,
            color="tab:red",
            label=None,
            start_label=None,
            end_label=None,
        )
        ax.set_title(f"{p['seed']}: {_scanner(p)}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    for ax in axes.flat[len(runs[:count]) :]:
        ax.axis("off")
    fig.tight_layout()
    return fig


def plot_drift(runs: list[dict], matchers):
    """Every run's drift per matcher (log scale): filled where the scene constrains the motion,
    open where it does not."""
    constrained = {r["parameters"]["seed"] for r in constrained_runs(runs)}
    fig, ax = plt.subplots(figsize=(9, 4))
    rng = np.random.default_rng(0)  # the horizontal jitter of the marks, nothing else
    for i, name in enumerate(matchers):
        drift = np.array([r["matchers"][name]["drift_cm_per_min"] for r in runs])
        filled = np.array([r["parameters"]["seed"] in constrained for r in runs])
        x = i + rng.uniform(-0.2, 0.2, drift.size)
        colour = COLOURS.get(name, "k")
        ax.scatter(x[filled], drift[filled], color=colour, s=22)
        ax.scatter(x[~filled], drift[~filled], facecolor="none", edgecolor=colour, s=22)
        ax.plot([i - 0.3, i + 0.3], [np.median(drift)] * 2, color="k", linewidth=2)
    ax.axhline(10.0, color="k", linestyle=":", linewidth=1)
    ax.set_yscale("log")
    ax.set_xticks(range(len(matchers)), matchers)
    ax.set_ylabel("drift (cm/min, largest error over the run's minutes)")
    fig.tight_layout()
    return fig


def worst_runs(runs: list[dict], count: int = 2) -> list[dict]:
    """The default matcher's ``count`` worst runs among those the scene constrains."""
    subset = constrained_runs(runs)
    return sorted(subset, key=lambda r: -r["matchers"][DEFAULT]["drift_cm_per_min"])[:count]


def plot_worst(runs: list[dict], others=("icp",)):
    """Each run on its scene: the truth, the default matcher's path and ``others``'."""
    fig, axes = plt.subplots(1, len(runs), figsize=(6 * len(runs), 5), squeeze=False)
    for ax, run in zip(axes.flat, runs, strict=True):
        p = run["parameters"]
        plot_scene(family_member(p["seed"]).scene, ax, color="0.55", linewidth=1.0, label="walls")
        truth = run["matchers"][DEFAULT]["truth"]
        plot_path(truth, ax, color="k", label="truth", start_label=None, end_label=None)
        for name in (DEFAULT, *others):
            m = run["matchers"][name]
            plot_path(
                m["poses"],
                ax,
                color=COLOURS.get(name, "k"),
                label=f"{name}: {m['drift_cm_per_min']:.0f} cm/min",
                start_label=None,
                end_label=None,
            )
        ax.set_title(
            f"member {p['seed']}: {_scanner(p)}, {p['speed_mps']:.1f} m/s, "
            f"{p['turn_rate_dps']:.0f}°/s",
            fontsize=9,
        )
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return fig


def _scanner(parameters: dict) -> str:
    """A member's kind and scanner in words: "corridor, 180° at 1°, 5 Hz"."""
    p = parameters
    return f"{p['kind']}, {p['fov_deg']:.0f}° at {p['resolution_deg']:g}°, {p['rate_hz']:g} Hz"


def prose_values(runs: list[dict], matchers) -> dict:
    """The numbers the section's prose quotes, keyed by glue name."""
    constrained = constrained_runs(runs)
    out = {
        "ch11_family_runs": len(runs),
        "ch11_family_constrained": len(constrained),
    }
    for label, subset in (("all", runs), ("constrained", constrained)):
        for name in matchers:
            s = summarize(subset, name)
            if not s["runs"]:
                continue
            key = f"ch11_family_{label}_{name.replace('-', '_')}"
            out[f"{key}_median"] = s["drift_cm_per_min"]["median"]
            out[f"{key}_p90"] = s["drift_cm_per_min"]["p90"]
            out[f"{key}_sigma_pct"] = 100 * s["share_beyond_3sigma"]
            out[f"{key}_above_3x_icp"] = s["runs_worse_than_3x_icp"]
    worst = worst_runs(runs, 1)
    if worst:
        p = worst[0]["parameters"]
        out["ch11_family_worst_seed"] = p["seed"]
        out["ch11_family_worst_kind"] = p["kind"]
        out["ch11_family_worst_rate"] = p["rate_hz"]
    return out
