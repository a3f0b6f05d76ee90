"""The commands a quadrotor flies: :class:`CommandSeries` (roll, pitch, yaw and thrust, held from
each time stamp to the next) and its command files (:func:`read_commands`,
:func:`write_commands`; the format itself is :mod:`ladar_core.io.commands`).
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np

from ..frames import check_attitudes
from ..io.commands import COMMAND_COLUMNS, read_command_file, write_command_file
from ..sim.trajectory import TimeSpan

__all__ = ["COMMAND_COLUMNS", "CommandSeries", "read_commands", "write_commands"]

_TIME_TOLERANCE = 1e-9


def _check_position(position, name: str) -> np.ndarray:
    """``position`` as an array of shape (3,), metres; ValueError naming ``name`` unless it is
    three finite numbers."""
    pos = np.asarray(position, dtype=float)
    if pos.shape != (3,):
        raise ValueError(f"Expected {name} with shape (3,) as (x, y, z), got {pos.shape}")
    if not np.all(np.isfinite(pos)):
        raise ValueError(f"Expected a finite {name}, got {pos.tolist()}")
    return pos


@dataclasses.dataclass(frozen=True, eq=False)
class CommandSeries(TimeSpan):
    """A time series of attitude and thrust commands, held from each time stamp to the next.

    Parameters
    ----------
    times : array_like, shape (N,)
        Seconds, strictly increasing, N >= 2. The flight runs from ``times[0]`` to ``times[-1]``.
    attitudes : array_like, shape (N, 3)
        Commanded ``(roll, pitch, yaw)`` in radians; yaw is not wrapped (it may run past pi).
    thrust : array_like, shape (N,)
        Commanded total thrust, N.
    initial_position : array_like, shape (3,)
        Where the vehicle hovers at ``times[0]``, metres (used by :func:`simulate_flight`
        unless it is given one).
    initial_yaw : float
        Its yaw at ``times[0]``, radians.
    name : str

    Raises
    ------
    ValueError
        On wrong shapes, non-finite values or time stamps that do not increase.
    """

    times: np.ndarray
    attitudes: np.ndarray
    thrust: np.ndarray
    initial_position: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))
    initial_yaw: float = 0.0
    name: str = "commands"

    def __post_init__(self):
        times = np.array(self.times, dtype=float).reshape(-1)
        attitudes = check_attitudes(self.attitudes, "attitude commands").reshape(-1, 3).copy()
        thrust = np.array(self.thrust, dtype=float).reshape(-1)
        if not (times.size == attitudes.shape[0] == thrust.size) or times.size < 2:
            raise ValueError(
                f"Expected one attitude and one thrust command per time stamp and at least two, "
                f"got {times.size} times, {attitudes.shape[0]} attitudes and {thrust.size} thrusts"
            )
        if not np.all(np.isfinite(times)):
            raise ValueError("Expected finite command time stamps")
        if not np.all(np.isfinite(thrust)):
            i = int(np.flatnonzero(~np.isfinite(thrust))[0])
            raise ValueError(
                f"Expected finite thrust commands, got {thrust[i]} at t = {times[i]} s"
            )
        steps = np.diff(times)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ValueError(
                f"command time stamps must increase: t[{i}] = {times[i]:.6f} s after "
                f"t[{i - 1}] = {times[i - 1]:.6f} s"
            )
        position = _check_position(self.initial_position, "initial_position").copy()
        if not math.isfinite(self.initial_yaw):
            raise ValueError(f"Expected a finite initial_yaw, got {self.initial_yaw!r}")
        for arr in (times, attitudes, thrust, position):
            arr.setflags(write=False)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "attitudes", attitudes)
        object.__setattr__(self, "thrust", thrust)
        object.__setattr__(self, "initial_position", position)
        object.__setattr__(self, "initial_yaw", float(self.initial_yaw))

    def index_at(self, times) -> np.ndarray:
        """Index of the command in force at ``times`` (the last one issued at or before).

        Parameters
        ----------
        times : array_like, shape (...)
            Seconds; times before the first command get the first.

        Returns
        -------
        numpy.ndarray of int, shape (...)
        """
        t = np.asarray(times, dtype=float)
        idx = np.searchsorted(self.times, t + _TIME_TOLERANCE, side="right") - 1
        return np.clip(idx, 0, len(self) - 1)

    def at(self, times) -> np.ndarray:
        """Commands in force at ``times`` (zero-order hold).

        Returns
        -------
        numpy.ndarray, shape (..., 4)
            ``(roll, pitch, yaw, thrust)`` in radians and newtons.
        """
        return self.as_array()[self.index_at(times)]

    def as_array(self) -> np.ndarray:
        """All commands, shape (N, 4): ``(roll, pitch, yaw, thrust)``, radians and newtons."""
        return np.column_stack([self.attitudes, self.thrust])

    def with_start(self, initial_position, initial_yaw: float | None = None, name=None):
        """The same commands flown from another start (e.g. Profile 3 from Profile 1)."""
        return dataclasses.replace(
            self,
            initial_position=np.asarray(initial_position, dtype=float),
            initial_yaw=self.initial_yaw if initial_yaw is None else initial_yaw,
            name=self.name if name is None else name,
        )


def _as_commands(commands) -> CommandSeries:
    if isinstance(commands, CommandSeries):
        return commands
    arr = np.asarray(commands, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 5:
        raise ValueError(
            "Expected a CommandSeries or an array with shape (N, 5) as (t, roll, pitch, yaw, "
            f"thrust) in seconds, radians and newtons, got {arr.shape}"
        )
    return CommandSeries(arr[:, 0], arr[:, 1:4], arr[:, 4])


def write_commands(path, commands: CommandSeries, *, comments: tuple[str, ...] = ()) -> Path:
    """Write a command file (CSV with ``#`` comment lines).

    Layout: comment lines (free text, then ``# name:``, ``# initial_position_m: x y z`` and
    ``# initial_yaw_deg:``), a header ``t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd`` and one row per
    command: seconds, degrees, degrees, degrees (not wrapped), newtons (total thrust), each
    rounded to four decimals (trailing zeros dropped); see :mod:`ladar_core.io.commands`.

    Parameters
    ----------
    path : str or os.PathLike
    commands : CommandSeries
    comments : tuple of str
        Extra comment lines written first.

    Returns
    -------
    pathlib.Path
    """
    return write_command_file(
        path,
        commands.times,
        commands.as_array(),
        name=commands.name,
        initial_position=commands.initial_position,
        initial_yaw=commands.initial_yaw,
        comments=comments,
    )


def read_commands(path, *, name: str | None = None) -> CommandSeries:
    """Read a command file written by :func:`write_commands`.

    Parameters
    ----------
    path : str or os.PathLike
    name : str, optional
        Name of the series; by default the file's ``# name:`` line, else its stem.

    Returns
    -------
    CommandSeries

    Raises
    ------
    FileFormatError
        Naming the file and line: a missing or wrong header, a row of the wrong length, a
        non-numeric or non-finite field, time stamps that do not increase, a malformed initial
        state, or no rows.
    FileNotFoundError
        When the file does not exist.
    """
    content = read_command_file(os.fspath(path))
    return CommandSeries(
        times=content.times,
        attitudes=content.commands[:, :3],
        thrust=content.commands[:, 3],
        initial_position=content.initial_position,
        initial_yaw=content.initial_yaw,
        name=name or content.name,
    )
