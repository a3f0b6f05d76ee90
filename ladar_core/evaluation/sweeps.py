"""Sweeps of Monte Carlo trials: many seeded trials per setting on any executor, with a
progress bar and the on-disk cache (:mod:`~ladar_core.evaluation.trial_cache`).

:func:`sweep` runs ``trials_per_setting`` trials of each setting (the thesis: 25), seeded from
one root seed (:func:`~ladar_core.evaluation.trials.trial_seeds`), serially or on any
:class:`concurrent.futures.Executor` (a process pool, a Dask cluster's executor); the parent
process reads and writes the cache, so workers need no shared disk. :func:`sweeps` runs
several sweeps with their own trial counts side by side on one executor.
"""

from __future__ import annotations

import collections
import concurrent.futures
import dataclasses
import numbers
import sys
import time
from collections.abc import Iterable, Mapping

import pandas as pd

from .trial_cache import _cache_path, _load, _store, cache_key, resolve_cache_dir
from .trials import Trial, grid, run_trial, trial_seeds

__all__ = [
    "sweep",
    "sweeps",
]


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
        Cache directory; None: :func:`~.trial_cache.default_cache_dir` (resolved
        now); False: no cache.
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
    cache_dir = resolve_cache_dir(cache_dir)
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
