"""`routetools ingest ...` commands."""

from __future__ import annotations

import typer

app = typer.Typer(no_args_is_help=True, help="Turn ROS bags, MCAP files, image folders and simulation logs into runs.")
