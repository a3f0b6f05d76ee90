"""Chapter 5 (filter selection) runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def results(executed):
    return executed("05_filter_selection")


@pytest.mark.notebook
def test_chapter_05_records_quick_mode(results):
    assert results["quick"] is True
    assert results["seed"] == 2011
    assert results["filters"] == [0, 5, 10, 15, 20]
    assert results["sweep"]["trials"] == 5 * 3 + 2 * 1


@pytest.mark.notebook
def test_peak_counts_against_section_3_3_3(results):
    peaks = results["peak_counts"]
    assert peaks["thesis"] == {"0": 3, "15": [15, 20]}
    assert peaks["scans"] == 44 and 0 < peaks["hallway_scans"] < 44
    f = peaks["by_filter"]
    for row in f.values():
        assert row["min"] <= row["median"] <= row["max"]
    # "the maximum value in any bin was 3": raw directions are spread thin (in the room).
    assert f["0"]["median in the room"] <= 5 and f["0"]["median"] <= 5
    # Filter 15 raises the peak to the order of the thesis's 15-20.
    assert f["15"]["median"] >= 10
    assert f["15"]["median in the room"] > 2.5 * f["0"]["median in the room"]
    assert f["5"]["median"] < f["15"]["median"]
    # Grazing beams along the hallway's walls are far apart: peaks even without a filter.
    assert f["0"]["median in the hallway"] > 3 * f["0"]["median in the room"]


@pytest.mark.notebook
def test_low_filter_settings_pick_up_heading_error(results):
    room = results["thesis_room_part"]
    assert set(room) == {"0", "5", "10", "15", "20"}
    assert room["0"]["heading σ (°)"] > 10 * room["15"]["heading σ (°)"]
    for setting in ("10", "15", "20"):
        assert room[setting]["heading σ (°)"] < 5.0
        assert room[setting]["position median (cm)"] < room["0"]["position median (cm)"] / 3
    assert room["0"]["trials with a wrong turn"] >= 1
    assert room["15"]["trials with a wrong turn"] == 0


@pytest.mark.notebook
def test_best_filter_and_paths(results):
    best = results["best_filter"]
    assert best["thesis"] == [10, 15]
    assert 10 <= best["room_part_rms"] <= 20
    assert best["room_part_rms_cm"] < 50.0
    assert best["room_part_rms_cm"] == pytest.approx(min(best["room_rms_cm"].values()))
    assert len(results["comparison"]) == 7
    paths = results["paths"]
    assert paths["15"]["ending_in_view"] == paths["15"]["trials"] == 3
    assert paths["15"]["final_position_median_cm"] < paths["5"]["final_position_median_cm"]


@pytest.mark.notebook
def test_improved_matcher_needs_no_filter(results):
    improved = results["improved_whole_run"]
    thesis = results["thesis_whole_run"]
    assert set(improved) == {"0", "15"}
    assert improved["0"]["position median (cm)"] < 3.0
    assert improved["0"]["position median (cm)"] < thesis["15"]["position median (cm)"] / 4
