"""ROS 1 and ROS 2 bags of sensor_msgs/LaserScan: reading, REP 117, and ``ladar odometry``."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from ladar_core.io import FileFormatError, read_tum
from ladar_core.io.rosbag import read_rosbag_scans, write_rosbag_scans


@pytest.fixture(scope="module")
def intel_part(intel_log):
    """200 consecutive Intel scans whose time stamps increase: a bag orders its messages by
    time, so a stretch with the log's backward stamps would come back reordered."""
    reversals = set(intel_log.scans.time_reversals.tolist())
    start = next(k for k in range(len(intel_log.scans)) if not reversals & set(range(k, k + 201)))
    return intel_log.scans[start : start + 200]


@pytest.mark.parametrize("ros", [1, 2])
def test_intel_scans_round_trip_through_a_bag(tmp_path, intel_part, ros):
    path = tmp_path / ("intel.bag" if ros == 1 else "intel_ros2")
    write_rosbag_scans(path, intel_part, ros=ros)
    scans, skipped = read_rosbag_scans(path)
    assert skipped == () and len(scans) == len(intel_part)
    for a, b in zip(scans, intel_part, strict=True):
        np.testing.assert_array_equal(a.valid, b.valid)
        np.testing.assert_allclose(a.angles, b.angles, atol=5e-7)  # float32 angle fields
        np.testing.assert_allclose(a.ranges[a.valid], b.ranges[b.valid], rtol=1e-6)
        assert a.time == pytest.approx(b.time, abs=1e-6)


def _write_raw(path, messages, topics=("/scan",)):
    """A ROS 2 bag written with rosbags itself, LaserScan fields as given."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    kind = "sensor_msgs/msg/LaserScan"
    with Writer(path, version=9) as writer:
        connections = [writer.add_connection(t, kind, typestore=store) for t in topics]
        for k, fields in enumerate(messages):
            stamp = types["builtin_interfaces/msg/Time"](sec=100 + k, nanosec=0)
            header = types["std_msgs/msg/Header"](stamp=stamp, frame_id="laser")
            message = types[kind](
                header=header, time_increment=0.0, intensities=np.zeros(0, np.float32), **fields
            )
            for connection in connections:
                writer.write(connection, (100 + k) * 10**9, store.serialize_cdr(message, kind))


def _fields(ranges, **overrides):
    ranges = np.asarray(ranges, dtype=np.float32)
    fields = {
        "angle_min": -1.0,
        "angle_max": -1.0 + 0.1 * (ranges.size - 1),
        "angle_increment": 0.1,
        "scan_time": 0.1,
        "range_min": 0.5,
        "range_max": 10.0,
        "ranges": ranges,
    }
    fields.update(overrides)
    return fields


def test_rep_117_invalid_readings_are_masked(tmp_path):
    ranges = [1.0, math.inf, -math.inf, math.nan, 0.2, 10.5, 10.0, 3.0]
    _write_raw(tmp_path / "rep117", [_fields(ranges)])
    (scan,), _ = read_rosbag_scans(tmp_path / "rep117")
    np.testing.assert_array_equal(scan.valid, [True, False, False, False, False, False, True, True])
    np.testing.assert_allclose(scan.angles, -1.0 + 0.1 * np.arange(8), atol=1e-6)
    assert scan.time == 100.0 and scan.scan_period == pytest.approx(0.1)


def test_a_clockwise_scanner_is_turned_into_increasing_angles(tmp_path):
    _write_raw(tmp_path / "cw", [_fields([1.0, 2.0, 3.0], angle_min=1.0, angle_increment=-0.5)])
    (scan,), _ = read_rosbag_scans(tmp_path / "cw")
    np.testing.assert_allclose(scan.angles, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(scan.ranges, [3.0, 2.0, 1.0])


def test_malformed_messages_strict_and_lenient(tmp_path):
    good = _fields([1.0, 2.0, 3.0])
    bad = _fields([1.0, 2.0, 3.0], range_max=-1.0)
    _write_raw(tmp_path / "mixed", [good, bad, good])
    with pytest.raises(FileFormatError, match=r"mixed:2: malformed LaserScan"):
        read_rosbag_scans(tmp_path / "mixed")
    scans, skipped = read_rosbag_scans(tmp_path / "mixed", strict=False)
    assert len(scans) == 2 and [s.line for s in skipped] == [2]


def test_topics_are_chosen_or_asked_for(tmp_path):
    _write_raw(tmp_path / "two", [_fields([1.0, 2.0, 3.0])], topics=("/front", "/rear"))
    with pytest.raises(FileFormatError, match=r"several LaserScan topics \['/front', '/rear'\]"):
        read_rosbag_scans(tmp_path / "two")
    scans, _ = read_rosbag_scans(tmp_path / "two", topic="/rear")
    assert len(scans) == 1
    with pytest.raises(FileFormatError, match="no LaserScan topic '/top'"):
        read_rosbag_scans(tmp_path / "two", topic="/top")


def _odometry(*args):
    return subprocess.run(
        [sys.executable, "-m", "ladar_core.cli", "odometry", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
    )


def test_ladar_odometry_reads_a_bag_like_the_log(tmp_path, intel_part, intel_log_path):
    bag = tmp_path / "intel.bag"
    write_rosbag_scans(bag, intel_part, ros=1)
    result = _odometry(bag, "-o", tmp_path / "bag.tum")
    assert result.returncode == 0, result.stderr
    from_bag = read_tum(tmp_path / "bag.tum")
    assert len(from_bag) == len(intel_part)
    from ladar_core.matchers import HistogramMatcher
    from ladar_core.navigation.odometry import run_odometry

    from_log = run_odometry(intel_part, HistogramMatcher())
    np.testing.assert_allclose(from_bag.poses_2d()[:, :2], from_log.poses[:, :2], atol=2e-3)


@pytest.mark.parametrize("make", ["missing", "empty_dir", "not_a_bag"])
def test_unreadable_bags_exit_2(tmp_path, make):
    path = tmp_path / "in.bag"
    if make == "empty_dir":
        path = tmp_path / "bagdir"
        path.mkdir()
    elif make == "not_a_bag":
        path.write_text("not a bag\n")
    result = _odometry(path, "-o", tmp_path / "out.tum")
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert str(path) in result.stderr or "No such file" in result.stderr
