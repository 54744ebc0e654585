"""Packages whose names are imported on first use (PEP 562), so that importing a package
costs only what the caller touches: ``routetools.model.Route`` does not import pandas."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import Any


def exports(modules: Mapping[str, Iterable[str]]) -> dict[str, str]:
    """``{module: names}`` -> ``{name: module}``."""
    return {name: module for module, names in modules.items() for name in names}


def lazy_module(
    package: str, names: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module-level ``__getattr__`` and ``__dir__`` of ``package`` that import each name
    of ``names`` (name -> module) when it is first asked for, and keep it."""

    def __getattr__(name: str) -> Any:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *names})

    return __getattr__, __dir__
