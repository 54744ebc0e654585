"""`routetools pipeline`: a recording in, a route, its reverse, their replays and a report out.

The stages are the ordinary commands chained in one process::

    ingest OUT_RECORDING        -> OUT_DIR/out/        (routetools.run, + route.json, back.json)
    scene build out/            -> OUT_DIR/route.json  (the direct route)
    reverse route.json          -> OUT_DIR/back.json   (the route home)
    replay route.json on out/   -> OUT_DIR/replay-route/
    ingest BACK_RECORDING       -> OUT_DIR/back/       (only when given)
    replay back.json on back/   -> OUT_DIR/replay-back/
    report each of them         -> OUT_DIR/report/<name>/, OUT_DIR/report/index.html
    OUT_DIR/summary.json        what was done and how it came out

``OUT_DIR`` appears only when everything is written (nothing half-done is left behind).
"""

from __future__ import annotations

import dataclasses
import html
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import typer

from routetools.cli import ingest as ingest_cli
from routetools.cli import report as report_cli
from routetools.cli.common import (
    FORCE_OPTION,
    QUIET_OPTION,
    progress_bar,
    stdout_console,
    usage_errors,
)
from routetools.errors import RouteToolsError

PIPELINE_FORMAT = "routetools.pipeline"
PIPELINE_VERSION = 1
REPLAYS = {"out": ("replay-route", "route.json"), "back": ("replay-back", "back.json")}
"""Per leg: the replay directory, and the route replayed on it."""
SAMPLE_DIR = Path(__file__).resolve().parent.parent / "data" / "samples" / "recordings"


@dataclass(frozen=True, slots=True)
class Leg:
    """One recording of the pipeline: its name in ``OUT_DIR`` and where it came from."""

    name: str
    source: Path


def read_leg(source: Path, options: Any, progress: Callable[[int, int | None], None]) -> Any:
    """A run from ``source``: a run directory as it is, a ``.csv``/``.jsonl`` log, or a bag."""
    from routetools.ingest import ingest_bag, ingest_log
    from routetools.io.rundir import read_run

    if source.is_dir() and (source / "meta.json").is_file():
        return read_run(source)
    if source.suffix.lower() in {".csv", ".jsonl"}:
        return ingest_log(source, options)
    with ingest_cli.one_line_warnings():
        return ingest_bag(source, options, progress)


def _verdict(route: Any, result: Any) -> str:
    followed = "followed" if result.followed else "not followed"
    if result.reached_goal:
        text = f"{followed}; the log reached the {route.goal.value} at tick {result.goal_tick}"
        if result.lost is not None:
            text += f", lost on the way at scene {result.lost.scene}, tick {result.lost.tick}"
        return text
    if result.lost is not None:
        return f"{followed}; lost at scene {result.lost.scene}, tick {result.lost.tick}"
    return f"{followed}; the log ended before the goal"


def _index_page(title: str, rows: list[tuple[str, str, str]]) -> str:
    """``report/index.html``: one line per part, linking to its own report page."""
    from routetools.report.html import Page

    page = Page(title)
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


def register(app: typer.Typer) -> None:
    """Add the `pipeline` command to the root app."""

    @app.command()
    def pipeline(
        recording: Annotated[
            Path | None,
            typer.Argument(
                metavar="OUT_RECORDING",
                help="The outbound recording (bag, .mcap, .csv/.jsonl log or run directory) "
                "\\[default: the bundled sample out.mcap].",
            ),
        ] = None,
        back_recording: Annotated[
            Path | None,
            typer.Argument(
                metavar="BACK_RECORDING",
                help="The return leg's recording, to replay the reverse route on "
                "\\[default with the bundled sample: its back.mcap].",
            ),
        ] = None,
        output: Annotated[Path, typer.Option("--output", "-o", help="Output directory.")] = Path(
            "pipeline-out"
        ),
        config_path: Annotated[
            Path | None,
            typer.Option("--config", "-c", help="Scene configuration file (.toml or .yaml)."),
        ] = None,
        min_period: Annotated[
            int, typer.Option(min=0, help="Reverse route: skip scenes shorter than this (ticks).")
        ] = 50,
        formats: Annotated[str, report_cli.FORMATS_OPTION] = "pdf,png,svg",
        dictionary: Annotated[str | None, ingest_cli.DICTIONARY] = None,
        ids: Annotated[str | None, ingest_cli.IDS] = None,
        resource_ids: Annotated[str | None, ingest_cli.RESOURCE_IDS] = None,
        base_ids: Annotated[str | None, ingest_cli.BASE_IDS] = None,
        marker_size: Annotated[str | None, ingest_cli.MARKER_SIZE] = None,
        camera_info: Annotated[Path | None, ingest_cli.CAMERA_INFO] = None,
        cell_size: Annotated[float | None, ingest_cli.CELL_SIZE] = None,
        tick: Annotated[float | None, ingest_cli.TICK] = None,
        jobs: Annotated[int, ingest_cli.JOBS] = 1,
        quiet: bool = QUIET_OPTION,
        force: bool = FORCE_OPTION,
    ) -> None:
        """Ingest, build the route, reverse it, replay both and write the report, in one go.

        With no recording it runs on the bundled sample (a rendered outbound leg and its
        return leg), which is what a newcomer runs first.
        """
        from routetools.io.files import atomic_directory, dump_json
        from routetools.io.routefile import dumps_route
        from routetools.io.rundir import write_run
        from routetools.replay import ReplayConfig, replay_to_dir
        from routetools.report import parse_formats, write_report
        from routetools.reverse import reverse_route
        from routetools.scene import load_scene_config
        from routetools.scene.build import build_route

        if recording is None:
            recording = SAMPLE_DIR / "out.mcap"
            back_recording = SAMPLE_DIR / "back.mcap"
        legs = [Leg("out", recording)]
        if back_recording is not None:
            legs.append(Leg("back", back_recording))
        for leg in legs:
            if not leg.source.exists():
                raise RouteToolsError(f"the recording {leg.source} does not exist.")
        wanted = parse_formats(formats)
        ingest_cli.check_inputs_and_output(
            output, [*(leg.source for leg in legs), config_path, camera_info], force)
        scene_config = load_scene_config(config_path)
        with usage_errors():
            options = ingest_cli.build_options(
                dictionary=dictionary, ids=ids, resource_ids=resource_ids, base_ids=base_ids,
                marker_size=marker_size, camera_info=camera_info, cell_size=cell_size,
                tick=tick, jobs=jobs,
            )
        console = stdout_console()
        results: dict[str, Any] = {}
        runs: dict[str, Any] = {}

        with atomic_directory(output, force=force) as tmp, progress_bar(quiet, "frames") as bar:
            for leg in legs:
                task = bar.add_task(f"ingest {leg.source.name}", total=None)
                run = read_leg(leg.source, options,
                               lambda done, total, task=task: bar.update(
                                   task, completed=done, total=total))
                # where the run will be once written: routes and replays name it
                runs[leg.name] = dataclasses.replace(run, path=output / leg.name)
                bar.update(task, completed=len(run.frames), total=len(run.frames))
            direct = build_route(runs["out"], scene_config)
            back = reverse_route(direct, min_period_ticks=min_period)
            documents = {"route.json": dumps_route(direct), "back.json": dumps_route(back)}
            for name, text in documents.items():
                (tmp / name).write_text(text, encoding="utf-8")
            routes = {"out": direct, "back": back}
            for leg in legs:
                write_run(tmp / leg.name, runs[leg.name],
                          extra_files=documents if leg.name == "out" else None)
            for leg in legs:
                name, route_file = REPLAYS[leg.name]
                frames = len(runs[leg.name].frames)
                task = bar.add_task(f"replay {route_file}", total=frames)
                results[name] = replay_to_dir(
                    routes[leg.name], runs[leg.name], tmp / name, scene_config,
                    ReplayConfig(min_period_ticks=min_period),
                    route_source=str(output / route_file),
                    progress=lambda n, task=task: bar.update(task, advance=n),
                )
                bar.update(task, completed=frames)  # a replay stops at its goal
            parts = [leg.name for leg in legs] + list(results)
            task = bar.add_task("report", total=len(parts), unit="reports")
            for part in parts:
                write_report(tmp / part, tmp / "report" / part, wanted,
                             located_at=output / part)
                bar.update(task, advance=1)
            lines = [(leg.name, leg.name, f"the {'outbound' if leg.name == 'out' else 'return'}"
                      f" run, from {leg.source.name}") for leg in legs]
            lines += [(name, name, f"{'direct' if name == 'replay-route' else 'reverse'} route "
                       f"replayed: {_verdict(*r)}") for name, r in results.items()]
            (tmp / "report" / "index.html").write_text(
                _index_page(f"routetools pipeline: {recording.name}", lines), encoding="utf-8")
            summary = {
                "format": PIPELINE_FORMAT,
                "version": PIPELINE_VERSION,
                "recordings": {leg.name: os.fspath(leg.source) for leg in legs},
                "route_scenes": len(direct.scenes),
                "back_scenes": len(back.scenes),
                "min_period": min_period,
                "replays": {
                    name: {"followed": r.followed, "log_reached_goal": r.reached_goal,
                           "scenes": r.scene_count,
                           "scenes_recognised": r.scenes_recognised,
                           "lost": None if r.lost is None else
                           {"scene": r.lost.scene, "tick": r.lost.tick, "why": r.lost.why}}
                    for name, (_, r) in results.items()
                },
            }
            (tmp / "summary.json").write_text(dump_json(summary), encoding="utf-8")

        console.print(f"route: {len(direct.scenes)} scenes; reverse route: {len(back.scenes)} "
                      f"scenes (min period {min_period} ticks)")
        for name, (route, result) in results.items():
            console.print(f"{name}: {result.scenes_recognised} of {result.scene_count} scenes "
                          f"recognised, {_verdict(route, result)}")
        if "back" not in runs:
            console.print("no return recording given, so the reverse route was not replayed.")
        console.print(f"wrote {output} (open {output}/report/index.html)")
