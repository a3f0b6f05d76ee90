"""Chapter 2 runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

DEG = math.pi / 180.0


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _max_azimuth_shift_deg(tilt_deg):
    """Largest change of a beam's horizontal direction when its scan plane tilts by `tilt`."""
    c = math.cos(tilt_deg * DEG)
    return math.degrees(math.atan(1 / math.sqrt(c)) - math.atan(math.sqrt(c)))


@pytest.mark.notebook
def test_chapter_02_frames_and_flight(executed):
    results = executed("02_frames_and_flight")

    ex = results["dcm_example"]
    C = np.array(ex["C"])
    np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(C) == pytest.approx(1.0, abs=1e-12)
    roll, pitch, yaw = (ex[k] * DEG for k in ("roll_deg", "pitch_deg", "yaw_deg"))
    np.testing.assert_allclose(C, _rz(yaw) @ _ry(pitch) @ _rx(roll), atol=1e-12)
    body_point = np.array(ex["body_point_m"])
    np.testing.assert_allclose(body_point, 4.0 * np.array([0.5, math.sqrt(3) / 2, 0.0]))
    np.testing.assert_allclose(ex["nav_point_m"], C @ body_point + ex["body_origin_m"])
    # a beam to the front left rises with the roll and drops with the pitch
    rise = 4.0 * (math.sin(60 * DEG) * math.cos(pitch) * math.sin(roll) - 0.5 * math.sin(pitch))
    assert ex["nav_point_m"][2] - ex["body_origin_m"][2] == pytest.approx(rise, abs=1e-12)
    assert ex["max_difference_from_scipy"] < 1e-14

    fig310 = results["fig3_10"]
    assert fig310["horizontal_cm"] == pytest.approx(9.99, abs=0.005)
    assert fig310["vertical_cm"] == pytest.approx(0.35, abs=0.005)

    eq37 = results["eq3_7"]
    assert eq37["table"]
    for row in eq37["table"]:
        d, tilt = row["distance_m"], row["tilt_deg"] * DEG
        assert row["measured_m"] == pytest.approx(d / math.cos(tilt), rel=1e-12)
        assert row["change_cm"] == pytest.approx(100 * (d / math.cos(tilt) - d), rel=1e-9)
    assert eq37["distance_for_10cm_at_5deg_m"] == pytest.approx(26.2, abs=0.05)

    profiles = results["profiles"]
    assert sorted(profiles) == ["profile1", "profile2", "profile3", "profile4"]
    for name, p in profiles.items():
        assert p["duration_s"] == pytest.approx(44.0, abs=1e-6), name
        assert 40.0 < p["path_length_m"] < 50.0, name
        assert 0.5 < p["max_roll_deg"] < 10.0, name
        assert 0.5 < p["max_pitch_deg"] < 10.0, name
        assert p["p95_tilt_deg"] < 5.0 <= p["max_tilt_deg"] < 10.0, name
        assert p["min_clearance_m"] >= 0.8, name
        assert p["scans"] >= 44, name  # at least one scan per second of the 44 s
        assert p["beams"] == 720 * p["scans"], name
        # eq 3.7 measured: about the thesis's 10 cm
        assert 5.0 < p["worst_stretch_cm"] < 20.0, name
        assert 0.5 < p["p99_stretch_cm"] < p["worst_stretch_cm"], name
        # beam by beam, the azimuth shift adds changes of either sign
        assert 1.0 < p["p99_range_change_cm"] < 10.0, name
        assert p["worst_range_change_cm"] > p["p99_range_change_cm"], name
        assert p["worst_range_change_incidence_deg"] > 60.0, name  # a glancing beam
        assert 0.0 < p["share_over_10cm"] < 0.02, name
        bound = _max_azimuth_shift_deg(p["max_tilt_deg"])
        assert 0.5 * bound < p["max_azimuth_shift_deg"] < 1.1 * bound, name
        assert 0.0 < p["floor_ceiling_share"] < 0.02, name
        assert 0.0 < p["other_wall_share"] < 0.01, name
        # levelling with the true attitude is exact against vertical walls
        assert p["worst_after_leveling_cm"] < 1e-6, name
        assert p["worst_stretch_cm"] > 1e6 * p["worst_after_leveling_cm"], name
        # scaling the ranges without turning the beams leaves the azimuth shift
        assert p["worst_ranges_only_cm"] > 0.5 * p["worst_range_change_cm"], name
    for name in ("profile1", "profile2"):
        assert profiles[name]["worst_range_change_cm"] < 50.0, name
        assert profiles[name]["min_clearance_m"] > 1.2, name
    for near, far in (("profile1", "profile3"), ("profile2", "profile4")):
        # the same commands 3 m further east: identical attitudes, the hallway in view
        for key in ("max_roll_deg", "max_pitch_deg", "p95_tilt_deg", "path_length_m"):
            assert profiles[far][key] == pytest.approx(profiles[near][key], rel=1e-9), key
        assert profiles[far]["min_clearance_m"] < profiles[near]["min_clearance_m"]
        assert profiles[far]["floor_ceiling_share"] > profiles[near]["floor_ceiling_share"]

    o3d = results["open3d"]
    assert o3d["rays"] % 720 == 0
    assert o3d["rays_inside"] >= 0.5 * o3d["rays"]
    assert o3d["max_difference_m"] <= 1e-5
    assert o3d["max_difference_outside_m"] <= max(1e-5, 4e-7 * o3d["longest_hit_m"])
    assert o3d["no_hit_agreement"] == 1.0
    assert 1000 < o3d["no_hit_rays"] < o3d["rays"] - o3d["rays_inside"]
    assert o3d["longest_hit_m"] > 50.0  # rays from outside run along the 200 m hallway
    assert 0 < o3d["ours_ms"] < 50 and 0 < o3d["open3d_ms"] < 50  # one scan: milliseconds
