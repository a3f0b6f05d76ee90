"""Chapter 5 (choosing the smoothing filter): its settings, statistics, figures and tables.

The chapter states the experiments (the base trial, the filter settings, the trial counts) and
shows their results; what turns the sweeps' frame and the simulated scans into those results
lives here.
"""

from __future__ import annotations

import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.experiments import final_errors, grid, heading_failures, summarize
from ladar_core.evaluation.results import reproduction_row
from ladar_core.evaluation.trial_statistics import final_summary
from ladar_core.matchers import ThesisHistogramMatcher
from ladar_core.navigation.odometry import OdometryConfig
from ladar_core.plotting import plot_scene

KEYS = ["label", "filter_setting"]
"""The columns that tell the chapter's settings apart."""
HALLWAY_X = 21.0
"""East of this (m) the vehicle is in the hallway."""
PEAK_ROWS = [0, 1, 2, 3, 5, 10, 15, 20, 25, 30]
"""The filter settings the table of peak counts shows."""
THESIS_PEAKS = {"0": 3, "15": [15, 20]}
"""Section 3.3.3: the fullest 0.1° bin without the filter (3) and with filter 15 (15–20)."""
STAT_COLUMNS = {
    "x mean (cm)": "x_mean_cm",
    "x σ (cm)": "x_std_cm",
    "y mean (cm)": "y_mean_cm",
    "y σ (cm)": "y_std_cm",
    "heading mean (°)": "heading_mean_deg",
    "heading σ (°)": "heading_std_deg",
    "position median (cm)": "position_median_cm",
}
"""The chapter's table columns and the :func:`final_summary` keys they show."""
WRONG_TURNS = "trials with a wrong turn"
BAND_COLOURS = ["tab:red", "tab:orange", "tab:green", "tab:blue", "tab:purple"]
VIEW = ((-1.0, 26.0), (-2.0, 17.0))
"""The x and y limits (m) of Fig 4.10's view of the room."""


def settings(base, filters, improved_filters) -> tuple[list, list]:
    """The thesis-exact settings at every filter and the improved ones at a few.

    The improved matcher runs without in-scan motion compensation (snapshot scans have no
    in-scan motion to undo).
    """
    thesis = [dataclasses.replace(t, label="thesis") for t in grid(base, filter_setting=filters)]
    improved_base = dataclasses.replace(
        base, matcher="histogram", odometry=OdometryConfig(deskew_passes=0)
    )
    improved = [
        dataclasses.replace(t, label="improved")
        for t in grid(improved_base, filter_setting=improved_filters)
    ]
    return thesis, improved


def enters_hallway(trajectory) -> float:
    """Seconds from the start of ``trajectory`` to its first pose east of :data:`HALLWAY_X`."""
    return float(trajectory.times[trajectory.poses[:, 0] > HALLWAY_X][0] - trajectory.start)


def peak_counts(run, trajectory, filters) -> tuple[pd.DataFrame, dict]:
    """The highest bin of the thesis-exact matcher's angle histogram, by filter setting.

    A scan every second of ``run`` (every tenth), smoothed at each setting, and the fullest of
    the 3600 bins of the histogram :meth:`ThesisHistogramMatcher.prepare` builds from it.

    Returns
    -------
    table : pandas.DataFrame
        By filter: ``median``, ``min``, ``max`` over the scans and the medians ``in the room``
        and ``in the hallway``.
    record : dict
        What the results keep: counts of scans, the table by filter, the filter of the highest
        median and the thesis's values.
    """
    scans = run.scans[::10]
    at = np.array([s.time for s in scans]) - run.scans[0].time
    peaks = np.array(
        [
            [ThesisHistogramMatcher(filter_setting=f).prepare(s)[1].max() for s in scans]
            for f in filters
        ]
    )  # (filters, scans): points in the fullest 0.1 deg bin
    hallway = trajectory.interpolate(at + trajectory.start)[:, 0] > HALLWAY_X
    table = pd.DataFrame(
        {
            "median": np.median(peaks, axis=1),
            "min": peaks.min(axis=1),
            "max": peaks.max(axis=1),
            "median in the room": np.median(peaks[:, ~hallway], axis=1),
            "median in the hallway": np.median(peaks[:, hallway], axis=1),
        },
        index=pd.Index(list(filters), name="filter"),
    )
    record = {
        "scans": len(scans),
        "hallway_scans": int(hallway.sum()),
        "points_per_scan_median": float(np.median([s.n_valid for s in scans])),
        "by_filter": {str(f): {k: float(v) for k, v in table.loc[f].items()} for f in filters},
        "filter_of_highest_median": int(table["median"].idxmax()),
        "thesis": THESIS_PEAKS,
    }
    return table, record


def plot_peaks(table: pd.DataFrame):
    """The median, range and room and hallway medians of :func:`peak_counts`, with the thesis's."""
    filters = table.index.to_list()
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.fill_between(filters, table["min"], table["max"], color="tab:blue", alpha=0.2)
    ax.plot(filters, table["median"], "o-", color="tab:blue", label="median of 44 scans")
    ax.plot(filters, table["median in the room"], "--", color="tab:green", label="room")
    ax.plot(filters, table["median in the hallway"], ":", color="tab:red", label="hallway")
    ax.errorbar([0, 15], [3, 17.5], yerr=[[0, 2.5], [0, 2.5]], fmt="ks", label="thesis")
    ax.set_xlabel("filter setting (points averaged)")
    ax.set_ylabel("points in the fullest 0.1° bin")
    ax.set_title("Peak of the angle histogram along Profile 3 (2 cm noise; band: min–max)")
    ax.legend(loc="upper left", fontsize=8)
    return fig


@dataclasses.dataclass
class Stats:
    """The final errors of the sweep over the whole flight and over its part in the room.

    Attributes
    ----------
    frame : pandas.DataFrame
        Every trial's errors along the run (navigation frame).
    enters_hallway : float
        Seconds from the start to the vehicle's entering the hallway.
    per_trial, over, room_trials, room_over : pandas.DataFrame
        :func:`final_errors` of the whole flight and of the room part.
    flips, room_flips : pandas.DataFrame
        :func:`heading_failures` (wrong turns: a heading jump over 45°) of each.
    run_mean : pandas.DataFrame
        Every trial's mean x and y error over the run.
    """

    frame: pd.DataFrame
    enters_hallway: float
    per_trial: pd.DataFrame
    over: pd.DataFrame
    room_trials: pd.DataFrame
    room_over: pd.DataFrame
    flips: pd.DataFrame
    room_flips: pd.DataFrame
    run_mean: pd.DataFrame

    @classmethod
    def of(cls, frame: pd.DataFrame, trajectory) -> Stats:
        """From the sweeps' frame (navigation frame) and the flown trajectory."""
        entering = enters_hallway(trajectory)
        room = frame[frame["time"] < entering]
        per_trial, over = final_errors(frame, by=KEYS)
        room_trials, room_over = final_errors(room, by=KEYS)
        return cls(
            frame=frame,
            enters_hallway=entering,
            per_trial=per_trial,
            over=over,
            room_trials=room_trials,
            room_over=room_over,
            flips=heading_failures(frame, by=KEYS, threshold_deg=45.0),
            room_flips=heading_failures(room, by=KEYS, threshold_deg=45.0),
            run_mean=frame.groupby([*KEYS, "replicate"])[["ex", "ey"]].mean().reset_index(),
        )

    def table(self, label: str, part: str = "whole", wrong_turns: bool = True) -> pd.DataFrame:
        """cm and degrees per filter setting of one matcher over the ``whole`` flight or the
        ``room`` part, with the count of trials that took a wrong turn."""
        over, trials, flips = (
            (self.over, self.per_trial, self.flips)
            if part == "whole"
            else (self.room_over, self.room_trials, self.room_flips)
        )
        filters = over.loc[over["label"] == label, "filter_setting"].to_list()
        rows = {}
        for f in filters:
            summary = final_summary(over, trials, label=label, filter_setting=f)
            rows[f] = {column: summary[key] for column, key in STAT_COLUMNS.items()}
        out = pd.DataFrame.from_dict(rows, orient="index").rename_axis("filter_setting")
        if wrong_turns:
            out[WRONG_TURNS] = flips.groupby(KEYS)["failed"].sum().loc[label]
        return out


def as_record(table: pd.DataFrame) -> dict:
    """A table by filter setting as the results keep it: ``{"10": {column: value}}``."""
    return {str(f): row.to_dict() for f, row in table.iterrows()}


def plot_trials(stats: Stats, trials: int):
    """Fig 4.6: each thesis-exact trial's x and y error at the end and over the run, by filter."""
    final = stats.per_trial[stats.per_trial["label"] == "thesis"]
    average = stats.run_mean[stats.run_mean["label"] == "thesis"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for row, (table, what) in enumerate(((final, "at the end"), (average, "run average"))):
        for col, axis in enumerate(("ex", "ey")):
            ax = axes[row, col]
            ax.plot(table["filter_setting"], 100 * table[axis], ".", color="tab:blue", alpha=0.5)
            means = table.groupby("filter_setting")[axis].mean()
            ax.plot(means.index, 100 * means, "o-", color="k", label="mean")
            ax.set_yscale("symlog", linthresh=50.0)
            ax.set_ylabel(f"{axis[1]} error {what} (cm)")
            ax.legend(loc="lower right", fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("filter setting (points)")
    fig.suptitle(
        f"Fig 4.6 — each of the {trials} trials per filter, Profile 3, 2 cm, 10 Hz, thesis-exact "
        "(linear within ±50 cm, logarithmic beyond)"
    )
    fig.tight_layout()
    return fig


def plot_bands(stats: Stats, filters):
    """Fig 4.7–4.9: mean (left) and σ (right) of the errors along the run, by filter."""
    shown = [f for f in (0, 5, 10, 15, 20) if f in filters]
    colours = dict(zip(shown, BAND_COLOURS[: len(shown)], strict=True))
    bands = summarize(stats.frame, by=KEYS)
    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    scales = (("ex", 100), ("ey", 100), ("eheading", 180 / math.pi))
    for f in shown:
        b = bands[(bands["label"] == "thesis") & (bands["filter_setting"] == f)]
        for row, (axis, scale) in enumerate(scales):
            for col, stat in enumerate(("mean", "std")):
                axes[row, col].plot(
                    b["time"], scale * b[f"{axis}_{stat}"], color=colours[f], label=f"{f}"
                )
    for row, name in enumerate(("x error (cm)", "y error (cm)", "heading error (deg)")):
        axes[row, 0].set_ylabel(f"mean {name}")
        axes[row, 1].set_ylabel(f"σ of {name}")
    for ax in axes.flat:
        ax.set_yscale("symlog", linthresh=10.0 if ax not in axes[2] else 1.0)
        ax.axvline(stats.enters_hallway, color="0.5", linestyle=":")
    for ax in axes[:, 1]:
        ax.set_ylim(bottom=0.0)
    for ax in axes[2]:
        ax.set_xlabel("time (s)")
    fig.legend(
        *axes[0, 0].get_legend_handles_labels(),
        title="filter setting",
        loc="lower center",
        ncols=len(shown),
        bbox_to_anchor=(0.5, -0.04),
    )
    axes[0, 0].set_title("Fig 4.7 and 4.9 (left): mean over the trials")
    axes[0, 1].set_title("Fig 4.8 and 4.9 (right): σ over the trials")
    fig.suptitle("Profile 3, 2 cm, 10 Hz, thesis-exact; dotted: the vehicle enters the hallway")
    fig.tight_layout()
    return fig


def _ends(frame: pd.DataFrame, f: int) -> tuple[pd.DataFrame, pd.DataFrame, pd.Series]:
    part = frame[(frame["label"] == "thesis") & (frame["filter_setting"] == f)]
    end = part.sort_values("time").groupby("replicate").last()
    (x0, x1), (y0, y1) = VIEW
    return part, end, end["x_est"].between(x0, x1) & end["y_est"].between(y0, y1)


def paths(frame: pd.DataFrame, filters) -> dict:
    """Fig 4.10's counts for filters 5 and 15: trials, paths ending in view, median end error."""
    out = {}
    for f in (f for f in (5, 15) if f in filters):
        _, end, inside = _ends(frame, f)
        out[str(f)] = {
            "trials": len(end),
            "ending_in_view": int(inside.sum()),
            "final_position_median_cm": float(100 * np.median(np.hypot(end["ex"], end["ey"]))),
        }
    return out


def plot_paths(frame: pd.DataFrame, scene, record: dict, trials: int):
    """Fig 4.10: the estimated paths of the thesis-exact trials at the filters of ``record``."""
    fig, axes = plt.subplots(1, len(record), figsize=(13, 6), sharey=True, squeeze=False)
    for ax, (name, counts) in zip(axes[0], record.items(), strict=True):
        plot_scene(scene, ax)
        part, _, _ = _ends(frame, int(name))
        for _, trial in part.groupby("replicate"):
            ax.plot(trial["x_est"], trial["y_est"], color="tab:blue", linewidth=0.6, alpha=0.6)
        first = part[part["replicate"] == part["replicate"].min()]
        ax.plot(first["x_true"], first["y_true"], color="k", linewidth=1.5, label="true path")
        ax.plot([], [], color="tab:blue", label="estimated paths")
        ax.set_xlim(*VIEW[0])
        ax.set_ylim(*VIEW[1])
        ax.set_aspect("equal")
        ax.set_title(
            f"filter {name}: {counts['ending_in_view']} of {counts['trials']} paths end within "
            f"this view, median end error {counts['final_position_median_cm']:.0f} cm"
        )
        ax.set_xlabel("x, east (m)")
        ax.legend(loc="upper right", fontsize=8)
    axes[0, 0].set_ylabel("y, north (m)")
    for ax in axes[0, 1:]:
        ax.set_ylabel("")
    fig.suptitle(f"Fig 4.10 — the {trials} estimated paths of Profile 3, thesis-exact, 2 cm, 10 Hz")
    fig.tight_layout()
    return fig


def best_filter(stats: Stats, whole: pd.DataFrame, room: pd.DataFrame):
    """The best setting by the RMS final error in the room part and by the whole-flight median.

    Returns
    -------
    record : dict
        What the results keep (the winners, their errors, the room part's heading σ and RMS by
        filter, the thesis's 10–15).
    table : pandas.DataFrame
        The three rankings side by side, by filter.
    """
    thesis = stats.room_trials[stats.room_trials["label"] == "thesis"]
    room_rms = thesis.groupby("filter_setting")["epos"].agg(
        lambda e: float(np.sqrt(np.mean(np.square(e))))
    )
    whole_median = whole["position median (cm)"]
    record = {
        "room_part_rms": int(room_rms.idxmin()),
        "room_part_rms_cm": float(100 * room_rms.min()),
        "whole_run_median": int(whole_median.idxmin()),
        "whole_run_median_cm": float(whole_median.min()),
        "room_heading_sigma_deg": {str(f): float(v) for f, v in room["heading σ (°)"].items()},
        "room_rms_cm": {str(f): float(100 * v) for f, v in room_rms.items()},
        "thesis": [10, 15],
    }
    table = pd.DataFrame(
        {
            "room part: RMS final position error (cm)": 100 * room_rms,
            "room part: heading σ (°)": room["heading σ (°)"],
            "whole flight: median final position error (cm)": whole_median,
        }
    )
    return record, table


def comparison(
    results: dict, tables: dict, filters, improved_filters, trials: int, improved_trials: int
):
    """Thesis against ours, one row per claim of sections 3.3.3 and 4.1.4.

    ``tables`` holds the ``whole`` and ``room`` tables of the thesis-exact matcher and the
    ``improved`` whole-flight table (:meth:`Stats.table`).
    """
    pc, b = results["peak_counts"]["by_filter"], results["best_filter"]
    room, whole, improved = tables["room"], tables["whole"], tables["improved"]
    low = [f for f in filters if f <= 3]
    good = [f for f in filters if 10 <= f <= 15]
    rows = [
        [
            "max angle-histogram bin, no filter (720 points, 3600 bins)",
            "3 ('3 or 4')",
            f"{pc['0']['median']:.0f} (range {pc['0']['min']:.0f}–{pc['0']['max']:.0f}) over "
            f"{results['peak_counts']['scans']} scans of Profile 3",
            "same: raw directions scatter over tens of degrees",
        ],
        [
            "max bin, filter 15",
            "15–20 depending on the location",
            f"{pc['15']['median']:.0f} ({pc['15']['min']:.0f}–{pc['15']['max']:.0f}); room "
            f"{pc['15']['median in the room']:.0f}, "
            f"hallway {pc['15']['median in the hallway']:.0f}",
            "the thesis's real scans had less noise than our 2 cm (chapter 1: 0.91 cm measured)",
        ],
        [
            "max bin beyond filter 20",
            "falls (walls mix with adjacent walls)",
            f"{pc['20']['median']:.0f} at 20, {pc['30']['median']:.0f} at 30",
            "our layout's walls are long; its corners are few, so mixing costs little peak",
        ],
        [
            "low filter settings",
            "pick up heading error, large σ in x and y",
            "room part, heading σ "
            + ", ".join(f"{room.loc[f, 'heading σ (°)']:.0f}° (filter {f})" for f in low)
            + " vs "
            + ", ".join(f"{room.loc[f, 'heading σ (°)']:.1f}° ({f})" for f in good),
            "holds",
        ],
        [
            "best filter",
            "between 10 and 15",
            f"{b['room_part_rms']} (room part, RMS {b['room_part_rms_cm']:.0f} cm); "
            f"{b['whole_run_median']} (whole flight, median {b['whole_run_median_cm']:.0f} cm)",
            "holds in the room; the hallway's half turns add noise to the whole-flight ranking",
        ],
        [
            "Profile 3, whole flight",
            "no failure reported at 10 Hz",
            f"{int(whole[WRONG_TURNS].min())}–{int(whole[WRONG_TURNS].max())} of {trials} "
            "trials per setting take a wrong turn (a heading jump over 45°), most in the hallway",
            "our Profile 3 turns round inside a symmetric hallway (chapter 4)",
        ],
        [
            "improved matcher (not in the thesis)",
            "—",
            "whole flight, median "
            + ", ".join(
                f"{improved.loc[f, 'position median (cm)']:.1f} cm (filter {f})"
                for f in improved_filters
            ),
            f"{improved_trials} trials per setting; line fits replace the filter",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction(results: dict, room: pd.DataFrame, filters) -> list:
    """The chapter's rows of the book's reproduction table (``room``: the room-part table)."""
    pc, b = results["peak_counts"]["by_filter"], results["best_filter"]
    low = [f for f in filters if f <= 3]
    good = [f for f in filters if 10 <= f <= 15]
    best_in_range = 10 <= b["room_part_rms"] <= 15
    sigma = room["heading σ (°)"]
    low_worse = min(sigma.loc[f] for f in low) > max(sigma.loc[f] for f in good)
    return [
        reproduction_row(
            "Fig 4.6–4.10",
            "best filter setting, Profile 3, 2 cm, 10 Hz",
            "between 10 and 15",
            f"{b['room_part_rms']} (room part, RMS {b['room_part_rms_cm']:.0f} cm); "
            f"{b['whole_run_median']} over the whole flight",
            "reproduced" if best_in_range else "differs",
            "the hallway's half turns swamp the whole-flight ranking, so the room part decides"
            if best_in_range
            else "another setting ranked first in the room part",
        ),
        reproduction_row(
            "Fig 4.6–4.10",
            "low filter settings pick up heading error",
            "large heading error and σ at low settings",
            "heading σ "
            + ", ".join(f"{sigma.loc[f]:.0f}° ({f})" for f in low)
            + " vs "
            + ", ".join(f"{sigma.loc[f]:.1f}° ({f})" for f in good),
            "reproduced" if low_worse else "differs",
            "" if low_worse else "low settings were not worse in heading",
        ),
        reproduction_row(
            "Fig 3.12–3.13",
            "max angle-histogram bin on the scans of Profile 3, no filter / filter 15",
            "3 / 15–20",
            f"{pc['0']['median']:.0f} / {pc['15']['median']:.0f} "
            f"(room {pc['15']['median in the room']:.0f}, "
            f"hallway {pc['15']['median in the hallway']:.0f})",
            "reproduced" if pc["0"]["median"] <= 5 and pc["15"]["median"] >= 10 else "differs",
            "our 2 cm noise is above the thesis's real scans' 0.91 cm",
        ),
    ]


def prose_numbers(results: dict, tables: dict, filters, flight_s: float) -> dict:
    """The run's numbers the chapter's prose cites, by glue name (plain floats and ints).

    ``tables`` as for :func:`comparison`; ``flight_s`` the time of the last estimated scan.
    """
    pc, b, ways = results["peak_counts"], results["best_filter"], results["paths"]
    room, whole = tables["room"], tables["whole"]
    good = [f for f in filters if f >= 10]
    numbers = {
        "scans": pc["scans"],
        "hallway_scans": pc["hallway_scans"],
        "points_per_scan": pc["points_per_scan_median"],
        **{f"peak_room_{f}": pc["by_filter"][str(f)]["median in the room"] for f in (0, 15)},
        "peak_hallway_0": pc["by_filter"]["0"]["median in the hallway"],
        "peak_30": pc["by_filter"]["30"]["median"],
        "peak_20": pc["by_filter"]["20"]["median"],
        "enters_hallway_s": results["enters_hallway_s"],
        "flight_s": flight_s,
        "room_sigma_0_deg": room.loc[0, "heading σ (°)"],
        "room_sigma_good_max_deg": max(room.loc[f, "heading σ (°)"] for f in good),
        "room_turns_0": int(room.loc[0, WRONG_TURNS]),
        "first_filter_without_turns": int(
            min((f for f in filters if not room.loc[f:, WRONG_TURNS].any()), default=-1)
        ),
        "whole_turns_min": int(whole[WRONG_TURNS].min()),
        "whole_turns_max": int(whole[WRONG_TURNS].max()),
        "best_room": b["room_part_rms"],
        "best_room_cm": b["room_part_rms_cm"],
        "best_whole": b["whole_run_median"],
        "best_whole_cm": b["whole_run_median_cm"],
        "improved_0_cm": tables["improved"].loc[0, "position median (cm)"],
        "trials": results["trials"],
        **{f"paths_{f}_in_view": ways[f]["ending_in_view"] for f in ways},
        **{f"paths_{f}_cm": ways[f]["final_position_median_cm"] for f in ways},
    }
    return {
        f"ch05_{name}": int(v) if isinstance(v, int | np.integer) else float(v)
        for name, v in numbers.items()
    }
