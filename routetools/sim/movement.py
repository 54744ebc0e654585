"""The movements every controller shares (:class:`Movement`, the base of
:class:`~routetools.sim.controller.BaseController`): obstacle avoidance by the range
finder, scanning, turning to a heading, resting, and the basic automata's motor commands.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from routetools.model import wrap_dir_deg, wrap_heading_deg
from routetools.sim.automata import Registry
from routetools.sim.choices import Counter
from routetools.sim.config import ControlConfig
from routetools.sim.engine import Engine
from routetools.sim.perception import Percept, View

if TYPE_CHECKING:
    from routetools.sim.controller import Memory

__all__ = ["Movement"]


class Movement(Engine):
    """The profile-independent conditions and actions that move the animat: they read the
    sensors and the memory, and set the heading it steers to and the motor command."""

    registry: ClassVar[Registry] = Registry(Engine.registry)
    mem: Memory
    cc: ControlConfig
    view: View
    speed: float
    turn_rate: float

    @property
    def percept(self) -> Percept:
        """This tick's sensor readings."""
        return self.view.percept

    # -- conditions ----------------------------------------------------------------------
    @registry.condition("path_clear")
    def cond_path_clear(self) -> bool:
        """The range finder sees free space ahead."""
        return self.percept.free_ahead_cells >= self.cc.obstacle_clear_cells

    @registry.condition("obstacle_close")
    def cond_obstacle_close(self) -> bool:
        """Something solid is close ahead."""
        return self.percept.free_ahead_cells < self.cc.obstacle_trigger_cells

    @registry.condition("sidestep_done")
    def cond_sidestep_done(self) -> bool:
        """The side-step after turning away is long enough."""
        return self.tick - self.mem.sidestep_start >= self.cc.sidestep_cells / self.speed

    @registry.condition("departed")
    def cond_departed(self) -> bool:
        """The animat has moved on clear of the landmark it passed."""
        return self.tick - self.mem.sidestep_start >= self.cc.depart_cells / self.speed

    @registry.condition("turned_too_far")
    def cond_turned_too_far(self) -> bool:
        """Turning away has gone almost all the way round (boxed in)."""
        return self.mem.avoid_turned_deg >= 300.0

    @registry.condition("full_turn")
    def cond_full_turn(self) -> bool:
        """The scan has turned a full circle."""
        return self.mem.scan_turned_deg >= 360.0

    @registry.condition("aligned")
    def cond_aligned(self) -> bool:
        """The compass shows the heading turned to."""
        error = wrap_dir_deg(self.mem.turn_target_deg - self.percept.compass_deg)
        return abs(error) <= self.cc.aligned_deg

    @registry.condition("rest_over")
    def cond_rest_over(self) -> bool:
        """The rest at the base is over."""
        return self.mem.rest_done >= self.cc.rest_ticks

    @registry.condition("blocked")
    def cond_blocked(self) -> bool:
        """The bump sensor: the last move was blocked."""
        return self.percept.blocked

    # -- actions: meta ---------------------------------------------------------------------
    @registry.action("choose_side")
    def act_choose_side(self, _: str = "") -> None:
        """Choose the side to turn away to: away from the obstacle, kept for a while."""
        mem = self.mem
        if self.tick - mem.avoid_tick > 60:
            block = self.percept.block_dir_deg
            if block > 1.0:
                mem.avoid_side = -1.0
            elif block < -1.0:
                mem.avoid_side = 1.0
            else:
                error = wrap_dir_deg(mem.desired_deg - self.percept.compass_deg)
                mem.avoid_side = -1.0 if error < 0 else 1.0
        mem.avoid_tick = self.tick
        mem.avoid_turned_deg = 0.0

    @registry.action("aim_away")
    def act_aim_away(self, _: str = "") -> None:
        """Turn on the spot to the chosen side."""
        mem = self.mem
        mem.desired_deg = wrap_heading_deg(
            self.percept.compass_deg + mem.avoid_side * self.turn_rate
        )
        mem.avoid_turned_deg += self.turn_rate
        mem.avoid_tick = self.tick

    @registry.action("hold_heading")
    def act_hold_heading(self, _: str = "") -> None:
        """Keep the present heading (the side-step)."""
        self.mem.desired_deg = self.percept.compass_deg
        self.mem.sidestep_start = self.tick

    @registry.action("aim_scan")
    def act_aim_scan(self, _: str = "") -> None:
        """Turn on by one step (clockwise) to scan."""
        mem = self.mem
        mem.desired_deg = wrap_heading_deg(self.percept.compass_deg + self.turn_rate)
        mem.scan_turned_deg += self.turn_rate

    @registry.action("aim_heading")
    def act_aim_heading(self, _: str = "") -> None:
        """Aim at the heading to turn to."""
        self.mem.desired_deg = self.mem.turn_target_deg

    # -- actions: basic --------------------------------------------------------------------
    @registry.action("halt")
    def act_halt(self, _: str = "") -> None:
        """Motors off."""
        self.command = (0.0, 0.0)

    @registry.action("forward")
    def act_forward(self, _: str = "") -> None:
        """Steer to the desired heading and move; slow down or stop for big corrections."""
        error = wrap_dir_deg(self.mem.desired_deg - self.percept.compass_deg)
        turn = max(-self.turn_rate, min(self.turn_rate, error))
        size = abs(error)
        forward = self.speed if size < 30 else (0.5 * self.speed if size < 60 else 0.0)
        self.command = (turn, forward)

    @registry.action("turn")
    def act_turn(self, _: str = "") -> None:
        """Turn on the spot towards the desired heading."""
        error = wrap_dir_deg(self.mem.desired_deg - self.percept.compass_deg)
        self.command = (max(-self.turn_rate, min(self.turn_rate, error)), 0.0)

    @registry.action("turn_aside")
    def act_turn_aside(self, _: str = "") -> None:
        """Turn on the spot by one step to the avoidance side (bumped while moving)."""
        self.command = (self.mem.avoid_side * self.turn_rate, 0.0)

    @registry.action("reset", Counter)
    def act_reset(self, counter: Counter) -> None:
        """Set a counter to zero: the degrees a scan has turned, or the ticks rested."""
        if counter is Counter.SCAN:
            self.mem.scan_turned_deg = 0.0
        else:
            self.mem.rest_done = 0

    @registry.action("count_rest")
    def act_count_rest(self, _: str = "") -> None:
        """Count a tick of rest."""
        self.mem.rest_done += 1
