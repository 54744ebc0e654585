"""The simulator's profiles (which animat) and ablations (which part of homing is taken out).

- ``paper``: the paper's animat (``routetools.sim.paper``): locator, compass, timer and
  range finders; no odometer, no position. The default.
- ``odometry``: the extension with path integration (``routetools.sim.pathint``): home
  vector, spiral search, remembered places.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from routetools.errors import Param, SimError
from routetools.sim.automata import Automaton
from routetools.sim.choices import Profile
from routetools.sim.tables import ABLATIONS, ODOMETRY_AUTOMATA, PAPER_AUTOMATA, ablated

if TYPE_CHECKING:
    from routetools.sim.controller import BaseController

PROFILES = tuple(p.value for p in Profile)
"""The profiles' names (:class:`~routetools.sim.choices.Profile`), the default first."""

__all__ = [
    "ABLATIONS",
    "PROFILES",
    "check_choice",
    "choices_of",
    "controller_class",
    "profile_automata",
    "profile_problems",
]


def check_choice(kind: str, value: str, choices: tuple[str, ...]) -> str:
    """``value`` when it is one of ``choices``; otherwise a :class:`SimError` naming them."""
    if value not in choices:
        raise SimError(
            f"unknown {kind} {value!r}; expected one of {', '.join(choices)}.",
            parameter=kind.replace(" ", "_"),
        )
    return value


def choices_of(parameter: str, value: str | Sequence[str], choices: tuple[str, ...]) -> list[str]:
    """The names of ``value`` (a name, a comma-separated list or a list; in order, no
    repeats), each one of ``choices``; ``parameter`` names the value in errors.

    Raises:
        SimError: no name, or one that is not of ``choices``.
    """
    parts = value.split(",") if isinstance(value, str) else list(value)
    names = list(dict.fromkeys(p.strip() for p in parts if p.strip()))
    if not names:
        raise SimError(Param(parameter), f" needs at least one of {', '.join(choices)}.")
    for name in names:
        if name not in choices:
            raise SimError(Param(parameter), f" {name!r} is not one of {', '.join(choices)}.")
    return names


def controller_class(profile: str) -> type[BaseController]:
    """The controller class of ``profile``."""
    check_choice("profile", profile, PROFILES)
    if profile == "paper":
        from routetools.sim.paper import PaperController

        return PaperController
    from routetools.sim.pathint import OdometryController

    return OdometryController


def profile_automata(profile: str, ablation: str = "none") -> dict[str, Automaton]:
    """The tables of ``profile`` with ``ablation`` applied."""
    check_choice("profile", profile, PROFILES)
    check_choice("ablation", ablation, ABLATIONS)
    base = PAPER_AUTOMATA if profile == "paper" else ODOMETRY_AUTOMATA
    return ablated(base, profile, ablation)


def profile_problems(profile: str, ablation: str = "none") -> list[str]:
    """Every problem of the profile's tables (with ``ablation``) against the conditions and
    actions its controller registers (:func:`~routetools.sim.automata.table_problems`)."""
    from routetools.sim.automata import table_problems

    registry = controller_class(profile).registry
    return table_problems(
        profile_automata(profile, ablation),
        registry.conditions,
        registry.actions,
        arguments=registry.arguments,
    )
