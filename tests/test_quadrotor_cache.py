"""The on-disk cache of the replayed built-in profiles (``LADAR_CACHE_DIR``)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from ladar_core.vehicle import (
    CACHE_ENV,
    PROFILE_NAMES,
    builtin_profile,
    builtin_profiles,
    profile_commands,
    simulate_flights,
)

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def replayed():
    """The four flights replayed from the command files, not through any cache."""
    series = [profile_commands(n) for n in PROFILE_NAMES]
    return {flight.name: flight for flight in simulate_flights(series)}


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """``builtin_profile`` with an empty in-memory cache and ``LADAR_CACHE_DIR`` at tmp_path;
    the in-memory cache is emptied again afterwards, so that no other test sees these flights."""
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    builtin_profiles._builtin_profiles.cache_clear()
    yield tmp_path / "cache"
    builtin_profiles._builtin_profiles.cache_clear()


def cache_files(directory):
    return sorted((directory / "quadrotor").glob("builtin-profiles-*.npz"))


def assert_same_flight(a, b):
    assert a.name == b.name
    for attribute in ("velocities", "body_rates", "rotor_speeds", "yaw"):
        assert np.array_equal(getattr(a, attribute), getattr(b, attribute)), attribute
    for attribute in ("times", "positions", "attitudes"):
        assert np.array_equal(getattr(a.trajectory, attribute), getattr(b.trajectory, attribute))
    assert np.array_equal(a.commands.as_array(), b.commands.as_array())
    assert np.array_equal(a.commands.times, b.commands.times)
    assert np.array_equal(a.commands.initial_position, b.commands.initial_position)
    assert a.commands.initial_yaw == b.commands.initial_yaw


def no_replay(monkeypatch):
    """Make a replay fail loudly: what follows must come from the cache file."""

    def refuse(*args, **kwargs):
        raise AssertionError("replayed although a valid cache file was there")

    monkeypatch.setattr(builtin_profiles, "_simulate_states", refuse)


def replay_from(monkeypatch, flights):
    """Count replays, and answer them with the states of ``flights`` (already replayed once)."""
    calls = []
    states = np.stack(
        [
            np.column_stack(
                [
                    f.trajectory.positions,
                    f.velocities,
                    f.trajectory.attitudes[:, :2],
                    f.yaw,
                    f.body_rates,
                    f.rotor_speeds,
                ]
            )
            for f in (flights[name] for name in PROFILE_NAMES)
        ],
        axis=1,
    )

    def replay(series, **kwargs):
        calls.append(len(series))
        return series, flights[PROFILE_NAMES[0]].times, states

    monkeypatch.setattr(builtin_profiles, "_simulate_states", replay)
    return calls


def test_stored_then_loaded_flights_equal_the_replayed_ones(fresh, monkeypatch, replayed):
    first = {name: builtin_profile(name) for name in PROFILE_NAMES}
    (path,) = cache_files(fresh)
    with np.load(path) as stored:
        assert stored["states"].shape == (replayed["profile1"].times.size, 4, 16)
    for name in PROFILE_NAMES:
        assert_same_flight(first[name], replayed[name])
    builtin_profiles._builtin_profiles.cache_clear()
    no_replay(monkeypatch)
    for name in PROFILE_NAMES:
        assert_same_flight(builtin_profile(name), replayed[name])


@pytest.mark.parametrize(
    "damage",
    ["garbage", "truncated", "empty", "wrong_shape", "not_finite", "other_times", "pickled"],
)
def test_a_damaged_cache_file_is_replayed_and_overwritten(fresh, monkeypatch, replayed, damage):
    calls = replay_from(monkeypatch, replayed)
    builtin_profile("profile2")
    assert calls == [4]
    (path,) = cache_files(fresh)
    good = path.read_bytes()
    with np.load(path) as stored:
        times, states = stored["times"], stored["states"]
    if damage == "garbage":
        path.write_bytes(b"not a numpy file at all" * 10)
    elif damage == "truncated":
        path.write_bytes(good[: len(good) // 2])
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "wrong_shape":
        np.savez(path, times=times, states=states[:, :3])
    elif damage == "not_finite":
        np.savez(path, times=times, states=np.where(states == states[5, 1, 0], np.nan, states))
    elif damage == "other_times":
        np.savez(path, times=times + 0.01, states=states)
    elif damage == "pickled":
        np.savez(path, times=times, states=np.array([object()] * 3, dtype=object))
    builtin_profiles._builtin_profiles.cache_clear()
    for name in PROFILE_NAMES:
        assert_same_flight(builtin_profile(name), replayed[name])
    assert calls == [4, 4]
    assert cache_files(fresh) == [path]
    with np.load(path, allow_pickle=False) as rewritten:
        assert np.array_equal(rewritten["times"], times)
        assert np.array_equal(rewritten["states"], states)
    assert not [p for p in path.parent.iterdir() if p.suffix == ".tmp"]


def test_the_key_follows_the_command_files(fresh, monkeypatch, tmp_path, replayed):
    calls = replay_from(monkeypatch, replayed)
    builtin_profile("profile1")
    (before,) = cache_files(fresh)
    copy = tmp_path / "profiles"
    copy.mkdir()
    for name in PROFILE_NAMES:
        (copy / f"{name}.csv").write_bytes(builtin_profiles.profile_file(name).read_bytes())
    with open(copy / "profile3.csv", "a") as file:
        file.write("# one more comment line\n")
    monkeypatch.setattr(builtin_profiles, "_PROFILES", copy)
    builtin_profiles._builtin_profiles.cache_clear()
    builtin_profile("profile1")
    assert calls == [4, 4]
    files = cache_files(fresh)
    assert len(files) == 2 and before in files


def test_the_key_follows_the_default_vehicle(monkeypatch, tmp_path):
    paths = builtin_profiles._profile_files()
    key = builtin_profiles._profiles_cache_file(tmp_path, paths)
    assert key == builtin_profiles._profiles_cache_file(tmp_path, paths)
    heavier = builtin_profiles.QuadrotorParams(mass=5.0)
    monkeypatch.setattr(builtin_profiles, "QuadrotorParams", lambda: heavier)
    assert builtin_profiles._profiles_cache_file(tmp_path, paths) != key


def test_the_key_hashes_every_vehicle_module_and_what_the_replay_depends_on():
    """Every module of the vehicle package (the replay's code since it was split out of one
    module), the frames, the trajectories and the command-file format."""
    hashed = {
        Path(str(source)).resolve().relative_to(ROOT).as_posix()
        for source in builtin_profiles._cache_key_sources()
    }
    vehicle = {
        p.relative_to(ROOT).as_posix() for p in (ROOT / "ladar_core" / "vehicle").glob("*.py")
    }
    assert {"ladar_core/vehicle/dynamics.py", "ladar_core/vehicle/builtin_profiles.py"} <= vehicle
    others = {"ladar_core/frames.py", "ladar_core/sim/trajectory.py", "ladar_core/io/commands.py"}
    assert hashed == vehicle | others


def test_the_key_follows_the_sources(monkeypatch, tmp_path):
    source = tmp_path / "dynamics.py"
    source.write_text("a = 1\n")
    monkeypatch.setattr(builtin_profiles, "_cache_key_sources", lambda: [source])
    files = builtin_profiles._profile_files()
    key = builtin_profiles._profiles_cache_file(tmp_path, files)
    source.write_text("a = 2\n")
    assert builtin_profiles._profiles_cache_file(tmp_path, files) != key


def test_a_missing_command_file_names_it_and_how_to_regenerate_it(monkeypatch, tmp_path):
    monkeypatch.setattr(builtin_profiles, "_PROFILES", tmp_path)
    with pytest.raises(
        FileNotFoundError, match=r"'profile1' not found.*python -m ladar_core\.vehicle"
    ):
        builtin_profiles.profile_commands("profile1")


def test_an_unwritable_cache_directory_warns_and_still_gives_the_flights(
    fresh, monkeypatch, replayed
):
    fresh.mkdir()
    (fresh / "quadrotor").write_text("a file where the cache's directory should be")
    calls = replay_from(monkeypatch, replayed)
    with pytest.warns(UserWarning, match="could not cache the replayed profiles"):
        flight = builtin_profile("profile4")
    assert calls == [4]
    assert_same_flight(flight, replayed["profile4"])


def test_nothing_is_written_without_the_variable(monkeypatch, tmp_path, replayed):
    monkeypatch.delenv(CACHE_ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    calls = replay_from(monkeypatch, replayed)
    written = []
    real_store = builtin_profiles._store_states
    monkeypatch.setattr(
        builtin_profiles, "_store_states", lambda *a: written.append(a) or real_store(*a)
    )
    builtin_profiles._builtin_profiles.cache_clear()
    try:
        assert_same_flight(builtin_profile("profile3"), replayed["profile3"])
    finally:
        builtin_profiles._builtin_profiles.cache_clear()
    assert calls == [4] and written == []
    assert os.listdir(tmp_path) == []
