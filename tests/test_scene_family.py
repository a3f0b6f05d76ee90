"""The seeded scene family (ladar_core.sim.scene_family): replayable, varied, and every path
clear of the walls."""

from __future__ import annotations

import collections
import math

import numpy as np
import pytest

from ladar_core.sim.scene_family import (
    CLEARANCE,
    FIELDS_OF_VIEW_DEG,
    KINDS,
    MAX_SPEED,
    MAX_TURN_RATE,
    family,
    family_member,
)


@pytest.fixture(scope="module")
def members():
    return family(60)


def test_a_member_is_replayed_from_its_seed_alone():
    a, b = family_member(17), family_member(17)
    assert np.array_equal(a.scene.segments, b.scene.segments)
    assert np.array_equal(a.trajectory.poses, b.trajectory.poses)
    assert a.parameters() == b.parameters()
    assert np.array_equal(a.simulate().scans[5].ranges, b.simulate().scans[5].ranges)
    assert not np.array_equal(family_member(18).trajectory.poses[:10], a.trajectory.poses[:10])


def test_the_family_covers_every_kind_and_field_of_view(members):
    kinds = collections.Counter(m.kind for m in members)
    assert set(kinds) == set(KINDS) and min(kinds.values()) >= 5
    fovs = {m.parameters()["fov_deg"] for m in members}
    assert fovs == set(FIELDS_OF_VIEW_DEG)
    assert {m.sensor.scan_rate for m in members} == {5.0, 10.0, 20.0, 40.0}
    ends = {m.features.get("corridor_end") for m in members} - {None}
    assert ends == {"open", "closed"}


def test_every_path_keeps_clear_of_the_walls_within_the_speed_and_turn_limits(members):
    for m in members:
        poses, times = m.trajectory.poses, m.trajectory.times
        assert m.scene.distance_to_walls(poses[:, :2]).min() >= CLEARANCE, m.seed
        step = np.diff(times)
        speed = np.hypot(*np.diff(poses[:, :2], axis=0).T) / step
        turn = np.abs(np.diff(np.unwrap(poses[:, 2]))) / step
        assert speed.max() <= MAX_SPEED * 1.001, m.seed
        assert turn.max() <= MAX_TURN_RATE * 1.02, m.seed
        assert 12.0 <= m.trajectory.duration <= 30.0


def test_a_partial_scanner_is_centred_forward_and_a_full_one_covers_the_turn(members):
    for m in members:
        s = m.sensor
        if s.is_full_turn:
            assert s.n_beams * s.angular_resolution == pytest.approx(2 * math.pi)
        else:
            assert s.start_angle == pytest.approx(-0.5 * s.field_of_view)
        assert 0.005 <= m.noise_sigma <= 0.03


def test_a_simulated_member_sees_its_walls():
    member = family_member(1)
    run = member.simulate()
    assert len(run.scans) == pytest.approx(
        member.trajectory.duration * member.sensor.scan_rate, abs=2
    )
    valid = np.mean([np.isfinite(s.ranges).mean() for s in run.scans])
    assert valid > 0.5


@pytest.mark.parametrize("seed", [-1, 1.5, True, "3"])
def test_bad_seeds_are_refused(seed):
    with pytest.raises(ValueError, match="seed"):
        family_member(seed)
