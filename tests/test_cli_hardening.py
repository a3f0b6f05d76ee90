"""The ``ladar`` command under hostile but fair use: outputs never lost, never over an input,
checked before the run; internal errors told from the user's; one line per problem."""

from __future__ import annotations

import bz2
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from ladar_core import cli
from ladar_core.io import read_carmen, read_tum, write_tum
from ladar_core.io.errors import atomic_output, check_outputs, open_text
from ladar_core.navigation.odometry import select_scans


def _ladar(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "ladar_core.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )


@pytest.fixture(scope="module")
def small_log(tmp_path_factory):
    """A simulated FLASER log of 60 scans (an LMS-200 at 5 Hz hovering in the ant room)."""
    log = tmp_path_factory.mktemp("log") / "small.clf"
    status = cli.main(
        [
            "simulate",
            "--scene",
            "ant",
            "--trajectory",
            "ant-hover",
            "--sensor",
            "lms-200",
            "--rate",
            "5",
            "-o",
            str(log),
        ]
    )
    assert status == 0
    return log


def _one_error_line(stderr: str, command: str) -> str:
    lines = [line for line in stderr.splitlines() if line.startswith(f"ladar {command}:")]
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr
    assert len(lines[0]) < 400
    return lines[0]


# Outputs over inputs --------------------------------------------------------------------------


@pytest.mark.parametrize("spelling", ["same", "dot-slash", "symlink", "hardlink", "bz2"])
def test_odometry_refuses_to_write_over_its_input(tmp_path, small_log, spelling):
    log = tmp_path / ("x.clf.bz2" if spelling == "bz2" else "x.clf")
    data = small_log.read_bytes()
    log.write_bytes(bz2.compress(data) if spelling == "bz2" else data)
    before = log.read_bytes()
    output = {
        "same": log.name,
        "dot-slash": f"./{log.name}",
        "symlink": "link.clf",
        "hardlink": "hard.clf",
        "bz2": log.name,
    }[spelling]
    if spelling == "symlink":
        (tmp_path / "link.clf").symlink_to(log)
    if spelling == "hardlink":
        os.link(log, tmp_path / "hard.clf")
    result = _ladar("odometry", log.name, "-o", output, cwd=tmp_path)
    assert result.returncode == 2
    assert "is the input" in _one_error_line(result.stderr, "odometry")
    assert log.read_bytes() == before


def test_simulate_refuses_truth_over_its_log_and_inputs(tmp_path):
    result = _ladar(
        "simulate", "--scene", "ant", "--trajectory", "ant-loop", "-o", "a.clf", "--truth",
        "a.clf", cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 2
    assert "are the same file" in _one_error_line(result.stderr, "simulate")
    assert not (tmp_path / "a.clf").exists()
    path = tmp_path / "path.csv"
    path.write_text("t,x,y,yaw\n0,10,10,0\n1,10.5,10,0\n")
    before = path.read_bytes()
    result = _ladar(
        "simulate", "--scene", "room100", "--trajectory", path, "-o", "o.clf", "--truth", path,
        cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 2
    assert "is the input" in _one_error_line(result.stderr, "simulate")
    assert path.read_bytes() == before


def test_output_directories_are_checked_before_the_run(tmp_path, small_log):
    result = _ladar("odometry", small_log, "-o", tmp_path / "nodir" / "x.tum")
    assert result.returncode == 2
    assert "does not exist" in _one_error_line(result.stderr, "odometry")
    # simulate checks the truth's directory before it writes the log: nothing is left behind
    result = _ladar(
        "simulate", "--scene", "ant", "--trajectory", "ant-loop", "-o", "a.clf", "--truth",
        "nodir/t.tum", cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 2
    assert "nodir" in _one_error_line(result.stderr, "simulate")
    assert not (tmp_path / "a.clf").exists()
    result = _ladar("odometry", small_log, "-o", tmp_path)
    assert result.returncode == 2
    assert "is a directory" in _one_error_line(result.stderr, "odometry")


def test_check_outputs_accepts_distinct_new_files(tmp_path, small_log):
    check_outputs([tmp_path / "a.tum", tmp_path / "b.tum", None], inputs=[small_log])
    with pytest.raises(ValueError, match="are the same file"):
        check_outputs([tmp_path / "a.tum", tmp_path / "sub" / ".." / "a.tum"])
    bag = tmp_path / "bag"
    bag.mkdir()
    with pytest.raises(ValueError, match="is the input"):
        check_outputs([bag / "metadata.yaml"], inputs=[bag])


# Written whole or not at all ------------------------------------------------------------------


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "est.tum"
    write_tum(path, [0.0, 1.0], np.zeros((2, 3)))
    before = path.read_bytes()
    with pytest.raises(RuntimeError, match="disk full"), open_text(path, "w") as handle:
        handle.write("half a line")
        raise RuntimeError("disk full")
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["est.tum"]


def test_atomic_output_keeps_a_symlink_and_the_umask(tmp_path):
    target = tmp_path / "real.tum"
    target.write_text("old\n")
    link = tmp_path / "link.tum"
    link.symlink_to(target)
    with atomic_output(link) as temporary:
        temporary.write_text("new\n")
    assert link.is_symlink()
    assert target.read_text() == "new\n"
    umask = os.umask(0)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask


def test_compressed_output_is_compressed(tmp_path):
    path = tmp_path / "est.tum.bz2"
    write_tum(path, [0.0, 1.0], np.zeros((2, 3)))
    assert path.read_bytes()[:3] == b"BZh"
    assert len(read_tum(path)) == 2


# Odometry's options ---------------------------------------------------------------------------


def test_a_rate_above_the_logs_uses_every_scan(tmp_path, small_log):
    times = 0.2 * np.arange(60)
    assert np.array_equal(select_scans(times, rate=101.0), np.arange(60))
    assert np.array_equal(select_scans(times, rate=1e9), np.arange(60))
    out = tmp_path / "o.tum"
    result = _ladar("odometry", small_log, "-o", out, "--rate", "101")
    assert result.returncode == 0, result.stderr
    assert len(read_tum(out)) == len(read_carmen(small_log))


@pytest.mark.data
def test_a_scan_period_on_a_log_with_jittery_stamps_runs(tmp_path, intel_log_path):
    # The Intel log's FLASER lines 2001-2200: its clock steps back and on by milliseconds, and a
    # speed taken over such a step would turn the scanner by more than a turn during a sweep.
    with bz2.open(intel_log_path, "rt") as handle:
        flaser = [line for line in handle if line.startswith("FLASER")][2000:2200]
    log = tmp_path / "mid.clf"
    log.write_text("".join(flaser))
    out = tmp_path / "o.tum"
    result = _ladar("odometry", log, "-o", out, "--scan-period", "0.05")
    assert result.returncode == 0, result.stderr
    estimate = read_tum(out)
    assert len(estimate) == 200
    assert np.all(np.isfinite(estimate.positions))


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        ("--seed", "-1", "argument --seed: expected a non-negative integer, got '-1'"),
        ("--seed", "x" * 10_000, "argument --seed: expected a non-negative integer"),
        ("--rate", "nan", "argument --rate: expected a positive number, got 'nan'"),
        ("--dropout", "1.5", "argument --dropout: expected a probability in [0, 1)"),
    ],
)
def test_bad_numbers_name_their_option_in_one_short_line(tmp_path, option, value, message):
    result = _ladar(
        "simulate", "--scene", "ant", "--trajectory", "ant-loop", "-o", "a.clf", option, value,
        cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 2
    last = result.stderr.strip().splitlines()[-1]
    assert message in last
    assert len(last) < 200


def test_bag_and_carmen_options_are_refused_where_they_do_not_apply(tmp_path, small_log):
    bag = tmp_path / "run.bag"
    bag.write_bytes(b"not read")
    result = _ladar("odometry", bag, "-o", tmp_path / "o.tum", "--fov-deg", "270")
    assert result.returncode == 2
    assert "--fov-deg applies to CARMEN logs only" in _one_error_line(result.stderr, "odometry")
    result = _ladar("odometry", small_log, "-o", tmp_path / "o.tum", "--order", "record")
    assert result.returncode == 2
    assert "--order applies to ROS bags only" in _one_error_line(result.stderr, "odometry")


# Evaluate's JSON ------------------------------------------------------------------------------


def test_evaluate_json_is_json_for_a_single_pose(tmp_path):
    truth = tmp_path / "truth.tum"
    write_tum(truth, np.arange(5.0), np.zeros((5, 3)))
    one = tmp_path / "one.tum"
    write_tum(one, [0.0], np.zeros((1, 3)))
    result = _ladar("evaluate", one, "--truth", truth, "--json")
    if result.returncode == 0:
        json.loads(result.stdout, parse_constant=pytest.fail)  # NaN, Infinity are not JSON
    else:
        assert result.returncode == 2
        _one_error_line(result.stderr, "evaluate")


def test_json_has_no_nan():
    report = {"a": float("nan"), "b": [1.0, np.float64("inf")], "c": {"d": 2}}
    assert cli._finite_or_null(report) == {"a": None, "b": [1.0, None], "c": {"d": 2}}


# Internal errors ------------------------------------------------------------------------------


def test_an_internal_error_is_reported_as_such(monkeypatch, capsys, small_log, tmp_path):
    def broken(*args, **kwargs):
        raise IndexError("index 7 is out of bounds")

    import ladar_core.navigation.odometry as odometry

    monkeypatch.setattr(odometry, "run_odometry", broken)  # the command imports it when it runs
    status = cli.main(["odometry", str(small_log), "-o", str(tmp_path / "o.tum")])
    err = capsys.readouterr().err
    assert status == cli.INTERNAL_ERROR == 3
    line = _one_error_line(err, "odometry")
    assert "internal error" in line
    assert "IndexError: index 7 is out of bounds" in line
    assert "--debug" in line
    assert not (tmp_path / "o.tum").exists()
    status = cli.main(["odometry", str(small_log), "-o", str(tmp_path / "o.tum"), "--debug"])
    err = capsys.readouterr().err
    assert status == 3
    assert "Traceback (most recent call last)" in err
    assert "in broken" in err


def test_a_user_error_is_not_an_internal_error(capsys, tmp_path):
    status = cli.main(["odometry", str(tmp_path / "missing.clf"), "-o", str(tmp_path / "o.tum")])
    assert status == 2
    line = _one_error_line(capsys.readouterr().err, "odometry")
    assert "internal" not in line
    assert "missing.clf" in line


def test_a_3d_scene_with_huge_coordinates_is_refused():
    from ladar_core.sim.scene3d import Scene3D, builtin_scene_3d

    room = builtin_scene_3d("room100")
    with pytest.raises(ValueError, match=r"coordinate of 1e\+200 m"):
        Scene3D(room.normals, room.offsets, room.boxes, [[0.0, 0.0, 1e200]], name="huge")


def test_evaluate_prints_na_for_what_a_one_pose_run_cannot_have(tmp_path):
    truth = tmp_path / "truth.tum"
    write_tum(truth, np.arange(5.0), np.zeros((5, 3)))
    one = tmp_path / "one.tum"
    write_tum(one, [0.0], np.zeros((1, 3)))
    result = _ladar("evaluate", one, "--truth", truth)
    assert result.returncode == 0, result.stderr
    assert "position_drift_m_per_min: n/a" in result.stdout


@pytest.mark.parametrize("text", ["[" * 100_000, "[1, 2]", '"a string"', "1" * 5000])
def test_json_files_that_are_no_object_are_one_line_errors(tmp_path, text):
    from ladar_core.io import FileFormatError
    from ladar_core.io.scene_json import read_scene
    from ladar_core.io.sensor_json import read_sensor

    path = tmp_path / "doc.json"
    path.write_text(text)
    for reader in (read_scene, read_sensor):
        with pytest.raises(FileFormatError, match=r"not valid JSON|expected a JSON object") as info:
            reader(path)
        assert str(path) in str(info.value)
        assert len(str(info.value).splitlines()) == 1
