"""Laser scans and sequences of them.

A :class:`Scan` is one sweep of a line-scanning laser: a range per beam, the beam angles in the
sensor frame, the time of the first beam, and the sensor's geometry. Returns that are not
finite, not positive, below the minimum range or at/above the maximum range are *invalid*:
they are masked by :attr:`Scan.valid` and never used as points.
"""

from __future__ import annotations

import collections
import dataclasses
import functools
import math
import threading
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .frames import TWO_PI, check_poses

if TYPE_CHECKING:
    from .sim.sensors import SensorModel

__all__ = ["Scan", "ScanSequence", "beam_directions"]


def _frozen(values, dtype=float) -> np.ndarray:
    arr = np.array(values, dtype=dtype)
    arr.setflags(write=False)
    return arr


# What the last few distinct sets of beam angles are, remembered: the scans of one scanner share
# their angles, and the cosines and sines (and the check of the spacing) would otherwise be much
# of the time it takes to turn a new scan's ranges into points.
_GEOMETRIES: collections.OrderedDict = collections.OrderedDict()
_GEOMETRIES_KEPT = 8
_GEOMETRIES_LOCK = threading.Lock()


class _BeamGeometry(NamedTuple):
    angles: bytes
    cos: np.ndarray
    sin: np.ndarray
    even_step: float


def _even_step(angles: np.ndarray) -> float:
    if angles.size < 2:
        return math.nan
    mean_step = (angles[-1] - angles[0]) / (angles.size - 1)
    if np.abs(np.diff(angles) - mean_step).max() <= 1e-9 * max(abs(mean_step), 1e-12):
        return float(mean_step)
    return math.nan


def _beam_geometry(angles: np.ndarray) -> _BeamGeometry:
    key = (angles.size, angles[0], angles[-1], angles[angles.size // 2]) if angles.size else ()
    exact = angles.tobytes()
    with _GEOMETRIES_LOCK:
        hit = _GEOMETRIES.get(key)
        if hit is not None and hit.angles == exact:
            _GEOMETRIES.move_to_end(key)
            return hit
    cos, sin = np.cos(angles), np.sin(angles)
    cos.setflags(write=False)
    sin.setflags(write=False)
    geometry = _BeamGeometry(exact, cos, sin, _even_step(angles))
    with _GEOMETRIES_LOCK:
        _GEOMETRIES[key] = geometry
        while len(_GEOMETRIES) > _GEOMETRIES_KEPT:
            _GEOMETRIES.popitem(last=False)
    return geometry


def beam_directions(angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cosines and sines of beam angles, remembered for the last few distinct sets of angles.

    Parameters
    ----------
    angles : numpy.ndarray, shape (n,)
        Beam angles, radians.

    Returns
    -------
    cos, sin : numpy.ndarray, shape (n,)
        Read-only.
    """
    geometry = _beam_geometry(np.asarray(angles, dtype=float))
    return geometry.cos, geometry.sin


@dataclasses.dataclass(frozen=True, eq=False)
class Scan:
    """One laser scan.

    Parameters
    ----------
    ranges : array_like, shape (n,)
        Measured ranges in metres. NaN, inf, values <= 0, below ``min_range`` or at/above
        ``max_range`` mean "no return" and are masked.
    angles : array_like, shape (n,)
        Beam angles in radians in the sensor frame, strictly increasing (counter-clockwise).
    time : float
        Time stamp of the first beam, seconds.
    max_range, min_range : float
        Measurable range interval in metres.
    scan_period : float
        Duration of one mirror revolution in seconds; beam ``i`` is measured at
        ``time + (angles[i] - angles[0]) / (2 pi) * scan_period``. 0 means all beams at ``time``.
    sensor_pose : array_like, shape (3,)
        Pose of the sensor in the vehicle frame ``(x, y, psi)`` (lever arm and yaw offset).

    Raises
    ------
    ValueError
        On mismatched lengths, non-finite or non-increasing angles, or invalid geometry.
    """

    ranges: np.ndarray
    angles: np.ndarray
    time: float = 0.0
    max_range: float = math.inf
    min_range: float = 0.0
    scan_period: float = 0.0
    sensor_pose: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))

    def __post_init__(self):
        ranges = np.asarray(self.ranges, dtype=float)
        angles = np.asarray(self.angles, dtype=float)
        if ranges.ndim != 1:
            raise ValueError(f"Expected ranges with shape (n,), got {ranges.shape}")
        if angles.shape != ranges.shape:
            raise ValueError(
                f"Expected one angle per range: {ranges.shape[0]} ranges but "
                f"angles with shape {angles.shape}"
            )
        if not np.all(np.isfinite(angles)):
            raise ValueError("Expected finite beam angles")
        if angles.size > 1 and not np.all(np.diff(angles) > 0):
            raise ValueError("Expected strictly increasing beam angles")
        if angles.size and angles[-1] - angles[0] > TWO_PI + 1e-9:
            raise ValueError("Expected beam angles spanning at most one revolution")
        for name in ("time", "scan_period"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"Expected a finite {name}, got {getattr(self, name)!r}")
        if not self.max_range > 0:
            raise ValueError(f"Expected max_range > 0, got {self.max_range!r}")
        if not (math.isfinite(self.min_range) and 0 <= self.min_range < self.max_range):
            raise ValueError(f"Expected 0 <= min_range < max_range, got {self.min_range!r}")
        if self.scan_period < 0:
            raise ValueError(f"Expected scan_period >= 0, got {self.scan_period!r}")
        set_field = functools.partial(object.__setattr__, self)
        set_field("ranges", _frozen(ranges))
        set_field("angles", _frozen(angles))
        set_field("time", float(self.time))
        set_field("max_range", float(self.max_range))
        set_field("min_range", float(self.min_range))
        set_field("scan_period", float(self.scan_period))
        pose = check_poses(self.sensor_pose, "sensor_pose")
        if pose.shape != (3,):
            raise ValueError(f"Expected sensor_pose with shape (3,), got {pose.shape}")
        set_field("sensor_pose", _frozen(pose))

    @classmethod
    def from_sensor(
        cls, sensor: SensorModel, ranges, time: float = 0.0, sensor_pose=(0.0, 0.0, 0.0)
    ) -> Scan:
        """A scan with the beam geometry of ``sensor``.

        Parameters
        ----------
        sensor : SensorModel
        ranges : array_like, shape (sensor.n_beams,)
            Ranges in metres.
        time : float
            Time of the first beam, seconds.
        sensor_pose : array_like, shape (3,)
            Sensor pose in the vehicle frame.
        """
        return cls(
            ranges=ranges,
            angles=sensor.beam_angles(),
            time=time,
            max_range=sensor.max_range,
            min_range=sensor.min_range,
            scan_period=sensor.scan_period,
            sensor_pose=sensor_pose,
        )

    def __len__(self) -> int:
        return self.ranges.shape[0]

    @functools.cached_property
    def valid(self) -> np.ndarray:
        """Mask of usable returns, shape (n,)."""
        r = self.ranges
        # Comparisons with NaN are false, and inf is not below any max_range (inf < inf is
        # false): NaN and inf fall out with the ranges out of bounds.
        mask = (r >= self.min_range) if self.min_range > 0 else (r > 0)
        mask &= r < self.max_range
        mask.setflags(write=False)
        return mask

    @property
    def n_valid(self) -> int:
        """Number of usable returns."""
        return int(np.count_nonzero(self.valid))

    @functools.cached_property
    def angular_resolution(self) -> float:
        """Median angle between consecutive beams, radians (NaN for fewer than two beams)."""
        if len(self) < 2:
            return math.nan
        if math.isfinite(self.even_step):
            return self.even_step  # the median, without the sort
        return float(np.median(np.diff(self.angles)))

    @functools.cached_property
    def even_step(self) -> float:
        """The angle between consecutive beams when they are evenly spaced (to 1e-9 of it),
        radians; NaN when they are not, or for fewer than two beams."""
        return _beam_geometry(self.angles).even_step

    @functools.cached_property
    def is_full_turn(self) -> bool:
        """True when the beams close a whole revolution (the last beam neighbours the first)."""
        if len(self) < 2:
            return False
        span = float(self.angles[-1] - self.angles[0])
        return span + 1.5 * self.angular_resolution >= TWO_PI

    @property
    def field_of_view(self) -> float:
        """Angular span of the beams, radians: last minus first angle plus one step when the
        beams close a full revolution."""
        if len(self) < 2:
            return 0.0
        span = float(self.angles[-1] - self.angles[0])
        return min(span + self.angular_resolution, TWO_PI) if self.is_full_turn else span

    @property
    def beam_times(self) -> np.ndarray:
        """Time of each beam, seconds, shape (n,)."""
        return self.time + (self.angles - self.angles[0]) / TWO_PI * self.scan_period

    def points(self, valid_only: bool = True) -> np.ndarray:
        """Return points in the sensor frame.

        Parameters
        ----------
        valid_only : bool
            Drop invalid returns (default). Otherwise invalid beams give NaN rows.

        Returns
        -------
        numpy.ndarray, shape (m, 2)
            ``(r cos a, r sin a)`` in metres.
        """
        r = self.ranges
        cos, sin = beam_directions(self.angles)
        if valid_only:
            valid = self.valid
            r, cos, sin = r[valid], cos[valid], sin[valid]
        else:
            r = np.where(self.valid, r, np.nan)
        points = np.empty((r.size, 2))
        np.multiply(r, cos, out=points[:, 0])
        np.multiply(r, sin, out=points[:, 1])
        return points

    def with_ranges(self, ranges) -> Scan:
        """A copy with other ranges and the same geometry."""
        return dataclasses.replace(self, ranges=ranges)

    def same_geometry(self, other: Scan) -> bool:
        """True when ``other`` has the same beams, range limits and mounting."""
        return (
            len(self) == len(other)
            and np.array_equal(self.angles, other.angles)
            and self.max_range == other.max_range
            and self.min_range == other.min_range
            and np.array_equal(self.sensor_pose, other.sensor_pose)
        )


class ScanSequence(Sequence[Scan]):
    """Scans in the order they were taken.

    The order is the order given, which for a log is the file order. Real logs can carry time
    stamps that step backwards while the file order is the true one (the Intel log has 631 such
    steps of up to 0.9 s, with the wheel odometry advancing smoothly in file order), so the order
    is not checked but :attr:`time_reversals` flags each such step.

    Parameters
    ----------
    scans : iterable of Scan
    """

    def __init__(self, scans: Iterable[Scan]):
        self._scans: tuple[Scan, ...] = tuple(scans)
        for i, scan in enumerate(self._scans):
            if not isinstance(scan, Scan):
                raise TypeError(f"Expected Scan objects, got {type(scan).__name__} at index {i}")
        times = np.array([s.time for s in self._scans], dtype=float)
        times.setflags(write=False)
        self._times = times

    @classmethod
    def from_ranges(
        cls,
        ranges,
        times,
        angles,
        *,
        max_range: float = math.inf,
        min_range: float = 0.0,
        scan_period: float = 0.0,
        sensor_pose=(0.0, 0.0, 0.0),
    ) -> ScanSequence:
        """Build a sequence of scans that share one geometry.

        Parameters
        ----------
        ranges : array_like, shape (N, n)
            Ranges of N scans of n beams, metres.
        times : array_like, shape (N,)
            First-beam time stamps, seconds.
        angles : array_like, shape (n,)
            Beam angles, radians.
        """
        ranges = np.asarray(ranges, dtype=float)
        times = np.asarray(times, dtype=float)
        if ranges.ndim != 2 or times.shape != (ranges.shape[0],):
            raise ValueError(
                f"Expected ranges (N, n) and times (N,), got {ranges.shape} and {times.shape}"
            )
        return cls(
            Scan(
                ranges=row,
                angles=angles,
                time=t,
                max_range=max_range,
                min_range=min_range,
                scan_period=scan_period,
                sensor_pose=sensor_pose,
            )
            for row, t in zip(ranges, times, strict=True)
        )

    def __len__(self) -> int:
        return len(self._scans)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return ScanSequence(self._scans[index])
        return self._scans[index]

    def __iter__(self) -> Iterator[Scan]:
        return iter(self._scans)

    def __repr__(self) -> str:
        if not self._scans:
            return "ScanSequence(0 scans)"
        return (
            f"ScanSequence({len(self)} scans of {len(self._scans[0])} beams, "
            f"{self._times[0]:.3f}-{self._times[-1]:.3f} s)"
        )

    @property
    def times(self) -> np.ndarray:
        """First-beam time stamps, seconds, shape (N,)."""
        return self._times

    @property
    def time_reversals(self) -> np.ndarray:
        """Indices ``i`` of the scans stamped earlier than scan ``i - 1``, shape (k,)."""
        return np.flatnonzero(np.diff(self._times) < 0) + 1

    @property
    def has_common_geometry(self) -> bool:
        """True when every scan has the geometry of the first one."""
        return all(self._scans[0].same_geometry(s) for s in self._scans[1:])

    def ranges_matrix(self) -> np.ndarray:
        """Stack the ranges, shape (N, n).

        Raises
        ------
        ValueError
            If the scans do not share one beam geometry.
        """
        if not self._scans:
            return np.empty((0, 0))
        if not self.has_common_geometry:
            raise ValueError("Expected scans with one common beam geometry")
        return np.stack([s.ranges for s in self._scans])
