"""Planar trajectories as CSV: a header naming the columns ``t, x, y, yaw`` (seconds, metres,
radians; ``yaw_deg`` instead of ``yaw`` for degrees), then one pose per row."""

from __future__ import annotations

import csv
import math
import os

import numpy as np

from ..sim.trajectory import Trajectory2D
from .errors import FileFormatError, open_text

__all__ = ["read_trajectory_csv", "write_trajectory_csv"]

_ALIASES = {"time": "t", "psi": "yaw", "heading": "yaw"}
_EXPECTED = "t (or time), x, y and yaw (radians; or psi, heading) or yaw_deg (degrees)"


def read_trajectory_csv(path, *, name: str | None = None) -> Trajectory2D:
    """Read a ``t, x, y, yaw`` CSV file.

    The header names the columns, in any order and case: ``t`` (or ``time``), ``x``, ``y`` and
    ``yaw`` in radians (or ``psi``, ``heading``) or ``yaw_deg`` in degrees; other columns are
    ignored.

    Raises
    ------
    FileFormatError
        Naming the file and line: a missing column (with the columns found and those
        expected), a non-numeric or non-finite value (naming its column), a row of the wrong
        length, a time stamp that does not increase (with the one before it), or no rows.
    """
    path = os.fspath(path)
    with open_text(path) as handle:
        reader = csv.reader(handle)
        try:
            rows = [
                (number, row)
                for number, row in enumerate(reader, start=1)
                if row and not row[0].lstrip().startswith("#")
            ]
        except csv.Error as exc:
            raise FileFormatError(path, reader.line_num, f"not CSV ({exc})") from None
    if not rows:
        raise FileFormatError(path, None, "empty trajectory file")
    header_line, header = rows[0]
    columns = [_ALIASES.get(h.strip().lower(), h.strip().lower()) for h in header]
    needed = ["t", "x", "y"]
    yaw_column = "yaw" if "yaw" in columns else "yaw_deg"
    missing = [c for c in needed if c not in columns]
    if yaw_column not in columns:
        missing.append("yaw")
    if missing:
        found = ", ".join(repr(h.strip()) for h in header)
        if len(found) > 120:
            found = found[:119] + "…"
        raise FileFormatError(
            path,
            header_line,
            f"expected a header with columns {_EXPECTED}; found {found} (no {', '.join(missing)})",
        )
    wanted = [*needed, yaw_column]
    index = [columns.index(c) for c in wanted]
    values = []
    for number, row in rows[1:]:
        if len(row) != len(columns):
            raise FileFormatError(path, number, f"expected {len(columns)} fields, got {len(row)}")
        try:
            numbers = [float(row[i]) for i in index]
        except ValueError:
            raise FileFormatError(path, number, "non-numeric field") from None
        bad = [column for column, v in zip(wanted, numbers, strict=True) if not math.isfinite(v)]
        if bad:
            raise FileFormatError(path, number, f"non-finite field ({bad[0]})")
        if values and not numbers[0] > values[-1][0]:
            raise FileFormatError(
                path,
                number,
                f"time stamps must increase: {numbers[0]:.6f} s after {values[-1][0]:.6f} s",
            )
        values.append(numbers)
    if not values:
        raise FileFormatError(path, None, "no poses after the header")
    arr = np.array(values)
    if yaw_column == "yaw_deg":
        arr[:, 3] = np.radians(arr[:, 3])
    label = name or os.path.splitext(os.path.basename(path))[0]
    return Trajectory2D(arr[:, 0], arr[:, 1:], name=label)


def write_trajectory_csv(path, trajectory: Trajectory2D, *, precision: int = 6) -> None:
    """Write ``trajectory`` as ``t, x, y, yaw`` CSV."""
    rows = np.column_stack([trajectory.times, trajectory.poses])
    with open_text(path, "w") as out:
        out.write("t,x,y,yaw\n")
        np.savetxt(out, rows, fmt=f"%.{precision}f", delimiter=",")
