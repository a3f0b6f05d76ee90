"""Compiled inner loops of the scan preparation and the histogram matcher (numba, compiled on
first use and cached).

Each function here is one step of the method that numpy could only express as many whole-array
passes (tens of calls of a few microseconds each on 720 points). Compiled, each is one pass
over the points. By concept:

* :mod:`~ladar_core.kernels.features`: the local line fits of a scan's points (used by
  :mod:`ladar_core.prep.features`);
* :mod:`~ladar_core.kernels.correlation`: the soft histograms, their spectra and correlations,
  and the search for their peaks; the FFTs inside are numpy.fft's, made available to compiled
  code by rocket-fft (the same DUCC0 transforms as scipy.fft) (used by
  :mod:`ladar_core.matchers.correlation` and :mod:`ladar_core.matchers.histogram`);
* :mod:`~ladar_core.kernels.refinement`: the point-to-line Gauss–Newton loop and its result, a
  :class:`~ladar_core.kernels.refinement.Refinement`, and the closed-form linear algebra of the
  refined pose's information (used by :mod:`ladar_core.matchers.histogram`).

The callers check the inputs and give the results their meaning; these functions take float64
arrays of the documented shapes and do not check them (numba does not check indices either).
The modules import nothing of the package above them, and no compiled function calls into
another module: numba keys a cached compilation by its own source file only.
"""

from .correlation import (
    angle_spectrum,
    axis_histograms,
    axis_spectra,
    folded_peak,
    parabolic_offset,
    rotation_peak,
    rotation_search,
    soft_histograms,
    translation_peaks,
    translation_search,
)
from .features import line_fits, stretches, valid_points
from .refinement import (
    REFINE_CONVERGED,
    REFINE_NOT_CONVERGED,
    REFINE_SINGULAR,
    REFINE_TOO_FEW,
    Refinement,
    eigh_2x2,
    information_summary,
    point_to_line_refinement,
)

__all__ = [
    "REFINE_CONVERGED",
    "REFINE_NOT_CONVERGED",
    "REFINE_SINGULAR",
    "REFINE_TOO_FEW",
    "Refinement",
    "angle_spectrum",
    "axis_histograms",
    "axis_spectra",
    "eigh_2x2",
    "folded_peak",
    "information_summary",
    "line_fits",
    "parabolic_offset",
    "point_to_line_refinement",
    "rotation_peak",
    "rotation_search",
    "soft_histograms",
    "stretches",
    "translation_peaks",
    "translation_search",
    "valid_points",
]
