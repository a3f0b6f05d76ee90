"""Figure helpers for the book and the ``ladar`` command: each draws on axes and returns them.

Nothing here changes matplotlib's global state on import; :func:`use_book_style` does, when a
chapter asks for it.
"""

from __future__ import annotations

import math

import numpy as np

from .frames import rotation_2d, transform_points, wrap_angle
from .matchers.diagnostics import HistogramDiagnostics, ThesisDiagnostics
from .scan import Scan
from .sim.scene import Scene2D

__all__ = [
    "BOOK_STYLE",
    "MAP_POINTS",
    "centred_correlation",
    "map_points",
    "map_stride",
    "plot_correlation",
    "plot_error_bands",
    "plot_histogram_pair",
    "plot_path",
    "plot_range_statistics",
    "plot_relation_errors",
    "plot_run_against_truth",
    "plot_run_errors",
    "plot_scan",
    "plot_scan_map",
    "plot_scene",
    "plot_thesis_match",
    "use_book_style",
]

BOOK_STYLE = {
    "figure.figsize": (7.0, 4.5),
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.titlesize": "medium",
    "legend.frameon": False,
    "font.size": 10,
}


def use_book_style() -> None:
    """Apply the book's matplotlib style (call once at the top of a chapter)."""
    import matplotlib as mpl

    mpl.rcParams.update(BOOK_STYLE)


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def plot_scene(scene: Scene2D, ax=None, *, color="k", linewidth=1.5, label=None, **kwargs):
    """Draw the walls and circles of a scene.

    Parameters
    ----------
    scene : Scene2D
    ax : matplotlib.axes.Axes, optional
    color, linewidth, label, **kwargs
        Passed to the line collection.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle

    ax = _axes(ax)
    ax.add_collection(
        LineCollection(scene.segments, colors=color, linewidths=linewidth, label=label, **kwargs)
    )
    for cx, cy, r in scene.circles:
        ax.add_patch(Circle((cx, cy), r, fill=False, edgecolor=color, linewidth=linewidth))
    xmin, ymin, xmax, ymax = scene.bounds()
    pad = 0.03 * max(xmax - xmin, ymax - ymin)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def plot_scan(
    scan: Scan,
    vehicle_pose,
    ax=None,
    *,
    beams_every: int = 0,
    color="tab:blue",
    beam_color="tab:red",
    marker=".",
    markersize=3,
    label="scan points",
):
    """Draw a scan's points in the navigation frame, optionally with some of its beams.

    Parameters
    ----------
    scan : Scan
    vehicle_pose : array_like, shape (3,)
        Vehicle pose ``(x, y, psi)`` the scan was taken from (all beams at one pose).
    ax : matplotlib.axes.Axes, optional
    beams_every : int
        Draw every ``beams_every``-th beam (by beam index, those with a return) as a line from
        the scanner (0: none).

    Returns
    -------
    matplotlib.axes.Axes
    """
    from matplotlib.collections import LineCollection

    from .frames import compose

    ax = _axes(ax)
    sensor_in_world = compose(vehicle_pose, scan.sensor_pose)
    pts = transform_points(sensor_in_world, scan.points())
    if beams_every:
        every = (np.arange(len(scan)) % beams_every == 0)[scan.valid]
        origin = np.broadcast_to(sensor_in_world[:2], pts[every].shape)
        lines = np.stack([origin, pts[every]], axis=1)
        ax.add_collection(LineCollection(lines, colors=beam_color, linewidths=0.6, alpha=0.8))
    ax.plot(pts[:, 0], pts[:, 1], marker, color=color, markersize=markersize, label=label)
    ax.set_aspect("equal")
    return ax


def plot_range_statistics(mean, sigma, ax=None, *, label="", color="tab:blue"):
    """Per-beam mean range with a band of +-1 sigma (the form of Fig 3.5).

    Parameters
    ----------
    mean, sigma : array_like, shape (n,)
        Metres, per beam; NaN where a beam had no valid return.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    index = np.arange(len(mean))
    mean = np.asarray(mean)
    sigma = np.asarray(sigma)
    ax.plot(index, mean, color=color, linewidth=1.0, label=f"{label} mean".strip())
    ax.fill_between(
        index, mean - sigma, mean + sigma, color=color, alpha=0.3, label=f"{label} mean ± σ".strip()
    )
    ax.set_xlabel("measurement index")
    ax.set_ylabel("range (m)")
    return ax


def centred_correlation(curve, bin_width: float) -> tuple[np.ndarray, np.ndarray]:
    """A circular correlation curve as a function of shifts in ``[-n/2, n/2)`` bins.

    Parameters
    ----------
    curve : array_like, shape (n,)
        ``curve[k]`` is the correlation at a shift of ``k`` bins (modulo ``n``), as
        :func:`ladar_core.matchers.correlation.circular_correlation` returns it.
    bin_width : float
        Width of one bin in the unit the shifts are wanted in.

    Returns
    -------
    shifts : numpy.ndarray, shape (n,)
        Increasing, from ``-(n // 2) * bin_width``.
    values : numpy.ndarray, shape (n,)
        The curve at those shifts.
    """
    curve = np.asarray(curve)
    n = curve.size
    shift = np.arange(n) - n * (np.arange(n) >= n / 2)
    order = np.argsort(shift)
    return shift[order] * bin_width, curve[order]


def plot_histogram_pair(
    reference,
    current,
    bin_width: float,
    ax=None,
    *,
    labels=("scan 1", "scan 2 (drawn downwards)"),
    colors=("tab:blue", "tab:orange"),
    xlabel: str = "",
    ylabel: str = "points per bin",
):
    """Two histograms on one axes, the second drawn downwards (the thesis's pairs of panels).

    Parameters
    ----------
    reference, current : array_like, shape (n,)
        Counts per bin; bin ``k`` covers ``[k, k + 1) * bin_width``.
    bin_width : float
        In the unit of the x axis.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    reference, current = np.asarray(reference), np.asarray(current)
    centres = (np.arange(reference.size) + 0.5) * bin_width
    ax.plot(centres, reference, color=colors[0], linewidth=0.7, label=labels[0])
    ax.plot(centres, -current, color=colors[1], linewidth=0.7, label=labels[1])
    ax.set_xlim(0, reference.size * bin_width)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return ax


def plot_correlation(
    curve,
    bin_width: float,
    ax=None,
    *,
    normalise: bool = True,
    color="k",
    label=None,
    linewidth: float = 0.8,
    xlabel: str = "",
):
    """A circular correlation curve against the shift, centred on zero.

    Parameters
    ----------
    curve : array_like, shape (n,)
        Correlation at shifts of ``0 .. n - 1`` bins (modulo ``n``).
    bin_width : float
        In the unit of the x axis.
    normalise : bool
        Divide by the curve's maximum (to compare curves of different matchers).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    shifts, values = centred_correlation(curve, bin_width)
    if normalise:
        top = values.max()
        values = values / top if top > 0 else values
    ax.plot(shifts, values, color=color, linewidth=linewidth, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("correlation / its maximum" if normalise else "correlation (points²)")
    return ax


def plot_thesis_match(
    result,
    axes=None,
    *,
    truth=None,
    distance_bin: float = 0.01,
    overlay=None,
    overlay_label: str = "improved",
    translation_xlim_cm: float = 200.0,
):
    """The intermediate results of a thesis-exact match: each histogram pair and its correlation.

    Row 0: the angle histograms and the rotation correlation (steps 1-2, Fig 4.23); rows 1 and 2:
    the x and y histograms of the scans turned onto the main direction alpha, modulo the window,
    and their correlations (steps 6-9, Fig 4.24-4.25). Correlations are drawn divided by their
    maximum; the value found is a dashed red line, the truth (if given) a dotted green one.

    Parameters
    ----------
    result : MatchResult
        From :class:`~ladar_core.matchers.ThesisHistogramMatcher`; a match that failed part way
        (tied maxima) draws the steps it reached and says which one failed.
    axes : array of matplotlib.axes.Axes, shape (3, 2), optional
        By default a new 12 x 9 inch figure.
    truth : array_like, shape (3,), optional
        The true ``reference_from_current`` motion (m, m, rad).
    distance_bin : float
        The matcher's distance bin, metres (the thesis's 1 cm).
    overlay : MatchResult, optional
        A :class:`~ladar_core.matchers.HistogramMatcher` result whose rotation correlation, and
        (when its main direction is within 5 deg of the thesis-exact one) translation
        correlations, are drawn over the thesis-exact curves.
    overlay_label : str
    translation_xlim_cm : float
        Half-width of the translation correlation panels, centimetres.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes, shape (3, 2)

    Raises
    ------
    ValueError
        When ``result`` has no :class:`~ladar_core.matchers.ThesisDiagnostics`, or ``overlay``
        (if given) diagnostics that are not :class:`~ladar_core.matchers.HistogramDiagnostics`
        (an overlay that failed before the matcher's work, with none, draws nothing).
    """
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(3, 2, figsize=(12, 9), width_ratios=[1.2, 1])
    axes = np.asarray(axes).reshape(3, 2)
    d = result.diagnostics
    if not isinstance(d, ThesisDiagnostics):
        raise ValueError(
            f"Expected a thesis-exact match (ThesisDiagnostics), got diagnostics {type(d).__name__}"
        )
    angle_bin = math.degrees(d.angle_bin)
    other = None if overlay is None else overlay.diagnostics
    if other is not None and not isinstance(other, HistogramDiagnostics):
        raise ValueError(
            "Expected an overlay from the histogram matcher (HistogramDiagnostics), got "
            f"diagnostics {type(other).__name__}"
        )
    alpha = d.alpha
    same_axes = (
        alpha is not None
        and other is not None
        and other.alpha is not None
        and abs(wrap_angle(other.alpha - alpha)) < math.radians(5.0)
    )
    truth = None if truth is None else np.asarray(truth, dtype=float)
    truth_aligned = None
    if truth is not None and alpha is not None:
        truth_aligned = 100.0 * (rotation_2d(-alpha) @ truth[:2])

    def marks(ax, found, true):
        if found is not None:
            ax.axvline(found, color="tab:red", linestyle="--", linewidth=1.0, label="found")
        if true is not None:
            ax.axvline(true, color="tab:green", linestyle=":", linewidth=1.5, label="truth")
        ax.legend(loc="upper right", fontsize=7)

    h1, h2 = d.angle_histograms
    plot_histogram_pair(
        h1, h2, angle_bin, axes[0, 0], xlabel="segment angle (deg)", ylabel="points per bin"
    )
    axes[0, 0].set_title(f"angle histograms ({h1.size} bins of {angle_bin:g}°)")
    axes[0, 0].legend(loc="lower right", fontsize=7)
    ax = axes[0, 1]
    plot_correlation(d.rotation_correlation, angle_bin, ax, label="thesis-exact")
    if other is not None:
        plot_correlation(
            other.rotation_correlation,
            math.degrees(other.angle_bin),
            ax,
            color="tab:green",
            label=overlay_label,
        )
    theta = d.theta
    marks(
        ax,
        None if theta is None else math.degrees(theta),
        None if truth is None else math.degrees(wrap_angle(truth[2])),
    )
    ax.set_xlim(-180, 180)
    ax.set_xlabel("rotation of scan 2 (deg)")
    ax.set_title(
        "rotation correlation: "
        + (f"θ = {math.degrees(theta):.1f}°" if theta is not None else result.reason)
    )
    for row, (label, other_label) in enumerate((("x", "u"), ("y", "v")), start=1):
        ax_h, ax_c = axes[row]
        for ax in (ax_h, ax_c):
            ax.set_title("")
        histograms = getattr(d, f"{label}_histograms")
        if histograms is None:
            for ax in (ax_h, ax_c):
                ax.text(0.5, 0.5, "step not reached", ha="center", transform=ax.transAxes)
            ax_h.set_title(f"{label} histograms: {result.reason}")
            continue
        hr, hc = histograms
        plot_histogram_pair(
            hr,
            hc,
            100.0 * distance_bin,
            ax_h,
            xlabel=f"{label} of the aligned frame modulo {hr.size * distance_bin:g} m (cm)",
            ylabel="points per bin",
        )
        ax_h.set_title(f"{label} histograms (bins of {100 * distance_bin:g} cm)")
        ax_h.legend(loc="lower right", fontsize=7)
        plot_correlation(
            getattr(d, f"{label}_correlation"), 100.0 * distance_bin, ax_c, label="thesis-exact"
        )
        curve = getattr(other, f"{other_label}_correlation") if same_axes else None
        if curve is not None:
            plot_correlation(
                curve,
                100.0 * hr.size * distance_bin / curve.size,
                ax_c,
                color="tab:green",
                label=overlay_label,
            )
        aligned = d.aligned_translation
        found = None if aligned is None else 100.0 * aligned[row - 1]
        marks(ax_c, found, None if truth_aligned is None else truth_aligned[row - 1])
        ax_c.set_xlim(-translation_xlim_cm, translation_xlim_cm)
        ax_c.set_xlabel(f"shift along {label} (cm)")
        ax_c.set_title(
            f"{label} correlation: "
            + (f"Δ{label} = {found:.0f} cm" if found is not None else result.reason)
        )
    return axes


_BAND_UNITS = {
    "ex": (100.0, "x error (cm)"),
    "ey": (100.0, "y error (cm)"),
    "epos": (100.0, "position error (cm)"),
    "eheading": (180.0 / np.pi, "heading error (deg)"),
}


def plot_error_bands(
    bands, axes=None, *, errors=("ex", "ey", "eheading"), label="", color="tab:blue", alpha=0.2
):
    """Mean and ±σ band over Monte Carlo trials of errors along a run (the form of Fig 4.3–4.13).

    Parameters
    ----------
    bands : pandas.DataFrame
        One setting of :func:`ladar_core.evaluation.experiments.summarize`: ``time`` (s) and, for
        each
        error ``e``, ``<e>_mean`` and ``<e>_std`` (metres; heading in radians).
    axes : sequence of matplotlib.axes.Axes, optional
        One per error; default a new figure with one row per error, sharing the time axis.
    errors : sequence of str
        Among ``ex``, ``ey``, ``epos``, ``eheading``; positions are drawn in cm, heading in deg.
    label, color, alpha
        Legend label, colour of the mean line and of its band, opacity of the band.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes, shape (len(errors),)

    Raises
    ------
    ValueError
        On an unknown error name, missing columns, a count of axes that does not match, or
        several settings in ``bands`` (repeated times).
    """
    errors = list(errors)
    unknown = [e for e in errors if e not in _BAND_UNITS]
    if unknown or not errors:
        raise ValueError(f"Expected errors among {list(_BAND_UNITS)}, got {errors!r}")
    needed = ["time", *(f"{e}_{s}" for e in errors for s in ("mean", "std"))]
    missing = [c for c in needed if c not in bands.columns]
    if missing:
        raise ValueError(f"bands lacks the columns {missing} (expected a summarize() frame)")
    time = bands["time"].to_numpy(dtype=float)
    if np.unique(time).size != time.size:
        raise ValueError("bands holds several settings (repeated times): select one setting")
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(len(errors), 1, sharex=True, squeeze=False)
    axes = np.asarray(axes, dtype=object).ravel()
    if axes.size != len(errors):
        raise ValueError(f"Expected {len(errors)} axes, one per error, got {axes.size}")
    for ax, e in zip(axes, errors, strict=True):
        scale, ylabel = _BAND_UNITS[e]
        mean = scale * bands[f"{e}_mean"].to_numpy(dtype=float)
        std = scale * np.nan_to_num(bands[f"{e}_std"].to_numpy(dtype=float))
        ax.plot(time, mean, color=color, linewidth=1.2, label=f"{label} mean".strip())
        ax.fill_between(
            time,
            mean - std,
            mean + std,
            color=color,
            alpha=alpha,
            linewidth=0,
            label=f"{label} mean ± σ".strip(),
        )
        ax.set_ylabel(ylabel)
    axes[-1].set_xlabel("time (s)")
    return axes


def plot_path(
    poses,
    ax=None,
    *,
    color="tab:red",
    linewidth: float = 1.0,
    label: str | None = "path",
    start_label: str | None = "start",
    end_label: str | None = "end",
):
    """A path of poses, its start marked by an open circle and its end by a filled square.

    Parameters
    ----------
    poses : array_like, shape (N, 2) or (N, 3)
        Positions ``(x, y)`` (metres), a heading column ignored.
    ax : matplotlib.axes.Axes, optional
    color, linewidth, label
        Of the line (``label=None``: not in the legend).
    start_label, end_label : str or None
        Legend labels of the two marks (``None``: not in the legend).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    xy = np.asarray(poses, dtype=float)[:, :2]
    ax.plot(xy[:, 0], xy[:, 1], color=color, linewidth=linewidth, label=label, zorder=3)
    if len(xy):
        ax.plot(
            *xy[0],
            "o",
            color=color,
            markerfacecolor="white",
            markersize=7,
            markeredgewidth=1.5,
            label=start_label,
            zorder=4,
            linestyle="none",
        )
        ax.plot(
            *xy[-1], "s", color=color, markersize=6, label=end_label, zorder=4, linestyle="none"
        )
    ax.set_aspect("equal")
    return ax


MAP_POINTS = 200_000
"""Most scan points :func:`plot_scan_map` draws by default (a map of them draws in about a
second)."""


def map_stride(scans, max_points: int = MAP_POINTS) -> int:
    """The smallest ``k`` such that every ``k``-th scan holds at most ``max_points`` beams.

    Parameters
    ----------
    scans : sequence of Scan
    max_points : int
        At least 1.

    Returns
    -------
    int
        At least 1.
    """
    if max_points < 1:
        raise ValueError(f"Expected max_points of at least 1, got {max_points}")
    beams = sum(len(s) for s in scans)
    return max(1, math.ceil(beams / max_points))


def map_points(scans, poses, every: int = 1) -> np.ndarray:
    """The valid points of every ``every``-th scan in the world, each at its scan's pose.

    Parameters
    ----------
    scans : sequence of Scan, length N
    poses : array_like, shape (N, 3)
        Vehicle pose ``(x, y, psi)`` of each scan (metres, radians); the scan's sensor pose is
        composed with it. All beams of a scan are put at its one pose.
    every : int
        Scans ``0, every, 2 * every, ...``.

    Returns
    -------
    numpy.ndarray, shape (M, 2)
        World points, metres, scan after scan.
    """
    from .frames import compose

    poses = np.asarray(poses, dtype=float)
    if poses.shape != (len(scans), 3):
        raise ValueError(f"Expected poses of shape ({len(scans)}, 3), got {poses.shape}")
    if every < 1:
        raise ValueError(f"Expected every of at least 1, got {every}")
    chunks = [
        transform_points(compose(poses[i], scans[i].sensor_pose), scans[i].points())
        for i in range(0, len(scans), every)
    ]
    return np.concatenate(chunks) if chunks else np.zeros((0, 2))


def plot_scan_map(
    scans,
    poses,
    ax=None,
    *,
    every: int | None = None,
    max_points: int = MAP_POINTS,
    color="0.45",
    markersize: float = 0.8,
    path_color="tab:red",
    path_label: str | None = "path",
):
    """A 2D map: the scans drawn at their poses as small grey dots, the path on top.

    Parameters
    ----------
    scans : sequence of Scan, length N
    poses : array_like, shape (N, 3)
        Vehicle pose of each scan (metres, radians), e.g. an odometry's.
    ax : matplotlib.axes.Axes, optional
    every : int, optional
        Draw every ``every``-th scan's valid points (:func:`map_points`); by default the fewest
        skipped that keep the beams drawn to ``max_points`` (:func:`map_stride`). The path is
        drawn through every pose.
    max_points : int
    color, markersize
        Of the points (markersize in points).
    path_color, path_label
        Of the path (:func:`plot_path`: start and end marked).

    Returns
    -------
    matplotlib.axes.Axes
        Axes in metres, equal scales.
    """
    ax = _axes(ax)
    every = map_stride(scans, max_points) if every is None else every
    points = map_points(scans, poses, every)
    ax.plot(
        points[:, 0],
        points[:, 1],
        ".",
        color=color,
        markersize=markersize,
        markeredgewidth=0,
        linestyle="none",
        rasterized=True,
        zorder=2,
    )
    plot_path(poses, ax, color=path_color, linewidth=0.7, label=path_label)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def _length_unit(largest: float) -> tuple[float, str]:
    """Scale and unit to show lengths up to ``largest`` metres: cm below 1 m, else m."""
    return (100.0, "cm") if largest < 1.0 else (1.0, "m")


def plot_run_against_truth(errors, truth_times, truth_poses, ax=None, *, color="tab:red"):
    """The estimate of a run against its true trajectory, anchored as the errors are.

    :func:`~ladar_core.evaluation.metrics.run_errors` compares both trajectories in the frame of
    their first pose; here the estimate is put where the truth is at the estimate's first stamp
    (``truth(t0) o estimate(t0)^-1 o estimate``), so that the gap between the two lines is the
    error drawn by :func:`plot_run_errors`.

    Parameters
    ----------
    errors : RunErrors
        Of the estimate against this truth.
    truth_times : array_like, shape (M,)
        Seconds (increasing; repeated rows counted once, as ``run_errors`` does).
    truth_poses : array_like, shape (M, 3)
        True poses ``(x, y, psi)``, metres and radians.
    ax : matplotlib.axes.Axes, optional
    color
        Of the estimate (the truth is a broad grey line under it).

    Returns
    -------
    matplotlib.axes.Axes
    """
    from .frames import compose, relative
    from .sim.trajectory import Trajectory2D

    ax = _axes(ax)
    truth_times = np.asarray(truth_times, dtype=float)
    stamps, first = np.unique(truth_times, return_index=True)
    truth = Trajectory2D(stamps, np.asarray(truth_poses, dtype=float)[first], name="truth")
    at_estimate = truth.interpolate(errors.times)
    anchored = relative(at_estimate[0], at_estimate) + errors.error
    estimate = compose(at_estimate[0], anchored)
    plot_path(truth.poses, ax, color="0.6", linewidth=3.0, label="truth")
    plot_path(
        estimate,
        ax,
        color=color,
        linewidth=1.0,
        label="estimate",
        start_label=None,
        end_label=None,
    )
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def plot_run_errors(errors, axes=None, *, color="tab:red"):
    """Position and heading error along a run (estimate against truth).

    Parameters
    ----------
    errors : RunErrors
        From :func:`~ladar_core.evaluation.metrics.run_errors`.
    axes : sequence of 2 matplotlib.axes.Axes, optional
        Position error ``|(ex, ey)|`` (cm when it stays below 1 m, else m) and heading error
        (deg, signed), against the time since the first pose (s); default a new figure.
    color

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes, shape (2,)
    """
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(2, 1, sharex=True)
    axes = np.asarray(axes, dtype=object).ravel()
    if axes.size != 2:
        raise ValueError(f"Expected 2 axes, got {axes.size}")
    time = errors.times - errors.times[0]
    position = np.hypot(errors.error[:, 0], errors.error[:, 1])
    scale, unit = _length_unit(float(position.max()))
    axes[0].plot(time, scale * position, color=color, linewidth=1.0)
    axes[0].set_ylabel(f"position error ({unit})")
    axes[0].set_ylim(bottom=0)
    axes[1].plot(time, np.degrees(errors.error[:, 2]), color=color, linewidth=1.0)
    axes[1].axhline(0.0, color="k", linewidth=0.6)
    axes[1].set_ylabel("heading error (deg)")
    axes[1].set_xlabel("time since the first pose (s)")
    return axes


def plot_relation_errors(errors, axes=None, *, start=None, max_dt=None):
    """The translational and rotational error of each relation, at its first stamp.

    Parameters
    ----------
    errors : RelationErrors
        From :func:`~ladar_core.evaluation.metrics.relation_errors` (with its ``t1``).
    axes : sequence of 2 matplotlib.axes.Axes, optional
        Translation error (cm when all stay below 1 m, else m) and rotation error (deg) against
        the time of each relation's first stamp since ``start`` (s); default a new figure.
    start : float, optional
        Seconds; default the earliest first stamp.
    max_dt : float, optional
        Seconds: the relations spanning at most this are drawn in colour, the others in grey
        (each group's mean a dashed line); by default all in colour.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes, shape (2,)
    """
    if errors.t1 is None:
        raise ValueError("Expected relation errors with the first stamps t1 (relation_errors)")
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(2, 1, sharex=True)
    axes = np.asarray(axes, dtype=object).ravel()
    if axes.size != 2:
        raise ValueError(f"Expected 2 axes, got {axes.size}")
    if start is None:
        start = float(errors.t1.min()) if len(errors) else 0.0
    time = errors.t1 - start
    scale, unit = _length_unit(float(errors.translation.max()) if len(errors) else 0.0)
    values = (scale * errors.translation, np.degrees(errors.rotation))
    short = np.ones(len(errors), dtype=bool) if max_dt is None else errors.span <= max_dt
    groups = [(short, "tab:blue", "relations" if max_dt is None else f"span ≤ {max_dt:g} s")]
    if max_dt is not None:
        groups.insert(0, (~short, "0.6", f"span > {max_dt:g} s"))
    for ax, value, shown in zip(axes, values, (unit, "deg"), strict=True):
        for keep, color, label in groups:
            n = int(keep.sum())
            mean = f", mean {value[keep].mean():.3g} {shown}" if n else ""
            ax.plot(
                time[keep],
                value[keep],
                ".",
                color=color,
                markersize=4,
                markeredgewidth=0,
                linestyle="none",
                label=f"{label}: {n}{mean}",
            )
            if n:
                ax.axhline(value[keep].mean(), color=color, linestyle="--", linewidth=1.0)
        ax.set_ylim(bottom=0)
    axes[0].set_ylabel(f"translation error ({unit})")
    axes[1].set_ylabel("rotation error (deg)")
    axes[1].set_xlabel("first stamp of the relation, since the start (s)")
    return axes
