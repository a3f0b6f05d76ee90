"""Monte Carlo trials: one simulated run and its odometry (:class:`Trial`), grids of them,
their seeds, and running one (:func:`run_trial`).

A :class:`Trial` is plain data (a frozen dataclass: hashable, picklable): a scene, a
trajectory, a sensor, the range noise, 2D or 3D simulation, the update rate, the matcher and
its filter setting, the odometry settings, and the seed of every random draw. :func:`run_trial`
returns one row per estimated scan with the errors in x, y and heading (the thesis's chapter 4
quantities, anchored at the first pose, from :func:`ladar_core.evaluation.metrics.run_errors`).
:func:`trial_seeds` derives the seeds of a setting's trials from one root seed (see
:mod:`ladar_core.evaluation.experiments` for the scheme and the thesis's settings).
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import numbers
from collections.abc import Iterable, Mapping

import numpy as np
import pandas as pd

from ..checks import check_integer, check_real, expected
from ..frames import wrap_angle
from ..matchers import MATCHERS, REGISTRY, make_matcher
from ..navigation.odometry import OdometryConfig, run_odometry
from ..prep.filters import check_filter_setting
from ..sim.scene import Scene2D
from ..sim.scene3d import Scene3D, extrude
from ..sim.sensors import SensorModel, get_sensor
from ..sim.simulate import simulate_run, simulate_run_3d
from ..sim.trajectory import Trajectory2D, Trajectory3D
from ..vehicle import Flight
from .catalog import (
    named_trajectory,
    resolve_scene,
    resolve_sensor,
    scene_name,
    trajectory_name,
)
from .metrics import run_errors

__all__ = [
    "ERROR_COLUMNS",
    "THESIS_ODOMETRY",
    "Trial",
    "grid",
    "run_trial",
    "trial_seeds",
]


THESIS_ODOMETRY = OdometryConfig.for_matcher("thesis")
"""The thesis's odometry: each scan matched against the previous one, the search centred on zero
motion, no in-scan motion compensation (what ``matcher="thesis"`` uses by default)."""

ERROR_COLUMNS = ("ex", "ey", "epos", "eheading")
"""Error columns of a trial's frame: metres, metres, metres (``hypot(ex, ey)``), radians."""

_FILTERED_MATCHERS = tuple(n for n, s in REGISTRY.items() if s.takes_filter)  # thesis, histogram

_HASH_EXCLUDED = ("label", "replicate")  # columns only: they do not change the numbers


@dataclasses.dataclass(frozen=True)
class Trial:
    """One simulated run and its odometry (plain data: hashable, picklable).

    Attributes
    ----------
    scene : str or Scene2D or Scene3D
        A built-in name (``ant``, ``room100``, ``hallway``) or a scene; a Scene2D in 3D mode is
        extruded (floor 0, ceiling 3 m).
    trajectory : str or Trajectory2D or Trajectory3D or Flight
        A quadrotor profile (``profile1`` … ``profile4``), a built-in 2D trajectory
        (``ant-loop``, …), several of them joined by ``+`` (flown one after the other with 20 s
        transits where they do not join, :func:`ladar_core.sim.trajectory.concatenate`), or a
        trajectory object. 3D mode needs 3D trajectories (the profiles).
    sensor : str or SensorModel
        Default the thesis's LD-OEM 1000 (10 Hz, 0.5 deg).
    noise : float
        Range noise 1σ, metres.
    mode : {"2d", "3d"}
        ``2d``: :func:`~ladar_core.sim.simulate.simulate_run` on the trajectory's x, y and yaw;
        ``3d``: :func:`~ladar_core.sim.simulate.simulate_run_3d` with its attitude.
    rate : float, optional
        Update rate of the odometry, Hz (scans chosen by time stamp from the scanner's); default
        the scanner's rate.
    filter_setting : int
        The thesis's moving-average filter length, points (0: none); handed to the ``thesis``
        and ``histogram`` matchers (the others take none).
    matcher : str
        :data:`ladar_core.matchers.MATCHERS`.
    matcher_settings : mapping or tuple of (name, value) pairs
        Further settings of the matcher's config (stored sorted, as pairs).
    odometry : OdometryConfig, optional
        Without ``stride`` or ``rate`` (use ``Trial.rate``). Default: :data:`THESIS_ODOMETRY`
        for the ``thesis`` matcher, ``OdometryConfig()`` for the others.
    level : bool
        Level every scan with the true roll and pitch before matching (an ideal INS; 3D only).
    in_scan_motion : bool
        Each beam from the pose at its own time (True, as a real scanner) or every beam of a scan
        from the pose at its first beam (False: a snapshot scan, as the thesis's simulation
        appears to have drawn them — see chapter 4).
    duration : float, optional
        Fly only the first ``duration`` seconds of the trajectory (quick runs, tests).
    seed : int, optional
        Seed of the run's generator; needed when ``noise > 0``. :func:`sweep` sets it.
    label : str
        Free text carried into the frame (not part of the cache key or of the seeds).
    replicate : int
        Index of the trial within its setting (:func:`sweep` sets it; a column only).

    Raises
    ------
    ValueError
        On an unknown scene, trajectory, sensor or matcher, bad matcher settings, a negative or
        non-finite noise, a rate above the scanner's, and settings that do not go together.
    """

    scene: str | Scene2D | Scene3D = "ant"
    trajectory: str | Trajectory2D | Trajectory3D | Flight = "profile1"
    sensor: str | SensorModel = "ld-oem-1000"
    noise: float = 0.02
    mode: str = "2d"
    rate: float | None = None
    filter_setting: int = 0
    matcher: str = "thesis"
    matcher_settings: Mapping | tuple = ()
    odometry: OdometryConfig | None = None
    level: bool = False
    in_scan_motion: bool = True
    duration: float | None = None
    seed: int | None = None
    label: str = ""
    replicate: int = 0

    def __post_init__(self):
        def put(name, value):
            object.__setattr__(self, name, value)

        mode = str(self.mode).strip().lower()
        if mode not in ("2d", "3d"):
            raise expected("Trial.mode", "one of '2d', '3d'", self.mode)
        put("mode", mode)
        if isinstance(self.scene, str):
            put("scene", scene_name(self.scene))
        elif isinstance(self.scene, Scene3D):
            if mode == "2d":
                raise ValueError("a Scene3D needs mode='3d' (give the Scene2D for 2D runs)")
        elif not isinstance(self.scene, Scene2D):
            raise ValueError(f"Expected a scene name, Scene2D or Scene3D, got {self.scene!r}")
        self._check_trajectory(mode)
        if isinstance(self.sensor, str):
            sensor = resolve_sensor(self.sensor, files=False)
            put("sensor", sensor.name)
        elif isinstance(self.sensor, SensorModel):
            sensor = self.sensor
        else:
            raise ValueError(f"Expected a sensor name or SensorModel, got {self.sensor!r}")
        put("noise", check_real(self.noise, "Trial.noise", low=0.0))
        rate = float(sensor.scan_rate) if self.rate is None else check_real(self.rate, "Trial.rate")
        if not 0 < rate <= sensor.scan_rate + 1e-9:
            raise expected(
                "Trial.rate",
                f"an update rate in (0, {sensor.scan_rate:g}] Hz for {sensor.name} "
                f"(it scans at {sensor.scan_rate:g} Hz)",
                self.rate,
            )
        put("rate", rate)
        if self.duration is not None:
            put("duration", check_real(self.duration, "Trial.duration", low=0.0, low_open=True))
        if self.seed is not None:
            put("seed", check_integer(self.seed, "Trial.seed", low=0))
        if self.level and mode != "3d":
            raise ValueError("level=True levels tilted scans: it needs mode='3d'")
        self._check_matcher()

    def _check_trajectory(self, mode: str) -> None:
        traj = self.trajectory
        if isinstance(traj, str):
            object.__setattr__(self, "trajectory", trajectory_name(traj, mode))
        elif isinstance(traj, Flight | Trajectory3D):
            pass
        elif isinstance(traj, Trajectory2D):
            if mode == "3d":
                raise ValueError("mode='3d' needs a Trajectory3D or Flight, got a Trajectory2D")
        else:
            raise ValueError(f"Expected a trajectory name or object, got {traj!r}")

    def _check_matcher(self) -> None:
        name = str(self.matcher).strip().lower()
        if name not in MATCHERS:
            raise ValueError(
                f"unknown matcher {self.matcher!r}; known matchers: {', '.join(MATCHERS)}"
            )
        object.__setattr__(self, "matcher", name)
        settings = self.matcher_settings
        pairs = tuple(sorted(settings.items() if isinstance(settings, Mapping) else settings))
        if any(not (isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str)) for p in pairs):
            raise ValueError(f"Expected matcher settings as a mapping, got {settings!r}")
        object.__setattr__(self, "matcher_settings", pairs)
        if "filter_setting" in dict(pairs):
            raise ValueError("give the filter as Trial.filter_setting, not in matcher_settings")
        object.__setattr__(
            self,
            "filter_setting",
            check_filter_setting(self.filter_setting, "Trial.filter_setting"),
        )
        if name not in _FILTERED_MATCHERS and self.filter_setting:
            raise ValueError(f"matcher {name!r} takes no filter setting")
        if not name.startswith("icp"):  # building ICP would import Open3D
            try:
                self.make_matcher()
            except (TypeError, ValueError) as exc:
                raise ValueError(f"bad settings for matcher {name!r}: {exc}") from None
        config = self.odometry
        if config is not None:
            if not isinstance(config, OdometryConfig):
                raise ValueError(f"Expected an OdometryConfig, got {config!r}")
            if config.rate is not None or config.stride is not None:
                raise ValueError("give the update rate as Trial.rate, not in the OdometryConfig")

    @property
    def setting(self) -> Trial:
        """This trial without its seed, label and replicate: what a sweep varies over."""
        return dataclasses.replace(self, seed=None, label="", replicate=0)

    def make_matcher(self):
        """The matcher, with the filter setting and the other settings."""
        settings = dict(self.matcher_settings)
        if self.matcher in _FILTERED_MATCHERS:
            settings["filter_setting"] = self.filter_setting
        return make_matcher(self.matcher, **settings)

    def odometry_config(self) -> OdometryConfig:
        """The odometry settings with the update rate."""
        base = self.odometry
        if base is None:
            base = OdometryConfig.for_matcher(self.matcher)
        return dataclasses.replace(base, rate=self.rate)

    def sensor_model(self) -> SensorModel:
        return self.sensor if isinstance(self.sensor, SensorModel) else get_sensor(self.sensor)

    @property
    def scene_name(self) -> str:
        return self.scene if isinstance(self.scene, str) else self.scene.name

    @property
    def trajectory_name(self) -> str:
        return self.trajectory if isinstance(self.trajectory, str) else self.trajectory.name


def grid(base: Trial | None = None, **axes) -> list[Trial]:
    """Trials for every combination of the given values (the last axis varies fastest).

    Parameters
    ----------
    base : Trial, optional
        The fields not varied; default ``Trial()``.
    **axes : sequence
        A field name and its values, e.g. ``rate=[10, 5, 1]``.

    Returns
    -------
    list of Trial

    Raises
    ------
    ValueError
        On an unknown field, an empty list of values, or a bad combination.
    """
    base = Trial() if base is None else base
    names = {f.name for f in dataclasses.fields(Trial)}
    for key, values in axes.items():
        if key not in names:
            raise ValueError(f"unknown Trial field {key!r}; fields: {', '.join(sorted(names))}")
        if isinstance(values, str) or not isinstance(values, Iterable):
            raise ValueError(f"Expected a list of values for {key!r}, got {values!r}")
    combos = itertools.product(*(list(v) for v in axes.values()))
    trials = [dataclasses.replace(base, **dict(zip(axes, c, strict=True))) for c in combos]
    if not trials:
        raise ValueError("Expected at least one value on every axis of the grid")
    return trials


# --- hashing and seeds ------------------------------------------------------------------------


def _canonical(value):
    """A JSON-able, order-independent description of a value (arrays by their contents)."""
    if isinstance(value, np.ndarray):
        data = np.ascontiguousarray(value)
        digest = hashlib.sha256(data.tobytes()).hexdigest()
        return {"array": [str(data.dtype), list(data.shape), digest]}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: _canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"type": type(value).__qualname__, **fields}
    if isinstance(value, bool | str) or value is None:
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, list | tuple):
        return [_canonical(v) for v in value]
    raise TypeError(f"cannot hash a {type(value).__name__} in a trial")


def _digest(trial: Trial) -> str:
    fields = {
        f.name: _canonical(getattr(trial, f.name))
        for f in dataclasses.fields(trial)
        if f.name not in _HASH_EXCLUDED
    }
    if isinstance(trial.trajectory, Flight):
        fields["trajectory"] = _canonical(trial.trajectory.trajectory)
    text = json.dumps(fields, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def trial_seeds(setting: Trial, n: int, root_seed: int, *, common_seeds: bool = False) -> list[int]:
    """The seeds of trials ``0 .. n-1`` of a setting (see the module docstring).

    Returns
    -------
    list of int
        63-bit seeds (they fit an int64 column) for :func:`numpy.random.default_rng`.
    """
    if not isinstance(root_seed, numbers.Integral) or root_seed < 0:
        raise ValueError(f"Expected a non-negative integer root seed, got {root_seed!r}")
    words = (
        ()
        if common_seeds
        else tuple(
            int(w) for w in np.frombuffer(bytes.fromhex(_digest(setting.setting)[:32]), np.uint32)
        )
    )
    seeds = []
    for i in range(n):
        sequence = np.random.SeedSequence(int(root_seed), spawn_key=(*words, i))
        seeds.append(int(sequence.generate_state(1, np.uint64)[0]) >> 1)
    return seeds


# --- one trial --------------------------------------------------------------------------------


def _truncated(traj, duration: float | None):
    if duration is None or traj.start + duration >= traj.end:
        return traj
    keep = traj.times <= traj.start + duration + 1e-9
    if isinstance(traj, Trajectory3D):
        return Trajectory3D(
            traj.times[keep], traj.positions[keep], traj.attitudes[keep], name=traj.name
        )
    return Trajectory2D(traj.times[keep], traj.poses[keep], name=traj.name)


def _simulate(trial: Trial, rng):
    sensor = trial.sensor_model()
    traj = trial.trajectory
    if isinstance(traj, str):
        traj = named_trajectory(traj)
    elif isinstance(traj, Flight):
        traj = traj.trajectory
    traj = _truncated(traj, trial.duration)
    if trial.mode == "3d":
        scene = trial.scene
        if isinstance(scene, str):
            scene = resolve_scene(scene, files=False)
        if isinstance(scene, Scene2D):
            scene = extrude(scene)
        run = simulate_run_3d(
            scene,
            traj,
            sensor,
            noise_sigma=trial.noise,
            rng=rng,
            in_scan_motion=trial.in_scan_motion,
        )
        return run.scans, run.truth.to_2d(), traj
    scene = resolve_scene(trial.scene, files=False) if isinstance(trial.scene, str) else trial.scene
    planar = traj.to_2d() if isinstance(traj, Trajectory3D) else traj
    run = simulate_run(
        scene, planar, sensor, noise_sigma=trial.noise, rng=rng, in_scan_motion=trial.in_scan_motion
    )
    return run.scans, run.truth, None


def _describe(trial: Trial) -> dict:
    odometry = trial.odometry_config()
    default = OdometryConfig.for_matcher(trial.matcher)
    changed = [
        f"{f.name}={getattr(odometry, f.name)!r}"
        for f in dataclasses.fields(OdometryConfig)
        if f.name != "rate" and getattr(odometry, f.name) != getattr(default, f.name)
    ]
    return {
        "setting": _digest(trial.setting)[:12],
        "trial": _digest(trial)[:12],
        "label": trial.label,
        "replicate": trial.replicate,
        "scene": trial.scene_name,
        "trajectory": trial.trajectory_name,
        "sensor": trial.sensor if isinstance(trial.sensor, str) else trial.sensor.name,
        "noise": trial.noise,
        "mode": trial.mode,
        "rate": trial.rate,
        "filter_setting": trial.filter_setting,
        "matcher": trial.matcher,
        "matcher_settings": ",".join(f"{k}={v!r}" for k, v in trial.matcher_settings),
        "odometry": ",".join(changed),
        "level": trial.level,
        "in_scan_motion": trial.in_scan_motion,
        "seed": -1 if trial.seed is None else trial.seed,
    }


def run_trial(trial: Trial) -> pd.DataFrame:
    """Simulate one run, estimate its poses and compare them with the truth.

    Parameters
    ----------
    trial : Trial

    Returns
    -------
    pandas.DataFrame
        One row per estimated scan (the scans used at the trial's rate), in time order. Columns:
        the trial's description (``setting`` and ``trial``: 12-hex-digit hashes of the setting
        and of the trial; ``label``, ``replicate``, ``scene``, ``trajectory``, ``sensor``,
        ``noise`` (m), ``mode``, ``rate`` (Hz), ``filter_setting``, ``matcher``,
        ``matcher_settings`` and ``odometry`` (the non-default settings as ``name=value``
        text), ``level``, ``in_scan_motion``, ``seed`` (-1: none)); ``scan`` (index
        in the simulated sequence), ``time`` (s since the first scan); the true and the
        estimated pose ``x_true, y_true, heading_true, x_est, y_est, heading_est`` (m, rad), both
        relative to their first pose; the errors ``ex, ey`` (m), ``epos = hypot(ex, ey)`` (m),
        ``eheading`` (rad, wrapped): estimate minus truth in the frame of the first pose;
        ``usable`` (the pose came from a usable match; else it was predicted) and ``degenerate``
        (a usable match flagged degenerate along an axis).

    Raises
    ------
    ValueError
        When the trial has noise but no seed, or the run cannot be simulated (a trajectory
        leaving the scene, shorter than one scan).
    """
    if not isinstance(trial, Trial):
        raise ValueError(f"Expected a Trial, got {type(trial).__name__}")
    if trial.noise > 0 and trial.seed is None:
        raise ValueError("a trial with range noise needs a seed (sweep() derives them)")
    rng = np.random.default_rng(trial.seed) if trial.seed is not None else None
    scans, truth, flight = _simulate(trial, rng)
    ins = flight if trial.level else None
    result = run_odometry(scans, trial.make_matcher(), trial.odometry_config(), ins=ins)
    errors = run_errors(result.times, result.poses, truth.times, truth.poses)
    error = errors.error
    estimate = result.poses
    columns = {
        "scan": result.indices,
        "time": np.round(result.times - result.times[0], 9),
        "x_true": estimate[:, 0] - error[:, 0],
        "y_true": estimate[:, 1] - error[:, 1],
        "heading_true": wrap_angle(estimate[:, 2] - error[:, 2]),
        "x_est": estimate[:, 0],
        "y_est": estimate[:, 1],
        "heading_est": estimate[:, 2],
        "ex": error[:, 0],
        "ey": error[:, 1],
        "epos": np.hypot(error[:, 0], error[:, 1]),
        "eheading": error[:, 2],
        "usable": result.usable,
        "degenerate": np.array(
            [r is not None and r.usable and r.degenerate for r in result.results], dtype=bool
        ),
    }
    frame = pd.DataFrame(columns)
    for i, (key, value) in enumerate(_describe(trial).items()):
        frame.insert(i, key, value)
    return frame
