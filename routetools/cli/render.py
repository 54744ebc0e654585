"""`routetools sim render` command (synthetic recordings)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    checked_by,
    counted,
    finite_positive,
    positive,
    print_json,
    usage_errors,
)

if TYPE_CHECKING:  # imported by the command when it runs (start-up time)
    from routetools.render import RenderOptions


def _size(text: str) -> None:
    from routetools.render import RenderOptions, parse_size

    width, height = parse_size(text)
    RenderOptions(width_px=width, height_px=height)  # at least 16x16


def _dictionary(name: str) -> None:
    from routetools.ingest.detect import check_dictionary

    check_dictionary(name)


def _goal_id(text: str | None, name: str) -> int | None:
    """``--resource-id`` / ``--base-id``: a marker id, ``none``, or the default."""
    from routetools.errors import SimError
    from routetools.render import RenderOptions

    if text is None:
        default: int | None = getattr(RenderOptions(), f"{name}_marker_id")
        return default
    if text.strip().lower() == "none":
        return None
    if not text.strip().isdigit():
        raise SimError(f"--{name}-id {text!r} is not a marker id (a non-negative integer) or none.")
    return int(text)


def render_options(
    format: str,
    size: str,
    fov: float | None,
    dictionary: str,
    marker_size: float,
    image_format: str,
    jpeg_quality: int,
    png_compression: int,
    max_range: float | None,
    resource_id: str | None,
    base_id: str | None,
) -> RenderOptions:
    """The :class:`~routetools.render.RenderOptions` of the command's flags."""
    from routetools.ingest.detect import check_dictionary
    from routetools.render import BagFormat, ImageFormat, RenderOptions, parse_size

    width, height = parse_size(size)
    return RenderOptions(
        width_px=width,
        height_px=height,
        fov_deg=fov,
        dictionary=check_dictionary(dictionary),
        marker_size_m=marker_size,
        image_format=ImageFormat(image_format.lower().replace("jpg", "jpeg")),
        jpeg_quality=jpeg_quality,
        png_compression=png_compression,
        bag_format=BagFormat(format),
        max_range_cells=max_range,
        resource_marker_id=_goal_id(resource_id, "resource"),
        base_marker_id=_goal_id(base_id, "base"),
    )


def _goal_id_option(goal: str, default: int) -> Any:
    """``--resource-id`` or ``--base-id`` (``goal``: resource or base)."""
    return typer.Option(
        help=f"ArUco id drawn on the {goal}, or none [default: {default}].",
        callback=checked_by(lambda text: _goal_id(text, goal)),
    )


BagOutput = Annotated[
    Path,
    typer.Option(
        "--output",
        "-o",
        help="The bag: X.mcap (ros2-mcap), X.db3 or a directory (ros2-sqlite3), X.bag (ros1).",
    ),
]
Fov = Annotated[
    float | None,
    typer.Option(
        min=1,
        max=170,
        help="Horizontal field of view, degrees [default: the world's animat fov_deg].",
    ),
]
MaxRange = Annotated[
    float | None,
    typer.Option(
        help="Draw landmarks up to this many cells away [default: the animat's range; inf = all].",
        callback=positive,
    ),
]
RenderedPass = Annotated[
    int | None,
    typer.Option(
        "--pass",
        min=1,
        help="Render only the frames of this pass (the run's 'pass' column: "
        "1 = first outbound leg, 2 = first way home...).",
    ),
]
ResourceId = Annotated[str | None, _goal_id_option("resource", 48)]
BaseId = Annotated[str | None, _goal_id_option("base", 49)]


def register(app: typer.Typer) -> None:
    """Add the `render` command to the `sim` app."""
    app.command(name="render")(render)


def render(
    run_dir: Annotated[Path, typer.Argument(help="A simulated run directory (meta.world).")],
    output: BagOutput,
    format: Annotated[
        Literal["ros2-mcap", "ros2-sqlite3", "ros1"],
        typer.Option("--format", help="ros2-mcap, ros2-sqlite3 or ros1."),
    ] = "ros2-mcap",
    size: Annotated[
        str, typer.Option(help="Image size WIDTHxHEIGHT in pixels.", callback=checked_by(_size))
    ] = "640x480",
    fov: Fov = None,
    dictionary: Annotated[
        str, typer.Option(help="ArUco dictionary.", callback=checked_by(_dictionary))
    ] = "DICT_4X4_50",
    marker_size: Annotated[
        float, typer.Option(help="Marker side in metres.", callback=finite_positive)
    ] = 0.5,
    image_format: Annotated[
        Literal["png", "jpeg", "jpg"],
        typer.Option(help="png (lossless) or jpeg.", case_sensitive=False),
    ] = "png",
    jpeg_quality: Annotated[int, typer.Option(min=1, max=100, help="JPEG quality, 1..100.")] = 95,
    png_compression: Annotated[
        int,
        typer.Option(min=0, max=9, help="PNG compression level, 0..9 (1 is fast, 9 is smallest)."),
    ] = 1,
    max_range: MaxRange = None,
    pass_number: RenderedPass = None,
    resource_id: ResourceId = None,
    base_id: BaseId = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Render a simulated run's camera frames (ArUco markers on landmarks, the resource and
    the base) into a real bag."""

    from routetools import api
    from routetools.cli.common import progress_bar

    with usage_errors():  # a combination of options, e.g. one id for resource and base
        options = render_options(
            format,
            size,
            fov,
            dictionary,
            marker_size,
            image_format,
            jpeg_quality,
            png_compression,
            max_range,
            resource_id,
            base_id,
        )
    with progress_bar(quiet, unit="frames") as bar:
        task = bar.add_task("render", total=None)

        def progress(done: int, total: int) -> None:
            if done % 8 and done != total:
                return
            bar.update(task, completed=done, total=total)

        summary = api.render_run(
            run_dir, output, options, pass_number=pass_number, force=force, progress=progress
        )
    typer.echo(
        f"wrote {output}: {counted(summary.frames, 'frame')} ({options.bag_format.value}), "
        f"{counted(summary.markers_drawn, 'marker')} drawn",
        err=True,
    )
    if json_output:
        print_json(
            {
                "output": str(output),
                "format": options.bag_format.value,
                "frames": summary.frames,
                "markers_drawn": summary.markers_drawn,
            }
        )
