"""Tests for ladar_core.sim.scene: validation, serialisation, distances and the built-in layouts."""

import json
import math

import numpy as np
import pytest

from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.scene import (
    BUILTIN_SCENES,
    SCENE_SCHEMA,
    SCENE_VERSION,
    Scene2D,
    builtin_scene,
    builtin_scene_file,
)

BUILTINS = sorted(BUILTIN_SCENES)


def ray(scene, origin, angle_deg, max_range=math.inf):
    return float(cast_rays(scene, origin, [math.radians(angle_deg)], max_range)[0])


# --- construction and validation ---------------------------------------------------------------


def test_scene_stores_read_only_float_arrays():
    scene = Scene2D(segments=[[[0, 0], [1, 0]]], circles=[[2, 2, 1]])
    assert scene.segments.shape == (1, 2, 2)
    assert scene.circles.shape == (1, 3)
    assert scene.segments.dtype == float
    assert scene.segment_names == ("",)
    with pytest.raises(ValueError, match="read-only"):
        scene.segments[0, 0, 0] = 5.0


def test_circles_only_scene_is_allowed():
    scene = Scene2D(segments=np.empty((0, 2, 2)), circles=[[0, 0, 1]])
    assert scene.segments.shape == (0, 2, 2)
    assert scene.bounds() == (-1.0, -1.0, 1.0, 1.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"segments": [[[0, 0], [1, 0]], [[2, 2], [2, 2]]]}, "segment 1 has zero length"),
        ({"segments": [[[0, 0], [1, 0]]], "circles": [[0, 0, 0]]}, "circle 0 .*non-positive"),
        ({"segments": [[[0, 0], [1, 0]]], "circles": [[0, 0, -2]]}, "non-positive radius"),
        ({"segments": [[[0, 0], [math.nan, 0]]]}, "finite coordinates"),
        ({"segments": [[[0, 0], [math.inf, 0]]]}, "finite coordinates"),
        ({"segments": [[[0, 0], [1, 0]]], "circles": [[0, math.nan, 1]]}, "finite coordinates"),
        ({"segments": np.empty((0, 2, 2))}, "at least one segment or circle"),
        (
            {"segments": [[[0, 0], [1, 0]]], "segment_names": ("a", "b")},
            "2 segment names for 1 segments",
        ),
    ],
)
def test_scene_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Scene2D(**kwargs)


def test_validation_message_names_the_scene():
    with pytest.raises(ValueError, match="scene 'broken'"):
        Scene2D(segments=[[[1, 1], [1, 1]]], name="broken")


def test_bounds_include_circles():
    assert builtin_scene("room100").bounds() == (0.0, 0.0, 100.0, 100.0)
    scene = Scene2D(segments=[[[0, 0], [1, 0]]], circles=[[5, 5, 2]])
    assert scene.bounds() == (0.0, 0.0, 7.0, 7.0)


# --- serialisation -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", BUILTINS)
def test_builtin_round_trip_through_json(name):
    scene = builtin_scene(name)
    doc = json.loads(json.dumps(scene.to_dict()))
    back = Scene2D.from_dict(doc)
    np.testing.assert_array_equal(back.segments, scene.segments)
    np.testing.assert_array_equal(back.circles, scene.circles)
    assert back.name == scene.name == name
    assert back.description == scene.description
    assert back.segment_names == scene.segment_names
    assert all(back.segment_names)  # every built-in wall is labelled


def test_to_dict_layout():
    doc = builtin_scene("room100").to_dict()
    assert doc["schema"] == SCENE_SCHEMA == "ladar-scene"
    assert doc["version"] == SCENE_VERSION == 1
    assert doc["units"] == "m"
    assert doc["segments"][0] == {"start": [0.0, 0.0], "end": [0.0, 100.0], "name": "west wall"}
    assert doc["circles"] == [{"center": [50.0, 50.0], "radius": 10.0}]


def test_from_dict_defaults():
    scene = Scene2D.from_dict(
        {"schema": "ladar-scene", "version": 1, "segments": [{"start": [0, 0], "end": [0, 3]}]}
    )
    assert scene.name == "scene"
    assert scene.segment_names == ("",)
    assert scene.circles.shape == (0, 3)


def _doc(**changes):
    doc = builtin_scene("room100").to_dict()
    doc.update(changes)
    return doc


@pytest.mark.parametrize(
    ("doc", "match"),
    [
        (_doc(schema="ladar-trajectory"), "not a 'ladar-scene' document"),
        ({k: v for k, v in _doc().items() if k != "schema"}, "missing or wrong 'schema'"),
        (_doc(version=2), "unsupported scene version 2"),
        (_doc(version="1"), "unsupported scene version '1'"),
        ({k: v for k, v in _doc().items() if k != "version"}, "unsupported scene version None"),
        (_doc(units="ft"), "unsupported units 'ft'"),
        (_doc(circles=[{"center": [0, 0]}]), "malformed scene primitive"),
        (_doc(segments=[{"start": [0, 0]}]), "malformed scene primitive"),
        (_doc(segments=[{"start": [0, 0], "end": "far"}]), "malformed scene primitive"),
        (_doc(circles=[{"center": [0, 0], "radius": 0.0}]), "non-positive radius"),
    ],
)
def test_from_dict_rejects_bad_documents(doc, match):
    with pytest.raises(ValueError, match=match):
        Scene2D.from_dict(doc)


def test_from_dict_rejects_non_dict():
    with pytest.raises(ValueError, match="not a 'ladar-scene'"):
        Scene2D.from_dict([1, 2, 3])


# --- distance_to_walls -------------------------------------------------------------------------


def test_distance_to_walls_simple_cases():
    scene = Scene2D(segments=[[[0, 0], [10, 0]]], circles=[[20, 0, 2]])
    d = scene.distance_to_walls(
        [
            [5, 3],  # above the segment's interior: perpendicular distance
            [-3, 4],  # beyond the start: distance to the end point
            [10, 0],  # on the end point
            [20, 5],  # outside the circle
            [20.5, 0],  # inside the circle: distance to the outline
            [15, 0],  # between the two, 5 m from the segment, 3 m from the circle
        ]
    )
    np.testing.assert_allclose(d, [3.0, 5.0, 0.0, 3.0, 1.5, 3.0], atol=1e-12)


def test_distance_to_walls_accepts_one_point():
    d = builtin_scene("hallway").distance_to_walls([50.0, 1.0])
    assert d.shape == (1,)
    assert d[0] == pytest.approx(1.0)


# --- built-in scenes ---------------------------------------------------------------------------


def test_builtin_scene_lookup():
    assert builtin_scene(" ANT ").name == "ant"
    with pytest.raises(KeyError, match="room100, ant, hallway"):
        builtin_scene("warehouse")


def test_builtin_scenes_are_fresh_objects():
    assert builtin_scene("ant") is not builtin_scene("ant")


@pytest.mark.parametrize("name", BUILTINS)
def test_builtin_scene_files_are_package_data_that_read_equal_to_the_builtins(name):
    from ladar_core.io import read_scene

    path = builtin_scene_file(f" {name.upper()} ")
    assert path.is_file() and path.name == f"{name}.json"
    back, scene = read_scene(path), builtin_scene(name)
    assert type(back) is Scene2D
    np.testing.assert_array_equal(back.segments, scene.segments)
    np.testing.assert_array_equal(back.circles, scene.circles)
    assert back.segment_names == scene.segment_names
    assert (back.name, back.description) == (scene.name, scene.description)


def test_the_scene_files_are_package_data_declared_in_pyproject():
    """One file per built-in and no other, each matching a glob of
    ``[tool.setuptools.package-data]`` for ``ladar_core.sim`` (what setuptools puts in a wheel)."""
    import fnmatch
    import tomllib
    from importlib import resources
    from pathlib import Path

    folder = resources.files("ladar_core.sim") / "scenes"
    files = sorted(f"scenes/{p.name}" for p in folder.iterdir() if p.is_file())
    assert files == sorted(f"scenes/{n}.json" for n in BUILTINS)
    root = Path(__file__).resolve().parent.parent
    config = tomllib.loads((root / "pyproject.toml").read_text(encoding="utf-8"))
    globs = config["tool"]["setuptools"]["package-data"]["ladar_core.sim"]
    for file in files:
        assert any(fnmatch.fnmatch(file, g) for g in globs), file
    with pytest.raises(KeyError, match="room100, ant, hallway"):
        builtin_scene_file("warehouse")


def test_room100_matches_fig_3_1():
    scene = builtin_scene("room100")
    assert len(scene.segments) == 2
    np.testing.assert_array_equal(scene.circles, [[50.0, 50.0, 10.0]])
    # From the centre of the circle's left, a ray east hits the circle 10 m before its centre.
    assert ray(scene, (10.0, 50.0), 0.0) == pytest.approx(30.0)
    assert ray(scene, (10.0, 10.0), 180.0) == pytest.approx(10.0)
    assert ray(scene, (10.0, 10.0), 90.0) == pytest.approx(90.0)
    # The room has only two walls: east and south are open.
    assert ray(scene, (10.0, 10.0), -90.0) == math.inf


def test_hallway_dimensions():
    scene = builtin_scene("hallway")
    assert scene.bounds() == (0.0, 0.0, 100.0, 2.5)
    assert ray(scene, (10.0, 1.25), 90.0) == pytest.approx(1.25)
    assert ray(scene, (10.0, 1.25), 0.0) == pytest.approx(90.0)
    assert ray(scene, (10.0, 1.25), 180.0) == pytest.approx(10.0)


def test_ant_bounds():
    # Room from x = 0, hallway to x = 24, running 100 m either way from the door centre y = 12.
    assert builtin_scene("ant").bounds() == (0.0, -88.0, 24.0, 112.0)


def test_ant_ray_through_the_door_hits_the_hallway_east_wall():
    scene = builtin_scene("ant")
    assert ray(scene, (18.5, 12.0), 0.0) == pytest.approx(24.0 - 18.5)


@pytest.mark.parametrize("y", [11.05, 12.95])
def test_ant_door_spans_y_11_to_13(y):
    scene = builtin_scene("ant")
    assert ray(scene, (18.5, y), 0.0) == pytest.approx(5.5)


@pytest.mark.parametrize("y", [5.0, 10.95, 13.05, 14.5])
def test_ant_east_wall_outside_the_door(y):
    scene = builtin_scene("ant")
    assert ray(scene, (18.5, y), 0.0) == pytest.approx(21.0 - 18.5)


def test_ant_room_is_21_by_15():
    scene = builtin_scene("ant")
    assert ray(scene, (3.0, 5.0), 180.0) == pytest.approx(3.0)  # west wall x = 0
    assert ray(scene, (3.0, 5.0), 90.0) == pytest.approx(10.0)  # north wall y = 15
    assert ray(scene, (3.0, 5.0), -90.0) == pytest.approx(5.0)  # south wall y = 0
    assert ray(scene, (17.0, 5.0), -90.0) == pytest.approx(5.0)  # south wall east of office
    assert ray(scene, (1.0, 14.0), 0.0) == pytest.approx(20.0)  # east wall x = 21


def test_ant_office_is_x_7_to_14_y_0_to_8():
    scene = builtin_scene("ant")
    assert ray(scene, (10.0, 12.0), -90.0) == pytest.approx(4.0)  # office north wall y = 8
    assert ray(scene, (3.0, 4.0), 0.0) == pytest.approx(4.0)  # office west wall x = 7
    assert ray(scene, (18.0, 4.0), 180.0) == pytest.approx(4.0)  # office east wall x = 14


def test_ant_hallway_runs_100_m_each_way_from_the_door_centre():
    scene = builtin_scene("ant")
    assert ray(scene, (22.5, 12.0), 90.0) == pytest.approx(100.0)
    assert ray(scene, (22.5, 12.0), -90.0) == pytest.approx(100.0)
    assert ray(scene, (22.5, 12.0), 180.0) == pytest.approx(22.5)  # through the door to x = 0
    assert ray(scene, (22.5, 50.0), 180.0) == pytest.approx(1.5)  # hallway west wall x = 21
    assert ray(scene, (22.5, 50.0), 0.0) == pytest.approx(1.5)  # hallway east wall x = 24


def test_ant_scene_is_closed():
    scene = builtin_scene("ant")
    rng = np.random.default_rng(5)
    angles = rng.uniform(-math.pi, math.pi, 2000)
    for origin in [(2.0, 2.0), (18.0, 3.0), (10.0, 12.0), (22.5, 100.0), (22.5, -80.0)]:
        assert np.all(np.isfinite(cast_rays(scene, origin, angles))), origin
