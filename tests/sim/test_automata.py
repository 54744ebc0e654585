"""The automata tables are well formed, drawable, and the engine follows them."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.sim.automata import (
    Automaton,
    Level,
    Machine,
    RowTag,
    StateTag,
    Transition,
    table_problems,
)
from routetools.sim.choices import Ablation, Profile
from routetools.sim.profiles import controller_class, profile_automata, profile_problems
from routetools.sim.tables import ODOMETRY_AUTOMATA, PAPER_AUTOMATA

AUTOMATA = PAPER_AUTOMATA


def registries(profile="paper"):
    registry = controller_class(profile).registry
    return registry.conditions, registry.actions


@pytest.mark.parametrize("profile", list(Profile))
@pytest.mark.parametrize("ablation", list(Ablation))
def test_every_table_set_is_well_formed(profile, ablation):
    assert profile_problems(profile, ablation) == []
    automata = profile_automata(profile, ablation)
    assert {a.level for a in automata.values()} == {Level.BASIC, Level.META, Level.BEHAVIOUR}
    assert [a.name for a in automata.values() if a.level is Level.BEHAVIOUR] == ["forage"]
    for name in (
        "move",
        "turn",
        "stop",
        "service",
        "go_around_landmark",
        "go_around_obstacle",
        "search_landmark",
    ):
        assert name in automata


def test_each_profile_has_its_own_tables():
    # the paper's animat moves on headings by the timer; only the extension has
    # move_on_bearing (to places in its path-integration frame)
    assert "move_on_heading" in PAPER_AUTOMATA and "move_on_bearing" not in PAPER_AUTOMATA
    assert "move_on_bearing" in ODOMETRY_AUTOMATA and "move_on_heading" not in ODOMETRY_AUTOMATA
    paper_states = set(PAPER_AUTOMATA["forage"].states)
    assert "homing_vector" not in paper_states and "homing_spiral" not in paper_states
    # each controller registers what its tables name, and not the other's odometry
    paper, _ = registries("paper")
    odometry, _ = registries("odometry")
    assert "goal_reached" in odometry and "goal_reached" not in paper
    assert "reference_passed" in paper and "abeam" not in paper


def test_ablations_take_rows_out():
    for profile in Profile:
        full = profile_automata(profile)["forage"]
        no_route = profile_automata(profile, "no-reverse-route")["forage"]
        assert not [r for r in no_route.transitions if "back_scene" in r.condition]
        assert any("back_scene" in r.condition for r in full.transitions)
        fallback = profile_automata(profile, "no-fallback")["forage"].tagged(StateTag.FALLBACK)
        assert reachable(profile_automata(profile, "no-fallback")["forage"]) & fallback == {
            "homing_stranded"
        }
        assert reachable(full) & fallback == fallback - {"homing_stranded"}


SCENE_CONDITIONS = {"back_scene_in_leg", "back_scene_matched", "later_back_scene_matched"}
"""The conditions that match a scene of the reverse route (by name, independently of the
tags the tables carry)."""


def condition_names(condition: str) -> set[str]:
    return {part.lstrip("!") for part in condition.split("&")}


def test_the_rows_that_follow_the_reverse_route_are_tagged_and_no_others():
    # no-reverse-route removes the rows tagged BY_SCENES: each row that matches a reverse
    # scene must carry the tag (a new such row without it would survive the ablation)
    for tables in (PAPER_AUTOMATA, ODOMETRY_AUTOMATA):
        for automaton in tables.values():
            for row in automaton.transitions:
                by_scene = bool(condition_names(row.condition) & SCENE_CONDITIONS)
                assert (RowTag.BY_SCENES in row.tags) == by_scene, (automaton.name, row)


def reachable(automaton):
    """States reachable from the initial one (a breadth-first walk over the rows)."""
    seen, todo = {automaton.initial}, [automaton.initial]
    while todo:
        state = todo.pop()
        for row in automaton.transitions:
            if row.state in (state, "*") and row.next_state not in ("=", *seen):
                seen.add(row.next_state)
                todo.append(row.next_state)
    return seen


def test_broken_tables_are_reported():
    conditions, actions = registries()
    broken = Automaton(
        name="broken",
        level=Level.META,
        initial="a",
        finals=("done",),
        transitions=(
            Transition("a", "no_such_condition", "b", ("basic:move",)),
            Transition("a", "always", "a", ("start:move_on_heading",)),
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
    conditions = {name: (lambda n=name: flags[n]) for name in flags}
    done: list[str] = []
    machine = Machine(table, conditions)
    machine.step(done.append)
    assert (machine.state, done) == ("idle", ["wait"])
    flags["go"] = True
    machine.step(done.append)
    assert (machine.state, done[-2:]) == ("busy", ["start", "log"])
    flags["alarm"] = True
    machine.step(done.append)
    assert (machine.state, done[-1]) == ("busy", "beep")


def test_cli_draws_the_automata():
    runner = CliRunner()
    dot = runner.invoke(app, ["sim", "automata", "--format", "dot"])
    assert dot.exit_code == 0 and dot.output.startswith("digraph automata {")
    for name in AUTOMATA:
        assert f'cluster_{name}"' in dot.output
    mermaid = runner.invoke(app, ["sim", "automata", "--format", "mermaid"])
    assert mermaid.exit_code == 0 and mermaid.output.count("stateDiagram-v2") == len(AUTOMATA)
    # Markdown: each diagram alone in its fenced block, after its heading
    blocks = mermaid.output.split("```mermaid\n")[1:]
    assert len(blocks) == len(AUTOMATA)
    assert all(b.count("stateDiagram-v2") == 1 and "\n```\n" in b for b in blocks)
    assert [
        line[3:].split(" (")[0] for line in mermaid.output.splitlines() if line.startswith("## ")
    ] == list(AUTOMATA)
    one = runner.invoke(app, ["sim", "automata", "--format", "mermaid", "--automaton", "move"])
    assert one.exit_code == 0 and one.output.startswith("%% move (level 1)\nstateDiagram-v2\n")
    assert one.output.count("stateDiagram-v2") == 1 and "```" not in one.output
    unknown = runner.invoke(app, ["sim", "automata", "--automaton", "fly"])
    assert unknown.exit_code == 2 and "'fly' is not an automaton" in unknown.output
    table = runner.invoke(app, ["sim", "automata"])
    assert table.exit_code == 0 and "# forage (level 3)" in table.output
    odometry = runner.invoke(app, ["sim", "automata", "--profile", "odometry"])
    assert odometry.exit_code == 0 and "homing_vector" in odometry.output
    assert "homing_vector" not in table.output
    bad = runner.invoke(app, ["sim", "automata", "--format", "svg"])
    assert bad.exit_code == 2 and "'svg' is not one of" in bad.output


def test_dot_has_one_edge_per_row_and_levels_in_rows():
    """A row for any state is one edge from one 'any state' box (not one edge per state),
    and Graphviz lays the twelve automata out a level a row (measured 2,691 pt wide, where
    one row of left-to-right clusters was 16,800)."""
    import re
    import shutil
    import subprocess

    from routetools.sim.automata import to_dot
    from routetools.sim.profiles import profile_automata

    automata = profile_automata("paper")
    dot = to_dot(automata)
    edges = [line for line in dot.splitlines() if "->" in line and "invis" not in line]
    assert len(edges) == sum(len(a.transitions) + 1 for a in automata.values())
    assert dot.count('label="any state"') == sum(
        any(r.state == "*" for r in a.transitions) for a in automata.values()
    )
    if shutil.which("dot") is None:
        pytest.skip("Graphviz dot is not installed; the layout width is not measured")
    svg = subprocess.run(
        ["dot", "-Tsvg"], input=dot.encode(), capture_output=True, check=True, timeout=60
    ).stdout.decode()
    width, height = (int(v) for v in re.search(r'width="(\d+)pt" height="(\d+)pt"', svg).groups())
    assert width < 4000 and height < 4000


def test_a_misspelt_action_argument_is_rejected() -> None:
    """``keep_match:nera`` (for ``near``) used to pass the checks and silently take another
    branch; the registry's typed arguments reject it, and so does the controller."""
    from dataclasses import replace as replace_row

    import pytest

    from routetools.errors import SimError
    from routetools.model.world import World
    from routetools.scene import default_scene_config
    from routetools.sim.automata import table_problems
    from routetools.sim.config import SimOptions
    from routetools.sim.geometry import Field
    from routetools.sim.paper import PaperController
    from routetools.sim.profiles import make_controller
    from tests.factories.sim import STRAIGHT, make_world

    automata = profile_automata("paper")
    forage = automata["forage"]
    index = next(i for i, row in enumerate(forage.transitions) if "keep_match:near" in row.actions)
    row = forage.transitions[index]
    typo = replace_row(
        row, actions=tuple("keep_match:nera" if a == "keep_match:near" else a for a in row.actions)
    )
    rows = (*forage.transitions[:index], typo, *forage.transitions[index + 1 :])
    broken = {**automata, "forage": replace_row(forage, transitions=rows)}
    registry = PaperController.registry
    problems = table_problems(
        broken, registry.conditions, registry.actions, arguments=registry.arguments
    )
    assert problems == [
        f"forage.transitions[{index}]: action 'keep_match:nera': 'nera' is not one of "
        "near, later, scene, either"
    ]
    # an action that takes no argument given one, and a pass kind misspelt
    extra = replace_row(typo, actions=("end_pass:now", "begin_pass:homming"))
    rows = (*forage.transitions[:index], extra, *forage.transitions[index + 1 :])
    more = table_problems(
        {**automata, "forage": replace_row(forage, transitions=rows)},
        registry.conditions,
        registry.actions,
        arguments=registry.arguments,
    )
    assert any("'end_pass' takes no argument, got 'now'" in p for p in more)
    assert any("'homming' is not one of scout, homing, forager" in p for p in more)
    world: World = make_world(**STRAIGHT)
    with pytest.raises(SimError, match="nera"):
        make_controller(
            "paper", world, Field(world), SimOptions(), default_scene_config(), automata=broken
        )


@pytest.mark.parametrize(
    ("profile", "action", "problem"),
    [
        ("paper", "set_goal:bse", "action 'set_goal:bse': 'bse' is not one of base, resource"),
        # the odometry profile's goal: the paper's animat has no home vector
        ("paper", "set_goal:home", "action 'set_goal:home': 'home' is not one of base, resource"),
        (
            "paper",
            "start_leg:bakc",
            "action 'start_leg:bakc': 'bakc' is not one of back, probe_back, fallback, onward, "
            "probe",
        ),
        ("paper", "budget:place", "action 'budget:place': 'place' is not one of around"),
        (
            "odometry",
            "set_goal:next_plase",
            "action 'set_goal:next_plase': 'next_plase' is not one of base, resource, home, "
            "spiral, next_place",
        ),
        ("odometry", "budget:plac", "action 'budget:plac': 'plac' is not one of around, place"),
        ("odometry", "start_leg:back", "unknown action 'start_leg'"),
    ],
)
def test_a_misspelt_goal_leg_or_budget_fails_when_the_tables_are_built(
    profile: str, action: str, problem: str
) -> None:
    """Each profile's goals, legs and budgets are its own enums: a misspelt one (or the
    other profile's) is a problem of the table set, and no controller is built on it."""
    import re
    from dataclasses import replace as replace_row

    from routetools.errors import SimError
    from routetools.scene import default_scene_config
    from routetools.sim.config import SimOptions
    from routetools.sim.geometry import Field
    from routetools.sim.profiles import make_controller
    from tests.factories.sim import STRAIGHT, make_world

    automata = profile_automata(profile)
    forage = automata["forage"]
    rows = (*forage.transitions, Transition("scout_look", "always", "scout_look", (action,)))
    broken = {**automata, "forage": replace_row(forage, transitions=rows)}
    registry = controller_class(profile).registry
    problems = table_problems(
        broken, registry.conditions, registry.actions, arguments=registry.arguments
    )
    assert problems == [f"forage.transitions[{len(rows) - 1}]: {problem}"]
    world = make_world(**STRAIGHT)
    with pytest.raises(SimError, match=re.escape(problem)):
        make_controller(
            profile, world, Field(world), SimOptions(), default_scene_config(), automata=broken
        )
