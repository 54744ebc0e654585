"""`routetools compare` command."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from routetools.cli.common import FORCE_OPTION
from routetools.cli.report import FORMATS_OPTION


def register(app: typer.Typer) -> None:
    """Add the `compare` command to the root app."""
    app.command()(compare)


def compare(
    inputs: Annotated[
        list[Path],
        typer.Argument(help="Experiment, sweep or replay directories; the first is the reference."),
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="Comparison directory.")],
    formats: Annotated[str, FORMATS_OPTION] = "pdf,png,svg",
    force: bool = FORCE_OPTION,
) -> None:
    """Compare experiments, sweeps or replays: return rate, full success, route share (or
    routes followed) with Wilson intervals and Fisher exact p-values against the first."""
    from routetools.io.files import check_output
    from routetools.report import parse_formats
    from routetools.report.compare import write_compare

    wanted = parse_formats(formats)
    check_output(output, force, inputs)
    summary = write_compare(inputs, output, wanted, force=force)
    typer.echo(
        f"wrote {output}/index.html: {len(summary.inputs)} inputs compared, "
        f"{len(summary.files)} files"
    )
