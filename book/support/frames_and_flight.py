"""Chapter 2 (frames, tilt and flight): the figures, tables and beam-by-beam comparisons only that
chapter needs.

The chapter states each experiment in a few lines; the drawing of the frames and the profiles,
the flying of the 3D and 2D scanners along a profile and their comparison beam by beam, the
Open3D cross-check and the tables are here.
"""

from __future__ import annotations

import math
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ladar_core.evaluation.results import reproduction_row
from ladar_core.frames import nav_from_body_dcm, wrap_angle
from ladar_core.plotting import plot_scene
from ladar_core.prep.levelling import level_scan, tilted_range
from ladar_core.sim.open3d_support import cast_rays_open3d, float32_rays, scene_to_open3d
from ladar_core.sim.raycast import cast_rays
from ladar_core.sim.raycast3d import beam_directions, cast_rays_3d
from ladar_core.sim.simulate import simulate_run, simulate_run_3d
from ladar_core.vehicle import PROFILE_NAMES

__all__ = [
    "PROFILE_COLUMNS",
    "attitude_facts",
    "compare_beams",
    "comparison_table",
    "dcm_table",
    "eq37_rows",
    "eq37_table",
    "levelling_table",
    "median_ms",
    "nearest_wall",
    "open3d_check",
    "open3d_table",
    "plot_frames",
    "plot_profile1",
    "plot_profiles_from_above",
    "plot_tilt_effects",
    "plot_tilt_stretch",
    "profile_record",
    "reproduction_rows",
    "small_angle_table",
    "tilt_effects",
    "tilt_table",
    "worst_stretch_facts",
]

DEG = math.pi / 180.0
RGB = ("tab:red", "tab:green", "tab:blue")
PROFILE_COLUMNS = [
    "duration_s",
    "path_length_m",
    "max_roll_deg",
    "max_pitch_deg",
    "max_tilt_deg",
    "p95_tilt_deg",
    "max_speed_mps",
    "min_clearance_m",
]
"""The columns of :func:`ladar_core.vehicle.flight_summary` the chapter tabulates and keeps."""


def _draw_axes(ax, origin, dcm, labels, length=1.0):
    """Three arrows from `origin` along the columns of `dcm`, labelled at their tips."""
    for k in range(3):
        tip = origin + length * dcm[:, k]
        ax.quiver(*origin, *(length * dcm[:, k]), color=RGB[k], arrow_length_ratio=0.12)
        ax.text(*(tip + 0.1 * dcm[:, k]), labels[k], color=RGB[k], fontsize=9)


def _ring(centre, dcm, radius, points):
    """Points of a circle of `radius` about `centre` in the plane of the first two columns."""
    angle = np.linspace(0, 2 * np.pi, points)
    return centre + radius * (
        np.outer(np.cos(angle), dcm[:, 0]) + np.outer(np.sin(angle), dcm[:, 1])
    )


def plot_frames(body_origin, attitude):
    """Fig 3.6–3.7: the navigation frame, the body frame at `attitude` (roll, pitch, yaw in
    radians) with the thesis's drawn y and z axes, the rotor arms and the scan plane."""
    body_origin = np.asarray(body_origin, dtype=float)
    dcm = nav_from_body_dcm(*attitude)
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(projection="3d")
    _draw_axes(ax, np.zeros(3), np.eye(3), ("E (nav x)", "N (nav y)", "U (nav z)"), 1.2)
    _draw_axes(ax, body_origin, dcm, ("$x_b$ forward", "$y_b$ left", "$z_b$ up"), 1.1)
    thesis_axes = dcm @ np.diag([1.0, -1.0, -1.0])  # the thesis's drawn y (right) and z (down)
    for k, label in ((1, "thesis $y_b$ (right)"), (2, "thesis $z_b$ (down)")):
        tip = body_origin + 1.1 * thesis_axes[:, k]
        ax.plot(*np.column_stack([body_origin, tip]), "--", color="0.45", linewidth=1.2)
        ax.text(*(tip + 0.1 * thesis_axes[:, k]), label, color="0.35", fontsize=8)
    ax.plot(*np.column_stack([np.zeros(3), body_origin]), ":", color="k", linewidth=1)
    ax.text(*(0.6 * body_origin), "  $X_{b0}$", fontsize=9)
    for arm in body_origin + 0.35 * np.array([dcm[:, 0], dcm[:, 1], -dcm[:, 0], -dcm[:, 1]]):
        ax.plot(*np.column_stack([body_origin, arm]), color="k", linewidth=2)
        ax.plot(*_ring(arm, dcm, 0.12, 40).T, color="k", linewidth=0.8)
    plane = _ring(body_origin, dcm, 1.6, 73)
    ax.plot(*plane.T, color="tab:orange", linewidth=1, label="scan plane (body x-y), 1.6 m")
    level = _ring(body_origin, np.eye(3), 1.6, 73)
    ax.plot(*level.T, color="tab:orange", linewidth=0.8, linestyle=":", label="level scan plane")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_zlabel("Up (m)")
    ax.set(xlim=(-0.2, 4.2), ylim=(-0.2, 3.8), zlim=(0.0, 3.0))
    ax.set_box_aspect((4.4, 4.0, 3.0))
    ax.view_init(elev=20, azim=-115)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.92))
    return fig


def dcm_table(dcm) -> pd.DataFrame:
    """A body-to-navigation DCM with its rows and columns named, five decimals."""
    return pd.DataFrame(
        dcm,
        index=["East", "North", "Up"],
        columns=["body x (forward)", "body y (left)", "body z (up)"],
    ).round(5)


def small_angle_table(travel_cm: float, pitches_deg) -> pd.DataFrame:
    """Fig 3.10 for several pitches: the horizontal and vertical parts of a travel, and the
    horizontal error of eq 3.6, which ignores the pitch."""
    rows = []
    for angle_deg in pitches_deg:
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
    return pd.DataFrame(rows)


def plot_tilt_stretch(distances, max_tilt_deg=10.0):
    """Fig 3.11: eq 3.7's range stretch against tilt for walls at several distances."""
    tilts_deg = np.linspace(0.0, max_tilt_deg, 101)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for distance in distances:
        change_cm = 100 * (tilted_range(distance, tilts_deg * DEG) - distance)
        ax.plot(tilts_deg, change_cm, label=f"wall at {distance:g} m")
    ax.axhline(10.0, color="k", linestyle="--", linewidth=1, label="thesis: about 10 cm worst case")
    ax.axvspan(0, 5, color="tab:green", alpha=0.07, label="typical attitude (< 5°)")
    ax.set(yscale="log", ylim=(0.01, 100), xlim=(0, max_tilt_deg))
    ax.set_xlabel("tilt of the beam out of the horizontal θ (deg)")
    ax.set_ylabel("measured − true distance (cm)")
    ax.legend(loc="lower right", ncols=2, fontsize=8)
    return fig


def eq37_rows(distances, tilts_deg) -> list[dict]:
    """Eq 3.7 for every distance and tilt: the measured range and its change (cm)."""
    return [
        {
            "distance_m": distance,
            "tilt_deg": tilt,
            "measured_m": tilted_range(distance, tilt * DEG),
            "change_cm": 100 * (tilted_range(distance, tilt * DEG) - distance),
        }
        for distance in distances
        for tilt in tilts_deg
    ]


def eq37_table(rows) -> pd.DataFrame:
    """:func:`eq37_rows` as distance × tilt, the change in cm."""
    table = pd.DataFrame(rows).pivot(index="distance_m", columns="tilt_deg", values="change_cm")
    table.columns = [f"change at {t:g}° (cm)" for t in table.columns]
    return table.round(2)


def attitude_facts(flight) -> dict:
    """When and how hard a flight pitches most, its largest roll or pitch more than a second
    away from that instant (degrees), and the lag (s) of the achieved pitch behind the command
    that best lines them up (up to 1 s)."""
    t = flight.times
    commanded = np.degrees(flight.commanded_attitudes()[:, 1])
    achieved = np.degrees(flight.trajectory.attitudes[:, :2])
    peak = int(np.argmax(np.abs(achieved[:, 1])))
    away = np.abs(t - t[peak]) > 1.0
    step = float(np.median(np.diff(t)))
    shifts = np.arange(round(1.0 / step) + 1)
    misfit = [np.mean((achieved[s:, 1] - commanded[: len(t) - s]) ** 2) for s in shifts]
    return {
        "peak_pitch_time_s": float(t[peak]),
        "peak_pitch_deg": float(abs(achieved[peak, 1])),
        "other_max_deg": float(np.abs(achieved[away]).max()),
        "lag_s": float(shifts[int(np.argmin(misfit))] * step),
    }


def plot_profile1(flight, scene):
    """Fig 4.1: a flight's 3D path with a marker every second, and its commanded and achieved
    roll, pitch and yaw."""
    commanded = np.degrees(flight.commanded_attitudes())
    achieved = np.degrees(np.column_stack([flight.trajectory.attitudes[:, :2], flight.yaw]))
    t, xyz = flight.times, flight.trajectory.positions
    fig = plt.figure(figsize=(12, 6.5))
    grid = fig.add_gridspec(3, 2, width_ratios=[1.35, 1], wspace=0.45)
    ax3d = fig.add_subplot(grid[:, 0], projection="3d")
    walls = scene.segments
    in_view = ~(np.all(walls[..., 1] > 15, axis=1) | np.all(walls[..., 1] < 0, axis=1))
    for (x0, y0), (x1, y1) in walls[in_view]:  # the walls' feet on the floor, clipped to the room
        ax3d.plot([x0, x1], np.clip([y0, y1], 0, 15), [0, 0], color="0.4", linewidth=1)
    every_second = np.searchsorted(t, np.arange(0, t[-1] + 1e-9, 1.0))
    ax3d.plot(*xyz.T, color="tab:blue", linewidth=1, label="flight trajectory")
    ax3d.plot(*xyz[every_second].T, ".", color="tab:blue", markersize=4, label="1 s interval")
    ax3d.plot(*xyz[0], "go", label="start")
    ax3d.plot(*xyz[-1], "rs", label="end")
    ax3d.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
    ax3d.set(xlim=(-0.5, 24), ylim=(-0.5, 15.5), zlim=(0, 3))
    ax3d.set_box_aspect((24, 15, 6))  # heights drawn at twice the horizontal scale
    ax3d.view_init(elev=35, azim=-70)
    ax3d.legend(loc="upper left", fontsize=8)
    ax3d.set_title("(a) flight trajectory")
    for k, label in enumerate(["roll (deg)", "pitch (deg)", "yaw (deg)"]):
        ax = fig.add_subplot(grid[k, 1])
        ax.plot(t, commanded[:, k], color="tab:orange", linewidth=1, label="commanded angle")
        ax.plot(t, achieved[:, k], color="tab:blue", linewidth=1, label="vehicle attitude")
        ax.set_ylabel(label)
        ax.tick_params(labelbottom=k == 2)
        if k == 0:
            ax.set_title("(b) commanded and achieved attitude")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_xlabel("time (s)")
    return fig


def plot_profiles_from_above(flights, scene):
    """Fig 4.2: every profile's path from above in the room, one panel each."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True, sharey=True)
    for ax, name in zip(axes.ravel(), PROFILE_NAMES, strict=True):
        xy = flights[name].trajectory.positions[:, :2]
        plot_scene(scene, ax)
        ax.plot(*xy.T, color="tab:blue", linewidth=1.2, label="path")
        ax.plot(*xy[0], "go", label="start")
        ax.plot(*xy[-1], "rs", label="end")
        ax.set(xlim=(-1, 25), ylim=(-1, 16), title=name.replace("profile", "Profile "))
    axes[0, 0].legend(loc="lower left", bbox_to_anchor=(0.03, 0.1), fontsize=8)
    for ax in axes[0]:
        ax.set_xlabel("")
    for ax in axes[:, 1]:
        ax.set_ylabel("")
    return fig


def nearest_wall(scene, points) -> np.ndarray:
    """Index of the wall of `scene` nearest to each point (n, 2)."""
    start = scene.segments[:, 0]
    edge = scene.segments[:, 1] - start
    to_point = points[:, None, :] - start
    u = np.clip(np.sum(to_point * edge, -1) / np.sum(edge * edge, -1), 0.0, 1.0)
    return np.argmin(np.linalg.norm(to_point - u[..., None] * edge, axis=-1), axis=1)


def _wall_normals(scene) -> np.ndarray:
    edge = scene.segments[:, 1] - scene.segments[:, 0]
    normal = np.column_stack([edge[:, 1], -edge[:, 0]])
    return normal / np.linalg.norm(normal, axis=1, keepdims=True)


def compare_beams(scene, scene3d, scan3d, scan2d, trajectory) -> dict:
    """Beam-by-beam comparison of one tilted scan with the level scan from the same place.

    Only beams that end on the same wall in both scans are compared (arrays ``change``,
    ``stretch``, ``after_levelling``, ``ranges_only``, ``range``, ``incidence_deg``, metres or
    degrees); beams ending on the floor or ceiling or on another wall are counted.
    """
    positions, attitudes = trajectory.interpolate(scan3d.beam_times)
    directions = beam_directions(attitudes, scan3d.angles, per_beam=True)
    r3, r2 = scan3d.ranges, scan2d.ranges
    hit3, hit2 = np.isfinite(r3), np.isfinite(r2)
    end3 = positions + np.where(hit3, r3, 0.0)[:, None] * directions
    floor_ceiling = hit3 & (
        (end3[:, 2] < scene3d.floor + 1e-6) | (end3[:, 2] > scene3d.ceiling - 1e-6)
    )
    heading = attitudes[:, 2] + scan2d.angles
    level_direction = np.column_stack([np.cos(heading), np.sin(heading)])
    end2 = positions[:, :2] + np.where(hit2, r2, 0.0)[:, None] * level_direction
    walls = hit3 & hit2 & ~floor_ceiling
    wall = nearest_wall(scene, end2)
    same = walls & (nearest_wall(scene, end3[:, :2]) == wall)
    # eq 3.7 per beam: the slant range minus the horizontal distance to the same point
    stretch = r3 * (1.0 - np.hypot(directions[:, 0], directions[:, 1]))
    # levelling with the true per-beam roll and pitch, compared with the level scanner's range
    # in the direction the levelled beam says it went
    levelled = level_scan(scan3d, attitudes[:, 0], attitudes[:, 1])
    level_truth = cast_rays(scene, positions[:, :2], attitudes[:, 2] + levelled.angles)
    cosine = np.abs(np.sum(level_direction * _wall_normals(scene)[wall], axis=1))
    return {
        "change": (r3 - np.where(hit2, r2, 0.0))[same],
        "stretch": stretch[same],
        "after_levelling": np.abs(levelled.ranges - level_truth)[same],
        "ranges_only": np.abs(levelled.ranges - np.where(hit2, r2, 0.0))[same],
        "range": r2[same],
        "incidence_deg": np.degrees(np.arccos(cosine))[same],
        "azimuth_shift_deg": np.degrees(np.abs(wrap_angle(levelled.angles - scan3d.angles))),
        "beams": len(r3),
        "floor_ceiling": int(floor_ceiling.sum()),
        "other_wall": int((walls & ~same).sum()),
        "time": scan3d.time,
    }


def tilt_effects(flight, scene, scene3d, sensor, rate: float) -> dict:
    """Fly the 3D scanner (tilted, in `scene3d`) and the level 2D one (in `scene`) along a
    flight, noise-free, and compare every pair of scans beam by beam (:func:`compare_beams`);
    the beams' arrays concatenated, the counts summed, each scan's time and worst stretch."""
    trajectory = flight.trajectory
    run3d = simulate_run_3d(scene3d, trajectory, sensor, rate=rate, noise_sigma=0.0)
    run2d = simulate_run(scene, trajectory.to_2d(), sensor, rate=rate, noise_sigma=0.0)
    per_scan = [
        compare_beams(scene, scene3d, s3, s2, trajectory)
        for s3, s2 in zip(run3d.scans, run2d.scans, strict=True)
    ]
    keys = ("change", "stretch", "after_levelling", "ranges_only", "range", "incidence_deg")
    merged = {key: np.concatenate([s[key] for s in per_scan]) for key in keys}
    merged["azimuth_shift_deg"] = np.concatenate([s["azimuth_shift_deg"] for s in per_scan])
    merged["scan_times"] = np.array([s["time"] for s in per_scan])
    merged["scan_worst_stretch"] = np.array([s["stretch"].max() for s in per_scan])
    for key in ("beams", "floor_ceiling", "other_wall"):
        merged[key] = sum(s[key] for s in per_scan)
    merged["scans"] = len(per_scan)
    return merged


def profile_record(summary: dict, e: dict) -> dict:
    """What the chapter keeps of a profile: its flight summary's :data:`PROFILE_COLUMNS` and the
    tilt effects of :func:`tilt_effects` (cm, shares of beams, degrees)."""
    change = np.abs(e["change"])
    worst = int(np.argmax(change))
    return {
        **{key: summary[key] for key in PROFILE_COLUMNS},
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


def worst_stretch_facts(effects: dict) -> dict:
    """Over all profiles: the least and greatest range (m) of the beam stretched most in each,
    and the time (s) of the scan with the worst stretch of Profile 1."""
    ranges = [float(e["range"][np.argmax(e["stretch"])]) for e in effects.values()]
    p1 = effects["profile1"]
    return {
        "worst_stretch_range_min_m": min(ranges),
        "worst_stretch_range_max_m": max(ranges),
        "worst_stretch_time_s": float(p1["scan_times"][np.argmax(p1["scan_worst_stretch"])]),
    }


def tilt_table(profiles: dict):
    """The tilt effects of every profile (styled, three significant digits)."""
    columns = {
        "worst_stretch_cm": "worst stretch, eq 3.7 (cm)",
        "p99_stretch_cm": "p99 stretch (cm)",
        "p99_range_change_cm": "p99 |3D − 2D| (cm)",
        "worst_range_change_cm": "worst |3D − 2D| (cm)",
        "worst_range_change_at_range_m": "… at range (m)",
        "worst_range_change_incidence_deg": "… at incidence (deg)",
        "share_over_10cm": "share |3D − 2D| > 10 cm",
        "other_wall_share": "share on another wall",
        "floor_ceiling_share": "share on floor/ceiling",
    }
    table = pd.DataFrame(profiles).T[list(columns)].rename(columns=columns)
    return table.style.format("{:.3g}")


def plot_tilt_effects(effects: dict):
    """(a) each scan's worst stretch along the flights; (b) the histogram of 3D − 2D ranges,
    beam by beam, for Profiles 1 and 3."""
    fig, (ax_time, ax_hist) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, e in effects.items():
        label = name.replace("profile", "Profile ")
        ax_time.plot(e["scan_times"], 100 * e["scan_worst_stretch"], linewidth=1, label=label)
    ax_time.axhline(10.0, color="k", linestyle="--", linewidth=1, label="thesis: about 10 cm")
    ax_time.set(xlabel="time (s)", ylabel="worst stretch in the scan (cm)")
    ax_time.set_title("(a) eq 3.7 along the flights, per scan")
    ax_time.legend(loc="center left", bbox_to_anchor=(0.0, 0.6), fontsize=8)
    bins = np.linspace(-30, 30, 121)
    for name in ("profile1", "profile3"):
        change_cm = np.clip(100 * effects[name]["change"], bins[0], bins[-1])
        ax_hist.hist(change_cm, bins, histtype="step", label=name.replace("profile", "Profile "))
    ax_hist.set_yscale("log")
    ax_hist.set(xlabel="3D range − 2D range, same beam (cm; clipped at ±30)", ylabel="beams")
    ax_hist.set_title("(b) what a 2D matcher sees, beam by beam")
    ax_hist.legend(loc="upper left", fontsize=8)
    return fig


def levelling_table(profiles: dict):
    """Before and after levelling each beam with the true roll and pitch (styled)."""
    return pd.DataFrame(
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
    ).T.style.format("{:.3g}")


def open3d_check(scene3d, positions, attitudes, angles, inside: int) -> dict:
    """Cast a full scan from every pose with our caster and with Open3D's, on the same float32
    rays; the first `inside` poses are inside the room. The agreement, without timings."""
    origins = np.repeat(positions, angles.size, axis=0)
    directions = beam_directions(attitudes, angles).reshape(-1, 3)
    is_inside = np.arange(len(origins)) < inside * angles.size
    mesh = scene_to_open3d(scene3d)
    theirs = cast_rays_open3d(mesh, origins, directions)
    ours = cast_rays_3d(scene3d, *float32_rays(mesh, origins, directions))
    both_hit = np.isfinite(ours) & np.isfinite(theirs)
    difference = np.zeros(len(ours))
    difference[both_hit] = np.abs(ours[both_hit] - theirs[both_hit])
    return {
        "rays": len(origins),
        "rays_inside": int(is_inside.sum()),
        "max_difference_m": float(difference[is_inside].max()),
        "max_difference_outside_m": float(difference[~is_inside].max()),
        "longest_hit_m": float(ours[both_hit].max()),
        "no_hit_rays": int(np.isinf(theirs).sum()),
        "no_hit_agreement": float((np.isinf(ours) == np.isinf(theirs)).mean()),
    }


def median_ms(cast, repeat: int) -> float:
    """Median wall-clock time of `cast()` over `repeat` calls after one warm-up, milliseconds."""
    cast()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        cast()
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def open3d_table(o3: dict) -> pd.DataFrame:
    """The Open3D cross-check as one column of formatted values."""
    return pd.DataFrame(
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


def comparison_table(results: dict, facts: dict) -> pd.DataFrame:
    """Thesis against ours for the chapter's quantities; `facts` from
    :func:`worst_stretch_facts`."""
    p, o3, fig310 = results["profiles"], results["open3d"], results["fig3_10"]
    shift = max(v["max_azimuth_shift_deg"] for v in p.values())
    near, far = facts["worst_stretch_range_min_m"], facts["worst_stretch_range_max_m"]
    p99 = [v["p99_range_change_cm"] for v in p.values()]
    rows = [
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
            f"{fig310['horizontal_cm']:.3f} cm, {fig310['vertical_cm']:.3f} cm",
            "same",
        ],
        [
            "worst range change from tilt (eq 3.7)",
            "about 10 cm in the assumed room",
            ", ".join(f"{v['worst_stretch_cm']:.1f}" for v in p.values()) + " cm (Profiles 1–4)",
            "measured along our profiles instead of estimated: the worst beams point along the "
            f"{p['profile1']['max_tilt_deg']:.0f}° braking pitch at walls {near:.0f}–{far:.0f} m "
            "away",
        ],
        [
            "3D − 2D range, beam by beam",
            "not discussed",
            f"p99 {min(p99):.1f}–{max(p99):.1f} cm; worst "
            f"{p['profile1']['worst_range_change_cm']:.0f} cm (Profile 1), metres in the hallway",
            f"a tilted beam's horizontal direction also shifts (≤ {shift:.1f}°), which moves "
            "beams at glancing incidence far more than the stretch of eq 3.7",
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
    ]
    return pd.DataFrame(rows, columns=["quantity", "thesis", "ours", "difference"])


def reproduction_rows(results: dict) -> list[dict]:
    """The chapter's rows of the book's reproduction table."""
    p, fig310 = results["profiles"], results["fig3_10"]
    stretch = [v["worst_stretch_cm"] for v in p.values()]
    scipy_difference = results["dcm_example"]["max_difference_from_scipy"]
    return [
        reproduction_row(
            "Fig 3.6–3.7, eq 3.4–3.5",
            "body and navigation frames, the body-to-nav DCM",
            "x nose, y right, z down; ENU; Rz·Ry·Rx",
            f"x forward, y left, z up; ENU; the same Rz·Ry·Rx, equal to SciPy's to "
            f"{scipy_difference:.0e}",
            "reproduced",
            "our body frame is the drawn one turned 180° about x, so that zero attitude maps "
            "onto ENU",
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
            f"{fig310['horizontal_cm']:.2f} cm, {fig310['vertical_cm']:.2f} cm",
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
