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
#
# The experiments, figures and tables are in the chapter's support module,
# `book/support/histogram_method.py`; each cell below states an experiment and shows its result.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
PAIRS = 200
NOISE_DRAWS = 100
PEAK_POSITIONS = 25
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import math

import numpy as np
from myst_nb import glue

from ladar_core.evaluation.results import write_results
from ladar_core.matchers import HistogramMatcher, ThesisHistogramMatcher, make_matcher
from ladar_core.plotting import use_book_style
from ladar_core.sim.free_space import free_poses
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan
from support import histogram_method as ch

use_book_style()
results = {"seed": SEED, "quick": QUICK}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")
n_pairs = 30 if QUICK else PAIRS
n_draws = 30 if QUICK else NOISE_DRAWS

# %% [markdown]
# ## The angle between consecutive points (Fig 3.8)
#
# Step 1 gives every point the direction of the segment to the next point of the scan, measured
# from the scanner's x axis, and counts these directions in 0.1° bins. On a wall seen without
# noise consecutive points give the wall's direction exactly. With noise they do not: 2 m from
# the scanner neighbouring beams land 1.7 cm apart along the wall, less than the 2 cm range
# noise across it. Two scans from the same pose, 2 m east of the west wall, one without noise:

# %%
clean, noisy = ch.segment_angle_scans(ant, ld_oem, np.random.default_rng([SEED, 1]))
spread = ch.segment_angle_spread(clean, noisy)
results["fig3_8"] = {"segment_angle_sigma_deg": spread["noisy_sigma_deg"], "wall_distance_m": 2.0}
glue("ch03_fig38_noise_free_max_deg", spread["noise_free_max_deg"], display=False)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.8: the angle of the segment between consecutive points, seven beams on the wall 2 m behind the scanner, without noise (grey) and with 2 cm noise (blue).", "name": "fig-03-segment-angles"}}
fig = ch.plot_segment_angles(clean, noisy)

# %% [markdown]
# Look at the annotations of {numref}`fig-03-segment-angles`: without noise every segment points
# down the wall (270°: the scan turns counter-clockwise), to within
# {glue:text}`ch03_fig38_noise_free_max_deg:.1f`° over forty beams of this wall (the 3.9 mm range
# resolution); with 2 cm of noise the same segments scatter by σ =
# {glue:text}`ch03_fig38_sigma_deg:.0f`°, so the 0.1° histogram of a raw scan has no peak to
# speak of. That is why the thesis filters the scan before step 1 (section 3.3.3, below); the
# step-by-step run uses its best setting, 15 points.
#
# ## The pair (Fig 3.9, top left)
#
# The reference scan is taken in the north-west arm of the room with the vehicle turned 20° from
# the walls, so that the main direction α is not trivially zero; the current scan after a turn of
# −4.1° and a move of 10 cm along the body x axis (the nose) and 56 cm along y (the package's body
# y axis points left). Both scans have 2 cm noise.

# %%
pair = ch.the_pair(ant, ld_oem, np.random.default_rng([SEED, 2]))

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.9 (top left): the pair in the ant room, the current scan after a turn of −4.1° and a move of (10, 56) cm, 2 cm noise.", "name": "fig-03-pair"}}
fig = ch.plot_pair(pair)

# %% [markdown]
# The two scans overlap almost everywhere: the vehicle moved 57 cm in a room of 21 m × 15 m.
# The matchers see neither the map nor the poses, only the two scans in their own body frames.
#
# ## The ten steps, thesis-exact (filter 15)
#
# ### Steps 1–3: the rotation θ and the main direction α

# %%
thesis15 = ThesisHistogramMatcher(filter_setting=15)
r15 = thesis15.match(pair.scan_ref, pair.scan_cur)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.9 (steps 1–3): the angle histograms of the pair (filter 15), their circular correlation and the histogram folded into 90°, whose peak is the main direction α.", "name": "fig-03-steps-1-3"}}
fig = ch.plot_steps_1_3(r15)

# %% [markdown]
# The four walls of the room appear as four clusters of bins 90° apart, at 20° less than the
# compass directions of the walls (the vehicle's heading) — a cluster, not a spike, even after
# filtering. The correlation has four peaks for the same reason, the highest at the true −4.1°
# and three near ±90° and 180°: the rectangle's symmetry that the pitfalls section below returns
# to. Folding the histogram into 90° piles the four walls onto one peak, whose position is
# α = {glue:text}`ch03_alpha_deg:.2f`°.
#
# ### Steps 4–5 and 10: the scans rotated and matched (Fig 3.9)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.9: matching the pair thesis-exact with filter 15; the scans in their body frames, scan 2 rotated by θ, both rotated by −α onto the axes, scan 2 shifted by the correlated translation.", "name": "fig-03-fig-3-9"}}
fig = ch.plot_fig_3_9(pair, r15)

# %% [markdown]
# Follow scan 2 (orange) from panel to panel of {numref}`fig-03-fig-3-9`: in the first it is
# turned and shifted against scan 1; turned by θ its walls run parallel to scan 1's; turned by −α
# both scans' walls lie along the axes, so a single x and a single y shift remain; shifted by the
# correlated translation the two scans lie on top of each other. In the last two panels the scans
# are the filtered points: their corners are rounded, and where a near wall and a far one meet in
# scan order (the door, the office's corner) the average of their points draws arcs through empty
# space (section 3.3.3).
#
# ### Steps 6–9: the translation, one axis at a time

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.9 (steps 6–9): the x and y histograms of the aligned scans modulo the 4 m window and their correlations, the shift found (red) and the truth (green).", "name": "fig-03-steps-6-9"}}
fig = ch.plot_steps_6_9(pair, r15)

# %% [markdown]
# Each wall across an axis is a spike in that axis's histogram; the whole room folds into the 4 m
# window, and the two spike trains correlate best where scan 2's spikes fall on scan 1's. In the
# aligned frame the matcher finds Δx = {glue:text}`ch03_aligned_dx_cm:.0f` cm and
# Δy = {glue:text}`ch03_aligned_dy_cm:.0f` cm against a truth there of
# ({glue:text}`ch03_truth_aligned_dx_cm:.1f`, {glue:text}`ch03_truth_aligned_dy_cm:.1f`) cm: the
# red line (found) sits on the green one (truth) to the centimetre bin. The curves are noisy
# between their peaks because walls along an axis spread over the histogram instead of spiking.
# Step 10 turns the aligned shifts back by α into the body frame of scan 1.
#
# ## Thesis-exact vs improved on the same pair
#
# The improved matcher (`HistogramMatcher`, its docstring lists the five changes) takes
# directions from local line fits instead of consecutive points, soft-bins and smooths the
# histograms, locates peaks to a fraction of a bin, searches only near the prior (no prior here:
# within 30° and 1 m of zero motion), uses for each axis only the walls across it, and refines the
# result by point-to-line Gauss–Newton. Both, with and without the thesis's filter or our
# refinement, on the pair:

# %%
pair_matchers = {
    "thesis_f0": ThesisHistogramMatcher(filter_setting=0),
    "thesis_f15": thesis15,
    "improved_norefine": HistogramMatcher(refine=False),
    "improved": HistogramMatcher(),
}
pair_matches, results["pair"], pair_table = ch.pair_methods(pair, pair_matchers)
pair_table.round(2)

# %% [markdown]
# The thesis's answer is quantized to its bins (1 cm, 0.1°), and the filtered scans' rounded
# corners and the clusters of directions limit it to about a bin: here
# {glue:text}`ch03_f15_error_cm:.1f` cm and {glue:text}`ch03_f15_error_deg:.2f`°. The improved
# matcher's errors are fractions of a millimetre to millimetres and hundredths of a degree
# ({glue:text}`ch03_improved_error_mm:.1f` mm, {glue:text}`ch03_improved_error_deg:.3f`°).
# Without the filter the thesis-exact matcher works on directions that scatter by tens of
# degrees, and its rotation is decided by the noise: on this draw it misses by
# {glue:text}`ch03_f0_error_deg:.1f`°. {numref}`fig-03-rotation-peaks` shows why.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the rotation correlation of the pair near its peak, thesis-exact without the filter and with filter 15, and the improved matcher's smoothed one.", "name": "fig-03-rotation-peaks"}}
fig = ch.plot_rotation_peaks(pair_matches, pair.truth)

# %% [markdown]
# The grey curve (no filter) is a jagged plateau several degrees wide: its highest 0.1° sample is
# decided by a handful of coincident segment directions, i.e. by the noise. Filter 15 (blue)
# narrows the plateau to a peak a few bins wide; the improved matcher's smoothed curve (green) has
# one smooth maximum on the truth. Repeating the pair with fresh noise shows how often each lands
# on the right rotation bin:

# %%
results["pair_noise_draws"], draw_table = ch.noise_draws(
    pair, ld_oem, pair_matchers["improved"], n_draws, np.random.default_rng([SEED, 3])
)
draw_table.round(2)

# %% [markdown]
# Without the filter {glue:text}`ch03_draws_f0_off` of the {glue:text}`ch03_draws` draws miss
# the rotation by more than a bin (filter 15: {glue:text}`ch03_draws_f15_off`),
# {glue:text}`ch03_draws_f0_unusable` are declined because two rotation bins tie, and the
# translation, correlated after turning by the wrong θ, is centimetres off — now and then metres.
# Each longer filter helps, up to the 20 points the thesis tried; the improved matcher needs no
# filter.
#
# ## The smoothing filter (section 3.3.3, Fig 3.12–3.13)
#
# The filter replaces each point by the mean of `setting` consecutive points centred on it
# (`ladar_core.prep.filters.moving_average`). The thesis shows two sides of it: near a wall the
# noisy points, only millimetres apart, become a clean line (Fig 3.12 and 3.13a); an object
# standing off a wall drags the wall's points toward it and back, which does the most harm near a
# corner (Fig 3.13b). Our scanner model, like the LD-OEM, returns nothing closer than 0.5 m, so
# the near-wall scan stands 0.6 m from the wall; the corner scan has a pole of 8 cm radius added
# in the room's south-west corner.

# %%
effect = ch.filter_effect(ant, ld_oem, np.random.default_rng([SEED, 4]))
results["filter_effect"] = effect.record

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.12–3.13: points 0.6 m from a wall measured (3.12) and filtered over 15 points (3.13a), and a pole near a corner, measured (grey) and filtered (red) (3.13b).", "name": "fig-03-filter"}}
fig = ch.plot_filter_effect(effect)

# %% [markdown]
# Left: the measured points zig-zag across the wall by the range noise (RMS
# {glue:text}`ch03_wall_rms_measured_cm:.1f` cm) while moving along it by millimetres, so the
# segment between neighbours points almost anywhere. Middle: 15 points averaged lie on a line
# {glue:text}`ch03_wall_rms_filtered_mm:.0f` mm (RMS) from the wall. Right: along plain wall the
# filtered (red) points sit on the wall, but around the pole they are smeared into arcs between
# the pole and the wall behind it, and the corner is cut off — points that lie on no surface at
# all (the farthest {glue:text}`ch03_corner_filtered_cm:.0f` cm off, against
# {glue:text}`ch03_corner_measured_cm:.1f` cm for the measured points;
# {glue:text}`ch03_corner_over_10cm` filtered points more than 10 cm off), whose directions fill
# the angle histogram with wrong bins.
#
# ### How tall the angle-histogram peaks get
#
# The thesis looked at single scans and their 0.1° angle histograms: "Out of 720 measurements
# occupying 3600 bins, the maximum value in any bin was 3"; with filter 15, "in the ANT Center the
# maximum values ranged between 15 and 20 depending on the location in the room". We measure the
# highest bin of scans at random poses on the ant room's free floor, at our 2 cm and at the
# 0.91 cm the thesis measured on its real scanner (chapter 1).

# %%
rng = np.random.default_rng([SEED, 5])
peak_poses = free_poses(ant, PEAK_POSITIONS, rng)
results["peak_counts"], peak_table = ch.peak_counts(ant, ld_oem, peak_poses, rng)
example = simulate_scan(ant, ld_oem, peak_poses[0], noise_sigma=ch.NOISE, rng=rng)
peak_table.round(1)

# %% [markdown]
# Without the filter the typical scan's highest bin holds {glue:text}`ch03_peak_f0_mean:.1f`
# of 720 points, near the thesis's 3 ("3 or 4"); over our {glue:text}`ch03_peak_positions`
# poses it ranges from {glue:text}`ch03_peak_f0_min:.0f` to {glue:text}`ch03_peak_f0_max:.0f`,
# and where that top exceeds 5 the reproduction table marks the row as differing. Filter 15
# raises the peak {glue:text}`ch03_peak_gain_2cm:.1f`-fold at 2 cm noise, to
# {glue:text}`ch03_peak_f15_2cm:.1f` on average, under the thesis's 15–20, and
# {glue:text}`ch03_peak_gain_091cm:.1f`-fold at the real scanner's 0.91 cm, to
# {glue:text}`ch03_peak_f15_091cm:.1f`, past it; the thesis's real scans, whose noise lies
# between the two, fall between our two columns. The peaks keep growing up to 20 points; the
# price is paid elsewhere, in the rounded corners and skewed
# objects above. {numref}`fig-03-peak-example` is one of these scans at the two settings.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.12–3.13 (the peak counts): the 0.1° angle histogram of one scan at a random pose, without the filter (grey) and with filter 15 (blue), 2 cm noise.", "name": "fig-03-peak-example"}}
fig = ch.plot_peak_example(example)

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
# 2 m apart swap places under a shift of 2 m and give two equal translation peaks. We build both
# (`ch.pitfall_cases`): a 6 m × 6 m room with the vehicle near its middle, and a room 9 m long
# and 2 m wide, and match a small motion (10 cm, 5 cm, 2° or 1°) with fresh noise many times. The
# improved matcher searches within 30° and 1 m (a quarter of the window) of the prior, zero
# motion here.

# %%
pitfall_matchers = {"thesis_f15": thesis15, "improved": pair_matchers["improved"]}
results["pitfalls"], pitfall_examples, pitfall_table = ch.pitfalls(
    ld_oem, pitfall_matchers, n_draws, np.random.default_rng([SEED, 6])
)
pitfall_table

# %% [markdown]
# In the square room the thesis-exact matcher turns the scan by a quarter or half turn in
# {glue:text}`ch03_square_90k` of {glue:text}`ch03_pitfall_draws` draws; in the narrow room it
# both turns by 180° (the two long walls look alike reversed) and, with the rotation right, jumps
# 2 m across the room ({glue:text}`ch03_narrow_2m` draws). The improved matcher never does
# either, because neither the wrong rotations nor the 2 m shift are inside its search window.
# (The square room is 6 m wide, which is 2 m modulo the 4 m window, so it shows 2 m jumps too.)
# {numref}`fig-03-pitfalls` shows where the rival peaks are.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart: the thesis-exact correlations of a square room (four near-equal rotation peaks) and of a 2 m wide room (two translation peaks 2 m apart), with the improved matcher's search windows.", "name": "fig-03-pitfalls"}}
fig = ch.plot_pitfalls(pitfall_examples)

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
random_pairs = ch.random_pairs(ant, ld_oem, n_pairs, np.random.default_rng([SEED, 7]))
accuracy_matchers = {
    **pair_matchers,
    "icp_plane": make_matcher("icp"),
    "icp_point": make_matcher("icp-point"),
}
results["accuracy"] = ch.accuracy(accuracy_matchers, random_pairs)
ch.accuracy_table(results["accuracy"]).round(3)

# %% [markdown]
# Over {glue:text}`ch03_pairs` pairs the thesis-exact matcher without the filter is unusable as an
# odometer: its median rotation error is {glue:text}`ch03_f0_rotation_median_deg:.1f`°, and its
# translation errors have a long tail (95th percentile {glue:text}`ch03_f0_translation_p95_cm:.0f`
# cm, largest {glue:text}`ch03_f0_translation_max_cm:.0f` cm). With filter 15 it is good to about a
# bin ({glue:text}`ch03_f15_translation_median_cm:.1f` cm and
# {glue:text}`ch03_f15_rotation_median_deg:.2f`° in the median), and now and then declines a match
# whose correlation has tied maxima ({glue:text}`ch03_f15_unusable` here). The improved matcher's
# refinement brings it to {glue:text}`ch03_improved_translation_median_mm:.1f` mm and
# {glue:text}`ch03_improved_rotation_median_deg:.3f`°, level with Open3D's point-to-plane ICP
# ({glue:text}`ch03_icp_plane_translation_median_mm:.1f` mm), which converges from zero here because
# the motions are small; point-to-point ICP, without normals, is
# {glue:text}`ch03_icp_point_over_plane:.1f` times worse.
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
# So MATLAB needed more than 100 ms per update. We time each matcher on six of the random pairs
# from scratch (every scan's preparation — filtering, histograms, line fits — included, as for a
# pair never seen before; a seventh warms up), the median over repeats of the wall time.

# %%
timing_pairs = [(a, b) for a, b, _ in random_pairs[:7]]
timing_ms, ratio = ch.time_matchers(accuracy_matchers, timing_pairs, repeats=5 if QUICK else 25)
results["timing_ms"], results["timing_ratio_to_icp"] = timing_ms, ratio
ch.timing_table(timing_ms, ratio).round(3)

# %% [markdown]
# The thesis's own algorithm, with its 3600 angle bins and 400 distance bins, takes
# {glue:text}`ch03_thesis_f15_ms:.2f` ms per pair in NumPy —
# {glue:text}`ch03_thesis_share_of_update:.1%` of the 10 Hz budget the MATLAB version missed. Its
# cost is a handful of FFTs of a few thousand samples. The improved matcher adds line fits through
# every point's neighbours and a Gauss–Newton refinement over the points. Each of its steps is
# compiled with numba (`ladar_core.kernels`): one pass over the points where NumPy needed tens of
# whole-array calls, with the step's FFTs inside it (numpy.fft in compiled code, through
# rocket-fft), and the refinement finds each point's correspondence by walking a beam or two from
# its neighbour's instead of computing its bearing. That makes the improved matcher about as fast as
# the thesis-exact one (plain NumPy) or faster ({glue:text}`ch03_improved_ms:.2f` ms here,
# {glue:text}`ch03_improved_over_thesis:.2f` of its time), at
# {glue:text}`ch03_improved_over_icp:.2f` of Open3D's point-to-plane ICP's time, at ICP's accuracy
# or better (`make bench` gives the same comparison on 500 pairs). Timings vary by a factor of about
# two with the machine and its load; the ratios are steadier. (In an odometry run each scan is
# prepared once and serves as reference for the next, which saves a little more.)
#
# ## An explorer: the real-time display (section 4.2.2)
#
# The thesis's MATLAB program showed the histograms and correlations live while the scanner
# moved. `ch.Explorer` does the same for this chapter's pair: it puts the second scan at a motion
# (Δx, Δy along the first scan's body axes, Δψ) from the first pose, simulates it (with the same
# draw of noise for every motion, so that only the motion changes), matches it with the
# thesis-exact matcher at a filter setting and with the improved matcher, and draws the two scans
# in the room beside every histogram and correlation of the thesis-exact match (the improved
# matcher's correlations in green over them). Here it is drawn once, at the pair's motion.

# %% mystnb={"figure": {"caption": "Thesis sec 4.2.2 (the real-time display, no figure in the thesis): the explorer at the pair's motion, the scans in the room and the thesis-exact histograms and correlations, the improved matcher's in green.", "name": "fig-03-explorer"}}
explore = ch.Explorer(pair, ld_oem, pair_matchers["improved"], np.random.SeedSequence([SEED, 8]))
explorer_default = explore(**ch.EXPLORER_DEFAULTS)

# %% [markdown]
# Read it row by row as the ten steps: the angle histograms and their correlation give the turn
# (top), the x and y histograms of the scans turned onto the main direction give the two shifts
# (middle, bottom); in every correlation panel the dashed red line (found) should sit on the dotted
# green one (truth). Move Δψ past ±30° and the thesis-exact matcher still finds the turn (it
# searches all rotations) while the improved one, held to ±30° without a prior, cannot; move Δx
# or Δy past ±1 m and the improved matcher's window loses the shift; turn the filter down to 0
# and watch the angle histograms flatten and the rotation peak fray. Open the chapter in
# JupyterLab (or another front end that shows widgets) and the sliders of the next cell redraw
# the display below them each time one is moved; the HTML book shows only the drawing above, and
# a headless run creates the sliders and draws nothing there, since no slider moves.

# %% tags=["remove-output"]
explore.widget(ch.EXPLORER_DEFAULTS)

# %% [markdown]
# The explorer calls the matchers as any other code does; to check its wiring (slider units,
# the motion's frame, the noise draw), a second motion is matched both through the explorer and
# directly, by new matchers on a scan simulated without it:

# %%
moved = {"dx_cm": -30.0, "dy_cm": 20.0, "dpsi_deg": 8.0, "filter_setting": 15}
motion_moved = np.array([-0.30, 0.20, math.radians(8.0)])
explorer_moved = explore(**moved, draw=False)
direct = ch.match_directly(pair, ld_oem, motion_moved, explore.noise)
ch.explorer_table(explorer_moved, direct, motion_moved).round(3)

# %% [markdown]
# The explorer's estimates are the matchers' own, to the last digit, and both land on the moved
# truth to about a bin (thesis-exact) or a millimetre (improved).
#
# ## Thesis vs ours

# %% tags=["remove-input"]
results["explorer"] = {
    "defaults": ch.EXPLORER_DEFAULTS,
    "default": explorer_default,
    "moved_settings": moved,
    "moved": explorer_moved,
    "moved_direct": direct,
    "moved_truth": motion_moved,
}
results["reproduction"] = ch.reproduction(results)
write_results(RESULTS_DIR, "03_histogram_method", results)
for key, value in ch.glue_values(results).items():
    glue(key, value, display=False)
ch.comparison_table(results)

# %% [markdown]
# ## Recap
#
# * The thesis's method is three circular correlations: of 0.1° angle histograms for the rotation,
#   then, with both scans turned onto their main direction α, of 1 cm histograms of x and of y
#   modulo 4 m for the translation. Every step is a few FFTs: a fraction of a millisecond per pair.
# * Directions between consecutive points drown in range noise (a max bin of
#   {glue:text}`ch03_peak_f0_min:.0f`–{glue:text}`ch03_peak_f0_max:.0f` of 720 points); the
#   moving-average filter of 15 points raises the peaks
#   {glue:text}`ch03_peak_gain_2cm:.1f`- to {glue:text}`ch03_peak_gain_091cm:.1f`-fold, to about
#   the thesis's 15–20, and costs rounded corners and walls dragged toward isolated objects.
# * Filtered, the thesis-exact matcher is right to about a bin (1 cm, 0.1°) on the Fig 3.9 motion
#   and on random 10 Hz motions; unfiltered, it misses the rotation more often than not.
# * Searched over all rotations and all shifts of the window, it picks quarter turns in a square
#   room and 2 m jumps between walls 2 m apart; bounding the search by what the vehicle can move
#   between scans, as the improved matcher does, removes both.
# * The improved matcher (line-fit directions, soft bins, prior windows, per-axis evidence,
#   point-to-line refinement) reaches {glue:text}`ch03_improved_translation_median_mm:.1f` mm and
#   {glue:text}`ch03_improved_rotation_median_deg:.3f`° per pair, like point-to-plane ICP, in
#   {glue:text}`ch03_improved_over_icp:.2f` of ICP's time (each of its steps compiled with numba,
#   FFTs included).
