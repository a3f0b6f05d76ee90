"""Scene files: the versioned JSON documents of :meth:`ladar_core.sim.scene.Scene2D.to_dict`
(schema ``ladar-scene``) and :meth:`ladar_core.sim.scene3d.Scene3D.to_dict` (``ladar-scene-3d``)."""

from __future__ import annotations

import json
import os

from ..sim.scene import SCENE_SCHEMA, Scene2D
from ..sim.scene3d import SCENE3D_SCHEMA, Scene3D
from .errors import FileFormatError, open_text, read_json_object

__all__ = ["read_scene", "write_scene"]

_SCENE_CLASSES = {SCENE_SCHEMA: Scene2D, SCENE3D_SCHEMA: Scene3D}


def read_scene(path) -> Scene2D | Scene3D:
    """Read a scene JSON file: a :class:`Scene2D` or a :class:`Scene3D`, as its ``schema``
    field says.

    Raises
    ------
    FileFormatError
        When the file is not JSON (naming the line), not a ``ladar-scene`` or
        ``ladar-scene-3d`` document of a known version, or describes an invalid scene.
    """
    path = os.fspath(path)
    doc, _ = read_json_object(path)
    schema = doc.get("schema")
    if schema is not None and not isinstance(schema, str):
        raise FileFormatError(path, None, f"expected a 'schema' string, got {schema!r:.40}")
    scene_class = _SCENE_CLASSES.get(schema, Scene2D)
    try:
        return scene_class.from_dict(doc)
    except (ValueError, TypeError, KeyError) as exc:
        if scene_class is Scene2D and schema is not None and schema != SCENE_SCHEMA:
            known = " or ".join(repr(s) for s in _SCENE_CLASSES)
            raise FileFormatError(
                path, None, f"unknown scene schema {schema!r}; expected {known}"
            ) from None
        raise FileFormatError(path, None, str(exc)) from None


def write_scene(path, scene: Scene2D | Scene3D) -> None:
    """Write a 2D or 3D scene as JSON."""
    if not isinstance(scene, Scene2D | Scene3D):
        raise TypeError(f"Expected a Scene2D or a Scene3D, got {type(scene).__name__}")
    with open_text(path, "w") as out:
        json.dump(scene.to_dict(), out, indent=2)
        out.write("\n")
