"""Simulated laser scans: a sensor moving along a trajectory through a 2D or a 3D scene.

Each beam is cast from the pose the vehicle has at that beam's own time (in-scan motion), from
the scanner's mounting point (lever arm) and with the scanner's yaw offset. Then, in the order a
real scanner degrades a return (thesis section 3.2): Gaussian range noise is added, the range is
rounded to the sensor's range resolution, beams that hit nothing within the maximum range or
fall below the minimum range report "no return" (``inf``), and random dropouts, if asked for,
also report "no return".

:func:`simulate_run_3d` does the same for a flying vehicle in a
:class:`~ladar_core.sim.scene3d.Scene3D`: each beam leaves the scanner in the body x-y plane tilted
by
the vehicle's roll and pitch at that beam's time (eqs 3.4 and 3.5), so that the same wall looks
farther (eq 3.7) and steep beams reach the floor or the ceiling.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

from ..frames import check_poses, nav_from_body_dcm
from ..scan import Scan, ScanSequence
from .raycast import cast_rays
from .raycast3d import _directions_from_dcm, cast_rays_3d
from .scene import Scene2D
from .scene3d import Scene3D
from .sensors import SensorModel
from .trajectory import Trajectory2D, Trajectory3D

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "MAX_SIMULATED_RANGES",
    "SimulatedRun",
    "SimulatedRun3D",
    "apply_range_errors",
    "scan_times",
    "simulate_run",
    "simulate_run_3d",
    "simulate_scan",
]

MAX_SIMULATED_RANGES = 50_000_000
"""The most ranges (scans x beams) :func:`simulate_run` and :func:`simulate_run_3d` simulate
in one run: the arrays of a run take about 100 bytes per range in 2D and 330 in 3D, so at this
limit about 5 and 17 GB. The longest runs of the book (a few minutes of a scanner) are tens of
times smaller; a longer run is refused before anything is allocated."""

_BYTES_PER_RANGE_2D = 100
_BYTES_PER_RANGE_3D = 330


@dataclasses.dataclass(frozen=True)
class SimulatedRun:
    """The output of :func:`simulate_run`.

    Attributes
    ----------
    scans : ScanSequence
        The simulated scans.
    truth : Trajectory2D
        The vehicle's true pose at each scan's time stamp (the time of its first beam).
    """

    scans: ScanSequence
    truth: Trajectory2D


@dataclasses.dataclass(frozen=True)
class SimulatedRun3D:
    """The output of :func:`simulate_run_3d`.

    Attributes
    ----------
    scans : ScanSequence
        The simulated scans (ranges along the tilted beams, angles in the sensor frame).
    truth : Trajectory3D
        The vehicle's true position and attitude at each scan's time stamp (its first beam).
    """

    scans: ScanSequence
    truth: Trajectory3D


def _check_rng(rng, noise_sigma: float, dropout: float):
    if (noise_sigma > 0 or dropout > 0) and not isinstance(rng, np.random.Generator):
        raise ValueError(
            "range noise and dropouts need a seeded generator: pass "
            "rng=numpy.random.default_rng(seed)"
        )


def apply_range_errors(
    true_ranges,
    sensor: SensorModel,
    *,
    noise_sigma: float,
    dropout: float = 0.0,
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """Turn true ranges into what the sensor reports.

    Parameters
    ----------
    true_ranges : array_like, shape (...)
        Metres; ``inf`` for no hit.
    sensor : SensorModel
        Supplies the range resolution and the range limits.
    noise_sigma : float
        Standard deviation of the additive Gaussian range noise, metres.
    dropout : float
        Probability in [0, 1) that a beam reports no return.
    rng : numpy.random.Generator
        Required when ``noise_sigma > 0`` or ``dropout > 0``.

    Returns
    -------
    numpy.ndarray, same shape
        Reported ranges in metres; ``inf`` for "no return".
    """
    if not (math.isfinite(noise_sigma) and noise_sigma >= 0):
        raise ValueError(f"Expected noise_sigma >= 0 in metres, got {noise_sigma!r}")
    if not 0.0 <= dropout < 1.0:
        raise ValueError(f"Expected a dropout probability in [0, 1), got {dropout!r}")
    _check_rng(rng, noise_sigma, dropout)
    r = np.array(true_ranges, dtype=float)
    hit = np.isfinite(r)
    if noise_sigma > 0:
        r[hit] += rng.normal(0.0, noise_sigma, size=int(np.count_nonzero(hit)))
    if sensor.range_resolution > 0:
        r[hit] = np.round(r[hit] / sensor.range_resolution) * sensor.range_resolution
    r[~hit | (r >= sensor.max_range) | (r < sensor.min_range) | (r <= 0)] = math.inf
    if dropout > 0:
        r[rng.random(r.shape) < dropout] = math.inf
    return r


def scan_times(trajectory: Trajectory2D, sensor: SensorModel, rate: float | None = None):
    """First-beam times of the scans that fit wholly within ``trajectory``.

    Parameters
    ----------
    trajectory : Trajectory2D
    sensor : SensorModel
        The mirror turns at ``sensor.scan_rate``; a scan lasts one period.
    rate : float, optional
        Scans kept per second (Hz); by default every revolution. A rate that does not divide the
        scan rate keeps the revolution nearest each multiple of ``1 / rate``.

    Returns
    -------
    numpy.ndarray, shape (N,)
        Seconds.
    """
    rate, period, n_revolutions = _revolutions(trajectory, sensor, rate)
    kept = np.unique(np.round(np.arange(0.0, n_revolutions * period, 1.0 / rate) / period))
    revolution = kept[kept < n_revolutions]
    return trajectory.start + revolution * period


def _revolutions(trajectory, sensor: SensorModel, rate) -> tuple[float, float, int]:
    """The output rate (Hz), the scan period (s) and how many whole revolutions of the mirror
    fit in the trajectory, checked as :func:`scan_times` documents."""
    rate = sensor.scan_rate if rate is None else float(rate)
    if not (math.isfinite(rate) and 0 < rate <= sensor.scan_rate + 1e-9):
        raise ValueError(
            f"Expected an output rate in (0, {sensor.scan_rate:g}] Hz for {sensor.name}, "
            f"got {rate!r}"
        )
    period = sensor.scan_period
    last_start = trajectory.end - sensor.beam_time_offsets()[-1]
    n_revolutions = math.floor((last_start - trajectory.start) / period + 1e-9) + 1
    if last_start < trajectory.start - 1e-9:
        raise ValueError(
            f"trajectory {trajectory.name!r} ({trajectory.duration:.3f} s) is shorter than one "
            f"scan of {sensor.name} ({period:.3f} s)"
        )
    return rate, period, n_revolutions


def _check_size(trajectory, sensor: SensorModel, rate, bytes_per_range: int) -> None:
    """Refuse, before allocating, a run of more than :data:`MAX_SIMULATED_RANGES` ranges."""
    rate, period, n_revolutions = _revolutions(trajectory, sensor, rate)
    # scan_times keeps one revolution per 1 / rate seconds, at most every one: this many, or
    # one fewer.
    n_scans = min(n_revolutions, math.ceil(n_revolutions * period * rate))
    ranges = n_scans * sensor.n_beams
    if ranges > MAX_SIMULATED_RANGES:
        count = f"{n_scans:,}" if n_scans < 10**12 else f"{n_scans:.3g}"
        raise ValueError(
            f"trajectory {trajectory.name!r} ({trajectory.duration:.6g} s) would simulate "
            f"{count} scans of {sensor.n_beams} beams at {rate:g} Hz ({ranges:.3g} ranges, "
            f"about {ranges * bytes_per_range / 1e9:.3g} GB), more than the "
            f"{MAX_SIMULATED_RANGES:.3g} of MAX_SIMULATED_RANGES; lower the rate or shorten "
            "the trajectory"
        )


def _beam_rays(vehicle_poses: np.ndarray, mount: np.ndarray, angles: np.ndarray):
    """Origins (..., 2) and navigation-frame directions (...) of beams cast from vehicle poses
    (..., 3) by a scanner mounted at ``mount`` (3,) with beam angles ``angles`` (broadcast)."""
    origins = vehicle_poses[..., :2].copy()
    if mount[0] or mount[1]:
        c, s = np.cos(vehicle_poses[..., 2]), np.sin(vehicle_poses[..., 2])
        origins[..., 0] += c * mount[0] - s * mount[1]
        origins[..., 1] += s * mount[0] + c * mount[1]
    return origins, vehicle_poses[..., 2] + mount[2] + angles


def _noise(sensor: SensorModel, noise_sigma, dropout: float, rng) -> float:
    """The range noise to apply (the data sheet's by default), checked against the generator."""
    noise_sigma = sensor.range_sigma if noise_sigma is None else float(noise_sigma)
    _check_rng(rng, noise_sigma, dropout)
    return noise_sigma


def _mount(sensor_pose) -> np.ndarray:
    mount = check_poses(sensor_pose, "sensor_pose")
    if mount.shape != (3,):
        raise ValueError(f"Expected sensor_pose with shape (3,), got {mount.shape}")
    return mount


def _beam_times(trajectory, sensor: SensorModel, rate, in_scan_motion: bool, bytes_per_range):
    """First-beam times (N,) of the scans and the time of every beam (N, n), once the run is
    known to be small enough (:data:`MAX_SIMULATED_RANGES`)."""
    _check_size(trajectory, sensor, rate, bytes_per_range)
    starts = scan_times(trajectory, sensor, rate)
    offsets = sensor.beam_time_offsets() if in_scan_motion else np.zeros(sensor.n_beams)
    return starts, starts[:, None] + offsets[None, :]


def _measured_scans(
    true_ranges,
    starts,
    sensor: SensorModel,
    mount,
    noise_sigma: float,
    dropout: float,
    rng,
    in_scan_motion: bool,
) -> ScanSequence:
    """The scans the sensor reports for true ranges (N, n) cast at ``starts``."""
    ranges = apply_range_errors(
        true_ranges, sensor, noise_sigma=noise_sigma, dropout=dropout, rng=rng
    )
    return ScanSequence.from_ranges(
        ranges,
        starts,
        sensor.beam_angles(),
        max_range=sensor.max_range,
        min_range=sensor.min_range,
        scan_period=sensor.scan_period if in_scan_motion else 0.0,
        sensor_pose=mount,
    )


def simulate_run(
    scene: Scene2D,
    trajectory: Trajectory2D,
    sensor: SensorModel,
    *,
    rate: float | None = None,
    noise_sigma: float | None = None,
    dropout: float = 0.0,
    rng: np.random.Generator | None = None,
    sensor_pose: ArrayLike = (0.0, 0.0, 0.0),
    in_scan_motion: bool = True,
) -> SimulatedRun:
    """Simulate the scans a vehicle takes along a trajectory.

    Parameters
    ----------
    scene : Scene2D
    trajectory : Trajectory2D
        Vehicle poses over time.
    sensor : SensorModel
    rate : float, optional
        Scans kept per second (see :func:`scan_times`); default: every revolution.
    noise_sigma : float, optional
        Range noise 1-sigma in metres; default ``sensor.range_sigma``.
    dropout : float
        Probability that a beam reports no return.
    rng : numpy.random.Generator
        Source of every random draw; required when there is noise or dropout.
    sensor_pose : array_like, shape (3,)
        Scanner pose in the vehicle frame ``(x, y, psi)``: lever arm in metres, yaw offset in
        radians.
    in_scan_motion : bool
        Cast each beam from the pose at its own time (default). ``False`` freezes the vehicle at
        the first beam's pose for the whole scan.

    Returns
    -------
    SimulatedRun

    Raises
    ------
    ValueError
        On a trajectory shorter than one scan, a bad rate or bad noise settings, or a run of
        more than :data:`MAX_SIMULATED_RANGES` ranges (scans x beams), refused before anything
        is allocated.
    """
    noise_sigma = _noise(sensor, noise_sigma, dropout, rng)
    mount = _mount(sensor_pose)
    starts, times = _beam_times(trajectory, sensor, rate, in_scan_motion, _BYTES_PER_RANGE_2D)
    angles = sensor.beam_angles()
    beam_poses = trajectory.interpolate(times)
    origins, directions = _beam_rays(beam_poses, mount, angles[None, :])
    true_ranges = cast_rays(
        scene, origins.reshape(-1, 2), directions.reshape(-1), sensor.max_range
    ).reshape(starts.size, angles.size)
    scans = _measured_scans(
        true_ranges, starts, sensor, mount, noise_sigma, dropout, rng, in_scan_motion
    )
    truth = Trajectory2D(starts, beam_poses[:, 0, :], name=trajectory.name)
    return SimulatedRun(scans=scans, truth=truth)


def simulate_scan(
    scene: Scene2D,
    sensor: SensorModel,
    pose,
    *,
    time: float = 0.0,
    noise_sigma: float | None = None,
    dropout: float = 0.0,
    rng: np.random.Generator | None = None,
    sensor_pose=(0.0, 0.0, 0.0),
) -> Scan:
    """One scan from a vehicle standing still at ``pose``.

    Parameters
    ----------
    scene : Scene2D
    sensor : SensorModel
    pose : array_like, shape (3,)
        Vehicle pose ``(x, y, psi)``.
    time : float
        Time stamp of the first beam, seconds.
    noise_sigma, dropout, rng, sensor_pose
        As in :func:`simulate_run`.

    Returns
    -------
    Scan
    """
    noise_sigma = _noise(sensor, noise_sigma, dropout, rng)
    vehicle = check_poses(pose)
    if vehicle.shape != (3,):
        raise ValueError(f"Expected one pose with shape (3,), got {vehicle.shape}")
    mount = _mount(sensor_pose)
    origin, directions = _beam_rays(vehicle, mount, sensor.beam_angles())
    true_ranges = cast_rays(scene, origin, directions, sensor.max_range)
    ranges = apply_range_errors(
        true_ranges, sensor, noise_sigma=noise_sigma, dropout=dropout, rng=rng
    )
    return Scan.from_sensor(sensor, ranges, time=time, sensor_pose=mount)


def _check_inside(scene: Scene3D, name: str, times: np.ndarray, points: np.ndarray, what: str):
    """Raise naming the first time at which ``points`` (..., 3) leave the scene's bounds."""
    xmin, ymin, zmin, xmax, ymax, zmax = scene.bounds()
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    outside = (x < xmin) | (x > xmax) | (y < ymin) | (y > ymax) | (z < zmin) | (z > zmax)
    if not np.any(outside):
        return
    first = np.unravel_index(np.argmin(np.where(outside, times, np.inf)), outside.shape)
    px, py, pz = points[first]
    if pz < zmin:
        where = f"below the floor (z = {pz:.3f} m < {zmin:g} m)"
    elif pz > zmax:
        where = f"above the ceiling (z = {pz:.3f} m > {zmax:g} m)"
    else:
        where = (
            f"outside the scene's bounds (x, y) = ({px:.3f}, {py:.3f}) m, not in "
            f"[{xmin:g}, {xmax:g}] x [{ymin:g}, {ymax:g}] m"
        )
    raise ValueError(
        f"trajectory {name!r} leaves scene {scene.name!r} at t = {times[first]:.6f} s: "
        f"{what} {where}"
    )


def simulate_run_3d(
    scene: Scene3D,
    trajectory: Trajectory3D,
    sensor: SensorModel,
    *,
    rate: float | None = None,
    noise_sigma: float | None = None,
    dropout: float = 0.0,
    rng: np.random.Generator | None = None,
    sensor_pose=(0.0, 0.0, 0.0),
    in_scan_motion: bool = True,
) -> SimulatedRun3D:
    """Simulate the scans a flying vehicle takes along a 3D trajectory.

    Each beam is cast at its own time (in-scan motion) from the scanner's position, the body
    origin plus the lever arm ``(x, y, 0)`` turned by the attitude (eq 3.5), along its
    direction in the body x-y plane turned by the attitude (eq 3.4); position and attitude are
    interpolated from the trajectory. Range errors are then applied as in
    :func:`simulate_run`. With zero roll and pitch the result equals :func:`simulate_run` on
    the planar trajectory and the 2D layout the scene was extruded from.

    Parameters
    ----------
    scene : Scene3D
    trajectory : Trajectory3D
        Vehicle positions and attitudes over time.
    sensor : SensorModel
    rate, noise_sigma, dropout, rng, in_scan_motion
        As in :func:`simulate_run`.
    sensor_pose : array_like, shape (3,)
        Scanner pose in the body frame ``(x, y, psi)``: lever arm in metres (in the body x-y
        plane, z = 0), yaw offset in radians.

    Returns
    -------
    SimulatedRun3D

    Raises
    ------
    ValueError
        When the trajectory or the scanner leaves the scene's bounds (its horizontal bounding
        box, below the floor or above the ceiling), naming the first time it does; on a
        trajectory shorter than one scan; on bad noise settings; or on a run of more than
        :data:`MAX_SIMULATED_RANGES` ranges (scans x beams), refused before anything is
        allocated.
    """
    noise_sigma = _noise(sensor, noise_sigma, dropout, rng)
    mount = _mount(sensor_pose)
    _check_inside(scene, trajectory.name, trajectory.times, trajectory.positions, "the vehicle is")
    starts, times = _beam_times(trajectory, sensor, rate, in_scan_motion, _BYTES_PER_RANGE_3D)
    angles = sensor.beam_angles()
    positions, attitudes = trajectory.interpolate(times)  # (N, n, 3) each
    dcm = nav_from_body_dcm(attitudes[..., 0], attitudes[..., 1], attitudes[..., 2])
    origins = positions  # eq 3.5 with the lever arm as the body-frame point
    if mount[0] or mount[1]:
        origins = positions + dcm[..., :, 0] * mount[0] + dcm[..., :, 1] * mount[1]
    _check_inside(scene, trajectory.name, times, origins, "the scanner is")
    directions = _directions_from_dcm(dcm, angles + mount[2])
    true_ranges = cast_rays_3d(
        scene, origins.reshape(-1, 3), directions.reshape(-1, 3), sensor.max_range
    ).reshape(starts.size, angles.size)
    scans = _measured_scans(
        true_ranges, starts, sensor, mount, noise_sigma, dropout, rng, in_scan_motion
    )
    truth = Trajectory3D(starts, positions[:, 0, :], attitudes[:, 0, :], name=trajectory.name)
    return SimulatedRun3D(scans=scans, truth=truth)
