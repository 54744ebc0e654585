"""Replay outputs on disk: the replay directory (its format is
:mod:`routetools.io.replayfile`) and the sweep directory (atomic).

:func:`replay_to_dir` is the one call that does what ``routetools replay ROUTE RUN_DIR -o
OUT_DIR`` does: read (or take) the run, pick the frames, reverse the route if asked, follow
it and write ``timeline.parquet``, ``outcome.json`` and ``route.json``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.io.files import atomic_directory, dump_json
from routetools.io.replayfile import REPLAY_FORMAT, REPLAY_VERSION, write_replay_dir
from routetools.io.routefile import load_route
from routetools.io.rundir import read_run
from routetools.model import Route, Run
from routetools.replay.config import ReplayConfig, replay_config_to_dict
from routetools.replay.core import outcome_document, replay_route, select_frames
from routetools.replay.records import Loss, ReplayResult
from routetools.replay.sweep import FrameWindow, prepare_route
from routetools.scene import SceneConfig, config_to_dict, default_scene_config

if TYPE_CHECKING:
    import pandas as pd

SWEEP_FORMAT = "routetools.sweep"
SWEEP_VERSION = 1
SWEEP_FILE = "sweep.csv"
SWEEP_META_FILE = "sweep.json"


@dataclass(frozen=True, slots=True)
class Replay:
    """A route followed over a run: the verdicts, and where the replay was written (if it
    was)."""

    route: Route
    """The route followed (reversed first when the replay was asked to)."""
    result: ReplayResult
    out_dir: Path | None = None

    @property
    def followed(self) -> bool:
        """The route led to its goal (its last scene recognised, no loss after it)."""
        return self.result.followed

    @property
    def reached_goal(self) -> bool:
        """The log reached the route's goal, however it got there."""
        return self.result.reached_goal

    @property
    def lost(self) -> Loss | None:
        """Where the route was first lost (``scene``, ``tick``, ``why``), or ``None``."""
        return self.result.lost

    @property
    def goal_tick(self) -> int | None:
        """The tick the goal was reached at, or ``None``."""
        return self.result.goal_tick

    @property
    def scenes_recognised(self) -> int:
        """How many of the route's scenes were recognised."""
        return self.result.scenes_recognised

    @property
    def timeline(self) -> pd.DataFrame:
        """One row per tick replayed: ``tick``, ``scene``, ``score``, ``next_score``,
        ``verdict``, ``reasons`` (as ``timeline.parquet``)."""
        return self.result.timeline_frame()

    def document(self) -> dict[str, Any]:
        """The result as ``outcome.json`` holds it (without the route and settings)."""
        return outcome_document(self.result)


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
        "version": REPLAY_VERSION,
        **outcome_document(result),
        "route": route_summary(route, route_source),
        "run": run_source,
        "settings": settings,
    }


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
            dump_json({"format": SWEEP_FORMAT, "version": SWEEP_VERSION, **meta}),
            encoding="utf-8",
        )


def sweep_meta(
    route_source: str | None,
    runs: Sequence[str],
    reverse: bool,
    window: FrameWindow,
    settings: Mapping[str, Any],
    sweeps: Mapping[str, Sequence[str]],
    rows: int,
) -> dict[str, Any]:
    """``sweep.json`` (less its format and version): what was swept over which runs."""
    return {
        "route": route_source,
        "runs": list(runs),
        "reverse": reverse,
        "pass": window.pass_number,
        "from_tick": window.from_tick,
        "to_tick": window.to_tick,
        "set": dict(settings),
        "sweep": {k: list(v) for k, v in sweeps.items()},
        "rows": rows,
    }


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
    write_replay_dir(Path(out_dir), result.timeline_frame(), followed, document, force=force)
    return followed, result
