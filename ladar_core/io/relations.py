"""Reference relations: the ``.relations`` files of Kümmerle et al. (2009), one relative motion
between two time-stamped poses per line, ``t1 t2 dx dy dz roll pitch yaw`` (metres, radians).

:func:`ladar_core.evaluation.metrics.relation_errors` scores an estimate against them.
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from .carmen import SkippedLine
from .errors import MAX_MAGNITUDE, FileFormatError, numbered_lines, open_text

__all__ = ["Relations", "read_relations"]


@dataclasses.dataclass(frozen=True, eq=False)
class Relations:
    """Reference relations between time-stamped poses.

    Attributes
    ----------
    t1, t2 : numpy.ndarray, shape (R,)
        Time stamps, seconds.
    motion : numpy.ndarray, shape (R, 3)
        True motion ``(dx, dy, dtheta)`` from the pose at ``t1`` to the pose at ``t2``, in the
        frame at ``t1``.
    skipped : tuple of SkippedLine
        Rows that lenient reading skipped.
    """

    t1: np.ndarray
    t2: np.ndarray
    motion: np.ndarray
    skipped: tuple = ()

    def __len__(self) -> int:
        return self.t1.size

    @property
    def span(self) -> np.ndarray:
        """``|t2 - t1|``, seconds, shape (R,)."""
        return np.abs(self.t2 - self.t1)


def read_relations(path: str | os.PathLike[str], *, strict: bool = True) -> Relations:
    """Read a ``.relations`` file: ``t1 t2 dx dy dz roll pitch yaw`` per line.

    Parameters
    ----------
    path : str or os.PathLike
    strict : bool
        Raise on a bad row (default); ``False`` skips and lists it.

    Raises
    ------
    FileFormatError
        Naming the file and line: not 8 numbers or non-finite values; or no relations. A
        relation with ``t2`` before ``t1`` is kept: the Intel relations have six, between scans
        whose stamps step backwards.
    """
    path = os.fspath(path)
    rows, skipped = [], []
    with open_text(path) as handle:
        for number, text in numbered_lines(path, handle):
            tokens = text.split()
            if not tokens or tokens[0].startswith("#"):
                continue
            reason = None
            values = None
            if len(tokens) != 8:
                reason = f"expected 8 fields, got {len(tokens)}"
            else:
                try:
                    values = [float(t) for t in tokens]
                except ValueError:
                    reason = "non-numeric field"
                else:
                    if not all(math.isfinite(v) for v in values):
                        reason = "non-finite field"
                    elif max(abs(v) for v in values[2:]) > MAX_MAGNITUDE:
                        reason = f"a motion beyond {MAX_MAGNITUDE:.0e} m or rad"
            if reason is not None:
                if strict:
                    raise FileFormatError(path, number, reason)
                skipped.append(SkippedLine(number, reason))
                continue
            rows.append(values)
    if not rows:
        raise FileFormatError(path, None, "no relations")
    arr = np.array(rows)
    return Relations(t1=arr[:, 0], t2=arr[:, 1], motion=arr[:, [2, 3, 7]], skipped=tuple(skipped))
