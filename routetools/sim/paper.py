"""The ``paper`` profile: the paper's animat, with a locator, a compass, a timer and range finders.

Nothing here reads the animat's position or an odometer; the controller is never given
either. It perceives through :class:`~routetools.sim.perception.Percept` only (compass,
sightings, range finder, contact and bump) and counts ticks. What it does with them
(``docs/sim.md`` has the full rules):

- **Going around a landmark** is steered by its bearing in view: aim past it at the
  clearance on its bypass side, follow it from tick to tick by its id and bearing, and stop
  when it leaves the view on that side.
- **Homing** follows the reverse route as the paper computes it: each scene's leg is walked
  on the heading the reversal assigns, for its period (timed by the tick counter), watching
  for the scene; at the leg's end the animat turns to the scene's compass reading, matches
  it or scans for it and the next, and goes around its reference landmark.
- **The presumed base direction** comes only from the route: each direct segment k stands
  for ``speed x period_k`` cells on ``heading_k`` (compass x timer). At the start of homing
  the presumed position is the sum of the walked segments; when a reverse scene from direct
  scene i is recognised it becomes the sum of segments 0..i; every leg walked on a heading
  adds its own ticks x speed. It is used only once the route is lost and scanning finds
  neither the current nor the next scene: walk towards it for its distance, scan for the
  base, walk on and scan again.
- **A lost forager** scans for the current or the next scene, then walks the lost scene's
  heading for its period and looks again; it walks to no stored position.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

from routetools.model import (
    Bypass,
    EventType,
    Landmark,
    ObjectKind,
    Route,
    Scene,
    wrap_heading_deg,
)
from routetools.reverse import reverse_sources
from routetools.scene import choose_reference
from routetools.scene.scout_rules import (
    Passed,
    at_edge,
    follow,
    landmark_ids,
    lost,
    open_indices,
    way_back_deg,
)
from routetools.sim.automata import Registry
from routetools.sim.choices import Budget, Candidate, Goal, LegKind, PassKind, RouteName
from routetools.sim.controller import BaseController, Memory
from routetools.sim.geometry import DiscKind, azimuth_deg
from routetools.sim.perception import Sighting, landmark_extent


@dataclass(slots=True)
class ViewTrack:
    """The landmark being gone around, as last seen: its ids and where it was in view."""

    ids: frozenset[str]
    bypass: Bypass
    dir_deg: float
    """Bearing relative to the heading when last seen."""
    abs_deg: float
    """Compass direction to it when last seen (compass + bearing)."""
    dist_cells: float
    radius_cells: float
    seen_tick: int


@dataclass(frozen=True, slots=True)
class FoundScene:
    """A memorised scene that matches the view, with its reference landmark as seen."""

    route: RouteName
    index: int
    score: float
    landmark: Landmark
    bypass: Bypass


@dataclass(slots=True)
class PaperMemory(Memory):
    """The shared memory plus what the paper's animat keeps: a view track, its legs, and
    the presumed position of the base worked out from the route (cells, +y north)."""

    track: ViewTrack | None = None
    found: FoundScene | None = None
    goal: Goal = Goal.BASE
    goal_abs_deg: float = 0.0
    goal_seen_tick: int = 0
    leg_heading_deg: float = 0.0
    leg_ticks: int = 0
    leg_go_tick: int | None = None
    leg_open: bool = False
    presumed_x: float = 0.0
    presumed_y: float = 0.0
    onward_done: int = 0
    passed: list[Passed] = field(default_factory=list)
    """The references passed in this search: their ids, and the compass direction back
    towards them when they were left."""
    back_sources: tuple[int, ...] = ()


def segments_vector(
    scenes: Sequence[Scene], stop: int, speed_cells_per_tick: float
) -> tuple[float, float]:
    """Where the direct segments ``0..stop-1`` lead from the base, as the route tells it:
    each is ``speed x period`` cells on its heading (cells east, cells north)."""
    x = y = 0.0
    for scene in scenes[: max(0, stop)]:
        rad = math.radians(scene.heading_deg)
        x += speed_cells_per_tick * scene.period_ticks * math.sin(rad)
        y += speed_cells_per_tick * scene.period_ticks * math.cos(rad)
    return x, y


class PaperController(BaseController):
    """Scout, homing and forager of the paper's animat (``--profile paper``)."""

    registry: ClassVar[Registry] = Registry(BaseController.registry)
    memory_type: ClassVar[type[Memory]] = PaperMemory
    mem: PaperMemory

    # -- the presumed position (compass x timer) -------------------------------------------
    def _segments(self, scenes: Sequence[Scene], stop: int) -> tuple[float, float]:
        return segments_vector(scenes, stop, self.speed)

    def _presume(self, xy: tuple[float, float]) -> None:
        self.mem.leg_open = False
        self.mem.presumed_x, self.mem.presumed_y = xy

    def _close_leg(self) -> None:
        """Add the leg under way to the presumed position: its ticks x speed on its heading."""
        mem = self.mem
        if mem.leg_open and mem.leg_go_tick is not None:
            walked = (self.tick - mem.leg_go_tick) * self.speed
            rad = math.radians(mem.leg_heading_deg)
            mem.presumed_x += walked * math.sin(rad)
            mem.presumed_y += walked * math.cos(rad)
        mem.leg_open = False

    # -- perception -------------------------------------------------------------------------
    def _reference_choice(self) -> int | None:
        """The reference for a new scene: the scene module's choice among the landmarks in
        view, leaving out any that shares an id with a reference passed in this search and
        lies back the way the animat came from it (within ``passed_cone_deg`` of the
        compass heading it left that reference on, turned by 180 degrees:
        :func:`~routetools.scene.scout_rules.open_indices`)."""

        def compute() -> int | None:
            observed = self.view.observed()
            keep = open_indices(
                observed, self.percept.compass_deg, self.mem.passed, self.cc.passed_cone_deg
            )
            choice = choose_reference([observed[i] for i in keep], self.scene_config)
            return None if choice is None else keep[choice]

        return self.view.cached("reference", compute)

    def _reference_sighting(self) -> Sighting | None:
        """Where the tracked landmark is in view now: sharing an id, its compass direction
        nearest the last, within ``track_gate_deg``
        (:func:`~routetools.scene.scout_rules.follow`)."""

        def compute() -> Sighting | None:
            track = self.mem.track
            if track is None:
                return None
            found = follow(
                self.view.observed(),
                track.ids,
                self.percept.compass_deg,
                track.abs_deg,
                self.cc.track_gate_deg,
                goals_too=True,
            )
            return None if found is None else landmark_extent(found[0])

        return self.view.cached("tracked", compute)

    def _found(self, route: Route, index: int, which: RouteName) -> FoundScene | None:
        result = self.view.match(route, index)
        if result is None or result.reference_index is None:
            return None
        bypass = route.scenes[index].reference.bypass
        if bypass not in (Bypass.LEFT, Bypass.RIGHT):
            return None
        landmark = self.view.observed()[result.reference_index]
        return FoundScene(which, index, float(result.score), landmark, bypass)

    def _candidate(self, which: Candidate) -> FoundScene | None:
        """The scene that matches now: ``near`` (the reverse route's current scene or the
        next), ``later`` (any reverse scene not passed yet), ``scene`` (the forager's
        current scene) or ``either`` (its current scene or the next)."""

        def compute() -> FoundScene | None:
            mem = self.mem
            if which in (Candidate.NEAR, Candidate.LATER):
                if mem.back is None:
                    return None
                stop = mem.back_index + 2 if which == Candidate.NEAR else len(mem.back.scenes)
                route, name = mem.back, RouteName.BACK
                indices = range(mem.back_index, min(stop, len(mem.back.scenes) - 1))
            else:
                if mem.direct is None:
                    return None
                stop = mem.scene_index + (2 if which == Candidate.EITHER else 1)
                route, name = mem.direct, RouteName.DIRECT
                indices = range(mem.scene_index, min(stop, len(mem.direct.scenes)))
            for index in indices:
                found = self._found(route, index, name)
                if found is not None:
                    return found
            return None

        return self.view.cached(("candidate", which), compute)

    # -- conditions --------------------------------------------------------------------------
    @registry.condition("back_scene_in_leg")
    def cond_back_scene_in_leg(self) -> bool:
        """On the leg to a reverse scene, far enough along it, the scene (or the next)
        matches the view (checked every few ticks)."""
        mem = self.mem
        if mem.leg_go_tick is None or not self._every(self.cc.match_every_ticks):
            return False
        if self.tick - mem.leg_go_tick < self.cc.leg_match_fraction * mem.leg_ticks:
            return False
        return self._candidate(Candidate.NEAR) is not None

    @registry.condition("scene_in_probe")
    def cond_scene_in_probe(self) -> bool:
        """Searching for a lost scene on a heading, that scene or the next matches the view
        (checked every few ticks)."""
        if not self._every(self.cc.match_every_ticks):
            return False
        which = Candidate.NEAR if self.book.current.kind == PassKind.HOMING else Candidate.EITHER
        return self._candidate(which) is not None

    @registry.condition("leg_over")
    def cond_leg_over(self) -> bool:
        """The leg's ticks are used up."""
        go = self.mem.leg_go_tick
        return go is not None and self.tick - go >= self.mem.leg_ticks

    @registry.condition("onward_left")
    def cond_onward_left(self) -> bool:
        """The base may still be looked for a little farther on the presumed bearing."""
        return self.mem.onward_done < self.cc.onward_tries

    @registry.condition("reference_passed")
    def cond_reference_passed(self) -> bool:
        """The reference landmark has left the view on its bypass side: it is gone around."""
        track = self.mem.track
        if track is None:
            return True
        if self._reference_sighting() is not None:
            return False
        return at_edge(track.dir_deg, track.bypass, self.fov_deg, self.cc.pass_margin_deg)

    @registry.condition("reference_lost")
    def cond_reference_lost(self) -> bool:
        """The reference landmark has been out of view too long (and was not passed)."""
        track = self.mem.track
        return track is not None and lost(track.seen_tick, self.tick, self.cc.lost_sight_ticks)

    @registry.condition("goal_contact")
    def cond_goal_contact(self) -> bool:
        """Touching the goal (the base or the resource)."""
        return self.percept.at_base if self.mem.goal is Goal.BASE else self.percept.at_resource

    @registry.condition("goal_out_of_sight")
    def cond_goal_out_of_sight(self) -> bool:
        """The goal has been out of view too long."""
        return lost(self.mem.goal_seen_tick, self.tick, self.cc.lost_sight_ticks)

    # -- pass hooks -------------------------------------------------------------------------
    def prepare_pass(self, kind: PassKind) -> None:
        """Forget the last pass's track and match; set the presumed position for the
        pass: the base for a forager, the walked segments' sum for homing."""
        mem = self.mem
        self._close_leg()
        mem.track = None
        mem.found = None
        if kind == PassKind.SCOUT:
            mem.passed = []
        elif kind == PassKind.FORAGER:
            self._presume((0.0, 0.0))
        elif kind == PassKind.HOMING:
            previous = self.book.passes[-2]
            if previous.kind == PassKind.SCOUT:
                self._presume(self._segments(mem.scenes, len(mem.scenes)))
            elif previous.found:
                direct = self.direct_route()
                self._presume(self._segments(direct.scenes, len(direct.scenes)))
            mem.back_sources = () if mem.back is None else reverse_sources(mem.back)
            mem.onward_done = 0

    # -- actions -----------------------------------------------------------------------------
    def _track(self, landmark: Landmark, bypass: Bypass) -> ViewTrack | None:
        where = landmark_extent(landmark)
        if where is None:
            return None
        return ViewTrack(
            ids=landmark_ids(landmark),
            bypass=bypass,
            dir_deg=where.dir_deg,
            abs_deg=wrap_heading_deg(self.percept.compass_deg + where.dir_deg),
            dist_cells=where.dist_cells,
            radius_cells=where.radius_cells,
            seen_tick=self.tick,
        )

    @registry.action("memorise_scene")
    def act_memorise_scene(self, _: str = "") -> None:
        """Memorise the scene in view with its reference landmark and bypass side; the
        heading passes the reference at the clearance, worked out from the view."""
        mem = self.mem
        observed = self.view.observed()
        choice = self._reference_choice()
        if choice is None:
            return
        reference = observed[choice]
        where = landmark_extent(reference)
        assert where is not None
        if any(obj.kind is ObjectKind.RESOURCE for obj in reference.objects):
            bypass = Bypass.NONE
            heading = self.percept.compass_deg + where.dir_deg
        else:
            bypass = Bypass.of_bearing(where.dir_deg)
            reach = where.radius_cells + self.cc.clearance_cells
            offset = math.degrees(math.asin(min(1.0, reach / max(where.dist_cells, 1e-6))))
            heading = (
                self.percept.compass_deg
                + where.dir_deg
                + (-offset if bypass is Bypass.LEFT else offset)
            )
            mem.track = self._track(reference, bypass)
        self.add_scene(observed, choice, bypass, heading)

    @registry.action("note_passed")
    def act_note_passed(self, _: str = "") -> None:
        """The scout has left its reference: remember its ids and the way back to it."""
        track = self.mem.track
        if track is not None:
            self.mem.passed.append((track.ids, way_back_deg(self.percept.compass_deg)))

    @registry.action("follow_match")
    def act_follow_match(self, _: str = "") -> None:
        """Take the kept match: track its reference landmark; the presumed position becomes
        where the route says that scene is."""
        mem = self.mem
        found = mem.found
        if found is None:
            return
        mem.track = self._track(found.landmark, found.bypass)
        if found.route is RouteName.BACK:
            self.note_back_match(found.index)
            mem.back_index = found.index + 1
            source = mem.back_sources[found.index] if found.index < len(mem.back_sources) else -1
            scenes = mem.homing_source.scenes if mem.homing_source is not None else ()
            self._presume(self._segments(scenes, source + 1))
        else:
            mem.scene_index = found.index
            self._presume(self._segments(self.direct_route().scenes, found.index))
        self._event(
            EventType.SCENE_MATCHED,
            scene=found.index,
            score=round(found.score, 6),
            route=found.route,
        )

    @registry.action("next_scene")
    def act_next_scene(self, _: str = "") -> None:
        """The forager moves on to the next scene of the direct route (presumed there)."""
        BaseController.act_next_scene(self)
        self._presume(self._segments(self.direct_route().scenes, self.mem.scene_index))

    @registry.action("face_back_scene")
    def act_face_back_scene(self, _: str = "") -> None:
        """At the end of the leg: turn to the compass reading of the scene to match."""
        mem = self.mem
        self._close_leg()
        if mem.back is not None and mem.back_index < len(mem.back.scenes):
            mem.turn_target_deg = mem.back.scenes[mem.back_index].compass_deg

    @registry.action("start_leg", LegKind)
    def act_start_leg(self, kind: LegKind) -> None:
        """Set the heading and ticks of the next ``move_on_heading``: ``back`` (the reverse
        scene's heading and period), ``probe_back`` (a little on the reverse scene's compass
        bearing), ``fallback`` (towards the presumed base, for its
        distance), ``onward`` (on along the same bearing) or ``probe`` (the lost direct
        scene's heading and period)."""
        mem = self.mem
        self._close_leg()
        heading, ticks = self.percept.compass_deg, 0
        if kind is LegKind.BACK:
            if mem.back is not None and mem.back_index < len(mem.back.scenes):
                scene = mem.back.scenes[mem.back_index]
                heading, ticks = scene.heading_deg, scene.period_ticks
        elif kind is LegKind.FALLBACK:
            dx, dy = -mem.presumed_x, -mem.presumed_y
            dist = math.hypot(dx, dy)
            if dist > 0:
                heading = azimuth_deg(dx, dy)
            ticks = min(self.cc.move_timeout_ticks, round(dist / self.speed))
            mem.onward_done = 0
        elif kind is LegKind.ONWARD:
            heading = mem.leg_heading_deg
            ticks = round(self.cc.onward_cells / self.speed)
            mem.onward_done += 1
        elif kind is LegKind.PROBE:
            scene = self.direct_route().scenes[mem.scene_index]
            heading, ticks = scene.heading_deg, scene.period_ticks
        elif kind is LegKind.PROBE_BACK and mem.back is not None:
            heading = mem.back.scenes[min(mem.back_index, len(mem.back.scenes) - 1)].compass_deg
            ticks = round(self.cc.probe_cells / self.speed)
        mem.leg_heading_deg = wrap_heading_deg(heading)
        mem.turn_target_deg = mem.leg_heading_deg
        mem.leg_ticks = int(ticks)
        mem.leg_go_tick = None
        mem.leg_open = True

    @registry.action("budget", Budget)
    def act_budget(self, kind: Budget) -> None:
        """Give the meta-automaton just started its budget of ticks: ``around`` (going
        around the tracked landmark: 4 x its distance / speed + ``go_around_slack_ticks``;
        the default budget when no landmark is tracked)."""
        track = self.mem.track
        if track is not None:
            self.budget_ticks = (
                int(4 * track.dist_cells / self.speed) + self.cc.go_around_slack_ticks
            )

    @registry.action("leg_go")
    def act_leg_go(self, _: str = "") -> None:
        """Facing the leg's heading: its timer starts."""
        self.mem.leg_go_tick = self.tick

    @registry.action("follow_reference")
    def act_follow_reference(self, _: str = "") -> None:
        """Update the tracked landmark from where it is in view now (if it is)."""
        track = self.mem.track
        where = self._reference_sighting()
        if track is None or where is None:
            return
        track.dir_deg = where.dir_deg
        track.abs_deg = wrap_heading_deg(self.percept.compass_deg + where.dir_deg)
        track.dist_cells = where.dist_cells
        track.radius_cells = where.radius_cells
        track.seen_tick = self.tick

    @registry.action("aim_bypass")
    def act_aim_bypass(self, _: str = "") -> None:
        """Aim past the tracked landmark on its bypass side, at the clearance distance."""
        track = self.mem.track
        if track is None:
            return
        reach = track.radius_cells + self.cc.clearance_cells
        if track.dist_cells > reach:
            offset = math.degrees(math.asin(reach / track.dist_cells))
        else:
            offset = 90.0 + min(45.0, 15.0 * (reach - track.dist_cells))
        sign = -1.0 if track.bypass is Bypass.LEFT else 1.0
        self.mem.desired_deg = wrap_heading_deg(track.abs_deg + sign * offset)

    @registry.action("set_goal", Goal)
    def act_set_goal(self, kind: Goal) -> None:
        """Go to the base or the resource (in view now) by its bearing."""
        mem = self.mem
        mem.goal = kind
        mem.goal_seen_tick = self.tick
        mem.goal_abs_deg = self.percept.compass_deg
        self.act_aim_goal()

    @registry.action("aim_goal")
    def act_aim_goal(self, _: str = "") -> None:
        """Aim at the goal's bearing in view (its last bearing while it is out of view)."""
        mem = self.mem
        where = self.view.sighting_of(DiscKind.BASE if mem.goal is Goal.BASE else DiscKind.RESOURCE)
        if where is not None:
            mem.goal_abs_deg = wrap_heading_deg(self.percept.compass_deg + where.dir_deg)
            mem.goal_seen_tick = self.tick
        mem.desired_deg = mem.goal_abs_deg
