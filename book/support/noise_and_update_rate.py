"""Chapter 4 (noise and update rate): its settings, its statistics, its figures and tables.

The chapter states the experiments (the base :class:`~ladar_core.evaluation.trials.Trial` of
each estimator, the sweeps and their trial counts) and shows their results; what turns the
sweeps' frame into those results lives here.
"""

from __future__ import annotations

import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.experiments import (
    final_errors,
    grid,
    heading_failures,
    in_navigation_frame,
    summarize,
)
from ladar_core.evaluation.results import reproduction_row
from ladar_core.evaluation.trial_statistics import final_summary, select_rows, summary_table
from ladar_core.frames import wrap_angle
from ladar_core.matchers import ThesisHistogramMatcher
from ladar_core.plotting import plot_error_bands
from ladar_core.sim.simulate import simulate_scan
from ladar_core.sim.trajectory import Trajectory2D
from ladar_core.vehicle import builtin_profile

RATES = (10.0, 5.0, 1.0)
"""The update rates of Fig 4.3–4.4 (Hz)."""
RATE_COLOURS = {10.0: "tab:blue", 5.0: "tab:orange", 1.0: "tab:green"}
KEYS = ["label", "trajectory", "noise", "rate"]
"""The columns that tell the chapter's settings apart."""
FASTER = "profile3 faster"
"""The trajectory name of Profile 3 flown faster (the ``thesis, faster flight`` setting)."""
HALLWAY_X = 21.0
"""East of this (m) the vehicle is in the hallway."""
SUMMARY_KEYS = (
    "trials",
    "x_mean_cm",
    "x_std_cm",
    "y_mean_cm",
    "y_std_cm",
    "position_mean_cm",
    "position_median_cm",
    "position_std_cm",
    "heading_mean_deg",
    "heading_std_deg",
    "heading_abs_mean_deg",
    "growth_cm_per_min",
    "heading_growth_deg_per_min",
    "minutes",
    "unusable_per_trial",
)
"""The keys of :func:`ladar_core.evaluation.trial_statistics.final_summary` the chapter keeps."""
TABLE_KEYS = (
    "trials",
    "x_mean_cm",
    "x_std_cm",
    "y_mean_cm",
    "y_std_cm",
    "position_median_cm",
    "heading_mean_deg",
    "heading_std_deg",
    "growth_cm_per_min",
    "heading_failures",
    "window_aliases",
)
TABLE_LABELS = {
    "heading_failures": "trials with a wrong turn",
    "window_aliases": "trials with a 2 m jump",
}
THESIS = {
    "trials": 25,
    "fig4_3": "1 and 5 Hz perform similar, and better than the 10 Hz",
    "fig4_4": "poor performance at the 1 Hz rate",
    "fig4_5_x_right_at_9_and_10s": 0,
    "fig4_5_heading": "still performed well",
    "drift_cm_per_min": 10.0,
    "drift_sigma_cm_per_min": 15.0,
    "drift_deg_per_min": 1.0,
}
"""The thesis's values the chapter compares with (section 4.1, Fig 4.3–4.5 and 4.13)."""


def labelled(trials, label: str) -> list:
    """The trials with their ``label`` set."""
    return [dataclasses.replace(t, label=label) for t in trials]


def fly(executor) -> dict:
    """Profiles 1 and 3 flown by the quadrotor simulation, on ``executor`` (``map``)."""
    names = ("profile1", "profile3")
    return dict(zip(names, executor.map(builtin_profile, names), strict=True))


def faster_flight(flight, speedup: float) -> Trajectory2D:
    """The planar path of ``flight`` flown ``speedup`` times faster (same poses, shorter times)."""
    planar = flight.trajectory.to_2d()
    return Trajectory2D(planar.times / speedup, planar.poses, name=f"profile3, {speedup:g}x faster")


def settings(thesis, improved, faster: Trajectory2D) -> dict[str, list]:
    """The chapter's three groups of settings from the base trial of each estimator.

    Parameters
    ----------
    thesis, improved : Trial
        The thesis-exact and the improved estimator on Profile 1 at 10 Hz, 2 cm of noise.
    faster : Trajectory2D
        Profile 3 flown faster (:func:`faster_flight`).

    Returns
    -------
    dict
        ``thesis`` (both profiles at every rate, 3.8 cm, in-scan motion at every rate, the
        faster flight at 1 Hz), ``improved`` (both profiles at every rate, 3.8 cm) and
        ``noise_free`` (one of each estimator without noise).
    """
    moving = dataclasses.replace(thesis, in_scan_motion=True)
    return {
        "thesis": [
            *labelled(
                grid(thesis, trajectory=["profile1", "profile3"], rate=list(RATES)), "thesis"
            ),
            *labelled([dataclasses.replace(thesis, noise=0.038)], "thesis"),
            *labelled(grid(moving, rate=list(RATES)), "thesis, in-scan motion"),
            *labelled(
                [dataclasses.replace(thesis, trajectory=faster, rate=1.0)], "thesis, faster flight"
            ),
        ],
        "improved": labelled(
            [
                *grid(improved, trajectory=["profile1", "profile3"], rate=list(RATES)),
                dataclasses.replace(improved, noise=0.038),
            ],
            "improved",
        ),
        "noise_free": [
            *labelled([dataclasses.replace(thesis, noise=0.0)], "thesis"),
            *labelled([dataclasses.replace(improved, noise=0.0)], "improved"),
        ],
    }


def window_aliases(frame: pd.DataFrame, by=KEYS, threshold: float = 2.0) -> pd.DataFrame:
    """Trials whose x or y error jumped by more than ``threshold`` metres between two scans.

    A translation beyond the ±2 m the 4 m modulo window of the distance histograms can show
    comes out 4 m short; the error jumps by that much.

    Returns
    -------
    pandas.DataFrame
        One row per trial: ``by``, ``replicate`` and ``alias`` (bool).
    """
    ordered = frame.sort_values([*by, "replicate", "time"], kind="stable")
    step = ordered.groupby([*by, "replicate"])[["ex", "ey"]].diff().abs().max(axis=1)
    return (
        ordered.assign(jump=step.fillna(0.0))
        .groupby([*by, "replicate"])["jump"]
        .max()
        .gt(threshold)
        .rename("alias")
        .reset_index()
    )


@dataclasses.dataclass
class Runs:
    """The chapter's sweep in the navigation frame and its statistics.

    Attributes
    ----------
    frame : pandas.DataFrame
        Every trial's errors along the run (x east, y north), by :data:`KEYS` and replicate.
    bands, clean_bands : pandas.DataFrame
        Mean and σ over the trials along the run (:func:`summarize`), over all trials and over
        the trials that took no wrong turn.
    per_trial, over : pandas.DataFrame
        Final errors per trial and over the trials (:func:`final_errors`).
    flips, aliases : pandas.DataFrame
        Per trial: a wrong turn (a heading jump over 45°), a jump over 2 m (:func:`window_aliases`).
    """

    frame: pd.DataFrame
    bands: pd.DataFrame
    clean_bands: pd.DataFrame
    per_trial: pd.DataFrame
    over: pd.DataFrame
    flips: pd.DataFrame
    aliases: pd.DataFrame

    @classmethod
    def of(cls, frame: pd.DataFrame, flights: dict) -> Runs:
        """From the sweeps' frame and the flights of :func:`fly`."""
        frame = frame.copy()
        frame["trajectory"] = frame["trajectory"].where(
            frame["label"] != "thesis, faster flight", FASTER
        )
        starts = {
            name: flight.trajectory.to_2d().interpolate(flight.trajectory.start)
            for name, flight in flights.items()
        }
        starts[FASTER] = starts["profile3"]
        frame = in_navigation_frame(frame, starts)
        per_trial, over = final_errors(frame, by=KEYS)
        flips = heading_failures(frame, by=KEYS, threshold_deg=45.0)
        kept = flips.loc[~flips["failed"], [*KEYS, "replicate"]]
        return cls(
            frame=frame,
            bands=summarize(frame, by=KEYS),
            clean_bands=summarize(frame.merge(kept, on=[*KEYS, "replicate"]), by=KEYS),
            per_trial=per_trial,
            over=over,
            flips=flips,
            aliases=window_aliases(frame),
        )

    def rows(self, table: str, label: str, trajectory="profile1", noise=0.02, rate=10.0):
        """The rows of one setting of the attribute ``table``."""
        return select_rows(
            getattr(self, table), label=label, trajectory=trajectory, noise=noise, rate=rate
        )

    def summary(self, label: str, trajectory="profile1", noise=0.02, rate=10.0) -> dict:
        """Final errors of one setting (cm, degrees), its wrong turns and its 2 m jumps."""
        setting = {"label": label, "trajectory": trajectory, "noise": noise, "rate": rate}
        every = final_summary(self.over, self.per_trial, **setting)
        return {
            **{key: every[key] for key in SUMMARY_KEYS},
            "heading_failures": int(self.rows("flips", **setting)["failed"].sum()),
            "window_aliases": int(self.rows("aliases", **setting)["alias"].sum()),
        }

    def band_label(self, text: str, label: str, trajectory="profile1", noise=0.02, rate=10.0):
        """A legend label with the count of trials a clean band leaves out."""
        failed = int(self.rows("flips", label, trajectory, noise, rate)["failed"].sum())
        return f"{text} (without {failed} wrong turns)" if failed else text


def noise_summaries(runs: Runs) -> dict:
    """Final errors on Profile 1 at 10 Hz by estimator and noise (``thesis_2cm``, …)."""
    return {
        f"{label}_{100 * noise:g}cm": runs.summary(label, noise=noise)
        for label in ("thesis", "improved")
        for noise in (0.0, 0.02, 0.038)
    }


def rate_summaries(runs: Runs, trajectory: str) -> dict:
    """Final errors by estimator and rate (``{"thesis": {"10Hz": …}, "improved": …}``)."""
    return {
        label: {f"{rate:g}Hz": runs.summary(label, trajectory, rate=rate) for rate in RATES}
        for label in ("thesis", "improved")
    }


def rate_trend(thesis: dict) -> dict:
    """Whether 5 and 1 Hz end closer than 10 Hz (median), and 5 Hz tighter in x (σ)."""
    median = {rate: thesis[rate]["position_median_cm"] for rate in thesis}
    return {
        "5Hz_beats_10Hz_median": median["5Hz"] < median["10Hz"],
        "1Hz_beats_10Hz_median": median["1Hz"] < median["10Hz"],
        "5Hz_sigma_below_10Hz": thesis["5Hz"]["x_std_cm"] < thesis["10Hz"]["x_std_cm"],
    }


def in_scan_summaries(runs: Runs) -> dict:
    """Final errors on Profile 1 with snapshot scans and with in-scan motion, by rate."""
    out = {
        f"{rate:g}Hz": {
            "snapshot": runs.summary("thesis", rate=rate),
            "in_scan": runs.summary("thesis, in-scan motion", rate=rate),
        }
        for rate in RATES
    }
    out["improved_10Hz"] = runs.summary("improved", rate=10.0)
    return out


def table(entries: dict, caption: str | None = None):
    """A display table of final errors, one row per entry of ``{name: summary}``."""
    return summary_table(entries, TABLE_KEYS, caption, digits=2, labels=TABLE_LABELS)


def flatten(nested: dict, inner=None) -> dict:
    """``{"a": {"b": s}}`` as ``{"a, b": s}`` (``inner`` names the inner keys to keep)."""
    return {
        f"{outer}, {name}": entry
        for outer, entries in nested.items()
        for name, entry in entries.items()
        if inner is None or name in inner
    }


def _finish(fig, axes, title: str):
    for ax in axes[-1] if axes.ndim > 1 else axes:
        ax.set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_noise(runs: Runs):
    """Mean and σ along Profile 1 (10 Hz, thesis-exact) at 0, 2 and 3.8 cm of noise."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharex=True)
    for noise, colour in ((0.0, "0.3"), (0.02, "tab:blue"), (0.038, "tab:red")):
        plot_error_bands(
            runs.rows("clean_bands", "thesis", noise=noise),
            axes,
            label=runs.band_label(f"{100 * noise:g} cm", "thesis", noise=noise),
            color=colour,
        )
    axes[0].legend(loc="upper left", fontsize=8, ncols=2)
    title = "Profile 1, 10 Hz, filter 10, thesis-exact: mean and ±σ over the trials by noise"
    return _finish(fig, axes, title)


def plot_rates(runs: Runs, trajectory: str, trials: int, improved_trials: int):
    """Mean and σ by update rate, thesis-exact (left) and improved (right, 10 and 5 Hz).

    On Profile 1 the bands leave out the trials that took a wrong turn (counted in the
    legend); on Profile 3, where most do, they hold every trial, on a symmetric log scale.
    """
    clean = trajectory == "profile1"
    fig, axes = plt.subplots(3, 2, figsize=(12, 8.5), sharex=True)
    for col, label in enumerate(("thesis", "improved")):
        for rate in RATES if label == "thesis" else RATES[:2]:  # improved at 1 Hz: table only
            text = f"{rate:g} Hz"
            plot_error_bands(
                runs.rows("clean_bands" if clean else "bands", label, trajectory, rate=rate),
                axes[:, col],
                label=runs.band_label(text, label, rate=rate) if clean else text,
                color=RATE_COLOURS[rate],
            )
    axes[0, 0].set_title(f"thesis-exact, snapshot scans ({trials} trials)")
    axes[0, 1].set_title(f"improved, scans with in-scan motion ({improved_trials} trials)")
    axes[0, 0].legend(loc="upper left", fontsize=8, ncols=3)
    if clean:
        title = "Fig 4.3 — update rates on Profile 1, 2 cm noise, filter 10: mean and ±σ"
    else:
        for ax in axes[:, 0]:
            ax.set_yscale("symlog", linthresh=10.0)
        title = "Fig 4.4 — update rates on Profile 3, 2 cm noise, filter 10 (left: symmetric log)"
    return _finish(fig, axes, title)


def plot_in_scan(runs: Runs):
    """Mean and σ on Profile 1 at 10 Hz: snapshot scans, in-scan motion, improved matcher."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharex=True)
    for label, colour in (
        ("thesis", "tab:blue"),
        ("thesis, in-scan motion", "tab:red"),
        ("improved", "tab:green"),
    ):
        plot_error_bands(
            runs.rows("clean_bands", label), axes, label=runs.band_label(label, label), color=colour
        )
    axes[0].legend(loc="upper left", fontsize=8)
    return _finish(fig, axes, "Profile 1, 10 Hz, 2 cm: snapshot scans vs scans with in-scan motion")


def in_scan_table(in_scan: dict, caption: str | None = None):
    """The table of :func:`in_scan_summaries`."""
    entries = {
        f"{kind}, {rate}": entry
        for rate, pair in in_scan.items()
        if rate != "improved_10Hz"
        for kind, entry in pair.items()
    }
    entries["improved (in-scan motion), 10Hz"] = in_scan["improved_10Hz"]
    return table(entries, caption)


def hallway_peaks(scene, sensor, trajectory: Trajectory2D, rng, filter_setting: int = 10):
    """The true and the half-turn peak of the rotation correlation on hallway scan pairs.

    Every 20th scan time in the hallway (2 s apart), a pair of scans 0.1 s apart (2 cm noise) is
    matched by the thesis-exact matcher.

    Returns
    -------
    pandas.DataFrame
        One row per pair: ``time``, ``true_peak`` and ``half_turn_peak`` (the correlation's
        highest value within 1° of the true turn and of the true turn plus 180°),
        ``picked_half_turn`` and their ``ratio``.
    """
    matcher = ThesisHistogramMatcher(filter_setting=filter_setting)
    inside = (trajectory.poses[:, 0] > HALLWAY_X) & (trajectory.times < trajectory.end - 0.1)
    rows = []
    for t0 in trajectory.times[inside][::20]:
        first, second = trajectory.interpolate([t0, t0 + 0.1])
        a = simulate_scan(scene, sensor, first, noise_sigma=0.02, rng=rng)
        b = simulate_scan(scene, sensor, second, noise_sigma=0.02, rng=rng)
        m = matcher.match(a, b)
        curve = m.diagnostics.rotation_correlation
        n = curve.size
        true_bin = round(math.degrees(wrap_angle(second[2] - first[2])) / 0.1) % n
        near = (true_bin + np.arange(-10, 11)) % n  # within 1 deg of the true turn
        rows.append(
            {
                "time": t0,
                "true_peak": curve[near].max(),
                "half_turn_peak": curve[(near + n // 2) % n].max(),
                "picked_half_turn": m.usable and abs(wrap_angle(m.pose[2] - math.pi)) < 0.1,
            }
        )
    peaks = pd.DataFrame(rows)
    peaks["ratio"] = peaks["half_turn_peak"] / peaks["true_peak"]
    return peaks


def hallway_summary(peaks: pd.DataFrame, trajectory: Trajectory2D, runs: Runs) -> dict:
    """What :func:`hallway_peaks` found, when the vehicle enters the hallway, the 10 Hz flips."""
    flips = runs.rows("flips", "thesis", "profile3", rate=10.0)
    return {
        "pairs": len(peaks),
        "median_half_turn_ratio": float(peaks["ratio"].median()),
        "min_half_turn_ratio": float(peaks["ratio"].min()),
        "pairs_picking_half_turn": int(peaks["picked_half_turn"].sum()),
        "enters_hallway_s": float(trajectory.times[trajectory.poses[:, 0] > HALLWAY_X][0]),
        "flip_first_times_10Hz": flips["first_time"].dropna().round(1).tolist(),
    }


def x_jumps(part: pd.DataFrame, threshold: float = 0.10) -> pd.DataFrame:
    """Per trial and match time: did the x error jump by more than ``threshold`` metres?"""
    ordered = part.sort_values(["replicate", "time"])
    jump = ordered.groupby("replicate")["ex"].diff().abs() > threshold
    return ordered.assign(x_wrong=jump)[["replicate", "time", "x_wrong"]]


def each_trial_counts(part: pd.DataFrame) -> dict:
    """Fig 4.5's counts over the 1 Hz trials of one flight (one setting of the frame).

    Returns
    -------
    dict
        ``trials``; at ``9s`` and ``10s`` the trials whose x error jumped (``x_wrong``) and whose
        heading error jumped by more than 1° (``heading_wrong``); ``x_right_at_9_and_10s``;
        ``x_wrong_times_s`` (match times at which more than one trial jumped in x);
        ``trials_with_x_jump``.
    """
    jumps = x_jumps(part)
    ordered = part.sort_values(["replicate", "time"])
    heading_jump = np.abs(
        wrap_angle(ordered.groupby("replicate")["eheading"].diff().fillna(0.0).to_numpy())
    )
    at = {}
    for t in (9.0, 10.0):
        rows = np.isclose(jumps["time"].to_numpy(), t)
        at[f"{t:g}s"] = {
            "x_wrong": int(jumps["x_wrong"].to_numpy()[rows].sum()),
            "heading_wrong": int((np.degrees(heading_jump[rows]) > 1.0).sum()),
        }
    both = jumps[np.isclose(jumps["time"], 9.0) | np.isclose(jumps["time"], 10.0)]
    per = jumps.groupby("replicate")["x_wrong"].agg(lambda w: bool(w.any()))
    return {
        "trials": int(part["replicate"].nunique()),
        **at,
        "x_right_at_9_and_10s": int((~both.groupby("replicate")["x_wrong"].any()).sum()),
        "x_wrong_times_s": sorted(
            jumps.loc[jumps["x_wrong"], "time"].value_counts().loc[lambda c: c > 1].index
        ),
        "trials_with_x_jump": int(per.sum()),
    }


EACH_TRIAL = (
    ("thesis", "profile3", "Profile 3 as flown here (1.6 m/s cruise)"),
    ("thesis, faster flight", FASTER, "Profile 3 flown {speedup:g}× faster"),
)
"""The two columns of Fig 4.5: label, trajectory and title of each."""


def plot_each_trial(runs: Runs, trials: int, speedup: float):
    """Fig 4.5: every 1 Hz trial's x, y and heading error on Profile 3 and on it flown faster."""
    fig, axes = plt.subplots(3, 2, figsize=(12, 8.5), sharex="col")
    for col, (label, trajectory, title) in enumerate(EACH_TRIAL):
        part = runs.rows("frame", label, trajectory, rate=1.0)
        for _, trial in part.groupby("replicate"):
            for row, (column, scale) in enumerate(
                (("ex", 100.0), ("ey", 100.0), ("eheading", 180.0 / math.pi))
            ):
                axes[row, col].plot(
                    trial["time"], scale * trial[column], color="tab:green", lw=0.7, alpha=0.6
                )
        axes[0, col].set_title(title.format(speedup=speedup))
    for ax, ylabel in zip(
        axes[:, 0], ("x error (cm)", "y error (cm)", "heading error (deg)"), strict=True
    ):
        ax.set_ylabel(ylabel)
    for ax in axes.flat:
        ax.axvspan(8.5, 10.5, color="0.85", zorder=0)
    title = f"Fig 4.5 — each of the {trials} trials at 1 Hz, filter 10, 2 cm (grey: 9 and 10 s)"
    return _finish(fig, axes, title)


def each_trial(runs: Runs, flights: dict, faster: Trajectory2D) -> dict:
    """Fig 4.5's counts on both flights and the largest step between 1 Hz scans of each (m)."""
    out = {
        trajectory.replace(" ", "_"): each_trial_counts(
            runs.rows("frame", label, trajectory, rate=1.0)
        )
        for label, trajectory, _ in EACH_TRIAL
    }
    steps = {}
    for name, traj in (
        ("profile3", flights["profile3"].trajectory.to_2d()),
        ("profile3_faster", faster),
    ):
        at = traj.interpolate(np.arange(traj.start, traj.end, 1.0))[:, :2]
        steps[name] = float(np.max(np.hypot(*np.diff(at, axis=0).T)))
    out["largest_1Hz_step_m"] = steps
    return out


def each_trial_table(fig45: dict) -> pd.DataFrame:
    """The counts of :func:`each_trial`, one row per flight."""
    steps = fig45["largest_1Hz_step_m"]
    return pd.DataFrame(
        {
            name: {
                "largest step between 1 Hz scans (m)": steps[name],
                "trials wrong in x at 9 s": entry["9s"]["x_wrong"],
                "trials wrong in x at 10 s": entry["10s"]["x_wrong"],
                "trials right in x at both": entry["x_right_at_9_and_10s"],
                "trials wrong in heading at 9–10 s": entry["9s"]["heading_wrong"]
                + entry["10s"]["heading_wrong"],
            }
            for name, entry in fig45.items()
            if name != "largest_1Hz_step_m"
        }
    ).T


def flight_facts(flights: dict) -> dict:
    """What the prose says of Profile 1: top speed, fastest turn, turns between 1 Hz scans.

    Returns
    -------
    dict
        ``in_scan_shift_cm`` and ``in_scan_turn_deg`` (the farthest the vehicle moves and turns
        in 0.1 s, one revolution of the scanner), ``cruise_m_s`` and ``turn_rate_deg_s`` (the
        same per second) and ``largest_1Hz_turn_deg`` (its largest heading change between scans
        1 s apart).
    """
    planar = flights["profile1"].trajectory.to_2d()
    t = np.arange(planar.start, planar.end - 0.1, 0.01)
    here, later = planar.interpolate(t), planar.interpolate(t + 0.1)
    shift = float(np.max(np.hypot(*(later[:, :2] - here[:, :2]).T)))
    turn = float(np.degrees(np.max(np.abs(wrap_angle(later[:, 2] - here[:, 2])))))
    at_1hz = planar.interpolate(np.arange(planar.start, planar.end, 1.0))[:, 2]
    return {
        "cruise_m_s": shift / 0.1,
        "turn_rate_deg_s": turn / 0.1,
        "largest_1Hz_turn_deg": float(np.degrees(np.abs(wrap_angle(np.diff(at_1hz)))).max()),
        "in_scan_shift_cm": 100.0 * shift,
        "in_scan_turn_deg": turn,
    }


def comparison(results: dict, speedup: float, improved_trials: int) -> pd.DataFrame:
    """Thesis against ours, one row per claim of sections 4.1.2–4.1.3 (from ``results``)."""
    r1, r3 = results["rates_profile1"]["thesis"], results["rates_profile3"]["thesis"]
    noise, ism, f45 = results["noise"], results["in_scan_motion"], results["fig4_5"]
    snap, moving = ism["10Hz"]["snapshot"], ism["10Hz"]["in_scan"]
    fast, ours = f45["profile3_faster"], f45["profile3"]
    medians = {
        label: " / ".join(
            f"{noise[f'{label}_{n}cm']['position_median_cm']:.{digits}f}" for n in ("0", "2", "3.8")
        )
        for label, digits in (("thesis", 0), ("improved", 1))
    }
    rows = [
        [
            "noise 0 / 2 / 3.8 cm (Profile 1, 10 Hz, filter 10)",
            "processed; no numbers given",
            f"final position error, median {medians['thesis']} cm (thesis-exact), "
            f"{medians['improved']} cm (improved)",
            "no thesis numbers to compare; the noise-free error is the bins' rounding",
        ],
        [
            "Fig 4.3: 5 Hz vs 10 Hz on Profile 1",
            "5 Hz more accurate, tighter σ",
            f"median {r1['5Hz']['position_median_cm']:.0f} vs "
            f"{r1['10Hz']['position_median_cm']:.0f} cm; σx {r1['5Hz']['x_std_cm']:.0f} vs "
            f"{r1['10Hz']['x_std_cm']:.0f} cm",
            "holds: half the matches, half the rounding and noise steps",
        ],
        [
            "Fig 4.3: 1 Hz vs 10 Hz on Profile 1",
            "1 Hz similar to 5 Hz, better than 10 Hz",
            f"median {r1['1Hz']['position_median_cm']:.0f} cm; "
            f"{r1['1Hz']['heading_failures']} of {r1['1Hz']['trials']} trials take a quarter "
            f"turn, {r1['1Hz']['window_aliases']} jump by 4 m after a dropped match",
            "holds in the median; our turns (up to 95° between 1 Hz scans) alias with 90°, and "
            "2 s spans at 1.6 m/s leave the ±2 m window",
        ],
        [
            "drift of the thesis-exact matcher, Profile 1, 10 Hz",
            "about 10 cm/min, 1°/min (the only rate given, Fig 4.13)",
            f"{snap['growth_cm_per_min']:.0f} cm/min, "
            f"{snap['heading_growth_deg_per_min']:.1f}°/min snapshot; "
            f"{moving['growth_cm_per_min']:.0f} cm/min, "
            f"{moving['heading_growth_deg_per_min']:.1f}°/min with in-scan motion",
            "both above the thesis; in-scan motion adds a heading bias the thesis does not show",
        ],
        [
            "Fig 4.4: Profile 3 at 10 and 5 Hz",
            "good (only 1 Hz poor)",
            f"{r3['10Hz']['heading_failures']} and {r3['5Hz']['heading_failures']} of "
            f"{r3['10Hz']['trials']} trials take a wrong turn (mostly half turns)",
            "our flight turns round inside a symmetric hallway, where a half turn competes "
            f"(peaks within {100 * (1 - results['hallway']['median_half_turn_ratio']):.0f} %)",
        ],
        [
            "Fig 4.5: 1 Hz on Profile 3, matches at 9 and 10 s",
            "0 of 25 trials right in x; heading right",
            f"{ours['x_right_at_9_and_10s']} of {ours['trials']} right at 1.6 m/s; "
            f"{fast['x_right_at_9_and_10s']} of {fast['trials']} right flown {speedup:g}× "
            f"faster, heading wrong in {fast['9s']['heading_wrong']}",
            "the failure is a step over 2 m (the 4 m window); the thesis's flight was faster",
        ],
        [
            "improved matcher (not in the thesis), Profile 1, 10 Hz, in-scan motion",
            "—",
            f"median {ism['improved_10Hz']['position_median_cm']:.1f} cm, "
            f"heading σ {ism['improved_10Hz']['heading_std_deg']:.2f}°",
            f"{improved_trials} trials; fails at 1 Hz, its ±30°/±1 m windows are for 10 Hz",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction(results: dict, trials: int, improved_trials: int, speedup: float) -> list:
    """The chapter's rows of the book's reproduction table (from ``results``)."""
    r1, r3 = results["rates_profile1"]["thesis"], results["rates_profile3"]["thesis"]
    f45 = results["fig4_5"]
    noise = [results["noise"][f"thesis_{n}cm"]["position_median_cm"] for n in ("0", "2", "3.8")]
    rising = noise[0] <= noise[1] <= noise[2]
    better_5 = r1["5Hz"]["position_median_cm"] < r1["10Hz"]["position_median_cm"]
    better_1 = r1["1Hz"]["position_median_cm"] < r1["10Hz"]["position_median_cm"]
    fast = f45["profile3_faster"]
    fails_like_thesis = fast["x_right_at_9_and_10s"] == 0 and fast["9s"]["heading_wrong"] == 0
    return [
        reproduction_row(
            "sec 4.1",
            "Monte Carlo trials per setting; x, y and heading errors, mean and σ along the run",
            "25 trials",
            f"{trials} trials per setting (thesis-exact), {improved_trials} (improved); seeded, "
            "on any executor",
            "reproduced",
        ),
        reproduction_row(
            "sec 4.1.2",
            "noise levels 0, 2, 3.8 cm (Profile 1, 10 Hz, filter 10)",
            "processed; no numbers given",
            "median final error " + " / ".join(f"{v:.0f}" for v in noise) + " cm",
            "reproduced" if rising else "differs",
            "" if rising else "error not rising with noise",
        ),
        reproduction_row(
            "Fig 4.3",
            "update rate on Profile 1: 5 Hz against 10 Hz",
            "5 Hz more accurate than 10 Hz",
            f"median final error {r1['5Hz']['position_median_cm']:.0f} vs "
            f"{r1['10Hz']['position_median_cm']:.0f} cm",
            "reproduced" if better_5 else "differs",
            "" if better_5 else "10 Hz ended closer in our trials",
        ),
        reproduction_row(
            "Fig 4.3",
            "update rate on Profile 1: 1 Hz against 10 Hz",
            "1 Hz more accurate than 10 Hz",
            f"median {r1['1Hz']['position_median_cm']:.0f} vs "
            f"{r1['10Hz']['position_median_cm']:.0f} cm; {r1['1Hz']['heading_failures']} of "
            f"{r1['1Hz']['trials']} trials take a quarter turn",
            "reproduced" if better_1 else "differs",
            "holds in the median; some of our 1 Hz steps turn by more than 45° and alias with 90°"
            if better_1
            else "our turns between 1 Hz scans alias with the 90° ambiguity",
        ),
        reproduction_row(
            "Fig 4.4–4.5",
            "Profile 3 at 10 and 5 Hz",
            "good (only 1 Hz poor)",
            f"{r3['10Hz']['heading_failures']} and {r3['5Hz']['heading_failures']} of "
            f"{r3['10Hz']['trials']} trials take a wrong turn",
            "reproduced" if r3["10Hz"]["heading_failures"] == 0 else "differs",
            "our Profile 3 turns round inside a symmetric hallway, where the half turn's peak is "
            "nearly as high as the true one"
            if r3["10Hz"]["heading_failures"]
            else "",
        ),
        reproduction_row(
            "Fig 4.4–4.5",
            "1 Hz on Profile 3: trials right in x at 9–10 s; heading",
            "0 of 25 right in x; heading right",
            f"{fast['x_right_at_9_and_10s']} of {fast['trials']} right, heading wrong in "
            f"{fast['9s']['heading_wrong']} (flown {speedup:g}× faster); "
            f"{f45['profile3']['x_right_at_9_and_10s']} of {f45['profile3']['trials']} at our "
            "speed",
            "reproduced" if fails_like_thesis else "differs",
            f"only on a flight {speedup:g}× faster than ours: the failure is a step over 2 m, "
            "half the 4 m window",
        ),
    ]


def prose_numbers(results: dict, facts: dict, speedup: float) -> dict:
    """The run's numbers the chapter's prose cites, by glue name (plain floats and ints).

    Parameters
    ----------
    results : dict
        The chapter's results (every section's entries).
    facts : dict
        :func:`flight_facts` of the flights.
    speedup : float
        How much faster the faster flight is flown.
    """
    noise, r1, r3 = results["noise"], results["rates_profile1"], results["rates_profile3"]
    ism, hall, f45 = results["in_scan_motion"], results["hallway"], results["fig4_5"]
    snap, moving = ism["10Hz"]["snapshot"], ism["10Hz"]["in_scan"]
    fast = f45["profile3_faster"]
    numbers = {
        "noise_free_cm": noise["thesis_0cm"]["position_median_cm"],
        "noise_free_deg": abs(noise["thesis_0cm"]["heading_mean_deg"]),
        "improved_noise_free_cm": noise["improved_0cm"]["position_median_cm"],
        "improved_3_8cm": noise["improved_3.8cm"]["position_median_cm"],
        **{
            f"p1_{r.lower()}_cm": r1["thesis"][r]["position_median_cm"]
            for r in ("10Hz", "5Hz", "1Hz")
        },
        "p1_1hz_turns": r1["thesis"]["1Hz"]["heading_failures"],
        "p1_1hz_aliases": r1["thesis"]["1Hz"]["window_aliases"],
        "p1_improved_10hz_cm": r1["improved"]["10Hz"]["position_median_cm"],
        "p1_improved_1hz_cm": r1["improved"]["1Hz"]["position_median_cm"],
        "improved_worst_cm": max(r1["improved"][r]["position_median_cm"] for r in ("10Hz", "5Hz")),
        "two_second_step_m": 2.0 * facts["cruise_m_s"],
        **{k: facts[k] for k in ("cruise_m_s", "turn_rate_deg_s", "in_scan_shift_cm")},
        **{k: facts[k] for k in ("in_scan_turn_deg", "largest_1Hz_turn_deg")},
        "minutes": snap["minutes"],
        "in_scan_min_heading_deg": min(
            abs(ism[r]["in_scan"]["heading_mean_deg"]) for r in ("10Hz", "5Hz", "1Hz")
        ),
        "snapshot_max_heading_deg": max(
            abs(ism[r]["snapshot"]["heading_mean_deg"]) for r in ("10Hz", "5Hz", "1Hz")
        ),
        "in_scan_growth_cm_min": moving["growth_cm_per_min"],
        "snapshot_growth_cm_min": snap["growth_cm_per_min"],
        "in_scan_factor": moving["position_median_cm"] / snap["position_median_cm"],
        "p3_10hz_turns": r3["thesis"]["10Hz"]["heading_failures"],
        "p3_5hz_turns": r3["thesis"]["5Hz"]["heading_failures"],
        "trials": results["trials"],
        "hall_pairs": hall["pairs"],
        "hall_ratio_pct": 100.0 * hall["median_half_turn_ratio"],
        "hall_min_ratio_pct": 100.0 * hall["min_half_turn_ratio"],
        "hall_picked": hall["pairs_picking_half_turn"],
        "enters_hallway_s": hall["enters_hallway_s"],
        "p3_step_m": f45["largest_1Hz_step_m"]["profile3"],
        "faster_step_m": f45["largest_1Hz_step_m"]["profile3_faster"],
        "speedup": speedup,
        "p3_right_at_9_10": f45["profile3"]["x_right_at_9_and_10s"],
        "p3_x_jump_trials": f45["profile3"]["trials_with_x_jump"],
        "faster_x_wrong_9s": fast["9s"]["x_wrong"],
        "faster_heading_wrong": fast["9s"]["heading_wrong"] + fast["10s"]["heading_wrong"],
    }
    return {
        f"ch04_{name.lower()}": int(v) if isinstance(v, int | np.integer) else float(v)
        for name, v in numbers.items()
    }
