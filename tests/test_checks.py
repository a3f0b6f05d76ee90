"""One rule for settings (ladar_core.checks), and every settings class keeping to it."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from ladar_core.checks import (
    check_choice,
    check_choice_field,
    check_integer,
    check_integer_fields,
    check_real,
    check_real_fields,
    expected,
    is_integer,
    is_real,
)
from ladar_core.evaluation.experiments import Trial
from ladar_core.matchers import HistogramConfig, LineMatcherConfig, ThesisConfig
from ladar_core.matchers.icp import IcpConfig
from ladar_core.navigation.loops import LoopClosureConfig
from ladar_core.navigation.odometry import OdometryConfig
from ladar_core.prep.lines import LineConfig
from ladar_core.sim.sensors import get_sensor
from ladar_core.vehicle import AttitudeController, PositionController, QuadrotorParams

# --- the rules ----------------------------------------------------------------------------------


@pytest.mark.parametrize("value", [0, 3, -2, np.int64(3), np.int32(-1), np.uint8(7)])
def test_ints_and_numpy_integers_are_integers(value):
    assert is_integer(value)
    number = check_integer(value, "Owner.field")
    assert type(number) is int and number == value


@pytest.mark.parametrize(
    "value", [True, False, np.bool_(True), 7.0, np.float64(7.0), "7", None, Fraction(7), 7 + 0j]
)
def test_bools_floats_and_the_rest_are_no_integers(value):
    assert not is_integer(value)
    with pytest.raises(ValueError, match=r"^Expected Owner\.field to be an integer, got "):
        check_integer(value, "Owner.field")


def test_integer_bounds_are_inclusive_and_named():
    assert check_integer(3, "LineConfig.window", low=3, high=5) == 3
    assert check_integer(5, "LineConfig.window", low=3, high=5) == 5
    with pytest.raises(ValueError, match=r"^Expected LineConfig\.window to be an integer >= 3, "):
        check_integer(2, "LineConfig.window", low=3)
    with pytest.raises(ValueError, match=r"an integer in \[3, 5\], got 6$"):
        check_integer(6, "LineConfig.window", low=3, high=5)
    with pytest.raises(ValueError, match=r"an integer <= 5, got np.int64\(6\)$|<= 5, got 6$"):
        check_integer(np.int64(6), "X.y", high=5)


@pytest.mark.parametrize("value", [0, 2.5, -1e300, np.float32(0.5), np.int64(4), Fraction(1, 2)])
def test_finite_ints_and_floats_are_reals(value):
    assert is_real(value)
    assert check_real(value, "Owner.field") == float(value)


@pytest.mark.parametrize(
    "value", [True, np.bool_(False), math.nan, math.inf, -math.inf, "1.0", None, 1j, [1.0]]
)
def test_bools_nan_inf_strings_are_no_reals(value):
    assert not is_real(value)
    with pytest.raises(ValueError, match=r"^Expected Owner\.field to be a finite number, got "):
        check_real(value, "Owner.field")


def test_inf_is_a_real_only_where_asked_for_and_nan_never():
    assert check_real(math.inf, "O.f", low=0.0, low_open=True, infinite=True) == math.inf
    assert is_real(-math.inf, infinite=True)
    with pytest.raises(ValueError, match=r"to be a number \(or inf\) > 0, got nan$"):
        check_real(math.nan, "O.f", low=0.0, low_open=True, infinite=True)
    with pytest.raises(ValueError, match=r"to be a number \(or inf\) > 0, got -inf$"):
        check_real(-math.inf, "O.f", low=0.0, low_open=True, infinite=True)


@pytest.mark.parametrize(
    ("bounds", "good", "bad", "what"),
    [
        ({"low": 0.0}, [0.0, 1.0], [-1e-9], ">= 0"),
        ({"low": 0.0, "low_open": True}, [1e-300], [0.0, -1.0], "> 0"),
        ({"high": 1.0, "high_open": True}, [0.999, -5.0], [1.0], "< 1"),
        ({"low": 0.0, "high": 1.0}, [0.0, 1.0], [1.5, -0.5], "in [0, 1]"),
        ({"low": 0.0, "high": 180.0, "low_open": True}, [180.0, 1e-6], [0.0, 180.1], "in (0, 180]"),
        (
            {"low": 0.0, "high": 1.0, "low_open": True, "high_open": True},
            [0.5],
            [0, 1],
            "in (0, 1)",
        ),
    ],
)
def test_real_bounds_open_or_closed(bounds, good, bad, what):
    for value in good:
        assert check_real(value, "C.f", **bounds) == value
    for value in bad:
        with pytest.raises(ValueError) as info:
            check_real(value, "C.f", **bounds)
        assert str(info.value) == f"Expected C.f to be a finite number {what}, got {value!r}"


def test_choices_name_every_choice_and_refuse_bools():
    assert check_choice("always", "OdometryConfig.revisit", ("full-turn", "always")) == "always"
    with pytest.raises(ValueError) as info:
        check_choice("sometimes", "OdometryConfig.revisit", ("full-turn", "always"))
    assert str(info.value) == (
        "Expected OdometryConfig.revisit to be one of 'full-turn', 'always', got 'sometimes'"
    )
    with pytest.raises(ValueError, match="one of 0, 1, got True"):
        check_choice(True, "C.f", (0, 1))  # True == 1, but a bool is no choice of numbers
    with pytest.raises(ValueError, match="got"):
        check_choice(["a"], "C.f", ("a",))  # unhashable and unequal: refused, not a TypeError


def test_one_message_style():
    error = expected("LineConfig.window", "an integer >= 3", 7.0)
    assert isinstance(error, ValueError)
    assert str(error) == "Expected LineConfig.window to be an integer >= 3, got 7.0"


def test_field_checks_name_the_class_and_store_integers_as_int():
    class Settings:
        pass

    settings = Settings()
    settings.count, settings.limit, settings.optional, settings.mode = np.int64(4), 0.5, None, "a"
    check_integer_fields(settings, ("count",), low=1)
    assert type(settings.count) is int and settings.count == 4
    check_integer_fields(settings, ("optional",), optional=True)
    check_real_fields(settings, ("limit",), low=0.0, high=1.0)
    check_real_fields(settings, ("optional",), optional=True)
    check_choice_field(settings, "mode", ("a", "b"))
    with pytest.raises(
        ValueError, match=r"^Expected Settings\.optional to be an integer, got None"
    ):
        check_integer_fields(settings, ("optional",))
    with pytest.raises(ValueError, match=r"^Expected Settings\.limit to be a finite number > 1"):
        check_real_fields(settings, ("limit",), low=1.0, low_open=True)
    with pytest.raises(ValueError, match=r"^Expected Settings\.mode to be one of 'b', got 'a'"):
        check_choice_field(settings, "mode", ("b",))


# --- every settings class -----------------------------------------------------------------------


def _sensor(**changes):
    return get_sensor("ld-oem-1000").replace(**changes)


# (class, how to build it, an integer field and a good value of it, a real field)
SETTINGS = [
    ("HistogramConfig", HistogramConfig, "half_window", 3, "max_translation"),
    ("HistogramConfig", HistogramConfig, "filter_setting", 7, "refine_gate"),
    ("ThesisConfig", ThesisConfig, "filter_setting", 15, "max_rotation_deg"),
    ("LineConfig", LineConfig, "window", 7, "range_sigma"),
    ("LineConfig", LineConfig, "max_split_rounds", 3, "fidelity_level"),
    ("LineMatcherConfig", LineMatcherConfig, "min_pairs", 3, "max_translation"),
    ("IcpConfig", IcpConfig, "max_iterations", 20, "max_correspondence_distance"),
    ("OdometryConfig", OdometryConfig, "prediction_steps", 3, "keyframe_translation"),
    ("OdometryConfig", OdometryConfig, "deskew_passes", 1, "revisit_radius"),
    ("OdometryConfig", OdometryConfig, "stride", 2, "keyframe_quality"),
    ("LoopClosureConfig", LoopClosureConfig, "candidates", 3, "search_radius"),
    ("LoopClosureConfig", LoopClosureConfig, "min_partners", 0, "min_quality"),
    ("SensorModel", _sensor, None, None, "max_range"),
    ("Trial", Trial, "seed", 3, "noise"),
    ("QuadrotorParams", QuadrotorParams, None, None, "mass"),
    ("QuadrotorParams", QuadrotorParams, None, None, "linear_drag_xy"),
    ("AttitudeController", AttitudeController, None, None, "yaw_damping"),
    ("PositionController", PositionController, None, None, "max_tilt"),
]
IDS = [f"{owner}.{field or real}" for owner, _, field, _, real in SETTINGS]
INTEGERS = [s for s in SETTINGS if s[2] is not None]
INTEGER_IDS = [f"{owner}.{field}" for owner, _, field, _, _ in INTEGERS]


@pytest.mark.parametrize(("owner", "make", "field", "good", "real"), INTEGERS, ids=INTEGER_IDS)
def test_a_numpy_integer_is_taken_as_the_int(owner, make, field, good, real):
    config = make(**{field: np.int64(good)})
    assert type(getattr(config, field)) is int
    assert config == make(**{field: good})


@pytest.mark.parametrize(("owner", "make", "field", "good", "real"), SETTINGS, ids=IDS)
def test_true_is_no_setting(owner, make, field, good, real):
    for name in (field, real):
        if name is not None:
            with pytest.raises(ValueError, match=rf"^Expected {owner}\.{name} to be an? .*True$"):
                make(**{name: True})


@pytest.mark.parametrize(("owner", "make", "field", "good", "real"), INTEGERS, ids=INTEGER_IDS)
def test_a_whole_float_is_no_integer(owner, make, field, good, real):
    with pytest.raises(ValueError, match=rf"^Expected {owner}\.{field} to be an integer"):
        make(**{field: float(good)})


@pytest.mark.parametrize(("owner", "make", "field", "good", "real"), SETTINGS, ids=IDS)
def test_nan_is_no_real(owner, make, field, good, real):
    with pytest.raises(ValueError, match=rf"^Expected {owner}\.{real} to be a .*, got nan$"):
        make(**{real: math.nan})


@pytest.mark.parametrize(
    ("make", "changes"),
    [
        (LineConfig, {"window": 7.0}),  # took a whole float
        (HistogramConfig, {"half_window": True}),  # took a bool
        (OdometryConfig, {"deskew_passes": True}),
        (OdometryConfig, {"stride": 2.0}),
        (ThesisConfig, {"angle_bin_deg": True}),
        (IcpConfig, {"max_iterations": 0}),
        (IcpConfig, {"min_fitness": 1.5}),
        (Trial, {"seed": True}),
        (LoopClosureConfig, {"robust_scales": (1e3, True)}),
        (LoopClosureConfig, {"robust_scales": "123"}),
        (QuadrotorParams, {"inertia": (True, 0.1, 0.2)}),
        (QuadrotorParams, {"mass": "4.5"}),
        (AttitudeController, {"max_tilt": True}),
    ],
)
def test_what_the_old_checks_let_through_is_refused(make, changes):
    with pytest.raises(ValueError, match=r"^Expected "):
        make(**changes)


def test_the_defaults_and_the_values_in_use_are_still_accepted():
    for make in (HistogramConfig, ThesisConfig, LineConfig, LineMatcherConfig, IcpConfig):
        make()
    for make in (OdometryConfig, LoopClosureConfig, Trial):
        make()
    for make in (QuadrotorParams, AttitudeController, PositionController):
        make()
    assert QuadrotorParams(inertia=np.array([0.085, 0.085, 0.15])) == QuadrotorParams()
    assert QuadrotorParams(mass=np.float64(4.5), gravity=10) == QuadrotorParams(gravity=10.0)
    HistogramConfig(half_window=2, min_linearity=0.0, angle_smoothing_deg=0.0)
    HistogramConfig(distance_smoothing=0.0, across_tolerance_deg=0.0, max_rotation_deg=180.0)
    HistogramConfig(window=8.0, max_translation=4.0, min_inlier_share=0.5)
    OdometryConfig(prediction_sigma=math.inf, prediction_sigma_rotation_deg=math.inf)
    OdometryConfig(rate=5, stride=None, rotation_window_deg=None, revisit="never")
    OdometryConfig.for_matcher("thesis", rate=np.float64(5.0))
    ThesisConfig(filter_setting=np.int64(15), max_rotation_deg=90)
    _sensor(range_sigma=0.0, scan_rate=5, start_angle=-math.pi)
    LoopClosureConfig(robust_scales=np.array([1e4, 10.0]), min_partners=0)
