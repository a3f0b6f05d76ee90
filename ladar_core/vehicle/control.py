"""The flight controllers: the gains of the inner attitude loop, :class:`AttitudeController`
(its law is evaluated inside :func:`~ladar_core.vehicle.dynamics.state_derivative`), and of the
outer position loop, :class:`PositionController`, that
:func:`~ladar_core.vehicle.design.design_commands` flies to make command files.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_real_fields, expected, is_real

__all__ = ["AttitudeController", "PositionController"]


@dataclasses.dataclass(frozen=True)
class AttitudeController:
    """Gains of the attitude controller that tracks the commanded roll, pitch and yaw.

    The law, evaluated continuously inside the dynamics: the desired angular acceleration about
    each body axis is ``omega_n^2 e - 2 zeta omega_n w`` (``e`` the attitude error, yaw error
    wrapped to [-pi, pi), ``w`` the body rate), and the torque is ``I alpha + w x I w``; the
    thrust reference is passed through as the collective thrust. Unsaturated, each axis is a
    second-order system of natural frequency ``omega_n`` and damping ``zeta`` behind the
    motors' lag.

    Parameters
    ----------
    roll_pitch_frequency : float
        ``omega_n`` for roll and pitch, rad/s. 8 rad/s with damping 0.8 settles a step to 2 % in
        about 0.7 s.
    roll_pitch_damping : float
        ``zeta`` for roll and pitch.
    yaw_frequency : float
        ``omega_n`` for yaw, rad/s (yaw torque comes from rotor drag and is weaker).
    yaw_damping : float
        ``zeta`` for yaw.
    max_tilt : float
        Largest accepted roll or pitch command, radians (25 deg); larger commands are an error.

    Raises
    ------
    ValueError
        On a non-positive or non-finite gain or a ``max_tilt`` outside (0, 60 deg].
    """

    roll_pitch_frequency: float = 8.0
    roll_pitch_damping: float = 0.8
    yaw_frequency: float = 4.0
    yaw_damping: float = 0.9
    max_tilt: float = math.radians(25.0)

    def __post_init__(self):
        gains = ("roll_pitch_frequency", "roll_pitch_damping", "yaw_frequency", "yaw_damping")
        check_real_fields(self, gains, low=0.0, low_open=True)
        if not (is_real(self.max_tilt) and 0 < self.max_tilt <= math.radians(60.0)):
            raise expected(
                "AttitudeController.max_tilt", "an angle in (0, 60 deg] in radians", self.max_tilt
            )

    @property
    def kp(self) -> np.ndarray:
        """Proportional gains ``(roll, pitch, yaw)``, 1/s^2."""
        return np.array([self.roll_pitch_frequency**2] * 2 + [self.yaw_frequency**2])

    @property
    def kd(self) -> np.ndarray:
        """Rate gains ``(p, q, r)``, 1/s."""
        rp = 2.0 * self.roll_pitch_damping * self.roll_pitch_frequency
        return np.array([rp, rp, 2.0 * self.yaw_damping * self.yaw_frequency])

    @property
    def yaw_lead(self) -> float:
        """``kd / kp`` for yaw, seconds: the lag of the yaw response to a yaw ramp."""
        return 2.0 * self.yaw_damping / self.yaw_frequency


@dataclasses.dataclass(frozen=True)
class PositionController:
    """Gains of the outer position loop that :func:`design_commands` uses to make commands.

    The desired acceleration is the reference's plus ``omega_n^2`` times the position error plus
    ``2 zeta omega_n`` times the velocity error, plus the drag the vehicle will feel; it is turned
    into a tilt (limited to ``max_tilt``) and a total thrust.

    Parameters
    ----------
    horizontal_frequency, horizontal_damping : float
        ``omega_n`` (rad/s) and ``zeta`` in x and y.
    vertical_frequency, vertical_damping : float
        ``omega_n`` (rad/s) and ``zeta`` in z.
    max_tilt : float
        Largest tilt it commands, radians (10 deg, the thesis's "aggressive" limit).
    max_vertical_acceleration : float
        Largest commanded vertical acceleration, m/s^2.
    """

    horizontal_frequency: float = 1.5
    horizontal_damping: float = 1.0
    vertical_frequency: float = 2.0
    vertical_damping: float = 1.0
    max_tilt: float = math.radians(10.0)
    max_vertical_acceleration: float = 2.0

    def __post_init__(self):
        positive = (
            "horizontal_frequency",
            "horizontal_damping",
            "vertical_frequency",
            "vertical_damping",
            "max_tilt",
            "max_vertical_acceleration",
        )
        check_real_fields(self, positive, low=0.0, low_open=True)
