"""Local line fits of a scan (the histogram matcher's directions and ICP's normals), against a
plain per-point eigen-decomposition of each neighbourhood."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.prep.features import local_geometry, split_runs
from ladar_core.scan import Scan
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan


def _fits_by_definition(points, bearings, run, half_window, max_extent, min_neighbours, min_lin):
    """Per point: the neighbours in its stretch within ``half_window`` beams and ``max_extent``
    of arc length, their scatter's major axis (oriented along the scan), normal and linearity."""
    m = len(points)
    steps = np.r_[0.0, np.hypot(*np.diff(points, axis=0).T)]
    arc = np.cumsum(steps)
    direction, normal, weight = np.zeros(m), np.zeros((m, 2)), np.zeros(m)
    for i in range(m):
        near = [
            j
            for j in range(max(0, i - half_window), min(m, i + half_window + 1))
            if run[j] == run[i] and abs(arc[j] - arc[i]) <= max_extent
        ]
        block = points[near]
        scatter = np.cov(block.T, bias=True) * len(near)
        values, vectors = np.linalg.eigh(scatter)
        axis = vectors[:, 1]
        if axis @ (block[-1] - block[0]) < 0:
            axis = -axis
        direction[i] = math.atan2(axis[1], axis[0]) % (2 * math.pi)
        normal[i] = (-axis[1], axis[0])
        linearity = (values[1] - values[0]) / max(values.sum(), 1e-300)
        if len(near) >= min_neighbours and linearity >= min_lin:
            weight[i] = min(linearity, 1.0)
    return direction, normal, weight


@pytest.mark.parametrize("sensor", ["ld-oem-1000", "lms-200"])
def test_line_fits_agree_with_an_eigen_decomposition_per_point(sensor):
    rng = np.random.default_rng(3)
    scan = simulate_scan(
        builtin_scene("ant"),
        get_sensor(sensor),
        np.array([1.0, 0.5, 0.3]),
        noise_sigma=0.02,
        rng=rng,
    )
    geometry = local_geometry(scan)
    run = split_runs(geometry.points, geometry.bearings, gap_factor=6.0, min_gap=0.1)
    np.testing.assert_array_equal(geometry.run, run)
    assert run.max() >= 2  # the scan has several stretches, so the cuts are exercised
    direction, normal, weight = _fits_by_definition(
        geometry.points, geometry.bearings, run, 5, 0.5, 5, 0.8
    )
    np.testing.assert_allclose(geometry.weight, weight, atol=1e-9)
    on_line = weight > 0
    assert on_line.mean() > 0.4  # enough fitted points for the comparison to mean something
    np.testing.assert_allclose(geometry.normal[on_line], normal[on_line], atol=1e-9)
    turn = np.angle(np.exp(1j * (geometry.direction - direction)))
    np.testing.assert_allclose(turn[on_line], 0.0, atol=1e-9)
    np.testing.assert_allclose(np.hypot(*geometry.normal.T), 1.0, atol=1e-12)


def test_a_stretch_is_cut_where_consecutive_points_jump_apart():
    # Two walls at 2 m and 4 m, seen one after the other: one cut between them.
    angles = np.radians(np.arange(-30.0, 30.0, 1.0))
    ranges = np.where(angles < 0, 2.0, 4.0) / np.cos(angles)
    scan = Scan(ranges=ranges, angles=angles, max_range=80.0)
    geometry = local_geometry(scan)
    np.testing.assert_array_equal(geometry.run, (angles >= 0).astype(int))
    # Each wall is straight: the points on it lie on a line across the x axis.
    assert (geometry.weight > 0.99).sum() >= len(angles) - 4
    np.testing.assert_allclose(np.abs(geometry.normal[geometry.weight > 0, 0]), 1.0, atol=1e-9)


def test_points_that_do_not_match_the_valid_beams_are_refused():
    scan = Scan(ranges=np.full(20, 3.0), angles=np.radians(np.arange(20.0)), max_range=80.0)
    with pytest.raises(ValueError, match=r"shape \(20, 2\), one per valid beam"):
        local_geometry(scan, points=np.zeros((19, 2)))
    empty = local_geometry(Scan(ranges=np.full(5, np.nan), angles=np.arange(5.0), max_range=8.0))
    assert empty.points.shape == (0, 2) and empty.weight.shape == (0,)


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ({"half_window": 0}, "half_window"),
        ({"half_window": -3}, "half_window"),
        ({"min_neighbours": 0}, "min_neighbours"),
        ({"max_extent": 0.0}, "max_extent"),
        ({"gap_factor": np.nan}, "gap_factor"),
        ({"reach_beams": -1.0}, "reach_beams"),
        ({"reach_beams": np.nan}, "reach_beams"),
    ],
)
def test_settings_the_fits_cannot_use_are_refused(setting, message):
    scan = Scan(ranges=np.full(20, 3.0), angles=np.radians(np.arange(20.0)), max_range=80.0)
    with pytest.raises(ValueError, match=message):
        local_geometry(scan, **setting)


def test_split_runs_refuses_points_and_bearings_of_different_lengths():
    points = np.c_[np.arange(5.0), np.ones(5)]
    with pytest.raises(ValueError, match=r"bearings of shape \(m,\), got \(5, 2\) and \(4,\)"):
        split_runs(points, np.arange(4.0), gap_factor=6.0, min_gap=0.1)
    with pytest.raises(ValueError, match="points of shape"):
        split_runs(np.arange(5.0), np.arange(5.0), gap_factor=6.0, min_gap=0.1)


def test_a_far_wall_gets_lines_when_the_reach_grows_with_the_beam_spacing():
    # A 6 m wall 20 m ahead, seen at 1°: its returns lie 0.35 m apart, so no five of them fit in
    # the default ±0.5 m of arc; with a reach of three beam spacings (±1.05 m) they do.
    from ladar_core.sim.scene import Scene2D

    wall = Scene2D(segments=[[(20.0, -3.0), (20.0, 3.0)]])
    sensor = get_sensor("lms-200").replace(range_resolution=0.0)
    scan = simulate_scan(wall, sensor, (0.0, 0.0, 0.0), noise_sigma=0.0)
    assert scan.n_valid >= 15
    assert not local_geometry(scan).weight.any()
    reaching = local_geometry(scan, reach_beams=3.0)
    on_lines = reaching.weight > 0
    assert on_lines.sum() >= scan.n_valid - 6  # all but the ends
    assert np.allclose(np.abs(reaching.normal[on_lines, 0]), 1.0, atol=1e-6)  # facing the scanner
