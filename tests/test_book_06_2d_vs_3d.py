"""Chapter 6 (2D vs 3D) runs headless in quick mode; its numbers against the flights, the
thesis's findings and what the definitions of its statistics imply."""

from __future__ import annotations

from pathlib import Path

import pytest

from ladar_core.evaluation.results import STATUSES, target_refs

PROFILES = ("p4", "p1")
MODES = ("2d", "3d")
TARGETS = Path(__file__).resolve().parents[1] / "data" / "thesis_targets.md"


@pytest.fixture(scope="module")
def results(executed):
    return executed("06_2d_vs_3d")


def _figure_stats(results):
    for figure in ("fig4_11", "fig4_12"):
        for mode in MODES:
            yield results[figure][mode]


@pytest.mark.notebook
def test_every_trial_is_counted_once(results):
    sweep = results["sweep"]
    assert sweep["computed"] + sweep["cached"] == sweep["trials"]
    # Every setting is in the sweep once: whole-circle snapshot (as many trials as the bounded
    # ones), bounded snapshot (the figures), bounded realistic and improved.
    snapshot = 2 * sum(stats["trials"] for stats in _figure_stats(results))
    realistic = sum(e["realistic_trials"] for e in results["realistic_scans"].values())
    improved = sum(e["trials"] for e in results["improved"].values())
    assert sweep["trials"] == snapshot + realistic + improved


@pytest.mark.notebook
def test_whole_circle_search_turns_in_the_hallway_and_the_bound_does_not(results):
    wrong = results["wrong_turns"]
    trials = results["fig4_11"]["2d"]["trials"]
    # Profile 4 hovers in the hallway from 17 s to 29 s: the half turns happen there.
    assert results["profile4_hallway_s"] == pytest.approx([17.0, 28.8], abs=0.1)
    assert wrong["p4_exact_2d"] + wrong["p4_exact_3d"] >= 2 * trials - 1  # (nearly) every one
    first, last = wrong["p4_first_time_s"]
    assert 17.0 <= first <= last <= 28.8
    assert wrong["p4_in_hallway"] == wrong["p4_exact_2d"] + wrong["p4_exact_3d"]
    assert all(wrong[f"{p}_bounded_{m}"] == 0 for p in PROFILES for m in MODES)
    assert all(stats["wrong_turns"] == 0 for stats in _figure_stats(results))
    # With common seeds a bounded trial is its whole-circle twin until the first wrong turn or
    # rescued tie, to the last digit; Profile 4 splits at about 20 s.
    assert results["bounded_equals_exact_before_split"] is True
    pairs = results["bounded_vs_exact"]
    compared = dict(zip(pairs["setting"], pairs["scans compared before the split"], strict=True))
    scans = 10 * results["duration_s"]  # 10 Hz over the flown part of each profile
    assert compared["P1 2D"] == compared["P1 3D"] == trials * scans  # no split
    assert trials * 19.0 * 10 <= compared["P4 2D"] < trials * scans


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
            # The thesis's matcher (bounded) drifts by decimetres, never by tens of metres.
            assert 5.0 < stats["position_mean_cm"] < 300.0
            assert abs(stats["heading_mean_deg"]) < 10.0


@pytest.mark.notebook
def test_in_scan_motion_makes_the_thesis_matcher_drift_more(results):
    scans = results["realistic_scans"]
    ratios = [scans[f"{p}_{m}"]["position_ratio"] for p in PROFILES for m in MODES]
    assert sum(ratios) / len(ratios) > 1.2
    for key, entry in scans.items():
        assert entry["position_ratio"] == pytest.approx(
            entry["realistic_position_mean_cm"] / entry["snapshot_position_mean_cm"]
        ), key
        assert entry["snapshot_position_mean_cm"] == pytest.approx(
            results["fig4_11" if key.startswith("p4") else "fig4_12"][key[-2:]]["position_mean_cm"]
        )
    # Bent scans turn the heading one way: several degrees in 2D.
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
        assert improved[f"p4_{mode}"]["wrong_turns"] == 0
    # Levelling changes the 3D run (the scans it matches are others).
    assert improved["p1_3d_levelled"]["x_mean_cm"] != improved["p1_3d"]["x_mean_cm"]
    ratio = results["improved_sigma_ratio"]
    assert set(ratio) == {"p4_3d", "p4_levelled", "p1_3d", "p1_levelled"}


@pytest.mark.notebook
def test_reproduction_rows(results):
    rows = {row["ref"]: row for row in results["reproduction"]}
    assert set(rows) == {"Fig 4.11", "Fig 4.12"} <= set(target_refs(TARGETS))
    for ref, figure in (("Fig 4.11", "fig4_11"), ("Fig 4.12", "fig4_12")):
        assert rows[ref]["status"] in STATUSES
        ratio = results[figure]["sigma_ratio_3d_over_2d"]
        # The thesis: 3D ends more spread out (y on Profile 4, either axis on Profile 1).
        wider = ratio["y_final"] if ref == "Fig 4.11" else max(ratio["x_final"], ratio["y_final"])
        assert rows[ref]["status"] == ("reproduced" if wider > 1.25 else "differs")
