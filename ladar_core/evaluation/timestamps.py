"""Scan time stamps: intervals, effective rate, dropped frames, steps backwards.

The thesis saw its scanner deliver 9–9.5 scans per second instead of 10 (Fig 4.14): frames were
dropped. :func:`analyse_timestamps` measures that on any log: the typical interval is the median
one, a gap of ``k`` typical intervals counts ``k - 1`` dropped scans, and the effective rate is
the number of scans over the time they span.
"""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["TimestampReport", "analyse_timestamps"]


@dataclasses.dataclass(frozen=True, eq=False)
class TimestampReport:
    """What a log's scan time stamps say.

    Attributes
    ----------
    intervals : numpy.ndarray, shape (N - 1,)
        Seconds between consecutive stamps, in file order (negative where a stamp steps back).
    median_interval : float
        Seconds; its inverse is the nominal rate.
    effective_rate : float
        Scans per second over the log: ``(N - 1) / (last - first)``.
    dropped : int
        Scans missing by the gaps: ``sum(round(interval / median) - 1)`` over intervals of at
        least 1.5 medians.
    gaps : int
        Intervals of at least 1.5 medians.
    reversals : int
        Stamps earlier than the one before.
    """

    intervals: np.ndarray
    median_interval: float
    effective_rate: float
    dropped: int
    gaps: int
    reversals: int

    @property
    def nominal_rate(self) -> float:
        """Scans per second at the median interval."""
        return 1.0 / self.median_interval if self.median_interval > 0 else float("nan")

    def summary(self) -> dict:
        """The report as plain numbers."""
        return {
            "scans": int(self.intervals.size + 1),
            "median_interval_s": self.median_interval,
            "nominal_rate_hz": self.nominal_rate,
            "effective_rate_hz": self.effective_rate,
            "dropped_scans": self.dropped,
            "gaps": self.gaps,
            "reversals": self.reversals,
        }


def analyse_timestamps(times) -> TimestampReport:
    """Intervals, rates and dropped scans of a sequence of scan time stamps.

    Parameters
    ----------
    times : array_like, shape (N,)
        Seconds, in file order, N >= 2.

    Raises
    ------
    ValueError
        With fewer than two finite stamps, or stamps that never advance.
    """
    times = np.asarray(times, dtype=float).reshape(-1)
    if times.size < 2 or not np.all(np.isfinite(times)):
        raise ValueError(f"Expected at least two finite time stamps, got {times.size}")
    intervals = np.diff(times)
    forward = intervals[intervals > 0]
    if forward.size == 0:
        raise ValueError("Expected time stamps that advance")
    median = float(np.median(forward))
    span = float(times.max() - times[0])
    ratio = intervals / median
    long = ratio >= 1.5
    return TimestampReport(
        intervals=intervals,
        median_interval=median,
        effective_rate=(times.size - 1) / span if span > 0 else float("nan"),
        dropped=int(np.sum(np.round(ratio[long]) - 1)),
        gaps=int(long.sum()),
        reversals=int(np.sum(intervals < 0)),
    )
