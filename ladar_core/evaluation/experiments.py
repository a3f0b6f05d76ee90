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
With a cache directory (``cache_dir=False`` for none), each trial's frame is stored as
``<key>.pkl`` (pandas pickle: pyarrow is not a dependency) and reused by later sweeps. The
default directory, :func:`default_cache_dir`, is resolved when a sweep runs:
``$LADAR_CACHE_DIR/experiments`` when that environment variable is set (the Makefile sets it to
``build/cache`` for the tests and the book), else ``experiments`` in the user cache directory
(``platformdirs.user_cache_dir("ladar")``, e.g. ``~/.cache/ladar/experiments``). The key is a
SHA-256 of the trial's parameters (scene and trajectory objects by their contents),
``ladar_core.__version__`` and a hash of the package's sources and profile command files, so that
any change of the code invalidates the cache (:func:`cache_key`). The parent process reads and
writes the cache (workers need no shared disk); files are written to a temporary name and
renamed, so concurrent sweeps never see half a file.

Modules
-------
The names above live in :mod:`~ladar_core.evaluation.trials` (:class:`Trial`, :func:`grid`,
:func:`trial_seeds`, :func:`run_trial`), :mod:`~ladar_core.evaluation.trial_cache` (the cache:
:func:`cache_key`, :func:`default_cache_dir`), :mod:`~ladar_core.evaluation.sweeps`
(:func:`sweep`, :func:`sweeps`) and :mod:`~ladar_core.evaluation.trial_statistics`
(:func:`summarize`, :func:`final_errors`, :func:`heading_failures`,
:func:`in_navigation_frame`); this module gathers them.
"""

from __future__ import annotations

from .sweeps import sweep, sweeps
from .trial_cache import cache_key, default_cache_dir
from .trial_statistics import final_errors, heading_failures, in_navigation_frame, summarize
from .trials import ERROR_COLUMNS, THESIS_ODOMETRY, Trial, grid, run_trial, trial_seeds

__all__ = [
    "ERROR_COLUMNS",
    "THESIS_ODOMETRY",
    "Trial",
    "cache_key",
    "default_cache_dir",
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


def __getattr__(name: str):
    """``DEFAULT_CACHE_DIR``: :func:`default_cache_dir`, resolved when asked for (PEP 562), for
    code written when it was a constant of the source tree."""
    if name == "DEFAULT_CACHE_DIR":
        return default_cache_dir()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
