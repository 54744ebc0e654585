"""`routetools export` commands: Foxglove MCAP, annotated PNG frames, TUM trajectory."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    command_group,
    counted,
    print_json,
)

app = command_group(
    "Export a run for other tools: Foxglove, PNG frames, evo (TUM).", add_completion=False
)

RUN_ARGUMENT = typer.Argument(help="A run directory (routetools.run).")
BAG_OPTION = typer.Option(
    "--bag",
    help="The bag the run was ingested from (its camera frames); leave out for a "
    "simulated run, whose frames are rendered.",
)


@app.command()
def foxglove(
    run_dir: Annotated[Path, RUN_ARGUMENT],
    output: Annotated[Path, typer.Option("--output", "-o", help="The MCAP file to write.")],
    bag: Annotated[Path | None, BAG_OPTION] = None,
    route: Annotated[
        Path | None,
        typer.Option(help="The memorised (direct) route [default: RUN_DIR/route.json when there]."),
    ] = None,
    back: Annotated[
        Path | None,
        typer.Option(help="The reverse route [default: RUN_DIR/back.json when there]."),
    ] = None,
    replay: Annotated[
        Path | None,
        typer.Option(help="A replay directory whose verdicts become a foxglove.Log topic."),
    ] = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Write a run as an MCAP file for Foxglove: camera frames with the sightings drawn,
    the trajectory, landmarks, the route's scenes and a replay's verdicts."""
    from routetools import api
    from routetools.cli.common import progress_bar

    with progress_bar(quiet, unit="frames") as bar:
        task = bar.add_task("export", total=None)
        summary = api.export_foxglove(
            run_dir,
            output,
            bag=bag,
            route=route,
            back=back,
            replay=replay,
            force=force,
            progress=lambda done, total: bar.update(task, completed=done, total=total),
        )
    counts = ", ".join(f"{topic} {n}" for topic, n in summary.messages.items())
    typer.echo(f"wrote {output}: {counts}", err=True)
    if summary.scenes_left_out:
        n = summary.scenes_left_out
        typer.echo(
            f"note: {counted(n, 'scene')} of the memorised route start{'s' * (n == 1)} at a "
            f"tick that is no frame of the run and {'was' if n == 1 else 'were'} left out.",
            err=True,
        )
    if summary.back_scenes_left_out:
        n = summary.back_scenes_left_out
        typer.echo(
            f"note: {counted(n, 'scene')} of the reverse route {'was' if n == 1 else 'were'} "
            "left out: its ticks continue after the memorised route's end, and this run has "
            f"no frame at {'its start' if n == 1 else 'their starts'}.",
            err=True,
        )
    if json_output:
        print_json(
            {
                "output": str(output),
                "messages": summary.messages,
                "scenes_left_out": summary.scenes_left_out,
                "back_scenes_left_out": summary.back_scenes_left_out,
            }
        )


@app.command()
def frames(
    run_dir: Annotated[Path, RUN_ARGUMENT],
    output: Annotated[Path, typer.Option("--output", "-o", help="The directory to write.")],
    bag: Annotated[Path | None, BAG_OPTION] = None,
    every: Annotated[int, typer.Option(min=1, help="Write every N-th frame.")] = 1,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Write a run's camera frames as PNG files with the detected markers drawn: outline,
    id and distance, and the left edge, centre and right edge bearings."""
    from routetools import api
    from routetools.cli.common import progress_bar

    with progress_bar(quiet, unit="frames") as bar:
        task = bar.add_task("export", total=None)
        summary = api.export_frames(
            run_dir,
            output,
            bag=bag,
            every=every,
            force=force,
            progress=lambda done, total: bar.update(task, completed=done, total=total),
        )
    typer.echo(
        f"wrote {output}: {counted(summary.frames, 'frame')}, "
        f"{counted(summary.marks, 'sighting')} drawn "
        f"({summary.outlines} with a detected outline)",
        err=True,
    )
    if json_output:
        print_json(
            {
                "output": str(output),
                "frames": summary.frames,
                "marks": summary.marks,
                "outlines": summary.outlines,
            }
        )


@app.command()
def tum(
    run_dir: Annotated[Path, RUN_ARGUMENT],
    output: Annotated[Path, typer.Option("--output", "-o", help="The trajectory file.")],
    force: bool = FORCE_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Write a run's trajectory in the TUM format (t x y z qx qy qz qw; seconds, metres,
    yaw as a quaternion) for evo: `evo_traj tum traj.txt --plot`."""
    from routetools import api

    poses = api.export_tum(run_dir, output, force=force)
    typer.echo(f"wrote {output}: {counted(poses, 'pose')}", err=True)
    if json_output:
        print_json({"output": str(output), "poses": poses})
