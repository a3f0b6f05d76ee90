"""CARMEN logs: round trips, the real logs, and malformed input in strict and lenient mode."""

from __future__ import annotations

import bz2
import math

import numpy as np
import pytest

from ladar_core.io import FileFormatError, read_carmen, write_carmen
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import builtin_trajectory

PRINT_PRECISION = 5e-7


def _simulated(sensor_name: str, *, mount=(0.0, 0.0, 0.0), seed=3):
    trajectory = builtin_trajectory("ant-loop")
    trajectory = trajectory.resample(trajectory.times[trajectory.times <= 3.0])
    return simulate_run(
        builtin_scene("ant"),
        trajectory,
        get_sensor(sensor_name),
        noise_sigma=0.02,
        dropout=0.05,
        rng=np.random.default_rng(seed),
        sensor_pose=mount,
    )


def _assert_same_scans(read, written):
    assert len(read) == len(written)
    for a, b in zip(read, written, strict=True):
        np.testing.assert_allclose(a.angles, b.angles, rtol=0, atol=1e-11)
        np.testing.assert_array_equal(a.valid, b.valid)
        np.testing.assert_allclose(
            a.ranges[a.valid], b.ranges[b.valid], rtol=0, atol=PRINT_PRECISION
        )
        assert a.time == pytest.approx(b.time, abs=PRINT_PRECISION)
        assert a.max_range == b.max_range
        assert a.scan_period == b.scan_period
        np.testing.assert_allclose(a.sensor_pose, b.sensor_pose, rtol=0, atol=PRINT_PRECISION)


@pytest.mark.parametrize("suffix", [".clf", ".clf.bz2", ".clf.gz"])
def test_360_degree_log_round_trips_as_robotlaser1(tmp_path, suffix):
    run = _simulated("ld-oem-1000", mount=(0.25, -0.1, math.radians(15.0)))
    path = tmp_path / f"sim{suffix}"
    write_carmen(path, run.scans)
    log = read_carmen(path)
    assert set(log.messages) == {"ROBOTLASER1"}
    _assert_same_scans(log.scans, run.scans)
    assert log.scans[0].field_of_view == pytest.approx(2 * math.pi, abs=1e-9)
    assert log.skipped == ()


def test_180_degree_log_round_trips_as_flaser(tmp_path):
    run = _simulated("lms-200")
    path = tmp_path / "sim.clf"
    write_carmen(path, run.scans, robot_poses=run.truth.poses)
    log = read_carmen(path, max_range=get_sensor("lms-200").max_range)
    assert set(log.messages) == {"FLASER"}
    _assert_same_scans(log.scans, run.scans)
    np.testing.assert_allclose(log.robot_poses, run.truth.poses, atol=PRINT_PRECISION)


@pytest.mark.parametrize("sensor", ["lms-100", "urg-04lx"])
def test_a_symmetric_scan_wider_than_180_degrees_round_trips_as_robotlaser1(tmp_path, sensor):
    """FLASER carries no geometry and reads as 180 deg: a 270 deg scan written so came back
    squeezed into 180 deg."""
    run = _simulated(sensor)
    path = tmp_path / "sim.clf"
    write_carmen(path, run.scans)
    log = read_carmen(path)
    assert set(log.messages) == {"ROBOTLASER1"}
    _assert_same_scans(log.scans, run.scans)


def test_flaser_refuses_a_360_degree_scan(tmp_path):
    run = _simulated("ld-oem-1000")
    with pytest.raises(ValueError, match="FLASER cannot represent"):
        write_carmen(tmp_path / "x.clf", run.scans, message="FLASER")


def test_flaser_beam_angles_span_the_field_of_view(tmp_path):
    path = tmp_path / "three.clf"
    path.write_text("FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 5.0 host 0.1\n")
    scan = read_carmen(path).scans[0]
    np.testing.assert_allclose(np.degrees(scan.angles), [-90.0, 0.0, 90.0])
    wide = read_carmen(path, fov_deg=240.0).scans[0]
    np.testing.assert_allclose(np.degrees(wide.angles), [-120.0, 0.0, 120.0])


def test_intel_log_parses_whole(intel_log, intel_log_path):
    assert len(intel_log) == 13631
    assert intel_log.odometry.shape == (26915, 4)
    assert intel_log.scans[0].max_range == pytest.approx(81.83)
    assert len(intel_log.scans[0]) == 180
    assert intel_log.skipped == ()
    ranges = intel_log.scans.ranges_matrix()
    valid = np.stack([s.valid for s in intel_log.scans])
    np.testing.assert_array_equal(valid, ranges < 81.83)
    assert np.count_nonzero(ranges >= 81.83) == 68313
    assert len(intel_log.scans.time_reversals) == 631
    assert intel_log.times[0] == pytest.approx(976052857.337530, abs=1e-6)


def test_aces_log_parses_whole(aces_log):
    assert len(aces_log) == 7374
    assert aces_log.odometry.shape == (7375, 4)
    assert aces_log.scans[0].max_range == pytest.approx(50.0)
    assert np.count_nonzero(aces_log.scans.ranges_matrix() >= 50.0) == 11139
    assert not any(s.valid[s.ranges >= 50.0].any() for s in aces_log.scans)
    assert aces_log.scans.has_common_geometry
    np.testing.assert_array_equal(aces_log.scans[0].sensor_pose, np.zeros(3))


GOOD = "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 {t} host 0.0\n"
BAD_LINES = {
    "too few fields": "FLASER\n",
    "non-numeric": "FLASER 3 1.0 two 3.0 0 0 0 0 0 0 3.0 host 0.0\n",
    "wrong reading count": "FLASER 4 1.0 2.0 3.0 0 0 0 0 0 0 3.0 host 0.0\n",
    "non-finite pose": "FLASER 3 1.0 2.0 3.0 nan 0 0 0 0 0 3.0 host 0.0\n",
    "bad ROBOTLASER1": "ROBOTLASER1 0 0 6.28 0.1 50 0 0 3 1 2\n",
}


@pytest.mark.parametrize("case", sorted(BAD_LINES))
def test_malformed_line_strict_names_file_and_line(tmp_path, case):
    path = tmp_path / "bad.clf"
    path.write_text(GOOD.format(t=1.0) + GOOD.format(t=2.0) + BAD_LINES[case] + GOOD.format(t=4.0))
    with pytest.raises(FileFormatError, match=r"bad\.clf:3: malformed") as info:
        read_carmen(path)
    assert info.value.line == 3


@pytest.mark.parametrize("case", sorted(BAD_LINES))
def test_malformed_line_lenient_is_skipped_and_counted(tmp_path, case):
    path = tmp_path / "bad.clf"
    path.write_text(GOOD.format(t=1.0) + GOOD.format(t=2.0) + BAD_LINES[case] + GOOD.format(t=4.0))
    log = read_carmen(path, strict=False)
    assert len(log) == 3
    np.testing.assert_array_equal(log.times, [1.0, 2.0, 4.0])
    assert [s.line for s in log.skipped] == [3]


def _truncated_bz2(tmp_path, intel_log_path):
    data = intel_log_path.read_bytes()
    path = tmp_path / "truncated.clf.bz2"
    path.write_bytes(data[: len(data) // 3])
    return path


def test_truncated_bz2_strict_raises_naming_the_line(tmp_path, intel_log_path):
    path = _truncated_bz2(tmp_path, intel_log_path)
    with pytest.raises(FileFormatError, match=r"truncated\.clf\.bz2:\d+: compressed data ends"):
        read_carmen(path)


def test_truncated_bz2_lenient_keeps_what_was_read_and_reports_it(tmp_path, intel_log_path):
    path = _truncated_bz2(tmp_path, intel_log_path)
    log = read_carmen(path, strict=False)
    assert 1000 < len(log) < 13631
    assert any("compressed data ends" in s.reason for s in log.skipped)
    with bz2.open(intel_log_path, "rt") as full:
        first_lines = [next(full) for _ in range(5)]
    assert first_lines[0].startswith("#")


@pytest.mark.parametrize("strict", [True, False])
def test_empty_file_is_an_error_in_both_modes(tmp_path, strict):
    path = tmp_path / "empty.clf"
    path.write_text("")
    with pytest.raises(FileFormatError, match=r"empty\.clf: no laser scans"):
        read_carmen(path, strict=strict)


def test_missing_file_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_carmen(tmp_path / "nope.clf")


def test_time_reversals_are_flagged_not_dropped(tmp_path):
    path = tmp_path / "jitter.clf"
    path.write_text(GOOD.format(t=1.0) + GOOD.format(t=3.0) + GOOD.format(t=2.0))
    log = read_carmen(path)
    np.testing.assert_array_equal(log.times, [1.0, 3.0, 2.0])
    np.testing.assert_array_equal(log.scans.time_reversals, [2])


def test_no_return_is_written_as_max_range_and_read_back_invalid(tmp_path):
    run = _simulated("ld-oem-1000")
    path = tmp_path / "sim.clf"
    write_carmen(path, run.scans)
    tokens = next(
        line for line in path.read_text().splitlines() if line.startswith("ROBOT")
    ).split()
    n = int(tokens[8])
    readings = np.array(tokens[9 : 9 + n], dtype=float)
    first = run.scans[0]
    np.testing.assert_array_equal(readings[~first.valid], first.max_range)
