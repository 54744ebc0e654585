"""One front end: each command calls its library function, and they share every default.

A command's option and the function's parameter it sets have the same name, or the name
that ``OPTION_OF_PARAMETER`` gives (``min_period_ticks`` -> ``min_period``); the ingest
options, which the functions take as one ``IngestOptions``, must give the library's own
``IngestOptions`` when left at the command's defaults.
"""

from __future__ import annotations

import inspect
import os
import subprocess
import sys
from enum import Enum
from typing import Any

import pytest
import typer
from typer.testing import CliRunner

import routetools as rt
from routetools.cli.common import OPTION_OF_PARAMETER
from routetools.cli.main import app

runner = CliRunner()

FUNCTIONS: dict[tuple[str, ...], tuple[str, ...]] = {
    ("reverse",): ("reverse_route",),
    ("replay",): ("replay_route", "replay_sweep"),
    ("scene", "build"): ("build_route", "build_routes"),
    ("sim", "run"): ("simulate",),
    ("sim", "experiment"): ("run_experiment",),
    ("sim", "sensitivity"): ("run_sensitivity",),
    ("sim", "render"): ("render_run",),
    ("report",): ("write_report",),
    ("compare",): ("compare",),
    ("export", "foxglove"): ("export_foxglove",),
    ("export", "frames"): ("export_frames",),
    ("export", "tum"): ("export_tum",),
    ("pipeline",): ("run_pipeline",),
    ("ingest", "bag"): ("ingest_bag",),
    ("ingest", "images"): ("ingest_images",),
    ("ingest", "log"): ("ingest_log",),
    ("ingest", "batch"): ("ingest_batch",),
    ("ingest", "inspect"): ("inspect_recording",),
}
"""Each command and the ``rt`` functions it calls."""

NO_FUNCTION = {
    ("validate",),  # check files: prints each one's problems
    ("schema",),  # prints a JSON Schema
    ("scene", "show"),  # prints a route
    ("scene", "config"),  # prints a configuration
    ("sim", "automata"),  # prints the automata
}
"""The commands that are no use case of ``rt`` (they print, or check files)."""


def _commands(command: Any, ctx: Any, path: tuple[str, ...] = ()) -> Any:
    names = getattr(command, "list_commands", lambda _: [])(ctx)
    if not names:
        yield path, command
    for name in names:
        yield from _commands(command.get_command(ctx, name), ctx, (*path, name))


@pytest.fixture(scope="module")
def commands() -> dict[tuple[str, ...], Any]:
    root = typer.main.get_command(app)
    with typer.Context(root) as ctx:
        return dict(_commands(root, ctx))


def _plain(value: object) -> object:
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, rt.Mirror | rt.Predicted):  # a reverse method: by its name
        return value.name.value
    if isinstance(value, Enum):
        return value.value
    return value


def _option(command: Any, parameter: str) -> Any:
    """The command's option or argument that sets the library's ``parameter``, or None."""
    names = (parameter, OPTION_OF_PARAMETER.get(parameter))
    return next((p for p in command.params if p.name in names), None)


def test_every_command_has_its_function_or_is_known_to_have_none(commands):
    assert set(commands) == set(FUNCTIONS) | NO_FUNCTION
    for names in FUNCTIONS.values():
        assert all(name in rt.__all__ for name in names)


@pytest.mark.parametrize("path", sorted(FUNCTIONS))
def test_a_command_and_its_functions_share_every_default(commands, path):
    command = commands[path]
    shared = 0
    for name in FUNCTIONS[path]:
        for parameter in inspect.signature(getattr(rt, name)).parameters.values():
            option = _option(command, parameter.name)
            if option is None or option.required or parameter.default is parameter.empty:
                continue
            shared += 1
            assert _plain(option.default) == _plain(parameter.default), (
                f"{' '.join(path)}: {option.name} defaults to {option.default!r}, "
                f"rt.{name}'s {parameter.name} to {parameter.default!r}"
            )
    assert shared, f"{path} shares no default with its function"


INGEST_COMMANDS = [
    ("ingest", "bag"),
    ("ingest", "batch"),
    ("ingest", "images"),
    ("ingest", "log"),
    ("pipeline",),
]
"""The commands that build an ``IngestOptions`` from their flags (``cli.ingest.ingest_options``)."""

OWN_JOBS = {("ingest", "batch")}
"""Commands whose ``--jobs`` is their function's own ``jobs`` (bags at once), not the
options' threads."""

FIELD_OF_FLAG = {
    "dictionary": "dictionary",
    "camera_info": "camera_info",
    "cell_size": "cell_m",
    "tick": "tick_s",
    "jobs": "jobs",
    "start": "start_s",
    "end": "end_s",
    "timestamps": "timestamps",
}
"""The flags that set one field of ``IngestOptions`` as they are (the others are parsed)."""


@pytest.mark.parametrize("path", INGEST_COMMANDS)
def test_the_ingest_flags_default_to_the_library_options(commands, path):
    """At the command's defaults, its flags give the library's ``IngestOptions()``; a flag
    that is a field defaults to the field's default."""
    import dataclasses

    from routetools.cli.ingest import ingest_options
    from routetools.ingest import IngestOptions

    names = set(inspect.signature(ingest_options).parameters) - (
        {"jobs"} if path in OWN_JOBS else set()
    )
    flags = {p.name: p.default for p in commands[path].params if p.name in names}
    assert "ids" in flags and "cell_size" in flags
    assert ingest_options(**flags) == IngestOptions()
    fields = {f.name: f.default for f in dataclasses.fields(IngestOptions)}
    for flag, field in FIELD_OF_FLAG.items():
        if flag in flags:
            assert _plain(flags[flag]) == _plain(fields[field]), (path, flag)


def test_the_ingest_options_of_flags():
    """Text flags parsed as the commands take them, the others set as they are."""
    from pathlib import Path

    from routetools.cli.ingest import ingest_options
    from routetools.ingest.options import MarkerIds

    options = ingest_options(
        ids="1-3",
        marker_size="0.1",
        resource_ids="48",
        base_ids="none",
        camera_info=Path("cal.yaml"),
        cell_size=0.2,
        tick=0.5,
        jobs=2,
        start=1.0,
        end=3.0,
        odom_topic="/odom",
    )
    assert [i for i in range(6) if options.ids.accepts(i)] == [1, 2, 3]
    assert options.marker_sizes is not None and options.marker_sizes.size_m(7) == 0.1
    assert options.resource_ids == MarkerIds(((48, 48),))
    assert options.base_ids == MarkerIds()  # none: no base marker
    assert options.camera_info == Path("cal.yaml")
    assert (options.cell_m, options.tick_s, options.jobs) == (0.2, 0.5, 2)
    assert (options.start_s, options.end_s, options.topics.odom) == (1.0, 3.0, "/odom")


def test_the_render_options_default_to_the_library_options(commands):
    """``sim render`` builds its ``RenderOptions`` from its flags: at their defaults, the
    library's."""
    from routetools.cli.render import render_options
    from routetools.render import RenderOptions

    flags = {p.name: p.default for p in commands[("sim", "render")].params}
    names = inspect.signature(render_options).parameters
    assert render_options(**{name: flags[name] for name in names}) == RenderOptions()


def test_reverse_speed_is_the_simulators_animat(commands):
    """``reverse --method predicted`` once defaulted to --speed 1.0 against the function's
    0.5: the simulator's calibrated animat speed, the default of ``Predicted`` (the
    pipeline's predicted route uses it). ``--speed`` is given only with that method, so the
    command leaves it unset and says the default in its help."""
    (speed,) = (p for p in commands[("reverse",)].params if p.name == "speed")
    assert speed.default is None
    assert rt.Predicted().speed_cells_per_tick == 0.5  # the README's
    assert f"[default: {rt.Predicted().speed_cells_per_tick:g}]" in speed.help


def test_the_choices_a_command_offers_are_the_librarys(commands):
    """An option that offers a fixed list of names offers exactly its library enum's (a
    command written before an enum grew a member would refuse the new one)."""
    from routetools.sim.choices import Ablation, Profile

    enums: dict[str, type[Enum]] = {
        "method": rt.ReverseMethod,
        "reverse_method": rt.ReverseMethod,
        "profile": Profile,
        "ablate": Ablation,
    }
    checked = 0
    for path, command in commands.items():
        for param in command.params:
            choices = getattr(param.type, "choices", None)
            if param.name in enums and choices is not None:
                checked += 1
                assert list(choices) == [e.value for e in enums[param.name]], (path, param.name)
    assert checked >= 5  # reverse --method; sim run/sensitivity/automata --profile, ...


def test_the_commands_import_the_api_only_when_they_run():
    """Start-up: building the command line (``--help`` of every command) loads neither the
    API nor pandas."""
    code = (
        "import sys\n"
        "from typer.testing import CliRunner\n"
        "from routetools.cli.main import app\n"
        "for args in (['replay', '--help'], ['pipeline', '--help'], ['sim', 'experiment', "
        "'--help'], ['export', 'tum', '--help'], ['compare', '--help']):\n"
        "    assert CliRunner().invoke(app, args).exit_code == 0\n"
        "print('routetools.api' in sys.modules, 'pandas' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["False", "False"]


def test_runs_zero_is_the_librarys_sentence(tmp_path):
    world = rt.sample_path("worlds/cfg01_sparse.yaml")
    args = ["sim", "experiment", str(world), "-o", str(tmp_path / "x"), "--runs", "0"]
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "--runs must be an integer >= 1 (runs per world), got 0." in result.stderr
    assert not (tmp_path / "x").exists()
