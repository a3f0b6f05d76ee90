"""Scan smoothing: the thesis's moving-average filter (section 3.3.3, Fig 3.12–3.13).

The filter averages the Cartesian points of ``setting`` consecutive valid returns, centred on each
point. It sharpens the angle histogram along walls (Fig 3.13a) and, as the thesis warns, drags
isolated points and corners toward their neighbours (Fig 3.13b). Setting 0 or 1 leaves the scan as
it is. A scan that closes a full revolution wraps around; a partial one shrinks the window at its
ends.
"""

from __future__ import annotations

import numpy as np

from ..checks import check_integer

__all__ = ["MAX_FILTER_SETTING", "check_filter_setting", "moving_average"]

MAX_FILTER_SETTING = 1000
"""Largest filter setting accepted, points (the thesis tried 0–20)."""


def check_filter_setting(setting, name: str = "filter_setting") -> int:
    """A filter setting checked: an integer number of points in ``[0, MAX_FILTER_SETTING]``
    (:func:`ladar_core.checks.check_integer`).

    Parameters
    ----------
    setting : object
    name : str
        ``<owner>.<field>`` for the message, e.g. ``"ThesisConfig.filter_setting"``.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        When ``setting`` is not an integer (floats and booleans included) or is out of range.
    """
    return check_integer(setting, name, low=0, high=MAX_FILTER_SETTING)


def moving_average(points, setting: int, *, closed: bool) -> np.ndarray:
    """Centred moving average of consecutive points.

    Parameters
    ----------
    points : array_like, shape (m, 2)
        Valid scan points in scan order, metres.
    setting : int
        Number of points averaged, 0–20 in the thesis; 0 and 1 mean no filtering. An even
        setting averages one more point after the centre than before it (see
        :func:`check_filter_setting`).
    closed : bool
        True for a full-revolution scan (the last point neighbours the first).

    Returns
    -------
    numpy.ndarray, shape (m, 2)
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"Expected points with shape (m, 2), got {pts.shape}")
    setting = check_filter_setting(setting, "moving_average.setting")
    m = pts.shape[0]
    if setting <= 1 or m == 0:
        return pts.copy()
    before = (setting - 1) // 2
    after = setting - 1 - before
    if closed and m >= setting:
        padded = np.concatenate([pts[m - before :] if before else pts[:0], pts, pts[:after]])
        csum = np.concatenate([np.zeros((1, 2)), np.cumsum(padded, axis=0)])
        return (csum[setting:] - csum[:-setting]) / setting
    csum = np.concatenate([np.zeros((1, 2)), np.cumsum(pts, axis=0)])
    index = np.arange(m)
    lo = np.maximum(index - before, 0)
    hi = np.minimum(index + after + 1, m)
    return (csum[hi] - csum[lo]) / (hi - lo)[:, None]
