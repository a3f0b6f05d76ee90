"""CARMEN logs: ``FLASER`` and ``ROBOTLASER1`` laser messages, ``ODOM`` wheel odometry.

Formats (one message per line, fields separated by white space)::

    FLASER n r_1 ... r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
    ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy
        remission_mode n r_1 ... r_n n_remissions [remissions] laser_x laser_y laser_theta
        robot_x robot_y robot_theta tv rv forward_safety side_safety turn_axis
        timestamp hostname logger_timestamp
    ODOM x y theta tv rv accel ipc_timestamp hostname logger_timestamp

``FLASER`` beams span exactly the field of view (180 deg by default) counter-clockwise from
``-fov / 2``: beam ``i`` points at ``-fov/2 + i fov / (n - 1)``. ``ROBOTLASER1`` beams point at
``start_angle + i angular_resolution``. A scan's time stamp is its ``ipc_timestamp``. The laser's
mounting on the vehicle is the pose of the laser (``x y theta`` / ``laser_*``) relative to the
robot (``odom_*`` / ``robot_*``). Readings at or above the maximum range mean "no return"; for
``FLASER``, which does not carry the maximum range, it is the largest reading of the log when that
value repeats (a saturated scanner), unless given.

A sweep's duration is not part of either message; logs written by :func:`write_carmen` carry it
as ``PARAM ladar_scan_period SECONDS``, which the reader applies to every scan (other logs: 0,
an instantaneous sweep). Other message types (``PARAM``, ``SYNC``, ...) and ``#`` comments are
ignored.
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from ..frames import compose, relative
from ..scan import Scan, ScanSequence
from .errors import FileFormatError, numbered_lines, open_text

__all__ = ["LaserLog", "SkippedLine", "read_carmen", "write_carmen"]

_FLASER_TRAILER = 9  # x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
_ROBOTLASER_TRAILER = 14  # 6 poses, tv rv forward side turn_axis, timestamp hostname logger
_MOUNT_TOLERANCE = 1e-4
_SCAN_PERIOD_PARAM = "ladar_scan_period"
_SATURATION_MIN_SHARE = 1e-4


@dataclasses.dataclass(frozen=True)
class SkippedLine:
    """A line of a log that lenient reading skipped."""

    line: int
    reason: str


@dataclasses.dataclass(frozen=True, eq=False)
class LaserLog:
    """The laser scans of a CARMEN log, with what the log says beside them.

    Attributes
    ----------
    path : str
    scans : ScanSequence
        One scan per laser message, in file order.
    robot_poses : numpy.ndarray, shape (N, 3)
        The robot pose logged with each scan (wheel odometry in real logs; not ground truth).
    laser_poses : numpy.ndarray, shape (N, 3)
        The laser pose logged with each scan.
    messages : tuple of str
        ``"FLASER"`` or ``"ROBOTLASER1"`` per scan.
    line_numbers : numpy.ndarray, shape (N,)
        1-based line of each scan in the file.
    hostnames : tuple of str
    logger_times : numpy.ndarray, shape (N,)
    odometry : numpy.ndarray, shape (M, 4)
        ``ODOM`` messages as ``(ipc_timestamp, x, y, theta)``.
    skipped : tuple of SkippedLine
        Lines that lenient reading skipped (empty in strict mode).
    """

    path: str
    scans: ScanSequence
    robot_poses: np.ndarray
    laser_poses: np.ndarray
    messages: tuple[str, ...]
    line_numbers: np.ndarray
    hostnames: tuple[str, ...]
    logger_times: np.ndarray
    odometry: np.ndarray
    skipped: tuple[SkippedLine, ...] = ()

    def __len__(self) -> int:
        return len(self.scans)

    @property
    def times(self) -> np.ndarray:
        """Scan time stamps (``ipc_timestamp``), seconds, shape (N,)."""
        return self.scans.times


@dataclasses.dataclass
class _Record:
    message: str
    line: int
    ranges: np.ndarray
    angles: np.ndarray | None  # None: FLASER, angles fixed once the whole log is read
    max_range: float
    laser_pose: np.ndarray
    robot_pose: np.ndarray
    time: float
    hostname: str
    logger_time: float


def _floats(tokens, what: str) -> np.ndarray:
    try:
        values = np.array([float(t) for t in tokens])
    except ValueError:
        bad = next(t for t in tokens if not _is_float(t))
        raise ValueError(f"non-numeric {what} {bad!r}") from None
    return values


def _is_float(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _count(token: str, what: str) -> int:
    try:
        n = int(token)
    except ValueError:
        raise ValueError(f"expected an integer {what}, got {token!r}") from None
    if n < 0:
        raise ValueError(f"expected a non-negative {what}, got {n}")
    return n


def _finite(values: np.ndarray, what: str) -> np.ndarray:
    if not np.all(np.isfinite(values)):
        raise ValueError(f"non-finite {what}")
    return values


def _parse_flaser(tokens: list[str], line: int) -> _Record:
    if len(tokens) < 2:
        raise ValueError("too few fields: no reading count")
    n = _count(tokens[1], "reading count")
    expected = 2 + n + _FLASER_TRAILER
    if len(tokens) != expected:
        raise ValueError(
            f"wrong number of fields for {n} readings: expected {expected}, got {len(tokens)}"
        )
    if n < 2:
        raise ValueError(f"expected at least 2 readings, got {n}")
    ranges = _floats(tokens[2 : 2 + n], "reading")
    tail = _finite(_floats(tokens[2 + n : 2 + n + 7], "pose or time stamp"), "pose or time stamp")
    return _Record(
        message="FLASER",
        line=line,
        ranges=ranges,
        angles=None,
        max_range=math.inf,
        laser_pose=tail[0:3],
        robot_pose=tail[3:6],
        time=float(tail[6]),
        hostname=tokens[2 + n + 7],
        logger_time=_floats(tokens[-1:], "logger time stamp")[0],
    )


def _parse_robotlaser(tokens: list[str], line: int) -> _Record:
    if len(tokens) < 9:
        raise ValueError(f"too few fields: {len(tokens)}")
    start, fov, resolution, max_range, _accuracy = _floats(tokens[2:7], "scanner geometry")
    _finite(np.array([start, fov, resolution]), "scanner geometry")
    n = _count(tokens[8], "reading count")
    if len(tokens) < 10 + n:
        raise ValueError(f"too few fields for {n} readings: {len(tokens)}")
    n_rem = _count(tokens[9 + n], "remission count")
    expected = 10 + n + n_rem + _ROBOTLASER_TRAILER
    if len(tokens) != expected:
        raise ValueError(
            f"wrong number of fields for {n} readings and {n_rem} remissions: expected "
            f"{expected}, got {len(tokens)}"
        )
    if n < 2:
        raise ValueError(f"expected at least 2 readings, got {n}")
    if not (resolution > 0 and fov > 0 and max_range > 0):
        raise ValueError("expected positive field of view, angular resolution and maximum range")
    ranges = _floats(tokens[9 : 9 + n], "reading")
    first = 10 + n + n_rem
    tail = _finite(_floats(tokens[first : first + 12], "pose or time stamp"), "pose or time stamp")
    return _Record(
        message="ROBOTLASER1",
        line=line,
        ranges=ranges,
        angles=start + resolution * np.arange(n),
        max_range=float(max_range),
        laser_pose=tail[0:3],
        robot_pose=tail[3:6],
        time=float(tail[11]),
        hostname=tokens[first + 12],
        logger_time=_floats(tokens[-1:], "logger time stamp")[0],
    )


def _parse_odom(tokens: list[str]) -> np.ndarray:
    if len(tokens) != 10:
        raise ValueError(f"expected 10 fields in ODOM, got {len(tokens)}")
    values = _finite(_floats(tokens[1:8], "odometry"), "odometry")
    return np.array([values[6], values[0], values[1], values[2]])


def _saturation_range(records: list[_Record]) -> float:
    """The repeated largest FLASER reading of the log (the scanner's "no return" value)."""
    readings = [r.ranges for r in records if r.message == "FLASER"]
    if not readings:
        return math.inf
    allr = np.concatenate(readings)
    allr = allr[np.isfinite(allr)]
    if allr.size == 0:
        return math.inf
    top = allr.max()
    if np.count_nonzero(allr == top) >= max(2, _SATURATION_MIN_SHARE * allr.size):
        return float(top)
    return math.inf


def read_carmen(
    path,
    *,
    strict: bool = True,
    fov_deg: float | None = None,
    max_range: float | None = None,
) -> LaserLog:
    """Read the laser scans (and odometry) of a CARMEN log.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.clf``/``.log`` file, optionally ``.bz2`` or ``.gz`` compressed.
    strict : bool
        Raise on the first malformed line (default). ``False`` skips malformed lines and a
        truncated end and lists them in ``LaserLog.skipped``. Time stamps that step backwards are
        not an error (real logs have them, see :class:`~ladar_core.scan.ScanSequence`): scans
        stay in file order and ``LaserLog.scans.time_reversals`` lists them.
    fov_deg : float, optional
        Field of view of ``FLASER`` scans in degrees (default 180).
    max_range : float, optional
        Maximum range of ``FLASER`` scans in metres; by default the log's saturation value (its
        repeated largest reading), else no limit.

    Returns
    -------
    LaserLog

    Raises
    ------
    FileFormatError
        Naming the file and line: a malformed line, truncated or corrupt compressed data (strict
        mode), or a file with no laser scans (both modes).
    FileNotFoundError
        When ``path`` does not exist.
    """
    path = os.fspath(path)
    fov = math.radians(180.0 if fov_deg is None else float(fov_deg))
    if not 0 < fov <= 2 * math.pi:
        raise ValueError(f"Expected a field of view in (0, 360] degrees, got {fov_deg!r}")
    if max_range is not None and not max_range > 0:
        raise ValueError(f"Expected a positive max_range, got {max_range!r}")
    records: list[_Record] = []
    odometry: list[np.ndarray] = []
    skipped: list[SkippedLine] = []
    scan_period = 0.0

    def reject(line: int, reason: str):
        if strict:
            raise FileFormatError(path, line, reason)
        skipped.append(SkippedLine(line, reason))

    with open_text(path) as handle:
        try:
            for number, text in numbered_lines(path, handle):
                tokens = text.split()
                if not tokens or tokens[0].startswith("#"):
                    continue
                kind = tokens[0]
                try:
                    if kind == "FLASER":
                        record = _parse_flaser(tokens, number)
                    elif kind == "ROBOTLASER1":
                        record = _parse_robotlaser(tokens, number)
                    elif kind == "ODOM":
                        odometry.append(_parse_odom(tokens))
                        continue
                    elif kind == "PARAM" and len(tokens) >= 3 and tokens[1] == _SCAN_PERIOD_PARAM:
                        scan_period = float(tokens[2])
                        if not (math.isfinite(scan_period) and scan_period >= 0):
                            raise ValueError(f"invalid scan period {tokens[2]!r}")
                        continue
                    else:
                        continue
                except ValueError as exc:
                    reject(number, f"malformed {kind} line: {exc}")
                    continue
                records.append(record)
        except FileFormatError as exc:
            if strict:
                raise
            skipped.append(SkippedLine(exc.line, exc.reason))
    if not records:
        reason = "no laser scans (FLASER or ROBOTLASER1 lines) found"
        if skipped:
            reason += (
                f"; {len(skipped)} bad line(s) skipped, the first at line {skipped[0].line}: "
                f"{skipped[0].reason}"
            )
        raise FileFormatError(path, None, reason)
    flaser_max = _saturation_range(records) if max_range is None else float(max_range)
    return _build_log(path, records, odometry, skipped, fov, flaser_max, scan_period)


def _build_log(path, records, odometry, skipped, fov, flaser_max, scan_period) -> LaserLog:
    robot = np.array([r.robot_pose for r in records])
    laser = np.array([r.laser_pose for r in records])
    mounts = relative(robot, laser)
    mounts[np.abs(mounts) < 1e-12] = 0.0
    common = np.all(np.abs(mounts - mounts[0]) <= _MOUNT_TOLERANCE, axis=1)
    mounts[common] = mounts[0]
    flaser_angles: dict[int, np.ndarray] = {}
    scans = []
    for record, mount in zip(records, mounts, strict=True):
        angles = record.angles
        if angles is None:
            n = record.ranges.size
            if n not in flaser_angles:
                flaser_angles[n] = -0.5 * fov + fov / (n - 1) * np.arange(n)
            angles = flaser_angles[n]
        scans.append(
            Scan(
                ranges=record.ranges,
                angles=angles,
                time=record.time,
                max_range=flaser_max if record.message == "FLASER" else record.max_range,
                scan_period=scan_period,
                sensor_pose=mount,
            )
        )
    return LaserLog(
        path=str(path),
        scans=ScanSequence(scans),
        robot_poses=robot,
        laser_poses=laser,
        messages=tuple(r.message for r in records),
        line_numbers=np.array([r.line for r in records], dtype=int),
        hostnames=tuple(r.hostname for r in records),
        logger_times=np.array([r.logger_time for r in records]),
        odometry=np.array(odometry).reshape(-1, 4),
        skipped=tuple(skipped),
    )


def _flaser_compatible(scan: Scan) -> bool:
    n = len(scan)
    if n < 2:
        return False
    fov = scan.angles[-1] - scan.angles[0]
    expected = -0.5 * fov + fov / (n - 1) * np.arange(n)
    return bool(np.allclose(scan.angles, expected, rtol=0, atol=1e-9))


def _format_ranges(scan: Scan, precision: int) -> str:
    no_return = scan.max_range if math.isfinite(scan.max_range) else math.inf
    r = np.where(scan.valid, scan.ranges, no_return)
    return " ".join(f"{v:.{precision}f}" if math.isfinite(v) else "inf" for v in r)


def write_carmen(
    path,
    scans: ScanSequence,
    *,
    robot_poses=None,
    message: str | None = None,
    hostname: str = "ladar",
    precision: int = 6,
    accuracy: float = 0.0,
) -> None:
    """Write scans as a CARMEN log.

    Parameters
    ----------
    path : str or os.PathLike
        Output file; ``.bz2`` or ``.gz`` compresses.
    scans : ScanSequence
    robot_poses : array_like, shape (N, 3), optional
        The robot pose to log with each scan (for instance wheel odometry); default zeros. The
        laser pose is the robot pose composed with the scan's ``sensor_pose``.
    message : {"FLASER", "ROBOTLASER1"}, optional
        Default: ``FLASER`` when the beams span a symmetric field of view with ends included
        (a 180 deg scanner), ``ROBOTLASER1`` otherwise (a 360 deg scanner must be written so).
    hostname : str
    precision : int
        Decimals of ranges, poses and time stamps. Beam geometry is written exactly (shortest
        round-trip form).
    accuracy : float
        The ``accuracy`` field of ``ROBOTLASER1`` (range 1-sigma, metres).

    Raises
    ------
    ValueError
        If ``FLASER`` is asked for scans it cannot represent, or shapes do not match.
    """
    scans = scans if isinstance(scans, ScanSequence) else ScanSequence(scans)
    n_scans = len(scans)
    robot = np.zeros((n_scans, 3)) if robot_poses is None else np.asarray(robot_poses, float)
    if robot.shape != (n_scans, 3):
        raise ValueError(f"Expected robot_poses with shape ({n_scans}, 3), got {robot.shape}")
    if message not in (None, "FLASER", "ROBOTLASER1"):
        raise ValueError(f"Expected message FLASER or ROBOTLASER1, got {message!r}")
    if any(c.isspace() for c in hostname) or not hostname:
        raise ValueError(f"Expected a hostname without white space, got {hostname!r}")
    p = precision
    with open_text(path, "w") as out:
        out.write("# written by ladar_core.io.write_carmen\n")
        out.write("# message_name [message contents] ipc_timestamp ipc_hostname logger_timestamp\n")
        periods = {scan.scan_period for scan in scans}
        if len(periods) == 1 and (period := periods.pop()) > 0:
            out.write(f"PARAM {_SCAN_PERIOD_PARAM} {period!r} {hostname} 0\n")
        for i, scan in enumerate(scans):
            laser = compose(robot[i], scan.sensor_pose)
            kind = message or ("FLASER" if _flaser_compatible(scan) else "ROBOTLASER1")
            poses = " ".join(f"{v:.{p}f}" for v in (*laser, *robot[i]))
            stamp = f"{scan.time:.{p}f} {hostname} {scan.time - scans[0].time:.{p}f}"
            if kind == "FLASER":
                if not _flaser_compatible(scan):
                    raise ValueError(
                        f"scan {i}: FLASER cannot represent beams from "
                        f"{math.degrees(scan.angles[0]):.3f} deg in steps of "
                        f"{math.degrees(scan.angular_resolution):.3f} deg; use ROBOTLASER1"
                    )
                out.write(f"FLASER {len(scan)} {_format_ranges(scan, p)} {poses} {stamp}\n")
            else:
                step = scan.angular_resolution
                uniform = scan.angles[0] + step * np.arange(len(scan))
                if not np.allclose(scan.angles, uniform, rtol=0, atol=1e-9):
                    raise ValueError(f"scan {i}: ROBOTLASER1 needs evenly spaced beam angles")
                geometry = (
                    f"0 {float(scan.angles[0])!r} {scan.field_of_view!r} {step!r} "
                    f"{scan.max_range:.{p}f} {accuracy:.{p}f} 0"
                )
                out.write(
                    f"ROBOTLASER1 {geometry} {len(scan)} {_format_ranges(scan, p)} 0 {poses} "
                    f"0 0 0 0 0 {stamp}\n"
                )
