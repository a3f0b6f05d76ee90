# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Simulating the scanner
#
# Thesis sections 3.1–3.2 build a 2D simulator of a line-scanning laser: walls as line segments,
# obstacles as circles, and a scanner that casts one beam per angular step from the vehicle's
# pose, keeps the nearest intersection, and adds Gaussian range noise. They then check the noise
# model against 100 stationary scans of the real LD-OEM 1000 (Fig 3.5). This chapter rebuilds each
# step with `ladar_core` and compares the numbers.
#
# What stands in for what:
#
# * **The LD-OEM 1000** is the sensor model `ld-oem-1000` (360°, 0.5° steps, 10 Hz, data-sheet
#   errors: 1-σ 25 mm, systematic 38 mm, resolution 3.9 mm).
# * **The ANT Center**, whose walls the thesis "mapped to the nearest meter" without printing the
#   dimensions, is the reconstructed layout `ant` (every dimension and its reason is in the
#   docstring of `ladar_core.sim.scene`, and in the table below).
# * **The 100 real stationary LD-OEM scans** are stationary stretches of the public Intel and
#   ACES logs (SICK LMS scanners), found from their wheel odometry.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
STATIONARY_SCANS = 100
RESULTS_DIR = "../build/full/results"

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.noise import beam_statistics, stationary_stretches
from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.io import datasets, read_carmen
from ladar_core.plotting import plot_range_statistics, plot_scan, plot_scene, use_book_style
from ladar_core.scan import ScanSequence
from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

use_book_style()
rng = np.random.default_rng(SEED)
results = {"seed": SEED, "quick": QUICK}
ld_oem = get_sensor("ld-oem-1000")

# %% [markdown]
# ## The environment (Fig 3.1)
#
# A scene is a set of wall segments and circles. Fig 3.1 shows two walls of a 100 m square room,
# (0, 0)–(0, 100) and (0, 100)–(100, 100), and a circle of radius 10 m at (50, 50) standing for
# a pole or a person.

# %%
room = builtin_scene("room100")
ax = plot_scene(room)
ax.set_title("Fig 3.1 — two walls of a 100 m square room and a circle")
plt.show()

# %% [markdown]
# ## One beam (Fig 3.2)
#
# The beam's direction in the navigation frame is the vehicle's heading plus the scanner's angle,
# $\psi_m = \psi_v + \psi_s$; the beam is the segment from the scanner to the point at maximum
# range, $(P_x + \rho\cos\psi_m,\; P_y + \rho\sin\psi_m)$ (eq 3.3), checked against every element
# of the scene, keeping the nearest hit. Fig 3.2's example: the vehicle at (10, 10) heading −45°,
# the scanner at 10°, a range of 50 m.

# %%
position = np.array([10.0, 10.0])
psi_v, psi_s, beam_range = math.radians(-45.0), math.radians(10.0), 50.0
psi_m = psi_v + psi_s
end = position + beam_range * np.array([math.cos(psi_m), math.sin(psi_m)])
hit = cast_rays(room, position, [psi_m], max_range=beam_range)[0]
ax = plot_scene(room)
ax.plot(*np.column_stack([position, end]), color="tab:red", label="beam to its 50 m range")
ax.plot(*position, "ko", label="vehicle at (10, 10)")
ax.legend(loc="upper right")
ax.set_title("Fig 3.2 — one simulated beam, $\\psi_m = -45° + 10° = -35°$")
plt.show()
print(
    f"psi_m = {math.degrees(psi_m):.1f} deg, beam end point {end.round(2)}, "
    f"return: {'none within 50 m' if math.isinf(hit) else f'{hit:.2f} m'}"
)
results["fig3_2"] = {"psi_m_deg": math.degrees(psi_m), "end_point": end, "hit_range_m": hit}

# %% [markdown]
# The beam points down and to the right, away from both walls and the circle, so within its
# 50 m it meets nothing: the simulator reports *no return* (an infinite range, never a wall).
#
# ## A full scan (Fig 3.3)
#
# A whole revolution of the LD-OEM from the same pose, with 2 cm Gaussian noise. As in the
# thesis's figure, the beams every 5° are drawn in red.

# %%
scan_fig33 = simulate_scan(room, ld_oem, (10.0, 10.0, psi_v), noise_sigma=0.02, rng=rng)
every_5_degrees = round(math.radians(5.0) / ld_oem.angular_resolution)
ax = plot_scene(room)
plot_scan(
    scan_fig33,
    (10.0, 10.0, psi_v),
    ax,
    beams_every=every_5_degrees,
    color="k",
    marker="x",
    markersize=3,
)
ax.set_title("Fig 3.3 — a full scan from (10, 10), 2 cm noise, beams every 5° in red")
plt.show()
print(
    f"{scan_fig33.n_valid} of {len(scan_fig33)} beams return (the others leave the "
    f"two-walled room); nearest return {np.nanmin(scan_fig33.ranges):.2f} m"
)
results["fig3_3"] = {"valid_beams": scan_fig33.n_valid, "beams": len(scan_fig33)}

# %% [markdown]
# ## The ANT-Center-like layout (Fig 3.4)
#
# The thesis's test room is a horseshoe: a temporary office of portable walls stands in the
# middle of it, and long hallways run outside its entrance, modelled as extending 100 m both
# ways. The thesis gives no dimensions; ours, in whole metres as the thesis's map, are:

# %%
ant = builtin_scene("ant")
fig, (ax_room, ax_all) = plt.subplots(1, 2, figsize=(10, 5), width_ratios=[2, 1])
plot_scene(ant, ax_room)
ax_room.set_xlim(-1, 25)
ax_room.set_ylim(-1, 16)
ax_room.set_title("the room, the office and the door")
for label, xy in {
    "office\n(portable walls)": (10.5, 4),
    "door": (21.3, 12),
    "hallway": (22.5, 6),
}.items():
    ax_room.annotate(label, xy, ha="center", va="center", fontsize=8, color="tab:blue")
plot_scene(ant, ax_all)
ax_all.set_title("with the 200 m hallway")
fig.suptitle("Fig 3.4 — our ANT-Center-like simulation layout")
plt.show()
walls = pd.DataFrame(
    {
        "wall": ant.segment_names,
        "from (m)": [tuple(s[0].round(1)) for s in ant.segments],
        "to (m)": [tuple(s[1].round(1)) for s in ant.segments],
        "length (m)": np.linalg.norm(ant.segments[:, 1] - ant.segments[:, 0], axis=1).round(1),
    }
)
walls

# %% [markdown]
# Why these numbers: Fig 4.2 draws the room with axis ticks up to about 20 m, so the room is
# 21 m × 15 m; the office (7 m × 8 m) stands against the south wall, leaving arms 7 m wide, which
# makes the horseshoe; the 2 m double door sits in the east wall where a path 1.5 m from that wall,
# shifted 3 m east (the thesis's Profile 3), passes into the 3 m hallway. The 15 m width avoids two
# parallel walls 2 m apart modulo the thesis's 4 m translation window, a coincidence that would make
# two translation peaks tie exactly (chapter 3 of this book shows why).
#
# ## Noise: 100 stationary scans (Fig 3.5)
#
# The thesis simulated 100 stationary scans with additive white Gaussian noise of 38 mm and
# computed, for every beam, the standard deviation of its range over the scans; averaged over the
# beams this gave **3.77 cm**. We do the same in our layout, with the LD-OEM's 3.9 mm range
# resolution applied after the noise.

# %%
pose_still = (3.5, 6.0, math.radians(30.0))
n_stationary = 25 if QUICK else STATIONARY_SCANS
stationary = ScanSequence(
    simulate_scan(ant, ld_oem, pose_still, time=k * ld_oem.scan_period, noise_sigma=0.038, rng=rng)
    for k in range(n_stationary)
)
sim_stats = beam_statistics(stationary, ddof=1)
sim_stats_pop = beam_statistics(stationary, ddof=0)
fig, ax = plt.subplots(figsize=(9, 4))
plot_range_statistics(sim_stats.mean, sim_stats.sigma, ax, label="simulated")
ax.set_title(f"Fig 3.5(b) — {n_stationary} simulated stationary scans at σ = 38 mm")
ax.legend(loc="upper right")
plt.show()
print(
    f"average per-beam sigma: {100 * sim_stats.mean_sigma:.3f} cm (sample, ddof=1), "
    f"{100 * sim_stats_pop.mean_sigma:.3f} cm (population, ddof=0); thesis 3.77 cm"
)
results["fig3_5_simulated"] = {
    "scans": n_stationary,
    "noise_sigma_m": 0.038,
    "mean_sigma_cm": 100 * sim_stats.mean_sigma,
    "mean_sigma_cm_population": 100 * sim_stats_pop.mean_sigma,
    "thesis_mean_sigma_cm": 3.77,
}

# %% [markdown]
# What to expect: rounding to 3.9 mm adds a variance of $0.39^2/12$ cm², so a beam's spread is
# $\sqrt{3.8^2 + 0.0127} = 3.802$ cm; the sample standard deviation of $n$ draws averages
# $\approx 3.802\,(1 - 1/4n)$ = 3.79 cm for $n = 100$, and the population form (dividing by $n$)
# $\approx 3.79\sqrt{(n-1)/n}$ = 3.77 cm — the thesis's value. The average over 720 beams varies by
# about 0.01 cm from seed to seed.
#
# ## The real scanner's spread: stationary stretches of public logs
#
# The thesis measured 0.91 cm on its own LD-OEM, far better than the 3.8 cm it had assumed. We
# have no LD-OEM; what we have are two public logs of SICK LMS scanners. A robot standing still
# shows as consecutive scans with *identical* wheel-odometry poses; the longest such stretch of each
# log gives up to 100 stationary scans.


# %%
def grid_share(scans):
    """Share of valid readings whose last centimetre digit is 1 or 6 (0.2 if uniform)."""
    cm = np.concatenate([np.round(100 * s.ranges[s.valid]) for s in scans])
    return float(np.isin(cm % 10, [1, 6]).mean())


def stationary_spread(name: str, n_scans: int):
    log = read_carmen(datasets.fetch(f"radish/{name}.clf.bz2"))
    start, stop = stationary_stretches(log.robot_poses, min_length=20)[0]
    stop = min(stop, start + n_scans)
    stats = beam_statistics(log.scans[start:stop], ddof=1)
    moving = np.mean(stats.sigma[stats.used] > 0.10)
    return log, (start, stop), stats, moving


real = {}
fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=False)
for ax, name in zip(axes, ["intel", "aces"], strict=True):
    log, (start, stop), stats, moving = stationary_spread(name, STATIONARY_SCANS)
    plot_range_statistics(stats.mean, stats.sigma, ax, label=name, color="tab:green")
    span = log.times[stop - 1] - log.times[start]
    ax.set_title(f"{name}: scans {start}–{stop - 1} ({span:.0f} s)")
    ax.legend(loc="upper right")
    real[name] = {
        "first_scan": start,
        "scans": stop - start,
        "duration_s": span,
        "mean_sigma_cm": 100 * stats.mean_sigma,
        "median_sigma_cm": 100 * stats.median_sigma,
        "beams_used": int(stats.used.sum()),
        "share_of_beams_sigma_over_10cm": moving,
        "share_of_readings_ending_in_1_or_6_cm": grid_share(log.scans[start:stop]),
    }
fig.suptitle("Fig 3.5(a) stand-in — stationary stretches of the Intel and ACES logs")
plt.show()
results["fig3_5_real"] = real
pd.DataFrame(real).T.round(3)

# %% [markdown]
# Two things shape these numbers. People walk through the Intel lab while the robot stands: a few
# beams see them and spread by tens of centimetres to metres, which pulls the *mean* far above the
# typical beam, so the *median* over beams is the fair comparison there. And both logs store
# quantized ranges: whole centimetres in Intel, and in ACES a coarser grid — most readings end in
# 1 or 6 cm (the last column of the table; a uniform centimetre would give 0.2), close to 5 cm
# steps — which puts a floor of about step/√12 (1.4 cm for 5 cm steps) under a beam's spread,
# above the thesis's 0.91 cm however good the scanner.
#
# ## Thesis vs ours

# %%
comparison = pd.DataFrame(
    [
        [
            "simulated, σ = 38 mm, average per-beam σ over 100 scans",
            "3.77 cm",
            f"{results['fig3_5_simulated']['mean_sigma_cm']:.2f} cm (sample σ), "
            f"{results['fig3_5_simulated']['mean_sigma_cm_population']:.2f} cm (population σ)",
            "the thesis's value is the population form of the statistic",
        ],
        [
            "measured, stationary scanner, average per-beam σ",
            "0.91 cm (LD-OEM 1000, ANT Center)",
            f"Intel {real['intel']['median_sigma_cm']:.2f} cm median "
            f"({real['intel']['mean_sigma_cm']:.1f} cm mean); ACES "
            f"{real['aces']['median_sigma_cm']:.2f} cm median "
            f"({real['aces']['mean_sigma_cm']:.2f} cm mean)",
            "other scanners (SICK LMS), ranges stored in 1 and 5 cm steps, "
            "people moving in the Intel lab",
        ],
        [
            "data sheet: 1-σ / systematic / resolution",
            "25 mm / 38 mm / 3.9 mm",
            f"{1000 * ld_oem.range_sigma:.0f} mm / {1000 * ld_oem.systematic_error:.0f} mm / "
            f"{1000 * ld_oem.range_resolution:.1f} mm",
            "the sensor model carries the data sheet",
        ],
        [
            "Fig 3.2 beam direction ψm",
            "−45° + 10°",
            f"{results['fig3_2']['psi_m_deg']:.0f}°",
            "same",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
sim = results["fig3_5_simulated"]
results["reproduction"] = [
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
        f"{results['fig3_3']['valid_beams']} of {results['fig3_3']['beams']} beams return, drawn",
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
write_results(RESULTS_DIR, "01_scanner_simulation", results)

# %% [markdown]
# ## Recap
#
# * The simulator casts every beam of a scan at once against all walls and circles and keeps the
#   nearest hit; beams that meet nothing report *no return*.
# * Noise is added to the true range and then rounded to the sensor's resolution, as the real
#   LD-OEM's 3.9 mm steps show in Fig 3.5(a).
# * 100 simulated stationary scans at σ = 38 mm reproduce the thesis's 3.77 cm when the spread is
#   computed the way the thesis evidently did (population standard deviation); the sample
#   standard deviation gives 3.79 cm.
# * Real scanners can be much better than their data sheet: the typical beam of the public logs
#   spreads by about a centimetre, of the order of the thesis's 0.91 cm, once moving people and the
#   logs' range quantization are accounted for.
