"""ladar_core: 2D position and heading from a line-scanning laser radar.

The package behind the ladar-book (a reproduction of Christel, AFIT 2011), laid out as its
pipeline. Its layers, top to bottom; each imports only the layers below it (the import-linter
contract in ``pyproject.toml``):

* :mod:`~ladar_core.cli`: the ``ladar`` command (simulate, odometry, evaluate);
* :mod:`~ladar_core.plotting`: the book's figures (matplotlib);
* :mod:`~ladar_core.evaluation`: metrics (run errors, the relation metric), the catalog of
  named scenes, trajectories and sensors, Monte Carlo trials and sweeps, typed results, time
  stamps, noise statistics;
* :mod:`~ladar_core.navigation`: laser odometry, loop closure, the pose graph;
* :mod:`~ladar_core.matchers`: the scan matchers behind one interface (thesis-exact and
  improved histogram correlation, Open3D ICP, paired lines);
* :mod:`~ladar_core.prep`: preparing scans (smoothing filters, levelling, deskewing, features,
  line extraction);
* :mod:`~ladar_core.vehicle`: the non-linear quadrotor and its flight profiles 1-4;
* :mod:`~ladar_core.io`: files (CARMEN logs, ROS bags, TUM trajectories, trajectory CSV, scene
  and sensor JSON, reference relations, quadrotor command files) and the public datasets;
* :mod:`~ladar_core.sim`: scenes (2D and 3D), sensor models, ray casting, trajectories, the
  simulator, the Open3D bridge;
* :mod:`~ladar_core.scan`: laser scans and sequences of them;
* :mod:`~ladar_core.frames` (frames, angles, poses: the conventions, stated once),
  :mod:`~ladar_core.kernels` (the numba-compiled loops) and :mod:`~ladar_core.checks` (one
  validation rule for every kind of setting).

The names a user needs are here, imported on first use (``import ladar_core`` stays light: no
numba, no matplotlib until a name needs them)::

    import ladar_core as lc

    run = lc.simulate_run(lc.builtin_scene("ant"), lc.builtin_trajectory("ant-loop"),
                          lc.get_sensor("ld-oem-1000"))
    result = lc.run_odometry(run.scans, lc.make_matcher("histogram"), lc.OdometryConfig())
    errors = lc.run_errors(result.times, result.poses, run.truth.times, run.truth.poses)

Open3D is imported only by :mod:`~ladar_core.sim.open3d_support`, lazily.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING

from .lazy import lazy_exports

try:
    __version__ = version("ladar-core")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

if TYPE_CHECKING:
    from .evaluation.metrics import relation_errors, run_errors
    from .io.carmen import read_carmen
    from .io.relations import read_relations
    from .io.rosbag import read_rosbag_scans
    from .io.tum import read_tum, write_tum
    from .matchers import make_matcher
    from .navigation.odometry import OdometryConfig, run_odometry
    from .scan import Scan, ScanSequence
    from .sim.scene import builtin_scene
    from .sim.sensors import get_sensor
    from .sim.simulate import simulate_run
    from .sim.trajectory import builtin_trajectory
    from .vehicle.builtin_profiles import builtin_profile

_PUBLIC = {
    # simulate
    "builtin_scene": "ladar_core.sim.scene",
    "get_sensor": "ladar_core.sim.sensors",
    "builtin_trajectory": "ladar_core.sim.trajectory",
    "builtin_profile": "ladar_core.vehicle.builtin_profiles",
    "simulate_run": "ladar_core.sim.simulate",
    # scans
    "Scan": "ladar_core.scan",
    "ScanSequence": "ladar_core.scan",
    # match, odometry
    "make_matcher": "ladar_core.matchers",
    "OdometryConfig": "ladar_core.navigation.odometry",
    "run_odometry": "ladar_core.navigation.odometry",
    # read and write
    "read_carmen": "ladar_core.io.carmen",
    "read_rosbag_scans": "ladar_core.io.rosbag",
    "read_tum": "ladar_core.io.tum",
    "write_tum": "ladar_core.io.tum",
    "read_relations": "ladar_core.io.relations",
    # score
    "run_errors": "ladar_core.evaluation.metrics",
    "relation_errors": "ladar_core.evaluation.metrics",
}
"""Each public name and the module it lives in (imported on first use)."""

__all__ = [
    "OdometryConfig",
    "Scan",
    "ScanSequence",
    "builtin_profile",
    "builtin_scene",
    "builtin_trajectory",
    "get_sensor",
    "make_matcher",
    "read_carmen",
    "read_relations",
    "read_rosbag_scans",
    "read_tum",
    "relation_errors",
    "run_errors",
    "run_odometry",
    "simulate_run",
    "write_tum",
]


__getattr__, __dir__ = lazy_exports(globals(), _PUBLIC)
