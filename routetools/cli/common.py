"""What every command shares: the error boundary, progress bars, output checks."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import typer
from typer.core import TyperGroup

from routetools.errors import RouteToolsError

if TYPE_CHECKING:  # rich is imported by the commands that print with it (start-up time)
    from rich.console import Console
    from rich.progress import Progress

QUIET_OPTION = typer.Option(False, "--quiet", "-q", help="Show no progress bar (or spinner).")
FORCE_OPTION = typer.Option(False, "--force", "-f", help="Replace an existing output.")


def stderr_console() -> Console:
    """A console on standard error (wide enough not to wrap sentences mid-word)."""
    from rich.console import Console

    return Console(stderr=True, width=None if sys.stderr.isatty() else 120, highlight=False)


def stdout_console() -> Console:
    """A console on standard output for tables and summaries."""
    from rich.console import Console

    return Console(width=None if sys.stdout.isatty() else 120, highlight=False)


class RouteToolsGroup(TyperGroup):
    """The one place where our errors become ``error: <sentence>`` and exit status 1.

    Unknown exceptions are bugs and keep their traceback; ``--debug`` shows the traceback
    of our own errors too.
    """

    def invoke(self, ctx: Any) -> Any:
        """Run the command, turning :class:`RouteToolsError` into a one-line message."""
        try:
            return super().invoke(ctx)
        except RouteToolsError as err:
            if (ctx.obj or {}).get("debug"):
                raise
            message = str(err)
            sys.stderr.write(f"error: {message}\n")
            sys.stderr.flush()
            raise typer.Exit(1) from None


@contextmanager
def progress_bar(quiet: bool, unit: str = "items") -> Iterator[Progress]:
    """A rich progress bar on stderr (count, rate, time left); silent when ``quiet`` or
    when stderr is not a terminal.

    A task may name its own unit: ``bar.add_task("report", total=4, unit="reports")``.
    """
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from routetools.cli.progress import RateColumn

    columns = (
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        RateColumn(unit),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
    )
    console = stderr_console()
    # not on a terminal (a log, a pipe): no bar, whose frames would only clutter the file
    disable = quiet or not console.is_terminal
    with Progress(*columns, console=console, disable=disable, transient=False) as bar:
        try:
            yield bar
        except BaseException:
            # the error's sentence is then the only line left on the terminal
            for task in bar.task_ids:
                bar.update(task, visible=False)
            raise
