"""ladar_core: 2D position and heading from a line-scanning laser radar.

The package behind the ladar-book (a reproduction of Christel, AFIT 2011): a scan simulator,
the histogram-correlation estimators, and their I/O. Modules, in the order data flows through
them:

* environments and sensors: :mod:`~ladar_core.sim.scene` (2D), :mod:`~ladar_core.sim.scene3d`,
  :mod:`~ladar_core.sim.sensors`;
* motion: :mod:`~ladar_core.sim.trajectory`, :mod:`~ladar_core.vehicle` (flight profiles
  1–4);
* simulation: :mod:`~ladar_core.sim.raycast`, :mod:`~ladar_core.sim.raycast3d`,
  :mod:`~ladar_core.sim.simulate`, giving :mod:`~ladar_core.scan` objects;
* preparing scans: :mod:`~ladar_core.prep.filters` (the thesis's smoothing),
  :mod:`~ladar_core.prep.levelling` (levelling tilted scans), :mod:`~ladar_core.prep.deskew`
  (in-scan
  motion);
* estimation: :mod:`~ladar_core.prep.lines` (line extraction), :mod:`~ladar_core.matchers`
  (thesis-exact and improved histogram correlation, Open3D ICP, paired lines),
  :mod:`~ladar_core.navigation.odometry`;
* files and data: :mod:`~ladar_core.io`, :mod:`~ladar_core.io.datasets`;
* analysis: :mod:`~ladar_core.evaluation.metrics`, :mod:`~ladar_core.evaluation.experiments` (Monte
  Carlo sweeps),
  :mod:`~ladar_core.evaluation.noise`, :mod:`~ladar_core.evaluation.results`,
  :mod:`~ladar_core.plotting`.

Conventions (frames, angles, poses) are stated once in :mod:`~ladar_core.frames`. Open3D is
imported only by :mod:`~ladar_core.sim.open3d_support`, lazily.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ladar-core")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
