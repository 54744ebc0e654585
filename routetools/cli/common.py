"""What every command shares: the error boundary, progress bars, output checks."""

from __future__ import annotations

import contextlib
import errno
import logging
import math
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import typer
from typer.core import TyperGroup

from routetools.errors import FlagOf, RouteToolsError
from routetools.model.outcome import counted as counted  # the commands' plurals

if TYPE_CHECKING:  # rich is imported by the commands that print with it (start-up time)
    from rich.console import Console
    from rich.progress import Progress

QUIET_OPTION = typer.Option(False, "--quiet", "-q", help="Show no progress bar (or spinner).")
FORCE_OPTION = typer.Option(
    False,
    "--force",
    "-f",
    help="Replace an existing output: a file, or a directory that is empty or that routetools "
    "wrote (and that holds no file it did not write).",
)

SCHEDULER_OPTION = typer.Option(
    "--scheduler",
    metavar="ADDRESS",
    help="Run on a Dask cluster: the address of a running `dask scheduler` "
    "(tcp://HOST:8786), or local for a LocalCluster of --jobs workers on this machine "
    "(needs pip install 'routetools[dask]'). Default: a local process pool.",
)


class UsageProblem(typer.BadParameter):
    """A usage error (exit 2, after the usage line) of one sentence: text, or one of our
    errors, read with the flags of the command it was raised in.

    A :class:`typer.BadParameter` (typer's public usage error) that says only its sentence,
    without "Invalid value: ".
    """

    def __init__(self, problem: str | RouteToolsError) -> None:
        super().__init__(str(problem))
        self.problem = problem

    def format_message(self) -> str:
        """The sentence; our error's parameters named by the running command's flags."""
        if isinstance(self.problem, RouteToolsError):
            return message(self.problem, self.ctx.command if self.ctx is not None else None)
        return self.problem


def check_scheduler_jobs(scheduler: str | None, jobs: int | None) -> None:
    """``--jobs`` sizes the local pool or ``--scheduler local``; a running scheduler's
    workers are its own (a usage error: exit 2)."""
    if scheduler not in (None, "local") and jobs is not None:
        raise UsageProblem(
            f"--jobs sets the local pool or --scheduler local, not the workers of {scheduler}; "
            "drop --jobs (start as many `dask worker` processes as you want instead)."
        )


OPTION_OF_PARAMETER: dict[str, str] = {
    "cell_m": "cell_size",  # ingest: IngestOptions.cell_m
    "tick_s": "tick",
    "start_s": "start",
    "end_s": "end",
    "marker_size_m": "marker_size",  # sim render: RenderOptions.marker_size_m
    "fov_deg": "fov",
    "heading_deg": "heading",  # sim run: SimOptions.heading_deg
    "ablation": "ablate",  # sim run, experiment, sensitivity
    "min_period_ticks": "min_period",  # reverse: reverse_route(min_period_ticks=...)
    "now_tick": "now",
    "speed_cells_per_tick": "speed",
    "settings": "set_items",  # replay: the KEY=VALUE settings (--set)
    "sweeps": "sweep_items",
    "out_dir": "output",  # every command that writes: out_dir= or out_path=, -o
    "out_path": "output",
}
"""The library parameters that a command takes under another name: parameter -> the
command's parameter (its option's Python name). Every other parameter is the command's
option of the same name."""


def flag_of(command: Any) -> FlagOf:
    """The flags of ``command`` (a click command, or ``None``: no flags) by the library
    parameter they set: its first long option, and whether it is a boolean flag."""

    def find(parameter: str) -> tuple[str, bool] | None:
        names = (parameter, OPTION_OF_PARAMETER.get(parameter))
        for param in getattr(command, "params", ()):
            if param.name in names and param.param_type_name == "option":
                flag = next((o for o in param.opts if o.startswith("--")), param.opts[0])
                return flag, bool(getattr(param, "is_flag", False))
        return None

    return find


def message(err: RouteToolsError, command: Any) -> str:
    """The message of ``err`` as the user of ``command`` (a click command) reads it: the
    library's parameters named by the command's flags."""
    return err.render(flag_of(command))


def checked_by(parse: Callable[[Any], object]) -> Callable[[Any, Any, Any], Any]:
    """An option callback: the library's ``parse`` must accept the option's value (it is
    passed on unchanged); a :class:`RouteToolsError` becomes a usage error: exit 2, with
    the usage line, before any input is read."""

    def callback(ctx: Any, param: Any, value: Any) -> Any:
        if value is None or value == [] or getattr(ctx, "resilient_parsing", False):
            return value
        try:
            parse(value)
        except RouteToolsError as err:
            raise typer.BadParameter(message(err, ctx.command)) from None
        return value

    return callback


@contextmanager
def usage_errors() -> Iterator[None]:
    """Within the block (options checked together), a :class:`RouteToolsError` is a usage
    error: exit 2 with the usage line."""
    try:
        yield
    except RouteToolsError as err:
        raise UsageProblem(err) from None


def positive(ctx: Any, param: Any, value: float | None) -> float | None:
    """Option callback: a number > 0 (``inf`` allowed, ``nan`` not), or not given."""
    if value is not None and not value > 0:
        raise typer.BadParameter(f"{value:g} is not a positive number.")
    return value


def finite_positive(ctx: Any, param: Any, value: float | None) -> float | None:
    """Option callback: a finite number > 0, or not given."""
    if value is not None and not (value > 0 and math.isfinite(value)):
        raise typer.BadParameter(f"{value:g} is not a finite positive number.")
    return value


def finite_non_negative(ctx: Any, param: Any, value: float | None) -> float | None:
    """Option callback: a finite number >= 0, or not given."""
    if value is not None and not (value >= 0 and math.isfinite(value)):
        raise typer.BadParameter(f"{value:g} is not a finite number >= 0.")
    return value


def stderr_console() -> Console:
    """A console on standard error (wide enough not to wrap sentences mid-word)."""
    from rich.console import Console

    return Console(stderr=True, width=None if sys.stderr.isatty() else 120, highlight=False)


def stdout_console() -> Console:
    """A console on standard output for tables and summaries."""
    from rich.console import Console

    class StdoutConsole(Console):
        def on_broken_pipe(self) -> None:
            """Raise it on (rich exits with status 1): :class:`RouteToolsGroup` ends the
            command quietly."""
            raise BrokenPipeError(errno.EPIPE, "the reader of standard output has gone")

    return StdoutConsole(width=None if sys.stdout.isatty() else 120, highlight=False)


class RouteToolsGroup(TyperGroup):
    """The one place where our errors become ``error: <sentence>`` and exit status 1, with
    the library's parameters named by the flags of the command that ran (the root and each
    command group are one, so the innermost group, which knows that command, says it).

    Unknown exceptions are bugs and keep their traceback; ``--debug`` (anywhere on the
    command line) shows the traceback of our own errors too. SIGINT and SIGTERM unwind the
    command (temporary outputs removed, workers stopped) and end it with one line and exit
    status 130 or 143.
    """

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        windows_expand_args: bool = True,
        **extra: Any,
    ) -> Any:
        """Parse and run the command line, with the root flags (``--debug``, ``-v``) moved to
        the front and the signals caught (see :mod:`routetools.io.signals`); with
        ``standalone_mode=False`` the exit status is returned (usage errors raised) instead
        of exiting. Usage errors are plain text (the usage line and one sentence): the root
        group has no rich markup."""
        from routetools.io.signals import INTERRUPTED_MESSAGE, Interrupted, catch_signals

        argv = debug_first(list(sys.argv[1:] if args is None else args))
        with catch_signals():
            try:
                return super().main(
                    argv, prog_name, complete_var, standalone_mode, windows_expand_args, **extra
                )
            except Interrupted as err:
                # a command that keeps finished parts (ingest batch) says so in err.message
                _interrupted(err, err.message or INTERRUPTED_MESSAGE)
            finally:
                _flush_stdout()

    def invoke(self, ctx: Any) -> Any:
        """Run the command, turning :class:`RouteToolsError` into a one-line message."""
        try:
            return super().invoke(ctx)
        except RouteToolsError as err:
            if (ctx.obj or {}).get("debug"):
                raise
            command = self.get_command(ctx, ctx.invoked_subcommand or "")
            sys.stderr.write(f"error: {message(err, command)}\n")
            sys.stderr.flush()
            raise typer.Exit(1) from None
        except BrokenPipeError:
            # the reader of standard output has gone (``| head -1``): end quietly, with the
            # status of a command ended by SIGPIPE, as other command-line tools do
            if not _stdout_gone():
                raise
            _silence_stdout()
            raise typer.Exit(SIGPIPE_STATUS) from None


def command_group(help: str, **options: Any) -> typer.Typer:
    """A command group (``routetools sim``, ``ingest``...): its errors printed by
    :class:`RouteToolsGroup` with its commands' flags, its usage shown when called alone,
    and typer's plain help (``rich_markup_mode=None``: rich's help formatter costs ~0.1 s
    of start-up)."""
    return typer.Typer(
        rich_markup_mode=None, cls=RouteToolsGroup, no_args_is_help=True, help=help, **options
    )


ROOT_FLAGS = ("--debug", "--verbose", "-v", "-vv")
"""The root options that may stand anywhere on the command line (before ``--``)."""


def debug_first(args: list[str]) -> list[str]:
    """``args`` with every root flag (:data:`ROOT_FLAGS`) before ``--`` moved to the front."""
    end = args.index("--") if "--" in args else len(args)
    flags = [a for a in args[:end] if a in ROOT_FLAGS]
    if not flags:
        return args
    return [*flags, *[a for a in args[:end] if a not in ROOT_FLAGS], *args[end:]]


class _StderrHandler(logging.Handler):
    """Log records as ``level name: message`` lines on the current ``sys.stderr``."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            sys.stderr.write(self.format(record) + "\n")
        except Exception:
            self.handleError(record)


def show_log(verbosity: int) -> Callable[[], None]:
    """Show the library's log records on stderr: INFO and above for ``verbosity`` 1
    (``-v``), DEBUG for 2 (``-vv``); nothing for 0. Returns the function that stops it."""
    logger = logging.getLogger("routetools")
    if verbosity <= 0:
        return lambda: None
    handler = _StderrHandler()
    handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
    level = logger.level
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG if verbosity > 1 else logging.INFO)

    def stop() -> None:
        logger.removeHandler(handler)
        logger.setLevel(level)

    return stop


def _interrupted(err: BaseException, message: str) -> None:
    from routetools.io.signals import ignore_signals

    ignore_signals()  # a second Ctrl-C must not cut the goodbye short
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.write(message + "\n")
        sys.stderr.flush()
    raise SystemExit(getattr(err, "exit_status", 130))


SIGPIPE_STATUS = 141
"""The exit status when standard output's reader has gone: 128 + SIGPIPE, as a shell reports
a tool that SIGPIPE ended."""


def _stdout_gone() -> bool:
    """Whether standard output is a pipe whose reader has closed it (poll says POLLERR)."""
    import select

    try:
        poller = select.poll()
        poller.register(sys.stdout.fileno(), select.POLLOUT)
        return any(event & select.POLLERR for _, event in poller.poll(0))
    except (OSError, ValueError, AttributeError):  # no fileno, or no poll on this system
        return False


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that the interpreter's last flush has nowhere to fail."""
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def _flush_stdout() -> None:
    """Flush standard output; when its reader has gone (``| head``), end quietly."""
    try:
        sys.stdout.flush()
    except (BrokenPipeError, ValueError):
        _silence_stdout()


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


JSON_OPTION = typer.Option(
    False, "--json", help="Print the summary as one JSON object on stdout (nothing else there)."
)


def json_to_stdout(json_output: bool, output: str) -> None:
    """``--json`` and ``-o -`` both want standard output: a usage error (exit 2)."""
    if json_output and output == "-":
        raise UsageProblem(
            "--json prints the summary on stdout, where -o - writes the output; "
            "give -o a file name to have both."
        )


def print_text(text: str) -> None:
    """``-o -``: the output on standard output, flushed now (a reader that has gone ends the
    command as SIGPIPE would)."""
    sys.stdout.write(text)
    sys.stdout.flush()


def print_json(document: Any) -> None:
    """``--json``: the document as one JSON object, one line, on standard output; a
    command that writes names what it wrote under ``"output"``."""
    import json

    sys.stdout.write(json.dumps(document, ensure_ascii=False, allow_nan=False) + "\n")
