"""Chapter 8 runs headless in quick mode and records the hallway numbers."""

from __future__ import annotations

import pytest

from ladar_core.matchers import MatchFailure

THESIS = ("thesis_f10", "thesis_f15")


@pytest.fixture(scope="module")
def results(executed):
    return executed("08_hallway_degeneracy")


@pytest.mark.notebook
def test_chapter_08_records_quick_mode(results):
    assert results["quick"] is True
    assert results["seed"] == 2011
    assert results["trials"] == 1
    assert results["filters"]["ranking_by_rms_position_m"]
    assert sorted(results["filters"]["ranking_by_jump_share_hallway"]) == [5, 10, 15, 20]
    assert results["runtime_s"] < 60


@pytest.mark.notebook
def test_pair_correlations_as_fig_4_23_to_4_25(results):
    pair = results["pair"]
    # Fig 4.23: a sharp rotation peak, and a twin half a turn away.
    assert pair["rotation_half_width_deg"] < 3.0
    assert pair["rotation_twin_ratio"] > 0.7
    # Fig 4.24: flat along the hallway; Fig 4.25: sharp across it.
    assert pair["along_contrast"] < 0.3
    assert pair["across_contrast"] > 0.9
    assert pair["across_half_width_cm"] <= 5
    assert abs(pair["alpha_deg"]) < 1.0  # the walls run along the scanner's axes
    # The improved matcher flags the along axis only, with an infinite sigma there.
    assert pair["improved_degenerate"] == [True, False]
    assert pair["improved_sigma_mm"][0] is None  # infinite, written as null
    assert 0 < pair["improved_sigma_mm"][1] < 5
    assert pair["improved_support"]["along"] < 8 < 100 < pair["improved_support"]["across"]
    assert abs(pair["improved_pose"][1]) < 0.01


@pytest.mark.notebook
def test_pair_draws(results):
    draws = results["pair_draws"]
    n = draws["draws"]
    assert draws["thesis_unusable"] + draws["thesis_half_turn"] + draws["thesis_right_turn"] <= n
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
    assert flags["flag_along_share_by_distance"]["beyond 10 m"] > 0.9
    assert (
        flags["flag_along_share_by_distance"]["0-5 m"]
        < flags["flag_along_share_by_distance"]["beyond 10 m"]
    )
    assert flags["sigma_across_median_mm"] < 3
    # While flagged the odometry carries one speed (the constant-velocity prediction).
    assert 0.5 < flags["held_speed_median_mps"] < 1.6
    assert flags["held_speed_spread_mps"] < 0.3
    assert flags["unusable"] == sum(flags["unusable_failures"].values())
    # Counted by kind of failure, named by the codes' short names.
    assert set(flags["unusable_failures"]) <= {code.value for code in MatchFailure}


@pytest.mark.notebook
def test_filters_and_steady_heading(results):
    filters = results["filters"]
    # Filter 5 jumps most often (the thesis found the low settings worst).
    assert (
        filters["thesis_f5"]["jump_share_hallway"]["mean"]
        > filters["thesis_f15"]["jump_share_hallway"]["mean"]
    )
    assert filters["improved"]["jump_share_hallway"]["mean"] == 0
    # With a steady heading the thesis-exact estimate stalls without jumping.
    for key in THESIS:
        steady = results["steady_heading"][key]
        assert steady["jump_share_hallway"] < 0.01
        assert steady["jump_share_hallway"] < filters[key]["jump_share_hallway"]["mean"]
        assert steady["progress_m"] < 0.6 * filters["true_progress_m"]


@pytest.mark.notebook
def test_plain_hallway(results):
    plain = results["plain_hallway"]
    for key in THESIS:
        assert plain[key]["progress_m"] < 0.3 * plain[key]["true_progress_m"]
    improved = plain["improved"]
    assert abs(improved["progress_m"] - improved["true_progress_m"]) < 2.0
    assert improved["flipped_share_hallway"] == 0
