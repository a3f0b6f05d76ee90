"""Range noise of repeated scans: per-beam statistics and stationary stretches of a log.

The thesis (Fig 3.5) characterises its scanner by 100 scans taken standing still: the
standard deviation of each beam's range over the scans, averaged over the beams. The same
statistic applies to a simulated scanner and, with stationary stretches found from the wheel
odometry, to a public log.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..scan import ScanSequence

__all__ = ["BeamStatistics", "beam_statistics", "stationary_stretches"]


@dataclasses.dataclass(frozen=True)
class BeamStatistics:
    """Per-beam statistics of repeated scans.

    Attributes
    ----------
    mean : numpy.ndarray, shape (n,)
        Mean range per beam, metres (NaN where the beam was never valid).
    sigma : numpy.ndarray, shape (n,)
        Standard deviation per beam, metres (NaN where fewer than two valid returns).
    n_valid : numpy.ndarray, shape (n,)
        Valid returns per beam.
    used : numpy.ndarray, shape (n,)
        Beams valid in every scan; the averages below are over these.
    ddof : int
        Delta degrees of freedom of ``sigma`` (1: sample standard deviation).
    """

    mean: np.ndarray
    sigma: np.ndarray
    n_valid: np.ndarray
    used: np.ndarray
    ddof: int

    @property
    def mean_sigma(self) -> float:
        """Average of the per-beam sigma over the beams valid in every scan, metres."""
        return float(np.mean(self.sigma[self.used])) if np.any(self.used) else float("nan")

    @property
    def median_sigma(self) -> float:
        """Median of the per-beam sigma over the beams valid in every scan, metres."""
        return float(np.median(self.sigma[self.used])) if np.any(self.used) else float("nan")


def beam_statistics(scans: ScanSequence, *, ddof: int = 1) -> BeamStatistics:
    """Mean and standard deviation of each beam's range over scans of one geometry.

    Parameters
    ----------
    scans : ScanSequence
        At least two scans sharing one beam geometry.
    ddof : int
        1 for the sample standard deviation (MATLAB's ``std``), 0 for the population one.

    Returns
    -------
    BeamStatistics
    """
    if len(scans) < 2:
        raise ValueError(f"Expected at least 2 scans, got {len(scans)}")
    ranges = scans.ranges_matrix()
    valid = np.stack([s.valid for s in scans])
    r = np.where(valid, ranges, np.nan)
    count = valid.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.nansum(r, axis=0) / count
        dev = np.where(valid, r - mean, 0.0)
        sigma = np.sqrt(np.sum(dev * dev, axis=0) / (count - ddof))
    mean[count == 0] = np.nan
    sigma[count <= ddof] = np.nan
    return BeamStatistics(
        mean=mean, sigma=sigma, n_valid=count, used=count == len(scans), ddof=ddof
    )


def stationary_stretches(poses, *, min_length: int = 2, tolerance: float = 1e-9):
    """Runs of consecutive identical poses (a robot standing still, by its odometry).

    Parameters
    ----------
    poses : array_like, shape (N, 3)
        Odometry poses ``(x, y, theta)`` logged with each scan.
    min_length : int
        Shortest run reported, in scans.
    tolerance : float
        Largest change of any pose component (metres or radians) still counted as standing.

    Returns
    -------
    list of (int, int)
        ``(start, stop)`` index ranges (``stop`` exclusive), longest first.
    """
    poses = np.asarray(poses, dtype=float)
    if poses.ndim != 2 or poses.shape[1] != 3:
        raise ValueError(f"Expected poses with shape (N, 3), got {poses.shape}")
    still = np.all(np.abs(np.diff(poses, axis=0)) <= tolerance, axis=1)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], still.astype(int), [0]])))
    runs = [(int(a), int(b) + 1) for a, b in zip(edges[0::2], edges[1::2], strict=True)]
    runs = [r for r in runs if r[1] - r[0] >= min_length]
    return sorted(runs, key=lambda r: (r[0] - r[1], r[0]))
