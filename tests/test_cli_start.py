"""The ``ladar`` command starts light: its parser (``--help``, a bad argument) needs no numba,
scipy, pandas, matplotlib or Open3D; each command imports its modules when it runs."""

import subprocess
import sys

import pytest

HEAVY = ("numba", "scipy", "pandas", "matplotlib", "open3d")


def test_the_parser_imports_no_heavy_module():
    code = (
        "import sys\n"
        "import ladar_core.cli\n"
        "ladar_core.cli._parser()\n"
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"


def test_the_parser_names_are_the_real_collections():
    from ladar_core.matchers import MATCHERS, REGISTRY
    from ladar_core.navigation.names import DEFAULT_REVISIT, REVISIT_MODES
    from ladar_core.navigation.odometry import OdometryConfig
    from ladar_core.sim.names import BUILTIN_SCENE_NAMES, BUILTIN_TRAJECTORY_NAMES, SENSOR_NAMES
    from ladar_core.sim.scene import BUILTIN_SCENES
    from ladar_core.sim.sensors import SENSORS
    from ladar_core.sim.trajectory import BUILTIN_TRAJECTORIES
    from ladar_core.vehicle import PROFILE_NAMES
    from ladar_core.vehicle.builtin_profiles import PROFILE_NAMES as profile_names

    assert tuple(BUILTIN_SCENES) == BUILTIN_SCENE_NAMES
    assert tuple(BUILTIN_TRAJECTORIES) == BUILTIN_TRAJECTORY_NAMES
    assert tuple(SENSORS) == SENSOR_NAMES
    assert all(SENSORS[name].name == name for name in SENSOR_NAMES)
    assert PROFILE_NAMES is profile_names
    assert OdometryConfig().revisit == DEFAULT_REVISIT in REVISIT_MODES
    assert tuple(REGISTRY) == MATCHERS


@pytest.mark.parametrize("name", ["thesis", "histogram", "icp", "icp-point", "lines"])
def test_a_registered_matcher_resolves_its_classes(name):
    from ladar_core.matchers import REGISTRY
    from ladar_core.matchers.base import Matcher

    spec = REGISTRY[name]
    assert issubclass(spec.matcher_class, Matcher)
    assert spec.config_class.__name__.endswith("Config")
