"""CARMEN logs: ``FLASER`` and ``ROBOTLASER1`` laser messages, ``ODOM`` wheel odometry.

Formats (one message per line, fields separated by white space)::

    FLASER n r_1 ... r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
    ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy
        remission_mode n r_1 ... r_n n_remissions [remissions] laser_x laser_y laser_theta
        robot_x robot_y robot_theta tv rv forward_safety side_safety turn_axis
        timestamp hostname logger_timestamp
    ODOM x y theta tv rv accel ipc_timestamp hostname logger_timestamp
    PARAM name value [hostname logger_timestamp]

``FLASER`` beams span exactly the field of view (180 deg by default) counter-clockwise from
``-fov / 2``: beam ``i`` points at ``-fov/2 + i fov / (n - 1)``. ``ROBOTLASER1`` beams point at
``start_angle + i angular_resolution``; a line whose beams would span more than one revolution,
or whose start angle is beyond one revolution, is malformed. A scan's time stamp is its
``ipc_timestamp``. The laser's mounting on the vehicle is the pose of the laser (``x y theta`` /
``laser_*``) relative to the robot (``odom_*`` / ``robot_*``).

Readings at or above the "no return" value mean no return. It is decided once per sensor, never
per scan, in this order:

1. the ``max_range`` argument of :func:`read_carmen`, for every scan;
2. for ``ROBOTLASER1``, the line's own ``maximum_range``;
3. for ``FLASER`` (which does not carry it), a ``PARAM`` line of the log giving the laser's
   maximum range: ``ladar_max_range`` (written by :func:`write_carmen`), or CARMEN's
   ``robot_front_laser_max``, ``laser_front_laser_max_range`` or
   ``simulator_frontlaser_maxrange`` (the first of these names the log has; its last value);
4. otherwise the saturation value of the ``FLASER`` readings: the largest positive reading value
   that piles up, repeated in at least 1e-4 of the (positive, finite) readings and at least 3
   times, and more often than all the readings above it put together. Stray larger readings
   therefore neither move nor disable it (they are "no return" too); a log without such a pile
   has no limit.

:attr:`LaserLog.no_return` and :attr:`LaserLog.no_return_source` record the decision.

A sweep's duration is not part of either message; logs written by :func:`write_carmen` carry it
as ``PARAM ladar_scan_period SECONDS``, which the reader applies to every scan (other logs: 0,
an instantaneous sweep). Other message types (other ``PARAM`` names, ``SYNC``, ...) and ``#``
comments are ignored. A UTF-8 byte-order mark opening the file is ignored; any other line that
starts with a non-ASCII or control character, or whose message name holds one, is malformed.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import zlib

import numpy as np

from ..frames import compose, relative
from ..scan import Scan, ScanSequence
from ..sim.sensors import FULL_TURN
from .errors import FileFormatError, numbered_lines, open_text

__all__ = ["LaserLog", "SkippedLine", "read_carmen", "write_carmen"]

_FLASER_TRAILER = 9  # x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
_ROBOTLASER_TRAILER = 14  # 6 poses, tv rv forward side turn_axis, timestamp hostname logger
_MOUNT_TOLERANCE = 1e-4
_SCAN_PERIOD_PARAM = "ladar_scan_period"
_MAX_RANGE_PARAM = "ladar_max_range"
# PARAM names giving the maximum range of the (front) laser that FLASER lines come from, in order
# of precedence: ours, then CARMEN's robot and laser modules and its simulator.
_MAX_RANGE_PARAMS = (
    _MAX_RANGE_PARAM,
    "robot_front_laser_max",
    "laser_front_laser_max_range",
    "simulator_frontlaser_maxrange",
)
_SATURATION_MIN_SHARE = 1e-4
_SATURATION_MIN_COUNT = 3
_MAX_MAGNITUDE = 1e150  # poses and time stamps beyond this overflow in the mounting arithmetic
_QUOTE_LIMIT = 40
_COUNT = re.compile(r"\+?[0-9]{1,18}")
_PRINTABLE_NAME = re.compile(r"[!-~]+")
_BOM = "\ufeff"
_KINDS = ("FLASER", "ROBOTLASER1", "ODOM", "PARAM")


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
        Lines that lenient reading skipped (empty in strict mode), in file order.
    no_return : float
        Readings at or above this value mean "no return" (the scans' ``max_range``): for the
        ``FLASER`` scans when the log has any, else for the ``ROBOTLASER1`` scans (NaN when
        their lines give different maximum ranges). ``inf``: no limit.
    no_return_source : str
        How ``no_return`` was decided (see the module documentation): ``"argument"`` (the
        ``max_range`` argument, for every scan), ``"ROBOTLASER1"`` (the lines' own
        ``maximum_range``; in a log with ``FLASER`` lines as well, the ``ROBOTLASER1`` scans
        always use their own), ``"PARAM <name>"`` (a ``PARAM`` line of the log),
        ``"saturation of the readings"`` or ``"none"`` (no limit).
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
    no_return: float = math.inf
    no_return_source: str = "none"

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


def _quote(token: str) -> str:
    """``token`` quoted for a message: at most about ``_QUOTE_LIMIT`` characters of its
    ``repr`` (unprintable characters escaped), cut with "…"."""
    shown = ""
    for char in token:
        if len(shown) >= _QUOTE_LIMIT:
            return f"'{shown}…'"
        if char in "'\\":
            shown += "\\" + char
        else:
            shown += char if char.isprintable() else repr(char)[1:-1]
    return f"'{shown}'"


def _floats(tokens, what: str) -> np.ndarray:
    try:
        values = np.array([float(t) for t in tokens])
    except ValueError:
        bad = next(t for t in tokens if not _is_float(t))
        raise ValueError(f"non-numeric {what} {_quote(bad)}") from None
    return values


def _is_float(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _count(token: str, what: str) -> int:
    """A non-negative count of at most 18 ASCII digits (a longer one cannot match the line)."""
    if not _COUNT.fullmatch(token):
        if token.lstrip("+").isdigit() and token.isascii():
            raise ValueError(f"{what} {_quote(token)} is beyond any number of fields")
        if token.startswith("-") and token[1:].isdigit() and token.isascii():
            raise ValueError(f"expected a non-negative {what}, got {_quote(token)}")
        raise ValueError(f"expected an integer {what}, got {_quote(token)}")
    return int(token)


def _finite(values: np.ndarray, what: str) -> np.ndarray:
    if not np.all(np.isfinite(values)):
        raise ValueError(f"non-finite {what}")
    return values


def _poses_and_time(tokens, what: str = "pose or time stamp") -> np.ndarray:
    values = _finite(_floats(tokens, what), what)
    if np.any(np.abs(values) >= _MAX_MAGNITUDE):
        raise ValueError(f"absurd {what} (magnitude {_MAX_MAGNITUDE:.0e} or more)")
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
    tail = _poses_and_time(tokens[2 + n : 2 + n + 7])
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
    if abs(start) > FULL_TURN:
        raise ValueError(f"start angle {start:.6g} rad is beyond one revolution")
    span = (n - 1) * float(resolution)  # a Python float: inf, not an overflow warning
    if span <= FULL_TURN + 1e-9:
        angles = start + resolution * np.arange(n)
        span = angles[-1] - angles[0]
    if not span <= FULL_TURN + 1e-9:
        raise ValueError(
            f"{n} beams {resolution:.6g} rad apart span {math.degrees(span):.6g} deg, more than "
            "one revolution"
        )
    if not np.all(np.diff(angles) > 0):
        raise ValueError(f"angular resolution {resolution:.6g} rad too small to tell beams apart")
    ranges = _floats(tokens[9 : 9 + n], "reading")
    first = 10 + n + n_rem
    tail = _poses_and_time(tokens[first : first + 12])
    return _Record(
        message="ROBOTLASER1",
        line=line,
        ranges=ranges,
        angles=angles,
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


def _parse_param_value(tokens: list[str]) -> float:
    """The value of a ``PARAM`` line the reader uses: a finite number, >= 0 for the scan period,
    > 0 for a maximum range."""
    name = tokens[1]
    if len(tokens) < 3:
        raise ValueError(f"no value for {name}")
    try:
        value = float(tokens[2])
    except ValueError:
        raise ValueError(f"non-numeric {name} {_quote(tokens[2])}") from None
    ok = value >= 0 if name == _SCAN_PERIOD_PARAM else value > 0
    if not (math.isfinite(value) and ok):
        raise ValueError(f"invalid {name} {_quote(tokens[2])}")
    return value


def _unprintable(text: str) -> str:
    """How to name the first non-ASCII or control character of ``text`` in a message."""
    char = next(c for c in text if not "!" <= c <= "~")
    return "a byte-order mark (U+FEFF)" if char == _BOM else f"U+{ord(char):04X}"


def _mangled(kind: str) -> str:
    """A hint when ``kind`` is a message name the reader uses once stripped of bad characters."""
    cleaned = "".join(_PRINTABLE_NAME.findall(kind))
    return f" (a mangled {cleaned} line?)" if cleaned in _KINDS else ""


def _saturation(readings: np.ndarray) -> float | None:
    """The saturation value of one sensor's readings (its "no return" value), or None.

    The largest positive value that piles up: repeated in at least ``_SATURATION_MIN_SHARE`` of
    the positive finite readings (and at least ``_SATURATION_MIN_COUNT`` times), and more often
    than all the readings above it together, so stray larger readings neither move nor disable it.
    """
    r = readings[np.isfinite(readings) & (readings > 0)]
    if r.size == 0:
        return None
    values, counts = np.unique(r, return_counts=True)
    above = counts[::-1].cumsum()[::-1] - counts  # readings above each value
    piles = np.flatnonzero(
        (counts >= max(_SATURATION_MIN_COUNT, _SATURATION_MIN_SHARE * r.size)) & (counts > above)
    )
    return float(values[piles[-1]]) if piles.size else None


def _no_return(records, max_range, params) -> tuple[float, str]:
    """``(no_return, source)`` of the ``FLASER`` sensor (or of the ``ROBOTLASER1`` lines)."""
    if max_range is not None:
        return max_range, "argument"
    flaser = [r.ranges for r in records if r.message == "FLASER"]
    if not flaser:
        limits = {r.max_range for r in records}
        return (limits.pop() if len(limits) == 1 else math.nan), "ROBOTLASER1"
    for name in _MAX_RANGE_PARAMS:
        if name in params:
            return params[name], f"PARAM {name}"
    saturation = _saturation(np.concatenate(flaser))
    if saturation is not None:
        return saturation, "saturation of the readings"
    return math.inf, "none"


def read_carmen(
    path: str | os.PathLike[str],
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
        Raise on the first malformed line (default). ``False`` skips each malformed line (a laser
        line with impossible beam geometry, a ``PARAM`` line the reader uses with a bad value,
        whose value is then not applied, a line starting with a non-ASCII or control
        character, ...) and a truncated end, and lists them in ``LaserLog.skipped``. Time stamps
        that step backwards are not an error (real logs have them, see
        :class:`~ladar_core.scan.ScanSequence`): scans stay in file order and
        ``LaserLog.scans.time_reversals`` lists them.
    fov_deg : float, optional
        Field of view of ``FLASER`` scans in degrees (default 180).
    max_range : float, optional
        Readings at or above it mean "no return", in every scan. By default: for
        ``ROBOTLASER1`` the line's maximum range; for ``FLASER`` the maximum range a ``PARAM``
        line of the log gives, else the saturation value of the readings, else no limit (see
        the module documentation). ``LaserLog.no_return`` and ``LaserLog.no_return_source`` say
        which.

    Returns
    -------
    LaserLog

    Raises
    ------
    FileFormatError
        Naming the file and line: a malformed line, truncated or corrupt compressed data (strict
        mode), or a file with no laser scans (both modes).
    FileNotFoundError, IsADirectoryError, PermissionError
        When ``path`` cannot be opened.
    ValueError
        On a bad ``fov_deg`` or ``max_range``.
    """
    path = os.fspath(path)
    fov = math.radians(180.0 if fov_deg is None else _number(fov_deg, "fov_deg"))
    if not 0 < fov <= 2 * math.pi:
        raise ValueError(f"Expected a field of view in (0, 360] degrees, got {fov_deg!r}")
    if max_range is not None:
        max_range = _number(max_range, "max_range")
        if not max_range > 0:
            raise ValueError(f"Expected a positive max_range, got {max_range!r}")
    records: list[_Record] = []
    odometry: list[np.ndarray] = []
    skipped: list[SkippedLine] = []
    params: dict[str, float] = {}

    def reject(line: int, reason: str):
        if strict:
            raise FileFormatError(path, line, reason)
        skipped.append(SkippedLine(line, reason))

    with open_text(path) as handle:
        number = 0
        try:
            for number, text in numbered_lines(path, handle):
                if number == 1 and text.startswith(_BOM):
                    text = text[1:]
                tokens = text.split()
                if not tokens:
                    continue
                kind = tokens[0]
                head = text.lstrip(" \t")
                if not "!" <= head[0] <= "~":
                    reject(number, f"line starts with {_unprintable(head)}{_mangled(kind)}")
                    continue
                if kind.startswith("#"):
                    continue
                if not _PRINTABLE_NAME.fullmatch(kind):
                    reason = f"message name {_quote(kind)} holds {_unprintable(kind)}"
                    reject(number, reason + _mangled(kind))
                    continue
                try:
                    if kind == "FLASER":
                        record = _parse_flaser(tokens, number)
                    elif kind == "ROBOTLASER1":
                        record = _parse_robotlaser(tokens, number)
                    elif kind == "ODOM":
                        odometry.append(_parse_odom(tokens))
                        continue
                    elif (
                        kind == "PARAM"
                        and len(tokens) >= 2
                        and (tokens[1] == _SCAN_PERIOD_PARAM or tokens[1] in _MAX_RANGE_PARAMS)
                    ):
                        params[tokens[1]] = _parse_param_value(tokens)
                        continue
                    else:
                        continue
                except ValueError as exc:
                    reject(number, f"malformed {kind} line: {exc}")
                    continue
                records.append(record)
        except zlib.error as exc:
            reason = f"compressed data is corrupt after line {number} ({exc})"
            if strict:
                raise FileFormatError(path, number + 1, reason) from None
            skipped.append(SkippedLine(number + 1, reason))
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
    no_return, source = _no_return(records, max_range, params)
    scan_period = params.get(_SCAN_PERIOD_PARAM, 0.0)
    return _build_log(
        path, records, odometry, skipped, fov, max_range, no_return, source, scan_period
    )


def _number(value, name: str) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"Expected a number for {name}, got {value!r}") from None


def _build_log(
    path, records, odometry, skipped, fov, max_range, no_return, source, scan_period
) -> LaserLog:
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
        if max_range is not None:
            limit = max_range
        else:
            limit = no_return if record.message == "FLASER" else record.max_range
        try:
            scan = Scan(
                ranges=record.ranges,
                angles=angles,
                time=record.time,
                max_range=limit,
                scan_period=scan_period,
                sensor_pose=mount,
            )
        except ValueError as exc:  # the line checks should leave nothing for Scan to refuse
            raise FileFormatError(path, record.line, f"unusable scan: {exc}") from None
        scans.append(scan)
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
        no_return=float(no_return),
        no_return_source=source,
    )


def _flaser_compatible(scan: Scan, *, half_turn: bool = False) -> bool:
    """Whether a ``FLASER`` line can carry ``scan``: evenly spaced beams over a field of view
    symmetric about the x axis, ends included; with ``half_turn``, also spanning 180 deg, the
    field of view :func:`read_carmen` assumes (FLASER carries no geometry: a 270 deg scan
    written so reads back squeezed into 180 deg unless ``fov_deg`` says otherwise)."""
    n = len(scan)
    if n < 2:
        return False
    fov = scan.angles[-1] - scan.angles[0]
    if half_turn and abs(fov - math.pi) > 1e-9:
        return False
    expected = -0.5 * fov + fov / (n - 1) * np.arange(n)
    return bool(np.allclose(scan.angles, expected, rtol=0, atol=1e-9))


def _format_ranges(scan: Scan, precision: int) -> str:
    """The readings, "no return" written as the maximum range (rounded up, never down)."""
    mark = "inf"
    if math.isfinite(scan.max_range):
        mark = f"{scan.max_range:.{precision}f}"
        if float(mark) < scan.max_range:
            mark = repr(scan.max_range)
    return " ".join(
        f"{v:.{precision}f}" if ok else mark
        for v, ok in zip(scan.ranges.tolist(), scan.valid.tolist(), strict=True)
    )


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

    Beams without a return are written as the scan's maximum range (``inf`` without one). What
    the laser lines cannot carry is written as ``PARAM`` lines, which :func:`read_carmen`
    applies: ``ladar_scan_period`` when the scans share one positive scan period, and
    ``ladar_max_range`` when the scans written as ``FLASER`` share one finite maximum range.

    Parameters
    ----------
    path : str or os.PathLike
        Output file; ``.bz2`` or ``.gz`` compresses.
    scans : ScanSequence
    robot_poses : array_like, shape (N, 3), optional
        The robot pose to log with each scan (for instance wheel odometry); default zeros. The
        laser pose is the robot pose composed with the scan's ``sensor_pose``.
    message : {"FLASER", "ROBOTLASER1"}, optional
        Default: ``FLASER`` when the beams span -90 to 90 deg evenly with ends included (a 180
        deg scanner, what the reader assumes of a FLASER line), ``ROBOTLASER1`` otherwise (a
        360 deg scanner must be written so; a 270 deg one then reads back as it was).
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
        kinds = [
            message or ("FLASER" if _flaser_compatible(s, half_turn=True) else "ROBOTLASER1")
            for s in scans
        ]
        limits = {s.max_range for s, kind in zip(scans, kinds, strict=True) if kind == "FLASER"}
        if len(limits) == 1 and math.isfinite(limit := limits.pop()):
            out.write(f"PARAM {_MAX_RANGE_PARAM} {limit!r} {hostname} 0\n")
        for i, (scan, kind) in enumerate(zip(scans, kinds, strict=True)):
            laser = compose(robot[i], scan.sensor_pose)
            poses = " ".join(f"{v:.{p}f}" for v in (*laser, *robot[i]))
            stamp = f"{scan.time:.{p}f} {hostname} {scan.time - scans[0].time:.{p}f}"
            if kind == "FLASER":
                if message is not None and not _flaser_compatible(scan):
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
