"""Line extraction: exact lines without noise, calibrated uncertainty with it, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ladar_core.prep.hough import hough_votes
from ladar_core.prep.line_fits import chi2_quantile
from ladar_core.prep.lines import LineConfig, LineSet, extract_lines, window_fidelity
from ladar_core.scan import Scan
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

# Exact ranges: no quantization, so that noise-free scans lie exactly on their walls.
LD_OEM = get_sensor("ld-oem-1000").replace(range_resolution=0.0)
LMS = get_sensor("lms-200").replace(range_resolution=0.0)


def polygon_room(corners, name="room") -> Scene2D:
    c = np.asarray(corners, dtype=float)
    return Scene2D(segments=[[c[i], c[(i + 1) % len(c)]] for i in range(len(c))], name=name)


def wall_lines(scene: Scene2D, pose) -> np.ndarray:
    """(rho, theta) of every wall's infinite line in the sensor frame at ``pose``, shape (n, 2)."""
    out = []
    for a, b in np.asarray(scene.segments, dtype=float):
        d = b - a
        normal = np.array([-d[1], d[0]]) / np.hypot(*d)
        rho = normal @ (a - pose[:2])
        if rho < 0:
            normal, rho = -normal, -rho
        out.append((rho, math.atan2(normal[1], normal[0]) - pose[2]))
    lines = np.array(out)
    lines[:, 1] = np.mod(lines[:, 1] + math.pi, 2 * math.pi) - math.pi
    return lines


def nearest_wall(lines: LineSet, walls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index of the wall each line lies on, and the errors (rho, theta), shape (k, 2)."""
    d_theta = np.mod(lines.theta[:, None] - walls[None, :, 1] + math.pi, 2 * math.pi) - math.pi
    d_rho = lines.rho[:, None] - walls[None, :, 0]
    j = np.argmin(np.abs(d_rho) + np.abs(d_theta), axis=1)
    k = np.arange(len(lines))
    return j, np.column_stack([d_rho[k, j], d_theta[k, j]])


BOX = polygon_room([[0, 0], [8, 0], [8, 6], [0, 6]], "box")
BOX_POSE = np.array([3.0, 2.5, 0.4])


def test_noise_free_box_gives_each_wall_exactly():
    lines = extract_lines(simulate_scan(BOX, LD_OEM, BOX_POSE, noise_sigma=0.0))
    walls = wall_lines(BOX, BOX_POSE)
    assert len(lines) == 4
    j, err = nearest_wall(lines, walls)
    assert sorted(j) == [0, 1, 2, 3]
    np.testing.assert_allclose(err, 0.0, atol=1e-9)
    # Every point of the scan is on a line: the corners go to one wall or the other.
    assert lines.n_points.sum() >= 718
    assert np.all(lines.chi2 < 1e-6)  # rounding only
    # End points are the corners, within the spacing of points along a wall seen at a slant.
    corners = np.array([[0, 0], [8, 0], [8, 6], [0, 6]], dtype=float) - BOX_POSE[:2]
    c, s = math.cos(BOX_POSE[2]), math.sin(BOX_POSE[2])
    corners = corners @ np.array([[c, -s], [s, c]])  # into the sensor frame
    ends = np.vstack([lines.start, lines.end])
    gap = np.min(np.hypot(*(ends[:, None, :] - corners[None, :, :]).transpose(2, 0, 1)), axis=1)
    assert np.all(gap < 0.1)


def test_the_ant_room_without_noise_every_line_on_a_wall():
    ant = builtin_scene("ant")
    for pose in ([3.5, 11.0, 0.3], [17.0, 4.0, -2.0], [10.0, 12.0, 1.0]):
        pose = np.array(pose)
        lines = extract_lines(simulate_scan(ant, LD_OEM, pose, noise_sigma=0.0))
        _, err = nearest_wall(lines, wall_lines(ant, pose))
        assert len(lines) >= 5
        np.testing.assert_allclose(err, 0.0, atol=1e-8)


def test_random_l_shaped_rooms_without_noise_give_exact_lines():
    rng = np.random.default_rng(7)
    for _ in range(25):
        w, h = rng.uniform(4, 15, 2)
        nx, ny = rng.uniform(0.3, 0.6) * w, rng.uniform(0.3, 0.6) * h
        room = polygon_room([[0, 0], [w, 0], [w, h - ny], [w - nx, h - ny], [w - nx, h], [0, h]])
        while True:
            pose = np.array([*rng.uniform(0.5, [w - 0.5, h - 0.5]), rng.uniform(-math.pi, math.pi)])
            if not (pose[0] > w - nx - 0.5 and pose[1] > h - ny - 0.5):
                break
        lines = extract_lines(simulate_scan(room, LD_OEM, pose, noise_sigma=0.0))
        _, err = nearest_wall(lines, wall_lines(room, pose))
        assert len(lines) >= 4
        np.testing.assert_allclose(err, 0.0, atol=1e-8)


def test_180_degree_scan_without_noise():
    pose = np.array([4.0, 3.0, 0.2])
    scan = simulate_scan(BOX, LMS, pose, noise_sigma=0.0)
    lines = extract_lines(scan)
    walls = wall_lines(BOX, pose)
    j, err = nearest_wall(lines, walls)
    np.testing.assert_allclose(err, 0.0, atol=1e-9)
    # Facing +x (turned 0.2 rad): the east wall ahead and the north and south walls to the sides.
    assert set(j) == {0, 1, 2}


def test_noise_within_the_stated_uncertainty():
    """Over seeded draws, about 95 % of the errors lie within 2 sigma, and the errors over their
    sigma have unit spread: the covariance is neither optimistic nor pessimistic."""
    rng = np.random.default_rng(2011)
    walls = wall_lines(BOX, BOX_POSE)
    z, mahalanobis, counts = [], [], []
    for _ in range(150):
        lines = extract_lines(simulate_scan(BOX, LD_OEM, BOX_POSE, noise_sigma=0.02, rng=rng))
        counts.append(len(lines))
        _, err = nearest_wall(lines, walls)
        z.append(err / np.sqrt(np.diagonal(lines.covariance, axis1=1, axis2=2)))
        mahalanobis.append(np.einsum("ka,kab,kb->k", err, np.linalg.inv(lines.covariance), err))
    z, mahalanobis = np.vstack(z), np.concatenate(mahalanobis)
    assert np.mean(np.array(counts) == 4) > 0.95  # a wall is now and then left in two lines
    within = np.mean(np.abs(z) <= 2.0, axis=0)
    assert np.all((within > 0.92) & (within < 0.99)), within
    assert np.mean(mahalanobis <= chi2_quantile(0.95, 2)) > 0.92
    assert np.all((z.std(axis=0) > 0.85) & (z.std(axis=0) < 1.15)), z.std(axis=0)
    assert np.all(np.abs(z.mean(axis=0)) < 0.15)


def test_covariance_shrinks_with_the_assumed_noise_and_is_positive_definite():
    rng = np.random.default_rng(3)
    scan = simulate_scan(BOX, LD_OEM, BOX_POSE, noise_sigma=0.005, rng=rng)
    wide = extract_lines(scan, LineConfig(range_sigma=0.02))
    narrow = extract_lines(scan, LineConfig(range_sigma=0.005, min_sigma=0.001))
    assert len(wide) == len(narrow) == 4
    assert np.all(np.linalg.eigvalsh(wide.covariance) > 0)
    np.testing.assert_allclose(wide.covariance, np.transpose(wide.covariance, (0, 2, 1)))
    assert np.all(narrow.sigma_rho < wide.sigma_rho / 2)
    assert np.all(narrow.sigma_theta < wide.sigma_theta / 2)


def test_collinear_walls_with_a_gap_are_fused_into_one_line():
    # Two pieces of one wall with a doorway between them (seen through it: a wall farther
    # away), and a wall behind the scanner.
    scene = Scene2D(
        segments=[
            [[-4, 2], [-0.5, 2]],
            [[0.5, 2], [4, 2]],
            [[-1.5, 5], [1.5, 5]],
            [[-4, -3], [4, -3]],
        ],
        name="door",
    )
    pose = np.array([0.0, 0.0, 0.0])
    lines = extract_lines(simulate_scan(scene, LD_OEM, pose, noise_sigma=0.0))
    assert len(lines) == 3
    top = int(np.argmin(np.abs(lines.rho - 2.0)))
    assert lines.rho[top] == pytest.approx(2.0, abs=1e-9)
    assert lines.theta[top] == pytest.approx(math.pi / 2, abs=1e-9)
    assert np.count_nonzero(lines.segment_line == top) >= 2  # segments fused into it
    assert lines.length[top] == pytest.approx(8.0, abs=0.2)  # end to end across the door


def test_parallel_walls_a_little_apart_are_not_fused():
    scene = Scene2D(segments=[[[-4, 2], [0, 2]], [[0, 2.1], [4, 2.1]]], name="step")
    lines = extract_lines(
        simulate_scan(scene, LD_OEM, [0, 0, 0], noise_sigma=0.01, rng=np.random.default_rng(1))
    )
    assert len(lines) == 2
    np.testing.assert_allclose(np.sort(lines.rho), [2.0, 2.1], atol=0.01)


def test_lines_are_consistent_with_their_points():
    rng = np.random.default_rng(4)
    ant = builtin_scene("ant")
    lines = extract_lines(simulate_scan(ant, LD_OEM, [3.5, 11.0, 0.3], noise_sigma=0.02, rng=rng))
    for k in range(len(lines)):
        pts = lines.points[lines.point_line == k]
        assert len(pts) == lines.n_points[k]
        residual = pts @ lines.normal[k] - lines.rho[k]
        assert np.sqrt(np.mean(residual**2)) < 0.03  # within the 2 cm noise
    assert np.all(lines.rho >= 0)
    assert np.all((lines.theta >= -math.pi) & (lines.theta < math.pi))
    assert np.all(lines.length >= LineConfig().min_line_length)
    assert lines.segment_start.shape == lines.segment_end.shape == (lines.segment_line.size, 2)


@pytest.mark.parametrize(
    "ranges",
    [
        np.full(720, np.nan),
        np.full(720, np.inf),
        np.zeros(720),
        np.full(720, -1.0),
        np.where(np.arange(720) < 5, 3.0, np.nan),  # a handful of points
    ],
    ids=["nan", "inf", "zero", "negative", "handful"],
)
def test_invalid_or_too_few_returns_give_no_lines(ranges):
    scan = Scan(ranges, LD_OEM.beam_angles(), max_range=100.0)
    lines = extract_lines(scan)
    assert len(lines) == 0
    assert lines.point_line.shape == (scan.n_valid,)
    assert lines.covariance.shape == (0, 2, 2)


def test_random_clutter_gives_no_lines():
    rng = np.random.default_rng(8)
    scan = Scan(rng.uniform(1.0, 10.0, 720), LD_OEM.beam_angles())
    assert len(extract_lines(scan)) == 0


def test_a_single_wall_among_invalid_returns_gives_one_line():
    wall = Scene2D(segments=[[[3, -4], [3, 4]]], name="wall")
    scan = simulate_scan(wall, LD_OEM, [0, 0, 0], noise_sigma=0.0)
    ranges = np.array(scan.ranges)
    ranges[::7] = np.nan  # dropouts along it
    lines = extract_lines(scan.with_ranges(ranges))
    assert len(lines) == 1
    assert lines.rho[0] == pytest.approx(3.0, abs=1e-9)
    assert lines.theta[0] == pytest.approx(0.0, abs=1e-9)


def test_not_a_scan_is_a_clear_error():
    with pytest.raises(ValueError, match="Expected a Scan"):
        extract_lines(np.ones((10, 2)))


@pytest.mark.parametrize(
    "settings, message",
    [
        ({"window": 2}, "window"),
        ({"window": 7.5}, "window"),
        ({"range_sigma": -0.01}, "range_sigma"),
        ({"range_sigma": math.nan}, "range_sigma"),
        ({"fusion_alpha": 1.0}, "fusion_alpha"),
        ({"fidelity_level": 0.0}, "fidelity_level"),
        ({"min_line_points": 2}, "min_line_points"),
        ({"range_sigma": 0.0, "min_sigma": 0.0}, "positive"),
    ],
)
def test_bad_settings_are_rejected(settings, message):
    with pytest.raises(ValueError, match=message):
        LineConfig(**settings)


def test_chi2_quantile_matches_known_values():
    np.testing.assert_allclose(chi2_quantile(0.95, [1, 2, 5]), [3.841459, 5.991465, 11.070498])
    assert chi2_quantile(0.99, 5000) == pytest.approx(5235.57, rel=1e-4)  # beyond the table


def test_hough_votes_peak_at_the_walls():
    scan = simulate_scan(BOX, LD_OEM, BOX_POSE, noise_sigma=0.0)
    votes, theta_edges, rho_edges = hough_votes(scan.points(), theta_bins=360, rho_bin=0.05)
    assert votes.shape == (360, rho_edges.size - 1)
    # Each point votes once at each theta where its rho is non-negative: half the bins.
    assert votes.sum() == pytest.approx(scan.n_valid * 180, rel=0.01)
    theta_centres = 0.5 * (theta_edges[:-1] + theta_edges[1:])
    rho_centres = 0.5 * (rho_edges[:-1] + rho_edges[1:])
    for rho, theta in wall_lines(BOX, BOX_POSE):
        i = int(np.argmin(np.abs(np.mod(theta_centres - theta + math.pi, 2 * math.pi) - math.pi)))
        j = int(np.argmin(np.abs(rho_centres - rho)))
        near = votes[max(i - 1, 0) : i + 2, max(j - 1, 0) : j + 2]
        assert near.max() > 50  # a wall's points all vote there
    with pytest.raises(ValueError, match="shape"):
        hough_votes(np.ones(5))


def test_window_fidelity_is_chi_square_on_walls_and_large_at_corners():
    rng = np.random.default_rng(12)
    scan = simulate_scan(BOX, LD_OEM, BOX_POSE, noise_sigma=0.02, rng=rng)
    chi2, middle, threshold = window_fidelity(scan)
    window = LineConfig().window
    assert chi2.shape == middle.shape == (scan.n_valid - window + 1,)
    assert threshold == pytest.approx(chi2_quantile(0.99, window - 2))
    # On the walls the fidelity is chi-square with window - 2 degrees of freedom (its median is
    # about 4.35 for 5); at each of the four corners it rises well above the threshold.
    assert 3.5 < np.median(chi2) < 5.5
    corner_angles = np.arctan2(*(np.array([[0, 0], [8, 0], [8, 6], [0, 6]]) - BOX_POSE[:2]).T[::-1])
    beams = scan.angles[scan.valid][middle]
    for angle in np.mod(corner_angles - BOX_POSE[2], 2 * math.pi):
        near = np.abs(np.mod(beams - angle + math.pi, 2 * math.pi) - math.pi) < math.radians(1.0)
        assert chi2[near].max() > 2 * threshold
    with pytest.raises(ValueError, match="valid returns"):
        window_fidelity(Scan(np.full(720, np.nan), LD_OEM.beam_angles()))
