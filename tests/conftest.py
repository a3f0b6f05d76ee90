"""Shared fixtures: the real logs (skipped when they cannot be found) and small helpers."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from ladar_core.io import datasets

ROOT = Path(__file__).resolve().parent.parent
# The chapters' support modules (book/support/<chapter>.py), as the chapters import them.
if str(ROOT / "book") not in sys.path:
    sys.path.insert(0, str(ROOT / "book"))


def _radish(name: str) -> Path:
    path = datasets.find(f"radish/{name}")
    if path is None:
        pytest.skip(f"radish/{name} not found (set LADAR_DATA)")
    return path


@pytest.fixture(scope="session")
def ant():
    """The built-in ANT-like room (read-only, so one for the session)."""
    from ladar_core.sim.scene import builtin_scene

    return builtin_scene("ant")


@pytest.fixture(scope="session")
def ld_oem():
    """The thesis's scanner model, the LD-OEM 1000."""
    from ladar_core.sim.sensors import get_sensor

    return get_sensor("ld-oem-1000")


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


@pytest.fixture(scope="session")
def executed(tmp_path_factory):
    """Run a chapter (or the front page, ``"index"``, after the chapters it collects) once per
    session (QUICK=True) and return its results JSON; all write to ``executed.results_dir``."""
    import jupytext
    import papermill

    from ladar_core.evaluation.results import read_results

    out = tmp_path_factory.mktemp("book")
    cache: dict[str, dict] = {}

    def run(chapter: str) -> dict:
        source = (ROOT / "book" / f"{chapter}.py").read_text()
        missing = [n for n in datasets.REGISTRY if n in source or "radish/{name}" in source]
        missing = [n for n in missing if datasets.find(n) is None]
        if missing:
            pytest.skip(f"{chapter} reads {', '.join(missing)}, not found (set LADAR_DATA)")
        if chapter not in cache:
            notebook = out / f"{chapter}.ipynb"
            jupytext.write(jupytext.read(ROOT / "book" / f"{chapter}.py"), notebook)
            papermill.execute_notebook(
                notebook,
                out / f"{chapter}.executed.ipynb",
                parameters={"QUICK": True, "RESULTS_DIR": str(out / "results")},
                cwd=str(ROOT / "book"),
                kernel_name="python3",
                progress_bar=False,
            )
            cache[chapter] = read_results(out / "results", chapter)
        return cache[chapter]

    run.results_dir = out / "results"
    return run


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """The fuzzing's counts (tests/test_fuzz.py): examples run and their outcomes by kind, per
    test and in all, with the commonest error messages; printed only when the module ran."""
    import sys

    module = next(
        (
            m
            for name, m in list(sys.modules.items())
            if name.rsplit(".", 1)[-1] == "test_fuzz" and hasattr(m, "FUZZ_OUTCOMES")
        ),
        None,
    )
    if module is None or not module.FUZZ_OUTCOMES:
        return
    outcomes, messages = module.FUZZ_OUTCOMES, module.FUZZ_MESSAGES
    seconds, cpu = module.FUZZ_SECONDS, getattr(module, "FUZZ_CPU_SECONDS", {})
    write = terminalreporter.write_line
    terminalreporter.section("fuzzing: examples and outcomes (tests/test_fuzz.py)")
    totals: dict[str, int] = {}
    for test in sorted({t for t, _ in outcomes}):
        kinds = {kind: n for (t, kind), n in outcomes.items() if t == test}
        examples = kinds.pop("examples", 0)
        for kind, n in kinds.items():
            totals[kind] = totals.get(kind, 0) + n
        listed = ", ".join(f"{kind}: {n}" for kind, n in sorted(kinds.items()))
        took = f"{seconds.get(test, 0.0):.1f} s ({cpu.get(test, 0.0):.1f} s CPU)"
        write(f"{test}: {examples} examples in {took}; {listed}")
    examples = sum(n for (_, kind), n in outcomes.items() if kind == "examples")
    write(
        f"all: {examples} examples in {sum(seconds.values()):.1f} s "
        f"({sum(cpu.values()):.1f} s CPU); "
        + ", ".join(f"{kind}: {n}" for kind, n in sorted(totals.items()))
    )
    common = messages.most_common(12)
    if common:
        write("commonest errors (numbers as N, quoted tokens as '…'):")
        for (test, text), n in common:
            write(f"  {n:5d}  {test.removeprefix('test_fuzz_')}: {text}")
