"""Scenes and trajectories by name: the one resolver of the ``ladar`` command and the trials."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from ladar_core.evaluation import catalog
from ladar_core.evaluation.catalog import (
    FLIGHT_ALTITUDE,
    named_trajectory,
    resolve_scene,
    resolve_sensor,
    resolve_trajectory,
    scene_name,
    trajectory_name,
)
from ladar_core.evaluation.experiments import Trial
from ladar_core.io import write_scene, write_trajectory_csv
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.scene3d import Scene3D, extrude
from ladar_core.sim.trajectory import Trajectory2D, Trajectory3D, builtin_trajectory
from ladar_core.vehicle import builtin_profile


def test_a_builtin_scene_by_name_and_a_scene_file(tmp_path):
    ant = builtin_scene("ant")
    for spec in ("ant", " ANT "):
        scene = resolve_scene(spec)
        np.testing.assert_array_equal(scene.segments, ant.segments)
        assert scene_name(spec) == "ant"
    path = tmp_path / "room.json"
    write_scene(path, extrude(builtin_scene("room100")))
    assert isinstance(resolve_scene(str(path)), Scene3D)


def test_an_unknown_scene_names_the_builtins(tmp_path):
    with pytest.raises(ValueError, match=r"scene 'moon' is neither a built-in \(room100, ant, "):
        resolve_scene("moon")
    with pytest.raises(ValueError, match=r"unknown scene 'moon'; built-in scenes: room100, ant"):
        scene_name("moon")
    path = tmp_path / "room.json"
    write_scene(path, builtin_scene("room100"))
    with pytest.raises(ValueError, match="unknown scene"):
        resolve_scene(str(path), files=False)  # the trials take built-ins only


def test_a_profile_is_its_flight_in_3d_and_its_xy_yaw_in_2d():
    flight = builtin_profile("profile1").trajectory
    assert resolve_trajectory("Profile1", "3d") is flight
    planar = resolve_trajectory("profile1", "2d")
    assert isinstance(planar, Trajectory2D)
    np.testing.assert_array_equal(planar.poses, flight.to_2d().poses)


def test_a_planar_trajectory_is_flown_level_in_3d(tmp_path):
    loop = builtin_trajectory("ant-loop")
    np.testing.assert_array_equal(resolve_trajectory("ant-loop").poses, loop.poses)
    lifted = resolve_trajectory("ant-loop", "3d")
    assert isinstance(lifted, Trajectory3D) and lifted.name == loop.name
    np.testing.assert_array_equal(lifted.positions[:, :2], loop.poses[:, :2])
    assert np.all(lifted.positions[:, 2] == FLIGHT_ALTITUDE)
    assert np.all(lifted.attitudes[:, :2] == 0.0)
    np.testing.assert_array_equal(lifted.attitudes[:, 2], loop.poses[:, 2])
    path = tmp_path / "path.csv"
    write_trajectory_csv(path, loop)
    np.testing.assert_allclose(resolve_trajectory(str(path)).poses, loop.poses, atol=1e-6)


def test_joined_names_fly_one_after_the_other_with_transits():
    assert trajectory_name(" Profile1 + profile3") == "profile1+profile3"
    joined = named_trajectory("profile1+profile3")
    p1, p3 = (builtin_profile(p).trajectory for p in ("profile1", "profile3"))
    assert joined.duration == pytest.approx(p1.duration + catalog.TRANSIT + p3.duration)
    assert named_trajectory("PROFILE1+profile3") is joined  # kept in memory
    assert resolve_trajectory("profile1+profile3", "3d") is joined


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: trajectory_name("profile9"), "unknown trajectory 'profile9' in 'profile9'"),
        (lambda: trajectory_name("profile1+ant-loop"), "cannot join quadrotor profiles"),
        (lambda: trajectory_name("ant-loop", "3d"), "needs a flight with an attitude"),
        (lambda: resolve_trajectory("nowhere.csv"), "'nowhere.csv' is neither a built-in"),
        (lambda: resolve_trajectory("profile1+ant-loop"), "cannot join"),
        (lambda: resolve_trajectory("ant-loop", "4d"), "Expected mode '2d' or '3d'"),
    ],
)
def test_a_bad_trajectory_is_a_value_error_naming_it(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_the_trials_and_the_command_resolve_through_the_catalog():
    from ladar_core import cli

    trial = Trial(scene=" Hallway", trajectory="Profile1 + profile3", duration=1.0, seed=1)
    assert (trial.scene, trial.trajectory) == ("hallway", "profile1+profile3")
    assert not hasattr(cli, "_scene") and not hasattr(cli, "_trajectory")
    assert not hasattr(cli, "_sensor")
    # cli imports its commands' modules when they run (a quick --help): the resolvers too
    simulate = inspect.getsource(cli._cmd_simulate)
    assert "from .evaluation.catalog import resolve_scene, resolve_sensor, resolve_trajectory" in (
        simulate
    )
    assert Trial(sensor=" LMS_200 ").sensor == "lms-200"


def test_a_sensor_by_name_or_file(tmp_path):
    from ladar_core.io.sensor_json import write_sensor
    from ladar_core.sim.sensors import get_sensor

    assert resolve_sensor(" LMS_200 ") is get_sensor("lms-200")
    path = tmp_path / "toy.json"
    write_sensor(path, get_sensor("lms-200").replace(name="toy", scan_rate=5.0))
    assert resolve_sensor(str(path)).scan_rate == 5.0
    with pytest.raises(ValueError, match=r"sensor 'lidar-x' is neither a built-in \(ld-oem-1000"):
        resolve_sensor("lidar-x")
    with pytest.raises(ValueError, match=r"unknown sensor 'lidar-x'; known sensors: ld-oem-1000"):
        resolve_sensor("lidar-x", files=False)
    with pytest.raises(ValueError, match="unknown sensor"):
        resolve_sensor(str(path), files=False)  # the trials take built-ins only
