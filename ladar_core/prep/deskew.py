"""In-scan motion compensation ("deskewing").

A spinning scanner takes its beams one after another: a 360 deg LD-OEM at 10 Hz spends 0.1 s
on a scan, in which a vehicle at 1 m/s moves 10 cm and one turning at 60 deg/s turns 6 deg, so
the scan is sheared. :func:`deskew` moves every return to where it would have been seen from the
pose at the scan's time stamp (its first beam), given the vehicle's velocity during the scan, and
sorts the beams by their new bearing. The result is a scan taken in an instant
(``scan_period = 0``).
"""

from __future__ import annotations

import math

import numpy as np

from ..frames import compose, inverse, wrap_angle
from ..scan import Scan

__all__ = ["deskew", "pose_after"]


def pose_after(velocity, dt) -> np.ndarray:
    """Pose reached after moving ``dt`` seconds at a constant body-frame velocity.

    Parameters
    ----------
    velocity : array_like, shape (3,)
        ``(vx, vy, omega)`` in the vehicle's own frame: m/s and rad/s.
    dt : array_like, shape (n,)
        Seconds.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        ``start_from_then`` poses (the exact exponential of the constant twist).
    """
    vx, vy, omega = (float(v) for v in velocity)
    dt = np.asarray(dt, dtype=float)
    turn = omega * dt
    if abs(omega) < 1e-9:
        x, y = vx * dt, vy * dt
    else:
        s, c = np.sin(turn), np.cos(turn)
        x = (vx * s - vy * (1.0 - c)) / omega
        y = (vx * (1.0 - c) + vy * s) / omega
    return np.stack([x, y, turn], axis=-1)


def deskew(scan: Scan, velocity) -> Scan:
    """The scan as seen in an instant from the pose of its first beam.

    Parameters
    ----------
    scan : Scan
        With ``scan_period > 0`` (otherwise it is returned unchanged).
    velocity : array_like, shape (3,)
        The vehicle's velocity during the scan ``(vx, vy, omega)`` in its own frame, m/s and
        rad/s.

    Returns
    -------
    Scan
        Same time stamp, range limits and mounting; ``scan_period = 0``; beams sorted by their
        compensated bearing (invalid beams keep their range and turn with the vehicle).
    """
    velocity = np.asarray(velocity, dtype=float)
    if velocity.shape != (3,) or not np.all(np.isfinite(velocity)):
        raise ValueError(f"Expected a finite velocity (vx, vy, omega), got {velocity!r}")
    if scan.scan_period == 0 or not np.any(velocity) or len(scan) == 0:
        return scan
    start_from_beam = pose_after(velocity, scan.beam_times - scan.time)
    turn_in_sweep = float(start_from_beam[-1, 2])
    mount = scan.sensor_pose
    # sensor-at-start <- vehicle-at-start <- vehicle-at-beam <- sensor-at-beam
    sensor_start_from_beam = compose(compose(inverse(mount), start_from_beam), mount)
    valid = scan.valid
    r = np.where(valid, scan.ranges, 0.0)
    a = scan.angles
    c, s = np.cos(sensor_start_from_beam[:, 2]), np.sin(sensor_start_from_beam[:, 2])
    px, py = r * np.cos(a), r * np.sin(a)
    x = c * px - s * py + sensor_start_from_beam[:, 0]
    y = s * px + c * py + sensor_start_from_beam[:, 1]
    bearing = np.where(valid, np.arctan2(y, x), a + sensor_start_from_beam[:, 2])
    if scan.is_full_turn:
        first = a[0]
        bearing = first + np.mod(bearing - first, 2.0 * math.pi)
    else:
        # Within half a turn of the arc's middle: a scan that does not face backwards (its
        # middle at 0) keeps arctan2's values; one that does is not cut at +-pi.
        middle = 0.5 * (a[0] + a[-1])
        off = np.abs(bearing - middle) > math.pi
        bearing = np.where(off, middle + wrap_angle(bearing - middle), bearing)
    ranges = np.where(valid, np.hypot(x, y), scan.ranges)
    order = np.argsort(bearing, kind="stable")
    bearing = bearing[order]
    # Equal bearings (two returns in one direction) are nudged apart to keep them increasing.
    tiny = np.spacing(np.abs(bearing).max() + 1.0) * 4.0
    bearing = np.maximum.accumulate(bearing + tiny * np.arange(bearing.size))
    if bearing[-1] - bearing[0] > 2.0 * math.pi:
        raise ValueError(
            f"Cannot compensate a scan for a turn of {math.degrees(turn_in_sweep):.0f} deg "
            f"during its {scan.scan_period:g} s sweep: its beams would cover more than a turn"
        )
    return Scan(
        ranges=ranges[order],
        angles=bearing,
        time=scan.time,
        max_range=scan.max_range,
        min_range=scan.min_range,
        scan_period=0.0,
        sensor_pose=mount,
    )
