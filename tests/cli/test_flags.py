"""The library's errors name parameters; the command line shows its flags in their place."""

from __future__ import annotations

import pytest
import typer
from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.cli.common import OPTION_OF_PARAMETER, flag_of
from routetools.cli.main import app

ROUTE = sample_path("route.json")
runner = CliRunner()


def _commands(command, ctx, path=()):
    """Every command of the CLI as (path, click command), subcommands included."""
    names = getattr(command, "list_commands", lambda _: [])(ctx)
    if not names:
        yield path, command
    for name in names:
        yield from _commands(command.get_command(ctx, name), ctx, (*path, name))


def _all_commands():
    root = typer.main.get_command(app)
    with typer.Context(root) as ctx:
        return dict(_commands(root, ctx))


def test_every_renamed_parameter_is_an_option_of_a_command():
    """Each entry of the table names a command option, under the flag the help shows."""
    commands = _all_commands()
    options = {p.name for c in commands.values() for p in c.params if p.param_type_name == "option"}
    assert sorted(set(OPTION_OF_PARAMETER.values()) - options) == []
    expected = {
        ("ingest", "bag"): {"cell_m": "--cell-size", "tick_s": "--tick", "end_s": "--end"},
        ("sim", "render"): {"marker_size_m": "--marker-size", "fov_deg": "--fov"},
        ("sim", "run"): {"heading_deg": "--heading", "seed": "--seed", "force": "--force"},
        ("reverse",): {"min_period_ticks": "--min-period", "now_tick": "--now"},
        ("replay",): {"settings": "--set", "sweeps": "--sweep", "pass_number": "--pass"},
    }
    for path, flags in expected.items():
        find = flag_of(commands[path])
        assert {name: find(name)[0] for name in flags} == flags
    assert flag_of(commands[("reverse",)])("fov_deg") is None  # no such flag: the Python name
    assert flag_of(commands[("reverse",)])("force") == ("--force", True)


def test_a_library_error_reads_with_the_command_flag():
    """The library's sentence names its parameter; under the command, the flag."""
    import routetools as rt
    from routetools.cli.common import message
    from routetools.errors import ReverseError

    with pytest.raises(ReverseError) as caught:
        rt.Predicted(speed_cells_per_tick=0.0)
    reverse = _all_commands()[("reverse",)]
    assert (
        str(caught.value) == "speed_cells_per_tick must be a number of cells per tick > 0, got 0.0."
    )
    assert (
        message(caught.value, reverse) == "--speed must be a number of cells per tick > 0, got 0.0."
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--start", "2", "--end", "1"],
            "--end 1.0 must be after --start 2.0 (seconds from the recording's start).",
        ),
        (["--ids", "1-x"], "--ids 1-x: '1-x' is not a marker id or a range like 1-9; give ids"),
    ],
)
def test_a_usage_error_reads_with_the_command_flag(tmp_path, args, message):
    log = tmp_path / "log.csv"
    log.write_text("tick,t_s\n", encoding="utf-8")
    result = runner.invoke(app, ["ingest", "log", str(log), "-o", str(tmp_path / "run"), *args])
    assert result.exit_code == 2 and "Usage: " in result.stderr, result.output
    assert message in " ".join(result.stderr.split()), result.stderr
    assert "ids=" not in result.stderr and "end_s" not in result.stderr
    assert not (tmp_path / "run").exists()
