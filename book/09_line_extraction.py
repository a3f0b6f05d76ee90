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
#
# The experiments, figures and tables are in the chapter's support module,
# `book/support/line_extraction.py`; each cell below states an experiment and shows its result.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
PAIRS = 200
COVERAGE_DRAWS = 200
INTEL_PAIRS = 400
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import numpy as np
from myst_nb import glue

from ladar_core.evaluation.results import write_results
from ladar_core.io import datasets, read_carmen
from ladar_core.matchers import make_matcher
from ladar_core.plotting import use_book_style
from ladar_core.prep.lines import extract_lines
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_scan
from support import line_extraction as ch

use_book_style()
results = {"seed": SEED, "quick": QUICK}
ant = builtin_scene("ant")
ld_oem = get_sensor("ld-oem-1000")
n_pairs = 30 if QUICK else PAIRS
n_draws = 40 if QUICK else COVERAGE_DRAWS
n_intel = 60 if QUICK else INTEL_PAIRS

# %% [markdown]
# ## Lines in Hough space (Fig 3.14)
#
# Every point of a scan lies on infinitely many lines, one for each direction θ of the normal:
# the point (x, y) "votes", at each θ, for the ρ of eq 3.8. Points on one wall vote for the same
# (ρ, θ), so a wall shows as a bright spot where the curves of its points cross. The scan below
# is taken in the north-west arm of the `ant` room, the vehicle turned 17° from the walls; the
# circles are the lines the extractor found in the same scan.

# %%
pose_sim = np.array([3.5, 11.0, 0.3])
rng = np.random.default_rng([SEED, 1])
scan_sim = simulate_scan(ant, ld_oem, pose_sim, noise_sigma=ch.NOISE, rng=rng)
lines_sim = extract_lines(scan_sim)
votes, results["hough"] = ch.hough_peaks(scan_sim, lines_sim)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.14: the Hough (ρ, θ) space of one simulated scan (720 points, 2 cm noise), the votes of its points in 0.5° × 5 cm cells, the extracted lines circled and numbered.", "name": "fig-09-hough"}}
fig = ch.plot_hough(votes, lines_sim)

# %% [markdown]
# Look at the bright spots of {numref}`fig-09-hough`: each sits under a circle, at the (ρ, θ) of a
# wall; the brightest cell next to each of the {glue:text}`ch09_lines` lines holds
# {glue:text}`ch09_hough_share_min:.0%`–{glue:text}`ch09_hough_share_max:.0%` as many votes as
# the line has points. The four walls around the vehicle are near (2–4 m) and bright; the far
# east walls of the room and the hallway (17.5 m and 20.5 m) are faint, because at that range the
# 0.5° beams land 15 cm apart and few points fall on them. Walls parallel to each other share θ or
# differ by 180° (the room's north wall and the office's north wall, lines 1 and 5). A Hough
# transform finds lines by looking for such maxima; the CAS method, and ours, instead fits lines
# to runs of consecutive points, and the Hough form is only how the result is written.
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
# the errors of the points add up. {numref}`fig-09-fidelity` shows the fidelity of every window
# along the scan.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis sec 3.4 (the fidelity test, no thesis figure): the χ² of every 7-point window's fit along the scan, the 99 % threshold, and ticks marking the points of each extracted line.", "name": "fig-09-fidelity"}}
results["windows"] = ch.window_share(scan_sim)
fig = ch.plot_fidelity(scan_sim, lines_sim)

# %% [markdown]
# On a wall the fidelity scatters about its expected value of 5 (the degrees of freedom); it
# rises by orders of magnitude where a window spans a corner or a jump between walls, and those
# windows break the scan into segments: {glue:text}`ch09_windows_passing:.0%` of the
# {glue:text}`ch09_windows` windows pass, and {glue:text}`ch09_segments` segments are fused into
# {glue:text}`ch09_lines` lines. The ticks show which points ended up on which line: walls
# interrupted by the seam of the scan (0° and 360°) or hidden in part behind a corner of the
# office come out as one line each.
#
# ## The lines of a simulated scan (Fig 3.15)
#
# Segments are drawn solid with an x at their ends, the lines they were fused into dashed and
# numbered, the scan's points as grey dots, all in the sensor frame (x forward).

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.15: the segments (solid, x at their ends) and the fused lines (dashed, numbered) of a simulated LD-OEM scan of the ant room, in the sensor frame.", "name": "fig-09-fig-3-15"}}
fig = ch.plot_fig_3_15(lines_sim)

# %% [markdown]
# Each line against the nearest wall of the room (the walls' own (ρ, θ) seen from the scan's
# pose):

# %%
results["fig3_15"], table_315 = ch.fig_3_15(lines_sim, ch.wall_lines(ant, pose_sim))
table_315.round(3)

# %% [markdown]
# Every line lies on a wall of the room (the table names it), one line per wall, with errors of
# the size of the σ beside them. The long walls near the scanner are known to a millimetre and
# 0.01°; the far walls, with few points at 15 cm spacing, to a centimetre or two and up to a
# degree (the largest errors: {glue:text}`ch09_max_rho_error_mm:.1f` mm and
# {glue:text}`ch09_max_theta_error_deg:.2f`°). Segments of one wall interrupted by an occlusion,
# a door or the seam of the scan are fused into one line (the "segments" column), as the thesis's
# "top wall [...] fits a single line to 3 line segments".
#
# ## Exact without noise, honest with it
#
# Without noise (and without the 3.9 mm range resolution, which would be a systematic error) the
# extracted lines must be the walls themselves. With noise, the errors must match the stated
# covariance: about 95 % of them within 2σ. Both are checked (`ch.calibration`) on scans from four
# poses without noise and on fresh noisy scans from the pose above.

# %%
rng = np.random.default_rng([SEED, 2])
results["calibration"], table_cal = ch.calibration(ant, ld_oem, pose_sim, n_draws, rng)
table_cal

# %% [markdown]
# Without noise the lines are exact to rounding (four poses, every wall in view). With 2 cm of
# noise the share of errors within 2σ ({glue:text}`ch09_cal_within_rho:.1%` in ρ,
# {glue:text}`ch09_cal_within_theta:.1%` in θ over {glue:text}`ch09_cal_lines` lines of
# {glue:text}`ch09_cal_draws` draws) and the spread of the error over σ are close to those of a
# normal distribution: the stated uncertainty can be used as a weight, which the line matcher
# does. (The test suite checks the same in a box room, and the noise-free case in random
# L-shaped rooms.)
#
# ## Two consecutive real scans (Fig 4.15)
#
# The Intel lab log is cluttered: desks, chairs and people break its walls into short pieces,
# and its SICK LMS sees only the half plane ahead at 1°. To draw a pair like the thesis's, of a
# room with walls, we look at every 20th scan of the log (every 100th in quick mode) with the
# scan after it, and take the pair, among those where the robot moved at least 5 cm, with the
# most corresponding lines at least a metre long (a fixed, reproducible choice; the agreement
# over the whole log follows in the next section). Corresponding lines are found after moving the
# second scan's lines by the motion between the scans, as the improved histogram matcher
# estimates it from the scans' points, and pairing lines of the two scans that are each other's
# nearest in (ρ, θ), within 3° and 10 cm (`ch.corresponding`).

# %%
scans = read_carmen(datasets.fetch("radish/intel.clf.bz2")).scans
histogram = make_matcher("histogram")
candidates = np.arange(0, len(scans) - 1, 100 if QUICK else 20)
pick = ch.pick_wall_pair(scans, candidates, histogram)
results["fig4_15"], drawn, table_415 = ch.fig_4_15(scans, pick, histogram)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.15: two consecutive real scans (here of the Intel Research Lab log) with their extracted segments and lines.", "name": "fig-09-fig-4-15"}}
fig = ch.plot_fig_4_15(drawn)

# %% [markdown]
# Scans {glue:text}`ch09_fig415_scan` and the one after it; between them the histogram matcher
# puts the robot's motion at ({glue:text}`ch09_fig415_dx_cm:.1f`,
# {glue:text}`ch09_fig415_dy_cm:.1f`) cm and {glue:text}`ch09_fig415_dpsi_deg:.2f`°. Look at the
# walls that both scans see in {numref}`fig-09-fig-4-15`: the same lines, numbered alike or nearly,
# with their segments broken where furniture stands in front of them. The table lists the
# {glue:text}`ch09_fig415_corresponding` corresponding lines: long walls agree to hundredths of a
# degree and millimetres, short pieces of furniture less well.

# %%
table_415.round(3)

# %% [markdown]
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
results["agreement"], table_agree = ch.agreement(scans, starts, histogram)
table_agree.round(3)

# %% [markdown]
# Over {glue:text}`ch09_scan_pairs` consecutive scan pairs spread over the log, compensated, the
# median line of a pair agrees to {glue:text}`ch09_comp_median_dtheta_deg:.2f`° and
# {glue:text}`ch09_comp_median_drho_mm:.1f` mm — inside the thesis's 0.2° and 1 cm — and
# {glue:text}`ch09_comp_within:.0%` of the line pairs are within both; lines at least a metre long
# agree better still ({glue:text}`ch09_long_within:.0%` within both). The 90th percentiles are set
# by short pieces of furniture, whose directions are known to a degree or worse. Without the
# compensation the robot's own motion (up to tens of centimetres between scans of this log)
# dominates: the median |Δθ| grows to {glue:text}`ch09_raw_median_dtheta_deg:.2f`° and only
# {glue:text}`ch09_raw_within:.0%` of the pairs are within the thesis's bounds.
#
# ## Speed
#
# The thesis's MATLAB extractor took "over a half second" per scan; the cost, it says, lay in
# fitting a line in every window. Here every window, segment and line fit comes from one
# cumulative sum of the points' moments. We time extraction on the 720-point simulated scans of
# the pairs below (random poses in the `ant` room, a random motion of up to 20 cm and 5°, 2 cm
# noise) and on 180-point Intel scans, and the line matcher per pair of scans from scratch (both
# scans' lines extracted): the median over repeats of the CPU time this process spends, so that
# other work on a shared machine does not count.

# %%
random_pairs = ch.random_pairs(ant, ld_oem, n_pairs, np.random.default_rng([SEED, 3]))
sim_scans, intel_scans = [a for a, _, _ in random_pairs[:20]], [scans[k] for k in starts[:20]]
sim_pairs = [p[:2] for p in random_pairs[:10]]
intel_pairs = [(scans[k], scans[k + 1]) for k in starts[:10]]
results["timing_ms"] = ch.timing(
    sim_scans, sim_pairs, intel_scans, intel_pairs, make_matcher("lines"), 5 if QUICK else 15
)
ch.timing_table(results["timing_ms"]).round(3)

# %% [markdown]
# {glue:text}`ch09_extract_sim_ms:.2f` ms per simulated scan: {glue:text}`ch09_speedup_sim:.0f`
# times faster than the thesis's half second, and well inside a 10 Hz update (100 ms) — even
# matching a pair from scratch ({glue:text}`ch09_match_sim_ms:.1f` ms). The time hardly depends on
# the number of points: it is mostly the fixed cost of the few dozen array operations per step,
# which is why a 180-point scan ({glue:text}`ch09_extract_intel_ms:.2f` ms) costs nearly as much
# as a 720-point one. The thesis's own remedy, fewer points, would not have been needed. (Timings
# vary by a factor of about two with the machine and its load.)
#
# ## The line matcher beside the histogram matchers
#
# `LineMatcher` does what section 4.2.3 proposes: the lines of the two scans are paired within a
# search window in (ρ, θ) (±30° and ±1 m about the prior, zero motion here), the rotation is the
# weighted mean of the paired θ differences, and the translation follows from the paired ρ by
# weighted least squares (each pair says n · t = Δρ), refined together with the rotation on the
# lines' covariances. The same random pairs go to the thesis-exact matcher (filter 15), the
# improved histogram matcher and Open3D's point-to-plane ICP, each pair timed from scratch (CPU
# time, the median over the pairs).

# %%
names = {
    "thesis_f15": "thesis-exact, filter 15",
    "histogram": "improved histogram",
    "icp": "ICP point-to-plane",
    "lines": "line matcher",
}
matchers = {"thesis_f15": make_matcher("thesis", filter_setting=15)}
matchers |= {key: make_matcher(key) for key in ("histogram", "icp", "lines")}
results["accuracy"] = ch.accuracy(matchers, random_pairs)
ch.accuracy_table(results["accuracy"], names).round(3)

# %% [markdown]
# In this room of long flat walls the line matcher is as accurate as the improved histogram matcher
# and ICP — over {glue:text}`ch09_pairs` pairs a median of
# {glue:text}`ch09_lines_translation_median_mm:.1f` mm and
# {glue:text}`ch09_lines_rotation_median_deg:.3f`°, against
# {glue:text}`ch09_histogram_translation_median_mm:.1f` mm and
# {glue:text}`ch09_icp_translation_median_mm:.1f` mm — and
# {glue:text}`ch09_thesis_over_lines_translation:.1f` times better in translation,
# {glue:text}`ch09_thesis_over_lines_rotation:.1f` in rotation, than the thesis-exact matcher with
# its 1 cm and 0.1° bins. Lines average the noise of hundreds of points into two numbers each, with
# a known covariance; that is what makes them accurate, and also what limits them: they need
# walls. In clutter (the Intel log) many scans have only two or three lines, in a corner or a
# hallway the lines may not fix both directions of the translation — which the matcher then flags
# as degenerate, as the histogram matcher does — and round or irregular objects give no lines at
# all. Its time per pair, two extractions and the pairing, is
# {glue:text}`ch09_lines_over_icp_time:.1f` times ICP's here.
#
# ## Thesis vs ours

# %% tags=["remove-input"]
results["reproduction"] = ch.reproduction(results)
write_results(RESULTS_DIR, "09_line_extraction", results)
for key, value in ch.glue_values(results).items():
    glue(key, value, display=False)
ch.comparison_table(results)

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
#   agree to {glue:text}`ch09_comp_median_dtheta_deg:.2f`° and
#   {glue:text}`ch09_comp_median_drho_mm:.1f` mm in the median — inside the thesis's 0.2° and
#   1 cm — with a tail of short furniture lines.
# * Done with cumulative sums instead of a fit per window, extraction takes
#   {glue:text}`ch09_extract_sim_ms:.1f` ms per scan instead of over half a second: the thesis's
#   reason to drop the method is gone.
# * The motion from paired lines, which the thesis proposed, is as accurate as the improved
#   histogram matcher and ICP in a room of walls, and flags a hallway's unconstrained direction;
#   it depends on there being walls to see.
