"""`routetools scene ...` commands."""

from __future__ import annotations

import typer

app = typer.Typer(no_args_is_help=True, help="Scenes: build a direct route from a run, show a route.")
