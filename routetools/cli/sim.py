"""`routetools sim ...` commands."""

from __future__ import annotations

import typer

app = typer.Typer(
    no_args_is_help=True,
    help="The animat simulator: runs, experiments, automata, rendered recordings.",
)

from routetools.cli import render as render_cli  # noqa: E402

render_cli.register(app)
