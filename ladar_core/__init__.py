"""ladar_core: 2D position and heading from a line-scanning laser radar.

The package behind the ladar-book (a reproduction of Christel, AFIT 2011): a scan simulator,
the histogram-correlation estimator, a line extractor, and their I/O. Modules, in the order data
flows through them: :mod:`~ladar_core.scene`, :mod:`~ladar_core.sensors`,
:mod:`~ladar_core.raycast`, :mod:`~ladar_core.trajectory`, :mod:`~ladar_core.simulate`,
:mod:`~ladar_core.scan`, :mod:`~ladar_core.io`, :mod:`~ladar_core.datasets`; conventions
are in :mod:`~ladar_core.frames`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ladar-core")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
