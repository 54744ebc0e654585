"""The pipeline: a recording in, a route, its reverse, their replays and a report out.

The stages are the library's, chained in one process (``routetools pipeline`` calls
:func:`run_pipeline`)::

    ingest OUT_RECORDING        -> OUT_DIR/out/        (routetools.run, + route.json, back.json)
    scene build out/            -> OUT_DIR/route.json  (the direct route)
    reverse route.json          -> OUT_DIR/back.json   (the route home)
    replay route.json on out/   -> OUT_DIR/replay-route/
    ingest BACK_RECORDING       -> OUT_DIR/back/       (only when given)
    reverse --method predicted  -> OUT_DIR/back-predicted.json
    replay back.json on back/   -> OUT_DIR/replay-back/             (mirror: the paper's)
    replay back-predicted.json  -> OUT_DIR/replay-back-predicted/   (on back/ too)
    report each of them         -> OUT_DIR/report/<name>/, OUT_DIR/report/index.html
    OUT_DIR/summary.json        what was done and how it came out

``OUT_DIR`` appears only when everything is written (nothing half-done is left behind).
"""

from __future__ import annotations

import dataclasses
import functools
import html
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.errors import MissingRecordingError
from routetools.io.samples import sample_path

if TYPE_CHECKING:
    from routetools.ingest import IngestOptions
    from routetools.model import Route, Run
    from routetools.replay import Loss, Replay, ReplayResult
    from routetools.scene import SceneConfig

PIPELINE_FORMAT = "routetools.pipeline"
PIPELINE_VERSION = 3
"""2 (2026-12-22): a replay's `log_reached_goal` is `reached_goal`, as in `outcome.json`;
3 (2026-12-22): the back leg is replayed with both reverse methods, each replay names its
`route_kind` and `method`, and `methods_sentence` says why the mirror route was lost."""
REPLAYS = {
    "out": (("replay-route", "route.json", None),),
    "back": (
        ("replay-back", "back.json", "mirror"),
        ("replay-back-predicted", "back-predicted.json", "predicted"),
    ),
}
"""Per leg: each replay directory, the route replayed on it and, for a reverse route, the
reverse method that made it (``mirror``, the paper's, or ``predicted``)."""

Progress = Callable[[str, int, int | None], None]
"""``progress(task, done, total)``: ``task`` names a stage (``ingest out.mcap``, ``replay
route.json``, ``report``), ``done`` counts its frames or reports, ``total`` may be unknown."""


@dataclass(frozen=True, slots=True)
class Leg:
    """One recording of the pipeline: its name in ``OUT_DIR`` and where it came from."""

    name: str
    source: Path


@dataclass(frozen=True, slots=True)
class PipelineResult:
    """What the pipeline made: the runs, the two routes, the replays and ``summary.json``."""

    out_dir: Path
    legs: tuple[Leg, ...]
    runs: dict[str, Run]
    """By leg (``out``, ``back``), each with its ``path`` in ``out_dir``."""
    route: Route
    back: Route
    """The reverse route by the paper's method (``mirror``)."""
    back_predicted: Route
    """The reverse route by ``predicted`` (``back-predicted.json``)."""
    replays: dict[str, Replay]
    """By replay directory (``replay-route``, ``replay-back``, ``replay-back-predicted``)."""
    summary: dict[str, Any]
    """The document written as ``summary.json``."""


def read_leg(
    source: Path, options: IngestOptions, progress: Callable[[int, int | None], None] | None = None
) -> Run:
    """A run from ``source``: a run directory as it is, a ``.csv``/``.jsonl`` log, or a bag."""
    from routetools.ingest import ingest_bag, ingest_log
    from routetools.io.rundir import read_run

    if source.is_dir() and (source / "meta.json").is_file():
        return read_run(source)
    if source.suffix.lower() in {".csv", ".jsonl"}:
        return ingest_log(source, options)
    return ingest_bag(source, options, progress)


def verdict(route: Route, result: ReplayResult) -> str:
    """One line on a replay: followed or not, where the log reached the goal or was lost."""
    followed = "followed" if result.followed else "not followed"
    lost = result.lost
    if result.reached_goal:
        text = f"{followed}; the log reached the {route.goal.value} at tick {result.goal_tick}"
        if lost is None:
            return text
        if result.followed:  # lost, then recognised again up to the goal
            return f"{text} (the route was lost at {_place(lost)} and found again)"
        return f"{text}, but the route was lost at {_place(lost)}"
    if lost is not None:
        return f"{followed}; lost at {_place(lost)}"
    return f"{followed}; the log ended before the goal"


def where_lost(result: ReplayResult) -> str:
    """Where a replay was first lost (``-`` when it never was): scene and tick, and whether
    the route was found again (a followed replay)."""
    if result.lost is None:
        return "-"
    again = " (found again)" if result.followed else ""
    return f"{_place(result.lost)}{again}"


def _place(loss: Loss) -> str:
    """Where a route was lost, as the verdicts say it: ``scene S, tick T``."""
    return f"scene {loss.scene}, tick {loss.tick}"


def methods_sentence(mirror: ReplayResult, predicted: ReplayResult) -> str:
    """Why the mirror route was lost or not followed (or that it was followed), from the
    replays' results: where it was lost and the replay's reason; else its first scene never
    recognised and how that view scored at its best while it was awaited; and whether the
    predicted route recognised that scene."""
    seen = {r.scene for r in mirror.recognised}
    if mirror.lost is not None:
        scene = mirror.lost.scene
        text = (
            f"The mirror route (the paper's) was lost at scene {scene} "
            f"(tick {mirror.lost.tick}): {mirror.lost.why}."
        )
    elif mirror.followed:
        return (
            f"The mirror route (the paper's) was followed: {mirror.scenes_recognised} of "
            f"{mirror.scene_count} scenes recognised."
        )
    else:
        missed = [k for k in range(mirror.scene_count) if k not in seen]
        scene = missed[0] if missed else mirror.scene_count - 1
        names = ", ".join(str(k) for k in missed)
        text = (
            f"The mirror route (the paper's) was not followed: scene{'s' * (len(missed) > 1)} "
            f"{names} never recognised"
        )
        # how its view scored while it was awaited: as the active scene, or as the next one
        scores = [(r.score, r) for r in mirror.timeline if r.scene == scene]
        scores += [(r.next_score, r) for r in mirror.timeline if r.scene == scene - 1]
        scores = [(score, r) for score, r in scores if not math.isnan(score)]
        if scores:
            score, best = max(scores, key=lambda item: (item[0], -item[1].tick))
            prefix = f"scene {scene}: "
            why = next(
                (p[len(prefix) :] for p in best.reasons.split(" | ") if p.startswith(prefix)),
                best.reasons,
            )
            text += f"; scene {scene} scored {score:.2f} at best (tick {best.tick}) but {why}"
        if mirror.reached_goal:
            text += f", and the log reached the base at tick {mirror.goal_tick}"
        text += "."
    at = next((r.tick for r in predicted.recognised if r.scene == scene), None)
    if at is not None:
        text += f" The predicted route recognised its scene {scene} at tick {at}."
    return text


def index_page(
    title: str,
    rows: list[tuple[str, str, str]],
    methods: list[tuple[str, ReplayResult]] | None = None,
) -> str:
    """``report/index.html``: with both reverse methods replayed, a table of the two and a
    sentence on why the mirror route was lost; then one line per part, linking to its
    own report page."""
    from routetools.report.html import Page

    page = Page(title)
    if methods is not None:
        page.table(
            ["reverse method", "followed", "scenes recognised", "where lost"],
            [
                [
                    method,
                    "yes" if r.followed else "no",
                    f"{r.scenes_recognised} of {r.scene_count}",
                    where_lost(r),
                ]
                for method, r in methods
            ],
        )
        page.paragraph(methods_sentence(methods[0][1], methods[1][1]))
    page.paragraph("Each part has its own report; open it from the list below.")
    page.parts.append(
        "<ul>"
        + "".join(
            f'<li><a href="{html.escape(link)}/index.html">{html.escape(name)}</a>: '
            f"{html.escape(text)}</li>"
            for name, link, text in rows
        )
        + "</ul>"
    )
    return page.render()


def run_pipeline(
    out_recording: str | os.PathLike[str] | None = None,
    back_recording: str | os.PathLike[str] | None = None,
    out_dir: str | os.PathLike[str] = "pipeline-out",
    *,
    config: SceneConfig | str | os.PathLike[str] | None = None,
    min_period_ticks: int = 50,
    formats: str | Sequence[str] = "pdf,png,svg",
    force: bool = False,
    options: IngestOptions | None = None,
    progress: Progress | None = None,
) -> PipelineResult:
    """Ingest the recordings, build the direct route, reverse it by both methods (``mirror``,
    the paper's, and ``predicted``), replay the direct route on its leg and both reverse
    routes on the return leg, and write the reports and ``summary.json`` into ``out_dir``
    (atomically).

    Args:
        out_recording: the outbound recording (a bag, ``.mcap``, ``.csv``/``.jsonl`` log or
            run directory); ``None`` = the bundled sample ``out.mcap`` (and, then,
            ``back.mcap`` as the return leg).
        back_recording: the return leg, on which the reverse route is replayed.
        out_dir: the directory to create.
        config: scene settings (a :class:`~routetools.scene.SceneConfig` or a file).
        min_period_ticks: the reverse route skips scenes shorter than this.
        formats: figure formats of the reports (PNG always).
        force: replace an existing ``out_dir`` that routetools wrote.
        options: the ingest options of the recordings that are bags or logs, as an
            :class:`~routetools.ingest.IngestOptions` (``None``: the defaults).
        progress: see :data:`Progress`.

    Raises:
        MissingRecordingError: a recording does not exist (also a
            :class:`FileNotFoundError`).
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
        RouteToolsError: bad settings or input (the stage's error); nothing is written then.
    """
    from routetools.ingest import IngestOptions
    from routetools.io.files import atomic_directory, check_output, dump_json
    from routetools.replay import Replay
    from routetools.report import parse_formats
    from routetools.scene import SceneConfig, load_scene_config

    options = options or IngestOptions()
    legs = _legs(out_recording, back_recording)
    wanted = parse_formats(formats if isinstance(formats, str) else ",".join(formats))
    output = Path(out_dir)
    config_path = None if config is None or isinstance(config, SceneConfig) else Path(config)
    check_output(output, force, [*(leg.source for leg in legs), config_path, options.camera_info])
    scene_config = config if isinstance(config, SceneConfig) else load_scene_config(config_path)
    report = progress or (lambda task, done, total: None)

    with atomic_directory(output, force=force) as tmp:
        runs = _ingest(legs, options, output, report)
        routes = _routes(runs["out"], scene_config, min_period_ticks)
        _write_routes_and_runs(tmp, routes, legs, runs)
        results = _replay(legs, runs, routes, scene_config, min_period_ticks, tmp, output, report)
        _write_reports(tmp, [leg.name for leg in legs] + list(results), wanted, output, report)
        compared = _compared(results) if "back" in runs else None
        _write_index(tmp, legs, results, compared)
        summary = summary_document(legs, routes, min_period_ticks, results, compared)
        (tmp / "summary.json").write_text(dump_json(summary), encoding="utf-8")

    return PipelineResult(
        out_dir=output,
        legs=tuple(legs),
        runs=runs,
        route=routes["route.json"],
        back=routes["back.json"],
        back_predicted=routes["back-predicted.json"],
        replays={
            name: Replay(route, result, output / name)
            for name, (route, result, _) in results.items()
        },
        summary=summary,
    )


Replayed = dict[str, "tuple[Route, ReplayResult, str | None]"]
"""The pipeline's replays by directory: the route followed, the result and, for a reverse
route, the reverse method that made it (see :data:`REPLAYS`)."""


def _legs(
    out_recording: str | os.PathLike[str] | None, back_recording: str | os.PathLike[str] | None
) -> list[Leg]:
    """The recordings (the bundled samples when none is given); each must exist."""
    if out_recording is None:  # the bundled sample recordings
        out_recording = sample_path("recordings/out.mcap")
        back_recording = sample_path("recordings/back.mcap")
    legs = [Leg("out", Path(out_recording))]
    if back_recording is not None:
        legs.append(Leg("back", Path(back_recording)))
    for leg in legs:
        if not leg.source.exists():
            raise MissingRecordingError(f"the recording {leg.source} does not exist.")
    return legs


def _ingest(
    legs: Sequence[Leg], options: IngestOptions, output: Path, report: Progress
) -> dict[str, Run]:
    """Each leg's run, with its ``path`` where it will be once written (routes and replays
    name it)."""
    runs: dict[str, Run] = {}
    for leg in legs:
        task = f"ingest {leg.source.name}"
        report(task, 0, None)
        run = read_leg(leg.source, options, functools.partial(report, task))
        runs[leg.name] = dataclasses.replace(run, path=output / leg.name)
        report(task, len(run.frames), len(run.frames))
    return runs


def _routes(run: Run, scene_config: SceneConfig, min_period_ticks: int) -> dict[str, Route]:
    """The direct route of the outbound run and its two reverse routes, by file name."""
    from routetools.reverse import Mirror, Predicted, reverse_route
    from routetools.scene.build import build_route

    direct = build_route(run, scene_config)
    return {
        "route.json": direct,
        "back.json": reverse_route(direct, min_period_ticks, method=Mirror()),
        "back-predicted.json": reverse_route(direct, min_period_ticks, method=Predicted()),
    }


def _write_routes_and_runs(
    tmp: Path, routes: dict[str, Route], legs: Sequence[Leg], runs: dict[str, Run]
) -> None:
    """The route files, and the run directories (the outbound one with the direct and the
    paper's reverse route beside it, which its report draws)."""
    from routetools.io.routefile import dumps_route
    from routetools.io.rundir import write_run

    documents = {name: dumps_route(route) for name, route in routes.items()}
    for name, text in documents.items():
        (tmp / name).write_text(text, encoding="utf-8")
    beside = {name: documents[name] for name in ("route.json", "back.json")}
    for leg in legs:
        write_run(tmp / leg.name, runs[leg.name], extra_files=beside if leg.name == "out" else None)


def _replay(
    legs: Sequence[Leg],
    runs: dict[str, Run],
    routes: dict[str, Route],
    scene_config: SceneConfig,
    min_period_ticks: int,
    tmp: Path,
    output: Path,
    report: Progress,
) -> Replayed:
    """Each replay of :data:`REPLAYS`, written to its directory."""
    from routetools.replay import ReplayConfig, replay_to_dir

    results: Replayed = {}
    for leg, (name, route_file, method) in (
        (one, replay) for one in legs for replay in REPLAYS[one.name]
    ):
        frames = len(runs[leg.name].frames)
        task = f"replay {route_file}"
        done = [0]
        report(task, 0, frames)

        def advance(n: int, task: str = task, done: list[int] = done, frames: int = frames) -> None:
            done[0] += n
            report(task, done[0], frames)

        route, result = replay_to_dir(
            routes[route_file],
            runs[leg.name],
            tmp / name,
            scene_config,
            ReplayConfig(min_period_ticks=min_period_ticks),
            route_source=str(output / route_file),
            progress=advance,
        )
        results[name] = (route, result, method)
        report(task, frames, frames)  # a replay stops at its goal
    return results


def _write_reports(
    tmp: Path, parts: Sequence[str], formats: Sequence[str], output: Path, report: Progress
) -> None:
    """``report/<part>/`` of each run and replay, drawn as they will be in ``output``."""
    from routetools.report import write_report

    report("report", 0, len(parts))
    for number, part in enumerate(parts, start=1):
        write_report(tmp / part, tmp / "report" / part, formats, located_at=output / part)
        report("report", number, len(parts))


def _write_index(
    tmp: Path,
    legs: Sequence[Leg],
    results: Replayed,
    compared: list[tuple[str, ReplayResult]] | None,
) -> None:
    """Write ``report/index.html``: the page that links every leg's and replay's report."""
    (tmp / "report" / "index.html").write_text(
        index_page(
            f"routetools pipeline: {legs[0].source.name}",
            index_lines(legs, results),
            compared,
        ),
        encoding="utf-8",
    )


def _compared(results: Replayed) -> list[tuple[str, ReplayResult]]:
    """The return leg's replays by both reverse methods, the paper's first."""
    return [
        (f"{method}{' (the paper)' if method == 'mirror' else ''}", results[name][1])
        for name, _, method in REPLAYS["back"]
    ]


def index_lines(legs: Sequence[Leg], results: Replayed) -> list[tuple[str, str, str]]:
    """The index page's list: each run and replay, its link and one line on it."""
    lines = [
        (
            leg.name,
            leg.name,
            f"the {'outbound' if leg.name == 'out' else 'return'} run, from {leg.source.name}",
        )
        for leg in legs
    ]
    lines += [
        (
            name,
            name,
            f"{'direct route' if method is None else f'{method} reverse route'}"
            f" replayed: {verdict(route, result)}",
        )
        for name, (route, result, method) in results.items()
    ]
    return lines


def summary_document(
    legs: Sequence[Leg],
    routes: dict[str, Route],
    min_period_ticks: int,
    results: Replayed,
    compared: list[tuple[str, ReplayResult]] | None,
) -> dict[str, Any]:
    """``summary.json``: the recordings, the routes' sizes and each replay's verdicts."""
    summary: dict[str, Any] = {
        "format": PIPELINE_FORMAT,
        "version": PIPELINE_VERSION,
        "recordings": {leg.name: os.fspath(leg.source) for leg in legs},
        "route_scenes": len(routes["route.json"].scenes),
        "back_scenes": len(routes["back.json"].scenes),
        "back_predicted_scenes": len(routes["back-predicted.json"].scenes),
        "min_period": min_period_ticks,
        "replays": {
            name: {
                "followed": r.followed,
                "reached_goal": r.reached_goal,
                "scenes": r.scene_count,
                "scenes_recognised": r.scenes_recognised,
                "lost": None
                if r.lost is None
                else {"scene": r.lost.scene, "tick": r.lost.tick, "why": r.lost.why},
                "route_kind": route.kind.value,
                "method": method,
            }
            for name, (route, r, method) in results.items()
        },
    }
    if compared is not None:
        summary["methods_sentence"] = methods_sentence(compared[0][1], compared[1][1])
    return summary
