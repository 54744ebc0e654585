"""The engine runs any well-formed table set, knows none by name, and the tables show what
starting an automaton does."""

from __future__ import annotations

import ast
from pathlib import Path
from typing import ClassVar

import pytest
from typer.testing import CliRunner

import routetools.sim.engine as engine_module
from routetools.cli.main import app
from routetools.errors import SimError
from routetools.sim.automata import (
    AUTOMATON_NAME,
    Automaton,
    Level,
    Registry,
    StateTag,
    Transition,
    table_problems,
)
from routetools.sim.choices import Ablation, Profile
from routetools.sim.engine import Engine
from routetools.sim.profiles import controller_class, profile_automata
from routetools.sim.tables import ODOMETRY_AUTOMATA, PAPER_AUTOMATA

T = Transition


class Toy(Engine):
    """An engine with one condition and one action of its own."""

    registry: ClassVar[Registry] = Registry(Engine.registry)

    def __init__(self, automata: dict[str, Automaton]) -> None:
        self.pressed = False
        super().__init__(automata, budget_ticks=2)

    @registry.condition("pressed")
    def cond_pressed(self) -> bool:
        return self.pressed

    @registry.action("drive")
    def act_drive(self, _: str = "") -> None:
        self.command = (0.0, 1.0)


def toy_tables() -> dict[str, Automaton]:
    """A behaviour ``chores`` that starts ``walk`` (level 2) when pressed; ``walk`` drives
    the basic automaton ``roll`` and fails when its budget of 2 ticks is over."""
    return {
        "chores": Automaton(
            "chores",
            Level.BEHAVIOUR,
            "idle",
            (),
            (
                T("idle", "pressed", "busy", ("start:walk",)),
                T("busy", "sub_failed", "idle", ()),
            ),
        ),
        "walk": Automaton(
            "walk",
            Level.META,
            "go",
            ("done", "failed"),
            (
                T("go", "timeout", "failed", ("basic:stop",)),
                T("go", "always", "=", ("basic:roll",)),
            ),
        ),
        "roll": Automaton("roll", Level.BASIC, "r", (), (T("r", "always", "=", ("drive",)),)),
        "stop": Automaton("stop", Level.BASIC, "s", (), (T("s", "always", "=", ()),)),
    }


def test_the_engine_runs_tables_of_any_names() -> None:
    toy = Toy(toy_tables())
    # tick 0: nothing pressed, no meta-automaton, standing
    assert toy.step_automata(0) == (0.0, 0.0) and toy.state_label() == "idle/-/stop"
    toy.pressed = True
    # tick 1: chores starts walk (on the standing basic automaton), walk runs roll,
    # which drives in the same tick
    assert toy.step_automata(1) == (0.0, 1.0)
    assert toy.state_label() == "busy/walk:go/roll"
    assert toy.cond_running("roll") and toy.cond_running("walk") and not toy.cond_running("stop")
    # ticks 2, 3: within the budget (3 - 1 = 2 is not more than 2); tick 4: timeout
    assert [toy.step_automata(t) for t in (2, 3)] == [(0.0, 1.0), (0.0, 1.0)]
    assert toy.step_automata(4) == (0.0, 0.0) and toy.state_label() == "busy/walk:failed/stop"
    # tick 5: chores sees walk failed and goes idle; tick 6 starts walk again
    toy.step_automata(5)
    assert toy.state_label() == "idle/walk:failed/stop"
    toy.step_automata(6)
    assert toy.state_label() == "busy/walk:go/roll"


def test_an_engine_needs_one_behaviour_and_a_standing_automaton() -> None:
    tables = toy_tables()
    del tables["stop"]
    with pytest.raises(SimError, match="no basic automaton 'stop'"):
        Toy({**tables, "walk": Automaton("walk", Level.META, "go", (), (T("go", "always", "="),))})
    with pytest.raises(SimError, match="one level-3 automaton"):
        Toy({k: v for k, v in toy_tables().items() if k != "chores"})


def test_the_engine_names_no_automaton_state_or_event() -> None:
    names = set()
    for tables in (PAPER_AUTOMATA, ODOMETRY_AUTOMATA):
        for automaton in tables.values():
            names |= {automaton.name, *automaton.states}
    names |= {"reached_resource", "reached_base", "search_failed", "route_end"}
    names -= {"stop", "done", "failed"}  # the grammar's own: STANDING, DONE, FAILED
    tree = ast.parse(Path(engine_module.__file__).read_text())
    literals = {
        node.value
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and isinstance(node.value, str)
    }
    assert literals & names == set()


def rows_of(automata: dict[str, Automaton]):
    for automaton in automata.values():
        yield from automaton.transitions


@pytest.mark.parametrize("profile", list(Profile))
@pytest.mark.parametrize("ablation", list(Ablation))
def test_what_starting_an_automaton_does_is_in_its_row(profile: str, ablation: str) -> None:
    for row in rows_of(profile_automata(profile, ablation)):
        actions = list(row.actions)
        for i, action in enumerate(actions):
            if action == "start:search_landmark":
                assert actions[i - 1] == "reset:scan", row
            if action == "start:rest":
                assert actions[i - 1] == "reset:rest", row
            if action == "start:go_around_landmark":
                assert actions[i + 1] == "budget:around", row
            if action == "event:reached_resource":
                assert actions[i - 1] == "found", row
        if profile == "odometry" and "start:move_on_bearing" in actions:
            place = {"set_goal:home", "set_goal:spiral", "set_goal:next_place"} & set(actions)
            assert ("budget:place" in actions) == bool(place), row


def test_misspelt_condition_arguments_and_tags_are_rejected() -> None:
    registry = controller_class("paper").registry
    forage = PAPER_AUTOMATA["forage"]
    row = T("scout_look", "running:mvoe&obstacle_close", "=", ())
    broken = Automaton(
        "forage",
        Level.BEHAVIOUR,
        forage.initial,
        forage.finals,
        (row, *forage.transitions),
        state_tags=(("homing_fallbak", StateTag.FALLBACK),),
    )
    problems = table_problems(
        {**PAPER_AUTOMATA, "forage": broken},
        registry.conditions,
        registry.actions,
        arguments=registry.arguments,
        condition_arguments=registry.condition_arguments,
    )
    assert problems == [
        "forage.transitions[0]: condition 'running:mvoe' names no automaton",
        "forage: state 'homing_fallbak' tagged 'fallback' is not in the table",
    ]
    assert registry.condition_arguments["running"] == AUTOMATON_NAME
    assert registry.condition_arguments["at_base"] is None
    plain = T("scout_look", "at_base:now", "=", ())
    assert table_problems(
        {
            **PAPER_AUTOMATA,
            "forage": Automaton("forage", Level.BEHAVIOUR, "scout_look", (), (plain,)),
        },
        registry.conditions,
        registry.actions,
        condition_arguments=registry.condition_arguments,
    ) == ["forage.transitions[0]: condition 'at_base' takes no argument, got 'now'"]


def test_sim_automata_shows_what_starting_an_automaton_does() -> None:
    runner = CliRunner()
    paper = runner.invoke(app, ["sim", "automata"]).output
    for text in (
        "reset:scan, start:search_landmark",
        "reset:rest, start:rest",
        "start:go_around_landmark, budget:around",
        "found, event:reached_resource",
        "fallback: homing_fallback, homing_look, homing_onward",
        "turn_aside",
    ):
        assert text in paper, text
    odometry = runner.invoke(app, ["sim", "automata", "--profile", "odometry"]).output
    assert "set_goal:home, start:move_on_bearing, budget:place" in odometry
    assert "fallback: homing_vector, homing_search, homing_spiral" in odometry
    dot = runner.invoke(app, ["sim", "automata", "--format", "dot"]).output
    assert '"forage.homing_look" [label="homing_look\\n(fallback)", shape=ellipse];' in dot
