"""Small synthetic sweep frames for the tests of the chapters' support modules: trials with given
errors along a run, in the columns :func:`ladar_core.evaluation.experiments.sweep` gives, and a
stand-in flight that starts at the origin facing east (so the navigation frame is the first
pose's)."""

from __future__ import annotations

import numpy as np
import pandas as pd


class StillStart:
    """A stand-in for a replayed trajectory: ``to_2d().interpolate(start)`` is the origin."""

    start = 0.0

    def to_2d(self):
        return self

    def interpolate(self, t):
        return np.zeros(3)


def trial_frame(label, trajectory, replicate, times, ex, ey, eheading, usable=True):
    """One trial's rows: errors ``ex, ey`` (m) and ``eheading`` (rad) at ``times`` (s), true
    pose at the origin."""
    n = len(times)
    ex, ey, eheading = (np.broadcast_to(np.asarray(v, dtype=float), n) for v in (ex, ey, eheading))
    return pd.DataFrame(
        {
            "label": label,
            "trajectory": trajectory,
            "replicate": replicate,
            "seed": replicate,
            "time": times,
            "x_true": 0.0,
            "y_true": 0.0,
            "x_est": ex,
            "y_est": ey,
            "heading_true": 0.0,
            "heading_est": eheading,
            "ex": ex,
            "ey": ey,
            "epos": np.hypot(ex, ey),
            "eheading": eheading,
            "usable": usable,
            "degenerate": False,
        }
    )


def swept(frames, computed=0):
    """The frames as one sweep, with the sweep's counts in ``attrs``."""
    out = pd.concat(frames, ignore_index=True)
    trials = out.groupby(["label", "replicate"]).ngroups
    out.attrs.update(trials=trials, computed=computed, cached=trials - computed)
    return out
