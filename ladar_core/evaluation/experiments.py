"""Monte Carlo trials and sweeps: simulated flights, laser odometry, and its errors as tidy frames.

A :class:`Trial` is one simulated run and its odometry: a scene, a trajectory, a sensor, the
range noise, 2D or 3D simulation, the update rate, the matcher and its filter setting, the
odometry settings, and the seed of every random draw. :func:`run_trial` returns one row per
estimated scan with the errors in x, y and heading (the thesis's chapter 4 quantities, anchored at
the first pose, from :func:`ladar_core.evaluation.metrics.run_errors`). :func:`sweep` runs many
trials per
setting (the thesis: 25) on any :class:`concurrent.futures.Executor`, seeded from one root seed,
with a progress bar and an on-disk cache; :func:`summarize` and :func:`final_errors` give the mean
and σ over trials along the run and at its end, :func:`heading_failures` the trials whose heading
error jumped by a wrongly picked quarter or half turn, and :func:`in_navigation_frame` turns the
errors from the first pose's frame into the navigation frame (the room's axes, as the thesis's
figures give them). :func:`sweeps` runs several sweeps with their own trial counts side by side
on one executor.

The thesis's settings
---------------------
==========================  ============================================================
thesis                      ``Trial`` fields
==========================  ============================================================
Profile 1 … 4               ``trajectory="profile1"`` … ``"profile4"``
extended run P1+P3+P1+P3    ``trajectory="profile1+profile3+profile1+profile3"`` (236 s:
                            20 s transits, see :func:`ladar_core.sim.trajectory.concatenate`)
noise 0, 2, 3.8, 4 cm       ``noise=0.0, 0.02, 0.038, 0.04`` (metres, 1σ)
update rate 10, 5, 1 Hz     ``rate=10, 5, 1`` (scans chosen from the 10 Hz scanner by
                            :func:`ladar_core.navigation.odometry.select_scans`)
filter setting 0–20         ``filter_setting=…``
2D / 3D                     ``mode="2d"`` (the level flight, x, y and yaw) / ``mode="3d"``
                            (the quadrotor's attitude tilts the scan; scene extruded 3 m)
thesis-exact estimator      ``matcher="thesis"`` (odometry: previous scan, no prediction,
                            no deskewing, :data:`THESIS_ODOMETRY`)
improved estimator          ``matcher="histogram"`` (odometry defaults: keyframes,
                            prediction, deskewing)
==========================  ============================================================

For example, Fig 4.3 (rates on Profile 1) and its improved counterpart::

    trials = grid(Trial(trajectory="profile1", noise=0.02, filter_setting=10),
                  rate=[10, 5, 1], matcher=["thesis", "histogram"])
    frame = sweep(trials, trials_per_setting=25, root_seed=SEED, cache_dir=CACHE)
    bands = summarize(frame, by=["matcher", "rate"])      # mean and σ at each time
    finals = final_errors(frame, by=["matcher", "rate"])  # per trial and over trials

Seeds
-----
Trial ``i`` of a setting gets the seed drawn from
``numpy.random.SeedSequence(root_seed, spawn_key=(*setting_words, i))``, where the setting words
come from a hash of the setting's parameters: a trial's numbers depend only on the root seed,
its setting and its index, never on the executor, the number of workers, the order of the
settings or what else is in the sweep. ``common_seeds=True`` drops the setting from the key, so
that trial ``i`` of every setting sees the same noise draws (common random numbers: differences
between settings are then not blurred by different noise; the thesis's trials were independent).

Executors and Dask
------------------
``executor=None`` runs the trials one after the other in this process. Any
:class:`concurrent.futures.Executor` works, for instance
``concurrent.futures.ProcessPoolExecutor(2)``, or a Dask cluster through its executor::

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")        # or Client(LocalCluster(n_workers=2))
    frame = sweep(trials, root_seed=1, executor=client.get_executor())

The workers need ``ladar_core`` installed (the same version: see the cache key below); trials
are plain frozen dataclasses and the work is the module-level :func:`run_trial`, so both pickle.
Each worker process pays once for replaying the quadrotor profiles (about 5 s).

Cache
-----
With a cache directory (default ``build/cache/experiments`` in the source tree; ``cache_dir=False``
for none), each trial's frame is stored as ``<key>.pkl`` (pandas pickle: pyarrow is not a
dependency) and reused by later sweeps. The key is a SHA-256 of the trial's parameters (scene and
trajectory objects by their contents), ``ladar_core.__version__`` and a hash of the package's
sources and profile command files, so that any change of the code invalidates the cache
(:func:`cache_key`). The parent process reads and writes the cache (workers need no shared disk);
files are written to a temporary name and renamed, so concurrent sweeps never see half a file.
"""

from __future__ import annotations

import collections
import concurrent.futures
import dataclasses
import functools
import hashlib
import itertools
import json
import math
import numbers
import os
import sys
import tempfile
import time
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from .. import __version__
from ..checks import check_integer, check_real, expected
from ..frames import compose, wrap_angle
from ..matchers import MATCHERS, REGISTRY, make_matcher
from ..navigation.odometry import OdometryConfig, run_odometry
from ..prep.filters import check_filter_setting
from ..sim.scene import Scene2D
from ..sim.scene3d import Scene3D, extrude
from ..sim.sensors import SensorModel, get_sensor
from ..sim.simulate import simulate_run, simulate_run_3d
from ..sim.trajectory import Trajectory2D, Trajectory3D
from ..vehicle import PROFILE_NAMES, Flight, profile_file
from .catalog import (
    named_trajectory,
    resolve_scene,
    resolve_sensor,
    scene_name,
    trajectory_name,
)
from .metrics import run_errors

__all__ = [
    "DEFAULT_CACHE_DIR",
    "ERROR_COLUMNS",
    "THESIS_ODOMETRY",
    "Trial",
    "cache_key",
    "final_errors",
    "grid",
    "heading_failures",
    "in_navigation_frame",
    "run_trial",
    "summarize",
    "sweep",
    "sweeps",
    "trial_seeds",
]

THESIS_ODOMETRY = OdometryConfig.for_matcher("thesis")
"""The thesis's odometry: each scan matched against the previous one, the search centred on zero
motion, no in-scan motion compensation (what ``matcher="thesis"`` uses by default)."""

DEFAULT_CACHE_DIR = Path(__file__).resolve().parent.parent / "build" / "cache" / "experiments"

ERROR_COLUMNS = ("ex", "ey", "epos", "eheading")
"""Error columns of a trial's frame: metres, metres, metres (``hypot(ex, ey)``), radians."""

_FILTERED_MATCHERS = tuple(n for n, s in REGISTRY.items() if s.takes_filter)  # thesis, histogram
_HASH_EXCLUDED = ("label", "replicate")  # columns only: they do not change the numbers
_PACKAGE_DIR = Path(__file__).resolve().parent.parent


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


@functools.lru_cache(maxsize=1)
def _source_hash() -> str:
    """SHA-256 of the package's Python sources and the profile command files."""
    digest = hashlib.sha256()
    files = sorted(_PACKAGE_DIR.rglob("*.py")) + [profile_file(n) for n in sorted(PROFILE_NAMES)]
    for path in files:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_key(trial: Trial) -> str:
    """The cache key of a trial: SHA-256 (hex) of its parameters (seed included; label and
    replicate not), ``ladar_core.__version__`` and the hash of the package sources."""
    text = f"{_digest(trial)}:{__version__}:{_source_hash()}"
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


# --- sweeps -----------------------------------------------------------------------------------


def _as_trials(trials) -> list[Trial]:
    if isinstance(trials, Trial):
        return [trials]
    if isinstance(trials, Mapping):
        return grid(**trials)
    if isinstance(trials, str) or not isinstance(trials, Iterable):
        raise ValueError(f"Expected a Trial, a list of trials or a grid mapping, got {trials!r}")
    out = list(trials)
    for t in out:
        if not isinstance(t, Trial):
            raise ValueError(f"Expected Trial objects, got a {type(t).__name__}")
    if not out:
        raise ValueError("Expected at least one trial setting, got none")
    return out


def _cache_path(cache_dir, key: str) -> Path | None:
    return None if cache_dir is None else Path(cache_dir) / f"{key}.pkl"


def _load(path: Path | None) -> pd.DataFrame | None:
    if path is None or not path.is_file():
        return None
    try:
        return pd.read_pickle(path)
    except Exception:  # a file from another pandas version, or damaged: compute it again
        return None


def _store(path: Path, frame: pd.DataFrame) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            frame.to_pickle(handle)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _progress_bar(total: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(
        total=total,
        disable=not enabled,
        file=sys.stderr,
        desc="trials",
        unit="trial",
        mininterval=1.0,
    )


def sweep(
    trials,
    *,
    trials_per_setting: int = 25,
    root_seed: int,
    executor: concurrent.futures.Executor | None = None,
    progress: bool = True,
    cache_dir=None,
    common_seeds: bool = False,
) -> pd.DataFrame:
    """Run Monte Carlo trials of each setting and gather their frames.

    Parameters
    ----------
    trials : Trial or sequence of Trial or mapping
        The settings (without seeds); a mapping is a :func:`grid` over ``Trial()``.
    trials_per_setting : int
        Trials of each setting (the thesis: 25), replicates ``0 .. n-1``.
    root_seed : int
        Every trial's seed derives from it (see the module docstring).
    executor : concurrent.futures.Executor, optional
        Where trials run (a process pool, ``dask.distributed.Client.get_executor()``); None:
        serially in this process.
    progress : bool
        A progress bar on stderr.
    cache_dir : str or os.PathLike or None or False
        Cache directory; None: :data:`DEFAULT_CACHE_DIR`; False: no cache.
    common_seeds : bool
        Give trial ``i`` of every setting the same seed (common random numbers).

    Returns
    -------
    pandas.DataFrame
        The frames of :func:`run_trial`, settings in the given order and replicates in order
        within each, with a fresh index. ``frame.attrs`` holds ``trials``, ``computed`` (trials
        run), ``cached`` (trials read from the cache) and ``seconds`` (wall time).

    Raises
    ------
    ValueError
        On bad settings (before any trial runs), a trial setting that already has a seed, or a
        bad count or root seed.
    """
    start = time.perf_counter()
    settings = _as_trials(trials)
    if not isinstance(trials_per_setting, numbers.Integral) or trials_per_setting < 1:
        raise ValueError(f"Expected trials_per_setting >= 1, got {trials_per_setting!r}")
    for s in settings:
        if s.seed is not None:
            raise ValueError(
                "sweep() derives the seeds from root_seed: give settings without a seed "
                f"(got seed={s.seed} in {s.label or s.trajectory_name!r})"
            )
    expanded = []
    for s in settings:
        seeds = trial_seeds(s, trials_per_setting, root_seed, common_seeds=common_seeds)
        expanded += [dataclasses.replace(s, seed=seed, replicate=i) for i, seed in enumerate(seeds)]
    if cache_dir is None:
        cache_dir = DEFAULT_CACHE_DIR
    elif cache_dir is False:
        cache_dir = None
    keys = [cache_key(t) for t in expanded]
    frames: dict[str, pd.DataFrame] = {}
    for key in dict.fromkeys(keys):
        hit = _load(_cache_path(cache_dir, key))
        if hit is not None:
            frames[key] = hit
    cached = len(frames)
    todo = {key: t for key, t in zip(keys, expanded, strict=True) if key not in frames}
    with _progress_bar(len(expanded), progress) as bar:
        bar.update(len(expanded) - len(todo))
        copies = collections.Counter(keys)

        def finish(key: str, frame: pd.DataFrame):
            frames[key] = frame
            path = _cache_path(cache_dir, key)
            if path is not None:
                _store(path, frame)
            bar.update(copies[key])

        if executor is None:
            for key, t in todo.items():
                finish(key, run_trial(t))
        else:
            futures = {executor.submit(run_trial, t): key for key, t in todo.items()}
            try:
                for future in concurrent.futures.as_completed(futures):
                    finish(futures[future], future.result())
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
    parts = []
    for key, t in zip(keys, expanded, strict=True):
        frame = frames[key]
        if frame["label"].iat[0] != t.label or frame["replicate"].iat[0] != t.replicate:
            frame = frame.assign(label=t.label, replicate=t.replicate)
        parts.append(frame)
    out = pd.concat(parts, ignore_index=True)
    out.attrs = {
        "trials": len(expanded),
        "computed": len(todo),
        "cached": cached,
        "seconds": time.perf_counter() - start,
    }
    return out


def sweeps(
    groups,
    *,
    root_seed: int,
    executor: concurrent.futures.Executor | None = None,
    progress: bool = True,
    cache_dir=None,
    common_seeds: bool = False,
) -> pd.DataFrame:
    """Several sweeps, each with its own number of trials, run side by side on one executor.

    A chapter often runs the thesis-exact matcher 25 times per setting, a costlier matcher fewer
    times, and noise-free settings once. One :func:`sweep` after the other leaves workers idle at
    the end of each; here every group's trials are handed to the executor at once (each group's
    :func:`sweep` runs in a thread of this process and submits to the shared executor). Each
    group's numbers are those :func:`sweep` gives it alone.

    Parameters
    ----------
    groups : sequence of (trials, trials_per_setting)
        The settings of each group (as :func:`sweep` takes them) and its count of trials.
    root_seed, executor, progress, cache_dir, common_seeds
        As :func:`sweep`; with ``executor=None`` the groups run one after the other.

    Returns
    -------
    pandas.DataFrame
        The groups' frames in the given order. ``frame.attrs`` holds the sums of ``trials``,
        ``computed`` and ``cached`` and the wall time ``seconds`` of the whole.

    Raises
    ------
    ValueError
        On an empty list of groups, a group that is not a (trials, count) pair, or anything
        :func:`sweep` refuses (before any trial runs).
    """
    start = time.perf_counter()
    groups = list(groups)
    if not groups:
        raise ValueError("Expected at least one (trials, trials_per_setting) group, got none")
    for group in groups:
        pair = isinstance(group, tuple | list) and len(group) == 2
        if not (pair and isinstance(group[1], numbers.Integral)):
            raise ValueError(f"Expected (trials, trials_per_setting) pairs, got {group!r}")
    checked = [(_as_trials(trials), n) for trials, n in groups]
    kwargs = {
        "root_seed": root_seed,
        "executor": executor,
        "progress": progress,
        "cache_dir": cache_dir,
        "common_seeds": common_seeds,
    }
    for settings, n in checked:  # refuse bad counts, seeds or root seeds before any work
        if not isinstance(n, numbers.Integral) or n < 1:
            raise ValueError(f"Expected trials_per_setting >= 1, got {n!r}")
        trial_seeds(settings[0].setting, 1, root_seed, common_seeds=common_seeds)
        if any(s.seed is not None for s in settings):
            raise ValueError("sweeps() derives the seeds from root_seed: give settings without one")
    if executor is None:
        parts = [sweep(settings, trials_per_setting=n, **kwargs) for settings, n in checked]
    else:
        with concurrent.futures.ThreadPoolExecutor(len(checked)) as launcher:
            jobs = [
                launcher.submit(sweep, settings, trials_per_setting=n, **kwargs)
                for settings, n in checked
            ]
            parts = [job.result() for job in jobs]
    out = pd.concat(parts, ignore_index=True)
    out.attrs = {
        key: int(sum(part.attrs[key] for part in parts)) for key in ("trials", "computed", "cached")
    }
    out.attrs["seconds"] = time.perf_counter() - start
    return out


# --- statistics -------------------------------------------------------------------------------


def _check_by(frame: pd.DataFrame, by) -> list[str]:
    by = [by] if isinstance(by, str) else list(by)
    missing = [c for c in [*by, "time", "replicate", *ERROR_COLUMNS] if c not in frame.columns]
    if missing:
        raise ValueError(f"frame lacks the columns {missing} (expected a sweep or run_trial frame)")
    if frame.empty:
        raise ValueError("Expected a frame with rows, got an empty one")
    return by


def summarize(frame: pd.DataFrame, by=()) -> pd.DataFrame:
    """Mean and σ of the errors over trials at each time (the thesis's Fig 4.3–4.13 curves).

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep`.
    by : str or sequence of str
        Columns that tell settings apart (e.g. ``["matcher", "rate"]``).

    Returns
    -------
    pandas.DataFrame
        One row per setting and time: ``by`` columns, ``time`` (s), ``trials`` (count), and
        ``<e>_mean``, ``<e>_std`` for ``e`` in :data:`ERROR_COLUMNS` (m, m, m, rad), plus
        ``usable_share`` (share of trials whose pose at that time came from a usable match).
        σ is the sample standard deviation (ddof 1; NaN for a single trial).
    """
    by = _check_by(frame, by)
    grouped = frame.groupby([*by, "time"], sort=True, dropna=False)
    stats = grouped[list(ERROR_COLUMNS)].agg(["mean", "std"])
    stats.columns = [f"{c}_{s}" for c, s in stats.columns]
    stats.insert(0, "trials", grouped.size())
    stats["usable_share"] = grouped["usable"].mean()
    return stats.reset_index()


def final_errors(frame: pd.DataFrame, by=()) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Errors at the end of each trial, and their statistics over trials.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep`.
    by : str or sequence of str
        Columns that tell settings apart.

    Returns
    -------
    per_trial : pandas.DataFrame
        One row per trial: ``by``, ``replicate``, ``seed``, ``duration_min`` (minutes from the
        first to the last estimated scan), the final ``ex, ey, epos, eheading`` (m, rad),
        ``unusable`` (count of unusable matches), and the growth per minute
        ``ex_per_min = |ex| / duration_min`` and likewise ``ey``, ``epos``, ``eheading``.
    over_trials : pandas.DataFrame
        One row per setting: ``by``, ``trials``, ``duration_min``, mean and σ (ddof 1) of the
        final errors (``ex_mean``, ``ex_std``, …; signed, so that a bias shows), the mean
        absolute final errors (``ex_abs_mean``, …), and the growth per minute: the mean of the
        per-trial growth (``ex_per_min_mean``, …) and the growth of the spread,
        ``ex_std_per_min = ex_std / duration_min`` (the thesis's "±15 cm per minute").
    """
    by = _check_by(frame, by)
    keys = [*by, "replicate", "seed"] if "seed" in frame.columns else [*by, "replicate"]
    ordered = frame.sort_values("time", kind="stable")
    grouped = ordered.groupby(keys, sort=True, dropna=False)
    last = grouped[list(ERROR_COLUMNS)].last()
    span = grouped["time"].agg(lambda t: (t.max() - t.min()) / 60.0)
    per_trial = last.copy()
    per_trial.insert(0, "duration_min", span)
    per_trial["unusable"] = grouped["usable"].agg(lambda u: int((~u.astype(bool)).sum()))
    with np.errstate(divide="ignore", invalid="ignore"):
        for c in ERROR_COLUMNS:
            per_trial[f"{c}_per_min"] = last[c].abs() / span
    per_trial = per_trial.reset_index()
    group_keys = by if by else None
    rows = per_trial.groupby(by, sort=True, dropna=False) if group_keys else [((), per_trial)]
    records = []
    for key, part in rows:
        key = key if isinstance(key, tuple) else (key,)
        record = dict(zip(by, key, strict=True))
        minutes = float(part["duration_min"].mean())
        record["trials"] = len(part)
        record["duration_min"] = minutes
        for c in ERROR_COLUMNS:
            std = float(part[c].std())
            record[f"{c}_mean"] = float(part[c].mean())
            record[f"{c}_std"] = std
            record[f"{c}_abs_mean"] = float(part[c].abs().mean())
            record[f"{c}_per_min_mean"] = float(part[f"{c}_per_min"].mean())
            record[f"{c}_std_per_min"] = std / minutes if minutes > 0 else math.nan
        records.append(record)
    return per_trial, pd.DataFrame.from_records(records)


def heading_failures(frame: pd.DataFrame, by=(), *, threshold_deg: float = 45.0) -> pd.DataFrame:
    """Trials whose heading error jumped between two scans (a wrongly picked turn).

    The thesis-exact matcher searches every rotation; where a scene looks alike turned by
    180 deg (a hallway) or 90 deg (a rectangular room) it may pick the wrong turn, and the run's
    heading error jumps by that much and stays. Such trials make the mean and σ over trials
    meaningless; this finds them.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep`.
    by : str or sequence of str
        Columns that tell settings apart.
    threshold_deg : float
        A trial fails at the first scan whose heading error differs from the previous scan's by
        more than this (wrapped, degrees).

    Returns
    -------
    pandas.DataFrame
        One row per trial: ``by``, ``replicate``, ``seed`` (when the frame has it), ``failed``
        (bool), ``first_time`` (s: the first scan past the threshold; NaN when none) and
        ``max_jump_deg`` (the largest change of the heading error between two scans, degrees).

    Raises
    ------
    ValueError
        On missing columns, an empty frame or a threshold outside (0, 180).
    """
    by = _check_by(frame, by)
    if not (isinstance(threshold_deg, numbers.Real) and 0 < threshold_deg < 180):
        raise ValueError(f"Expected threshold_deg in (0, 180) degrees, got {threshold_deg!r}")
    keys = [*by, "replicate", "seed"] if "seed" in frame.columns else [*by, "replicate"]
    ordered = frame.sort_values([*keys, "time"], kind="stable")
    step = ordered.groupby(keys, sort=False, dropna=False)["eheading"].diff().to_numpy()
    jump = np.degrees(np.abs(wrap_angle(np.nan_to_num(step))))
    past = jump > threshold_deg
    work = ordered[keys].assign(
        jump=jump, past=past, past_time=np.where(past, ordered["time"], np.inf)
    )
    grouped = work.groupby(keys, sort=True, dropna=False)
    out = pd.DataFrame(
        {
            "failed": grouped["past"].any(),
            "first_time": grouped["past_time"].min().replace(np.inf, np.nan),
            "max_jump_deg": grouped["jump"].max(),
        }
    )
    return out.reset_index()


def in_navigation_frame(frame: pd.DataFrame, start_poses: Mapping) -> pd.DataFrame:
    """A sweep's errors and paths in the navigation frame instead of the first pose's.

    :func:`run_trial` starts both paths at the first pose and gives the x and y errors along that
    pose's axes; the thesis's figures give them along the navigation frame's (the room's x and
    y). Given the true first pose of each trajectory, this turns the errors and places both paths
    in the room.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`sweep` or :func:`run_trial`.
    start_poses : mapping
        The frame's ``trajectory`` names to the true pose ``(x, y, heading)`` (m, m, rad) at the
        first estimated scan.

    Returns
    -------
    pandas.DataFrame
        A copy with ``ex, ey`` turned by each first heading, and ``x_true, y_true,
        heading_true, x_est, y_est, heading_est`` in the navigation frame; ``epos`` and
        ``eheading`` do not change.

    Raises
    ------
    ValueError
        On missing columns, a trajectory without a start pose or a start pose that is not three
        finite numbers.
    """
    needed = ["trajectory", "ex", "ey", *(f"{c}_{k}" for k in ("true", "est") for c in "xy")]
    missing = [c for c in [*needed, "heading_true", "heading_est"] if c not in frame.columns]
    if missing:
        raise ValueError(f"frame lacks the columns {missing} (expected a sweep or run_trial frame)")
    names = frame["trajectory"].unique()
    absent = [n for n in names if n not in start_poses]
    if absent:
        raise ValueError(f"no start pose for the trajectories {absent}")
    poses = np.empty((len(names), 3))
    for i, name in enumerate(names):
        pose = np.asarray(start_poses[name], dtype=float)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise ValueError(f"Expected a start pose (x, y, heading) for {name!r}, got {pose!r}")
        poses[i] = pose
    index = frame["trajectory"].map({name: i for i, name in enumerate(names)})
    start = poses[index.to_numpy(dtype=int)]
    c, s = np.cos(start[:, 2]), np.sin(start[:, 2])
    ex, ey = frame["ex"].to_numpy(dtype=float), frame["ey"].to_numpy(dtype=float)
    columns = {"ex": c * ex - s * ey, "ey": s * ex + c * ey}
    for kind in ("true", "est"):
        anchored = frame[[f"x_{kind}", f"y_{kind}", f"heading_{kind}"]].to_numpy(dtype=float)
        placed = compose(start, anchored)
        columns.update({f"x_{kind}": placed[:, 0], f"y_{kind}": placed[:, 1]})
        columns[f"heading_{kind}"] = placed[:, 2]
    return frame.assign(**columns)
