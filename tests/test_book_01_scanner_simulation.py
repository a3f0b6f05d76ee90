"""Chapter 1 runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor


@pytest.mark.notebook
def test_chapter_01_scanner_simulation(executed):
    results = executed("01_scanner_simulation")
    fig32 = results["fig3_2"]
    assert fig32["psi_m_deg"] == pytest.approx(-35.0)
    assert fig32["hit_range_m"] is None  # no return: the beam leaves the two-walled room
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
    assert results["fig3_3"]["beams"] == sensor.beam_angles().size == 720

    sim = results["fig3_5_simulated"]
    n = sim["scans"]
    spread = math.hypot(100 * sim["noise_sigma_m"], 100 * sensor.range_resolution / math.sqrt(12))
    expected_sample = spread * (1 - 1 / (4 * n))
    assert sim["mean_sigma_cm"] == pytest.approx(expected_sample, rel=0.02)
    assert sim["mean_sigma_cm_population"] == pytest.approx(
        expected_sample * math.sqrt((n - 1) / n), rel=0.02
    )
    # the thesis's 3.77 cm is the population form at its 100 scans
    assert spread * (1 - 1 / 400) * math.sqrt(99 / 100) == pytest.approx(3.77, abs=0.01)
    assert sim["mean_sigma_cm_population"] < sim["mean_sigma_cm"]

    real = results["fig3_5_real"]
    assert real["intel"]["scans"] == real["aces"]["scans"] == 100
    assert real["intel"]["first_scan"] == 0
    assert 0.5 < real["intel"]["median_sigma_cm"] < 2.0
    assert real["intel"]["mean_sigma_cm"] > 3 * real["intel"]["median_sigma_cm"]
    assert 1.0 < real["aces"]["median_sigma_cm"] < 3.5
    assert real["aces"]["share_of_readings_ending_in_1_or_6_cm"] > 0.5
    assert real["intel"]["share_of_readings_ending_in_1_or_6_cm"] < 0.35
