"""The matchers by name: one registry from which :data:`MATCHERS`, :func:`make_matcher`, the
``ladar odometry --method`` choices and their ``--help`` come.

Each :class:`MatcherSpec` names the matcher class, its settings class, a one-line description,
and the settings it is built with (``icp-point`` is the ICP matcher with point-to-point ICP).
"""

from __future__ import annotations

import dataclasses
import types
from collections.abc import Mapping
from typing import Any

from .base import Matcher
from .histogram import HistogramConfig, HistogramMatcher
from .icp import IcpConfig, IcpMatcher
from .lines import LineMatcher, LineMatcherConfig
from .thesis import ThesisConfig, ThesisHistogramMatcher

__all__ = ["MATCHERS", "REGISTRY", "MatcherSpec", "get_matcher_spec", "make_matcher"]


@dataclasses.dataclass(frozen=True)
class MatcherSpec:
    """A matcher in the registry.

    Attributes
    ----------
    name : str
        Its name (``--method``), lower case.
    matcher_class : type
        The :class:`~ladar_core.matchers.base.Matcher` subclass.
    config_class : type
        Its settings dataclass: the keyword settings :meth:`make` takes are its fields (the
        ``lines`` matcher also takes those of :class:`~ladar_core.prep.lines.LineConfig`).
    description : str
        One line for ``--help``.
    fixed : mapping
        Settings the matcher is always built with (not to be given again).
    """

    name: str
    matcher_class: type
    config_class: type
    description: str
    fixed: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "fixed", types.MappingProxyType(dict(self.fixed)))

    @property
    def takes_filter(self) -> bool:
        """Whether the matcher has the thesis's moving-average filter (``filter_setting``)."""
        return "filter_setting" in {f.name for f in dataclasses.fields(self.config_class)}

    def make(self, **settings: Any) -> Matcher:
        """The matcher with ``settings`` (fields of :attr:`config_class`).

        Raises
        ------
        ValueError
            Naming the matcher's settings when one of ``settings`` is not among them, or when a
            value is out of range.
        """
        return self.matcher_class(**self.fixed, **settings)


REGISTRY: Mapping[str, MatcherSpec] = types.MappingProxyType(
    {
        spec.name: spec
        for spec in (
            MatcherSpec(
                "thesis",
                ThesisHistogramMatcher,
                ThesisConfig,
                "the thesis's histogram correlation (section 3.3) exactly as written",
            ),
            MatcherSpec(
                "histogram",
                HistogramMatcher,
                HistogramConfig,
                "the improved histogram correlation",
            ),
            MatcherSpec(
                "icp",
                IcpMatcher,
                IcpConfig,
                "Open3D point-to-plane ICP",
                {"method": "point_to_plane"},
            ),
            MatcherSpec(
                "icp-point",
                IcpMatcher,
                IcpConfig,
                "Open3D point-to-point ICP",
                {"method": "point_to_point"},
            ),
            MatcherSpec(
                "lines",
                LineMatcher,
                LineMatcherConfig,
                "paired Hough lines (section 4.2.3)",
            ),
        )
    }
)
"""Every matcher by name, in the order the book's tables list them."""

MATCHERS: tuple[str, ...] = tuple(REGISTRY)
"""The matchers' names."""


def get_matcher_spec(name: str) -> MatcherSpec:
    """The registry's entry for ``name`` (case and surrounding spaces ignored).

    Raises
    ------
    KeyError
        Naming the known matchers when ``name`` is not one of them.
    """
    spec = REGISTRY.get(name.strip().lower())
    if spec is None:
        raise KeyError(f"unknown matcher {name!r}; known matchers: {', '.join(MATCHERS)}")
    return spec


def make_matcher(name: str, **settings: Any) -> Matcher:
    """A matcher by name (:data:`REGISTRY`), with settings of its config class.

    Raises
    ------
    KeyError
        Naming the known matchers when ``name`` is not one of them.
    ValueError
        Naming the matcher's settings when one of ``settings`` is not among them (the ICP
        matchers take no ``filter_setting``, for instance), or when a value is out of range.
    """
    return get_matcher_spec(name).make(**settings)
