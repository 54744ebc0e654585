"""The ``routetools`` command line: parse, call the library, print."""

from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path
from typing import Annotated, Any, Literal

import typer
from typer.core import TyperGroup

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    RouteToolsGroup,
    UsageProblem,
    counted,
    finite_positive,
    json_to_stdout,
    print_json,
    print_text,
    show_log,
)
from routetools.errors import RouteToolsError

LAZY_COMMANDS = {
    "replay": "routetools.cli.replay",
    "report": "routetools.cli.report",
    "pipeline": "routetools.cli.pipeline",
    "scene": "routetools.cli.scene",
    "sim": "routetools.cli.sim",
    "ingest": "routetools.cli.ingest",
    "export": "routetools.cli.export",
    "compare": "routetools.cli.compare",
}
"""Commands and command groups kept in their own modules, imported only when named (or for
``--help``): ``routetools reverse`` then never builds, or imports, the ingest commands. A
group's module has an ``app``; a command's module a ``register(app)``."""


class LazyCommandsGroup(RouteToolsGroup):
    """The root group: the commands of :data:`LAZY_COMMANDS` are loaded on first use."""

    def list_commands(self, ctx: Any) -> list[str]:
        """This module's commands, then the lazy ones (in the order of the table)."""
        return [*super().list_commands(ctx), *(n for n in LAZY_COMMANDS if n not in self.commands)]

    def get_command(self, ctx: Any, name: str) -> Any:
        """The command ``name``, importing its module the first time."""
        if name in LAZY_COMMANDS and name not in self.commands:
            module = importlib.import_module(LAZY_COMMANDS[name])
            # built as a member of a throw-away group, as add_typer would build it
            holder = typer.Typer(add_completion=False, callback=lambda: None, rich_markup_mode=None)
            if hasattr(module, "register"):
                module.register(holder)
            else:
                holder.add_typer(module.app, name=name)
            built = typer.main.get_command(holder)
            if not isinstance(built, TyperGroup):  # a Typer with a callback builds a group
                raise TypeError(f"the commands of {LAZY_COMMANDS[name]} did not build a group")
            self.add_command(built.commands[name], name)
        return super().get_command(ctx, name)


app = typer.Typer(
    rich_markup_mode=None,  # plain help: rich's formatter costs ~0.1 s of start-up
    cls=LazyCommandsGroup,
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    help="Offline analysis and replay of landmark-and-compass robot routes.",
)


def _version(value: bool) -> None:
    if value:
        from routetools._version import __version__

        typer.echo(f"routetools {__version__}")
        raise typer.Exit(0)


@app.callback()
def root(
    ctx: typer.Context,
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks of errors.")] = False,
    verbose: Annotated[
        int,
        typer.Option(
            "--verbose",
            "-v",
            count=True,
            help="Show what the stages log on stderr (what ingest skipped, for one); "
            "-vv for more detail.",
        ),
    ] = 0,
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
) -> None:
    """Offline analysis and replay of landmark-and-compass robot routes."""
    ctx.obj = {"debug": debug}
    ctx.call_on_close(show_log(verbose))


@app.command()
def reverse(
    route: Annotated[Path, typer.Argument(help="A direct route (routetools.route JSON).")],
    output: Annotated[str, typer.Option("--output", "-o", help="Output file, or - for stdout.")],
    # the defaults are the library's, written out (importing them costs start-up time) and
    # kept equal by tests/cli/test_front_end.py (every command against its function)
    min_period: Annotated[
        int, typer.Option(min=0, help="Skip scenes whose assigned period is shorter (ticks).")
    ] = 50,
    now: Annotated[
        int | None,
        typer.Option(min=0, help="Model time the return starts (default: last t_end)."),
    ] = None,
    method: Annotated[
        Literal["mirror", "predicted"],
        typer.Option(
            help="mirror: the paper's mirrored views; predicted: the views expected "
            "where each reverse segment starts."
        ),
    ] = "mirror",
    speed: Annotated[
        float | None,
        typer.Option(
            help="With --method predicted: the animat's speed, cells per tick [default: 0.5].",
            callback=finite_positive,
        ),
    ] = None,
    force: bool = FORCE_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Compute the reverse route (back to base) of a direct route."""
    json_to_stdout(json_output, output)
    if method == "mirror" and speed is not None:
        raise UsageProblem(
            "--speed applies only with --method predicted (the mirrored views need no "
            "speed); add --method predicted or drop --speed."
        )
    from routetools import api
    from routetools.reverse import method_named

    predicted = {} if speed is None else {"speed_cells_per_tick": speed}
    back = api.reverse_route(
        route,
        min_period_ticks=min_period,
        method=method_named(method, **predicted),
        now_tick=now,
        out_path=None if output == "-" else output,
        force=force,
    )
    direct_scenes = back.meta["reverse"]["direct_scenes"]
    if output == "-":
        from routetools.io.routefile import dumps_route

        print_text(dumps_route(back))
    else:
        typer.echo(
            f"wrote {output}: {counted(len(back.scenes), 'scene')} "
            f"({len(back.scenes) - 1} kept of {direct_scenes} direct, plus the base)",
            err=True,
        )
    if json_output:
        print_json(
            {
                "output": output,
                "scenes": len(back.scenes),
                "kept": len(back.scenes) - 1,
                "direct_scenes": direct_scenes,
            }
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


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    main()
