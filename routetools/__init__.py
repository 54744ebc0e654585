"""routetools: offline analysis and replay of landmark-and-compass robot routes."""

from __future__ import annotations

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    # the installed version is looked up when asked for: importlib.metadata costs ~40 ms
    if name != "__version__":
        raise AttributeError(f"module 'routetools' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        value = version("routetools")
    except PackageNotFoundError:  # running from a source tree that is not installed
        value = "0.0.0+unknown"
    globals()["__version__"] = value
    return value
