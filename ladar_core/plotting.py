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
