"""ROS 1 and ROS 2 bags with ``sensor_msgs/LaserScan`` messages, read with the pure-Python
``rosbags`` library (extra ``ros``).

A LaserScan's beams point at ``angle_min + i * angle_increment``. Following REP 117, ``+inf``
means no return within range, ``-inf`` an object too close, NaN an invalid measurement, and any
value outside ``[range_min, range_max]`` is to be discarded: all of these become invalid returns
of the :class:`~ladar_core.scan.Scan` (``range_max`` itself stays valid). ``scan_time`` is the
sweep's duration. A negative ``angle_increment`` (a clockwise scanner) is turned into increasing
angles by reversing the beams.

Every message carries two times: its header stamp, when the driver says the sensor measured
the scan, and its record time, when the recorder received it. :func:`read_rosbag_scans` orders
and stamps the scans by the header stamps by default (``order="stamp"``), or by the record times
(``order="record"``) for bags whose drivers leave the stamps at zero or stamp them from a wrong
clock.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np

from ..scan import Scan, ScanSequence
from .carmen import SkippedLine
from .errors import FileFormatError

__all__ = ["LASER_SCAN_TYPES", "ORDERS", "read_rosbag_scans", "write_rosbag_scans"]

LASER_SCAN_TYPES = ("sensor_msgs/msg/LaserScan", "sensor_msgs/LaserScan")
ORDERS = ("stamp", "record")
"""The orders :func:`read_rosbag_scans` can put a bag's scans in."""

_REASON_CHARS = 100
_MALFORMED = "malformed LaserScan: "


def _short(text, limit: int = _REASON_CHARS) -> str:
    """``text`` on one line, at most ``limit`` characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _scan_from_message(msg) -> Scan:
    ranges = np.asarray(msg.ranges, dtype=float)
    n = ranges.size
    increment = float(msg.angle_increment)
    if n < 2 or not math.isfinite(increment) or increment == 0:
        raise ValueError(f"{n} readings with angle_increment {increment!r}")
    angles = float(msg.angle_min) + increment * np.arange(n)
    if increment < 0:
        angles, ranges = angles[::-1], ranges[::-1]
    range_min, range_max = float(msg.range_min), float(msg.range_max)
    if not (math.isfinite(range_max) and range_max > 0 and 0 <= range_min < range_max):
        raise ValueError(f"invalid range limits [{range_min!r}, {range_max!r}]")
    with np.errstate(invalid="ignore"):
        ranges = np.where(ranges < range_min, np.nan, ranges)
    stamp = msg.header.stamp
    seconds = getattr(stamp, "sec", None)
    if seconds is None:  # ROS 1 time
        seconds, nanoseconds = stamp.secs, stamp.nsecs
    else:
        nanoseconds = stamp.nanosec
    return Scan(
        ranges=ranges,
        angles=angles,
        time=seconds + 1e-9 * nanoseconds,
        max_range=float(np.nextafter(range_max, math.inf)),
        min_range=range_min,
        scan_period=max(float(msg.scan_time), 0.0) if math.isfinite(msg.scan_time) else 0.0,
    )


def _unreadable(path: Path, bag: Path, exc: Exception) -> FileFormatError:
    """One line on why ``rosbags`` could not open or read a bag: for a ROS 2 bag whose
    ``metadata.yaml`` is broken, that file and, for invalid YAML, the line."""
    metadata = bag / "metadata.yaml"
    if bag.is_dir() and metadata.is_file():
        from ruamel.yaml import YAML
        from ruamel.yaml.error import YAMLError

        try:
            document = YAML(typ="safe").load(metadata.read_text(encoding="utf-8"))
        except YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            problem = getattr(error, "problem", None) or type(error).__name__
            return FileFormatError(
                metadata,
                mark.line + 1 if mark is not None else None,
                f"not valid YAML ({_short(problem)}); the bag's metadata is broken",
            )
        except (OSError, UnicodeDecodeError) as error:
            return FileFormatError(metadata, None, f"cannot be read ({_short(error)})")
        if "metadata" in str(exc) or not isinstance(document, dict):
            return FileFormatError(metadata, None, f"broken ROS 2 bag metadata ({_short(exc)})")
    return FileFormatError(path, None, f"not a readable ROS bag ({_short(exc)})")


def read_rosbag_scans(
    path: str | os.PathLike[str],
    *,
    topic: str | None = None,
    strict: bool = True,
    order: str = "stamp",
) -> tuple[ScanSequence, tuple[SkippedLine, ...]]:
    """Read the LaserScan messages of a ROS 1 (``.bag``) or ROS 2 (directory or ``.db3``/``.mcap``
    within one) bag.

    Parameters
    ----------
    path : str or os.PathLike
    topic : str, optional
        The topic to read; by default the bag's only LaserScan topic.
    strict : bool
        Raise on a malformed message (default); ``False`` skips and counts it.
    order : {"stamp", "record"}
        ``"stamp"`` (default): the scans in the order of their header stamps (a stable sort:
        scans with the same stamp keep the bag's order), each stamped with its header stamp.
        The header stamp is when the sensor measured the scan; the record time is when the
        recorder received the message, after a transport and queueing delay that varies from
        message to message, so a bag's record order can swap scans the sensor took in turn (a
        delay varying by 0.25 s at 40 Hz swaps many) and matching them in that order makes
        the odometry go back and forth. ``"record"``: the scans in the bag's record order,
        each stamped with its record time; for drivers that leave the header stamps at zero
        or stamp them from a wrong clock.

    Returns
    -------
    scans : ScanSequence
        In the order chosen.
    skipped : tuple of SkippedLine
        Messages skipped in lenient mode (``line`` is the message's 1-based index on the topic,
        in the bag's record order).

    Raises
    ------
    ValueError
        On an unknown ``order``.
    FileFormatError
        When the bag cannot be opened (a broken ``metadata.yaml`` named with its line), has no
        (or several, without ``topic``) LaserScan topics, holds a malformed message in strict
        mode or only malformed ones (saying how many and the first reason), or, with
        ``order="stamp"``, when the header stamps of several scans are all the same (all zero:
        a driver that does not stamp; read it with ``order="record"``).
    """
    if order not in ORDERS:
        raise ValueError(f"Expected order 'stamp' or 'record', got {order!r}")
    try:
        from rosbags.highlevel import AnyReader
    except ImportError as exc:  # pragma: no cover - the extra is part of the pinned environment
        raise FileFormatError(path, None, f"reading bags needs rosbags ({exc})") from exc
    path = Path(os.fspath(path))
    if not path.exists():
        raise FileNotFoundError(f"No such file or directory: {str(path)!r}")
    bag = path.parent if path.suffix in (".db3", ".mcap") else path
    scans, record_times, skipped = [], [], []
    count = 0
    try:
        with AnyReader([bag]) as reader:
            laser = [c for c in reader.connections if c.msgtype in LASER_SCAN_TYPES]
            topics = sorted({c.topic for c in laser})
            if topic is not None:
                laser = [c for c in laser if c.topic == topic]
                if not laser:
                    raise FileFormatError(
                        path, None, f"no LaserScan topic {topic!r}; LaserScan topics: {topics}"
                    )
            elif len(topics) != 1:
                raise FileFormatError(
                    path,
                    None,
                    "no LaserScan topic"
                    if not topics
                    else f"several LaserScan topics {topics}; choose one with --topic",
                )
            else:
                topic = topics[0]
            for index, (connection, nanoseconds, raw) in enumerate(
                reader.messages(connections=laser)
            ):
                count = index + 1
                try:
                    try:
                        message = reader.deserialize(raw, connection.msgtype)
                    except Exception as exc:  # rosbags' AnyReaderError, whatever the cause
                        why = str(exc).removeprefix(
                            f"Could not deserialize {connection.msgtype!r}: "
                        )
                        raise ValueError(f"cannot be deserialized ({why})") from None
                    scans.append(_scan_from_message(message))
                    record_times.append(nanoseconds)
                except (ValueError, AttributeError, TypeError) as exc:
                    reason = _MALFORMED + _short(exc)
                    if strict:
                        raise FileFormatError(path, index + 1, reason) from None
                    skipped.append(SkippedLine(index + 1, reason))
    except FileFormatError:
        raise
    except Exception as exc:  # rosbags raises its own error types for unreadable bags
        raise _unreadable(path, bag, exc) from None
    if not scans:
        if not count:
            raise FileFormatError(path, None, f"no LaserScan messages on topic {topic!r}")
        first = skipped[0]
        raise FileFormatError(
            path,
            None,
            f"all {count} message(s) on LaserScan topic {topic!r} are malformed and were "
            f"skipped; message {first.line}: {first.reason.removeprefix(_MALFORMED)}",
        )
    if order == "record":
        record = np.array(record_times, dtype=np.int64)
        if record.size > 1 and np.all(record == record[0]):
            raise FileFormatError(
                path,
                None,
                f"topic {topic!r}: the record times of all {record.size} scans are the same "
                f"({record[0] * 1e-9:.9f} s); the scans cannot be ordered in time",
            )
        scans = [
            dataclasses.replace(scan, time=int(t // 10**9) + 1e-9 * int(t % 10**9))
            for scan, t in zip(scans, record, strict=True)
        ]
    else:
        stamps = np.array([scan.time for scan in scans])
        if stamps.size > 1 and np.all(stamps == stamps[0]):
            raise FileFormatError(
                path,
                None,
                f"topic {topic!r}: the header stamps of all {stamps.size} scans are "
                f"{stamps[0]:.9g} s; read the bag with order='record' (--order record) to use "
                "its record times",
            )
        scans = [scans[i] for i in np.argsort(stamps, kind="stable")]
    return ScanSequence(scans), tuple(skipped)


def write_rosbag_scans(
    path, scans: ScanSequence, *, topic: str = "/scan", ros: int = 2, frame_id: str = "laser"
) -> None:
    """Write scans as ``sensor_msgs/LaserScan`` messages into a new ROS 1 or ROS 2 bag.

    Invalid returns are written as ``+inf`` (no return, REP 117). The beams must be evenly
    spaced.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.bag`` file (ROS 1) or a bag directory (ROS 2); must not exist.
    scans : ScanSequence
    topic : str
    ros : {1, 2}
    frame_id : str
    """
    from rosbags.typesys import Stores, get_typestore

    if ros not in (1, 2):
        raise ValueError(f"Expected ros 1 or 2, got {ros!r}")
    store = get_typestore(Stores.ROS1_NOETIC if ros == 1 else Stores.ROS2_HUMBLE)
    types = store.types
    laser_type = "sensor_msgs/msg/LaserScan"
    if ros == 1:
        from rosbags.rosbag1 import Writer

        writer = Writer(os.fspath(path))
        stamp_type = types["builtin_interfaces/msg/Time"]
        serialize = store.serialize_ros1
    else:
        from rosbags.rosbag2 import Writer

        writer = Writer(os.fspath(path), version=9)
        stamp_type = types["builtin_interfaces/msg/Time"]
        serialize = store.serialize_cdr
    header_type = types["std_msgs/msg/Header"]
    message_type = types[laser_type]
    with writer:
        connection = writer.add_connection(topic, laser_type, typestore=store)
        for seq, scan in enumerate(scans):
            step = scan.angular_resolution
            if not np.allclose(np.diff(scan.angles), step, rtol=0, atol=1e-9):
                raise ValueError(f"scan {seq}: LaserScan needs evenly spaced beams")
            seconds = math.floor(scan.time)
            stamp = stamp_type(sec=int(seconds), nanosec=round((scan.time - seconds) * 1e9))
            header = (
                header_type(seq=seq, stamp=stamp, frame_id=frame_id)
                if ros == 1
                else header_type(stamp=stamp, frame_id=frame_id)
            )
            max_range = scan.max_range if math.isfinite(scan.max_range) else 1e9
            message = message_type(
                header=header,
                angle_min=float(scan.angles[0]),
                angle_max=float(scan.angles[-1]),
                angle_increment=float(step),
                time_increment=float(scan.scan_period / max(len(scan), 1)),
                scan_time=float(scan.scan_period),
                range_min=float(scan.min_range),
                range_max=float(np.nextafter(max_range, 0.0)),
                ranges=np.where(scan.valid, scan.ranges, np.inf).astype(np.float32),
                intensities=np.zeros(0, dtype=np.float32),
            )
            nanoseconds = round(scan.time * 1e9)
            writer.write(connection, nanoseconds, serialize(message, laser_type))
