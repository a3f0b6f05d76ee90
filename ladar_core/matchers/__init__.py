"""Scan matchers behind one interface (:class:`~ladar_core.matchers.base.Matcher`)."""

from .base import Matcher, MatchResult, MotionPrior
from .histogram import HistogramConfig, HistogramMatcher
from .thesis import ThesisConfig, ThesisHistogramMatcher

__all__ = [
    "HistogramConfig",
    "HistogramMatcher",
    "MatchResult",
    "Matcher",
    "MotionPrior",
    "ThesisConfig",
    "ThesisHistogramMatcher",
]
