"""What both profiles' controllers share: the behaviour that the engine runs.

A controller runs a set of transition tables (:mod:`routetools.sim.tables`) on the
animat's sensors with the engine of :mod:`routetools.sim.engine` (each tick the behaviour
automaton, then the running meta-automaton, then the basic one). Conditions and actions are
methods registered by name with :class:`~routetools.sim.automata.Registry` decorators;
conditions have no side effects (what a condition found, e.g. a matching scene, is cached
for the tick by :class:`~routetools.sim.perception.View`, and the action that follows asks
again).

This module holds what does not depend on the profile: the memory, pass bookkeeping and
the behaviour's conditions and actions; turning, scanning, resting, obstacle avoidance by
the range finder and the basic movements are :mod:`routetools.sim.movement`'s.
:mod:`routetools.sim.paper` (the paper's animat: locator, compass, timer and range
finders only) and :mod:`routetools.sim.pathint` (the ``odometry`` extension) add the
rest. :func:`routetools.sim.profiles.make_controller` picks one by profile.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

from routetools.model import (
    Bypass,
    Event,
    EventType,
    Goal,
    Landmark,
    Route,
    RouteKind,
    Scene,
    wrap_heading_deg,
)
from routetools.model.world import World
from routetools.reverse import reverse_route
from routetools.scene import SceneConfig
from routetools.sim.automata import Automaton, Registry, StateTag
from routetools.sim.choices import Candidate, EventKind, PassKind, RouteName, SearchMode
from routetools.sim.config import SimOptions
from routetools.sim.geometry import DiscKind, Field
from routetools.sim.movement import Movement
from routetools.sim.passes import PassBook
from routetools.sim.perception import Percept, View


@dataclass(slots=True)
class Memory:
    """What every controller remembers between ticks (profiles add their own fields)."""

    desired_deg: float = 0.0
    turn_target_deg: float = 0.0
    search_mode: SearchMode = SearchMode.NEW
    scan_turned_deg: float = 0.0
    avoid_side: float = 1.0
    avoid_turned_deg: float = 0.0
    avoid_tick: int = -10_000
    sidestep_start: int = 0
    rest_done: int = 0
    searches: int = 0
    search_start: int = 0
    segments: int = 0
    scenes: list[Scene] = field(default_factory=list)
    direct: Route | None = None
    homing_source: Route | None = None
    """The direct route the reverse route of the homing pass under way was computed from."""
    back: Route | None = None
    back_index: int = 0
    scene_index: int = 0
    lost: int = 0
    found: object = None
    """The scene match kept by ``keep_match`` / ``keep_target`` for ``follow_match`` (each
    profile's memory says of which type)."""
    finished: bool = False


class BaseController(Movement):
    """The profile-independent conditions and actions (those that move the animat from
    :class:`~routetools.sim.movement.Movement`, the engine's from
    :class:`~routetools.sim.engine.Engine`), the memory and the passes."""

    registry: ClassVar[Registry] = Registry(Movement.registry)
    memory_type: ClassVar[type[Memory]] = Memory
    """The memory a controller starts with (a profile's adds its own fields)."""
    mem: Memory

    def __init__(
        self,
        world: World,
        field_: Field,
        options: SimOptions,
        scene_config: SceneConfig,
        automata: Mapping[str, Automaton],
        record_events: bool = True,
    ) -> None:
        self.mem = self.memory_type()
        self.options = options
        self.cc = options.control
        self.scene_config = scene_config
        self.turn_rate = world.animat.turn_deg_per_tick
        self.speed = world.animat.speed_cells_per_tick
        self.fov_deg = world.animat.fov_deg
        self.reverse_method = options.reverse_method_for(world.animat)
        self.view = View(field_, scene_config)
        self.id_strings = field_.id_strings
        self.record_events = record_events
        self.events: list[Event] = []
        self.book = PassBook()
        super().__init__(automata, budget_ticks=self.cc.move_timeout_ticks)
        self.fallback_states = self.behaviour.automaton.tagged(StateTag.FALLBACK)
        """The behaviour's states in which the return is not by the route."""
        self.mem.turn_target_deg = options.heading_deg
        self.begin_pass(PassKind.SCOUT)

    def step(self, tick: int, percept: Percept) -> tuple[float, float]:
        """One tick: see, step the automata, count the tick for the pass (a fallback tick
        when the behaviour is in one of :attr:`fallback_states`).

        Returns the command ``(turn_deg, forward_cells)``.
        """
        self.view.update(percept)
        current = self.book.current
        if current.kind == PassKind.HOMING and not current.base_seen:
            current.base_seen = self.view.kind_index(DiscKind.BASE) >= 0
        command = self.step_automata(tick)
        self.book.count_tick(self.behaviour.state in self.fallback_states)
        return command

    @property
    def finished(self) -> bool:
        """The task is done."""
        return self.mem.finished

    def _event(self, event_type: EventType, **data: Any) -> None:
        if self.record_events:
            self.events.append(Event(self.tick, event_type, data))

    # -- pass bookkeeping ----------------------------------------------------------------
    def begin_pass(self, kind: PassKind) -> None:
        """Start a leg: scout search, homing or forager (profiles prepare their memory)."""
        mem = self.mem
        record = self.book.begin(kind, self.tick)
        scenes = 0
        if kind == PassKind.SCOUT:
            mem.scenes = []
            mem.segments = 0
            mem.search_start = self.tick
            mem.searches += 1
        elif kind == PassKind.FORAGER:
            direct = self.direct_route()
            mem.scene_index = 0
            mem.lost = 0
            mem.turn_target_deg = direct.scenes[0].compass_deg
            scenes = len(direct.scenes)
        elif kind == PassKind.HOMING:
            came_from = self.book.passes[-2].kind
            source = mem.direct if came_from == PassKind.FORAGER else None
            if source is None and mem.scenes:
                source = route_of(mem.scenes, self.tick)
            mem.homing_source = source
            mem.back = (
                None
                if source is None
                else reverse_route(
                    source, self.cc.min_period_ticks, self.tick, method=self.reverse_method
                )
            )
            mem.back_index = 0
            mem.lost = 0
            scenes = len(mem.back.scenes) - 1 if mem.back is not None else 0
        self.prepare_pass(kind)
        # route_scenes: scenes to follow (the reverse route's without its base scene)
        self._event(
            EventType.PASS_START, **{"pass": record.number, "kind": kind, "route_scenes": scenes}
        )

    def prepare_pass(self, kind: PassKind) -> None:
        """Profile hook: called when a pass of ``kind`` begins, after the shared set-up."""

    def note_back_match(self, index: int) -> None:
        """Homing matched reverse scene ``index``: when it is the route's last scene before
        the base scene and the base has not been in view yet, the scenes bring it home."""
        current = self.book.current
        back = self.mem.back
        if back is not None and index == len(back.scenes) - 2 and not current.base_seen:
            current.by_scenes = True

    def direct_route(self) -> Route:
        """The memorised direct route (only called once it exists)."""
        assert self.mem.direct is not None
        return self.mem.direct

    @registry.action("begin_pass", PassKind)
    def act_begin_pass(self, kind: PassKind) -> None:
        """Start a leg: scout search, homing or forager."""
        self.begin_pass(kind)

    @registry.action("end_pass")
    def act_end_pass(self, _: str = "") -> None:
        """End the current leg; count round trips and the task's passes."""
        mem = self.mem
        current = self.book.current
        if current.kind == PassKind.SCOUT and current.found and mem.direct is None:
            mem.direct = route_of(mem.scenes, self.tick)
        self.book.end(self.tick, route_known=mem.direct is not None)
        self._event(EventType.PASS_END, **{"pass": current.number, "kind": current.kind})
        self.pass_ended(current.kind)

    def pass_ended(self, kind: PassKind) -> None:
        """Profile hook: called when a pass of ``kind`` has ended."""

    @registry.action("finish")
    def act_finish(self, _: str = "") -> None:
        """The task is done."""
        self.mem.finished = True

    def add_scene(
        self, observed: tuple[Landmark, ...], choice: int, bypass: Bypass, heading_deg: float
    ) -> None:
        """Memorise the scene in view: landmark ``choice`` is the reference, gone around on
        ``bypass``, the segment's heading is ``heading_deg``; a new segment begins."""
        mem = self.mem
        landmarks = tuple(
            replace(lm, bypass=bypass) if i == choice else lm for i, lm in enumerate(observed)
        )
        mem.scenes.append(
            Scene(
                t_start_tick=self.tick,
                t_end_tick=self.tick,
                heading_deg=wrap_heading_deg(heading_deg),
                compass_deg=wrap_heading_deg(self.percept.compass_deg),
                landmarks=landmarks,
            )
        )
        mem.segments += 1
        self._event(
            EventType.SCENE_MEMORISED, scene=len(mem.scenes) - 1, **{"pass": self.book.number}
        )

    @registry.action("close_scene")
    def act_close_scene(self, _: str = "") -> None:
        """End the open scene's segment at this tick."""
        if self.mem.scenes:
            last = self.mem.scenes[-1]
            self.mem.scenes[-1] = replace(last, t_end_tick=max(self.tick, last.t_start_tick))

    @registry.action("found")
    def act_found(self, _: str = "") -> None:
        """The pass under way has found the resource."""
        self.book.current.found = True

    @registry.action("event", EventKind)
    def act_event(self, kind: EventKind) -> None:
        """Record an event of the run."""
        self._event(EventType(kind), **{"pass": self.book.number})

    @registry.action("lost")
    def act_lost(self, _: str = "") -> None:
        """Record that the route was lost (the scene and the next were not found)."""
        mem = self.mem
        homing = self.book.current.kind == PassKind.HOMING
        mem.lost += 1
        self._event(
            EventType.LOST,
            scene=mem.back_index if homing else mem.scene_index,
            route=RouteName.BACK if homing else RouteName.DIRECT,
            why="the scene and the next were not found by a full scan",
        )

    # -- conditions: behaviour -----------------------------------------------------------
    @registry.condition("resource_seen")
    def cond_resource_seen(self) -> bool:
        """The resource is in view."""
        return self.view.kind_index(DiscKind.RESOURCE) >= 0

    @registry.condition("base_seen")
    def cond_base_seen(self) -> bool:
        """The base is in view (and the animat is not on it)."""
        return not self.percept.at_base and self.view.kind_index(DiscKind.BASE) >= 0

    @registry.condition("at_resource")
    def cond_at_resource(self) -> bool:
        """Contact with the resource."""
        return self.percept.at_resource

    @registry.condition("at_base")
    def cond_at_base(self) -> bool:
        """Standing on the base."""
        return self.percept.at_base

    @registry.condition("search_too_long")
    def cond_search_too_long(self) -> bool:
        """The scout has walked too many segments or searched too long."""
        mem = self.mem
        return (
            mem.segments >= self.cc.max_segments
            or self.tick - mem.search_start >= self.cc.max_search_ticks
        )

    def _reference_choice(self) -> int | None:
        """Index of the landmark in view the scout would take as its next reference."""
        raise NotImplementedError

    def _every(self, ticks: int) -> bool:
        """This tick is one of every ``ticks`` (every tick for ``ticks`` <= 1)."""
        return self.tick % max(1, ticks) == 0

    @registry.condition("reference_available")
    def cond_reference_available(self) -> bool:
        """A landmark in view can be the reference (see ``_reference_choice``)."""
        return self._reference_choice() is not None

    @registry.condition("back_scene_matched")
    def cond_back_scene_matched(self) -> bool:
        """The reverse route's current scene (or the next) matches the view."""
        return self._candidate(Candidate.NEAR) is not None

    @registry.condition("later_back_scene_matched")
    def cond_later_back_scene_matched(self) -> bool:
        """Some scene of the reverse route not passed yet matches the view (checked every
        3 x ``match_every_ticks``: the animat is lost and looks for a way back onto the
        route)."""
        if not self._every(3 * max(1, self.cc.match_every_ticks)):
            return False
        return self._candidate(Candidate.LATER) is not None

    @registry.condition("scene_matched")
    def cond_scene_matched(self) -> bool:
        """The forager's current scene matches the view."""
        return self._candidate(Candidate.SCENE) is not None

    @registry.condition("target_in_view")
    def cond_target_in_view(self) -> bool:
        """What the search looks for is in view (a scene is matched every
        ``match_every_ticks``)."""
        mode = self.mem.search_mode
        if mode == SearchMode.BASE:
            return self.cond_base_seen() or self.percept.at_base
        if mode != SearchMode.BACK and self.cond_resource_seen():
            return True
        if mode == SearchMode.NEW:
            return self.cond_reference_available()
        if not self._every(self.cc.match_every_ticks):
            return False
        return (
            self._candidate(Candidate.NEAR if mode == SearchMode.BACK else Candidate.EITHER)
            is not None
        )

    @registry.condition("back_route_left")
    def cond_back_route_left(self) -> bool:
        """Scenes of the reverse route are left before its base scene."""
        back = self.mem.back
        return back is not None and self.mem.back_index < len(back.scenes) - 1

    @registry.condition("task_done")
    def cond_task_done(self) -> bool:
        """The passes asked for are done."""
        return self.book.task_passes >= self.options.passes

    @registry.condition("route_known")
    def cond_route_known(self) -> bool:
        """A direct route to the resource is memorised."""
        return self.mem.direct is not None

    @registry.condition("lost_budget")
    def cond_lost_budget(self) -> bool:
        """The route was lost fewer times in this pass than it may be searched for:
        ``max_lost`` (forager) or ``homing_probes`` (homing) times."""
        homing = self.book.current.kind == PassKind.HOMING
        return self.mem.lost < (self.cc.homing_probes if homing else self.cc.max_lost)

    # -- actions: behaviour --------------------------------------------------------------
    @registry.action("set_search", SearchMode)
    def act_set_search(self, mode: SearchMode) -> None:
        """Set what search_landmark looks for: a new landmark, the base, or a scene."""
        self.mem.search_mode = mode

    @registry.action("set_heading")
    def act_set_heading(self, _: str = "") -> None:
        """Turn each new search's start heading by the search step."""
        mem = self.mem
        mem.turn_target_deg = wrap_heading_deg(
            self.options.heading_deg + (mem.searches - 1) * self.cc.search_turn_step_deg
        )

    def _candidate(self, which: Candidate) -> object:
        """The scene that matches now: ``near`` (the reverse route's current scene or the
        next), ``later`` (any reverse scene not passed yet), ``scene`` (the forager's
        current scene) or ``either`` (its current scene or the next); ``None`` if none."""
        raise NotImplementedError

    @registry.action("keep_match", Candidate)
    def act_keep_match(self, which: Candidate) -> None:
        """Keep the scene that matches now (see :meth:`_candidate`) for ``follow_match``."""
        self.mem.found = self._candidate(which)

    @registry.action("keep_target")
    def act_keep_target(self, _: str = "") -> None:
        """The search found its target: keep the matching scene, if it looked for one."""
        mode = self.mem.search_mode
        if mode == SearchMode.BACK:
            self.mem.found = self._candidate(Candidate.NEAR)
        elif mode == SearchMode.SCENE:
            self.mem.found = self._candidate(Candidate.EITHER)

    @registry.action("next_scene")
    def act_next_scene(self, _: str = "") -> None:
        """The forager moves on to the next scene of the direct route."""
        mem = self.mem
        direct = self.direct_route()
        mem.scene_index = min(mem.scene_index + 1, len(direct.scenes) - 1)
        mem.turn_target_deg = direct.scenes[mem.scene_index].compass_deg


def route_of(scenes: list[Scene], tick: int) -> Route:
    """The scout's memorised scenes as a direct route."""
    return Route(
        kind=RouteKind.DIRECT,
        goal=Goal.RESOURCE,
        scenes=tuple(scenes),
        meta={"source": "sim", "memorised_until_tick": tick},
    )
