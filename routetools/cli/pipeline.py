"""`routetools pipeline`: a recording in, a route, its reverse, their replays and a report out.

The chain itself is ``rt.run_pipeline`` (:func:`routetools.pipeline.run_pipeline`); this
module parses the options and prints what it made.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from routetools.cli import ingest as ingest_cli
from routetools.cli import report as report_cli
from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    counted,
    print_json,
    progress_bar,
    stdout_console,
    usage_errors,
)

if TYPE_CHECKING:  # imported by the command when it runs (start-up time)
    from routetools.pipeline import PipelineResult


OutRecording = Annotated[
    Path | None,
    typer.Argument(
        metavar="OUT_RECORDING",
        help="The outbound recording (bag, .mcap, .csv/.jsonl log or run directory) "
        "[default: the bundled sample out.mcap].",
    ),
]
BackRecording = Annotated[
    Path | None,
    typer.Argument(
        metavar="BACK_RECORDING",
        help="The return leg's recording, to replay the reverse route on "
        "[default with the bundled sample: its back.mcap].",
    ),
]
ConfigPath = Annotated[
    Path | None,
    typer.Option("--config", "-c", help="Scene configuration file (.toml or .yaml)."),
]
MinPeriod = Annotated[
    int, typer.Option(min=0, help="Reverse route: skip scenes shorter than this (ticks).")
]


def register(app: typer.Typer) -> None:
    """Add the `pipeline` command to the root app."""
    app.command()(pipeline)


def pipeline(
    out_recording: OutRecording = None,
    back_recording: BackRecording = None,
    output: Annotated[Path, typer.Option("--output", "-o", help="Output directory.")] = Path(
        "pipeline-out"
    ),
    config: ConfigPath = None,
    min_period: MinPeriod = 50,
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
    json_output: bool = JSON_OPTION,
) -> None:
    """Ingest, build the route, reverse it, replay both and write the report, in one go.

    With no recording it runs on the bundled sample (a rendered outbound leg and its
    return leg), which is what a newcomer runs first.
    """
    from routetools import api

    with usage_errors():
        options = ingest_cli.ingest_options(
            dictionary=dictionary,
            ids=ids,
            resource_ids=resource_ids,
            base_ids=base_ids,
            marker_size=marker_size,
            camera_info=camera_info,
            cell_size=cell_size,
            tick=tick,
            jobs=jobs,
        )
    tasks: dict[str, Any] = {}
    with ingest_cli.one_line_warnings(), progress_bar(quiet, "frames") as bar:

        def progress(task: str, done: int, total: int | None) -> None:
            if task not in tasks:
                unit: dict[str, Any] = {"unit": "reports"} if task == "report" else {}
                tasks[task] = bar.add_task(task, total=total, **unit)
            bar.update(tasks[task], completed=done, total=total)

        made = api.run_pipeline(
            out_recording,
            back_recording,
            output,
            config=config,
            min_period_ticks=min_period,
            formats=formats,
            force=force,
            options=options,
            progress=progress,
        )
    if json_output:
        print_json({"output": str(output), **made.summary})
    else:
        _print_made(made, output, min_period)


def _print_made(made: PipelineResult, output: Path, min_period: int) -> None:
    """What the pipeline made, a line per route and replay, on stdout."""
    from routetools.pipeline import verdict

    console = stdout_console()
    console.print(
        f"route: {counted(len(made.route.scenes), 'scene')}; reverse route: "
        f"{counted(len(made.back.scenes), 'scene')} (min period {min_period} ticks)"
    )
    for name, replayed in made.replays.items():
        console.print(
            f"{name}: {replayed.scenes_recognised} of "
            f"{replayed.result.scene_count} scenes recognised, "
            f"{verdict(replayed.route, replayed.result)}"
        )
    if "methods_sentence" in made.summary:
        console.print(made.summary["methods_sentence"])
    if "back" not in made.runs:
        console.print("no return recording given, so the reverse route was not replayed.")
    console.print(f"wrote {output} (open {output}/report/index.html)")
