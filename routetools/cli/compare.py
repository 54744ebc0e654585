"""`routetools compare` command."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from routetools.cli.common import FORCE_OPTION, JSON_OPTION, counted, print_json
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
    json_output: bool = JSON_OPTION,
) -> None:
    """Compare experiments, sweeps or replays: return rate, full success, route share (or
    routes followed) with Wilson intervals and Fisher exact p-values against the first."""
    from routetools import api

    summary = api.compare(inputs, output, formats, force)
    typer.echo(
        f"wrote {output}/index.html: {counted(len(summary.inputs), 'input')} compared, "
        f"{counted(len(summary.files), 'file')}",
        err=json_output,
    )
    if json_output:
        print_json(
            {
                "output": str(output),
                "inputs": [
                    {
                        "name": i.name,
                        "path": str(i.path),
                        "kind": i.kind.value,
                        "runs": i.runs,
                        "proportions": {
                            stem: {"successes": p.successes, "total": p.total}
                            for stem, p in i.proportions.items()
                        },
                    }
                    for i in summary.inputs
                ],
                "files": list(summary.files),
            }
        )
