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
#
# The drawing and table building live in `book/support/scanner_simulation.py`; the cells below
# state each experiment and show its result.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
STATIONARY_SCANS = 100
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import math

import matplotlib.pyplot as plt
import numpy as np
from myst_nb import glue

from ladar_core.evaluation.noise import beam_statistics
from ladar_core.evaluation.results import write_results
from ladar_core.plotting import plot_scene, use_book_style
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan
from support import scanner_simulation as ch

use_book_style()
rng = np.random.default_rng(SEED)
results = {"seed": SEED, "quick": QUICK}
ld_oem = get_sensor("ld-oem-1000")

# %% [markdown]
# ## The environment (Fig 3.1)
#
# A scene is a set of wall segments and circles. Fig 3.1 shows two walls of a 100 m square room,
# (0, 0)–(0, 100) and (0, 100)–(100, 100), and a circle of radius 10 m at (50, 50) standing for
# a pole or a person ({numref}`fig-01-room`).

# %% mystnb={"figure": {"caption": "Thesis Fig 3.1: two walls of a 100 m square room and a circle of radius 10 m at (50, 50).", "name": "fig-01-room"}}
room = builtin_scene("room100")
plot_scene(room)
plt.show()

# %% [markdown]
# ## One beam (Fig 3.2)
#
# The beam's direction in the navigation frame is the vehicle's heading plus the scanner's angle,
# $\psi_m = \psi_v + \psi_s$; the beam is the segment from the scanner to the point at maximum
# range, $(P_x + \rho\cos\psi_m,\; P_y + \rho\sin\psi_m)$ (eq 3.3), checked against every element
# of the scene, keeping the nearest hit. Fig 3.2's example: the vehicle at (10, 10) heading −45°,
# the scanner at 10°, a range of 50 m ({numref}`fig-01-beam`).

# %% mystnb={"figure": {"caption": "Thesis Fig 3.2: one simulated beam from (10, 10), ψm = −45° + 10° = −35°, drawn to its 50 m range.", "name": "fig-01-beam"}}
position, psi_v = np.array([10.0, 10.0]), math.radians(-45.0)
psi_m = psi_v + math.radians(10.0)
end, hit = ch.one_beam(room, position, psi_m, max_range=50.0)
ch.plot_beam(room, position, end)
plt.show()

# %%
results["fig3_2"] = {"psi_m_deg": math.degrees(psi_m), "end_point": end, "hit_range_m": hit}
print(f"psi_m = {math.degrees(psi_m):.1f} deg, end point {end.round(2)}, range returned: {hit}")

# %% [markdown]
# The beam points down and to the right, away from both walls and the circle, so within its
# 50 m it meets nothing: the simulator reports *no return* (an infinite range, never a wall).
#
# ## A full scan (Fig 3.3)
#
# A whole revolution of the LD-OEM from the same pose, with 2 cm Gaussian noise. As in the
# thesis's figure, the beams every 5° are drawn in red ({numref}`fig-01-scan`): only
# {glue:text}`ch01_valid_beams` of the {glue:text}`ch01_beams` beams return, the others leave
# the two-walled room.

# %% mystnb={"figure": {"caption": "Thesis Fig 3.3: a full simulated scan from (10, 10) with 2 cm noise; the beams every 5° in red.", "name": "fig-01-scan"}}
scan_fig33 = simulate_scan(room, ld_oem, (10.0, 10.0, psi_v), noise_sigma=0.02, rng=rng)
ch.plot_full_scan(room, scan_fig33, (10.0, 10.0, psi_v), ld_oem)
plt.show()

# %% tags=["remove-input"]
results["fig3_3"] = {"valid_beams": scan_fig33.n_valid, "beams": len(scan_fig33)}
glue("ch01_valid_beams", int(scan_fig33.n_valid), display=False)
glue("ch01_beams", len(scan_fig33), display=False)

# %% [markdown]
# ## The ANT-Center-like layout (Fig 3.4)
#
# The thesis's test room is a horseshoe: a temporary office of portable walls stands in the
# middle of it, and long hallways run outside its entrance, modelled as extending 100 m both
# ways ({numref}`fig-01-ant`). The thesis gives no dimensions; ours, in whole metres as the
# thesis's map, are in the table after the figure.

# %% mystnb={"figure": {"caption": "Thesis Fig 3.4: our ANT-Center-like layout, the horseshoe room around the office (left) and the whole layout with its 200 m hallway (right).", "name": "fig-01-ant"}}
ant = builtin_scene("ant")
ch.plot_ant_layout(ant)
plt.show()

# %%
ch.wall_table(ant)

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
# resolution applied after the noise ({numref}`fig-01-simulated-spread`), and compute the spread
# both ways: as the sample standard deviation (dividing by $n - 1$) and as the population one
# (dividing by $n$).

# %%
n_stationary = 25 if QUICK else STATIONARY_SCANS
pose_still = (3.5, 6.0, math.radians(30.0))
stationary = ch.stationary_scans(ant, ld_oem, pose_still, n_stationary, noise_sigma=0.038, rng=rng)
sim_stats = beam_statistics(stationary, ddof=1)
sim_stats_pop = beam_statistics(stationary, ddof=0)
print(
    f"average per-beam sigma over {n_stationary} scans: {100 * sim_stats.mean_sigma:.3f} cm "
    f"(sample), {100 * sim_stats_pop.mean_sigma:.3f} cm (population); thesis 3.77 cm"
)

# %% mystnb={"figure": {"caption": "Thesis Fig 3.5(b): per-beam mean range ± σ of the simulated stationary scans at σ = 38 mm (100 scans; 25 in quick mode).", "name": "fig-01-simulated-spread"}}
ch.plot_simulated_spread(sim_stats)
plt.show()

# %% tags=["remove-input"]
results["fig3_5_simulated"] = {
    "scans": n_stationary,
    "noise_sigma_m": 0.038,
    "mean_sigma_cm": 100 * sim_stats.mean_sigma,
    "mean_sigma_cm_population": 100 * sim_stats_pop.mean_sigma,
    "thesis_mean_sigma_cm": 3.77,
}
glue("ch01_scans", n_stationary, display=False)
glue("ch01_sample_cm", float(100 * sim_stats.mean_sigma), display=False)
glue("ch01_population_cm", float(100 * sim_stats_pop.mean_sigma), display=False)

# %% [markdown]
# Over our {glue:text}`ch01_scans` scans the average per-beam spread is
# {glue:text}`ch01_sample_cm:.2f` cm as a sample standard deviation and
# {glue:text}`ch01_population_cm:.2f` cm as a population one. What to expect: rounding to
# 3.9 mm adds a variance of $0.39^2/12$ cm², so a beam's spread is
# $\sqrt{3.8^2 + 0.0127} = 3.802$ cm; the sample standard deviation of $n$ draws averages
# $\approx 3.802\,(1 - 1/4n)$ = 3.79 cm for $n = 100$, and the population form (dividing by $n$)
# $\approx 3.79\sqrt{(n-1)/n}$ = 3.77 cm — the thesis's value. The thesis evidently computed the
# population form. (With quick mode's 25 scans both are a little lower, by the same formulas.)
#
# ## The real scanner's spread: stationary stretches of public logs
#
# The thesis measured 0.91 cm on its own LD-OEM, far better than the 3.8 cm it had assumed. We
# have no LD-OEM; what we have are two public logs of SICK LMS scanners. A robot standing still
# shows as consecutive scans with *identical* wheel-odometry poses; the longest such stretch of each
# log gives up to 100 stationary scans ({numref}`fig-01-real-spread`).

# %%
logs = {"intel": "radish/intel.clf.bz2", "aces": "radish/aces.clf.bz2"}
spreads = [ch.stationary_spread(name, log, STATIONARY_SCANS) for name, log in logs.items()]
real = {spread.name: spread.record for spread in spreads}
results["fig3_5_real"] = real

# %% mystnb={"figure": {"caption": "Stand-in for thesis Fig 3.5(a): per-beam mean range ± σ over the first stationary stretch of the Intel and ACES logs (SICK LMS scanners, not the thesis's LD-OEM).", "name": "fig-01-real-spread"}}
ch.plot_real_spreads(spreads)
plt.show()

# %%
ch.spread_table(real)

# %% tags=["remove-input"]
for name, record in real.items():
    glue(f"ch01_{name}_median_cm", float(record["median_sigma_cm"]), display=False)
    glue(f"ch01_{name}_mean_cm", float(record["mean_sigma_cm"]), display=False)
    glue(
        f"ch01_{name}_grid_share",
        float(record["share_of_readings_ending_in_1_or_6_cm"]),
        display=False,
    )

# %% [markdown]
# Two things shape these numbers. People walk through the Intel lab while the robot stands: a few
# beams see them and spread by tens of centimetres to metres, which pulls the *mean* (here
# {glue:text}`ch01_intel_mean_cm:.1f` cm) far above the typical beam, so the *median* over beams,
# {glue:text}`ch01_intel_median_cm:.2f` cm, is the fair comparison there. And both logs store
# quantized ranges: whole centimetres in Intel, and in ACES a coarser grid — a share of
# {glue:text}`ch01_aces_grid_share:.2f` of its readings end in 1 or 6 cm (the last column of the
# table; a uniform centimetre would give 0.2, Intel gives {glue:text}`ch01_intel_grid_share:.2f`),
# close to 5 cm steps — which puts a floor of about step/√12 (1.4 cm for 5 cm steps) under a
# beam's spread, above the thesis's 0.91 cm however good the scanner. The ACES median,
# {glue:text}`ch01_aces_median_cm:.2f` cm, sits on that floor.
#
# ## Thesis vs ours

# %%
ch.comparison_table(results, ld_oem)

# %% tags=["remove-cell"]
results["reproduction"] = ch.reproduction_rows(results, room, ant)
_ = write_results(RESULTS_DIR, "01_scanner_simulation", results)

# %% [markdown]
# ## Recap
#
# * The simulator casts every beam of a scan at once against all walls and circles and keeps the
#   nearest hit; beams that meet nothing report *no return*.
# * Noise is added to the true range and then rounded to the sensor's resolution, as the real
#   LD-OEM's 3.9 mm steps show in Fig 3.5(a).
# * Simulated stationary scans at σ = 38 mm reproduce the thesis's 3.77 cm when the spread is
#   computed the way the thesis evidently did (population standard deviation,
#   {glue:text}`ch01_population_cm:.2f` cm here); the sample standard deviation gives
#   {glue:text}`ch01_sample_cm:.2f` cm.
# * Real scanners can be much better than their data sheet: the typical beam of the public logs
#   spreads by {glue:text}`ch01_intel_median_cm:.2f` cm (Intel) and
#   {glue:text}`ch01_aces_median_cm:.2f` cm (ACES), of the order of the thesis's 0.91 cm, once
#   moving people and the logs' range quantization are accounted for.
