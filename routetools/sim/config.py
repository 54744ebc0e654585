"""Options of a simulated run and parameters of the animat's controller."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

from routetools.errors import Param, SimError
from routetools.reverse import DEFAULT_MIN_PERIOD_TICKS, Method, ReverseMethod, method_named
from routetools.scene.config import (
    LOST_SIGHT_TICKS,
    PASS_MARGIN_DEG,
    PASSED_CONE_DEG,
    TRACK_GATE_DEG,
)
from routetools.sim.choices import Ablation, Profile, check_choice
from routetools.sim.robot import RobotErrors

if TYPE_CHECKING:
    from routetools.model.world import AnimatConfig

TICK_S = 0.1
"""Seconds per tick (conventional: the simulation runs in ticks)."""

CELL_M = 0.1
"""Metres per cell (conventional: a cell is the robot's characteristic length)."""


@dataclass(frozen=True, slots=True)
class ControlConfig:
    """Parameters of the controller (distances in cells, times in ticks)."""

    clearance_cells: float = 3.0
    """How far from a reference landmark's edge the animat passes it."""
    obstacle_trigger_cells: float = 2.5
    """Free distance ahead below which obstacle avoidance starts."""
    obstacle_clear_cells: float = 6.0
    """Free distance ahead at which the animat stops turning away."""
    corridor_margin_cells: float = 0.5
    """Extra half-width of the range finder's corridor beyond the body."""
    sidestep_cells: float = 6.0
    """Straight movement after turning away from an obstacle (timed: cells / speed ticks)."""
    depart_cells: float = 8.0
    """Straight movement after passing a reference landmark (timed: cells / speed ticks)."""
    min_period_ticks: int = DEFAULT_MIN_PERIOD_TICKS
    """The reverse route skips scenes whose assigned period is shorter (ticks; 50, as in
    ``routetools reverse`` and ``replay``)."""
    match_every_ticks: int = 3
    """How often scenes are matched while scanning or homing (ticks)."""
    max_segments: int = 12
    """Segments a scout walks before it gives its search up."""
    max_search_ticks: int = 4000
    """Ticks a scout searches before it gives up."""
    rest_ticks: int = 500
    """Ticks the animat rests at the base after a failed search."""
    search_turn_step_deg: float = 137.5
    """Each new search starts this much clockwise of the previous one."""
    max_lost: int = 3
    """How often the forager may lose its route and search for it before giving up."""
    aligned_deg: float = 6.0
    """A turn to a heading is over within this many degrees."""
    track_gate_cells: float = 3.0
    """``odometry``: a sighting updates a tracked object when it is this near to the
    prediction."""
    track_gate_deg: float = TRACK_GATE_DEG
    """``paper``: a landmark in view is the one being gone around when it shares an id and
    its compass direction is within this of where it was last seen
    (:func:`~routetools.scene.scout_rules.follow`). The animat's; route building has its
    own, ``SceneConfig.track_gate_deg``, with the same default."""
    pass_margin_deg: float = PASS_MARGIN_DEG
    """``paper``: the reference is gone around when it leaves the view within this of the
    view's edge on its bypass side (:func:`~routetools.scene.scout_rules.at_edge`). The
    animat's; route building has its own, ``SceneConfig.pass_margin_deg``, with the same
    default."""
    passed_cone_deg: float = PASSED_CONE_DEG
    """``paper``: a landmark is not taken as a new reference when it shares an id with a
    reference passed in this search and lies within this of the way back to it (0: off;
    :func:`~routetools.scene.scout_rules.behind`). The animat's; route building has its
    own, ``SceneConfig.passed_cone_deg``, with the same default."""
    lost_sight_ticks: int = LOST_SIGHT_TICKS
    """``paper``: a reference or goal out of view longer than this is lost
    (:func:`~routetools.scene.scout_rules.lost`). The animat's; route building has its
    own, ``SceneConfig.lost_sight_ticks``, with the same default."""
    go_around_slack_ticks: int = 200
    """Going around a landmark may take 4 x its distance / speed + this many ticks."""
    leg_match_fraction: float = 0.3
    """``paper``: on a reverse-route leg, the scene is looked for once this share of the
    leg's period has been walked."""
    onward_tries: int = 3
    """``paper``: how often a lost animat walks on past the presumed base and scans again
    before it heads for the presumed base anew."""
    homing_probes: int = 3
    """``paper``: how often a lost homing animat moves a little on the scene's compass
    bearing and scans for the scene again before it falls back on the presumed base
    direction (0: it falls back at once)."""
    probe_cells: float = 15.0
    """``paper``: how far it moves each time (timed: cells / speed ticks)."""
    onward_cells: float = 40.0
    """``paper``: how far it walks on each time (at its speed, by the timer)."""
    move_timeout_ticks: int = 3000
    """Longest single movement to a goal."""
    spiral_step_cells: float = 20.0
    """``odometry``: growth of the legs of the square spiral searched for the base around
    where it should be."""

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not isinstance(value, int | float) or isinstance(value, bool) or value < 0:
                raise SimError(
                    f"control setting {name} must be a number >= 0, got {value!r}.", parameter=name
                )


@dataclass(frozen=True, slots=True)
class SimOptions:
    """Options of one simulated run. A choice (``profile``, ``ablation``,
    ``reverse_method``) may be given by its name and is kept as its enum's member.

    Raises:
        SimError: an option out of its range, or a name that is no choice (``parameter``
            names the option).
    """

    seed: int = 0
    heading_deg: float = 0.0
    ticks: int = 20000
    passes: int = 4
    record: bool = True
    """Keep frames, sightings and events (off in experiments, which need only outcomes)."""
    profile: Profile = Profile.PAPER
    """Which animat: ``paper`` (no odometer) or ``odometry`` (the extension)."""
    ablation: Ablation = Ablation.NONE
    """What homing leaves out: ``none``, ``no-reverse-route`` or ``no-fallback``."""
    reverse_method: ReverseMethod = ReverseMethod.MIRROR
    """How homing's reverse route is computed: ``mirror`` (the paper's) or ``predicted``
    (the views expected where each reverse segment starts, from the animat's speed, view
    and range; beyond the paper, see ``docs/method.md``)."""
    control: ControlConfig = field(default_factory=ControlConfig)
    noise_scale: float = 1.0
    """K: multiplies the size of every error of the robot (:class:`RobotErrors`); 1 is the
    default model, 0 the ideal animat (the world's own sensor noise only)."""
    errors: RobotErrors = field(default_factory=RobotErrors)
    """The robot error model at noise scale 1."""
    displace_cells: float = 0.0
    """The challenge of the literature's displaced ants: at the resource, before homing,
    the animat is carried this far in a random direction (seeded); it is not told."""
    base_view_cells: float | None = None
    """How far the base is seen; ``None``: as its marker is, through the camera model
    (with noise scale 0: as far as the locator reaches)."""

    def __post_init__(self) -> None:
        if not isinstance(self.seed, int) or self.seed < 0:
            raise SimError(Param("seed"), f" must be an integer >= 0, got {self.seed!r}.")
        if not 0 <= self.heading_deg < 360:
            raise SimError(
                Param("heading_deg"), f" must be in [0, 360) degrees, got {self.heading_deg!r}."
            )
        if self.ticks < 1:
            raise SimError(Param("ticks"), f" (per run) must be at least 1, got {self.ticks}.")
        if self.passes < 1:
            raise SimError(Param("passes"), f" (per run) must be at least 1, got {self.passes}.")
        for name in ("noise_scale", "displace_cells"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or not 0 <= value < math.inf:
                raise SimError(Param(name), f" must be a number >= 0, got {value!r}.")
        view = self.base_view_cells
        if view is not None and (not isinstance(view, int | float) or not 0 < view < math.inf):
            raise SimError(
                Param("base_view_cells"), f" must be a number > 0 (cells), got {view!r}."
            )
        object.__setattr__(self, "profile", check_choice("profile", self.profile, Profile))
        object.__setattr__(self, "ablation", check_choice("ablation", self.ablation, Ablation))
        method = check_choice("reverse method", self.reverse_method, ReverseMethod)
        object.__setattr__(self, "reverse_method", method)

    def reverse_method_for(self, animat: AnimatConfig) -> Method:
        """Homing's reverse method for ``animat``: ``predicted`` expects the views of its
        speed, field of view and range."""
        return method_named(
            self.reverse_method,
            speed_cells_per_tick=animat.speed_cells_per_tick,
            fov_deg=animat.fov_deg,
            range_cells=animat.range_cells,
        )

    def document(self) -> dict[str, Any]:
        """The options as a plain dict (for ``meta.json``)."""
        return {
            "ticks": self.ticks,
            "passes": self.passes,
            "profile": self.profile,
            "ablation": self.ablation,
            "reverse_method": self.reverse_method,
            "min_period_ticks": self.control.min_period_ticks,
            "control": asdict(self.control),
            "noise_scale": self.noise_scale,
            "robot_errors": asdict(self.errors),
            "displace_cells": self.displace_cells,
            "base_view_cells": self.base_view_cells,
        }
