"""The one place that imports Open3D.

Open3D's Linux wheels link against ``libusb-1.0.so.0``, which a fresh machine may not have
(Debian's ``libusb-1.0-0``); without it ``import open3d`` fails. The ``libusb-package`` wheel
ships that library: :func:`import_open3d` loads it into the process (``RTLD_GLOBAL``) before
importing Open3D, so the dynamic linker finds it without root or a system package. The core of
``ladar_core`` never imports Open3D at module level; callers that need it call
:func:`import_open3d`.

:func:`scene_to_open3d` and :func:`cast_rays_open3d` put a
:class:`~ladar_core.sim.scene3d.Scene3D` into Open3D's ``RaycastingScene`` to cross-check and time
:func:`ladar_core.sim.raycast3d.cast_rays_3d` against it.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import dataclasses
import functools
import importlib
import io
import math
import os

import numpy as np

__all__ = [
    "Open3DScene",
    "Open3DUnavailableError",
    "cast_rays_open3d",
    "float32_rays",
    "import_open3d",
    "open3d_rays",
    "scene_mesh",
    "scene_to_open3d",
]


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
        # Open3D starts and announces a Jupyter web visualiser on import; the book uses none.
        os.environ.setdefault("OPEN3D_DISABLE_WEB_VISUALIZER", "true")
        with contextlib.redirect_stdout(io.StringIO()):
            o3d = importlib.import_module("open3d")
        o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
        return o3d
    except ImportError as exc:
        raise Open3DUnavailableError(
            f"open3d could not be imported ({exc}); install the extra with "
            "`pip install 'ladar-core[open3d]'` (open3d-cpu and libusb-package)"
        ) from exc


@dataclasses.dataclass(frozen=True, eq=False)
class Open3DScene:
    """A :class:`~ladar_core.sim.scene3d.Scene3D` as an Open3D ``RaycastingScene``.

    Attributes
    ----------
    raycasting_scene : open3d.t.geometry.RaycastingScene
        The triangles, in coordinates relative to ``origin``.
    origin : numpy.ndarray, shape (3,)
        Metres: the navigation-frame point the mesh's coordinates are relative to (see
        :func:`scene_to_open3d`).
    n_triangles : int
    exact : bool
        False when the scene has cylinders, which are tessellated (not exact).
    """

    raycasting_scene: object
    origin: np.ndarray
    n_triangles: int
    exact: bool


def _mesh_origin(scene) -> np.ndarray:
    """The centre of the scene's bounds, rounded to whole metres: coordinates on a metre grid
    (the built-in layouts) stay exactly representable in float32 relative to it."""
    xmin, ymin, zmin, xmax, ymax, zmax = scene.bounds()
    return np.round([0.5 * (xmin + xmax), 0.5 * (ymin + ymax), 0.5 * (zmin + zmax)])


def scene_mesh(scene, *, cylinder_segments: int = 256):
    """Triangles of a 3D scene: each bounded plane's polygon as a fan, cylinders tessellated.

    Parameters
    ----------
    scene : Scene3D
    cylinder_segments : int
        Facets around each cylinder (its side becomes an inscribed prism; ranges to it are off
        by up to ``r (1 - cos(pi / cylinder_segments))``, 0.75 mm for r = 10 m and 256).

    Returns
    -------
    vertices : numpy.ndarray, shape (V, 3)
        Metres, navigation frame, float64.
    triangles : numpy.ndarray of int, shape (T, 3)
        Vertex indices.
    """
    from .scene3d import plane_polygons

    if not (isinstance(cylinder_segments, int) and cylinder_segments >= 3):
        raise ValueError(f"Expected cylinder_segments >= 3, got {cylinder_segments!r}")
    planes = scene.bounded_planes
    polygons, counts, _ = plane_polygons(planes.normals, planes.offsets, planes.boxes)
    width = polygons.shape[1]
    keep = np.arange(width)[None] < counts[:, None]
    index = (np.cumsum(keep.ravel()) - 1).reshape(keep.shape)
    fan_ok = np.arange(2, width)[None] < counts[:, None]
    fans = np.stack(np.broadcast_arrays(index[:, :1], index[:, 1:-1], index[:, 2:]), axis=-1)[
        fan_ok
    ]
    vertices, triangles = [polygons[keep]], [fans]
    if len(scene.cylinders):
        n = cylinder_segments
        theta = 2.0 * np.pi * np.arange(n) / n
        cx, cy, r = (col[:, None] for col in scene.cylinders.T)
        ring = np.stack(np.broadcast_arrays(cx + r * np.cos(theta), cy + r * np.sin(theta)), -1)
        rings = np.empty((len(scene.cylinders), 2, n, 3))  # (C, bottom/top, n, xyz)
        rings[..., :2] = ring[:, None]
        rings[:, 0, :, 2] = scene.floor
        rings[:, 1, :, 2] = scene.ceiling
        base = len(vertices[0]) + 2 * n * np.arange(len(scene.cylinders))[:, None]
        j, k = np.arange(n)[None], (np.arange(n)[None] + 1) % n
        bottom_j, bottom_k, top_j, top_k = base + j, base + k, base + n + j, base + n + k
        sides = np.stack(
            [
                np.stack([bottom_j, bottom_k, top_k], -1),
                np.stack([bottom_j, top_k, top_j], -1),
            ],
            axis=2,
        )
        vertices.append(rings.reshape(-1, 3))
        triangles.append(sides.reshape(-1, 3))
    return np.concatenate(vertices), np.concatenate(triangles)


def scene_to_open3d(scene, *, origin=None, cylinder_segments: int = 256) -> Open3DScene:
    """Build an Open3D ``RaycastingScene`` of a 3D scene, for cross-checks and comparisons.

    Every bounded plane becomes the triangles of its polygon (two for a wall, the floor or the
    ceiling: the rectangle where the plane crosses its box); vertical cylinders become
    inscribed prisms of ``cylinder_segments`` facets. Planes are exact, cylinders are not:
    cross-check :func:`ladar_core.sim.raycast3d.cast_rays_3d` against Open3D on scenes of walls,
    floor and ceiling only (:attr:`Open3DScene.exact`).

    Open3D casts in float32 (Embree). Its vertices are stored relative to ``origin`` so that
    their magnitudes, and float32's rounding of them, stay small: a vertex 100 m from the
    origin is rounded by up to 4 micrometres.

    Parameters
    ----------
    scene : Scene3D
    origin : array_like, shape (3,), optional
        Metres; by default the centre of the scene's bounds rounded to whole metres.
    cylinder_segments : int
        Facets per cylinder.

    Returns
    -------
    Open3DScene

    Raises
    ------
    Open3DUnavailableError
        When Open3D cannot be imported.
    """
    o3d = import_open3d()
    origin = _mesh_origin(scene) if origin is None else np.asarray(origin, dtype=float)
    if origin.shape != (3,) or not np.all(np.isfinite(origin)):
        raise ValueError(f"Expected a finite origin with shape (3,), got {origin.shape}")
    vertices, triangles = scene_mesh(scene, cylinder_segments=cylinder_segments)
    raycasting = o3d.t.geometry.RaycastingScene()
    raycasting.add_triangles(
        o3d.core.Tensor((vertices - origin).astype(np.float32)),
        o3d.core.Tensor(triangles.astype(np.uint32)),
    )
    origin.setflags(write=False)
    return Open3DScene(
        raycasting_scene=raycasting,
        origin=origin,
        n_triangles=len(triangles),
        exact=not len(scene.cylinders),
    )


def open3d_rays(o3d_scene: Open3DScene, origins, directions) -> np.ndarray:
    """The rays as Open3D receives them: ``(ox, oy, oz, dx, dy, dz)`` in float32, origins
    relative to the scene's origin.

    Parameters
    ----------
    o3d_scene : Open3DScene
    origins : array_like, shape (3,) or (B, 3)
        Metres, navigation frame.
    directions : array_like, shape (B, 3)
        Unit vectors.

    Returns
    -------
    numpy.ndarray of float32, shape (B, 6)
    """
    d = np.asarray(directions, dtype=float)
    if d.ndim != 2 or d.shape[1] != 3:
        raise ValueError(f"Expected directions with shape (B, 3), got {d.shape}")
    o = np.asarray(origins, dtype=float)
    if o.shape != (3,) and o.shape != d.shape:
        raise ValueError(f"Expected origins with shape (3,) or {d.shape}, got {o.shape}")
    rays = np.empty((d.shape[0], 6), dtype=np.float32)
    rays[:, :3] = o - o3d_scene.origin
    rays[:, 3:] = d
    return rays


def float32_rays(o3d_scene: Open3DScene, origins, directions):
    """The float64 rays that Open3D actually casts once it has rounded them to float32.

    Casting these with :func:`ladar_core.sim.raycast3d.cast_rays_3d` compares the two ray casters
    on identical inputs, leaving out the rounding of the rays themselves (which, at grazing
    incidence, moves a hit by far more than the casters' own arithmetic does).

    Returns
    -------
    origins : numpy.ndarray, shape (B, 3)
        Metres, navigation frame.
    directions : numpy.ndarray, shape (B, 3)
        Within 1e-7 of unit length.
    """
    rays = open3d_rays(o3d_scene, origins, directions).astype(float)
    return rays[:, :3] + o3d_scene.origin, rays[:, 3:]


def cast_rays_open3d(
    o3d_scene: Open3DScene, origins, directions, max_range: float = math.inf, *, nthreads: int = 0
) -> np.ndarray:
    """Ranges along rays by Open3D's ray caster (float32), for comparison with
    :func:`ladar_core.sim.raycast3d.cast_rays_3d`.

    Parameters
    ----------
    o3d_scene : Open3DScene
        From :func:`scene_to_open3d`.
    origins : array_like, shape (3,) or (B, 3)
        Metres, navigation frame.
    directions : array_like, shape (B, 3)
        Unit vectors, navigation frame.
    max_range : float
        Hits at or beyond this range (metres) are "no return".
    nthreads : int
        Threads Open3D may use; 0 lets it use all cores.

    Returns
    -------
    numpy.ndarray, shape (B,)
        Metres (float64 holding float32 values); ``inf`` where the ray hits nothing.
    """
    o3d = import_open3d()
    rays = o3d.core.Tensor(open3d_rays(o3d_scene, origins, directions))
    hits = o3d_scene.raycasting_scene.cast_rays(rays, nthreads=nthreads)
    ranges = hits["t_hit"].numpy().astype(float)
    ranges[~(ranges < max_range)] = math.inf
    return ranges
