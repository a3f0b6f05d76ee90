"""The quadrotor's physical parameters: :class:`QuadrotorParams`.

Values for a 4.5 kg plus-configuration vehicle carrying a 2 kg LD-OEM-size scanner (the rotor
layout and the state are described in :mod:`ladar_core.vehicle.dynamics`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_real_fields, expected, is_real

__all__ = ["QuadrotorParams"]


@dataclasses.dataclass(frozen=True)
class QuadrotorParams:
    """Physical parameters of the quadrotor (SI units).

    The defaults describe a plus-configuration quadrotor of 0.7 m rotor-to-rotor span with
    15-inch propellers, carrying an LD-OEM-size scanner (about 2 kg): frame, motors, electronics
    and battery 2.5 kg, scanner 2.0 kg.

    Parameters
    ----------
    mass : float
        4.5 kg in total.
    inertia : tuple of 3 float
        Principal moments ``(Ixx, Iyy, Izz)`` in kg m^2 about the body axes. Four 0.15 kg motors
        at 0.35 m give 0.037 about x and y and 0.074 about z; a 3.9 kg body of about
        0.25 x 0.25 x 0.2 m adds 0.03-0.05 and the arms and propellers the rest:
        ``(0.085, 0.085, 0.15)``.
    arm_length : float
        0.35 m from the centre to each rotor axis.
    thrust_coefficient : float
        ``k`` in ``f = k w^2``, N s^2 / rad^2. 3.0e-5 puts hover at 606 rad/s (5 790 rpm), usual
        for 15-inch propellers carrying 11 N each.
    drag_torque_coefficient : float
        ``b`` in ``q = b w^2``, N m s^2 / rad^2; ``b / k`` = 0.017 m is typical for such
        propellers.
    rotor_speed_min, rotor_speed_max : float
        100 rad/s (idle) and 950 rad/s: 27 N per rotor at full speed, a thrust-to-weight ratio of
        2.5.
    motor_time_constant : float
        0.04 s, the first-order lag from commanded to actual rotor speed.
    linear_drag_xy, linear_drag_z : float
        Linear aerodynamic drag along the body x/y axes and along body z, N s / m; 0.35 N s/m
        costs 0.5 N (0.7 deg of tilt) at 1.5 m/s.
    rotational_drag_xy, rotational_drag_z : float
        Drag torque per body rate about x/y and about z, N m s / rad.
    gravity : float
        m/s^2.

    Raises
    ------
    ValueError
        On a non-positive or non-finite value, a speed range that is empty or a vehicle that
        cannot hover.
    """

    mass: float = 4.5
    inertia: tuple[float, float, float] = (0.085, 0.085, 0.15)
    arm_length: float = 0.35
    thrust_coefficient: float = 3.0e-5
    drag_torque_coefficient: float = 5.0e-7
    rotor_speed_min: float = 100.0
    rotor_speed_max: float = 950.0
    motor_time_constant: float = 0.04
    linear_drag_xy: float = 0.35
    linear_drag_z: float = 0.6
    rotational_drag_xy: float = 0.02
    rotational_drag_z: float = 0.03
    gravity: float = 9.81

    def __post_init__(self):
        inertia = self.inertia
        if isinstance(inertia, np.ndarray):
            inertia = inertia.reshape(-1).tolist()
        inertia = tuple(inertia) if isinstance(inertia, list | tuple) else ()
        if len(inertia) != 3 or not all(is_real(v) and v > 0 for v in inertia):
            raise expected(
                "QuadrotorParams.inertia", "three positive numbers (Ixx, Iyy, Izz)", self.inertia
            )
        object.__setattr__(self, "inertia", tuple(float(v) for v in inertia))
        positive = (
            "mass",
            "arm_length",
            "thrust_coefficient",
            "drag_torque_coefficient",
            "rotor_speed_max",
            "motor_time_constant",
            "gravity",
        )
        check_real_fields(self, positive, low=0.0, low_open=True)
        non_negative = (
            "rotor_speed_min",
            "linear_drag_xy",
            "linear_drag_z",
            "rotational_drag_xy",
            "rotational_drag_z",
        )
        check_real_fields(self, non_negative, low=0.0)
        if not self.rotor_speed_min < self.hover_rotor_speed < self.rotor_speed_max:
            raise expected(
                "QuadrotorParams.(rotor_speed_min, rotor_speed_max)",
                f"rad/s around the hover rotor speed {self.hover_rotor_speed:.1f} rad/s",
                (self.rotor_speed_min, self.rotor_speed_max),
            )

    @property
    def hover_thrust(self) -> float:
        """Total thrust that balances gravity, N."""
        return self.mass * self.gravity

    @property
    def hover_rotor_speed(self) -> float:
        """Rotor speed at hover, rad/s."""
        return math.sqrt(self.hover_thrust / (4.0 * self.thrust_coefficient))

    @property
    def max_thrust(self) -> float:
        """Total thrust with every rotor at ``rotor_speed_max``, N."""
        return 4.0 * self.thrust_coefficient * self.rotor_speed_max**2

    @property
    def min_thrust(self) -> float:
        """Total thrust with every rotor at ``rotor_speed_min``, N."""
        return 4.0 * self.thrust_coefficient * self.rotor_speed_min**2
