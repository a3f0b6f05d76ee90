"""Which stretches of a simulated run any scan matcher could measure: the scene's own constraint.

A scan fixes the translation along a direction only if some of the walls it sees face that
direction: in a featureless corridor whose end is out of range, no matcher can tell how far the
scanner moved along it, and a matcher that says so (degenerate) is right, one that does not is
wrong. This module answers from the truth, not from any matcher: noise-free scans at the true
poses, the exact wall directions between neighbouring returns, and the weak-direction test of
:func:`ladar_core.matchers.constraints.line_constraints` on them (each pair of returns one unit
of weight). Benchmarks use it to score matchers on what can be measured and to check that they
flag what cannot.
"""

from __future__ import annotations

import math

import numpy as np

from ..frames import check_poses
from ..matchers.constraints import line_constraints
from ..sim.scene import Scene2D
from ..sim.sensors import SensorModel
from ..sim.simulate import simulate_scan

__all__ = ["observable_scans"]

# Two neighbouring returns are on one wall when they are closer than this many beam spacings at
# their range (or than the floor, metres).
_GAP_SPACINGS = 3.0
_MIN_GAP = 0.3


def observable_scans(scene: Scene2D, sensor: SensorModel, poses: np.ndarray) -> np.ndarray:
    """Whether a noise-free scan at each pose constrains both translation axes.

    Parameters
    ----------
    scene : Scene2D
    sensor : SensorModel
    poses : numpy.ndarray, shape (K, 3)
        Poses ``(x, y, psi)`` of a scanner mounted at the vehicle's origin, metres and
        radians.

    Returns
    -------
    numpy.ndarray of bool, shape (K,)
        True where the walls in view fix the translation in every direction.

    Raises
    ------
    ValueError
        When the poses are not ``(..., 3)`` or not finite.
    """
    poses = check_poses(poses, "poses").reshape(-1, 3)
    exact = sensor.replace(range_resolution=0.0)  # quantized ranges tilt the short pairs
    out = np.zeros(poses.shape[0], dtype=bool)
    for k, pose in enumerate(poses):
        scan = simulate_scan(scene, exact, pose, noise_sigma=0.0)
        points = scan.points()
        if points.shape[0] < 3:
            continue
        step = np.diff(points, axis=0)
        length = np.hypot(step[:, 0], step[:, 1])
        ranges = np.hypot(points[:, 0], points[:, 1])
        near = np.minimum(ranges[1:], ranges[:-1])
        same_wall = (length > 0) & (
            length < np.maximum(_MIN_GAP, _GAP_SPACINGS * near * sensor.angular_resolution)
        )
        if not same_wall.any():
            continue
        normal = (
            np.column_stack([-step[same_wall, 1], step[same_wall, 0]]) / length[same_wall, None]
        )
        summary = line_constraints(normal, np.ones(normal.shape[0]))
        out[k] = not summary.weak.any() and math.isfinite(summary.eigenvalues[0])
    return out
