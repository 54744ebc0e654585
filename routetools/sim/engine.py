"""The automaton engine: a set of transition tables stepped on three levels, each tick.

:class:`Engine` runs the tables of :mod:`routetools.sim.automata` and knows no automaton,
state or event by name, only what the tables' grammar names (the behaviour is the set's
one level-3 automaton; a meta-automaton ends in ``done`` or ``failed``; the basic
automaton :data:`~routetools.sim.automata.STANDING` is the one started meta-automata begin
on). Each tick the behaviour (level 3) steps, then the meta-automaton on top of the stack
(level 2), then the basic automaton (level 1); the actions of the rows that fire set the
motor command.

What the automata do is the behaviour's: the conditions and actions that a controller
registers (:class:`~routetools.sim.automata.Registry`) and the tables name. The engine
offers the tables the generic ones: ``start``, ``push`` and ``basic`` (which automaton
runs), ``sub_done``, ``sub_failed``, ``sub_finished`` and ``running`` (what runs and how it
ended) and ``timeout`` (the started meta-automaton's budget of ticks is used up).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import ClassVar

from routetools.errors import SimError
from routetools.sim.automata import (
    AUTOMATON_NAME,
    DONE,
    FAILED,
    STANDING,
    Automaton,
    Level,
    Machine,
    Registry,
    table_problems,
)

__all__ = ["Engine", "behaviour_of"]


def behaviour_of(automata: Mapping[str, Automaton]) -> Automaton:
    """The behaviour of a table set: its one level-3 automaton."""
    behaviours = [a for a in automata.values() if a.level is Level.BEHAVIOUR]
    if len(behaviours) != 1:
        raise SimError(
            f"the automata cannot run: a table set needs one level-{int(Level.BEHAVIOUR)} "
            f"automaton (the behaviour), got {len(behaviours)}."
        )
    return behaviours[0]


class Engine:
    """Three levels of running automata: the behaviour, a stack of meta-automata (the one on
    top runs; ``push`` suspends the others under it) and one basic automaton.

    A subclass registers its conditions and actions in a :class:`Registry` made from
    :attr:`registry`; the engine checks the tables against it when it is built.
    """

    registry: ClassVar[Registry] = Registry()
    tick: int
    """The tick being stepped."""
    command: tuple[float, float]
    """This tick's motor command ``(turn_deg, forward_cells)``, set by the actions."""
    behaviour: Machine
    meta: list[Machine]
    basic: Machine
    started_tick: int
    """The tick the running meta-automaton was started on (by ``start``)."""
    budget_ticks: int
    """The ticks it may run before ``timeout`` holds."""

    def __init__(self, automata: Mapping[str, Automaton], budget_ticks: int) -> None:
        """Check ``automata`` against the registry and stand on the basic automaton
        :data:`STANDING`; a meta-automaton started by ``start`` gets ``budget_ticks``
        unless an action sets its own."""
        self.conditions, self.actions = self.registry.bind(self)
        self._machines = dict(automata)
        problems = table_problems(
            self._machines,
            self.registry.conditions,
            self.registry.actions,
            arguments=self.registry.arguments,
            condition_arguments=self.registry.condition_arguments,
        )
        if STANDING not in self._machines or self._machines[STANDING].level is not Level.BASIC:
            problems.append(f"no basic automaton {STANDING!r} to start meta-automata on")
        if problems:
            more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
            raise SimError(f"the automata cannot run: {problems[0]}{more}.")
        self._calls = {
            action: self._call(action)
            for automaton in self._machines.values()
            for row in automaton.transitions
            for action in row.actions
        }
        self.tick = 0
        self.command = (0.0, 0.0)
        self.default_budget_ticks = budget_ticks
        self.started_tick = 0
        self.budget_ticks = 0
        self.behaviour = Machine(behaviour_of(self._machines), self.conditions)
        self.meta = []
        self._basic_cache: dict[str, Machine] = {}
        self.basic = self._basic_machine(STANDING)

    def step_automata(self, tick: int) -> tuple[float, float]:
        """Step tick ``tick``: the behaviour, the running meta-automaton (one that has
        finished and was pushed over another is taken off the stack, before and after),
        the basic one. Returns the command ``(turn_deg, forward_cells)``."""
        self.tick = tick
        self.command = (0.0, 0.0)
        self.behaviour.step(self._run)
        if self.meta:
            top = self.meta[-1]
            if top.finished and len(self.meta) > 1:
                self.meta.pop()
                top = self.meta[-1]
            top.step(self._run)
            if top.finished and len(self.meta) > 1:
                self.meta.pop()
        self.basic.step(self._run)
        return self.command

    def state_label(self) -> str:
        """The active states, top level first (the ``state`` column)."""
        meta = self.meta[-1] if self.meta else None
        middle = f"{meta.automaton.name}:{meta.state}" if meta else "-"
        return f"{self.behaviour.state}/{middle}/{self.basic.automaton.name}"

    def _call(self, action: str) -> Callable[[], None]:
        """``action`` of a table as a call of its function with its argument: the value of
        the enum the registry names for it (so the function is given a ``PassKind``, not
        the text ``homing``), else the text (an automaton's name, or ``""``)."""
        verb, _, arg = action.partition(":")
        kind = self.registry.arguments[verb]
        return functools.partial(self.actions[verb], kind(arg) if isinstance(kind, type) else arg)

    def _run(self, action: str) -> None:
        self._calls[action]()

    def _basic_machine(self, name: str) -> Machine:
        """The basic automaton ``name`` in its initial state (each is compiled once)."""
        machine = self._basic_cache.get(name)
        if machine is None:
            machine = Machine(self._machines[name], self.conditions)
            self._basic_cache[name] = machine
        machine.state = machine.automaton.initial
        return machine

    def _begin(self, name: str, push: bool) -> None:
        machine = Machine(self._machines[name], self.conditions)
        if push:
            self.meta.append(machine)
        else:
            self.meta = [machine]
            self.started_tick = self.tick
            self.budget_ticks = self.default_budget_ticks
        self.act_basic(STANDING)

    # -- which automaton runs -------------------------------------------------------------
    @registry.action("start", AUTOMATON_NAME)
    def act_start(self, name: str) -> None:
        """Start a meta-automaton in place of the running ones, with the default budget of
        ticks; the basic automaton stands."""
        self._begin(name, push=False)

    @registry.action("push", AUTOMATON_NAME)
    def act_push(self, name: str) -> None:
        """Suspend the running meta-automaton and start another (its budget is the one
        under it); it resumes afterwards."""
        self._begin(name, push=True)

    @registry.action("basic", AUTOMATON_NAME)
    def act_basic(self, name: str) -> None:
        """Run a basic automaton (kept running if it already is)."""
        if self.basic.automaton.name != name:
            self.basic = self._basic_machine(name)

    # -- what runs, how it ended ----------------------------------------------------------
    def _sub(self, state: str) -> bool:
        return len(self.meta) == 1 and self.meta[0].state == state

    @registry.condition("sub_done")
    def cond_sub_done(self) -> bool:
        """The meta-automaton started by the behaviour has finished successfully."""
        return self._sub(DONE)

    @registry.condition("sub_failed")
    def cond_sub_failed(self) -> bool:
        """The meta-automaton started by the behaviour has failed."""
        return self._sub(FAILED)

    @registry.condition("sub_finished")
    def cond_sub_finished(self) -> bool:
        """The meta-automaton has finished, either way."""
        return self._sub(DONE) or self._sub(FAILED)

    @registry.condition("running", AUTOMATON_NAME)
    def cond_running(self, name: str) -> bool:
        """The automaton ``name`` runs: it is the basic one or the meta-automaton on top."""
        return self.basic.automaton.name == name or bool(
            self.meta and self.meta[-1].automaton.name == name
        )

    @registry.condition("timeout")
    def cond_timeout(self) -> bool:
        """The running meta-automaton has taken too long (more than its budget of ticks
        since ``start``)."""
        return self.tick - self.started_tick > self.budget_ticks
