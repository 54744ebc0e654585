"""`routetools ingest ...` commands: bag, batch, inspect, images, log."""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    SCHEDULER_OPTION,
    check_scheduler_jobs,
    checked_by,
    command_group,
    counted,
    finite_non_negative,
    finite_positive,
    flag_of,
    print_json,
    usage_errors,
)

if TYPE_CHECKING:  # the library is imported by the commands that run (start-up time)
    from rich.console import Console

    from routetools.ingest import IngestOptions
    from routetools.ingest.readers.bag import BagListing
    from routetools.model import Run

app = command_group("Turn ROS bags, MCAP files, image folders and simulation logs into runs.")


def _dictionary(name: str) -> None:
    from routetools.ingest.detect import check_dictionary

    check_dictionary(name)


def _ids(text: str) -> None:
    from routetools.ingest import parse_ids

    parse_ids(text)


def _goal_ids(parameter: str) -> Callable[[str], None]:
    def parse(text: str) -> None:
        from routetools.ingest.options import parse_goal_ids

        parse_goal_ids(text, parameter)

    return parse


def _marker_size(text: str) -> None:
    from routetools.ingest import parse_marker_size

    parse_marker_size(text)


OUTPUT = typer.Option("--output", "-o", help="The run directory to create.")
RENDERED = ", or the rendered bag's"
"""A bag rendered by routetools says its dictionary, goal ids, marker size and cell size."""


def dictionary_option(rendered: str = RENDERED) -> Any:
    """``--dictionary``; ``rendered``: how the default reads after ``DICT_4X4_50``."""
    return typer.Option(
        help=f"OpenCV ArUco dictionary [default: DICT_4X4_50{rendered}].",
        callback=checked_by(_dictionary),
    )


def ids_option(goals: bool = True) -> Any:
    """``--ids``; ``goals``: the command has --resource-ids and --base-ids too."""
    kept = (
        " Goal markers (--resource-ids, --base-ids) are kept whatever this says." if goals else ""
    )
    return typer.Option(
        help=f"Accepted landmark marker ids: all, 7, 1-9, 1-4,7 [default: all].{kept}",
        callback=checked_by(_ids),
    )


def goal_ids_option(goal: str, default: int, rendered: str = RENDERED) -> Any:
    """``--resource-ids`` or ``--base-ids`` (``goal``: resource or base)."""
    return typer.Option(
        help=f"Marker ids of the {goal} (same syntax as --ids), or none "
        f"[default: {default}{rendered}].",
        callback=checked_by(_goal_ids(f"{goal}_ids")),
    )


def marker_size_option(rendered: str = RENDERED) -> Any:
    """``--marker-size``."""
    return typer.Option(
        help="Marker side in metres: 0.5, or per id 1=0.1,2=0.15[,default=0.1]"
        f" [default: 0.5{rendered}].",
        callback=checked_by(_marker_size),
    )


def cell_size_option(default: str = f"0.1{RENDERED}") -> Any:
    """``--cell-size``."""
    return typer.Option(help=f"Metres per cell [default: {default}].", callback=finite_positive)


def window_options(first: str) -> tuple[Any, Any]:
    """``--start`` and ``--end``, seconds after ``first`` (the recording's first message)."""
    return (
        typer.Option(help=f"Start, seconds after {first}.", callback=finite_non_negative),
        typer.Option(help=f"End, seconds after {first}.", callback=finite_non_negative),
    )


DICTIONARY = dictionary_option()
IDS = ids_option()
RESOURCE_IDS = goal_ids_option("resource", 48)
BASE_IDS = goal_ids_option("base", 49)
MARKER_SIZE = marker_size_option()
CAMERA_INFO = typer.Option(
    help="Calibration file (ROS camera_info YAML or OpenCV .yml) used "
    "instead of the recording's CameraInfo."
)
CELL_SIZE = cell_size_option()
TICK = typer.Option(
    help="Resample to this many seconds per tick [default: one tick per frame].",
    callback=finite_positive,
)
JOBS = typer.Option(
    min=1, help="Threads decoding and detecting the frames (the run is the same for every N)."
)
CAMERA_TOPIC = typer.Option(help="Image topic.")
CAMERA_INFO_TOPIC = typer.Option(help="CameraInfo topic.")
COMPASS_TOPIC = typer.Option(
    help="Heading topic (Imu, MagneticField, Odometry, Float32/64 degrees)."
)
ODOM_TOPIC = typer.Option(help="Odometry topic (pose).")
START, END = window_options("the recording's first message")
IMAGES_WINDOW = window_options("the first frame")
LOG_WINDOW = window_options("the log's first tick")


def build_options(**kwargs: Any) -> IngestOptions:
    """The ``IngestOptions`` of a command's parameters (``**locals()``: the ones that are no
    ingest option, such as ``path`` or ``force``, are left out)."""
    from routetools.ingest.options import OPTION_KEYWORDS, options_from_keywords

    return options_from_keywords(**{k: v for k, v in kwargs.items() if k in OPTION_KEYWORDS})


@contextmanager
def one_line_warnings() -> Iterator[None]:
    """Show the library's warnings (a skipped topic...) as ``warning: <sentence>`` on stderr."""

    def show(message: Any, *_: Any, **__: Any) -> None:
        sys.stderr.write(f"warning: {message}\n")

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def _with_progress(
    quiet: bool, ingest: Callable[[Callable[[int, int | None], None] | None], Run]
) -> Run:
    """``ingest(progress)`` with a bar of the frames detected on stderr (when ``quiet``,
    none: rich is not even imported), and the library's warnings on one line each."""
    with one_line_warnings():
        if quiet:
            return ingest(None)
        from routetools.cli.common import progress_bar

        with progress_bar(quiet, unit="frames") as bar:
            task = bar.add_task("ingest", total=None)

            def progress(done: int, total: int | None) -> None:
                if done % 8 and done != total:
                    return
                bar.update(task, completed=done, total=total)

            run = ingest(progress)
            done = run.meta["counts"]["frames_read"]
            bar.update(task, completed=done, total=done)
        return run


def _hint(kind: str, path: Path, options: IngestOptions, run: Run, command: Any) -> str | None:
    """The dictionary hint of a run without sightings, with the flags of ``command``."""
    from routetools.ingest import dictionary_hint

    with one_line_warnings():
        return dictionary_hint(kind, path, options, run, flag_of(command))


def _finish(run: Run, output: Path, hint: str | None = None, json_output: bool = False) -> None:
    """What the written run holds: one line on stderr (and the hint), or ``--json``."""
    counts = run.meta["counts"]
    failed = f", {counts['frames_failed']} failed to decode" if counts["frames_failed"] else ""
    typer.echo(
        f"wrote {output}: {counted(counts['frames_read'], 'frame')}{failed}, "
        f"{counted(counts['sightings'], 'sighting')}, {counted(len(run.frames), 'tick')} of "
        f"{run.meta['tick_s']:g} s, cell "
        f"{run.meta['cell_m']:g} m",
        err=True,
    )
    if hint:
        typer.echo(f"note: {hint}", err=True)
    if json_output:
        print_json(
            {
                "output": str(output),
                "ticks": len(run.frames),
                "tick_s": run.meta["tick_s"],
                "cell_m": run.meta["cell_m"],
                "counts": counts,
                "source": run.meta["source"],
                "note": hint,
            }
        )


@app.command()
def bag(
    ctx: typer.Context,
    path: Annotated[Path, typer.Argument(help="ROS 1 .bag, ROS 2 bag directory, .db3 or .mcap.")],
    output: Annotated[Path, OUTPUT],
    camera_topic: Annotated[str | None, CAMERA_TOPIC] = None,
    camera_info_topic: Annotated[str | None, CAMERA_INFO_TOPIC] = None,
    compass_topic: Annotated[str | None, COMPASS_TOPIC] = None,
    odom_topic: Annotated[str | None, ODOM_TOPIC] = None,
    dictionary: Annotated[str | None, DICTIONARY] = None,
    ids: Annotated[str | None, IDS] = None,
    resource_ids: Annotated[str | None, RESOURCE_IDS] = None,
    base_ids: Annotated[str | None, BASE_IDS] = None,
    marker_size: Annotated[str | None, MARKER_SIZE] = None,
    camera_info: Annotated[Path | None, CAMERA_INFO] = None,
    cell_size: Annotated[float | None, CELL_SIZE] = None,
    tick: Annotated[float | None, TICK] = None,
    jobs: Annotated[int, JOBS] = 1,
    start: Annotated[float | None, START] = None,
    end: Annotated[float | None, END] = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Ingest a ROS bag or MCAP file: ArUco sightings, compass and pose per camera frame."""
    from routetools import api

    with usage_errors():  # options checked together (e.g. --start after --end)
        options = build_options(**locals())
    run = _with_progress(
        quiet,
        lambda progress: api.ingest_bag(
            path, output, options=options, force=force, progress=progress
        ),
    )
    _finish(run, output, _hint("bag", path, options, run, ctx.command), json_output)


@app.command()
def batch(
    paths: Annotated[
        list[str],
        typer.Argument(
            metavar="BAG_OR_GLOB...",
            help="Bags (as for `ingest bag`) or glob patterns of them ('bags/*.mcap').",
        ),
    ],
    output: Annotated[
        Path,
        typer.Option(
            "--output", "-o", help="The batch directory: DIR/<name>/ runs and DIR/manifest.csv."
        ),
    ],
    camera_topic: Annotated[str | None, CAMERA_TOPIC] = None,
    camera_info_topic: Annotated[str | None, CAMERA_INFO_TOPIC] = None,
    compass_topic: Annotated[str | None, COMPASS_TOPIC] = None,
    odom_topic: Annotated[str | None, ODOM_TOPIC] = None,
    dictionary: Annotated[str | None, DICTIONARY] = None,
    ids: Annotated[str | None, IDS] = None,
    resource_ids: Annotated[str | None, RESOURCE_IDS] = None,
    base_ids: Annotated[str | None, BASE_IDS] = None,
    marker_size: Annotated[str | None, MARKER_SIZE] = None,
    camera_info: Annotated[Path | None, CAMERA_INFO] = None,
    cell_size: Annotated[float | None, CELL_SIZE] = None,
    tick: Annotated[float | None, TICK] = None,
    jobs: Annotated[
        int | None,
        typer.Option(min=1, help="Recordings ingested at once (default: the number of CPUs)."),
    ] = None,
    start: Annotated[float | None, START] = None,
    end: Annotated[float | None, END] = None,
    scheduler: Annotated[str | None, SCHEDULER_OPTION] = None,
    force: bool = typer.Option(
        False, "--force", "-f", help="Ingest again the inputs whose run is already complete."
    ),
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Ingest many bags into DIR/<name>/ runs and DIR/manifest.csv (status, frames,
    sightings, seconds, error per input). Inputs already complete are skipped; a bad bag is
    reported and the others go on; the exit status is 1 if any failed."""
    import os

    from routetools.cli.common import progress_bar
    from routetools.executor import open_executor
    from routetools.ingest.batch import MANIFEST_FILE, expand_inputs, ingest_batch
    from routetools.io.signals import Interrupted

    check_scheduler_jobs(scheduler, jobs)
    with usage_errors():
        options = build_options(**{**locals(), "jobs": 1})
    inputs = expand_inputs(paths)
    written: list[str] = []

    def done(item: Any) -> None:
        if item.status == "ingested":
            written.append(item.run)
        bar.update(task, advance=1)

    try:
        with (
            open_executor(scheduler, jobs or os.cpu_count() or 1, clean=True) as executor,
            progress_bar(quiet, unit="bags") as bar,
        ):
            task = bar.add_task("ingesting", total=len(inputs))
            items = ingest_batch(
                inputs, output, options, force=force, executor=executor, on_done=done
            )
    except Interrupted as err:
        if written or (output / MANIFEST_FILE).exists():  # each run is whole: resumable
            runs = "1 run was" if len(written) == 1 else f"{len(written)} runs were"
            kept = f"{runs} written to {output}, the others were not" if written else None
            err.message = (
                f"interrupted; {kept or 'no run was finished'}; {output / MANIFEST_FILE} and "
                "meta.json are kept, and the same command resumes the batch"
            )
        raise
    counts = {
        status: sum(item.status == status for item in items)
        for status in ("ingested", "skipped", "failed")
    }
    for item in items:
        for message in item.warnings:
            typer.echo(f"warning: {item.input}: {message}", err=True)
        if item.status == "failed":
            typer.echo(f"failed: {item.input}: {item.error}", err=True)
    typer.echo(
        f"wrote {output / 'manifest.csv'}: {len(items)} input{'s' * (len(items) != 1)}, "
        f"{counts['ingested']} "
        f"ingested, {counts['skipped']} skipped (complete), {counts['failed']} failed",
        err=True,
    )
    if json_output:
        print_json(
            {
                "output": str(output),
                "manifest": str(output / "manifest.csv"),
                **counts,
                "inputs": [
                    {
                        "input": item.input,
                        "run": item.run,
                        "status": item.status,
                        "frames": item.frames,
                        "sightings": item.sightings,
                        "error": item.error or None,
                        "warnings": list(item.warnings),
                    }
                    for item in items
                ],
            }
        )
    if counts["failed"]:
        raise typer.Exit(1)


@app.command()
def images(
    ctx: typer.Context,
    path: Annotated[Path, typer.Argument(help="A folder of images, taken in name order.")],
    output: Annotated[Path, OUTPUT],
    camera_info: Annotated[
        Path | None,
        typer.Option(help="Calibration file of the camera (ROS camera_info YAML or OpenCV .yml)."),
    ] = None,
    timestamps: Annotated[
        Path | None,
        typer.Option(
            help="CSV with a header: file[,t_s][,compass_deg] [default: frames 0.1 s apart, "
            "no compass]."
        ),
    ] = None,
    dictionary: Annotated[str | None, dictionary_option("")] = None,
    ids: Annotated[str | None, IDS] = None,
    resource_ids: Annotated[str | None, goal_ids_option("resource", 48, "")] = None,
    base_ids: Annotated[str | None, goal_ids_option("base", 49, "")] = None,
    marker_size: Annotated[str | None, marker_size_option("")] = None,
    cell_size: Annotated[float | None, cell_size_option("0.1")] = None,
    tick: Annotated[float | None, TICK] = None,
    jobs: Annotated[int, JOBS] = 1,
    start: Annotated[float | None, IMAGES_WINDOW[0]] = None,
    end: Annotated[float | None, IMAGES_WINDOW[1]] = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Ingest a folder of camera frames (a calibration is required: --camera-info)."""
    from routetools.errors import IngestError

    if camera_info is None:
        raise IngestError(
            f"images in {path} need a camera calibration; give it with --camera-info FILE "
            "(a ROS camera_info YAML or an OpenCV calibration file)."
        )
    from routetools import api

    with usage_errors():  # options checked together (e.g. --start after --end)
        options = build_options(**locals())
    run = _with_progress(
        quiet,
        lambda progress: api.ingest_images(
            path, camera_info, output, options=options, force=force, progress=progress
        ),
    )
    hint = _hint("images", path, options, run, ctx.command)
    if timestamps is None:
        from routetools.ingest.defaults import DEFAULT_TICK_S

        typer.echo(
            f"note: without --timestamps the frames are taken {DEFAULT_TICK_S:g} s apart and "
            "the compass is unknown (a CSV of file,t_s,compass_deg gives them).",
            err=True,
        )
    _finish(run, output, hint, json_output)


@app.command()
def log(
    path: Annotated[Path, typer.Argument(help="A simulation log (.csv or .jsonl).")],
    output: Annotated[Path, OUTPUT],
    ids: Annotated[str | None, ids_option(goals=False)] = None,
    cell_size: Annotated[float | None, cell_size_option("the log's header, else 0.1")] = None,
    tick: Annotated[
        float | None,
        typer.Option(
            help="Seconds per tick of the log [default: the log's header, else 0.1].",
            callback=finite_positive,
        ),
    ] = None,
    start: Annotated[float | None, LOG_WINDOW[0]] = None,
    end: Annotated[float | None, LOG_WINDOW[1]] = None,
    force: bool = FORCE_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Ingest another simulator's log (per tick: pose, heading, visible objects)."""
    from routetools import api

    with usage_errors():  # options checked together (e.g. --start after --end)
        build_options(ids=ids, cell_size=cell_size, tick=tick, start=start, end=end)
    run = api.ingest_log(
        path, output, force=force, ids=ids, cell_size=cell_size, tick=tick, start=start, end=end
    )
    _finish(run, output, json_output=json_output)


@app.command()
def inspect(
    path: Annotated[Path, typer.Argument(help="ROS 1 .bag, ROS 2 bag directory, .db3 or .mcap.")],
    detect: Annotated[
        bool,
        typer.Option(
            "--detect",
            help="Also try every predefined ArUco dictionary on up to 30 frames "
            "spread over the recording.",
        ),
    ] = False,
) -> None:
    """List a bag's topics, types, counts and duration, and what ingest would use."""
    from rich.table import Table

    from routetools.cli.common import stdout_console
    from routetools.ingest import inspect_bag

    with one_line_warnings():
        listing = inspect_bag(path)
    console = stdout_console()
    console.print(
        f"{listing.path}: {listing.storage}, {listing.messages} messages, "
        f"{listing.duration_s:.2f} s"
    )
    table = Table("topic", "type", "messages", "used as")
    roles = {
        listing.camera: "camera",
        listing.camera_info: "camera info",
        listing.odom: "odometry (pose)",
    }
    for info in listing.topics:
        used = []
        if roles.get(info.topic):
            used.append(roles[info.topic])
        if info.topic == listing.compass:
            used.append("compass (heading)")
        table.add_row(info.topic, info.msgtype, str(info.count), ", ".join(used))
    console.print(table)
    for role, value in (
        ("camera", listing.camera),
        ("camera info", listing.camera_info),
        ("compass", listing.compass),
        ("odometry", listing.odom),
    ):
        console.print(f"{role}: {value or 'none found'}")
    if detect:
        _print_survey(console, path, listing)


def _print_survey(console: Console, path: Path, listing: BagListing) -> None:
    from rich.table import Table

    from routetools.errors import IngestError
    from routetools.ingest import IngestOptions
    from routetools.ingest.readers import READERS
    from routetools.ingest.survey import survey_dictionaries

    if listing.camera is None:
        raise IngestError(f"{path} has no camera topic, so there is nothing to detect.")
    with READERS["bag"](path, IngestOptions()) as reader:
        total = next(i.count for i in listing.topics if i.topic == listing.camera)
        survey = survey_dictionaries(reader.frames(), total)
    table = Table("dictionary", "frames with markers", "ids seen")
    for count in survey.counts:
        ids = ", ".join(str(i) for i in count.ids[:12]) + (" ..." if len(count.ids) > 12 else "")
        table.add_row(
            count.dictionary, f"{count.frames_with_markers} of {survey.sampled_frames}", ids or "-"
        )
    console.print(table)
    best = survey.best
    if best is None:
        console.print(
            f"no predefined ArUco dictionary finds a marker in the "
            f"{survey.sampled_frames} sampled frames."
        )
    else:
        console.print(
            f"{best.dictionary} finds markers in {best.frames_with_markers} of "
            f"{survey.sampled_frames} sampled frames: ingest with --dictionary "
            f"{best.dictionary}"
        )
