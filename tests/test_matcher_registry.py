"""The matcher registry: one table from which MATCHERS, make_matcher and ``--method`` come."""

from __future__ import annotations

import dataclasses

import pytest

from ladar_core import cli
from ladar_core.matchers import (
    MATCHERS,
    REGISTRY,
    HistogramConfig,
    HistogramMatcher,
    LineMatcher,
    LineMatcherConfig,
    ThesisConfig,
    ThesisHistogramMatcher,
    get_matcher_spec,
    make_matcher,
)
from ladar_core.matchers.icp import IcpConfig, IcpMatcher


def test_the_registry_names_every_matcher_with_its_classes_in_the_books_order():
    assert MATCHERS == ("thesis", "histogram", "icp", "icp-point", "lines")
    assert tuple(REGISTRY) == MATCHERS
    classes = {name: (s.matcher_class, s.config_class) for name, s in REGISTRY.items()}
    assert classes == {
        "thesis": (ThesisHistogramMatcher, ThesisConfig),
        "histogram": (HistogramMatcher, HistogramConfig),
        "icp": (IcpMatcher, IcpConfig),
        "icp-point": (IcpMatcher, IcpConfig),
        "lines": (LineMatcher, LineMatcherConfig),
    }
    for name, spec in REGISTRY.items():
        assert spec.name == name and spec.description and "\n" not in spec.description
    with pytest.raises(TypeError):
        REGISTRY["magic"] = REGISTRY["thesis"]  # read-only


@pytest.mark.parametrize("name", ["thesis", "histogram", "lines"])
def test_make_matcher_builds_the_registered_class_with_its_settings(name):
    matcher = make_matcher(f" {name.upper()} ")
    spec = REGISTRY[name]
    assert type(matcher) is spec.matcher_class and matcher.name == name
    assert matcher.config == spec.config_class()


def test_the_icp_entries_fix_the_icp_method():
    for name, method in (("icp", "point_to_plane"), ("icp-point", "point_to_point")):
        assert dict(REGISTRY[name].fixed) == {"method": method}
        matcher = make_matcher(name, max_iterations=7)
        assert matcher.name == name and matcher.config.method == method
        assert matcher.config.max_iterations == 7


def test_only_the_histogram_matchers_take_the_filter():
    assert [n for n, s in REGISTRY.items() if s.takes_filter] == ["thesis", "histogram"]
    assert make_matcher("thesis", filter_setting=15).config.filter_setting == 15
    with pytest.raises(ValueError, match="filter_setting"):
        make_matcher("lines", filter_setting=15)


def test_an_unknown_name_names_the_registered_matchers():
    with pytest.raises(KeyError, match="known matchers: thesis, histogram, icp, icp-point, lines"):
        get_matcher_spec("magic")
    with pytest.raises(KeyError, match="unknown matcher 'magic'"):
        make_matcher("magic")


def test_the_commands_method_choices_and_help_come_from_the_registry():
    parser = cli._parser()
    odometry = next(
        a
        for a in parser._subparsers._group_actions[0].choices["odometry"]._actions
        if "--method" in a.option_strings
    )
    assert tuple(odometry.choices) == MATCHERS
    for name, spec in REGISTRY.items():
        assert f"{name}: {spec.description}" in odometry.help


def test_a_registered_config_class_is_a_settings_dataclass():
    for spec in REGISTRY.values():
        assert dataclasses.is_dataclass(spec.config_class)
        assert set(spec.fixed) <= {f.name for f in dataclasses.fields(spec.config_class)}
