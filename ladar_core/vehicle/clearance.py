"""Clearance of a flight in a scene: :func:`wall_clearance`, :func:`check_clearance` (inside the
scene, never through a wall, away from the walls, the floor and the ceiling) and
:func:`flight_summary` (the key numbers of a flight, for tables).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..sim.scene import Scene2D
from ..sim.trajectory import Trajectory3D

if TYPE_CHECKING:
    from .dynamics import Flight

__all__ = ["check_clearance", "flight_summary", "wall_clearance"]


def wall_clearance(trajectory: Trajectory3D, scene: Scene2D) -> np.ndarray:
    """Horizontal distance from each position to the nearest wall or circle, metres, shape (N,)."""
    return scene.distance_to_walls(trajectory.positions[:, :2])


def _segment_distances(point: np.ndarray, segments: np.ndarray) -> np.ndarray:
    a, ab = segments[:, 0], segments[:, 1] - segments[:, 0]
    u = np.clip(np.sum((point - a) * ab, axis=1) / np.sum(ab * ab, axis=1), 0.0, 1.0)
    return np.linalg.norm(point - a - u[:, None] * ab, axis=1)


def _crossings(path: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Boolean (N-1, S): path step i properly crosses wall segment j."""
    p, r = path[:-1, None, :], (path[1:] - path[:-1])[:, None, :]
    a, s = segments[None, :, 0], (segments[:, 1] - segments[:, 0])[None]

    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    denom = cross(r, s)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(a - p, s) / denom
        u = cross(a - p, r) / denom
    return (np.abs(denom) > 1e-12) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)


def check_clearance(
    trajectory: Trajectory3D,
    scene: Scene2D,
    *,
    min_clearance: float = 0.5,
    floor: float = 0.0,
    ceiling: float = 3.0,
) -> float:
    """Check that a flight stays inside a scene, away from its walls, floor and ceiling.

    Parameters
    ----------
    trajectory : Trajectory3D
    scene : Scene2D
    min_clearance : float
        Metres the vehicle must keep from every wall (horizontally) and from the floor and the
        ceiling (vertically).
    floor, ceiling : float
        Heights of the floor and the ceiling, metres (the thesis's 3 m room).

    Returns
    -------
    float
        The smallest horizontal distance to a wall, metres.

    Raises
    ------
    ValueError
        Naming the time and place where the trajectory leaves the scene's bounding box, crosses
        a wall, enters a circle, comes closer than ``min_clearance`` to a wall, or flies too low
        or too high.
    """
    if not (math.isfinite(min_clearance) and min_clearance >= 0):
        raise ValueError(f"Expected a non-negative min_clearance in metres, got {min_clearance!r}")
    if not (
        math.isfinite(floor) and math.isfinite(ceiling) and ceiling - floor > 2 * min_clearance
    ):
        raise ValueError(
            f"Expected a ceiling more than 2 * min_clearance above the floor, got floor {floor} "
            f"and ceiling {ceiling} m"
        )
    pos, t = trajectory.positions, trajectory.times
    label = f"trajectory {trajectory.name!r}"
    xmin, ymin, xmax, ymax = scene.bounds()
    outside = (pos[:, 0] < xmin) | (pos[:, 0] > xmax) | (pos[:, 1] < ymin) | (pos[:, 1] > ymax)
    if np.any(outside):
        i = int(np.argmax(outside))
        raise ValueError(
            f"{label} leaves scene {scene.name!r} at t = {t[i]:.2f} s: ({pos[i, 0]:.2f}, "
            f"{pos[i, 1]:.2f}) m lies outside its bounds x [{xmin:g}, {xmax:g}], "
            f"y [{ymin:g}, {ymax:g}] m"
        )
    if len(scene.segments) and len(pos) > 1:
        crossing = _crossings(pos[:, :2], scene.segments)
        if np.any(crossing):
            i, j = np.argwhere(crossing)[0]
            wall = scene.segment_names[j] or f"segment {j}"
            raise ValueError(
                f"{label} crosses wall {wall!r} of scene {scene.name!r} between "
                f"t = {t[i]:.2f} and {t[i + 1]:.2f} s"
            )
    if len(scene.circles):
        centre_dist = np.linalg.norm(pos[:, None, :2] - scene.circles[None, :, :2], axis=-1)
        inside = np.any(centre_dist < scene.circles[None, :, 2], axis=1)
        if np.any(inside):
            i = int(np.argmax(inside))
            raise ValueError(f"{label} enters a circle of scene {scene.name!r} at t = {t[i]:.2f} s")
    clearance = wall_clearance(trajectory, scene)
    i = int(np.argmin(clearance))
    if clearance[i] < min_clearance:
        where = f"at t = {t[i]:.2f} s, ({pos[i, 0]:.2f}, {pos[i, 1]:.2f}) m"
        wall = ""
        if len(scene.segments):
            j = int(np.argmin(_segment_distances(pos[i, :2], scene.segments)))
            wall = f" of wall {scene.segment_names[j] or f'segment {j}'!r}"
        raise ValueError(
            f"{label} comes within {clearance[i]:.3f} m{wall} of scene {scene.name!r} {where}; "
            f"expected at least {min_clearance} m"
        )
    low, high = floor + min_clearance, ceiling - min_clearance
    bad = (pos[:, 2] < low) | (pos[:, 2] > high)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise ValueError(
            f"{label} flies at {pos[i, 2]:.3f} m at t = {t[i]:.2f} s; expected an altitude in "
            f"[{low:g}, {high:g}] m (floor {floor:g} m, ceiling {ceiling:g} m, clearance "
            f"{min_clearance:g} m)"
        )
    return float(clearance[i])


def flight_summary(flight: Flight, scene: Scene2D | None = None) -> dict:
    """Key numbers of a flight, for tables (degrees and metres).

    Returns
    -------
    dict
        ``duration_s``, ``path_length_m`` (horizontal), ``max_roll_deg``, ``max_pitch_deg``,
        ``max_tilt_deg``, ``p95_tilt_deg``, ``max_yaw_change_deg`` (yaw range), ``min_altitude_m``,
        ``max_altitude_m``, ``max_speed_mps`` and, with a scene, ``min_clearance_m``.
    """
    att = np.degrees(flight.trajectory.attitudes)
    tilt = np.degrees(flight.tilt)
    z = flight.trajectory.positions[:, 2]
    out = {
        "duration_s": flight.duration,
        "path_length_m": flight.path_length,
        "max_roll_deg": float(np.max(np.abs(att[:, 0]))),
        "max_pitch_deg": float(np.max(np.abs(att[:, 1]))),
        "max_tilt_deg": float(np.max(tilt)),
        "p95_tilt_deg": float(np.percentile(tilt, 95)),
        "max_yaw_change_deg": float(np.degrees(np.ptp(flight.yaw))),
        "min_altitude_m": float(z.min()),
        "max_altitude_m": float(z.max()),
        "max_speed_mps": float(np.max(np.linalg.norm(flight.velocities, axis=1))),
    }
    if scene is not None:
        out["min_clearance_m"] = float(wall_clearance(flight.trajectory, scene).min())
    return out
