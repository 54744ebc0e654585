"""What the `routetools ingest ...` commands print: a run's counts, a batch's manifest, a
bag's topics and the dictionary survey (stderr lines, ``--json``, tables on stdout)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from routetools.cli.common import counted, print_json

if TYPE_CHECKING:
    from rich.console import Console

    from routetools.api import Inspection
    from routetools.ingest.batch import IngestBatch
    from routetools.ingest.survey import DictionarySurvey
    from routetools.model import Run


def finish(run: Run, output: Path, hint: str | None = None, json_output: bool = False) -> None:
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


def print_batch(batch: IngestBatch, json_output: bool) -> None:
    """Each input's warnings and failure, a line of counts on stderr, and ``--json``; the
    exit status is 1 if any input failed."""
    from routetools.ingest.batch import BatchStatus

    counts = {
        status.value: batch.count(status)
        for status in (BatchStatus.INGESTED, BatchStatus.SKIPPED, BatchStatus.FAILED)
    }
    items = batch.items
    for item in items:
        for message in item.warnings:
            typer.echo(f"warning: {item.input}: {message}", err=True)
        if item.status is BatchStatus.FAILED:
            typer.echo(f"failed: {item.input}: {item.error}", err=True)
    typer.echo(
        f"wrote {batch.manifest}: {len(items)} input{'s' * (len(items) != 1)}, "
        f"{counts['ingested']} "
        f"ingested, {counts['skipped']} skipped (complete), {counts['failed']} failed",
        err=True,
    )
    if json_output:
        print_json(
            {
                "output": str(batch.out_dir),
                "manifest": str(batch.manifest),
                **counts,
                "inputs": [
                    {
                        "input": item.input,
                        "run": item.run,
                        "status": item.status.value,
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


def print_inspection(inspection: Inspection) -> None:
    """A bag's storage, size and topics (with what ingest uses each for), then the topic of
    each role, and the survey when there is one."""
    from rich.table import Table

    from routetools.cli.common import stdout_console

    listing = inspection.listing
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
    if inspection.survey is not None:
        _print_survey(console, inspection.survey)


def _print_survey(console: Console, survey: DictionarySurvey) -> None:
    """The survey's table, one row per dictionary family, and its verdict."""
    from rich.table import Table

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
