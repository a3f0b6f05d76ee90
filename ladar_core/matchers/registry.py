"""The matchers by name: one registry from which :data:`MATCHERS`, :func:`make_matcher`, the
``ladar odometry --method`` choices and their ``--help`` come.

Each :class:`MatcherSpec` names the matcher class, its settings class, a one-line description,
and the settings it is built with (``icp-point`` is the ICP matcher with point-to-point ICP).
The classes are named by where they live (``"module:Class"``) and imported on first use, so the
names and descriptions (``ladar --help``) come without numba or Open3D.
"""

from __future__ import annotations

import dataclasses
import importlib
import types
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .base import Matcher

__all__ = ["MATCHERS", "REGISTRY", "MatcherSpec", "get_matcher_spec", "make_matcher"]


@dataclasses.dataclass(frozen=True)
class MatcherSpec:
    """A matcher in the registry.

    Attributes
    ----------
    name : str
        Its name (``--method``), lower case.
    matcher_path : str
        Where the :class:`~ladar_core.matchers.base.Matcher` subclass lives,
        ``"module:Class"`` (:attr:`matcher_class` imports it).
    config_path : str
        Where its settings dataclass lives, ``"module:Class"`` (:attr:`config_class`).
    description : str
        One line for ``--help``.
    fixed : mapping
        Settings the matcher is always built with (not to be given again).
    """

    name: str
    matcher_path: str
    config_path: str
    description: str
    fixed: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "fixed", types.MappingProxyType(dict(self.fixed)))

    @property
    def matcher_class(self) -> type[Matcher]:
        """The :class:`~ladar_core.matchers.base.Matcher` subclass (imported on first use)."""
        return _resolve(self.matcher_path)

    @property
    def config_class(self) -> type:
        """Its settings dataclass: the keyword settings :meth:`make` takes are its fields (the
        ``lines`` matcher also takes those of :class:`~ladar_core.prep.lines.LineConfig`)."""
        return _resolve(self.config_path)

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


def _resolve(path: str) -> type:
    """The class at ``"module:Class"``, its module imported if it is not yet."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


REGISTRY: Mapping[str, MatcherSpec] = types.MappingProxyType(
    {
        spec.name: spec
        for spec in (
            MatcherSpec(
                "thesis",
                "ladar_core.matchers.thesis:ThesisHistogramMatcher",
                "ladar_core.matchers.thesis:ThesisConfig",
                "the thesis's histogram correlation (section 3.3) exactly as written",
            ),
            MatcherSpec(
                "histogram",
                "ladar_core.matchers.histogram:HistogramMatcher",
                "ladar_core.matchers.histogram:HistogramConfig",
                "the improved histogram correlation",
            ),
            MatcherSpec(
                "icp",
                "ladar_core.matchers.icp:IcpMatcher",
                "ladar_core.matchers.icp:IcpConfig",
                "Open3D point-to-plane ICP",
                {"method": "point_to_plane"},
            ),
            MatcherSpec(
                "icp-point",
                "ladar_core.matchers.icp:IcpMatcher",
                "ladar_core.matchers.icp:IcpConfig",
                "Open3D point-to-point ICP",
                {"method": "point_to_point"},
            ),
            MatcherSpec(
                "lines",
                "ladar_core.matchers.lines:LineMatcher",
                "ladar_core.matchers.lines:LineMatcherConfig",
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
