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
"""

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
