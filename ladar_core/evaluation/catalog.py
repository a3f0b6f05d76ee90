"""Scenes, trajectories and sensors by name: the one resolver behind the ``ladar`` command and
:class:`~ladar_core.evaluation.experiments.Trial`.

A scene is a built-in (:data:`ladar_core.sim.scene.BUILTIN_SCENES`: ``room100``, ``ant``,
``hallway``) or a scene JSON file. A trajectory is a built-in 2D trajectory
(:data:`ladar_core.sim.trajectory.BUILTIN_TRAJECTORIES`), a quadrotor profile
(:data:`ladar_core.vehicle.PROFILE_NAMES`), several of one kind joined by ``+`` (flown one after
the other, with :data:`TRANSIT` s transits where they do not join:
:func:`ladar_core.sim.trajectory.concatenate`), or a ``t,x,y,yaw`` CSV file. Names are read
without regard to case or surrounding spaces. A sensor is a built-in model
(:data:`ladar_core.sim.sensors.SENSORS`) or a sensor JSON file. Every lookup that fails raises
``ValueError`` naming what is known.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from ..io.scene_json import read_scene
from ..io.sensor_json import read_sensor
from ..io.trajectory_csv import read_trajectory_csv
from ..sim.scene import BUILTIN_SCENES, Scene2D, builtin_scene
from ..sim.scene3d import Scene3D
from ..sim.sensors import SENSORS, SensorModel, get_sensor
from ..sim.trajectory import BUILTIN_TRAJECTORIES, Trajectory2D, Trajectory3D, builtin_trajectory
from ..sim.trajectory import concatenate as concatenate_trajectories
from ..vehicle import PROFILE_NAMES, builtin_profile

__all__ = [
    "FLIGHT_ALTITUDE",
    "TRANSIT",
    "named_trajectory",
    "resolve_scene",
    "resolve_sensor",
    "resolve_trajectory",
    "scene_name",
    "trajectory_name",
]

FLIGHT_ALTITUDE = 1.5
"""Height (m) at which a planar trajectory is flown in 3D (level, mid-room)."""

TRANSIT = 20.0
"""Seconds of the transit between two joined trajectories that do not meet."""

MODES = ("2d", "3d")


def scene_name(spec: str) -> str:
    """The built-in scene ``spec`` names, normalised (lower case, no surrounding spaces).

    Raises
    ------
    ValueError
        ``unknown scene ...; built-in scenes: ...`` when it names none.
    """
    key = spec.strip().lower()
    if key not in BUILTIN_SCENES:
        raise ValueError(f"unknown scene {spec!r}; built-in scenes: {', '.join(BUILTIN_SCENES)}")
    return key


def resolve_scene(spec: str, *, files: bool = True) -> Scene2D | Scene3D:
    """A built-in scene by name, else (with ``files``) the scene of a JSON file.

    Returns
    -------
    Scene2D or Scene3D
        A built-in is a Scene2D; a file may hold either.

    Raises
    ------
    ValueError
        ``scene ... is neither a built-in (...) nor a file``; without ``files``, as
        :func:`scene_name`.
    FileFormatError
        From :func:`ladar_core.io.read_scene`, for a malformed file.
    """
    key = spec.strip().lower()
    if key in BUILTIN_SCENES:
        return builtin_scene(key)
    if not files:
        scene_name(spec)  # raises, naming the built-ins
    path = Path(spec)
    if not path.is_file():
        raise ValueError(
            f"scene {spec!r} is neither a built-in ({', '.join(BUILTIN_SCENES)}) nor a file"
        )
    return read_scene(path)


def resolve_sensor(spec: str, *, files: bool = True) -> SensorModel:
    """A built-in sensor model by name (``_`` and ``-`` alike), else (with ``files``) the model
    of a sensor JSON file (:mod:`ladar_core.io.sensor_json`).

    Raises
    ------
    ValueError
        ``sensor ... is neither a built-in (...) nor a file``; without ``files``, ``unknown
        sensor ...; known sensors: ...``.
    FileFormatError
        From :func:`ladar_core.io.sensor_json.read_sensor`, for a malformed file.
    """
    if spec.strip().lower().replace("_", "-") in SENSORS:
        return get_sensor(spec)
    if not files:
        try:
            get_sensor(spec)
        except KeyError as exc:
            raise ValueError(exc.args[0]) from None
    path = Path(spec)
    if not path.is_file():
        raise ValueError(
            f"sensor {spec!r} is neither a built-in ({', '.join(sorted(SENSORS))}) nor a file"
        )
    return read_sensor(path)


def _parts(spec: str) -> list[str]:
    return [part.strip().lower() for part in spec.split("+")]


def _is_name(part: str) -> bool:
    return part in PROFILE_NAMES or part in BUILTIN_TRAJECTORIES


def trajectory_name(spec: str, mode: str = "2d") -> str:
    """The built-in trajectory, profile or ``+``-joined list of one kind that ``spec`` names,
    normalised (``"Profile1 + profile3"`` is ``"profile1+profile3"``).

    Parameters
    ----------
    spec : str
    mode : {"2d", "3d"}
        ``"3d"`` needs the profiles (a flight with an attitude).

    Raises
    ------
    ValueError
        On a part that names nothing (naming the built-ins), profiles joined with 2D
        trajectories, or a 2D trajectory in 3D.
    """
    parts = _parts(spec)
    for part in parts:
        if not _is_name(part):
            known = ", ".join([*PROFILE_NAMES, *BUILTIN_TRAJECTORIES])
            raise ValueError(
                f"unknown trajectory {part!r} in {spec!r}; built-in trajectories: "
                f"{known} (join several with '+')"
            )
    kinds = {part in PROFILE_NAMES for part in parts}
    if len(kinds) > 1:
        raise ValueError(f"cannot join quadrotor profiles and 2D trajectories in {spec!r}")
    if mode == "3d" and kinds != {True}:
        raise ValueError(f"mode='3d' needs a flight with an attitude (the profiles), got {spec!r}")
    return "+".join(parts)


@functools.lru_cache(maxsize=16)
def _named(name: str) -> Trajectory2D | Trajectory3D:
    parts = _parts(name)
    if parts[0] in PROFILE_NAMES:
        segments = [builtin_profile(p).trajectory for p in parts]
    else:
        segments = [builtin_trajectory(p) for p in parts]
    if len(segments) == 1:
        return segments[0]
    return concatenate_trajectories(segments, transit=TRANSIT, name=name)


def named_trajectory(spec: str) -> Trajectory2D | Trajectory3D:
    """The trajectory ``spec`` names (see :func:`trajectory_name`), as it is: a Trajectory3D
    for the profiles (their flight), a Trajectory2D for the 2D built-ins. Kept in memory.

    Raises
    ------
    ValueError
        As :func:`trajectory_name`.
    """
    return _named(trajectory_name(spec))


def resolve_trajectory(spec: str, mode: str = "2d") -> Trajectory2D | Trajectory3D:
    """A trajectory by name (:func:`trajectory_name`) or from a ``t,x,y,yaw`` CSV file, in the
    form ``mode`` simulates.

    Parameters
    ----------
    spec : str
    mode : {"2d", "3d"}
        ``"2d"``: a Trajectory2D (a profile's ``x, y, yaw``). ``"3d"``: a Trajectory3D (the
        profiles as flown; a planar trajectory flown level at :data:`FLIGHT_ALTITUDE`).

    Raises
    ------
    ValueError
        ``trajectory ... is neither a built-in (...) nor a file`` when ``spec`` names nothing
        and is no file; profiles joined with 2D trajectories; an unknown ``mode``.
    FileFormatError
        From :func:`ladar_core.io.read_trajectory_csv`, for a malformed file.
    """
    if mode not in MODES:
        raise ValueError(f"Expected mode '2d' or '3d', got {mode!r}")
    if all(_is_name(part) for part in _parts(spec)):
        trajectory = named_trajectory(spec)
    else:
        path = Path(spec)
        if not path.is_file():
            names = ", ".join([*BUILTIN_TRAJECTORIES, *PROFILE_NAMES])
            raise ValueError(f"trajectory {spec!r} is neither a built-in ({names}) nor a file")
        trajectory = read_trajectory_csv(path)
    if isinstance(trajectory, Trajectory3D):
        return trajectory if mode == "3d" else trajectory.to_2d()
    if mode == "2d":
        return trajectory
    level = np.zeros((len(trajectory), 3))
    level[:, 2] = trajectory.poses[:, 2]
    heights = np.full(len(trajectory), FLIGHT_ALTITUDE)
    return Trajectory3D(
        trajectory.times,
        np.column_stack([trajectory.poses[:, :2], heights]),
        level,
        name=trajectory.name,
    )
