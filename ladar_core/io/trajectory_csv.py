"""Planar trajectories as CSV: a header naming the columns ``t, x, y, yaw`` (seconds, metres,
radians; ``yaw_deg`` instead of ``yaw`` for degrees), then one pose per row."""

from __future__ import annotations

import csv
import math
import os

import numpy as np

from ..trajectory import Trajectory2D
from .errors import FileFormatError, open_text

__all__ = ["read_trajectory_csv", "write_trajectory_csv"]

_ALIASES = {"time": "t", "psi": "yaw", "heading": "yaw"}


def read_trajectory_csv(path, *, name: str | None = None) -> Trajectory2D:
    """Read a ``t, x, y, yaw`` CSV file.

    Raises
    ------
    FileFormatError
        Naming the file and line: a missing column, a non-numeric or non-finite value, a row of
        the wrong length, time stamps that do not increase, or no rows.
    """
    path = os.fspath(path)
    with open_text(path) as handle:
        rows = [
            (number, row)
            for number, row in enumerate(csv.reader(handle), start=1)
            if row and not row[0].lstrip().startswith("#")
        ]
    if not rows:
        raise FileFormatError(path, None, "empty trajectory file")
    header_line, header = rows[0]
    columns = [_ALIASES.get(h.strip().lower(), h.strip().lower()) for h in header]
    needed = ["t", "x", "y"]
    yaw_column = "yaw" if "yaw" in columns else "yaw_deg"
    missing = [c for c in [*needed, yaw_column] if c not in columns]
    if missing:
        raise FileFormatError(
            path, header_line, f"expected a header with columns t, x, y, yaw; missing {missing}"
        )
    index = [columns.index(c) for c in [*needed, yaw_column]]
    values = []
    for number, row in rows[1:]:
        if len(row) != len(columns):
            raise FileFormatError(path, number, f"expected {len(columns)} fields, got {len(row)}")
        try:
            numbers = [float(row[i]) for i in index]
        except ValueError:
            raise FileFormatError(path, number, "non-numeric field") from None
        if not all(math.isfinite(v) for v in numbers):
            raise FileFormatError(path, number, "non-finite field")
        values.append(numbers)
    if not values:
        raise FileFormatError(path, None, "no poses after the header")
    arr = np.array(values)
    if yaw_column == "yaw_deg":
        arr[:, 3] = np.radians(arr[:, 3])
    steps = np.diff(arr[:, 0])
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise FileFormatError(path, rows[1 + i][0], "time stamps must increase")
    label = name or os.path.splitext(os.path.basename(path))[0]
    return Trajectory2D(arr[:, 0], arr[:, 1:], name=label)


def write_trajectory_csv(path, trajectory: Trajectory2D, *, precision: int = 6) -> None:
    """Write ``trajectory`` as ``t, x, y, yaw`` CSV."""
    rows = np.column_stack([trajectory.times, trajectory.poses])
    with open_text(path, "w") as out:
        out.write("t,x,y,yaw\n")
        np.savetxt(out, rows, fmt=f"%.{precision}f", delimiter=",")
