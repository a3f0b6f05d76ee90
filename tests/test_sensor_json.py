"""Sensor files (``ladar_core.io.sensor_json``) and ``ladar simulate --sensor FILE.json``."""

from __future__ import annotations

import json
import math

import pytest

from ladar_core.cli import main
from ladar_core.io import FileFormatError, read_carmen
from ladar_core.io.sensor_json import (
    SENSOR_SCHEMA,
    read_sensor,
    sensor_from_dict,
    sensor_to_dict,
    write_sensor,
)
from ladar_core.sim.sensors import SENSORS, get_sensor

MINIMAL = {
    "schema": "ladar-sensor",
    "version": 1,
    "field_of_view_deg": 270.0,
    "angular_resolution_deg": 0.25,
    "max_range_m": 30.0,
    "range_sigma_m": 0.03,
    "scan_rate_hz": 40.0,
}


@pytest.mark.parametrize("name", sorted(SENSORS))
def test_every_builtin_sensor_round_trips_exactly(tmp_path, name):
    path = tmp_path / f"{name}.json"
    write_sensor(path, get_sensor(name))
    doc = json.loads(path.read_text())
    assert doc["schema"] == SENSOR_SCHEMA and doc["version"] == 1
    back = read_sensor(path)
    assert back == get_sensor(name)  # every field, bit for bit
    assert back.beam_angles().tobytes() == get_sensor(name).beam_angles().tobytes()


def test_a_minimal_file_gets_the_documented_defaults(tmp_path):
    path = tmp_path / "my-scanner.json"
    path.write_text(json.dumps(MINIMAL))
    sensor = read_sensor(path)
    assert sensor.name == "my-scanner"  # from the file name
    assert sensor.n_beams == 1081 and not sensor.is_full_turn
    assert sensor.start_angle == math.radians(-135.0)  # centred on the x axis
    assert sensor.field_of_view == math.radians(270.0)
    assert sensor.angular_resolution == math.radians(0.25)
    assert (sensor.min_range, sensor.max_range) == (0.0, 30.0)
    assert sensor.scan_rate == 40.0 and sensor.range_sigma == 0.03
    assert sensor.systematic_error == 0.0 and sensor.range_resolution == 0.0


def test_a_full_turn_starts_at_zero_and_a_period_gives_the_rate():
    doc = {**MINIMAL, "field_of_view_deg": 360, "angular_resolution_deg": 1}
    del doc["scan_rate_hz"]
    sensor = sensor_from_dict({**doc, "scan_period_s": 0.2, "name": "spinner"})
    assert sensor.name == "spinner" and sensor.is_full_turn and sensor.n_beams == 360
    assert sensor.start_angle == 0.0 and sensor.scan_rate == 5.0


@pytest.mark.parametrize(
    ("change", "field", "reason"),
    [
        ({"max_range_m": None}, "max_range_m", "missing"),
        ({"max_range_m": "far"}, "max_range_m", "expected a number"),
        ({"max_range_m": -1}, "max_range_m", "positive range"),
        ({"min_range_m": 40.0}, "min_range_m", "[0, max_range_m)"),
        ({"range_sigma_m": -0.01}, "range_sigma_m", "non-negative"),
        ({"range_sigma_m": True}, "range_sigma_m", "expected a number"),
        ({"field_of_view_deg": 400}, "field_of_view_deg", "(0, 360]"),
        ({"angular_resolution_deg": 0.7}, "angular_resolution_deg", "whole number"),
        ({"scan_rate_hz": 0}, "scan_rate_hz", "positive"),
        ({"scan_rate_hz": None}, "scan_rate_hz", "one of scan_rate_hz or scan_period_s"),
        ({"scan_period_s": 0.1}, "scan_period_s", "not both"),
        ({"max_rnage_m": 5}, "max_rnage_m", "unknown field"),
        ({"version": 2}, "version", "unsupported sensor version 2"),
        ({"schema": "ladar-scene"}, "schema", "not a 'ladar-sensor' document"),
    ],
)
def test_a_bad_field_is_named_with_the_file_and_its_line(tmp_path, change, field, reason):
    doc = {**MINIMAL, **change}
    doc = {key: value for key, value in doc.items() if value is not None}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc, indent=2))
    with pytest.raises(FileFormatError, match=f"field '{field}'") as info:
        read_sensor(path)
    assert reason in info.value.reason
    assert info.value.path == str(path)
    if field in doc:  # the line of the field
        line = next(i for i, text in enumerate(path.read_text().splitlines(), 1) if field in text)
        assert info.value.line == line


def test_json_that_does_not_parse_names_its_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"schema": "ladar-sensor",\n "version": 1,\n oops}\n')
    with pytest.raises(FileFormatError, match="not valid JSON") as info:
        read_sensor(path)
    assert info.value.line == 3


def test_non_finite_numbers_are_refused(tmp_path):
    path = tmp_path / "nan.json"
    path.write_text(json.dumps({**MINIMAL, "range_sigma_m": math.nan}))  # NaN: Python's JSON
    with pytest.raises(FileFormatError, match="'range_sigma_m': expected a finite number"):
        read_sensor(path)


def test_sensor_to_dict_refuses_what_is_not_a_sensor():
    with pytest.raises(TypeError, match="SensorModel"):
        sensor_to_dict({"name": "x"})


def _simulate(tmp_path, sensor, name):
    out = tmp_path / f"{name}.clf"
    argv = ["simulate", "--scene", "ant", "--trajectory", "ant-hover", "--sensor", str(sensor)]
    assert main([*argv, "--rate", "5", "--seed", "3", "-o", str(out)]) == 0
    return out


def test_simulate_with_a_sensor_file_equals_the_builtin_it_describes(tmp_path):
    path = tmp_path / "lms.json"
    write_sensor(path, get_sensor("lms-200"))
    by_name = _simulate(tmp_path, "lms-200", "by-name")
    by_file = _simulate(tmp_path, path, "by-file")
    assert by_file.read_bytes() == by_name.read_bytes()


def test_simulate_with_an_own_sensor_file_uses_its_geometry(tmp_path):
    path = tmp_path / "wide.json"
    path.write_text(json.dumps({**MINIMAL, "max_range_m": 12.0}))
    log = read_carmen(_simulate(tmp_path, path, "wide"))
    assert {len(scan) for scan in log.scans} == {1081}
    assert log.scans[0].angles[0] == pytest.approx(math.radians(-135.0))
    assert log.scans[0].max_range == pytest.approx(12.0)


def test_simulate_with_a_bad_sensor_exits_2_naming_it(tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({**MINIMAL, "range_sigma_m": -1}, indent=2))
    argv = ["simulate", "--scene", "ant", "--trajectory", "ant-hover", "-o", str(tmp_path / "x")]
    assert main([*argv, "--sensor", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:" in err and "'range_sigma_m'" in err
    assert main([*argv, "--sensor", "lms-2000"]) == 2
    err = capsys.readouterr().err
    assert "sensor 'lms-2000' is neither a built-in (ld-oem-1000, lms-100" in err
    assert not (tmp_path / "x").exists()
