"""Exports imported on first use (PEP 562): a package's public names, each from its module,
so that importing the package imports none of them."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(
    namespace: dict[str, Any], public: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A module's ``__getattr__`` and ``__dir__`` for names imported when first asked for.

    Parameters
    ----------
    namespace : dict
        The module's ``globals()``; a name once imported is kept there, so the next look-up
        is an ordinary one.
    public : mapping of str to str
        Each public name and the absolute name of the module that defines it.

    Returns
    -------
    (__getattr__, __dir__)
    """
    package = namespace["__name__"]

    def __getattr__(name: str) -> Any:
        module = public.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *public})

    return __getattr__, __dir__
