"""The simulator's choices as enums: the profiles and ablations a run is made with, the
arguments the automata tables give their actions (checked when a table set is used, so a
misspelt argument fails at once instead of taking another branch), and which route a
matched or lost scene is of."""

from __future__ import annotations

import enum
from collections.abc import Sequence
from typing import TypeVar

from routetools.errors import Param, SimError
from routetools.model.run import EventType


class Profile(enum.StrEnum):
    """Which animat: the paper's (no odometer) or the extension with path integration."""

    PAPER = "paper"
    ODOMETRY = "odometry"


class Ablation(enum.StrEnum):
    """What homing leaves out: nothing; the reverse route (homing goes straight to the
    profile's fallback); the fallback (a lost animat only scans on the spot, for the base or
    a later scene of the route)."""

    NONE = "none"
    NO_REVERSE_ROUTE = "no-reverse-route"
    NO_FALLBACK = "no-fallback"


Choice = TypeVar("Choice", bound=enum.StrEnum)
"""An enum of choices, such as :class:`Profile`."""


def check_choice(kind: str, value: str, choices: type[Choice]) -> Choice:
    """The member of ``choices`` that ``value`` is or names; otherwise a :class:`SimError`
    naming them (``kind`` says what is chosen: ``reverse method``)."""
    try:
        return choices(value)
    except ValueError:
        raise SimError(
            f"unknown {kind} {value!r}; expected one of {', '.join(choices)}.",
            parameter=kind.replace(" ", "_"),
        ) from None


def choices_of(parameter: str, value: str | Sequence[str], choices: type[Choice]) -> list[Choice]:
    """The members of ``choices`` that ``value`` names (a name, a comma-separated list or a
    list; in order, no repeats); ``parameter`` names the value in errors.

    Raises:
        SimError: no name, or one that is not of ``choices``.
    """
    parts = value.split(",") if isinstance(value, str) else list(value)
    names = list(dict.fromkeys(p.strip() for p in parts if p.strip()))
    known = tuple(choices)
    if not names:
        raise SimError(Param(parameter), f" needs at least one of {', '.join(known)}.")
    for name in names:
        if name not in known:
            raise SimError(Param(parameter), f" {name!r} is not one of {', '.join(known)}.")
    return [choices(name) for name in names]


class PassKind(enum.StrEnum):
    """A leg of the run (``begin_pass:<kind>``)."""

    SCOUT = "scout"
    HOMING = "homing"
    FORAGER = "forager"


class SearchMode(enum.StrEnum):
    """What ``search_landmark`` looks for (``set_search:<mode>``): a new landmark, the
    reverse route's scene, the forager's scene, or the base."""

    NEW = "new"
    BACK = "back"
    SCENE = "scene"
    BASE = "base"


class Candidate(enum.StrEnum):
    """Which memorised scenes a match is looked for among (``keep_match:<scope>``): the
    reverse route's current scene or the next (``near``), any reverse scene not passed yet
    (``later``), the forager's current scene (``scene``) or its current scene or the next
    (``either``)."""

    NEAR = "near"
    LATER = "later"
    SCENE = "scene"
    EITHER = "either"


class RouteName(enum.StrEnum):
    """Which of the animat's routes a matched or lost scene is of (an event's ``route``):
    the direct route out to the resource, or the reverse route back to the base."""

    DIRECT = "direct"
    BACK = "back"


class LegKind(enum.StrEnum):
    """The leg ``start_leg:<kind>`` sets up for ``move_on_heading`` (``paper``)."""

    BACK = "back"
    PROBE_BACK = "probe_back"
    FALLBACK = "fallback"
    ONWARD = "onward"
    PROBE = "probe"


class Goal(enum.StrEnum):
    """What ``set_goal:<goal>`` heads for under ``paper``: a goal in view."""

    BASE = "base"
    RESOURCE = "resource"


class OdometryGoal(enum.StrEnum):
    """What ``set_goal:<goal>`` heads for under ``odometry``: a goal in view, the home
    vector's end, the next corner of the spiral, the place of the next scene."""

    BASE = "base"
    RESOURCE = "resource"
    HOME = "home"
    SPIRAL = "spiral"
    NEXT_PLACE = "next_place"


class EventKind(enum.StrEnum):
    """The events a table records with ``event:<kind>``: the run format's
    :class:`~routetools.model.run.EventType` values that a row of the tables records (the
    controller records the others: a pass's start and end, a memorised or matched scene, a
    loss)."""

    REACHED_RESOURCE = EventType.REACHED_RESOURCE.value
    REACHED_BASE = EventType.REACHED_BASE.value
    SEARCH_FAILED = EventType.SEARCH_FAILED.value
    ROUTE_END = EventType.ROUTE_END.value


class Counter(enum.StrEnum):
    """What ``reset:<counter>`` sets to zero, on the row that starts the meta-automaton
    that counts it: the degrees a scan has turned (``search_landmark``), the ticks rested
    (``rest``)."""

    SCAN = "scan"
    REST = "rest"


class Budget(enum.StrEnum):
    """The budget of ticks ``budget:<kind>`` gives the meta-automaton just started under
    ``paper`` (instead of ``move_timeout_ticks``): going around the reference landmark."""

    AROUND = "around"


class OdometryBudget(enum.StrEnum):
    """The budget of ticks ``budget:<kind>`` gives the meta-automaton just started under
    ``odometry`` (instead of ``move_timeout_ticks``): going around the reference landmark,
    or moving to a place known by path integration only."""

    AROUND = "around"
    PLACE = "place"
