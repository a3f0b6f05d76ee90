"""Scan matchers behind one interface (:class:`~ladar_core.matchers.base.Matcher`).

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
from .thesis import ThesisConfig, ThesisHistogramMatcher

__all__ = [
    "MATCHERS",
    "HistogramConfig",
    "HistogramMatcher",
    "LineMatcher",
    "LineMatcherConfig",
    "MatchResult",
    "Matcher",
    "MotionPrior",
    "ThesisConfig",
    "ThesisHistogramMatcher",
    "make_matcher",
]

MATCHERS = ("thesis", "histogram", "icp", "icp-point", "lines")


def make_matcher(name: str, **settings) -> Matcher:
    """A matcher by name (see the table above), with settings of its config class.

    Raises
    ------
    KeyError
        Naming the known matchers when ``name`` is not one of them.
    ValueError
        Naming the matcher's settings when one of ``settings`` is not among them (the ICP
        matchers take no ``filter_setting``, for instance), or when a value is out of range.
    """
    key = name.strip().lower()
    if key == "thesis":
        return ThesisHistogramMatcher(**settings)
    if key == "histogram":
        return HistogramMatcher(**settings)
    if key == "lines":
        return LineMatcher(**settings)
    if key in ("icp", "icp-point"):
        from .icp import IcpMatcher

        method = "point_to_plane" if key == "icp" else "point_to_point"
        return IcpMatcher(method=method, **settings)
    raise KeyError(f"unknown matcher {name!r}; known matchers: {', '.join(MATCHERS)}")
