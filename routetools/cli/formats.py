"""Which validator and schema belongs to which file format (only the CLI needs this map)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from routetools.errors import RouteToolsError
from routetools.io.files import parse_json, read_text
from routetools.io.routefile import ROUTE_FORMAT, load_route, route_schema
from routetools.sim.world import WORLD_FORMAT, load_world, world_schema

SCHEMAS: dict[str, Callable[[], dict[str, Any]]] = {"route": route_schema, "world": world_schema}

FILE_VALIDATORS: dict[str, Callable[[Path], Any]] = {
    ROUTE_FORMAT: load_route,
    WORLD_FORMAT: load_world,
}
"""format tag -> loader that raises with every problem; later stages register theirs."""


def _format_tag(path: Path) -> str:
    text = read_text(path, "file")
    if path.suffix.lower() in {".yaml", ".yml"}:
        import yaml

        try:
            document = yaml.safe_load(text)
        except yaml.YAMLError as err:
            raise RouteToolsError(f"{path} is not valid YAML: {err}.") from err
    else:
        document = parse_json(text, str(path))
    tag = document.get("format") if isinstance(document, dict) else None
    if tag not in FILE_VALIDATORS:
        known = ", ".join(sorted(FILE_VALIDATORS))
        raise RouteToolsError(f"{path}: format {tag!r} is not one of {known}.")
    return str(tag)


def validate_path(path: Path) -> str:
    """Validate one file or run directory; return what it is, or raise with its problems."""
    if path.is_dir():
        from routetools.io.rundir import read_run  # pandas and pyarrow: only for runs

        read_run(path)
        return "routetools.run directory"
    tag = _format_tag(path)
    FILE_VALIDATORS[tag](path)
    return tag
