"""Tests for ladar_core.io.commands: the quadrotor command-file format as plain arrays."""

import math

import numpy as np
import pytest

from ladar_core.io import FileFormatError
from ladar_core.io.commands import (
    COMMAND_COLUMNS,
    read_command_file,
    stored_value,
    write_command_file,
)

HEADER = ",".join(COMMAND_COLUMNS)


def test_arrays_round_trip_to_the_files_four_decimals(tmp_path):
    times = np.array([0.0, 0.01, 0.02])
    commands = np.array(
        [
            [0.0, 0.0, math.pi / 2, 44.145],
            [math.radians(1.23456), -math.radians(0.5), 4.0, 44.0],
            [0.0, math.radians(7.9), 4.0, 45.5],
        ]
    )
    path = write_command_file(
        tmp_path / "c.csv",
        times,
        commands,
        name="demo",
        initial_position=(2.8, 7.0, 1.5),
        initial_yaw=math.pi / 2,
        comments=("first note", "second: with a colon"),
    )
    text = path.read_text()
    assert text.startswith("# first note\n# second: with a colon\n# units: t s;")
    assert f"\n{HEADER}\n" in text
    assert "0.01,1.2346,-0.5,229.1831,44\n" in text  # degrees, four decimals, zeros dropped
    back = read_command_file(path)
    assert back.name == "demo"
    assert back.comments == ("first note", "second: with a colon")
    np.testing.assert_array_equal(back.times, times)
    assert back.commands.shape == (3, 4)
    expected_deg = [[stored_value(math.degrees(v)) for v in row[:3]] for row in commands]
    np.testing.assert_array_equal(back.commands[:, :3], np.deg2rad(expected_deg))
    np.testing.assert_array_equal(back.commands[:, 3], [44.145, 44.0, 45.5])
    np.testing.assert_array_equal(back.initial_position, [2.8, 7.0, 1.5])
    assert back.initial_yaw == math.radians(90.0)


def test_stored_value_rounds_to_four_decimals_without_a_negative_zero():
    assert stored_value(1.234567) == 1.2346
    assert stored_value(-0.00001) == 0.0 and math.copysign(1.0, stored_value(-0.00001)) == 1.0
    assert stored_value(229.18311805232929) == 229.1831


def test_a_file_without_a_start_or_name_gets_the_defaults(tmp_path):
    path = tmp_path / "bare.csv"
    path.write_text(f"{HEADER}\n0,0,0,0,44\n0.5,1,2,3,45\n")
    back = read_command_file(path)
    assert back.name == "bare"
    assert back.comments == ()
    np.testing.assert_array_equal(back.initial_position, np.zeros(3))
    assert back.initial_yaw == 0.0
    np.testing.assert_array_equal(back.commands[1], [*np.deg2rad([1.0, 2.0, 3.0]), 45.0])


@pytest.mark.parametrize(
    ("body", "line", "match"),
    [
        ("t,roll,pitch,yaw,thrust\n0,0,0,0,44\n", 1, "expected the header"),
        (f"{HEADER}\n0,0,0,0,44\n0.1,0,x,0,44\n", 3, "non-numeric field"),
        (f"{HEADER}\n0,0,0,0,44\n0.1,0,0,44\n", 3, "expected 5 fields, got 4"),
        (f"{HEADER}\n0.2,0,0,0,44\n0.2,0,0,0,44\n", 3, "time stamps must increase"),
        (f"# initial_yaw_deg: north\n{HEADER}\n0,0,0,0,44\n1,0,0,0,44\n", 1, "initial_yaw_deg"),
        (f"# initial_position_m: 1 2 inf\n{HEADER}\n0,0,0,0,44\n1,0,0,0,44\n", 1, "x y z"),
        (f"{HEADER}\n", None, "at least two commands"),
    ],
)
def test_errors_name_the_file_and_line(tmp_path, body, line, match):
    path = tmp_path / "bad.csv"
    path.write_text(body)
    with pytest.raises(FileFormatError, match=match) as info:
        read_command_file(path)
    assert info.value.line == line
    assert info.value.path == str(path)


def test_commands_of_the_wrong_shape_are_refused(tmp_path):
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        write_command_file(
            tmp_path / "c.csv",
            [0.0, 1.0],
            np.zeros((2, 5)),
            name="x",
            initial_position=(0, 0, 0),
            initial_yaw=0.0,
        )
    assert not (tmp_path / "c.csv").exists()
