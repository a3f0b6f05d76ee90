"""Quadrotor flight: a non-linear rigid-body model, its attitude controller and profiles 1-4.

The thesis (section 3.2, "Quadrotor Simulator") places the scanner on a flying vehicle with a
"non linear quadrotor simulator developed at the ANT Center" driven by "four command inputs for
the duration of the flight ... roll, pitch, and yaw angles, along with a thrust reference for
vertical movement"; a quadrotor with a heavy payload "will use angles less than 5 degrees with
possible aggressive maneuvers accomplished using angles up to approximately 10 degrees". That
simulator is not published, so this module stands in for it:

* :class:`QuadrotorParams` — mass, inertia, a plus-configuration rotor layout, rotor thrust and
  drag-torque coefficients, first-order motors with speed limits, linear and rotational drag;
  values for a 4.5 kg vehicle carrying a 2 kg LD-OEM-size scanner.
* :class:`AttitudeController` — tracks the commanded roll, pitch and yaw (a PD law with
  feedback linearisation) and passes the thrust reference through; a mixer turns collective
  thrust and body torques into rotor speeds, clipped to the rotor limits.
* :func:`state_derivative` — the closed-loop rigid-body dynamics, vectorised over a batch of
  states; :func:`simulate_flight` integrates them with fixed-step RK4 (500 Hz by default),
  replaying a :class:`CommandSeries` open loop, and records the states at ``output_rate``
  (100 Hz by default) as a :class:`Flight` holding a
  :class:`~ladar_core.sim.trajectory.Trajectory3D`.
* :func:`reference_from_waypoints` and :func:`design_commands` — how the command files were
  made: an outer position loop flies a smooth reference path and records the commands it issued.
* :func:`builtin_profile` — the thesis's Profiles 1-4 replayed from the command files in
  ``data/profiles/`` (regenerate them with ``python -m ladar_core.vehicle.quadrotor --write-profiles
  data/profiles``; see the README there).

The replay of the four profiles costs a process about 5 s of RK4 steps. It is kept in memory for
the process, and on disk when the environment variable ``LADAR_CACHE_DIR`` names a directory
(:data:`CACHE_ENV`; the Makefile sets it to ``build/cache`` for the chapters and the tests): the
recorded states go to ``$LADAR_CACHE_DIR/quadrotor/builtin-profiles-<key>.npz``, where the key
is a SHA-256 of the four command files, the default :class:`QuadrotorParams` and
:class:`AttitudeController`, the sources of this module, :mod:`ladar_core.frames` and
:mod:`ladar_core.sim.trajectory`, and the numpy version, so that a change to any of them replays the
profiles again. A cache file that cannot be read, or holds anything but the states of that
replay, is replayed and overwritten; the flights built from a cache file equal the replayed ones
exactly. Without the variable nothing is written anywhere.

Conventions are those of :mod:`ladar_core.frames`: navigation frame East-North-Up, body x
forward, y left, z up, ``C_nav_body = Rz(yaw) Ry(pitch) Rx(roll)``. Thrust acts along body +z, so
a positive pitch tilts it forward (acceleration along body +x) and a positive roll tilts it to
the right (acceleration along body -y).

The state vector (:data:`STATE_FIELDS`, 16 entries): position ``x, y, z`` (m, nav), velocity
``vx, vy, vz`` (m/s, nav), attitude ``roll, pitch, yaw`` (rad; yaw is not wrapped), body rates
``p, q, r`` (rad/s, body), rotor speeds ``w1 .. w4`` (rad/s).

Rotor layout (plus configuration, the thesis's body x "points from the center of the body out
one rotor"): rotor 1 at +x (front), 2 at +y (left), 3 at -x (back), 4 at -y (right); rotors 1 and 3
spin clockwise seen from above, so that their drag torque on the body is about +z, rotors 2 and 4
counter-clockwise::

    T     = k (w1^2 + w2^2 + w3^2 + w4^2)
    tau_x = k L (w2^2 - w4^2)
    tau_y = k L (w3^2 - w1^2)
    tau_z = b (w1^2 - w2^2 + w3^2 - w4^2)

Not modelled: the rotors' gyroscopic torques, blade flapping, ground and ceiling effects, wind,
sensor noise in the controller (it sees the true state).
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import hashlib
import itertools
import math
import os
import tempfile
import warnings
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy.ndimage import gaussian_filter1d

from ..frames import check_attitudes, nav_from_body_dcm
from ..io.errors import FileFormatError, numbered_lines, open_text
from ..sim.scene import Scene2D, builtin_scene
from ..sim.trajectory import TimeSpan, Trajectory3D

__all__ = [
    "COMMAND_COLUMNS",
    "PROFILE_NAMES",
    "PROFILE_WAYPOINTS",
    "STATE_FIELDS",
    "AttitudeController",
    "CommandSeries",
    "Flight",
    "FlightReference",
    "PositionController",
    "QuadrotorParams",
    "allocation_matrix",
    "builtin_profile",
    "check_clearance",
    "design_commands",
    "design_profiles",
    "flight_summary",
    "hover_state",
    "main",
    "read_commands",
    "reference_from_waypoints",
    "simulate_flight",
    "simulate_flights",
    "state_derivative",
    "wall_clearance",
    "write_commands",
    "write_profiles",
]

STATE_FIELDS = (
    "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw",
    "p", "q", "r", "w1", "w2", "w3", "w4",
)  # fmt: skip
"""Names of the 16 state entries, in order (see the module docstring for units)."""

COMMAND_COLUMNS = ("t", "roll_cmd", "pitch_cmd", "yaw_cmd", "thrust_cmd")
"""Columns of a command file: seconds, degrees (three angles), newtons (total thrust)."""

PROFILE_NAMES = ("profile1", "profile2", "profile3", "profile4")

PROFILES_DIR = Path(__file__).resolve().parent.parent.parent / "data" / "profiles"
CACHE_ENV = "LADAR_CACHE_DIR"  # the environment variable naming the on-disk cache directory

_TIME_TOLERANCE = 1e-9
_FILE_DECIMALS = 4


# --- configuration -------------------------------------------------------------------------------


def _check_positive(owner: str, **values) -> None:
    for key, value in values.items():
        for v in np.atleast_1d(np.asarray(value, dtype=float)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"Expected {owner}.{key} to be positive and finite, got {value!r}")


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
        inertia = tuple(float(v) for v in np.asarray(self.inertia, dtype=float).reshape(-1))
        if len(inertia) != 3:
            raise ValueError(f"Expected inertia as (Ixx, Iyy, Izz), got {self.inertia!r}")
        object.__setattr__(self, "inertia", inertia)
        _check_positive(
            "QuadrotorParams",
            mass=self.mass,
            inertia=inertia,
            arm_length=self.arm_length,
            thrust_coefficient=self.thrust_coefficient,
            drag_torque_coefficient=self.drag_torque_coefficient,
            rotor_speed_max=self.rotor_speed_max,
            motor_time_constant=self.motor_time_constant,
            gravity=self.gravity,
        )
        for key in (
            "rotor_speed_min",
            "linear_drag_xy",
            "linear_drag_z",
            "rotational_drag_xy",
            "rotational_drag_z",
        ):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"Expected QuadrotorParams.{key} >= 0, got {value!r}")
        if not self.rotor_speed_min < self.hover_rotor_speed < self.rotor_speed_max:
            raise ValueError(
                f"Expected the hover rotor speed {self.hover_rotor_speed:.1f} rad/s between "
                f"rotor_speed_min {self.rotor_speed_min} and rotor_speed_max "
                f"{self.rotor_speed_max} rad/s"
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
        _check_positive(
            "AttitudeController",
            roll_pitch_frequency=self.roll_pitch_frequency,
            roll_pitch_damping=self.roll_pitch_damping,
            yaw_frequency=self.yaw_frequency,
            yaw_damping=self.yaw_damping,
        )
        if not (math.isfinite(self.max_tilt) and 0 < self.max_tilt <= math.radians(60.0)):
            raise ValueError(
                f"Expected AttitudeController.max_tilt in (0, 60 deg], got {self.max_tilt!r} rad"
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
        _check_positive(
            "PositionController",
            horizontal_frequency=self.horizontal_frequency,
            horizontal_damping=self.horizontal_damping,
            vertical_frequency=self.vertical_frequency,
            vertical_damping=self.vertical_damping,
            max_tilt=self.max_tilt,
            max_vertical_acceleration=self.max_vertical_acceleration,
        )


# --- dynamics ------------------------------------------------------------------------------------


class _Model(NamedTuple):
    """Constants of a params/controller pair, prepared once per simulation."""

    m: float
    g: float
    dxy: float
    dz: float
    wmin2: float
    wmax2: float
    inv_tau: float
    inertia: np.ndarray  # (Ixx, Iyy, Izz)
    gyro: np.ndarray  # (Izz - Iyy, Ixx - Izz, Iyy - Ixx): w x I w = gyro * (q r, r p, p q)
    kp: np.ndarray  # (3,) 1/s^2
    kd: np.ndarray  # (3,) 1/s
    rot_drag: np.ndarray  # (3,) N m s / rad
    alloc_t: np.ndarray  # (4, 4): (T, tau_x, tau_y, tau_z) = w^2 @ alloc_t
    mix_t: np.ndarray  # (4, 4): w^2 = (T, tau_x, tau_y, tau_z) @ mix_t


_CYCLE_1 = np.array([1, 2, 0])
_CYCLE_2 = np.array([2, 0, 1])


def allocation_matrix(params: QuadrotorParams) -> np.ndarray:
    """The mixer's model: ``(T, tau_x, tau_y, tau_z) = A @ (w1^2, w2^2, w3^2, w4^2)``.

    Returns
    -------
    numpy.ndarray, shape (4, 4)
        Rows in N and N m per (rad/s)^2 (see the rotor layout in the module docstring).
    """
    k, b = params.thrust_coefficient, params.drag_torque_coefficient
    kl = k * params.arm_length
    return np.array([[k, k, k, k], [0.0, kl, 0.0, -kl], [-kl, 0.0, kl, 0.0], [b, -b, b, -b]])


def _model(params: QuadrotorParams, controller: AttitudeController) -> _Model:
    ixx, iyy, izz = params.inertia
    alloc = allocation_matrix(params)
    return _Model(
        m=params.mass,
        g=params.gravity,
        dxy=params.linear_drag_xy,
        dz=params.linear_drag_z,
        wmin2=params.rotor_speed_min**2,
        wmax2=params.rotor_speed_max**2,
        inv_tau=1.0 / params.motor_time_constant,
        inertia=np.array([ixx, iyy, izz]),
        gyro=np.array([izz - iyy, ixx - izz, iyy - ixx]),
        kp=controller.kp,
        kd=controller.kd,
        rot_drag=np.array([params.rotational_drag_xy] * 2 + [params.rotational_drag_z]),
        alloc_t=alloc.T.copy(),
        mix_t=np.linalg.inv(alloc).T.copy(),
    )


def _derivative(s: np.ndarray, u: np.ndarray, c: _Model) -> np.ndarray:
    """Closed-loop state derivative; ``s`` (..., 16) and ``u`` (..., 4) of the same shape."""
    v, att, w, rotor = s[..., 3:6], s[..., 6:9], s[..., 9:12], s[..., 12:16]
    sin, cos = np.sin(att), np.cos(att)
    sf, st, sp = sin[..., 0], sin[..., 1], sin[..., 2]
    cf, ct, cp = cos[..., 0], cos[..., 1], cos[..., 2]

    # Attitude controller: desired angular accelerations kp e - kd w (errors wrapped to
    # [-pi, pi), which matters for yaw only), torques I alpha + w x I w, thrust passed through.
    err = np.mod(u[..., :3] - att + math.pi, 2.0 * math.pi) - math.pi
    gyro = c.gyro * w[..., _CYCLE_1] * w[..., _CYCLE_2]
    torque_cmd = c.inertia * (c.kp * err - c.kd * w) + gyro

    # Mixer: squared rotor speeds for (T, tau), clipped to the rotor limits; first-order motors.
    w2_cmd = u[..., 3:4] * c.mix_t[0] + torque_cmd @ c.mix_t[1:]
    rotor_cmd = np.sqrt(np.clip(w2_cmd, c.wmin2, c.wmax2))

    # Thrust and torques of the rotors as they actually spin.
    wrench = (rotor * rotor) @ c.alloc_t

    # Translation: thrust along body z (third column of C_nav_body), gravity, body-frame drag
    # with equal x and y coefficients: F = -dxy v - (dz - dxy) (v . b3) b3.
    stcf = st * cf
    b3 = np.stack([cp * stcf + sp * sf, sp * stcf - cp * sf, ct * cf], axis=-1)
    along = (c.dz - c.dxy) * np.sum(v * b3, axis=-1, keepdims=True)
    acc = ((wrench[..., :1] - along) * b3 - c.dxy * v) * (1.0 / c.m)
    acc[..., 2] -= c.g

    # Euler-angle kinematics of Rz Ry Rx, and the rotational dynamics.
    p, q, r = w[..., 0], w[..., 1], w[..., 2]
    qs_rc = q * sf + r * cf
    att_dot = np.stack([p + qs_rc * st / ct, q * cf - r * sf, qs_rc / ct], axis=-1)
    w_dot = (wrench[..., 1:] - gyro - c.rot_drag * w) / c.inertia
    return np.concatenate([v, acc, att_dot, w_dot, (rotor_cmd - rotor) * c.inv_tau], axis=-1)


def state_derivative(
    state,
    command,
    params: QuadrotorParams | None = None,
    controller: AttitudeController | None = None,
) -> np.ndarray:
    """Time derivative of the closed-loop quadrotor state (controller, mixer, motors, body).

    Parameters
    ----------
    state : array_like, shape (..., 16)
        States laid out as :data:`STATE_FIELDS`.
    command : array_like, shape (..., 4)
        ``(roll_cmd, pitch_cmd, yaw_cmd, thrust_cmd)`` in radians and newtons; broadcasts
        against ``state``.
    params : QuadrotorParams, optional
    controller : AttitudeController, optional

    Returns
    -------
    numpy.ndarray, shape (..., 16)
        Units of the state per second.
    """
    s = np.asarray(state, dtype=float)
    u = np.asarray(command, dtype=float)
    if s.ndim == 0 or s.shape[-1] != len(STATE_FIELDS):
        raise ValueError(f"Expected states with shape (..., 16), got {s.shape}")
    if u.ndim == 0 or u.shape[-1] != 4:
        raise ValueError(
            f"Expected commands with shape (..., 4) as (roll, pitch, yaw, thrust), got {u.shape}"
        )
    model = _model(params or QuadrotorParams(), controller or AttitudeController())
    shape = np.broadcast_shapes(s.shape[:-1], u.shape[:-1])
    s = np.broadcast_to(s, (*shape, s.shape[-1]))
    u = np.broadcast_to(u, (*shape, u.shape[-1]))
    return _derivative(s, u, model)


def _rk4_step(s: np.ndarray, u: np.ndarray, dt: float, c: _Model) -> np.ndarray:
    k1 = _derivative(s, u, c)
    k2 = _derivative(s + (0.5 * dt) * k1, u, c)
    k3 = _derivative(s + (0.5 * dt) * k2, u, c)
    k4 = _derivative(s + dt * k3, u, c)
    return s + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)


def hover_state(
    position, yaw: float = 0.0, params: QuadrotorParams | None = None, thrust=None
) -> np.ndarray:
    """A level vehicle at rest, rotors spinning for ``thrust`` (hover thrust by default).

    Parameters
    ----------
    position : array_like, shape (3,)
        Metres, navigation frame.
    yaw : float
        Radians.
    params : QuadrotorParams, optional
    thrust : float, optional
        Total thrust the rotors produce, N.

    Returns
    -------
    numpy.ndarray, shape (16,)
    """
    params = params or QuadrotorParams()
    pos = _check_position(position, "initial_position")
    if not math.isfinite(yaw):
        raise ValueError(f"Expected a finite initial_yaw, got {yaw!r}")
    thrust = params.hover_thrust if thrust is None else float(thrust)
    w2 = thrust / (4.0 * params.thrust_coefficient)
    w = math.sqrt(min(max(w2, params.rotor_speed_min**2), params.rotor_speed_max**2))
    state = np.zeros(len(STATE_FIELDS))
    state[:3] = pos
    state[8] = float(yaw)
    state[12:] = w
    return state


def _check_position(position, name: str) -> np.ndarray:
    pos = np.asarray(position, dtype=float)
    if pos.shape != (3,):
        raise ValueError(f"Expected {name} with shape (3,) as (x, y, z), got {pos.shape}")
    if not np.all(np.isfinite(pos)):
        raise ValueError(f"Expected a finite {name}, got {pos.tolist()}")
    return pos


# --- commands and flights ------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class CommandSeries(TimeSpan):
    """A time series of attitude and thrust commands, held from each time stamp to the next.

    Parameters
    ----------
    times : array_like, shape (N,)
        Seconds, strictly increasing, N >= 2. The flight runs from ``times[0]`` to ``times[-1]``.
    attitudes : array_like, shape (N, 3)
        Commanded ``(roll, pitch, yaw)`` in radians; yaw is not wrapped (it may run past pi).
    thrust : array_like, shape (N,)
        Commanded total thrust, N.
    initial_position : array_like, shape (3,)
        Where the vehicle hovers at ``times[0]``, metres (used by :func:`simulate_flight`
        unless it is given one).
    initial_yaw : float
        Its yaw at ``times[0]``, radians.
    name : str

    Raises
    ------
    ValueError
        On wrong shapes, non-finite values or time stamps that do not increase.
    """

    times: np.ndarray
    attitudes: np.ndarray
    thrust: np.ndarray
    initial_position: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))
    initial_yaw: float = 0.0
    name: str = "commands"

    def __post_init__(self):
        times = np.array(self.times, dtype=float).reshape(-1)
        attitudes = check_attitudes(self.attitudes, "attitude commands").reshape(-1, 3).copy()
        thrust = np.array(self.thrust, dtype=float).reshape(-1)
        if not (times.size == attitudes.shape[0] == thrust.size) or times.size < 2:
            raise ValueError(
                f"Expected one attitude and one thrust command per time stamp and at least two, "
                f"got {times.size} times, {attitudes.shape[0]} attitudes and {thrust.size} thrusts"
            )
        if not np.all(np.isfinite(times)):
            raise ValueError("Expected finite command time stamps")
        if not np.all(np.isfinite(thrust)):
            i = int(np.flatnonzero(~np.isfinite(thrust))[0])
            raise ValueError(
                f"Expected finite thrust commands, got {thrust[i]} at t = {times[i]} s"
            )
        steps = np.diff(times)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ValueError(
                f"command time stamps must increase: t[{i}] = {times[i]:.6f} s after "
                f"t[{i - 1}] = {times[i - 1]:.6f} s"
            )
        position = _check_position(self.initial_position, "initial_position").copy()
        if not math.isfinite(self.initial_yaw):
            raise ValueError(f"Expected a finite initial_yaw, got {self.initial_yaw!r}")
        for arr in (times, attitudes, thrust, position):
            arr.setflags(write=False)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "attitudes", attitudes)
        object.__setattr__(self, "thrust", thrust)
        object.__setattr__(self, "initial_position", position)
        object.__setattr__(self, "initial_yaw", float(self.initial_yaw))

    def index_at(self, times) -> np.ndarray:
        """Index of the command in force at ``times`` (the last one issued at or before).

        Parameters
        ----------
        times : array_like, shape (...)
            Seconds; times before the first command get the first.

        Returns
        -------
        numpy.ndarray of int, shape (...)
        """
        t = np.asarray(times, dtype=float)
        idx = np.searchsorted(self.times, t + _TIME_TOLERANCE, side="right") - 1
        return np.clip(idx, 0, len(self) - 1)

    def at(self, times) -> np.ndarray:
        """Commands in force at ``times`` (zero-order hold).

        Returns
        -------
        numpy.ndarray, shape (..., 4)
            ``(roll, pitch, yaw, thrust)`` in radians and newtons.
        """
        return self.as_array()[self.index_at(times)]

    def as_array(self) -> np.ndarray:
        """All commands, shape (N, 4): ``(roll, pitch, yaw, thrust)``, radians and newtons."""
        return np.column_stack([self.attitudes, self.thrust])

    def with_start(self, initial_position, initial_yaw: float | None = None, name=None):
        """The same commands flown from another start (e.g. Profile 3 from Profile 1)."""
        return dataclasses.replace(
            self,
            initial_position=np.asarray(initial_position, dtype=float),
            initial_yaw=self.initial_yaw if initial_yaw is None else initial_yaw,
            name=self.name if name is None else name,
        )


@dataclasses.dataclass(frozen=True, eq=False)
class Flight:
    """A simulated flight: the pose trajectory, the commands that flew it and the other states.

    Attributes
    ----------
    trajectory : Trajectory3D
        Positions and attitudes at the output rate (yaw wrapped to [-pi, pi)).
    commands : CommandSeries
        The commands replayed (or, from :func:`design_commands`, issued).
    velocities : numpy.ndarray, shape (N, 3)
        m/s, navigation frame.
    body_rates : numpy.ndarray, shape (N, 3)
        ``(p, q, r)`` in rad/s, body frame.
    rotor_speeds : numpy.ndarray, shape (N, 4)
        rad/s.
    yaw : numpy.ndarray, shape (N,)
        The yaw state, radians, not wrapped (continuous through turns).
    """

    trajectory: Trajectory3D
    commands: CommandSeries
    velocities: np.ndarray
    body_rates: np.ndarray
    rotor_speeds: np.ndarray
    yaw: np.ndarray

    @property
    def name(self) -> str:
        """The trajectory's name."""
        return self.trajectory.name

    @property
    def times(self) -> np.ndarray:
        """Seconds, shape (N,)."""
        return self.trajectory.times

    @property
    def duration(self) -> float:
        """Seconds."""
        return self.trajectory.duration

    @property
    def path_length(self) -> float:
        """Horizontal (x-y) path length, metres."""
        return self.trajectory.to_2d().path_length

    @property
    def tilt(self) -> np.ndarray:
        """Angle between body z and the vertical, radians, shape (N,)."""
        att = self.trajectory.attitudes
        return np.arccos(np.clip(np.cos(att[:, 0]) * np.cos(att[:, 1]), -1.0, 1.0))

    def commanded_attitudes(self) -> np.ndarray:
        """The commanded ``(roll, pitch, yaw)`` in force at each sample, radians, shape (N, 3).

        Yaw is unwrapped like :attr:`yaw`, for plotting commanded against achieved attitude
        (the thesis's Fig 4.1).
        """
        return self.commands.at(self.times)[:, :3]


def _as_commands(commands) -> CommandSeries:
    if isinstance(commands, CommandSeries):
        return commands
    arr = np.asarray(commands, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 5:
        raise ValueError(
            "Expected a CommandSeries or an array with shape (N, 5) as (t, roll, pitch, yaw, "
            f"thrust) in seconds, radians and newtons, got {arr.shape}"
        )
    return CommandSeries(arr[:, 0], arr[:, 1:4], arr[:, 4])


def _check_limits(cmd: CommandSeries, params: QuadrotorParams, controller: AttitudeController):
    for column, label in ((0, "roll_cmd"), (1, "pitch_cmd")):
        values = np.abs(cmd.attitudes[:, column])
        if np.any(values > controller.max_tilt):
            i = int(np.argmax(values > controller.max_tilt))
            raise ValueError(
                f"Expected |{label}| <= {math.degrees(controller.max_tilt):.1f} deg "
                f"(AttitudeController.max_tilt), got "
                f"{math.degrees(cmd.attitudes[i, column]):.3f} deg at t = {cmd.times[i]:.3f} s"
            )
    bad = (cmd.thrust < 0) | (cmd.thrust > params.max_thrust)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise ValueError(
            f"Expected thrust_cmd in [0, {params.max_thrust:.1f}] N (QuadrotorParams.max_thrust), "
            f"got {cmd.thrust[i]:.3f} N at t = {cmd.times[i]:.3f} s"
        )


def _step_plan(duration: float, output_rate: float, internal_rate: float):
    for label, rate in (("output_rate", output_rate), ("internal_rate", internal_rate)):
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError(f"Expected a positive {label} in Hz, got {rate!r}")
    ratio = internal_rate / output_rate
    record_every = round(ratio)
    if record_every < 1 or abs(ratio - record_every) > 1e-9:
        raise ValueError(
            f"Expected internal_rate to be a whole multiple of output_rate, got {internal_rate} "
            f"and {output_rate} Hz"
        )
    n_steps = math.floor(duration * internal_rate + 1e-6)
    return n_steps, 1.0 / internal_rate, record_every


def _fly(
    state0: np.ndarray,
    t0: float,
    n_steps: int,
    dt: float,
    record_every: int,
    model: _Model,
    command_for_step: Callable[[int, float, np.ndarray], np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate ``n_steps`` RK4 steps from ``state0`` (shape (B, 16)); record every few."""
    n_out = n_steps // record_every + 1
    states = np.empty((n_out, *state0.shape))
    s = state0
    for i in range(n_steps):
        if i % record_every == 0:
            states[i // record_every] = s
        s = _rk4_step(s, command_for_step(i, t0 + i * dt, s), dt, model)
    if n_steps % record_every == 0:
        states[-1] = s
    return _output_times(t0, n_steps, dt, record_every), states


def _output_times(t0: float, n_steps: int, dt: float, record_every: int) -> np.ndarray:
    """The times :func:`_fly` records the states at, seconds, shape (N,)."""
    return t0 + np.arange(n_steps // record_every + 1) * (record_every * dt)


def _flight_from_states(times, states, commands: CommandSeries, name: str) -> Flight:
    if not np.all(np.isfinite(states)):
        raise ValueError(f"flight {name!r} diverged: the simulated state is not finite")
    trajectory = Trajectory3D(times, states[:, 0:3], states[:, 6:9], name=name)
    arrays = [states[:, 3:6].copy(), states[:, 9:12].copy(), states[:, 12:16].copy()]
    arrays.append(states[:, 8].copy())
    for arr in arrays:
        arr.setflags(write=False)
    return Flight(trajectory, commands, *arrays)


def simulate_flight(
    commands,
    *,
    params: QuadrotorParams | None = None,
    controller: AttitudeController | None = None,
    initial_position=None,
    initial_yaw: float | None = None,
    output_rate: float = 100.0,
    internal_rate: float = 500.0,
    name: str | None = None,
) -> Flight:
    """Replay attitude and thrust commands open loop through the controller and the dynamics.

    The vehicle starts level, at rest and hovering at ``initial_position`` with ``initial_yaw``
    (its rotors at the speed of the first thrust command); each command is held from its time
    stamp to the next (a command between two internal steps takes effect at the next step).
    The closed-loop dynamics are integrated with fixed-step RK4 at ``internal_rate``.

    Parameters
    ----------
    commands : CommandSeries or array_like, shape (N, 5)
        An array holds ``t, roll, pitch, yaw, thrust`` in seconds, radians and newtons.
    params : QuadrotorParams, optional
    controller : AttitudeController, optional
    initial_position : array_like, shape (3,), optional
        Metres; by default ``commands.initial_position``.
    initial_yaw : float, optional
        Radians; by default ``commands.initial_yaw``.
    output_rate : float
        Hz of the recorded states (>= 100 Hz is what the scan simulator wants).
    internal_rate : float
        Hz of the RK4 steps; a whole multiple of ``output_rate``.
    name : str, optional
        Name of the trajectory; by default the commands' name.

    Returns
    -------
    Flight
        States at ``t0, t0 + 1/output_rate, ...`` up to the last command's time.

    Raises
    ------
    ValueError
        On commands that are not finite, not increasing in time, or beyond the controller's tilt
        limit or the rotors' thrust; a non-finite start; rates that do not fit.
    """
    cmd = _as_commands(commands)
    if initial_position is not None or initial_yaw is not None or name is not None:
        cmd = cmd.with_start(
            cmd.initial_position if initial_position is None else initial_position,
            cmd.initial_yaw if initial_yaw is None else float(initial_yaw),
            name=name,
        )
    (flight,) = simulate_flights(
        [cmd],
        params=params,
        controller=controller,
        output_rate=output_rate,
        internal_rate=internal_rate,
    )
    return flight


def simulate_flights(
    commands,
    *,
    params: QuadrotorParams | None = None,
    controller: AttitudeController | None = None,
    output_rate: float = 100.0,
    internal_rate: float = 500.0,
) -> list[Flight]:
    """:func:`simulate_flight` for several command series on the same time stamps, at once.

    The flights are integrated together, as one batch of states, which costs about as much as
    one flight. Each starts from its own ``initial_position`` and ``initial_yaw``.

    Parameters
    ----------
    commands : sequence of CommandSeries
        All with the same time stamps.
    params, controller, output_rate, internal_rate
        As for :func:`simulate_flight`.

    Returns
    -------
    list of Flight

    Raises
    ------
    ValueError
        As :func:`simulate_flight`, and when the time stamps differ.
    """
    series, times, states = _simulate_states(
        commands,
        params=params,
        controller=controller,
        output_rate=output_rate,
        internal_rate=internal_rate,
    )
    return [_flight_from_states(times, states[:, b], cmd, cmd.name) for b, cmd in enumerate(series)]


def _simulate_states(commands, *, params, controller, output_rate, internal_rate):
    """The checks and the integration of :func:`simulate_flights`: the command series, the
    output times, shape (N,), and the recorded states, shape (N, B, 16)."""
    series = [_as_commands(c) for c in commands]
    if not series:
        raise ValueError("Expected at least one command series, got none")
    params = params or QuadrotorParams()
    controller = controller or AttitudeController()
    for cmd in series:
        _check_limits(cmd, params, controller)
        if cmd.times.shape != series[0].times.shape or np.any(cmd.times != series[0].times):
            raise ValueError(
                f"Expected command series with the same time stamps, got {cmd.name!r} "
                f"different from {series[0].name!r}"
            )
    first = series[0]
    state0 = np.stack(
        [hover_state(c.initial_position, c.initial_yaw, params, c.thrust[0]) for c in series]
    )
    n_steps, dt, record_every = _step_plan(first.duration, output_rate, internal_rate)
    table = np.stack([c.as_array() for c in series], axis=1)  # (N, B, 4)
    index = first.index_at(first.start + np.arange(n_steps) * dt)
    times, states = _fly(
        state0,
        first.start,
        n_steps,
        dt,
        record_every,
        _model(params, controller),
        lambda i, _t, _s: table[index[i]],
    )
    return series, times, states


# --- scene clearance ------------------------------------------------------------------------------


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


# --- command files -------------------------------------------------------------------------------


def _fmt(value: float) -> str:
    """``value`` with :data:`_FILE_DECIMALS` decimals, trailing zeros dropped, no ``-0``."""
    text = f"{value:.{_FILE_DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _quantize(value: float) -> float:
    """The value a command file stores for ``value`` (what a replay from the file reads)."""
    return float(_fmt(value))


def write_commands(path, commands: CommandSeries, *, comments: tuple[str, ...] = ()) -> Path:
    """Write a command file (CSV with ``#`` comment lines).

    Layout: comment lines (free text, then ``# name:``, ``# initial_position_m: x y z`` and
    ``# initial_yaw_deg:``), a header ``t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd`` and one row per
    command: seconds, degrees, degrees, degrees (not wrapped), newtons (total thrust), each
    rounded to four decimals (trailing zeros dropped).

    Parameters
    ----------
    path : str or os.PathLike
    commands : CommandSeries
    comments : tuple of str
        Extra comment lines written first.

    Returns
    -------
    pathlib.Path
    """
    path = Path(os.fspath(path))
    deg = np.degrees(commands.attitudes)
    lines = [f"# {c}" for c in comments]
    lines += [
        "# units: t s; roll_cmd, pitch_cmd, yaw_cmd deg (yaw not wrapped); thrust_cmd N (total)",
        f"# name: {commands.name}",
        "# initial_position_m: " + " ".join(_fmt(v) for v in commands.initial_position),
        f"# initial_yaw_deg: {_fmt(math.degrees(commands.initial_yaw))}",
        ",".join(COMMAND_COLUMNS),
    ]
    lines += [
        ",".join(_fmt(v) for v in (t, *row, f))
        for t, row, f in zip(commands.times, deg, commands.thrust, strict=True)
    ]
    with open_text(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return path


def read_commands(path, *, name: str | None = None) -> CommandSeries:
    """Read a command file written by :func:`write_commands`.

    Raises
    ------
    FileFormatError
        Naming the file and line: a missing or wrong header, a row of the wrong length, a
        non-numeric or non-finite field, time stamps that do not increase, a malformed initial
        state, or no rows.
    FileNotFoundError
        When the file does not exist.
    """
    path = os.fspath(path)
    meta: dict[str, tuple[int, str]] = {}
    header_line = None
    rows, numbers = [], []
    with open_text(path) as handle:
        for number, line in numbered_lines(path, handle):
            text = line.strip()
            if not text:
                continue
            if text.startswith("#"):
                key, sep, value = text[1:].partition(":")
                if sep:
                    meta[key.strip().lower()] = (number, value.strip())
                continue
            if header_line is None:
                columns = tuple(c.strip().lower() for c in text.split(","))
                if columns != COMMAND_COLUMNS:
                    raise FileFormatError(
                        path, number, f"expected the header {','.join(COMMAND_COLUMNS)}"
                    )
                header_line = number
                continue
            fields = text.split(",")
            if len(fields) != len(COMMAND_COLUMNS):
                raise FileFormatError(
                    path, number, f"expected {len(COMMAND_COLUMNS)} fields, got {len(fields)}"
                )
            try:
                values = [float(f) for f in fields]
            except ValueError:
                raise FileFormatError(path, number, "non-numeric field") from None
            if not all(math.isfinite(v) for v in values):
                raise FileFormatError(path, number, "non-finite field")
            if rows and values[0] <= rows[-1][0]:
                raise FileFormatError(
                    path,
                    number,
                    f"time stamps must increase: {values[0]:.6f} s after {rows[-1][0]:.6f} s",
                )
            rows.append(values)
            numbers.append(number)
    if header_line is None:
        raise FileFormatError(path, None, f"no header {','.join(COMMAND_COLUMNS)}")
    if len(rows) < 2:
        raise FileFormatError(path, None, "expected at least two commands after the header")
    initial_position, initial_yaw = np.zeros(3), 0.0
    if "initial_position_m" in meta:
        number, value = meta["initial_position_m"]
        try:
            initial_position = np.array([float(v) for v in value.split()])
        except ValueError:
            raise FileFormatError(path, number, "non-numeric initial_position_m") from None
        if initial_position.shape != (3,) or not np.all(np.isfinite(initial_position)):
            raise FileFormatError(path, number, "expected initial_position_m: x y z (finite)")
    if "initial_yaw_deg" in meta:
        number, value = meta["initial_yaw_deg"]
        try:
            initial_yaw = math.radians(float(value))
        except ValueError:
            raise FileFormatError(path, number, "non-numeric initial_yaw_deg") from None
        if not math.isfinite(initial_yaw):
            raise FileFormatError(path, number, "non-finite initial_yaw_deg")
    table = np.array(rows)
    default_name = meta["name"][1] if "name" in meta else Path(path).stem
    return CommandSeries(
        times=table[:, 0],
        attitudes=np.deg2rad(table[:, 1:4]),
        thrust=table[:, 4],
        initial_position=initial_position,
        initial_yaw=initial_yaw,
        name=name or default_name,
    )


# --- command design: an outer position loop flying a reference ----------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class FlightReference:
    """A smooth reference flight for the position loop of :func:`design_commands`.

    Parameters
    ----------
    times : array_like, shape (N,)
        Seconds, strictly increasing.
    positions, velocities, accelerations : array_like, shape (N, 3)
        Metres, m/s and m/s^2 in the navigation frame.
    yaw, yaw_rate : array_like, shape (N,)
        Radians (not wrapped) and rad/s.
    name : str
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    yaw: np.ndarray
    yaw_rate: np.ndarray
    name: str = "reference"

    def __post_init__(self):
        times = np.array(self.times, dtype=float).reshape(-1)
        if times.size < 2 or not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
            raise ValueError("Expected at least two finite, strictly increasing reference times")
        n = times.size
        fields = {"times": times}
        for key, shape in (
            ("positions", (n, 3)),
            ("velocities", (n, 3)),
            ("accelerations", (n, 3)),
            ("yaw", (n,)),
            ("yaw_rate", (n,)),
        ):
            arr = np.array(getattr(self, key), dtype=float)
            if arr.shape != shape:
                raise ValueError(f"Expected reference {key} with shape {shape}, got {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"Expected finite reference {key}")
            fields[key] = arr
        for key, arr in fields.items():
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)

    @property
    def duration(self) -> float:
        """Seconds."""
        return float(self.times[-1] - self.times[0])

    def reversed(self, name: str | None = None) -> FlightReference:
        """The same path flown backwards in time: the pose at ``t`` is the original's at
        ``t0 + t1 - t`` (velocities and yaw rate change sign, accelerations do not)."""
        return FlightReference(
            times=self.times,
            positions=self.positions[::-1],
            velocities=-self.velocities[::-1],
            accelerations=self.accelerations[::-1],
            yaw=self.yaw[::-1],
            yaw_rate=-self.yaw_rate[::-1],
            name=name or f"{self.name} reversed",
        )

    @classmethod
    def from_flight(cls, flight: Flight, name: str | None = None) -> FlightReference:
        """A flight's own path as a reference (accelerations by central differences)."""
        t = flight.times
        return cls(
            times=t,
            positions=flight.trajectory.positions,
            velocities=flight.velocities,
            accelerations=np.gradient(flight.velocities, t, axis=0),
            yaw=flight.yaw,
            yaw_rate=np.gradient(flight.yaw, t),
            name=name or flight.name,
        )

    def sample(self, times) -> tuple[np.ndarray, ...]:
        """Linear interpolation of every field at ``times``: positions, velocities,
        accelerations (each (..., 3)), yaw and yaw rate (each (...))."""
        t = np.asarray(times, dtype=float)

        def interp(arr):
            if arr.ndim == 1:
                return np.interp(t, self.times, arr)
            return np.stack([np.interp(t, self.times, arr[:, i]) for i in range(3)], axis=-1)

        return tuple(
            interp(a)
            for a in (self.positions, self.velocities, self.accelerations, self.yaw, self.yaw_rate)
        )


def _fillet_path(points: np.ndarray, radius: float, ds: float):
    """Dense samples of a 3D polyline whose horizontal corners are rounded by circular arcs.

    Returns positions (M, 3), horizontal tangent headings (M,) and curvature (M,); z is linear
    in horizontal arc length between the waypoints (taken at the middle of each arc).
    """
    xy, z = points[:, :2], points[:, 2]
    seg = np.diff(xy, axis=0)
    length = np.linalg.norm(seg, axis=1)
    if np.any(length <= 1e-9):
        raise ValueError("Expected consecutive waypoints at different (x, y) positions")
    unit = seg / length[:, None]
    cut_in = np.zeros(len(seg))
    cut_out = np.zeros(len(seg))
    arcs = []
    for i in range(1, len(xy) - 1):
        u1, u2 = unit[i - 1], unit[i]
        turn = math.atan2(u1[0] * u2[1] - u1[1] * u2[0], float(u1 @ u2))
        if abs(turn) > math.radians(179.0):
            raise ValueError(
                f"waypoint {i} reverses the direction of travel; make it a stop instead"
            )
        if abs(turn) < 1e-9:
            arcs.append(None)
            continue
        d = min(radius * math.tan(abs(turn) / 2), 0.5 * length[i - 1], 0.5 * length[i])
        r = d / math.tan(abs(turn) / 2)
        cut_out[i - 1] = d
        cut_in[i] = d
        arcs.append((xy[i] - d * u1, r, turn, u1))
    samples, headings, curvature, stations = [], [], [], [0.0]
    s_total = 0.0
    for i in range(len(seg)):
        a = xy[i] + cut_in[i] * unit[i]
        b = xy[i + 1] - cut_out[i] * unit[i]
        straight = float(np.linalg.norm(b - a))
        n = max(math.ceil(straight / ds), 1)
        f = np.arange(n) / n
        samples.append(a + f[:, None] * (b - a))
        headings.append(np.full(n, math.atan2(unit[i, 1], unit[i, 0])))
        curvature.append(np.zeros(n))
        s_total += straight
        if i + 1 < len(seg):
            arc = arcs[i]
            if arc is None:
                stations.append(s_total)
                continue
            start, r, turn, u1 = arc
            sign = 1.0 if turn > 0 else -1.0
            normal = sign * np.array([-u1[1], u1[0]])
            centre = start + r * normal
            arc_len = r * abs(turn)
            n = max(math.ceil(arc_len / ds), 1)
            phi = np.arange(n) / n * turn
            h0 = math.atan2(u1[1], u1[0])
            rel = start - centre
            c, s = np.cos(phi), np.sin(phi)
            samples.append(
                centre + np.column_stack([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
            )
            headings.append(h0 + phi)
            curvature.append(np.full(n, 1.0 / r))
            stations.append(s_total + 0.5 * arc_len)
            s_total += arc_len
    samples.append(xy[-1:])
    headings.append(np.array([math.atan2(unit[-1, 1], unit[-1, 0])]))
    curvature.append(np.zeros(1))
    stations.append(s_total)
    pts = np.concatenate(samples)
    heading = np.unwrap(np.concatenate(headings))
    kappa = np.concatenate(curvature)
    arc_s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    zz = np.interp(arc_s, np.array(stations) * (arc_s[-1] / s_total), z)
    return np.column_stack([pts, zz]), heading, kappa, arc_s


def _speed_profile(arc_s, kappa, speed, a_start, a_end, a_lat):
    """Fastest speed along a leg that starts and ends at rest (forward/backward passes)."""
    v_max = np.minimum(speed, np.sqrt(a_lat / np.maximum(kappa, 1e-12)))
    ds = np.diff(arc_s)
    v = v_max.copy()
    v[0] = 0.0
    for i in range(1, v.size):
        v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2 * a_start * ds[i - 1]))
    v[-1] = 0.0
    for i in range(v.size - 2, -1, -1):
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2 * a_end * ds[i]))
    dt = 2 * ds / np.maximum(v[1:] + v[:-1], 1e-9)
    return np.concatenate([[0.0], np.cumsum(dt)])


def _min_jerk(u):
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


def reference_from_waypoints(
    waypoints,
    *,
    stops=(),
    speed: float = 1.2,
    acceleration: float = 0.5,
    stop_acceleration: float | None = None,
    lateral_acceleration: float = 0.5,
    corner_radius: float = 1.5,
    hover: float = 2.0,
    dwell: float = 3.0,
    duration: float | None = None,
    smoothing: float = 0.25,
    rate: float = 100.0,
    name: str = "reference",
) -> FlightReference:
    """A smooth flight through waypoints: hover, fly, stop and turn, fly, hover.

    The horizontal path has its corners rounded by circular arcs; the speed along it is the
    fastest that respects ``speed``, the lateral acceleration in the arcs and the acceleration
    along the path, starting and ending at rest at the first and last waypoint and at each
    stop. The vehicle faces its direction of travel; at a stop it dwells and turns to the next
    leg's direction (counter-clockwise when it turns round). The whole flight is finally
    smoothed with a Gaussian of ``smoothing`` seconds, which keeps the accelerations continuous.

    Parameters
    ----------
    waypoints : array_like, shape (K, 3)
        ``(x, y, z)`` in metres, K >= 2.
    stops : sequence of int
        Indices of interior waypoints where the vehicle comes to rest and turns round.
    speed : float
        Cruise speed, m/s.
    acceleration : float
        Along the path, m/s^2.
    stop_acceleration : float, optional
        Braking into each stop (an aggressive manoeuvre), m/s^2; ``acceleration`` by default.
    lateral_acceleration : float
        In the rounded corners, m/s^2.
    corner_radius : float
        Metres (smaller where the legs are short).
    hover : float
        Seconds hovering before the first leg, and at least after the last.
    dwell : float
        Seconds at each stop.
    duration : float, optional
        Total seconds; the final hover is extended to fill it.
    smoothing : float
        Standard deviation of the Gaussian smoothing, seconds.
    rate : float
        Samples per second.
    name : str

    Returns
    -------
    FlightReference

    Raises
    ------
    ValueError
        On malformed waypoints, a reversal that is not a stop, or a ``duration`` too short for
        the path.
    """
    pts = np.asarray(waypoints, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 2 or not np.all(np.isfinite(pts)):
        raise ValueError(f"Expected finite waypoints with shape (K >= 2, 3), got {pts.shape}")
    stops = sorted(int(i) for i in stops)
    if any(not 0 < i < len(pts) - 1 for i in stops):
        raise ValueError(
            f"Expected stops among the interior waypoints 1..{len(pts) - 2}, got {stops}"
        )
    _check_positive(
        "reference_from_waypoints",
        speed=speed,
        acceleration=acceleration,
        lateral_acceleration=lateral_acceleration,
        corner_radius=corner_radius,
        hover=hover,
        rate=rate,
    )
    a_stop = acceleration if stop_acceleration is None else stop_acceleration
    _check_positive("reference_from_waypoints", stop_acceleration=a_stop)
    if stops:
        _check_positive("reference_from_waypoints", dwell=dwell)
    if not (math.isfinite(smoothing) and smoothing >= 0):
        raise ValueError(f"Expected a non-negative smoothing in seconds, got {smoothing!r}")
    bounds = [0, *stops, len(pts) - 1]
    legs = []
    for j, (i0, i1) in enumerate(itertools.pairwise(bounds)):
        path, heading, kappa, arc_s = _fillet_path(pts[i0 : i1 + 1], corner_radius, 0.01)
        a_end = a_stop if j < len(bounds) - 2 else acceleration
        t_leg = _speed_profile(arc_s, kappa, speed, acceleration, a_end, lateral_acceleration)
        legs.append((t_leg, path, heading))
    # Lay the pieces out in time: hover, leg, dwell (turning), leg, ..., final hover.
    knots_t, knots_p, knots_yaw = [], [], []
    t = 0.0
    yaw_offset = 0.0
    for j, (t_leg, path, heading) in enumerate(legs):
        heading = heading + yaw_offset
        if j == 0:
            knots_t.append(np.array([0.0]))
            knots_p.append(path[:1])
            knots_yaw.append(heading[:1])
            t = hover
        else:
            prev = knots_yaw[-1][-1]
            turn = (heading[0] - prev + math.pi) % (2 * math.pi) - math.pi
            if turn <= -math.pi + 1e-6:
                turn = math.pi
            shift = prev + turn - heading[0]
            heading = heading + shift
            yaw_offset += shift
            u = np.linspace(0.0, 1.0, max(int(dwell * rate), 2))[1:]
            knots_t.append(t + dwell * u)
            knots_p.append(np.repeat(path[:1], u.size, axis=0))
            knots_yaw.append(prev + turn * _min_jerk(u))
            t += dwell
        knots_t.append(t + t_leg)
        knots_p.append(path)
        knots_yaw.append(heading)
        t += t_leg[-1]
    total = t + hover if duration is None else float(duration)
    if total < t + 0.5 * hover:
        raise ValueError(
            f"the waypoints take {t + hover:.2f} s at {speed} m/s (with {hover} s hovering), "
            f"more than the duration {duration} s"
        )
    knots_t.append(np.array([total]))
    knots_p.append(knots_p[-1][-1:])
    knots_yaw.append(knots_yaw[-1][-1:])
    kt = np.concatenate(knots_t)
    keep = np.concatenate([[True], np.diff(kt) > 1e-12])
    kt, kp, kyaw = kt[keep], np.concatenate(knots_p)[keep], np.concatenate(knots_yaw)[keep]
    n = round(total * rate)
    times = np.arange(n + 1) / rate
    pos = np.column_stack([np.interp(times, kt, kp[:, i]) for i in range(3)])
    yaw = np.interp(times, kt, kyaw)
    if smoothing > 0:
        pos = gaussian_filter1d(pos, smoothing * rate, axis=0, mode="nearest")
        yaw = gaussian_filter1d(yaw, smoothing * rate, mode="nearest")
    vel = np.gradient(pos, times, axis=0)
    acc = np.gradient(vel, times, axis=0)
    return FlightReference(times, pos, vel, acc, yaw, np.gradient(yaw, times), name=name)


def design_commands(
    reference: FlightReference,
    *,
    params: QuadrotorParams | None = None,
    controller: AttitudeController | None = None,
    position_controller: PositionController | None = None,
    initial_position=None,
    initial_yaw: float | None = None,
    command_rate: float = 100.0,
    output_rate: float = 100.0,
    internal_rate: float = 500.0,
    name: str | None = None,
) -> Flight:
    """Fly a reference with an outer position loop and record the commands it issues.

    At ``command_rate`` the position loop reads the vehicle's state, computes the acceleration
    it needs (the reference acceleration, taken ahead by the attitude loop's lag
    ``2 zeta / omega_n`` plus the motors' time constant, position and velocity feedback, drag
    compensation), turns
    it into a roll and pitch about the vehicle's current yaw (tilt limited to
    ``position_controller.max_tilt``) and a total thrust, and commands the reference yaw plus
    ``controller.yaw_lead`` times its rate plus its acceleration over the yaw gain (which cancels
    the yaw loop's lag). Each command is
    rounded to what a command file stores (four decimals, degrees), so that replaying the file
    with :func:`simulate_flight` and the same parameters reproduces this flight.

    Parameters
    ----------
    reference : FlightReference
    params, controller, position_controller : optional
    initial_position : array_like, shape (3,), optional
        Where the flight starts; by default the reference's first position.
    initial_yaw : float, optional
        Radians; by default the reference's first yaw.
    command_rate, output_rate, internal_rate : float
        Hz; ``internal_rate`` a whole multiple of the other two.
    name : str, optional

    Returns
    -------
    Flight
        The flight flown, with ``commands`` the :class:`CommandSeries` issued.
    """
    params = params or QuadrotorParams()
    controller = controller or AttitudeController()
    pc = position_controller or PositionController()
    name = name or reference.name
    position = reference.positions[0] if initial_position is None else initial_position
    position = np.array([_quantize(v) for v in _check_position(position, "initial_position")])
    yaw0 = float(reference.yaw[0]) if initial_yaw is None else float(initial_yaw)
    yaw0 = math.radians(_quantize(math.degrees(yaw0)))
    n_steps, dt, record_every = _step_plan(reference.duration, output_rate, internal_rate)
    _, _, command_every = _step_plan(reference.duration, command_rate, internal_rate)
    t0 = float(reference.times[0])
    n_cmd = n_steps // command_every + 1
    cmd_times = np.array([_quantize(t0 + k * command_every * dt) for k in range(n_cmd)])
    ref_p, ref_v, _, ref_yaw, ref_rate = reference.sample(cmd_times)
    # Feed the reference acceleration forward ahead of time by the tilt loop's lag.
    tilt_lag = 2 * controller.roll_pitch_damping / controller.roll_pitch_frequency
    ref_a = reference.sample(cmd_times + tilt_lag + params.motor_time_constant)[2]
    # Yaw: the PD loop psi'' + kd psi' + kp psi = kp psi_cmd follows psi_ref exactly (bar the
    # motors) when psi_cmd = psi_ref + (kd / kp) psi_ref' + psi_ref'' / kp.
    ref_yaw_acc = np.interp(
        cmd_times, reference.times, np.gradient(reference.yaw_rate, reference.times)
    )
    yaw_cmd = ref_yaw + controller.yaw_lead * ref_rate + ref_yaw_acc / controller.kp[2]
    kp_h, kd_h = pc.horizontal_frequency**2, 2 * pc.horizontal_damping * pc.horizontal_frequency
    kp_v, kd_v = pc.vertical_frequency**2, 2 * pc.vertical_damping * pc.vertical_frequency
    kp = np.array([kp_h, kp_h, kp_v])
    kd = np.array([kd_h, kd_h, kd_v])
    m, g = params.mass, params.gravity
    tan_max = math.tan(pc.max_tilt)
    issued = np.empty((n_cmd, 4))
    current = [np.zeros((1, 4))]

    def command_for_step(i, _t, s):
        if i % command_every:
            return current[0]
        k = i // command_every
        x = s[0]
        v = x[3:6]
        phi, theta, psi = x[6], x[7], x[8]
        b3 = nav_from_body_dcm(phi, theta, psi)[:, 2]  # thrust axis in the nav frame
        drag_xy, drag_z = params.linear_drag_xy, params.linear_drag_z
        drag = (drag_xy * v + (drag_z - drag_xy) * float(v @ b3) * b3) / m
        acc = ref_a[k] + kp * (ref_p[k] - x[:3]) + kd * (ref_v[k] - v) + drag
        acc[2] = min(max(acc[2], -pc.max_vertical_acceleration), pc.max_vertical_acceleration)
        f = acc + np.array([0.0, 0.0, g])
        horizontal = math.hypot(f[0], f[1])
        if horizontal > f[2] * tan_max:
            f[:2] *= f[2] * tan_max / horizontal
        fx = math.cos(psi) * f[0] + math.sin(psi) * f[1]
        fy = -math.sin(psi) * f[0] + math.cos(psi) * f[1]
        pitch = math.atan2(fx, f[2])
        roll = math.atan2(-fy, math.hypot(fx, f[2]))
        thrust = min(m * float(np.linalg.norm(f)), params.max_thrust)
        deg = [_quantize(math.degrees(a)) for a in (roll, pitch, float(yaw_cmd[k]))]
        issued[k, :3] = deg
        issued[k, 3] = _quantize(thrust)
        row = np.concatenate([np.deg2rad(issued[k, :3]), issued[k, 3:]])
        current[0] = row[None, :]
        return current[0]

    # The rotors start at the speed of the first command's thrust, as in simulate_flight.
    state0 = hover_state(position, yaw0, params)[None, :]
    first = command_for_step(0, t0, state0)
    state0 = hover_state(position, yaw0, params, thrust=first[0, 3])[None, :]
    times, states = _fly(
        state0, t0, n_steps, dt, record_every, _model(params, controller), command_for_step
    )
    if n_steps % command_every == 0:  # the last command, issued at the end of the flight
        command_for_step(n_steps, t0 + n_steps * dt, states[-1])
    commands = CommandSeries(
        cmd_times,
        np.deg2rad(issued[:, :3]),
        issued[:, 3],
        initial_position=position,
        initial_yaw=yaw0,
        name=name,
    )
    return _flight_from_states(times, states[:, 0], commands, name)


# --- the thesis's flight profiles ----------------------------------------------------------------

PROFILE_WAYPOINTS = np.array(
    [
        (2.8, 7.0, 1.5),  # start, hovering in the west arm, facing north
        (2.8, 12.0, 1.6),  # up the west arm, 2.8 m from the west wall
        (19.5, 12.0, 1.8),  # along the north arm, 3 m from the north wall, level with the door
        (19.5, 9.0, 1.8),  # into the east arm, 1.5 m from the east wall: stop, turn round
        (19.5, 12.0, 1.8),
        (15.5, 12.0, 1.8),
        (12.5, 10.5, 1.7),  # back along the inner lane of the north arm, 2.5 m from the office
        (1.8, 10.5, 1.6),
        (1.8, 7.5, 1.5),  # end, hovering 1.1 m from the start
    ]
)
"""Waypoints ``(x, y, z)`` in metres of Profile 1 in the ``ant`` scene (stop at index 3).

Chosen so that the same path shifted 3 m in +x (Profile 3) also keeps clear of every wall: the
west-arm legs (x 2.8 and 1.8) shift to x 5.8 and 4.8, west of the office (x >= 7); the north-arm
leg at y = 12 shifts through the middle of the door (y 11-13) into the middle of the hallway
(x 22.5), and the stop in the east arm at (19.5, 9) becomes a stop in the hallway.
"""

PROFILE_DESIGN = {
    "stops": (3,),
    "speed": 1.6,
    "acceleration": 0.6,
    "stop_acceleration": 2.0,
    "lateral_acceleration": 0.6,
    "corner_radius": 3.0,
    "hover": 1.0,
    "dwell": 3.0,
    "duration": 44.0,
    "smoothing": 0.25,
}
"""Keyword arguments of :func:`reference_from_waypoints` for Profile 1: 44 s in all, a
1.6 m/s cruise, gentle accelerations along the path and in the turns (0.6 m/s^2, 3.5 deg of
tilt), one aggressive manoeuvre (braking at up to 2 m/s^2 into the stop in the east arm, where
the vehicle turns round in 3 s: about 8 deg of pitch for a fraction of a second)."""

PROFILE_SHIFT = np.array([3.0, 0.0, 0.0])
"""Profile 3 is Profile 1 (and Profile 4 is Profile 2) flown from a start 3 m further east."""

_PROFILE_MIN_CLEARANCE = 0.5


def design_profiles(
    params: QuadrotorParams | None = None,
    controller: AttitudeController | None = None,
    position_controller: PositionController | None = None,
) -> dict[str, Flight]:
    """Design Profiles 1-4 from scratch (what the files in ``data/profiles`` hold).

    * Profile 1: :data:`PROFILE_WAYPOINTS` flown with :data:`PROFILE_DESIGN` through
      :func:`design_commands`.
    * Profile 2: Profile 1 reversed (the thesis: "the last step of Profile 1 is identical to the
      first step of Profile 2 and the opposite trajectory is found"): the position loop flies
      Profile 1's own path backwards in time, from Profile 1's last position and yaw.
    * Profiles 3 and 4: the commands of Profiles 1 and 2 replayed from a start shifted by
      :data:`PROFILE_SHIFT`.

    Returns
    -------
    dict of str to Flight
        Keyed by :data:`PROFILE_NAMES`; each checked against the ``ant`` scene.

    Raises
    ------
    ValueError
        If a profile comes within 0.5 m of a wall, the floor or the ceiling.
    """
    kwargs = {"params": params, "controller": controller}
    reference = reference_from_waypoints(PROFILE_WAYPOINTS, **PROFILE_DESIGN, name="profile1")
    p1 = design_commands(reference, position_controller=position_controller, **kwargs)
    back = FlightReference.from_flight(p1).reversed(name="profile2")
    p2 = design_commands(
        back, position_controller=position_controller, initial_yaw=float(p1.yaw[-1]), **kwargs
    )
    flights = {"profile1": p1, "profile2": p2}
    for source, name in (("profile1", "profile3"), ("profile2", "profile4")):
        cmd = flights[source].commands
        shifted = cmd.with_start(cmd.initial_position + PROFILE_SHIFT, name=name)
        flights[name] = simulate_flight(shifted, **kwargs)
    scene = builtin_scene("ant")
    for flight in flights.values():
        check_clearance(flight.trajectory, scene, min_clearance=_PROFILE_MIN_CLEARANCE)
    return flights


_PROFILE_NOTES = {
    "profile1": "Profile 1: 44 s around the horseshoe of the ant scene and back near the start",
    "profile2": "Profile 2: Profile 1 reversed (flies Profile 1's path backwards in time)",
    "profile3": "Profile 3: Profile 1's commands from a start 3 m further east (into the hallway)",
    "profile4": "Profile 4: Profile 2's commands from a start 3 m further east (Profile 3 back)",
}


def write_profiles(directory, flights: dict[str, Flight] | None = None) -> list[Path]:
    """Write the command files of Profiles 1-4 into ``directory``.

    Parameters
    ----------
    directory : str or os.PathLike
        Created if missing.
    flights : dict of str to Flight, optional
        By default :func:`design_profiles` with the default parameters.

    Returns
    -------
    list of pathlib.Path
    """
    flights = design_profiles() if flights is None else flights
    directory = Path(os.fspath(directory))
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in PROFILE_NAMES:
        comments = (
            _PROFILE_NOTES[name],
            "made by ladar_core.vehicle.quadrotor.design_profiles with the default "
            "QuadrotorParams,",
            "AttitudeController and PositionController; replay with simulate_flight and the same",
            "defaults. Regenerate: python -m ladar_core.vehicle.quadrotor --write-profiles "
            "data/profiles",
        )
        paths.append(
            write_commands(directory / f"{name}.csv", flights[name].commands, comments=comments)
        )
    return paths


def _profile_paths() -> list[Path]:
    paths = [PROFILES_DIR / f"{name}.csv" for name in PROFILE_NAMES]
    for name, path in zip(PROFILE_NAMES, paths, strict=True):
        if not path.is_file():
            raise FileNotFoundError(
                f"command file of {name!r} not found at {path}; regenerate it with "
                "python -m ladar_core.vehicle.quadrotor --write-profiles data/profiles"
            )
    return paths


def _profiles_cache_file(directory, paths: list[Path]) -> Path:
    """Where the replayed states of the profiles are kept under ``directory``."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    digest.update(f"{QuadrotorParams()!r}\0{AttitudeController()!r}\0{np.__version__}".encode())
    here = Path(__file__)
    package = here.resolve().parent.parent
    for module in (here, package / "frames.py", package / "sim" / "trajectory.py"):
        digest.update(module.read_bytes())
    return Path(directory) / "quadrotor" / f"builtin-profiles-{digest.hexdigest()}.npz"


def _load_states(path: Path, n_flights: int, times: np.ndarray) -> np.ndarray | None:
    """The states stored at ``path``, shape (N, n_flights, 16), if they are those of a replay
    recorded at ``times``; None for a missing, unreadable or different file."""
    try:
        with np.load(path, allow_pickle=False) as stored:
            stored_times, states = stored["times"], stored["states"]
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile):
        return None
    expected = (times.size, n_flights, len(STATE_FIELDS))
    if (
        stored_times.shape != times.shape
        or not np.array_equal(stored_times, times)
        or states.shape != expected
        or states.dtype != np.float64
        or not np.all(np.isfinite(states))
    ):
        return None
    return states


def _store_states(path: Path, times: np.ndarray, states: np.ndarray) -> None:
    """Write the replay to ``path`` atomically (a concurrent reader sees the old file or the new
    one); a directory that cannot be written only costs the next process a replay."""
    temporary = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        with os.fdopen(handle, "wb") as file:
            np.savez(file, times=times, states=states)
        os.chmod(temporary, 0o644)  # mkstemp makes it private
        os.replace(temporary, path)
    except OSError as exc:
        warnings.warn(f"could not cache the replayed profiles at {path}: {exc}", stacklevel=3)
        if temporary is not None and os.path.exists(temporary):
            os.unlink(temporary)


def _replay_profiles() -> tuple[list[CommandSeries], np.ndarray, np.ndarray]:
    """Read the command files and replay them (from the on-disk cache when there is one)."""
    paths = _profile_paths()
    series = [read_commands(path, name=path.stem) for path in paths]
    directory = os.environ.get(CACHE_ENV)
    path = _profiles_cache_file(directory, paths) if directory else None
    n_steps, dt, record_every = _step_plan(series[0].duration, 100.0, 500.0)
    times = _output_times(series[0].start, n_steps, dt, record_every)
    states = None if path is None else _load_states(path, len(series), times)
    if states is None:
        series, times, states = _simulate_states(
            series,
            params=QuadrotorParams(),
            controller=AttitudeController(),
            output_rate=100.0,
            internal_rate=500.0,
        )
        if path is not None:
            _store_states(path, times, states)
    return series, times, states


@functools.lru_cache(maxsize=1)
def _builtin_profiles() -> dict[str, Flight]:
    series, times, states = _replay_profiles()  # one batch: the four share their time stamps
    flights = [_flight_from_states(times, states[:, b], c, c.name) for b, c in enumerate(series)]
    scene = builtin_scene("ant")
    for flight in flights:
        check_clearance(flight.trajectory, scene, min_clearance=_PROFILE_MIN_CLEARANCE)
    return {flight.name: flight for flight in flights}


def builtin_profile(name: str) -> Flight:
    """Profile 1, 2, 3 or 4 of the thesis, replayed from its command file in ``data/profiles``.

    The flight is simulated with the default :class:`QuadrotorParams` and
    :class:`AttitudeController` at 100 Hz (RK4 at 500 Hz), checked to keep at least 0.5 m from
    every wall of the ``ant`` scene and from its floor and 3 m ceiling, and cached. The four
    profiles are replayed together on the first call (about 5 s), or read back from the
    directory named by the environment variable ``LADAR_CACHE_DIR`` (see the module docstring).

    Parameters
    ----------
    name : str
        ``profile1`` .. ``profile4``.

    Returns
    -------
    Flight

    Raises
    ------
    KeyError
        Naming the profiles when ``name`` is not one of them.
    FileNotFoundError
        When the command file is missing (a package installed without ``data/``).
    """
    key = name.strip().lower()
    if key not in PROFILE_NAMES:
        raise KeyError(f"unknown profile {name!r}; built-in profiles: {', '.join(PROFILE_NAMES)}")
    return _builtin_profiles()[key]


def main(argv=None) -> int:
    """``python -m ladar_core.vehicle.quadrotor --write-profiles DIR``: design and write Profiles
    1-4."""
    parser = argparse.ArgumentParser(
        prog="python -m ladar_core.vehicle.quadrotor", description=main.__doc__
    )
    parser.add_argument("--write-profiles", metavar="DIR", required=True, type=Path)
    args = parser.parse_args(argv)
    flights = design_profiles()
    scene = builtin_scene("ant")
    for path in write_profiles(args.write_profiles, flights):
        summary = flight_summary(flights[path.stem], scene)
        print(f"{path}: " + ", ".join(f"{k} {v:.2f}" for k, v in summary.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
