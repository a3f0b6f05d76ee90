"""A seeded family of scenes, scanners and paths that no default was tuned on.

Each member is drawn from one integer seed, so any run can be replayed from its seed alone:

* **the scene**, one of four kinds: a *room* (4–16 m by 4–12 m), a *room with a corridor*
  through a door (1.5–4 m wide, 8–40 m long, its far end closed or open), a *corridor* alone,
  or an *open* area (a few walls, most of the view beyond the scanner's range). Rooms may have
  a slanted (chamfered) corner, a curved wall, notches (door recesses), pillars and clutter
  (boxes); a room may miss a wall (an open side); the whole scene is turned by a random angle so
  that no wall need lie along an axis;
* **the scanner**: 180°, 240°, 270° or 360° field of view at 0.25–1° steps, 5–40 Hz, range
  10–80 m, range noise 0.5–3 cm;
* **the path**: straight legs at 0.2–2 m/s between waypoints on the free floor, turns in place at
  up to 120°/s (turn rate and yaw wobble together), the heading wobbling about the direction of
  travel (up to ±25°), 12–30 s long; every pose at least :data:`CLEARANCE` from every wall.

:func:`family_member` draws one member; :func:`FamilyMember.simulate` records it through the
normal simulator (:func:`~ladar_core.sim.simulate.simulate_run`, in-scan motion on), and
:meth:`FamilyMember.parameters` lists the draw in plain numbers, for a table or a replay.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .scene import Scene2D
from .sensors import FULL_TURN, SensorModel
from .simulate import SimulatedRun, simulate_run
from .trajectory import Trajectory2D

__all__ = [
    "CLEARANCE",
    "KINDS",
    "FamilyMember",
    "family",
    "family_member",
]

KINDS = ("room", "room+corridor", "corridor", "open")
"""The kinds of scene, drawn with equal probability."""

FIELDS_OF_VIEW_DEG = (180.0, 240.0, 270.0, 360.0)
RESOLUTIONS_DEG = (0.25, 0.5, 1.0)
SCAN_RATES_HZ = (5.0, 10.0, 20.0, 40.0)
MAX_RANGES_M = (10.0, 20.0, 30.0, 80.0)
MAX_SPEED = 2.0
"""Fastest straight leg, m/s."""
MAX_TURN_RATE = math.radians(120.0)
"""Fastest turn, rad/s: the turn in place plus the wobble's rate."""
MAX_WOBBLE = math.radians(25.0)
"""Largest yaw wobble about the direction of travel, rad."""
CLEARANCE = 0.35
"""Least distance from the path to any wall or circle, metres."""
SAMPLE_RATE = 200.0
"""Samples per second of a member's trajectory."""
_ATTEMPTS = 50


@dataclasses.dataclass(frozen=True)
class FamilyMember:
    """One drawn scene, scanner and path.

    Attributes
    ----------
    seed : int
        What the member was drawn from (:func:`family_member` of it gives it again).
    kind : str
        One of :data:`KINDS`.
    scene : Scene2D
    sensor : SensorModel
    trajectory : Trajectory2D
    noise_sigma : float
        Range noise 1-σ, metres.
    features : dict
        What the scene holds and the path does, in plain numbers (see :meth:`parameters`).
    """

    seed: int
    kind: str
    scene: Scene2D
    sensor: SensorModel
    trajectory: Trajectory2D
    noise_sigma: float
    features: dict

    def simulate(self, rng: np.random.Generator | None = None) -> SimulatedRun:
        """The member's scans, with in-scan motion, through
        :func:`~ladar_core.sim.simulate.simulate_run`.

        Parameters
        ----------
        rng : numpy.random.Generator, optional
            The range noise's source; default ``numpy.random.default_rng([seed, 1])``, so a
            member's scans are fixed by its seed.
        """
        rng = np.random.default_rng([self.seed, 1]) if rng is None else rng
        return simulate_run(
            self.scene, self.trajectory, self.sensor, noise_sigma=self.noise_sigma, rng=rng
        )

    def parameters(self) -> dict:
        """The draw in plain numbers: seed, kind, the scanner's field of view (°), step (°),
        rate (Hz), range (m) and noise (cm), the path's duration (s), speed (m/s), wobble (°) and
        turn rate (°/s), and the scene's features."""
        return {
            "seed": self.seed,
            "kind": self.kind,
            "fov_deg": round(math.degrees(self.sensor.field_of_view), 6),
            "resolution_deg": round(math.degrees(self.sensor.angular_resolution), 6),
            "rate_hz": self.sensor.scan_rate,
            "max_range_m": self.sensor.max_range,
            "noise_cm": round(100 * self.noise_sigma, 6),
            "duration_s": round(self.trajectory.duration, 6),
            **self.features,
        }


def family(count: int, root_seed: int = 0) -> list[FamilyMember]:
    """``count`` members, the i-th drawn from seed ``root_seed * 100_000 + i``.

    Raises
    ------
    ValueError
        On a negative count or root seed.
    """
    if count < 0 or root_seed < 0:
        raise ValueError(f"expected count >= 0 and root_seed >= 0, got {count}, {root_seed}")
    return [family_member(root_seed * 100_000 + i) for i in range(count)]


def family_member(seed: int) -> FamilyMember:
    """The member drawn from ``seed`` (an integer >= 0).

    Raises
    ------
    ValueError
        On a negative or non-integer seed.
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"expected an integer seed >= 0, got {seed!r}")
    for attempt in range(_ATTEMPTS):
        rng = np.random.default_rng([int(seed), 0, attempt])
        member = _draw(int(seed), rng)
        if member is not None:
            return member
    raise RuntimeError(f"seed {seed}: no path clear of the walls in {_ATTEMPTS} draws")


def _draw(seed: int, rng: np.random.Generator) -> FamilyMember | None:
    kind = KINDS[int(rng.integers(len(KINDS)))]
    walls: list[list[list[float]]] = []
    circles: list[list[float]] = []
    features: dict = {}
    if kind == "room":
        width, depth = rng.uniform(4.0, 16.0), rng.uniform(4.0, 12.0)
        _room(walls, width, depth, rng, features, door=None)
        waypoints = _room_loop(width, depth, rng)
    elif kind == "room+corridor":
        corridor_w, length = rng.uniform(1.5, 4.0), rng.uniform(8.0, 40.0)
        width, depth = rng.uniform(4.0, 12.0), corridor_w + rng.uniform(3.0, 8.0)
        door_w = rng.uniform(0.9, min(2.0, corridor_w))
        door_y = rng.uniform(1.0 + 0.5 * corridor_w, depth - 1.0 - 0.5 * corridor_w)
        _room(walls, width, depth, rng, features, door=(door_y, door_w))
        closed = _corridor(walls, width, door_y, corridor_w, length, rng, features)
        features.update(door_width_m=round(door_w, 3))
        start = _inside(rng, width, depth, 1.0)
        end_x = width + length - (1.5 if closed else 0.0) - rng.uniform(0.0, 0.3 * length)
        waypoints = np.array(
            [start, [width - 1.0, door_y], [end_x, door_y], [width - 1.0, door_y], start]
        )
    elif kind == "corridor":
        corridor_w, length = rng.uniform(1.5, 4.0), rng.uniform(8.0, 40.0)
        walls.append([[0.0, -0.5 * corridor_w], [0.0, 0.5 * corridor_w]])
        closed = _corridor(walls, 0.0, 0.0, corridor_w, length, rng, features)
        end_x = length - (1.5 if closed else 0.0) - rng.uniform(0.0, 0.3 * length)
        waypoints = np.array([[1.0, 0.0], [max(end_x, 3.0), 0.0], [1.0, 0.0]])
    else:
        waypoints = _open_area(walls, circles, rng, features)
    speed = rng.uniform(0.2, MAX_SPEED)
    wobble = rng.uniform(0.0, MAX_WOBBLE)
    wobble_hz = rng.uniform(0.1, 0.6)
    wobble_rate = wobble * 2 * math.pi * wobble_hz
    if wobble_rate > 0.5 * MAX_TURN_RATE:
        wobble_hz *= 0.5 * MAX_TURN_RATE / wobble_rate
        wobble_rate = 0.5 * MAX_TURN_RATE
    turn_rate = rng.uniform(0.25, 1.0) * (MAX_TURN_RATE - wobble_rate)
    duration = rng.uniform(12.0, 30.0)
    times, poses = _legs(waypoints, speed, turn_rate, duration)
    phase = rng.uniform(0.0, 2 * math.pi)
    poses[:, 2] += wobble * np.sin(2 * math.pi * wobble_hz * times + phase)
    if kind in ("room", "room+corridor"):
        _scatter(circles, walls, (width, depth), poses[:, :2], rng, features)
    angle = rng.uniform(-math.pi, math.pi)
    shift = rng.uniform(-20.0, 20.0, 2)
    scene = Scene2D(
        segments=_turned(np.array(walls, dtype=float).reshape(-1, 2), angle, shift).reshape(
            -1, 2, 2
        ),
        circles=_turned_circles(np.array(circles, dtype=float).reshape(-1, 3), angle, shift),
        name=f"family-{seed}",
        description=f"scene family member {seed}: {kind}",
    )
    poses[:, :2] = _turned(poses[:, :2], angle, shift)
    poses[:, 2] += angle
    if scene.distance_to_walls(poses[:, :2]).min() < CLEARANCE:
        return None
    fov_deg = float(rng.choice(FIELDS_OF_VIEW_DEG))
    resolution_deg = float(rng.choice(RESOLUTIONS_DEG))
    fov = math.radians(fov_deg)
    sensor = SensorModel(
        name=f"family-{seed}",
        description=f"{fov_deg:g}° at {resolution_deg:g}° (scene family member {seed})",
        field_of_view=FULL_TURN if fov_deg == 360.0 else fov,
        angular_resolution=math.radians(resolution_deg),
        start_angle=-math.pi if fov_deg == 360.0 else -0.5 * fov,
        max_range=float(rng.choice(MAX_RANGES_M)),
        min_range=0.05,
        scan_rate=float(rng.choice(SCAN_RATES_HZ)),
        range_sigma=0.0,
        systematic_error=0.0,
        range_resolution=0.0,
    )
    features.update(
        speed_mps=round(speed, 3),
        turn_rate_dps=round(math.degrees(turn_rate), 2),
        wobble_deg=round(math.degrees(wobble), 2),
        wobble_hz=round(wobble_hz, 3),
        rotation_deg=round(math.degrees(angle), 2),
        walls=len(scene.segments),
        circles=len(scene.circles),
    )
    return FamilyMember(
        seed=seed,
        kind=kind,
        scene=scene,
        sensor=sensor,
        trajectory=Trajectory2D(times, poses, name=f"family-{seed}"),
        noise_sigma=float(rng.uniform(0.005, 0.03)),
        features=features,
    )


def _room(walls, width, depth, rng, features, *, door):
    """A width x depth room from (0, 0); east wall with a door gap (centre y, width) when given;
    maybe a chamfered corner, a curved west wall, notches and one missing (open) wall."""
    chamfer = rng.uniform(0.8, 0.3 * min(width, depth)) if rng.random() < 0.35 else 0.0
    curved = rng.random() < 0.3
    open_side = rng.random() < 0.15 and door is None
    sagitta = rng.uniform(0.5, 2.0) if curved else 0.0
    # north wall, chamfered at its west end
    walls.append([[chamfer, depth], [width, depth]])
    if chamfer:
        walls.append([[0.0, depth - chamfer], [chamfer, depth]])
    # south wall, with a notch
    notches = 0
    if rng.random() < 0.5 and width > 4.0:
        a = rng.uniform(1.0, width - 2.5)
        b, deep = a + rng.uniform(0.5, 1.5), rng.uniform(0.2, 0.8)
        walls += [[[0.0, 0.0], [a, 0.0]], [[a, 0.0], [a, -deep]], [[a, -deep], [b, -deep]]]
        walls += [[[b, -deep], [b, 0.0]], [[b, 0.0], [width, 0.0]]]
        notches += 1
    elif not open_side:
        walls.append([[0.0, 0.0], [width, 0.0]])
    # west wall: straight or bulging outwards
    top = depth - chamfer
    if curved:
        u = np.linspace(0.0, 1.0, 17)
        xs, ys = -sagitta * 4 * u * (1 - u), top * u
        walls += [[[xs[i], ys[i]], [xs[i + 1], ys[i + 1]]] for i in range(16)]
    else:
        walls.append([[0.0, 0.0], [0.0, top]])
    # east wall, with the door
    if door is None:
        walls.append([[width, 0.0], [width, depth]])
    else:
        y, w = door
        walls += [[[width, 0.0], [width, y - 0.5 * w]], [[width, y + 0.5 * w], [width, depth]]]
    features.update(
        room_m=[round(width, 3), round(depth, 3)],
        chamfer_m=round(chamfer, 3),
        curved_wall_sagitta_m=round(sagitta, 3),
        room_notches=notches,
        open_side=bool(open_side),
    )


def _corridor(walls, x0, y_mid, width, length, rng, features) -> bool:
    """Side walls of a corridor from x0 to x0 + length about y_mid (with door recesses), closed
    at its far end or open (nothing within range beyond); returns whether it is closed."""
    closed = rng.random() < 0.6
    recesses = int(rng.integers(0, 4))
    for side in (-1.0, 1.0):
        y = y_mid + side * 0.5 * width
        cuts = np.sort(rng.uniform(x0 + 1.5, x0 + length - 1.5, recesses)) if recesses else []
        x = x0
        for c in cuts:
            w, deep = rng.uniform(0.8, 1.5), side * rng.uniform(0.1, 0.5)
            if c - x < 0.3 or c + w > x0 + length - 0.5:
                continue
            walls += [[[x, y], [c, y]], [[c, y], [c, y + deep]], [[c, y + deep], [c + w, y + deep]]]
            walls.append([[c + w, y + deep], [c + w, y]])
            x = c + w
        walls.append([[x, y], [x0 + length, y]])
    if closed:
        walls.append([[x0 + length, y_mid - 0.5 * width], [x0 + length, y_mid + 0.5 * width]])
    features.update(
        corridor_m=[round(width, 3), round(length, 3)],
        corridor_end="closed" if closed else "open",
        corridor_recesses_per_side=recesses,
    )
    return closed


def _open_area(walls, circles, rng, features) -> np.ndarray:
    """An L of two long walls, a free-standing wall and pillars; a loop near them."""
    a, b = rng.uniform(6.0, 20.0), rng.uniform(6.0, 20.0)
    walls += [[[0.0, 0.0], [a, 0.0]], [[0.0, 0.0], [0.0, b]]]
    sx, sy, sl = rng.uniform(3.0, a), rng.uniform(3.0, b), rng.uniform(1.0, 4.0)
    slant = rng.uniform(-math.pi, math.pi)
    walls.append([[sx, sy], [sx + sl * math.cos(slant), sy + sl * math.sin(slant)]])
    for _ in range(int(rng.integers(0, 5))):
        circles.append([rng.uniform(1.0, a), rng.uniform(1.0, b), rng.uniform(0.1, 0.4)])
    features.update(open_walls_m=[round(a, 3), round(b, 3)], free_wall_m=round(sl, 3))
    corners = [[1.5, 1.5], [0.6 * a, 1.5], [0.6 * a, 0.6 * b], [1.5, 0.6 * b], [1.5, 1.5]]
    return np.array(corners) + rng.uniform(-0.3, 0.3, (5, 2))


def _scatter(circles, walls, room, path, rng, features):
    """Pillars and box clutter in the room (width, depth), at least 0.8 m from the path."""
    lo, hi = np.array([0.3, 0.3]), np.array(room) - 0.3
    pillars = boxes = 0
    for _ in range(int(rng.integers(0, 6))):
        c = rng.uniform(lo, hi)
        r = rng.uniform(0.1, 0.4)
        if np.min(np.hypot(*(path - c).T)) > r + 0.8:
            circles.append([c[0], c[1], r])
            pillars += 1
    for _ in range(int(rng.integers(0, 4))):
        c, h = rng.uniform(lo, hi), rng.uniform(0.15, 0.5)
        if np.min(np.max(np.abs(path - c), axis=1)) > h + 0.8:
            corners = c + h * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]])
            walls += [[corners[i].tolist(), corners[i + 1].tolist()] for i in range(4)]
            boxes += 1
    features.update(pillars=pillars, boxes=boxes)


def _room_loop(width, depth, rng) -> np.ndarray:
    inset = rng.uniform(0.9, max(1.0, 0.4 * min(width, depth)))
    x0, y0, x1, y1 = inset, inset, width - inset, depth - inset
    loop = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]])
    if rng.random() < 0.5:
        loop = loop[::-1]
    return np.roll(loop[:-1], -int(rng.integers(4)), axis=0)[[0, 1, 2, 3, 0]]


def _inside(rng, width, depth, margin) -> list[float]:
    return [rng.uniform(margin, width - margin), rng.uniform(margin, depth - margin)]


def _legs(waypoints, speed, turn_rate, duration) -> tuple[np.ndarray, np.ndarray]:
    """Times and poses (heading along travel) of straight legs between waypoints at ``speed``
    with turns in place at ``turn_rate``, the waypoints repeated back and forth until the path
    lasts ``duration`` seconds."""
    points = np.asarray(waypoints, dtype=float)
    knots_t, knots = [0.0], []
    heading = math.atan2(*(points[1] - points[0])[::-1])
    knots.append([*points[0], heading])
    t, here, i, step = 0.0, points[0], 1, 1
    while t < duration:
        there = points[i]
        leg = there - here
        distance = float(np.hypot(*leg))
        if distance > 1e-9:
            new = math.atan2(leg[1], leg[0])
            turn = math.remainder(new - heading, 2 * math.pi)
            if abs(turn) > 1e-9:
                t += abs(turn) / turn_rate
                heading += turn
                knots_t.append(t)
                knots.append([*here, heading])
            t += distance / speed
            knots_t.append(t)
            knots.append([*there, heading])
            here = there
        if not 0 <= i + step < len(points):
            step = -step
        i += step
    times = np.arange(0.0, duration, 1.0 / SAMPLE_RATE)
    knots = np.array(knots)
    poses = np.column_stack([np.interp(times, knots_t, knots[:, k]) for k in range(3)])
    return times, poses


def _turned(points: np.ndarray, angle: float, shift: np.ndarray) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]]) + shift


def _turned_circles(circles: np.ndarray, angle: float, shift: np.ndarray) -> np.ndarray:
    if not len(circles):
        return circles
    return np.column_stack([_turned(circles[:, :2], angle, shift), circles[:, 2]])
