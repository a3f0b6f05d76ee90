"""Free poses on a scene's floor (ladar_core.sim.free_space) and the floor itself (Scene2D)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.sim.free_space import free_poses, free_positions
from ladar_core.sim.scene import Scene2D, builtin_scene


def test_ant_floor_is_the_horseshoe_without_the_office_or_the_hallway():
    ant = builtin_scene("ant")
    points = [[3.0, 3.0], [10.0, 4.0], [10.0, 12.0], [18.0, 1.0], [22.5, 12.0], [-1.0, 5.0]]
    assert ant.on_floor(points).tolist() == [True, False, True, True, False, False]
    assert ant.floor_bounds() == (0.0, 0.0, 21.0, 15.0)


def test_free_poses_are_on_the_floor_clear_of_the_walls_and_cover_it():
    ant = builtin_scene("ant")
    poses = free_poses(ant, 4000, np.random.default_rng(1), margin=0.6)
    assert poses.shape == (4000, 3)
    assert ant.on_floor(poses[:, :2]).all()
    assert ant.distance_to_walls(poses[:, :2]).min() >= 0.6
    assert np.all((poses[:, 2] >= -math.pi) & (poses[:, 2] < math.pi))
    # Uniform on the floor: the share in the west arm (x < 7) is its share of the free area.
    west = (np.clip(7 - 0.6, 0, None) - 0.6) * (15 - 1.2)
    free = west * 2 + (7 + 1.2) * (15 - 8 - 1.2)
    share = np.mean(poses[:, 0] < 7)
    assert share == pytest.approx(west / free, abs=0.03)
    assert abs(np.mean(poses[:, 2])) < 0.1


def test_free_poses_draw_in_batches_of_four_times_the_count():
    """The draw the book's chapters rely on: x, y uniform in the floor's box in batches of 4n,
    the kept ones then given headings; the same seed gives the same poses."""
    ant = builtin_scene("ant")
    rng = np.random.default_rng([2011, 3])
    xy = rng.uniform([0, 0], [21, 15], size=(4 * 5, 2))
    keep = ant.on_floor(xy) & (ant.distance_to_walls(xy) >= 0.6)
    expected = np.column_stack([xy[keep], rng.uniform(-math.pi, math.pi, keep.sum())])[:5]
    assert np.array_equal(free_poses(ant, 5, np.random.default_rng([2011, 3])), expected)
    assert free_positions(ant, 5, np.random.default_rng(7)).shape == (5, 2)
    assert free_poses(ant, 0, np.random.default_rng(7)).shape == (0, 3)


def test_a_polygon_inside_another_is_a_hole():
    outer = [[0, 0], [10, 0], [10, 10], [0, 10]]
    hole = [[4, 4], [6, 4], [6, 6], [4, 6]]
    scene = Scene2D(segments=[[[0, 0], [10, 0]]], floor=(outer, hole))
    assert scene.on_floor([[5, 5], [2, 2], [11, 5]]).tolist() == [False, True, False]
    assert Scene2D.from_dict(scene.to_dict()).on_floor([[5, 5], [2, 2]]).tolist() == [False, True]


def test_without_a_floor_the_walls_bounding_box_is_the_floor():
    scene = Scene2D(segments=[[[0, 0], [4, 0]], [[4, 0], [4, 2]]])
    assert scene.floor_bounds() == scene.bounds() == (0.0, 0.0, 4.0, 2.0)
    assert scene.on_floor([[1, 1], [5, 1]]).tolist() == [True, False]
    assert "floor" not in scene.to_dict()


@pytest.mark.parametrize(
    ("floor", "match"),
    [
        (([[0, 0], [1, 0]],), "K >= 3"),
        (([[0, 0], [1, 0], [math.nan, 1]],), "finite"),
        (([[0, 0], [1, 0], [1e9, 1]],), "within"),
        ((["a", "b", "c"],), "not numbers"),
    ],
)
def test_bad_floor_polygons_are_refused(floor, match):
    with pytest.raises(ValueError, match=match):
        Scene2D(segments=[[[0, 0], [1, 0]]], floor=floor)


def test_a_floor_too_narrow_for_the_margin_is_an_error_not_a_hang():
    scene = builtin_scene("hallway")  # 2.5 m wide
    with pytest.raises(ValueError, match=r"no free pose 1\.3 m from the walls"):
        free_poses(scene, 3, np.random.default_rng(0), margin=1.3)
    with pytest.raises(ValueError, match="count"):
        free_poses(scene, -1, np.random.default_rng(0))
    with pytest.raises(ValueError, match="margin"):
        free_poses(scene, 1, np.random.default_rng(0), margin=-0.1)
