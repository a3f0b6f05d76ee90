"""Scene files: the versioned JSON document of :meth:`ladar_core.scene.Scene2D.to_dict`."""

from __future__ import annotations

import json
import os

from ..scene import Scene2D
from .errors import FileFormatError, open_text

__all__ = ["read_scene", "write_scene"]


def read_scene(path) -> Scene2D:
    """Read a scene JSON file.

    Raises
    ------
    FileFormatError
        When the file is not JSON (naming the line), not a ``ladar-scene`` document of a known
        version, or describes an invalid scene.
    """
    path = os.fspath(path)
    with open_text(path) as handle:
        text = handle.read()
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise FileFormatError(path, exc.lineno, f"not valid JSON: {exc.msg}") from None
    try:
        return Scene2D.from_dict(doc)
    except ValueError as exc:
        raise FileFormatError(path, None, str(exc)) from None


def write_scene(path, scene: Scene2D) -> None:
    """Write ``scene`` as JSON."""
    with open_text(path, "w") as out:
        json.dump(scene.to_dict(), out, indent=2)
        out.write("\n")
