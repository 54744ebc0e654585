"""Options of a simulated run and parameters of the animat's controller."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from routetools.errors import SimError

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
    sidestep_ticks: int = 6
    """Ticks of straight movement after turning away from an obstacle."""
    depart_ticks: int = 8
    """Ticks of straight movement after passing a reference landmark."""
    min_period_ticks: int = 20
    """The reverse route skips scenes whose assigned period is shorter (ticks)."""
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
    """How often the forager goes to where a lost scene should be before giving up."""
    aligned_deg: float = 6.0
    """A turn to a heading is over within this many degrees."""
    track_gate_cells: float = 3.0
    """A sighting updates a tracked object when it is this near to the prediction."""
    move_timeout_ticks: int = 3000
    """Longest single movement to a goal."""
    spiral_step_cells: float = 20.0
    """Growth of the legs of the square spiral searched for the base around where it
    should be."""

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not isinstance(value, int | float) or isinstance(value, bool) or value < 0:
                raise SimError(f"control setting {name} must be a number >= 0, got {value!r}.")


@dataclass(frozen=True, slots=True)
class SimOptions:
    """Options of one simulated run."""

    seed: int = 0
    heading_deg: float = 0.0
    ticks: int = 20000
    passes: int = 4
    record: bool = True
    """Keep frames, sightings and events (off in experiments, which need only outcomes)."""
    control: ControlConfig = field(default_factory=ControlConfig)

    def __post_init__(self) -> None:
        if not isinstance(self.seed, int) or self.seed < 0:
            raise SimError(f"--seed must be an integer >= 0, got {self.seed!r}.")
        if not 0 <= self.heading_deg < 360:
            raise SimError(f"--heading must be in [0, 360) degrees, got {self.heading_deg!r}.")
        if self.ticks < 1:
            raise SimError(f"--ticks must be at least 1, got {self.ticks}.")
        if self.passes < 1:
            raise SimError(f"--passes must be at least 1, got {self.passes}.")

    def document(self) -> dict[str, Any]:
        """The options as a plain dict (for ``meta.json``)."""
        return {
            "ticks": self.ticks,
            "passes": self.passes,
            "control": asdict(self.control),
        }
