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
    finite_non_negative,
    finite_positive,
    flag_of,
    usage_errors,
)
from routetools.cli.ingest_output import finish, print_batch, print_inspection

if TYPE_CHECKING:  # the library is imported by the commands that run (start-up time)
    from routetools.ingest import IngestOptions
    from routetools.ingest.batch import IngestBatch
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


def ingest_options(
    *,
    dictionary: str | None = None,
    ids: str | None = None,
    resource_ids: str | None = None,
    base_ids: str | None = None,
    marker_size: str | None = None,
    camera_info: Path | None = None,
    cell_size: float | None = None,
    tick: float | None = None,
    jobs: int = 1,
    start: float | None = None,
    end: float | None = None,
    camera_topic: str | None = None,
    camera_info_topic: str | None = None,
    compass_topic: str | None = None,
    odom_topic: str | None = None,
    timestamps: Path | None = None,
) -> IngestOptions:
    """The :class:`~routetools.ingest.IngestOptions` of an ingest command's flags (a flag
    left out, or one the command does not have, gives the library's default)."""
    from routetools.ingest.options import (
        IngestOptions,
        TopicChoice,
        parse_goal_ids,
        parse_ids,
        parse_marker_size,
    )

    return IngestOptions(
        dictionary=dictionary,
        ids=parse_ids(ids),
        resource_ids=parse_goal_ids(resource_ids, "resource_ids"),
        base_ids=parse_goal_ids(base_ids, "base_ids"),
        marker_sizes=parse_marker_size(marker_size) if marker_size else None,
        camera_info=camera_info,
        cell_m=cell_size,
        tick_s=tick,
        jobs=jobs,
        start_s=start,
        end_s=end,
        topics=TopicChoice(camera_topic, camera_info_topic, compass_topic, odom_topic),
        timestamps=timestamps,
    )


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
        options = ingest_options(
            dictionary=dictionary,
            ids=ids,
            resource_ids=resource_ids,
            base_ids=base_ids,
            marker_size=marker_size,
            camera_info=camera_info,
            cell_size=cell_size,
            tick=tick,
            jobs=jobs,
            start=start,
            end=end,
            camera_topic=camera_topic,
            camera_info_topic=camera_info_topic,
            compass_topic=compass_topic,
            odom_topic=odom_topic,
        )
    run = _with_progress(
        quiet,
        lambda progress: api.ingest_bag(
            path, output, options=options, force=force, progress=progress
        ),
    )
    finish(run, output, _hint("bag", path, options, run, ctx.command), json_output)


BagsOrGlobs = Annotated[
    list[str],
    typer.Argument(
        metavar="BAG_OR_GLOB...",
        help="Bags (as for `ingest bag`) or glob patterns of them ('bags/*.mcap').",
    ),
]
BatchOutput = Annotated[
    Path,
    typer.Option(
        "--output", "-o", help="The batch directory: DIR/<name>/ runs and DIR/manifest.csv."
    ),
]
BatchJobs = Annotated[
    int | None,
    typer.Option(min=1, help="Recordings ingested at once (default: the number of CPUs)."),
]
BATCH_FORCE = typer.Option(
    False, "--force", "-f", help="Ingest again the inputs whose run is already complete."
)


@app.command()
def batch(
    paths: BagsOrGlobs,
    output: BatchOutput,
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
    jobs: BatchJobs = None,
    start: Annotated[float | None, START] = None,
    end: Annotated[float | None, END] = None,
    scheduler: Annotated[str | None, SCHEDULER_OPTION] = None,
    force: bool = BATCH_FORCE,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Ingest many bags into DIR/<name>/ runs and DIR/manifest.csv (status, frames,
    sightings, seconds, error per input). Inputs already complete are skipped; a bad bag is
    reported and the others go on; the exit status is 1 if any failed."""
    check_scheduler_jobs(scheduler, jobs)
    with usage_errors():
        options = ingest_options(
            dictionary=dictionary,
            ids=ids,
            resource_ids=resource_ids,
            base_ids=base_ids,
            marker_size=marker_size,
            camera_info=camera_info,
            cell_size=cell_size,
            tick=tick,
            start=start,
            end=end,
            camera_topic=camera_topic,
            camera_info_topic=camera_info_topic,
            compass_topic=compass_topic,
            odom_topic=odom_topic,
        )
    print_batch(_ingest_batch(paths, output, options, scheduler, jobs, force, quiet), json_output)


def _ingest_batch(
    paths: list[str],
    output: Path,
    options: IngestOptions,
    scheduler: str | None,
    jobs: int | None,
    force: bool,
    quiet: bool,
) -> IngestBatch:
    """``rt.ingest_batch`` on the executor of ``--scheduler`` and ``--jobs``, with a bar of
    the bags done; when interrupted, the error says what was kept and how to resume."""
    import os

    from routetools import api
    from routetools.cli.common import progress_bar
    from routetools.executor import open_executor
    from routetools.ingest.batch import MANIFEST_FILE, BatchItem, BatchStatus
    from routetools.io.signals import Interrupted

    written: list[str] = []

    def done(item: BatchItem) -> None:
        if item.status is BatchStatus.INGESTED:
            written.append(item.run)
        bar.update(task, advance=1)

    try:
        with (
            open_executor(scheduler, jobs or os.cpu_count() or 1, clean=True) as executor,
            progress_bar(quiet, unit="bags") as bar,
        ):
            task = bar.add_task("ingesting", total=None)
            return api.ingest_batch(
                paths,
                output,
                options=options,
                force=force,
                executor=executor,
                on_start=lambda total: bar.update(task, total=total),
                on_done=done,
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
        options = ingest_options(
            dictionary=dictionary,
            ids=ids,
            resource_ids=resource_ids,
            base_ids=base_ids,
            marker_size=marker_size,
            camera_info=camera_info,
            cell_size=cell_size,
            tick=tick,
            jobs=jobs,
            start=start,
            end=end,
            timestamps=timestamps,
        )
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
    finish(run, output, hint, json_output)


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
        ingest_options(ids=ids, cell_size=cell_size, tick=tick, start=start, end=end)
    run = api.ingest_log(
        path, output, force=force, ids=ids, cell_size=cell_size, tick=tick, start=start, end=end
    )
    finish(run, output, json_output=json_output)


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
    from routetools import api

    with one_line_warnings():
        inspection = api.inspect_recording(path, detect=detect)
    print_inspection(inspection)
