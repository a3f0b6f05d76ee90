"""Chapter 6 (2D vs 3D) runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import pytest

PROFILES = ("p4", "p1")
MODES = ("2d", "3d")


@pytest.fixture(scope="module")
def results(executed):
    return executed("06_2d_vs_3d")


@pytest.mark.notebook
def test_chapter_06_records_quick_mode(results):
    assert results["quick"] is True
    assert results["seed"] == 2011
    assert (results["trials"], results["realistic_trials"], results["improved_trials"]) == (3, 2, 2)
    assert results["duration_s"] == 24.0
    # 8 snapshot settings x 3, 4 realistic x 2, 6 improved x 2.
    assert results["sweep"]["trials"] == 44
    assert results["sweep"]["computed"] + results["sweep"]["cached"] == 44
    for figure in ("fig4_11", "fig4_12"):
        assert all(results[figure][m]["trials"] == 3 for m in MODES)


@pytest.mark.notebook
def test_whole_circle_search_turns_in_the_hallway_and_the_bound_does_not(results):
    wrong = results["wrong_turns"]
    # Profile 4 hovers in the hallway from 17 s to 29 s: the half turns happen there.
    assert results["profile4_hallway_s"] == pytest.approx([17.0, 28.8], abs=0.1)
    assert wrong["p4_exact_2d"] + wrong["p4_exact_3d"] >= 5  # of 6 trials
    first, last = wrong["p4_first_time_s"]
    assert 17.0 <= first <= last <= 28.8
    assert wrong["p4_in_hallway"] == wrong["p4_exact_2d"] + wrong["p4_exact_3d"]
    assert all(wrong[f"{p}_bounded_{m}"] == 0 for p in PROFILES for m in MODES)
    for figure in ("fig4_11", "fig4_12"):
        assert all(results[figure][m]["wrong_turns"] == 0 for m in MODES)
    # With common seeds a bounded trial is its whole-circle twin until the first wrong turn or
    # rescued tie, to the last digit; Profile 4 splits at about 20 s of its 24 s.
    assert results["bounded_equals_exact_before_split"] is True
    compared = dict(
        zip(
            results["bounded_vs_exact"]["setting"],
            results["bounded_vs_exact"]["scans compared before the split"],
            strict=True,
        )
    )
    assert compared["P1 2D"] == compared["P1 3D"] == 3 * 240  # no split: 24 s at 10 Hz
    assert 3 * 190 <= compared["P4 2D"] < 3 * 240


@pytest.mark.notebook
def test_spread_ratios_are_the_final_sigmas_and_errors_are_sane(results):
    for figure in ("fig4_11", "fig4_12"):
        entry = results[figure]
        ratio = entry["sigma_ratio_3d_over_2d"]
        for axis in ("x", "y"):
            assert ratio[f"{axis}_final"] == pytest.approx(
                entry["3d"][f"{axis}_std_cm"] / entry["2d"][f"{axis}_std_cm"], rel=1e-9
            )
            assert 0.0 < ratio[f"{axis}_mean_over_run"] < 20.0
        assert ratio["heading_final"] == pytest.approx(
            entry["3d"]["heading_std_deg"] / entry["2d"]["heading_std_deg"], rel=1e-9
        )
        for mode in MODES:
            stats = entry[mode]
            # The thesis-exact matcher drifts by decimetres in 24 s, never by tens of metres.
            assert 5.0 < stats["position_mean_cm"] < 300.0
            assert stats["position_mean_cm"] <= stats["position_worst_cm"]
            assert abs(stats["heading_mean_deg"]) < 10.0


@pytest.mark.notebook
def test_in_scan_motion_makes_the_thesis_matcher_drift_more(results):
    scans = results["realistic_scans"]
    ratios = [scans[f"{p}_{m}"]["position_ratio"] for p in PROFILES for m in MODES]
    assert sum(ratios) / len(ratios) > 1.2
    for key, entry in scans.items():
        assert entry["realistic_trials"] == 2
        assert entry["position_ratio"] == pytest.approx(
            entry["realistic_position_mean_cm"] / entry["snapshot_position_mean_cm"]
        ), key
    # Bent scans turn the heading one way: several degrees after 24 s in 2D.
    assert scans["p1_2d"]["realistic_heading_mean_deg"] < -3.0
    assert scans["p4_2d"]["realistic_heading_mean_deg"] < -3.0


@pytest.mark.notebook
def test_improved_matcher_and_levelling(results):
    improved = results["improved"]
    assert set(improved) == {f"{p}_{m}" for p in PROFILES for m in ("2d", "3d", "3d_levelled")}
    thesis_room = results["fig4_12"]["2d"]["position_mean_cm"]
    for mode in ("2d", "3d", "3d_levelled"):
        room = improved[f"p1_{mode}"]
        assert room["position_mean_cm"] < 10.0 and abs(room["heading_mean_deg"]) < 0.5
        assert room["position_mean_cm"] < thesis_room / 5
        assert improved[f"p4_{mode}"]["position_worst_cm"] < 100.0
    # Levelling changes the 3D run (the scans it matches are others).
    assert improved["p1_3d_levelled"]["x_mean_cm"] != improved["p1_3d"]["x_mean_cm"]
    ratio = results["improved_sigma_ratio"]
    assert set(ratio) == {"p4_3d", "p4_levelled", "p1_3d", "p1_levelled"}


@pytest.mark.notebook
def test_reproduction_rows(results):
    rows = {row["ref"]: row for row in results["reproduction"]}
    assert set(rows) == {"Fig 4.11", "Fig 4.12"}
    for ref, figure in (("Fig 4.11", "fig4_11"), ("Fig 4.12", "fig4_12")):
        ratio = results[figure]["sigma_ratio_3d_over_2d"]
        expected = {
            "Fig 4.11": ratio["y_final"],
            "Fig 4.12": max(ratio["x_final"], ratio["y_final"]),
        }
        assert rows[ref]["status"] == ("reproduced" if expected[ref] > 1.25 else "differs")
        assert "±45°" in rows[ref]["note"]
