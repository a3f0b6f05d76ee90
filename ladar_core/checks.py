"""Checks of settings: one rule for each kind of value and one message for every refusal.

Every settings dataclass checks its fields in ``__post_init__`` with these functions, so that a
setting is accepted or refused the same way everywhere:

* **integers** (:func:`check_integer`): Python ints and numpy integers; never a bool, never a
  float, not even a whole one such as ``7.0``. The value is returned as a Python ``int``.
* **reals** (:func:`check_real`): Python ints and floats, numpy integers and floats, finite
  (``inf`` only where asked for), never a bool; optionally within bounds, either end open or
  closed.
* **choices** (:func:`check_choice`): one of a few values (strings, for instance).

A refusal is a ``ValueError("Expected <owner>.<field> to be <what>, got <value!r>")``, as
pytransform3d's ``check_*`` validators word theirs; :func:`expected` builds it for a rule of a
setting's own (a bound that depends on another field, for instance). The ``*_fields`` forms check
attributes of a settings object in place and store integers as Python ``int``.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable
from typing import Any

import numpy as np

__all__ = [
    "check_choice",
    "check_choice_field",
    "check_integer",
    "check_integer_fields",
    "check_real",
    "check_real_fields",
    "expected",
    "is_integer",
    "is_real",
]


def expected(name: str, what: str, value: Any) -> ValueError:
    """The refusal of a setting: ``ValueError("Expected <name> to be <what>, got <value!r>")``.

    Parameters
    ----------
    name : str
        ``<owner>.<field>``, e.g. ``"LineConfig.window"``.
    what : str
        What the setting must be, e.g. ``"an integer >= 3"``.
    value : object
        The value refused.
    """
    return ValueError(f"Expected {name} to be {what}, got {value!r}")


def is_integer(value: Any) -> bool:
    """Whether ``value`` is an integer: a Python int or a numpy integer, not a bool."""
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def is_real(value: Any, *, infinite: bool = False) -> bool:
    """Whether ``value`` is a real number: an int, float, numpy integer or numpy float that is
    finite (or infinite, with ``infinite``, but never NaN), not a bool."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        return False
    number = float(value)
    return math.isfinite(number) or (infinite and not math.isnan(number))


def _bounds(low, high, low_open: bool, high_open: bool) -> str:
    if low is not None and high is not None:
        return f" in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    if low is not None:
        return f" {'>' if low_open else '>='} {low:g}"
    if high is not None:
        return f" {'<' if high_open else '<='} {high:g}"
    return ""


def _within(value, low, high, low_open: bool, high_open: bool) -> bool:
    if low is not None and not (value > low if low_open else value >= low):
        return False
    return high is None or (value < high if high_open else value <= high)


def check_integer(value: Any, name: str, *, low: int | None = None, high: int | None = None) -> int:
    """An integer setting checked (see the module docstring), within ``[low, high]``.

    Parameters
    ----------
    value : object
    name : str
        ``<owner>.<field>``, for the message.
    low, high : int, optional
        Inclusive bounds.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        When ``value`` is not an integer (a bool or a float included) or out of bounds.
    """
    if not (is_integer(value) and _within(value, low, high, False, False)):
        raise expected(name, "an integer" + _bounds(low, high, False, False), value)
    return int(value)


def check_real(
    value: Any,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    infinite: bool = False,
) -> float:
    """A real setting checked (see the module docstring), within bounds.

    Parameters
    ----------
    value : object
    name : str
        ``<owner>.<field>``, for the message.
    low, high : float, optional
        Bounds, inclusive unless ``low_open`` / ``high_open``.
    infinite : bool
        Accept ``inf`` and ``-inf`` (within the bounds); NaN never.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        When ``value`` is not a finite number (a bool, NaN, a string included) or out of bounds.
    """
    if not (is_real(value, infinite=infinite) and _within(value, low, high, low_open, high_open)):
        kind = "a number (or inf)" if infinite else "a finite number"
        raise expected(name, kind + _bounds(low, high, low_open, high_open), value)
    return float(value)


def check_choice(value: Any, name: str, choices: Iterable) -> Any:
    """A setting that must be one of ``choices`` (compared with ``==``, bools never match).

    Returns
    -------
    object
        ``value``.

    Raises
    ------
    ValueError
        Naming the choices.
    """
    choices = tuple(choices)
    if isinstance(value, bool | np.bool_) and not any(isinstance(c, bool) for c in choices):
        ok = False
    else:
        try:
            ok = value in choices
        except (TypeError, ValueError):
            ok = False
    if not ok:
        raise expected(name, "one of " + ", ".join(map(repr, choices)), value)
    return value


def _owner(config: Any) -> str:
    return type(config).__name__


def check_integer_fields(
    config: Any,
    names: Iterable[str],
    *,
    low: int | None = None,
    high: int | None = None,
    optional: bool = False,
) -> None:
    """:func:`check_integer` on attributes of a settings object, each stored back as ``int``.

    Parameters
    ----------
    config : object
        A settings object (a frozen dataclass is fine).
    names : iterable of str
        Its fields to check.
    low, high : int, optional
        Inclusive bounds.
    optional : bool
        ``None`` is accepted (a setting that may be left out).
    """
    for field in names:
        value = getattr(config, field)
        if optional and value is None:
            continue
        number = check_integer(value, f"{_owner(config)}.{field}", low=low, high=high)
        if type(value) is not int:
            object.__setattr__(config, field, number)


def check_real_fields(
    config: Any,
    names: Iterable[str],
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    infinite: bool = False,
    optional: bool = False,
) -> None:
    """:func:`check_real` on attributes of a settings object (the values are kept as given).

    Parameters
    ----------
    config : object
    names : iterable of str
    low, high, low_open, high_open, infinite
        As :func:`check_real`.
    optional : bool
        ``None`` is accepted.
    """
    for field in names:
        value = getattr(config, field)
        if optional and value is None:
            continue
        check_real(
            value,
            f"{_owner(config)}.{field}",
            low=low,
            high=high,
            low_open=low_open,
            high_open=high_open,
            infinite=infinite,
        )


def check_choice_field(config: Any, name: str, choices: Iterable) -> None:
    """:func:`check_choice` on an attribute of a settings object."""
    check_choice(getattr(config, name), f"{_owner(config)}.{name}", choices)
