"""Attitude effects on a line scanner and their compensation.

A tilted vehicle tilts its scan plane: a beam that would meet a wall square on at the true
distance ``D`` meets it farther away, at ``D / cos(theta)`` (the thesis's eq 3.7,
:func:`tilted_range`), and beams at other angles are stretched by other amounts, so the scan no
longer is the horizontal cut through the walls that the 2D matchers assume. "When an onboard
INS solution is available the effects of this can significantly reduced as a measured scan can
be scaled according to pitch and roll angles" (section 3.3.2): :func:`level_scan` does that,
projecting every beam's end point onto the horizontal plane. Against vertical walls the result
is exactly the scan a level scanner at the same place would take.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..frames import nav_from_body_dcm, wrap_angle
from ..scan import Scan

__all__ = ["level_scan", "tilted_range"]


def tilted_range(true_range, tilt):
    """Range measured along a tilted beam to a vertical wall (thesis eq 3.7).

    A beam square on to a vertical wall at horizontal distance ``true_range``, tilted by
    ``tilt`` out of the horizontal (pitch for a beam along the body x axis, roll for one along
    y), travels ``true_range / cos(tilt)`` to reach it.

    Parameters
    ----------
    true_range : array_like
        Horizontal distance to the wall, metres, >= 0.
    tilt : array_like
        Radians, ``|tilt| < pi / 2``; broadcasts with ``true_range``.

    Returns
    -------
    numpy.ndarray or float
        Metres, never less than ``true_range``.

    Raises
    ------
    ValueError
        On a negative or non-finite range, or a tilt that is not finite or reaches 90 deg.
    """
    distance = np.asarray(true_range, dtype=float)
    angle = np.asarray(tilt, dtype=float)
    if not (np.all(np.isfinite(distance)) and np.all(distance >= 0)):
        raise ValueError("Expected finite true ranges >= 0 in metres")
    if not (np.all(np.isfinite(angle)) and np.all(np.abs(angle) < 0.5 * math.pi)):
        raise ValueError("Expected finite tilts with |tilt| < pi/2 radians")
    measured = distance / np.cos(angle)
    return measured if measured.ndim else float(measured)


def _per_beam(value, n: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"Expected {name} as a scalar or with shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"Expected finite {name}, got non-finite values")
    if np.any(np.abs(arr) >= 0.5 * math.pi):
        raise ValueError(f"Expected |{name}| < pi/2 radians (a scan plane that is not vertical)")
    return arr


def level_scan(scan: Scan, roll, pitch) -> Scan:
    """Project a tilted scan onto the horizontal plane (attitude compensation).

    Each beam leaves the scanner in the body x-y plane; with the vehicle rolled by ``roll`` and
    pitched by ``pitch`` (eq 3.4 without the yaw), the beam at body angle ``a`` points along
    ``u = Ry(pitch) Rx(roll) (cos a, sin a, 0)``. Its end point lies ``r |u_xy|`` from the
    scanner horizontally, in the horizontal direction ``atan2(u_y, u_x)`` from the vehicle's
    heading. The returned scan holds those horizontal distances and directions: what a level
    scanner at the same place would measure, when the beams end on vertical walls.

    Parameters
    ----------
    scan : Scan
        The tilted scan. Its angles are in the sensor frame; the sensor's yaw offset
        (``scan.sensor_pose[2]``) is taken into account.
    roll, pitch : float or array_like, shape (n,)
        Radians, as from an INS: one attitude for the whole scan, or one per beam (the
        attitude changing during the scan). ``|roll|, |pitch| < pi / 2``.

    Returns
    -------
    Scan
        Horizontal ranges (metres) and horizontal beam angles (radians, in the sensor frame
        levelled: relative to the heading plus the sensor's yaw offset, as the input's angles
        are), strictly increasing for a fixed tilt; time, period, range limits and mounting as
        in ``scan``, except that ``min_range`` is scaled by the smallest horizontal fraction so
        that no valid beam becomes invalid. Invalid beams stay invalid (their range becomes
        ``inf``).

    Notes
    -----
    The scanner's own horizontal shift by the tilt of its lever arm, at most
    ``|arm| (1 - cos(tilt))`` (1.5 mm for a 10 cm arm at 10 deg), is not corrected.

    Raises
    ------
    ValueError
        On non-finite angles, a tilt reaching 90 deg, or arrays of the wrong length; or, from
        :class:`Scan`, when per-beam attitudes change so fast that the levelled angles no longer
        increase.
    """
    n = len(scan)
    phi = _per_beam(roll, n, "roll")
    theta = _per_beam(pitch, n, "pitch")
    dcm = nav_from_body_dcm(phi, theta, 0.0)  # (n, 3, 3)
    body = scan.angles + scan.sensor_pose[2]
    c, s = np.cos(body), np.sin(body)
    ux = dcm[:, 0, 0] * c + dcm[:, 0, 1] * s
    uy = dcm[:, 1, 0] * c + dcm[:, 1, 1] * s
    horizontal = np.hypot(ux, uy)
    level = np.arctan2(uy, ux) - scan.sensor_pose[2]
    angles = scan.angles + wrap_angle(level - scan.angles)
    ranges = np.where(scan.valid, scan.ranges * horizontal, math.inf)
    min_range = scan.min_range * float(horizontal.min()) if n else scan.min_range
    return dataclasses.replace(scan, ranges=ranges, angles=angles, min_range=min_range)
