"""How the command files were made: an outer position loop flies a smooth reference path and
records the commands it issued; the design of the thesis's Profiles 1-4.

* :class:`FlightReference` and :func:`reference_from_waypoints` — a smooth reference flight
  through waypoints (rounded corners, a speed profile, stops where the vehicle turns round).
* :func:`design_commands` — the :class:`~ladar_core.vehicle.control.PositionController` flies a
  reference through the model and records the roll, pitch, yaw and thrust it commands, rounded
  to what a command file stores, so that a replay of the file reproduces the flight.
* :data:`PROFILE_WAYPOINTS`, :data:`PROFILE_DESIGN`, :data:`PROFILE_SHIFT`,
  :func:`design_profiles` and :func:`write_profiles` — Profiles 1-4 from scratch, and their
  command files (``python -m ladar_core.vehicle --write-profiles DIR``; the files built into the
  package are :mod:`ladar_core.vehicle.builtin_profiles`).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
from pathlib import Path

import numpy as np
from scipy.ndimage import gaussian_filter1d

from ..checks import check_real
from ..frames import nav_from_body_dcm
from ..io.commands import stored_value
from ..sim.scene import builtin_scene
from .builtin_profiles import _PROFILE_MIN_CLEARANCE, _REGENERATE, PROFILE_NAMES
from .clearance import check_clearance
from .commands import CommandSeries, _check_position, write_commands
from .control import AttitudeController, PositionController
from .dynamics import (
    Flight,
    _flight_from_states,
    _fly,
    _model,
    _step_plan,
    hover_state,
    simulate_flight,
)
from .params import QuadrotorParams

__all__ = [
    "PROFILE_DESIGN",
    "PROFILE_SHIFT",
    "PROFILE_WAYPOINTS",
    "FlightReference",
    "design_commands",
    "design_profiles",
    "reference_from_waypoints",
    "write_profiles",
]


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
    positive = {
        "speed": speed,
        "acceleration": acceleration,
        "lateral_acceleration": lateral_acceleration,
        "corner_radius": corner_radius,
        "hover": hover,
        "rate": rate,
        "stop_acceleration": acceleration if stop_acceleration is None else stop_acceleration,
    }
    if stops:
        positive["dwell"] = dwell
    for key, value in positive.items():
        check_real(value, f"reference_from_waypoints.{key}", low=0.0, low_open=True)
    a_stop = positive["stop_acceleration"]
    check_real(smoothing, "reference_from_waypoints.smoothing", low=0.0)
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
    position = np.array([stored_value(v) for v in _check_position(position, "initial_position")])
    yaw0 = float(reference.yaw[0]) if initial_yaw is None else float(initial_yaw)
    yaw0 = math.radians(stored_value(math.degrees(yaw0)))
    n_steps, dt, record_every = _step_plan(reference.duration, output_rate, internal_rate)
    _, _, command_every = _step_plan(reference.duration, command_rate, internal_rate)
    t0 = float(reference.times[0])
    n_cmd = n_steps // command_every + 1
    cmd_times = np.array([stored_value(t0 + k * command_every * dt) for k in range(n_cmd)])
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
        deg = [stored_value(math.degrees(a)) for a in (roll, pitch, float(yaw_cmd[k]))]
        issued[k, :3] = deg
        issued[k, 3] = stored_value(thrust)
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


def design_profiles(
    params: QuadrotorParams | None = None,
    controller: AttitudeController | None = None,
    position_controller: PositionController | None = None,
) -> dict[str, Flight]:
    """Design Profiles 1-4 from scratch (what the files in ``ladar_core/vehicle/profiles`` hold).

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
            "made by ladar_core.vehicle.design_profiles with the default QuadrotorParams,",
            "AttitudeController and PositionController; replay with simulate_flight and the same",
            f"defaults. Regenerate: {_REGENERATE}",
        )
        paths.append(
            write_commands(directory / f"{name}.csv", flights[name].commands, comments=comments)
        )
    return paths
