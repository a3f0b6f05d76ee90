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
# # Frames, tilt and flight
#
# Thesis sections 3.2.4–3.3.2 take the scanner off the ground: they define the body and
# navigation frames and the direction cosine matrix (DCM) between them (Fig 3.6–3.7, eq 3.4),
# place each beam's end point in the navigation frame (eq 3.5), argue that a quadrotor's small
# roll and pitch can be ignored when a 2D motion is turned into the navigation frame (eq 3.6,
# Fig 3.10), and estimate how much a tilted scan plane lengthens the ranges (eq 3.7, Fig 3.11:
# "approximately 10 cm in the worst case"). Section 4.1.1 then describes the four flight profiles
# every later experiment flies (Fig 4.1–4.2). This chapter rebuilds each of these with
# `ladar_core` and measures what the thesis estimated.
#
# What stands in for what:
#
# * **The ANT Center's non-linear quadrotor simulator** is `ladar_core.vehicle`, a rigid-body
#   model of a 4.5 kg quadrotor with an attitude controller, driven like the thesis's by roll,
#   pitch, yaw and thrust commands.
# * **The thesis's Profiles 1–4**, whose command inputs are not published, are command files in
#   `ladar_core/vehicle/profiles` that we designed to match the thesis's description: 44 s,
#   around the horseshoe room and back; Profile 2 the reverse; Profiles 3 and 4 the same 3 m
#   further east.
# * **The MATLAB geom3d toolbox** the thesis used for beam–plane intersections is our own
#   vectorised caster `ladar_core.sim.raycast3d`, checked here against Open3D's.

#
# The drawing, the flying of the scanners and the tables live in
# `book/support/frames_and_flight.py`; the cells below state each experiment and show its result.

# %% tags=["parameters", "remove-cell"]
SEED = 2011
QUICK = False
SCAN_RATE_HZ = 10.0
OPEN3D_POSES_INSIDE = 140
OPEN3D_POSES_OUTSIDE = 20
TIMING_REPEATS = 100
RESULTS_DIR = "../build/full/results"

# %% tags=["hide-input"]
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from myst_nb import glue
from scipy.spatial.transform import Rotation

from ladar_core.evaluation.results import write_results
from ladar_core.frames import beam_end_points_nav, nav_from_body_dcm
from ladar_core.plotting import use_book_style
from ladar_core.sim.free_space import free_positions
from ladar_core.sim.open3d_support import cast_rays_open3d, scene_to_open3d
from ladar_core.sim.raycast3d import beam_directions, cast_rays_3d
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.scene3d import extrude
from ladar_core.sim.sensors import get_sensor
from ladar_core.vehicle import PROFILE_NAMES, builtin_profile, flight_summary
from support import frames_and_flight as ch

use_book_style()
rng = np.random.default_rng(SEED)
results = {"seed": SEED, "quick": QUICK}
DEG = math.pi / 180.0
ld_oem = get_sensor("ld-oem-1000")
ant = builtin_scene("ant")
ant3d = extrude(ant)  # the same walls standing between a floor at 0 m and a ceiling at 3 m

# %% [markdown]
# ## The frames (Fig 3.6–3.7)
#
# The navigation frame is East-North-Up (ENU), as in the thesis. The body frame has its origin at
# the vehicle's centre, **x forward** (out of the front rotor, the thesis's "nose"), **y left**
# and **z up**; roll $\phi$ turns about x, pitch $\theta$ about y and yaw $\psi$ about z, and the
# DCM from body to navigation frame is $C^n_b = R_z(\psi)\,R_y(\theta)\,R_x(\phi)$, the matrix
# of eq 3.4. The thesis *draws* its body frame the aeronautical way, y through the right wing and
# z down. That drawn frame is ours turned 180° about x (same x, y and z negated), so a roll is
# the same in both while pitch and yaw change sign: a positive pitch of ours lowers the nose, and
# a positive yaw of ours turns counter-clockwise seen from above. We keep y left and z up because
# only then does eq 3.4 at zero attitude map the body axes onto East, North and Up, does yaw equal
# the counter-clockwise heading $\psi$ of the 2D chapters (eq 3.3, eq 3.6), and does a level
# vehicle scan in the navigation x-y plane; the cell after the figure checks that eq 3.4 written
# in the drawn frames is ours with pitch and yaw negated.
#
# {numref}`fig-02-frames` draws both frames with the vehicle at an exaggerated attitude (roll 15°,
# pitch 10°, yaw 30°, so that the tilt shows), its four rotor arms, and its scan plane — the body
# x-y plane, in which every beam of the line scanner lies. Look at the scan plane: tilted with the
# body, it dips below the vehicle on one side and rises on the other, which is what the rest of
# the chapter is about.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.6–3.7: the navigation frame (ENU) and the body frame at roll 15°, pitch 10°, yaw 30° (dashed: the thesis's drawn y right and z down), with the rotor arms and the tilted scan plane.", "name": "fig-02-frames"}}
ch.plot_frames(body_origin=[2.4, 2.0, 1.5], attitude=np.array([15.0, 10.0, 30.0]) * DEG)
plt.show()

# %% [markdown]
# ## A worked example (eq 3.4–3.5)
#
# The DCM at roll 5°, pitch 3° and yaw 30°, written out from eq 3.4 by `nav_from_body_dcm`, and
# checked in the cell against an independent composition of the three elementary rotations
# (SciPy's intrinsic z-y'-x'' Euler angles). Its columns are the body axes seen in the
# navigation frame.

# %%
roll, pitch, yaw = 5.0 * DEG, 3.0 * DEG, 30.0 * DEG
C = nav_from_body_dcm(roll, pitch, yaw)
C_scipy = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
np.testing.assert_allclose(C, C_scipy, atol=1e-15)
np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-15)
assert abs(np.linalg.det(C) - 1.0) < 1e-15
# eq 3.4 in the thesis's drawn frames (y right, z down, nav z down) is ours with pitch and yaw
# negated: ours conjugated by diag(1, -1, -1)
flip = np.diag([1.0, -1.0, -1.0])
np.testing.assert_allclose(flip @ nav_from_body_dcm(roll, -pitch, -yaw) @ flip, C, atol=1e-15)
ch.dcm_table(C)

# %% [markdown]
# One beam through eq 3.5: the vehicle at $X_{b0}$ = (3.0, 6.0, 1.5) m, a beam at 60° in the
# scan plane (forward and to the left) ending 4 m from the scanner. In the body frame its end
# point is $X_{b1} = 4\,(\cos 60°, \sin 60°, 0)$; in the navigation frame it is
# $C\,X_{b1} + X_{b0}$.

# %%
X_b0 = np.array([3.0, 6.0, 1.5])
beam_angle, beam_range = 60.0 * DEG, 4.0
X_b1 = beam_range * np.array([math.cos(beam_angle), math.sin(beam_angle), 0.0])
X_n = beam_end_points_nav(X_b0, [roll, pitch, yaw], X_b1)
X_n_scipy = Rotation.from_euler("ZYX", [yaw, pitch, roll]).apply(X_b1) + X_b0
np.testing.assert_allclose(X_n, X_n_scipy, atol=1e-14)
rise_cm, horizontal_m = 100 * (X_n[2] - X_b0[2]), np.hypot(*(X_n - X_b0)[:2])
print(f"X_n = {X_n.round(4)} m: {rise_cm:+.1f} cm above the scanner, {horizontal_m:.4f} m out")

# %% tags=["remove-input"]
results["dcm_example"] = {
    "roll_deg": 5.0,
    "pitch_deg": 3.0,
    "yaw_deg": 30.0,
    "C": C,
    "body_origin_m": X_b0,
    "body_point_m": X_b1,
    "nav_point_m": X_n,
    "max_difference_from_scipy": float(np.max(np.abs(C - C_scipy))),
}
glue("ch02_rise_cm", float(rise_cm), display=False)
glue("ch02_horizontal_m", float(horizontal_m), display=False)

# %% [markdown]
# The beam points to the left, and a positive roll lowers the right side and so raises the left:
# the beam climbs by about $4 \sin 60° \sin 5°$ and drops by $4 \cos 60° \sin 3°$ through the
# pitch, ending {glue:text}`ch02_rise_cm:.1f` cm above the scanner, and only
# {glue:text}`ch02_horizontal_m:.4f` m out horizontally — 4 m away, that is the size of tilt
# effect the rest of the chapter measures.
#
# ## Small angles in the motion (Fig 3.10)
#
# Eq 3.6 turns a 2D motion $(x_b, y_b)$ measured by the matcher into the navigation frame with
# the heading alone, $R(\psi)$, ignoring roll and pitch. The thesis's justification: a vehicle
# that travels 10 cm at 2° of pitch moves 9.99 cm horizontally and 0.35 cm vertically. The same
# numbers for a few more angles:

# %%
travel_cm = 10.0
small_angles = ch.small_angle_table(travel_cm, pitches_deg=(1.0, 2.0, 5.0, 10.0))
results["fig3_10"] = {
    "travel_cm": travel_cm,
    "pitch_deg": 2.0,
    "horizontal_cm": travel_cm * math.cos(2.0 * DEG),
    "vertical_cm": travel_cm * math.sin(2.0 * DEG),
    "thesis_horizontal_cm": 9.99,
    "thesis_vertical_cm": 0.35,
}
small_angles.round(4)

# %% tags=["remove-input"]
short_mm = small_angles.set_index("pitch (deg)")["horizontal error of eq 3.6 (mm)"]
glue("ch02_short_2deg_mm", float(short_mm[2.0]), display=False)
glue("ch02_short_10deg_mm", float(short_mm[10.0]), display=False)

# %% [markdown]
# At 2° the horizontal step is short by {glue:text}`ch02_short_2deg_mm:.2f` mm, far below the
# 1 cm bins of the translation histogram; even at the "aggressive" 10° it is short by
# {glue:text}`ch02_short_10deg_mm:.1f` mm per 10 cm. What the small-angle argument does *not*
# cover is the vertical 0.35 cm — the 2D matcher never sees it, which is fine in a room of
# vertical walls — and the tilt of the *scan*, which is next.
#
# ## Tilt stretches the ranges (eq 3.7, Fig 3.11)
#
# A beam square on to a vertical wall at horizontal distance $D$, tilted by $\theta$ out of the
# horizontal, meets the wall at $D / \cos\theta$ (eq 3.7): the wall seems to move away, the more
# so the farther it is ({numref}`fig-02-eq37`). The longest horizontal distance across our room
# (its 25.8 m diagonal) bounds what a beam inside it can see of the room's own walls.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 3.11 and eq 3.7: a beam tilted by θ measures D / cos θ; the stretch against tilt for walls from 2 m to the room's 25.8 m diagonal, with the thesis's 10 cm worst case dashed.", "name": "fig-02-eq37"}}
ch.plot_tilt_stretch([2.0, 5.0, 10.0, 15.0, 20.0, 25.8])
plt.show()

# %%
eq37_rows = ch.eq37_rows(distances=(5.0, 10.0, 20.0, 25.8), tilts_deg=(2.0, 5.0, 10.0))
ten_cm_at = {tilt: 0.10 / (1 / math.cos(tilt * DEG) - 1) for tilt in (5.0, 10.0)}
results["eq3_7"] = {"table": eq37_rows, "distance_for_10cm_at_5deg_m": ten_cm_at[5.0]}
print(
    f"10 cm of stretch needs a wall {ten_cm_at[5.0]:.1f} m away at 5°, {ten_cm_at[10.0]:.1f} m at 10°"
)
ch.eq37_table(eq37_rows)

# %% tags=["remove-input"]
at_10deg = [
    row["change_cm"] for row in eq37_rows if row["tilt_deg"] == 10.0 and row["distance_m"] >= 10
]
glue("ch02_10cm_at_5deg_m", ten_cm_at[5.0], display=False)
glue("ch02_10cm_at_10deg_m", ten_cm_at[10.0], display=False)
glue("ch02_10deg_min_cm", min(at_10deg), display=False)
glue("ch02_10deg_max_cm", max(at_10deg), display=False)

# %% [markdown]
# Look at where the curves cross the dashed line: within 5° of tilt only the farthest walls of
# the room, {glue:text}`ch02_10cm_at_5deg_m:.1f` m away, stretch by 10 cm; at 10° a wall
# {glue:text}`ch02_10cm_at_10deg_m:.1f` m away does. So the thesis's "about 10 cm in the worst
# case" is what eq 3.7 predicts for a room of our size at 5° — at the "aggressive" 10°, the walls
# across the room would move by {glue:text}`ch02_10deg_min_cm:.0f`–{glue:text}`ch02_10deg_max_cm:.0f`
# cm. How tilted are the flights, then, and how far are the walls the tilted beams meet?
#
# ## The flight profiles (Fig 4.1–4.2)
#
# Each profile is a command file of roll, pitch, yaw and thrust at 100 Hz, replayed through the
# quadrotor model (RK4 at 500 Hz). Profile 1 starts hovering in the west arm of the horseshoe,
# flies north and along the north arm, brakes hard into a stop in the east arm where it turns
# round — its one aggressive manoeuvre — and comes back along the inner lane to hover near its
# start, 44 s in all. {numref}`fig-02-profile1` shows it as the thesis does: the 3D path with a
# marker every second, and the commanded attitude against the attitude the vehicle achieves.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.1: Profile 1, (a) its flight trajectory with a marker every second, (b) its commanded and achieved roll, pitch and yaw.", "name": "fig-02-profile1"}}
flights = {name: builtin_profile(name) for name in PROFILE_NAMES}
ch.plot_profile1(flights["profile1"], ant)
plt.show()

# %% tags=["remove-input"]
for key, value in ch.attitude_facts(flights["profile1"]).items():
    glue(f"ch02_p1_{key}", value, display=False)

# %% [markdown]
# Look at the pitch panel near {glue:text}`ch02_p1_peak_pitch_time_s:.0f` s: braking into the
# stop in the east arm takes {glue:text}`ch02_p1_peak_pitch_deg:.1f`° for a fraction of a second,
# the aggressive manoeuvre; more than a second away from it roll and pitch stay within
# {glue:text}`ch02_p1_other_max_deg:.1f`°. The achieved pitch follows the command about
# {glue:text}`ch02_p1_lag_s:.2f` s later (the attitude loop and the motors; the lag that best
# lines the two up), and yaw turns the nose into the direction of travel, with a half turn at the
# stop. {numref}`fig-02-profiles` draws the four profiles from above in the room: Profile 2 flies
# Profile 1 backwards, and Profiles 3 and 4 are Profiles 1 and 2 replayed from a start 3 m
# further east, which takes the north-arm leg through the door and the stop into the hallway.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Thesis Fig 4.2: Profiles 1–4 from above inside our ANT-Center-like room.", "name": "fig-02-profiles"}}
ch.plot_profiles_from_above(flights, ant)
plt.show()

# %%
summaries = {name: flight_summary(flight, ant) for name, flight in flights.items()}
pd.DataFrame(summaries).T[ch.PROFILE_COLUMNS].round(2)

# %% tags=["remove-input"]
glue("ch02_duration_s", float(summaries["profile1"]["duration_s"]), display=False)
glue("ch02_path_m", float(summaries["profile1"]["path_length_m"]), display=False)
glue("ch02_max_tilt_deg", float(summaries["profile1"]["max_tilt_deg"]), display=False)
glue("ch02_p95_tilt_deg", float(summaries["profile1"]["p95_tilt_deg"]), display=False)
glue("ch02_p3_clearance_m", float(summaries["profile3"]["min_clearance_m"]), display=False)

# %% [markdown]
# All four last {glue:text}`ch02_duration_s:.0f` s and fly {glue:text}`ch02_path_m:.1f` m. The
# largest tilt, {glue:text}`ch02_max_tilt_deg:.1f`°, is the braking pitch; 95 % of the time the
# tilt stays below {glue:text}`ch02_p95_tilt_deg:.1f`°, the thesis's "less than 5 degrees with
# possible aggressive maneuvers ... up to approximately 10 degrees". Profiles 3 and 4 share the
# attitudes of 1 and 2 exactly (the same commands), so every difference between them later in the
# book comes from the room, not from the flying; in the hallway they pass within
# {glue:text}`ch02_p3_clearance_m:.2f` m of its walls.
#
# ## How much the tilt changes the ranges along the profiles
#
# Now the thesis's worst case can be measured instead of estimated. Along each profile we take,
# every 0.1 s (QUICK: every second), two scans from the same place at the same instants, beam by
# beam: the *3D* scan of the tilted vehicle in the extruded room, and the *2D* scan of a level
# scanner at the same x, y and yaw. Both are noise-free and unquantised (the sensor's 3.9 mm
# resolution set to zero), so every difference is geometry. Each tilted beam differs from the
# level one in two ways:
#
# * **stretch** — it meets the wall at $r$ but only $r\cos e$ from the scanner horizontally,
#   $e$ the beam's own elevation; $r\,(1-\cos e)$ is eq 3.7 applied per beam, never negative;
# * **azimuth shift** — its horizontal direction is not quite its scan angle (by up to about
#   $\theta^2/4$, 0.3° at 8°), so it meets the wall at a slightly different place; on a wall
#   seen at a glancing angle that changes the range by either sign, and without bound as the
#   incidence approaches 90°.
#
# The comparison counts only beams that end on the *same wall* in both scans. Beams near a
# corner or the door edge may pass it in one scan and not in the other, and tilted beams can end
# on the floor or the ceiling, which a level scan never does; both are counted separately.

# %%
ideal = ld_oem.replace(range_resolution=0.0)
rate = 1.0 if QUICK else SCAN_RATE_HZ
effects = {
    name: ch.tilt_effects(flight, ant, ant3d, ideal, rate) for name, flight in flights.items()
}
profiles = {name: ch.profile_record(summaries[name], e) for name, e in effects.items()}
results["profiles"] = profiles
ch.tilt_table(profiles)

# %% tags=["hide-input"] mystnb={"figure": {"caption": "No thesis counterpart (the thesis estimates the worst case of Fig 3.11 instead): (a) the worst eq 3.7 stretch of each scan along Profiles 1–4, (b) the 3D − 2D range difference beam by beam, Profiles 1 and 3.", "name": "fig-02-tilt-effects"}}
ch.plot_tilt_effects(effects)
plt.show()

# %% tags=["remove-input"]
facts = ch.worst_stretch_facts(effects)
values = {key: [float(v[key]) for v in profiles.values()] for key in profiles["profile1"]}
p1, hallway = profiles["profile1"], (profiles["profile3"], profiles["profile4"])
glued = {
    "stretch_min_cm": min(values["worst_stretch_cm"]),
    "stretch_max_cm": max(values["worst_stretch_cm"]),
    "p99_min_cm": min(values["p99_range_change_cm"]),
    "p99_max_cm": max(values["p99_range_change_cm"]),
    "p1_worst_range_m": p1["worst_range_change_at_range_m"],
    "p1_worst_incidence_deg": p1["worst_range_change_incidence_deg"],
    "p34_worst_m": min(p["worst_range_change_cm"] for p in hallway) / 100,
    "floor_max_pct": 100 * max(values["floor_ceiling_share"]),
    "shift_max_deg": max(values["max_azimuth_shift_deg"]),
    "levelled_max_cm": max(values["worst_after_leveling_cm"]),
    **facts,
}
for key, value in glued.items():
    glue(f"ch02_{key}", float(value), display=False)

# %% [markdown]
# Panel (a) of {numref}`fig-02-tilt-effects` is the thesis's estimate, measured: the stretch
# peaks while the vehicle brakes into its stop (the worst scan of Profile 1 at
# {glue:text}`ch02_worst_stretch_time_s:.0f` s), when the beams along the pitched axis meet walls
# {glue:text}`ch02_worst_stretch_range_min_m:.0f`–{glue:text}`ch02_worst_stretch_range_max_m:.0f`
# m away, and the worst beam of each profile is lengthened by
# {glue:text}`ch02_stretch_min_cm:.1f`–{glue:text}`ch02_stretch_max_cm:.1f` cm (the first column
# of the table; QUICK mode's one scan per second can miss the worst instant) — the thesis's
# "approximately 10 cm" holds. Panel (b) is what the 2D matcher actually gets: most beams differ
# by a few centimetres, but the histogram has *two* sides. The stretch alone would put every beam
# on the positive side, below {glue:text}`ch02_stretch_max_cm:.1f` cm; the negative side and the
# long tails are the azimuth shift on walls seen at a glancing angle, which eq 3.7 does not
# describe. With it, 99 % of the beams differ by up to
# {glue:text}`ch02_p99_min_cm:.1f`–{glue:text}`ch02_p99_max_cm:.1f` cm, and the worst single
# beams by tens of centimetres (Profile 1: a wall {glue:text}`ch02_p1_worst_range_m:.0f` m away
# seen {glue:text}`ch02_p1_worst_incidence_deg:.0f`° from its normal) or by metres (Profiles 3
# and 4, at least {glue:text}`ch02_p34_worst_m:.1f` m: beams almost parallel to a hallway wall,
# which slide along it). Such grazing beams move just as much when a level vehicle turns by a
# fraction of a degree. The share of beams that end on the floor or the ceiling instead of a
# wall, which the thesis does not discuss, stays under 1 %; it is largest,
# {glue:text}`ch02_floor_max_pct:.2f` %, when the hallway's 100 m are in view: at 2° of tilt a
# beam from 1.5 m reaches the floor 43 m away.
#
# ## Levelling with the attitude (section 3.3.2)
#
# "When an onboard INS solution is available the effects of this can significantly reduced as a
# measured scan can be scaled according to pitch and roll angles." `level_scan` does that with
# the true roll and pitch of each beam: it replaces each range by its horizontal part and each
# beam angle by the beam's horizontal direction. We compare the result with the level scanner's
# range in that direction.

# %%
ch.levelling_table(profiles)

# %% [markdown]
# Against vertical walls levelling is exact: what remains, at most
# {glue:text}`ch02_levelled_max_cm:.1e` cm, is floating-point rounding, and both effects go — the
# stretch through the scaled ranges and the azimuth shift through the corrected beam angles (up
# to {glue:text}`ch02_shift_max_deg:.2f`°), so even the grazing hallway beams agree. Scaling the
# ranges alone, keeping the scan angles, would not do: compared beam by beam with the level scan,
# the azimuth shift stays, and so do most of the large differences (the second and third
# columns). With a real INS the attitude error, not the geometry, sets the residual: the
# horizontal distance $r\cos e$ is off by $r \sin e\,\delta e$, 3 mm for a 0.1° error at 5° of
# tilt and 20 m.
#
# ## Checking the 3D caster against Open3D
#
# The scans above come from `cast_rays_3d`, a vectorised NumPy caster against bounded planes.
# Open3D's `RaycastingScene` (Embree, float32) casts the same rays against the same room as a
# triangle mesh. Random poses anywhere on the free floor of the horseshoe
# (`free_positions`, 0.2 m from the walls) at heights 0.2–2.8 m, at roll and pitch up to 10° and
# any yaw, each cast a full 720-beam scan; a few poses outside the building add rays that miss
# it. As in the package's cross-check test (`tests/test_open3d_crosscheck.py`), our caster casts
# the rays as Open3D receives them, rounded to float32, so that the comparison measures the
# casters and not the rounding of the rays.

# %%
angles = ld_oem.beam_angles()
n_inside = 24 if QUICK else OPEN3D_POSES_INSIDE
n_outside = 6 if QUICK else OPEN3D_POSES_OUTSIDE
inside = np.column_stack(
    [free_positions(ant, n_inside, rng, margin=0.2), rng.uniform(0.2, 2.8, n_inside)]
)
outside = rng.uniform([-25, -30, 0.2], [-1, 45, 2.8], (n_outside, 3))
positions = np.concatenate([inside, outside])
tilts = rng.uniform(-10 * DEG, 10 * DEG, (len(positions), 2))
attitudes = np.column_stack([tilts, rng.uniform(-np.pi, np.pi, len(positions))])
o3 = ch.open3d_check(ant3d, positions, attitudes, angles, inside=n_inside)

# %%
repeats = 20 if QUICK else TIMING_REPEATS
mesh, scan = scene_to_open3d(ant3d), (positions[0], beam_directions(attitudes[0], angles))
o3["ours_ms"] = ch.median_ms(lambda: cast_rays_3d(ant3d, *scan), repeats)
o3["open3d_ms"] = ch.median_ms(lambda: cast_rays_open3d(mesh, *scan), repeats)
o3.update(ratio=o3["ours_ms"] / o3["open3d_ms"], timing_repeats=repeats)
results["open3d"] = o3
ch.open3d_table(o3)

# %% tags=["remove-input"]
glue("ch02_o3d_inside_um", 1e6 * o3["max_difference_m"], display=False)
glue("ch02_o3d_outside_m", o3["max_difference_outside_m"], display=False)
glue("ch02_o3d_longest_m", o3["longest_hit_m"], display=False)
glue("ch02_ours_ms", o3["ours_ms"], display=False)
glue("ch02_open3d_ms", o3["open3d_ms"], display=False)
glue("ch02_ratio", o3["ratio"], display=False)

# %% [markdown]
# The two casters agree to {glue:text}`ch02_o3d_inside_um:.1f` µm at most on every ray from
# inside the room — Open3D's float32 arithmetic, about $2\times10^{-7}$ of the range, is all
# that separates them — and on exactly which rays miss the building. Rays from outside run up to
# {glue:text}`ch02_o3d_longest_m:.0f` m, where float32 arithmetic alone allows a few times
# $10^{-5}$ m (they differ by {glue:text}`ch02_o3d_outside_m:.1e` m at most). Either casts a
# single scan in a fraction of a millisecond (ours {glue:text}`ch02_ours_ms:.3f` ms, Open3D
# {glue:text}`ch02_open3d_ms:.3f` ms in this run); ours shares the one origin of a scan across
# its 720 beams, Open3D may use every core (the timings are medians of repeats on this machine
# and vary from run to run).
#
# ## Thesis vs ours

# %%
ch.comparison_table(results, facts)

# %% tags=["remove-cell"]
results["reproduction"] = ch.reproduction_rows(results)
_ = write_results(RESULTS_DIR, "02_frames_and_flight", results)

# %% [markdown]
# ## Recap
#
# * Body frame x forward, y left, z up and the ENU navigation frame make eq 3.4,
#   $C^n_b = R_z(\psi) R_y(\theta) R_x(\phi)$, the identity at zero attitude and yaw the 2D
#   heading; the thesis's drawn frame (y right, z down) differs by a half turn about x, which
#   flips the signs of pitch and yaw.
# * Eq 3.5 places a beam's end point in the navigation frame; at 5° of roll and 3° of pitch a
#   beam 4 m out to the front left already ends {glue:text}`ch02_rise_cm:.0f` cm above the
#   scanner.
# * The small-angle argument of Fig 3.10 holds for the *motion*: 10 cm at 2° is 9.99 cm
#   horizontally; ignoring roll and pitch in eq 3.6 costs less than 2 % even at 10°.
# * Along our Profiles 1–4 ({glue:text}`ch02_duration_s:.0f` s, tilt 95 % of the time below
#   {glue:text}`ch02_p95_tilt_deg:.1f`°, up to {glue:text}`ch02_max_tilt_deg:.1f`° when braking)
#   eq 3.7's stretch reaches {glue:text}`ch02_stretch_min_cm:.1f`–{glue:text}`ch02_stretch_max_cm:.1f`
#   cm, the thesis's "about 10 cm"; beam by beam, a tilted scan also shifts each beam's direction,
#   which moves glancing beams by far more, and a few beams end on the floor or ceiling.
# * Levelling each beam with the true roll and pitch removes both effects exactly against
#   vertical walls.
# * Our 3D caster agrees with Open3D within micrometres, on the same rays, and casts a single
#   scan in a fraction of a millisecond as Open3D does ({glue:text}`ch02_ratio:.1f` times
#   Open3D's time in this run).
