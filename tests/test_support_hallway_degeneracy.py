"""The chapter 8 support module: the cart walk, progress along a path, a run's scores, the shape
of a correlation peak and the filter comparison's summary, on inputs whose answers are known."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from support import hallway_degeneracy as ch


def test_walk_geometry():
    walk = ch.hallway_walk(end_y=-23.0)
    # Start at (17, 12) heading east; end in the lane, 35 m down the hallway, heading south.
    assert walk.poses[0] == pytest.approx([17.0, 12.0, 0.0])
    assert walk.poses[-1, :2] == pytest.approx([22.2, -23.0], abs=0.02)
    # Legs: 4.2 m east, a quarter turn of radius 1 m, 34 m south, at 1 m/s.
    length = 4.2 + math.pi / 2 + 34.0
    assert walk.path_length == pytest.approx(length, abs=0.02)
    assert walk.duration == pytest.approx(length, abs=0.02)
    speed = np.hypot(*np.diff(walk.poses[:, :2], axis=0).T) / np.diff(walk.times)
    assert speed == pytest.approx(1.0, abs=1e-4)  # chords of the turn a little short
    assert ch.door_time(walk) == pytest.approx(4.2 + math.pi / 2, abs=0.02)


def test_walk_weave_and_steady_heading():
    steady = ch.hallway_walk(weave_deg=0.0, end_y=-8.0)
    wavering = ch.hallway_walk(weave_deg=3.0, end_y=-8.0)
    hall = steady.poses[:, 1] < 10.0
    assert steady.poses[hall, 2] == pytest.approx(-math.pi / 2)
    deviation = np.degrees(wavering.poses[:, 2] - steady.poses[:, 2])
    assert np.abs(deviation).max() == pytest.approx(3.0, abs=0.01)


def test_along_track_forward_backward_and_standing():
    truth = np.column_stack([np.arange(6.0), np.zeros(6), np.zeros(6)])  # 1 m steps along x
    progress, steps, drop = ch.along_track(truth, truth)
    assert progress == pytest.approx(np.arange(6.0))
    assert drop == pytest.approx(0.0)
    back = truth.copy()
    back[:, 0] = [0, 1, 2, 1, 0, 1]  # two steps back after two forward
    progress, steps, drop = ch.along_track(back, truth)
    assert steps == pytest.approx([1, 1, -1, -1, 1])
    assert drop.max() == pytest.approx(2.0)
    sideways = truth.copy()
    sideways[:, :2] = np.column_stack([np.zeros(6), np.arange(6.0)])  # moves across, not along
    assert ch.along_track(sideways, truth)[0] == pytest.approx(0.0)


def _run(n=50, step=0.1):
    """A fake run: straight south down the hallway (y below 11 m) at ``step`` m per scan."""
    y = 10.0 - step * np.arange(n)
    poses = np.column_stack([np.full(n, ch.LANE_X), y, np.full(n, -math.pi / 2)])
    return SimpleNamespace(truth=SimpleNamespace(poses=poses, times=0.1 * np.arange(n)))


def _od(poses, times):
    return SimpleNamespace(poses=poses, times=times, n_unusable=0)


def test_score_of_a_perfect_and_a_stalled_estimate():
    run = _run()
    n = len(run.truth.times)
    truth_rel = np.column_stack([0.1 * np.arange(n), np.zeros(n), np.zeros(n)])  # body frame
    perfect = ch.score(_od(truth_rel, run.truth.times), run)
    assert perfect["progress_m"] == pytest.approx(perfect["true_progress_m"])
    assert perfect["true_progress_m"] == pytest.approx(0.1 * (n - 1))
    assert perfect["final_position_m"] == pytest.approx(0.0, abs=1e-9)
    assert perfect["jump_share_hallway"] == 0
    assert perfect["flipped_share_hallway"] == 0
    stalled = ch.score(_od(np.zeros((n, 3)), run.truth.times), run)
    assert stalled["progress_m"] == pytest.approx(0.0)
    assert stalled["final_position_m"] == pytest.approx(0.1 * (n - 1))
    turned = np.zeros((n, 3))
    turned[:, 2] = math.pi
    assert ch.score(_od(turned, run.truth.times), run)["flipped_share_hallway"] == 1.0
    jumpy = truth_rel.copy()
    jumpy[25:, 0] -= 1.0  # one step of 1 m back
    rec = ch.score(_od(jumpy, run.truth.times), run)
    assert rec["jump_share_hallway"] == pytest.approx(1 / (n - 1))
    assert rec["backward_jump_share"] == 1.0
    assert rec["max_backward_m"] == pytest.approx(0.9)


def test_peak_shape_of_a_spike_and_a_flat_curve():
    spike = np.zeros(400)
    spike[3] = 1.0
    width, contrast, rival = ch.peak_shape(spike, 1.0, 10.0)
    assert (width, contrast, rival) == (1.0, 1.0, 0.0)
    x = np.arange(-200, 200)
    gauss = np.roll(np.exp(-0.5 * (x / 5.0) ** 2), 200)  # σ 5 bins, centred on shift 0
    width, contrast, _ = ch.peak_shape(gauss, 1.0, 10.0)
    assert width == pytest.approx(2 * math.sqrt(2 * math.log(2)) * 5.0, abs=1.5)  # FWHM
    assert contrast == pytest.approx(1.0, abs=1e-3)
    flat = 1.0 + 0.01 * np.random.default_rng(0).random(400)
    width, contrast, rival = ch.peak_shape(flat, 1.0, 10.0)
    assert contrast < 0.02
    assert rival > 0.98


def test_filter_summary_ranks_and_averages():
    def walk(jumps):
        scores = {
            f"thesis_f{s}": dict.fromkeys(ch.FILTER_COLUMNS, 0.0)
            | {"jump_share_hallway": j, "rms_position_m": 10 * j}
            for s, j in zip((5, 10), jumps, strict=True)
        }
        scores["improved"] = dict.fromkeys(ch.FILTER_COLUMNS, 0.0)
        for rec in scores.values():
            rec |= {"true_progress_m": 20.0, "final_heading_deg": 0.5}
        return {"scores": scores, "paths": dict.fromkeys(scores), "held_speed": 1.1}

    record, table, paths = ch.filter_summary([walk((0.3, 0.1)), walk((0.1, 0.3))], (5, 10))
    assert record["thesis_f5"]["jump_share_hallway"]["mean"] == pytest.approx(0.2)
    assert record["thesis_f5"]["jump_share_hallway"]["std"] == pytest.approx(math.sqrt(0.02))
    assert record["true_progress_m"] == 20.0
    assert list(table.index) == ["thesis-exact, filter 5", "thesis-exact, filter 10", "improved"]
    assert record["improved_held_speed_mps"] == [1.1, 1.1]
    record, _, _ = ch.filter_summary([walk((0.3, 0.1))], (5, 10))
    assert record["ranking_by_jump_share_hallway"] == [10, 5]
    assert record["ranking_by_rms_position_m"] == [10, 5]
    assert len(paths["improved"]) == 2


def test_the_pair_is_degenerate_along_the_hallway():
    pair = ch.first_complete_pair(np.random.default_rng([2011, 1]))  # the chapter's draws
    assert pair.thesis.usable and pair.improved.usable
    rec = ch.pair_record(pair)
    assert rec["along_contrast"] < 0.3 < 0.9 < rec["across_contrast"]
    # Few points on walls across the hallway, many on walls along it; never degenerate across.
    assert rec["improved_support"]["along"] < 0.1 * rec["improved_support"]["across"]
    assert rec["improved_degenerate"] == [True, False]
    assert not np.isfinite(rec["improved_sigma_mm"][0])
    assert abs(rec["improved_pose"][1]) < 0.01  # truth: no motion across
