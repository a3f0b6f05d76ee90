"""The ``ladar`` command.

::

    ladar simulate --scene NAME|FILE.json --trajectory NAME|FILE.csv
                   [--sensor NAME|FILE.json] [--noise SIGMA_M] [--rate HZ] [--mode 2d|3d]
                   [--seed N] -o OUT.clf [--truth OUT.tum]
    ladar odometry IN.clf[.bz2]|IN.bag|BAGDIR -o OUT.tum [--method NAME] [--rate HZ]
                   [--filter N] [--loops] [--fov-deg DEG] [--scan-period S] [--topic TOPIC]
                   [--map FILE.png]
    ladar evaluate EST.tum (--relations FILE | --truth FILE.tum) [--max-dt S] [--json]
                   [--plot FILE.png]

Errors (a missing or malformed file, a bad argument) print one line naming the problem to
stderr and exit with status 2; stdout carries nothing but what a command is asked to print.
Anything else is a bug in the package: it is reported as an internal error in one line, with
exit status 3 (``--debug`` shows the traceback). Every output is checked before any work (its
directory exists, it is not an input, no two outputs are one file) and written whole or not at
all (:func:`ladar_core.io.errors.atomic_output`).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import textwrap
import time
import traceback
from pathlib import Path

from . import __version__
from .matchers.registry import MATCHERS, REGISTRY
from .navigation.names import DEFAULT_REVISIT, REVISIT_MODES
from .sim.names import BUILTIN_SCENE_NAMES, BUILTIN_TRAJECTORY_NAMES, SENSOR_NAMES
from .vehicle.names import PROFILE_NAMES

# Only what the parser needs is imported here (names, no numpy): ``ladar --help`` and a bad
# argument answer at once; each command imports its modules when it runs.

__all__ = ["main"]


class CommandError(Exception):
    """A problem to report in one line with exit status 2."""


USER_ERRORS = (CommandError, ValueError, OSError)
"""What the commands report as the user's problem (exit status 2): a bad argument or option
(:class:`CommandError`, and the ``ValueError`` the library documents for arguments it refuses), a
file that cannot be read as its format (:class:`~ladar_core.io.FileFormatError`, a
``ValueError``), a file that cannot be opened or written (``OSError``). Anything else is an
internal error (exit status 3)."""

USAGE_ERROR, INTERNAL_ERROR = 2, 3


def _mount(text: str) -> tuple[float, float, float]:
    try:
        x, y, yaw_deg = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected X,Y,YAW_DEG (metres, metres, degrees), got {text!r}"
        ) from None
    if not all(math.isfinite(v) for v in (x, y, yaw_deg)):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return x, y, math.radians(yaw_deg)


def _number(text: str, what: str, accept) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and accept(value)):
        raise argparse.ArgumentTypeError(f"expected {what}, got {_quoted(text)}")
    return value


def _non_negative(text: str) -> float:
    return _number(text, "a non-negative number", lambda v: v >= 0)


def _positive(text: str) -> float:
    return _number(text, "a positive number", lambda v: v > 0)


def _probability(text: str) -> float:
    return _number(text, "a probability in [0, 1)", lambda v: 0 <= v < 1)


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {_quoted(text)}")
    return value


def _quoted(text: str, limit: int = 40) -> str:
    """``text`` quoted for a message, cut to ``limit`` characters."""
    return repr(text if len(text) <= limit else text[:limit] + "…")


def _cmd_simulate(args) -> int:
    import numpy as np

    from .evaluation.catalog import resolve_scene, resolve_sensor, resolve_trajectory
    from .io import write_carmen, write_tum
    from .io.errors import check_outputs
    from .io.tum import quaternions_from_euler
    from .sim.scene import Scene2D
    from .sim.scene3d import Scene3D, extrude
    from .sim.simulate import simulate_run, simulate_run_3d

    check_outputs([args.output, args.truth], inputs=[args.scene, args.trajectory, args.sensor])
    scene = resolve_scene(args.scene)
    trajectory = resolve_trajectory(args.trajectory, args.mode)
    sensor = resolve_sensor(args.sensor)
    if isinstance(scene, Scene3D) and args.mode == "2d":
        raise CommandError(f"scene {scene.name!r} is a 3D scene; simulate it with --mode 3d")
    if isinstance(scene, Scene2D):
        xy = trajectory.positions[:, :2] if args.mode == "3d" else trajectory.poses[:, :2]
        clearance = scene.distance_to_walls(xy).min()
        if clearance < 0.05:
            raise CommandError(
                f"trajectory {trajectory.name!r} comes within {clearance:.3f} m of a wall of "
                f"scene {scene.name!r}; it must stay inside the free space"
            )
    options = {
        "rate": args.rate,
        "noise_sigma": args.noise,
        "dropout": args.dropout,
        "rng": np.random.default_rng(args.seed),
        "sensor_pose": args.mount,
        "in_scan_motion": not args.no_in_scan_motion,
    }
    if args.mode == "3d":
        scene3d = scene if isinstance(scene, Scene3D) else extrude(scene)
        run = simulate_run_3d(scene3d, trajectory, sensor, **options)
        truth = np.column_stack([run.truth.positions, quaternions_from_euler(run.truth.attitudes)])
    else:
        run = simulate_run(scene, trajectory, sensor, **options)
        truth = run.truth.poses
    write_carmen(
        args.output,
        run.scans,
        precision=6,
        accuracy=sensor.range_sigma if args.noise is None else args.noise,
    )
    if args.truth:
        write_tum(args.truth, run.truth.times, truth)
    return 0


def _say(message: str) -> None:
    print(f"ladar: {message}", file=sys.stderr)


def _is_bag(path: Path) -> bool:
    return path.suffix in (".bag", ".db3", ".mcap") or path.is_dir()


_CARMEN_ONLY = ("fov_deg", "max_range")
_BAG_ONLY = ("topic", "order")


def _read_scans(args):
    """The scans of a CARMEN log or a ROS bag, bad records skipped and reported."""
    import numpy as np

    from .io import read_carmen
    from .io.rosbag import read_rosbag_scans

    bag = _is_bag(args.log)
    for name in _CARMEN_ONLY if bag else _BAG_ONLY:
        if getattr(args, name) is not None:
            kind = "CARMEN logs" if bag else "ROS bags"
            raise CommandError(f"--{name.replace('_', '-')} applies to {kind} only")
    if bag:
        scans, skipped = read_rosbag_scans(
            args.log, topic=args.topic, strict=False, order=args.order or "stamp"
        )
        unit = "message"
    else:
        log = read_carmen(args.log, strict=False, fov_deg=args.fov_deg, max_range=args.max_range)
        scans, skipped, unit = log.scans, log.skipped, "line"
        if log.no_return_source not in ("argument", "ROBOTLASER1", "none"):
            _say(
                f"{args.log}: FLASER readings at or above {log.no_return:g} m are no return "
                f"({log.no_return_source}; --max-range sets it)"
            )
    if skipped:
        first = "; ".join(f"{unit} {s.line}: {s.reason}" for s in skipped[:3])
        _say(f"{args.log}: skipped {len(skipped)} bad {unit}(s) ({first})")
    steps = np.diff(scans.times)
    backwards, repeated = int(np.count_nonzero(steps < 0)), int(np.count_nonzero(steps == 0))
    if backwards or repeated:
        _say(
            f"{args.log}: {backwards} scan(s) stamped earlier than the scan before them, "
            f"{repeated} with the same stamp; they are matched in file order and the poses "
            "written sorted by time"
        )
    return scans


def _cmd_odometry(args) -> int:
    import numpy as np

    from .io import write_tum
    from .io.errors import check_outputs
    from .matchers.registry import make_matcher
    from .navigation.loops import close_loops
    from .navigation.odometry import OdometryConfig, run_odometry
    from .scan import ScanSequence

    _check_png(args.map, "--map")
    check_outputs([args.output, args.map], inputs=[args.log])
    scans = _read_scans(args)
    if args.scan_period is not None:
        scans = ScanSequence(dataclasses.replace(s, scan_period=args.scan_period) for s in scans)
    settings = {}
    if args.filter is not None:
        settings["filter_setting"] = args.filter
    matcher = make_matcher(args.method, **settings)
    config = OdometryConfig.for_matcher(args.method, rate=args.rate, revisit=args.revisit)
    from tqdm import tqdm

    started = time.perf_counter()
    with tqdm(
        total=len(scans),
        unit="scan",
        file=sys.stderr,
        desc=args.method,
        mininterval=0.5,
        leave=False,
    ) as bar:
        result = run_odometry(
            scans, matcher, config, progress=lambda done: bar.update(done - bar.n)
        )
    elapsed = time.perf_counter() - started
    closure = None
    if args.loops:
        with tqdm(unit="node", file=sys.stderr, desc="loops", mininterval=0.5, leave=False) as bar:
            closure = close_loops(scans, result, progress=lambda node: bar.update(node + 1 - bar.n))
        odometry_poses = result.poses_at_all_scans(len(scans))
        result = dataclasses.replace(result, poses=closure.poses)
    poses = result.poses_at_all_scans(len(scans))
    order = np.argsort(scans.times, kind="stable")
    write_tum(args.output, scans.times[order], poses[order])
    if args.map is not None:
        panels = [("odometry", poses)]
        if closure is not None:
            after = f"after loop closure ({closure.n_loops} loops kept)"
            panels = [("before loop closure", odometry_poses), (after, poses)]
        _write_map(args.map, scans, panels, f"{args.log.name}: {args.method}")
    # The commonest kinds of failure, by code: "2 x refinement-not-converged".
    failures = ", ".join(f"{n} x {code.value}" for code, n in result.failures.most_common(3))
    _say(
        f"{len(scans)} scans, {len(result.indices)} matched with {args.method} in "
        f"{elapsed:.1f} s ({len(result.indices) / max(elapsed, 1e-9):.0f} scans/s); "
        f"{result.n_unusable} unusable{f' ({failures})' if failures else ''}, "
        f"{result.n_degenerate} degenerate, {int(result.revisited.sum())} revisits; "
        f"wrote {args.output}"
    )
    if closure is not None:
        _say(
            f"loops: {closure.tried} matches tried between {len(closure.nodes)} nodes, "
            f"{closure.hypotheses} loop hypotheses, {len(closure.loops)} consistent, "
            f"{closure.n_loops} kept by the pose graph"
        )
    return 0


def _cmd_evaluate(args) -> int:
    from .evaluation.metrics import relation_closures, relation_errors, run_errors
    from .io import read_tum
    from .io.errors import check_outputs
    from .io.relations import read_relations

    _check_png(args.plot, "--plot")
    check_outputs([args.plot], inputs=[args.estimate, args.relations, args.truth])
    estimate = read_tum(args.estimate)
    if args.relations is not None:
        relations = read_relations(args.relations, strict=not args.lenient)
        if relations.skipped:
            first = "; ".join(f"line {r.line}: {r.reason}" for r in relations.skipped[:3])
            _say(f"{args.relations}: skipped {len(relations.skipped)} bad row(s) ({first})")
        errors = relation_errors(estimate.times, estimate.poses_2d(), relations)
        report = {
            "estimate": str(args.estimate),
            "relations": str(args.relations),
            "all": errors.summary(),
        }
        if args.max_dt is not None:
            report[f"span_le_{args.max_dt:g}s"] = errors.within(args.max_dt).summary()
        # How far the reference disagrees with itself: its triangles a->b, b->c, a->c.
        report["reference_triangles"] = relation_closures(relations).summary()
        if errors.missing:
            _say(
                f"{errors.missing} of {len(relations)} relations have a stamp that "
                f"{args.estimate} does not; they are not evaluated"
            )
        if not len(errors):
            raise CommandError(
                f"no relation of {args.relations} matches a stamp of {args.estimate}"
            )
    else:
        truth = read_tum(args.truth)
        errors = run_errors(estimate.times, estimate.poses_2d(), truth.times, truth.poses_2d())
        report = {"estimate": str(args.estimate), "truth": str(args.truth), "run": errors.summary()}
    if args.plot is not None:
        _write_evaluation_plot(args, errors, estimate, truth if args.relations is None else None)
    if args.json:
        print(json.dumps(_finite_or_null(report), indent=2, allow_nan=False))
        return 0
    for key, values in report.items():
        if not isinstance(values, dict):
            continue
        v = {name: _shown(value, 4 if name.endswith("_m") else 3) for name, value in values.items()}
        if key == "reference_triangles":
            if values["relations"]:
                print(
                    f"{'reference':>12}: {values['relations']} "
                    f"triangle{'' if values['relations'] == 1 else 's'} of relations close "
                    f"to {v['translation_mean_m']} ± {v['translation_std_m']} m, "
                    f"{v['rotation_mean_deg']} ± {v['rotation_std_deg']} deg"
                )
            else:
                print(f"{'reference':>12}: no triangles of relations to check it against itself")
        elif "relations" in values:
            print(
                f"{key:>12}: {values['relations']} relations, translation "
                f"{v['translation_mean_m']} ± {v['translation_std_m']} m, "
                f"rotation {v['rotation_mean_deg']} ± {v['rotation_std_deg']} deg"
            )
        else:
            for name, value in values.items():
                print(f"{name:>36}: {_shown(value)}")
    return 0


MAP_PANEL_INCHES = 7.0
"""Width of one panel of ``--map`` (inches; the PNG has the book's 150 dots per inch)."""


def _check_png(path: Path | None, option: str) -> None:
    if path is not None and path.suffix.lower() != ".png":
        raise CommandError(f"{option} writes a PNG: expected a file name ending .png, got {path}")


def _figure(width: float, height: float):
    """A figure of its own, drawn by Agg: no pyplot, no global state."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _save_png(figure, path: Path) -> None:
    from .io.errors import atomic_output

    with atomic_output(path) as temporary:
        figure.savefig(temporary, format="png")


def _write_map(path: Path, scans, panels, title: str) -> None:
    """The scans drawn at each panel's poses, ``panels`` ``[(title, poses (N, 3)), ...]``."""
    import matplotlib as mpl

    from .plotting import BOOK_STYLE, map_stride, plot_scan_map

    every = map_stride(scans)
    drawn = "every scan" if every == 1 else f"1 scan in {every}"
    with mpl.rc_context(BOOK_STYLE):
        figure = _figure(MAP_PANEL_INCHES * len(panels), MAP_PANEL_INCHES)
        axes = figure.subplots(1, len(panels), sharex=True, sharey=True, squeeze=False)[0]
        for ax, (name, poses) in zip(axes, panels, strict=True):
            plot_scan_map(scans, poses, ax, every=every)
            ax.set_title(name)
        # The height that fits the map's shape (within bounds), plus the titles and legend.
        (x0, x1), (y0, y1) = axes[0].get_xlim(), axes[0].get_ylim()
        shape = min(max((y1 - y0) / max(x1 - x0, 1e-9), 0.4), 1.5)
        figure.set_size_inches(MAP_PANEL_INCHES * len(panels), MAP_PANEL_INCHES * shape + 1.2)
        figure.suptitle(f"{title}, {len(scans)} scans ({drawn} drawn)")
        handles, labels = axes[0].get_legend_handles_labels()
        figure.legend(handles, labels, loc="outside lower center", ncol=len(labels))
        _save_png(figure, path)


def _write_evaluation_plot(args, errors, estimate, truth) -> None:
    """Against a truth: the estimate on it and the errors along the run; against relations:
    each relation's errors at its first stamp."""
    import matplotlib as mpl
    import numpy as np

    from .plotting import BOOK_STYLE, plot_relation_errors, plot_run_against_truth, plot_run_errors

    with mpl.rc_context(BOOK_STYLE):
        if truth is not None:
            figure = _figure(12.0, 5.5)
            panels = figure.subplot_mosaic(
                [["path", "position"], ["path", "heading"]], width_ratios=[1.0, 1.1]
            )
            panels["heading"].sharex(panels["position"])
            plot_run_against_truth(errors, truth.times, truth.poses_2d(), panels["path"])
            panels["path"].legend(loc="best", fontsize="small")
            panels["path"].set_title("estimate put on the truth at its first pose")
            plot_run_errors(errors, [panels["position"], panels["heading"]])
            panels["position"].tick_params(labelbottom=False)
            final = errors.summary()
            figure.suptitle(
                f"{args.estimate.name} against {args.truth.name}: {final['poses']} poses, "
                f"final error {final['final_position_m']:.3g} m, "
                f"{final['final_heading_deg']:.3g} deg"
            )
        else:
            figure = _figure(10.0, 6.0)
            axes = figure.subplots(2, 1, sharex=True)
            plot_relation_errors(
                errors, axes, start=float(np.min(estimate.times)), max_dt=args.max_dt
            )
            for ax in axes:
                ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
            figure.suptitle(
                f"{args.estimate.name}: errors of {len(errors)} relations of "
                f"{args.relations.name} (Kümmerle et al. 2009)"
            )
        _save_png(figure, args.plot)


def _shown(value, decimals: int | None = None) -> str:
    """A report's number for people: fixed decimals (or 6 significant digits); n/a for none."""
    import numpy as np

    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    if isinstance(value, int | np.integer):
        return str(value)
    return f"{value:.{decimals}f}" if decimals is not None else f"{value:.6g}"


def _finite_or_null(value):
    """``value`` with every non-finite float replaced by ``None`` (JSON has no NaN)."""
    import numpy as np

    if isinstance(value, dict):
        return {key: _finite_or_null(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_finite_or_null(item) for item in value]
    if isinstance(value, float | np.floating) and not math.isfinite(value):
        return None
    return value


EXAMPLES = {
    "ladar": """\
  ladar simulate --scene ant --trajectory ant-loop --noise 0.02 --seed 1 -o run.clf --truth run.tum
  ladar odometry run.clf -o estimate.tum
  ladar evaluate estimate.tum --truth run.tum
  ladar simulate --help""",
    "simulate": """\
  ladar simulate --scene ant --trajectory ant-loop --noise 0.02 --seed 1 -o run.clf --truth run.tum
  ladar simulate --scene ant --trajectory profile3 --mode 3d -o p3.clf --truth p3.tum
  ladar simulate --scene room.json --trajectory path.csv --sensor lms-200 --rate 5 -o run.clf.bz2
  ladar simulate --scene hallway --trajectory hallway-walk --sensor my-scanner.json -o walk.clf""",
    "odometry": """\
  ladar odometry run.clf -o estimate.tum
  ladar odometry intel.clf.bz2 -o intel.tum --method thesis --filter 15 --rate 5
  ladar odometry run.bag -o run.tum --topic /scan --order stamp
  ladar odometry intel.clf.bz2 -o intel-loops.tum --loops""",
    "evaluate": """\
  ladar evaluate estimate.tum --truth run.tum
  ladar evaluate estimate.tum --truth run.tum --json
  ladar evaluate intel.tum --relations intel.relations --max-dt 10""",
}
"""The examples that end each command's ``--help`` (and ``ladar --help``)."""


def _help(command: str, description: str) -> dict:
    """The help of a command: its description wrapped, then its examples as written."""
    return {
        "description": textwrap.fill(description, width=79),
        "epilog": f"examples:\n{EXAMPLES[command]}",
        "formatter_class": argparse.RawDescriptionHelpFormatter,
    }


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ladar",
        **_help("ladar", "Simulate, match and evaluate 2D laser scans (ladar_core)."),
    )
    parser.add_argument("--version", action="version", version=f"ladar {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--debug", action="store_true", help="show the traceback of an internal error"
    )

    sim = commands.add_parser(
        "simulate",
        parents=[common],
        help="simulate a laser log along a trajectory",
        **_help(
            "simulate",
            "Simulate the scans of a laser moving along a trajectory through a scene and write "
            "them as a CARMEN log: FLASER for a 180 deg scanner, ROBOTLASER1 otherwise.",
        ),
    )
    sim.add_argument(
        "--scene",
        required=True,
        help=f"built-in ({', '.join(BUILTIN_SCENE_NAMES)}) or a scene JSON file",
    )
    sim.add_argument(
        "--trajectory",
        required=True,
        help=f"built-in ({', '.join(BUILTIN_TRAJECTORY_NAMES)}), quadrotor profile "
        f"({', '.join(PROFILE_NAMES)}), several of one kind joined by '+' (flown one after the "
        "other), or a t,x,y,yaw CSV file",
    )
    sim.add_argument(
        "--sensor",
        default="ld-oem-1000",
        metavar="NAME|FILE.json",
        help=f"built-in sensor model ({', '.join(sorted(SENSOR_NAMES))}; default: ld-oem-1000) or "
        "a sensor JSON file (schema ladar-sensor: field of view, angular resolution, min/max "
        "range, range noise, scan rate; see ladar_core.io.sensor_json)",
    )
    sim.add_argument(
        "--noise",
        type=_non_negative,
        default=None,
        metavar="SIGMA_M",
        help="range noise 1-sigma in metres (default: the sensor's data sheet)",
    )
    sim.add_argument(
        "--rate",
        type=_positive,
        default=None,
        metavar="HZ",
        help="scans written per second (default: every revolution)",
    )
    sim.add_argument(
        "--mode",
        choices=["2d", "3d"],
        default="2d",
        help="2d: walls as segments; 3d: walls as planes with floor and ceiling, "
        "the vehicle's roll and pitch tilting the scan (profiles 1-4 fly the "
        "quadrotor; a planar trajectory is flown level at 1.5 m)",
    )
    sim.add_argument(
        "--seed",
        type=_count,
        default=0,
        help="seed of the random generator (a non-negative integer)",
    )
    sim.add_argument(
        "--dropout",
        type=_probability,
        default=0.0,
        metavar="P",
        help="probability that a beam returns nothing",
    )
    sim.add_argument(
        "--mount",
        type=_mount,
        default=(0.0, 0.0, 0.0),
        metavar="X,Y,YAW_DEG",
        help="scanner pose on the vehicle (default 0,0,0)",
    )
    sim.add_argument(
        "--no-in-scan-motion",
        action="store_true",
        help="take every beam of a scan at the pose of its first beam",
    )
    sim.add_argument(
        "-o",
        "--output",
        required=True,
        type=Path,
        metavar="OUT.clf",
        help="CARMEN log to write (.bz2/.gz compress)",
    )
    sim.add_argument(
        "--truth",
        type=Path,
        metavar="OUT.tum",
        help="also write the true vehicle poses at the scan times as TUM",
    )
    sim.set_defaults(run=_cmd_simulate)

    odo = commands.add_parser(
        "odometry",
        parents=[common],
        help="estimate poses along a laser log by scan matching",
        **_help(
            "odometry",
            "Match the scans of a CARMEN log (FLASER or ROBOTLASER1) and write one TUM pose per "
            "input scan, in input order, the first being the identity. The log's wheel odometry "
            "is not used. Bad lines are skipped and counted.",
        ),
    )
    odo.add_argument(
        "log",
        type=Path,
        metavar="IN",
        help="CARMEN log (.clf, .clf.bz2, .gz) or ROS 1/2 bag with LaserScan",
    )
    odo.add_argument(
        "--topic", default=None, help="LaserScan topic of a bag (default: its only LaserScan topic)"
    )
    odo.add_argument(
        "--order",
        choices=("stamp", "record"),
        default=None,
        help="bags: match the scans in the order of their header stamps (default: what the "
        "sensor measured) or of the bag's record times (also their stamps)",
    )
    odo.add_argument(
        "-o",
        "--output",
        required=True,
        type=Path,
        metavar="OUT.tum",
        help="TUM trajectory to write",
    )
    odo.add_argument(
        "--method",
        choices=MATCHERS,
        default="histogram",
        help="matcher (default: histogram): "
        + "; ".join(f"{name}: {spec.description}" for name, spec in REGISTRY.items()),
    )
    odo.add_argument(
        "--rate",
        type=_positive,
        default=None,
        metavar="HZ",
        help="match scans at this rate, chosen by their time stamps (default: all)",
    )
    odo.add_argument(
        "--filter",
        type=int,
        default=None,
        metavar="N",
        help="moving-average filter setting in points (histogram matchers)",
    )
    odo.add_argument(
        "--revisit",
        choices=REVISIT_MODES,
        default=DEFAULT_REVISIT,
        help="take stored keyframes up again when the scanner comes back near them: with "
        "full-circle scans only (default), always, or never (the thesis method holds no "
        "keyframes and never revisits)",
    )
    odo.add_argument(
        "--loops",
        action="store_true",
        help="after the odometry, find the places seen again (by range histograms and "
        "whole-circle histogram matches) and correct the run with a pose graph",
    )
    odo.add_argument(
        "--fov-deg",
        type=_positive,
        default=None,
        metavar="DEG",
        help="field of view of FLASER scans (default 180)",
    )
    odo.add_argument(
        "--max-range",
        type=_positive,
        default=None,
        metavar="M",
        help="FLASER readings at or above this range are no return (default: from the log's "
        "PARAM lines, else the scanner's saturation value, the repeated top reading)",
    )
    odo.add_argument(
        "--scan-period",
        type=_non_negative,
        default=None,
        metavar="S",
        help="seconds one sweep of the scanner takes, to compensate the motion "
        "during a sweep (CARMEN logs do not record it; default 0: instantaneous)",
    )
    odo.add_argument(
        "--map",
        type=Path,
        default=None,
        metavar="FILE.png",
        help="also draw the scans at the estimated poses, with the path, as a PNG (with "
        "--loops: before and after loop closure, side by side)",
    )
    odo.set_defaults(run=_cmd_odometry)

    ev = commands.add_parser(
        "evaluate",
        parents=[common],
        help="score an estimated trajectory",
        **_help(
            "evaluate",
            "Score a TUM trajectory with the relation metric of Kummerle et al. (2009) against a "
            ".relations file (mean and standard deviation of translational and rotational "
            "error), or against a true TUM trajectory (errors along the run, drift per minute, "
            "1 s relative pose error). With relations it also reports how well the relations "
            "agree with each other: the closure error of every triangle a->b, b->c, a->c.",
        ),
    )
    ev.add_argument("estimate", type=Path, metavar="EST.tum")
    which = ev.add_mutually_exclusive_group(required=True)
    which.add_argument("--relations", type=Path, metavar="FILE", help="reference relations")
    which.add_argument("--truth", type=Path, metavar="FILE.tum", help="true trajectory")
    ev.add_argument(
        "--max-dt",
        type=_positive,
        default=None,
        metavar="S",
        help="also report the relations spanning at most S seconds",
    )
    ev.add_argument("--json", action="store_true", help="print the report as JSON")
    ev.add_argument(
        "--lenient",
        action="store_true",
        help="skip and count bad rows of the relations file instead of failing",
    )
    ev.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="FILE.png",
        help="also draw a PNG: the estimate on the truth with the position and heading error "
        "along the run, or each relation's errors along the run (those within --max-dt "
        "highlighted)",
    )
    ev.set_defaults(run=_cmd_evaluate)
    return parser


def main(argv=None) -> int:
    """Run the ``ladar`` command; returns the exit status (0, 2 for the user's error, 3 for an
    internal one)."""
    args = _parser().parse_args(argv)
    try:
        return args.run(args)
    except USER_ERRORS as exc:
        print(f"ladar {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return USAGE_ERROR
    except MemoryError:
        print(f"ladar {args.command}: error: out of memory", file=sys.stderr)
        return USAGE_ERROR
    except Exception as exc:
        if args.debug:
            traceback.print_exc()
        print(
            f"ladar {args.command}: internal error (a bug, please report it): "
            f"{type(exc).__name__}: {_one_line(exc)}"
            + ("" if args.debug else " (--debug shows where)"),
            file=sys.stderr,
        )
        return INTERNAL_ERROR


def _one_line(exc: BaseException, limit: int = 300) -> str:
    """The first line of an exception's message, at most ``limit`` characters."""
    lines = str(exc).strip().splitlines() or [type(exc).__name__]
    text = lines[0]
    return text if len(text) <= limit else text[: limit - 1] + "…"


if __name__ == "__main__":
    sys.exit(main())
