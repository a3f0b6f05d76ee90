"""Pictures from the command line: ``ladar odometry --map`` and ``ladar evaluate --plot``, and
the figure helpers behind them."""

from __future__ import annotations

import math
import subprocess
import sys

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.image as mpimg
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ladar_core.cli import MAP_PANEL_INCHES, main
from ladar_core.evaluation.metrics import relation_errors, run_errors
from ladar_core.frames import compose, relative, transform_points
from ladar_core.io import read_tum
from ladar_core.io.relations import Relations
from ladar_core.plotting import (
    BOOK_STYLE,
    map_points,
    map_stride,
    plot_relation_errors,
    plot_run_against_truth,
)
from ladar_core.scan import Scan

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
DPI = BOOK_STYLE["savefig.dpi"]


def _ladar(*args) -> int:
    return main([str(a) for a in args])


def _png(path) -> np.ndarray:
    """The PNG at ``path`` as an (h, w, channels) array, after checking it is one."""
    assert path.read_bytes()[:8] == PNG_MAGIC
    image = mpimg.imread(path, format="png")
    assert image.ndim == 3 and image.shape[2] in (3, 4)
    return image


def _drawn(image: np.ndarray) -> float:
    """Share of pixels that are not white."""
    return float(np.mean(np.any(image[..., :3] < 0.95, axis=2)))


def _relations_from(truth_path, out_path, steps=(1, 5, 25)):
    """A relations file of the true motions between poses ``k`` apart, every third pose."""
    truth = read_tum(truth_path)
    t, p = truth.times, truth.poses_2d()
    rows = []
    for k in steps:
        i = np.arange(0, t.size - k, 3)
        for a, m in zip(i, relative(p[i], p[i + k]), strict=True):
            rows.append(f"{t[a]:.6f} {t[a + k]:.6f} {m[0]:.6f} {m[1]:.6f} 0 0 0 {m[2]:.6f}")
    out_path.write_text("\n".join(rows) + "\n")
    return out_path


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A simulated loop through the ant room, its odometry with a map, and with loops."""
    d = tmp_path_factory.mktemp("pictures")
    log, truth = d / "sim.clf", d / "truth.tum"
    simulate = ("--scene", "ant", "--trajectory", "ant-loop", "--noise", "0.01", "--rate", "5")
    assert _ladar("simulate", *simulate, "-o", log, "--truth", truth) == 0
    assert _ladar("odometry", log, "-o", d / "plain.tum") == 0
    assert _ladar("odometry", log, "-o", d / "est.tum", "--map", d / "map.png") == 0
    assert _ladar("odometry", log, "-o", d / "loops.tum", "--loops", "--map", d / "loops.png") == 0
    return d


def test_map_is_a_real_png_of_the_expected_size_and_not_blank(run):
    image = _png(run / "map.png")
    height, width = image.shape[:2]
    assert width == round(MAP_PANEL_INCHES * DPI)
    # The ant room is taller than wide: the height follows its shape (at most 1.5 panel widths).
    assert width < height <= round((1.5 * MAP_PANEL_INCHES + 1.2) * DPI)
    assert np.var(image[..., :3]) > 1e-3
    assert 0.01 < _drawn(image) < 0.5
    rgb = image[..., :3]
    grey = (np.ptp(rgb, axis=2) < 0.05) & (rgb[..., 0] < 0.8)
    red = (rgb[..., 0] > 0.6) & (rgb[..., 1] < 0.35) & (rgb[..., 2] < 0.35)
    assert grey.mean() > 0.005, "the scan points (grey dots)"
    assert red.sum() > 500, "the path (red)"


def test_a_map_leaves_the_poses_unchanged(run):
    assert (run / "est.tum").read_bytes() == (run / "plain.tum").read_bytes()


def test_loops_map_has_two_panels_side_by_side(run):
    one, two = _png(run / "map.png"), _png(run / "loops.png")
    assert two.shape[1] == 2 * one.shape[1]
    assert two.shape[0] == one.shape[0]
    half = two.shape[1] // 2
    left, right = two[:, :half], two[:, half:]
    # Both panels drawn, and alike (the same room before and after the correction).
    assert _drawn(left) > 0.01 and _drawn(right) > 0.01
    assert abs(_drawn(left) - _drawn(right)) < 0.5 * _drawn(left)
    # A white gutter between the panels: some column near the middle is nearly empty.
    middle = two[:, half - 60 : half + 60, :3]
    assert np.min(np.mean(np.any(middle < 0.95, axis=2), axis=0)) < 0.02


def test_a_map_in_a_missing_directory_is_refused_before_the_run(tmp_path, capsys):
    log = tmp_path / "sim.clf"
    log.write_text("not even read\n")
    out = tmp_path / "est.tum"
    status = _ladar("odometry", log, "-o", out, "--map", tmp_path / "nowhere" / "map.png")
    assert status == 2
    assert "does not exist" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(
    ("log_name", "extra", "message"),
    [
        ("sim.clf", ["--map", "{d}/map.pdf"], "--map writes a PNG"),
        ("sim.clf", ["--map", "{d}/est.png", "-o", "{d}/est.png"], "are the same file"),
        ("scans.png", ["--map", "{d}/scans.png"], "is the input"),  # a log, whatever its name
    ],
)
def test_bad_map_outputs_are_refused_before_the_run(tmp_path, capsys, log_name, extra, message):
    log = tmp_path / log_name
    log.write_text("not even read\n")
    args = [a.format(d=tmp_path) for a in extra]
    if "-o" not in args:
        args += ["-o", str(tmp_path / "est.tum")]
    assert _ladar("odometry", log, *args) == 2
    assert message in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == [log_name]
    assert log.read_text() == "not even read\n"


def test_a_plot_over_an_input_is_refused(run, tmp_path, capsys):
    estimate = tmp_path / "est.png"  # a TUM file, whatever its name
    estimate.write_bytes((run / "est.tum").read_bytes())
    before = estimate.read_bytes()
    status = _ladar("evaluate", estimate, "--truth", run / "truth.tum", "--plot", estimate)
    assert status == 2
    assert "is the input" in capsys.readouterr().err
    assert estimate.read_bytes() == before


def test_evaluate_plot_against_the_truth(run, tmp_path, capsys):
    out = tmp_path / "truth.png"
    assert _ladar("evaluate", run / "est.tum", "--truth", run / "truth.tum", "--plot", out) == 0
    assert "final_position_m" in capsys.readouterr().out  # the report is printed as before
    image = _png(out)
    assert image.shape[:2] == (round(5.5 * DPI), round(12.0 * DPI))
    assert np.var(image[..., :3]) > 1e-3 and _drawn(image) > 0.02


@pytest.mark.parametrize("max_dt", [None, "2"])
def test_evaluate_plot_of_relations(run, tmp_path, capsys, max_dt):
    relations = _relations_from(run / "truth.tum", tmp_path / "sim.relations")
    out = tmp_path / "relations.png"
    extra = [] if max_dt is None else ["--max-dt", max_dt]
    assert _ladar("evaluate", run / "est.tum", "--relations", relations, *extra, "--plot", out) == 0
    assert "relations" in capsys.readouterr().out
    image = _png(out)
    assert image.shape[:2] == (round(6.0 * DPI), round(10.0 * DPI))
    assert np.var(image[..., :3]) > 1e-3 and _drawn(image) > 0.02
    blue = (image[..., 2] > 0.6) & (image[..., 0] < 0.3)
    assert blue.sum() > 200, "the relations within --max-dt (or all) in colour"


def test_pictures_use_no_pyplot_and_leave_matplotlib_settings_alone(run, tmp_path):
    est, truth = run / "est.tum", run / "truth.tum"
    code = f"""
import sys
from ladar_core.cli import main
assert main(["evaluate", {str(est)!r}, "--truth", {str(truth)!r}]) == 0
assert "matplotlib" not in sys.modules, "imported without --plot"
assert main(["evaluate", {str(est)!r}, "--truth", {str(truth)!r}, "--plot",
             {str(tmp_path / "p.png")!r}]) == 0
import matplotlib
assert "matplotlib.pyplot" not in sys.modules, "pyplot imported"
assert matplotlib.rcParams["savefig.dpi"] != 150 and not matplotlib.rcParams["axes.grid"]
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "p.png").read_bytes()[:8] == PNG_MAGIC


# --- the figure helpers ---------------------------------------------------------------------


def _scans(n=7, beams=12):
    rng = np.random.default_rng(3)
    angles = np.linspace(-1.5, 1.5, beams)
    scans = []
    for i in range(n):
        ranges = rng.uniform(1.0, 5.0, beams)
        ranges[i % beams] = np.nan  # one beam without a return
        scans.append(Scan(ranges, angles, time=float(i), sensor_pose=np.array([0.3, -0.1, 0.2])))
    return scans


def test_map_points_put_every_kth_scan_at_its_pose_through_the_sensor_mount():
    scans = _scans()
    poses = np.column_stack([np.arange(7.0), np.sin(np.arange(7.0)), 0.4 * np.arange(7.0)])
    points = map_points(scans, poses, every=3)
    expected = [
        transform_points(compose(poses[i], scans[i].sensor_pose), scans[i].points())
        for i in (0, 3, 6)
    ]
    np.testing.assert_allclose(points, np.concatenate(expected), rtol=0, atol=1e-12)
    assert points.shape == (3 * 11, 2)
    with pytest.raises(ValueError, match="poses of shape"):
        map_points(scans, poses[:5])


def test_map_stride_keeps_the_beams_drawn_under_the_limit():
    scans = _scans(n=10, beams=12)  # 120 beams
    assert map_stride(scans, 1000) == 1
    assert map_stride(scans, 120) == 1
    assert map_stride(scans, 119) == 2
    assert map_stride(scans, 25) == 5
    # Intel-sized: 13631 scans of 180 beams, drawn from about 175,000 points.
    assert math.ceil(13631 * 180 / 200_000) == 13


def _axes():
    figure = Figure()
    FigureCanvasAgg(figure)
    return figure.subplots()


def test_the_estimate_is_drawn_where_the_truth_is_at_its_first_stamp():
    t = np.linspace(0.0, 10.0, 41)
    truth = np.column_stack([5 + t, 2 + 0.3 * t**1.5, 0.1 * t + 1.0])
    # The estimate: its own frame (starting elsewhere, turned), and a growing error.
    wrong = np.column_stack([0.02 * t, -0.01 * t, 0.003 * t])
    start = np.array([-3.0, 7.0, -2.0])
    estimate = compose(start, compose(relative(truth[4], truth[4:]), wrong[4:]))
    errors = run_errors(t[4:], estimate, t, truth)
    ax = _axes()
    plot_run_against_truth(errors, t, truth, ax)
    line = next(li for li in ax.get_lines() if li.get_label() == "estimate")
    drawn = np.column_stack([line.get_xdata(), line.get_ydata()])
    expected = compose(truth[4], relative(estimate[0], estimate))
    np.testing.assert_allclose(drawn, expected[:, :2], atol=1e-9)
    truth_line = next(li for li in ax.get_lines() if li.get_label() == "truth")
    np.testing.assert_allclose(truth_line.get_xdata(), truth[:, 0])


def test_relation_errors_carry_their_first_stamps_and_the_plot_splits_by_span():
    times = np.arange(10.0, 20.0)
    poses = np.column_stack([times - 10, 0 * times, 0 * times])
    t1 = np.array([10.0, 11.0, 12.0, 99.0, 13.0])
    t2 = np.array([11.0, 15.0, 13.0, 100.0, 19.0])
    motion = np.column_stack([t2 - t1 + [0.1, 0.2, 0.3, 0, 0.5], 0 * t1, 0 * t1])
    errors = relation_errors(times, poses, Relations(t1, t2, motion))
    np.testing.assert_array_equal(errors.t1, [10.0, 11.0, 12.0, 13.0])  # 99 -> 100: missing
    np.testing.assert_array_equal(errors.within(1.0).t1, [10.0, 12.0])
    axes = [_axes(), _axes()]
    plot_relation_errors(errors, axes, start=10.0, max_dt=1.0)
    long, short = (li for li in axes[0].get_lines() if li.get_label().startswith("span"))
    assert short.get_label().startswith("span ≤ 1 s: 2,")
    np.testing.assert_allclose(short.get_xdata(), [0.0, 2.0])
    np.testing.assert_allclose(short.get_ydata(), [10.0, 30.0])  # cm: all errors below 1 m
    np.testing.assert_allclose(long.get_xdata(), [1.0, 3.0])
    np.testing.assert_allclose(long.get_ydata(), [20.0, 50.0])
    assert axes[0].get_ylabel() == "translation error (cm)"
