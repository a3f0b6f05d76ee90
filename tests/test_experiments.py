"""Tests for ladar_core.evaluation.experiments: trials, seeded sweeps on executors, the cache,
statistics."""

import concurrent.futures
import dataclasses
import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ladar_core.evaluation import experiments, trial_cache
from ladar_core.evaluation import sweeps as sweep_module
from ladar_core.evaluation.catalog import named_trajectory
from ladar_core.evaluation.experiments import (
    THESIS_ODOMETRY,
    Trial,
    cache_key,
    final_errors,
    grid,
    heading_failures,
    in_navigation_frame,
    run_trial,
    summarize,
    sweep,
    trial_seeds,
)
from ladar_core.frames import relative
from ladar_core.navigation.odometry import OdometryConfig
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.trajectory import Trajectory3D, builtin_trajectory
from ladar_core.vehicle import builtin_profile, check_clearance

# Short runs: 2 s of the ant loop (20 scans at 10 Hz) with the fast thesis-exact matcher.
SMALL = Trial(trajectory="ant-loop", duration=2.0, noise=0.02, filter_setting=10)
QUIET = {"progress": False, "cache_dir": False}


def numbers(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[["setting", "replicate", "seed", "time", "ex", "ey", "eheading"]]


# --- one trial ----------------------------------------------------------------------------------


def test_noise_free_trial_has_the_true_poses_and_tiny_errors():
    trial = Trial(trajectory="ant-loop", duration=5.0, noise=0.0, matcher="histogram")
    frame = run_trial(trial)
    assert len(frame) == 50  # 10 Hz for 5 s, scans wholly inside the flight
    truth = builtin_trajectory("ant-loop")
    stamps = frame["time"].to_numpy()
    anchored = relative(truth.interpolate(0.0), truth.interpolate(stamps))
    np.testing.assert_allclose(frame[["x_true", "y_true"]], anchored[:, :2], atol=1e-9)
    np.testing.assert_allclose(frame["heading_true"], anchored[:, 2], atol=1e-9)
    assert frame["x_true"].iloc[-1] > 3.0  # it really flew (about 5 m)
    np.testing.assert_allclose(frame["ex"], frame["x_est"] - frame["x_true"], atol=1e-12)
    np.testing.assert_allclose(frame["epos"], np.hypot(frame["ex"], frame["ey"]))
    assert frame["epos"].max() < 0.02
    assert np.degrees(frame["eheading"].abs().max()) < 0.2
    assert frame["usable"].all()
    assert frame.loc[0, ["ex", "ey", "eheading"]].abs().max() < 1e-12
    assert (frame["trajectory"] == "ant-loop").all() and (frame["seed"] == -1).all()


def test_update_rate_selects_scans_from_the_10_hz_scanner():
    frame = run_trial(dataclasses.replace(SMALL, rate=5.0, seed=3))
    np.testing.assert_allclose(np.diff(frame["time"]), 0.2, atol=1e-9)
    np.testing.assert_array_equal(frame["scan"], np.arange(0, 20, 2))


def test_3d_mode_of_a_level_flight_equals_2d_and_tilt_changes_it():
    # A level flight (zero roll and pitch) through the extruded scene sees what the planar
    # simulation sees; the quadrotor's own attitude changes the numbers.
    loop = builtin_trajectory("ant-loop")
    keep = loop.times <= 2.0
    level = Trajectory3D(
        loop.times[keep],
        np.column_stack([loop.poses[keep, :2], np.full(keep.sum(), 1.5)]),
        np.column_stack([np.zeros((keep.sum(), 2)), loop.poses[keep, 2]]),
        name="level",
    )
    base = dataclasses.replace(SMALL, trajectory=level, seed=11)
    flat, tilted = run_trial(base), run_trial(dataclasses.replace(base, mode="3d"))
    columns = ["x_true", "y_true", "ex", "ey", "eheading"]
    np.testing.assert_allclose(tilted[columns], flat[columns], atol=1e-9)
    flight = dataclasses.replace(base, trajectory="profile1", duration=4.0)
    in_3d = run_trial(dataclasses.replace(flight, mode="3d"))
    assert not np.allclose(in_3d["ex"], run_trial(flight)["ex"], atol=1e-4)
    levelled = run_trial(dataclasses.replace(flight, mode="3d", level=True))
    assert levelled["level"].all() and not np.allclose(levelled["ex"], in_3d["ex"], atol=1e-6)


def test_extended_run_is_p1_p3_p1_p3_with_transits():
    trial = Trial(trajectory="Profile1 + profile3+profile1+profile3", duration=1.0, seed=1)
    assert trial.trajectory == "profile1+profile3+profile1+profile3"
    flight = named_trajectory(trial.trajectory)
    assert flight.duration == pytest.approx(236.0)  # the thesis's 3 min 56 s
    steps = np.linalg.norm(np.diff(flight.positions, axis=0), axis=1)
    assert steps.max() < 0.05  # continuous at 100 Hz (under 5 m/s)
    p1, p3 = builtin_profile("profile1").trajectory, builtin_profile("profile3").trajectory
    np.testing.assert_allclose(flight.interpolate(64.0)[0], p3.positions[0], atol=1e-9)
    np.testing.assert_allclose(flight.interpolate(128.0)[0], p1.positions[0], atol=1e-9)
    assert check_clearance(flight, builtin_scene("ant"), min_clearance=0.5) > 0.5


# --- bad input ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"scene": "moon"}, "unknown scene 'moon'"),
        ({"trajectory": "profile9"}, "unknown trajectory 'profile9'"),
        ({"trajectory": "profile1+ant-loop"}, "cannot join"),
        ({"trajectory": "ant-loop", "mode": "3d"}, "needs a flight"),
        ({"matcher": "magic"}, "unknown matcher 'magic'"),
        ({"matcher_settings": {"window": -1.0}}, "bad settings for matcher"),
        ({"matcher": "icp", "filter_setting": 5}, "takes no filter"),
        ({"matcher": "lines"}, "takes no filter"),
        ({"noise": -0.01}, "Trial.noise to be a finite number >= 0"),
        ({"noise": math.nan}, "Trial.noise to be a finite number >= 0, got nan"),
        ({"rate": 20.0}, r"update rate in \(0, 10\] Hz"),
        ({"rate": 0.0}, "update rate"),
        ({"sensor": "lidar-x"}, "unknown sensor"),
        ({"mode": "4d"}, "Trial.mode to be one of '2d', '3d'"),
        ({"odometry": OdometryConfig(rate=5.0)}, "Trial.rate"),
        ({"level": True}, "needs mode='3d'"),
        ({"duration": 0.0}, r"Trial.duration to be a finite number > 0"),
    ],
)
def test_bad_trials_raise_clear_errors(changes, message):
    with pytest.raises(ValueError, match=message):
        dataclasses.replace(SMALL, **changes)


def test_bad_sweeps_raise_before_any_work(monkeypatch):
    def refuse(trial):
        raise AssertionError("no trial should run")

    monkeypatch.setattr(sweep_module, "run_trial", refuse)
    with pytest.raises(ValueError, match=r"Trial\.noise to be a finite number >= 0"):
        sweep({"noise": [0.02, -1.0]}, root_seed=1, **QUIET)
    with pytest.raises(ValueError, match="derives the seeds"):
        sweep(dataclasses.replace(SMALL, seed=4), root_seed=1, **QUIET)
    with pytest.raises(ValueError, match="trials_per_setting"):
        sweep(SMALL, trials_per_setting=0, root_seed=1, **QUIET)
    with pytest.raises(ValueError, match="root seed"):
        sweep(SMALL, root_seed=-3, **QUIET)
    with pytest.raises(ValueError, match="unknown Trial field"):
        grid(SMALL, speed=[1, 2])
    with pytest.raises(ValueError, match="needs a seed"):
        run_trial(SMALL)


# --- seeds and executors ------------------------------------------------------------------------


def test_same_root_seed_same_numbers_and_a_different_one_differs():
    settings = grid(SMALL, filter_setting=[5, 10])
    first = sweep(settings, trials_per_setting=3, root_seed=7, **QUIET)
    again = sweep(settings, trials_per_setting=3, root_seed=7, **QUIET)
    pd.testing.assert_frame_equal(first, again)
    assert len(first) == 2 * 3 * 20
    assert first.groupby("setting")["seed"].nunique().tolist() == [3, 3]
    assert first["seed"].nunique() == 6  # independent trials unless common_seeds
    other = sweep(settings, trials_per_setting=3, root_seed=8, **QUIET)
    assert not np.allclose(first["ex"], other["ex"])
    # A setting's trials do not depend on what else is in the sweep, nor on the order.
    alone = sweep(settings[1], trials_per_setting=3, root_seed=7, **QUIET)
    pd.testing.assert_frame_equal(
        numbers(alone), numbers(first[first["filter_setting"] == 10]).reset_index(drop=True)
    )
    common = trial_seeds(settings[0], 3, 7, common_seeds=True)
    assert common == trial_seeds(settings[1], 3, 7, common_seeds=True)
    assert common != trial_seeds(settings[0], 3, 7)


def test_serial_process_pool_and_dask_give_identical_numbers():
    distributed = pytest.importorskip("distributed")
    settings = grid(SMALL, rate=[10.0, 5.0])
    kwargs = {"trials_per_setting": 3, "root_seed": 2024, **QUIET}
    serial = sweep(settings, **kwargs)
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        pooled = sweep(settings, executor=pool, **kwargs)
    pd.testing.assert_frame_equal(serial, pooled)
    for name in ("distributed", "distributed.scheduler", "distributed.worker", "tornado"):
        logging.getLogger(name).setLevel(logging.ERROR)
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        dask = sweep(settings, executor=client.get_executor(), **kwargs)
    pd.testing.assert_frame_equal(serial, dask)


# --- cache --------------------------------------------------------------------------------------


def test_cache_reuses_trials_and_misses_on_a_changed_parameter(tmp_path, monkeypatch):
    kwargs = {"trials_per_setting": 2, "root_seed": 3, "progress": False, "cache_dir": tmp_path}
    first = sweep(SMALL, **kwargs)
    assert first.attrs["computed"] == 2 and first.attrs["cached"] == 0
    files = sorted(tmp_path.glob("*.pkl"))
    assert len(files) == 2 and not list(tmp_path.glob("*.tmp"))
    stamps = [f.stat().st_mtime_ns for f in files]
    calls = []
    real = experiments.run_trial
    monkeypatch.setattr(sweep_module, "run_trial", lambda t: calls.append(t) or real(t))
    second = sweep(dataclasses.replace(SMALL, label="again"), **kwargs)
    assert calls == [] and second.attrs["cached"] == 2
    assert (second["label"] == "again").all()
    pd.testing.assert_frame_equal(first.drop(columns="label"), second.drop(columns="label"))
    assert [f.stat().st_mtime_ns for f in files] == stamps
    changed = sweep(dataclasses.replace(SMALL, noise=0.03), **kwargs)
    assert len(calls) == 2 and changed.attrs["computed"] == 2
    assert not np.allclose(changed["ex"], first["ex"])
    assert len(list(tmp_path.glob("*.pkl"))) == 4


def test_cache_key_covers_parameters_objects_and_version(monkeypatch):
    trial = dataclasses.replace(SMALL, seed=1)
    assert cache_key(trial) == cache_key(dataclasses.replace(trial, label="x", replicate=4))
    assert cache_key(trial) != cache_key(dataclasses.replace(trial, seed=2))
    assert cache_key(trial) != cache_key(dataclasses.replace(trial, rate=5))
    assert cache_key(trial) == cache_key(dataclasses.replace(trial, noise=0.020))
    by_object = dataclasses.replace(trial, trajectory=builtin_trajectory("ant-loop"))
    assert cache_key(by_object) == cache_key(
        dataclasses.replace(trial, trajectory=builtin_trajectory("ant-loop"))
    )
    assert cache_key(by_object) != cache_key(trial)
    thesis = dataclasses.replace(trial, odometry=THESIS_ODOMETRY)
    assert cache_key(thesis) != cache_key(trial)  # explicit config vs the matcher's default
    before = cache_key(trial)
    monkeypatch.setattr(trial_cache, "__version__", "99.0")
    assert cache_key(trial) != before


def test_the_default_cache_is_under_ladar_cache_dir_else_the_user_cache(tmp_path, monkeypatch):
    import platformdirs

    monkeypatch.setenv("LADAR_CACHE_DIR", str(tmp_path / "root"))
    assert experiments.default_cache_dir() == tmp_path / "root" / "experiments"
    assert experiments.DEFAULT_CACHE_DIR == tmp_path / "root" / "experiments"  # resolved now
    user = Path(platformdirs.user_cache_dir("ladar")) / "experiments"
    for unset in (None, ""):
        if unset is None:
            monkeypatch.delenv("LADAR_CACHE_DIR")
        else:
            monkeypatch.setenv("LADAR_CACHE_DIR", unset)
        assert experiments.default_cache_dir() == user
    package = Path(experiments.__file__).resolve().parents[1]
    assert package not in user.parents  # not inside an installed package's site-packages


def test_a_sweep_resolves_the_default_cache_when_it_runs(tmp_path, monkeypatch):
    monkeypatch.setenv("LADAR_CACHE_DIR", str(tmp_path))  # set after the package was imported
    kwargs = {"trials_per_setting": 1, "root_seed": 3, "progress": False}
    first = sweep(SMALL, **kwargs)
    assert first.attrs["computed"] == 1
    assert len(list((tmp_path / "experiments").glob("*.pkl"))) == 1
    again = sweep(SMALL, cache_dir=None, **kwargs)
    assert again.attrs["cached"] == 1
    pd.testing.assert_frame_equal(first, again)
    assert trial_cache.resolve_cache_dir(False) is None
    assert trial_cache.resolve_cache_dir(str(tmp_path)) == tmp_path


# --- statistics ---------------------------------------------------------------------------------


def synthetic():
    # Two trials of one setting, 3 poses over one minute; ex grows 0 -> 0.1 / 0.3 m.
    rows = []
    for replicate, end in ((0, 0.1), (1, 0.3)):
        for t, share in ((0.0, 0.0), (30.0, 0.5), (60.0, 1.0)):
            rows.append(
                {
                    "matcher": "thesis",
                    "replicate": replicate,
                    "seed": replicate + 10,
                    "time": t,
                    "ex": end * share,
                    "ey": -end * share,
                    "epos": math.hypot(end, end) * share,
                    "eheading": math.radians(2.0) * share,
                    "usable": t != 30.0 or replicate == 0,
                }
            )
    return pd.DataFrame(rows)


def test_summarize_gives_mean_and_sigma_over_trials_at_each_time():
    out = summarize(synthetic(), by="matcher")
    assert out["time"].tolist() == [0.0, 30.0, 60.0] and (out["trials"] == 2).all()
    np.testing.assert_allclose(out["ex_mean"], [0.0, 0.1, 0.2])
    np.testing.assert_allclose(out["ex_std"], [0.0, np.std([0.05, 0.15], ddof=1), 0.1414213562])
    np.testing.assert_allclose(out["ey_mean"], [0.0, -0.1, -0.2])
    np.testing.assert_allclose(out["usable_share"], [1.0, 0.5, 1.0])


def test_final_errors_and_growth_per_minute():
    per_trial, over = final_errors(synthetic(), by=["matcher"])
    np.testing.assert_allclose(per_trial["ex"], [0.1, 0.3])
    np.testing.assert_allclose(per_trial["duration_min"], 1.0)
    np.testing.assert_allclose(per_trial["ey_per_min"], [0.1, 0.3])
    assert per_trial["unusable"].tolist() == [0, 1]
    row = over.iloc[0]
    assert row["trials"] == 2
    assert row["ex_mean"] == pytest.approx(0.2) and row["ey_mean"] == pytest.approx(-0.2)
    assert row["ey_abs_mean"] == pytest.approx(0.2)
    assert row["ex_std"] == pytest.approx(math.sqrt(0.02))
    assert row["ex_std_per_min"] == pytest.approx(math.sqrt(0.02))
    assert row["eheading_per_min_mean"] == pytest.approx(math.radians(2.0))
    _, overall = final_errors(synthetic())
    assert overall.loc[0, "ex_mean"] == pytest.approx(0.2)
    with pytest.raises(ValueError, match="lacks the columns"):
        summarize(synthetic().drop(columns="ex"))


def test_snapshot_scans_remove_the_in_scan_motion_error_of_the_thesis_matcher():
    moving = Trial(trajectory="ant-loop", duration=20.0, noise=0.0, filter_setting=10)
    snapshot = dataclasses.replace(moving, in_scan_motion=False)
    assert cache_key(moving) != cache_key(snapshot)
    with_motion, without = run_trial(moving), run_trial(snapshot)
    assert with_motion["in_scan_motion"].all() and not without["in_scan_motion"].any()
    # Beams taken over a 0.1 s sweep while flying and turning skew every scan; the thesis
    # matcher, which assumes one pose per scan, ends 20 s of the loop over a metre off with them
    # (measured 1.23 m) and about 5 cm off without.
    assert with_motion["epos"].iloc[-1] > 0.5
    assert without["epos"].iloc[-1] < 0.1


def test_matchers_without_a_filter_setting_run_in_trials():
    frame = run_trial(dataclasses.replace(SMALL, matcher="lines", filter_setting=0, seed=1))
    assert (frame["matcher"] == "lines").all() and frame["usable"].all()
    assert frame["epos"].iloc[-1] < 0.02  # 2 s of the loop: measured 4 mm


def test_heading_failures_flags_trials_whose_heading_error_jumps():
    frame = synthetic()  # headings drift to 2 deg in 1 deg steps: no failure
    flags = heading_failures(frame, by="matcher")
    assert flags["failed"].tolist() == [False, False]
    assert flags["first_time"].isna().all()
    np.testing.assert_allclose(flags["max_jump_deg"], 1.0)
    # Trial 1 picks a quarter turn at 30 s and keeps it (reaching 91 deg); trial 0 a half turn
    # at 60 s, seen wrapped (-179 deg after 1 deg). Rows shuffled: the order is by time.
    turned = frame.copy()
    late = (turned["replicate"] == 1) & (turned["time"] >= 30.0)
    turned.loc[late, "eheading"] += math.radians(90.0)
    last = (turned["replicate"] == 0) & (turned["time"] == 60.0)
    turned.loc[last, "eheading"] = math.radians(-179.0)
    flags = heading_failures(turned.sample(frac=1.0, random_state=3), by=["matcher"])
    assert flags["failed"].tolist() == [True, True]
    assert flags["first_time"].tolist() == [60.0, 30.0]
    np.testing.assert_allclose(flags["max_jump_deg"], [180.0, 91.0])
    assert heading_failures(turned, threshold_deg=120.0)["failed"].tolist() == [True, False]
    with pytest.raises(ValueError, match="threshold_deg"):
        heading_failures(turned, threshold_deg=180.0)
    with pytest.raises(ValueError, match="lacks the columns"):
        heading_failures(turned.drop(columns="eheading"))


def test_in_navigation_frame_turns_errors_and_places_paths_in_the_room():
    trial = Trial(trajectory="ant-loop", duration=2.0, noise=0.0, filter_setting=10)
    frame = run_trial(trial)
    loop = builtin_trajectory("ant-loop")
    start = loop.interpolate(loop.start)
    placed = in_navigation_frame(frame, {"ant-loop": start})
    truth = loop.interpolate(loop.start + frame["time"].to_numpy())
    np.testing.assert_allclose(placed[["x_true", "y_true"]], truth[:, :2], atol=1e-9)
    np.testing.assert_allclose(np.cos(placed["heading_true"] - truth[:, 2]), 1.0, atol=1e-12)
    # The error is estimate minus truth along the room's axes; its size and the heading stay.
    np.testing.assert_allclose(placed["ex"], placed["x_est"] - placed["x_true"], atol=1e-12)
    np.testing.assert_allclose(placed["ey"], placed["y_est"] - placed["y_true"], atol=1e-12)
    np.testing.assert_allclose(np.hypot(placed["ex"], placed["ey"]), frame["epos"], atol=1e-12)
    pd.testing.assert_series_equal(placed["eheading"], frame["eheading"])
    # A quarter turn: the first pose's x axis is the room's y axis.
    one = frame.iloc[:2].assign(ex=[0.0, 0.3], ey=[0.0, -0.1])
    turned = in_navigation_frame(one, {"ant-loop": [5.0, 6.0, math.pi / 2]})
    np.testing.assert_allclose(turned[["ex", "ey"]].iloc[1], [0.1, 0.3], atol=1e-12)
    with pytest.raises(ValueError, match="no start pose"):
        in_navigation_frame(frame, {"profile1": start})
    with pytest.raises(ValueError, match="start pose"):
        in_navigation_frame(frame, {"ant-loop": [1.0, math.nan, 0.0]})
    with pytest.raises(ValueError, match="lacks the columns"):
        in_navigation_frame(frame.drop(columns="x_est"), {"ant-loop": start})


def test_sweeps_side_by_side_give_each_group_its_own_numbers():
    thesis = grid(SMALL, filter_setting=[5, 10])
    once = [dataclasses.replace(SMALL, noise=0.0)]
    groups = [(thesis, 2), (once, 1)]
    alone = pd.concat(
        [sweep(g, trials_per_setting=n, root_seed=5, **QUIET) for g, n in groups],
        ignore_index=True,
    )
    serial = experiments.sweeps(groups, root_seed=5, **QUIET)
    pd.testing.assert_frame_equal(serial, alone)
    assert serial.attrs["trials"] == 5 and serial.attrs["computed"] == 5
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        pooled = experiments.sweeps(groups, root_seed=5, executor=pool, **QUIET)
    pd.testing.assert_frame_equal(pooled, alone)
    with pytest.raises(ValueError, match="at least one"):
        experiments.sweeps([], root_seed=5, **QUIET)
    with pytest.raises(ValueError, match="pairs"):
        experiments.sweeps([thesis], root_seed=5, **QUIET)
    with pytest.raises(ValueError, match="trials_per_setting"):
        experiments.sweeps([(thesis, 0)], root_seed=5, **QUIET)
    with pytest.raises(ValueError, match="without one"):
        experiments.sweeps([([dataclasses.replace(SMALL, seed=3)], 1)], root_seed=5, **QUIET)
