"""Chapter 2's support module (book/support/frames_and_flight.py): fast, no chapter run."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.scene3d import extrude
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.trajectory import Trajectory3D
from support import frames_and_flight as ch

DEG = math.pi / 180.0
SQUARE = Scene2D(
    segments=[
        [[0.0, 0.0], [10.0, 0.0]],
        [[10.0, 0.0], [10.0, 10.0]],
        [[10.0, 10.0], [0.0, 10.0]],
        [[0.0, 10.0], [0.0, 0.0]],
    ],
    name="square",
)


def test_small_angle_table_gives_the_thesis_fig_3_10():
    table = ch.small_angle_table(10.0, [2.0, 10.0]).set_index("pitch (deg)")
    assert table.loc[2.0, "horizontal (cm)"] == pytest.approx(9.99, abs=0.005)
    assert table.loc[2.0, "vertical (cm)"] == pytest.approx(0.35, abs=0.005)
    # 10 cm at 10° is 1 - cos 10° = 1.52 % short: 1.52 mm
    assert table.loc[10.0, "horizontal error of eq 3.6 (mm)"] == pytest.approx(1.519, abs=1e-3)


def test_eq37_rows_follow_d_over_cos():
    rows = ch.eq37_rows([10.0, 20.0], [0.0, 5.0])
    assert len(rows) == 4
    by_key = {(r["distance_m"], r["tilt_deg"]): r for r in rows}
    assert by_key[(10.0, 0.0)]["change_cm"] == pytest.approx(0.0, abs=1e-12)
    assert by_key[(20.0, 5.0)]["measured_m"] == pytest.approx(20.0 / math.cos(5 * DEG))
    assert by_key[(20.0, 5.0)]["change_cm"] == pytest.approx(7.63, abs=0.01)
    table = ch.eq37_table(rows)
    assert table.shape == (2, 2)


def test_nearest_wall_picks_the_closest_segment():
    points = np.array([[5.0, 0.5], [9.0, 5.0], [5.0, 9.9], [0.2, 3.0], [11.0, 11.0]])
    np.testing.assert_array_equal(ch.nearest_wall(SQUARE, points), [0, 1, 2, 3, 1])


def _hover(attitude, seconds=1.0):
    times = np.linspace(0.0, seconds, 11)
    positions = np.tile([3.5, 11.0, 1.5], (len(times), 1))
    return SimpleNamespace(
        trajectory=Trajectory3D(times, positions, np.tile(attitude, (len(times), 1)))
    )


def test_tilt_effects_of_a_level_hover_are_nil():
    ant = builtin_scene("ant")
    sensor = get_sensor("ld-oem-1000").replace(range_resolution=0.0)
    e = ch.tilt_effects(_hover([0.0, 0.0, 0.3]), ant, extrude(ant), sensor, rate=2.0)
    assert e["scans"] >= 2 and e["beams"] == 720 * e["scans"]
    assert e["floor_ceiling"] == 0
    assert np.max(np.abs(e["change"])) < 1e-9
    assert np.max(e["stretch"]) < 1e-9
    assert np.max(e["azimuth_shift_deg"]) < 1e-9


def test_tilt_effects_of_a_pitched_hover_stretch_by_eq_3_7_and_level_exactly():
    ant = builtin_scene("ant")
    sensor = get_sensor("ld-oem-1000").replace(range_resolution=0.0)
    pitch = 5.0 * DEG
    e = ch.tilt_effects(_hover([0.0, pitch, 0.0]), ant, extrude(ant), sensor, rate=2.0)
    # no beam tilts more than the pitch: stretch between 0 and r (1/cos θ - 1) of its range
    assert np.all(e["stretch"] >= -1e-12)
    assert np.all(e["stretch"] <= e["range"] * (1 / math.cos(pitch) - 1) + 1e-6)
    assert np.max(e["after_levelling"]) < 1e-8
    bound = math.degrees(
        math.atan(1 / math.sqrt(math.cos(pitch))) - math.atan(math.sqrt(math.cos(pitch)))
    )
    assert np.max(e["azimuth_shift_deg"]) == pytest.approx(bound, rel=0.05)
    record = ch.profile_record(dict.fromkeys(ch.PROFILE_COLUMNS, 0.0), e)
    assert record["worst_stretch_cm"] == pytest.approx(100 * e["stretch"].max())
    assert record["p99_stretch_cm"] <= record["worst_stretch_cm"]
    assert record["worst_after_leveling_cm"] < 1e-6


def test_attitude_facts_find_the_peak_and_the_lag():
    t = np.arange(0.0, 20.0, 0.01)
    bump = np.radians(8.0) * np.exp(-(((t - 10.0) / 0.3) ** 2))
    lagged = np.radians(8.0) * np.exp(-(((t - 10.25) / 0.3) ** 2))
    commanded = np.column_stack([np.zeros_like(t), bump, np.zeros_like(t)])
    achieved = np.column_stack([np.radians(2.0) * np.sin(t), lagged, np.zeros_like(t)])
    flight = SimpleNamespace(
        times=t,
        commanded_attitudes=lambda: commanded,
        trajectory=SimpleNamespace(attitudes=achieved),
    )
    facts = ch.attitude_facts(flight)
    assert facts["peak_pitch_time_s"] == pytest.approx(10.25, abs=0.011)
    assert facts["peak_pitch_deg"] == pytest.approx(8.0, abs=1e-3)
    assert facts["other_max_deg"] == pytest.approx(2.0, abs=0.01)
    assert facts["lag_s"] == pytest.approx(0.25, abs=0.011)


def test_open3d_check_agrees_on_a_few_poses():
    pytest.importorskip("open3d")
    ant3d = extrude(builtin_scene("ant"))
    angles = get_sensor("ld-oem-1000").beam_angles()
    positions = np.array([[3.5, 11.0, 1.5], [18.0, 4.0, 1.0], [-10.0, 5.0, 1.5]])
    attitudes = np.array([[0.1, -0.05, 0.3], [0.0, 0.1, 2.0], [0.0, 0.0, 0.0]])
    o3 = ch.open3d_check(ant3d, positions, attitudes, angles, inside=2)
    assert o3["rays"] == 3 * 720 and o3["rays_inside"] == 2 * 720
    assert o3["max_difference_m"] < 1e-5
    assert o3["no_hit_agreement"] == 1.0
    assert o3["no_hit_rays"] > 0  # the pose outside the building sees it on one side only


def test_median_ms_times_a_call():
    calls = []
    ms = ch.median_ms(lambda: calls.append(1), 5)
    assert len(calls) == 6  # one warm-up
    assert 0.0 <= ms < 10.0
