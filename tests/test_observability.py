"""The truth's own answer to "could any matcher measure this?"."""

from __future__ import annotations

import numpy as np
import pytest

from ladar_core.evaluation.observability import observable_scans
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor

LD_OEM = get_sensor("ld-oem-1000")


def test_a_corridor_is_unobservable_until_its_end_comes_into_range():
    corridor = Scene2D(segments=[[(0, 0), (40, 0)], [(40, 0), (40, 2)], [(40, 2), (0, 2)]])
    sensor = LD_OEM.replace(max_range=10.0)
    poses = np.array([[x, 1.0, 0.0] for x in (5.0, 20.0, 29.0, 32.0, 38.0)])
    assert observable_scans(corridor, sensor, poses).tolist() == [False, False, False, True, True]


def test_a_room_is_observable_everywhere_and_a_lone_wall_nowhere():
    ant = builtin_scene("ant")
    poses = np.array([[3.0, 5.0, 0.2], [6.0, 4.0, -1.0], [2.0, 8.0, 2.5]])
    assert observable_scans(ant, LD_OEM, poses).all()
    wall = Scene2D(segments=[[(-20, 0), (20, 0)]])
    assert not observable_scans(wall, LD_OEM, np.array([[0.0, 1.0, 0.3]])).any()


@pytest.mark.parametrize("poses", [np.zeros((4, 2)), np.array([[1.0, np.nan, 0.0]])])
def test_poses_that_are_not_finite_x_y_psi_are_refused(poses):
    with pytest.raises(ValueError, match="poses"):
        observable_scans(builtin_scene("ant"), LD_OEM, poses)
