"""Which validator and schema belongs to which file format (only the CLI needs this map)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from routetools.errors import RouteToolsError
from routetools.io.files import output_format, parse_json, parse_yaml, read_text
from routetools.io.routefile import ROUTE_FORMAT, load_route, route_schema
from routetools.io.worldfile import WORLD_FORMAT, load_world, world_schema

SCHEMAS: dict[str, Callable[[], dict[str, Any]]] = {"route": route_schema, "world": world_schema}

FILE_VALIDATORS: dict[str, Callable[[Path], Any]] = {
    ROUTE_FORMAT: load_route,
    WORLD_FORMAT: load_world,
}
"""format tag -> loader that raises with every problem; later stages register theirs."""


def _format_tag(path: Path) -> str:
    text = read_text(path, "file")
    if path.suffix.lower() in {".yaml", ".yml"}:
        document = parse_yaml(text, str(path))
    else:
        document = parse_json(text, str(path))
    tag = document.get("format") if isinstance(document, dict) else None
    known = ", ".join(sorted(FILE_VALIDATORS))
    if tag is None:
        raise RouteToolsError(
            f'{path} has no "format" key at its top level, so it is no routetools file; '
            f"validate checks {known} files and run and replay directories."
        )
    if not isinstance(tag, str) or tag not in FILE_VALIDATORS:
        raise RouteToolsError(
            f"{path} is a {tag!r} file, which validate does not check; it checks {known} "
            "files and run and replay directories."
        )
    return str(tag)


def _validate_replay(path: Path) -> None:
    """A replay output: its outcome.json, the replayed route.json, timeline.parquet."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from routetools.io.replayfile import outcome_from_document
    from routetools.io.rundir import parquet_damage

    outcome = path / "outcome.json"
    outcome_from_document(
        parse_json(read_text(outcome, "replay outcome"), str(outcome)), str(outcome)
    )
    load_route(path / "route.json")
    timeline = path / "timeline.parquet"
    if not timeline.is_file():
        raise RouteToolsError(f"{path}: the replay has no timeline.parquet.")
    try:
        pq.read_table(timeline)
    except (pa.ArrowException, OSError, ValueError) as err:
        raise RouteToolsError(
            f"{timeline} is not a readable Parquet table: {parquet_damage(timeline)}."
        ) from err


def validate_path(path: Path) -> str:
    """Validate one file, run or replay directory; return what it is, or raise with its
    problems (another routetools output is named, not checked)."""
    if path.is_dir():
        from routetools.io.replayfile import REPLAY_FORMAT
        from routetools.io.rundir import read_run  # pandas and pyarrow: only for runs
        from routetools.model.run import RUN_FORMAT

        tag = output_format(path)
        if tag == REPLAY_FORMAT:
            _validate_replay(path)
            return f"{REPLAY_FORMAT} directory"
        if tag is not None and tag != RUN_FORMAT:
            raise RouteToolsError(
                f"{path} is a {tag} directory, which validate does not check; it checks "
                "route and world files and run and replay directories."
            )
        read_run(path)
        return f"{RUN_FORMAT} directory"
    tag = _format_tag(path)
    FILE_VALIDATORS[tag](path)
    return tag
