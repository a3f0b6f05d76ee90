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

# %% tags=["parameters"]
SEED = 2011
QUICK = False
SCAN_RATE_HZ = 10.0
OPEN3D_POSES_INSIDE = 140
OPEN3D_POSES_OUTSIDE = 20
TIMING_REPEATS = 100
RESULTS_DIR = "../build/full/results"

# %%
import math
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from ladar_core.evaluation.results import reproduction_row, write_results
from ladar_core.frames import beam_end_points_nav, nav_from_body_dcm, wrap_angle
from ladar_core.plotting import plot_scene, use_book_style
from ladar_core.prep.levelling import level_scan, tilted_range
from ladar_core.sim.open3d_support import cast_rays_open3d, float32_rays, scene_to_open3d
from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.raycast3d import beam_directions, cast_rays_3d
from ladar_core.sim.scene import builtin_scene
from ladar_core.sim.scene3d import extrude
from ladar_core.sim.sensors import get_sensor
from ladar_core.sim.simulate import simulate_run, simulate_run_3d
from ladar_core.vehicle import PROFILE_NAMES, builtin_profile, flight_summary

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
# The figure draws both frames with the vehicle at an exaggerated attitude (roll 15°, pitch 10°,
# yaw 30°, so that the tilt shows), its four rotor arms, and its scan plane — the body x-y plane,
# in which every beam of the line scanner lies. Look at the scan plane: tilted with the body, it
# dips below the vehicle on one side and rises on the other, which is what the rest of the chapter
# is about.


# %%
def draw_axes(ax, origin, dcm, labels, colors, length=1.0, **kwargs):
    """Three arrows from `origin` along the columns of `dcm`, labelled at their tips."""
    for k in range(3):
        tip = origin + length * dcm[:, k]
        ax.quiver(
            *origin, *(length * dcm[:, k]), color=colors[k], arrow_length_ratio=0.12, **kwargs
        )
        ax.text(*(tip + 0.1 * dcm[:, k]), labels[k], color=colors[k], fontsize=9)


body_origin = np.array([2.4, 2.0, 1.5])
shown_attitude = np.array([15.0, 10.0, 30.0]) * DEG
C_shown = nav_from_body_dcm(*shown_attitude)
fig = plt.figure(figsize=(8, 6))
ax = fig.add_subplot(projection="3d")
rgb = ("tab:red", "tab:green", "tab:blue")
draw_axes(ax, np.zeros(3), np.eye(3), ("E (nav x)", "N (nav y)", "U (nav z)"), rgb, 1.2)
draw_axes(ax, body_origin, C_shown, ("$x_b$ forward", "$y_b$ left", "$z_b$ up"), rgb, 1.1)
thesis_axes = C_shown @ np.diag([1.0, -1.0, -1.0])  # the thesis's drawn y (right) and z (down)
for k, label in ((1, "thesis $y_b$ (right)"), (2, "thesis $z_b$ (down)")):
    tip = body_origin + 1.1 * thesis_axes[:, k]
    ax.plot(*np.column_stack([body_origin, tip]), "--", color="0.45", linewidth=1.2)
    ax.text(*(tip + 0.1 * thesis_axes[:, k]), label, color="0.35", fontsize=8)
ax.plot(*np.column_stack([np.zeros(3), body_origin]), ":", color="k", linewidth=1)
ax.text(*(0.6 * body_origin), "  $X_{b0}$", fontsize=9)
arms = body_origin + 0.35 * np.array([C_shown[:, 0], C_shown[:, 1], -C_shown[:, 0], -C_shown[:, 1]])
for arm in arms:
    ax.plot(*np.column_stack([body_origin, arm]), color="k", linewidth=2)
    ring = np.linspace(0, 2 * np.pi, 40)
    rotor = arm + 0.12 * (
        np.outer(np.cos(ring), C_shown[:, 0]) + np.outer(np.sin(ring), C_shown[:, 1])
    )
    ax.plot(*rotor.T, color="k", linewidth=0.8)
circle = np.linspace(0, 2 * np.pi, 73)
plane = body_origin + 1.6 * (
    np.outer(np.cos(circle), C_shown[:, 0]) + np.outer(np.sin(circle), C_shown[:, 1])
)
ax.plot(*plane.T, color="tab:orange", linewidth=1, label="scan plane (body x-y), 1.6 m")
level = body_origin + 1.6 * np.column_stack([np.cos(circle), np.sin(circle), np.zeros_like(circle)])
ax.plot(*level.T, color="tab:orange", linewidth=0.8, linestyle=":", label="level scan plane")
ax.set_xlabel("East (m)")
ax.set_ylabel("North (m)")
ax.set_zlabel("Up (m)")
ax.set_xlim(-0.2, 4.2)
ax.set_ylim(-0.2, 3.8)
ax.set_zlim(0.0, 3.0)
ax.set_box_aspect((4.4, 4.0, 3.0))
ax.view_init(elev=20, azim=-115)
ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.92))
ax.set_title("Fig 3.6–3.7 — navigation frame (ENU) and body frame at roll 15°, pitch 10°, yaw 30°")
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

# eq 3.4 written in the thesis's drawn body frame (y right, z down) against a nav frame with z
# down: ours conjugated by diag(1, -1, -1), which is eq 3.4 with pitch and yaw negated.
flip = np.diag([1.0, -1.0, -1.0])
np.testing.assert_allclose(flip @ nav_from_body_dcm(roll, -pitch, -yaw) @ flip, C, atol=1e-15)

pd.DataFrame(
    C,
    index=["East", "North", "Up"],
    columns=["body x (forward)", "body y (left)", "body z (up)"],
).round(5)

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
level_end = X_b0 + beam_range * np.array(
    [math.cos(yaw + beam_angle), math.sin(yaw + beam_angle), 0]
)
print(f"X_n = {X_n.round(4)} m (level vehicle: {level_end.round(4)} m)")
print(
    f"the tilted beam ends {100 * (X_n[2] - X_b0[2]):+.1f} cm above the scanner; its horizontal "
    f"length is {np.hypot(*(X_n - X_b0)[:2]):.4f} m of its {beam_range} m"
)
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

# %% [markdown]
# The beam points to the left, and a positive roll lowers the right side and so raises the left:
# the beam climbs by about $4 \sin 60° \sin 5°$ and drops by $4 \cos 60° \sin 3°$ through the
# pitch, ending some 20 cm above the scanner — 4 m away, that is the size of tilt effect the rest
# of the chapter measures.
#
# ## Small angles in the motion (Fig 3.10)
#
# Eq 3.6 turns a 2D motion $(x_b, y_b)$ measured by the matcher into the navigation frame with
# the heading alone, $R(\psi)$, ignoring roll and pitch. The thesis's justification: a vehicle
# that travels 10 cm at 2° of pitch moves 9.99 cm horizontally and 0.35 cm vertically. The same
# numbers for a few more angles:

# %%
travel_cm = 10.0
rows = []
for angle_deg in (1.0, 2.0, 5.0, 10.0):
    angle = angle_deg * DEG
    rows.append(
        {
            "pitch (deg)": angle_deg,
            "travel (cm)": travel_cm,
            "horizontal (cm)": travel_cm * math.cos(angle),
            "vertical (cm)": travel_cm * math.sin(angle),
            "horizontal error of eq 3.6 (mm)": 10 * travel_cm * (1 - math.cos(angle)),
        }
    )
small_angles = pd.DataFrame(rows)
results["fig3_10"] = {
    "travel_cm": travel_cm,
    "pitch_deg": 2.0,
    "horizontal_cm": travel_cm * math.cos(2.0 * DEG),
    "vertical_cm": travel_cm * math.sin(2.0 * DEG),
    "thesis_horizontal_cm": 9.99,
    "thesis_vertical_cm": 0.35,
}
small_angles.round(4)

# %% [markdown]
# At 2° the horizontal step is short by 0.06 mm, far below the 1 cm bins of the translation
# histogram; even at the "aggressive" 10° it is short by 1.5 mm per 10 cm (1.5 %). What the
# small-angle argument does *not* cover is the vertical 0.35 cm — the 2D matcher never sees it,
# which is fine in a room of vertical walls — and the tilt of the *scan*, which is next.
#
# ## Tilt stretches the ranges (eq 3.7, Fig 3.11)
#
# A beam square on to a vertical wall at horizontal distance $D$, tilted by $\theta$ out of the
# horizontal, meets the wall at $D / \cos\theta$ (eq 3.7): the wall seems to move away, the more
# so the farther it is. The longest horizontal distance across our room (its 25.8 m diagonal)
# bounds what a beam inside it can see of the room's own walls.

# %%
tilts_deg = np.linspace(0.0, 10.0, 101)
distances = [2.0, 5.0, 10.0, 15.0, 20.0, 25.8]
fig, ax = plt.subplots(figsize=(8, 4.5))
for distance in distances:
    change_cm = 100 * (tilted_range(distance, tilts_deg * DEG) - distance)
    ax.plot(tilts_deg, change_cm, label=f"wall at {distance:g} m")
ax.axhline(10.0, color="k", linestyle="--", linewidth=1, label="thesis: about 10 cm worst case")
ax.axvspan(0, 5, color="tab:green", alpha=0.07, label="typical attitude (< 5°)")
ax.set_yscale("log")
ax.set_ylim(0.01, 100)
ax.set_xlim(0, 10)
ax.set_xlabel("tilt of the beam out of the horizontal θ (deg)")
ax.set_ylabel("measured − true distance (cm)")
ax.set_title("Fig 3.11 — eq 3.7: a tilted beam measures D / cos θ")
ax.legend(loc="lower right", ncols=2, fontsize=8)
plt.show()

eq37_rows = [
    {
        "distance_m": distance,
        "tilt_deg": tilt,
        "measured_m": tilted_range(distance, tilt * DEG),
        "change_cm": 100 * (tilted_range(distance, tilt * DEG) - distance),
    }
    for distance in (5.0, 10.0, 20.0, 25.8)
    for tilt in (2.0, 5.0, 10.0)
]
eq37 = pd.DataFrame(eq37_rows).pivot(index="distance_m", columns="tilt_deg", values="change_cm")
eq37.columns = [f"change at {t:g}° (cm)" for t in eq37.columns]
ten_cm_at_5_deg = 0.10 / (1 / math.cos(5 * DEG) - 1)
results["eq3_7"] = {"table": eq37_rows, "distance_for_10cm_at_5deg_m": ten_cm_at_5_deg}
print(f"10 cm of stretch at 5° needs a wall {ten_cm_at_5_deg:.1f} m away, 2.6 m at 10°")
eq37.round(2)

# %% [markdown]
# Look at where the curves cross the dashed line: within 5° of tilt only the farthest walls of
# the room, 26 m away, stretch by 10 cm; at 10° a wall 6.5 m away does. So the thesis's "about
# 10 cm in the worst case" is what eq 3.7 predicts for a room of our size at 5° — at the
# "aggressive" 10°, the walls across the room would move by 15–40 cm. How tilted are the flights,
# then, and how far are the walls the tilted beams meet?
#
# ## The flight profiles (Fig 4.1–4.2)
#
# Each profile is a command file of roll, pitch, yaw and thrust at 100 Hz, replayed through the
# quadrotor model (RK4 at 500 Hz). Profile 1 starts hovering in the west arm of the horseshoe,
# flies north and along the north arm, brakes hard into a stop in the east arm where it turns
# round — its one aggressive manoeuvre — and comes back along the inner lane to hover 1.1 m from
# its start, 44 s in all. Fig 4.1 shows it as the thesis does: the 3D path with a marker every
# second, and the commanded attitude against the attitude the vehicle achieves.

# %%
flights = {name: builtin_profile(name) for name in PROFILE_NAMES}
p1 = flights["profile1"]
commanded = np.degrees(p1.commanded_attitudes())
achieved = np.degrees(np.column_stack([p1.trajectory.attitudes[:, :2], p1.yaw]))
t = p1.times
fig = plt.figure(figsize=(12, 6.5))
grid = fig.add_gridspec(3, 2, width_ratios=[1.35, 1], wspace=0.45)
ax3d = fig.add_subplot(grid[:, 0], projection="3d")
xyz = p1.trajectory.positions
walls = ant.segments
in_view = ~(np.all(walls[..., 1] > 15, axis=1) | np.all(walls[..., 1] < 0, axis=1))
for (x0, y0), (x1, y1) in walls[in_view]:  # the walls' feet on the floor, clipped to the room
    ax3d.plot([x0, x1], np.clip([y0, y1], 0, 15), [0, 0], color="0.4", linewidth=1)
every_second = np.searchsorted(t, np.arange(0, t[-1] + 1e-9, 1.0))
ax3d.plot(*xyz.T, color="tab:blue", linewidth=1, label="flight trajectory")
ax3d.plot(*xyz[every_second].T, ".", color="tab:blue", markersize=4, label="1 s interval")
ax3d.plot(*xyz[0], "go", label="start")
ax3d.plot(*xyz[-1], "rs", label="end")
ax3d.set_xlabel("x (m)")
ax3d.set_ylabel("y (m)")
ax3d.set_zlabel("z (m)")
ax3d.set_xlim(-0.5, 24)
ax3d.set_ylim(-0.5, 15.5)
ax3d.set_zlim(0, 3)
ax3d.set_box_aspect((24, 15, 6))  # heights drawn at twice the horizontal scale
ax3d.view_init(elev=35, azim=-70)
ax3d.legend(loc="upper left", fontsize=8)
ax3d.set_title("(a) Profile 1 flight trajectory")
for k, label in enumerate(["roll (deg)", "pitch (deg)", "yaw (deg)"]):
    ax = fig.add_subplot(grid[k, 1])
    ax.plot(t, commanded[:, k], color="tab:orange", linewidth=1, label="commanded angle")
    ax.plot(t, achieved[:, k], color="tab:blue", linewidth=1, label="vehicle attitude")
    ax.set_ylabel(label)
    if k < 2:
        ax.tick_params(labelbottom=False)
    if k == 0:
        ax.set_title("(b) Profile 1 commanded and achieved attitude")
ax.legend(loc="lower right", fontsize=8)
ax.set_xlabel("time (s)")
fig.suptitle("Fig 4.1 — Profile 1")
plt.show()

# %% [markdown]
# Look at the pitch panel near 19 s: braking into the stop in the east arm takes about 8° for a
# fraction of a second, the aggressive manoeuvre; everywhere else roll and pitch stay within
# about 4.5°. The achieved attitude follows the command about 0.2 s later (the attitude loop and
# the motors), and yaw turns the nose into the direction of travel, with a half turn at the stop.
# Fig 4.2 draws the four profiles from above in the room: Profile 2 flies Profile 1 backwards,
# and Profiles 3 and 4 are Profiles 1 and 2 replayed from a start 3 m further east, which takes
# the north-arm leg through the door and the stop into the hallway.

# %%
fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True, sharey=True)
for ax, name in zip(axes.ravel(), PROFILE_NAMES, strict=True):
    xy = flights[name].trajectory.positions[:, :2]
    plot_scene(ant, ax)
    ax.plot(*xy.T, color="tab:blue", linewidth=1.2, label="path")
    ax.plot(*xy[0], "go", label="start")
    ax.plot(*xy[-1], "rs", label="end")
    ax.set_xlim(-1, 25)
    ax.set_ylim(-1, 16)
    ax.set_title(name.replace("profile", "Profile "))
axes[0, 0].legend(loc="lower left", bbox_to_anchor=(0.03, 0.1), fontsize=8)
for ax in axes[0]:
    ax.set_xlabel("")
for ax in axes[:, 1]:
    ax.set_ylabel("")
fig.suptitle("Fig 4.2 — top-down view of the profiles inside our ANT-Center-like room")
plt.show()

summaries = {name: flight_summary(flight, ant) for name, flight in flights.items()}
profile_table = pd.DataFrame(summaries).T[
    [
        "duration_s",
        "path_length_m",
        "max_roll_deg",
        "max_pitch_deg",
        "max_tilt_deg",
        "p95_tilt_deg",
        "max_speed_mps",
        "min_clearance_m",
    ]
]
profile_table.round(2)

# %% [markdown]
# All four last 44 s and fly 45.6 m. The largest tilt, 8.0°, is the braking pitch; 95 % of the
# time the tilt stays below 3.9°, the thesis's "less than 5 degrees with possible aggressive
# maneuvers ... up to approximately 10 degrees". Profiles 3 and 4 share the attitudes of 1 and 2
# exactly (the same commands), so every difference between them later in the book comes from the
# room, not from the flying; in the hallway they pass within a metre of its walls.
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
wall_start = ant.segments[:, 0]
wall_edge = ant.segments[:, 1] - wall_start
wall_normal = np.column_stack([wall_edge[:, 1], -wall_edge[:, 0]])
wall_normal /= np.linalg.norm(wall_normal, axis=1, keepdims=True)


def nearest_wall(points):
    """Index of the wall of `ant` nearest to each point (n, 2)."""
    to_point = points[:, None, :] - wall_start
    u = np.clip(np.sum(to_point * wall_edge, -1) / np.sum(wall_edge * wall_edge, -1), 0.0, 1.0)
    return np.argmin(np.linalg.norm(to_point - u[..., None] * wall_edge, axis=-1), axis=1)


def compare_beams(scan3d, scan2d, trajectory):
    """Beam-by-beam comparison of one tilted scan with the level scan from the same place."""
    positions, attitudes = trajectory.interpolate(scan3d.beam_times)
    directions = beam_directions(attitudes, scan3d.angles, per_beam=True)
    r3, r2 = scan3d.ranges, scan2d.ranges
    hit3, hit2 = np.isfinite(r3), np.isfinite(r2)
    end3 = positions + np.where(hit3, r3, 0.0)[:, None] * directions
    floor_ceiling = hit3 & ((end3[:, 2] < ant3d.floor + 1e-6) | (end3[:, 2] > ant3d.ceiling - 1e-6))
    heading = attitudes[:, 2] + scan2d.angles
    level_direction = np.column_stack([np.cos(heading), np.sin(heading)])
    end2 = positions[:, :2] + np.where(hit2, r2, 0.0)[:, None] * level_direction
    walls = hit3 & hit2 & ~floor_ceiling
    wall = nearest_wall(end2)
    same = walls & (nearest_wall(end3[:, :2]) == wall)
    # eq 3.7 per beam: the slant range minus the horizontal distance to the same point
    stretch = r3 * (1.0 - np.hypot(directions[:, 0], directions[:, 1]))
    # levelling with the true per-beam roll and pitch, compared with the level scanner's range
    # in the direction the levelled beam says it went
    levelled = level_scan(scan3d, attitudes[:, 0], attitudes[:, 1])
    level_truth = cast_rays(ant, positions[:, :2], attitudes[:, 2] + levelled.angles)
    incidence = np.degrees(np.arccos(np.abs(np.sum(level_direction * wall_normal[wall], axis=1))))
    return {
        "change": (r3 - np.where(hit2, r2, 0.0))[same],
        "stretch": stretch[same],
        "after_levelling": np.abs(levelled.ranges - level_truth)[same],
        "ranges_only": np.abs(levelled.ranges - np.where(hit2, r2, 0.0))[same],
        "range": r2[same],
        "incidence_deg": incidence[same],
        "azimuth_shift_deg": np.degrees(np.abs(wrap_angle(levelled.angles - scan3d.angles))),
        "beams": len(r3),
        "floor_ceiling": int(floor_ceiling.sum()),
        "other_wall": int((walls & ~same).sum()),
        "time": scan3d.time,
    }


def tilt_effects(flight):
    """Fly the 3D and the 2D scanner along a flight and compare every scan beam by beam."""
    trajectory = flight.trajectory
    run3d = simulate_run_3d(ant3d, trajectory, ideal, rate=rate, noise_sigma=0.0)
    run2d = simulate_run(ant, trajectory.to_2d(), ideal, rate=rate, noise_sigma=0.0)
    per_scan = [
        compare_beams(s3, s2, trajectory) for s3, s2 in zip(run3d.scans, run2d.scans, strict=True)
    ]
    merged = {
        key: np.concatenate([s[key] for s in per_scan])
        for key in ("change", "stretch", "after_levelling", "ranges_only", "range", "incidence_deg")
    }
    merged["azimuth_shift_deg"] = np.concatenate([s["azimuth_shift_deg"] for s in per_scan])
    merged["scan_times"] = np.array([s["time"] for s in per_scan])
    merged["scan_worst_stretch"] = np.array([s["stretch"].max() for s in per_scan])
    for key in ("beams", "floor_ceiling", "other_wall"):
        merged[key] = sum(s[key] for s in per_scan)
    merged["scans"] = len(per_scan)
    return merged


started = time.perf_counter()
effects = {name: tilt_effects(flight) for name, flight in flights.items()}
scan_pairs = sum(e["scans"] for e in effects.values())
print(f"{scan_pairs} scan pairs compared in {time.perf_counter() - started:.1f} s")

profiles = {}
for name, e in effects.items():
    change = np.abs(e["change"])
    worst = int(np.argmax(change))
    profiles[name] = {
        **{key: summaries[name][key] for key in profile_table.columns},
        "scans": e["scans"],
        "beams": e["beams"],
        "worst_stretch_cm": 100 * e["stretch"].max(),
        "p99_stretch_cm": 100 * np.percentile(e["stretch"], 99),
        "worst_range_change_cm": 100 * change[worst],
        "worst_range_change_at_range_m": e["range"][worst],
        "worst_range_change_incidence_deg": e["incidence_deg"][worst],
        "p99_range_change_cm": 100 * np.percentile(change, 99),
        "share_over_10cm": float(np.mean(change > 0.10)),
        "floor_ceiling_share": e["floor_ceiling"] / e["beams"],
        "other_wall_share": e["other_wall"] / e["beams"],
        "max_azimuth_shift_deg": e["azimuth_shift_deg"].max(),
        "worst_after_leveling_cm": 100 * e["after_levelling"].max(),
        "worst_ranges_only_cm": 100 * e["ranges_only"].max(),
    }
results["profiles"] = profiles
tilt_table = pd.DataFrame(profiles).T[
    [
        "worst_stretch_cm",
        "p99_stretch_cm",
        "p99_range_change_cm",
        "worst_range_change_cm",
        "worst_range_change_at_range_m",
        "worst_range_change_incidence_deg",
        "share_over_10cm",
        "other_wall_share",
        "floor_ceiling_share",
    ]
]
tilt_table.columns = [
    "worst stretch, eq 3.7 (cm)",
    "p99 stretch (cm)",
    "p99 |3D − 2D| (cm)",
    "worst |3D − 2D| (cm)",
    "… at range (m)",
    "… at incidence (deg)",
    "share |3D − 2D| > 10 cm",
    "share on another wall",
    "share on floor/ceiling",
]
tilt_table.style.format("{:.3g}")

# %%
fig, (ax_time, ax_hist) = plt.subplots(1, 2, figsize=(11, 4.2))
for name, e in effects.items():
    label = name.replace("profile", "Profile ")
    ax_time.plot(e["scan_times"], 100 * e["scan_worst_stretch"], linewidth=1, label=label)
ax_time.axhline(10.0, color="k", linestyle="--", linewidth=1, label="thesis: about 10 cm")
ax_time.set_xlabel("time (s)")
ax_time.set_ylabel("worst stretch in the scan (cm)")
ax_time.set_title("(a) eq 3.7 along the flights, per scan")
ax_time.legend(loc="center left", bbox_to_anchor=(0.0, 0.6), fontsize=8)
bins = np.linspace(-30, 30, 121)
for name in ("profile1", "profile3"):
    change_cm = np.clip(100 * effects[name]["change"], bins[0], bins[-1])
    ax_hist.hist(change_cm, bins, histtype="step", label=name.replace("profile", "Profile "))
ax_hist.set_yscale("log")
ax_hist.set_xlabel("3D range − 2D range, same beam (cm; clipped at ±30)")
ax_hist.set_ylabel("beams")
ax_hist.set_title("(b) what a 2D matcher sees, beam by beam")
ax_hist.legend(loc="upper left", fontsize=8)
fig.suptitle("How much the tilt of the scan plane changes the ranges")
plt.show()

# %% [markdown]
# Panel (a) is the thesis's estimate, measured: the stretch peaks while the vehicle brakes into
# its stop at about 8° of pitch, when the beams along the pitched axis meet walls 12–13 m away,
# and the worst beam of each profile is lengthened by about 10 cm (the first column of the
# table; QUICK mode's one scan per second can miss the worst instant) — the thesis's
# "approximately 10 cm" holds. Panel (b) is what the 2D matcher actually gets: most beams differ
# by a few centimetres, but the histogram has *two* sides. The stretch alone would put every beam
# on the positive side, below about 12 cm; the negative side and the long tails are the azimuth
# shift on walls seen at a glancing angle, which eq 3.7 does not describe. With it, 99 % of the
# beams differ by up to about 4–6 cm, and the worst single beams by tens of centimetres
# (Profiles 1 and 2: walls 20 m away seen 73° from their normal) or by metres (Profiles 3 and 4:
# beams almost parallel to a hallway wall, which slide along it). Such grazing beams move just as
# much when a level vehicle turns by a fraction of a degree. The share of beams that end on the
# floor or the ceiling instead of a wall, which the thesis does not discuss, stays well under
# 1 %; it is largest, about 0.7 %, when the hallway's 100 m are in view: at 2° of tilt a beam
# from 1.5 m reaches the floor 43 m away.
#
# ## Levelling with the attitude (section 3.3.2)
#
# "When an onboard INS solution is available the effects of this can significantly reduced as a
# measured scan can be scaled according to pitch and roll angles." `level_scan` does that with
# the true roll and pitch of each beam: it replaces each range by its horizontal part and each
# beam angle by the beam's horizontal direction. We compare the result with the level scanner's
# range in that direction.

# %%
levelling = pd.DataFrame(
    {
        name: {
            "worst stretch before (cm)": p["worst_stretch_cm"],
            "worst |3D − 2D| before (cm)": p["worst_range_change_cm"],
            "ranges scaled only: worst (cm)": p["worst_ranges_only_cm"],
            "levelled: worst |levelled − level| (cm)": p["worst_after_leveling_cm"],
            "largest azimuth shift corrected (deg)": p["max_azimuth_shift_deg"],
        }
        for name, p in profiles.items()
    }
).T
levelling.style.format("{:.3g}")

# %% [markdown]
# Against vertical walls levelling is exact: what remains, around $10^{-10}$ cm, is floating-point
# rounding, and both effects go — the stretch through the scaled ranges and the azimuth shift
# through the corrected beam angles (up to about 0.3°), so even the grazing hallway beams agree.
# Scaling the ranges alone, keeping the scan angles, would not do: compared beam by beam with the
# level scan, the azimuth shift stays, and so do most of the large differences (the second and
# third columns). With a real INS the attitude error, not the geometry, sets the residual: the
# horizontal distance $r\cos e$ is off by $r \sin e\,\delta e$, 3 mm for a 0.1° error at 5° of
# tilt and 20 m.
#
# ## Checking the 3D caster against Open3D
#
# The scans above come from `cast_rays_3d`, a vectorised NumPy caster against bounded planes.
# Open3D's `RaycastingScene` (Embree, float32) casts the same rays against the same room as a
# triangle mesh. Random poses anywhere in the free horseshoe, at roll and pitch up to 10° and any
# yaw, each cast a full 720-beam scan; a few poses outside the building add rays that miss it.
# As in the package's cross-check test (`tests/test_open3d_crosscheck.py`), our caster casts the
# rays as Open3D receives them, rounded to float32 (`float32_rays`), so that the comparison
# measures the casters and not the rounding of the rays.

# %%
angles = ld_oem.beam_angles()
n_inside = 24 if QUICK else OPEN3D_POSES_INSIDE
n_outside = 6 if QUICK else OPEN3D_POSES_OUTSIDE
repeats = 20 if QUICK else TIMING_REPEATS


def room_positions(n, margin=0.2):
    """Random positions in the free horseshoe of the room (not in the office), metres."""
    out = np.empty((0, 3))
    while len(out) < n:
        p = rng.uniform([margin] * 3, [21 - margin, 15 - margin, 3 - margin], (n, 3))
        in_office = (p[:, 0] > 7 - margin) & (p[:, 0] < 14 + margin) & (p[:, 1] < 8 + margin)
        out = np.concatenate([out, p[~in_office]])
    return out[:n]


positions = np.concatenate(
    [room_positions(n_inside), rng.uniform([-25, -30, 0.2], [-1, 45, 2.8], (n_outside, 3))]
)
attitudes = np.column_stack(
    [
        rng.uniform(-10 * DEG, 10 * DEG, (len(positions), 2)),
        rng.uniform(-np.pi, np.pi, len(positions)),
    ]
)
origins = np.repeat(positions, angles.size, axis=0)
directions = beam_directions(attitudes, angles).reshape(-1, 3)
inside = np.arange(len(origins)) < n_inside * angles.size

ant_open3d = scene_to_open3d(ant3d)
theirs = cast_rays_open3d(ant_open3d, origins, directions)
ours = cast_rays_3d(ant3d, *float32_rays(ant_open3d, origins, directions))
both_hit = np.isfinite(ours) & np.isfinite(theirs)
difference = np.zeros(len(ours))
difference[both_hit] = np.abs(ours[both_hit] - theirs[both_hit])
no_hit_agree = np.isinf(ours) == np.isinf(theirs)


def median_ms(cast, repeat):
    """Median wall-clock time of `cast()`, milliseconds."""
    cast()  # warm up
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        cast()
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


scan_origin, scan_directions = positions[0], beam_directions(attitudes[0], angles)
ours_ms = median_ms(lambda: cast_rays_3d(ant3d, scan_origin, scan_directions), repeats)
open3d_ms = median_ms(lambda: cast_rays_open3d(ant_open3d, scan_origin, scan_directions), repeats)
results["open3d"] = {
    "rays": len(origins),
    "rays_inside": int(inside.sum()),
    "max_difference_m": float(difference[inside].max()),
    "max_difference_outside_m": float(difference[~inside].max()),
    "longest_hit_m": float(ours[both_hit].max()),
    "no_hit_rays": int(np.isinf(theirs).sum()),
    "no_hit_agreement": float(no_hit_agree.mean()),
    "ours_ms": ours_ms,
    "open3d_ms": open3d_ms,
    "ratio": ours_ms / open3d_ms,
    "timing_repeats": repeats,
}
o3 = results["open3d"]
pd.DataFrame(
    {
        "rays cast (inside the room)": f"{o3['rays']:,} ({o3['rays_inside']:,})",
        "max |ours − Open3D|, rays from inside the room": f"{o3['max_difference_m']:.2g} m",
        "max |ours − Open3D|, rays from outside (up to "
        f"{o3['longest_hit_m']:.0f} m)": f"{o3['max_difference_outside_m']:.2g} m",
        "rays that hit nothing (Open3D)": f"{o3['no_hit_rays']:,}",
        "agreement on which rays hit nothing": f"{100 * o3['no_hit_agreement']:.1f} %",
        "one 720-beam scan, ours (median)": f"{o3['ours_ms']:.3f} ms",
        "one 720-beam scan, Open3D (median)": f"{o3['open3d_ms']:.3f} ms",
        "ratio ours / Open3D": f"{o3['ratio']:.2f}",
    },
    index=["value"],
).T

# %% [markdown]
# The two casters agree to a few micrometres on every ray from inside the room — Open3D's float32
# arithmetic, about $2\times10^{-7}$ of the range, is all that separates them — and on exactly
# which rays miss the building. Rays from outside run 100 m and more, where float32
# arithmetic alone allows a few times $10^{-5}$ m. Either casts a single scan in a small
# fraction of a millisecond; ours shares the one origin of a scan across its 720 beams, Open3D
# may use every core (the timings are medians of repeats on this machine and vary from run to
# run).
#
# ## Thesis vs ours

# %%
p = profiles
comparison = pd.DataFrame(
    [
        [
            "body frame",
            "x nose, y right wing, z down (drawn); nav ENU",
            "x forward, y left, z up; nav ENU",
            "ours is the drawn frame turned 180° about x, so pitch and yaw change sign; it makes "
            "eq 3.4 at zero attitude the identity onto ENU and yaw the 2D heading",
        ],
        [
            "DCM body → nav (eq 3.4)",
            "Rz(ψ) Ry(θ) Rx(φ) written out",
            "the same matrix; checked against SciPy's composition to 1e-15",
            "same",
        ],
        [
            "Fig 3.10: 10 cm at 2° of pitch",
            "9.99 cm horizontal, 0.35 cm vertical",
            f"{results['fig3_10']['horizontal_cm']:.3f} cm, "
            f"{results['fig3_10']['vertical_cm']:.3f} cm",
            "same",
        ],
        [
            "worst range change from tilt (eq 3.7)",
            "about 10 cm in the assumed room",
            ", ".join(f"{v['worst_stretch_cm']:.1f}" for v in p.values()) + " cm (Profiles 1–4)",
            "measured along our profiles instead of estimated: the worst beams point along the "
            "8° braking pitch at walls 12–13 m away",
        ],
        [
            "3D − 2D range, beam by beam",
            "not discussed",
            f"p99 {min(v['p99_range_change_cm'] for v in p.values()):.1f}–"
            f"{max(v['p99_range_change_cm'] for v in p.values()):.1f} cm; worst "
            f"{p['profile1']['worst_range_change_cm']:.0f} cm (Profile 1), metres in the hallway",
            "a tilted beam's horizontal direction also shifts (≤ 0.3°), which moves beams at "
            "glancing incidence far more than the stretch of eq 3.7",
        ],
        [
            "beams ending on floor or ceiling",
            "not discussed",
            f"{100 * p['profile1']['floor_ceiling_share']:.2f} % (Profile 1) – "
            f"{100 * p['profile3']['floor_ceiling_share']:.2f} % (Profile 3)",
            "tilted beams down the 100 m hallway reach the floor or ceiling after about 40 m",
        ],
        [
            "levelling with roll and pitch",
            "'can significantly reduce' the effect",
            f"residual ≤ {max(v['worst_after_leveling_cm'] for v in p.values()):.0e} cm",
            "exact against vertical walls when the attitude is known; a real INS's attitude "
            "error would set the residual",
        ],
        [
            "profiles: duration and attitude",
            "44 s; attitude < 5°, aggressive up to about 10°",
            f"44 s, {p['profile1']['path_length_m']:.1f} m; max tilt "
            f"{p['profile1']['max_tilt_deg']:.1f}°, 95 % of the time < "
            f"{p['profile1']['p95_tilt_deg']:.1f}°",
            "our own command files made to the thesis's description (its inputs are not "
            "published), flown by our quadrotor model",
        ],
        [
            "Profiles 3 and 4",
            "Profiles 1 and 2 shifted 3 m in x, into the hallway",
            "the same commands from a start 3 m east; identical attitudes, min clearance "
            f"{p['profile3']['min_clearance_m']:.2f} m",
            "same",
        ],
        [
            "beam–plane intersection",
            "MATLAB geom3d toolbox",
            f"NumPy caster; agrees with Open3D within {o3['max_difference_m']:.0e} m",
            "a different implementation, cross-checked against an independent one",
        ],
    ],
    columns=["quantity", "thesis", "ours", "difference"],
)
comparison

# %%
stretch = [v["worst_stretch_cm"] for v in p.values()]
results["reproduction"] = [
    reproduction_row(
        "Fig 3.6–3.7, eq 3.4–3.5",
        "body and navigation frames, the body-to-nav DCM",
        "x nose, y right, z down; ENU; Rz·Ry·Rx",
        "x forward, y left, z up; ENU; the same Rz·Ry·Rx, equal to SciPy's to "
        f"{results['dcm_example']['max_difference_from_scipy']:.0e}",
        "reproduced",
        "our body frame is the drawn one turned 180° about x, so that zero attitude maps onto ENU",
    ),
    reproduction_row(
        "eq 3.6",
        "2D DCM from the body translation to the navigation frame",
        "rotation by the heading",
        "frames.rotation_2d, tested against hand-worked rotations",
        "reproduced",
    ),
    reproduction_row(
        "Fig 3.10",
        "10 cm of travel at 2° of pitch",
        "9.99 cm in x, 0.35 cm in z",
        f"{results['fig3_10']['horizontal_cm']:.2f} cm, {results['fig3_10']['vertical_cm']:.2f} cm",
        "reproduced",
    ),
    reproduction_row(
        "Fig 3.11, eq 3.7",
        "worst distance stretch under tilt in the room",
        "about 10 cm at ≤ 5–10°",
        f"{min(stretch):.1f}–{max(stretch):.1f} cm along Profiles 1–4",
        "reproduced",
        "measured beam by beam along our profiles rather than estimated",
    ),
    reproduction_row(
        "Fig 4.1–4.2",
        "Profiles 1–4: 44 s flights, attitude",
        "44 s; attitude < 5°, aggressive up to 10°",
        f"{p['profile1']['duration_s']:.0f} s, max tilt {p['profile1']['max_tilt_deg']:.1f}°, "
        f"95 % of the time < {p['profile1']['p95_tilt_deg']:.1f}°",
        "stand-in",
        "the thesis's command inputs are not published: our command files are made to its "
        "description and flown by our non-linear quadrotor model",
    ),
]
write_results(RESULTS_DIR, "02_frames_and_flight", results)

# %% [markdown]
# ## Recap
#
# * Body frame x forward, y left, z up and the ENU navigation frame make eq 3.4,
#   $C^n_b = R_z(\psi) R_y(\theta) R_x(\phi)$, the identity at zero attitude and yaw the 2D
#   heading; the thesis's drawn frame (y right, z down) differs by a half turn about x, which
#   flips the signs of pitch and yaw.
# * Eq 3.5 places a beam's end point in the navigation frame; at 5° of roll and 3° of pitch a
#   beam 4 m out to the front left already ends 20 cm above the scanner.
# * The small-angle argument of Fig 3.10 holds for the *motion*: 10 cm at 2° is 9.99 cm
#   horizontally; ignoring roll and pitch in eq 3.6 costs less than 2 % even at 10°.
# * Along our Profiles 1–4 (44 s, tilt 95 % of the time below 3.9°, up to 8° when braking)
#   eq 3.7's stretch reaches about 10 cm (up to 12 cm), the thesis's "about 10 cm"; beam by
#   beam, a tilted scan also shifts each beam's direction, which moves glancing beams by far
#   more, and a few beams end on the floor or ceiling.
# * Levelling each beam with the true roll and pitch removes both effects exactly against
#   vertical walls.
# * Our 3D caster agrees with Open3D within micrometres, on the same rays, and is about as fast
#   for a single scan.
