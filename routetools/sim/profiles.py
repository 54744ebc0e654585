"""The simulator's profiles (which animat) and ablations (which part of homing is taken out).

- ``paper``: the paper's animat (``routetools.sim.paper``): locator, compass, timer and
  range finders; no odometer, no position. The default.
- ``odometry``: the extension with path integration (``routetools.sim.pathint``): home
  vector, spiral search, remembered places.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from routetools.sim.automata import Automaton
from routetools.sim.choices import Ablation, Profile, check_choice, choices_of
from routetools.sim.tables import ODOMETRY_AUTOMATA, PAPER_AUTOMATA, ablated

if TYPE_CHECKING:
    from routetools.model.world import World
    from routetools.scene import SceneConfig
    from routetools.sim.config import SimOptions
    from routetools.sim.controller import BaseController
    from routetools.sim.geometry import Field

__all__ = [
    "check_choice",
    "choices_of",
    "controller_class",
    "make_controller",
    "profile_automata",
    "profile_problems",
]


def controller_class(profile: Profile | str) -> type[BaseController]:
    """The controller class of ``profile``."""
    if check_choice("profile", profile, Profile) is Profile.PAPER:
        from routetools.sim.paper import PaperController

        return PaperController
    from routetools.sim.pathint import OdometryController

    return OdometryController


def profile_automata(
    profile: Profile | str, ablation: Ablation | str = Ablation.NONE
) -> dict[str, Automaton]:
    """The tables of ``profile`` with ``ablation`` applied."""
    choice = check_choice("profile", profile, Profile)
    base = PAPER_AUTOMATA if choice is Profile.PAPER else ODOMETRY_AUTOMATA
    return ablated(base, choice, check_choice("ablation", ablation, Ablation))


def profile_problems(profile: Profile | str, ablation: Ablation | str = Ablation.NONE) -> list[str]:
    """Every problem of the profile's tables (with ``ablation``) against the conditions and
    actions its controller registers (:func:`~routetools.sim.automata.table_problems`)."""
    from routetools.sim.automata import table_problems

    registry = controller_class(profile).registry
    return table_problems(
        profile_automata(profile, ablation),
        registry.conditions,
        registry.actions,
        arguments=registry.arguments,
        condition_arguments=registry.condition_arguments,
    )


def make_controller(
    profile: Profile | str,
    world: World,
    field_: Field,
    options: SimOptions,
    scene_config: SceneConfig,
    automata: Mapping[str, Automaton] | None = None,
    record_events: bool = True,
) -> BaseController:
    """The controller of ``profile`` (``paper`` or ``odometry``) running ``automata``
    (default: the profile's own tables)."""
    cls = controller_class(profile)
    return cls(
        world,
        field_,
        options,
        scene_config,
        automata if automata is not None else profile_automata(profile),
        record_events=record_events,
    )
