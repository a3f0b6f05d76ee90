"""Random poses on a scene's free floor: where the book and the tests place a scanner at random.

A pose is free when it is on the scene's floor (:attr:`Scene2D.floor`, the walkable polygons) and
at least ``margin`` from every wall and circle.
"""

from __future__ import annotations

import math

import numpy as np

from ladar_core.sim.scene import Scene2D

__all__ = ["free_poses", "free_positions"]

MAX_BATCHES = 1000
"""Batches of ``4 * count`` candidates drawn before giving up on a floor too small to hold them."""


def free_positions(
    scene: Scene2D, count: int, rng: np.random.Generator, *, margin: float = 0.6
) -> np.ndarray:
    """Positions drawn uniformly on the free floor.

    Parameters
    ----------
    scene : Scene2D
        Its :attr:`~Scene2D.floor` (the walls' bounding box when it has none) and walls.
    count : int
        Number of positions, >= 0.
    rng : numpy.random.Generator
        The only source of randomness.
    margin : float
        Least distance to any wall or circle, metres, >= 0.

    Returns
    -------
    numpy.ndarray, shape (count, 2)
        x, y in metres.

    Raises
    ------
    ValueError
        On a negative count or margin, or when no free position turns up in
        :data:`MAX_BATCHES` batches (the floor is narrower than twice the margin).
    """
    return free_poses(scene, count, rng, margin=margin, heading=False)


def free_poses(
    scene: Scene2D,
    count: int,
    rng: np.random.Generator,
    *,
    margin: float = 0.6,
    heading: bool = True,
) -> np.ndarray:
    """Poses drawn uniformly on the free floor, headings uniform in [-π, π).

    Candidates come in batches of ``4 * count`` positions uniform in the floor's bounding box;
    those on the floor and ``margin`` clear of the walls are kept, each then given a heading,
    until ``count`` are kept.

    Parameters
    ----------
    scene : Scene2D
        Its :attr:`~Scene2D.floor` (the walls' bounding box when it has none) and walls.
    count : int
        Number of poses, >= 0.
    rng : numpy.random.Generator
        The only source of randomness.
    margin : float
        Least distance to any wall or circle, metres, >= 0.
    heading : bool
        Whether to draw headings (columns ``x, y, heading``) or not (``x, y``).

    Returns
    -------
    numpy.ndarray, shape (count, 3) or (count, 2)
        x, y in metres and heading in radians.

    Raises
    ------
    ValueError
        On a negative count or margin, or when no free pose turns up in :data:`MAX_BATCHES`
        batches (the floor is narrower than twice the margin).
    """
    count = int(count)
    if count < 0:
        raise ValueError(f"count must be >= 0, got {count}")
    if not (math.isfinite(margin) and margin >= 0):
        raise ValueError(f"margin must be a finite distance >= 0 m, got {margin}")
    xmin, ymin, xmax, ymax = scene.floor_bounds()
    out = np.empty((0, 3 if heading else 2))
    for _ in range(MAX_BATCHES):
        if len(out) >= count:
            return out[:count]
        xy = rng.uniform([xmin, ymin], [xmax, ymax], size=(4 * count, 2))
        free = scene.on_floor(xy) & (scene.distance_to_walls(xy) >= margin)
        kept = xy[free]
        if heading:
            kept = np.column_stack([kept, rng.uniform(-math.pi, math.pi, size=len(kept))])
        out = np.vstack([out, kept])
    raise ValueError(
        f"scene {scene.name!r}: no free pose {margin} m from the walls in {MAX_BATCHES} batches "
        f"of {4 * count} candidates; lower the margin or give the scene a larger floor"
    )
