"""Chapter 1 (simulating the scanner): the figures, tables and statistics only that chapter needs.

The chapter states each experiment in a few lines; the drawing, the table building and the
reading of the public logs' stationary stretches are here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.noise import beam_statistics, stationary_stretches
from ladar_core.evaluation.results import reproduction_row
from ladar_core.io import datasets, read_carmen
from ladar_core.plotting import plot_range_statistics, plot_scan, plot_scene
from ladar_core.scan import ScanSequence
from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.simulate import simulate_scan

__all__ = [
    "Spread",
    "comparison_table",
    "grid_share",
    "one_beam",
    "plot_ant_layout",
    "plot_beam",
    "plot_full_scan",
    "plot_real_spreads",
    "plot_simulated_spread",
    "reproduction_rows",
    "spread_table",
    "stationary_scans",
    "stationary_spread",
    "wall_table",
]


def one_beam(scene, position, heading, max_range):
    """The end point of one beam at its maximum range (eq 3.3) and its simulated return.

    Parameters
    ----------
    scene : Scene2D
    position : array_like, shape (2,)
        The scanner, metres.
    heading : float
        The beam's direction in the navigation frame, ψm = ψv + ψs (radians).
    max_range : float
        Metres.

    Returns
    -------
    end : numpy.ndarray, shape (2,)
        The beam's end point at its maximum range.
    hit : float
        The range of the nearest hit, ``inf`` when the beam meets nothing.
    """
    position = np.asarray(position, dtype=float)
    end = position + max_range * np.array([math.cos(heading), math.sin(heading)])
    hit = float(cast_rays(scene, position, [heading], max_range=max_range)[0])
    return end, hit


def plot_beam(scene, position, end):
    """Fig 3.2: the scene, the vehicle and one beam drawn to its maximum range."""
    ax = plot_scene(scene)
    ax.plot(*np.column_stack([position, end]), color="tab:red", label="beam to its 50 m range")
    ax.plot(*position, "ko", label="vehicle at (10, 10)")
    ax.legend(loc="upper right")
    return ax


def plot_full_scan(scene, scan, pose, sensor, every_degrees=5.0):
    """Fig 3.3: a scan's points in the scene, with the beams every `every_degrees` drawn."""
    ax = plot_scene(scene)
    every = round(math.radians(every_degrees) / sensor.angular_resolution)
    plot_scan(scan, pose, ax, beams_every=every, color="k", marker="x", markersize=3)
    return ax


def plot_ant_layout(ant):
    """Fig 3.4: the room, the office and the door, beside the whole layout with its hallway."""
    fig, (ax_room, ax_all) = plt.subplots(1, 2, figsize=(10, 5), width_ratios=[2, 1])
    plot_scene(ant, ax_room)
    ax_room.set_xlim(-1, 25)
    ax_room.set_ylim(-1, 16)
    ax_room.set_title("the room, the office and the door")
    labels = {"office\n(portable walls)": (10.5, 4), "door": (21.3, 12), "hallway": (22.5, 6)}
    for label, xy in labels.items():
        ax_room.annotate(label, xy, ha="center", va="center", fontsize=8, color="tab:blue")
    plot_scene(ant, ax_all)
    ax_all.set_title("with the 200 m hallway")
    return fig


def wall_table(scene) -> pd.DataFrame:
    """Every wall of a scene: its name, end points and length (metres, one decimal)."""
    segments = scene.segments
    return pd.DataFrame(
        {
            "wall": scene.segment_names,
            "from (m)": [tuple(s[0].round(1)) for s in segments],
            "to (m)": [tuple(s[1].round(1)) for s in segments],
            "length (m)": np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1).round(1),
        }
    )


def stationary_scans(scene, sensor, pose, count, noise_sigma, rng) -> ScanSequence:
    """`count` scans from one pose, one scan period apart, with Gaussian range noise."""
    return ScanSequence(
        simulate_scan(
            scene, sensor, pose, time=k * sensor.scan_period, noise_sigma=noise_sigma, rng=rng
        )
        for k in range(count)
    )


def plot_simulated_spread(stats):
    """Fig 3.5(b): per-beam mean range ± σ of the simulated stationary scans."""
    fig, ax = plt.subplots(figsize=(9, 4))
    plot_range_statistics(stats.mean, stats.sigma, ax, label="simulated")
    ax.legend(loc="upper right")
    return fig


def grid_share(scans) -> float:
    """Share of valid readings whose last centimetre digit is 1 or 6 (0.2 if uniform)."""
    cm = np.concatenate([np.round(100 * s.ranges[s.valid]) for s in scans])
    return float(np.isin(cm % 10, [1, 6]).mean())


@dataclass(frozen=True)
class Spread:
    """The per-beam spread of a log's first stationary stretch.

    Attributes
    ----------
    name : str
        The log's short name (``"intel"``).
    stats : BeamStatistics
        Per-beam mean and sample σ over the stretch.
    record : dict
        What the chapter keeps in its results: first scan, scans, duration (s), mean and median
        σ (cm), beams used, share of beams spreading by over 10 cm, share of readings ending in
        1 or 6 cm.
    """

    name: str
    stats: object
    record: dict


def stationary_spread(name: str, dataset: str, max_scans: int) -> Spread:
    """The per-beam spread over the first stationary stretch (at most `max_scans`) of a log.

    A robot standing still shows as consecutive scans with identical wheel-odometry poses.

    Parameters
    ----------
    name : str
        A label (``"intel"``).
    dataset : str
        The registry name of the CARMEN log (``"radish/intel.clf.bz2"``).
    max_scans : int
    """
    log = read_carmen(datasets.fetch(dataset))
    start, stop = stationary_stretches(log.robot_poses, min_length=20)[0]
    stop = min(stop, start + max_scans)
    scans = log.scans[start:stop]
    stats = beam_statistics(scans, ddof=1)
    record = {
        "first_scan": start,
        "scans": stop - start,
        "duration_s": log.times[stop - 1] - log.times[start],
        "mean_sigma_cm": 100 * stats.mean_sigma,
        "median_sigma_cm": 100 * stats.median_sigma,
        "beams_used": int(stats.used.sum()),
        "share_of_beams_sigma_over_10cm": np.mean(stats.sigma[stats.used] > 0.10),
        "share_of_readings_ending_in_1_or_6_cm": grid_share(scans),
    }
    return Spread(name, stats, record)


def plot_real_spreads(spreads):
    """Fig 3.5(a) stand-in: per-beam mean ± σ of each log's stationary stretch, side by side."""
    fig, axes = plt.subplots(1, len(spreads), figsize=(11, 4))
    for ax, spread in zip(np.atleast_1d(axes), spreads, strict=True):
        plot_range_statistics(
            spread.stats.mean, spread.stats.sigma, ax, label=spread.name, color="tab:green"
        )
        r = spread.record
        last = r["first_scan"] + r["scans"] - 1
        ax.set_title(f"{spread.name}: scans {r['first_scan']}–{last} ({r['duration_s']:.0f} s)")
        ax.legend(loc="upper right")
    return fig


def comparison_table(results: dict, sensor) -> pd.DataFrame:
    """Thesis against ours: the simulated and measured spreads, the data sheet and Fig 3.2."""
    sim, real = results["fig3_5_simulated"], results["fig3_5_real"]
    intel, aces = real["intel"], real["aces"]
    rows = [
        [
            "simulated, σ = 38 mm, average per-beam σ over 100 scans",
            "3.77 cm",
            f"{sim['mean_sigma_cm']:.2f} cm (sample σ), "
            f"{sim['mean_sigma_cm_population']:.2f} cm (population σ)",
            "the thesis's value is the population form of the statistic",
        ],
        [
            "measured, stationary scanner, average per-beam σ",
            "0.91 cm (LD-OEM 1000, ANT Center)",
            f"Intel {intel['median_sigma_cm']:.2f} cm median ({intel['mean_sigma_cm']:.1f} cm "
            f"mean); ACES {aces['median_sigma_cm']:.2f} cm median "
            f"({aces['mean_sigma_cm']:.2f} cm mean)",
            "other scanners (SICK LMS), ranges stored in 1 and 5 cm steps, "
            "people moving in the Intel lab",
        ],
        [
            "data sheet: 1-σ / systematic / resolution",
            "25 mm / 38 mm / 3.9 mm",
            f"{1000 * sensor.range_sigma:.0f} mm / {1000 * sensor.systematic_error:.0f} mm / "
            f"{1000 * sensor.range_resolution:.1f} mm",
            "the sensor model carries the data sheet",
        ],
        [
            "Fig 3.2 beam direction ψm",
            "−45° + 10°",
            f"{results['fig3_2']['psi_m_deg']:.0f}°",
            "same",
        ],
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction_rows(results: dict, room, ant) -> list[dict]:
    """The chapter's rows of the book's reproduction table (Fig 3.1–3.5)."""
    sim, real = results["fig3_5_simulated"], results["fig3_5_real"]
    hit = results["fig3_2"]["hit_range_m"]
    fig33 = results["fig3_3"]
    return [
        reproduction_row(
            "Fig 3.1",
            "two walls of a 100 m room and a circle of radius 10 m",
            "(0,0)–(0,100), (0,100)–(100,100), circle at (50, 50)",
            f"{len(room.segments)} walls, {len(room.circles)} circle, drawn",
            "reproduced",
        ),
        reproduction_row(
            "Fig 3.2",
            "one beam from (10, 10), heading −45°, scanner angle 10°, 50 m",
            "ψm = ψv + ψs = −35°",
            f"ψm = {results['fig3_2']['psi_m_deg']:.0f}°, "
            + ("no return within 50 m" if math.isinf(hit) else f"return at {hit:.2f} m"),
            "reproduced",
        ),
        reproduction_row(
            "Fig 3.3",
            "a full scan from (10, 10), 2 cm noise",
            "drawn, every 5th beam",
            f"{fig33['valid_beams']} of {fig33['beams']} beams return, drawn",
            "reproduced",
        ),
        reproduction_row(
            "Fig 3.4",
            "the ANT Center layout",
            "horseshoe room around an office, hallways 100 m both ways, walls to the nearest metre",
            f"{len(ant.segments)} walls: 21 m × 15 m room, 7 m × 8 m office, 3 m hallway",
            "stand-in",
            "the thesis prints no dimensions: our layout is read off its figures, with a reason "
            "for each number",
        ),
        reproduction_row(
            "Fig 3.5",
            "simulated per-beam σ of 100 stationary scans at σ = 38 mm",
            "3.77 cm",
            f"{sim['mean_sigma_cm_population']:.2f} cm (population σ), "
            f"{sim['mean_sigma_cm']:.2f} cm (sample σ)",
            "reproduced",
            "the thesis's value is the population form of the statistic",
        ),
        reproduction_row(
            "Fig 3.5",
            "measured per-beam σ of a stationary scanner",
            "0.91 cm (LD-OEM 1000)",
            f"median {real['intel']['median_sigma_cm']:.2f} cm (Intel), "
            f"{real['aces']['median_sigma_cm']:.2f} cm (ACES)",
            "stand-in",
            "other scanners (SICK LMS) in public logs; their ranges are stored in 1 and 5 cm steps "
            "and people walk through the Intel lab",
        ),
    ]


def spread_table(real: dict) -> pd.DataFrame:
    """The stationary-stretch records of the logs, one row per log, three decimals."""
    return pd.DataFrame(real).T.round(3)
