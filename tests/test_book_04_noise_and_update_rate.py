"""Chapter 4 (noise and update rate) runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import pytest

RATES = ("10Hz", "5Hz", "1Hz")


@pytest.fixture(scope="module")
def results(executed):
    return executed("04_noise_and_update_rate")


@pytest.mark.notebook
def test_noise_levels(results):
    noise = results["noise"]
    # Without noise only the bins' rounding is left: centimetres (thesis-exact), millimetres.
    assert noise["thesis_0cm"]["position_median_cm"] < 5.0
    assert abs(noise["thesis_0cm"]["heading_mean_deg"]) < 0.5
    assert noise["improved_0cm"]["position_median_cm"] < 1.0
    # More noise, more error.
    thesis = [noise[f"thesis_{n}cm"]["position_median_cm"] for n in ("0", "2", "3.8")]
    assert thesis[0] < thesis[1] < thesis[2]
    # The improved matcher beats the thesis-exact one at every noise level.
    for n in ("2", "3.8"):
        assert (
            noise[f"improved_{n}cm"]["position_median_cm"]
            < noise[f"thesis_{n}cm"]["position_median_cm"] / 4
        )


@pytest.mark.notebook
def test_update_rate_on_profile_1(results):
    thesis = results["rates_profile1"]["thesis"]
    assert set(thesis) == set(RATES)
    # Fig 4.3: 5 Hz ends closer to the truth than 10 Hz (half the matches, half the rounding).
    assert thesis["5Hz"]["position_median_cm"] < thesis["10Hz"]["position_median_cm"]
    # ... and 1 Hz too, in the median ("1 and 5 Hz perform similar, and better than the 10 Hz").
    assert thesis["1Hz"]["position_median_cm"] < thesis["10Hz"]["position_median_cm"]
    improved = results["rates_profile1"]["improved"]
    assert improved["10Hz"]["position_median_cm"] < 3.0
    assert improved["10Hz"]["position_median_cm"] < thesis["10Hz"]["position_median_cm"] / 4
    # The improved matcher's +-30 deg / +-1 m windows are made for 10 Hz: at 1 Hz it fails.
    assert improved["1Hz"]["position_median_cm"] > 100.0


@pytest.mark.notebook
def test_in_scan_motion_makes_the_thesis_matcher_drift(results):
    ism = results["in_scan_motion"]["10Hz"]
    snapshot, moving = ism["snapshot"], ism["in_scan"]
    assert moving["position_median_cm"] > 2 * snapshot["position_median_cm"]
    assert abs(moving["heading_mean_deg"]) > 2 * abs(snapshot["heading_mean_deg"])
    assert moving["growth_cm_per_min"] > snapshot["growth_cm_per_min"]
    improved = results["in_scan_motion"]["improved_10Hz"]
    assert improved["position_median_cm"] < snapshot["position_median_cm"] / 4


@pytest.mark.notebook
def test_fig_4_5_the_window_and_not_the_noise(results):
    fig = results["fig4_5"]
    steps = fig["largest_1Hz_step_m"]
    assert steps["profile3"] < 2.0 < steps["profile3_faster"]  # half the 4 m window
    normal, faster = fig["profile3"], fig["profile3_faster"]
    # Flown faster, every trial's x is wrong at the matches of 9 and 10 s, and heading is right
    # (the thesis: "none of the 25 trials estimates a correct translation").
    assert faster["9s"]["x_wrong"] == faster["10s"]["x_wrong"] == faster["trials"]
    assert faster["x_right_at_9_and_10s"] == 0
    assert faster["9s"]["heading_wrong"] == faster["10s"]["heading_wrong"] == 0
    # At our 1.6 m/s the 1 Hz steps stay inside the window.
    assert normal["x_right_at_9_and_10s"] >= normal["trials"] - 1


@pytest.mark.notebook
def test_hallway_half_turn_peak(results):
    hall = results["hallway"]
    assert hall["pairs"] > 20
    # Two long parallel walls: the half-turn rotation peak is nearly as high as the true one.
    assert 0.85 < hall["median_half_turn_ratio"] < 1.1
    assert 14.0 < hall["enters_hallway_s"] < 17.0


@pytest.mark.notebook
def test_window_aliases_only_at_1_hz(results):
    # A jump of the error by more than 2 m between two scans: 10 Hz steps (16 cm) cannot alias.
    assert results["rates_profile1"]["thesis"]["10Hz"]["window_aliases"] == 0
    faster = results["fig4_5"]["profile3_faster"]
    assert faster["trials_with_x_jump"] == faster["trials"]


@pytest.mark.notebook
def test_reproduction_rows_follow_the_numbers(results):
    # The status of each row is computed; check it against the numbers it rests on.
    rows = {(r["ref"], r["what"]): r["status"] for r in results["reproduction"]}
    thesis = results["rates_profile1"]["thesis"]
    five = thesis["5Hz"]["position_median_cm"] < thesis["10Hz"]["position_median_cm"]
    assert rows[("Fig 4.3", "update rate on Profile 1: 5 Hz against 10 Hz")] == (
        "reproduced" if five else "differs"
    )
    assert all(r["status"] == "reproduced" or r["note"] for r in results["reproduction"])
