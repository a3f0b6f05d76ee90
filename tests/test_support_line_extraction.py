"""The chapter 9 support module (book/support/line_extraction.py), without running the chapter."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from ladar_core.frames import compose, relative
from ladar_core.prep.lines import extract_lines
from ladar_core.sim.scene import Scene2D
from ladar_core.sim.simulate import simulate_scan
from support import line_extraction as ch


@pytest.fixture(scope="module")
def box():
    c = [[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]]
    return Scene2D(
        segments=[[c[i], c[(i + 1) % 4]] for i in range(4)],
        name="box",
        segment_names=("south", "east", "north", "west"),
    )


def test_wall_lines_of_a_box(box):
    walls = ch.wall_lines(box, np.array([1.0, 1.5, 0.0]))
    np.testing.assert_allclose(walls["rho"], [1.5, 5.0, 2.5, 1.0], atol=1e-12)
    # The normals point from the scanner to the walls: south is -y, east +x, north +y, west -x.
    expected = np.array([-math.pi / 2, 0.0, math.pi / 2, math.pi])
    np.testing.assert_allclose(np.cos(walls["theta"] - expected), 1.0, atol=1e-12)
    turned = ch.wall_lines(box, np.array([1.0, 1.5, math.pi / 2]))
    np.testing.assert_allclose(turned["rho"], walls["rho"], atol=1e-12)
    assert turned.loc["east", "theta"] == pytest.approx(-math.pi / 2)


def test_noise_free_lines_are_the_walls_and_correspond(box, ld_oem):
    sensor = ld_oem.replace(range_resolution=0.0)
    start = np.array([2.0, 1.5, 0.2])
    move = np.array([0.15, -0.05, math.radians(6.0)])
    a = extract_lines(simulate_scan(box, sensor, start, noise_sigma=0.0))
    b = extract_lines(simulate_scan(box, sensor, compose(start, move), noise_sigma=0.0))
    walls = ch.wall_lines(box, start)
    j, d_rho, d_theta = ch.nearest(a, walls["rho"], walls["theta"])
    assert sorted(j) == [0, 1, 2, 3]
    assert np.abs(d_rho).max() < 1e-9 and np.abs(d_theta).max() < 1e-9
    i, _, dth, drh = ch.corresponding(a, b, relative(start, compose(start, move)))
    assert len(i) == 4 and dth.max() < 1e-6 and drh.max() < 1e-6
    # Without the motion the 6° turn is more than the gate allows: nothing corresponds.
    assert len(ch.corresponding(a, b, np.zeros(3))[0]) == 0


def test_agreement_compensated_by_a_perfect_matcher(box, ld_oem):
    sensor = ld_oem.replace(range_resolution=0.0)
    poses = [np.array([2.0 + 0.05 * k, 1.5 + 0.05 * k, 0.2 + 0.005 * k]) for k in range(4)]
    scans = [simulate_scan(box, sensor, p, noise_sigma=0.0) for p in poses]
    index = {id(s): k for k, s in enumerate(scans)}

    class Perfect:
        def match(self, a, b):
            pose = relative(poses[index[id(a)]], poses[index[id(b)]])
            return SimpleNamespace(pose=pose, usable=True)

    record, table = ch.agreement(scans, [0, 1, 2], Perfect())
    assert record["scan_pairs"] == 3
    assert record["compensated_all"]["within_thesis"] == 1.0
    assert record["compensated_all"]["line_pairs"] == 12
    # Uncompensated, the 5 cm steps across every wall show.
    assert record["uncompensated_all"]["median_drho_cm"] > 3
    assert record["uncompensated_all"]["within_thesis"] == 0.0
    assert len(table) == 3


def test_calibration_exact_and_near_normal(ant, ld_oem):
    record, table = ch.calibration(
        ant, ld_oem, np.array([3.5, 11.0, 0.3]), 8, np.random.default_rng(2)
    )
    assert record["noise_free_max_rho_error_m"] < 1e-9
    assert record["noise_free_max_theta_error_rad"] < 1e-9
    assert record["lines"] >= 5 * 8
    assert 0.8 < record["within_2_sigma_rho"] <= 1.0
    assert list(table.index) == ["ρ", "θ"]


def test_hough_peaks_under_the_lines(ant, ld_oem):
    scan = simulate_scan(
        ant, ld_oem, np.array([3.5, 11.0, 0.3]), noise_sigma=0.02, rng=np.random.default_rng(1)
    )
    lines = extract_lines(scan)
    (votes, theta_edges, rho_edges), record = ch.hough_peaks(scan, lines)
    assert votes.shape == (len(theta_edges) - 1, len(rho_edges) - 1)
    # Every point votes once at each θ where its ρ is positive: half of the 720 θ cells.
    assert votes.sum() == pytest.approx(720 * 720 / 2, rel=0.01)
    assert min(record["peak_share_of_line_points"]) > 0.4
    share = ch.window_share(scan)
    assert 0.8 < share["share_passing"] < 1.0


def test_random_pairs_on_the_floor_with_small_motions(ant, ld_oem):
    pairs = ch.random_pairs(ant, ld_oem, 6, np.random.default_rng(3))
    assert len(pairs) == 6
    for a, b, truth in pairs:
        assert math.hypot(truth[0], truth[1]) <= 0.2 + 1e-12
        assert abs(truth[2]) <= math.radians(5) + 1e-12
        assert len(a) == len(b) == 720
