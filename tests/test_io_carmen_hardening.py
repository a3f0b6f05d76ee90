"""CARMEN reader hardening: "no return" decided per sensor and robust to stray readings, one bad
line one skipped line (whatever its kind), a byte-order mark, short messages naming file and line.
"""

from __future__ import annotations

import bz2
import dataclasses
import gzip
import math
import zlib

import numpy as np
import pytest

from ladar_core.io import FileFormatError, read_carmen, write_carmen
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run
from ladar_core.sim.trajectory import builtin_trajectory

INTEL_NO_RETURN = 81.83


def flaser(readings, t, pose=(0, 0, 0, 0, 0, 0)) -> str:
    values = " ".join(str(r) for r in readings)
    poses = " ".join(str(v) for v in pose)
    return f"FLASER {len(readings)} {values} {poses} {t} host 0.0\n"


def robotlaser(readings, t, *, start=-1.5, fov=3.0, resolution=0.1, max_range=4.0) -> str:
    values = " ".join(str(r) for r in readings)
    geometry = f"0 {start} {fov} {resolution} {max_range} 0.01 0"
    return f"ROBOTLASER1 {geometry} {len(readings)} {values} 0 {'0 ' * 11}{t} host 0.0\n"


GOOD = [flaser([1.0, 2.0, 3.0], t) for t in (1.0, 2.0, 4.0)]


def _write(tmp_path, lines, name="log.clf"):
    path = tmp_path / name
    path.write_text("".join(lines), encoding="utf-8")
    return path


def _valid(log) -> np.ndarray:
    return np.stack([s.valid for s in log.scans])


def _assert_short_message(info, path, line):
    message = str(info.value)
    assert info.value.path == str(path)
    assert info.value.line == line
    assert message.startswith(f"{path}:{line}: ")
    assert len(message) < 300


# --- The head of the Intel log (its first 20 FLASER lines with the lines around them) ----------


@pytest.fixture(scope="module")
def intel_head(intel_log_path) -> list[str]:
    lines, scans = [], 0
    with bz2.open(intel_log_path, "rt") as log:
        for line in log:
            scans += line.startswith("FLASER")
            if scans > 20:
                break
            lines.append(line)
    return lines


def _with_strays(lines, flaser_index, positions, value="99.0") -> list[str]:
    """``lines`` with the readings at ``positions`` of the ``flaser_index``-th FLASER line set."""
    out, k = [], 0
    for line in lines:
        if line.startswith("FLASER"):
            if k == flaser_index:
                tokens = line.split()
                for i in positions:
                    tokens[2 + i] = value
                line = " ".join(tokens) + "\n"
            k += 1
        out.append(line)
    return out


# --- 1. "No return" per sensor, robust to stray readings -----------------------------------------


@pytest.mark.data
def test_real_logs_record_their_no_return_decision(intel_log, aces_log):
    assert (intel_log.no_return, intel_log.no_return_source) == (
        INTEL_NO_RETURN,
        "saturation of the readings",
    )
    assert (aces_log.no_return, aces_log.no_return_source) == (50.0, "saturation of the readings")
    assert {s.max_range for s in intel_log.scans} == {INTEL_NO_RETURN}


@pytest.mark.data
def test_two_stray_readings_neither_move_nor_disable_no_return(tmp_path, intel_head):
    # The awk of the issue: two readings of the 11th FLASER line (fields 51 and 52) set to 99.0.
    clean = read_carmen(_write(tmp_path, intel_head, "clean.clf"))
    stray = read_carmen(_write(tmp_path, _with_strays(intel_head, 10, [48, 49]), "stray.clf"))
    assert clean.no_return == stray.no_return == INTEL_NO_RETURN
    assert stray.no_return_source == "saturation of the readings"
    assert stray.scans[10].ranges[48] == 99.0
    expected = _valid(clean).copy()
    expected[10, [48, 49]] = False  # the strays themselves are no return, nothing else changes
    np.testing.assert_array_equal(_valid(stray), expected)
    np.testing.assert_array_equal(_valid(clean), clean.scans.ranges_matrix() < INTEL_NO_RETURN)
    assert np.count_nonzero(~_valid(clean)) == 285  # the 81.83 m beams of the 20 scans


@pytest.mark.data
def test_strays_in_place_of_no_return_beams_give_the_same_valid_masks(tmp_path, intel_head):
    clean = read_carmen(_write(tmp_path, intel_head, "clean.clf"))
    k = next(i for i, s in enumerate(clean.scans) if np.count_nonzero(~s.valid) >= 2)
    positions = np.flatnonzero(~clean.scans[k].valid)[:2].tolist()
    stray = read_carmen(_write(tmp_path, _with_strays(intel_head, k, positions), "stray.clf"))
    np.testing.assert_array_equal(_valid(stray), _valid(clean))
    assert {s.max_range for s in stray.scans} == {INTEL_NO_RETURN}


@pytest.mark.data
def test_stray_readings_in_the_whole_intel_log_keep_its_masks(tmp_path, intel_log_path, intel_log):
    with bz2.open(intel_log_path, "rt") as log:
        lines = log.readlines()
    stray = read_carmen(_write(tmp_path, _with_strays(lines, 10, [48, 49]), "stray.clf"))
    assert stray.no_return == INTEL_NO_RETURN
    expected = _valid(intel_log).copy()
    expected[10, [48, 49]] = False
    np.testing.assert_array_equal(_valid(stray), expected)


def test_no_return_is_one_value_for_all_flaser_lines(tmp_path):
    # The pile at 5.0 decides for the log: scan 3, without a 5.0 reading, has its 4.5 a return
    # and the 7.0 of scan 4 (a stray) is no return.
    lines = [flaser([1.0, 5.0, 5.0], 1.0), flaser([2.0, 5.0, 3.0], 2.0)]
    lines += [flaser([4.5, 2.0, 1.0], 3.0), flaser([5.0, 7.0, 1.0], 4.0)]
    log = read_carmen(_write(tmp_path, lines))
    assert (log.no_return, log.no_return_source) == (5.0, "saturation of the readings")
    assert {s.max_range for s in log.scans} == {5.0}
    np.testing.assert_array_equal(_valid(log), [[1, 0, 0], [1, 0, 1], [1, 1, 1], [0, 0, 1]])


def test_a_repeated_reading_below_many_others_is_not_a_saturation(tmp_path):
    lines = [flaser([1.0, 2.0, 3.0 + t, 4.0 + t], t) for t in range(4)]  # 1.0 and 2.0 repeat
    log = read_carmen(_write(tmp_path, lines))
    assert (log.no_return, log.no_return_source) == (math.inf, "none")
    assert _valid(log).all()


@pytest.mark.parametrize(
    "name",
    [
        "ladar_max_range",
        "robot_front_laser_max",
        "laser_front_laser_max_range",
        "simulator_frontlaser_maxrange",
    ],
)
def test_a_param_line_gives_the_flaser_maximum_range(tmp_path, name):
    # Without the PARAM the pile at 3.0 would be the saturation value.
    path = _write(tmp_path, [f"PARAM {name} 2.5 nohost 0\n", *GOOD])
    log = read_carmen(path)
    assert (log.no_return, log.no_return_source) == (2.5, f"PARAM {name}")
    np.testing.assert_array_equal(_valid(log), [[True, True, False]] * 3)


def test_our_param_comes_before_carmen_s_and_the_argument_before_both(tmp_path):
    params = ["PARAM robot_front_laser_max 1.5 nohost 0\n", "PARAM ladar_max_range 2.5 h 0\n"]
    path = _write(tmp_path, [*params, *GOOD])
    log = read_carmen(path)
    assert (log.no_return, log.no_return_source) == (2.5, "PARAM ladar_max_range")
    given = read_carmen(path, max_range=1.5)
    assert (given.no_return, given.no_return_source) == (1.5, "argument")
    np.testing.assert_array_equal(_valid(given), [[True, False, False]] * 3)


def test_robotlaser1_uses_its_own_maximum_range_unless_given_one(tmp_path):
    lines = ["PARAM ladar_max_range 2.5 h 0\n", robotlaser([1.0, 3.0, 3.0], 1.0, max_range=4.0)]
    log = read_carmen(_write(tmp_path, [*lines, *GOOD]))
    assert [s.max_range for s in log.scans] == [4.0, 2.5, 2.5, 2.5]
    assert (log.no_return, log.no_return_source) == (2.5, "PARAM ladar_max_range")
    only = read_carmen(_write(tmp_path, lines, "rl.clf"))
    assert (only.no_return, only.no_return_source) == (4.0, "ROBOTLASER1")
    given = read_carmen(_write(tmp_path, lines, "rl.clf"), max_range=2.0)
    assert given.scans[0].max_range == 2.0
    np.testing.assert_array_equal(given.scans[0].valid, [True, False, False])


def test_write_carmen_records_the_flaser_maximum_range(tmp_path):
    sensor = get_sensor("lms-200")
    trajectory = builtin_trajectory("ant-loop")
    trajectory = trajectory.resample(trajectory.times[trajectory.times <= 1.0])
    run = simulate_run(
        builtin_scene("ant"), trajectory, sensor, dropout=0.0, rng=np.random.default_rng(1)
    )
    path = tmp_path / "sim.clf"
    write_carmen(path, run.scans)
    assert f"PARAM ladar_max_range {sensor.max_range!r} ladar 0\n" in path.read_text()
    log = read_carmen(path)
    assert (log.no_return, log.no_return_source) == (sensor.max_range, "PARAM ladar_max_range")
    np.testing.assert_array_equal(_valid(log), _valid(run))


def test_write_carmen_writes_no_return_at_or_above_the_maximum_range(tmp_path):
    # 2.9999994 printed with 6 decimals rounds down to 2.999999, below the maximum range: the
    # no-return beams would become returns (and the saturation value 2.999999).
    scans = read_carmen(_write(tmp_path, GOOD)).scans
    odd = [dataclasses.replace(s, max_range=2.9999994, ranges=[1.0, 2.0, 5.0]) for s in scans]
    path = tmp_path / "odd.clf"
    write_carmen(path, odd)
    log = read_carmen(path)
    assert (log.no_return, log.no_return_source) == (2.9999994, "PARAM ladar_max_range")
    assert {s.max_range for s in log.scans} == {2.9999994}
    np.testing.assert_array_equal(_valid(log), [[True, True, False]] * 3)


# --- 2. One bad line is one skipped line ---------------------------------------------------------

BAD_PARAMS = {
    "nan period": "PARAM ladar_scan_period nan nohost 0\n",
    "negative period": "PARAM ladar_scan_period -0.1 nohost 0\n",
    "text period": "PARAM ladar_scan_period fast nohost 0\n",
    "no period": "PARAM ladar_scan_period\n",
    "nan range": "PARAM ladar_max_range nan nohost 0\n",
    "negative range": "PARAM robot_front_laser_max -2 nohost 0\n",
    "zero range": "PARAM ladar_max_range 0 nohost 0\n",
    "text range": "PARAM ladar_max_range far nohost 0\n",
}


@pytest.mark.parametrize("case", sorted(BAD_PARAMS))
def test_a_bad_param_line_is_skipped_and_its_value_never_applied(tmp_path, case):
    good = "PARAM ladar_scan_period 0.1 nohost 0\nPARAM ladar_max_range 2.5 nohost 0\n"
    path = _write(tmp_path, [good, GOOD[0], BAD_PARAMS[case], GOOD[1], GOOD[2]])
    log = read_carmen(path, strict=False)
    assert [s.line for s in log.skipped] == [4]
    assert log.skipped[0].reason.startswith("malformed PARAM line")
    assert {s.scan_period for s in log.scans} == {0.1}
    assert (log.no_return, log.no_return_source) == (2.5, "PARAM ladar_max_range")
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 4)


BAD_GEOMETRY = {
    "beams over 360 deg": robotlaser([1.0] * 180, 3.0, resolution=0.1),
    "huge start": robotlaser([1.0, 2.0, 3.0], 3.0, start=1e308),
    "start beyond a turn": robotlaser([1.0, 2.0, 3.0], 3.0, start=7.0),
    "beams not apart": robotlaser([1.0, 2.0, 3.0], 3.0, start=1.0, resolution=1e-300),
    "infinite resolution": robotlaser([1.0, 2.0, 3.0], 3.0, resolution="inf"),
    "absurd pose": flaser([1.0, 2.0, 3.0], 3.0, pose=(1e308, 1e308, 0.7, -1e308, -1e308, 0.1)),
    "absurd time": flaser([1.0, 2.0, 3.0], 1e300),
}


@pytest.mark.parametrize("case", sorted(BAD_GEOMETRY))
def test_impossible_geometry_is_one_skipped_line(tmp_path, case):
    path = _write(tmp_path, [GOOD[0], GOOD[1], BAD_GEOMETRY[case], GOOD[2]])
    log = read_carmen(path, strict=False)
    assert len(log) == 3
    np.testing.assert_array_equal(log.times, [1.0, 2.0, 4.0])
    assert [s.line for s in log.skipped] == [3]
    assert log.skipped[0].reason.startswith("malformed")
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 3)


def test_the_robotlaser1_span_reason_says_what_is_wrong(tmp_path):
    path = _write(tmp_path, [GOOD[0], BAD_GEOMETRY["beams over 360 deg"]])
    log = read_carmen(path, strict=False)
    assert "more than one revolution" in log.skipped[0].reason


@pytest.mark.parametrize("count", ["999999999999", "9" * 5000])
def test_an_absurd_reading_count_is_a_field_count_problem(tmp_path, count):
    path = _write(tmp_path, [GOOD[0], f"FLASER {count} 1.0 2.0\n", GOOD[1]])
    log = read_carmen(path, strict=False)
    assert len(log) == 2
    assert [s.line for s in log.skipped] == [2]
    assert "fields" in log.skipped[0].reason
    assert len(log.skipped[0].reason) < 200
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 2)


def _corrupt_gzip(tmp_path):
    path = tmp_path / "corrupt.clf.gz"
    data = bytearray(gzip.compress("".join(GOOD * 50).encode(), mtime=0))
    data[12:40] = bytes(28)  # zeroed deflate data: zlib.error, not an OSError
    path.write_bytes(bytes(data))
    with pytest.raises(zlib.error):
        gzip.decompress(bytes(data))
    return path


def test_corrupt_gzip_data_is_a_file_format_error(tmp_path):
    path = _corrupt_gzip(tmp_path)
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 1)
    with pytest.raises(FileFormatError, match=r"corrupt\.clf\.gz: no laser scans.*corrupt"):
        read_carmen(path, strict=False)


def test_bad_arguments_are_value_errors(tmp_path):
    path = _write(tmp_path, GOOD)
    for bad in ("far", [1.0], math.nan, -1.0):
        with pytest.raises(ValueError, match="max_range"):
            read_carmen(path, max_range=bad)
    with pytest.raises(ValueError, match="fov_deg"):
        read_carmen(path, fov_deg="wide")


# --- 3. A byte-order mark, and lines starting with non-ASCII or control characters --------------


@pytest.mark.parametrize("suffix", [".clf", ".clf.bz2", ".clf.gz"])
def test_a_utf8_bom_does_not_drop_the_first_scan(tmp_path, suffix):
    data = "".join(GOOD).encode()
    path = tmp_path / f"bom{suffix}"
    opener = {".clf": lambda b: b, ".clf.bz2": bz2.compress, ".clf.gz": gzip.compress}[suffix]
    path.write_bytes(opener(b"\xef\xbb\xbf" + data))
    log = read_carmen(path)
    assert len(log) == 3
    np.testing.assert_array_equal(log.line_numbers, [1, 2, 3])
    assert log.skipped == ()


@pytest.mark.data
def test_the_intel_head_with_a_bom_reads_as_without(tmp_path, intel_head):
    # The b.clf: the byte-order mark, then base20.clf (20 FLASER lines of the Intel log).
    base20 = [line for line in intel_head if line.startswith("FLASER")]
    plain = read_carmen(_write(tmp_path, base20, "base20.clf"))
    path = tmp_path / "b.clf"
    path.write_bytes(b"\xef\xbb\xbf" + "".join(base20).encode())
    log = read_carmen(path)
    assert len(log) == len(plain) == 20
    assert log.skipped == ()
    np.testing.assert_array_equal(log.line_numbers, np.arange(1, 21))
    np.testing.assert_array_equal(log.scans.ranges_matrix(), plain.scans.ranges_matrix())
    np.testing.assert_array_equal(_valid(log), _valid(plain))


MANGLED = {
    "bom mid-file": "\ufeffFLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 3.0 host 0.0\n",
    "nul": "\x00FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 3.0 host 0.0\n",
    "zero-width space": "FLA\u200bSER 3 1.0 2.0 3.0 0 0 0 0 0 0 3.0 host 0.0\n",
    "replacement char": "\ufffdODOM 0 0 0 0 0 0 3.0 host 0.0\n",
    "form feed": "\x0cjunk\n",
}


@pytest.mark.parametrize("case", sorted(MANGLED))
def test_a_line_starting_with_a_bad_character_is_a_skipped_line(tmp_path, case):
    path = _write(tmp_path, [GOOD[0], GOOD[1], MANGLED[case], GOOD[2]])
    log = read_carmen(path, strict=False)
    assert len(log) == 3
    assert [s.line for s in log.skipped] == [3]
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 3)


def test_a_mangled_laser_line_is_named_so(tmp_path):
    path = _write(tmp_path, [GOOD[0], MANGLED["zero-width space"]])
    reason = read_carmen(path, strict=False).skipped[0].reason
    assert "U+200B" in reason
    assert "FLASER" in reason


def test_unknown_ascii_messages_and_comments_are_still_ignored(tmp_path):
    lines = ["SYNC tag\n", "# a comment: é ü\n", "TRUEPOS 1 2 3 4 5 6 1.0 host 0\n", *GOOD]
    log = read_carmen(_write(tmp_path, lines))
    assert len(log) == 3
    assert log.skipped == ()


# --- 4. Messages: short, naming file and line ---------------------------------------------------


def test_a_huge_token_is_not_echoed(tmp_path):
    huge = "FLASER 3 1.0 " + "x" * 10_000_000 + " 3.0 0 0 0 0 0 0 3.0 host 0.0\n"
    path = _write(tmp_path, [GOOD[0], GOOD[1], huge], "big.clf")
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 3)
    assert "xxxx…" in str(info.value)
    log = read_carmen(path, strict=False)
    assert [s.line for s in log.skipped] == [3]
    assert len(log.skipped[0].reason) < 300


def test_a_huge_message_name_is_not_echoed(tmp_path):
    path = _write(tmp_path, [GOOD[0], "FLA" + "\u200b" * 5_000_000 + "SER 3\n"], "big.clf")
    with pytest.raises(FileFormatError) as info:
        read_carmen(path)
    _assert_short_message(info, path, 2)


def test_an_all_zero_log_reads_with_no_valid_beam(tmp_path):
    path = _write(tmp_path, [flaser([0.0] * 180, t) for t in (1.0, 2.0, 3.0)], "zeros.clf")
    log = read_carmen(path)
    assert len(log) == 3
    assert (log.no_return, log.no_return_source) == (math.inf, "none")
    assert not _valid(log).any()
    assert all(s.n_valid == 0 for s in log.scans)


def test_the_no_scans_message_stays_short(tmp_path):
    huge = "FLASER 3 1.0 " + "y" * 1_000_000 + " 3.0 0 0 0 0 0 0 3.0 host 0.0\n"
    path = _write(tmp_path, [huge], "none.clf")
    with pytest.raises(FileFormatError, match=r"none\.clf: no laser scans") as info:
        read_carmen(path, strict=False)
    assert len(str(info.value)) < 300
