"""Scan matchers behind one interface (:class:`~ladar_core.matchers.base.Matcher`), by name
in :data:`~ladar_core.matchers.registry.REGISTRY` (:mod:`.registry`):

=============  ==================================================================
name           matcher
=============  ==================================================================
``thesis``     :class:`ThesisHistogramMatcher`, section 3.3 exactly as written
``histogram``  :class:`HistogramMatcher`, the improved histogram correlation
``icp``        :class:`~ladar_core.matchers.icp.IcpMatcher`, Open3D point-to-plane
``icp-point``  the same with point-to-point ICP
``lines``      :class:`~ladar_core.matchers.lines.LineMatcher`, paired Hough lines
=============  ==================================================================

An unusable match says why as a :class:`MatchFailure`; each matcher's intermediate results are
a dataclass of :mod:`.diagnostics`.

The names below are imported on first use (PEP 562): ``import ladar_core.matchers`` and the
registry's names and descriptions need no numba.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_exports

if TYPE_CHECKING:
    from .base import Matcher, MatchFailure, MatchResult, MotionPrior
    from .diagnostics import (
        Diagnostics,
        HistogramDiagnostics,
        IcpDiagnostics,
        LineDiagnostics,
        ThesisDiagnostics,
    )
    from .histogram import HistogramConfig, HistogramMatcher
    from .lines import LineMatcher, LineMatcherConfig
    from .registry import MATCHERS, REGISTRY, MatcherSpec, get_matcher_spec, make_matcher
    from .thesis import ThesisConfig, ThesisHistogramMatcher

_PUBLIC = {
    "Matcher": "ladar_core.matchers.base",
    "MatchFailure": "ladar_core.matchers.base",
    "MatchResult": "ladar_core.matchers.base",
    "MotionPrior": "ladar_core.matchers.base",
    "Diagnostics": "ladar_core.matchers.diagnostics",
    "HistogramDiagnostics": "ladar_core.matchers.diagnostics",
    "IcpDiagnostics": "ladar_core.matchers.diagnostics",
    "LineDiagnostics": "ladar_core.matchers.diagnostics",
    "ThesisDiagnostics": "ladar_core.matchers.diagnostics",
    "HistogramConfig": "ladar_core.matchers.histogram",
    "HistogramMatcher": "ladar_core.matchers.histogram",
    "LineMatcher": "ladar_core.matchers.lines",
    "LineMatcherConfig": "ladar_core.matchers.lines",
    "MATCHERS": "ladar_core.matchers.registry",
    "REGISTRY": "ladar_core.matchers.registry",
    "MatcherSpec": "ladar_core.matchers.registry",
    "get_matcher_spec": "ladar_core.matchers.registry",
    "make_matcher": "ladar_core.matchers.registry",
    "ThesisConfig": "ladar_core.matchers.thesis",
    "ThesisHistogramMatcher": "ladar_core.matchers.thesis",
}
"""Each public name and the module it lives in (imported on first use)."""

__all__ = [
    "MATCHERS",
    "REGISTRY",
    "Diagnostics",
    "HistogramConfig",
    "HistogramDiagnostics",
    "HistogramMatcher",
    "IcpDiagnostics",
    "LineDiagnostics",
    "LineMatcher",
    "LineMatcherConfig",
    "MatchFailure",
    "MatchResult",
    "Matcher",
    "MatcherSpec",
    "MotionPrior",
    "ThesisConfig",
    "ThesisDiagnostics",
    "ThesisHistogramMatcher",
    "get_matcher_spec",
    "make_matcher",
]


__getattr__, __dir__ = lazy_exports(globals(), _PUBLIC)
