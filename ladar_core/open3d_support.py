"""The one place that imports Open3D.

Open3D's Linux wheels link against ``libusb-1.0.so.0``, which a fresh machine may not have
(Debian's ``libusb-1.0-0``); without it ``import open3d`` fails. The ``libusb-package`` wheel
ships that library: :func:`import_open3d` loads it into the process (``RTLD_GLOBAL``) before
importing Open3D, so the dynamic linker finds it without root or a system package. The core of
``ladar_core`` never imports Open3D at module level; callers that need it call
:func:`import_open3d`.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import importlib

__all__ = ["Open3DUnavailableError", "import_open3d"]


class Open3DUnavailableError(ImportError):
    """Open3D (or the libusb it links against) cannot be loaded."""


def _preload_libusb() -> str | None:
    """Load libusb-1.0 globally, preferring the system's; return the path loaded, if any."""
    if ctypes.util.find_library("usb-1.0"):
        return None
    try:
        import libusb_package
    except ImportError:
        return None
    path = libusb_package.get_library_path()
    if path is None:
        return None
    ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
    return str(path)


@functools.cache
def import_open3d():
    """Import and return the ``open3d`` module.

    Returns
    -------
    module
        ``open3d``.

    Raises
    ------
    Open3DUnavailableError
        With the reason and the fix, when Open3D is not installed or cannot be loaded.
    """
    try:
        _preload_libusb()
    except OSError as exc:
        raise Open3DUnavailableError(f"could not load libusb-package's libusb: {exc}") from exc
    try:
        return importlib.import_module("open3d")
    except ImportError as exc:
        raise Open3DUnavailableError(
            f"open3d could not be imported ({exc}); install the extra with "
            "`pip install 'ladar-core[open3d]'` (open3d-cpu and libusb-package)"
        ) from exc
