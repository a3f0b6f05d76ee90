"""TUM trajectories: one pose per line, ``t x y z qx qy qz qw`` (as the ``evo`` tools read them).

Planar poses are written with ``z = 0`` and the heading as a unit quaternion about z.
"""

from __future__ import annotations

import dataclasses
import os
from typing import TYPE_CHECKING

import numpy as np

from ..frames import check_poses
from ..sim.trajectory import Trajectory2D
from .errors import MAX_MAGNITUDE, FileFormatError, numbered_lines, open_text

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "TumTrajectory",
    "quaternions_from_euler",
    "quaternions_from_yaw",
    "read_tum",
    "write_tum",
]

_UNIT_TOLERANCE = 1e-3


@dataclasses.dataclass(frozen=True, eq=False)
class TumTrajectory:
    """Time-stamped 3D poses.

    Attributes
    ----------
    times : numpy.ndarray, shape (N,)
        Seconds, in file order.
    positions : numpy.ndarray, shape (N, 3)
        Metres.
    quaternions : numpy.ndarray, shape (N, 4)
        Unit quaternions ``(qx, qy, qz, qw)``, body to world.
    """

    times: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray

    def __len__(self) -> int:
        return self.times.size

    @property
    def yaw(self) -> np.ndarray:
        """Heading about z, radians, shape (N,)."""
        qx, qy, qz, qw = self.quaternions.T
        return np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))

    def poses_2d(self) -> np.ndarray:
        """Planar poses ``(x, y, yaw)``, shape (N, 3)."""
        return np.column_stack([self.positions[:, :2], self.yaw])

    def to_trajectory_2d(self, name: str = "tum") -> Trajectory2D:
        """The planar trajectory (requires strictly increasing time stamps)."""
        return Trajectory2D(self.times, self.poses_2d(), name=name)


def quaternions_from_yaw(yaw) -> np.ndarray:
    """Unit quaternions ``(qx, qy, qz, qw)`` of rotations by ``yaw`` (N,) about z, shape (N, 4)."""
    half = 0.5 * np.asarray(yaw, dtype=float)
    zeros = np.zeros_like(half)
    return np.column_stack([zeros, zeros, np.sin(half), np.cos(half)])


def quaternions_from_euler(attitudes) -> np.ndarray:
    """Unit quaternions ``(qx, qy, qz, qw)`` of ``Rz(yaw) Ry(pitch) Rx(roll)`` (the DCM of
    :func:`ladar_core.frames.nav_from_body_dcm`).

    Parameters
    ----------
    attitudes : array_like, shape (N, 3)
        ``(roll, pitch, yaw)`` in radians.

    Returns
    -------
    numpy.ndarray, shape (N, 4)
    """
    roll, pitch, yaw = (0.5 * np.asarray(attitudes, dtype=float).reshape(-1, 3)).T
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    return np.column_stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ]
    )


def write_tum(
    path: str | os.PathLike[str],
    times: ArrayLike,
    poses: ArrayLike,
    *,
    precision: int = 6,
    sort: bool = False,
) -> None:
    """Write a TUM trajectory, one row per pose in the order given or sorted by time.

    Parameters
    ----------
    path : str or os.PathLike
    times : array_like, shape (N,)
        Seconds.
    poses : array_like, shape (N, 3) or (N, 7)
        Planar poses ``(x, y, yaw)`` or full ``(x, y, z, qx, qy, qz, qw)``.
    precision : int
        Decimals of every field.
    sort : bool
        Write the rows sorted by time, as the ``evo`` tools and
        :func:`ladar_core.evaluation.metrics.run_errors` want them (a stable sort: rows with the
        same stamp
        keep their order). By default (``False``) the rows are written as given.
    """
    times = np.asarray(times, dtype=float).reshape(-1)
    poses = np.asarray(poses, dtype=float)
    if poses.ndim != 2 or poses.shape[0] != times.size or poses.shape[1] not in (3, 7):
        raise ValueError(
            f"Expected poses with shape ({times.size}, 3) or ({times.size}, 7), got {poses.shape}"
        )
    if poses.shape[1] == 3:
        poses = check_poses(poses)
        full = np.column_stack(
            [poses[:, :2], np.zeros(times.size), quaternions_from_yaw(poses[:, 2])]
        )
    else:
        full = poses
    if not (np.all(np.isfinite(full)) and np.all(np.isfinite(times))):
        raise ValueError("Expected finite times and poses")
    rows = np.column_stack([times, full])
    if sort:
        rows = rows[np.argsort(times, kind="stable")]
    with open_text(path, "w") as out:
        np.savetxt(out, rows, fmt=f"%.{precision}f")


def read_tum(path: str | os.PathLike[str]) -> TumTrajectory:
    """Read a TUM trajectory (``#`` comments and blank lines allowed).

    Raises
    ------
    FileFormatError
        Naming the file and line: not 8 numeric fields, non-finite values, a quaternion that is
        not of unit length, or no poses at all. Time stamps are kept in file order, unchecked
        (a trajectory written per scan of a real log follows that log's stamps).
    """
    path = os.fspath(path)
    rows: list[list[float]] = []
    with open_text(path) as handle:
        for number, text in numbered_lines(path, handle):
            tokens = text.split()
            if not tokens or tokens[0].startswith("#"):
                continue
            if len(tokens) != 8:
                raise FileFormatError(path, number, f"expected 8 fields, got {len(tokens)}")
            try:
                values = [float(t) for t in tokens]
            except ValueError:
                raise FileFormatError(path, number, "non-numeric field") from None
            if not np.all(np.isfinite(values)):
                raise FileFormatError(path, number, "non-finite field")
            if max(abs(v) for v in values[1:]) > MAX_MAGNITUDE:
                raise FileFormatError(
                    path,
                    number,
                    f"a position beyond {MAX_MAGNITUDE:.0e} m or a quaternion not of unit length",
                )
            norm = float(np.linalg.norm(values[4:]))
            if abs(norm - 1.0) > _UNIT_TOLERANCE:
                raise FileFormatError(path, number, f"quaternion of length {norm:.6f}, not 1")
            rows.append(values)
    if not rows:
        raise FileFormatError(path, None, "no poses")
    arr = np.array(rows)
    quats = arr[:, 4:] / np.linalg.norm(arr[:, 4:], axis=1, keepdims=True)
    return TumTrajectory(times=arr[:, 0], positions=arr[:, 1:4], quaternions=quats)
