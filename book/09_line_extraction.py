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
# # Line extraction
#
# Thesis section 3.4 describes a second way of reading a scan: find its straight lines. It used
# the line extractor of the CAS Robot Navigation Toolbox for MATLAB, which moves a window over the
# range readings, fits a line by least squares in each window, keeps the windows whose *model
# fidelity* holds as segments, and fuses collinear segments into lines at a significance level
# α; each line is written in the Hough normal form of eq 3.8,
#
# $$x \cos\theta + y \sin\theta = \rho ,$$
#
# the distance ρ of the line from the scanner and the direction θ of its normal (Fig 3.14).
# Section 4.2.3 ran it on two consecutive scans of the ANT Center (Fig 4.15), found that
# "corresponding lines in these scans were fit within an angle, α, of 0.2 degrees and distance,
# r, of less than 1 cm", proposed extracting the motion from the paired lines, and dropped the
# method because it needed "over a half second processing on each scan".
#
# This chapter runs the package's line extractor (`ladar_core.prep.lines.extract_lines`: the same
# steps, vectorized, with the covariance of every (ρ, θ) propagated from the range noise), draws
# the Hough space and the lines of a simulated scan (Fig 3.14–3.15) and of two consecutive real
# scans (Fig 4.15), measures how well corresponding lines of consecutive real scans agree, times
# the extractor against the thesis's half second, and puts the line-based matcher
# (`ladar_core.matchers.LineMatcher`, the thesis's proposal carried out) beside the histogram
# matchers and ICP.
#
# What stands in for what:
#
# * **The LD-OEM scan of the ANT Center (Fig 3.15)** is a simulated LD-OEM 1000 scan (720 beams,
#   2 cm noise) in the ANT-Center-like layout `ant` of chapter 1.
# * **The two consecutive ANT Center scans (Fig 4.15)** are two consecutive scans of the Intel
#   Research Lab log (SICK LMS, 180° at 1°, ranges in 1 cm steps); no LD-OEM scans of the ANT
#   Center are public.
# * **The CAS toolbox** is `extract_lines` with its defaults (`LineConfig`): a window of 7
#   points, a chi-square fidelity test at 99 % with 2 cm range noise assumed, fusion at α = 0.01.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
PAIRS = 200
COVERAGE_DRAWS = 200
INTEL_PAIRS = 400
RESULTS_DIR = "../build/full/results"

# %%
import math
import os
import time
import timeit

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.frames import compose, relative, wrap_angle
from ladar_core.io import datasets, read_carmen
from ladar_core.matchers import make_matcher
from ladar_core.plotting import use_book_style
from ladar_core.prep.hough import hough_votes
from ladar_core.prep.lines import extract_lines, window_fidelity
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

use_book_style()
results = {"seed": SEED, "quick": QUICK}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")
NOISE = 0.02
n_pairs = 30 if QUICK else PAIRS
n_draws = 40 if QUICK else COVERAGE_DRAWS
n_intel = 60 if QUICK else INTEL_PAIRS


def section_rng(section: int) -> np.random.Generator:
    """An independent seeded stream per section, so QUICK in one section changes no other."""
    return np.random.default_rng([SEED, section])


def wall_lines(scene, pose) -> pd.DataFrame:
    """(rho, theta) of every wall's infinite line in the sensor frame of a scan taken at
    ``pose``."""
    a, b = scene.segments[:, 0], scene.segments[:, 1]
    d = b - a
    normal = np.column_stack([-d[:, 1], d[:, 0]]) / np.hypot(d[:, 0], d[:, 1])[:, None]
    rho = np.einsum("ij,ij->i", normal, a - pose[:2])
    normal[rho < 0] *= -1
    theta = wrap_angle(np.arctan2(normal[:, 1], normal[:, 0]) - pose[2])
    return pd.DataFrame({"rho": np.abs(rho), "theta": theta}, index=list(scene.segment_names))


def nearest(lines, rho, theta):
    """Index into (rho, theta) nearest each extracted line, and the errors (rho m, theta rad)."""
    d_theta = wrap_angle(lines.theta[:, None] - np.asarray(theta)[None, :])
    d_rho = lines.rho[:, None] - np.asarray(rho)[None, :]
    j = np.argmin(np.abs(d_rho) + np.abs(d_theta), axis=1)
    k = np.arange(len(lines))
    return j, d_rho[k, j], d_theta[k, j]


def plot_lines(lines, ax, *, title="", numbers=True):
    """Scan points (grey dots), segments (solid, x at their ends) and the lines they were fused
    into (dashed, numbered), in the sensor frame: the style of the thesis's Fig 4.15."""
    ax.plot(*lines.points.T, ".", color="0.6", markersize=2.5, label="scan points")
    colours = plt.cm.tab10(np.arange(max(len(lines), 1)) % 10)
    for s in range(len(lines.segment_line)):
        k = lines.segment_line[s]
        if k < 0:
            continue
        ends = np.array([lines.segment_start[s], lines.segment_end[s]])
        ax.plot(*ends.T, "-", color=colours[k], linewidth=2.2)
        ax.plot(*ends.T, "x", color="k", markersize=6, markeredgewidth=1.2)
    for k in range(len(lines)):
        ends = np.array([lines.start[k], lines.end[k]])
        ax.plot(*ends.T, "--", color=colours[k], linewidth=1.0)
        if numbers:
            middle = ends.mean(axis=0)
            ax.annotate(
                str(k + 1),
                middle,
                xytext=(4, 4),
                textcoords="offset points",
                fontsize=9,
                color=colours[k],
                fontweight="bold",
            )
    ax.plot(0, 0, "k^", markersize=8, label="scanner")
    ax.set_aspect("equal")
    ax.set_xlabel("x of the sensor frame (m)")
    ax.set_ylabel("y of the sensor frame (m)")
    ax.set_title(title)
    return ax


# %% [markdown]
# ## Lines in Hough space (Fig 3.14)
#
# Every point of a scan lies on infinitely many lines, one for each direction θ of the normal:
# the point (x, y) "votes", at each θ, for the ρ of eq 3.8. Points on one wall vote for the same
# (ρ, θ), so a wall shows as a bright spot where the curves of its points cross. The scan below
# is taken in the north-west arm of the `ant` room, the vehicle turned 17° from the walls; the
# circles are the lines the extractor found in the same scan.

# %%
rng = section_rng(1)
pose_sim = np.array([3.5, 11.0, 0.3])
scan_sim = simulate_scan(ant, ld_oem, pose_sim, noise_sigma=NOISE, rng=rng)
lines_sim = extract_lines(scan_sim)
votes, theta_edges, rho_edges = hough_votes(
    scan_sim.points(), theta_bins=720, rho_bin=0.05, max_rho=22.0
)
fig, ax = plt.subplots(figsize=(9, 4.8))
mesh = ax.pcolormesh(
    np.degrees(theta_edges), rho_edges, votes.T, cmap="magma", norm="log", shading="flat"
)
fig.colorbar(mesh, ax=ax, label="points voting for the (ρ, θ) cell")
ax.plot(
    np.degrees(lines_sim.theta),
    lines_sim.rho,
    "o",
    markersize=11,
    markerfacecolor="none",
    markeredgecolor="tab:cyan",
    markeredgewidth=1.6,
    label="extracted lines",
)
for k in range(len(lines_sim)):
    ax.annotate(
        str(k + 1),
        (math.degrees(lines_sim.theta[k]), lines_sim.rho[k]),
        xytext=(7, 5),
        textcoords="offset points",
        color="tab:cyan",
        fontsize=9,
    )
ax.set_xlabel("θ, direction of the line's normal (deg)")
ax.set_ylabel("ρ, distance of the line from the scanner (m)")
ax.set_title("Fig 3.14 — Hough space of one simulated scan (720 points, 2 cm noise)")
ax.legend(loc="upper right")
plt.show()
theta_centres = 0.5 * (theta_edges[:-1] + theta_edges[1:])
rho_centres = 0.5 * (rho_edges[:-1] + rho_edges[1:])
share = []
for k in range(len(lines_sim)):
    i = int(np.argmin(np.abs(wrap_angle(theta_centres - lines_sim.theta[k]))))
    j = int(np.argmin(np.abs(rho_centres - lines_sim.rho[k])))
    rows = np.arange(i - 1, i + 2) % votes.shape[0]
    share.append(votes[rows][:, max(j - 1, 0) : j + 2].max() / lines_sim.n_points[k])
results["hough"] = {
    "points": scan_sim.n_valid,
    "theta_bin_deg": 0.5,
    "rho_bin_m": 0.05,
    "lines": len(lines_sim),
    "peak_share_of_line_points": share,
}
print(
    f"{scan_sim.n_valid} points; the brightest cell next to each extracted line holds "
    f"{min(share):.0%}–{max(share):.0%} as many votes as the line has points"
)

# %% [markdown]
# Look at the bright spots: each sits under a circle, at the (ρ, θ) of a wall. The four walls around
# the vehicle are near (2–4 m) and bright; the far east walls of the room and the hallway (17.5 m
# and 20.5 m) are faint, because at that range the 0.5° beams land 15 cm apart and few points fall
# on them. Walls parallel to each other share θ or differ by 180° (the room's north wall and the
# office's north wall, lines 1 and 5). A Hough transform finds lines by looking for such maxima; the
# CAS method, and ours, instead fits lines to runs of consecutive points, and the Hough form is only
# how the result is written.
#
# ## The steps on one scan
#
# The extractor (`extract_lines`) follows the thesis's list:
#
# 1. cut the scan where consecutive points jump apart (an occlusion, a doorway, a grazing wall);
# 2. fit a total-least-squares line in every window of 7 consecutive points (all at once, from
#    cumulative sums of the points' moments);
# 3. **model fidelity**: a window lies on a line when the sum of its squared residuals, over the
#    variance the range noise gives them (2 cm along the beam, projected on the line's normal),
#    is below the 99 % quantile of chi-square with 5 degrees of freedom;
# 4. runs of such windows are segments; a segment is tested as a whole (its chi-square, and its
#    worst point against a Bonferroni bound) and split at its point farthest from its chord until
#    it passes; boundaries between neighbouring segments are moved to where the two fits explain
#    the points best, and end points that do not fit the rest are cut off;
# 5. **fuse collinear segments** when their (ρ, θ) differ by less than the 1 − α quantile of
#    chi-square with two degrees of freedom (α = 0.01), or when the points of the shorter fit
#    the longer one's line at the same level; the fused points are fitted again as one line.
#
# The covariance of each (ρ, θ) follows from the same noise model: a point's error across the
# line moves the fitted line in a known way (a shift of the centroid and a turn about it), and
# the errors of the points add up. The figure shows the fidelity of every window along the scan.

# %%
fidelity, middle, threshold = window_fidelity(scan_sim)
beam = scan_sim.angles[scan_sim.valid][middle]
fig, ax = plt.subplots(figsize=(10, 3.6))
ax.semilogy(np.degrees(beam), fidelity, color="0.3", linewidth=0.8, label="window fidelity")
ax.axhline(threshold, color="tab:red", linestyle="--", label="99 % quantile of χ²(5)")
on_line = lines_sim.point_line[middle]
for k in range(len(lines_sim)):
    mark = on_line == k
    ax.plot(np.degrees(beam[mark]), np.full(mark.sum(), 3e-3), "|", markersize=8)
ax.set_xlabel("beam angle of the window's middle point (deg)")
ax.set_ylabel("χ² of the window's fit")
ax.set_ylim(1e-3, 1e4)
ax.set_title("Model fidelity of every 7-point window; ticks below: the points of each line")
ax.legend(loc="upper right", ncols=2)
plt.show()
results["windows"] = {
    "windows": int(fidelity.size),
    "share_passing": float(np.mean(fidelity <= threshold)),
    "threshold": threshold,
}
print(
    f"{np.mean(fidelity <= threshold):.0%} of {fidelity.size} windows pass; "
    f"{len(lines_sim.segment_line)} segments fused into {len(lines_sim)} lines"
)

# %% [markdown]
# On a wall the fidelity scatters about its expected value of 5 (the degrees of freedom); it
# rises by orders of magnitude where a window spans a corner or a jump between walls, and those
# windows break the scan into segments. The ticks show which points ended up on which line:
# walls interrupted by the seam of the scan (0° and 360°) or hidden in part behind a corner of
# the office come out as one line each.
#
# ## The lines of a simulated scan (Fig 3.15)
#
# Segments are drawn solid with an x at their ends, the lines they were fused into dashed and
# numbered, the scan's points as grey dots, all in the sensor frame (x forward).

# %%
walls = wall_lines(ant, pose_sim)
j, e_rho, e_theta = nearest(lines_sim, walls["rho"], walls["theta"])
fig, ax = plt.subplots(figsize=(9, 7))
plot_lines(lines_sim, ax, title="Fig 3.15 — lines of a simulated LD-OEM scan of the ant room")
ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
plt.show()
table_315 = pd.DataFrame(
    {
        "wall": walls.index[j],
        "points": lines_sim.n_points,
        "segments": np.bincount(
            lines_sim.segment_line[lines_sim.segment_line >= 0], minlength=len(lines_sim)
        ),
        "length (m)": lines_sim.length,
        "ρ (m)": lines_sim.rho,
        "σ_ρ (mm)": 1e3 * lines_sim.sigma_rho,
        "ρ error (mm)": 1e3 * e_rho,
        "θ (deg)": np.degrees(lines_sim.theta),
        "σ_θ (deg)": np.degrees(lines_sim.sigma_theta),
        "θ error (deg)": np.degrees(e_theta),
    },
    index=pd.RangeIndex(1, len(lines_sim) + 1, name="line"),
)
results["fig3_15"] = {
    "lines": len(lines_sim),
    "segments": len(lines_sim.segment_line),
    "walls": list(walls.index[j]),
    "abs_error_over_sigma_rho": np.abs(e_rho) / lines_sim.sigma_rho,
    "abs_error_over_sigma_theta": np.abs(e_theta) / lines_sim.sigma_theta,
    "max_rho_error_mm": 1e3 * float(np.abs(e_rho).max()),
    "max_theta_error_deg": float(np.degrees(np.abs(e_theta)).max()),
}
table_315.round(3)

# %% [markdown]
# Every line lies on a wall of the room (the table names it), one line per wall, with errors of
# the size of the σ beside them. The long walls near the scanner are known to a millimetre and
# 0.01°; the far walls, with few points at 15 cm spacing, to a centimetre or two and up to a
# degree. Segments of one wall interrupted by an occlusion, a
# door or the seam of the scan are fused into one line (the "segments" column), as the thesis's
# "top wall [...] fits a single line to 3 line segments".
#
# ## Exact without noise, honest with it
#
# Without noise (and without the 3.9 mm range resolution, which would be a systematic error) the
# extracted lines must be the walls themselves. With noise, the errors must match the stated
# covariance: about 95 % of them within 2σ. Both are checked on fresh scans from the same pose.

# %%
rng = section_rng(2)
exact_sensor = ld_oem.replace(range_resolution=0.0)
worst = []
for pose in ([3.5, 11.0, 0.3], [17.0, 4.0, -2.0], [10.0, 12.0, 1.0], [19.5, 13.0, 2.6]):
    pose = np.array(pose)
    lines = extract_lines(simulate_scan(ant, exact_sensor, pose, noise_sigma=0.0))
    truth = wall_lines(ant, pose)
    _, er, et = nearest(lines, truth["rho"], truth["theta"])
    worst.append((np.abs(er).max(), np.abs(et).max()))
worst = np.max(worst, axis=0)
z = []
for _ in range(n_draws):
    lines = extract_lines(simulate_scan(ant, exact_sensor, pose_sim, noise_sigma=NOISE, rng=rng))
    _, er, et = nearest(lines, walls["rho"], walls["theta"])
    z.append(np.column_stack([er / lines.sigma_rho, et / lines.sigma_theta]))
z = np.vstack(z)
within = np.mean(np.abs(z) <= 2.0, axis=0)
results["calibration"] = {
    "noise_free_max_rho_error_m": float(worst[0]),
    "noise_free_max_theta_error_rad": float(worst[1]),
    "draws": n_draws,
    "lines": len(z),
    "within_2_sigma_rho": float(within[0]),
    "within_2_sigma_theta": float(within[1]),
    "z_std": z.std(axis=0),
}
pd.DataFrame(
    {
        "noise-free: largest error": [f"{worst[0]:.1e} m", f"{worst[1]:.1e} rad"],
        "2 cm noise: share within 2σ": [f"{within[0]:.1%}", f"{within[1]:.1%}"],
        "error / σ: standard deviation": [f"{z[:, 0].std():.2f}", f"{z[:, 1].std():.2f}"],
        "expected": ["95.4 %, 1.00", "95.4 %, 1.00"],
    },
    index=["ρ", "θ"],
)

# %% [markdown]
# Without noise the lines are exact to rounding (four poses, every wall in view). With 2 cm of
# noise the share of errors within 2σ and the spread of the error over σ are close to those of a
# normal distribution, over all lines of all draws: the stated uncertainty can be used as a
# weight, which the line matcher does. (The test suite checks the same in a box room, and the
# noise-free case in random L-shaped rooms.)
#
# ## Two consecutive real scans (Fig 4.15)
#
# The Intel lab log is cluttered: desks, chairs and people break its walls into short pieces,
# and its SICK LMS sees only the half plane ahead at 1°. To draw a pair like the thesis's, of a
# room with walls, we look at every 20th scan of the log (every 100th in quick mode) with the
# scan after it, and take the pair, among those where the robot moved at least 5 cm, with the
# most corresponding lines at least a metre long (a fixed, reproducible choice; the agreement
# over the whole log follows in the next section).
# Corresponding lines are found after moving the second scan's lines by the motion between the
# scans, as the improved histogram matcher estimates it from the scans' points, and pairing
# lines of the two scans that are each other's nearest in (ρ, θ), within 3° and 10 cm.

# %%
log = read_carmen(datasets.fetch("radish/intel.clf.bz2"))
scans = log.scans
histogram = make_matcher("histogram")


def corresponding(lines_1, lines_2, motion, *, max_theta_deg=3.0, max_rho=0.1):
    """Pairs of lines of two scans after moving the second scan's lines by ``motion`` (its pose
    in the first scan's frame): lines that are each other's nearest in (rho, theta), within the
    gates. Returns indices and |d theta| (deg), |d rho| (cm)."""
    theta = lines_2.theta + motion[2]
    rho = lines_2.rho + motion[0] * np.cos(theta) + motion[1] * np.sin(theta)
    j, d_rho, d_theta = nearest(lines_1, rho, theta)
    cost = np.abs(lines_1.rho[:, None] - rho[None, :]) + np.abs(
        wrap_angle(lines_1.theta[:, None] - theta[None, :])
    )
    mutual = np.argmin(cost, axis=0)[j] == np.arange(len(lines_1))
    ok = mutual & (np.abs(d_theta) <= math.radians(max_theta_deg)) & (np.abs(d_rho) <= max_rho)
    i = np.flatnonzero(ok)
    return i, j[ok], np.degrees(np.abs(d_theta[ok])), 100 * np.abs(d_rho[ok])


def wall_pairs(k):
    """Corresponding lines of at least 1 m in scans k and k + 1 (0 when the match fails or the
    robot moved less than 5 cm)."""
    la, lb = extract_lines(scans[k]), extract_lines(scans[k + 1])
    step = histogram.match(scans[k], scans[k + 1])
    if not step.usable or len(la) == 0 or len(lb) == 0 or math.hypot(*step.pose[:2]) < 0.05:
        return 0
    i, jj, _, _ = corresponding(la, lb, step.pose)
    return int(np.count_nonzero((la.length[i] >= 1.0) & (lb.length[jj] >= 1.0)))


candidates = np.arange(0, len(scans) - 1, 100 if QUICK else 20)
pick = int(candidates[np.argmax([wall_pairs(k) for k in candidates])])
lines_a, lines_b = extract_lines(scans[pick]), extract_lines(scans[pick + 1])
step = histogram.match(scans[pick], scans[pick + 1])
i, jj, dth, drh = corresponding(lines_a, lines_b, step.pose)
fig, axes = plt.subplots(1, 2, figsize=(13, 6), sharex=True, sharey=True)
plot_lines(lines_a, axes[0], title=f"(a) scan 1 (Intel log, scan {pick})")
plot_lines(lines_b, axes[1], title=f"(b) scan 2 (scan {pick + 1})")
axes[1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
ends = np.vstack([lines_a.start, lines_a.end, lines_b.start, lines_b.end, [[0.0, 0.0]]])
axes[0].set_xlim(ends[:, 0].min() - 1.0, ends[:, 0].max() + 1.0)
axes[0].set_ylim(ends[:, 1].min() - 1.0, ends[:, 1].max() + 1.0)
fig.suptitle("Fig 4.15 — two consecutive real scans with their extracted lines")
plt.show()
print(
    f"scans {pick} and {pick + 1}, {scans[pick + 1].time - scans[pick].time:.2f} s apart; motion "
    f"between them (histogram matcher): {100 * step.pose[0]:.1f} cm, {100 * step.pose[1]:.1f} cm, "
    f"{math.degrees(step.pose[2]):.2f}°"
)
results["fig4_15"] = {
    "scans": [pick, pick + 1],
    "lines": [len(lines_a), len(lines_b)],
    "corresponding": int(i.size),
    "d_theta_deg": dth,
    "d_rho_cm": drh,
    "motion_between_scans": step.pose,
}
pd.DataFrame(
    {
        "line in scan 1": i + 1,
        "line in scan 2": jj + 1,
        "length (m)": lines_a.length[i],
        "points": lines_a.n_points[i],
        "|Δθ| (deg)": dth,
        "|Δρ| (cm)": drh,
    }
).round(3)

# %% [markdown]
# Look at the walls that both scans see: the same lines, numbered alike or nearly, with their
# segments broken where furniture stands in front of them. The table lists the corresponding
# lines: long walls agree to hundredths of a degree and millimetres, short pieces of furniture
# less well.
#
# ## How well corresponding lines of consecutive real scans agree
#
# The thesis's "within 0.2° and 1 cm" is one pair of scans in a quiet lab. Here the same
# comparison runs over many consecutive pairs spread over the whole Intel log. What the number
# measures matters: two scans of a moving robot differ by its motion, so uncompensated the
# differences of (ρ, θ) contain the motion between the scans. We take the motion out with the
# improved histogram matcher's estimate (independent of the lines: it correlates the points'
# directions and refines point to line), so what remains is the noise of both scans' lines plus
# the matcher's error (millimetres and about 0.01° on the simulated pairs below). The
# uncompensated numbers are shown for comparison; the thesis does not say which it reported.

# %%
starts = np.linspace(0, len(scans) - 2, n_intel).astype(int)
rows = []
for k in starts:
    la, lb = extract_lines(scans[k]), extract_lines(scans[k + 1])
    motion = histogram.match(scans[k], scans[k + 1])
    if not motion.usable or len(la) == 0 or len(lb) == 0:
        continue
    for label, m in (("compensated", motion.pose), ("uncompensated", np.zeros(3))):
        i, jj, dth, drh = corresponding(la, lb, m)
        long = (la.length[i] >= 1.0) & (lb.length[jj] >= 1.0)
        rows += [
            {"pair": k, "kind": label, "d_theta_deg": t, "d_rho_cm": r, "long": g}
            for t, r, g in zip(dth, drh, long, strict=True)
        ]
agreement = pd.DataFrame(rows)


def summary(frame):
    both = (frame["d_theta_deg"] <= 0.2) & (frame["d_rho_cm"] <= 1.0)
    return {
        "line_pairs": len(frame),
        "median_dtheta_deg": frame["d_theta_deg"].median(),
        "p90_dtheta_deg": frame["d_theta_deg"].quantile(0.9),
        "median_drho_cm": frame["d_rho_cm"].median(),
        "p90_drho_cm": frame["d_rho_cm"].quantile(0.9),
        "within_thesis": both.mean(),
    }


compensated = agreement[agreement.kind == "compensated"]
results["agreement"] = {
    "scan_pairs": int(agreement["pair"].nunique()),
    "compensated_all": summary(compensated),
    "compensated_long": summary(compensated[compensated.long]),
    "uncompensated_all": summary(agreement[agreement.kind == "uncompensated"]),
}
table_agree = pd.DataFrame(
    {
        label: results["agreement"][key]
        for key, label in (
            ("compensated_all", "compensated, all lines"),
            ("compensated_long", "compensated, lines ≥ 1 m"),
            ("uncompensated_all", "uncompensated, all lines"),
        )
    }
).T.rename(
    columns={
        "line_pairs": "line pairs",
        "median_dtheta_deg": "median |Δθ| (deg)",
        "p90_dtheta_deg": "90th pct |Δθ| (deg)",
        "median_drho_cm": "median |Δρ| (cm)",
        "p90_drho_cm": "90th pct |Δρ| (cm)",
        "within_thesis": "within 0.2° and 1 cm",
    }
)
print(f"{agreement['pair'].nunique()} consecutive scan pairs spread over the Intel log")
table_agree.round(3)

# %% [markdown]
# Compensated, the median line of a consecutive pair agrees to about a tenth of a degree and a
# few millimetres — inside the thesis's 0.2° and 1 cm — and lines at least a metre long agree
# better still; the 90th percentiles are set by short pieces of furniture, whose directions are
# known to a degree or worse. Without the compensation the robot's own motion (up to tens of
# centimetres between scans of this log) dominates.
#
# ## Speed
#
# The thesis's MATLAB extractor took "over a half second" per scan; the cost, it says, lay in
# fitting a line in every window. Here every window, segment and line fit comes from one
# cumulative sum of the points' moments. We time extraction on the 720-point simulated scans of
# the pairs below and on 180-point Intel scans, and the line matcher per pair of scans from
# scratch (both scans' lines extracted): the median over repeats of the CPU time this process
# spends, so that other work on a shared machine does not count.

# %%
rng = section_rng(3)


def free_poses(count, rng, margin=0.6):
    """Random poses on the ant room's free floor: inside the 21 m x 15 m room, out of the office
    (7-14 m x 0-8 m), at least ``margin`` from every wall."""
    out = np.empty((0, 3))
    while len(out) < count:
        xy = rng.uniform([0.0, 0.0], [21.0, 15.0], size=(4 * count, 2))
        office = (xy[:, 0] > 7.0) & (xy[:, 0] < 14.0) & (xy[:, 1] < 8.0)
        free = ~office & (ant.distance_to_walls(xy) >= margin)
        heading = rng.uniform(-math.pi, math.pi, size=free.sum())
        out = np.vstack([out, np.column_stack([xy[free], heading])])
    return out[:count]


# Motions of up to 20 cm in any direction (uniform over the disc) and up to 5 degrees of turn.
starts_xy = free_poses(n_pairs, rng)
radius = 0.2 * np.sqrt(rng.uniform(size=n_pairs))
direction = rng.uniform(-math.pi, math.pi, size=n_pairs)
moves = np.column_stack(
    [
        radius * np.cos(direction),
        radius * np.sin(direction),
        np.radians(rng.uniform(-5, 5, n_pairs)),
    ]
)
random_pairs = [
    (
        simulate_scan(ant, ld_oem, start, noise_sigma=NOISE, rng=rng),
        simulate_scan(ant, ld_oem, compose(start, move), noise_sigma=NOISE, rng=rng),
        relative(start, compose(start, move)),
    )
    for start, move in zip(starts_xy, moves, strict=True)
]
repeats = 5 if QUICK else 15
sim_scans = [a for a, _, _ in random_pairs[:20]]
intel_scans = [scans[k] for k in starts[:20]]


def per_call_ms(fn, items):
    """Median over repeats of the CPU time per call, milliseconds."""
    fn(items[0])  # warm up
    runs = timeit.repeat(
        lambda: [fn(item) for item in items], number=1, repeat=repeats, timer=time.process_time
    )
    return 1e3 * float(np.median(runs)) / len(items)


lines_matcher = make_matcher("lines")


def match_from_scratch(pair):
    lines_matcher.clear_cache()
    return lines_matcher.match(pair[0], pair[1])


timing = {
    "extract_sim_ms": per_call_ms(extract_lines, sim_scans),
    "extract_intel_ms": per_call_ms(extract_lines, intel_scans),
    "match_sim_ms": per_call_ms(match_from_scratch, [p[:2] for p in random_pairs[:10]]),
    "match_intel_ms": per_call_ms(
        match_from_scratch, [(scans[k], scans[k + 1]) for k in starts[:10]]
    ),
}
results["timing_ms"] = timing
print(
    f"median of {repeats} repeats, {os.cpu_count()} CPU cores; median lines per scan: "
    f"{np.median([len(extract_lines(s)) for s in sim_scans]):.0f} simulated, "
    f"{np.median([len(extract_lines(s)) for s in intel_scans]):.0f} Intel"
)
pd.DataFrame(
    {
        "thesis (MATLAB, LD-OEM scans)": ["over 500 ms", "—", "—", "—"],
        "ours (ms)": [
            timing["extract_sim_ms"],
            timing["extract_intel_ms"],
            timing["match_sim_ms"],
            timing["match_intel_ms"],
        ],
        "ours: times faster than 500 ms": [
            500 / timing["extract_sim_ms"],
            500 / timing["extract_intel_ms"],
            500 / timing["match_sim_ms"],
            500 / timing["match_intel_ms"],
        ],
    },
    index=[
        "extract the lines of a 720-point scan (simulated)",
        "extract the lines of a 180-point scan (Intel)",
        "line matcher, one pair from scratch (simulated)",
        "line matcher, one pair from scratch (Intel)",
    ],
).round(3)

# %% [markdown]
# A millisecond or so per scan: hundreds of times faster than the thesis's half second, and
# well inside a 10 Hz update (100 ms) — even matching a pair from scratch. The time hardly
# depends on the number of points: it is mostly the fixed cost of the few dozen array operations
# per step, which is why a 180-point scan costs nearly as much as a 720-point one. The thesis's
# own remedy, fewer points, would not have been needed. (Timings vary by a factor of about two
# with the machine and its load.)
#
# ## The line matcher beside the histogram matchers
#
# `LineMatcher` does what section 4.2.3 proposes: the lines of the two scans are paired within a
# search window in (ρ, θ) (±30° and ±1 m about the prior, zero motion here), the rotation is the
# weighted mean of the paired θ differences, and the translation follows from the paired ρ by
# weighted least squares (each pair says n · t = Δρ), refined together with the rotation on the
# lines' covariances. The same random pairs as above — random poses in the `ant` room, a random
# motion of up to 20 cm and 5°, 2 cm noise — go to the thesis-exact matcher (filter 15), the
# improved histogram matcher and Open3D's point-to-plane ICP, each pair timed from scratch (CPU
# time, the median over the pairs).

# %%
LABELS = {
    "thesis_f15": ("thesis-exact, filter 15", make_matcher("thesis", filter_setting=15)),
    "histogram": ("improved histogram", make_matcher("histogram")),
    "icp": ("ICP point-to-plane", make_matcher("icp")),
    "lines": ("line matcher", make_matcher("lines")),
}
results["accuracy"] = {"pairs": n_pairs}
for key, (_, matcher) in LABELS.items():
    seconds, errs, unusable = [], [], 0
    matcher.match(*random_pairs[-1][:2])  # warm up
    for a, b, truth in random_pairs:
        matcher.clear_cache()
        started = time.process_time()
        r = matcher.match(a, b)
        seconds.append(time.process_time() - started)
        if not r.usable:
            unusable += 1
            continue
        e = r.pose - truth
        errs.append((100 * math.hypot(e[0], e[1]), abs(math.degrees(wrap_angle(e[2])))))
    errs = np.array(errs)
    results["accuracy"][key] = {
        "translation_median_cm": np.median(errs[:, 0]),
        "translation_p95_cm": np.percentile(errs[:, 0], 95),
        "translation_max_cm": errs[:, 0].max(),
        "rotation_median_deg": np.median(errs[:, 1]),
        "rotation_p95_deg": np.percentile(errs[:, 1], 95),
        "unusable": unusable,
        "ms_per_pair": 1e3 * float(np.median(seconds)),
    }
icp_ms = results["accuracy"]["icp"]["ms_per_pair"]
for key in LABELS:
    results["accuracy"][key]["ratio_to_icp"] = results["accuracy"][key]["ms_per_pair"] / icp_ms
accuracy = pd.DataFrame({LABELS[k][0]: results["accuracy"][k] for k in LABELS}).T
accuracy.columns = [
    "translation median (cm)",
    "translation p95 (cm)",
    "translation max (cm)",
    "rotation median (deg)",
    "rotation p95 (deg)",
    "unusable",
    "ms per pair",
    "time / ICP",
]
print(f"{n_pairs} random pairs, 2 cm noise, no prior")
accuracy.round(3)

# %% [markdown]
# In this room of long flat walls the line matcher is as accurate as the improved histogram matcher
# and ICP — about 2 mm and 0.01° — and three times better in translation, ten in rotation, than the
# thesis-exact matcher with its 1 cm and 0.1° bins. Lines average the noise of hundreds of points
# into two numbers each, with a known covariance; that is what makes them accurate, and also what
# limits them: they need walls. In clutter (the Intel log) many scans have only two or three lines,
# in a corner or a hallway the lines may not fix both directions of the translation — which the
# matcher then flags as degenerate, as the histogram matcher does — and round or irregular objects
# give no lines at all. Its time per pair, two extractions and the pairing, is about twice ICP's
# here.
#
# ## Thesis vs ours

# %%
comp = results["agreement"]["compensated_all"]
comp_long = results["agreement"]["compensated_long"]
lines_acc = results["accuracy"]["lines"]
comparison = pd.DataFrame(
    [
        [
            "Fig 3.14: Hough space",
            "(ρ, θ) of eq 3.8, drawn",
            f"votes of a 720-point scan; each of its {len(lines_sim)} lines at a peak",
            "same representation; our lines are fitted, not voted",
        ],
        [
            "Fig 3.15: lines of one LD-OEM scan",
            "ANT Center scan, lines drawn",
            f"{len(lines_sim)} lines from {len(lines_sim.segment_line)} segments on a simulated "
            f"scan, each on a wall, errors ≤ {results['fig3_15']['max_rho_error_mm']:.1f} mm, "
            f"{results['fig3_15']['max_theta_error_deg']:.2f}°",
            "simulated scan of our ANT-like layout",
        ],
        [
            "Fig 4.15: corresponding lines of two consecutive real scans",
            "within 0.2° and 1 cm",
            f"median {comp['median_dtheta_deg']:.2f}° and {comp['median_drho_cm']:.2f} cm "
            f"({comp['within_thesis']:.0%} of {comp['line_pairs']:.0f} line pairs within "
            f"both; {comp_long['within_thesis']:.0%} of lines ≥ 1 m)",
            "Intel log (SICK LMS, clutter) instead of the ANT Center; motion between the scans "
            "removed with the histogram matcher's estimate",
        ],
        [
            "sec 4.2.3: time per scan",
            "over 0.5 s (MATLAB)",
            f"{timing['extract_sim_ms']:.2f} ms (720 points), "
            f"{timing['extract_intel_ms']:.2f} ms (180 points)",
            "vectorized NumPy fits from cumulative sums; MATLAB fitted every window separately",
        ],
        [
            "sec 4.2.3: motion from paired lines",
            "proposed, not carried out",
            f"{lines_acc['translation_median_cm']:.2f} cm, {lines_acc['rotation_median_deg']:.3f}° "
            f"median error, {lines_acc['ms_per_pair']:.1f} ms per pair",
            "the thesis stopped before building it",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
results["reproduction"] = [
    reproduction_row(
        "Fig 3.14–3.15",
        "Hough (ρ, θ) space and the lines of one scan",
        "drawn for an LD-OEM scan of the ANT Center",
        f"drawn: {len(lines_sim)} lines from {len(lines_sim.segment_line)} segments, each on a "
        f"wall within {results['fig3_15']['max_rho_error_mm']:.1f} mm and "
        f"{results['fig3_15']['max_theta_error_deg']:.2f}°",
        "stand-in",
        "a simulated scan of our ANT-like layout stands in for the LD-OEM scan of the ANT Center",
    ),
    reproduction_row(
        "sec 4.2.3, Fig 4.15",
        "agreement of corresponding lines in two consecutive real scans",
        "within 0.2° and 1 cm",
        f"median {comp['median_dtheta_deg']:.2f}° and {comp['median_drho_cm']:.2f} cm, "
        f"{comp['within_thesis']:.0%} of line pairs within both",
        "stand-in",
        "consecutive Intel log scans (SICK LMS, cluttered lab), their motion removed with the "
        "histogram matcher; short furniture lines make the tail",
    ),
    reproduction_row(
        "sec 4.2.3, Fig 4.15",
        "time to extract the lines of a scan",
        "over 0.5 s",
        f"{timing['extract_sim_ms']:.2f} ms per 720-point scan",
        "differs",
        "vectorized fits from cumulative sums instead of a MATLAB fit per window",
    ),
]
write_results(RESULTS_DIR, "09_line_extraction", results)

# %% [markdown]
# ## Recap
#
# * A line in Hough form is two numbers, (ρ, θ); a wall of hundreds of points becomes a bright
#   spot in Hough space, and a line fitted to it comes with a covariance that the range noise
#   determines.
# * The CAS steps — sliding-window fits, a fidelity test, segments, collinear fusion at a
#   significance level — give exact lines on noise-free scans and, with 2 cm noise, errors that
#   match their stated σ (about 95 % within 2σ).
# * On consecutive real scans, once the motion between them is taken out, corresponding lines
#   agree to about a tenth of a degree and a few millimetres in the median — inside the thesis's
#   0.2° and 1 cm — with a tail of short furniture lines.
# * Done with cumulative sums instead of a fit per window, extraction takes about a millisecond
#   per scan instead of over half a second: the thesis's reason to drop the method is gone.
# * The motion from paired lines, which the thesis proposed, is as accurate as the improved
#   histogram matcher and ICP in a room of walls, and flags a hallway's unconstrained direction;
#   it depends on there being walls to see.
