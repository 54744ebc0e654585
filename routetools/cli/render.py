"""`routetools sim render` command (synthetic recordings)."""

from __future__ import annotations

import typer


def register(app: typer.Typer) -> None:
    """Add the `render` command to the `sim` app."""
