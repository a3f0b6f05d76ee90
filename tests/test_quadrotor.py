"""Tests for ladar_core.vehicle: the model, its controller and integrator, the command files,
the profiles."""

import math
from importlib import resources

import numpy as np
import pytest

from ladar_core.frames import nav_from_body_dcm
from ladar_core.io import FileFormatError
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.trajectory import Trajectory3D
from ladar_core.vehicle import (
    COMMAND_COLUMNS,
    PROFILE_NAMES,
    PROFILE_SHIFT,
    AttitudeController,
    CommandSeries,
    FlightReference,
    QuadrotorParams,
    allocation_matrix,
    builtin_profile,
    check_clearance,
    design_commands,
    flight_summary,
    hover_state,
    profile_commands,
    profile_file,
    read_commands,
    reference_from_waypoints,
    simulate_flight,
    simulate_flights,
    state_derivative,
    write_commands,
)

PARAMS = QuadrotorParams()
HOVER = PARAMS.hover_thrust
ANT = builtin_scene("ant")
HEADER = ",".join(COMMAND_COLUMNS)


def commands(duration=2.0, rate=100.0, attitude=(0.0, 0.0, 0.0), thrust=HOVER, t_step=0.0, **kw):
    """Hover commands with a step to ``attitude`` (radians) and ``thrust`` at ``t_step``."""
    t = np.round(np.arange(0.0, duration + 0.5 / rate, 1.0 / rate), 6)
    att = np.zeros((t.size, 3))
    att[t >= t_step] = attitude
    f = np.full(t.size, HOVER)
    f[t >= t_step] = thrust
    kw.setdefault("initial_position", (0.0, 0.0, 1.5))
    return CommandSeries(t, att, f, **kw)


@pytest.fixture(scope="module")
def profiles():
    return {name: builtin_profile(name) for name in PROFILE_NAMES}


# --- parameters and the model ---------------------------------------------------------------------


def test_default_parameters_are_a_plausible_heavy_quadrotor():
    assert PARAMS.mass == pytest.approx(4.5)
    assert 500 < PARAMS.hover_rotor_speed < 700  # rad/s, 15-inch propellers
    assert 2.0 < PARAMS.max_thrust / PARAMS.hover_thrust < 3.0
    allocation = allocation_matrix(PARAMS)
    w2 = np.full(4, PARAMS.hover_rotor_speed**2)
    np.testing.assert_allclose(allocation @ w2, [HOVER, 0, 0, 0], atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"mass": -1.0}, r"QuadrotorParams\.mass to be a finite number > 0"),
        ({"inertia": (0.1, 0.1)}, "inertia to be three positive numbers"),
        ({"inertia": (0.1, math.nan, 0.1)}, "inertia to be three positive numbers"),
        ({"rotor_speed_max": 400.0}, "hover rotor speed"),
        ({"linear_drag_xy": -0.1}, "linear_drag_xy to be a finite number >= 0"),
    ],
)
def test_params_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        QuadrotorParams(**kwargs)


def test_controller_validation():
    with pytest.raises(ValueError, match="roll_pitch_frequency"):
        AttitudeController(roll_pitch_frequency=0.0)
    with pytest.raises(ValueError, match="max_tilt"):
        AttitudeController(max_tilt=math.radians(80.0))


def test_hover_is_an_equilibrium():
    state = hover_state((1.0, 2.0, 1.5), yaw=0.7)
    derivative = state_derivative(state, (0.0, 0.0, 0.7, HOVER))
    np.testing.assert_allclose(derivative, 0.0, atol=1e-9)
    flight = simulate_flight(commands(5.0, attitude=(0.0, 0.0, 0.7), initial_yaw=0.7))
    assert np.abs(flight.trajectory.positions - (0.0, 0.0, 1.5)).max() < 1e-9
    assert np.abs(flight.trajectory.attitudes - (0.0, 0.0, 0.7)).max() < 1e-9
    assert np.abs(flight.rotor_speeds / PARAMS.hover_rotor_speed - 1.0).max() < 1e-9


def test_state_derivative_is_vectorised_over_a_batch():
    rng = np.random.default_rng(3)
    states = np.tile(hover_state((0.0, 0.0, 1.0)), (5, 1))
    states[:, 3:12] += rng.normal(0.0, 0.1, (5, 9))
    cmds = np.column_stack([rng.normal(0.0, 0.05, (5, 3)), np.full(5, HOVER)])
    batch = state_derivative(states, cmds)
    one_by_one = np.stack([state_derivative(s, c) for s, c in zip(states, cmds, strict=True)])
    np.testing.assert_allclose(batch, one_by_one, rtol=1e-12, atol=1e-12)
    assert state_derivative(states, cmds[0]).shape == (5, 16)


@pytest.mark.parametrize("yaw", [0.0, 1.0, -2.5])
def test_thrust_acts_along_body_z_of_the_frames_dcm(yaw):
    """Tilted and at hover thrust, the acceleration is T C e_z / m - g e_z (eq 3.4)."""
    roll, pitch = math.radians(4.0), math.radians(-6.0)
    state = hover_state((0.0, 0.0, 1.0), yaw)
    state[6:8] = roll, pitch
    acc = state_derivative(state, (roll, pitch, yaw, HOVER))[3:6]
    c = nav_from_body_dcm(roll, pitch, yaw)
    expected = HOVER * c[:, 2] / PARAMS.mass - [0.0, 0.0, PARAMS.gravity]
    np.testing.assert_allclose(acc, expected, atol=1e-12)


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0, -135.0])
def test_positive_pitch_accelerates_forward_and_positive_roll_to_the_right(yaw_deg):
    yaw = math.radians(yaw_deg)
    forward = np.array([math.cos(yaw), math.sin(yaw)])
    left = np.array([-math.sin(yaw), math.cos(yaw)])
    pitched = simulate_flight(commands(1.0, attitude=(0.0, 0.05, yaw), initial_yaw=yaw))
    rolled = simulate_flight(commands(1.0, attitude=(0.05, 0.0, yaw), initial_yaw=yaw))
    v_pitch, v_roll = pitched.velocities[-1, :2], rolled.velocities[-1, :2]
    assert v_pitch @ forward > 0.1
    assert abs(v_pitch @ left) < 1e-3 * (v_pitch @ forward)
    assert v_roll @ left < -0.1
    assert abs(v_roll @ forward) < 1e-3 * abs(v_roll @ left)


def test_more_thrust_climbs_and_positive_yaw_turns_counter_clockwise():
    climb = simulate_flight(commands(1.0, thrust=1.1 * HOVER))
    assert climb.velocities[-1, 2] > 0.5
    turn = simulate_flight(commands(1.0, attitude=(0.0, 0.0, 0.3)))
    assert turn.body_rates[10:, 2].max() > 0.1
    assert turn.yaw[-1] > 0.2


# --- the attitude controller tracks steps ---------------------------------------------------------


def settling_time(times, values, target, t_step, band):
    """Seconds after ``t_step`` until ``values`` stay within ``band`` of ``target``."""
    after = times >= t_step
    outside = np.flatnonzero(after & (np.abs(values - target) > band))
    return 0.0 if outside.size == 0 else times[outside[-1]] - t_step


@pytest.mark.parametrize(
    ("axis", "step_deg", "settle_s"),
    [(0, 5.0, 0.6), (1, 5.0, 0.6), (1, -8.0, 0.6), (2, 30.0, 1.6)],
)
def test_attitude_steps_settle_to_two_percent(axis, step_deg, settle_s):
    """Roll and pitch (omega_n 8 rad/s, zeta 0.8, motors 0.04 s) settle to 2 % in about 0.4 s,
    yaw (omega_n 4 rad/s, zeta 0.9, rotor-drag torque) in about 1.3 s; bounds 1.2 x that."""
    attitude = np.zeros(3)
    attitude[axis] = math.radians(step_deg)
    flight = simulate_flight(commands(3.0, attitude=attitude, t_step=0.5))
    achieved = flight.yaw if axis == 2 else flight.trajectory.attitudes[:, axis]
    band = 0.02 * abs(attitude[axis])
    assert settling_time(flight.times, achieved, attitude[axis], 0.5, band) < settle_s
    assert abs(achieved[-1] - attitude[axis]) < 2e-3 * abs(attitude[axis])
    # The motors lag in rotor speed, not its square, so a step on one axis leaks a transient
    # torque into the others through the rotors' drag torques; it stays below 0.1 %.
    others = np.delete(flight.trajectory.attitudes, axis, axis=1)
    assert np.abs(others).max() < 1e-3 * abs(attitude[axis])


def test_commanded_attitudes_are_held_between_commands():
    cmd = commands(1.0, attitude=(0.02, -0.03, 0.1), t_step=0.5)
    flight = simulate_flight(cmd, output_rate=200.0, internal_rate=800.0)
    held = flight.commanded_attitudes()
    assert held.shape == (len(flight.times), 3)
    assert np.all(held[flight.times < 0.5 - 1e-9] == 0.0)
    assert np.all(held[flight.times >= 0.5] == (0.02, -0.03, 0.1))


# --- the integrator -------------------------------------------------------------------------------


def test_rk4_converges_at_fourth_order():
    """Steps in roll, pitch, yaw and thrust that stay inside the rotor limits (saturation makes
    the right-hand side non-smooth and costs the order): halving the step divides the error at
    1 s by about 16."""
    cmd = commands(1.0, attitude=np.radians([4.0, -3.0, 8.0]), thrust=1.1 * HOVER, t_step=0.1)

    def final(rate):
        flight = simulate_flight(cmd, internal_rate=rate)
        return np.concatenate(
            [
                flight.trajectory.positions[-1],
                flight.velocities[-1],
                flight.trajectory.attitudes[-1],
            ]
        )

    reference = final(1600.0)
    errors = [np.abs(final(rate) - reference).max() for rate in (100.0, 200.0, 400.0)]
    assert errors[0] / errors[1] > 10
    assert errors[1] / errors[2] > 10
    assert errors[2] < 1e-8


def test_output_rate_and_duration():
    flight = simulate_flight(commands(2.0), output_rate=250.0, internal_rate=1000.0)
    assert flight.duration == pytest.approx(2.0)
    np.testing.assert_allclose(np.diff(flight.times), 1 / 250.0, atol=1e-12)
    assert isinstance(flight.trajectory, Trajectory3D)


def test_batch_replay_matches_single_flights():
    a = commands(1.0, attitude=(0.03, 0.0, 0.0), name="a")
    b = commands(1.0, attitude=(0.0, -0.04, 0.2), initial_position=(5.0, 1.0, 1.0), name="b")
    batch = simulate_flights([a, b])
    for flight, cmd in zip(batch, (a, b), strict=True):
        single = simulate_flight(cmd)
        assert flight.name == cmd.name
        np.testing.assert_allclose(
            flight.trajectory.positions, single.trajectory.positions, atol=1e-12
        )


# --- bad input ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"attitudes": [[0, 0, 0], [math.nan, 0, 0]]}, "finite attitude commands"),
        ({"attitudes": [[0, 0, 0], [0, 0, math.inf]]}, "finite attitude commands"),
        ({"thrust": [HOVER, math.nan]}, "finite thrust"),
        ({"times": [1.0, 1.0]}, "time stamps must increase"),
        ({"times": [1.0, 0.5]}, r"t\[1\] = 0.500000 s after t\[0\] = 1.000000 s"),
        ({"times": [0.0]}, "at least two"),
        ({"initial_position": (0.0, math.nan, 1.0)}, "finite initial_position"),
        ({"initial_position": (0.0, 1.0)}, r"initial_position with shape \(3,\)"),
        ({"initial_yaw": math.inf}, "finite initial_yaw"),
    ],
)
def test_command_series_validation(kwargs, match):
    args = {"times": [0.0, 1.0], "attitudes": np.zeros((2, 3)), "thrust": [HOVER, HOVER]}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        CommandSeries(**args)


@pytest.mark.parametrize(
    ("attitude", "thrust", "match"),
    [
        ((math.radians(30.0), 0.0, 0.0), HOVER, r"\|roll_cmd\| <= 25.0 deg"),
        ((0.0, -math.radians(26.0), 0.0), HOVER, r"\|pitch_cmd\| <= 25.0 deg.*-26.000 deg"),
        ((0.0, 0.0, 0.0), -1.0, r"thrust_cmd in \[0, 108.3\] N"),
        ((0.0, 0.0, 0.0), 500.0, "got 500.000 N at t = 0.500 s"),
    ],
)
def test_commands_beyond_limits_are_refused(attitude, thrust, match):
    with pytest.raises(ValueError, match=match):
        simulate_flight(commands(1.0, attitude=attitude, thrust=thrust, t_step=0.5))


def test_simulate_flight_bad_arguments():
    with pytest.raises(ValueError, match="whole multiple"):
        simulate_flight(commands(0.5), output_rate=300.0, internal_rate=500.0)
    with pytest.raises(ValueError, match="positive output_rate"):
        simulate_flight(commands(0.5), output_rate=0.0)
    with pytest.raises(ValueError, match=r"shape \(N, 5\)"):
        simulate_flight(np.zeros((10, 4)))
    with pytest.raises(ValueError, match="finite initial_position"):
        simulate_flight(commands(0.5), initial_position=(math.nan, 0.0, 1.0))
    with pytest.raises(ValueError, match="finite initial_yaw"):
        simulate_flight(commands(0.5), initial_yaw=math.nan)
    with pytest.raises(ValueError, match="same time stamps"):
        simulate_flights([commands(0.5), commands(0.6)])


def test_an_array_of_commands_is_accepted():
    cmd = commands(0.5, attitude=(0.01, 0.02, 0.03))
    array = np.column_stack([cmd.times, cmd.attitudes, cmd.thrust])
    a = simulate_flight(array, initial_position=(0.0, 0.0, 1.5))
    b = simulate_flight(cmd)
    np.testing.assert_array_equal(a.trajectory.positions, b.trajectory.positions)


# --- clearance ------------------------------------------------------------------------------------


def straight(start, end, n=50, name="t"):
    t = np.linspace(0.0, 5.0, n)
    pos = np.linspace(start, end, n)
    return Trajectory3D(t, pos, np.zeros((n, 3)), name=name)


def test_check_clearance_accepts_a_clear_path_and_returns_the_clearance():
    assert check_clearance(straight((2.0, 3.0, 1.5), (2.0, 12.0, 1.5)), ANT) == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("start", "end", "match"),
    [
        ((3.0, 3.0, 1.5), (3.0, -5.0, 1.5), "crosses wall 'room south wall, west of office'"),
        ((3.0, 10.0, 1.5), (10.0, 5.0, 1.5), "crosses wall 'office"),
        ((-5.0, 3.0, 1.5), (-5.0, 4.0, 1.5), "leaves scene 'ant' at t = 0.00 s"),
        ((3.0, 3.0, 1.5), (0.3, 3.0, 1.5), "comes within 0.300 m of wall 'room west wall'"),
        ((3.0, 3.0, 1.5), (3.0, 3.0, 2.9), r"flies at 2.5\d+ m at t = .*\[0.5, 2.5\] m"),
        ((3.0, 3.0, 1.5), (3.0, 3.0, 0.1), "flies at 0.4"),
    ],
)
def test_check_clearance_names_where_a_trajectory_leaves_the_scene(start, end, match):
    with pytest.raises(ValueError, match=match):
        check_clearance(straight(start, end), ANT)


def test_check_clearance_catches_a_wall_between_sparse_samples():
    """Two samples 2 m either side of the office's west wall: both clear, the step is not."""
    with pytest.raises(ValueError, match="crosses wall 'office west wall"):
        check_clearance(straight((5.0, 4.0, 1.5), (9.0, 4.0, 1.5), n=2), ANT, min_clearance=1.0)


# --- command files --------------------------------------------------------------------------------


def test_command_file_round_trip(tmp_path):
    cmd = commands(0.3, attitude=(0.01, -0.02, 4.0), t_step=0.1, initial_yaw=0.5, name="demo")
    path = write_commands(tmp_path / "demo.csv", cmd, comments=("a note",))
    text = path.read_text()
    assert text.startswith("# a note\n")
    assert ",".join(COMMAND_COLUMNS) in text
    back = read_commands(path)
    assert back.name == "demo"
    np.testing.assert_allclose(back.times, cmd.times, atol=1e-12)
    np.testing.assert_allclose(back.attitudes, cmd.attitudes, atol=math.radians(1e-4))
    np.testing.assert_allclose(back.thrust, cmd.thrust, atol=1e-4)
    np.testing.assert_allclose(back.initial_position, cmd.initial_position, atol=1e-4)
    assert back.initial_yaw == pytest.approx(0.5, abs=1e-5)
    assert "229.1831" in text  # 4 rad of yaw, written in degrees and not wrapped


@pytest.mark.parametrize(
    ("body", "line", "match"),
    [
        ("t,roll,pitch,yaw,thrust\n0,0,0,0,44\n", 1, "expected the header"),
        ("t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd\n0,0,0,0,44\n0.1,0,x,0,44\n", 3, "non-numeric"),
        ("t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd\n0,0,0,0,44\n0.1,0,nan,0,44\n", 3, "non-finite"),
        (
            "t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd\n0,0,0,0,44\n0.1,0,0,44\n",
            3,
            "expected 5 fields",
        ),
        (
            "t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd\n0.2,0,0,0,44\n0.1,0,0,0,44\n",
            3,
            "time stamps must increase: 0.100000 s after 0.200000 s",
        ),
        (f"# initial_position_m: 1 2\n{HEADER}\n0,0,0,0,44\n1,0,0,0,44\n", 1, "x y z"),
        ("# just a comment\n", None, "no header"),
        ("t,roll_cmd,pitch_cmd,yaw_cmd,thrust_cmd\n0,0,0,0,44\n", None, "at least two commands"),
    ],
)
def test_read_commands_errors_name_file_and_line(tmp_path, body, line, match):
    path = tmp_path / "bad.csv"
    path.write_text(body)
    with pytest.raises(FileFormatError, match=match) as info:
        read_commands(path)
    assert info.value.line == line
    assert str(path) in str(info.value)


# --- command design -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def short_design():
    reference = reference_from_waypoints(
        [(1.0, 1.0, 1.5), (4.0, 1.0, 1.6), (4.0, 3.0, 1.6)], speed=1.0, hover=0.5, name="short"
    )
    return reference, design_commands(reference)


def test_design_commands_tracks_its_reference(short_design):
    reference, flight = short_design
    assert flight.duration == pytest.approx(reference.duration)
    error = np.linalg.norm(flight.trajectory.positions - reference.positions, axis=1)
    assert error.max() < 0.03
    np.testing.assert_allclose(flight.trajectory.positions[-1], (4.0, 3.0, 1.6), atol=0.01)
    assert math.degrees(flight.yaw[-1]) == pytest.approx(90.0, abs=1.0)  # faces its last leg


def test_replaying_a_designed_command_file_reproduces_the_flight(tmp_path, short_design):
    """The design rounds each command to what the file stores, so the replay is the same
    computation on the same numbers."""
    _, flight = short_design
    replay = simulate_flight(read_commands(write_commands(tmp_path / "c.csv", flight.commands)))
    np.testing.assert_allclose(
        replay.trajectory.positions, flight.trajectory.positions, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(replay.yaw, flight.yaw, rtol=0, atol=1e-12)


def test_reference_reversed_twice_is_the_original(short_design):
    reference, _ = short_design
    twice = reference.reversed().reversed()
    for key in ("positions", "velocities", "accelerations", "yaw", "yaw_rate"):
        np.testing.assert_array_equal(getattr(twice, key), getattr(reference, key))
    once = reference.reversed()
    np.testing.assert_array_equal(once.positions[0], reference.positions[-1])
    np.testing.assert_array_equal(once.velocities[5], -reference.velocities[-6])


def test_reference_from_waypoints_errors():
    with pytest.raises(ValueError, match="reverses the direction"):
        reference_from_waypoints([(0, 0, 1), (2, 0, 1), (0, 0, 1)])
    with pytest.raises(ValueError, match="more than the duration"):
        reference_from_waypoints([(0, 0, 1), (20, 0, 1)], duration=5.0)
    with pytest.raises(ValueError, match="shape"):
        reference_from_waypoints([(0, 0), (1, 1)])
    with pytest.raises(ValueError, match="interior waypoints"):
        reference_from_waypoints([(0, 0, 1), (1, 0, 1)], stops=(1,))
    with pytest.raises(ValueError, match="finite reference"):
        zeros = np.zeros((2, 3))
        FlightReference([0, 1], zeros, zeros, np.full((2, 3), np.nan), zeros[:, 0], zeros[:, 0])


# --- the thesis's profiles ------------------------------------------------------------------------


def test_unknown_profile():
    with pytest.raises(KeyError, match="profile1, profile2, profile3, profile4"):
        builtin_profile("profile5")


def test_profile_files_exist_with_documented_units():
    for name in PROFILE_NAMES:
        text = profile_file(name).read_text()
        assert "# units: t s; roll_cmd, pitch_cmd, yaw_cmd deg" in text
        assert ",".join(COMMAND_COLUMNS) in text
    assert (resources.files("ladar_core.vehicle") / "profiles" / "README.md").is_file()
    with resources.as_file(profile_file("profile1")) as path:
        first = read_commands(path)
    assert first.attitudes[0, 2] == pytest.approx(math.pi / 2)  # 90 deg: facing north
    np.testing.assert_array_equal(profile_commands("Profile1").as_array(), first.as_array())
    assert profile_commands("Profile1").name == "profile1"
    with pytest.raises(KeyError, match="profile1, profile2, profile3, profile4"):
        profile_file("profile5")


@pytest.mark.parametrize("name", PROFILE_NAMES)
def test_profile_duration_attitude_and_clearance(profiles, name):
    flight = profiles[name]
    s = flight_summary(flight, ANT)
    assert s["duration_s"] == pytest.approx(44.0)
    np.testing.assert_allclose(np.diff(flight.times), 0.01, atol=1e-9)  # 100 Hz
    assert s["max_roll_deg"] < 10.0 and s["max_pitch_deg"] < 10.0
    assert s["p95_tilt_deg"] < 5.0  # "angles less than 5 degrees"
    assert s["max_tilt_deg"] > 6.0  # ... "with possible aggressive maneuvers"
    assert s["min_clearance_m"] >= 0.8
    assert check_clearance(flight.trajectory, ANT, min_clearance=0.8) >= 0.8
    assert 1.3 < s["min_altitude_m"] and s["max_altitude_m"] < 2.0
    assert s["max_yaw_change_deg"] > 300.0  # the vehicle turns: yaw runs 90 -> 270 deg
    assert np.linalg.norm(flight.velocities[0]) < 0.02
    assert np.linalg.norm(flight.velocities[-1]) < 0.02  # near stationary at both ends


def test_profile1_goes_round_the_horseshoe_and_back(profiles):
    pos = profiles["profile1"].trajectory.positions
    assert pos[0, 0] < 7.0 and pos[0, 1] < 8.0  # starts in the west arm
    assert pos[:, 1].max() > 11.5  # the north arm
    assert np.any((pos[:, 0] > 19.0) & (pos[:, 1] < 9.5))  # into the east arm, past the door
    assert np.linalg.norm(pos[-1, :2] - pos[0, :2]) < 1.5  # returns near the start
    assert profiles["profile1"].path_length == pytest.approx(45.6, abs=0.5)


def test_profile3_is_profile1_shifted_3_m_into_the_hallway(profiles):
    """Same commands, start moved 3 m: the model is translation invariant and the replay never
    feeds position back, so the paths differ only by rounding (1e-9 m is 10^4 times that)."""
    for base, shifted in (("profile1", "profile3"), ("profile2", "profile4")):
        a, b = profiles[base], profiles[shifted]
        np.testing.assert_array_equal(a.commands.as_array(), b.commands.as_array())
        np.testing.assert_allclose(
            b.trajectory.positions, a.trajectory.positions + PROFILE_SHIFT, rtol=0, atol=1e-9
        )
        np.testing.assert_allclose(b.trajectory.attitudes, a.trajectory.attitudes, atol=1e-12)
    pos = profiles["profile3"].trajectory.positions
    in_hallway = pos[:, 0] > 21.0
    assert in_hallway.any()
    door = np.abs(pos[:, 0] - 21.0) < 0.05
    assert np.all((pos[door, 1] > 11.5) & (pos[door, 1] < 12.5))  # through the middle of the door


def test_profile2_retraces_profile1_backwards(profiles):
    """Profile 2 starts where Profile 1 ends (to the file's 1e-4 m) and its position loop flew
    Profile 1's path reversed, which both flights follow to about 2 cm; drag is not symmetric in
    time, so the commands differ and the tilts by up to 2 deg."""
    p1, p2 = profiles["profile1"], profiles["profile2"]
    np.testing.assert_allclose(p2.trajectory.positions[0], p1.trajectory.positions[-1], atol=2e-4)
    assert math.cos(p2.yaw[0] - p1.yaw[-1]) > math.cos(1e-5)
    reverse = p1.trajectory.positions[::-1]
    assert np.linalg.norm(p2.trajectory.positions - reverse, axis=1).max() < 0.05
    assert np.linalg.norm(p2.trajectory.positions[-1] - p1.trajectory.positions[0]) < 0.02
    yaw_error = np.angle(
        np.exp(1j * (p2.trajectory.attitudes[:, 2] - p1.trajectory.attitudes[::-1, 2]))
    )
    assert np.degrees(np.abs(yaw_error)).max() < 3.0
    assert np.degrees(np.abs(p2.tilt - p1.tilt[::-1])).max() < 3.0


def test_profile_replay_is_deterministic(profiles):
    """A slice of Profile 1's file replayed twice gives identical states, and the same as the
    built-in (which replays the four profiles together, in one batch)."""
    cmd = profile_commands("profile1")
    first = CommandSeries(
        cmd.times[:301],
        cmd.attitudes[:301],
        cmd.thrust[:301],
        cmd.initial_position,
        cmd.initial_yaw,
    )
    a, b = simulate_flight(first), simulate_flight(first)
    np.testing.assert_array_equal(a.trajectory.positions, b.trajectory.positions)
    np.testing.assert_array_equal(a.yaw, b.yaw)
    np.testing.assert_allclose(
        a.trajectory.positions, profiles["profile1"].trajectory.positions[:301], atol=1e-12
    )


def test_builtin_profiles_are_cached_and_read_only(profiles):
    assert builtin_profile("Profile1 ") is profiles["profile1"]
    with pytest.raises(ValueError, match="read-only"):
        profiles["profile1"].trajectory.positions[0, 0] = 0.0


def test_profile_poses_interpolate_to_beam_times(profiles):
    trajectory = profiles["profile3"].trajectory
    t = np.linspace(10.0, 10.1, 721)  # one 10 Hz scan of 720 beams
    positions, attitudes = trajectory.interpolate(t)
    assert positions.shape == (721, 3) and attitudes.shape == (721, 3)
    i = int(np.searchsorted(trajectory.times, 10.0))
    np.testing.assert_allclose(positions[0], trajectory.positions[i], atol=1e-12)
    midway, _ = trajectory.interpolate(0.5 * (trajectory.times[i] + trajectory.times[i + 1]))
    np.testing.assert_allclose(
        midway, 0.5 * (trajectory.positions[i] + trajectory.positions[i + 1]), atol=1e-12
    )
