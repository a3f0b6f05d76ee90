"""2D environments: wall segments and circles, and the built-in scenes.

A scene is what the simulated laser sees: line segments (walls) and circles (poles, people).
Scenes serialise to a small versioned JSON document (see :meth:`Scene2D.to_dict`);
:func:`ladar_core.io.read_scene` and :func:`ladar_core.io.write_scene` read and write files; the
built-in scenes' JSON copies are package data (:func:`builtin_scene_file`).

Built-in scenes
---------------
``room100``
    Fig 3.1 of the thesis: two walls of a 100 m square room, (0, 0)-(0, 100) and
    (0, 100)-(100, 100), and a circle of radius 10 m at (50, 50).
``ant``
    An ANT-Center-like layout reconstructed from the thesis's text (section 3.2 and Fig 3.4,
    4.2). The text gives no dimensions, only that the walls were "mapped to the nearest meter",
    that the room "is a horseshoe shape due to a temporary office setup with portable walls in the
    center", that "long hallways" lie "just outside the entrance" and are modelled as extending
    "100 meters in both directions", and that Profile 3, which is Profile 1 shifted 3 m in x,
    "flies into the hallway and back". The dimensions chosen, all whole metres:

    * main room 21 m (x) by 15 m (y), corner at the origin. Fig 4.2 draws the room with axis ticks
      up to about 20 m. A 15 m width is used rather than 14 m or 16 m so that the room's own
      parallel walls do not lie 2 m (half the thesis's 4 m modulo window) apart modulo 4 m, which
      ties two translation peaks (the modulo window aliases: features half a window apart give
      two equal peaks). With the office,
      some walls still do: x = 0 and x = 14, x = 7 and x = 21 are 14 m apart, 2 m modulo 4 m —
      as any real room may; the thesis-exact matcher meets the alias there;
    * the temporary office: portable walls enclosing x in [7, 14], y in [0, 8], standing against
      the south wall, which turns the free floor into a horseshoe (U) of 7 m wide arms around it;
    * the entrance: a 2 m double door in the east wall, y in [11, 13], so that a path in the east
      arm 1.5 m from the wall, shifted 3 m in x, passes through it;
    * the hallway: 3 m wide (x in [21, 24]) behind the door, running 100 m north and 100 m south
      of the door's centre (y in [-88, 112]), closed at both ends. The room's east wall is modelled
      as a thin wall shared with the hallway.

    That is the eight flat perpendicular walls of the room and office plus the hallway's walls.
``hallway``
    A plain straight hallway, 100 m long and 2.5 m wide, closed at both ends
    (x in [0, 100], y in [0, 2.5]).
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
from importlib.resources.abc import Traversable

import numpy as np

from .names import BUILTIN_SCENE_NAMES

__all__ = [
    "BUILTIN_SCENES",
    "MAX_COORDINATE",
    "SCENE_SCHEMA",
    "SCENE_VERSION",
    "Scene2D",
    "builtin_scene",
    "builtin_scene_file",
]

SCENE_SCHEMA = "ladar-scene"
SCENE_VERSION = 1
MAX_COORDINATE = 1e6
"""Largest magnitude of a scene coordinate or radius, metres (1000 km). The ray casting
multiplies coordinates together; far beyond this the products overflow and walls silently
vanish from the scans (a wall to (1e308, 1e308) does), so a scene reaching beyond it is
refused."""


@dataclasses.dataclass(frozen=True, eq=False)
class Scene2D:
    """A planar environment made of wall segments and circles.

    Parameters
    ----------
    segments : array_like, shape (S, 2, 2)
        Wall segments ``[[x1, y1], [x2, y2]]`` in metres.
    circles : array_like, shape (C, 3)
        Circles ``(cx, cy, radius)`` in metres.
    name : str
        Short name.
    description : str
        One line on what the scene is.
    segment_names : tuple of str, optional
        One label per segment (for figures); empty strings when not given.
    floor : sequence of array_like, each shape (K, 2), K >= 3, optional
        The walkable floor as polygons in metres (vertices in order, closed implicitly): where
        :func:`ladar_core.sim.free_space.free_poses` draws poses. A point is on the floor when it
        is inside an odd number of them (so a polygon inside another is a hole). Empty (the
        default): the bounding box of the walls.

    Raises
    ------
    ValueError
        On wrong shapes, non-finite numbers, coordinates or radii larger than
        :data:`MAX_COORDINATE` (1e6 m) in magnitude, zero-length segments, non-positive radii,
        a floor polygon of fewer than three vertices or a scene with nothing in it.
    """

    segments: np.ndarray
    circles: np.ndarray = dataclasses.field(default_factory=lambda: np.empty((0, 3)))
    name: str = "scene"
    description: str = ""
    segment_names: tuple[str, ...] = ()
    floor: tuple[np.ndarray, ...] = ()

    def __post_init__(self):
        segments = np.array(self.segments, dtype=float).reshape(-1, 2, 2)
        circles = np.array(self.circles, dtype=float).reshape(-1, 3)
        if not (np.all(np.isfinite(segments)) and np.all(np.isfinite(circles))):
            raise ValueError(f"scene {self.name!r}: expected finite coordinates")
        _check_magnitude(
            self.name, "segment", np.abs(segments).reshape(-1, 4).max(axis=1, initial=0)
        )
        _check_magnitude(self.name, "circle", np.abs(circles).max(axis=1, initial=0))
        lengths = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1)
        if np.any(lengths <= 0):
            i = int(np.flatnonzero(lengths <= 0)[0])
            raise ValueError(f"scene {self.name!r}: segment {i} has zero length")
        if np.any(circles[:, 2] <= 0):
            i = int(np.flatnonzero(circles[:, 2] <= 0)[0])
            raise ValueError(f"scene {self.name!r}: circle {i} has a non-positive radius")
        if segments.shape[0] + circles.shape[0] == 0:
            raise ValueError(f"scene {self.name!r}: expected at least one segment or circle")
        names = tuple(self.segment_names) or ("",) * segments.shape[0]
        if len(names) != segments.shape[0]:
            raise ValueError(
                f"scene {self.name!r}: {len(names)} segment names for {segments.shape[0]} segments"
            )
        floor = tuple(self._checked_polygon(i, polygon) for i, polygon in enumerate(self.floor))
        for arr in (segments, circles, *floor):
            arr.setflags(write=False)
        object.__setattr__(self, "floor", floor)
        object.__setattr__(self, "segments", segments)
        object.__setattr__(self, "circles", circles)
        object.__setattr__(self, "segment_names", tuple(str(n) for n in names))

    def _checked_polygon(self, index: int, polygon) -> np.ndarray:
        try:
            vertices = np.array(polygon, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"scene {self.name!r}: floor polygon {index} is not numbers") from None
        if vertices.ndim != 2 or vertices.shape[1] != 2 or vertices.shape[0] < 3:
            raise ValueError(
                f"scene {self.name!r}: floor polygon {index} must be K >= 3 (x, y) vertices, "
                f"got shape {vertices.shape}"
            )
        if not np.all(np.isfinite(vertices)):
            raise ValueError(f"scene {self.name!r}: floor polygon {index}: expected finite numbers")
        _check_magnitude(self.name, f"floor polygon {index} vertex", np.abs(vertices).max(axis=1))
        return vertices

    def floor_bounds(self) -> tuple[float, float, float, float]:
        """Bounding box ``(xmin, ymin, xmax, ymax)`` of the floor in metres (of the walls when the
        scene has no floor polygons)."""
        if not self.floor:
            return self.bounds()
        vertices = np.concatenate(self.floor)
        (xmin, ymin), (xmax, ymax) = vertices.min(axis=0), vertices.max(axis=0)
        return float(xmin), float(ymin), float(xmax), float(ymax)

    def on_floor(self, points) -> np.ndarray:
        """Whether each point is on the floor (inside an odd number of floor polygons; inside the
        walls' bounding box when there are none).

        Parameters
        ----------
        points : array_like, shape (n, 2)
            Positions in metres.

        Returns
        -------
        numpy.ndarray of bool, shape (n,)
        """
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if not self.floor:
            xmin, ymin, xmax, ymax = self.bounds()
            return (p[:, 0] >= xmin) & (p[:, 0] <= xmax) & (p[:, 1] >= ymin) & (p[:, 1] <= ymax)
        inside = np.zeros(p.shape[0], dtype=bool)
        for polygon in self.floor:
            a, b = polygon, np.roll(polygon, -1, axis=0)
            x, y = p[:, None, 0], p[:, None, 1]
            straddles = (a[None, :, 1] > y) != (b[None, :, 1] > y)
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (y - a[None, :, 1]) / (b[None, :, 1] - a[None, :, 1])
            crossing_x = a[None, :, 0] + t * (b[None, :, 0] - a[None, :, 0])
            crossings = np.count_nonzero(straddles & (x < crossing_x), axis=1)
            inside ^= crossings % 2 == 1
        return inside

    def bounds(self) -> tuple[float, float, float, float]:
        """Axis-aligned bounding box ``(xmin, ymin, xmax, ymax)`` in metres."""
        pts = [self.segments.reshape(-1, 2)]
        if len(self.circles):
            c, r = self.circles[:, :2], self.circles[:, 2:]
            pts += [c - r, c + r]
        allpts = np.concatenate(pts)
        xmin, ymin = allpts.min(axis=0)
        xmax, ymax = allpts.max(axis=0)
        return float(xmin), float(ymin), float(xmax), float(ymax)

    def distance_to_walls(self, points) -> np.ndarray:
        """Shortest distance from each point to any segment or circle outline.

        Parameters
        ----------
        points : array_like, shape (n, 2)
            Positions in metres.

        Returns
        -------
        numpy.ndarray, shape (n,)
            Metres.
        """
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        best = np.full(p.shape[0], math.inf)
        if len(self.segments):
            a = self.segments[:, 0]
            ab = self.segments[:, 1] - a
            ap = p[:, None, :] - a[None]
            u = np.clip(np.sum(ap * ab, axis=-1) / np.sum(ab * ab, axis=-1), 0.0, 1.0)
            d = np.linalg.norm(ap - u[..., None] * ab, axis=-1)
            best = np.minimum(best, d.min(axis=1))
        if len(self.circles):
            dc = np.linalg.norm(p[:, None, :] - self.circles[None, :, :2], axis=-1)
            best = np.minimum(best, np.abs(dc - self.circles[None, :, 2]).min(axis=1))
        return best

    def to_dict(self) -> dict:
        """The scene as a JSON-ready dictionary (schema ``ladar-scene``, version 1)."""
        return {
            "schema": SCENE_SCHEMA,
            "version": SCENE_VERSION,
            "name": self.name,
            "description": self.description,
            "units": "m",
            "segments": [
                {"start": seg[0].tolist(), "end": seg[1].tolist(), "name": name}
                for seg, name in zip(self.segments, self.segment_names, strict=True)
            ],
            "circles": [{"center": c[:2].tolist(), "radius": float(c[2])} for c in self.circles],
            **({"floor": [polygon.tolist() for polygon in self.floor]} if self.floor else {}),
        }

    @classmethod
    def from_dict(cls, doc: dict) -> Scene2D:
        """Build a scene from :meth:`to_dict` output.

        Raises
        ------
        ValueError
            When the document is not a ``ladar-scene`` of a known version or a field is
            missing or malformed.
        """
        if not isinstance(doc, dict) or doc.get("schema") != SCENE_SCHEMA:
            raise ValueError(f"not a {SCENE_SCHEMA!r} document (missing or wrong 'schema' field)")
        version = doc.get("version")
        if version != SCENE_VERSION:
            raise ValueError(f"unsupported scene version {version!r}; expected {SCENE_VERSION}")
        if doc.get("units", "m") != "m":
            raise ValueError(f"unsupported units {doc.get('units')!r}; expected 'm'")
        try:
            segs = doc.get("segments", [])
            circles = doc.get("circles", [])
            segments = [[s["start"], s["end"]] for s in segs]
            names = tuple(s.get("name", "") for s in segs)
            circ = [[*c["center"], c["radius"]] for c in circles]
            seg_arr = np.array(segments, dtype=float).reshape(-1, 2, 2)
            circ_arr = np.array(circ, dtype=float).reshape(-1, 3)
            floor = doc.get("floor", [])
            if not isinstance(floor, list):
                raise TypeError(f"'floor' must be a list of polygons, got {type(floor).__name__}")
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"malformed scene primitive: {exc}") from None
        return cls(
            segments=seg_arr,
            circles=circ_arr,
            name=str(doc.get("name", "scene")),
            description=str(doc.get("description", "")),
            segment_names=names,
            floor=tuple(floor),
        )


def _check_magnitude(scene: str, kind: str, largest: np.ndarray) -> None:
    """Refuse the first primitive whose largest coordinate (or radius) in magnitude,
    ``largest`` (K,), exceeds :data:`MAX_COORDINATE`."""
    if np.any(largest > MAX_COORDINATE):
        i = int(np.flatnonzero(largest > MAX_COORDINATE)[0])
        what = "a coordinate or radius" if kind == "circle" else "a coordinate"
        raise ValueError(
            f"scene {scene!r}: {kind} {i} has {what} of {largest[i]:.3g} m; scene coordinates "
            f"must lie within ±{MAX_COORDINATE:g} m (beyond that the ray casting overflows)"
        )


def _room100() -> Scene2D:
    return Scene2D(
        segments=[[[0, 0], [0, 100]], [[0, 100], [100, 100]]],
        circles=[[50, 50, 10]],
        name="room100",
        description="Fig 3.1: two walls of a 100 m square room and a circle of radius 10 m",
        segment_names=("west wall", "north wall"),
    )


def _ant() -> Scene2D:
    room_x, room_y = 21.0, 15.0
    office_x0, office_x1, office_y = 7.0, 14.0, 8.0
    door_y0, door_y1 = 11.0, 13.0
    hall_x1 = room_x + 3.0
    door_mid = 0.5 * (door_y0 + door_y1)
    hall_y0, hall_y1 = door_mid - 100.0, door_mid + 100.0
    walls = {
        "room west wall": [[0, 0], [0, room_y]],
        "room north wall": [[0, room_y], [room_x, room_y]],
        "room south wall, west of office": [[0, 0], [office_x0, 0]],
        "room south wall, east of office": [[office_x1, 0], [room_x, 0]],
        "office west wall (portable)": [[office_x0, 0], [office_x0, office_y]],
        "office north wall (portable)": [[office_x0, office_y], [office_x1, office_y]],
        "office east wall (portable)": [[office_x1, office_y], [office_x1, 0]],
        "room east wall / hallway west wall, south of door": [[room_x, hall_y0], [room_x, door_y0]],
        "room east wall / hallway west wall, north of door": [[room_x, door_y1], [room_x, hall_y1]],
        "hallway east wall": [[hall_x1, hall_y0], [hall_x1, hall_y1]],
        "hallway south end": [[room_x, hall_y0], [hall_x1, hall_y0]],
        "hallway north end": [[room_x, hall_y1], [hall_x1, hall_y1]],
    }
    return Scene2D(
        segments=list(walls.values()),
        name="ant",
        description=(
            "ANT-Center-like horseshoe room (21 m x 15 m) around a 7 m x 8 m portable-wall office, "
            "with a 2 m door to a 3 m hallway running 100 m both ways"
        ),
        segment_names=tuple(walls),
        floor=(
            [
                [0, 0],
                [office_x0, 0],
                [office_x0, office_y],
                [office_x1, office_y],
                [office_x1, 0],
                [room_x, 0],
                [room_x, room_y],
                [0, room_y],
            ],
        ),
    )


def _hallway() -> Scene2D:
    length, width = 100.0, 2.5
    walls = {
        "south wall": [[0, 0], [length, 0]],
        "north wall": [[0, width], [length, width]],
        "west end": [[0, 0], [0, width]],
        "east end": [[length, 0], [length, width]],
    }
    return Scene2D(
        segments=list(walls.values()),
        name="hallway",
        description="a plain hallway, 100 m long and 2.5 m wide",
        segment_names=tuple(walls),
        floor=([[0, 0], [length, 0], [length, width], [0, width]],),
    )


BUILTIN_SCENES = dict(zip(BUILTIN_SCENE_NAMES, (_room100, _ant, _hallway), strict=True))


def builtin_scene(name: str) -> Scene2D:
    """Return a built-in scene by name (``room100``, ``ant``, ``hallway``).

    Raises
    ------
    KeyError
        Naming the built-in scenes when ``name`` is not one of them.
    """
    return BUILTIN_SCENES[_builtin_name(name)]()


def builtin_scene_file(name: str) -> Traversable:
    """The JSON copy of a built-in scene, package data of :mod:`ladar_core.sim`
    (``ladar_core/sim/scenes/<name>.json``).

    The file is what :func:`ladar_core.io.write_scene` writes for :func:`builtin_scene`, and
    :func:`ladar_core.io.read_scene` reads it back equal to it: a start for a scene of one's own
    (``ladar simulate --scene FILE.json``).

    Parameters
    ----------
    name : str
        ``room100``, ``ant`` or ``hallway`` (case and surrounding spaces ignored).

    Returns
    -------
    importlib.resources.abc.Traversable
        The file (a :class:`pathlib.Path` when the package is installed as files, as it is by
        pip); open it with ``.open()`` or read it with ``.read_text()``.

    Raises
    ------
    KeyError
        Naming the built-in scenes when ``name`` is not one of them.
    """
    return importlib.resources.files(__package__) / "scenes" / f"{_builtin_name(name)}.json"


def _builtin_name(name: str) -> str:
    key = name.strip().lower()
    if key not in BUILTIN_SCENES:
        raise KeyError(f"unknown scene {name!r}; built-in scenes: {', '.join(BUILTIN_SCENES)}")
    return key
