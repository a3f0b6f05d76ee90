"""ladar_core: 2D position and heading from a line-scanning laser radar.

The package behind the ladar-book (a reproduction of Christel, AFIT 2011): a scan simulator,
the histogram-correlation estimators, and their I/O. Modules, in the order data flows through
them:

* environments and sensors: :mod:`~ladar_core.scene` (2D), :mod:`~ladar_core.scene3d`,
  :mod:`~ladar_core.sensors`;
* motion: :mod:`~ladar_core.trajectory`, :mod:`~ladar_core.quadrotor` (flight profiles 1–4);
* simulation: :mod:`~ladar_core.raycast`, :mod:`~ladar_core.raycast3d`,
  :mod:`~ladar_core.simulate`, giving :mod:`~ladar_core.scan` objects;
* preparing scans: :mod:`~ladar_core.filters` (the thesis's smoothing),
  :mod:`~ladar_core.attitude` (levelling tilted scans), :mod:`~ladar_core.deskew` (in-scan
  motion);
* estimation: :mod:`~ladar_core.lines` (line extraction), :mod:`~ladar_core.matchers`
  (thesis-exact and improved histogram correlation, Open3D ICP, paired lines),
  :mod:`~ladar_core.odometry`;
* files and data: :mod:`~ladar_core.io`, :mod:`~ladar_core.datasets`;
* analysis: :mod:`~ladar_core.metrics`, :mod:`~ladar_core.experiments` (Monte Carlo sweeps),
  :mod:`~ladar_core.noise`, :mod:`~ladar_core.results`, :mod:`~ladar_core.plotting`.

Conventions (frames, angles, poses) are stated once in :mod:`~ladar_core.frames`. Open3D is
imported only by :mod:`~ladar_core.open3d_support`, lazily.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ladar-core")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
