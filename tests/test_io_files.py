"""TUM trajectories, trajectory CSV and scene JSON: round trips and malformed files."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.io import (
    FileFormatError,
    read_scene,
    read_trajectory_csv,
    read_tum,
    write_scene,
    write_trajectory_csv,
    write_tum,
)
from ladar_core.sim.scene import BUILTIN_SCENES, builtin_scene
from ladar_core.sim.trajectory import builtin_trajectory


def test_tum_round_trip_of_planar_poses(tmp_path):
    rng = np.random.default_rng(7)
    times = np.cumsum(rng.uniform(0.05, 0.2, 50)) + 976052857.0
    poses = np.column_stack([rng.normal(0, 10, (50, 2)), rng.uniform(-math.pi, math.pi, 50)])
    path = tmp_path / "est.tum"
    write_tum(path, times, poses)
    tum = read_tum(path)
    np.testing.assert_allclose(tum.times, times, atol=5e-7, rtol=0)
    np.testing.assert_allclose(tum.positions[:, :2], poses[:, :2], atol=5e-7)
    np.testing.assert_array_equal(tum.positions[:, 2], 0.0)
    np.testing.assert_allclose(tum.yaw, poses[:, 2], atol=2e-6)
    np.testing.assert_allclose(np.linalg.norm(tum.quaternions, axis=1), 1.0, atol=1e-12)


def test_tum_lines_have_the_documented_layout(tmp_path):
    path = tmp_path / "one.tum"
    write_tum(path, [12.5], [[1.0, 2.0, math.pi / 2]])
    fields = path.read_text().split()
    assert fields[:4] == ["12.500000", "1.000000", "2.000000", "0.000000"]
    qx, qy, qz, qw = map(float, fields[4:])
    assert (qx, qy) == (0.0, 0.0)
    assert qz == pytest.approx(math.sin(math.pi / 4), abs=1e-6)
    assert qw == pytest.approx(math.cos(math.pi / 4), abs=1e-6)


@pytest.mark.parametrize(
    ("line", "reason"),
    [
        ("1 2 3 4 0 0 0\n", "expected 8 fields"),
        ("1 2 3 4 0 0 zero 1\n", "non-numeric"),
        ("1 2 3 4 0 0 0 2\n", "quaternion of length"),
        ("1 2 nan 4 0 0 0 1\n", "non-finite"),
    ],
)
def test_malformed_tum_names_file_and_line(tmp_path, line, reason):
    path = tmp_path / "bad.tum"
    path.write_text("# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n" + line)
    with pytest.raises(FileFormatError, match=rf"bad\.tum:3: {reason}"):
        read_tum(path)


def test_empty_tum_is_an_error(tmp_path):
    path = tmp_path / "empty.tum"
    path.write_text("# nothing\n")
    with pytest.raises(FileFormatError, match="no poses"):
        read_tum(path)


def test_trajectory_csv_round_trip(tmp_path):
    trajectory = builtin_trajectory("ant-loop")
    path = tmp_path / "loop.csv"
    write_trajectory_csv(path, trajectory)
    back = read_trajectory_csv(path)
    np.testing.assert_allclose(back.times, trajectory.times, atol=5e-7)
    np.testing.assert_allclose(back.poses, trajectory.poses, atol=5e-7)
    assert back.name == "loop"


def test_trajectory_csv_accepts_degrees_and_any_column_order(tmp_path):
    path = tmp_path / "deg.csv"
    path.write_text("yaw_deg,t,x,y\n90,0,1,2\n180,1,2,2\n")
    trajectory = read_trajectory_csv(path)
    np.testing.assert_allclose(trajectory.poses[0], [1, 2, math.pi / 2])
    assert abs(trajectory.poses[1, 2]) == pytest.approx(math.pi)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("t,x,y\n0,1,2\n", r"bad\.csv:1: expected a header"),
        ("t,x,y,yaw\n0,1,2,0\n1,1,2\n", r"bad\.csv:3: expected 4 fields"),
        ("t,x,y,yaw\n0,1,2,0\n1,one,2,0\n", r"bad\.csv:3: non-numeric"),
        ("t,x,y,yaw\n0,1,2,0\n0,1,2,0\n", r"bad\.csv:3: time stamps must increase"),
        ("t,x,y,yaw\n", r"bad\.csv: no poses"),
        ("", r"bad\.csv: empty"),
    ],
)
def test_malformed_trajectory_csv(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(FileFormatError, match=match):
        read_trajectory_csv(path)


@pytest.mark.parametrize("name", sorted(BUILTIN_SCENES))
def test_every_builtin_scene_round_trips_through_json(tmp_path, name):
    scene = builtin_scene(name)
    path = tmp_path / f"{name}.json"
    write_scene(path, scene)
    back = read_scene(path)
    np.testing.assert_array_equal(back.segments, scene.segments)
    np.testing.assert_array_equal(back.circles, scene.circles)
    assert back.segment_names == scene.segment_names
    assert (back.name, back.description) == (scene.name, scene.description)


def test_scene_json_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{\n  "schema": "ladar-scene",\n  "version": 1,\n  "segments": [,]\n}\n')
    with pytest.raises(FileFormatError, match=r"bad\.json:4: not valid JSON"):
        read_scene(path)


@pytest.mark.parametrize(
    ("doc", "match"),
    [
        ('{"version": 1}', "not a 'ladar-scene' document"),
        ('{"schema": "ladar-scene", "version": 99, "segments": []}', "unsupported scene version"),
        ('{"schema": "ladar-scene", "version": 1, "segments": [{"start": [0, 0]}]}', "malformed"),
        (
            '{"schema": "ladar-scene", "version": 1, '
            '"segments": [{"start": [0, 0], "end": [0, 0]}]}',
            "zero length",
        ),
        ('{"schema": "ladar-scene", "version": 1, "segments": []}', "at least one"),
    ],
)
def test_invalid_scene_documents(tmp_path, doc, match):
    path = tmp_path / "scene.json"
    path.write_text(doc)
    with pytest.raises(FileFormatError, match=match):
        read_scene(path)
