"""The ``routetools`` command line: parse, call the library, print."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Literal

import typer

from routetools import __version__
from routetools.cli import ingest as ingest_cli
from routetools.cli import pipeline as pipeline_cli
from routetools.cli import replay as replay_cli
from routetools.cli import report as report_cli
from routetools.cli import scene as scene_cli
from routetools.cli import sim as sim_cli
from routetools.cli.common import FORCE_OPTION, RouteToolsGroup
from routetools.errors import RouteToolsError

app = typer.Typer(
    cls=RouteToolsGroup,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    help="Offline analysis and replay of landmark-and-compass robot routes.",
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"routetools {__version__}")
        raise typer.Exit(0)


@app.callback()
def root(
    ctx: typer.Context,
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks of errors.")] = False,
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
) -> None:
    """Offline analysis and replay of landmark-and-compass robot routes."""
    ctx.obj = {"debug": debug}


@app.command()
def reverse(
    route: Annotated[Path, typer.Argument(help="A direct route (routetools.route JSON).")],
    output: Annotated[str, typer.Option("--output", "-o", help="Output file, or - for stdout.")],
    min_period: Annotated[
        int, typer.Option(min=0, help="Skip scenes whose assigned period is shorter (ticks).")
    ] = 50,
    now: Annotated[
        int | None,
        typer.Option(min=0, help="Model time the return starts (default: last t_end)."),
    ] = None,
    method: Annotated[
        Literal["mirror", "predicted"],
        typer.Option(help="mirror: the paper's mirrored views; predicted: the views expected "
                     "where each reverse segment starts."),
    ] = "mirror",
    speed: Annotated[
        float, typer.Option(help="With --method predicted: the animat's speed, cells per tick.")
    ] = 1.0,
    force: bool = FORCE_OPTION,
) -> None:
    """Compute the reverse route (back to base) of a direct route."""
    from routetools.io.files import check_output, write_output
    from routetools.io.routefile import dumps_route, load_route
    from routetools.reverse import reverse_route

    if output != "-":
        check_output(Path(output), force, [route])
    direct = load_route(route)
    back = reverse_route(direct, min_period_ticks=min_period, now_tick=now, method=method,
                         speed_cells_per_tick=speed)
    write_output(output, dumps_route(back), force=force)
    if output != "-":
        typer.echo(
            f"wrote {output}: {len(back.scenes)} scenes "
            f"({len(back.scenes) - 1} kept of {len(direct.scenes)} direct, plus the base)",
            err=True,
        )


@app.command()
def validate(
    files: Annotated[list[Path], typer.Argument(help="Route or world files, or run dirs.")],
) -> None:
    """Check files against their formats; list every problem of every file."""
    from routetools.cli.formats import validate_path

    failed = 0
    for path in files:
        try:
            what = validate_path(path)
        except RouteToolsError as err:
            failed += 1
            typer.echo(f"{path}: INVALID\n  {err}", err=True)
        else:
            typer.echo(f"{path}: valid {what}")
    if failed:
        typer.echo(f"{failed} of {len(files)} files are not valid.", err=True)
        raise typer.Exit(1)


@app.command()
def schema(
    name: Annotated[
        Literal["route", "world"], typer.Argument(help="Which format: route or world.")
    ] = "route",
) -> None:
    """Print the JSON Schema of a file format."""
    from routetools.cli.formats import SCHEMAS

    sys.stdout.write(json.dumps(SCHEMAS[name](), indent=2) + "\n")


app.add_typer(scene_cli.app, name="scene")
app.add_typer(sim_cli.app, name="sim")
app.add_typer(ingest_cli.app, name="ingest")
replay_cli.register(app)
report_cli.register(app)
pipeline_cli.register(app)


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    main()
