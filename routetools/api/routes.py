"""The route use cases: building a direct route, reversing it, replaying a route over a run."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from routetools.api._common import (
    PathLike,
    check_output_path,
    route_of,
    run_of,
    scene_config_of,
)
from routetools.reverse.method import Method, Mirror

if TYPE_CHECKING:
    from routetools.executor import Executor
    from routetools.model import Route, Run
    from routetools.replay import FrameWindow, Replay, ReplayConfig, Setting, Sweep, SweepRow
    from routetools.scene import SceneConfig
    from routetools.scene.segmentation import Segmentation


def build_route(
    run: Run | PathLike,
    config: SceneConfig | PathLike | None = None,
    segmentation: Segmentation | str = "scout",
    pass_number: int | None = None,
    *,
    settings: Mapping[str, str | float] | None = None,
    out_path: PathLike | None = None,
    force: bool = False,
) -> Route:
    """The direct route a run shows, as ``routetools scene build``: on the first outbound
    leg that reaches the resource (of pass ``pass_number``, ``--pass``, when given).

    Args:
        run: a run, or the path of a run directory.
        config: a :class:`~routetools.scene.SceneConfig`, the path of a TOML / YAML
            override file, or ``None`` for the defaults.
        segmentation: without ``scene_memorised`` events, how segments are found:
            ``scout`` (the scout's own rules on the frames), ``passing``, ``heading`` or
            ``both``.
        pass_number: build the route from this pass (leg, 1-based) of a run with a
            ``pass`` column; ``None``: the first pass that reaches the resource.
        settings: ``KEY=VALUE`` scene settings over ``config``, as ``--set`` takes them
            (``{"delta_cells": 6}``).
        out_path: write the route file there too.
        force: replace an existing ``out_path``.

    Raises:
        SceneError: an unknown segmentation, or a run that shows no route.
        RunFormatError: ``run`` is a path that is no readable run directory.
        ValidationError: a configuration file or setting with an unknown key or a bad value.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.io.routefile import write_route
    from routetools.scene.build import build_route as build
    from routetools.scene.segmentation import check_segmentation

    segmentation = check_segmentation(segmentation)
    scene_config = scene_config_of(config, settings)
    check_output_path(out_path, force, [run, config])
    route = build(run_of(run), scene_config, segmentation, pass_number)
    if out_path is not None:
        write_route(Path(out_path), route, force=force)
    return route


def build_routes(
    run: Run | PathLike,
    config: SceneConfig | PathLike | None = None,
    segmentation: Segmentation | str = "scout",
    pass_number: int | None = None,
    *,
    settings: Mapping[str, str | float] | None = None,
    out_dir: PathLike | None = None,
    force: bool = False,
) -> list[Route]:
    """One direct route per outbound leg that reaches the resource, as ``routetools scene
    build --all-legs``; when none does, the one :func:`build_route` builds.

    Args:
        run, config, segmentation, pass_number, settings: as :func:`build_route`'s.
        out_dir: write the routes there too (``route-1.json``, ... and ``summary.json``
            with each one's pass and ticks).
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        SceneError: an unknown segmentation, or a run that shows no route.
        RunFormatError: ``run`` is a path that is no readable run directory.
        ValidationError: a configuration file or setting with an unknown key or a bad value.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.io.routefile import write_legs_dir
    from routetools.scene.build import build_routes as build
    from routetools.scene.segmentation import check_segmentation

    segmentation = check_segmentation(segmentation)
    scene_config = scene_config_of(config, settings)
    check_output_path(out_dir, force, [run, config])
    routes = build(run_of(run), scene_config, segmentation, pass_number)
    if out_dir is not None:
        write_legs_dir(Path(out_dir), routes, force=force)
    return routes


def reverse_route(
    route: Route | PathLike,
    min_period_ticks: int = 50,
    method: Method = Mirror(),
    now_tick: int | None = None,
    *,
    out_path: PathLike | None = None,
    force: bool = False,
) -> Route:
    """The reverse route (back to base) of a direct route, as ``routetools reverse``.

    Args:
        route: the direct route, or the path of its file.
        min_period_ticks: reverse scenes whose assigned period is shorter are skipped.
        method: ``Mirror()`` (the paper's mirrored views) or ``Predicted(...)`` (the views
            expected where each reverse segment starts, from the animat's speed: by default
            0.5 cells per tick, the simulator's calibrated animat).
        now_tick: the model time the return starts (default: the last scene's end).
        out_path: write the reverse route file there too.
        force: replace an existing ``out_path``.

    Raises:
        ReverseError: an empty or reverse route, or a bad parameter (``parameter`` names
            it).
        FileFormatError, ValidationError: ``route`` is a path to no valid route file.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.io.routefile import write_route
    from routetools.reverse import reverse_route as reverse

    check_output_path(out_path, force, [route])
    back = reverse(route_of(route), min_period_ticks, now_tick, method=method)
    if out_path is not None:
        write_route(Path(out_path), back, force=force)
    return back


def replay_route(
    route: Route | PathLike,
    run: Run | PathLike,
    config: ReplayConfig | None = None,
    *,
    scene_config: SceneConfig | PathLike | None = None,
    settings: Mapping[str, Setting] | None = None,
    reverse: bool = False,
    pass_number: int | None = None,
    from_tick: int | None = None,
    to_tick: int | None = None,
    explain: bool = False,
    out_dir: PathLike | None = None,
    force: bool = False,
    on_start: Callable[[int], None] | None = None,
    progress: Callable[[int], None] | None = None,
) -> Replay:
    """Follow a route over a run's logged observations, as ``routetools replay ROUTE
    RUN_DIR``.

    Args:
        route: the route, or the path of its file.
        run: the run, or the path of its directory.
        config: how the route is followed (a :class:`~routetools.replay.ReplayConfig`;
            ``None``: the defaults).
        scene_config: the scene configuration (object or file; ``None``: the defaults).
        settings: ``KEY=VALUE`` settings over both configurations, as ``routetools replay
            --set`` takes them (``{"lost_after_ticks": 300, "match_threshold": 0.5}``);
            ``outcome.json`` records them as given.
        reverse: reverse the (direct) route first (with ``config``'s ``min_period_ticks``,
            ``reverse_method`` and ``speed_cells_per_tick``).
        pass_number: replay only this pass (leg, 1-based) of a run with a ``pass`` column.
        from_tick: the first tick replayed.
        to_tick: the last tick replayed.
        explain: keep every relation the matcher checked in the timeline's reasons.
        out_dir: write the replay directory (timeline.parquet, outcome.json, route.json).
        force: replace an existing ``out_dir`` that routetools wrote.
        on_start: called with the number of frames to replay, before the replay starts.
        progress: called as ``progress(n)`` with the ticks done since its last call.

    Raises:
        ValidationError: an unknown setting or a bad value (``parameter`` names it).
        ReplayError: settings that do not go together, or frames that select nothing.
        RunFormatError, FileFormatError: a path to no valid run or route.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.replay import FrameWindow, Replay, replay_to_dir

    scene, replay_config = _configs(scene_config, config, settings or {}, None, reverse)
    window = FrameWindow(pass_number, from_tick, to_tick)
    if out_dir is None:
        return _replay_in_memory(
            route, run, scene, replay_config, window, reverse, explain, on_start, progress
        )
    check_output_path(out_dir, force, [route, run, scene_config])
    followed, result = replay_to_dir(
        route,
        run,
        out_dir,
        scene,
        replay_config,
        reverse=reverse,
        window=window,
        overrides=settings,
        explain=explain,
        force=force,
        on_start=on_start,
        progress=progress,
    )
    return Replay(followed, result, Path(out_dir))


def replay_sweep(
    route: Route | PathLike,
    runs: Sequence[PathLike],
    sweeps: Mapping[str, Sequence[str]],
    out_dir: PathLike | None = None,
    *,
    config: ReplayConfig | None = None,
    scene_config: SceneConfig | PathLike | None = None,
    settings: Mapping[str, Setting] | None = None,
    reverse: bool = False,
    pass_number: int | None = None,
    from_tick: int | None = None,
    to_tick: int | None = None,
    jobs: int | None = None,
    executor: Executor | None = None,
    force: bool = False,
    progress: Callable[[int], None] | None = None,
) -> Sweep:
    """Replay a route for every combination of swept settings on every run, as
    ``routetools replay ROUTE RUN_DIR... --sweep KEY=V1,V2``: the rows of ``sweep.csv``.

    Args:
        route: the route (a direct route with ``reverse``, reversed per combination, so
            that ``min_period`` can be swept), or the path of its file.
        runs: the run directories (the ``run`` column names them as given).
        sweeps: each swept key and its values, as ``--sweep`` takes them
            (``{"delta_cells": ["4", "6"]}``; empty: one combination).
        out_dir: write the sweep directory (sweep.csv, sweep.json).
        config, scene_config, settings, reverse: as :func:`replay_route`'s.
        pass_number, from_tick, to_tick: as :func:`replay_route`'s, for every run.
        jobs: worker processes (default: every CPU); 1 runs in this process.
        executor: run on this executor (``routetools.executor``) instead of a local pool.
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(1)`` as each row is done.

    Raises:
        ValidationError: an unknown setting or a bad value (``parameter`` names it).
        ReplayError: settings that do not go together, a key both set and swept, frames
            that select nothing.
        RunFormatError, FileFormatError: a path to no valid run or route.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.replay import FrameWindow, Sweep, combinations, run_sweep

    given = settings or {}
    scene, replay_config = _configs(scene_config, config, given, sweeps, reverse)
    check_output_path(out_dir, force, [route, *runs, scene_config])
    window = FrameWindow(pass_number, from_tick, to_tick)
    names = [os.fspath(r) for r in runs]
    rows = run_sweep(
        route_of(route),
        names,
        scene,
        replay_config,
        sweeps,
        reverse=reverse,
        window=window,
        jobs=jobs,
        progress=progress,
        executor=executor,
    )
    if out_dir is not None:
        _write_sweep(Path(out_dir), route, names, reverse, window, given, sweeps, rows, force)
    return Sweep(
        tuple(sweeps),
        tuple(rows),
        tuple(names),
        len(combinations(sweeps)),
        None if out_dir is None else Path(out_dir),
    )


def _configs(
    scene_config: SceneConfig | PathLike | None,
    config: ReplayConfig | None,
    settings: Mapping[str, Setting],
    sweeps: Mapping[str, Sequence[str]] | None,
    reverse: bool,
) -> tuple[SceneConfig, ReplayConfig]:
    """The scene and replay configurations of a replay or sweep (``None``: the defaults),
    with ``settings`` applied and every swept value checked (``apply_settings``)."""
    from routetools.replay import ReplayConfig, apply_settings

    return apply_settings(
        scene_config_of(scene_config), config or ReplayConfig(), settings, sweeps, reverse
    )


def _replay_in_memory(
    route: Route | PathLike,
    run: Run | PathLike,
    scene: SceneConfig,
    config: ReplayConfig,
    window: FrameWindow,
    reverse: bool,
    explain: bool,
    on_start: Callable[[int], None] | None,
    progress: Callable[[int], None] | None,
) -> Replay:
    """:func:`replay_route` without an output directory: the replay, written nowhere."""
    from routetools.replay import Replay, replay_run

    followed, result = replay_run(
        route_of(route),
        run_of(run),
        scene,
        config,
        reverse=reverse,
        window=window,
        explain=explain,
        on_start=on_start,
        progress=progress,
    )
    return Replay(followed, result)


def _write_sweep(
    out_dir: Path,
    route: Route | PathLike,
    names: list[str],
    reverse: bool,
    window: FrameWindow,
    settings: Mapping[str, Setting],
    sweeps: Mapping[str, Sequence[str]],
    rows: Sequence[SweepRow],
    force: bool,
) -> None:
    """Write :func:`replay_sweep`'s directory: ``sweep.csv`` of ``rows`` and ``sweep.json``
    (the route's file when it was given as one, the runs, the window and the settings)."""
    from routetools.replay import sweep_csv, sweep_meta, write_sweep_dir

    source = os.fspath(route) if isinstance(route, str | os.PathLike) else None
    meta = sweep_meta(source, names, reverse, window, settings, sweeps, len(rows))
    write_sweep_dir(out_dir, sweep_csv(list(sweeps), rows), meta, force=force)
