"""Bad input to the readers, the metrics, the scenes and the simulator: a one-line error naming
the file and line (or the argument), or a counted skip; never a traceback from deep inside, a
silently wrong result or lost data."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ladar_core.evaluation.metrics import relation_closures, relation_errors, run_errors
from ladar_core.frames import relative
from ladar_core.io import FileFormatError, read_scene, read_trajectory_csv, read_tum, write_tum
from ladar_core.io.relations import Relations
from ladar_core.io.rosbag import read_rosbag_scans, write_rosbag_scans
from ladar_core.scan import Scan, ScanSequence
from ladar_core.sim.scene import MAX_COORDINATE, Scene2D, builtin_scene
from ladar_core.sim.scene3d import extrude
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run, simulate_run_3d
from ladar_core.sim.trajectory import Trajectory2D, Trajectory3D


def _one_line(exc: BaseException) -> str:
    """The message of ``exc``, checked to be one short line."""
    text = str(exc)
    assert "\n" not in text, text
    assert len(text) < 300, text
    return text


# --- ROS bags ------------------------------------------------------------------------------


def _write_bag(path, stamps, records, ranges=None, garbage=()):
    """A ROS 2 bag of 3-beam LaserScans on /scan: header stamps and record times in seconds;
    scan ``k`` reads ``ranges[k]`` on its first beam (default ``1 + k``); messages at the
    indices in ``garbage`` are bytes that do not deserialize."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    kind = "sensor_msgs/msg/LaserScan"
    with Writer(path, version=9) as writer:
        connection = writer.add_connection("/scan", kind, typestore=store)
        for k, (stamp, record) in enumerate(zip(stamps, records, strict=True)):
            if k in garbage:
                writer.write(connection, round(record * 1e9), b"\x00\x01\x00\x00" + b"\xff" * 7)
                continue
            seconds = math.floor(stamp)
            header = types["std_msgs/msg/Header"](
                stamp=types["builtin_interfaces/msg/Time"](
                    sec=int(seconds), nanosec=round((stamp - seconds) * 1e9)
                ),
                frame_id="laser",
            )
            first = 1.0 + k if ranges is None else ranges[k]
            message = types[kind](
                header=header,
                angle_min=-0.1,
                angle_max=0.1,
                angle_increment=0.1,
                time_increment=0.0,
                scan_time=0.025,
                range_min=0.1,
                range_max=100.0,
                ranges=np.array([first, 2.0, 3.0], dtype=np.float32),
                intensities=np.zeros(0, np.float32),
            )
            writer.write(connection, round(record * 1e9), store.serialize_cdr(message, kind))
    return path


def _first_ranges(scans) -> list[float]:
    return [float(s.ranges[0]) for s in scans]


def test_bag_scans_come_in_header_stamp_order_by_default(tmp_path):
    # 40 Hz scans recorded 0-0.25 s late: the record order swaps many of them.
    rng = np.random.default_rng(3)
    stamps = 100.0 + 0.025 * np.arange(200)
    records = stamps + rng.uniform(0.0, 0.25, stamps.size)
    bag = _write_bag(tmp_path / "late", stamps, records)
    scans, skipped = read_rosbag_scans(bag)
    assert skipped == () and len(scans) == 200
    np.testing.assert_allclose(scans.times, stamps, atol=1e-6)
    assert _first_ranges(scans) == [1.0 + k for k in range(200)]
    assert len(scans.time_reversals) == 0
    same, _ = read_rosbag_scans(bag, order="stamp")
    np.testing.assert_array_equal(same.times, scans.times)
    # order="record": the bag's order, stamped with the record times.
    by_record, _ = read_rosbag_scans(bag, order="record")
    swapped = np.argsort(records, kind="stable")
    assert _first_ranges(by_record) == [1.0 + k for k in swapped]
    np.testing.assert_allclose(by_record.times, np.sort(records), atol=1e-6)
    assert np.all(np.diff(by_record.times) >= 0)


def test_scans_with_the_same_stamp_keep_the_record_order(tmp_path):
    bag = _write_bag(tmp_path / "ties", [5.0, 3.0, 3.0, 4.0], [1.0, 2.0, 3.0, 4.0])
    scans, _ = read_rosbag_scans(bag)
    assert _first_ranges(scans) == [2.0, 3.0, 4.0, 1.0]
    np.testing.assert_array_equal(scans.times, [3.0, 3.0, 4.0, 5.0])


def test_skipped_messages_keep_their_index_in_the_bag(tmp_path):
    bag = _write_bag(tmp_path / "skip", [4.0, 3.0, 2.0, 1.0], [1.0, 2.0, 3.0, 4.0], garbage={1})
    scans, skipped = read_rosbag_scans(bag, strict=False)
    assert _first_ranges(scans) == [4.0, 3.0, 1.0]
    assert [s.line for s in skipped] == [2]
    assert "cannot be deserialized" in skipped[0].reason
    with pytest.raises(FileFormatError) as caught:
        read_rosbag_scans(bag)
    assert caught.value.line == 2 and str(bag) in _one_line(caught.value)


@pytest.mark.parametrize("stamp", [0.0, 7.5])
def test_constant_header_stamps_are_refused_unless_ordered_by_record(tmp_path, stamp):
    bag = _write_bag(tmp_path / "flat", [stamp] * 3, [10.0, 10.1, 10.2])
    with pytest.raises(FileFormatError) as caught:
        read_rosbag_scans(bag)
    message = _one_line(caught.value)
    assert message.startswith(f"{bag}: ") and "'/scan'" in message
    assert "order='record'" in message
    scans, _ = read_rosbag_scans(bag, order="record", strict=False)
    np.testing.assert_allclose(scans.times, [10.0, 10.1, 10.2], atol=1e-9)
    assert _first_ranges(scans) == [1.0, 2.0, 3.0]


def test_one_scan_stamped_zero_is_fine(tmp_path):
    (scan,), _ = read_rosbag_scans(_write_bag(tmp_path / "one", [0.0], [1.0]))
    assert scan.time == 0.0


def test_a_ros1_bag_of_constant_stamps(tmp_path):
    scan = Scan(ranges=np.ones(5), angles=np.linspace(-0.2, 0.2, 5), time=0.0, max_range=10.0)
    bag = tmp_path / "flat.bag"
    write_rosbag_scans(bag, ScanSequence([scan] * 3), ros=1)
    with pytest.raises(FileFormatError, match=r"header stamps of all 3 scans are 0 s"):
        read_rosbag_scans(bag)
    # write_rosbag_scans records each message at its stamp: no time to order by at all.
    with pytest.raises(FileFormatError, match=r"record times of all 3 scans are the same"):
        read_rosbag_scans(bag, order="record")


def test_an_unknown_order_is_a_value_error(tmp_path):
    bag = _write_bag(tmp_path / "b", [1.0, 2.0], [1.0, 2.0])
    with pytest.raises(ValueError, match=r"Expected order 'stamp' or 'record', got 'time'"):
        read_rosbag_scans(bag, order="time")


@pytest.mark.parametrize(
    ("damage", "line", "says"),
    [
        ("truncate", 13, "not valid YAML"),  # where the parser missed the colon
        ("flow", 3, "not valid YAML"),
        ("keys", None, "rosbag2_bagfile_information"),
        ("version", None, "'version'"),
    ],
)
def test_a_broken_metadata_yaml_is_one_line(tmp_path, damage, line, says):
    bag = _write_bag(tmp_path / "meta", [1.0, 2.0], [1.0, 2.0])
    metadata = bag / "metadata.yaml"
    text = metadata.read_text()
    if damage == "truncate":
        lines = text.splitlines(keepends=True)
        metadata.write_text("".join(lines[:11]) + lines[11].split(":")[0].rstrip() + "\n")
    elif damage == "flow":
        metadata.write_text("rosbag2_bagfile_information:\n  version: [\n")
    elif damage == "keys":
        metadata.write_text("foo: 1\n")
    else:
        metadata.write_text(
            "\n".join(row for row in text.splitlines() if not row.startswith("  version:"))
        )
    with pytest.raises(FileFormatError) as caught:
        read_rosbag_scans(bag)
    message = _one_line(caught.value)
    assert caught.value.path == str(metadata) and caught.value.line == line
    assert says in message


def test_a_bag_of_only_malformed_messages_says_how_many_were_skipped(tmp_path):
    bag = _write_bag(tmp_path / "bad", [1.0, 2.0, 3.0], [1.0, 2.0, 3.0], garbage={0, 1, 2})
    with pytest.raises(FileFormatError) as caught:
        read_rosbag_scans(bag, strict=False)
    message = _one_line(caught.value)
    assert "all 3 message(s) on LaserScan topic '/scan' are malformed and were skipped" in message
    assert "; message 1: cannot be deserialized (unpack_from requires" in message
    with pytest.raises(FileFormatError) as caught:
        read_rosbag_scans(bag)
    assert caught.value.line == 1


# --- TUM and evaluate ----------------------------------------------------------------------


def test_write_tum_sorts_by_time_only_when_asked(tmp_path):
    times = [2.0, 1.0, 1.0, 0.0]
    poses = [[2.0, 0, 0], [1.0, 0, 0], [1.5, 0, 0], [0.0, 0, 0]]
    write_tum(tmp_path / "given.tum", times, poses)
    write_tum(tmp_path / "sorted.tum", times, poses, sort=True)
    given, ordered = read_tum(tmp_path / "given.tum"), read_tum(tmp_path / "sorted.tum")
    np.testing.assert_array_equal(given.times, times)
    np.testing.assert_array_equal(ordered.times, [0.0, 1.0, 1.0, 2.0])
    np.testing.assert_array_equal(ordered.positions[:, 0], [0.0, 1.0, 1.5, 2.0])


def test_a_run_of_one_pose_summarises_without_nan():
    summary = run_errors([5.0], [[1.0, 2.0, 0.0]], [0.0, 10.0], [[0, 0, 0], [1, 0, 0]]).summary()
    json.dumps(summary, allow_nan=False)
    assert summary["poses"] == 1 and summary["rpe_1s_pairs"] == 0
    assert summary["position_drift_m_per_min"] is None
    assert summary["rpe_1s_translation_mean_m"] is None
    assert summary["final_position_m"] == 0.0


def _relations(pairs, times, truth) -> Relations:
    t1 = np.array([times[i] for i, _ in pairs])
    t2 = np.array([times[j] for _, j in pairs])
    motion = np.array([relative(truth[i], truth[j]) for i, j in pairs])
    return Relations(t1=t1, t2=t2, motion=motion)


def test_relations_none_within_the_span_summarise_without_nan():
    times = np.arange(5.0)
    truth = np.column_stack([times, np.zeros(5), np.zeros(5)])
    errors = relation_errors(times, truth, _relations([(0, 3), (1, 4)], times, truth))
    short = errors.within(1.0).summary()
    report = {
        "all": errors.summary(),
        "short": short,
        "triangles": relation_closures(_relations([(0, 3)], times, truth)).summary(),
    }
    json.dumps(report, allow_nan=False)
    assert short["relations"] == 0 and short["translation_mean_m"] is None
    assert report["triangles"]["relations"] == 0
    assert report["all"]["relations"] == 2


def test_an_estimate_repeating_a_stamp_with_another_pose_is_refused():
    times = np.array([0.0, 1.0, 2.0, 2.0, 3.0, 3.0, 3.0])
    poses = np.zeros((7, 3))
    poses[:, 0] = [0, 1, 2, 2.5, 3, 3, 3.5]
    truth = np.column_stack([np.arange(4.0), np.zeros(4), np.zeros(4)])
    relations = _relations([(0, 2), (1, 3)], np.arange(4.0), truth)
    with pytest.raises(ValueError) as caught:
        relation_errors(times, poses, relations)
    message = _one_line(caught.value)
    assert "2 time stamp(s) repeated with different poses" in message
    assert "the first 2.000000 s (2 rows)" in message
    # The same with the rows in another order: refused alike, never a different result.
    with pytest.raises(ValueError, match=r"the first 3\.000000 s"):
        relation_errors(times[::-1], poses[::-1], relations)
    with pytest.raises(ValueError, match="the estimate has 2 time stamp"):
        run_errors(times, poses, np.arange(4.0), truth)


def test_identical_repeated_rows_count_once():
    times = np.array([0.0, 1.0, 1.0, 2.0, 3.0])
    poses = np.column_stack([[0, 1.1, 1.1, 2, 3], np.zeros(5), np.zeros(5)])
    truth_times = np.arange(4.0)
    truth = np.column_stack([truth_times, np.zeros(4), np.zeros(4)])
    relations = _relations([(0, 1), (1, 3)], truth_times, truth)
    once = np.array([0, 1, 3, 4])
    a = relation_errors(times, poses, relations)
    b = relation_errors(times[once], poses[once], relations)
    np.testing.assert_array_equal(a.translation, b.translation)
    run = run_errors(times, poses, truth_times, truth)
    np.testing.assert_array_equal(run.times, times[once])
    assert run.summary() == run_errors(times[once], poses[once], truth_times, truth).summary()


def test_a_truth_repeating_a_stamp_is_named():
    with pytest.raises(ValueError, match=r"the truth has 1 time stamp\(s\) repeated.*1\.000000"):
        run_errors([0.0, 1.0], np.zeros((2, 3)), [0.0, 1.0, 1.0], [[0, 0, 0], [1, 0, 0], [2, 0, 0]])


def test_a_truth_not_covering_the_estimate_states_both_spans():
    times = np.round(0.1 * np.arange(1000), 6)  # 0.0 - 99.9 s
    poses = np.column_stack([times, np.zeros(1000), np.zeros(1000)])
    truth_times = 10.0 * np.arange(10)  # 0 - 90 s, every 10 s
    truth = np.column_stack([truth_times, np.zeros(10), np.zeros(10)])
    with pytest.raises(ValueError) as caught:
        run_errors(times, poses, truth_times, truth)
    message = _one_line(caught.value)
    assert "the estimate (1000 poses, 0.000000-99.900000 s)" in message
    assert "the truth (10 poses, 0.000000-90.000000 s)" in message
    assert "99 estimate stamps have no truth (0 before it, 99 after it)" in message
    with pytest.raises(ValueError, match=r"\(5 before it, 0 after it\)"):
        run_errors(times[:900], poses[:900], truth_times + 0.45, truth)


def test_interpolating_outside_a_trajectory_counts_the_times_outside():
    trajectory = Trajectory2D([0.0, 1.0], [[0, 0, 0], [1, 0, 0]], name="truth")
    with pytest.raises(ValueError) as caught:
        trajectory.interpolate([0.5, 1.0, 1.5, 2.0])
    message = _one_line(caught.value)
    assert message.startswith("2 of 4 times (1.500000-2.000000 s; all 0.500000-2.000000 s)")
    assert "trajectory 'truth' (0.000000-1.000000 s)" in message


def test_a_trajectory_names_itself_when_its_stamps_do_not_increase():
    with pytest.raises(ValueError, match=r"trajectory 'walk': time stamps must increase: t\[1\]"):
        Trajectory2D([0.0, 0.0], np.zeros((2, 3)), name="walk")


# --- trajectory CSV ------------------------------------------------------------------------


def test_a_csv_without_yaw_names_the_columns_found_and_expected(tmp_path):
    path = tmp_path / "noyaw.csv"
    path.write_text("# a comment\nT,x,y,z\n0,1,2,3\n")
    with pytest.raises(FileFormatError) as caught:
        read_trajectory_csv(path)
    message = _one_line(caught.value)
    assert message.startswith(f"{path}:2: expected a header with columns")
    assert "found 'T', 'x', 'y', 'z' (no yaw)" in message
    for name in ("time", "psi", "heading", "yaw_deg"):
        assert name in message


@pytest.mark.parametrize(
    ("text", "where", "says"),
    [
        ("t,x,y,yaw\n0,1,2,0\n1,nan,2,0\n", 3, "non-finite field (x)"),
        ("t,x,y,yaw_deg\n0,1,2,0\n\n1,1,2,inf\n", 4, "non-finite field (yaw_deg)"),
        ("time,x,y,yaw\n0,1,2,0\n2,1,2,0\n1,1,2,0\n", 4, "1.000000 s after 2.000000 s"),
        ("t,x,y,yaw\n0,1,2,0\n0,1,2,0\n", 3, "0.000000 s after 0.000000 s"),
    ],
)
def test_bad_csv_rows_name_the_line(tmp_path, text, where, says):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(FileFormatError) as caught:
        read_trajectory_csv(path)
    assert caught.value.line == where and says in _one_line(caught.value)


# --- huge scene coordinates ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("segments", "circles", "says"),
    [
        ([[[0, 0], [1e308, 1e308]]], [], "segment 0 has a coordinate of 1e+308 m"),
        ([[[0, 0], [1, 0]], [[0, -2e6], [1, 0]]], [], "segment 1 has a coordinate of 2e+06 m"),
        ([[[0, 0], [1, 0]]], [[5, 5, 1e200]], "circle 0 has a coordinate or radius of 1e+200"),
        ([[[0, 0], [1, 0]]], [[5, 5, 1], [-3e6, 0, 1]], "circle 1 has a coordinate or radius"),
    ],
)
def test_scenes_beyond_the_coordinate_limit_are_refused(segments, circles, says):
    with pytest.raises(ValueError) as caught:
        Scene2D(segments, circles=circles, name="big")
    message = _one_line(caught.value)
    assert message.startswith("scene 'big': ") and says in message and "1e+06 m" in message


def test_a_scene_at_the_coordinate_limit_still_casts():
    from ladar_core.sim.raycast import cast_rays

    limit = MAX_COORDINATE
    scene = Scene2D([[[-limit, 5.0], [limit, 5.0]]], circles=[[0.0, -limit + 1.0, limit - 3.0]])
    np.testing.assert_allclose(cast_rays(scene, [0.0, 0.0], [math.pi / 2, -math.pi / 2]), [5, 2])


def test_a_scene_file_with_huge_coordinates_names_the_file(tmp_path):
    doc = builtin_scene("room100").to_dict()
    doc["segments"].append({"start": [0, 0], "end": [1e308, 1e308], "name": "far"})
    path = tmp_path / "huge.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(FileFormatError) as caught:
        read_scene(path)
    message = _one_line(caught.value)
    assert message.startswith(f"{path}: scene 'room100': segment 2 has a coordinate")


# --- a trajectory of 1e9 s -----------------------------------------------------------------


def test_a_run_too_long_to_simulate_is_refused_before_allocating():
    long = Trajectory2D([0.0, 1e9], [[10, 10, 0], [11, 10, 0]], name="long")
    sensor = get_sensor("ld-oem-1000")
    with pytest.raises(ValueError) as caught:
        simulate_run(builtin_scene("room100"), long, sensor, rng=np.random.default_rng(0))
    message = _one_line(caught.value)
    assert "would simulate 10,000,000,000 scans of 720 beams at 10 Hz" in message
    assert "7.2e+05 GB" in message and "lower the rate or shorten the trajectory" in message
    flight = Trajectory3D([0.0, 1e9], [[10, 10, 1], [11, 10, 1]], np.zeros((2, 3)), name="fly")
    with pytest.raises(ValueError, match=r"'fly' \(1e\+09 s\) would simulate 1"):
        simulate_run_3d(extrude(builtin_scene("room100")), flight, sensor, rate=1e-3, noise_sigma=0)


def test_the_simulation_limit_is_on_scans_times_beams(monkeypatch):
    from ladar_core.sim import simulate

    sensor = get_sensor("ld-oem-1000")  # 720 beams at 10 Hz
    walk = Trajectory2D([0.0, 2.0], [[10, 10, 0], [11, 10, 0]])
    monkeypatch.setattr(simulate, "MAX_SIMULATED_RANGES", 720 * 20)
    run = simulate_run(builtin_scene("room100"), walk, sensor, noise_sigma=0.0)
    assert len(run.scans) == 20
    with pytest.raises(ValueError, match="would simulate 30 scans"):
        longer = Trajectory2D([0.0, 3.0], [[10, 10, 0], [11, 10, 0]])
        simulate_run(builtin_scene("room100"), longer, sensor, noise_sigma=0.0)
    monkeypatch.setattr(simulate, "MAX_SIMULATED_RANGES", 720 * 20 - 1)
    with pytest.raises(ValueError, match="would simulate 20 scans"):
        simulate_run(builtin_scene("room100"), walk, sensor, noise_sigma=0.0)
    assert len(simulate_run(builtin_scene("room100"), walk, sensor, rate=5.0, noise_sigma=0).scans)


def test_ladar_simulate_of_a_1e9_s_trajectory_exits_2(tmp_path):
    csv_path = tmp_path / "t.csv"
    csv_path.write_text("t,x,y,yaw\n0,10,10,0\n1e9,11,10,0\n")
    result = subprocess.run(
        [
            *(sys.executable, "-m", "ladar_core.cli", "simulate", "--scene", "room100"),
            *("--trajectory", str(csv_path), "-o", str(tmp_path / "o.clf")),
        ],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr and "would simulate" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
