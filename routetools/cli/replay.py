"""`routetools replay` command."""

from __future__ import annotations

import typer


def register(app: typer.Typer) -> None:
    """Add the `replay` command to the root app."""
