"""Statistics of a sweep's trials: mean and σ over trials along the run
(:func:`summarize`) and at its end (:func:`final_errors`), the trials whose heading error
jumped by a wrongly picked quarter or half turn (:func:`heading_failures`), and the errors in
the navigation frame (:func:`in_navigation_frame`: the room's axes, as the thesis's figures give
them).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..frames import compose, wrap_angle
from .trials import ERROR_COLUMNS

__all__ = [
    "final_errors",
    "heading_failures",
    "in_navigation_frame",
    "summarize",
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
