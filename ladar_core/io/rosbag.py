"""ROS 1 and ROS 2 bags with ``sensor_msgs/LaserScan`` messages, read with the pure-Python
``rosbags`` library (extra ``ros``).

A LaserScan's beams point at ``angle_min + i * angle_increment``. Following REP 117, ``+inf``
means no return within range, ``-inf`` an object too close, NaN an invalid measurement, and any
value outside ``[range_min, range_max]`` is to be discarded: all of these become invalid returns
of the :class:`~ladar_core.scan.Scan` (``range_max`` itself stays valid). A scan's time stamp is
its header stamp; ``scan_time`` is the sweep's duration. A negative ``angle_increment`` (a
clockwise scanner) is turned into increasing angles by reversing the beams. Messages come in
the bag's time order (a bag sorts by receive time; a CARMEN log written to a bag comes back in
time-stamp order where its stamps step backwards).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..scan import Scan, ScanSequence
from .carmen import SkippedLine
from .errors import FileFormatError

__all__ = ["LASER_SCAN_TYPES", "read_rosbag_scans", "write_rosbag_scans"]

LASER_SCAN_TYPES = ("sensor_msgs/msg/LaserScan", "sensor_msgs/LaserScan")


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


def read_rosbag_scans(path, *, topic: str | None = None, strict: bool = True):
    """Read the LaserScan messages of a ROS 1 (``.bag``) or ROS 2 (directory or ``.db3``/``.mcap``
    within one) bag.

    Parameters
    ----------
    path : str or os.PathLike
    topic : str, optional
        The topic to read; by default the bag's only LaserScan topic.
    strict : bool
        Raise on a malformed message (default); ``False`` skips and counts it.

    Returns
    -------
    scans : ScanSequence
        In the bag's order.
    skipped : tuple of SkippedLine
        Messages skipped in lenient mode (``line`` is the message's index on the topic).

    Raises
    ------
    FileFormatError
        When the bag cannot be opened, has no (or several, without ``topic``) LaserScan topics,
        or holds a malformed message in strict mode.
    """
    try:
        from rosbags.highlevel import AnyReader
    except ImportError as exc:  # pragma: no cover - the extra is part of the pinned environment
        raise FileFormatError(path, None, f"reading bags needs rosbags ({exc})") from exc
    path = Path(os.fspath(path))
    if not path.exists():
        raise FileNotFoundError(f"No such file or directory: {str(path)!r}")
    bag = path.parent if path.suffix in (".db3", ".mcap") else path
    scans, skipped = [], []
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
            for index, (connection, _, raw) in enumerate(reader.messages(connections=laser)):
                try:
                    scans.append(_scan_from_message(reader.deserialize(raw, connection.msgtype)))
                except (ValueError, AttributeError, TypeError) as exc:
                    if strict:
                        raise FileFormatError(
                            path, index + 1, f"malformed LaserScan: {exc}"
                        ) from None
                    skipped.append(SkippedLine(index + 1, f"malformed LaserScan: {exc}"))
    except FileFormatError:
        raise
    except Exception as exc:  # rosbags raises its own error types for unreadable bags
        raise FileFormatError(path, None, f"not a readable ROS bag ({exc})") from None
    if not scans:
        raise FileFormatError(path, None, "no LaserScan messages")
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
