"""Every chapter executes headless in quick mode, and its recorded numbers are right."""

from __future__ import annotations

import math

import jupytext
import numpy as np
import papermill
import pytest
from conftest import ROOT

from ladar_core.raycast import cast_rays
from ladar_core.results import read_results
from ladar_core.scene import builtin_scene
from ladar_core.sensors import get_sensor

CHAPTERS = sorted(p.stem for p in (ROOT / "book").glob("[0-9][0-9]_*.py"))


@pytest.fixture(scope="session")
def executed(tmp_path_factory):
    """Run a chapter once per session (QUICK=True) and return its results JSON."""
    out = tmp_path_factory.mktemp("book")
    cache: dict[str, dict] = {}

    def run(chapter: str) -> dict:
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

    return run


def check_01_scanner_simulation(results):
    assert results["quick"] is True
    fig32 = results["fig3_2"]
    assert fig32["psi_m_deg"] == pytest.approx(-35.0)
    assert fig32["hit_range_m"] is None
    np.testing.assert_allclose(
        fig32["end_point"],
        [10 + 50 * math.cos(math.radians(-35)), 10 + 50 * math.sin(math.radians(-35))],
    )
    sensor = get_sensor("ld-oem-1000")
    noise_free = cast_rays(
        builtin_scene("room100"),
        (10.0, 10.0),
        math.radians(-45.0) + sensor.beam_angles(),
        sensor.max_range,
    )
    assert abs(results["fig3_3"]["valid_beams"] - np.isfinite(noise_free).sum()) <= 2

    sim = results["fig3_5_simulated"]
    n = sim["scans"]
    spread = math.hypot(100 * sim["noise_sigma_m"], 100 * sensor.range_resolution / math.sqrt(12))
    expected_sample = spread * (1 - 1 / (4 * n))
    assert sim["mean_sigma_cm"] == pytest.approx(expected_sample, rel=0.02)
    assert sim["mean_sigma_cm_population"] == pytest.approx(
        expected_sample * math.sqrt((n - 1) / n), rel=0.02
    )
    assert sim["thesis_mean_sigma_cm"] == 3.77

    real = results["fig3_5_real"]
    assert real["intel"]["scans"] == real["aces"]["scans"] == 100
    assert real["intel"]["first_scan"] == 0
    assert 0.5 < real["intel"]["median_sigma_cm"] < 2.0
    assert real["intel"]["mean_sigma_cm"] > 3 * real["intel"]["median_sigma_cm"]
    assert 1.0 < real["aces"]["median_sigma_cm"] < 3.5
    assert real["aces"]["share_of_readings_ending_in_1_or_6_cm"] > 0.5
    assert real["intel"]["share_of_readings_ending_in_1_or_6_cm"] < 0.35


CHECKS = {name[len("check_") :]: fn for name, fn in globals().items() if name.startswith("check_")}


def test_every_chapter_has_checks():
    assert set(CHAPTERS) <= set(CHECKS), f"chapters without checks: {set(CHAPTERS) - set(CHECKS)}"


@pytest.mark.notebook
@pytest.mark.parametrize("chapter", CHAPTERS)
def test_chapter_executes_and_records_its_numbers(executed, chapter):
    CHECKS[chapter](executed(chapter))
