"""Replay outputs on disk: the replay directory and the sweep directory (atomic)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from routetools.io.files import atomic_directory, dump_json
from routetools.io.routefile import dumps_route
from routetools.model import Route
from routetools.replay.core import ReplayResult, outcome_document

REPLAY_FORMAT = "routetools.replay"
SWEEP_FORMAT = "routetools.sweep"
OUTPUT_VERSION = 1
TIMELINE_FILE = "timeline.parquet"
OUTCOME_FILE = "outcome.json"
ROUTE_FILE = "route.json"
SWEEP_FILE = "sweep.csv"
SWEEP_META_FILE = "sweep.json"


def route_summary(route: Route, source: str | None) -> dict[str, Any]:
    """What ``outcome.json`` says about the route replayed."""
    return {
        "path": source,
        "kind": route.kind.value,
        "goal": route.goal.value,
        "scenes": len(route.scenes),
        "periods_ticks": [scene.period_ticks for scene in route.scenes],
    }


def replay_document(
    result: ReplayResult,
    route: Route,
    route_source: str | None,
    run_source: str,
    settings: dict[str, Any],
) -> dict[str, Any]:
    """The whole ``outcome.json`` document."""
    return {
        "format": REPLAY_FORMAT,
        "version": OUTPUT_VERSION,
        **outcome_document(result),
        "route": route_summary(route, route_source),
        "run": run_source,
        "settings": settings,
    }


def write_replay_dir(
    out_dir: Path,
    result: ReplayResult,
    route: Route,
    document: dict[str, Any],
    force: bool = False,
) -> None:
    """Write ``timeline.parquet``, ``outcome.json`` and the replayed ``route.json``."""
    table = pa.Table.from_pandas(result.timeline_frame(), preserve_index=False)
    with atomic_directory(Path(out_dir), force=force) as tmp:
        pq.write_table(table, tmp / TIMELINE_FILE, compression="zstd")
        (tmp / OUTCOME_FILE).write_text(dump_json(document), encoding="utf-8")
        (tmp / ROUTE_FILE).write_text(dumps_route(route), encoding="utf-8")


def write_sweep_dir(
    out_dir: Path,
    csv_text: str,
    meta: dict[str, Any],
    force: bool = False,
) -> None:
    """Write ``sweep.csv`` and ``sweep.json`` (what was swept over which runs)."""
    with atomic_directory(Path(out_dir), force=force) as tmp:
        (tmp / SWEEP_FILE).write_text(csv_text, encoding="utf-8")
        (tmp / SWEEP_META_FILE).write_text(
            dump_json({"format": SWEEP_FORMAT, "version": OUTPUT_VERSION, **meta}),
            encoding="utf-8",
        )
