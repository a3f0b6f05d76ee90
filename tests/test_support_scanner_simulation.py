"""Chapter 1's support module (book/support/scanner_simulation.py): fast, no chapter run."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.scan import Scan
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from support import scanner_simulation as ch

WALL = Scene2D(segments=[[[5.0, -10.0], [5.0, 10.0]]], name="one wall")


def test_one_beam_hits_the_wall_square_on_and_at_an_angle():
    end, hit = ch.one_beam(WALL, (0.0, 0.0), 0.0, 20.0)
    np.testing.assert_allclose(end, [20.0, 0.0])
    assert hit == pytest.approx(5.0)
    _, hit = ch.one_beam(WALL, (1.0, 0.0), math.radians(60.0), 20.0)
    assert hit == pytest.approx(4.0 / math.cos(math.radians(60.0)))


def test_one_beam_reports_no_return_when_it_meets_nothing():
    end, hit = ch.one_beam(WALL, (0.0, 0.0), math.pi, 3.0)
    np.testing.assert_allclose(end, [-3.0, 0.0], atol=1e-12)
    assert math.isinf(hit)
    _, short = ch.one_beam(WALL, (0.0, 0.0), 0.0, 4.0)  # the wall beyond the maximum range
    assert math.isinf(short)


def test_grid_share_counts_the_last_centimetre_digit():
    angles = np.linspace(0.0, 1.0, 10)
    uniform = Scan(ranges=1.0 + np.arange(10) / 100, angles=angles)  # 100 … 109 cm
    assert ch.grid_share([uniform]) == pytest.approx(0.2)
    fives = Scan(ranges=np.array([1.01, 1.06, 2.11, 2.16, 3.0]), angles=angles[:5])
    assert ch.grid_share([fives]) == pytest.approx(0.8)
    assert ch.grid_share([uniform, fives]) == pytest.approx((2 + 4) / 15)


def test_wall_table_lists_every_wall_with_its_length():
    ant = builtin_scene("ant")
    table = ch.wall_table(ant)
    assert len(table) == len(ant.segments)
    lengths = np.hypot(*(ant.segments[:, 1] - ant.segments[:, 0]).T)
    np.testing.assert_allclose(table["length (m)"], lengths, atol=0.05)


def test_stationary_scans_spread_as_their_noise():
    sensor = get_sensor("ld-oem-1000")
    rng = np.random.default_rng(3)
    scans = ch.stationary_scans(WALL, sensor, (0.0, 0.0, 0.0), 40, noise_sigma=0.05, rng=rng)
    assert len(scans) == 40
    np.testing.assert_allclose(
        [s.time for s in scans], sensor.scan_period * np.arange(40), atol=1e-12
    )
    ahead = np.array([s.ranges[np.argmin(np.abs(s.angles))] for s in scans])
    assert ahead.mean() == pytest.approx(5.0, abs=0.05)
    assert ahead.std(ddof=1) == pytest.approx(0.05, rel=0.35)
