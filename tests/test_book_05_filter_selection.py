"""Chapter 5 (filter selection) runs headless in quick mode and records the right numbers."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def results(executed):
    return executed("05_filter_selection")


@pytest.mark.notebook
def test_every_filter_setting_has_its_statistics(results):
    sweep = results["sweep"]
    assert sweep["computed"] + sweep["cached"] == sweep["trials"]
    whole, room = results["thesis_whole_run"], results["thesis_room_part"]
    assert set(whole) == set(room) == {str(f) for f in results["filters"]}
    # The room part is the start of the flight: no more wrong turns than the whole of it.
    for f in whole:
        assert room[f]["trials with a wrong turn"] <= whole[f]["trials with a wrong turn"]


@pytest.mark.notebook
def test_peak_counts_against_section_3_3_3(results):
    peaks = results["peak_counts"]
    # A scan a second along the 44 s of Profile 3, part of them in the hallway.
    assert peaks["scans"] == 44 and 0 < peaks["hallway_scans"] < 44
    f = peaks["by_filter"]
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
    assert room["0"]["heading σ (°)"] > 10 * room["15"]["heading σ (°)"]
    for setting in ("10", "15", "20"):
        assert room[setting]["heading σ (°)"] < 5.0
        assert room[setting]["position median (cm)"] < room["0"]["position median (cm)"] / 3
    assert room["0"]["trials with a wrong turn"] >= 1
    assert room["15"]["trials with a wrong turn"] == 0


@pytest.mark.notebook
def test_best_filter_and_paths(results):
    best = results["best_filter"]
    # The thesis: "between 10 and 15"; in quick mode (12 s) 20 may edge ahead.
    assert 10 <= best["room_part_rms"] <= 20
    assert best["room_part_rms_cm"] < 50.0
    assert best["room_part_rms_cm"] == pytest.approx(min(best["room_rms_cm"].values()))
    assert best["room_rms_cm"][str(best["room_part_rms"])] == pytest.approx(
        best["room_part_rms_cm"]
    )
    paths = results["paths"]
    assert paths["15"]["ending_in_view"] == paths["15"]["trials"]
    assert paths["15"]["final_position_median_cm"] < paths["5"]["final_position_median_cm"]


@pytest.mark.notebook
def test_improved_matcher_needs_no_filter(results):
    improved = results["improved_whole_run"]
    thesis = results["thesis_whole_run"]
    assert improved["0"]["position median (cm)"] < 3.0
    assert improved["0"]["position median (cm)"] < thesis["15"]["position median (cm)"] / 4
