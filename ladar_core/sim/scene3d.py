"""3D environments: bounded planes, a floor and a ceiling, vertical cylinders.

The thesis (section 3.2, "Simulation in 3D") turns the 2D layout of the ANT Center into 3D by
defining each wall as "an infinite planar surface" and storing, to define its limits, "the
minimum and maximum x, y, and z values for each wall which is referenced when checking for a
measurement intersection"; "a floor and ceiling were placed as a flat plane 3 meters apart".
:class:`Scene3D` stores exactly that:

* each bounded plane as a unit normal ``n`` and an offset ``d`` (the plane is ``n . x = d``)
  plus its axis-aligned box ``[min, max]`` in x, y and z; the surface is the part of the plane
  inside the box (for a vertical wall built from a 2D segment, the rectangle standing on it);
* a floor at ``z = floor`` and a ceiling at ``z = ceiling`` (default 0 and 3 m), each covering
  the horizontal bounding box of the scene's walls and cylinders;
* vertical cylinders ``(cx, cy, radius)`` from the 2D circles, from the floor to the ceiling.

Planes need not be vertical: a scene file may hold any bounded plane (a ramp, a sloping roof).
:func:`extrude` turns a :class:`~ladar_core.sim.scene.Scene2D` into a 3D scene and
:func:`builtin_scene_3d` does so for the built-in layouts. Scenes serialise to a versioned JSON
document (schema ``ladar-scene-3d``, see :meth:`Scene3D.to_dict`), read and written by
:func:`ladar_core.io.read_scene` and :func:`ladar_core.io.write_scene`.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .scene import BUILTIN_SCENES, MAX_COORDINATE, Scene2D, builtin_scene

__all__ = [
    "SCENE3D_SCHEMA",
    "SCENE3D_VERSION",
    "BoundedPlanes",
    "Scene3D",
    "builtin_scene_3d",
    "extrude",
    "plane_polygons",
]

SCENE3D_SCHEMA = "ladar-scene-3d"
SCENE3D_VERSION = 1

_ON_PLANE = 1e-9
"""Metres: a box corner this close to its plane lies on it; polygon vertices this close merge."""
_MIN_AREA = 1e-12
"""Square metres: a bounded plane whose surface is smaller than this is degenerate."""

# The 8 corners of a box as (x, y, z) choices of min (0) or max (1), and its 12 edges.
_CORNER_BITS = np.array([[(i >> k) & 1 for k in range(3)] for i in range(8)])
_EDGES = np.array([(i, i | (1 << k)) for i in range(8) for k in range(3) if not i & (1 << k)])
_MAX_VERTICES = len(_CORNER_BITS) + len(_EDGES)


@dataclasses.dataclass(frozen=True, eq=False)
class BoundedPlanes:
    """Planes ``n . x = d`` limited to axis-aligned boxes: what a ray caster intersects.

    Attributes
    ----------
    normals : numpy.ndarray, shape (P, 3)
        Unit normals.
    offsets : numpy.ndarray, shape (P,)
        Metres.
    boxes : numpy.ndarray, shape (P, 2, 3)
        ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` in metres.
    names : tuple of str
        One label per plane.
    """

    normals: np.ndarray
    offsets: np.ndarray
    boxes: np.ndarray
    names: tuple[str, ...]

    def __len__(self) -> int:
        return self.offsets.shape[0]


def _unit_normals(normals: np.ndarray, offsets: np.ndarray):
    """Scale ``n . x = d`` so that ``|n| = 1``; already-unit normals are kept bit for bit so
    that a scene survives any number of JSON round trips unchanged."""
    norm = np.linalg.norm(normals, axis=1)
    scale = np.where(np.abs(norm - 1.0) > 1e-12, norm, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return normals / scale[:, None], offsets / scale


def plane_polygons(normals, offsets, boxes):
    """The surface of each bounded plane: the convex polygon where the plane crosses its box.

    Parameters
    ----------
    normals : array_like, shape (P, 3)
        Unit normals.
    offsets : array_like, shape (P,)
        Metres; plane ``p`` is ``normals[p] . x = offsets[p]``.
    boxes : array_like, shape (P, 2, 3)
        ``[min, max]`` corners in metres.

    Returns
    -------
    vertices : numpy.ndarray, shape (P, K, 3)
        Polygon vertices in metres, in order around the polygon (counter-clockwise seen from the
        side the normal points to); rows from ``counts[p]`` on are NaN. ``K = 20``, the most
        candidates (8 corners and 12 edge crossings) a plane and a box can give.
    counts : numpy.ndarray of int, shape (P,)
        Number of distinct vertices of each polygon (0 when the plane misses its box).
    areas : numpy.ndarray, shape (P,)
        Square metres.
    """
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    d = np.asarray(offsets, dtype=float).reshape(-1)
    box = np.asarray(boxes, dtype=float).reshape(-1, 2, 3)
    count = n.shape[0]
    corners = np.where(_CORNER_BITS[None].astype(bool), box[:, 1:2, :], box[:, 0:1, :])
    side = np.einsum("pcj,pj->pc", corners, n) - d[:, None]
    on_plane = np.abs(side) <= _ON_PLANE
    a, b = _EDGES[:, 0], _EDGES[:, 1]
    sa, sb = side[:, a], side[:, b]
    crosses = (sa * sb < 0) & ~on_plane[:, a] & ~on_plane[:, b]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(crosses, sa / (sa - sb), 0.0)
    crossing = corners[:, a] + u[..., None] * (corners[:, b] - corners[:, a])
    points = np.concatenate([corners, crossing], axis=1)
    valid = np.concatenate([on_plane, crosses], axis=1)
    close = np.linalg.norm(points[:, :, None] - points[:, None], axis=-1) <= _ON_PLANE
    earlier = np.tril(np.ones((_MAX_VERTICES, _MAX_VERTICES), dtype=bool), k=-1)
    valid &= ~np.any(close & earlier[None] & valid[:, None, :], axis=2)
    counts = valid.sum(axis=1)
    # In-plane axes (u, v) with u x v = n, and each vertex's angle about the centroid.
    helper = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    axis_u = np.cross(helper, n)
    axis_u /= np.linalg.norm(axis_u, axis=1, keepdims=True)
    axis_v = np.cross(n, axis_u)
    with np.errstate(invalid="ignore", divide="ignore"):
        centroid = np.where(valid[..., None], points, 0.0).sum(axis=1) / counts[:, None]
    rel = points - centroid[:, None]
    angle = np.arctan2(np.einsum("pkj,pj->pk", rel, axis_v), np.einsum("pkj,pj->pk", rel, axis_u))
    order = np.argsort(np.where(valid, angle, np.inf), axis=1, kind="stable")
    vertices = np.take_along_axis(points, order[..., None], axis=1)
    ranked = np.arange(_MAX_VERTICES)[None] < counts[:, None]
    vertices[~ranked] = np.nan
    # Fan triangles (0, i, i + 1) from the first vertex give the area.
    first = vertices[:, :1]
    fan = np.cross(vertices[:, 1:-1] - first, vertices[:, 2:] - first)
    fan_ok = np.arange(1, _MAX_VERTICES - 1)[None] + 1 < counts[:, None]
    areas = 0.5 * np.where(fan_ok, np.einsum("pkj,pj->pk", np.nan_to_num(fan), n), 0.0).sum(axis=1)
    return vertices, counts.reshape(count), np.abs(areas)


@dataclasses.dataclass(frozen=True, eq=False)
class Scene3D:
    """A 3D environment of bounded planes, a floor, a ceiling and vertical cylinders.

    Parameters
    ----------
    normals : array_like, shape (P, 3)
        Plane normals; scaled to unit length (with the offsets) when they are not.
    offsets : array_like, shape (P,)
        Metres; plane ``p`` is ``normals[p] . x = offsets[p]``.
    boxes : array_like, shape (P, 2, 3)
        Each plane's limits ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` in metres.
    cylinders : array_like, shape (C, 3)
        Vertical cylinders ``(cx, cy, radius)`` in metres, from the floor to the ceiling.
    floor, ceiling : float
        Heights of the floor and the ceiling, metres (ceiling > floor). Both cover the
        horizontal bounding box of the planes and cylinders (for a scene of a single straight
        wall, a strip of zero width).
    name : str
    description : str
    plane_names : tuple of str, optional
        One label per plane; empty strings when not given.

    Raises
    ------
    ValueError
        On wrong shapes, non-finite numbers, a zero normal, a box whose minimum exceeds its
        maximum, a plane that does not cross its box in a surface (degenerate), a non-positive
        radius, ``ceiling <= floor``, or a scene with no plane and no cylinder.
    """

    normals: np.ndarray
    offsets: np.ndarray
    boxes: np.ndarray
    cylinders: np.ndarray = dataclasses.field(default_factory=lambda: np.empty((0, 3)))
    floor: float = 0.0
    ceiling: float = 3.0
    name: str = "scene"
    description: str = ""
    plane_names: tuple[str, ...] = ()

    def __post_init__(self):
        where = f"scene {self.name!r}"
        try:
            normals = np.array(self.normals, dtype=float).reshape(-1, 3)
            offsets = np.array(self.offsets, dtype=float).reshape(-1)
            boxes = np.array(self.boxes, dtype=float).reshape(-1, 2, 3)
            cylinders = np.array(self.cylinders, dtype=float).reshape(-1, 3)
            floor, ceiling = float(self.floor), float(self.ceiling)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"{where}: expected normals (P, 3), offsets (P,), boxes (P, 2, 3) "
                f"and cylinders (C, 3) of numbers ({exc})"
            ) from None
        count = normals.shape[0]
        if offsets.shape != (count,) or boxes.shape[0] != count:
            raise ValueError(
                f"{where}: expected one offset and one box per normal, got {count} normals, "
                f"{offsets.size} offsets and {boxes.shape[0]} boxes"
            )
        arrays = (normals, offsets, boxes, cylinders, np.array([floor, ceiling]))
        if not all(np.all(np.isfinite(a)) for a in arrays):
            raise ValueError(f"{where}: expected finite coordinates")
        if not ceiling > floor:
            raise ValueError(f"{where}: expected ceiling > floor, got {ceiling!r} <= {floor!r}")
        largest = max(float(np.abs(a).max(initial=0.0)) for a in arrays[1:])
        if largest > MAX_COORDINATE:
            raise ValueError(
                f"{where}: a coordinate of {largest:.3g} m; scene coordinates must lie within "
                f"±{MAX_COORDINATE:.0e} m (the ray casting's arithmetic overflows beyond)"
            )
        norm = np.linalg.norm(normals, axis=1)
        if np.any(norm < 1e-12):
            i = int(np.flatnonzero(norm < 1e-12)[0])
            raise ValueError(f"{where}: plane {i} is degenerate (zero normal)")
        normals, offsets = _unit_normals(normals, offsets)
        if np.any(boxes[:, 0] > boxes[:, 1]):
            i = int(np.flatnonzero(np.any(boxes[:, 0] > boxes[:, 1], axis=1))[0])
            raise ValueError(f"{where}: plane {i} has a box whose minimum exceeds its maximum")
        _, _, areas = plane_polygons(normals, offsets, boxes)
        if np.any(areas < _MIN_AREA):
            i = int(np.flatnonzero(areas < _MIN_AREA)[0])
            raise ValueError(
                f"{where}: plane {i} is degenerate: it crosses its box in no surface "
                f"(area {areas[i]:.3g} m^2)"
            )
        if np.any(cylinders[:, 2] <= 0):
            i = int(np.flatnonzero(cylinders[:, 2] <= 0)[0])
            raise ValueError(f"{where}: cylinder {i} has a non-positive radius")
        if count + cylinders.shape[0] == 0:
            raise ValueError(f"{where}: expected at least one plane or cylinder")
        names = tuple(self.plane_names) or ("",) * count
        if len(names) != count:
            raise ValueError(f"{where}: {len(names)} plane names for {count} planes")
        for arr in (normals, offsets, boxes, cylinders):
            arr.setflags(write=False)
        set_field = functools.partial(object.__setattr__, self)
        set_field("normals", normals)
        set_field("offsets", offsets)
        set_field("boxes", boxes)
        set_field("cylinders", cylinders)
        set_field("floor", floor)
        set_field("ceiling", ceiling)
        set_field("plane_names", tuple(str(n) for n in names))

    @property
    def height(self) -> float:
        """Floor to ceiling, metres."""
        return self.ceiling - self.floor

    def horizontal_bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the planes' boxes and the cylinders, metres."""
        lows = [self.boxes[:, 0, :2]]
        highs = [self.boxes[:, 1, :2]]
        if len(self.cylinders):
            c, r = self.cylinders[:, :2], self.cylinders[:, 2:]
            lows.append(c - r)
            highs.append(c + r)
        xmin, ymin = np.concatenate(lows).min(axis=0)
        xmax, ymax = np.concatenate(highs).max(axis=0)
        return float(xmin), float(ymin), float(xmax), float(ymax)

    def bounds(self) -> tuple[float, float, float, float, float, float]:
        """``(xmin, ymin, zmin, xmax, ymax, zmax)``, metres: the horizontal bounds between the
        floor and the ceiling, the space a vehicle may occupy."""
        xmin, ymin, xmax, ymax = self.horizontal_bounds()
        return xmin, ymin, self.floor, xmax, ymax, self.ceiling

    @functools.cached_property
    def bounded_planes(self) -> BoundedPlanes:
        """Every plane the rays can hit: the scene's planes, then the floor and the ceiling."""
        xmin, ymin, xmax, ymax = self.horizontal_bounds()
        horizontal = np.array(
            [
                [[xmin, ymin, self.floor], [xmax, ymax, self.floor]],
                [[xmin, ymin, self.ceiling], [xmax, ymax, self.ceiling]],
            ]
        )
        planes = BoundedPlanes(
            normals=np.concatenate([self.normals, [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]]),
            offsets=np.concatenate([self.offsets, [self.floor, self.ceiling]]),
            boxes=np.concatenate([self.boxes, horizontal]),
            names=(*self.plane_names, "floor", "ceiling"),
        )
        for arr in (planes.normals, planes.offsets, planes.boxes):
            arr.setflags(write=False)
        return planes

    def to_dict(self) -> dict:
        """The scene as a JSON-ready dictionary (schema ``ladar-scene-3d``, version 1)."""
        return {
            "schema": SCENE3D_SCHEMA,
            "version": SCENE3D_VERSION,
            "name": self.name,
            "description": self.description,
            "units": "m",
            "floor": self.floor,
            "ceiling": self.ceiling,
            "planes": [
                {
                    "normal": n.tolist(),
                    "offset": float(d),
                    "min": box[0].tolist(),
                    "max": box[1].tolist(),
                    "name": name,
                }
                for n, d, box, name in zip(
                    self.normals, self.offsets, self.boxes, self.plane_names, strict=True
                )
            ],
            "cylinders": [
                {"center": c[:2].tolist(), "radius": float(c[2])} for c in self.cylinders
            ],
        }

    @classmethod
    def from_dict(cls, doc: dict) -> Scene3D:
        """Build a scene from :meth:`to_dict` output.

        Raises
        ------
        ValueError
            When the document is not a ``ladar-scene-3d`` of a known version, a field is
            missing or malformed, or the scene is invalid.
        """
        if not isinstance(doc, dict) or doc.get("schema") != SCENE3D_SCHEMA:
            raise ValueError(f"not a {SCENE3D_SCHEMA!r} document (missing or wrong 'schema' field)")
        version = doc.get("version")
        if version != SCENE3D_VERSION:
            raise ValueError(
                f"unsupported 3D scene version {version!r}; expected {SCENE3D_VERSION}"
            )
        if doc.get("units", "m") != "m":
            raise ValueError(f"unsupported units {doc.get('units')!r}; expected 'm'")
        try:
            planes = doc.get("planes", [])
            cylinders = doc.get("cylinders", [])
            normals = np.array([p["normal"] for p in planes], dtype=float).reshape(-1, 3)
            offsets = np.array([p["offset"] for p in planes], dtype=float).reshape(-1)
            boxes = np.array([[p["min"], p["max"]] for p in planes], dtype=float)
            names = tuple(str(p.get("name", "")) for p in planes)
            cyl = np.array([[*c["center"], c["radius"]] for c in cylinders], dtype=float)
            floor = float(doc.get("floor", 0.0))
            ceiling = float(doc.get("ceiling", 3.0))
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise ValueError(f"malformed 3D scene primitive: {exc!r}") from None
        return cls(
            normals=normals,
            offsets=offsets,
            boxes=boxes.reshape(-1, 2, 3),
            cylinders=cyl.reshape(-1, 3),
            floor=floor,
            ceiling=ceiling,
            name=str(doc.get("name", "scene")),
            description=str(doc.get("description", "")),
            plane_names=names,
        )


def extrude(scene: Scene2D, floor: float = 0.0, ceiling: float = 3.0) -> Scene3D:
    """Stand a 2D layout up between a floor and a ceiling.

    Each segment becomes a vertical wall: the plane through the segment with the horizontal
    normal ``(ey, -ex, 0) / |e|`` (``e`` the segment's direction), bounded by the segment's
    x and y extent and by ``[floor, ceiling]`` in z. Each circle becomes a vertical cylinder.

    Parameters
    ----------
    scene : Scene2D
    floor, ceiling : float
        Metres.

    Returns
    -------
    Scene3D
        Named as ``scene``; a horizontal scan of it at any height between floor and ceiling
        sees what a 2D scan of ``scene`` sees.
    """
    if not (math.isfinite(floor) and math.isfinite(ceiling) and ceiling > floor):
        raise ValueError(f"Expected finite floor < ceiling in metres, got {floor!r}, {ceiling!r}")
    start = scene.segments[:, 0]
    edge = scene.segments[:, 1] - start
    length = np.linalg.norm(edge, axis=1)
    normals = np.column_stack([edge[:, 1] / length, -edge[:, 0] / length, np.zeros(len(edge))])
    offsets = np.einsum("ij,ij->i", normals[:, :2], start)
    count = len(edge)
    boxes = np.empty((count, 2, 3))
    boxes[:, 0, :2] = scene.segments.min(axis=1)
    boxes[:, 1, :2] = scene.segments.max(axis=1)
    boxes[:, 0, 2] = floor
    boxes[:, 1, 2] = ceiling
    return Scene3D(
        normals=normals,
        offsets=offsets,
        boxes=boxes,
        cylinders=scene.circles,
        floor=floor,
        ceiling=ceiling,
        name=scene.name,
        description=f"{scene.description}; walls {ceiling - floor:g} m high",
        plane_names=scene.segment_names,
    )


def builtin_scene_3d(name: str, floor: float = 0.0, ceiling: float = 3.0) -> Scene3D:
    """A built-in layout (``room100``, ``ant``, ``hallway``) extruded to 3D.

    The floor and ceiling are 3 m apart by default, as in the thesis.

    Raises
    ------
    KeyError
        Naming the built-in scenes when ``name`` is not one of them.
    """
    if name.strip().lower() not in BUILTIN_SCENES:
        raise KeyError(f"unknown scene {name!r}; built-in scenes: {', '.join(BUILTIN_SCENES)}")
    return extrude(builtin_scene(name), floor=floor, ceiling=ceiling)
