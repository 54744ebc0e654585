"""The stages as functions: ``import routetools as rt`` and call them (the CLI calls these).

Each function takes model objects or paths and returns model objects; those that can write
their output do so only when given ``out_dir`` (atomically, and never over an existing
output without ``force=True``, as the commands do)::

    import routetools as rt

    run = rt.ingest_bag(rt.sample_path("recordings/out.mcap"))
    route = rt.build_route(run)
    back = rt.reverse_route(route)
    result = rt.replay_route(route, run)
    result.followed, result.reached_goal, result.timeline

Heavy libraries (pandas, OpenCV, matplotlib) are imported by the functions that need them,
so importing this module is light. See ``docs/api.md``.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.errors import Param, SimError
from routetools.io.samples import sample_path
from routetools.pipeline import run_pipeline
from routetools.reverse.method import Method, Mirror, Predicted, ReverseMethod

if TYPE_CHECKING:
    import pandas as pd

    from routetools.executor import Executor
    from routetools.export import FoxgloveSummary, FramesSummary
    from routetools.ingest import IngestOptions
    from routetools.ingest.batch import BatchItem, IngestBatch
    from routetools.ingest.readers.bag import BagListing
    from routetools.ingest.survey import DictionarySurvey
    from routetools.model import Route, Run
    from routetools.model.outcome import RunResult, Table1
    from routetools.model.world import World
    from routetools.render import RenderOptions, RenderSummary
    from routetools.replay import Replay, ReplayConfig, Setting, Sweep
    from routetools.report import ReportSummary
    from routetools.report.compare import CompareSummary
    from routetools.scene import SceneConfig
    from routetools.scene.segmentation import Segmentation
    from routetools.sim.sensitivity import SensitivityStudy
    from routetools.sim.simulate import SimResult

PathLike = str | os.PathLike[str]

__all__ = [
    "Experiment",
    "Inspection",
    "Method",
    "Mirror",
    "Predicted",
    "Replay",
    "ReverseMethod",
    "Sweep",
    "build_route",
    "build_routes",
    "compare",
    "export_foxglove",
    "export_frames",
    "export_tum",
    "ingest_bag",
    "ingest_batch",
    "ingest_images",
    "ingest_log",
    "inspect_recording",
    "load_route",
    "load_world",
    "read_run",
    "render_run",
    "replay_route",
    "replay_sweep",
    "reverse_route",
    "run_experiment",
    "run_pipeline",
    "run_sensitivity",
    "sample_path",
    "simulate",
    "write_report",
]


def _write_ingested(run: Run, out_dir: PathLike | None, force: bool) -> Run:
    if out_dir is None:
        return run
    from routetools.io.rundir import write_run

    write_run(Path(out_dir), run, force=force)
    return dataclasses.replace(run, path=Path(out_dir))


def _check_output(out_dir: PathLike | None, force: bool, inputs: Sequence[Any]) -> None:
    if out_dir is not None:
        from routetools.io.files import check_output

        check_output(Path(out_dir), force, [i for i in inputs if isinstance(i, str | os.PathLike)])


def ingest_bag(
    path: PathLike,
    out_dir: PathLike | None = None,
    *,
    options: IngestOptions | None = None,
    force: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
) -> Run:
    """Ingest a ROS 1 / ROS 2 bag or an MCAP file into a run, as ``routetools ingest bag``.

    Args:
        path: a ROS 1 ``.bag``, a ROS 2 bag directory, a ``.db3`` or an ``.mcap`` file.
        out_dir: write the run there too (the returned run then has that ``path``);
            ``None``: nothing is written.
        options: the ingest options (``IngestOptions(ids=parse_ids("1-9"), end_s=2.0)``:
            :class:`~routetools.ingest.IngestOptions`); ``None``: the defaults.
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are detected.

    Raises:
        MissingRecordingError: ``path`` (or ``camera_info``) does not exist (also a
            :class:`FileNotFoundError`).
        IngestError: a recording that cannot be read (no camera, no calibration, a
            corrupt bag).
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.ingest import IngestOptions
    from routetools.ingest import ingest_bag as ingest

    options = options or IngestOptions()
    _check_output(out_dir, force, [path, options.camera_info])
    return _write_ingested(ingest(Path(path), options, progress), out_dir, force)


def ingest_images(
    path: PathLike,
    camera_info: PathLike,
    out_dir: PathLike | None = None,
    *,
    options: IngestOptions | None = None,
    force: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
) -> Run:
    """Ingest a folder of camera frames (in name order) with its calibration file, as
    ``routetools ingest images``.

    Args:
        path: the folder of images (PNG, JPEG...), taken in name order.
        camera_info: the calibration (a ROS camera_info YAML or an OpenCV file).
        out_dir: write the run there too (the returned run then has that ``path``);
            ``None``: nothing is written.
        options: the ingest options, as :func:`ingest_bag`'s (its ``camera_info`` is
            ``camera_info``); its ``timestamps``, a CSV of ``file,t_s,compass_deg``
            (``None``: frames 0.1 s apart, the compass unknown).
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are detected.

    Raises:
        MissingRecordingError: the folder, the calibration or the timestamps file does not
            exist (also a :class:`FileNotFoundError`).
        IngestError: an unusable calibration or timestamps file, an unreadable image.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.ingest import IngestOptions
    from routetools.ingest import ingest_images as ingest

    settings = dataclasses.replace(options or IngestOptions(), camera_info=Path(camera_info))
    _check_output(out_dir, force, [path, camera_info, settings.timestamps])
    return _write_ingested(ingest(Path(path), settings, progress), out_dir, force)


def ingest_log(
    path: PathLike,
    out_dir: PathLike | None = None,
    *,
    force: bool = False,
    ids: str | Iterable[int] | None = None,
    cell_size: float | None = None,
    tick: float | None = None,
    start: float | None = None,
    end: float | None = None,
) -> Run:
    """Ingest another simulator's CSV / JSONL log, as ``routetools ingest log``.

    Args:
        path: the log (``.csv``, ``.tsv`` or ``.jsonl``; layout in ``docs/ingest.md``).
        out_dir: write the run there too (the returned run then has that ``path``);
            ``None``: nothing is written.
        force: replace an existing ``out_dir`` that routetools wrote.
        ids: the landmark ids kept (``"1-9"``, ``[1, 2]``; default: all).
        cell_size: metres per cell (default: the log's header, else 0.1).
        tick: seconds per tick (default: the log's header, else 0.1).
        start, end: keep the ticks from / up to these seconds after the first.

    Raises:
        MissingRecordingError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        IngestError: a bad option value, or a log that breaks its layout (the message names
            the line and column).
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.ingest import IngestOptions, parse_ids
    from routetools.ingest import ingest_log as ingest

    text = ids if ids is None or isinstance(ids, str) else ",".join(map(str, sorted(ids)))
    settings = IngestOptions(
        ids=parse_ids(text), cell_m=cell_size, tick_s=tick, start_s=start, end_s=end
    )
    _check_output(out_dir, force, [path])
    return _write_ingested(ingest(Path(path), settings), out_dir, force)


def ingest_batch(
    inputs: PathLike | Sequence[PathLike],
    out_dir: PathLike,
    *,
    options: IngestOptions | None = None,
    jobs: int | None = None,
    force: bool = False,
    executor: Executor | None = None,
    on_start: Callable[[int], None] | None = None,
    on_done: Callable[[BatchItem], None] | None = None,
) -> IngestBatch:
    """Ingest many bags into ``out_dir/<name>/`` runs and ``out_dir/manifest.csv``, as
    ``routetools ingest batch``: an input already complete is skipped (unless ``force``), a
    bad one is reported in its row and the others go on (see
    :mod:`routetools.ingest.batch`).

    Args:
        inputs: bags (as :func:`ingest_bag` takes them) or glob patterns of them
            (``"bags/*.mcap"``): one, or several; run names (a file's stem) must differ.
        out_dir: the batch directory (created; an earlier batch is resumed).
        options: the ingest options of every input, as :func:`ingest_bag`'s (its ``jobs``
            is ignored: each input is one task); resuming with other options is refused.
        jobs: worker processes (default: every CPU).
        force: ingest complete inputs again, and replace their runs.
        executor: run on this executor (``routetools.executor``) instead of a local pool.
        on_start: called with the number of inputs, before the first is ingested.
        on_done: called with each input's row once it is ingested, skipped or failed.

    Raises:
        IngestError: a pattern that matches nothing, two inputs of one name, a batch
            resumed with other options (all before any input is ingested).
        OutputExistsError: ``out_dir`` is no batch directory, or it is an input.
    """
    from routetools.ingest.batch import IngestBatch, expand_inputs
    from routetools.ingest.batch import ingest_batch as ingest

    given = [inputs] if isinstance(inputs, str | os.PathLike) else list(inputs)
    paths = expand_inputs([os.fspath(i) for i in given])
    if on_start is not None:
        on_start(len(paths))
    items = ingest(
        paths, Path(out_dir), options, force=force, executor=executor, jobs=jobs, on_done=on_done
    )
    return IngestBatch(Path(out_dir), tuple(items))


@dataclass(frozen=True, slots=True)
class Inspection:
    """What a bag holds: its topics and what ingest would use them for and, when asked
    for, which ArUco dictionary finds its markers."""

    listing: BagListing
    survey: DictionarySurvey | None = None
    """Every dictionary family tried on a few frames (``None``: not asked for)."""


def inspect_recording(path: PathLike, *, detect: bool = False) -> Inspection:
    """List a bag's topics, types, counts and duration, and which topics ingest would use,
    as ``routetools ingest inspect``.

    Args:
        path: a ROS 1 ``.bag``, a ROS 2 bag directory, a ``.db3`` or an ``.mcap`` file.
        detect: also try every predefined ArUco dictionary family on up to 30 frames spread
            over the recording (:func:`routetools.ingest.survey.survey_dictionaries`).

    Raises:
        MissingRecordingError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        IngestError: a bag that cannot be read, or ``detect`` on a bag without a camera.
    """
    from routetools.errors import IngestError
    from routetools.ingest import IngestOptions, inspect_bag
    from routetools.ingest.readers import READERS
    from routetools.ingest.survey import survey_dictionaries

    listing = inspect_bag(Path(path))
    if not detect:
        return Inspection(listing)
    if listing.camera is None:
        raise IngestError(f"{path} has no camera topic, so there is nothing to detect.")
    with READERS["bag"](Path(path), IngestOptions()) as reader:
        total = next(i.count for i in listing.topics if i.topic == listing.camera)
        return Inspection(listing, survey_dictionaries(reader.frames(), total))


def read_run(path: PathLike) -> Run:
    """Read a run directory (``routetools.run``).

    Args:
        path: the run directory.

    Raises:
        MissingRunError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        RunFormatError: a missing file or column, a wrong type, an unknown version (the
            message names the file and column).
    """
    from routetools.io.rundir import read_run as read

    return read(Path(path))


def load_route(path: PathLike) -> Route:
    """Read a route file (``routetools.route`` JSON).

    Args:
        path: the route file.

    Raises:
        MissingFileError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        FileFormatError: a file that is not UTF-8 JSON, or too large.
        ValidationError: a document that breaks the format (every problem listed).
    """
    from routetools.io.routefile import load_route as load

    return load(Path(path))


def load_world(path: PathLike) -> World:
    """Read a world file (``routetools.world`` YAML) of the simulator.

    Args:
        path: the world file.

    Raises:
        MissingFileError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        FileFormatError: an empty file, not UTF-8 YAML, or too large.
        ValidationError: a document that breaks the format (every problem listed).
    """
    from routetools.io.worldfile import load_world as load

    return load(Path(path))


def _scene_config(
    config: SceneConfig | PathLike | None, settings: Mapping[str, str | float] | None = None
) -> SceneConfig:
    from routetools.scene import SceneConfig, config_with_overrides, load_scene_config

    if not isinstance(config, SceneConfig):
        config = load_scene_config(None if config is None else Path(config))
    return config_with_overrides(config, settings) if settings else config


def _run(run: Run | PathLike) -> Run:
    return read_run(run) if isinstance(run, str | os.PathLike) else run


def _route(route: Route | PathLike) -> Route:
    return load_route(route) if isinstance(route, str | os.PathLike) else route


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
    scene_config = _scene_config(config, settings)
    _check_output(out_path, force, [run, config])
    route = build(_run(run), scene_config, segmentation, pass_number)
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
    scene_config = _scene_config(config, settings)
    _check_output(out_dir, force, [run, config])
    routes = build(_run(run), scene_config, segmentation, pass_number)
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

    _check_output(out_path, force, [route])
    back = reverse(_route(route), min_period_ticks, now_tick, method=method)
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
    from routetools.replay import (
        FrameWindow,
        Replay,
        ReplayConfig,
        apply_settings,
        replay_run,
        replay_to_dir,
    )

    scene, replay_config = apply_settings(
        _scene_config(scene_config), config or ReplayConfig(), settings or {}, reverse=reverse
    )
    window = FrameWindow(pass_number, from_tick, to_tick)
    if out_dir is None:
        followed, result = replay_run(
            _route(route),
            _run(run),
            scene,
            replay_config,
            reverse=reverse,
            window=window,
            explain=explain,
            on_start=on_start,
            progress=progress,
        )
        return Replay(followed, result)
    _check_output(out_dir, force, [route, run, scene_config])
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
    from routetools.replay import (
        FrameWindow,
        ReplayConfig,
        Sweep,
        apply_settings,
        combinations,
        run_sweep,
        sweep_csv,
        sweep_meta,
        write_sweep_dir,
    )

    given = settings or {}
    scene, replay_config = apply_settings(
        _scene_config(scene_config), config or ReplayConfig(), given, sweeps, reverse
    )
    _check_output(out_dir, force, [route, *runs, scene_config])
    window = FrameWindow(pass_number, from_tick, to_tick)
    names = [os.fspath(r) for r in runs]
    rows = run_sweep(
        _route(route),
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
        source = os.fspath(route) if isinstance(route, str | os.PathLike) else None
        meta = sweep_meta(source, names, reverse, window, given, sweeps, len(rows))
        write_sweep_dir(Path(out_dir), sweep_csv(list(sweeps), rows), meta, force=force)
    return Sweep(
        tuple(sweeps),
        tuple(rows),
        tuple(names),
        len(combinations(sweeps)),
        None if out_dir is None else Path(out_dir),
    )


def simulate(
    world: World | PathLike,
    seed: int = 0,
    profile: str = "paper",
    *,
    heading_deg: float = 0.0,
    ticks: int = 20000,
    passes: int = 4,
    ablation: str = "none",
    reverse_method: str = "mirror",
    noise_scale: float = 1.0,
    displace_cells: float = 0.0,
    base_view_cells: float | None = None,
    record: bool = True,
    out_dir: PathLike | None = None,
    force: bool = False,
) -> SimResult:
    """Simulate one foraging run, as ``routetools sim run``.

    The result has the ``outcome`` (category, passes, round trips...), the scout's
    ``direct`` route and homing's ``back`` route, and (with ``record``) the tables:
    ``result.to_run()`` is the run.

    Args:
        world: a world, or the path of its file.
        seed: the seed of everything random.
        profile: the animat, ``paper`` or ``odometry``.
        heading_deg: the start heading, degrees clockwise from north.
        ticks: the most ticks the run lasts.
        passes: the passes of the task once a route is memorised.
        ablation: what homing leaves out: ``none``, ``no-reverse-route``, ``no-fallback``.
        reverse_method: homing's reverse route, ``mirror`` or ``predicted``.
        noise_scale: multiplies every error of the robot error model (1: the default
            model; 0: the ideal animat; ``docs/sim.md``).
        displace_cells: at the resource, before homing, carry the animat this far in a
            random direction (seeded); it is not told.
        base_view_cells: see the base only from this near (cells; ``None``: as its marker
            through the camera model).
        record: keep the frames, sightings and events (always, with ``out_dir``).
        out_dir: write the run directory there.
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        SimError: a bad option (``parameter`` names it) or an unusable world.
        FileFormatError, ValidationError: ``world`` is a path to no valid world file.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.sim.config import SimOptions
    from routetools.sim.experiment import write_sim_run
    from routetools.sim.simulate import simulate as run_simulation

    options = SimOptions(
        seed=seed,
        heading_deg=heading_deg % 360.0,
        ticks=ticks,
        passes=passes,
        record=record or out_dir is not None,
        profile=profile,
        ablation=ablation,
        reverse_method=reverse_method,
        noise_scale=noise_scale,
        displace_cells=displace_cells,
        base_view_cells=base_view_cells,
    )
    _check_output(out_dir, force, [world])
    loaded = load_world(world) if isinstance(world, str | os.PathLike) else world
    result = run_simulation(loaded, options)
    if out_dir is not None:
        source = os.fspath(world) if isinstance(world, str | os.PathLike) else None
        write_sim_run(Path(out_dir), result, source, force=force)
    return result


def render_run(
    run: Run | PathLike,
    out_path: PathLike,
    options: RenderOptions | None = None,
    *,
    pass_number: int | None = None,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> RenderSummary:
    """Render a simulated run's camera frames (ArUco markers on the landmarks, the resource
    and the base) into a real bag, as ``routetools sim render``.

    Args:
        run: a simulated run (its ``meta.world``), or the path of its directory.
        out_path: the bag: ``X.mcap`` (ROS 2 MCAP), ``X.db3`` or a directory (ROS 2
            SQLite), ``X.bag`` (ROS 1), as ``options.bag_format`` says.
        options: a :class:`~routetools.render.RenderOptions` (image size, field of view,
            dictionary, marker size, image and bag format...; ``None``: the defaults).
        pass_number: render only the frames of this pass (the run's ``pass`` column).
        force: replace an existing ``out_path`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are rendered.

    Raises:
        SimError: a run without a world, or without that pass.
        RunFormatError: ``run`` is a path that is no readable run directory.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.render import render_run as render
    from routetools.render import select_pass

    _check_output(out_path, force, [run])
    loaded = _run(run)
    if pass_number is not None:
        loaded = select_pass(loaded, pass_number)
    return render(loaded, Path(out_path), options, force=force, progress=progress)


@dataclass(frozen=True, slots=True)
class Experiment:
    """The runs of an experiment (every world, ``runs`` headings each, per combination of
    profile and ablation) and the paper's Table 1 of them."""

    rows: tuple[RunResult, ...]
    """One result per run, by combination, world and run."""
    combinations: tuple[tuple[str, str], ...]
    """The (profile, ablation) pairs run; the first is the headline."""
    out_dir: Path | None = None
    where: tuple[str, ...] = ()
    """Which worker ran each run, as :attr:`rows` (``routetools.executor``)."""

    @property
    def results(self) -> pd.DataFrame:
        """``results.csv`` as a table: one row per run, its columns
        (:data:`routetools.model.outcome.RESULT_COLUMNS`)."""
        import pandas as pd

        from routetools.model.outcome import RESULT_COLUMNS, RunResult

        names = [f.name for f in dataclasses.fields(RunResult)]
        return pd.DataFrame(
            [[getattr(r, n) for n in names] for r in self.rows], columns=list(RESULT_COLUMNS)
        ).assign(category=[r.category.value for r in self.rows])

    def _members(self, profile: str | None, ablation: str | None) -> list[RunResult]:
        head_profile, head_ablation = self.combinations[0]
        wanted = (profile or head_profile, ablation or head_ablation)
        if wanted not in self.combinations:
            raise SimError(
                f"the experiment ran no profile {wanted[0]!r} with ablation "
                f"{wanted[1]!r}; it ran "
                f"{', '.join(f'{p}/{a}' for p, a in self.combinations)}."
            )
        return [r for r in self.rows if (r.profile, r.ablation) == wanted]

    def table1(self, profile: str | None = None, ablation: str | None = None) -> Table1:
        """The paper's Table 1 (rows, return rate, full-success rate, route share) of one
        combination: by default the first (the headline, as ``table1.md``)."""
        from routetools.model.outcome import table1

        return table1(self._members(profile, ablation))

    def summary(self, profile: str | None = None, ablation: str | None = None) -> dict[str, Any]:
        """The headline figures of one combination (default: the first) as ``report``'s
        ``summary.json`` has them, plus ``profile``, ``ablation`` and, per combination,
        its return rate, full-success rate and route share (``combinations``)."""
        from routetools.model.outcome import table1
        from routetools.report.tables import summary_document

        members = self._members(profile, ablation)
        first = members[0] if members else None
        document = {
            "profile": first.profile if first else (profile or self.combinations[0][0]),
            "ablation": first.ablation if first else (ablation or self.combinations[0][1]),
            **summary_document(table1(members), members),
        }
        document["combinations"] = []
        for p, a in self.combinations:
            rows = [r for r in self.rows if (r.profile, r.ablation) == (p, a)]
            figures = summary_document(table1(rows), rows)
            document["combinations"].append(
                {
                    "profile": p,
                    "ablation": a,
                    "runs": len(rows),
                    **{
                        k: figures[k]
                        for k in ("return_rate", "full_success_rate", "route_share", "scenes_share")
                    },
                }
            )
        return document


def run_experiment(
    worlds: Iterable[World | PathLike] | World | PathLike,
    runs: int = 5,
    profile: str | Sequence[str] = "paper",
    jobs: int | None = None,
    *,
    ablation: str | Sequence[str] = "none",
    seed: int = 0,
    ticks: int = 20000,
    passes: int = 4,
    reverse_method: str = "mirror",
    noise_scale: float = 1.0,
    displace_cells: float = 0.0,
    base_view_cells: float | None = None,
    out_dir: PathLike | None = None,
    keep_runs: bool = False,
    force: bool = False,
    on_progress: Callable[[int, int], None] | None = None,
    executor: Executor | None = None,
) -> Experiment:
    """Run the paper's experiment, as ``routetools sim experiment``: every world ``runs``
    times (evenly spaced start headings) per profile and ablation.

    Args:
        worlds: the worlds, or paths of their files (one, or several).
        runs: runs per world (at least 1), with evenly spaced start headings.
        profile: the profiles: a name, a comma-separated list or a list.
        jobs: worker processes (default: every CPU).
        ablation: the ablations of homing, as ``profile``.
        seed, ticks, passes, reverse_method: as :func:`simulate`'s.
        noise_scale, displace_cells, base_view_cells: as :func:`simulate`'s.
        out_dir: write the experiment directory (results.csv, table1.md, ablation.md...).
        keep_runs: also write every run directory under ``out_dir/runs/``.
        force: replace an existing ``out_dir`` that routetools wrote.
        on_progress: called as ``on_progress(done, total)`` as runs finish.
        executor: run on this executor (``routetools.executor``) instead of a local pool.

    Raises:
        SimError: no world, no profile or ablation, an unknown one, fewer than one run, or
            a bad option.
        FileFormatError, ValidationError: a path to no valid world file.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.model.world import World
    from routetools.sim.config import SimOptions
    from routetools.sim.experiment import check_runs, write_experiment
    from routetools.sim.experiment import run_experiment as run
    from routetools.sim.profiles import ABLATIONS, PROFILES, choices_of

    worlds = [worlds] if isinstance(worlds, str | os.PathLike | World) else list(worlds)
    profiles = choices_of("profile", profile, PROFILES)
    ablations = choices_of("ablation", ablation, ABLATIONS)
    check_runs(runs)
    if not worlds:
        raise SimError("an experiment needs at least one world.")
    combinations = [(p, a) for p in profiles for a in ablations]
    _check_output(out_dir, force, list(worlds))
    loaded = [load_world(w) if isinstance(w, str | os.PathLike) else w for w in worlds]
    files = [os.fspath(w) if isinstance(w, str | os.PathLike) else None for w in worlds]
    options = SimOptions(
        seed=seed,
        ticks=ticks,
        passes=passes,
        record=False,
        profile=profiles[0],
        ablation=ablations[0],
        reverse_method=reverse_method,
        noise_scale=noise_scale,
        displace_cells=displace_cells,
        base_view_cells=base_view_cells,
    )
    total = len(loaded) * runs * len(combinations)
    on_done = None if on_progress is None else (lambda done: on_progress(done, total))
    if out_dir is None:
        result = run(
            loaded,
            options,
            runs=runs,
            jobs=jobs,
            world_files=files,
            on_done=on_done,
            combinations=combinations,
            executor=executor,
        )
    else:
        result = write_experiment(
            Path(out_dir),
            loaded,
            files,
            options,
            runs=runs,
            jobs=jobs,
            keep_runs=keep_runs,
            force=force,
            on_done=on_done,
            combinations=combinations,
            executor=executor,
        )
    return Experiment(
        result.results,
        tuple(combinations),
        None if out_dir is None else Path(out_dir),
        result.where,
    )


def run_sensitivity(
    worlds: Iterable[World | PathLike] | World | PathLike,
    out_dir: PathLike,
    sweeps: Sequence[str] | Mapping[str, Sequence[float]],
    *,
    ablation: str | Sequence[str] = "none",
    runs: int = 5,
    ticks: int = 20000,
    passes: int = 4,
    seed: int = 0,
    profile: str = "paper",
    reverse_method: str = "mirror",
    noise_scale: float = 1.0,
    displace_cells: float = 0.0,
    base_view_cells: float | None = None,
    jobs: int | None = None,
    force: bool = False,
    on_progress: Callable[[int, int], None] | None = None,
    executor: Executor | None = None,
) -> SensitivityStudy:
    """Run a sensitivity study, as ``routetools sim sensitivity``, and write its directory:
    the experiment over the product of the swept values, every ablation at every grid point
    over every world ``runs`` times on the same seeds. Returns the study (its ``rows()``
    are ``sensitivity.csv``'s).

    Args:
        worlds: the worlds, or paths of their files (one, or several).
        out_dir: the study directory to write.
        sweeps: ``KEY=V1,V2,...`` strings or a ``{key: values}`` mapping; keys:
            ``noise_scale``, ``displace_cells``, ``base_view_cells``, any field of
            ``RobotErrors``, ``ControlConfig`` or ``AnimatConfig`` (``docs/sim.md``).
        ablation: the ablations run at every grid point: a name, a comma-separated list
            or a list.
        runs: runs per world, with evenly spaced start headings.
        ticks, passes, seed, profile, reverse_method: as :func:`simulate`'s.
        noise_scale, displace_cells, base_view_cells: as :func:`simulate`'s, for the keys
            not swept.
        jobs: worker processes (default: every CPU).
        force: replace an existing ``out_dir`` that routetools wrote.
        on_progress: called as ``on_progress(done, total)`` as runs finish.
        executor: run on this executor (``routetools.executor``) instead of a local pool.

    Raises:
        SimError: a bad sweep, setting, world list or ablation.
        FileFormatError, ValidationError: a path to no valid world file.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.model.world import World
    from routetools.sim.config import SimOptions
    from routetools.sim.profiles import ABLATIONS, choices_of
    from routetools.sim.sensitivity import grid, parse_sweeps, write_sensitivity

    worlds = [worlds] if isinstance(worlds, str | os.PathLike | World) else list(worlds)
    ablations = choices_of("ablation", ablation, ABLATIONS)
    grid_of = (
        parse_sweeps(list(sweeps))
        if not isinstance(sweeps, Mapping)
        else {k: tuple(float(v) for v in vs) for k, vs in sweeps.items()}
    )
    if not grid_of:
        raise SimError(Param("sweeps"), " needs at least one KEY=V1,V2,... to sweep.")
    options = SimOptions(
        seed=seed,
        ticks=ticks,
        passes=passes,
        record=False,
        profile=profile,
        reverse_method=reverse_method,
        noise_scale=noise_scale,
        displace_cells=displace_cells,
        base_view_cells=base_view_cells,
    )
    _check_output(out_dir, force, list(worlds))
    loaded = [load_world(w) if isinstance(w, str | os.PathLike) else w for w in worlds]
    files = [os.fspath(w) if isinstance(w, str | os.PathLike) else None for w in worlds]
    total = len(grid(grid_of)) * len(ablations) * len(loaded) * runs
    return write_sensitivity(
        Path(out_dir),
        loaded,
        files,
        options,
        grid_of,
        ablations,
        runs,
        jobs=jobs,
        force=force,
        on_done=None if on_progress is None else (lambda done: on_progress(done, total)),
        executor=executor,
    )


def write_report(
    path: PathLike,
    out_dir: PathLike,
    formats: str | Sequence[str] = "pdf,png,svg",
    force: bool = False,
) -> ReportSummary:
    """Write the report (tables, figures, ``index.html``) of an experiment, run, replay or
    sweep directory, as ``routetools report``.

    Args:
        path: the experiment, run, replay or sweep directory.
        out_dir: the report directory to create.
        formats: figure formats (``"pdf,png"`` or a list); PNG always.
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        ReportError: an unknown format (``parameter`` names it), or ``path`` is none of the
            directories a report is made of.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.io.files import check_output
    from routetools.report import parse_formats
    from routetools.report import write_report as write

    wanted = parse_formats(formats if isinstance(formats, str) else ",".join(formats))
    check_output(Path(out_dir), force, [path])
    return write(Path(path), Path(out_dir), wanted, force=force)


def compare(
    inputs: Sequence[PathLike],
    out_dir: PathLike,
    formats: str | Sequence[str] = "pdf,png,svg",
    force: bool = False,
) -> CompareSummary:
    """Compare experiments, sweeps or replays against the first, as ``routetools compare``:
    return rate, full success, route share (or routes followed) with Wilson intervals and
    Fisher exact p-values; writes ``compare.md``, ``compare.csv``, the figure and
    ``index.html`` into ``out_dir``.

    Args:
        inputs: experiment, sweep or replay directories; the first is the reference.
        out_dir: the comparison directory to create.
        formats: figure formats (``"pdf,png"`` or a list); PNG always.
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        ReportError: an unknown format (``parameter`` names it), no input, or an input that
            is no experiment, sweep or replay directory.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.report import parse_formats
    from routetools.report.compare import write_compare

    wanted = parse_formats(formats if isinstance(formats, str) else ",".join(formats))
    _check_output(out_dir, force, list(inputs))
    return write_compare([Path(i) for i in inputs], Path(out_dir), wanted, force=force)


def _beside(
    run: Run | PathLike, given: Route | PathLike | None, name: str
) -> Route | PathLike | None:
    """``given``, else the route file ``name`` in the run's directory when the run is given
    by a path and the file is there (ingest and sim write ``route.json``, ``back.json``)."""
    if given is None and isinstance(run, str | os.PathLike) and (Path(run) / name).is_file():
        return Path(run) / name
    return given


def export_foxglove(
    run: Run | PathLike,
    out_path: PathLike,
    *,
    bag: PathLike | None = None,
    route: Route | PathLike | None = None,
    back: Route | PathLike | None = None,
    replay: PathLike | None = None,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FoxgloveSummary:
    """Write a run as an MCAP file for Foxglove, as ``routetools export foxglove``: camera
    frames with the sightings drawn, the trajectory, landmarks, the route's scenes and a
    replay's verdicts (the topics in ``docs/export.md``).

    Args:
        run: the run, or the path of its directory.
        out_path: the MCAP file to write.
        bag: the bag the run was ingested from (its camera frames); ``None`` for a
            simulated run, whose frames are rendered.
        route: the memorised (direct) route, or its file; ``None``: ``RUN_DIR/route.json``
            when ``run`` is a directory that has one.
        back: the reverse route, or its file; ``None``: ``RUN_DIR/back.json`` likewise.
        replay: a replay directory whose verdicts become a ``foxglove.Log`` topic.
        force: replace an existing ``out_path`` that routetools wrote.
        progress: called as ``progress(done, total)`` as camera frames are written.

    Raises:
        ExportError: the frames cannot be had (no bag for a recorded run, a bag without
            them), or the run has no frames.
        RunFormatError, FileFormatError, ValidationError: a path to no valid run, route or
            replay directory.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.export import write_foxglove
    from routetools.io.replayfile import read_replay_dir

    route = _beside(run, route, "route.json")
    back = _beside(run, back, "back.json")
    _check_output(out_path, force, [run, bag, route, back, replay])
    loaded = _run(run)
    direct = None if route is None else _route(route)
    reverse = None if back is None else _route(back)
    replayed = read_replay_dir(Path(replay)) if replay is not None else None
    return write_foxglove(
        loaded,
        Path(out_path),
        bag=None if bag is None else Path(bag),
        route=direct,
        back=reverse,
        replay=replayed,
        force=force,
        progress=progress,
    )


def export_frames(
    run: Run | PathLike,
    out_dir: PathLike,
    *,
    bag: PathLike | None = None,
    every: int = 1,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FramesSummary:
    """Write a run's camera frames as PNG files with the detected markers drawn (outline,
    id, distance, edge and centre bearings), as ``routetools export frames``.

    Args:
        run: the run, or the path of its directory.
        out_dir: the directory to create (``frame_<tick>.png``, ``meta.json``).
        bag: the bag the run was ingested from; ``None`` for a simulated run (rendered).
        every: write every ``every``-th frame.
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are written.

    Raises:
        ExportError: the frames cannot be had (no bag for a recorded run, a bag without
            them).
        RunFormatError: ``run`` is a path that is no readable run directory.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.export import write_frames

    _check_output(out_dir, force, [run, bag])
    return write_frames(
        _run(run),
        Path(out_dir),
        bag=None if bag is None else Path(bag),
        every=every,
        force=force,
        progress=progress,
    )


def export_tum(run: Run | PathLike, out_path: PathLike, *, force: bool = False) -> int:
    """Write a run's trajectory in the TUM format (``t x y z qx qy qz qw``: seconds,
    metres, the yaw as a quaternion) for evo, as ``routetools export tum``; returns the
    number of poses written.

    Args:
        run: the run, or the path of its directory.
        out_path: the trajectory file to write.
        force: replace an existing ``out_path`` that routetools wrote.

    Raises:
        ExportError: a run without poses.
        RunFormatError: ``run`` is a path that is no readable run directory.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.export import write_tum

    _check_output(out_path, force, [run])
    return write_tum(_run(run), Path(out_path), force=force)


_STAGE_RECORDS = {"Replay": "routetools.replay.files", "Sweep": "routetools.replay.sweep"}
"""The results that live with their stage, by the module that defines them."""


def __getattr__(name: str) -> object:
    # a stage's result is imported when first asked for: the replay stage loads pandas
    if name in _STAGE_RECORDS:
        import importlib

        return getattr(importlib.import_module(_STAGE_RECORDS[name]), name)
    raise AttributeError(f"module 'routetools.api' has no attribute {name!r}")
