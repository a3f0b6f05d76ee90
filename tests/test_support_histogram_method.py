"""The chapter 3 support module (book/support/histogram_method.py), without running the chapter."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from ladar_core.frames import compose, relative
from support import histogram_method as ch


def _result(x_m, y_m, psi_deg, usable=True):
    return SimpleNamespace(pose=np.array([x_m, y_m, math.radians(psi_deg)]), usable=usable)


def test_failure_kinds():
    move = np.array([0.1, 0.05, math.radians(2.0)])
    assert ch.failure_kind(_result(0.11, 0.04, 2.05), move) == "right"
    assert ch.failure_kind(_result(0.1, 0.05, 92.3), move) == "rotation_90k"
    assert ch.failure_kind(_result(0.1, 0.05, -178.5), move) == "rotation_90k"
    assert ch.failure_kind(_result(0.1, 0.05, 47.0), move) == "other"
    assert ch.failure_kind(_result(0.1, 2.05, 2.0), move) == "translation_2m"
    assert ch.failure_kind(_result(0.6, 0.05, 2.0), move) == "other"
    assert ch.failure_kind(_result(0.1, 0.05, 2.0, usable=False), move) == "unusable"


def test_box_room_is_closed():
    room = ch.box_room(9, 2, "narrow")
    assert room.segments.shape == (4, 2, 2)
    assert room.bounds() == (0.0, 0.0, 9.0, 2.0)
    # Every corner is the end of one wall and the start of the next.
    np.testing.assert_array_equal(room.segments[:, 1], np.roll(room.segments[:, 0], -1, axis=0))


def test_segment_angles_exact_without_noise_scattered_with_it(ant, ld_oem):
    clean, noisy = ch.segment_angle_scans(ant, ld_oem, np.random.default_rng(1))
    spread = ch.segment_angle_spread(clean, noisy)
    # 3.9 mm range steps on points 1.7 cm apart: a few degrees at most.
    assert spread["noise_free_max_deg"] < 15
    # 2 cm noise across points 1.7 cm apart: directions scatter by tens of degrees.
    assert spread["noisy_sigma_deg"] > 25


def test_the_pair_has_the_thesis_motion(ant, ld_oem):
    pair = ch.the_pair(ant, ld_oem, np.random.default_rng(2))
    np.testing.assert_allclose(pair.truth, [0.10, 0.56, math.radians(-4.1)], atol=1e-12)
    np.testing.assert_allclose(relative(pair.pose_ref, pair.pose_cur), pair.truth, atol=1e-12)
    assert pair.scan_ref.n_valid > 600 and pair.scan_cur.n_valid > 600


def test_random_pairs_are_small_motions_on_the_floor(ant, ld_oem):
    pairs = ch.random_pairs(ant, ld_oem, 5, np.random.default_rng(3))
    assert len(pairs) == 5
    for a, b, truth in pairs:
        assert math.hypot(truth[0], truth[1]) <= 0.2 + 1e-12
        assert abs(truth[2]) <= math.radians(5) + 1e-12
        assert len(a) == len(b) == 720


def test_accuracy_of_a_perfect_and_of_a_declining_matcher(ant, ld_oem):
    pairs = ch.random_pairs(ant, ld_oem, 3, np.random.default_rng(4))
    truths = {id(a): t for a, _, t in pairs}

    class Perfect:
        def match(self, a, b):
            return SimpleNamespace(pose=truths[id(a)] + [0.01, 0.0, 0.0], usable=True)

    class Declines(Perfect):
        def match(self, a, b):
            r = super().match(a, b)
            r.usable = a is not pairs[0][0]
            return r

    record = ch.accuracy({"improved": Perfect(), "thesis_f15": Declines()}, pairs)
    assert record["pairs"] == 3
    assert record["improved"]["translation_median_cm"] == pytest.approx(1.0)
    assert record["improved"]["rotation_median_deg"] == pytest.approx(0.0, abs=1e-9)
    assert record["improved"]["unusable"] == 0
    assert record["thesis_f15"]["unusable"] == 1
    table = ch.accuracy_table(record)
    assert list(table.index) == ["improved", "thesis-exact, filter 15"]


def test_filter_raises_the_angle_peaks(ant, ld_oem):
    poses = np.array([[3.5, 11.0, 0.3], [17.0, 4.0, -2.0], [10.0, 12.0, 1.0]])
    record, table = ch.peak_counts(ant, ld_oem, poses, np.random.default_rng(5))
    raw, filtered = record["noise_2cm"]["0"]["mean"], record["noise_2cm"]["15"]["mean"]
    assert raw < 8 and filtered > 2 * raw
    assert record["noise_0.91cm"]["15"]["mean"] > filtered  # less noise, taller peaks
    assert record["positions"] == 3
    assert len(table) == len(ch.FILTER_SETTINGS)


def test_filter_smooths_walls_and_smears_corners(ant, ld_oem):
    effect = ch.filter_effect(ant, ld_oem, np.random.default_rng(6)).record
    rms = effect["near_wall_rms_cm"]
    assert 1.0 < rms["measured"] < 3.0 and rms["filtered"] < rms["measured"] / 2
    off = effect["corner_pole_max_offset_cm"]
    assert off["measured"] < 10 < off["filtered"]


def test_explorer_matches_what_the_matchers_give(ant, ld_oem):
    from ladar_core.matchers import HistogramMatcher

    pair = ch.the_pair(ant, ld_oem, np.random.default_rng(7))
    noise = np.random.SeedSequence([7, 8])
    explore = ch.Explorer(pair, ld_oem, HistogramMatcher(), noise)
    motion = np.array([-0.30, 0.20, math.radians(8.0)])
    got = explore(dx_cm=-30.0, dy_cm=20.0, dpsi_deg=8.0, filter_setting=15, draw=False)
    np.testing.assert_allclose(got["truth"], motion, atol=1e-12)
    direct = ch.match_directly(pair, ld_oem, motion, noise)
    for name in ("thesis", "improved"):
        np.testing.assert_array_equal(got[name], direct[name])
    np.testing.assert_allclose(got["improved"][:2], motion[:2], atol=0.01)
    end = compose(pair.pose_ref, motion)
    np.testing.assert_allclose(relative(pair.pose_ref, end), motion, atol=1e-12)


def test_explorer_widget_builds_its_sliders(ant, ld_oem):
    pytest.importorskip("ipywidgets")
    from ladar_core.matchers import HistogramMatcher

    pair = ch.the_pair(ant, ld_oem, np.random.default_rng(8))
    box = ch.Explorer(pair, ld_oem, HistogramMatcher(), np.random.SeedSequence(1)).widget()
    sliders = box.children[0].children
    assert [s.value for s in sliders] == [10.0, 56.0, -4.1, 15]
