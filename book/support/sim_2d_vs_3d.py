"""Chapter 6 (``06_2d_vs_3d.py``): the settings of the 2D against 3D comparison, the statistics
it records, and its figures and tables.

The chapter flies the thesis's Fig 4.11 (Profile 4, 4 cm, filter 15) and Fig 4.12 (Profile 1,
2 cm, filter 10) settings in 2D and 3D with the thesis's matcher (rotation searched over the whole
circle, ``"exact"``, or bounded to ±45° per scan, ``"bounded"``) on snapshot and realistic scans,
and the improved matcher on realistic scans (2D, 3D and 3D levelled). Settings are labelled
``"<profile> <method> <scans> <mode>"``, e.g. ``"P4 bounded snapshot 3D"``.

(The module is not called ``2d_vs_3d``: a Python module name cannot start with a digit.)
"""

from __future__ import annotations

import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.experiments import (
    Trial,
)
from ladar_core.evaluation.results import reproduction_row
from ladar_core.evaluation.trial_statistics import (
    SweepOutcome,
    select_rows,
    summary_table,
)
from ladar_core.plotting import plot_error_bands

BOUND_DEG = 45.0
"""The bound on the rotation searched per scan (degrees), ``ThesisConfig.max_rotation_deg``."""
MODES = ("2D", "3D")
IMPROVED_MODES = ("2D", "3D", "3D levelled")
PROFILES = ("P4", "P1")
COLOURS = {"2D": "tab:blue", "3D": "tab:orange", "3D levelled": "tab:green"}
WIDER = 1.25
"""σ ratios within 1/WIDER–WIDER are "about equal" at 25 trials."""
HALLWAY_X = 21.0
"""East of the room's east wall (m): in the hallway."""
TRAJECTORIES = {"P4": "profile4", "P1": "profile1"}


def figure_settings(duration=None) -> dict[str, Trial]:
    """The thesis's two settings: ``"P4"`` (Fig 4.11) and ``"P1"`` (Fig 4.12).

    Parameters
    ----------
    duration : float, optional
        Seconds of each flight to fly (None: all of it).

    Returns
    -------
    dict of str to Trial
    """
    return {
        "P4": Trial(trajectory="profile4", noise=0.04, filter_setting=15, duration=duration),
        "P1": Trial(trajectory="profile1", noise=0.02, filter_setting=10, duration=duration),
    }


def setting(figures: dict, profile: str, method: str, scans: str, mode: str) -> Trial:
    """One labelled setting.

    Parameters
    ----------
    figures : dict
        From :func:`figure_settings`.
    profile : {"P4", "P1"}
    method : {"exact", "bounded", "improved"}
        Whole-circle rotation search, ±45°, or the improved matcher.
    scans : {"snapshot", "realistic"}
    mode : {"2D", "3D", "3D levelled"}

    Returns
    -------
    Trial
        Labelled ``"<profile> <method> <scans> <mode>"``.
    """
    changes = {"mode": mode[:2].lower(), "in_scan_motion": scans == "realistic"}
    if method == "bounded":
        changes["matcher_settings"] = {"max_rotation_deg": BOUND_DEG}
    if method == "improved":
        changes.update(matcher="histogram", filter_setting=0, level=mode.endswith("levelled"))
    label = f"{profile} {method} {scans} {mode}"
    return dataclasses.replace(figures[profile], label=label, **changes)


def setting_groups(figures: dict, trials: int, realistic_trials: int, improved_trials: int):
    """The chapter's three groups of settings with their trial counts, the long trials first.

    Parameters
    ----------
    figures : dict
        From :func:`figure_settings`.
    trials, realistic_trials, improved_trials : int
        Trials per setting: snapshot scans, realistic scans (thesis's matcher), improved matcher.

    Returns
    -------
    list of (list of Trial, int)
        As :func:`ladar_core.evaluation.experiments.sweeps` takes them.
    """
    improved = [
        setting(figures, p, "improved", "realistic", m) for p in figures for m in IMPROVED_MODES
    ]
    snapshot = [
        setting(figures, p, method, "snapshot", m)
        for p in figures
        for method in ("exact", "bounded")
        for m in MODES
    ]
    realistic = [setting(figures, p, "bounded", "realistic", m) for p in figures for m in MODES]
    return [(improved, improved_trials), (snapshot, trials), (realistic, realistic_trials)]


def hallway_window(trajectory) -> tuple[float, float]:
    """First and last time (s) the trajectory is east of the room's east wall (in the hallway)."""
    inside = trajectory.times[trajectory.positions[:, 0] > HALLWAY_X]
    return (float(inside.min()), float(inside.max()))


class Outcome(SweepOutcome):
    """A sweep's errors in the navigation frame and their statistics, by setting label.

    Parameters
    ----------
    swept : pandas.DataFrame
        From :func:`~ladar_core.evaluation.experiments.sweeps`.
    flights : dict
        Trajectory name to its replayed flight (``builtin_profile``), for the start poses.
    """

    def __init__(self, swept: pd.DataFrame, flights: dict):
        self.flights = flights
        starts = {
            name: f.trajectory.to_2d().interpolate(f.trajectory.start)
            for name, f in flights.items()
        }
        super().__init__(swept, starts, by="label", threshold_deg=BOUND_DEG)

    def final_stats(self, label: str) -> dict:
        """Final errors over the trials of a setting (cm, degrees) and its wrong turns."""
        summary = self.summary(label=label)
        keys = ("trials", "x_mean_cm", "x_std_cm", "y_mean_cm", "y_std_cm", "position_mean_cm")
        keys += ("position_worst_cm", "heading_mean_deg", "heading_std_deg", "wrong_turns")
        stats = {k: summary[k] for k in keys}
        stats["trials"] = int(stats["trials"])
        return stats

    def spread_ratio(self, label_3d: str, label_2d: str) -> dict:
        """σ of one setting over σ of another: at the end, and averaged over the run after its
        first 2 s (x, y and heading)."""
        a, b = self.band(label=label_3d), self.band(label=label_2d)
        late = b["time"].to_numpy() >= 2.0
        out = {}
        for e, name in (("ex", "x"), ("ey", "y"), ("eheading", "heading")):
            sa, sb = a[f"{e}_std"].to_numpy(), b[f"{e}_std"].to_numpy()
            out[f"{name}_final"] = sa[-1] / sb[-1]
            out[f"{name}_mean_over_run"] = sa[late].mean() / sb[late].mean()
        return out

    def wrong_turns(self, hallway: tuple[float, float]) -> dict:
        """Wrong turns per snapshot setting (keys ``p4_exact_2d`` …), and when and where Profile
        4's first ones happened (``p4_first_time_s``: earliest and latest; ``p4_in_hallway``)."""
        labels = [
            f"{p} {m} snapshot {mode}"
            for p in PROFILES
            for m in ("exact", "bounded")
            for mode in MODES
        ]
        out = {
            label.replace(" snapshot", "").replace(" ", "_").lower(): self.final_stats(label)[
                "wrong_turns"
            ]
            for label in labels
        }
        wrong = self.turns[self.turns["label"].str.contains(" exact ") & self.turns["failed"]]
        first = wrong.loc[wrong["label"].str.startswith("P4"), "first_time"]
        out["p4_first_time_s"] = [float(first.min()), float(first.max())]
        out["p4_in_hallway"] = int(first.between(*hallway).sum())
        return out

    def bounded_vs_exact(self) -> pd.DataFrame:
        """Whether each bounded trial equals its whole-circle twin (common seeds) up to the split:
        the twin's first wrong turn, or the first scan the bounded search keeps where the whole
        circle's rejected a tie, whichever comes first. One row per profile and mode."""
        rows = []
        for profile in PROFILES:
            for mode in MODES:
                exact = self.frame[self.frame["label"] == f"{profile} exact snapshot {mode}"]
                bounded = self.frame[self.frame["label"] == f"{profile} bounded snapshot {mode}"]
                both = exact.merge(bounded, on=["replicate", "time"], suffixes=("", "_b"))
                first = select_rows(self.turns, label=f"{profile} exact snapshot {mode}")
                first = first.set_index("replicate")
                rescued = (
                    both.loc[~both["usable"] & both["usable_b"]].groupby("replicate")["time"].min()
                )
                split = pd.concat([first["first_time"], rescued], axis=1).min(axis=1)
                before = both["time"] < both["replicate"].map(split).fillna(np.inf)
                columns = ["ex", "ey", "eheading"]
                same = np.array_equal(
                    both.loc[before, columns].to_numpy(),
                    both.loc[before, [f"{c}_b" for c in columns]].to_numpy(),
                )
                rescued_first = rescued.reindex(first.index) < first["first_time"].fillna(np.inf)
                rows.append(
                    {
                        "setting": f"{profile} {mode}",
                        "trials split by a wrong turn": int(first["failed"].sum()),
                        "trials split by a rescued tie first": int(rescued_first.sum()),
                        "scans compared before the split": int(before.sum()),
                        "identical": bool(same),
                    }
                )
        return pd.DataFrame(rows).set_index("setting")

    def record_figure(self, profile: str, thesis: str) -> dict:
        """A figure's results: the final statistics of 2D and 3D (bounded search, snapshot
        scans), the σ ratios of 3D over 2D, and the thesis's finding."""
        entry = {m.lower(): self.final_stats(f"{profile} bounded snapshot {m}") for m in MODES}
        entry["sigma_ratio_3d_over_2d"] = self.spread_ratio(
            f"{profile} bounded snapshot 3D", f"{profile} bounded snapshot 2D"
        )
        entry["thesis"] = thesis
        return entry

    def realistic_scans(self) -> dict:
        """Final errors of the thesis's matcher (bounded) on snapshot against realistic scans,
        keyed ``p4_2d`` …"""
        out = {}
        for profile in PROFILES:
            for mode in MODES:
                snap = self.final_stats(f"{profile} bounded snapshot {mode}")
                real = self.final_stats(f"{profile} bounded realistic {mode}")
                out[f"{profile}_{mode}".lower()] = {
                    "snapshot_position_mean_cm": snap["position_mean_cm"],
                    "snapshot_heading_std_deg": snap["heading_std_deg"],
                    "realistic_position_mean_cm": real["position_mean_cm"],
                    "realistic_heading_mean_deg": real["heading_mean_deg"],
                    "realistic_heading_std_deg": real["heading_std_deg"],
                    "position_ratio": real["position_mean_cm"] / snap["position_mean_cm"],
                    "realistic_trials": real["trials"],
                }
        return out

    def improved(self) -> dict:
        """Final statistics of the improved matcher per profile and mode (``p4_3d_levelled`` …),
        with its degenerate matches per trial."""
        out = {}
        for profile in PROFILES:
            for mode in IMPROVED_MODES:
                label = f"{profile} improved realistic {mode}"
                entry = self.final_stats(label)
                degenerate = select_rows(self.frame, label=label)["degenerate"].sum()
                entry["degenerate_per_trial"] = float(degenerate) / entry["trials"]
                out[f"{profile} {mode}".replace(" ", "_").lower()] = entry
        return out

    def improved_sigma_ratio(self) -> dict:
        """σ ratios of the improved matcher's 3D and 3D levelled runs over its 2D run."""
        return {
            f"{p}_{name}".lower(): self.spread_ratio(
                f"{p} improved realistic {mode}", f"{p} improved realistic 2D"
            )
            for p in PROFILES
            for name, mode in (("3d", "3D"), ("levelled", "3D levelled"))
        }

    def plot_heading_traces(self, profile: str, hallway: tuple[float, float]):
        """Every trial's heading error (unwrapped) of the whole-circle search, 2D and 3D."""
        fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), sharey=True)
        for ax, mode in zip(axes, MODES, strict=True):
            label = f"{profile} exact snapshot {mode}"
            runs = select_rows(self.frame, label=label).pivot(
                index="time", columns="replicate", values="eheading"
            )
            ax.axvspan(*hallway, color="0.85", label="in the hallway")
            unwrapped = np.degrees(np.unwrap(runs.to_numpy(), axis=0))  # jumps as steps
            ax.plot(runs.index, unwrapped, color="tab:red", linewidth=0.6)
            turned = self.final_stats(label)["wrong_turns"]
            ax.set_title(f"{mode}: {turned} of {runs.shape[1]} trials turn")
            ax.set_xlabel("time (s)")
        axes[0].set_ylabel("heading error (deg)")
        axes[0].legend(loc="upper left")
        fig.suptitle("Whole-circle rotation search: every trial's heading")
        return fig

    def plot_2d_3d(self, profile: str, title: str, hallway=None):
        """x, y and heading error, mean ± σ over trials, 2D against 3D (bounded, snapshot)."""
        fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        for mode in MODES:
            band = self.band(label=f"{profile} bounded snapshot {mode}")
            plot_error_bands(band, axes, label=mode, color=COLOURS[mode])
        if hallway is not None:
            for ax in axes:
                ax.axvspan(*hallway, color="0.9", zorder=0)
        axes[0].legend(loc="upper left", ncols=2)
        fig.suptitle(title)
        fig.tight_layout()
        return fig

    def spread_gap(self, profile: str, around_s: float, half_width_s: float = 1.0) -> dict:
        """The 3D position spread √(σx² + σy²) less the 2D one (bounded search, snapshot scans):
        what it gains from ``half_width_s`` before to ``half_width_s`` after ``around_s``
        (``gain_cm``), and its value at the end (``final_cm``)."""
        (time, s2), (_, s3) = (
            self._position_spread(f"{profile} bounded snapshot {m}") for m in MODES
        )
        gap = s3 - s2
        before, after = np.interp([around_s - half_width_s, around_s + half_width_s], time, gap)
        return {"gain_cm": float(after - before), "final_cm": float(gap[-1])}

    def _position_spread(self, label: str):
        band = self.band(label=label)
        return band["time"].to_numpy(), 100 * np.hypot(band["ex_std"], band["ey_std"]).to_numpy()

    def plot_tilt_and_spread(self, duration=None):
        """The tilt along both profiles (top) and the spread of the position error over the
        trials, 2D against 3D (bottom)."""
        fig, axes = plt.subplots(2, 2, figsize=(12, 5.5), sharex="col", height_ratios=[1, 1.4])
        for col, profile in enumerate(PROFILES):
            name = TRAJECTORIES[profile]
            times, tilt = tilt_deg(self.flights[name].trajectory)
            axes[0, col].plot(times, tilt, color="k", linewidth=0.8)
            axes[0, col].set_ylabel("tilt (deg)")
            axes[0, col].set_title(f"{name}: roll and pitch combined")
            for mode in MODES:
                time, spread = self._position_spread(f"{profile} bounded snapshot {mode}")
                axes[1, col].plot(time, spread, color=COLOURS[mode], label=mode)
            axes[1, col].set_ylabel("position spread (cm)")
            axes[1, col].set_xlabel("time (s)")
            axes[1, col].legend(loc="upper left")
            if duration is not None:
                axes[0, col].set_xlim(0, duration)
        fig.suptitle(
            "Tilt along the profiles (top) and the spread of the position error over trials"
        )
        fig.tight_layout()
        return fig

    def plot_improved(self, hallway: tuple[float, float], trials: int):
        """The improved matcher on realistic scans, 2D, 3D and 3D levelled, both profiles."""
        fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex="col")
        for col, profile in enumerate(PROFILES):
            for mode in IMPROVED_MODES:
                band = self.band(label=f"{profile} improved realistic {mode}")
                plot_error_bands(band, axes[:, col], label=mode, color=COLOURS[mode])
            axes[0, col].set_title(f"{TRAJECTORIES[profile]}, improved matcher")
        axes[0, 0].legend(loc="upper left", fontsize=8)
        for ax in axes[:, 0]:
            ax.axvspan(*hallway, color="0.9", zorder=0)
        fig.suptitle(f"Improved matcher, realistic scans, {trials} trials per setting")
        fig.tight_layout()
        return fig


def tilt_deg(trajectory):
    """Times (s) and tilt (roll and pitch combined, degrees) along a trajectory."""
    return trajectory.times, np.degrees(
        np.hypot(trajectory.attitudes[:, 0], trajectory.attitudes[:, 1])
    )


def tilt_peak(trajectory, duration=None) -> dict:
    """The largest tilt (degrees) and its time (s), within the first ``duration`` s."""
    times, tilt = tilt_deg(trajectory)
    if duration is not None:
        tilt = np.where(times <= duration, tilt, -np.inf)
    at = int(np.argmax(tilt))
    return {"deg": float(tilt[at]), "at_s": float(times[at])}


STATS_LABELS = {
    "wrong_turns": "wrong turns",
    "degenerate_per_trial": "degenerate matches per trial",
}


def _display(key: str) -> str:
    """``"p4_3d_levelled"`` as ``"P4 3D levelled"``."""
    return " ".join(w.upper() if w[:1] in "p23" else w for w in key.split("_"))


def stats_table(entry: dict, caption: str):
    """A display table of the :meth:`Outcome.final_stats` dicts among ``entry``'s values (a
    figure's record or :meth:`Outcome.improved`), one row per setting."""
    rows = {_display(k): v for k, v in entry.items() if isinstance(v, dict) and "trials" in v}
    return summary_table(rows, caption=caption, labels=STATS_LABELS)


def ratio_table(results: dict):
    """The σ ratios of 3D over 2D of Fig 4.11 and 4.12, at the end and over the run."""
    ratios = pd.DataFrame(
        {
            "Fig 4.11 (Profile 4)": results["fig4_11"]["sigma_ratio_3d_over_2d"],
            "Fig 4.12 (Profile 1)": results["fig4_12"]["sigma_ratio_3d_over_2d"],
        },
        dtype=float,
    ).T
    ratios.columns = [c.replace("_", " ") for c in ratios.columns]
    return ratios.style.format("{:.2f}").set_caption(
        "σ of 3D over σ of 2D (above 1: 3D more spread out), at the end and averaged over the run"
    )


def realistic_table(realistic: dict, trials: int):
    """Snapshot against realistic scans (:meth:`Outcome.realistic_scans`) as a display table."""
    table = pd.DataFrame(realistic).T
    table.index = [k.replace("_", " ").upper() for k in table.index]
    table.columns = [
        "snapshot |position| (cm)",
        "snapshot heading σ (°)",
        "realistic |position| (cm)",
        "realistic heading mean (°)",
        "realistic heading σ (°)",
        "ratio of |position|",
        "realistic trials",
    ]
    return (
        table.style.format("{:.1f}")
        .format("{:.0f}", subset=["realistic trials"])
        .set_caption(
            f"Final errors: snapshot scans ({trials} trials) vs realistic scans, thesis matcher "
            "(rotation ≤ 45°)"
        )
    )


def verdict(ratio: float) -> str:
    """ "wider", "narrower" or "about equal" for a σ ratio."""
    return "wider" if ratio > WIDER else ("narrower" if ratio < 1 / WIDER else "about equal")


def _means(entry: dict) -> str:
    return (
        f"x {entry['2d']['x_mean_cm']:.0f} / {entry['3d']['x_mean_cm']:.0f} cm, "
        f"y {entry['2d']['y_mean_cm']:.0f} / {entry['3d']['y_mean_cm']:.0f} cm, heading "
        f"{entry['2d']['heading_mean_deg']:.1f} / {entry['3d']['heading_mean_deg']:.1f}° (2D / 3D)"
    )


def _spreads(ratio: dict) -> str:
    return (
        f"σ 3D/2D at the end: x {ratio['x_final']:.2f}, y {ratio['y_final']:.2f}, heading "
        f"{ratio['heading_final']:.2f}; over the run: x {ratio['x_mean_over_run']:.2f}, "
        f"y {ratio['y_mean_over_run']:.2f}"
    )


def sigma_uncertainty_percent(trials: int) -> float:
    """The relative standard error of a σ estimated from ``trials`` normal draws (%)."""
    return 100 / math.sqrt(2 * (trials - 1))


def comparison_table(results: dict, trials: int):
    """Thesis against ours, one row per finding."""
    f11, f12 = results["fig4_11"], results["fig4_12"]
    r11, r12 = f11["sigma_ratio_3d_over_2d"], f12["sigma_ratio_3d_over_2d"]
    wt, real_p1 = results["wrong_turns"], results["realistic_scans"]["p1_2d"]
    similar = "means differ by less than the spread of single trials"
    rows = [
        [
            "Fig 4.11 (P4, 4 cm, f15): final means",
            "very similar, often coinciding",
            _means(f11),
            similar,
        ],
        [
            "Fig 4.11: spread",
            "3D more spread out, especially y at the end",
            _spreads(r11),
            f"y at the end {verdict(r11['y_final'])} in 3D; σ from {trials} trials is uncertain "
            f"by about ±{sigma_uncertainty_percent(trials):.0f} %",
        ],
        ["Fig 4.12 (P1, 2 cm, f10): final means", "similar", _means(f12), similar],
        [
            "Fig 4.12: spread",
            "3D larger ending σ",
            _spreads(r12),
            f"x at the end {verdict(r12['x_final'])}, y {verdict(r12['y_final'])} in 3D",
        ],
        [
            "wrong turns of the whole-circle search",
            "none reported",
            f"P4: {wt['p4_exact_2d']} (2D), {wt['p4_exact_3d']} (3D) of {trials}; P1: "
            f"{wt['p1_exact_2d']}, {wt['p1_exact_3d']}; bounded to ±45°: none",
            "our hallway is symmetric under a half turn; the figures use the bounded search",
        ],
        [
            "scans with in-scan motion",
            "not simulated (most likely)",
            f"P1 2D: |position| {real_p1['realistic_position_mean_cm']:.0f} cm vs "
            f"{real_p1['snapshot_position_mean_cm']:.0f} cm with snapshot scans "
            f"(× {real_p1['position_ratio']:.1f})",
            "a real scanner's beams span the 0.1 s revolution; the thesis's matcher assumes "
            "one pose per scan",
        ],
    ]
    frame = pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])
    return frame.style.hide(axis="index")


def reproduction(results: dict, trials: int) -> list[dict]:
    """The reproduction rows of Fig 4.11 and Fig 4.12: reproduced when 3D ends wider than 2D
    (y on Profile 4; x or y on Profile 1) by more than :data:`WIDER`."""
    wt = results["wrong_turns"]
    r11 = results["fig4_11"]["sigma_ratio_3d_over_2d"]
    r12 = results["fig4_12"]["sigma_ratio_3d_over_2d"]
    note = (
        "snapshot scans and the rotation search bounded to ±45° (the whole-circle search takes "
        f"wrong turns: P4 {wt['p4_exact_2d'] + wt['p4_exact_3d']} of {2 * trials} trials)"
    )
    return [
        reproduction_row(
            "Fig 4.11",
            "2D vs 3D on Profile 4 (4 cm, 10 Hz, filter 15)",
            "similar means; 3D more spread out, especially y at the end",
            _spreads(r11),
            "reproduced" if r11["y_final"] > WIDER else "differs",
            note,
        ),
        reproduction_row(
            "Fig 4.12",
            "2D vs 3D on Profile 1 (2 cm, 10 Hz, filter 10)",
            "similar; 3D larger ending σ",
            _spreads(r12),
            "reproduced" if max(r12["x_final"], r12["y_final"]) > WIDER else "differs",
            note,
        ),
    ]


def _mean_offset_cm(outcome: Outcome, label: str, reference: str, error: str = "ex") -> float:
    """The largest distance between two settings' mean errors along the run (cm)."""
    a, b = outcome.band(label=label), outcome.band(label=reference)
    gap = a[f"{error}_mean"].to_numpy() - b[f"{error}_mean"].to_numpy()
    return 100 * float(np.max(np.abs(gap)))


def glue_values(outcome: Outcome, results: dict, duration=None) -> dict:
    """The run's numbers the chapter's prose cites, keyed as glued (``ch06_…``), plain floats
    and ints."""
    wt, trials = results["wrong_turns"], results["trials"]
    ratios = [entry["position_ratio"] for entry in results["realistic_scans"].values()]
    room = [results["improved"][f"p1_{m}"] for m in ("2d", "3d", "3d_levelled")]
    hall = [results["improved"][f"p4_{m}"] for m in ("2d", "3d", "3d_levelled")]
    exact = select_rows(outcome.per_trial, label="P4 exact snapshot 2D")
    values = {
        "ch06_trials": trials,
        "ch06_sigma_uncertainty_pct": sigma_uncertainty_percent(trials),
        "ch06_p4_wrong_exact": wt["p4_exact_2d"] + wt["p4_exact_3d"],
        "ch06_p4_trials_exact": 2 * trials,
        "ch06_p1_wrong_exact": wt["p1_exact_2d"] + wt["p1_exact_3d"],
        "ch06_p4_first_turn_from_s": wt["p4_first_time_s"][0],
        "ch06_p4_first_turn_to_s": wt["p4_first_time_s"][1],
        "ch06_hallway_from_s": results["profile4_hallway_s"][0],
        "ch06_hallway_to_s": results["profile4_hallway_s"][1],
        "ch06_p4_exact_median_m": float(exact["epos"].median()),
        "ch06_realistic_ratio_min": min(ratios),
        "ch06_realistic_ratio_max": max(ratios),
        "ch06_improved_p1_position_cm": max(r["position_mean_cm"] for r in room),
        "ch06_improved_p1_heading_deg": max(abs(r["heading_mean_deg"]) for r in room),
        "ch06_improved_p4_worst_cm": max(r["position_worst_cm"] for r in hall),
        "ch06_improved_p1_x_offset_3d_cm": _mean_offset_cm(
            outcome, "P1 improved realistic 3D", "P1 improved realistic 2D"
        ),
        "ch06_improved_p1_x_offset_levelled_cm": _mean_offset_cm(
            outcome, "P1 improved realistic 3D levelled", "P1 improved realistic 2D"
        ),
    }
    for figure, profile in (("fig4_11", "P4"), ("fig4_12", "P1")):
        ratio = results[figure]["sigma_ratio_3d_over_2d"]
        for axis in ("x", "y"):
            values[f"ch06_{profile.lower()}_ratio_{axis}_final"] = float(ratio[f"{axis}_final"])
        peak = tilt_peak(outcome.flights[TRAJECTORIES[profile]].trajectory, duration)
        gap = outcome.spread_gap(profile, peak["at_s"])
        values[f"ch06_{profile.lower()}_gap_gain_cm"] = gap["gain_cm"]
        values[f"ch06_{profile.lower()}_gap_final_cm"] = gap["final_cm"]
        values[f"ch06_{profile.lower()}_tilt_peak_deg"] = peak["deg"]
        values[f"ch06_{profile.lower()}_tilt_peak_s"] = peak["at_s"]
    return {k: v if isinstance(v, int) else float(v) for k, v in values.items()}
