"""Finite automata with output (Mealy machines) as data, and the engine that runs them.

An :class:`Automaton` is a transition table: for the current state, the first row whose
input condition holds fires, its output actions are executed and the machine moves to the
row's next state. Conditions and actions are only *named* in the tables; the controller
supplies the functions (conditions are pure functions of the sensors and the memory).

A condition is ``name`` or ``name:argument``, ``!condition`` (negation), ``a&b``
(conjunction) or ``always``. A row whose state is ``*`` applies in every non-final state
before that state's own rows; a next state ``=`` keeps the current state. Actions are
``name`` or ``name:argument``; the registry says which argument each condition and action
takes (none, a value of an enum, or an automaton's name), and :func:`table_problems` checks
every row against it.

The grammar names a few things itself: a meta-automaton ends in :data:`DONE` or
:data:`FAILED`, the behaviour is the set's one level-3 automaton, and the basic automaton
:data:`STANDING` is the one the engine (:mod:`routetools.sim.engine`) starts on and every
meta-automaton it starts begins from.
"""

from __future__ import annotations

import enum
import functools
import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass

ANY_STATE = "*"
SAME_STATE = "="
ALWAYS = "always"
DONE = "done"
"""The final state of a meta-automaton that did what it is for."""
FAILED = "failed"
"""The final state of a meta-automaton that gave up."""
STANDING = "stop"
"""The basic automaton that stands still: the engine starts on it, and a meta-automaton
that is started or pushed begins on it."""

AUTOMATON_NAME = "automaton"
"""The argument kind of ``start``, ``push``, ``basic`` and ``running``: an automaton of the
set."""

Argument = type[enum.StrEnum] | str | None
"""What a condition or an action takes: ``None`` (nothing), an enum (one of its values) or
:data:`AUTOMATON_NAME`."""


class RowTag(enum.StrEnum):
    """What a table row is for (:attr:`Transition.tags`)."""

    BY_SCENES = "by-scenes"
    """Homing follows the reverse route by a scene of it that matches the view: the rows
    that ``no-reverse-route`` removes."""


class StateTag(enum.StrEnum):
    """What a state is for (:attr:`Automaton.state_tags`)."""

    FALLBACK = "fallback"
    """A behaviour state of homing without the route: a return that enters one is not by
    the route, and its ticks are fallback ticks."""


class Level(enum.IntEnum):
    """The three levels of the paper's control system."""

    BASIC = 1
    META = 2
    BEHAVIOUR = 3


@dataclass(frozen=True, slots=True)
class Transition:
    """One row: in ``state``, when ``condition`` holds, do ``actions``, go to ``next_state``.
    ``tags`` say what the row is for, so that an ablation selects rows by them
    (:class:`RowTag`); they change nothing in how the row runs."""

    state: str
    condition: str
    next_state: str
    actions: tuple[str, ...] = ()
    tags: frozenset[RowTag] = frozenset()


@dataclass(frozen=True, slots=True)
class Automaton:
    """A Mealy machine as a table."""

    name: str
    level: Level
    initial: str
    finals: tuple[str, ...]
    transitions: tuple[Transition, ...]
    description: str = ""
    state_tags: tuple[tuple[str, StateTag], ...] = ()
    """``(state, tag)`` pairs: what some states are for; they change nothing in how the
    table runs."""

    def tagged(self, tag: StateTag) -> frozenset[str]:
        """The states tagged ``tag``."""
        return frozenset(state for state, t in self.state_tags if t is tag)

    @property
    def states(self) -> tuple[str, ...]:
        """Every state named in the table, initial first, in order of appearance."""
        seen = [self.initial]
        for row in self.transitions:
            for name in (row.state, row.next_state):
                if name not in (ANY_STATE, SAME_STATE) and name not in seen:
                    seen.append(name)
        for name in self.finals:
            if name not in seen:
                seen.append(name)
        return tuple(seen)

    def rows_for(self, state: str) -> tuple[Transition, ...]:
        """The rows that apply in ``state`` (wildcard rows first); none in a final state."""
        if state in self.finals:
            return ()
        wild = tuple(r for r in self.transitions if r.state == ANY_STATE)
        return wild + tuple(r for r in self.transitions if r.state == state)


def condition_terms(condition: str) -> tuple[str, ...]:
    """The terms of a condition expression, each ``name`` or ``name:argument`` without its
    negation."""
    if condition == ALWAYS:
        return ()
    return tuple(part.strip().lstrip("!") for part in condition.split("&"))


Condition = Callable[[], bool]
"""A compiled condition: a function of nothing (it reads the controller it is bound to)."""


def compile_condition(condition: str, conditions: Mapping[str, Callable[..., bool]]) -> Condition:
    """Turn a condition expression into one function (``name:argument`` calls the condition
    with the argument)."""
    if condition == ALWAYS:
        return lambda: True
    parts: list[tuple[bool, Condition]] = []
    for part in condition.split("&"):
        part = part.strip()
        negate = part.startswith("!")
        name, sep, arg = part.lstrip("!").partition(":")
        fn = conditions[name]
        parts.append((negate, functools.partial(fn, arg) if sep else fn))
    if len(parts) == 1:
        negate, fn = parts[0]
        return (lambda: not fn()) if negate else fn
    return lambda: all(fn() != negate for negate, fn in parts)


class Registry:
    """The conditions and actions a controller class offers the tables, by name.

    Methods are registered explicitly with the :meth:`condition` and :meth:`action`
    decorators; a subclass's registry starts from its parents' entries (and may replace
    them). :meth:`bind` gives the functions of one controller object.
    """

    __slots__ = ("actions", "arguments", "condition_arguments", "conditions")

    def __init__(self, *parents: Registry) -> None:
        self.conditions: dict[str, Callable[..., bool]] = {}
        self.actions: dict[str, Callable[..., None]] = {}
        self.arguments: dict[str, Argument] = {}
        """The argument each action takes."""
        self.condition_arguments: dict[str, Argument] = {}
        """The argument each condition takes."""
        for parent in parents:
            self.conditions.update(parent.conditions)
            self.actions.update(parent.actions)
            self.arguments.update(parent.arguments)
            self.condition_arguments.update(parent.condition_arguments)

    def condition(
        self, name: str, argument: Argument = None
    ) -> Callable[[Callable[..., bool]], Callable[..., bool]]:
        """Register a condition method (``method(self) -> bool``, or ``method(self,
        argument: str) -> bool`` when it takes ``argument``; no side effects)."""

        def register(fn: Callable[..., bool]) -> Callable[..., bool]:
            self.conditions[name] = fn
            self.condition_arguments[name] = argument
            return fn

        return register

    def action(
        self, name: str, argument: Argument = None
    ) -> Callable[[Callable[..., None]], Callable[..., None]]:
        """Register an action method (``method(self, argument) -> None``) and the
        argument it takes (``None``: none, it is given ``""``; an enum: one of its values,
        given as the enum's member; :data:`AUTOMATON_NAME`: an automaton of the set, given
        by its name)."""

        def register(fn: Callable[..., None]) -> Callable[..., None]:
            self.actions[name] = fn
            self.arguments[name] = argument
            return fn

        return register

    def bind(
        self, owner: object
    ) -> tuple[dict[str, Callable[..., bool]], dict[str, Callable[[str], None]]]:
        """The conditions and actions as functions bound to ``owner``."""
        return (
            {name: fn.__get__(owner) for name, fn in self.conditions.items()},
            {name: fn.__get__(owner) for name, fn in self.actions.items()},
        )


class Machine:
    """A running automaton: its table, compiled, and its current state."""

    __slots__ = ("_rows", "automaton", "state")

    def __init__(self, automaton: Automaton, conditions: Mapping[str, Callable[..., bool]]) -> None:
        self.automaton = automaton
        self.state = automaton.initial
        self._rows: dict[str, list[tuple[Condition, Transition]]] = {}
        for state in automaton.states:
            self._rows[state] = [
                (compile_condition(r.condition, conditions), r) for r in automaton.rows_for(state)
            ]

    @property
    def finished(self) -> bool:
        """Whether the machine is in a final state."""
        return self.state in self.automaton.finals

    def step(self, run_action: Callable[[str], None]) -> Transition | None:
        """Fire the first row of the current state whose condition holds."""
        for test, row in self._rows[self.state]:
            if test():
                for action in row.actions:
                    run_action(action)
                if row.next_state != SAME_STATE:
                    self.state = row.next_state
                return row
        return None


def argument_problem(term: str, argument: Argument, kind: str = "action") -> str | None:
    """What is wrong with the argument of ``term`` (``name`` or ``name:argument``) for a
    ``kind`` (action or condition) that takes ``argument`` (see :meth:`Registry.action`),
    or ``None``."""
    name, sep, arg = term.partition(":")
    if argument is None:
        return f"{kind} {name!r} takes no argument, got {arg!r}" if sep else None
    if argument == AUTOMATON_NAME or isinstance(argument, str):
        return None  # the automaton is checked against the set by table_problems
    allowed = [member.value for member in argument]
    if arg not in allowed:
        return f"{kind} {term!r}: {arg!r} is not one of {', '.join(allowed)}"
    return None


def table_problems(
    automata: Mapping[str, Automaton],
    conditions: Mapping[str, object],
    actions: Mapping[str, object],
    starts: Mapping[str, Level] | None = None,
    arguments: Mapping[str, Argument] | None = None,
    condition_arguments: Mapping[str, Argument] | None = None,
) -> list[str]:
    """Every problem of a set of tables: unknown conditions or actions, an argument the
    condition or action does not take (with ``condition_arguments`` and ``arguments``, the
    registry's), missing states, states without a way out, a condition naming an automaton
    that does not exist, and ``start``/``push``/``basic`` actions naming an automaton that
    does not exist or sits on the wrong level."""
    problems: list[str] = []
    for name, automaton in automata.items():
        if automaton.name != name:
            problems.append(f"{name}: the automaton calls itself {automaton.name!r}")
        states = automaton.states
        for index, row in enumerate(automaton.transitions):
            where = f"{name}.transitions[{index}]"
            if row.state not in (*states, ANY_STATE):
                problems.append(f"{where}: unknown state {row.state!r}")
            if row.state in automaton.finals:
                problems.append(f"{where}: a final state has no transitions")
            problems += [
                f"{where}: {p}"
                for p in _condition_problems(
                    row.condition, automata, conditions, condition_arguments
                )
            ]
            for action in row.actions:
                problems += [
                    f"{where}: {p}"
                    for p in _action_problems(
                        action, automaton, automata, actions, starts, arguments
                    )
                ]
        for state, tag in automaton.state_tags:
            if state not in states:
                problems.append(f"{name}: state {state!r} tagged {tag.value!r} is not in the table")
        for state in states:
            if state in automaton.finals:
                continue
            rows = automaton.rows_for(state)
            if not rows:
                problems.append(f"{name}: state {state!r} has no transitions")
            elif not any(r.condition == ALWAYS for r in rows) and automaton.level is Level.BASIC:
                problems.append(f"{name}: basic state {state!r} has no 'always' row")
    return problems


def _condition_problems(
    condition: str,
    automata: Mapping[str, Automaton],
    conditions: Mapping[str, object],
    arguments: Mapping[str, Argument] | None,
) -> list[str]:
    """What is wrong with the terms of one row's condition."""
    problems = []
    for term in condition_terms(condition):
        name, _, arg = term.partition(":")
        if name not in conditions:
            problems.append(f"unknown condition {name!r}")
        elif arguments is not None and name in arguments:
            wrong = argument_problem(term, arguments[name], "condition")
            if wrong is not None:
                problems.append(wrong)
            elif arguments[name] == AUTOMATON_NAME and arg not in automata:
                problems.append(f"condition {term!r} names no automaton")
    return problems


def _action_problems(
    action: str,
    automaton: Automaton,
    automata: Mapping[str, Automaton],
    actions: Mapping[str, object],
    starts: Mapping[str, Level] | None,
    arguments: Mapping[str, Argument] | None,
) -> list[str]:
    """What is wrong with one action of a row of ``automaton``."""
    problems = []
    child_level = {"start": Level.META, "push": Level.META, "basic": Level.BASIC, **(starts or {})}
    verb, _, arg = action.partition(":")
    if verb not in actions:
        problems.append(f"unknown action {verb!r}")
    elif arguments is not None and verb in arguments:
        wrong = argument_problem(action, arguments[verb])
        if wrong is not None:
            problems.append(wrong)
    if verb in child_level:
        target = automata.get(arg)
        if target is None:
            problems.append(f"action {action!r} names no automaton")
        elif target.level is not child_level[verb]:
            problems.append(
                f"action {action!r} starts a level {int(target.level)} "
                f"automaton, expected level {int(child_level[verb])}"
            )
        elif target.level >= automaton.level:
            problems.append(f"{action!r} starts an automaton of its level")
    return problems


def _label(row: Transition) -> str:
    out = row.condition
    if row.actions:
        out += " / " + ", ".join(row.actions)
    return out


def _edges(automaton: Automaton) -> list[tuple[str, str, str]]:
    """``(source, target, label)`` of every row; a row for any state starts at the pseudo
    state :data:`ANY_STATE` (drawn once, not repeated from every state)."""
    out = []
    for row in automaton.transitions:
        target = row.state if row.next_state == SAME_STATE else row.next_state
        out.append((row.state, target, _label(row)))
    return out


ANY_LABEL = "any state"
"""How the diagrams name the pseudo state of rows that apply in every state."""


def to_dot(automata: Mapping[str, Automaton]) -> str:
    """The tables as one Graphviz ``dot`` document: one cluster per automaton, laid out top
    to bottom, a row of clusters per level (the behaviour on top); edge labels break after
    each action, and the rows that apply in every state leave one dashed ``any state`` box
    (instead of an edge from every state)."""
    lines = [
        "digraph automata {",
        "  rankdir=TB;",
        "  nodesep=0.25;",
        "  ranksep=0.35;",
        "  node [shape=ellipse, fontsize=10];",
        "  edge [fontsize=8];",
    ]
    for name, automaton in automata.items():
        lines.append(f'  subgraph "cluster_{name}" {{')
        lines.append(f'    label="{name} (level {int(automaton.level)})";')
        for state in automaton.states:
            shape = "doublecircle" if state in automaton.finals else "ellipse"
            label = state + "".join(
                f"\\n({t.value})" for s, t in automaton.state_tags if s == state
            )
            lines.append(f'    "{name}.{state}" [label="{label}", shape={shape}];')
        if any(row.state == ANY_STATE for row in automaton.transitions):
            lines.append(
                f'    "{name}.{ANY_STATE}" [label="{ANY_LABEL}", shape=box, style=dashed];'
            )
        lines.append(f'    "{name}.__start" [shape=point, label=""];')
        lines.append(f'    "{name}.__start" -> "{name}.{automaton.initial}";')
        for source, target, label in _edges(automaton):
            # one action a line: the long action lists made the edges (and the graph) wide
            text = label.replace('"', '\\"').replace(" / ", "\\n/ ").replace(", ", ",\\n")
            lines.append(f'    "{name}.{source}" -> "{name}.{target}" [label="{text}"];')
        lines.append("  }")
    lines += _level_rows(automata)
    lines.append("}")
    return "\n".join(lines) + "\n"


def _level_rows(automata: Mapping[str, Automaton]) -> list[str]:
    """Invisible edges that put each level's clusters in a row below the level above (from
    every state above to a hidden point, from it to every start below): without them all
    clusters stood in one row."""
    levels = sorted({a.level for a in automata.values()}, reverse=True)
    lines = []
    for number, (upper, lower) in enumerate(itertools.pairwise(levels)):
        row = f"__row{number}"
        lines.append(f'  "{row}" [shape=point, style=invis, label=""];')
        for name, automaton in automata.items():
            if automaton.level == upper:
                nodes = [*automaton.states, "__start"]
                if any(r.state == ANY_STATE for r in automaton.transitions):
                    nodes.append(ANY_STATE)
                lines += [f'  "{name}.{node}" -> "{row}" [style=invis];' for node in nodes]
            elif automaton.level == lower:
                lines.append(f'  "{row}" -> "{name}.__start" [style=invis];')
    return lines


def to_mermaid_diagram(automaton: Automaton) -> str:
    """One automaton as a Mermaid ``stateDiagram-v2`` (one diagram: what a ``.mmd`` file or
    the Mermaid CLI takes); rows that apply in every state leave one ``any state``."""
    lines = [f"%% {automaton.name} (level {int(automaton.level)})", "stateDiagram-v2"]
    if any(row.state == ANY_STATE for row in automaton.transitions):
        lines.append(f'    state "{ANY_LABEL}" as any_state')
    lines.append(f"    [*] --> {automaton.initial}")
    for source, target, label in _edges(automaton):
        source = "any_state" if source == ANY_STATE else source
        target = "any_state" if target == ANY_STATE else target
        lines.append(f"    {source} --> {target}: {label.replace(':', '#58;')}")
    for final in automaton.finals:
        lines.append(f"    {final} --> [*]")
    for state, tag in automaton.state_tags:
        lines.append(f"    note right of {state}: {tag.value}")
    return "\n".join(lines) + "\n"


def to_mermaid(automata: Mapping[str, Automaton]) -> str:
    """The tables as one Markdown document: a heading and a fenced ``mermaid`` block per
    automaton, so that each diagram stands alone (GitHub and ``mmdc -i automata.md`` render
    every block; a bare stream of several diagrams is no valid Mermaid input)."""
    parts = ["# Automata", ""]
    for name, automaton in automata.items():
        parts += [
            f"## {name} (level {int(automaton.level)})",
            "",
            automaton.description,
            "",
            "```mermaid",
            to_mermaid_diagram(automaton).rstrip("\n"),
            "```",
            "",
        ]
    return "\n".join(parts)
