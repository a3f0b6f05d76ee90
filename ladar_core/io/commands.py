"""Quadrotor command files: CSV of roll, pitch, yaw and thrust commands, read and written as
plain arrays.

The layout (the files of the built-in flight profiles, ``ladar_core/vehicle/profiles/``): comment
lines starting with ``#`` (free text, then ``# units: ...``, ``# name:``,
``# initial_position_m: x y z`` and ``# initial_yaw_deg:``), a header
``t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd`` (:data:`COMMAND_COLUMNS`) and one row per command:
seconds, degrees, degrees, degrees (yaw not wrapped), newtons (total thrust), each with
:data:`FILE_DECIMALS` decimals (trailing zeros dropped).

This module knows the format only; :mod:`ladar_core.vehicle` turns what it reads into a
:class:`~ladar_core.vehicle.CommandSeries` (``read_commands``, ``write_commands``). In memory the
angles are radians, as everywhere in the package.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .errors import FileFormatError, numbered_lines, open_text

__all__ = [
    "COMMAND_COLUMNS",
    "FILE_DECIMALS",
    "CommandFile",
    "read_command_file",
    "stored_value",
    "write_command_file",
]

COMMAND_COLUMNS = ("t", "roll_cmd", "pitch_cmd", "yaw_cmd", "thrust_cmd")
"""Columns of a command file: seconds, degrees (three angles), newtons (total thrust)."""

FILE_DECIMALS = 4
"""Decimals a command file keeps of every value."""

_UNITS = "units: t s; roll_cmd, pitch_cmd, yaw_cmd deg (yaw not wrapped); thrust_cmd N (total)"
_FORMAT_KEYS = ("units", "name", "initial_position_m", "initial_yaw_deg")


class CommandFile(NamedTuple):
    """The content of a command file, as arrays in SI units.

    Attributes
    ----------
    times : numpy.ndarray, shape (N,)
        Seconds, strictly increasing, N >= 2.
    commands : numpy.ndarray, shape (N, 4)
        ``(roll, pitch, yaw, thrust)`` per row in radians (yaw not wrapped) and newtons.
    name : str
        The ``# name:`` line, else the file name without its suffix.
    initial_position : numpy.ndarray, shape (3,)
        The ``# initial_position_m:`` line, metres; zeros without one.
    initial_yaw : float
        The ``# initial_yaw_deg:`` line in radians; 0 without one.
    comments : tuple of str
        The other comment lines, without the ``#`` and surrounding spaces, in file order.
    """

    times: np.ndarray
    commands: np.ndarray
    name: str
    initial_position: np.ndarray
    initial_yaw: float
    comments: tuple[str, ...]


def _fmt(value: float) -> str:
    """``value`` with :data:`FILE_DECIMALS` decimals, trailing zeros dropped, no ``-0``."""
    text = f"{value:.{FILE_DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def stored_value(value: float) -> float:
    """The value a command file stores for ``value`` (what a reader of the file gets back).

    Parameters
    ----------
    value : float
        In the file's unit (seconds, degrees or newtons).

    Returns
    -------
    float
        ``value`` rounded to :data:`FILE_DECIMALS` decimals.
    """
    return float(_fmt(value))


def write_command_file(
    path,
    times,
    commands,
    *,
    name: str,
    initial_position,
    initial_yaw: float,
    comments: tuple[str, ...] = (),
) -> Path:
    """Write a command file (see the module docstring for the layout).

    Parameters
    ----------
    path : str or os.PathLike
        Written whole or not at all (``.bz2`` and ``.gz`` are compressed).
    times : array_like, shape (N,)
        Seconds.
    commands : array_like, shape (N, 4)
        ``(roll, pitch, yaw, thrust)`` per row in radians and newtons.
    name : str
    initial_position : array_like, shape (3,)
        Metres.
    initial_yaw : float
        Radians.
    comments : tuple of str
        Comment lines written first.

    Returns
    -------
    pathlib.Path
    """
    path = Path(os.fspath(path))
    times = np.asarray(times, dtype=float).reshape(-1)
    commands = np.asarray(commands, dtype=float)
    if commands.shape != (times.size, 4):
        raise ValueError(
            f"Expected commands with shape ({times.size}, 4) as (roll, pitch, yaw, thrust), got "
            f"{commands.shape}"
        )
    deg = np.degrees(commands[:, :3])
    lines = [f"# {c}" for c in comments]
    lines += [
        f"# {_UNITS}",
        f"# name: {name}",
        "# initial_position_m: " + " ".join(_fmt(v) for v in np.asarray(initial_position)),
        f"# initial_yaw_deg: {_fmt(math.degrees(initial_yaw))}",
        ",".join(COMMAND_COLUMNS),
    ]
    lines += [
        ",".join(_fmt(v) for v in (t, *row, f))
        for t, row, f in zip(times, deg, commands[:, 3], strict=True)
    ]
    with open_text(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return path


def read_command_file(path) -> CommandFile:
    """Read a command file written by :func:`write_command_file`.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    CommandFile

    Raises
    ------
    FileFormatError
        Naming the file and line: a missing or wrong header, a row of the wrong length, a
        non-numeric or non-finite field, time stamps that do not increase, a malformed initial
        state, or no rows.
    FileNotFoundError
        When the file does not exist.
    """
    path = os.fspath(path)
    meta: dict[str, tuple[int, str]] = {}
    comments = []
    header_line = None
    rows = []
    with open_text(path) as handle:
        for number, line in numbered_lines(path, handle):
            text = line.strip()
            if not text:
                continue
            if text.startswith("#"):
                key, sep, value = text[1:].partition(":")
                if sep:
                    meta[key.strip().lower()] = (number, value.strip())
                if not (sep and key.strip().lower() in _FORMAT_KEYS):
                    comments.append(text[1:].strip())
                continue
            if header_line is None:
                columns = tuple(c.strip().lower() for c in text.split(","))
                if columns != COMMAND_COLUMNS:
                    raise FileFormatError(
                        path, number, f"expected the header {','.join(COMMAND_COLUMNS)}"
                    )
                header_line = number
                continue
            fields = text.split(",")
            if len(fields) != len(COMMAND_COLUMNS):
                raise FileFormatError(
                    path, number, f"expected {len(COMMAND_COLUMNS)} fields, got {len(fields)}"
                )
            try:
                values = [float(f) for f in fields]
            except ValueError:
                raise FileFormatError(path, number, "non-numeric field") from None
            if not all(math.isfinite(v) for v in values):
                raise FileFormatError(path, number, "non-finite field")
            if rows and values[0] <= rows[-1][0]:
                raise FileFormatError(
                    path,
                    number,
                    f"time stamps must increase: {values[0]:.6f} s after {rows[-1][0]:.6f} s",
                )
            rows.append(values)
    if header_line is None:
        raise FileFormatError(path, None, f"no header {','.join(COMMAND_COLUMNS)}")
    if len(rows) < 2:
        raise FileFormatError(path, None, "expected at least two commands after the header")
    initial_position, initial_yaw = np.zeros(3), 0.0
    if "initial_position_m" in meta:
        number, value = meta["initial_position_m"]
        try:
            initial_position = np.array([float(v) for v in value.split()])
        except ValueError:
            raise FileFormatError(path, number, "non-numeric initial_position_m") from None
        if initial_position.shape != (3,) or not np.all(np.isfinite(initial_position)):
            raise FileFormatError(path, number, "expected initial_position_m: x y z (finite)")
    if "initial_yaw_deg" in meta:
        number, value = meta["initial_yaw_deg"]
        try:
            initial_yaw = math.radians(float(value))
        except ValueError:
            raise FileFormatError(path, number, "non-numeric initial_yaw_deg") from None
        if not math.isfinite(initial_yaw):
            raise FileFormatError(path, number, "non-finite initial_yaw_deg")
    table = np.array(rows)
    return CommandFile(
        times=table[:, 0],
        commands=np.column_stack([np.deg2rad(table[:, 1:4]), table[:, 4]]),
        name=meta["name"][1] if "name" in meta else Path(path).stem,
        initial_position=initial_position,
        initial_yaw=initial_yaw,
        comments=tuple(comments),
    )
