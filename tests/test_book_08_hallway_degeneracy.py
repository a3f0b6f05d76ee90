"""Chapter 8 runs headless in quick mode; its hallway numbers against what the thesis describes
(Fig 4.23–4.26) and what the geometry of a 3 m hallway walked at 1 m/s implies."""

from __future__ import annotations

import math

import pytest

from ladar_core.matchers import MatchFailure

THESIS = ("thesis_f10", "thesis_f15")
SPEED = 1.0  # m/s, the simulated cart's
RATE = 10.0  # Hz, the LD-OEM 1000's scans


@pytest.fixture(scope="module")
def results(executed):
    return executed("08_hallway_degeneracy")


@pytest.mark.notebook
def test_the_walk_is_a_walk_at_walking_speed(results):
    walk = results["walk"]
    # One scan per 0.1 s over the walk, and the true progress is the walking speed times its time.
    assert walk["scans"] == pytest.approx(RATE * walk["duration_s"], abs=2)
    for key in (*THESIS, "improved"):
        assert walk[key]["true_progress_m"] == pytest.approx(SPEED * walk["duration_s"], rel=0.02)
    # The door is 4.2 m and a quarter turn of 1 m radius from the start: ~5.8 s at 1 m/s.
    assert walk["door_time_s"] == pytest.approx((4.2 + math.pi / 2) / SPEED, abs=0.1)


@pytest.mark.notebook
def test_pair_correlations_as_fig_4_23_to_4_25(results):
    pair = results["pair"]
    # Fig 4.23, "an excellent correlation spike"; a hallway turned round looks the same.
    assert pair["rotation_half_width_deg"] < 3.0
    assert pair["rotation_twin_ratio"] > 0.7
    # Fig 4.24, "the bad direction": flat along the hallway; Fig 4.25, "the good direction".
    assert pair["along_contrast"] < 0.3
    assert pair["along_rival_ratio"] > 0.8
    assert pair["across_contrast"] > 0.9
    assert pair["across_half_width_cm"] <= 5  # 2 cm noise on 1 cm bins
    assert abs(pair["alpha_deg"]) < 1.0  # the walls run along the scanner's axes
    # The thesis-exact turn is right to its bin (0.3° true).
    assert pair["thesis_pose"][2] == pytest.approx(math.radians(0.3), abs=math.radians(0.15))
    # The improved matcher flags the along axis only, with an infinite sigma there.
    assert pair["improved_degenerate"] == [True, False]
    assert pair["improved_sigma_mm"][0] is None  # infinite, written as null
    assert 0 < pair["improved_sigma_mm"][1] < 5
    assert pair["improved_support"]["along"] < 8 < 100 < pair["improved_support"]["across"]
    assert abs(pair["improved_pose"][1]) < 0.01  # truth: no motion across the hallway


@pytest.mark.notebook
def test_pair_draws(results):
    draws = results["pair_draws"]
    n = draws["draws"]
    assert draws["thesis_right_turn"] > 0
    assert draws["thesis_across_error_median_cm"] <= 1.5  # about its 1 cm bin
    assert draws["improved_flag_y"] == 0
    assert draws["improved_flag_x"] >= n / 2
    assert draws["improved_across_error_median_cm"] < 0.5


@pytest.mark.notebook
def test_thesis_exact_stalls_jumps_and_goes_backwards(results):
    walk = results["walk"]
    for key in THESIS:
        run = walk[key]
        assert run["progress_m"] < 0.6 * run["true_progress_m"]  # stalls in the hallway
        assert run["jump_share_hallway"] > 0.03
        assert run["max_backward_m"] > 0.5  # the thesis's backwards movement
        assert run["final_position_m"] > 5
    assert max(walk[key]["flipped_share_hallway"] for key in THESIS) > 0  # the half turn


@pytest.mark.notebook
def test_improved_flags_and_extrapolates(results):
    walk = results["walk"]["improved"]
    assert walk["flipped_share_hallway"] == 0
    assert walk["jump_share_hallway"] == 0
    assert abs(walk["progress_m"] - walk["true_progress_m"]) < 0.5 * walk["true_progress_m"]
    assert walk["final_position_m"] < min(results["walk"][k]["final_position_m"] for k in THESIS)
    flags = results["improved_flags"]
    assert flags["flag_along_share_hallway"] > 0.5
    assert flags["flag_across_share_hallway"] == 0
    assert flags["flag_along_share_room"] < 0.1  # the room's walls fix both axes
    by_distance = flags["flag_along_share_by_distance"]
    assert by_distance["beyond 10 m"] > 0.9
    assert by_distance["0-5 m"] < by_distance["beyond 10 m"]
    # Across the hallway the walls fix the position to centimetres, and the σ reported says so
    # honestly: the errors across stay within 3σ (a Gaussian leaves 0.3 % beyond).
    assert flags["sigma_across_median_mm"] < 25
    assert flags["across_beyond_3sigma_share"] < 0.02
    # While flagged the odometry carries one speed (the constant-velocity prediction).
    assert 0.5 * SPEED < flags["held_speed_median_mps"] < 1.6 * SPEED
    assert flags["held_speed_spread_mps"] < 0.3
    assert flags["unusable"] == sum(flags["unusable_failures"].values())
    assert set(flags["unusable_failures"]) <= {code.value for code in MatchFailure}
    # The final error of the run agrees with the walk's score of the same run.
    assert flags["final_position_m"] == pytest.approx(walk["final_position_m"], abs=1e-6)


@pytest.mark.notebook
def test_filters_and_steady_heading(results):
    filters = results["filters"]
    # Filter 5 jumps more often than 15 (the thesis found the low settings worst).
    assert (
        filters["thesis_f5"]["jump_share_hallway"]["mean"]
        > filters["thesis_f15"]["jump_share_hallway"]["mean"]
    )
    assert filters["improved"]["jump_share_hallway"]["mean"] == 0
    assert (
        filters["improved"]["final_position_m"]["mean"]
        < filters["thesis_f15"]["final_position_m"]["mean"]
    )
    if len(filters["improved_held_speed_mps"]) == 1:  # one walk: the walk above, reused
        for key in (*THESIS, "improved"):
            assert filters[key]["progress_m"]["mean"] == pytest.approx(
                results["walk"][key]["progress_m"]
            )
    # With a steady heading the thesis-exact estimate stalls without jumping.
    for key in THESIS:
        steady = results["steady_heading"][key]
        assert steady["jump_share_hallway"] < 0.01
        assert steady["jump_share_hallway"] < filters[key]["jump_share_hallway"]["mean"]
        assert steady["progress_m"] < 0.6 * filters["true_progress_m"]
        assert steady["max_backward_m"] < 0.5  # centimetres, not metres


@pytest.mark.notebook
def test_plain_hallway(results):
    plain = results["plain_hallway"]
    for key in THESIS:
        assert plain[key]["progress_m"] < 0.3 * plain[key]["true_progress_m"]
    improved = plain["improved"]
    assert abs(improved["progress_m"] - improved["true_progress_m"]) < 2.0
    assert improved["flipped_share_hallway"] == 0
    assert improved["held_speed_median_mps"] == pytest.approx(SPEED, rel=0.3)


@pytest.mark.notebook
def test_reproduction_rows(results):
    rows = results["reproduction"]
    assert {row["ref"] for row in rows} == {"Fig 4.23–4.26"}
    # The best-filter row says whether the two settings that jump least are the thesis's 10 and 15.
    best = set(results["filters"]["ranking_by_jump_share_hallway"][:2])
    (row,) = [r for r in rows if "best filter" in r["what"]]
    assert row["status"] == ("reproduced" if best == {10, 15} else "differs")
