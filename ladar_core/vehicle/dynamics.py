"""The quadrotor's closed-loop dynamics and their integration: a non-linear rigid-body model
with its attitude controller, mixer and motors, replaying commands open loop.

* :func:`state_derivative` — the closed-loop rigid-body dynamics, vectorised over a batch of
  states: the :class:`~ladar_core.vehicle.control.AttitudeController` tracks the commanded roll,
  pitch and yaw (a PD law with feedback linearisation) and passes the thrust reference through; a
  mixer (:func:`allocation_matrix`) turns collective thrust and body torques into rotor speeds,
  clipped to the rotor limits; first-order motors follow them.
* :func:`simulate_flight` (and :func:`simulate_flights`, a batch on the same time stamps)
  integrates them with fixed-step RK4 (500 Hz by default), replaying a
  :class:`~ladar_core.vehicle.commands.CommandSeries` open loop, and records the states at
  ``output_rate`` (100 Hz by default) as a :class:`Flight` holding a
  :class:`~ladar_core.sim.trajectory.Trajectory3D`.
* :func:`hover_state` — a level vehicle at rest.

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

import dataclasses
import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from ..sim.trajectory import Trajectory3D
from .commands import CommandSeries, _as_commands, _check_position
from .control import AttitudeController
from .params import QuadrotorParams

__all__ = [
    "STATE_FIELDS",
    "Flight",
    "allocation_matrix",
    "hover_state",
    "simulate_flight",
    "simulate_flights",
    "state_derivative",
]

STATE_FIELDS = (
    "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw",
    "p", "q", "r", "w1", "w2", "w3", "w4",
)  # fmt: skip
"""Names of the 16 state entries, in order (see the module docstring for units)."""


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
