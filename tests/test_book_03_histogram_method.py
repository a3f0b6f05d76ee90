"""Chapter 3 runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

MATCHERS = ("thesis_f0", "thesis_f15", "improved_norefine", "improved", "icp_plane", "icp_point")


@pytest.fixture(scope="module")
def results(executed):
    return executed("03_histogram_method")


@pytest.mark.notebook
def test_pair_has_the_thesis_motion(results):
    pair = results["pair"]
    np.testing.assert_allclose(pair["truth"], [0.10, 0.56, math.radians(-4.1)], atol=1e-12)
    # The main direction of a scan taken 20 deg off the walls, and the truth in that frame.
    assert pair["thesis_f15_alpha_deg"] == pytest.approx(-20.0, abs=0.3)
    np.testing.assert_allclose(pair["truth_aligned_cm"], [-9.8, 56.0], atol=0.3)
    np.testing.assert_allclose(pair["thesis_f15_aligned_translation_cm"], [-10, 56], atol=2)


@pytest.mark.notebook
def test_pair_errors(results):
    methods = results["pair"]["methods"]
    assert set(methods) == {"thesis_f0", "thesis_f15", "improved_norefine", "improved"}
    assert all(m["usable"] for m in methods.values())
    improved = methods["improved"]
    assert improved["error_translation_cm"] < 1.0
    assert abs(improved["error_heading_deg"]) < 0.1
    thesis = methods["thesis_f15"]
    assert thesis["error_translation_cm"] < 3.0  # a few 1 cm bins
    assert abs(thesis["error_heading_deg"]) < 0.35  # a few 0.1 deg bins
    # The thesis quantizes to its bins: 1 cm for the translation (in the aligned frame), 0.1 deg.
    psi_bins = math.degrees(thesis["pose"][2]) / 0.1
    assert psi_bins == pytest.approx(round(psi_bins), abs=1e-6)
    # Refinement helps on this pair.
    assert improved["error_translation_cm"] < methods["improved_norefine"]["error_translation_cm"]


@pytest.mark.notebook
def test_filter_makes_the_rotation_reliable(results):
    draws = results["pair_noise_draws"]
    n = draws["draws"]
    # Unfiltered, the rotation is decided by the noise; filtered, it mostly lands on its bin.
    assert draws["thesis_f0"]["rotation_off_over_1_bin"] > 0.4 * n
    assert draws["thesis_f15"]["rotation_off_over_1_bin"] < 0.4 * n
    assert (
        draws["thesis_f15"]["rotation_off_over_1_bin"]
        < draws["thesis_f0"]["rotation_off_over_1_bin"] / 2
    )
    assert draws["improved"]["rotation_off_over_1_bin"] == 0
    assert draws["improved"]["unusable"] == 0
    assert draws["improved"]["translation_median_cm"] < 0.5
    assert (
        draws["thesis_f15"]["translation_median_cm"] < draws["thesis_f0"]["translation_median_cm"]
    )


@pytest.mark.notebook
def test_peak_counts_against_the_thesis(results):
    peaks = results["peak_counts"]
    at_2cm = peaks["noise_2cm"]
    # "the maximum value in any bin was 3" (also "3 or 4"): a raw scan's directions are spread
    # thin, the typical scan's top bin within a point of the thesis's, none above a dozen.
    assert 2.5 < at_2cm["0"]["mean"] < 5.0
    assert 2 <= at_2cm["0"]["min"] and at_2cm["0"]["max"] <= 12
    # Filter 15 raises the peak clearly, to the order of the thesis's 15-20.
    assert at_2cm["15"]["mean"] > 2.5 * at_2cm["0"]["mean"]
    assert 8 < at_2cm["15"]["mean"] < 25
    assert at_2cm["5"]["mean"] < at_2cm["15"]["mean"]
    # Less noise, taller peaks (the thesis's real scanner: 0.91 cm).
    assert peaks["noise_0.91cm"]["15"]["mean"] > at_2cm["15"]["mean"]


@pytest.mark.notebook
def test_filter_effects(results):
    effect = results["filter_effect"]
    rms = effect["near_wall_rms_cm"]
    assert 1.5 < rms["measured"] < 2.5  # 2 cm noise seen almost head-on
    assert rms["filtered"] < rms["measured"] / 2.5  # averaging 15 points
    off = effect["corner_pole_max_offset_cm"]
    assert off["measured"] < 8  # raw points stay within the noise of some surface
    assert off["filtered"] > 20  # filtered ones are dragged between the pole and the walls
    assert effect["corner_pole_points_over_10cm"]["filtered"] > 5


@pytest.mark.notebook
def test_pitfalls(results):
    pitfalls = results["pitfalls"]
    n = pitfalls["draws"]
    for case in ("square", "narrow"):
        for matcher in ("thesis_f15", "improved"):
            assert sum(pitfalls[case][matcher].values()) == n
        assert pitfalls[case]["improved"]["right"] == n
    assert pitfalls["square"]["thesis_f15"]["rotation_90k"] > 0.3 * n
    assert pitfalls["narrow"]["thesis_f15"]["translation_2m"] > 0.05 * n


@pytest.mark.notebook
def test_accuracy_over_random_pairs(results):
    acc = results["accuracy"]
    assert set(MATCHERS) <= set(acc)
    improved = acc["improved"]
    assert improved["unusable"] == 0
    assert improved["translation_median_cm"] < 0.4
    assert improved["rotation_median_deg"] < 0.03
    assert improved["translation_max_cm"] < 2
    assert acc["icp_plane"]["translation_median_cm"] < 0.5
    thesis = acc["thesis_f15"]
    assert thesis["translation_median_cm"] < 1.5
    assert 0.02 < thesis["rotation_median_deg"] < 0.2  # about its 0.1 deg bin
    # Unfiltered, the thesis-exact matcher is far worse, in the middle and in the tail.
    assert acc["thesis_f0"]["rotation_median_deg"] > 3 * thesis["rotation_median_deg"]
    assert acc["thesis_f0"]["translation_p95_cm"] > 5 * thesis["translation_p95_cm"]
    # Point-to-point ICP, without normals, is worse than point-to-plane.
    assert acc["icp_point"]["translation_median_cm"] > acc["icp_plane"]["translation_median_cm"]


@pytest.mark.notebook
def test_timing(results):
    timing = results["timing_ms"]
    assert set(timing) == set(MATCHERS)
    assert all(0 < t < 100 for t in timing.values())  # each well inside a 10 Hz update
    assert results["timing_ratio_to_icp"]["icp_plane"] == pytest.approx(1.0)


@pytest.mark.notebook
def test_explorer_estimates_are_the_matchers(results):
    explorer = results["explorer"]
    # At the sliders' defaults the explorer re-creates the chapter's pair motion ...
    default = explorer["default"]
    np.testing.assert_allclose(default["truth"], [0.10, 0.56, math.radians(-4.1)], atol=1e-12)
    assert default["thesis_usable"] and default["improved_usable"]
    np.testing.assert_allclose(default["improved"][:2], default["truth"][:2], atol=0.01)
    assert abs(default["improved"][2] - default["truth"][2]) < math.radians(0.1)
    np.testing.assert_allclose(default["thesis"][:2], default["truth"][:2], atol=0.03)
    assert abs(default["thesis"][2] - default["truth"][2]) < math.radians(0.35)
    # ... and a moved slider gives exactly what the matchers give on the same scan, and follows
    # the motion (slider units: cm and degrees).
    moved, direct = explorer["moved"], explorer["moved_direct"]
    np.testing.assert_allclose(moved["truth"], explorer["moved_truth"], atol=1e-12)
    np.testing.assert_allclose(moved["truth"], [-0.30, 0.20, math.radians(8.0)], atol=1e-12)
    for matcher in ("thesis", "improved"):
        assert moved[matcher] == direct[matcher]
    np.testing.assert_allclose(moved["improved"][:2], moved["truth"][:2], atol=0.01)
    np.testing.assert_allclose(moved["thesis"][:2], moved["truth"][:2], atol=0.03)
    assert abs(moved["thesis"][2] - moved["truth"][2]) < math.radians(0.35)


@pytest.mark.notebook
def test_reproduction_rows_follow_the_numbers(results):
    rows = {(row["ref"], row["what"][:20]): row for row in results["reproduction"]}
    assert all(row["note"] for row in rows.values() if row["status"] != "reproduced")
    peaks = next(r for r in results["reproduction"] if "max angle-histogram" in r["what"])
    raw_top = results["peak_counts"]["noise_2cm"]["0"]["max"]
    filtered = results["peak_counts"]["noise_0.91cm"]["15"]["mean"]
    # The thesis: a top bin of 3 without the filter, 15-20 with filter 15.
    assert (peaks["status"] == "reproduced") == (raw_top <= 5 and filtered >= 12)


@pytest.mark.notebook
def test_glued_numbers_are_plain_and_agree(results):
    from support import histogram_method as ch

    values = ch.glue_values(results)
    assert all(k.startswith("ch03_") and type(v) in (int, float) for k, v in values.items())
    # The pair's translation in the aligned frame: the thesis's (10, 56) cm, sign of x per α.
    assert abs(values["ch03_aligned_dx_cm"]) == pytest.approx(10, abs=2)
    assert values["ch03_aligned_dy_cm"] == pytest.approx(56, abs=2)
