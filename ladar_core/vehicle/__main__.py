"""``python -m ladar_core.vehicle --write-profiles DIR``: design Profiles 1-4 and write their
command files (the package's own are ``ladar_core/vehicle/profiles``)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..sim.scene import builtin_scene
from .clearance import flight_summary
from .design import design_profiles, write_profiles

__all__ = ["main"]


def main(argv=None) -> int:
    """Design Profiles 1-4 and write their command files into a directory, one line per file
    on standard output with the flight's key numbers.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (``--write-profiles DIR``); by default those of the process.

    Returns
    -------
    int
        The exit status, 0.
    """
    parser = argparse.ArgumentParser(
        prog="python -m ladar_core.vehicle",
        description="Design the quadrotor's Profiles 1-4 and write their command files.",
    )
    parser.add_argument("--write-profiles", metavar="DIR", required=True, type=Path)
    args = parser.parse_args(argv)
    flights = design_profiles()
    scene = builtin_scene("ant")
    for path in write_profiles(args.write_profiles, flights):
        summary = flight_summary(flights[path.stem], scene)
        print(f"{path}: " + ", ".join(f"{k} {v:.2f}" for k, v in summary.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
