"""Shared fixtures: the real logs (skipped when they cannot be found) and small helpers."""

from __future__ import annotations

from pathlib import Path

import pytest

from ladar_core import datasets

ROOT = Path(__file__).resolve().parent.parent


def _radish(name: str) -> Path:
    path = datasets.find(f"radish/{name}")
    if path is None:
        pytest.skip(f"radish/{name} not found (set LADAR_DATA)")
    return path


@pytest.fixture(scope="session")
def intel_log_path() -> Path:
    return _radish("intel.clf.bz2")


@pytest.fixture(scope="session")
def aces_log_path() -> Path:
    return _radish("aces.clf.bz2")


@pytest.fixture(scope="session")
def intel_log(intel_log_path):
    from ladar_core.io import read_carmen

    return read_carmen(intel_log_path)


@pytest.fixture(scope="session")
def aces_log(aces_log_path):
    from ladar_core.io import read_carmen

    return read_carmen(aces_log_path)
