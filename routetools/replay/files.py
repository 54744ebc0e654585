"""Replay outputs on disk: the replay directory and the sweep directory (atomic).

:func:`replay_to_dir` is the one call that does what ``routetools replay ROUTE RUN_DIR -o
OUT_DIR`` does: read (or take) the run, pick the frames, reverse the route if asked, follow
it and write ``timeline.parquet``, ``outcome.json`` and ``route.json``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import pyarrow as pa
import pyarrow.parquet as pq

from routetools.io.files import atomic_directory, dump_json
from routetools.io.routefile import dumps_route, load_route
from routetools.io.rundir import read_run
from routetools.model import Route, Run
from routetools.replay.config import ReplayConfig, replay_config_to_dict
from routetools.replay.core import ReplayResult, outcome_document, replay_route, select_frames
from routetools.replay.sweep import FrameWindow, prepare_route
from routetools.scene import SceneConfig, config_to_dict, default_scene_config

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


class ReplayDir(NamedTuple):
    """A replay directory read back: its ``outcome.json`` and ``timeline.parquet``."""

    outcome: dict[str, Any]
    timeline: Any


def read_replay_dir(path: Path) -> ReplayDir:
    """Read a directory written by ``routetools replay``.

    Raises:
        ReplayError: no such directory, or its outcome or timeline is missing or broken.
    """
    from routetools.errors import ReplayError, RouteToolsError
    from routetools.io.files import parse_json, read_text

    path = Path(path)
    if not (path / OUTCOME_FILE).is_file() or not (path / TIMELINE_FILE).is_file():
        raise ReplayError(
            f"{path} is not a replay directory (it needs {OUTCOME_FILE} and "
            f"{TIMELINE_FILE}); give a directory written by `routetools replay`."
        )
    try:
        outcome = parse_json(
            read_text(path / OUTCOME_FILE, "replay outcome"), str(path / OUTCOME_FILE)
        )
    except RouteToolsError as err:
        raise ReplayError(err) from err
    if not isinstance(outcome, dict) or outcome.get("format") != REPLAY_FORMAT:
        raise ReplayError(
            f"{path / OUTCOME_FILE} is not a {REPLAY_FORMAT} outcome; give the "
            "directory written by `routetools replay`."
        )
    try:
        timeline = pq.read_table(path / TIMELINE_FILE).to_pandas()
    except (pa.ArrowException, OSError) as err:
        raise ReplayError(
            f"{path / TIMELINE_FILE} cannot be read as a Parquet table; write the replay again."
        ) from err
    missing = [c for c in ("tick", "scene", "score", "verdict") if c not in timeline.columns]
    if missing:
        raise ReplayError(f"{path / TIMELINE_FILE} lacks the column {missing[0]!r}.")
    return ReplayDir(outcome, timeline)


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


def settings_document(
    scene_config: SceneConfig,
    config: ReplayConfig,
    reverse: bool = False,
    window: FrameWindow = FrameWindow(),
    overrides: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The ``settings`` of ``outcome.json``: how the replay was asked for and every value."""
    return {
        "reverse": reverse,
        "pass": window.pass_number,
        "from_tick": window.from_tick,
        "to_tick": window.to_tick,
        "set": dict(overrides or {}),
        "replay": replay_config_to_dict(config),
        "scene": config_to_dict(scene_config),
    }


def replay_run(
    route: Route,
    run: Run,
    scene_config: SceneConfig | None = None,
    config: ReplayConfig | None = None,
    *,
    reverse: bool = False,
    window: FrameWindow = FrameWindow(),
    explain: bool = False,
    on_start: Callable[[int], None] | None = None,
    progress: Callable[[int], None] | None = None,
) -> tuple[Route, ReplayResult]:
    """Replay a route on a run, writing nothing: the frames of ``window``, the route
    reversed first when ``reverse`` (arguments as :func:`replay_to_dir`'s).

    Returns:
        The route followed (reversed when ``reverse``) and the result.
    """
    scene_config = scene_config or default_scene_config()
    config = config or ReplayConfig()
    followed = prepare_route(route, reverse, config)
    chosen = select_frames(run, window.pass_number, window.from_tick, window.to_tick)
    if on_start is not None:
        on_start(len(chosen.frames))
    return followed, replay_route(followed, chosen, scene_config, config, explain, progress)


def replay_to_dir(
    route: Route | str | os.PathLike[str],
    run: Run | str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    scene_config: SceneConfig | None = None,
    config: ReplayConfig | None = None,
    *,
    reverse: bool = False,
    window: FrameWindow = FrameWindow(),
    overrides: Mapping[str, Any] | None = None,
    route_source: str | None = None,
    run_source: str | None = None,
    explain: bool = False,
    force: bool = False,
    on_start: Callable[[int], None] | None = None,
    progress: Callable[[int], None] | None = None,
) -> tuple[Route, ReplayResult]:
    """Replay a route on a run and write the replay directory ``out_dir`` (atomically).

    Args:
        route: a :class:`Route` or the path of a route file.
        run: a :class:`Run` or the path of a run directory.
        out_dir: the replay directory to create.
        scene_config, config: the settings (defaults when ``None``); ``overrides`` are only
            recorded in ``outcome.json`` (apply them first with
            :func:`routetools.replay.split_overrides`).
        reverse: reverse the (direct) route first, with ``config.min_period_ticks``.
        window: which frames to replay (one pass and/or a tick range).
        route_source, run_source: how ``outcome.json`` names them (default: their paths).
        explain: record every relation the matcher checked in ``reasons``.
        force: replace an existing ``out_dir``.
        on_start: called with the number of frames to replay, before the replay starts.
        progress: called with the number of ticks done since the last call.

    Returns:
        The route followed (reversed when ``reverse``) and the result.

    Raises:
        ReplayError / FileFormatError / OutputExistsError: bad input or an existing output;
            nothing is written then.
    """
    scene_config = scene_config or default_scene_config()
    config = config or ReplayConfig()
    if not isinstance(route, Route):
        route_source = route_source or os.fspath(route)
        route = load_route(Path(route))
    if not isinstance(run, Run):
        run_source = run_source or os.fspath(run)
        run = read_run(Path(run))
    elif run_source is None:
        run_source = str(run.path) if run.path is not None else "the run"
    followed, result = replay_run(
        route,
        run,
        scene_config,
        config,
        reverse=reverse,
        window=window,
        explain=explain,
        on_start=on_start,
        progress=progress,
    )
    document = replay_document(
        result,
        followed,
        route_source,
        run_source,
        settings_document(scene_config, config, reverse, window, overrides),
    )
    write_replay_dir(Path(out_dir), result, followed, document, force=force)
    return followed, result
