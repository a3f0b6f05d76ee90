"""Chapter 7 (``07_extended_run.py``): the extended run P1+P3+P1+P3 of the thesis's Fig 4.13,
its settings, the statistics it records, and its figures and tables.

Four settings, keyed ``exact_snapshot`` (the thesis's matcher as written, snapshot scans),
``bounded_snapshot`` (its rotation search bounded to ±45°), ``bounded_realistic`` (the same on
realistic scans) and ``improved_realistic`` (the improved matcher on realistic scans).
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
from ladar_core.evaluation.trial_statistics import SweepOutcome, select_rows
from ladar_core.plotting import plot_error_bands, plot_scene
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.trajectory import concatenate

PARTS = ("profile1", "profile3", "profile1", "profile3")
TRANSIT_S = 20.0
"""Seconds of each transit joining two profiles."""
HALLWAY_X = 21.0
"""East of the room's east wall (m): in the hallway."""
THESIS = {  # Fig 4.13 and the text around it
    "x_cm_inferred": math.sqrt(50.1**2 - 42.0**2),
    "y_cm": 42.0,
    "position_cm": 50.1,
    "heading_deg": 1.03,
    "growth_cm_per_min": 10.0,
    "spread_growth_cm_per_min": 15.0,
    "heading_growth_deg_per_min": 1.0,
    "heading_spread_growth_deg_per_min": 2.0,
    "duration_s": 236.0,
}
"""The thesis's numbers of Fig 4.13; its x error inferred from 50.1 and 42 cm."""
NAMES = {
    "exact_snapshot": "thesis-exact, snapshot scans",
    "bounded_snapshot": "rotation ≤ 45°, snapshot scans",
    "bounded_realistic": "rotation ≤ 45°, realistic scans",
    "improved_realistic": "improved, realistic scans",
}
GROWTH_KEYS = (
    "trials",
    "duration_s",
    "x_abs_mean_cm",
    "y_abs_mean_cm",
    "position_of_abs_means_cm",
    "x_mean_cm",
    "y_mean_cm",
    "position_of_means_cm",
    "x_std_cm",
    "y_std_cm",
    "heading_abs_mean_deg",
    "heading_mean_deg",
    "heading_std_deg",
    "x_cm_per_min",
    "y_cm_per_min",
    "x_std_cm_per_min",
    "y_std_cm_per_min",
    "heading_deg_per_min",
    "heading_std_deg_per_min",
)
"""The keys of :func:`~ladar_core.evaluation.trial_statistics.final_summary` the chapter keeps."""
COLOURS = {"bounded_snapshot": "tab:blue", "improved_realistic": "tab:green"}


def settings(trials, realistic_trials, improved_trials, filter_setting, improved_duration=None):
    """The four settings of the run, labelled by their keys, with their trial counts.

    Parameters
    ----------
    trials, realistic_trials, improved_trials : int
        Trials per setting: snapshot scans, realistic scans (thesis's matcher), improved matcher.
    filter_setting : int
        The thesis's matcher's filter setting.
    improved_duration : float, optional
        Seconds the improved matcher flies (None: the whole run).

    Returns
    -------
    list of (list of Trial, int)
        As :func:`ladar_core.evaluation.experiments.sweeps` takes them, the improved matcher's
        long trials first.
    """
    base = Trial(trajectory="+".join(PARTS), noise=0.02, filter_setting=filter_setting, rate=10.0)
    bound = {"max_rotation_deg": 45.0}
    chosen = {
        "improved_realistic": (
            dict(matcher="histogram", filter_setting=0, duration=improved_duration),
            improved_trials,
        ),
        "exact_snapshot": (dict(in_scan_motion=False), trials),
        "bounded_snapshot": (dict(in_scan_motion=False, matcher_settings=bound), trials),
        "bounded_realistic": (dict(matcher_settings=bound), realistic_trials),
    }
    return [
        (dataclasses.replace(base, label=key, **changes), count)
        for key, (changes, count) in chosen.items()
    ]


@dataclasses.dataclass
class Flight:
    """The joined flight P1+P3+P1+P3, its hallway visits and where its segments start.

    Parameters
    ----------
    segments : sequence of Trajectory
        The replayed profiles of :data:`PARTS`, in order.
    """

    segments: list

    def __post_init__(self):
        self.trajectory = concatenate(self.segments, transit=TRANSIT_S)
        self.inside = self.trajectory.positions[:, 0] > HALLWAY_X
        edges = np.flatnonzero(np.diff(self.inside.astype(int))) + 1
        times = self.trajectory.times
        self.hallway_s = [tuple(float(t) for t in times[pair]) for pair in edges.reshape(-1, 2)]
        durations = [s.duration + TRANSIT_S for s in self.segments[:-1]]
        self.segment_starts_s = np.cumsum([0.0, *durations])

    def record(self) -> dict:
        """Its duration (s), path length (m), segment starts (s) and hallway visits (s)."""
        steps = np.diff(self.trajectory.positions[:, :2], axis=0)
        return {
            "duration_s": self.trajectory.duration,
            "path_length_m": float(np.linalg.norm(steps, axis=1).sum()),
            "segment_starts_s": self.segment_starts_s,
            "hallway_s": self.hallway_s,
        }

    def plot(self):
        """The path in the room, the hallway visits in red."""
        ax = plot_scene(builtin_scene("ant"))
        xy = self.trajectory.positions[:, :2]
        ax.plot(*np.where(self.inside[:, None], np.nan, xy).T, color="tab:blue", linewidth=1,
                label="in the room")  # fmt: skip
        ax.plot(*np.where(self.inside[:, None], xy, np.nan).T, color="tab:red", linewidth=2,
                label="in the hallway")  # fmt: skip
        ax.plot(*xy[0], "k^", label="start and end")
        ax.set(xlim=(-1, 25), ylim=(-1, 16), xlabel="x (m)", ylabel="y (m)")
        ax.legend(loc="lower left", bbox_to_anchor=(0.0, 0.05))
        length = self.record()["path_length_m"]
        ax.set_title(f"P1 + P3 + P1 + P3: {self.trajectory.duration:.0f} s, {length:.0f} m")
        return ax.figure

    def shade(self, ax, transits=False):
        """Grey bands for the hallway visits (and faint purple ones for the transits)."""
        for start, end in self.hallway_s:
            ax.axvspan(start, end, color="0.9" if transits else "0.85", zorder=0)
        if transits:
            for start in self.segment_starts_s[1:]:
                ax.axvspan(start - TRANSIT_S, start, color="tab:purple", alpha=0.07, zorder=0)


class Outcome(SweepOutcome):
    """A sweep's errors in the navigation frame and their statistics, by setting key.

    Parameters
    ----------
    swept : pandas.DataFrame
        From :func:`~ladar_core.evaluation.experiments.sweeps`.
    flight : Flight
    """

    def __init__(self, swept: pd.DataFrame, flight: Flight):
        self.flight = flight
        trajectory = flight.trajectory
        start = {"+".join(PARTS): trajectory.to_2d().interpolate(trajectory.start)}
        super().__init__(swept, start, by="label", threshold_deg=45.0)

    def growth(self, key: str) -> dict:
        """Final errors over the trials of a setting and their growth per minute (cm, deg)."""
        summary = self.summary(label=key)
        stats = {name: summary[name] for name in GROWTH_KEYS}
        stats["trials"] = int(stats["trials"])
        stats["wrong_turns"] = summary["wrong_turns"]
        return stats

    def wrong_turns(self) -> dict:
        """The whole-circle search's wrong turns: trials that took one (``exact``; the bounded
        search's, ``bounded``), how many of the first ones fell in a hallway visit, the earliest,
        and the median final position error of the whole-circle trials (cm)."""
        turns = self.turns
        wrong = turns[(turns["label"] == "exact_snapshot") & turns["failed"]]
        first = wrong["first_time"].to_numpy()
        in_a_visit = np.zeros(first.size, dtype=bool)
        for start, end in self.flight.hallway_s:
            in_a_visit |= (first >= start) & (first <= end)
        bounded = select_rows(turns, label="bounded_snapshot")["failed"].sum()
        exact = select_rows(self.per_trial, label="exact_snapshot")
        return {
            "exact": len(wrong),
            "bounded": int(bounded),
            "first_in_a_hallway_visit": int(in_a_visit.sum()),
            "first_time_min_s": float(first.min()) if first.size else None,
            "exact_final_position_median_cm": 100 * float(exact["epos"].median()),
        }

    def spread_decay(self) -> dict:
        """The position spread √(σx² + σy²) of the bounded thesis matcher: its largest value and
        when, its final value, and its largest fall below its running maximum and when (cm, s)."""
        band = select_rows(self.bands, label="bounded_snapshot")
        sigma = np.hypot(band["ex_std"].to_numpy(), band["ey_std"].to_numpy())
        falls = np.maximum.accumulate(sigma) - sigma
        times = band["time"].to_numpy()
        return {
            "largest_fall_cm": 100 * float(falls.max()),
            "at_s": float(times[np.argmax(falls)]),
            "final_cm": 100 * float(sigma[-1]),
            "max_cm": 100 * float(sigma.max()),
            "max_at_s": float(times[np.argmax(sigma)]),
        }

    def plot_heading_traces(self):
        """Every trial's heading error (unwrapped) of the whole-circle search."""
        runs = select_rows(self.frame, label="exact_snapshot").pivot(
            index="time", columns="replicate", values="eheading"
        )
        fig, ax = plt.subplots(figsize=(11, 3.8))
        self.flight.shade(ax)
        ax.plot(runs.index, np.degrees(np.unwrap(runs.to_numpy(), axis=0)), color="tab:red", lw=0.6)
        ax.set(xlabel="time (s)", ylabel="heading error (deg)")
        wrong = int(select_rows(self.turns, label="exact_snapshot")["failed"].sum())
        ax.set_title(
            f"Whole-circle rotation search: {wrong} of {runs.shape[1]} trials take a wrong turn "
            "(grey: in the hallway)"
        )
        return fig

    def plot_errors(self, filter_setting: int):
        """Fig 4.13: x, y and heading error along the run, mean ± σ over the trials, of the
        bounded thesis matcher (snapshot scans) and the improved matcher (realistic scans)."""
        fig, axes = plt.subplots(3, 1, figsize=(11, 8.5), sharex=True)
        for key, colour in COLOURS.items():
            band = select_rows(self.bands, label=key)
            plot_error_bands(band, axes, label=NAMES[key], color=colour)
        for ax in axes:
            self.flight.shade(ax, transits=True)
        axes[0].legend(loc="upper left", ncols=2, fontsize=8)
        fig.suptitle(
            f"Fig 4.13 — P1+P3+P1+P3, 10 Hz, 2 cm, filter {filter_setting}: mean ± σ over trials"
        )
        fig.tight_layout()
        return fig


QUANTITIES = {  # row: (key of Outcome.growth(), key of THESIS or None)
    "x mean (cm)": ("x_mean_cm", "x_cm_inferred"),
    "y mean (cm)": ("y_mean_cm", "y_cm"),
    "length of the mean (cm)": ("position_of_means_cm", "position_cm"),
    "heading mean (°)": ("heading_mean_deg", "heading_deg"),
    "x mean magnitude (cm)": ("x_abs_mean_cm", None),
    "y mean magnitude (cm)": ("y_abs_mean_cm", None),
    "heading mean magnitude (°)": ("heading_abs_mean_deg", None),
    "x growth (cm/min)": ("x_cm_per_min", "growth_cm_per_min"),
    "y growth (cm/min)": ("y_cm_per_min", "growth_cm_per_min"),
    "x σ growth (cm/min)": ("x_std_cm_per_min", "spread_growth_cm_per_min"),
    "y σ growth (cm/min)": ("y_std_cm_per_min", "spread_growth_cm_per_min"),
    "heading growth (°/min)": ("heading_deg_per_min", "heading_growth_deg_per_min"),
    "heading σ growth (°/min)": ("heading_std_deg_per_min", "heading_spread_growth_deg_per_min"),
    "run (s)": ("duration_s", "duration_s"),
}


def thesis_table(stats: dict, improved_duration=None):
    """The final errors and growth per minute against the thesis's, one column per setting."""
    columns = {"thesis": {row: THESIS[t] if t else np.nan for row, (_, t) in QUANTITIES.items()}}
    columns["thesis"]["trials"] = 25
    for key in ("bounded_snapshot", "bounded_realistic", "improved_realistic"):
        columns[NAMES[key]] = {row: stats[key][field] for row, (field, _) in QUANTITIES.items()}
        columns[NAMES[key]]["trials"] = stats[key]["trials"]
    caption = (
        "After the run: final errors and growth per minute (the thesis's x inferred from 50.1 "
        "and 42 cm; its means read as signed means)"
    )
    if improved_duration is not None:
        caption += f"; improved: its first {improved_duration:.0f} s only"
    return pd.DataFrame(columns).style.format("{:.1f}", na_rep="—").set_caption(caption)


def comparison_table(results: dict):
    """Thesis against ours, one row per finding."""
    stats, wt = results["settings"], results["wrong_turns"]
    b, r, i = (stats[k] for k in ("bounded_snapshot", "bounded_realistic", "improved_realistic"))
    rows = [
        [
            "run length",
            "3 min 56 s (P1+P3+P1+P3)",
            f"{results['flight']['duration_s']:.0f} s, last scan at {b['duration_s']:.1f} s",
            "our joins are 20 s transits; the thesis does not say how it joined the profiles",
        ],
        [
            "final mean error x, y; length",
            f"{THESIS['x_cm_inferred']:.1f} cm (inferred), 42 cm; 50.1 cm",
            f"{b['x_mean_cm']:.0f} cm, {b['y_mean_cm']:.0f} cm; {b['position_of_means_cm']:.0f} "
            f"cm (magnitudes {b['x_abs_mean_cm']:.0f}, {b['y_abs_mean_cm']:.0f} cm)",
            "rotation ≤ 45°, snapshot scans, filter 10; our flight turns and brakes where the "
            "thesis's need not have",
        ],
        [
            "final heading error",
            "1.03°",
            f"{b['heading_mean_deg']:+.2f}° signed, {b['heading_abs_mean_deg']:.2f}° magnitude",
            "the heading turns every later step into position error",
        ],
        [
            "growth x, y (cm/min)",
            "about 10 each, ±15",
            f"{b['x_cm_per_min']:.0f}, {b['y_cm_per_min']:.0f}; σ "
            f"{b['x_std_cm_per_min']:.0f}, {b['y_std_cm_per_min']:.0f}",
            "mean magnitude and σ at the end over the run's length",
        ],
        [
            "growth heading (°/min)",
            "about 1, ±2",
            f"{b['heading_deg_per_min']:.2f}, σ {b['heading_std_deg_per_min']:.2f}",
            "the thesis's 1.03° after 3.93 min would be 0.26°/min",
        ],
        [
            "wrong turns in the hallway",
            "none shown",
            f"{wt['exact']} of {results['trials']} trials (whole-circle search), "
            f"{wt['bounded']} bounded to ±45°",
            "our hallway looks the same turned by 180°",
        ],
        [
            "realistic scans (beams along the revolution)",
            "not simulated (most likely)",
            f"{r['position_of_abs_means_cm']:.0f} cm, {r['heading_abs_mean_deg']:.1f}° "
            f"({r['trials']} trials)",
            "the thesis's matcher assumes one pose per scan",
        ],
        [
            "improved matcher (realistic scans)",
            "—",
            f"{i['position_of_abs_means_cm']:.0f} cm, {i['heading_abs_mean_deg']:.2f}° after "
            f"{i['duration_s']:.0f} s ({i['trials']} trials)",
            "prediction, keyframes, de-skewing, refinement",
        ],
    ]
    frame = pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])
    return frame.style.hide(axis="index")


def ratios_to_thesis(bounded: dict) -> tuple[float, float]:
    """The bounded run's length of the mean final error over the thesis's 50.1 cm, and its
    larger growth per minute (x or y) over the thesis's 10 cm/min."""
    ratio = bounded["position_of_means_cm"] / THESIS["position_cm"]
    growth = max(bounded["x_cm_per_min"], bounded["y_cm_per_min"]) / THESIS["growth_cm_per_min"]
    return ratio, growth


def reproduction(results: dict) -> list[dict]:
    """The reproduction row of Fig 4.13: reproduced when the length of the mean final error is
    within a factor 1.5 of the thesis's 50.1 cm."""
    b, wt = results["settings"]["bounded_snapshot"], results["wrong_turns"]
    ratio, growth = ratios_to_thesis(b)
    return [
        reproduction_row(
            "Fig 4.13",
            "extended run P1+P3+P1+P3 (236 s), 10 Hz, 2 cm: final error and growth per minute",
            "50.1 cm (y 42 cm), 1.03°; about 10 cm/min (±15) per axis, 1°/min (±2)",
            f"mean {b['position_of_means_cm']:.0f} cm (x {b['x_mean_cm']:.0f}, y "
            f"{b['y_mean_cm']:.0f}), {b['heading_mean_deg']:+.2f}°; growth "
            f"{b['x_cm_per_min']:.0f}/{b['y_cm_per_min']:.0f} cm/min (σ "
            f"{b['x_std_cm_per_min']:.0f}/{b['y_std_cm_per_min']:.0f}), "
            f"{b['heading_deg_per_min']:.2f}°/min (σ {b['heading_std_deg_per_min']:.2f})",
            "reproduced" if 2 / 3 <= ratio <= 1.5 else "differs",
            "snapshot scans and the rotation search bounded to ±45° (the whole-circle search takes "
            f"a half turn in our hallway in {wt['exact']} of {results['trials']} trials); filter "
            f"10 assumed; our growth per minute is up to {growth:.1f} times the thesis's",
        )
    ]


def glue_values(results: dict) -> dict:
    """The run's numbers the chapter's prose cites, keyed as glued (``ch07_…``), plain floats
    and ints."""
    stats, wt, flight = results["settings"], results["wrong_turns"], results["flight"]
    b, r, i = (stats[k] for k in ("bounded_snapshot", "bounded_realistic", "improved_realistic"))
    values = {
        "ch07_duration_s": flight["duration_s"],
        "ch07_minutes": b["duration_s"] / 60,
        "ch07_path_length_m": flight["path_length_m"],
        "ch07_trials": results["trials"],
        "ch07_exact_wrong": wt["exact"],
        "ch07_exact_median_m": wt["exact_final_position_median_cm"] / 100,
        "ch07_first_in_hallway": wt["first_in_a_hallway_visit"],
        "ch07_x_mean_cm": b["x_mean_cm"],
        "ch07_y_mean_cm": b["y_mean_cm"],
        "ch07_position_of_means_cm": b["position_of_means_cm"],
        "ch07_heading_mean_deg": b["heading_mean_deg"],
        "ch07_heading_abs_mean_deg": b["heading_abs_mean_deg"],
        "ch07_heading_std_deg_per_min": b["heading_std_deg_per_min"],
        "ch07_abs_over_thesis": max(b["x_abs_mean_cm"], b["y_abs_mean_cm"]) / THESIS["y_cm"],
        "ch07_growth_ratio": results["growth_ratio_to_thesis"],
        "ch07_realistic_position_m": r["position_of_abs_means_cm"] / 100,
        "ch07_realistic_heading_deg": r["heading_abs_mean_deg"],
        "ch07_improved_position_cm": i["position_of_abs_means_cm"],
        "ch07_improved_heading_deg": i["heading_abs_mean_deg"],
        "ch07_improved_duration_s": i["duration_s"],
    }
    for key, value in results["spread_decay"].items():
        values[f"ch07_spread_{key}"] = value
    return {k: v if isinstance(v, int) else float(v) for k, v in values.items()}
