"""Independent jobs on an executor: the runs of whole logs and the book's per-trial studies that
are not :class:`~.trials.Trial` sweeps, run in order-preserving batches on a process pool of their
own or on any ``concurrent.futures.Executor`` (a Dask client's included).

:func:`run_jobs` runs a batch and returns its results; :func:`start_jobs` starts one and returns
a :class:`Jobs` handle, so that other work (a plot, another batch) overlaps it.
"""

from __future__ import annotations

import concurrent.futures
from collections.abc import Callable, Iterable
from typing import Any

__all__ = ["JobError", "Jobs", "run_jobs", "start_jobs"]


class JobError(RuntimeError):
    """A job raised: names the job (its position and item) and chains the job's own error."""


class Jobs:
    """A started batch of jobs; :meth:`results` waits for them.

    Parameters
    ----------
    function : callable
        ``function(item)`` for every item; importable (defined in a module), as a process pool
        pickles it by name.
    items : iterable
        The jobs' arguments.
    executor : concurrent.futures.Executor, optional
        Where they run; when None, a ``ProcessPoolExecutor(workers)`` of the batch's own, shut
        down when the results are in (``workers == 1``: in this process, one after another, when
        :meth:`results` is called).
    workers : int
        Processes of the batch's own pool, >= 1.
    """

    def __init__(
        self,
        function: Callable[[Any], Any],
        items: Iterable,
        *,
        executor: concurrent.futures.Executor | None = None,
        workers: int = 1,
    ):
        if not callable(function):
            raise TypeError(f"function must be callable, got {type(function).__name__}")
        if int(workers) < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self._function = function
        self._items = list(items)
        self._own_pool = None
        self._futures = None
        if executor is None and int(workers) > 1 and self._items:
            executor = self._own_pool = concurrent.futures.ProcessPoolExecutor(int(workers))
        if executor is not None:
            self._futures = [executor.submit(function, item) for item in self._items]

    def __len__(self) -> int:
        return len(self._items)

    def results(self) -> list:
        """The jobs' results, in the items' order (waits for them).

        Raises
        ------
        JobError
            For the first job (in order) that raised, naming it; its error is the cause.
        """
        try:
            if self._futures is None:
                return [self._call(i, item) for i, item in enumerate(self._items)]
            out = []
            for i, (future, item) in enumerate(zip(self._futures, self._items, strict=True)):
                try:
                    out.append(future.result())
                except Exception as exc:
                    raise self._error(i, item) from exc
            return out
        finally:
            if self._own_pool is not None:
                self._own_pool.shutdown(cancel_futures=True)
                self._own_pool = None

    def _call(self, index: int, item):
        try:
            return self._function(item)
        except Exception as exc:
            raise self._error(index, item) from exc

    def _error(self, index: int, item) -> JobError:
        name = getattr(self._function, "__name__", repr(self._function))
        return JobError(f"job {index} of {len(self._items)}, {name}({item!r:.200}), failed")


def start_jobs(
    function: Callable[[Any], Any],
    items: Iterable,
    *,
    executor: concurrent.futures.Executor | None = None,
    workers: int = 1,
) -> Jobs:
    """Start ``function(item)`` for every item and return the batch (see :class:`Jobs`)."""
    return Jobs(function, items, executor=executor, workers=workers)


def run_jobs(
    function: Callable[[Any], Any],
    items: Iterable,
    *,
    executor: concurrent.futures.Executor | None = None,
    workers: int = 1,
) -> list:
    """``function(item)`` for every item, in order, on the executor (see :class:`Jobs`).

    Returns
    -------
    list
        The results, in the items' order.

    Raises
    ------
    JobError
        For the first job that raised, naming it; its error is the cause.
    """
    return Jobs(function, items, executor=executor, workers=workers).results()
