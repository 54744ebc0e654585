"""The automata tables are well formed, drawable, and the engine follows them."""

from __future__ import annotations

from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.scene import default_scene_config
from routetools.sim.automata import Automaton, Level, Machine, Transition, table_problems
from routetools.sim.config import SimOptions
from routetools.sim.controller import Controller
from routetools.sim.geometry import Field
from routetools.sim.tables import AUTOMATA

from .helpers import make_world


def registries():
    world = make_world()
    controller = Controller(world, Field(world), SimOptions(), default_scene_config())
    return controller.conditions, controller.actions


def test_every_table_is_well_formed():
    conditions, actions = registries()
    assert table_problems(AUTOMATA, conditions, actions) == []
    levels = {a.level for a in AUTOMATA.values()}
    assert levels == {Level.BASIC, Level.META, Level.BEHAVIOUR}
    assert [a.name for a in AUTOMATA.values() if a.level is Level.BEHAVIOUR] == ["forage"]
    for name in ("move", "turn", "stop", "service", "move_on_bearing", "go_around_landmark",
                 "go_around_obstacle", "search_landmark"):
        assert name in AUTOMATA


def test_broken_tables_are_reported():
    conditions, actions = registries()
    broken = Automaton(
        name="broken",
        level=Level.META,
        initial="a",
        finals=("done",),
        transitions=(
            Transition("a", "no_such_condition", "b", ("basic:move",)),
            Transition("a", "always", "a", ("start:move_on_bearing",)),
            Transition("b", "always", "done", ("fly",)),
            Transition("done", "always", "a", ()),
        ),
    )
    problems = table_problems({**AUTOMATA, "broken": broken}, conditions, actions)
    text = "\n".join(problems)
    assert "unknown condition 'no_such_condition'" in text
    assert "unknown action 'fly'" in text
    assert "a final state has no transitions" in text
    assert "starts an automaton of its level" in text


def test_engine_fires_the_first_matching_row_and_runs_its_actions():
    table = Automaton(
        name="t",
        level=Level.BASIC,
        initial="idle",
        finals=(),
        transitions=(
            Transition("*", "alarm", "=", ("beep",)),
            Transition("idle", "go&!tired", "busy", ("start", "log")),
            Transition("idle", "always", "=", ("wait",)),
            Transition("busy", "always", "idle", ("stop",)),
        ),
    )
    flags = {"go": False, "tired": False, "alarm": False}
    conditions = {name: (lambda ctx, n=name: flags[n]) for name in flags}
    done: list[str] = []
    machine = Machine(table, conditions)
    machine.step(None, done.append)
    assert (machine.state, done) == ("idle", ["wait"])
    flags["go"] = True
    machine.step(None, done.append)
    assert (machine.state, done[-2:]) == ("busy", ["start", "log"])
    flags["alarm"] = True
    machine.step(None, done.append)
    assert (machine.state, done[-1]) == ("busy", "beep")


def test_cli_draws_the_automata():
    runner = CliRunner()
    dot = runner.invoke(app, ["sim", "automata", "--format", "dot"])
    assert dot.exit_code == 0 and dot.output.startswith("digraph automata {")
    for name in AUTOMATA:
        assert f'cluster_{name}"' in dot.output
    mermaid = runner.invoke(app, ["sim", "automata", "--format", "mermaid"])
    assert mermaid.exit_code == 0 and mermaid.output.count("stateDiagram-v2") == len(AUTOMATA)
    table = runner.invoke(app, ["sim", "automata"])
    assert table.exit_code == 0 and "# forage (level 3)" in table.output
    bad = runner.invoke(app, ["sim", "automata", "--format", "svg"])
    assert bad.exit_code == 2 and "'svg' is not one of" in bad.output
