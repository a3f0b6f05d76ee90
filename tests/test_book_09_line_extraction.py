"""Chapter 9 (line extraction) runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import numpy as np
import pytest

MATCHERS = ("thesis_f15", "histogram", "icp", "lines")


@pytest.fixture(scope="module")
def results(executed, intel_log_path):  # the chapter needs the Intel log
    return executed("09_line_extraction")


@pytest.mark.notebook
def test_hough_space_peaks_at_the_lines(results):
    hough = results["hough"]
    assert hough["points"] == 720
    assert hough["lines"] >= 5
    # Each line's points pile up in (or next to) its cell of Hough space.
    assert min(hough["peak_share_of_line_points"]) > 0.4


@pytest.mark.notebook
def test_fig_3_15_lines_lie_on_the_walls(results):
    fig = results["fig3_15"]
    assert fig["lines"] >= 6
    assert fig["segments"] >= fig["lines"]  # some segments were fused
    assert {"room north wall", "room west wall", "office west wall (portable)"} <= set(fig["walls"])
    assert len(set(fig["walls"])) == fig["lines"]  # one line per wall
    # Errors of the order of the stated sigma.
    assert max(fig["abs_error_over_sigma_rho"]) < 4.0
    assert max(fig["abs_error_over_sigma_theta"]) < 4.0
    assert np.median(fig["abs_error_over_sigma_rho"]) < 1.5
    windows = results["windows"]
    assert 0.8 < windows["share_passing"] < 1.0
    assert windows["threshold"] == pytest.approx(15.086, abs=1e-3)  # chi-square(5), 99 %


@pytest.mark.notebook
def test_exact_without_noise_and_calibrated_with_it(results):
    cal = results["calibration"]
    assert cal["noise_free_max_rho_error_m"] < 1e-9
    assert cal["noise_free_max_theta_error_rad"] < 1e-9
    assert cal["lines"] >= 5 * cal["draws"]
    for key in ("within_2_sigma_rho", "within_2_sigma_theta"):
        assert 0.88 < cal[key] < 0.995
    assert all(0.8 < s < 1.2 for s in cal["z_std"])


@pytest.mark.notebook
def test_consecutive_real_scans_agree(results):
    fig = results["fig4_15"]
    assert fig["scans"][1] == fig["scans"][0] + 1
    assert fig["corresponding"] >= 4
    assert np.hypot(*fig["motion_between_scans"][:2]) >= 0.05
    assert np.median(fig["d_theta_deg"]) < 0.3
    agree = results["agreement"]
    assert agree["scan_pairs"] >= 40
    comp, long, raw = (
        agree["compensated_all"],
        agree["compensated_long"],
        agree["uncompensated_all"],
    )
    # Compensated, the median pair is inside the thesis's 0.2 deg and 1 cm.
    assert comp["median_dtheta_deg"] < 0.2
    assert comp["median_drho_cm"] < 1.0
    assert comp["within_thesis"] > 0.5
    # Long lines agree better; without compensation the motion shows.
    assert long["within_thesis"] > comp["within_thesis"]
    assert long["median_dtheta_deg"] < comp["median_dtheta_deg"]
    assert raw["median_dtheta_deg"] > 2 * comp["median_dtheta_deg"]
    assert raw["within_thesis"] < comp["within_thesis"] / 2


@pytest.mark.notebook
def test_timing_far_below_the_thesis(results):
    timing = results["timing_ms"]
    assert 0 < timing["extract_sim_ms"] < 10  # the thesis: over 500 ms; goal 2 ms
    assert 0 < timing["extract_intel_ms"] < 10
    assert timing["extract_sim_ms"] < timing["match_sim_ms"] < 50


@pytest.mark.notebook
def test_line_matcher_beside_the_histogram_matchers(results):
    acc = results["accuracy"]
    assert set(MATCHERS) <= set(acc)
    lines = acc["lines"]
    assert lines["unusable"] == 0
    assert lines["translation_median_cm"] < 0.4
    assert lines["translation_max_cm"] < 2.0
    assert lines["rotation_median_deg"] < 0.03
    # As good as the improved histogram matcher, better than the thesis-exact one.
    assert lines["translation_median_cm"] < 1.5 * acc["histogram"]["translation_median_cm"]
    assert lines["translation_median_cm"] < acc["thesis_f15"]["translation_median_cm"] / 2
    # The thesis-exact matcher's 1 cm and 0.1 deg bins: worse than the line matcher's median in
    # rotation too.
    assert acc["thesis_f15"]["rotation_median_deg"] > 2 * lines["rotation_median_deg"]
    assert all(acc[key]["ms_per_pair"] < 100 for key in MATCHERS)  # inside a 10 Hz update


@pytest.mark.notebook
def test_reproduction_rows(results):
    assert all(row["note"] for row in results["reproduction"] if row["status"] != "reproduced")


@pytest.mark.notebook
def test_glued_numbers_are_plain_and_agree(results):
    from support import line_extraction as ch

    values = ch.glue_values(results)
    assert all(k.startswith("ch09_") and type(v) in (int, float) for k, v in values.items())
    # The thesis's half second against ours: hundreds of times faster.
    assert values["ch09_speedup_sim"] > 50
    assert 0 < values["ch09_comp_median_drho_mm"] < 10  # inside the thesis's 1 cm
