"""The ``ladar`` command: ``simulate``, exit status and messages."""

from __future__ import annotations

import bz2
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from ladar_core.cli import main
from ladar_core.frames import relative
from ladar_core.io import (
    read_carmen,
    read_tum,
    write_carmen,
    write_scene,
    write_trajectory_csv,
    write_tum,
)
from ladar_core.scan import ScanSequence
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.scene3d import builtin_scene_3d
from ladar_core.sim.trajectory import trajectory_from_waypoints


def _simulate(*args) -> int:
    """``ladar simulate ARGS`` in this process; the exit status."""
    return main(["simulate", *map(str, args)])


def _ladar(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "ladar_core.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )


def _lms_log(tmp_path):
    """A simulated FLASER log of 750 scans (an LMS-200 hovering in the ant room)."""
    log = tmp_path / "lms.clf"
    status = _simulate(
        "--scene",
        "ant",
        "--trajectory",
        "ant-hover",
        "--sensor",
        "lms-200",
        "--noise",
        "0.01",
        "-o",
        log,
    )
    assert status == 0
    return log


def test_simulate_writes_robotlaser1_and_truth(tmp_path):
    out, truth = tmp_path / "sim.clf", tmp_path / "sim.tum"
    status = _simulate(
        "--scene",
        "ant",
        "--trajectory",
        "ant-loop",
        "--noise",
        "0.02",
        "--seed",
        "5",
        "-o",
        out,
        "--truth",
        truth,
    )
    assert status == 0
    log = read_carmen(out)
    tum = read_tum(truth)
    assert set(log.messages) == {"ROBOTLASER1"}
    assert len(log) == len(tum) > 500
    np.testing.assert_allclose(tum.times, log.times, atol=1e-6)
    assert len(log.scans[0]) == 720
    np.testing.assert_allclose(tum.poses_2d()[0], [2.5, 2.5, np.pi / 2], atol=1e-6)


def test_simulate_180_degree_sensor_writes_flaser_at_the_rate_asked(tmp_path):
    out = tmp_path / "lms.clf"
    status = _simulate(
        "--scene",
        "ant",
        "--trajectory",
        "ant-loop",
        "--sensor",
        "lms-200",
        "--rate",
        "5",
        "-o",
        out,
    )
    assert status == 0
    log = read_carmen(out)
    assert set(log.messages) == {"FLASER"}
    np.testing.assert_allclose(np.diff(log.times), 0.2, atol=1e-6)


def test_same_seed_same_log_other_seed_other_log(tmp_path):
    args = ["simulate", "--scene", "hallway", "--trajectory", "hallway-walk", "--noise", "0.02"]
    for name, seed in [("a", 1), ("b", 1), ("c", 2)]:
        assert main([*args, "--seed", str(seed), "-o", str(tmp_path / f"{name}.clf")]) == 0
    a, b, c = ((tmp_path / f"{n}.clf").read_text() for n in "abc")
    assert a == b
    assert a != c


def test_trajectory_from_csv_and_scene_from_json(tmp_path):
    path = tmp_path / "line.csv"
    write_trajectory_csv(path, trajectory_from_waypoints([(2, 2), (2, 10)], speed=0.5))
    write_scene(tmp_path / "ant.json", builtin_scene("ant"))
    out = tmp_path / "x.clf"
    assert (
        _simulate("--scene", tmp_path / "ant.json", "--trajectory", path, "--noise", "0", "-o", out)
        == 0
    )
    assert len(read_carmen(out)) == 160


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--scene", "nowhere", "--trajectory", "ant-loop"], "neither a built-in"),
        (["--scene", "hallway", "--trajectory", "ant-loop"], "within 0.000 m of a wall"),
        (["--scene", "ant", "--trajectory", "nope.csv"], "trajectory 'nope.csv'"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, args, message):
    result = _ladar("simulate", *args, "-o", tmp_path / "x.clf", cwd=tmp_path)
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


def test_malformed_scene_file_is_named_with_its_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": "ladar-scene",\n "version": 1,\n oops}\n')
    result = _ladar("simulate", "--scene", bad, "--trajectory", "ant-loop", "-o", tmp_path / "x")
    assert result.returncode == 2
    assert f"{bad}:3: not valid JSON" in result.stderr
    assert "Traceback" not in result.stderr


def test_console_script_is_installed():
    import shutil

    exe = shutil.which("ladar", path=str(__import__("pathlib").Path(sys.executable).parent))
    assert exe is not None
    result = subprocess.run([exe, "--version"], capture_output=True, text=True, check=False)
    assert result.returncode == 0
    assert result.stdout.startswith("ladar ")


def test_simulate_3d_profile_writes_full_attitude_truth(tmp_path):
    out, truth = tmp_path / "p3.clf", tmp_path / "p3.tum"
    status = _simulate(
        "--scene",
        "ant",
        "--trajectory",
        "profile3",
        "--mode",
        "3d",
        "--rate",
        "5",
        "--noise",
        "0.02",
        "-o",
        out,
        "--truth",
        truth,
    )
    assert status == 0
    log, tum = read_carmen(out), read_tum(truth)
    assert len(log) == len(tum) == 220  # 44 s at 5 Hz
    assert set(log.messages) == {"ROBOTLASER1"}
    np.testing.assert_allclose(tum.positions[0], [5.8, 7.0, 1.5], atol=1e-6)
    assert np.abs(tum.quaternions[:, :2]).max() > 1e-3  # roll and pitch are there
    assert tum.positions[:, 0].max() > 21.0  # into the hallway


def test_simulate_rejects_a_3d_scene_in_2d_mode(tmp_path):
    path = tmp_path / "ant3d.json"
    write_scene(path, builtin_scene_3d("ant"))
    result = _ladar("simulate", "--scene", path, "--trajectory", "ant-loop", "-o", tmp_path / "x")
    assert result.returncode == 2
    assert "is a 3D scene; simulate it with --mode 3d" in result.stderr
    ok = _ladar(
        "simulate",
        "--scene",
        path,
        "--trajectory",
        "ant-hover",
        "--mode",
        "3d",
        "-o",
        tmp_path / "y.clf",
    )
    assert ok.returncode == 0, ok.stderr


def test_odometry_writes_one_pose_per_scan_starting_at_identity(tmp_path):
    log = tmp_path / "sim.clf"
    assert (
        _simulate(
            "--scene",
            "ant",
            "--trajectory",
            "ant-loop",
            "--noise",
            "0.01",
            "--rate",
            "5",
            "-o",
            log,
            "--truth",
            tmp_path / "truth.tum",
        )
        == 0
    )
    out = tmp_path / "est.tum"
    result = _ladar("odometry", log, "-o", out)  # the sweep time comes from the log's PARAM
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""
    est, truth = read_tum(out), read_tum(tmp_path / "truth.tum")
    assert len(est) == len(truth)
    np.testing.assert_allclose(est.times, truth.times, atol=1e-6)
    np.testing.assert_array_equal(est.poses_2d()[0], 0.0)
    np.testing.assert_array_equal(est.quaternions[0], [0, 0, 0, 1])
    true_rel = relative(truth.poses_2d()[0], truth.poses_2d())
    assert np.hypot(*(est.poses_2d()[-1, :2] - true_rel[-1, :2])) < 0.05
    assert "matched with histogram" in result.stderr
    # The loop ends 2 m from its start: the keyframes of the way out are taken up again.
    assert re.search(r"[1-9]\d* revisits", result.stderr), result.stderr
    never = _ladar("odometry", log, "-o", tmp_path / "never.tum", "--revisit", "never")
    assert never.returncode == 0, never.stderr
    assert " 0 revisits" in never.stderr
    bad = _ladar("odometry", log, "-o", tmp_path / "bad.tum", "--revisit", "sometimes")
    assert bad.returncode == 2 and "--revisit" in bad.stderr


def test_odometry_with_loops_reports_them_and_keeps_one_pose_per_scan(tmp_path):
    log = tmp_path / "sim.clf"
    args = ("--scene", "ant", "--trajectory", "ant-loop", "--noise", "0.01", "--rate", "5")
    assert _simulate(*args, "-o", log, "--truth", tmp_path / "truth.tum") == 0
    out = tmp_path / "est.tum"
    result = _ladar("odometry", log, "-o", out, "--loops")
    assert result.returncode == 0, result.stderr
    found = re.search(
        r"loops: (\d+) matches tried between (\d+) nodes, (\d+) loop hypotheses, "
        r"(\d+) consistent, (\d+) kept by the pose graph",
        result.stderr,
    )
    assert found, result.stderr
    tried, nodes, hypotheses, consistent, kept = map(int, found.groups())
    assert tried > 0 and nodes > 10 and kept <= consistent <= hypotheses <= tried
    est, truth = read_tum(out), read_tum(tmp_path / "truth.tum")
    assert len(est) == len(truth)
    true_rel = relative(truth.poses_2d()[0], truth.poses_2d())
    assert np.hypot(*(est.poses_2d()[:, :2] - true_rel[:, :2]).T).max() < 0.1


def test_odometry_skips_bad_lines_and_says_so(tmp_path):
    log = _lms_log(tmp_path)
    lines = log.read_text().splitlines()
    lines[5] = lines[5][: len(lines[5]) // 2]
    lines.insert(9, "FLASER 3 1 2 three 0 0 0 0 0 0 1.0 host 0")
    log.write_text("\n".join(lines) + "\n")
    out = tmp_path / "est.tum"
    result = _ladar("odometry", log, "-o", out, "--method", "thesis")
    assert result.returncode == 0, result.stderr
    assert "skipped 2 bad line(s)" in result.stderr
    scans = sum(line.startswith("FLASER") for line in lines)
    assert len(read_tum(out)) == scans - 2  # the two bad lines


@pytest.mark.parametrize(
    ("content", "message"),
    [(None, "No such file"), ("", "no laser scans"), ("# only a comment\n", "no laser scans")],
)
def test_odometry_on_a_missing_or_empty_log_exits_2(tmp_path, content, message):
    log = tmp_path / "in.clf"
    if content is not None:
        log.write_text(content)
    result = _ladar("odometry", log, "-o", tmp_path / "out.tum")
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("method", ["icp", "icp-point", "thesis"])
def test_odometry_with_every_method_and_a_rate(tmp_path, method):
    log = tmp_path / "lms.clf"
    assert (
        _simulate(
            "--scene",
            "ant",
            "--trajectory",
            "ant-loop",
            "--sensor",
            "lms-200",
            "--noise",
            "0.01",
            "--rate",
            "10",
            "-o",
            log,
            "--truth",
            tmp_path / "truth.tum",
        )
        == 0
    )
    out = tmp_path / f"{method}.tum"
    result = _ladar("odometry", log, "-o", out, "--method", method, "--rate", "5")
    assert result.returncode == 0, result.stderr
    estimate, truth = read_tum(out), read_tum(tmp_path / "truth.tum")
    assert len(estimate) == len(truth)  # one pose per input scan, the skipped ones interpolated
    assert f"matched with {method}" in result.stderr
    true_rel = relative(truth.poses_2d()[0], truth.poses_2d())
    assert np.all(np.isfinite(estimate.poses_2d()))
    np.testing.assert_array_equal(estimate.poses_2d()[0], 0.0)
    drift = np.hypot(*(estimate.poses_2d()[100, :2] - true_rel[100, :2]))
    # Ten seconds in. Measured: ICP point-to-plane a few cm; point-to-point ICP and the thesis's
    # matcher without its filter 0.8 m (their known weaknesses, see chapter 3).
    assert drift < (0.1 if method == "icp" else 2.0)


def test_odometry_on_a_truncated_bz2_keeps_what_was_read_and_says_so(tmp_path):
    data = bz2.compress(_lms_log(tmp_path).read_bytes(), compresslevel=1)  # 100 kB blocks
    cut = tmp_path / "cut.clf.bz2"
    cut.write_bytes(data[: len(data) // 2])
    decoded = []
    with bz2.open(cut, "rt") as handle:
        try:
            decoded.extend(handle)
        except EOFError:
            pass
    complete = sum(line.startswith("FLASER") and line.endswith("\n") for line in decoded)
    out = tmp_path / "cut.tum"
    result = _ladar("odometry", cut, "-o", out, "--method", "thesis")
    assert result.returncode == 0, result.stderr
    assert "skipped 1 bad line(s)" in result.stderr
    assert "compressed data ends or is corrupt" in result.stderr
    assert "Traceback" not in result.stderr
    assert 100 < len(read_tum(out)) == complete < 750  # shortened, and said so


def test_odometry_on_a_bz2_truncated_before_any_scan_exits_2(tmp_path):
    data = bz2.compress(_lms_log(tmp_path).read_bytes(), compresslevel=1)
    cut = tmp_path / "cut.clf.bz2"
    cut.write_bytes(data[:1000])  # not even the first block
    result = _ladar("odometry", cut, "-o", tmp_path / "cut.tum")
    assert result.returncode == 2
    assert f"{cut}: no laser scans" in result.stderr
    assert "compressed data ends or is corrupt" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "cut.tum").exists()


def test_odometry_matches_backward_time_stamps_in_file_order_and_writes_them_sorted(tmp_path):
    log = _lms_log(tmp_path)
    lines = log.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("FLASER")) + 10
    a, b = lines[k].split(), lines[k + 1].split()
    a[-3], b[-3] = b[-3], a[-3]  # swap the ipc_timestamps of two consecutive scans
    lines[k], lines[k + 1] = " ".join(a), " ".join(b)
    log.write_text("\n".join(lines) + "\n")
    out, in_order = tmp_path / "est.tum", tmp_path / "in-order.tum"
    result = _ladar("odometry", log, "-o", out, "--method", "thesis")
    assert result.returncode == 0, result.stderr
    assert "1 scan(s) stamped earlier than the scan before them, 0 with the same stamp" in (
        result.stderr
    )
    estimate = read_tum(out)
    times = read_carmen(log).times
    np.testing.assert_allclose(estimate.times, np.sort(times), atol=1e-6)
    assert np.all(np.diff(estimate.times) > 0)  # what evo's --full_check asks
    # The rows are the scans' own poses: the swapped pair's rows change places, the rest not.
    lines[k], lines[k + 1] = lines[k + 1], lines[k]
    log.write_text("\n".join(lines) + "\n")
    assert _ladar("odometry", log, "-o", in_order, "--method", "thesis").returncode == 0
    reference = read_tum(in_order)
    assert not np.allclose(estimate.positions, reference.positions)
    j = int(np.flatnonzero(np.diff(times) < 0)[0])
    # Matching in file order differs from matching the swapped file only by the swap itself.
    assert np.abs(estimate.positions[:j] - reference.positions[:j]).max() < 1e-9
    # A sorted file is what errors along a run need: accepted.
    assert _ladar("evaluate", out, "--truth", out).returncode == 0


def test_evaluate_relations_with_bad_rows_strict_and_lenient(tmp_path):
    times = np.arange(10.0, 15.0)
    estimate = tmp_path / "est.tum"
    write_tum(estimate, times, np.column_stack([times - 10, 0 * times, 0 * times]))
    relations = tmp_path / "bad.relations"
    relations.write_text(
        "10 11 1 0 0 0 0 0\n"
        "10 12 2 0\n"
        "10 13 3 0 0 0 0 zero\n"
        "11 14 3 0 0 0 0 inf\n"
        "12 14 2.5 0 0 0 0 0\n"
    )
    strict = _ladar("evaluate", estimate, "--relations", relations)
    assert strict.returncode == 2
    assert f"{relations}:2: expected 8 fields, got 4" in strict.stderr
    assert "Traceback" not in strict.stderr and strict.stdout == ""
    lenient = _ladar("evaluate", estimate, "--relations", relations, "--lenient", "--json")
    assert lenient.returncode == 0, lenient.stderr
    assert "skipped 3 bad row(s)" in lenient.stderr
    assert "line 3: non-numeric field" in lenient.stderr
    assert "line 4: non-finite field" in lenient.stderr
    report = json.loads(lenient.stdout)
    assert report["all"]["relations"] == 2 and report["all"]["missing"] == 0
    assert report["all"]["translation_mean_m"] == pytest.approx(0.25, abs=1e-6)


@pytest.mark.parametrize(
    ("method", "extra", "message"),
    [
        ("icp", ["--filter", "5"], "matcher 'icp' has no setting 'filter_setting'"),
        ("histogram", ["--filter", "-3"], "filter_setting to be an integer in [0, 1000]"),
        ("nonsense", [], "invalid choice"),
    ],
)
def test_odometry_with_a_setting_its_matcher_does_not_take_exits_2(
    tmp_path, method, extra, message
):
    log = tmp_path / "in.clf"
    assert _simulate("--scene", "ant", "--trajectory", "ant-hover", "--rate", "2", "-o", log) == 0
    result = _ladar("odometry", log, "-o", tmp_path / "out.tum", "--method", method, *extra)
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out.tum").exists()


def test_odometry_summary_counts_unusable_matches_by_kind_of_failure(tmp_path):
    sim, log = tmp_path / "sim.clf", tmp_path / "blanked.clf"
    assert _simulate("--scene", "ant", "--trajectory", "ant-hover", "--rate", "2", "-o", sim) == 0
    scans = list(read_carmen(sim).scans)
    for k in (3, 4):  # no return at all: fewer valid returns than any matcher needs
        scans[k] = scans[k].with_ranges(np.full(len(scans[k]), np.nan))
    write_carmen(log, ScanSequence(scans))
    result = _ladar("odometry", log, "-o", tmp_path / "out.tum", "--method", "histogram")
    assert result.returncode == 0, result.stderr
    assert "2 unusable (2 x too-few-points)," in result.stderr
