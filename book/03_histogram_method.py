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
# # The histogram correlation method
#
# Thesis section 3.3 estimates the motion between two scans in three correlations: the angle
# histograms of the two scans give the rotation θ, and, once both scans are turned onto their
# main wall direction α, histograms of the x and of the y coordinates (modulo a 4 m window) give
# the two translations. Section 3.3.3 adds a moving-average filter, without which the 0.1° angle
# histogram of a noisy scan is too flat to correlate. This chapter runs the ten steps on one pair
# of scans, drawing every intermediate histogram and correlation curve (Fig 3.8–3.9); puts the
# package's improved matcher beside it; reproduces the filter's effects (Fig 3.12–3.13) and the
# thesis's peak counts; shows two ways the method fails by construction; and measures accuracy
# and speed against Open3D's ICP.
#
# What stands in for what:
#
# * **The two ANT Center scans of Fig 3.9** are two simulated LD-OEM 1000 scans (720 beams,
#   2 cm noise) in the ANT-Center-like layout `ant` of chapter 1, taken before and after the
#   motion the thesis's algorithm found on its pair: a turn of −4.1° and a move of (10, 56) cm.
#   Here the motion is known, so every estimate can be scored.
# * **The thesis's MATLAB implementation** is `ladar_core.matchers.ThesisHistogramMatcher`, the
#   ten steps as written (0.1° angle bins, a 90° fold for α, 1 cm distance bins, a 4 m window,
#   ties rejected); `HistogramMatcher` is the improved one, `icp` and `icp-point` are Open3D ICP.

# %% tags=["parameters"]
SEED = 2011
QUICK = False
PAIRS = 200
NOISE_DRAWS = 100
PEAK_POSITIONS = 25
RESULTS_DIR = "../build/full/results"

# %%
import math
import os
import timeit

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.frames import compose, relative, rotation_2d, wrap_angle
from ladar_core.matchers import HistogramMatcher, ThesisHistogramMatcher, make_matcher
from ladar_core.matchers.correlation import circular_histogram
from ladar_core.matchers.thesis import segment_angles
from ladar_core.plotting import (
    centred_correlation,
    plot_scan,
    plot_scene,
    plot_thesis_match,
    use_book_style,
)
from ladar_core.prep.filters import moving_average
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan

use_book_style()
results = {"seed": SEED, "quick": QUICK}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")
NOISE = 0.02
n_pairs = 30 if QUICK else PAIRS
n_draws = 30 if QUICK else NOISE_DRAWS
LABELS = {  # results keys and the names the tables show
    "thesis_f0": "thesis-exact, filter 0",
    "thesis_f15": "thesis-exact, filter 15",
    "improved_norefine": "improved, no refinement",
    "improved": "improved",
    "icp_plane": "ICP point-to-plane",
    "icp_point": "ICP point-to-point",
}


def section_rng(section: int) -> np.random.Generator:
    """An independent seeded stream per section, so QUICK in one section changes no other."""
    return np.random.default_rng([SEED, section])


def free_pose(rng, margin=0.6):
    """A random pose on the ant room's free floor, at least ``margin`` from every wall."""
    while True:
        x, y = rng.uniform([margin, margin], [21.0 - margin, 15.0 - margin])
        if not (7.0 - margin < x < 14.0 + margin and y < 8.0 + margin):  # not in the office
            return np.array([x, y, rng.uniform(-math.pi, math.pi)])


def pose_errors(estimate, truth):
    """Errors (x cm, y cm, heading deg) of an estimated reference_from_current motion."""
    e = np.asarray(estimate, dtype=float) - truth
    return 100 * e[0], 100 * e[1], math.degrees(wrap_angle(e[2]))


# %% [markdown]
# ## The angle between consecutive points (Fig 3.8)
#
# Step 1 gives every point the direction of the segment to the next point of the scan, measured
# from the scanner's x axis, and counts these directions in 0.1° bins. On a wall seen without
# noise consecutive points give the wall's direction exactly. With noise they do not: 2 m from
# the scanner neighbouring beams land 1.7 cm apart along the wall, less than the 2 cm range
# noise across it.

# %%
rng = section_rng(1)
pose_fig38 = np.array([2.0, 11.0, 0.0])  # 2 m east of the west wall, looking east
clean = simulate_scan(ant, ld_oem, pose_fig38, noise_sigma=0.0)
noisy = simulate_scan(ant, ld_oem, pose_fig38, noise_sigma=NOISE, rng=rng)
behind = np.arange(357, 364)  # seven beams around 180 deg, on the west wall
fig, ax = plt.subplots(figsize=(6, 5))
for scan, colour, label, text_x in (
    (clean, "0.4", "no noise", -2.075),
    (noisy, "tab:blue", "2 cm noise", -1.955),
):
    pts = scan.points(valid_only=False)[behind]
    angles = np.degrees(segment_angles(pts, closed=False))
    ax.plot(pts[:, 0], pts[:, 1], "o-", color=colour, label=label, markersize=5)
    for a, b, angle in zip(pts[:-1], pts[1:], angles, strict=True):
        ax.annotate(f"{angle:.0f}°", (text_x, 0.5 * (a[1] + b[1])), fontsize=8, color=colour)
ax.set_xlim(-2.08, -1.93)
ax.set_aspect("equal")
ax.set_xlabel("x of the body frame (m)")
ax.set_ylabel("y of the body frame (m)")
ax.legend(loc="upper center", ncols=2, bbox_to_anchor=(0.5, -0.12))
ax.set_title(
    "Fig 3.8 — segment angles between consecutive points\non a wall 2 m behind the scanner"
)
plt.show()
wall_beams = np.arange(340, 381)
deviation = {
    name: np.degrees(
        np.angle(
            np.exp(
                1j
                * (
                    segment_angles(s.points(valid_only=False)[wall_beams], closed=False)
                    - 1.5 * math.pi
                )
            )
        )
    )
    for name, s in (("no noise", clean), ("2 cm noise", noisy))
}
spread = float(np.std(deviation["2 cm noise"]))
print(
    f"along 40 beams of this wall the segment angles deviate from the wall's 270° by at most "
    f"{np.abs(deviation['no noise']).max():.1f}° without noise (the 3.9 mm range resolution) and "
    f"by σ = {spread:.0f}° with 2 cm noise"
)
results["fig3_8"] = {"segment_angle_sigma_deg": spread, "wall_distance_m": 2.0}

# %% [markdown]
# Look at the annotations: without noise every segment points down the wall (270°: the scan
# turns counter-clockwise), to within the few degrees that the 3.9 mm range resolution allows;
# with 2 cm of noise the same segments point anywhere within tens of degrees of it, so the 0.1°
# histogram of a raw scan has no peak to speak of. That is why the thesis filters the scan before
# step 1 (section 3.3.3, below); the step-by-step run uses its best setting, 15 points.
#
# ## The pair (Fig 3.9, top left)
#
# The reference scan is taken in the north-west arm of the room with the vehicle turned 20° from
# the walls, so that the main direction α is not trivially zero; the current scan after a turn of
# −4.1° and a move of 10 cm along the body x axis (the nose) and 56 cm along y (the package's body
# y axis points left). Both scans have 2 cm noise.

# %%
rng = section_rng(2)
pose_ref = np.array([3.5, 11.0, math.radians(20.0)])
motion = np.array([0.10, 0.56, math.radians(-4.1)])  # reference_from_current, body frame
pose_cur = compose(pose_ref, motion)
truth = relative(pose_ref, pose_cur)
scan_ref = simulate_scan(ant, ld_oem, pose_ref, noise_sigma=NOISE, rng=rng)
scan_cur = simulate_scan(ant, ld_oem, pose_cur, noise_sigma=NOISE, rng=rng)
ax = plot_scene(ant)
plot_scan(scan_ref, pose_ref, ax, color="tab:blue", label="reference scan (1)")
plot_scan(scan_cur, pose_cur, ax, color="tab:orange", label="current scan (2)")
ax.plot(*pose_ref[:2], "k^", label="vehicle at scan 1")
ax.set_xlim(-1, 22)
ax.set_ylim(-1, 16)
ax.legend(loc="upper left", bbox_to_anchor=(0.45, 0.88), fontsize=8, markerscale=3)
ax.set_title("The pair in the ant room: turn −4.1°, move (10, 56) cm, 2 cm noise")
plt.show()
print(f"{scan_ref.n_valid} and {scan_cur.n_valid} valid returns of {len(scan_ref)} beams")

# %% [markdown]
# The two scans overlap almost everywhere: the vehicle moved 57 cm in a room of 21 m × 15 m.
# The matchers see neither the map nor the poses, only the two scans in their own body frames.
#
# ## The ten steps, thesis-exact (filter 15)
#
# ### Steps 1–3: the rotation θ and the main direction α

# %%
thesis15 = ThesisHistogramMatcher(filter_setting=15)
r15 = thesis15.match(scan_ref, scan_cur)
d = r15.diagnostics
angle_bin = math.degrees(d.angle_bin)
h1, h2 = d.angle_histograms
fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), width_ratios=[1.3, 1, 1])
bins_deg = (np.arange(h1.size) + 0.5) * angle_bin
axes[0].plot(bins_deg, h1, color="tab:blue", linewidth=0.7, label="scan 1")
axes[0].plot(bins_deg, -h2, color="tab:orange", linewidth=0.7, label="scan 2 (drawn downwards)")
axes[0].set_xlabel("segment angle (deg)")
axes[0].set_ylabel("points per 0.1° bin")
axes[0].set_title("step 1: angle histograms (filter 15)")
axes[0].legend(loc="lower right", fontsize=8)
shift, curve = centred_correlation(d.rotation_correlation, angle_bin)
axes[1].plot(shift, curve, color="k", linewidth=0.8)
axes[1].axvline(math.degrees(r15.pose[2]), color="tab:red", linestyle="--", label="θ found")
axes[1].set_xlim(-180, 180)
axes[1].set_xlabel("rotation of scan 2 (deg)")
axes[1].set_ylabel("correlation (points²)")
axes[1].set_title(f"step 2: θ = {math.degrees(r15.pose[2]):.1f}°")
axes[1].legend(loc="upper right", fontsize=8)
folded = d.folded_histogram
axes[2].plot((np.arange(folded.size) + 0.5) * angle_bin, folded, color="tab:blue", linewidth=0.8)
axes[2].axvline(math.degrees(d.alpha) % 90, color="tab:red", linestyle="--", label="α")
axes[2].set_xlabel("segment angle modulo 90° (deg)")
axes[2].set_ylabel("points per 0.1° bin")
axes[2].set_title(f"step 3: α = {math.degrees(d.alpha):.2f}°")
axes[2].legend(loc="upper right", fontsize=8)
fig.suptitle("Steps 1–3 on the pair: angle histograms, their correlation, the main direction")
plt.show()

# %% [markdown]
# The four walls of the room appear as four clusters of bins 90° apart, at 20° less than the
# compass directions of the walls (the vehicle's heading) — a cluster, not a spike, even after
# filtering. The correlation has four peaks for the same reason, the highest at the true −4.1°
# and three near ±90° and 180°: the rectangle's symmetry that the pitfalls section below returns
# to. Folding the histogram into 90° piles the four walls onto one peak, whose position is α.
#
# ### Steps 4–5 and 10: the scans rotated and matched (Fig 3.9)

# %%
q1, q2 = d.aligned_points
t_aligned = d.aligned_translation
theta = r15.pose[2]
raw1, raw2 = scan_ref.points(), scan_cur.points()
panels = [
    ("the two scans, each in its own body frame", raw1, raw2),
    ("scan 2 rotated by θ onto scan 1", raw1, raw2 @ rotation_2d(theta).T),
    ("both rotated by −α onto the axes (filtered points)", q1, q2),
    ("scan 2 shifted by the correlated (Δx, Δy)", q1, q2 + t_aligned),
]
fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True, sharey=True)
for ax, (title, a, b) in zip(axes.flat, panels, strict=True):
    ax.plot(a[:, 0], a[:, 1], ".", color="tab:blue", markersize=2, label="scan 1")
    ax.plot(b[:, 0], b[:, 1], ".", color="tab:orange", markersize=2, label="scan 2")
    ax.plot(0, 0, "k^")
    ax.set_aspect("equal")
    ax.set_title(title)
for ax in axes[1]:
    ax.set_xlabel("x (m)")
for ax in axes[:, 0]:
    ax.set_ylabel("y (m)")
axes[0, 0].legend(loc="upper right", markerscale=4)
fig.suptitle("Fig 3.9 — matching the pair, thesis-exact with filter 15")
fig.tight_layout()
plt.show()

# %% [markdown]
# Follow scan 2 (orange) from panel to panel: in the first it is turned and shifted against
# scan 1; turned by θ its walls run parallel to scan 1's; turned by −α both scans' walls lie along
# the axes, so a single x and a single y shift remain; shifted by the correlated translation the
# two scans lie on top of each other. In the last two panels the scans are the filtered points:
# their corners are rounded, and where a near wall and a far one meet in scan order (the door,
# the office's corner) the average of their points draws arcs through empty space (section 3.3.3).
#
# ### Steps 6–9: the translation, one axis at a time

# %%
fig, axes = plt.subplots(2, 2, figsize=(12, 6.5))
truth_aligned = rotation_2d(-d.alpha) @ truth[:2]
for row, (label, true_shift) in enumerate(zip("xy", truth_aligned, strict=True)):
    hr, hc = getattr(d, f"{label}_histograms")
    positions = np.arange(hr.size)  # 1 cm bins over the 4 m window
    ax = axes[row, 0]
    ax.plot(positions, hr, color="tab:blue", linewidth=0.7, label="scan 1")
    ax.plot(positions, -hc, color="tab:orange", linewidth=0.7, label="scan 2 (downwards)")
    ax.set_xlabel(f"{label} of the aligned frame modulo 4 m (cm)")
    ax.set_ylabel("points per 1 cm bin")
    ax.set_title(f"step {6 + 2 * row}: {label} histograms")
    ax.legend(loc="lower right", fontsize=8)
    ax = axes[row, 1]
    shift, curve = centred_correlation(getattr(d, f"{label}_correlation"), 1.0)
    ax.plot(shift, curve, color="k", linewidth=0.8)
    ax.axvline(100 * t_aligned[row], color="tab:red", linestyle="--", label="found")
    ax.axvline(100 * true_shift, color="tab:green", linestyle=":", label="truth")
    ax.set_xlabel(f"shift along {label} (cm)")
    ax.set_ylabel("correlation (points²)")
    ax.set_title(f"step {7 + 2 * row}: Δ{label} = {100 * t_aligned[row]:.0f} cm")
    ax.legend(loc="upper right", fontsize=8)
fig.suptitle("Steps 6–9: distance histograms modulo the 4 m window and their correlations")
fig.tight_layout()
plt.show()
print(
    f"aligned frame (after the rotation by α = {math.degrees(d.alpha):.2f}°): "
    f"Δx = {100 * t_aligned[0]:.0f} cm, Δy = {100 * t_aligned[1]:.0f} cm; "
    f"truth there ({100 * truth_aligned[0]:.1f}, {100 * truth_aligned[1]:.1f}) cm"
)

# %% [markdown]
# Each wall across an axis is a spike in that axis's histogram; the whole room folds into the 4 m
# window, and the two spike trains correlate best where scan 2's spikes fall on scan 1's. The red
# line (found) sits on the green one (truth) to the centimetre bin. The curves are noisy between
# their peaks because walls along an axis spread over the histogram instead of spiking. Step 10
# turns the aligned shifts back by α into the body frame of scan 1.
#
# ## Thesis-exact vs improved on the same pair
#
# The improved matcher (`HistogramMatcher`, its docstring lists the five changes) takes
# directions from local line fits instead of consecutive points, soft-bins and smooths the
# histograms, locates peaks to a fraction of a bin, searches only near the prior (no prior here:
# within 30° and 1 m of zero motion), uses for each axis only the walls across it, and refines the
# result by point-to-line Gauss–Newton.

# %%
pair_matchers = {
    "thesis_f0": ThesisHistogramMatcher(filter_setting=0),
    "thesis_f15": thesis15,
    "improved_norefine": HistogramMatcher(refine=False),
    "improved": HistogramMatcher(),
}
pair_results = {key: m.match(scan_ref, scan_cur) for key, m in pair_matchers.items()}
rows = [["truth", 100 * truth[0], 100 * truth[1], math.degrees(truth[2]), 0.0, 0.0, 0.0, True]]
results["pair"] = {
    "truth": truth,
    "thesis_f15_alpha_deg": math.degrees(d.alpha),
    "thesis_f15_aligned_translation_cm": 100 * t_aligned,
    "truth_aligned_cm": 100 * truth_aligned,
    "methods": {},
}
for key, r in pair_results.items():
    ex, ey, epsi = pose_errors(r.pose, truth)
    rows.append(
        [
            LABELS[key],
            100 * r.pose[0],
            100 * r.pose[1],
            math.degrees(r.pose[2]),
            ex,
            ey,
            epsi,
            r.usable,
        ]
    )
    results["pair"]["methods"][key] = {
        "pose": r.pose,
        "usable": r.usable,
        "error_x_cm": ex,
        "error_y_cm": ey,
        "error_translation_cm": math.hypot(ex, ey),
        "error_heading_deg": epsi,
    }
pair_table = pd.DataFrame(
    rows,
    columns=[
        "",
        "x (cm)",
        "y (cm)",
        "ψ (deg)",
        "x error (cm)",
        "y error (cm)",
        "ψ error (deg)",
        "usable",
    ],
).set_index("")
pair_table.round(2)

# %% [markdown]
# The thesis's answer is quantized to its bins (1 cm, 0.1°), and the filtered scans' rounded
# corners and the clusters of directions limit it to about a bin. The improved matcher's errors
# are millimetres and hundredths of a degree. Without the filter the thesis-exact matcher works on
# directions that scatter by tens of degrees, and its rotation is decided by the noise: on this
# draw it misses by the amount in the table. The next figure shows why, and the cell after it
# repeats the pair with fresh noise.

# %%
fig, ax = plt.subplots(figsize=(8, 4))
for key, colour in {"thesis_f0": "0.5", "thesis_f15": "tab:blue", "improved": "tab:green"}.items():
    shift, curve = centred_correlation(
        pair_results[key].diagnostics.rotation_correlation, angle_bin
    )
    ax.plot(shift, curve / curve.max(), color=colour, linewidth=0.9, label=LABELS[key])
ax.axvline(math.degrees(truth[2]), color="tab:red", linestyle=":", label="truth −4.1°")
ax.set_xlim(-14, 6)
ax.set_xlabel("rotation of scan 2 (deg)")
ax.set_ylabel("correlation / its maximum")
ax.set_title("The rotation correlation near its peak, without and with the filter")
ax.legend(loc="lower left", fontsize=8)
plt.show()

# %% [markdown]
# The grey curve (no filter) is a jagged plateau several degrees wide: its highest 0.1° sample is
# decided by a handful of coincident segment directions, i.e. by the noise. Filter 15 (blue)
# narrows the plateau to a peak a few bins wide; the improved matcher's smoothed curve (green) has
# one smooth maximum on the truth. Repeating the pair with fresh noise shows how often each lands
# on the right rotation bin:

# %%
rng = section_rng(3)
draw_matchers = {
    f"thesis_f{f}": ThesisHistogramMatcher(filter_setting=f) for f in (0, 5, 10, 15, 20)
}
draw_matchers["improved"] = pair_matchers["improved"]
draws = [
    (
        simulate_scan(ant, ld_oem, pose_ref, noise_sigma=NOISE, rng=rng),
        simulate_scan(ant, ld_oem, pose_cur, noise_sigma=NOISE, rng=rng),
    )
    for _ in range(n_draws)
]
results["pair_noise_draws"] = {"draws": n_draws}
for key, m in draw_matchers.items():
    outcomes = [m.match(a, b) for a, b in draws]
    errs = np.array([pose_errors(r.pose, truth) for r in outcomes if r.usable])
    trans = np.hypot(errs[:, 0], errs[:, 1])
    results["pair_noise_draws"][key] = {
        "unusable": sum(not r.usable for r in outcomes),
        "rotation_off_over_1_bin": int(np.sum(np.abs(errs[:, 2]) > 0.15)),
        "rotation_median_deg": np.median(np.abs(errs[:, 2])),
        "translation_median_cm": np.median(trans),
        "translation_p95_cm": np.percentile(trans, 95),
    }
draw_table = pd.DataFrame(results["pair_noise_draws"]).drop(columns="draws").T
draw_table.index = [
    LABELS.get(k, k.replace("thesis_f", "thesis-exact, filter ")) for k in draw_table.index
]
draw_table.columns = [
    "unusable",
    "rotation off by > 1 bin",
    "median |ψ error| (deg)",
    "median translation error (cm)",
    "95th pct translation error (cm)",
]
draw_table = draw_table.astype({"unusable": int, "rotation off by > 1 bin": int})
print(f"the pair repeated with {n_draws} fresh draws of 2 cm noise")
draw_table.round(2)

# %% [markdown]
# Without the filter most draws miss the rotation by more than a bin, some are declined because
# two rotation bins tie, and the translation, correlated after turning by the wrong θ, is
# centimetres off — now and then metres. Each longer filter helps, up to the 20 points the thesis
# tried; the improved matcher needs no filter.
#
# ## The smoothing filter (section 3.3.3, Fig 3.12–3.13)
#
# The filter replaces each point by the mean of `setting` consecutive points centred on it
# (`ladar_core.prep.filters.moving_average`). The thesis shows two sides of it: near a wall the
# noisy
# points, only millimetres apart, become a clean line (Fig 3.12 and 3.13a); an object standing
# off a wall drags the wall's points toward it and back, which does the most harm near a corner
# (Fig 3.13b). Our scanner model, like the LD-OEM, returns nothing closer than 0.5 m, so the
# near-wall scan stands 0.6 m from the wall.

# %%
rng = section_rng(4)
pose_wall = np.array([0.6, 5.0, math.radians(90.0)])  # west wall 0.6 m to the left (body +y)
wall_scan = simulate_scan(ant, ld_oem, pose_wall, noise_sigma=NOISE, rng=rng)
wall_raw = wall_scan.points()
wall_filtered = moving_average(wall_raw, 15, closed=True)
near = (np.abs(wall_raw[:, 0]) < 0.4) & (wall_raw[:, 1] > 0)

scene_pole = Scene2D(segments=ant.segments, circles=[[1.0, 0.8, 0.08]], name="ant with a pole")
pose_corner = np.array([3.0, 3.0, 0.0])
corner_scan = simulate_scan(scene_pole, ld_oem, pose_corner, noise_sigma=NOISE, rng=rng)
corner_raw = corner_scan.points() + pose_corner[:2]  # heading 0: body axes are the map's
corner_filtered = moving_average(corner_scan.points(), 15, closed=True) + pose_corner[:2]

fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), width_ratios=[1, 1, 1.1])
for ax, pts, title in (
    (axes[0], wall_raw[near], "Fig 3.12 — measured, 0.6 m from a wall"),
    (axes[1], wall_filtered[near], "Fig 3.13(a) — filtered (15 points)"),
):
    ax.axhline(0.6, color="k", linewidth=1.0, label="the wall")
    ax.plot(pts[:, 0], pts[:, 1], ".-", color="tab:blue", markersize=3, linewidth=0.4)
    ax.set_ylim(0.5, 0.7)
    ax.set_xlabel("x of the body frame (m)")
    ax.set_ylabel("y of the body frame (m)")
    ax.set_title(title)
axes[0].legend(loc="lower right")
ax = axes[2]
plot_scene(scene_pole, ax)
ax.plot(*corner_raw.T, ".", color="tab:gray", markersize=3, label="measured")
ax.plot(*corner_filtered.T, ".", color="tab:red", markersize=3, label="filtered (15)")
ax.set_xlim(-0.3, 2.6)
ax.set_ylim(-0.3, 2.2)
ax.legend(loc="upper right", fontsize=8)
ax.set_title("Fig 3.13(b) — a pole standing near a corner")
plt.show()

wall_rms = {
    name: 100 * float(np.sqrt(np.mean((pts[near, 1] - 0.6) ** 2)))
    for name, pts in (("measured", wall_raw), ("filtered", wall_filtered))
}
zoom = (corner_raw[:, 0] < 2.6) & (corner_raw[:, 1] < 2.2)  # the corner drawn on the right
corner_off = {
    name: 100 * scene_pole.distance_to_walls(pts[zoom])
    for name, pts in (("measured", corner_raw), ("filtered", corner_filtered))
}
print(
    f"near the wall, RMS distance of the points to it: {wall_rms['measured']:.1f} cm measured, "
    f"{wall_rms['filtered']:.1f} cm filtered; around the corner and the pole, the farthest point "
    f"from any true surface: {corner_off['measured'].max():.1f} cm measured, "
    f"{corner_off['filtered'].max():.1f} cm filtered "
    f"({np.sum(corner_off['filtered'] > 10)} filtered points more than 10 cm off)"
)
results["filter_effect"] = {
    "near_wall_rms_cm": wall_rms,
    "corner_pole_max_offset_cm": {k: float(v.max()) for k, v in corner_off.items()},
    "corner_pole_points_over_10cm": {k: int(np.sum(v > 10)) for k, v in corner_off.items()},
}

# %% [markdown]
# Left: the measured points zig-zag across the wall by the range noise while moving along it by
# millimetres, so the segment between neighbours points almost anywhere. Middle: 15 points
# averaged lie on a line a few millimetres from the wall. Right: along plain wall the filtered
# (red) points sit on the wall, but around the pole they are smeared into arcs between the pole
# and the wall behind it, and the corner is cut off — points that lie on no surface at all, and
# whose directions fill the angle histogram with wrong bins.
#
# ### How tall the angle-histogram peaks get
#
# The thesis looked at single scans and their 0.1° angle histograms: "Out of 720 measurements
# occupying 3600 bins, the maximum value in any bin was 3"; with filter 15, "in the ANT Center the
# maximum values ranged between 15 and 20 depending on the location in the room". We measure the
# highest bin of scans at random poses in the ant room, at our 2 cm and at the 0.91 cm the thesis
# measured on its real scanner (chapter 1).

# %%
rng = section_rng(5)
peak_poses = [free_pose(rng) for _ in range(PEAK_POSITIONS)]
settings = [0, 5, 10, 15, 20]
peak_rows = []
results["peak_counts"] = {}
for sigma in (NOISE, 0.0091):
    peak_scans = [simulate_scan(ant, ld_oem, p, noise_sigma=sigma, rng=rng) for p in peak_poses]
    for setting in settings:
        tops = [
            circular_histogram(
                segment_angles(moving_average(s.points(), setting, closed=True), closed=True),
                2 * math.pi,
                3600,
            ).max()
            for s in peak_scans
        ]
        row = {"mean": np.mean(tops), "min": np.min(tops), "max": np.max(tops)}
        peak_rows.append({"noise (cm)": 100 * sigma, "filter": setting, **row})
        key = "noise_2cm" if sigma == NOISE else "noise_0.91cm"
        results["peak_counts"].setdefault(key, {})[str(setting)] = row
results["peak_counts"]["positions"] = PEAK_POSITIONS
results["peak_counts"]["thesis"] = {"0": 3, "15": [15, 20]}
peaks = pd.DataFrame(peak_rows).pivot(index="filter", columns="noise (cm)")
peaks.columns = [f"{stat}, σ = {sigma:g} cm" for stat, sigma in peaks.columns]
peaks["thesis"] = ["3 (also '3 or 4')", "", "", "15–20", ""]
peaks.round(1)

# %% [markdown]
# Without the filter our maximum bin holds 3–5 of 720 points, as the thesis's did. Filter 15
# raises it about threefold at 2 cm noise, to a little under the thesis's 15–20, and fourfold at
# the real scanner's 0.91 cm, past it; the thesis's real scans, whose noise lies between the two,
# fall between our two columns. The peaks keep growing up to 20 points; the price is paid
# elsewhere, in the rounded corners and skewed objects above. The next figure is one of these
# scans at the two settings.

# %%
example = simulate_scan(ant, ld_oem, peak_poses[0], noise_sigma=NOISE, rng=rng)
fig, ax = plt.subplots(figsize=(9, 3.5))
for setting, colour in ((0, "tab:gray"), (15, "tab:blue")):
    pts = moving_average(example.points(), setting, closed=True)
    hist = circular_histogram(segment_angles(pts, closed=True), 2 * math.pi, 3600)
    ax.plot(
        bins_deg, hist, color=colour, linewidth=0.7, label=f"filter {setting}: max {hist.max():.0f}"
    )
ax.set_xlabel("segment angle (deg)")
ax.set_ylabel("points per 0.1° bin")
ax.set_title("Angle histogram of one scan (720 points, 3600 bins), 2 cm noise")
ax.legend(loc="upper right")
plt.show()

# %% [markdown]
# Without the filter (grey) the histogram is a low carpet over all angles; with it (blue) the
# walls rise as four clusters 90° apart, each a few bins wide rather than one spike — "while not
# all points occupied the same 0.1 degree bin, there were a few consecutive bins with high
# results", in the thesis's words.
#
# ## Two failures by construction: the 90° ambiguity and the 2 m alias
#
# Two properties of the method fail in particular rooms, whatever the noise (DESIGN.md,
# pitfalls). A square room looks the same turned by 90°, so the angle correlation over all shifts
# has four equal peaks; and the distance histograms are taken modulo 4 m, so two parallel walls
# 2 m apart swap places under a shift of 2 m and give two equal translation peaks. We build both:
# a 6 m × 6 m room with the vehicle near its middle, and a room 9 m long and 2 m wide, and match a
# small motion (10 cm, 5 cm, 2° or 1°) with fresh noise many times. The improved matcher searches
# within 30° and 1 m (a quarter of the window) of the prior, zero motion here.


# %%
def box_room(width, depth, name):
    c = [[0.0, 0.0], [width, 0.0], [width, depth], [0.0, depth]]
    return Scene2D(segments=[[c[i], c[(i + 1) % 4]] for i in range(4)], name=name)


rng = section_rng(6)
cases = {  # key: (label, room, start pose, motion (m, m, deg))
    "square": ("square room 6 m × 6 m", box_room(6, 6, "square"), [2.8, 3.1, 0.3], [0.1, 0.05, 2]),
    "narrow": ("room 9 m × 2 m", box_room(9, 2, "narrow"), [3.0, 1.0, 0.0], [0.1, 0.05, 1]),
}
KINDS = {
    "right": "right",
    "rotation_90k": "rotation off by 90°·k",
    "translation_2m": "translation off by 2 m",
    "other": "other",
    "unusable": "unusable",
}


def failure_kind(r, move):
    """Classify a match against the true motion: right, a 90° family error, a 2 m alias, other."""
    if not r.usable:
        return "unusable"
    ex, ey, epsi = pose_errors(r.pose, move)
    if abs(epsi) > 1.0:
        quarter = round(epsi / 90.0)
        return "rotation_90k" if quarter and abs(epsi - 90 * quarter) < 1.0 else "other"
    if max(abs(ex), abs(ey)) < 5:
        return "right"
    return "translation_2m" if 180 < max(abs(ex), abs(ey)) < 220 else "other"


pitfall_matchers = {"thesis_f15": thesis15, "improved": pair_matchers["improved"]}
results["pitfalls"] = {"draws": n_draws}
pitfall_examples = {}
rows = []
for case, (case_label, scene, start, move) in cases.items():
    start = np.array(start)
    move = np.array([move[0], move[1], math.radians(move[2])])
    end = compose(start, move)
    pairs = [
        (
            simulate_scan(scene, ld_oem, start, noise_sigma=NOISE, rng=rng),
            simulate_scan(scene, ld_oem, end, noise_sigma=NOISE, rng=rng),
        )
        for _ in range(n_draws)
    ]
    for key, m in pitfall_matchers.items():
        counts = dict.fromkeys(KINDS, 0)
        for a, b in pairs:
            r = m.match(a, b)
            kind = failure_kind(r, move)
            counts[kind] += 1
            pitfall_examples.setdefault((case, key, kind), r)
        results["pitfalls"].setdefault(case, {})[key] = counts
        rows.append({"case": case_label, "matcher": LABELS[key], **counts})
pitfalls = pd.DataFrame(rows).set_index(["case", "matcher"]).rename(columns=KINDS)
print(f"{n_draws} noise draws per case")
pitfalls

# %% [markdown]
# In the square room the thesis-exact matcher turns the scan by a quarter or half turn in a large
# share of the draws; in the narrow room it both turns by 180° (the two long walls look alike
# reversed) and, with the rotation right, jumps 2 m across the room. The improved matcher never
# does either, because neither the wrong rotations nor the 2 m shift are inside its search window.
# (The square room is 6 m wide, which is 2 m modulo the 4 m window, so it shows 2 m jumps too.)
# The curves show where the rival peaks are:

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 4))
example = pitfall_examples.get(("square", "thesis_f15", "rotation_90k"))
ax = axes[0]
if example is not None:
    shift, curve = centred_correlation(example.diagnostics.rotation_correlation, angle_bin)
    ax.plot(shift, curve, color="k", linewidth=0.8, label="thesis-exact correlation")
    ax.axvline(math.degrees(example.pose[2]), color="tab:red", linestyle="--", label="its pick")
ax.axvspan(-30, 30, color="tab:green", alpha=0.15, label="improved: ±30° window")
ax.set_xlim(-180, 180)
ax.set_xlabel("rotation of scan 2 (deg)")
ax.set_ylabel("correlation (points²)")
ax.set_title("square room: four near-equal rotation peaks")
ax.legend(loc="upper right", fontsize=8)
example = pitfall_examples.get(("narrow", "thesis_f15", "translation_2m"))
ax = axes[1]
if example is not None:
    alias_axis = int(np.argmax(np.abs(example.diagnostics.aligned_translation)))
    label = "xy"[alias_axis]
    shift, curve = centred_correlation(getattr(example.diagnostics, f"{label}_correlation"), 1.0)
    periodic = np.concatenate([shift - 400, shift, shift + 400])  # the curve repeats every 4 m
    ax.plot(
        periodic,
        np.tile(curve, 3),
        color="k",
        linewidth=0.8,
        label=f"thesis-exact {label} correlation",
    )
    ax.axvline(
        100 * example.diagnostics.aligned_translation[alias_axis],
        color="tab:red",
        linestyle="--",
        label="its pick",
        zorder=0,
    )
    ax.set_xlim(-260, 140)
ax.axvspan(-100, 100, color="tab:green", alpha=0.15, label="improved: ±1 m window")
ax.set_xlabel("shift across the room (cm; the curve repeats every 400 cm)")
ax.set_ylabel("correlation (points²)")
ax.set_title("2 m wide room: two equal translation peaks, 2 m apart")
ax.legend(loc="upper right", fontsize=8)
fig.suptitle("Where the thesis-exact matcher goes wrong, and the improved matcher's search windows")
plt.show()

# %% [markdown]
# Left: the four peaks of the square room are as tall as each other, and which one wins depends on
# the noise; only the one at the true 2° is inside the ±30° window a vehicle's turn rate allows.
# Right: the shift of 2 m maps each long wall onto the other, the window of ±1 m keeps only the
# true peak. The thesis's ANT Center, and our layout (15 m wide, chosen so), have neither
# symmetry exactly, but its nearly square corners of the horseshoe and its 3 m hallway are close
# to both.
#
# ## Accuracy over random pairs
#
# Pairs of scans at random poses on the ant room's free floor, the second after a random motion of
# up to 20 cm and 5° (what a vehicle moves between scans at 10 Hz), 2 cm noise. No matcher gets a
# prior: ICP starts from zero motion, well inside its reach at these motions.

# %%
rng = section_rng(7)
accuracy_matchers = {
    **pair_matchers,
    "icp_plane": make_matcher("icp"),
    "icp_point": make_matcher("icp-point"),
}
random_pairs = []
for _ in range(n_pairs):
    start = free_pose(rng)
    radius, direction = 0.2 * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
    move = np.array(
        [
            radius * math.cos(direction),
            radius * math.sin(direction),
            math.radians(rng.uniform(-5, 5)),
        ]
    )
    end = compose(start, move)
    random_pairs.append(
        (
            simulate_scan(ant, ld_oem, start, noise_sigma=NOISE, rng=rng),
            simulate_scan(ant, ld_oem, end, noise_sigma=NOISE, rng=rng),
            relative(start, end),
        )
    )
results["accuracy"] = {"pairs": n_pairs}
for key, m in accuracy_matchers.items():
    outcomes = [(m.match(a, b), t) for a, b, t in random_pairs]
    errs = np.array([pose_errors(r.pose, t) for r, t in outcomes if r.usable])
    trans, rot = np.hypot(errs[:, 0], errs[:, 1]), np.abs(errs[:, 2])
    results["accuracy"][key] = {
        "translation_median_cm": np.median(trans),
        "translation_p95_cm": np.percentile(trans, 95),
        "translation_max_cm": trans.max(),
        "rotation_median_deg": np.median(rot),
        "rotation_p95_deg": np.percentile(rot, 95),
        "unusable": sum(not r.usable for r, _ in outcomes),
    }
accuracy = pd.DataFrame({LABELS[k]: results["accuracy"][k] for k in accuracy_matchers}).T
accuracy.columns = [
    "translation median (cm)",
    "translation p95 (cm)",
    "translation max (cm)",
    "rotation median (deg)",
    "rotation p95 (deg)",
    "unusable",
]
print(f"{n_pairs} random pairs, 2 cm noise")
accuracy.round(3)

# %% [markdown]
# The thesis-exact matcher without the filter is unusable as an odometer: its median rotation
# error is about a degree, and its tail holds translations off by metres. With filter 15 it is
# good to about a bin (a few millimetres to a centimetre, about 0.1°), and now and then declines
# a match whose correlation has tied maxima. The improved matcher's refinement brings it to
# about 2 mm and 0.01°, level with Open3D's point-to-plane ICP, which converges from zero here
# because the motions are small; point-to-point ICP, without normals, is several times worse.
#
# ## Speed
#
# Section 4.2.2 ("Realtime Data Display") ran the method live in MATLAB:
#
# > While the algorithm is fast and should be capable of running at the 10 Hz scan rate of the
# > device, this was not quite achieved. [...] The most probable reason for not achieving 10 Hz is
# > the small bin sizes used in the histogram correlations of a tenth of a degree for angle, and
# > 1 cm for each translation bin.
#
# So MATLAB needed more than 100 ms per update. We time each matcher on the same six pairs from
# scratch (every scan's preparation — filtering, histograms, line fits — included, as for a pair
# never seen before), the median over repeats, all in one cell.

# %%
timing_pairs = [(a, b) for a, b, _ in random_pairs[:7]]
repeats = 5 if QUICK else 25
results["timing_ms"] = {}
for key, m in accuracy_matchers.items():
    m.match(*timing_pairs[-1])  # warm up (FFT plans, Open3D) on a pair not timed
    runs = timeit.repeat(
        lambda m=m: [m.match(a, b) for a, b in timing_pairs[:-1]], number=1, repeat=repeats
    )
    results["timing_ms"][key] = 1000 * float(np.median(runs)) / (len(timing_pairs) - 1)
icp_ms = results["timing_ms"]["icp_plane"]
results["timing_ratio_to_icp"] = {k: v / icp_ms for k, v in results["timing_ms"].items()}
timing = pd.DataFrame(
    {
        "ms per pair": results["timing_ms"],
        "ratio to ICP point-to-plane": results["timing_ratio_to_icp"],
        "pairs per second": {k: 1000 / v for k, v in results["timing_ms"].items()},
        "share of a 10 Hz update (100 ms)": {k: v / 100 for k, v in results["timing_ms"].items()},
    }
).rename(index=LABELS)
print(
    f"median of {repeats} repeats over {len(timing_pairs) - 1} pairs of 720-beam scans, "
    f"{os.cpu_count()} CPU cores"
)
timing.round(3)

# %% [markdown]
# The thesis's own algorithm, with its 3600 angle bins and 400 distance bins, takes well under a
# millisecond per pair in NumPy — under a hundredth of the 10 Hz budget the MATLAB version missed.
# Its cost is a handful of FFTs of a few thousand samples. The improved matcher adds line fits
# through every point's neighbours and a Gauss–Newton refinement over the points. Each of its
# steps is compiled with numba (`ladar_core.kernels`): one pass over the points where
# NumPy needed tens of whole-array calls, with the step's FFTs inside it (numpy.fft in compiled
# code, through rocket-fft), and the refinement finds each point's correspondence by walking a
# beam or two from its neighbour's instead of computing its bearing. That makes the improved
# matcher about as fast as the thesis-exact one (plain NumPy) or faster, and puts it at about a
# third of Open3D's point-to-plane ICP's time, at ICP's accuracy or better (the table above;
# `make bench` gives the same comparison on 500 pairs). Timings vary by a factor of about two
# with the machine and its load; the ratios are steadier.
# (In an odometry run each scan is prepared once and serves as reference for the next, which
# saves a little more.)
#
# ## An explorer: the real-time display (section 4.2.2)
#
# The thesis's MATLAB program showed the histograms and correlations live while the scanner
# moved. `explore` does the same for this chapter's pair: it puts the second scan at a motion
# (Δx, Δy along the first scan's body axes, Δψ) from the first pose, simulates it (with the same
# draw of noise for every motion, so that only the motion changes), matches it with the
# thesis-exact matcher at a filter setting and with the improved matcher, and draws the two scans
# in the room beside every histogram and correlation of the thesis-exact match (the improved
# matcher's correlations in green over them). Here it is drawn once, at the pair's motion. Open
# the chapter in JupyterLab and the sliders of the cell after it move the second scan and redraw
# the whole display; the HTML book shows only this first drawing.

# %%
EXPLORER_DEFAULTS = {"dx_cm": 10.0, "dy_cm": 56.0, "dpsi_deg": -4.1, "filter_setting": 15}
EXPLORER_NOISE = np.random.SeedSequence([SEED, 8])  # one noise draw for every slider position


def explore(dx_cm=10.0, dy_cm=56.0, dpsi_deg=-4.1, filter_setting=15, draw=True):
    """Scan 2 after a motion from the pair's first pose, matched by both matchers and drawn.

    Returns the true ``reference_from_current`` motion and both estimates (m, m, rad).
    """
    motion = np.array([dx_cm / 100.0, dy_cm / 100.0, math.radians(dpsi_deg)])
    pose = compose(pose_ref, motion)
    noise = np.random.default_rng(EXPLORER_NOISE)
    scan = simulate_scan(ant, ld_oem, pose, noise_sigma=NOISE, rng=noise)
    thesis = ThesisHistogramMatcher(filter_setting=int(filter_setting)).match(scan_ref, scan)
    improved = pair_matchers["improved"].match(scan_ref, scan)
    if draw:
        fig = plt.figure(figsize=(15, 8.5))
        grid = fig.add_gridspec(3, 3, width_ratios=[1.3, 1.1, 1])
        ax = fig.add_subplot(grid[:, 0])
        plot_scene(ant, ax)
        plot_scan(scan_ref, pose_ref, ax, color="tab:blue", label="scan 1")
        plot_scan(scan, pose, ax, color="tab:orange", label="scan 2")
        ax.plot(*pose_ref[:2], "k^", label="pose 1")
        ax.plot(*pose[:2], "ko", mfc="none", markersize=9, label="pose 2 (true)")
        ax.set_xlim(-1, 25)
        ax.set_ylim(-1, 16)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncols=2, fontsize=8)
        lines = [
            f"truth          {100 * motion[0]:6.1f} {100 * motion[1]:6.1f} cm {dpsi_deg:7.2f}°"
        ]
        for name, r in ((f"thesis f{int(filter_setting)}", thesis), ("improved", improved)):
            if r.usable:
                x, y, psi = r.pose
                lines.append(
                    f"{name:<14} {100 * x:6.1f} {100 * y:6.1f} cm {math.degrees(psi):7.2f}°"
                )
            else:
                lines.append(f"{name:<14} unusable: {r.reason}")
        ax.set_title("\n".join(lines), family="monospace", fontsize=9, loc="left")
        axes = np.array([[fig.add_subplot(grid[r, c]) for c in (1, 2)] for r in range(3)])
        plot_thesis_match(thesis, axes, truth=motion, overlay=improved)
        fig.tight_layout()
        plt.show()
    return {
        "truth": motion,
        "thesis": thesis.pose,
        "thesis_usable": thesis.usable,
        "improved": improved.pose,
        "improved_usable": improved.usable,
    }


explorer_default = explore(**EXPLORER_DEFAULTS)

# %% [markdown]
# Read it row by row as the ten steps: the angle histograms and their correlation give the turn
# (top), the x and y histograms of the scans turned onto the main direction give the two shifts
# (middle, bottom); in every correlation panel the dashed red line (found) should sit on the dotted
# green one (truth). Move Δψ past ±30° and the thesis-exact matcher still finds the turn (it
# searches all rotations) while the improved one, held to ±30° without a prior, cannot; move Δx
# or Δy past ±1 m and the improved matcher's window loses the shift; turn the filter down to 0
# and watch the angle histograms flatten and the rotation peak fray. The sliders (JupyterLab or
# another front end that shows widgets) draw the display below them each time one is moved; a
# headless run creates them and draws nothing there, since no slider moves.

# %% tags=["remove-output"]
import ipywidgets as widgets
from IPython.display import display

controls = {
    "dx_cm": widgets.FloatSlider(min=-100.0, max=100.0, step=1.0, description="Δx (cm)"),
    "dy_cm": widgets.FloatSlider(min=-100.0, max=100.0, step=1.0, description="Δy (cm)"),
    "dpsi_deg": widgets.FloatSlider(min=-60.0, max=60.0, step=0.1, description="Δψ (deg)"),
    "filter_setting": widgets.IntSlider(min=0, max=20, step=1, description="filter"),
}
for key, control in controls.items():
    control.value = EXPLORER_DEFAULTS[key]
    control.continuous_update = False


figure_area = widgets.Output()


def redraw(change):
    """Draw the display for the sliders' values (called only when a slider moves)."""
    with figure_area:
        figure_area.clear_output(wait=True)
        explore(**{key: control.value for key, control in controls.items()})


for control in controls.values():
    control.observe(redraw, names="value")
display(widgets.VBox([widgets.HBox(list(controls.values())), figure_area]))

# %% [markdown]
# The explorer calls the matchers as any other code does; to check its wiring (slider units,
# the motion's frame, the noise draw), a second motion is matched both through `explore` and
# directly:

# %%
moved = {"dx_cm": -30.0, "dy_cm": 20.0, "dpsi_deg": 8.0, "filter_setting": 15}
explorer_moved = explore(**moved, draw=False)
motion_moved = np.array([-0.30, 0.20, math.radians(8.0)])
direct_scan = simulate_scan(
    ant,
    ld_oem,
    compose(pose_ref, motion_moved),
    noise_sigma=NOISE,
    rng=np.random.default_rng(EXPLORER_NOISE),
)
direct = {
    "thesis": ThesisHistogramMatcher(filter_setting=15).match(scan_ref, direct_scan).pose,
    "improved": HistogramMatcher().match(scan_ref, direct_scan).pose,
}
results["explorer"] = {
    "defaults": EXPLORER_DEFAULTS,
    "default": explorer_default,
    "moved_settings": moved,
    "moved": explorer_moved,
    "moved_direct": direct,
    "moved_truth": motion_moved,
}
explorer_table = pd.DataFrame(
    {
        f"{name} ({how})": [
            100 * pose[0],
            100 * pose[1],
            math.degrees(pose[2]),
        ]
        for name in ("thesis", "improved")
        for how, pose in (("explorer", explorer_moved[name]), ("direct", direct[name]))
    },
    index=["x (cm)", "y (cm)", "ψ (deg)"],
)
explorer_table.insert(0, "truth", [-30.0, 20.0, 8.0])
explorer_table.round(3)

# %% [markdown]
# The explorer's estimates are the matchers' own, to the last digit, and both land on the moved
# truth to about a bin (thesis-exact) or a millimetre (improved).
#
# ## Thesis vs ours

# %%
m15 = results["pair"]["methods"]["thesis_f15"]
mimp = results["pair"]["methods"]["improved"]
p2 = results["peak_counts"]["noise_2cm"]
p09 = results["peak_counts"]["noise_0.91cm"]
comparison = pd.DataFrame(
    [
        [
            "Fig 3.9: rotation θ of the pair",
            "−4.1° (estimated, real scans)",
            f"truth −4.10°; thesis-exact f15 {math.degrees(r15.pose[2]):.2f}°, improved "
            f"{math.degrees(pair_results['improved'].pose[2]):.3f}°",
            "we set the thesis's estimate as our truth; the thesis's own error is unknown",
        ],
        [
            "Fig 3.9: Δx, Δy of the pair",
            "10 cm, 56 cm (after rotating by α)",
            f"truth (10, 56) cm in the body frame; errors {m15['error_translation_cm']:.1f} cm "
            f"(thesis-exact f15), {mimp['error_translation_cm']:.2f} cm (improved)",
            "we put the motion in the body frame, the thesis read it off the α-aligned frame",
        ],
        [
            "max angle-histogram bin, no filter (720 points, 3600 bins)",
            "3 ('3 or 4')",
            f"{p2['0']['mean']:.1f} (range {p2['0']['min']:.0f}–{p2['0']['max']:.0f}) at 2 cm",
            "same: the raw segment directions scatter by tens of degrees",
        ],
        [
            "max angle-histogram bin, filter 15",
            "15–20 depending on the location",
            f"{p2['15']['mean']:.1f} ({p2['15']['min']:.0f}–{p2['15']['max']:.0f}) at 2 cm, "
            f"{p09['15']['mean']:.1f} ({p09['15']['min']:.0f}–{p09['15']['max']:.0f}) at 0.91 cm",
            "the thesis looked at real scans, whose noise lies between our two simulated levels",
        ],
        [
            "filter near isolated objects and corners",
            "skews the wall toward the object; worst near a corner",
            f"filtered points up to {corner_off['filtered'].max():.0f} cm "
            "off any surface around a pole near a corner",
            "same effect, now measured",
        ],
        [
            "real time",
            "MATLAB 'not quite' 10 Hz (> 100 ms per update)",
            f"{results['timing_ms']['thesis_f15']:.2f} ms per pair (thesis-exact), "
            f"{results['timing_ms']['improved']:.2f} ms (improved)",
            "NumPy FFTs and numba-compiled loops on one core versus non-optimised MATLAB "
            "with a live display; we time the matching only",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
thesis_deg = math.degrees(r15.pose[2])
results["reproduction"] = [
    reproduction_row(
        "Fig 3.8",
        "the angle of the segment between consecutive points",
        "drawn; needs the filter",
        f"spread {results['fig3_8']['segment_angle_sigma_deg']:.0f}° on a wall "
        f"{results['fig3_8']['wall_distance_m']:.0f} m away at 2 cm noise",
        "reproduced",
    ),
    reproduction_row(
        "Fig 3.9",
        "one matched pair: θ, Δx, Δy",
        "−4.1°, 10 cm, 56 cm",
        f"thesis-exact {thesis_deg:.1f}°, error {m15['error_translation_cm']:.1f} cm; "
        f"improved error {mimp['error_translation_cm']:.2f} cm",
        "stand-in",
        "two simulated scans in our layout moved by the thesis's estimate, so that the estimate "
        "can be scored",
    ),
    reproduction_row(
        "Fig 3.12–3.13",
        "max angle-histogram bin of 720 points (3600 bins), no filter / filter 15",
        "3 / 15–20",
        f"{p2['0']['mean']:.1f} / {p2['15']['mean']:.1f} at 2 cm noise, "
        f"{p09['15']['mean']:.1f} at 0.91 cm",
        "reproduced" if p2["0"]["max"] <= 5 and p09["15"]["mean"] >= 12 else "differs",
        "the thesis's real scans lie between our two simulated noise levels",
    ),
    reproduction_row(
        "Fig 3.12–3.13",
        "the filter near isolated objects and corners",
        "skews walls toward objects, worst at corners",
        f"filtered points up to {corner_off['filtered'].max():.0f} cm off any surface",
        "reproduced",
    ),
    reproduction_row(
        "sec 3.3",
        "the ten steps: 0.1° bins, 90° fold, 1 cm bins, 4 m window",
        "as written",
        f"ThesisHistogramMatcher; pair within {m15['error_translation_cm']:.1f} cm and "
        f"{abs(m15['error_heading_deg']):.2f}° of the truth",
        "reproduced",
    ),
    reproduction_row(
        "sec 4.2.2",
        "real-time matching",
        "MATLAB did not reach 10 Hz (> 100 ms per update)",
        f"{results['timing_ms']['thesis_f15']:.2f} ms per pair thesis-exact, "
        f"{results['timing_ms']['improved']:.2f} ms improved",
        "differs",
        "NumPy and numba on one core against MATLAB with a live display: over 100 times faster",
    ),
]
write_results(RESULTS_DIR, "03_histogram_method", results)

# %% [markdown]
# ## Recap
#
# * The thesis's method is three circular correlations: of 0.1° angle histograms for the rotation,
#   then, with both scans turned onto their main direction α, of 1 cm histograms of x and of y
#   modulo 4 m for the translation. Every step is a few FFTs: a fraction of a millisecond per pair.
# * Directions between consecutive points drown in range noise (a max bin of 3–5 of 720 points);
#   the moving-average filter of 15 points raises the peaks three- to fourfold, to about the
#   thesis's 15–20, and costs rounded corners and walls dragged toward isolated objects.
# * Filtered, the thesis-exact matcher is right to about a bin (1 cm, 0.1°) on the Fig 3.9 motion
#   and on random 10 Hz motions; unfiltered, it misses the rotation more often than not.
# * Searched over all rotations and all shifts of the window, it picks quarter turns in a square
#   room and 2 m jumps between walls 2 m apart; bounding the search by what the vehicle can move
#   between scans, as the improved matcher does, removes both.
# * The improved matcher (line-fit directions, soft bins, prior windows, per-axis evidence,
#   point-to-line refinement) reaches about 2 mm and 0.01° per pair, like point-to-plane ICP, in
#   about a third of ICP's time (each of its steps compiled with numba, FFTs included).
