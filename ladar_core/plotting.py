"""Figure helpers for the book: each draws on an axes and returns it.

Nothing here changes matplotlib's global state on import; :func:`use_book_style` does, when a
chapter asks for it.
"""

from __future__ import annotations

import numpy as np

from .frames import transform_points
from .scan import Scan
from .scene import Scene2D

__all__ = [
    "BOOK_STYLE",
    "plot_error_bands",
    "plot_range_statistics",
    "plot_scan",
    "plot_scene",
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
        One setting of :func:`ladar_core.experiments.summarize`: ``time`` (s) and, for each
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
