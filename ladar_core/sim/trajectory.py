"""Planar vehicle trajectories: time-stamped 2D poses, interpolation, built-ins.

A :class:`Trajectory2D` holds poses ``(x, y, psi)`` of the vehicle at strictly increasing
times and interpolates between them (linearly in position, along the shortest turn in heading),
which is what the simulator needs to place each beam at its own time. Files: CSV with the
columns ``t, x, y, yaw`` (:func:`ladar_core.io.read_trajectory_csv`) and TUM.

Built-in trajectories
---------------------
``ant-loop``
    A 1 m/s flight around the horseshoe of the ``ant`` scene and back near the start (out along a
    lane 2.5 m from the outer walls, back along one 1.5-2.5 m from the office's walls, turning
    round in the east arm; 56.1 m in 56.1 s once the corners are rounded), heading along the
    direction of travel so that it turns freely (at most about 72 deg/s).
``ant-hover``
    10 s stationary in the west arm of the ``ant`` scene, heading 30 deg.
``hallway-walk``
    Straight down the middle of the ``hallway`` scene at 1 m/s for 60 s, heading along it.
``room100-point``
    1 s stationary at (10, 10) with heading -45 deg, the pose of Fig 3.2 and 3.3.

:func:`concatenate` flies several trajectories one after the other (the thesis's extended run,
Profiles 1, 3, 1 and 3), with a smooth transit wherever one does not start where the last ended.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from ..frames import check_attitudes, check_poses, wrap_angle
from .names import BUILTIN_TRAJECTORY_NAMES

__all__ = [
    "BUILTIN_TRAJECTORIES",
    "TimeSpan",
    "Trajectory2D",
    "Trajectory3D",
    "builtin_trajectory",
    "concatenate",
    "stationary",
    "trajectory_from_waypoints",
]

_TIME_TOLERANCE = 1e-9
_GRAVITY = 9.80665  # m/s^2
_JOIN_DISTANCE = 0.01  # m
_JOIN_ANGLE = math.radians(0.5)


class TimeSpan:
    """Length and time span of anything with strictly increasing ``times`` (seconds)."""

    times: np.ndarray

    def __len__(self) -> int:
        return self.times.size

    @property
    def start(self) -> float:
        """First time stamp, seconds."""
        return float(self.times[0])

    @property
    def end(self) -> float:
        """Last time stamp, seconds."""
        return float(self.times[-1])

    @property
    def duration(self) -> float:
        """Seconds from the first to the last time stamp."""
        return self.end - self.start


@dataclasses.dataclass(frozen=True, eq=False)
class Trajectory2D(TimeSpan):
    """Vehicle poses at strictly increasing times.

    Parameters
    ----------
    times : array_like, shape (N,)
        Seconds, strictly increasing, N >= 1.
    poses : array_like, shape (N, 3)
        ``(x, y, psi)`` in metres and radians, navigation frame.
    name : str

    Raises
    ------
    ValueError
        On wrong shapes, non-finite values, or times that do not increase.
    """

    times: np.ndarray
    poses: np.ndarray
    name: str = "trajectory"

    def __post_init__(self):
        times = np.array(self.times, dtype=float).reshape(-1)
        poses = check_poses(self.poses, "poses").reshape(-1, 3).copy()
        if poses.shape[0] != times.shape[0] or times.size == 0:
            raise ValueError(
                f"Expected one pose per time stamp and at least one, got {times.size} times "
                f"and {poses.shape[0]} poses"
            )
        if not np.all(np.isfinite(times)):
            raise ValueError("Expected finite time stamps")
        steps = np.diff(times)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ValueError(
                f"trajectory {self.name!r}: time stamps must increase: t[{i}] = {times[i]:.6f} s "
                f"after t[{i - 1}] = {times[i - 1]:.6f} s"
            )
        poses[:, 2] = wrap_angle(poses[:, 2])
        for arr in (times, poses):
            arr.setflags(write=False)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "poses", poses)

    @property
    def path_length(self) -> float:
        """Length of the polyline through the positions, metres."""
        return float(np.sum(np.linalg.norm(np.diff(self.poses[:, :2], axis=0), axis=1)))

    def interpolate(self, times) -> np.ndarray:
        """Poses at ``times``.

        Parameters
        ----------
        times : array_like, shape (...)
            Seconds within ``[start, end]``.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            Positions linear in time, headings along the shorter turn between samples.

        Raises
        ------
        ValueError
            If a time lies outside the trajectory.
        """
        t = np.asarray(times, dtype=float)
        if not np.all(np.isfinite(t)):
            raise ValueError(f"Expected finite times to interpolate trajectory {self.name!r}")
        outside = (t < self.start - _TIME_TOLERANCE) | (t > self.end + _TIME_TOLERANCE)
        if np.any(outside):
            away = t[outside]
            raise ValueError(
                f"{away.size} of {t.size} times ({away.min():.6f}-{away.max():.6f} s; all "
                f"{t.min():.6f}-{t.max():.6f} s) lie outside trajectory {self.name!r} "
                f"({self.start:.6f}-{self.end:.6f} s)"
            )
        if len(self) == 1:
            return np.broadcast_to(self.poses[0], (*t.shape, 3)).copy()
        heading = np.unwrap(self.poses[:, 2])
        out = np.empty((*t.shape, 3))
        out[..., 0] = np.interp(t, self.times, self.poses[:, 0])
        out[..., 1] = np.interp(t, self.times, self.poses[:, 1])
        out[..., 2] = wrap_angle(np.interp(t, self.times, heading))
        return out

    def resample(self, times) -> Trajectory2D:
        """A trajectory with the poses interpolated at ``times``."""
        return Trajectory2D(times, self.interpolate(times), name=self.name)


@dataclasses.dataclass(frozen=True, eq=False)
class Trajectory3D(TimeSpan):
    """Vehicle positions and attitudes at strictly increasing times (a flying vehicle).

    Parameters
    ----------
    times : array_like, shape (N,)
        Seconds, strictly increasing, N >= 1.
    positions : array_like, shape (N, 3)
        ``(x, y, z)`` in metres, navigation frame (East, North, Up).
    attitudes : array_like, shape (N, 3)
        ``(roll, pitch, yaw)`` in radians (see :mod:`ladar_core.frames` for the convention).
    name : str

    Raises
    ------
    ValueError
        On wrong shapes, non-finite values, or times that do not increase.
    """

    times: np.ndarray
    positions: np.ndarray
    attitudes: np.ndarray
    name: str = "trajectory"

    def __post_init__(self):
        positions = np.array(self.positions, dtype=float).reshape(-1, 3)
        if not np.all(np.isfinite(positions)):
            raise ValueError("Expected finite positions")
        attitudes = check_attitudes(self.attitudes, "attitudes").reshape(-1, 3).copy()
        if positions.shape != attitudes.shape:
            raise ValueError(
                f"Expected one attitude per position, got {positions.shape} and {attitudes.shape}"
            )
        planar = Trajectory2D(
            self.times, np.column_stack([positions[:, :2], attitudes[:, 2]]), name=self.name
        )
        attitudes[:, 2] = planar.poses[:, 2]
        for arr in (positions, attitudes):
            arr.setflags(write=False)
        object.__setattr__(self, "times", planar.times)
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "attitudes", attitudes)

    def to_2d(self) -> Trajectory2D:
        """The planar projection: ``(x, y, yaw)``."""
        return Trajectory2D(
            self.times, np.column_stack([self.positions[:, :2], self.attitudes[:, 2]]), self.name
        )

    def interpolate(self, times) -> tuple[np.ndarray, np.ndarray]:
        """Positions and attitudes at ``times`` (linear; yaw along the shorter turn).

        Parameters
        ----------
        times : array_like, shape (...)
            Seconds within ``[start, end]``.

        Returns
        -------
        positions : numpy.ndarray, shape (..., 3)
        attitudes : numpy.ndarray, shape (..., 3)

        Raises
        ------
        ValueError
            If a time lies outside the trajectory.
        """
        planar = self.to_2d().interpolate(times)
        t = np.asarray(times, dtype=float)
        positions = np.empty((*t.shape, 3))
        attitudes = np.empty((*t.shape, 3))
        positions[..., :2] = planar[..., :2]
        attitudes[..., 2] = planar[..., 2]
        for out, column, source in (
            (positions, 2, self.positions),
            (attitudes, 0, self.attitudes),
            (attitudes, 1, self.attitudes),
        ):
            out[..., column] = (
                np.interp(t, self.times, source[:, column]) if len(self) > 1 else source[0, column]
            )
        return positions, attitudes


def stationary(pose, duration: float, *, rate: float = 100.0, name: str = "stationary"):
    """A vehicle standing still at ``pose`` for ``duration`` seconds.

    Parameters
    ----------
    pose : array_like, shape (3,)
    duration : float
        Seconds, > 0.
    rate : float
        Samples per second.
    """
    if not duration > 0:
        raise ValueError(f"Expected a positive duration, got {duration!r}")
    times = np.arange(0.0, duration + 0.5 / rate, 1.0 / rate)
    return Trajectory2D(times, np.tile(check_poses(pose), (times.size, 1)), name=name)


def _round_corners(points: np.ndarray, iterations: int) -> np.ndarray:
    """Chaikin corner cutting of an open polyline (end points kept)."""
    for _ in range(iterations):
        a, b = points[:-1], points[1:]
        cut = np.empty((2 * len(a), 2))
        cut[0::2] = 0.75 * a + 0.25 * b
        cut[1::2] = 0.25 * a + 0.75 * b
        points = np.vstack([points[:1], cut, points[-1:]])
    return points


def trajectory_from_waypoints(
    waypoints,
    speed: float,
    *,
    rate: float = 100.0,
    heading: float | None = None,
    corner_rounding: int = 4,
    name: str = "waypoints",
) -> Trajectory2D:
    """A constant-speed path through waypoints with rounded corners.

    Parameters
    ----------
    waypoints : array_like, shape (K, 2)
        Metres, K >= 2.
    speed : float
        Metres per second, > 0.
    rate : float
        Samples per second of the result.
    heading : float, optional
        A fixed heading in radians; by default the vehicle heads along its direction of travel.
    corner_rounding : int
        Chaikin iterations; 0 keeps sharp corners.
    name : str

    Returns
    -------
    Trajectory2D
    """
    pts = np.asarray(waypoints, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2 or not np.all(np.isfinite(pts)):
        raise ValueError(f"Expected finite waypoints with shape (K >= 2, 2), got {pts.shape}")
    if not speed > 0:
        raise ValueError(f"Expected a positive speed, got {speed!r}")
    path = _round_corners(pts, corner_rounding)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.concatenate([[True], seg > 1e-12])
    path = path[keep]
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    if arc[-1] <= 0:
        raise ValueError("Expected waypoints that are not all at one place")
    duration = arc[-1] / speed
    times = np.arange(0.0, duration, 1.0 / rate)
    if duration - times[-1] > 1e-9:
        times = np.append(times, duration)
    s = np.minimum(times * speed, arc[-1])
    xy = np.column_stack([np.interp(s, arc, path[:, 0]), np.interp(s, arc, path[:, 1])])
    if heading is None:
        tangent = np.diff(path, axis=0)
        seg_heading = np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0]))
        mid_arc = 0.5 * (arc[:-1] + arc[1:])
        psi = np.interp(s, mid_arc, seg_heading)
    else:
        psi = np.full(times.size, float(heading))
    return Trajectory2D(times, np.column_stack([xy, psi]), name=name)


def _ant_loop() -> Trajectory2D:
    outbound = [(2.5, 2.5), (2.5, 12.5), (18.5, 12.5), (18.5, 2.5)]
    inbound = [(15.5, 2.5), (15.5, 10.5), (4.5, 10.5), (4.5, 2.5)]
    return trajectory_from_waypoints(outbound + inbound, speed=1.0, name="ant-loop")


BUILTIN_TRAJECTORIES = dict(
    zip(
        BUILTIN_TRAJECTORY_NAMES,
        (
            _ant_loop,
            lambda: stationary((3.5, 6.0, math.radians(30.0)), 10.0, name="ant-hover"),
            lambda: trajectory_from_waypoints(
                [(10.0, 1.25), (70.0, 1.25)], speed=1.0, corner_rounding=0, name="hallway-walk"
            ),
            lambda: stationary((10.0, 10.0, math.radians(-45.0)), 1.0, name="room100-point"),
        ),
        strict=True,
    )
)


def builtin_trajectory(name: str) -> Trajectory2D:
    """Return a built-in trajectory by name.

    Raises
    ------
    KeyError
        Naming the built-ins when ``name`` is not one of them.
    """
    try:
        return BUILTIN_TRAJECTORIES[name.strip().lower()]()
    except KeyError:
        known = ", ".join(BUILTIN_TRAJECTORIES)
        raise KeyError(f"unknown trajectory {name!r}; built-in trajectories: {known}") from None


def _min_jerk(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rest-to-rest minimum-jerk progress ``s(u)`` on [0, 1] and its second derivative."""
    return u**3 * (10 - 15 * u + 6 * u**2), u * (60 - 180 * u + 120 * u**2)


def concatenate(segments, *, transit: float = 20.0, rate: float = 100.0, name: str | None = None):
    """Fly trajectories one after the other.

    Each segment is shifted in time to start where the previous one ends. A segment that starts
    where the previous one ended (within 1 cm and 0.5 deg, as Profile 2 after Profile 1) follows
    it directly. Otherwise a transit of ``transit`` seconds is flown in between: position and
    yaw move from the one pose to the other along a rest-to-rest minimum-jerk profile (yaw along
    the shorter turn), sampled at ``rate``; for 3D segments, roll and pitch during the transit
    are those that produce its acceleration (small angles: pitch = forward acceleration / g,
    roll = -leftward acceleration / g; under 0.1 deg for the 4 m transits between Profiles 1 and
    3). With the default 20 s, Profiles 1, 3, 1 and 3 (44 s each, Profile 3 starting 4 m east
    and half a turn from where Profile 1 ends) last 236 s, the thesis's 3 min 56 s.

    Parameters
    ----------
    segments : sequence of Trajectory2D or sequence of Trajectory3D
        At least one; all of one kind.
    transit : float
        Seconds of each transit; 0 forbids transits (segments must join).
    rate : float
        Samples per second of the transits, Hz.
    name : str, optional
        Default: the segments' names joined by ``+``.

    Returns
    -------
    Trajectory2D or Trajectory3D
        Starting at the first segment's start time.

    Raises
    ------
    ValueError
        On no segments, mixed kinds, a bad ``transit`` or ``rate``, or segments that do not
        join when ``transit`` is 0.
    """
    segments = list(segments)
    if not segments:
        raise ValueError("Expected at least one trajectory to concatenate, got none")
    three_d = isinstance(segments[0], Trajectory3D)
    kind = Trajectory3D if three_d else Trajectory2D
    if not all(isinstance(seg, kind) for seg in segments):
        raise ValueError(
            "Expected trajectories of one kind to concatenate (all Trajectory2D or all "
            f"Trajectory3D), got {', '.join(type(seg).__name__ for seg in segments)}"
        )
    if not (math.isfinite(transit) and transit >= 0):
        raise ValueError(f"Expected a transit duration >= 0 s, got {transit!r}")
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"Expected a positive transit sample rate in Hz, got {rate!r}")
    name = "+".join(seg.name for seg in segments) if name is None else name

    def parts(seg):  # positions (N, 3), attitudes (N, 3): a 2D pose is ((x, y, 0), (0, 0, psi))
        if three_d:
            return np.array(seg.positions), np.array(seg.attitudes)
        zeros = np.zeros(len(seg))
        return (
            np.column_stack([seg.poses[:, :2], zeros]),
            np.column_stack([zeros, zeros, seg.poses[:, 2]]),
        )

    first_pos, first_att = parts(segments[0])
    times, positions, attitudes = [segments[0].times], [first_pos], [first_att]
    for previous, seg in itertools.pairwise(segments):
        end_time = float(times[-1][-1])
        pos_a, att_a = positions[-1][-1], attitudes[-1][-1]
        pos_b, att_b = parts(seg)
        turn = float(wrap_angle(att_b[0, 2] - att_a[2]))
        move = pos_b[0] - pos_a
        if np.linalg.norm(move) <= _JOIN_DISTANCE and abs(turn) <= _JOIN_ANGLE:
            times.append(seg.times[1:] - seg.start + end_time)
            positions.append(pos_b[1:])
            attitudes.append(att_b[1:])
            continue
        if transit == 0:
            raise ValueError(
                f"trajectory {seg.name!r} starts {np.linalg.norm(move):.3f} m and "
                f"{math.degrees(abs(turn)):.1f} deg from where {previous.name!r} ends; "
                "allow a transit > 0 s to join them"
            )
        n = max(round(transit * rate), 2)
        u = np.arange(1, n) / n
        progress, accel = _min_jerk(u)
        yaw = att_a[2] + progress * turn
        acceleration = move[None, :] * accel[:, None] / transit**2
        forward = acceleration[:, 0] * np.cos(yaw) + acceleration[:, 1] * np.sin(yaw)
        left = -acceleration[:, 0] * np.sin(yaw) + acceleration[:, 1] * np.cos(yaw)
        times.append(end_time + u * transit)
        positions.append(pos_a + progress[:, None] * move[None, :])
        attitudes.append(
            np.column_stack([-np.arctan(left / _GRAVITY), np.arctan(forward / _GRAVITY), yaw])
            if three_d
            else np.column_stack([np.zeros_like(yaw), np.zeros_like(yaw), yaw])
        )
        times.append(seg.times - seg.start + end_time + transit)
        positions.append(pos_b)
        attitudes.append(att_b)
    t = np.concatenate(times)
    pos, att = np.concatenate(positions), np.concatenate(attitudes)
    if three_d:
        return Trajectory3D(t, pos, att, name=name)
    return Trajectory2D(t, np.column_stack([pos[:, :2], att[:, 2]]), name=name)
