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
"""

from .base import Matcher, MatchResult, MotionPrior
from .histogram import HistogramConfig, HistogramMatcher
from .lines import LineMatcher, LineMatcherConfig
from .registry import MATCHERS, REGISTRY, MatcherSpec, get_matcher_spec, make_matcher
from .thesis import ThesisConfig, ThesisHistogramMatcher

__all__ = [
    "MATCHERS",
    "REGISTRY",
    "HistogramConfig",
    "HistogramMatcher",
    "LineMatcher",
    "LineMatcherConfig",
    "MatchResult",
    "Matcher",
    "MatcherSpec",
    "MotionPrior",
    "ThesisConfig",
    "ThesisHistogramMatcher",
    "get_matcher_spec",
    "make_matcher",
]
