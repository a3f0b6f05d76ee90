"""3D scenes: extrusion of the 2D layouts, bounded planes, validation and the JSON files."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ladar_core.io import FileFormatError, read_scene, write_scene
from ladar_core.sim.scene import BUILTIN_SCENES, Scene2D, builtin_scene
from ladar_core.sim.scene3d import (
    SCENE3D_SCHEMA,
    SCENE3D_VERSION,
    Scene3D,
    builtin_scene_3d,
    extrude,
    plane_polygons,
)

BUILTINS = sorted(BUILTIN_SCENES)


def wall(normal, offset, lo, hi, **kwargs):
    return Scene3D(normals=[normal], offsets=[offset], boxes=[[lo, hi]], **kwargs)


# --- extrusion ---------------------------------------------------------------------------------


def test_extruded_segment_is_a_vertical_plane_with_its_box():
    scene = extrude(Scene2D(segments=[[[0, 0], [0, 15]], [[0, 15], [21, 15]]]))
    # normal (e_y, -e_x, 0) / |e|: to the right of the segment's direction
    np.testing.assert_array_equal(scene.normals, [[1, 0, 0], [0, -1, 0]])
    np.testing.assert_array_equal(scene.offsets, [0, -15])
    np.testing.assert_array_equal(scene.boxes[0], [[0, 0, 0], [0, 15, 3]])
    np.testing.assert_array_equal(scene.boxes[1], [[0, 15, 0], [21, 15, 3]])
    assert (scene.floor, scene.ceiling, scene.height) == (0.0, 3.0, 3.0)


def test_diagonal_wall_keeps_its_segment_as_the_box_diagonal():
    scene = extrude(Scene2D(segments=[[[1, 1], [4, 5]]]), floor=-1.0, ceiling=2.0)
    n = scene.normals[0]
    np.testing.assert_allclose(n, [0.8, -0.6, 0.0], atol=1e-15)
    assert n @ [1, 1, 0] == pytest.approx(scene.offsets[0])
    assert n @ [4, 5, 0] == pytest.approx(scene.offsets[0])
    vertices, counts, areas = plane_polygons(scene.normals, scene.offsets, scene.boxes)
    assert counts[0] == 4
    assert areas[0] == pytest.approx(5.0 * 3.0)  # 5 m long, 3 m high
    corners = {tuple(np.round(v, 12)) for v in vertices[0, :4]}
    assert corners == {(1, 1, -1), (1, 1, 2), (4, 5, -1), (4, 5, 2)}


@pytest.mark.parametrize("name", BUILTINS)
def test_builtin_3d_scenes_extrude_the_2d_layouts(name):
    scene2d, scene = builtin_scene(name), builtin_scene_3d(name)
    assert scene.name == scene2d.name
    assert scene.plane_names == scene2d.segment_names
    assert len(scene.normals) == len(scene2d.segments)
    np.testing.assert_array_equal(scene.cylinders, scene2d.circles)
    np.testing.assert_array_equal(scene.normals[:, 2], 0.0)
    np.testing.assert_allclose(np.linalg.norm(scene.normals, axis=1), 1.0, atol=1e-15)
    np.testing.assert_array_equal(scene.boxes[:, :, 2], [[0.0, 3.0]] * len(scene.boxes))
    assert scene.horizontal_bounds() == scene2d.bounds()
    assert scene.bounds() == (*scene2d.bounds()[:2], 0.0, *scene2d.bounds()[2:], 3.0)


def test_bounded_planes_add_floor_and_ceiling_over_the_horizontal_bounds():
    scene = builtin_scene_3d("ant")
    planes = scene.bounded_planes
    assert len(planes) == len(scene.normals) + 2
    assert planes.names[-2:] == ("floor", "ceiling")
    np.testing.assert_array_equal(planes.normals[-2:], [[0, 0, 1], [0, 0, 1]])
    np.testing.assert_array_equal(planes.offsets[-2:], [0.0, 3.0])
    np.testing.assert_array_equal(planes.boxes[-1], [[0, -88, 3], [24, 112, 3]])
    _, counts, areas = plane_polygons(planes.normals, planes.offsets, planes.boxes)
    np.testing.assert_array_equal(counts, 4)  # every wall, the floor and the ceiling: rectangles
    assert areas[-1] == pytest.approx(24.0 * 200.0)


def test_unknown_builtin_scene_names_the_known_ones():
    with pytest.raises(KeyError, match="room100, ant, hallway"):
        builtin_scene_3d("atrium")


def test_extrude_rejects_a_ceiling_below_the_floor():
    with pytest.raises(ValueError, match="floor < ceiling"):
        extrude(builtin_scene("hallway"), floor=3.0, ceiling=0.0)


# --- bounded planes ----------------------------------------------------------------------------


def test_plane_across_a_cube_is_a_regular_hexagon():
    n = np.array([[1.0, 1.0, 1.0]]) / math.sqrt(3)
    vertices, counts, areas = plane_polygons(n, [1.5 / math.sqrt(3)], [[[0, 0, 0], [1, 1, 1]]])
    assert counts[0] == 6
    side = math.sqrt(2) / 2
    assert areas[0] == pytest.approx(1.5 * math.sqrt(3) * side**2)
    np.testing.assert_allclose(vertices[0, :6].sum(axis=1), 1.5)
    assert np.all(np.isnan(vertices[0, 6:]))


def test_tilted_plane_scene_keeps_its_normal_and_box():
    ramp = wall([-1.0, 0.0, 2.0], 0.0, [0, 0, 0], [4, 2, 2], name="ramp")
    np.testing.assert_allclose(ramp.normals[0], np.array([-1, 0, 2]) / math.sqrt(5))
    assert ramp.offsets[0] == 0.0
    _, counts, areas = plane_polygons(ramp.normals, ramp.offsets, ramp.boxes)
    assert counts[0] == 4
    assert areas[0] == pytest.approx(math.sqrt(4**2 + 2**2) * 2)


def test_non_unit_normals_are_scaled_with_their_offsets():
    scene = wall([0, 2, 0], 4, [0, 2, 0], [5, 2, 3])
    np.testing.assert_array_equal(scene.normals, [[0, 1, 0]])
    np.testing.assert_array_equal(scene.offsets, [2])


def test_scene_arrays_are_read_only():
    scene = builtin_scene_3d("hallway")
    for arr in (scene.normals, scene.offsets, scene.boxes, scene.cylinders):
        with pytest.raises(ValueError, match="read-only"):
            arr.flat[0] = 1.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"normals": [[math.nan, 1, 0]]}, "finite coordinates"),
        ({"offsets": [math.inf]}, "finite coordinates"),
        ({"boxes": [[[0, 0, 0], [math.nan, 0, 3]]]}, "finite coordinates"),
        ({"floor": math.nan}, "finite coordinates"),
        ({"cylinders": [[1, 1, math.inf]]}, "finite coordinates"),
        ({"normals": [[0, 0, 0]]}, "plane 0 is degenerate .zero normal"),
        ({"offsets": [7.0]}, "plane 0 is degenerate: it crosses its box in no surface"),
        ({"normals": [[1, 0, 0]]}, "plane 0 is degenerate"),  # x = 0 meets the box in a line
        ({"boxes": [[[0, 0, 3], [5, 0, 0]]]}, "minimum exceeds its maximum"),
        ({"ceiling": 0.0}, r"ceiling > floor, got 0.0 <= 0.0"),
        ({"floor": 4.0}, r"ceiling > floor"),
        ({"cylinders": [[1, 1, 0]]}, "cylinder 0 has a non-positive radius"),
        ({"plane_names": ("a", "b")}, "2 plane names for 1 planes"),
        ({"offsets": [0, 1]}, "one offset and one box per normal"),
        (
            {"normals": np.empty((0, 3)), "offsets": [], "boxes": np.empty((0, 2, 3))},
            "at least one plane or cylinder",
        ),
    ],
)
def test_scene_validation(kwargs, match):
    base = {"normals": [[0, 1, 0]], "offsets": [0.0], "boxes": [[[0, 0, 0], [5, 0, 3]]]}
    with pytest.raises(ValueError, match=match):
        Scene3D(**{**base, **kwargs}, name="broken")


def test_validation_message_names_the_scene():
    with pytest.raises(ValueError, match="scene 'broken'"):
        wall([0, 0, 0], 0, [0, 0, 0], [1, 1, 1], name="broken")


# --- JSON --------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", BUILTINS)
def test_every_builtin_3d_scene_round_trips_through_json(tmp_path, name):
    scene = builtin_scene_3d(name)
    path = tmp_path / f"{name}-3d.json"
    write_scene(path, scene)
    assert json.loads(path.read_text())["schema"] == SCENE3D_SCHEMA
    back = read_scene(path)
    assert isinstance(back, Scene3D)
    for field in ("normals", "offsets", "boxes", "cylinders"):
        np.testing.assert_array_equal(getattr(back, field), getattr(scene, field))
    assert (back.floor, back.ceiling) == (scene.floor, scene.ceiling)
    assert back.plane_names == scene.plane_names
    assert (back.name, back.description) == (scene.name, scene.description)
    write_scene(tmp_path / "again.json", back)
    assert (tmp_path / "again.json").read_text() == path.read_text()


@pytest.mark.parametrize("name", BUILTINS)
def test_2d_scene_files_still_read_as_2d(tmp_path, name):
    path = tmp_path / f"{name}.json"
    write_scene(path, builtin_scene(name))
    assert isinstance(read_scene(path), Scene2D)


def test_tilted_planes_and_a_raised_floor_round_trip(tmp_path):
    scene = Scene3D(
        normals=[[-1.0, 0.0, 2.0], [1.0, 1.0, 1.0]],
        offsets=[0.0, 2.0],
        boxes=[[[0, 0, 0], [4, 2, 2]], [[0, 0, 0], [2, 2, 2]]],
        cylinders=[[6, 6, 0.5]],
        floor=-0.5,
        ceiling=4.25,
        name="ramps",
        plane_names=("ramp", "corner"),
    )
    path = tmp_path / "ramps.json"
    write_scene(path, scene)
    back = read_scene(path)
    np.testing.assert_array_equal(back.normals, scene.normals)
    np.testing.assert_array_equal(back.offsets, scene.offsets)
    assert (back.floor, back.ceiling, back.plane_names) == (-0.5, 4.25, ("ramp", "corner"))


def test_write_scene_rejects_other_objects(tmp_path):
    with pytest.raises(TypeError, match="Scene2D or a Scene3D"):
        write_scene(tmp_path / "x.json", {"schema": SCENE3D_SCHEMA})


def _doc(**changes):
    doc = builtin_scene_3d("hallway").to_dict()
    doc.update(changes)
    return doc


def test_3d_scene_json_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{\n  "schema": "ladar-scene-3d",\n  "version": 1,\n  "planes": [}\n')
    with pytest.raises(FileFormatError, match=r"bad\.json:4: not valid JSON"):
        read_scene(path)


@pytest.mark.parametrize(
    ("doc", "match"),
    [
        (_doc(version=2), "unsupported 3D scene version 2"),
        (_doc(units="ft"), "unsupported units"),
        (_doc(schema="ladar-scene-4d"), "unknown scene schema 'ladar-scene-4d'"),
        (
            _doc(planes=[{"normal": [0, 1, 0], "min": [0, 0, 0], "max": [1, 0, 3]}]),
            "malformed 3D scene primitive",
        ),
        (
            _doc(planes=[{"normal": [0, 1], "offset": 0, "min": [0, 0, 0], "max": [1, 0, 3]}]),
            "malformed 3D scene primitive",
        ),
        (
            _doc(
                planes=[{"normal": [0, 1, 0], "offset": "zero", "min": [0, 0, 0], "max": [1, 0, 3]}]
            ),
            "malformed 3D scene primitive",
        ),
        (_doc(cylinders=[{"center": [1, 1]}]), "malformed 3D scene primitive"),
        (
            _doc(planes=[{"normal": [0, 1, 0], "offset": 5, "min": [0, 0, 0], "max": [1, 0, 3]}]),
            "plane 0 is degenerate",
        ),
        (_doc(ceiling=-1.0), "ceiling > floor"),
        (_doc(floor=None), "malformed"),
        (_doc(planes=[], cylinders=[]), "at least one plane or cylinder"),
    ],
)
def test_invalid_3d_scene_documents(tmp_path, doc, match):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(FileFormatError, match=match) as info:
        read_scene(path)
    assert info.value.path == str(path)


def test_non_finite_numbers_in_a_file_are_rejected(tmp_path):
    path = tmp_path / "nan.json"
    doc = _doc()
    doc["planes"][0]["offset"] = float("nan")
    path.write_text(json.dumps(doc))  # json writes NaN, which Python's json also reads
    with pytest.raises(FileFormatError, match="finite coordinates"):
        read_scene(path)


def test_schema_constants():
    assert (SCENE3D_SCHEMA, SCENE3D_VERSION) == ("ladar-scene-3d", 1)
