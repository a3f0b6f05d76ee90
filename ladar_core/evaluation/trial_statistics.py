"""Statistics of a sweep's trials: mean and σ over trials along the run
(:func:`summarize`) and at its end (:func:`final_errors`), the trials whose heading error
jumped by a wrongly picked quarter or half turn (:func:`heading_failures`), and the errors in
the navigation frame (:func:`in_navigation_frame`: the room's axes, as the thesis's figures give
them). One setting's rows (:func:`select_rows`), its final errors in centimetres and degrees
(:func:`final_summary`) and a table of such summaries (:func:`summary_table`) are what the
book's chapters show.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..frames import compose, wrap_angle
from .trials import ERROR_COLUMNS

__all__ = [
    "SUMMARY_LABELS",
    "SweepOutcome",
    "final_errors",
    "final_summary",
    "heading_failures",
    "in_navigation_frame",
    "select_rows",
    "summarize",
    "summary_table",
]


def _check_by(frame: pd.DataFrame, by) -> list[str]:
    by = [by] if isinstance(by, str) else list(by)
    missing = [c for c in [*by, "time", "replicate", *ERROR_COLUMNS] if c not in frame.columns]
    if missing:
        raise ValueError(f"frame lacks the columns {missing} (expected a sweep or run_trial frame)")
    if frame.empty:
        raise ValueError("Expected a frame with rows, got an empty one")
    return by


def summarize(frame: pd.DataFrame, by=()) -> pd.DataFrame:
    """Mean and σ of the errors over trials at each time (the thesis's Fig 4.3–4.13 curves).

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep`.
    by : str or sequence of str
        Columns that tell settings apart (e.g. ``["matcher", "rate"]``).

    Returns
    -------
    pandas.DataFrame
        One row per setting and time: ``by`` columns, ``time`` (s), ``trials`` (count), and
        ``<e>_mean``, ``<e>_std`` for ``e`` in :data:`ERROR_COLUMNS` (m, m, m, rad), plus
        ``usable_share`` (share of trials whose pose at that time came from a usable match).
        σ is the sample standard deviation (ddof 1; NaN for a single trial).
    """
    by = _check_by(frame, by)
    grouped = frame.groupby([*by, "time"], sort=True, dropna=False)
    stats = grouped[list(ERROR_COLUMNS)].agg(["mean", "std"])
    stats.columns = [f"{c}_{s}" for c, s in stats.columns]
    stats.insert(0, "trials", grouped.size())
    stats["usable_share"] = grouped["usable"].mean()
    return stats.reset_index()


def final_errors(frame: pd.DataFrame, by=()) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Errors at the end of each trial, and their statistics over trials.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep`.
    by : str or sequence of str
        Columns that tell settings apart.

    Returns
    -------
    per_trial : pandas.DataFrame
        One row per trial: ``by``, ``replicate``, ``seed``, ``duration_min`` (minutes from the
        first to the last estimated scan), the final ``ex, ey, epos, eheading`` (m, rad),
        ``unusable`` (count of unusable matches), and the growth per minute
        ``ex_per_min = |ex| / duration_min`` and likewise ``ey``, ``epos``, ``eheading``.
    over_trials : pandas.DataFrame
        One row per setting: ``by``, ``trials``, ``duration_min``, mean and σ (ddof 1) of the
        final errors (``ex_mean``, ``ex_std``, …; signed, so that a bias shows), the mean
        absolute final errors (``ex_abs_mean``, …), and the growth per minute: the mean of the
        per-trial growth (``ex_per_min_mean``, …) and the growth of the spread,
        ``ex_std_per_min = ex_std / duration_min`` (the thesis's "±15 cm per minute").
    """
    by = _check_by(frame, by)
    keys = [*by, "replicate", "seed"] if "seed" in frame.columns else [*by, "replicate"]
    ordered = frame.sort_values("time", kind="stable")
    grouped = ordered.groupby(keys, sort=True, dropna=False)
    last = grouped[list(ERROR_COLUMNS)].last()
    span = grouped["time"].agg(lambda t: (t.max() - t.min()) / 60.0)
    per_trial = last.copy()
    per_trial.insert(0, "duration_min", span)
    per_trial["unusable"] = grouped["usable"].agg(lambda u: int((~u.astype(bool)).sum()))
    with np.errstate(divide="ignore", invalid="ignore"):
        for c in ERROR_COLUMNS:
            per_trial[f"{c}_per_min"] = last[c].abs() / span
    per_trial = per_trial.reset_index()
    group_keys = by if by else None
    rows = per_trial.groupby(by, sort=True, dropna=False) if group_keys else [((), per_trial)]
    records = []
    for key, part in rows:
        key = key if isinstance(key, tuple) else (key,)
        record = dict(zip(by, key, strict=True))
        minutes = float(part["duration_min"].mean())
        record["trials"] = len(part)
        record["duration_min"] = minutes
        for c in ERROR_COLUMNS:
            std = float(part[c].std())
            record[f"{c}_mean"] = float(part[c].mean())
            record[f"{c}_std"] = std
            record[f"{c}_abs_mean"] = float(part[c].abs().mean())
            record[f"{c}_per_min_mean"] = float(part[f"{c}_per_min"].mean())
            record[f"{c}_std_per_min"] = std / minutes if minutes > 0 else math.nan
        records.append(record)
    return per_trial, pd.DataFrame.from_records(records)


def heading_failures(frame: pd.DataFrame, by=(), *, threshold_deg: float = 45.0) -> pd.DataFrame:
    """Trials whose heading error jumped between two scans (a wrongly picked turn).

    The thesis-exact matcher searches every rotation; where a scene looks alike turned by
    180 deg (a hallway) or 90 deg (a rectangular room) it may pick the wrong turn, and the run's
    heading error jumps by that much and stays. Such trials make the mean and σ over trials
    meaningless; this finds them.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep`.
    by : str or sequence of str
        Columns that tell settings apart.
    threshold_deg : float
        A trial fails at the first scan whose heading error differs from the previous scan's by
        more than this (wrapped, degrees).

    Returns
    -------
    pandas.DataFrame
        One row per trial: ``by``, ``replicate``, ``seed`` (when the frame has it), ``failed``
        (bool), ``first_time`` (s: the first scan past the threshold; NaN when none) and
        ``max_jump_deg`` (the largest change of the heading error between two scans, degrees).

    Raises
    ------
    ValueError
        On missing columns, an empty frame or a threshold outside (0, 180).
    """
    by = _check_by(frame, by)
    if not (isinstance(threshold_deg, numbers.Real) and 0 < threshold_deg < 180):
        raise ValueError(f"Expected threshold_deg in (0, 180) degrees, got {threshold_deg!r}")
    keys = [*by, "replicate", "seed"] if "seed" in frame.columns else [*by, "replicate"]
    ordered = frame.sort_values([*keys, "time"], kind="stable")
    step = ordered.groupby(keys, sort=False, dropna=False)["eheading"].diff().to_numpy()
    jump = np.degrees(np.abs(wrap_angle(np.nan_to_num(step))))
    past = jump > threshold_deg
    work = ordered[keys].assign(
        jump=jump, past=past, past_time=np.where(past, ordered["time"], np.inf)
    )
    grouped = work.groupby(keys, sort=True, dropna=False)
    out = pd.DataFrame(
        {
            "failed": grouped["past"].any(),
            "first_time": grouped["past_time"].min().replace(np.inf, np.nan),
            "max_jump_deg": grouped["jump"].max(),
        }
    )
    return out.reset_index()


def in_navigation_frame(frame: pd.DataFrame, start_poses: Mapping) -> pd.DataFrame:
    """A sweep's errors and paths in the navigation frame instead of the first pose's.

    :func:`run_trial` starts both paths at the first pose and gives the x and y errors along that
    pose's axes; the thesis's figures give them along the navigation frame's (the room's x and
    y). Given the true first pose of each trajectory, this turns the errors and places both paths
    in the room.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep` or :func:`run_trial`.
    start_poses : mapping
        The frame's ``trajectory`` names to the true pose ``(x, y, heading)`` (m, m, rad) at the
        first estimated scan.

    Returns
    -------
    pandas.DataFrame
        A copy with ``ex, ey`` turned by each first heading, and ``x_true, y_true,
        heading_true, x_est, y_est, heading_est`` in the navigation frame; ``epos`` and
        ``eheading`` do not change.

    Raises
    ------
    ValueError
        On missing columns, a trajectory without a start pose or a start pose that is not three
        finite numbers.
    """
    needed = ["trajectory", "ex", "ey", *(f"{c}_{k}" for k in ("true", "est") for c in "xy")]
    missing = [c for c in [*needed, "heading_true", "heading_est"] if c not in frame.columns]
    if missing:
        raise ValueError(f"frame lacks the columns {missing} (expected a sweep or run_trial frame)")
    names = frame["trajectory"].unique()
    absent = [n for n in names if n not in start_poses]
    if absent:
        raise ValueError(f"no start pose for the trajectories {absent}")
    poses = np.empty((len(names), 3))
    for i, name in enumerate(names):
        pose = np.asarray(start_poses[name], dtype=float)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise ValueError(f"Expected a start pose (x, y, heading) for {name!r}, got {pose!r}")
        poses[i] = pose
    index = frame["trajectory"].map({name: i for i, name in enumerate(names)})
    start = poses[index.to_numpy(dtype=int)]
    c, s = np.cos(start[:, 2]), np.sin(start[:, 2])
    ex, ey = frame["ex"].to_numpy(dtype=float), frame["ey"].to_numpy(dtype=float)
    columns = {"ex": c * ex - s * ey, "ey": s * ex + c * ey}
    for kind in ("true", "est"):
        anchored = frame[[f"x_{kind}", f"y_{kind}", f"heading_{kind}"]].to_numpy(dtype=float)
        placed = compose(start, anchored)
        columns.update({f"x_{kind}": placed[:, 0], f"y_{kind}": placed[:, 1]})
        columns[f"heading_{kind}"] = placed[:, 2]
    return frame.assign(**columns)


def select_rows(frame: pd.DataFrame, **columns) -> pd.DataFrame:
    """The rows of ``frame`` whose columns equal the given values.

    Parameters
    ----------
    frame : pandas.DataFrame
        Any frame with the named columns.
    **columns
        Column name to value; a float value matches by :func:`numpy.isclose`, anything else by
        equality.

    Returns
    -------
    pandas.DataFrame
        The matching rows, in their order in ``frame``.

    Raises
    ------
    KeyError
        Naming the columns that ``frame`` lacks, or the values when no row matches.
    """
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise KeyError(f"no column {', '.join(map(repr, missing))}; columns: {list(frame.columns)}")
    keep = np.ones(len(frame), dtype=bool)
    for name, value in columns.items():
        column = frame[name]
        if isinstance(value, numbers.Real) and not isinstance(value, bool | numbers.Integral):
            keep &= np.isclose(column.to_numpy(dtype=float), float(value))
        else:
            keep &= (column == value).to_numpy()
    if not keep.any():
        wanted = ", ".join(f"{k}={v!r}" for k, v in columns.items())
        raise KeyError(f"no rows with {wanted}")
    return frame[keep]


def final_summary(over_trials: pd.DataFrame, per_trial: pd.DataFrame, **columns) -> dict:
    """One setting's final errors over its trials, in centimetres and degrees.

    Parameters
    ----------
    over_trials, per_trial : pandas.DataFrame
        The two frames of :func:`final_errors` (``per_trial`` first there).
    **columns
        The setting, as for :func:`select_rows`; none when the frames hold one setting.

    Returns
    -------
    dict of str to float
        ``trials``, ``minutes`` and ``duration_s`` (mean run length); the signed means and σ of
        the final errors ``x_mean_cm, x_std_cm, y_mean_cm, y_std_cm, heading_mean_deg,
        heading_std_deg``; the mean absolute final errors ``x_abs_mean_cm, y_abs_mean_cm,
        heading_abs_mean_deg``; ``position_mean_cm, position_median_cm, position_std_cm,
        position_worst_cm`` of the final position error; ``position_of_means_cm`` and
        ``position_of_abs_means_cm`` (the length of the mean x, y error vector, signed and
        absolute); the growth per minute as the mean of each trial's final error over its
        minutes, ``growth_cm_per_min`` (position), ``x_cm_per_min``, ``y_cm_per_min``,
        ``heading_deg_per_min`` (= ``heading_growth_deg_per_min``); the spread's growth
        ``x_std_cm_per_min, y_std_cm_per_min, heading_std_deg_per_min`` (σ over minutes, the
        thesis's "±15 cm per minute"); and ``unusable_per_trial`` (mean count of unusable
        matches).

    Raises
    ------
    KeyError
        When the setting has no rows, or ``columns`` is empty and there are several settings.
    """
    over = select_rows(over_trials, **columns) if columns else over_trials
    trials = select_rows(per_trial, **columns) if columns else per_trial
    if len(over) != 1:
        raise KeyError(f"{len(over)} settings match {columns or 'no selection'}; select one")
    row = over.iloc[0]
    epos = trials["epos"].astype(float)
    return {
        "trials": int(row["trials"]),
        "minutes": float(row["duration_min"]),
        "duration_s": 60 * float(row["duration_min"]),
        "x_mean_cm": 100 * float(row["ex_mean"]),
        "x_std_cm": 100 * float(row["ex_std"]),
        "y_mean_cm": 100 * float(row["ey_mean"]),
        "y_std_cm": 100 * float(row["ey_std"]),
        "x_abs_mean_cm": 100 * float(row["ex_abs_mean"]),
        "y_abs_mean_cm": 100 * float(row["ey_abs_mean"]),
        "position_mean_cm": 100 * float(row["epos_mean"]),
        "position_median_cm": 100 * float(epos.median()),
        "position_std_cm": 100 * float(row["epos_std"]),
        "position_worst_cm": 100 * float(epos.max()),
        "position_of_means_cm": 100 * math.hypot(row["ex_mean"], row["ey_mean"]),
        "position_of_abs_means_cm": 100 * math.hypot(row["ex_abs_mean"], row["ey_abs_mean"]),
        "heading_mean_deg": math.degrees(row["eheading_mean"]),
        "heading_std_deg": math.degrees(row["eheading_std"]),
        "heading_abs_mean_deg": math.degrees(row["eheading_abs_mean"]),
        "growth_cm_per_min": 100 * float(row["epos_per_min_mean"]),
        "x_cm_per_min": 100 * float(row["ex_per_min_mean"]),
        "y_cm_per_min": 100 * float(row["ey_per_min_mean"]),
        "heading_deg_per_min": math.degrees(row["eheading_per_min_mean"]),
        "heading_growth_deg_per_min": math.degrees(row["eheading_per_min_mean"]),
        "x_std_cm_per_min": 100 * float(row["ex_std_per_min"]),
        "y_std_cm_per_min": 100 * float(row["ey_std_per_min"]),
        "heading_std_deg_per_min": math.degrees(row["eheading_std_per_min"]),
        "unusable_per_trial": float(trials["unusable"].mean()),
    }


SUMMARY_LABELS = {
    "trials": "trials",
    "minutes": "run (min)",
    "duration_s": "run (s)",
    "x_mean_cm": "x mean (cm)",
    "x_std_cm": "x σ (cm)",
    "y_mean_cm": "y mean (cm)",
    "y_std_cm": "y σ (cm)",
    "x_abs_mean_cm": "|x| mean (cm)",
    "y_abs_mean_cm": "|y| mean (cm)",
    "position_mean_cm": "position mean (cm)",
    "position_median_cm": "position median (cm)",
    "position_std_cm": "position σ (cm)",
    "position_worst_cm": "position worst (cm)",
    "position_of_means_cm": "|mean x, y| (cm)",
    "position_of_abs_means_cm": "|mean |x|, |y|| (cm)",
    "heading_mean_deg": "heading mean (°)",
    "heading_std_deg": "heading σ (°)",
    "heading_abs_mean_deg": "|heading| mean (°)",
    "growth_cm_per_min": "growth (cm/min)",
    "x_cm_per_min": "x growth (cm/min)",
    "y_cm_per_min": "y growth (cm/min)",
    "heading_deg_per_min": "heading growth (°/min)",
    "heading_growth_deg_per_min": "heading growth (°/min)",
    "x_std_cm_per_min": "x σ growth (cm/min)",
    "y_std_cm_per_min": "y σ growth (cm/min)",
    "heading_std_deg_per_min": "heading σ growth (°/min)",
    "unusable_per_trial": "unusable matches per trial",
}
"""Column labels, with units, of :func:`summary_table` for the keys of :func:`final_summary`."""


def summary_table(
    summaries: Mapping[str, Mapping],
    keys=None,
    caption: str | None = None,
    *,
    digits: int = 1,
    labels: Mapping[str, str] | None = None,
):
    """A display table of summaries, one row per entry.

    Parameters
    ----------
    summaries : mapping of str to mapping
        Row name to a :func:`final_summary` dict (or any dict of numbers).
    keys : sequence of str, optional
        The columns, in order; default every key of the first summary.
    caption : str, optional
        The table's caption.
    digits : int
        Decimals shown; columns whose values are all whole numbers (counts) are shown without.
    labels : mapping of str to str, optional
        Column labels beyond :data:`SUMMARY_LABELS` (the chapter's own keys); a key without a
        label is shown as it is.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    if not summaries:
        raise ValueError("no summaries to tabulate")
    keys = list(keys) if keys is not None else list(next(iter(summaries.values())))
    names = {**SUMMARY_LABELS, **(labels or {})}
    frame = pd.DataFrame({row: {k: values[k] for k in keys} for row, values in summaries.items()}).T
    frame = frame[keys].astype(float)
    counts = [names.get(k, k) for k in keys if np.all(np.mod(frame[k].dropna(), 1) == 0)]
    frame = frame.rename(columns=lambda k: names.get(k, k))
    styler = frame.style.format(f"{{:.{digits}f}}").format("{:.0f}", subset=counts)
    return styler.set_caption(caption) if caption else styler


@dataclasses.dataclass
class SweepOutcome:
    """A sweep's errors in the navigation frame and their statistics, by setting.

    Parameters
    ----------
    swept : pandas.DataFrame
        From :func:`~ladar_core.evaluation.sweeps.sweep` (``attrs`` with its counts).
    start_poses : mapping of str to array_like, shape (3,)
        Trajectory name to its true first pose (see :func:`in_navigation_frame`).
    by : str or sequence of str
        The columns that tell settings apart.
    threshold_deg : float
        A heading jump larger than this is a wrong turn (:func:`heading_failures`).

    Attributes
    ----------
    frame : pandas.DataFrame
        ``swept`` in the navigation frame.
    bands, per_trial, over_trials, turns : pandas.DataFrame
        :func:`summarize`, :func:`final_errors` (both frames) and :func:`heading_failures` of it.
    """

    swept: pd.DataFrame
    start_poses: Mapping
    by: str | tuple = "label"
    threshold_deg: float = 45.0

    def __post_init__(self):
        self.frame = in_navigation_frame(self.swept, self.start_poses)
        self.bands = summarize(self.frame, by=self.by)
        self.per_trial, self.over_trials = final_errors(self.frame, by=self.by)
        self.turns = heading_failures(self.frame, by=self.by, threshold_deg=self.threshold_deg)

    def sweep_record(self, seconds: float) -> dict:
        """The sweep's counts of trials (``trials``, ``computed``, ``cached`` from the cache)
        and ``seconds``, its wall time as given."""
        counts = {k: self.swept.attrs[k] for k in ("trials", "computed", "cached")}
        return {**counts, "seconds": seconds}

    def band(self, **columns) -> pd.DataFrame:
        """The mean and σ over trials along the run of one setting (:func:`select_rows`)."""
        return select_rows(self.bands, **columns)

    def summary(self, **columns) -> dict:
        """:func:`final_summary` of one setting, with ``wrong_turns``: its trials whose heading
        jumped by more than ``threshold_deg``."""
        summary = final_summary(self.over_trials, self.per_trial, **columns)
        summary["wrong_turns"] = int(select_rows(self.turns, **columns)["failed"].sum())
        return summary
