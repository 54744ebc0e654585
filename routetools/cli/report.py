"""`routetools report` command."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Annotated

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    checked_by,
    counted,
    print_json,
    stderr_console,
)


def _formats(text: str) -> None:
    from routetools.report import parse_formats

    parse_formats(text)


FORMATS_OPTION = typer.Option(
    "--format",
    help="Figure formats, comma-separated (PNG always): pdf, png, svg.",
    callback=checked_by(_formats),
)


def register(app: typer.Typer) -> None:
    """Add the `report` command to the root app."""

    @app.command()
    def report(
        path: Annotated[
            Path,
            typer.Argument(
                help="An experiment, sensitivity study, run, replay or sweep directory."
            ),
        ],
        output: Annotated[Path, typer.Option("--output", "-o", help="Report directory.")],
        formats: Annotated[str, FORMATS_OPTION] = "pdf,png,svg",
        quiet: bool = QUIET_OPTION,
        force: bool = FORCE_OPTION,
        json_output: bool = JSON_OPTION,
    ) -> None:
        """Tables, figures and an offline index.html for a paper or a quick look."""
        from routetools import api

        console = stderr_console()
        status = console.status("writing the report", spinner="dots")
        with contextlib.nullcontext() if quiet else status:
            summary = api.write_report(path, output, formats, force)
        figures = sum(1 for f in summary.files if f.endswith(".png"))
        typer.echo(
            f"wrote {output}/index.html: {summary.kind.value} report, "
            f"{counted(figures, 'figure')}, {counted(len(summary.files), 'file')}",
            err=json_output,
        )
        for note in summary.notes:
            typer.echo(f"note: {note}", err=True)
        if json_output:
            print_json(
                {
                    "output": str(output),
                    "kind": summary.kind.value,
                    "figures": figures,
                    "files": list(summary.files),
                    "notes": list(summary.notes),
                }
            )
