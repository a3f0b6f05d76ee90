"""Batches of jobs on an executor (ladar_core.evaluation.jobs)."""

from __future__ import annotations

import concurrent.futures
import math

import pytest

from ladar_core.evaluation.jobs import JobError, run_jobs, start_jobs


def _fails_on_three(x):
    if x == 3:
        raise ValueError("three")
    return x


def test_results_come_back_in_the_items_order_on_every_executor():
    items = [4.0, 1.0, 9.0, 16.0, 0.25]
    expected = [2.0, 1.0, 3.0, 4.0, 0.5]
    assert run_jobs(math.sqrt, items) == expected
    assert run_jobs(math.sqrt, items, workers=2) == expected
    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        assert run_jobs(math.sqrt, items, executor=pool) == expected
    assert run_jobs(math.sqrt, []) == []


def test_started_jobs_overlap_other_work_and_wait_on_results():
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        jobs = start_jobs(math.factorial, range(6), executor=pool)
        assert len(jobs) == 6
        assert jobs.results() == [1, 1, 2, 6, 24, 120]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failing_job_is_named_and_its_error_chained(workers):
    with pytest.raises(JobError, match=r"job 3 of 5, _fails_on_three\(3\)") as info:
        run_jobs(_fails_on_three, range(5), workers=workers)
    assert isinstance(info.value.__cause__, ValueError)


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="workers"):
        run_jobs(abs, [1], workers=0)
    with pytest.raises(TypeError, match="callable"):
        run_jobs(42, [1])
