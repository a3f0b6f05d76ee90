"""Tests for ladar_core.sim.sensors (the scanner models) and the sensor-built Scan geometry."""

import dataclasses
import math

import numpy as np
import pytest

from ladar_core.scan import Scan, ScanSequence
from ladar_core.sim.sensors import SENSORS, SensorModel, get_sensor

# name: (n_beams, step deg, first beam deg, last beam deg, max range m, rate Hz)
EXPECTED_GEOMETRY = {
    "ld-oem-1000": (720, 0.5, 0.0, 359.5, 100.0, 10.0),
    "lms-200": (181, 1.0, -90.0, 90.0, 80.0, 75.0),
    "lms-100": (541, 0.5, -135.0, 135.0, 18.0, 50.0),
    "urg-04lx": (682, 360.0 / 1024.0, -681 * 180.0 / 1024.0, 681 * 180.0 / 1024.0, 4.0, 10.0),
}


def test_the_four_models_are_registered():
    assert set(SENSORS) == set(EXPECTED_GEOMETRY)
    for name, model in SENSORS.items():
        assert model.name == name


@pytest.mark.parametrize("name", sorted(EXPECTED_GEOMETRY))
def test_beam_count_spacing_and_span(name):
    n, step, first, last, max_range, rate = EXPECTED_GEOMETRY[name]
    sensor = get_sensor(name)
    angles = sensor.beam_angles()
    assert sensor.n_beams == n
    assert angles.shape == (n,)
    np.testing.assert_allclose(np.diff(angles), math.radians(step), rtol=0, atol=1e-12)
    assert angles[0] == pytest.approx(math.radians(first), abs=1e-12)
    assert angles[-1] == pytest.approx(math.radians(last), abs=1e-9)
    assert sensor.max_range == max_range
    assert sensor.scan_rate == rate
    assert sensor.scan_period == pytest.approx(1.0 / rate)


def test_ld_oem_1000_error_figures():
    s = get_sensor("ld-oem-1000")
    assert s.field_of_view == pytest.approx(2 * math.pi)
    assert s.is_full_turn
    assert s.angular_resolution == pytest.approx(math.radians(0.5))
    assert s.range_sigma == pytest.approx(0.025)
    assert s.systematic_error == pytest.approx(0.038)
    assert s.range_resolution == pytest.approx(0.0039)
    assert s.scan_period == pytest.approx(0.1)


def test_full_turn_does_not_repeat_first_beam():
    angles = get_sensor("ld-oem-1000").beam_angles()
    # The last beam is one step short of a full revolution.
    assert angles[-1] - angles[0] == pytest.approx(2 * math.pi - math.radians(0.5))


def test_partial_fields_of_view_include_both_ends():
    for name in ("lms-200", "lms-100", "urg-04lx"):
        s = get_sensor(name)
        assert not s.is_full_turn
        span = s.beam_angles()[-1] - s.beam_angles()[0]
        assert span == pytest.approx(s.field_of_view, abs=1e-12)


def test_urg_spans_681_steps_of_360_over_1024_degrees():
    s = get_sensor("urg-04lx")
    span = math.degrees(s.beam_angles()[-1] - s.beam_angles()[0])
    assert span == pytest.approx(239.4140625)
    assert s.range_resolution == pytest.approx(0.001)


@pytest.mark.parametrize("name", sorted(EXPECTED_GEOMETRY))
def test_beam_time_offsets_follow_the_mirror(name):
    s = get_sensor(name)
    offsets = s.beam_time_offsets()
    assert offsets[0] == 0.0
    assert np.all(np.diff(offsets) > 0)
    # One revolution per period: a beam's time is its angular fraction of a turn.
    np.testing.assert_allclose(
        offsets, (s.beam_angles() - s.start_angle) / (2 * math.pi) / s.scan_rate, atol=1e-15
    )
    assert offsets[-1] < s.scan_period


def test_beam_time_offsets_known_values():
    ld = get_sensor("ld-oem-1000").beam_time_offsets()
    assert ld[-1] == pytest.approx(0.1 * 719 / 720)
    assert ld[180] == pytest.approx(0.025)  # a quarter turn
    lms200 = get_sensor("lms-200").beam_time_offsets()
    assert lms200[-1] == pytest.approx(0.5 / 75.0)  # half a turn of a 75 Hz mirror


@pytest.mark.parametrize(
    "spelling", ["LD_OEM_1000", "ld-oem-1000", "Ld-Oem_1000", "  ld_oem-1000  "]
)
def test_get_sensor_normalises_names(spelling):
    assert get_sensor(spelling) is SENSORS["ld-oem-1000"]


def test_get_sensor_unknown_lists_known_names():
    with pytest.raises(KeyError, match="unknown sensor 'lms-300'") as info:
        get_sensor("lms-300")
    message = str(info.value)
    for name in SENSORS:
        assert name in message


def test_replace_changes_one_field_and_keeps_the_original():
    ld = get_sensor("ld-oem-1000")
    slow = ld.replace(scan_rate=5.0)
    assert slow.scan_rate == 5.0
    assert slow.scan_period == pytest.approx(0.2)
    assert slow.n_beams == ld.n_beams
    assert ld.scan_rate == 10.0
    assert get_sensor("ld-oem-1000").scan_rate == 10.0


def test_sensor_models_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        get_sensor("lms-200").max_range = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("field_of_view", 0.0),
        ("field_of_view", 7.0),
        ("angular_resolution", 0.0),
        ("angular_resolution", 10.0),
        ("max_range", 0.0),
        ("max_range", math.inf),
        ("min_range", -0.1),
        ("min_range", 200.0),
        ("scan_rate", 0.0),
        ("range_sigma", -0.01),
        ("range_sigma", math.nan),
        ("range_resolution", -0.001),
    ],
)
def test_invalid_sensor_fields_raise(field, value):
    with pytest.raises(ValueError, match=f"Expected SensorModel.{field} to be a finite number"):
        get_sensor("ld-oem-1000").replace(**{field: value})


def test_custom_sensor_beam_count():
    s = SensorModel(
        name="toy",
        field_of_view=math.radians(90.0),
        angular_resolution=math.radians(30.0),
        start_angle=math.radians(-45.0),
        max_range=10.0,
        min_range=0.0,
        scan_rate=1.0,
        range_sigma=0.0,
        systematic_error=0.0,
        range_resolution=0.0,
    )
    assert s.n_beams == 4
    np.testing.assert_allclose(np.degrees(s.beam_angles()), [-45.0, -15.0, 15.0, 45.0])
    np.testing.assert_allclose(s.beam_time_offsets(), [0.0, 1 / 12, 2 / 12, 3 / 12])


# --- Scan built from a sensor ------------------------------------------------------------------


def test_scan_from_sensor_copies_geometry():
    s = get_sensor("lms-100")
    ranges = np.full(s.n_beams, 5.0)
    scan = Scan.from_sensor(s, ranges, time=2.0, sensor_pose=(0.3, -0.1, 0.2))
    assert len(scan) == 541
    np.testing.assert_array_equal(scan.angles, s.beam_angles())
    assert scan.max_range == 18.0
    assert scan.min_range == 0.5
    assert scan.scan_period == pytest.approx(0.02)
    np.testing.assert_array_equal(scan.sensor_pose, [0.3, -0.1, 0.2])
    assert scan.angular_resolution == pytest.approx(math.radians(0.5))
    assert scan.field_of_view == pytest.approx(math.radians(270.0))


def test_full_turn_scan_field_of_view_is_two_pi():
    s = get_sensor("ld-oem-1000")
    scan = Scan.from_sensor(s, np.ones(s.n_beams))
    assert scan.field_of_view == pytest.approx(2 * math.pi)


def test_scan_beam_times():
    s = get_sensor("ld-oem-1000")
    scan = Scan.from_sensor(s, np.ones(s.n_beams), time=3.0)
    np.testing.assert_allclose(scan.beam_times, 3.0 + s.beam_time_offsets(), atol=1e-12)
    assert scan.beam_times[360] == pytest.approx(3.05)


def test_scan_valid_mask_rules():
    s = get_sensor("ld-oem-1000")  # min 0.5 m, max 100 m
    ranges = np.full(s.n_beams, 10.0)
    ranges[:7] = [math.nan, math.inf, -1.0, 0.0, 0.4999, 100.0, 0.5]
    ranges[7] = 99.999
    scan = Scan.from_sensor(s, ranges)
    np.testing.assert_array_equal(scan.valid[:8], [False] * 6 + [True, True])
    assert scan.n_valid == s.n_beams - 6
    assert scan.points().shape == (s.n_beams - 6, 2)
    all_points = scan.points(valid_only=False)
    assert all_points.shape == (s.n_beams, 2)
    assert np.all(np.isnan(all_points[:6]))
    # No range limits: still only the finite, positive ranges.
    odd = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e-300, 5.0]
    unbounded = Scan(ranges=odd, angles=np.linspace(0.0, 1.0, len(odd)))
    np.testing.assert_array_equal(unbounded.valid, [False] * 5 + [True, True])


def test_scan_points_in_sensor_frame():
    scan = Scan(ranges=[2.0, 3.0, 4.0], angles=[0.0, math.pi / 2, math.pi])
    np.testing.assert_allclose(scan.points(), [[2.0, 0.0], [0.0, 3.0], [-4.0, 0.0]], atol=1e-15)


def test_beam_directions_are_remembered_by_value_and_never_confused():
    from ladar_core.scan import beam_directions

    angles = get_sensor("lms-200").beam_angles()
    cos, sin = beam_directions(angles)
    np.testing.assert_array_equal(cos, np.cos(angles))
    np.testing.assert_array_equal(sin, np.sin(angles))
    again = beam_directions(angles.copy())  # another scan's copy of the same angles
    assert again[0] is cos and again[1] is sin
    with pytest.raises(ValueError, match="read-only"):
        cos[0] = 2.0
    # Same length, ends and middle beam, but one beam elsewhere: not the remembered set.
    nudged = angles.copy()
    nudged[3] += 1e-3
    np.testing.assert_array_equal(beam_directions(nudged)[0], np.cos(nudged))
    assert beam_directions(np.empty(0))[0].shape == (0,)


def test_even_beam_step_is_found_and_uneven_beams_have_none():
    sensor = get_sensor("lms-200")
    scan = Scan.from_sensor(sensor, np.ones(sensor.n_beams))
    assert scan.even_step == pytest.approx(math.radians(1.0), rel=1e-12)
    assert scan.angular_resolution == scan.even_step
    uneven = Scan(ranges=[1.0, 1.0, 1.0, 1.0], angles=[0.0, 0.1, 0.2, 0.35])
    assert math.isnan(uneven.even_step)
    assert uneven.angular_resolution == pytest.approx(0.1)
    assert math.isnan(Scan(ranges=[1.0], angles=[0.0]).even_step)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"ranges": [1.0, 2.0], "angles": [0.0]}, "one angle per range"),
        ({"ranges": [1.0, 2.0], "angles": [0.1, 0.0]}, "strictly increasing"),
        ({"ranges": [1.0, 2.0], "angles": [0.0, math.nan]}, "finite beam angles"),
        ({"ranges": [1.0, 2.0], "angles": [0.0, 7.0]}, "at most one revolution"),
        ({"ranges": [1.0], "angles": [0.0], "max_range": 0.0}, "max_range > 0"),
        ({"ranges": [1.0], "angles": [0.0], "min_range": 5.0, "max_range": 4.0}, "min_range"),
        ({"ranges": [1.0], "angles": [0.0], "scan_period": -1.0}, "scan_period >= 0"),
        ({"ranges": [1.0], "angles": [0.0], "sensor_pose": (0.0, 0.0)}, "sensor_pose"),
    ],
)
def test_scan_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Scan(**kwargs)


def test_scan_arrays_are_read_only():
    scan = Scan(ranges=[1.0, 2.0], angles=[0.0, 0.1])
    with pytest.raises(ValueError, match="read-only"):
        scan.ranges[0] = 5.0


def test_scan_sequence_times_and_reversals():
    s = get_sensor("urg-04lx")
    times = [0.0, 0.1, 0.05, 0.2, 0.3, 0.25]
    seq = ScanSequence(Scan.from_sensor(s, np.ones(s.n_beams), time=t) for t in times)
    np.testing.assert_array_equal(seq.times, times)
    np.testing.assert_array_equal(seq.time_reversals, [2, 5])
    assert seq.has_common_geometry
    assert seq.ranges_matrix().shape == (6, 682)
    assert len(seq[1:3]) == 2
    assert isinstance(seq[1:3], ScanSequence)


def test_scan_sequence_rejects_non_scans():
    with pytest.raises(TypeError, match="index 1"):
        ScanSequence([Scan(ranges=[1.0], angles=[0.0]), [1.0]])


def test_angular_resolution_is_the_median_step_also_when_beams_are_uneven():
    even = Scan(ranges=np.ones(5), angles=np.radians([0.0, 1.0, 2.0, 3.0, 4.0]))
    assert even.angular_resolution == pytest.approx(math.radians(1.0), rel=1e-12)
    uneven = Scan(ranges=np.ones(5), angles=np.radians([0.0, 1.0, 2.0, 3.0, 10.0]))
    assert uneven.angular_resolution == pytest.approx(math.radians(1.0), rel=1e-12)
    assert Scan(ranges=np.ones(3), angles=np.radians([0.0, 2.0, 3.0])).angular_resolution == (
        pytest.approx(math.radians(1.5))
    )
