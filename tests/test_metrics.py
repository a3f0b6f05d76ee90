"""The relation metric, errors along a run, and ``ladar evaluate``."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ladar_core.evaluation.metrics import (
    relation_closures,
    relation_errors,
    relation_trajectory,
    run_errors,
)
from ladar_core.frames import compose, relative
from ladar_core.io import FileFormatError, write_tum
from ladar_core.io.relations import read_relations


def _write_relations(path, rows):
    path.write_text("".join(" ".join(f"{v:.6f}" for v in row) + "\n" for row in rows))
    return path


def test_relation_metric_on_a_hand_made_case(tmp_path):
    times = np.array([10.0, 11.0, 12.0])
    truth = np.array([[0, 0, 0], [1, 0, math.pi / 2], [1, 1, math.pi / 2]], dtype=float)
    rows = [
        [
            times[i],
            times[j],
            *relative(truth[i], truth[j])[:2],
            0,
            0,
            0,
            relative(truth[i], truth[j])[2],
        ]
        for i, j in ((0, 1), (1, 2), (0, 2))
    ]
    relations = read_relations(_write_relations(tmp_path / "r.relations", rows))
    exact = relation_errors(times, truth, relations)
    np.testing.assert_allclose(exact.translation, 0.0, atol=1e-6)
    # An estimate whose last step is 10 cm too long and turned 0.1 rad too far.
    estimate = truth.copy()
    estimate[2] = compose(truth[1], [1.1, 0.0, 0.1])
    errors = relation_errors(times, estimate, relations)
    np.testing.assert_allclose(errors.translation, [0.0, 0.1, 0.1], atol=1e-6)
    np.testing.assert_allclose(errors.rotation, [0.0, 0.1, 0.1], atol=1e-6)
    summary = errors.summary()
    assert summary["relations"] == 3 and summary["missing"] == 0
    assert summary["translation_mean_m"] == pytest.approx(0.2 / 3, abs=1e-6)
    assert errors.within(1.5).summary()["relations"] == 2


def test_relations_with_unknown_stamps_are_counted_missing(tmp_path):
    rows = [[1.0, 2.0, 1, 0, 0, 0, 0, 0], [1.0, 9.0, 1, 0, 0, 0, 0, 0]]
    relations = read_relations(_write_relations(tmp_path / "r.relations", rows))
    errors = relation_errors([1.0, 2.0], [[0, 0, 0], [1, 0, 0]], relations)
    assert len(errors) == 1 and errors.missing == 1


def _relation_row(t1, t2, motion):
    return [t1, t2, motion[0], motion[1], 0, 0, 0, motion[2]]


def test_relation_closures_measure_how_far_the_reference_disagrees_with_itself(tmp_path):
    times = np.array([10.0, 11.0, 12.0, 13.0])
    truth = np.array([[0, 0, 0], [1, 0, 0.5], [1, 1, 1.5], [0, 2, 2.0]], dtype=float)
    true_motion = {(i, j): relative(truth[i], truth[j]) for i in range(4) for j in range(4)}
    # a -> c of the first triangle is off by (3 cm, 4 cm, 0.01 rad); the others are exact.
    off = compose(true_motion[0, 2], [0.03, 0.04, 0.01])
    pairs = [(0, 1), (1, 2), (2, 3), (1, 3), (0, 1)]  # (0, 1) twice: it counts once
    rows = [_relation_row(times[i], times[j], true_motion[i, j]) for i, j in pairs]
    rows.append(_relation_row(times[0], times[2], off))
    rows.append(_relation_row(times[3], times[0], true_motion[3, 0]))  # backwards: no triangle
    closures = relation_closures(read_relations(_write_relations(tmp_path / "r.relations", rows)))
    # Triangles: 0 -> 1 -> 2 closed by 0 -> 2, and 1 -> 2 -> 3 closed by 1 -> 3; also
    # 3 -> 0 -> 1 would need 3 -> 1, and 0 -> 2 -> 3 would need 0 -> 3: absent.
    assert len(closures) == 2
    np.testing.assert_allclose(np.sort(closures.translation), [0.0, 0.05], atol=1e-6)
    np.testing.assert_allclose(np.sort(closures.rotation), [0.0, 0.01], atol=1e-6)
    np.testing.assert_allclose(closures.span, [2.0, 2.0])
    exact = [_relation_row(times[i], times[j], true_motion[i, j]) for i, j in pairs[:4]]
    none = relation_closures(read_relations(_write_relations(tmp_path / "n.relations", exact)))
    assert len(none) == 1 and none.translation[0] == pytest.approx(0.0, abs=1e-6)
    lone = relation_closures(read_relations(_write_relations(tmp_path / "l.relations", rows[:1])))
    assert len(lone) == 0 and lone.summary()["relations"] == 0


def test_relation_trajectory_glues_the_relations_into_the_true_poses(tmp_path):
    rng = np.random.default_rng(7)
    n = 60
    times = 10.0 + np.arange(n)
    truth = np.zeros((n, 3))
    for k in range(1, n):
        truth[k] = compose(truth[k - 1], [0.3, 0.0, 0.1])  # a circle of about 3 m radius
    noise = rng.normal(scale=0.005, size=(n - 1, 3)) + np.array([0.0, 0.0, 0.005])
    steps = relative(truth[:-1], truth[1:]) + noise
    drifted = [truth[0]]
    for step in steps:
        drifted.append(compose(drifted[-1], step))
    drifted = np.array(drifted)
    pairs = [(k, k + 1) for k in range(n - 1) if k not in (25, 45)] + [(0, 59), (10, 40), (55, 20)]
    rows = [_relation_row(times[i], times[j], relative(truth[i], truth[j])) for i, j in pairs]
    relations = read_relations(_write_relations(tmp_path / "r.relations", rows))
    glued = relation_trajectory(times, drifted, relations)
    assert np.abs(drifted - truth)[:, :2].max() > 0.2
    assert np.abs(glued - truth)[:, :2].max() < 0.03
    assert relation_errors(times, glued, relations).summary()["translation_mean_m"] < 0.005
    with pytest.raises(ValueError, match="no relation joins"):
        relation_trajectory(times + 100.0, drifted, relations)
    with pytest.raises(ValueError, match="shape"):
        relation_trajectory(times, drifted[:-1], relations)


def test_the_metric_reproduces_the_published_wheel_odometry_numbers(intel_log, aces_log):
    from ladar_core.io import datasets

    expected = {"intel": (0.023, 1.50), "aces": (0.037, 0.87)}  # data README, spans <= 10 s
    for name, log in (("intel", intel_log), ("aces", aces_log)):
        relations = read_relations(datasets.fetch(f"radish/{name}.relations"))
        summary = relation_errors(log.times, log.robot_poses, relations).within(10.0).summary()
        assert summary["missing"] == 0
        assert summary["translation_mean_m"] == pytest.approx(expected[name][0], abs=0.0006)
        assert summary["rotation_mean_deg"] == pytest.approx(expected[name][1], abs=0.006)


@pytest.mark.parametrize(
    ("row", "reason"),
    [
        ("1 2 3\n", "expected 8 fields"),
        ("1 2 x 0 0 0 0 0\n", "non-numeric"),
        ("1 2 nan 0 0 0 0 0\n", "non-finite"),
    ],
)
def test_bad_relation_rows(tmp_path, row, reason):
    path = tmp_path / "bad.relations"
    path.write_text("1 2 0 0 0 0 0 0\n" + row + "3 4 0 0 0 0 0 0\n")
    with pytest.raises(FileFormatError, match=rf"bad\.relations:2: {reason}"):
        read_relations(path)
    lenient = read_relations(path, strict=False)
    assert len(lenient) == 2 and [s.line for s in lenient.skipped] == [2]


def test_the_relations_reader_lives_in_io_and_metrics_imports_no_io():
    import ast
    import inspect

    import ladar_core.evaluation.metrics as metrics
    import ladar_core.io as io

    assert (
        io.read_relations is read_relations and io.Relations.__module__ == "ladar_core.io.relations"
    )
    assert not hasattr(metrics, "read_relations") and not hasattr(metrics, "Relations")
    tree = ast.parse(inspect.getsource(metrics))
    imported = [
        ("." * node.level) + (node.module or "")
        for node in ast.walk(tree)
        if isinstance(node, ast.ImportFrom)
    ] + [
        alias.name
        for node in ast.walk(tree)
        if isinstance(node, ast.Import)
        for alias in node.names
    ]
    assert not [name for name in imported if name in ("..io", "ladar_core.io") or ".io." in name]


def test_run_errors_anchor_at_the_first_pose_and_measure_drift():
    times = np.arange(0.0, 60.01, 0.5)
    truth = np.column_stack([times, np.zeros_like(times), np.zeros_like(times)])
    offset = np.array([5.0, -3.0, 1.0])  # an estimate in another frame, with 1 mm/s of x drift
    estimate = compose(offset, np.column_stack([1.001 * times, 0 * times, 0 * times]))
    errors = run_errors(times, estimate, times, truth)
    summary = errors.summary()
    assert summary["final_x_m"] == pytest.approx(0.06, abs=1e-9)
    assert summary["position_drift_m_per_min"] == pytest.approx(0.06, abs=1e-9)
    assert summary["final_heading_deg"] == pytest.approx(0.0, abs=1e-9)
    assert summary["rpe_1s_translation_mean_m"] == pytest.approx(0.001, abs=1e-9)


def _evaluate(*args):
    return subprocess.run(
        [sys.executable, "-m", "ladar_core.cli", "evaluate", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
    )


def test_ladar_evaluate_with_relations_prints_json(tmp_path):
    times = np.array([10.0, 11.0, 12.0])
    poses = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], dtype=float)
    write_tum(tmp_path / "est.tum", times, poses)
    rows = [[10, 11, 1, 0, 0, 0, 0, 0], [10, 12, 2.5, 0, 0, 0, 0, 0]]
    rel = _write_relations(tmp_path / "r.relations", rows)
    result = _evaluate(tmp_path / "est.tum", "--relations", rel, "--max-dt", "1.5", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["all"]["translation_mean_m"] == pytest.approx(0.25, abs=1e-6)
    assert report["span_le_1.5s"]["relations"] == 1
    assert report["reference_triangles"]["relations"] == 0  # two relations make no triangle
    # With a third relation the triangle 10 -> 11 -> 12 against 10 -> 12 misses by 0.5 m.
    rows.append([11, 12, 1, 0, 0, 0, 0, 0])
    rel = _write_relations(tmp_path / "r3.relations", rows)
    result = _evaluate(tmp_path / "est.tum", "--relations", rel, "--json")
    triangles = json.loads(result.stdout)["reference_triangles"]
    assert triangles["relations"] == 1
    assert triangles["translation_mean_m"] == pytest.approx(0.5, abs=1e-6)
    text = _evaluate(tmp_path / "est.tum", "--relations", rel)
    assert text.returncode == 0 and "1 triangle of relations close to 0.5000" in text.stdout


def test_ladar_evaluate_against_a_truth(tmp_path):
    times = np.arange(0.0, 10.0, 0.1)
    truth = np.column_stack([times, 0 * times, 0 * times])
    write_tum(tmp_path / "truth.tum", times, truth)
    write_tum(tmp_path / "est.tum", times, truth * [1.01, 1, 1])
    result = _evaluate(tmp_path / "est.tum", "--truth", tmp_path / "truth.tum", "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["run"]["final_x_m"] == pytest.approx(0.099, abs=1e-5)


def test_ladar_evaluate_bad_relations_exit_2(tmp_path):
    write_tum(tmp_path / "est.tum", [1.0], [[0, 0, 0]])
    bad = tmp_path / "bad.relations"
    bad.write_text("1 2 3\n")
    result = _evaluate(tmp_path / "est.tum", "--relations", bad)
    assert result.returncode == 2
    assert "bad.relations:1: expected 8 fields" in result.stderr
    assert "Traceback" not in result.stderr
