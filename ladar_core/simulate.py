"""Simulated 2D laser scans: a sensor moving along a trajectory through a scene.

Each beam is cast from the pose the vehicle has at that beam's own time (in-scan motion), from
the scanner's mounting point (lever arm) and with the scanner's yaw offset. Then, in the order a
real scanner degrades a return (thesis section 3.2): Gaussian range noise is added, the range is
rounded to the sensor's range resolution, beams that hit nothing within the maximum range or
fall below the minimum range report "no return" (``inf``), and random dropouts, if asked for,
also report "no return".
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .frames import check_poses
from .raycast import cast_rays
from .scan import Scan, ScanSequence
from .scene import Scene2D
from .sensors import SensorModel
from .trajectory import Trajectory2D

__all__ = ["SimulatedRun", "apply_range_errors", "scan_times", "simulate_run", "simulate_scan"]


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
    kept = np.unique(np.round(np.arange(0.0, n_revolutions * period, 1.0 / rate) / period))
    revolution = kept[kept < n_revolutions]
    return trajectory.start + revolution * period


def _beam_rays(vehicle_poses: np.ndarray, mount: np.ndarray, angles: np.ndarray):
    """Origins (..., 2) and navigation-frame directions (...) of beams cast from vehicle poses
    (..., 3) by a scanner mounted at ``mount`` (3,) with beam angles ``angles`` (broadcast)."""
    origins = vehicle_poses[..., :2].copy()
    if mount[0] or mount[1]:
        c, s = np.cos(vehicle_poses[..., 2]), np.sin(vehicle_poses[..., 2])
        origins[..., 0] += c * mount[0] - s * mount[1]
        origins[..., 1] += s * mount[0] + c * mount[1]
    return origins, vehicle_poses[..., 2] + mount[2] + angles


def simulate_run(
    scene: Scene2D,
    trajectory: Trajectory2D,
    sensor: SensorModel,
    *,
    rate: float | None = None,
    noise_sigma: float | None = None,
    dropout: float = 0.0,
    rng: np.random.Generator | None = None,
    sensor_pose=(0.0, 0.0, 0.0),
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
    """
    noise_sigma = sensor.range_sigma if noise_sigma is None else float(noise_sigma)
    _check_rng(rng, noise_sigma, dropout)
    mount = check_poses(sensor_pose, "sensor_pose")
    starts = scan_times(trajectory, sensor, rate)
    angles = sensor.beam_angles()
    offsets = sensor.beam_time_offsets() if in_scan_motion else np.zeros(angles.size)
    beam_poses = trajectory.interpolate(starts[:, None] + offsets[None, :])
    origins, directions = _beam_rays(beam_poses, mount, angles[None, :])
    true_ranges = cast_rays(
        scene, origins.reshape(-1, 2), directions.reshape(-1), sensor.max_range
    ).reshape(starts.size, angles.size)
    ranges = apply_range_errors(
        true_ranges, sensor, noise_sigma=noise_sigma, dropout=dropout, rng=rng
    )
    scans = ScanSequence.from_ranges(
        ranges,
        starts,
        angles,
        max_range=sensor.max_range,
        min_range=sensor.min_range,
        scan_period=sensor.scan_period if in_scan_motion else 0.0,
        sensor_pose=mount,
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
    noise_sigma = sensor.range_sigma if noise_sigma is None else float(noise_sigma)
    _check_rng(rng, noise_sigma, dropout)
    vehicle = check_poses(pose)
    if vehicle.shape != (3,):
        raise ValueError(f"Expected one pose with shape (3,), got {vehicle.shape}")
    mount = check_poses(sensor_pose, "sensor_pose")
    origin, directions = _beam_rays(vehicle, mount, sensor.beam_angles())
    true_ranges = cast_rays(scene, origin, directions, sensor.max_range)
    ranges = apply_range_errors(
        true_ranges, sensor, noise_sigma=noise_sigma, dropout=dropout, rng=rng
    )
    return Scan.from_sensor(sensor, ranges, time=time, sensor_pose=mount)
