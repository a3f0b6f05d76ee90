"""The ``ladar`` command.

::

    ladar simulate --scene NAME|FILE.json --trajectory NAME|FILE.csv [--sensor NAME]
                   [--noise SIGMA_M] [--rate HZ] [--mode 2d] [--seed N] -o OUT.clf
                   [--truth OUT.tum]

Errors (a missing or malformed file, a bad argument) print one line naming the problem to
stderr and exit with status 2; stdout carries nothing but what a command is asked to print.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from . import __version__
from .io import FileFormatError, read_scene, read_trajectory_csv, write_carmen, write_tum
from .scene import BUILTIN_SCENES, builtin_scene
from .sensors import SENSORS, get_sensor
from .simulate import simulate_run
from .trajectory import BUILTIN_TRAJECTORIES, builtin_trajectory

__all__ = ["main"]


class CommandError(Exception):
    """A problem to report in one line with exit status 2."""


def _scene(spec: str):
    if spec.lower() in BUILTIN_SCENES:
        return builtin_scene(spec)
    path = Path(spec)
    if not path.is_file():
        raise CommandError(
            f"scene {spec!r} is neither a built-in ({', '.join(BUILTIN_SCENES)}) nor a file"
        )
    return read_scene(path)


def _trajectory(spec: str):
    if spec.lower() in BUILTIN_TRAJECTORIES:
        return builtin_trajectory(spec)
    path = Path(spec)
    if not path.is_file():
        raise CommandError(
            f"trajectory {spec!r} is neither a built-in ({', '.join(BUILTIN_TRAJECTORIES)}) "
            "nor a file"
        )
    return read_trajectory_csv(path)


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


def _non_negative(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"expected a non-negative number, got {text!r}")
    return value


def _positive(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _cmd_simulate(args) -> int:
    scene = _scene(args.scene)
    trajectory = _trajectory(args.trajectory)
    sensor = get_sensor(args.sensor)
    clearance = scene.distance_to_walls(trajectory.poses[:, :2]).min()
    if clearance < 0.05:
        raise CommandError(
            f"trajectory {trajectory.name!r} comes within {clearance:.3f} m of a wall of scene "
            f"{scene.name!r}; it must stay inside the free space"
        )
    run = simulate_run(
        scene,
        trajectory,
        sensor,
        rate=args.rate,
        noise_sigma=args.noise,
        dropout=args.dropout,
        rng=np.random.default_rng(args.seed),
        sensor_pose=args.mount,
        in_scan_motion=not args.no_in_scan_motion,
    )
    write_carmen(
        args.output,
        run.scans,
        precision=6,
        accuracy=sensor.range_sigma if args.noise is None else args.noise,
    )
    if args.truth:
        write_tum(args.truth, run.truth.times, run.truth.poses)
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ladar",
        description="Simulate, match and evaluate 2D laser scans (ladar_core).",
    )
    parser.add_argument("--version", action="version", version=f"ladar {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sim = commands.add_parser(
        "simulate",
        help="simulate a laser log along a trajectory",
        description=(
            "Simulate the scans of a laser moving along a trajectory through a scene and write "
            "them as a CARMEN log: FLASER for a 180 deg scanner, ROBOTLASER1 otherwise."
        ),
    )
    sim.add_argument(
        "--scene",
        required=True,
        help=f"built-in ({', '.join(BUILTIN_SCENES)}) or a scene JSON file",
    )
    sim.add_argument(
        "--trajectory",
        required=True,
        help=f"built-in ({', '.join(BUILTIN_TRAJECTORIES)}) or a t,x,y,yaw CSV file",
    )
    sim.add_argument(
        "--sensor",
        default="ld-oem-1000",
        choices=sorted(SENSORS),
        help="sensor model (default: ld-oem-1000)",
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
    sim.add_argument("--mode", choices=["2d"], default="2d", help="simulation mode")
    sim.add_argument("--seed", type=int, default=0, help="seed of the random generator")
    sim.add_argument(
        "--dropout",
        type=_non_negative,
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
    return parser


def main(argv=None) -> int:
    """Run the ``ladar`` command; returns the exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (CommandError, FileFormatError, FileNotFoundError, ValueError, KeyError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        print(f"ladar {args.command}: error: {message}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"ladar {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
