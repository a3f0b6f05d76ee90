"""The thesis's flight Profiles 1-4, built in: :func:`builtin_profile` replays their command files
(package data) through the model, and keeps the replay.

The command files are ``ladar_core/vehicle/profiles/profile1.csv`` ... ``profile4.csv`` (see the
README there for what they hold and how :mod:`ladar_core.vehicle.design` made them). They are
package data, read through :mod:`importlib.resources` (:func:`profile_file`), so an installed
package finds them as a source tree does. Regenerate them with ``python -m ladar_core.vehicle
--write-profiles ladar_core/vehicle/profiles``.

The replay of the four profiles costs a process about 5 s of RK4 steps. It is kept in memory for
the process, and on disk when the environment variable ``LADAR_CACHE_DIR`` names a directory
(:data:`CACHE_ENV`; the Makefile sets it to ``build/cache`` for the chapters and the tests): the
recorded states go to ``$LADAR_CACHE_DIR/quadrotor/builtin-profiles-<key>.npz``, where the key
is a SHA-256 of the four command files, the default
:class:`~ladar_core.vehicle.params.QuadrotorParams` and
:class:`~ladar_core.vehicle.control.AttitudeController`, the sources of every module of
:mod:`ladar_core.vehicle`, of :mod:`ladar_core.frames`, :mod:`ladar_core.sim.trajectory` and
:mod:`ladar_core.io.commands`, and the numpy version, so that a change to any of them replays the
profiles again. A cache file that cannot be read, or holds anything but the states of that
replay, is replayed and overwritten; the flights built from a cache file equal the replayed ones
exactly. Without the variable nothing is written anywhere.
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
import warnings
import zipfile
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

import numpy as np

from ..sim.scene import builtin_scene
from .clearance import check_clearance
from .commands import CommandSeries, read_commands
from .control import AttitudeController
from .dynamics import (
    STATE_FIELDS,
    Flight,
    _flight_from_states,
    _output_times,
    _simulate_states,
    _step_plan,
)
from .names import PROFILE_NAMES
from .params import QuadrotorParams

__all__ = ["CACHE_ENV", "PROFILE_NAMES", "builtin_profile", "profile_commands", "profile_file"]

CACHE_ENV = "LADAR_CACHE_DIR"  # the environment variable naming the on-disk cache directory

_PROFILES = resources.files("ladar_core.vehicle") / "profiles"
"""The directory of the command files, a package resource (a :class:`pathlib.Path` when the
package is installed as files)."""

_REGENERATE = "python -m ladar_core.vehicle --write-profiles ladar_core/vehicle/profiles"

_PROFILE_MIN_CLEARANCE = 0.5


def _profile_key(name: str) -> str:
    """``name`` as a key of :data:`PROFILE_NAMES` (case and spaces ignored); KeyError else."""
    key = name.strip().lower()
    if key not in PROFILE_NAMES:
        raise KeyError(f"unknown profile {name!r}; built-in profiles: {', '.join(PROFILE_NAMES)}")
    return key


def profile_file(name: str) -> Traversable:
    """The command file of a built-in profile, a resource of the package.

    Parameters
    ----------
    name : str
        ``profile1`` .. ``profile4``.

    Returns
    -------
    importlib.resources.abc.Traversable
        ``ladar_core/vehicle/profiles/<name>.csv``: ``read_text()`` and ``read_bytes()`` give
        its content, :func:`importlib.resources.as_file` a path to it.

    Raises
    ------
    KeyError
        Naming the profiles when ``name`` is not one of them.
    """
    return _PROFILES / f"{_profile_key(name)}.csv"


def profile_commands(name: str) -> CommandSeries:
    """The commands of a built-in profile, read from its command file (not flown).

    Parameters
    ----------
    name : str
        ``profile1`` .. ``profile4``.

    Returns
    -------
    CommandSeries
        Named ``name`` (lower case).

    Raises
    ------
    KeyError
        Naming the profiles when ``name`` is not one of them.
    FileNotFoundError
        When the command file is missing (a package built without its package data).
    """
    key = _profile_key(name)
    (file,) = _profile_files([key])
    with resources.as_file(file) as path:
        return read_commands(path, name=key)


def _profile_files(names=PROFILE_NAMES) -> list[Traversable]:
    """The command files of ``names``; FileNotFoundError naming a missing one."""
    files = [profile_file(name) for name in names]
    for name, file in zip(names, files, strict=True):
        if not file.is_file():
            raise FileNotFoundError(
                f"command file of {name!r} not found at {file}; regenerate it with {_REGENERATE}"
            )
    return files


def _cache_key_sources() -> list[Traversable]:
    """The sources the replay depends on: every module of the vehicle package, the frames, the
    trajectories and the command-file format (in a fixed order)."""
    package = resources.files("ladar_core")
    vehicle = sorted(
        (p for p in (package / "vehicle").iterdir() if p.name.endswith(".py") and p.is_file()),
        key=lambda p: p.name,
    )
    others = [package / "frames.py", package / "sim" / "trajectory.py"]
    return [*vehicle, *others, package / "io" / "commands.py"]


def _profiles_cache_file(directory, files: list[Traversable]) -> Path:
    """Where the replayed states of the profiles are kept under ``directory``."""
    digest = hashlib.sha256()
    for file in files:
        digest.update(file.name.encode() + b"\0" + file.read_bytes() + b"\0")
    digest.update(f"{QuadrotorParams()!r}\0{AttitudeController()!r}\0{np.__version__}".encode())
    for source in _cache_key_sources():
        digest.update(source.name.encode() + b"\0" + source.read_bytes() + b"\0")
    return Path(directory) / "quadrotor" / f"builtin-profiles-{digest.hexdigest()}.npz"


def _load_states(path: Path, n_flights: int, times: np.ndarray) -> np.ndarray | None:
    """The states stored at ``path``, shape (N, n_flights, 16), if they are those of a replay
    recorded at ``times``; None for a missing, unreadable or different file."""
    try:
        with np.load(path, allow_pickle=False) as stored:
            stored_times, states = stored["times"], stored["states"]
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile):
        return None
    expected = (times.size, n_flights, len(STATE_FIELDS))
    if (
        stored_times.shape != times.shape
        or not np.array_equal(stored_times, times)
        or states.shape != expected
        or states.dtype != np.float64
        or not np.all(np.isfinite(states))
    ):
        return None
    return states


def _store_states(path: Path, times: np.ndarray, states: np.ndarray) -> None:
    """Write the replay to ``path`` atomically (a concurrent reader sees the old file or the new
    one); a directory that cannot be written only costs the next process a replay."""
    temporary = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        with os.fdopen(handle, "wb") as file:
            np.savez(file, times=times, states=states)
        os.chmod(temporary, 0o644)  # mkstemp makes it private
        os.replace(temporary, path)
    except OSError as exc:
        warnings.warn(f"could not cache the replayed profiles at {path}: {exc}", stacklevel=3)
        if temporary is not None and os.path.exists(temporary):
            os.unlink(temporary)


def _replay_profiles() -> tuple[list[CommandSeries], np.ndarray, np.ndarray]:
    """Read the command files and replay them (from the on-disk cache when there is one)."""
    files = _profile_files()
    series = [profile_commands(name) for name in PROFILE_NAMES]
    directory = os.environ.get(CACHE_ENV)
    path = _profiles_cache_file(directory, files) if directory else None
    n_steps, dt, record_every = _step_plan(series[0].duration, 100.0, 500.0)
    times = _output_times(series[0].start, n_steps, dt, record_every)
    states = None if path is None else _load_states(path, len(series), times)
    if states is None:
        series, times, states = _simulate_states(
            series,
            params=QuadrotorParams(),
            controller=AttitudeController(),
            output_rate=100.0,
            internal_rate=500.0,
        )
        if path is not None:
            _store_states(path, times, states)
    return series, times, states


@functools.lru_cache(maxsize=1)
def _builtin_profiles() -> dict[str, Flight]:
    series, times, states = _replay_profiles()  # one batch: the four share their time stamps
    flights = [_flight_from_states(times, states[:, b], c, c.name) for b, c in enumerate(series)]
    scene = builtin_scene("ant")
    for flight in flights:
        check_clearance(flight.trajectory, scene, min_clearance=_PROFILE_MIN_CLEARANCE)
    return {flight.name: flight for flight in flights}


def builtin_profile(name: str) -> Flight:
    """Profile 1, 2, 3 or 4 of the thesis, replayed from its command file (:func:`profile_file`).

    The flight is simulated with the default :class:`QuadrotorParams` and
    :class:`AttitudeController` at 100 Hz (RK4 at 500 Hz), checked to keep at least 0.5 m from
    every wall of the ``ant`` scene and from its floor and 3 m ceiling, and cached. The four
    profiles are replayed together on the first call (about 5 s), or read back from the
    directory named by the environment variable ``LADAR_CACHE_DIR`` (see the module docstring).

    Parameters
    ----------
    name : str
        ``profile1`` .. ``profile4`` (case and surrounding spaces do not matter).

    Returns
    -------
    Flight

    Raises
    ------
    KeyError
        Naming the profiles when ``name`` is not one of them.
    FileNotFoundError
        When the command file is missing (a package built without its package data).
    """
    return _builtin_profiles()[_profile_key(name)]
