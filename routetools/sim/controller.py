"""The animat's controller: conditions and actions of the tables, and the three-level engine.

The controller knows only what the animat senses: the compass, the locator's sightings
(id, kind, bearings and distances of the edges and centre), the range finder, contact with
the base or resource, a bump sensor and its odometer. Positions it uses (the place where
the base should be, tracked landmarks, the places of memorised scenes) are in its own
path-integration frame (origin = the base, reset on every arrival there), built from the
odometer's imperfect readings; it is never given the true pose or the world's objects.

Homing follows the reverse route scene by scene and uses the home vector only when lost;
the forager repeats the direct route scene by scene and goes to where the scout memorised
a scene only when that scene and the next cannot be found by a full scan.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from routetools.model import (
    Bypass,
    Edge,
    Goal,
    Landmark,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
    wrap_dir_deg,
    wrap_heading_deg,
)
from routetools.model.outcome import RoundTrip
from routetools.reverse import reverse_route
from routetools.scene import SceneConfig, choose_reference, group_landmarks, match_scene
from routetools.sim.automata import Automaton, Machine
from routetools.sim.config import SimOptions
from routetools.sim.geometry import EMPTY_SEEN, DiscKind, Field, Seen
from routetools.sim.tables import AUTOMATA, STOP
from routetools.sim.world import World


@dataclass(frozen=True, slots=True)
class Percept:
    """What the sensors report at one tick."""

    compass_deg: float
    seen: Seen
    free_ahead_cells: float
    block_dir_deg: float
    at_base: bool
    at_resource: bool
    blocked: bool


@dataclass(slots=True)
class Track:
    """A landmark being gone around: its objects' places in the path-integration frame."""

    ids: list[str]
    xs: list[float]
    ys: list[float]
    rs: list[float]
    bypass: Bypass

    def disc(self) -> tuple[float, float, float]:
        """Centre and radius of a disc holding every object."""
        cx = sum(self.xs) / len(self.xs)
        cy = sum(self.ys) / len(self.ys)
        radius = max(
            math.hypot(x - cx, y - cy) + r
            for x, y, r in zip(self.xs, self.ys, self.rs, strict=True)
        )
        return cx, cy, radius


@dataclass(frozen=True, slots=True)
class MatchRecord:
    """A scene that matched: which, how well, and where its reference landmark is."""

    route: str
    scene_index: int
    score: float
    track: Track | None


@dataclass(slots=True)
class PassRecord:
    """One leg of the run."""

    number: int
    kind: str
    start_tick: int
    end_tick: int | None = None
    found: bool = False


@dataclass(slots=True)
class Memory:
    """Everything the controller remembers between ticks."""

    ex: float = 0.0
    ey: float = 0.0
    desired_deg: float = 0.0
    turn_target_deg: float = 0.0
    goal: str = "home"
    goal_xy: tuple[float, float] = (0.0, 0.0)
    track: Track | None = None
    search_mode: str = "new"
    scan_turned_deg: float = 0.0
    avoid_side: float = 1.0
    avoid_turned_deg: float = 0.0
    avoid_tick: int = -10_000
    sidestep_start: int = 0
    meta_start: int = 0
    meta_limit: int = 0
    rest_done: int = 0
    searches: int = 0
    search_start: int = 0
    segments: int = 0
    scenes: list[Scene] = field(default_factory=list)
    places: list[tuple[float, float]] = field(default_factory=list)
    used: list[tuple[float, float, float]] = field(default_factory=list)
    tried: list[tuple[float, float, float]] = field(default_factory=list)
    relaxed: bool = False
    direct: Route | None = None
    direct_places: list[tuple[float, float]] = field(default_factory=list)
    back: Route | None = None
    back_index: int = 0
    scene_index: int = 0
    lost: int = 0
    spiral: int = 0
    last_match: MatchRecord | None = None
    passes: list[PassRecord] = field(default_factory=list)
    trips: list[RoundTrip] = field(default_factory=list)
    outbound_found: bool = False
    task_passes: int = 0
    finished: bool = False


class Controller:
    """Runs the tables of :mod:`routetools.sim.tables` on the animat's sensors."""

    def __init__(
        self,
        world: World,
        field_: Field,
        options: SimOptions,
        scene_config: SceneConfig,
        record_events: bool = True,
        automata: Mapping[str, Automaton] | None = None,
    ) -> None:
        # what the locator reports of an object it sees: its id and kind, never its place
        self.kinds = field_.kinds
        self.ids = field_.ids
        self.id_strings = field_.id_strings
        self.options = options
        self.cc = options.control
        self.scene_config = scene_config
        self.turn_rate = world.animat.turn_deg_per_tick
        self.speed = world.animat.speed_cells_per_tick
        self.record_events = record_events
        self.events: list[dict[str, Any]] = []
        self.mem = Memory()
        self.tick = 0
        self.percept = Percept(0.0, EMPTY_SEEN, 99.0, 0.0, True, False, False)
        self.command = (0.0, 0.0)
        self._cache: dict[str, Any] = {}
        self.conditions = {
            name[5:]: getattr(self, name) for name in dir(self) if name.startswith("cond_")
        }
        self.actions = {
            name[4:]: getattr(self, name) for name in dir(self) if name.startswith("act_")
        }
        self._machines: dict[str, Automaton] = dict(automata or AUTOMATA)
        self.behaviour = Machine(self._machines["forage"], self.conditions)
        self.meta: list[Machine] = []
        self.basic = Machine(STOP, self.conditions)
        self._basic_cache: dict[str, Machine] = {}
        self.mem.turn_target_deg = options.heading_deg
        self.act_begin_pass("scout")

    # -- the engine ----------------------------------------------------------------------
    def step(self, tick: int, percept: Percept) -> tuple[float, float]:
        """One tick: behaviour, then the running meta-automaton, then the basic one."""
        self.tick = tick
        self.percept = percept
        self._cache.clear()
        self.command = (0.0, 0.0)
        self.behaviour.step(self, self._run)
        if self.meta:
            top = self.meta[-1]
            if top.finished and len(self.meta) > 1:
                self.meta.pop()
                top = self.meta[-1]
            top.step(self, self._run)
            if top.finished and len(self.meta) > 1:
                self.meta.pop()
        self.basic.step(self, self._run)
        return self.command

    def state_label(self) -> str:
        """The active states, top level first (the ``state`` column)."""
        meta = self.meta[-1] if self.meta else None
        middle = f"{meta.automaton.name}:{meta.state}" if meta else "-"
        return f"{self.behaviour.state}/{middle}/{self.basic.automaton.name}"

    def _run(self, action: str) -> None:
        verb, _, arg = action.partition(":")
        self.actions[verb](arg)

    def odometry(self, moved_cells: float, heading_deg: float) -> None:
        """Path integration of one tick's movement."""
        rad = math.radians(heading_deg)
        self.mem.ex += moved_cells * math.sin(rad)
        self.mem.ey += moved_cells * math.cos(rad)

    def _event(self, event_type: str, **data: Any) -> None:
        if self.record_events:
            self.events.append({"tick": self.tick, "type": event_type, **data})

    # -- perception helpers --------------------------------------------------------------
    def _seen_positions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if "pos" not in self._cache:
            seen = self.percept.seen
            az = np.radians(self.percept.compass_deg + seen.center_dir)
            px = self.mem.ex + seen.center_dist * np.sin(az)
            py = self.mem.ey + seen.center_dist * np.cos(az)
            half = np.radians(np.abs(wrap_dir(seen.right_dir - seen.left_dir)) / 2.0)
            radius = seen.center_dist * np.sin(half)
            self._cache["pos"] = (px, py, radius)
        return self._cache["pos"]

    def _find_kind(self, kind: DiscKind) -> int:
        key = f"kind{int(kind)}"
        if key not in self._cache:
            kinds = self.kinds[self.percept.seen.index.astype(int)]
            hits = np.flatnonzero(kinds == kind)
            self._cache[key] = int(hits[0]) if hits.size else -1
        return self._cache[key]

    def observed(self) -> tuple[Landmark, ...]:
        """The landmarks (and the resource) seen now, grouped by the scene module."""
        if "observed" not in self._cache:
            seen = self.percept.seen
            objects = []
            for k in range(len(seen)):
                index = int(seen.index[k])
                kind = self.kinds[index]
                if kind == DiscKind.BASE:
                    continue
                objects.append(
                    SceneObject(
                        id=self.ids[index],
                        kind=(
                            ObjectKind.RESOURCE
                            if kind == DiscKind.RESOURCE
                            else ObjectKind.LANDMARK
                        ),
                        left=Edge(float(seen.left_dir[k]), float(seen.left_dist[k])),
                        center=Edge(float(seen.center_dir[k]), float(seen.center_dist[k])),
                        right=Edge(float(seen.right_dir[k]), float(seen.right_dist[k])),
                    )
                )
            self._cache["observed"] = group_landmarks(objects, self.scene_config)
        return self._cache["observed"]

    def _object_place(self, obj: SceneObject) -> tuple[float, float, float]:
        assert obj.center is not None and obj.left is not None and obj.right is not None
        az = math.radians(self.percept.compass_deg + obj.center.dir_deg)
        d = obj.center.dist_cells
        half = math.radians(abs(wrap_dir_deg(obj.right.dir_deg - obj.left.dir_deg)) / 2.0)
        return (
            self.mem.ex + d * math.sin(az),
            self.mem.ey + d * math.cos(az),
            d * math.sin(half),
        )

    def _track_of(self, landmark: Landmark, bypass: Bypass) -> Track:
        places = [self._object_place(obj) for obj in landmark.objects]
        return Track(
            ids=[str(obj.id) for obj in landmark.objects],
            xs=[p[0] for p in places],
            ys=[p[1] for p in places],
            rs=[p[2] for p in places],
            bypass=bypass,
        )

    def _reference_choice(self) -> int | None:
        if "ref" not in self._cache:
            observed = self.observed()
            keep = []
            for index, landmark in enumerate(observed):
                places = [self._object_place(obj) for obj in landmark.objects]
                cx = sum(p[0] for p in places) / len(places)
                cy = sum(p[1] for p in places) / len(places)
                if any(math.hypot(cx - ux, cy - uy) < ur + 6.0 for ux, uy, ur in self.mem.used):
                    continue
                if not self.mem.relaxed and any(
                    math.hypot(cx - ux, cy - uy) < ur + 6.0 for ux, uy, ur in self.mem.tried
                ):
                    continue
                keep.append(index)
            choice = choose_reference([observed[i] for i in keep], self.scene_config)
            self._cache["ref"] = None if choice is None else keep[choice]
        return self._cache["ref"]

    def _match(self, route: Route, index: int, which: str) -> MatchRecord | None:
        key = f"match:{which}:{index}"
        if key not in self._cache:
            record = None
            observed = self.observed()
            if observed and 0 <= index < len(route.scenes):
                scene = route.scenes[index]
                result = match_scene(
                    scene, observed, self.percept.compass_deg, self.scene_config, explain=False
                )
                if result.matched:
                    track = None
                    ref = scene.reference
                    if result.reference_index is not None and ref.bypass in (
                        Bypass.LEFT,
                        Bypass.RIGHT,
                    ):
                        track = self._track_of(observed[result.reference_index], ref.bypass)
                    record = MatchRecord(which, index, float(result.score), track)
            self._cache[key] = record
        return self._cache[key]

    def _direct(self) -> Route:
        assert self.mem.direct is not None
        return self.mem.direct

    def _home_bearing(self) -> float:
        return math.degrees(math.atan2(-self.mem.ex, -self.mem.ey)) % 360.0

    # -- conditions: behaviour -----------------------------------------------------------
    def cond_resource_seen(self, _: Any = None) -> bool:
        """The resource is in view."""
        return self._find_kind(DiscKind.RESOURCE) >= 0

    def cond_base_seen(self, _: Any = None) -> bool:
        """The base is in view (and the animat is not on it)."""
        return not self.percept.at_base and self._find_kind(DiscKind.BASE) >= 0

    def cond_at_resource(self, _: Any = None) -> bool:
        """Contact with the resource."""
        return self.percept.at_resource

    def cond_at_base(self, _: Any = None) -> bool:
        """Standing on the base."""
        return self.percept.at_base

    def _sub(self, state: str) -> bool:
        return len(self.meta) == 1 and self.meta[0].state == state

    def cond_sub_done(self, _: Any = None) -> bool:
        """The meta-automaton started by the behaviour has finished successfully."""
        return self._sub("done")

    def cond_sub_failed(self, _: Any = None) -> bool:
        """The meta-automaton started by the behaviour has failed."""
        return self._sub("failed")

    def cond_sub_finished(self, _: Any = None) -> bool:
        """The meta-automaton has finished, either way."""
        return self._sub("done") or self._sub("failed")

    def cond_reference_available(self, _: Any = None) -> bool:
        """A landmark not gone around yet in this search can be the reference."""
        return self._reference_choice() is not None

    def cond_search_too_long(self, _: Any = None) -> bool:
        """The scout has walked too many segments or searched too long."""
        mem = self.mem
        return (
            mem.segments >= self.cc.max_segments
            or self.tick - mem.search_start >= self.cc.max_search_ticks
        )

    def _back_match(self, first: int, stop: int) -> MatchRecord | None:
        """The first reverse-route scene in [first, stop) that matches the view."""
        back = self.mem.back
        if back is None:
            return None
        for index in range(max(0, first), min(stop, len(back.scenes) - 1)):
            record = self._match(back, index, "back")
            if record is not None and record.track is not None:
                return record
        return None

    def cond_back_route_left(self, _: Any = None) -> bool:
        """Scenes of the reverse route are left before its base scene."""
        back = self.mem.back
        return back is not None and self.mem.back_index < len(back.scenes) - 1

    def cond_back_scene_matched(self, _: Any = None) -> bool:
        """The reverse route's current scene (or the next) matches the view."""
        index = self.mem.back_index
        record = self._back_match(index, index + 2)
        if record is not None:
            self.mem.last_match = record
        return record is not None

    def cond_later_back_scene_matched(self, _: Any = None) -> bool:
        """Some scene of the reverse route not passed yet matches the view (checked every
        few ticks: the animat is lost and looks for a way back onto the route)."""
        if self.tick % (3 * max(1, self.cc.match_every_ticks)):
            return False
        back = self.mem.back
        if back is None:
            return False
        record = self._back_match(self.mem.back_index, len(back.scenes))
        if record is not None:
            self.mem.last_match = record
        return record is not None

    def _forager_candidate(self, include_next: bool) -> MatchRecord | None:
        direct = self.mem.direct
        if direct is None:
            return None
        record = self._match(direct, self.mem.scene_index, "direct")
        if record is None and include_next:
            record = self._match(direct, self.mem.scene_index + 1, "direct")
        if record is not None and record.track is None:
            return None
        return record

    def cond_scene_matched(self, _: Any = None) -> bool:
        """The forager's current scene matches the view."""
        record = self._forager_candidate(include_next=False)
        if record is not None:
            self.mem.last_match = record
        return record is not None

    def cond_task_done(self, _: Any = None) -> bool:
        """The passes asked for are done."""
        return self.mem.task_passes >= self.options.passes

    def cond_route_known(self, _: Any = None) -> bool:
        """A direct route to the resource is memorised."""
        return self.mem.direct is not None

    def cond_can_relax(self, _: Any = None) -> bool:
        """Landmarks tried in earlier searches are still excluded (they may be used again)."""
        return not self.mem.relaxed and bool(self.mem.tried)

    def act_relax(self, _: str = "") -> None:
        """Allow the landmarks of earlier, failed searches again."""
        self.mem.relaxed = True

    def cond_lost_budget(self, _: Any = None) -> bool:
        """The forager may still look for a lost scene where it should be."""
        return self.mem.lost < self.cc.max_lost

    def cond_obstacle_ahead(self, _: Any = None) -> bool:
        """Moving, and something solid is close ahead (range finder)."""
        if self.basic.automaton.name != "move":
            return False
        if self.meta and self.meta[-1].automaton.name == "go_around_obstacle":
            return False
        return self.percept.free_ahead_cells < self.cc.obstacle_trigger_cells

    # -- conditions: meta ----------------------------------------------------------------
    def cond_goal_reached(self, _: Any = None) -> bool:
        """The goal of move_on_bearing is reached."""
        mem = self.mem
        if mem.goal == "resource" and self.percept.at_resource:
            return True
        if mem.goal == "base" and self.percept.at_base:
            return True
        gx, gy = mem.goal_xy
        reach = 1.5 if mem.goal in ("home", "next_place", "spiral") else 0.5
        return math.hypot(gx - mem.ex, gy - mem.ey) < reach

    def cond_timeout(self, _: Any = None) -> bool:
        """The running meta-automaton has taken too long."""
        return self.tick - self.mem.meta_start > self.mem.meta_limit

    def cond_abeam(self, _: Any = None) -> bool:
        """The reference landmark is beside the animat: it has been gone around."""
        track = self.mem.track
        if track is None:
            return True
        cx, cy, _ = track.disc()
        bearing = math.degrees(math.atan2(cx - self.mem.ex, cy - self.mem.ey))
        rel = abs(wrap_dir_deg(bearing - self.percept.compass_deg))
        return rel >= 80.0

    def cond_path_clear(self, _: Any = None) -> bool:
        """The range finder sees free space ahead."""
        return self.percept.free_ahead_cells >= self.cc.obstacle_clear_cells

    def cond_obstacle_close(self, _: Any = None) -> bool:
        """Something solid is close ahead."""
        return self.percept.free_ahead_cells < self.cc.obstacle_trigger_cells

    def cond_sidestep_done(self, _: Any = None) -> bool:
        """The side-step after turning away is long enough."""
        return self.tick - self.mem.sidestep_start >= self.cc.sidestep_ticks

    def cond_departed(self, _: Any = None) -> bool:
        """The animat has moved on clear of the landmark it passed."""
        return self.tick - self.mem.sidestep_start >= self.cc.depart_ticks

    def cond_turned_too_far(self, _: Any = None) -> bool:
        """Turning away has gone almost all the way round (boxed in)."""
        return self.mem.avoid_turned_deg >= 300.0

    def cond_full_turn(self, _: Any = None) -> bool:
        """The scan has turned a full circle."""
        return self.mem.scan_turned_deg >= 360.0

    def cond_target_in_view(self, _: Any = None) -> bool:
        """What the search looks for is in view."""
        mode = self.mem.search_mode
        if mode == "base":
            return self.cond_base_seen() or self.percept.at_base
        if mode != "back" and self.cond_resource_seen():
            return True
        if mode == "new":
            return self.cond_reference_available()
        if self.tick % max(1, self.cc.match_every_ticks):
            return False
        if mode == "back":
            return self.cond_back_scene_matched()
        record = self._forager_candidate(include_next=True)
        if record is not None:
            self.mem.last_match = record
        return record is not None

    def cond_aligned(self, _: Any = None) -> bool:
        """The compass shows the heading turned to."""
        error = wrap_dir_deg(self.mem.turn_target_deg - self.percept.compass_deg)
        return abs(error) <= self.cc.aligned_deg

    def cond_rest_over(self, _: Any = None) -> bool:
        """The rest at the base is over."""
        return self.mem.rest_done >= self.cc.rest_ticks

    def cond_blocked(self, _: Any = None) -> bool:
        """The bump sensor: the last move was blocked."""
        return self.percept.blocked

    # -- actions: behaviour --------------------------------------------------------------
    def _start(self, name: str, push: bool) -> None:
        machine = Machine(self._machines[name], self.conditions)
        mem = self.mem
        if not push:
            self.meta = [machine]
            mem.meta_start = self.tick
            if name == "go_around_landmark" and mem.track is not None:
                cx, cy, _ = mem.track.disc()
                dist = math.hypot(cx - mem.ex, cy - mem.ey)
                mem.meta_limit = int(4 * dist / self.speed) + 200
            elif name == "move_on_bearing" and mem.goal in ("home", "next_place", "spiral"):
                # a place known by path integration only may be out of reach (inside a
                # landmark, say): give up after about twice the way there
                gx, gy = mem.goal_xy
                dist = math.hypot(gx - mem.ex, gy - mem.ey)
                mem.meta_limit = min(self.cc.move_timeout_ticks, int(2 * dist / self.speed) + 100)
            else:
                mem.meta_limit = self.cc.move_timeout_ticks
            if name == "search_landmark":
                mem.scan_turned_deg = 0.0
            if name == "rest":
                mem.rest_done = 0
        else:
            self.meta.append(machine)
        # a new meta-automaton starts from a standing basic automaton
        self.act_basic("stop")

    def act_start(self, name: str) -> None:
        """Start a meta-automaton in place of the running one."""
        self._start(name, push=False)

    def act_push(self, name: str) -> None:
        """Suspend the running meta-automaton and start another; it resumes afterwards."""
        self._start(name, push=True)

    def act_memorise_scene(self, _: str = "") -> None:
        """Memorise the scene in view with its reference landmark and bypass side."""
        mem = self.mem
        observed = self.observed()
        choice = self._reference_choice()
        if choice is None:
            return
        reference = observed[choice]
        where = [obj.center for obj in reference.objects if obj.center is not None]
        centre_dir = sum(c.dir_deg for c in where) / len(where)
        is_goal = any(obj.kind is ObjectKind.RESOURCE for obj in reference.objects)
        if is_goal:
            bypass = Bypass.NONE
            heading = self.percept.compass_deg + centre_dir
        else:
            bypass = Bypass.LEFT if centre_dir >= 0 else Bypass.RIGHT
            track = self._track_of(reference, bypass)
            cx, cy, radius = track.disc()
            dist = max(math.hypot(cx - mem.ex, cy - mem.ey), 1e-6)
            offset = math.degrees(math.asin(min(1.0, (radius + self.cc.clearance_cells) / dist)))
            heading = self.percept.compass_deg + centre_dir + (-offset if bypass is Bypass.LEFT
                                                               else offset)
            mem.track = track
            mem.used.append((cx, cy, radius))
        landmarks = tuple(
            replace(lm, bypass=bypass) if i == choice else lm for i, lm in enumerate(observed)
        )
        scene = Scene(
            t_start_tick=self.tick,
            t_end_tick=self.tick,
            heading_deg=wrap_heading_deg(heading),
            compass_deg=wrap_heading_deg(self.percept.compass_deg),
            landmarks=landmarks,
        )
        mem.scenes.append(scene)
        mem.relaxed = False
        mem.places.append((mem.ex, mem.ey))
        mem.segments += 1
        self._event("scene_memorised", scene=len(mem.scenes) - 1, **{"pass": self._pass_no()})

    def act_close_scene(self, _: str = "") -> None:
        """End the open scene's segment at this tick."""
        if self.mem.scenes:
            last = self.mem.scenes[-1]
            self.mem.scenes[-1] = replace(last, t_end_tick=max(self.tick, last.t_start_tick))

    def act_set_goal(self, kind: str) -> None:
        """Set the goal of move_on_bearing."""
        mem = self.mem
        mem.goal = kind
        if kind == "home":
            mem.goal_xy = (0.0, 0.0)
        elif kind in ("resource", "base"):
            index = self._find_kind(DiscKind.RESOURCE if kind == "resource" else DiscKind.BASE)
            if index >= 0:
                px, py, _ = self._seen_positions()
                mem.goal_xy = (float(px[index]), float(py[index]))
            elif kind == "base":
                mem.goal_xy = (0.0, 0.0)
        elif kind == "spiral":
            mem.spiral += 1
            mem.goal_xy = spiral_corner(mem.spiral, self.cc.spiral_step_cells)
        elif kind == "next_place":
            # the lost scene is skipped: go where the scout memorised the next one
            places = mem.direct_places
            mem.scene_index = min(mem.scene_index + 1, len(places) - 1)
            mem.goal_xy = places[mem.scene_index]
            mem.turn_target_deg = self._direct().scenes[mem.scene_index].compass_deg

    def act_set_search(self, mode: str) -> None:
        """Set what search_landmark looks for: a new landmark, the base, or a scene."""
        self.mem.search_mode = mode

    def act_set_heading(self, _: str = "") -> None:
        """Turn each new search's start heading by the search step."""
        mem = self.mem
        mem.turn_target_deg = wrap_heading_deg(
            self.options.heading_deg + (mem.searches - 1) * self.cc.search_turn_step_deg
        )

    def act_next_scene(self, _: str = "") -> None:
        """The forager moves on to the next scene of the direct route."""
        mem = self.mem
        assert mem.direct is not None
        mem.scene_index = min(mem.scene_index + 1, len(mem.direct.scenes) - 1)
        mem.turn_target_deg = mem.direct.scenes[mem.scene_index].compass_deg

    def _pass_no(self) -> int:
        return self.mem.passes[-1].number if self.mem.passes else 0

    def act_event(self, kind: str) -> None:
        """Record an event (and apply a match that the event reports)."""
        mem = self.mem
        if kind == "scene_matched":
            record = mem.last_match
            if record is None:
                return
            mem.track = record.track
            if record.route == "direct":
                mem.scene_index = record.scene_index
            self._event("scene_matched", scene=record.scene_index, score=round(record.score, 6),
                        route=record.route)
        elif kind == "lost":
            homing = mem.passes[-1].kind == "homing"
            if not homing:
                mem.lost += 1
            self._event("lost", scene=mem.back_index if homing else mem.scene_index,
                        route="back" if homing else "direct",
                        why="the scene and the next were not found by a full scan")
        elif kind == "reached_resource":
            mem.passes[-1].found = True
            self._event(kind, **{"pass": self._pass_no()})
        else:
            self._event(kind, **{"pass": self._pass_no()})

    def act_note_match(self, _: str = "") -> None:
        """Take the reverse-route scene that matched: follow its reference landmark."""
        record = self.mem.last_match
        if record is None or record.route != "back":
            return
        self.mem.back_index = record.scene_index + 1
        self.mem.track = record.track
        self._event("scene_matched", scene=record.scene_index, score=round(record.score, 6),
                    route="back")

    def act_next_back_scene(self, _: str = "") -> None:
        """Turn to the compass reading of the reverse route's next scene (home if none)."""
        mem = self.mem
        back = mem.back
        if back is not None and mem.back_index < len(back.scenes):
            mem.turn_target_deg = back.scenes[mem.back_index].compass_deg
        else:
            mem.turn_target_deg = self._home_bearing()

    def act_begin_pass(self, kind: str) -> None:
        """Start a leg: scout search, homing or forager."""
        mem = self.mem
        number = self._pass_no() + 1
        mem.passes.append(PassRecord(number=number, kind=kind, start_tick=self.tick))
        scenes = 0
        if kind == "scout":
            mem.tried.extend(mem.used)
            mem.scenes, mem.places, mem.used = [], [], []
            mem.relaxed = False
            mem.segments = 0
            mem.search_start = self.tick
            mem.searches += 1
        elif kind == "forager":
            assert mem.direct is not None
            mem.scene_index = 0
            mem.lost = 0
            mem.turn_target_deg = mem.direct.scenes[0].compass_deg
            scenes = len(mem.direct.scenes)
        elif kind == "homing":
            mem.back = None
            mem.back_index = 0
            source = mem.direct if mem.passes[-2].kind == "forager" else None
            if source is None and mem.scenes:
                source = _route_of(mem.scenes, self.tick)
            if source is not None:
                mem.back = reverse_route(
                    source, min_period_ticks=self.cc.min_period_ticks, now_tick=self.tick
                )
            mem.last_match = None
            mem.spiral = 0
            self.act_next_back_scene()
            scenes = len(mem.back.scenes) - 1 if mem.back is not None else 0
        # route_scenes: scenes to follow (the reverse route's without its base scene)
        self._event("pass_start", **{"pass": number, "kind": kind, "route_scenes": scenes})

    def act_end_pass(self, _: str = "") -> None:
        """End the current leg; count round trips and the task's passes."""
        mem = self.mem
        current = mem.passes[-1]
        current.end_tick = self.tick
        self._event("pass_end", **{"pass": current.number, "kind": current.kind})
        if current.kind == "homing":
            mem.trips.append(RoundTrip(found=mem.outbound_found, returned=True))
            # on the base the home vector is known to be zero: path integration restarts
            mem.ex = mem.ey = 0.0
        else:
            mem.outbound_found = current.found
            if current.kind == "scout" and current.found and mem.direct is None:
                mem.direct = _route_of(mem.scenes, self.tick)
                mem.direct_places = list(mem.places)
        if mem.direct is not None:
            mem.task_passes += 1

    def act_finish(self, _: str = "") -> None:
        """The task is done."""
        self.mem.finished = True

    # -- actions: meta ---------------------------------------------------------------------
    def act_basic(self, name: str) -> None:
        """Run a basic automaton (kept running if it already is)."""
        if self.basic.automaton.name != name:
            machine = self._basic_cache.get(name)
            if machine is None:
                machine = Machine(self._machines[name], self.conditions)
                self._basic_cache[name] = machine
            machine.state = machine.automaton.initial
            self.basic = machine

    def act_aim_goal(self, _: str = "") -> None:
        """Aim at the goal (refreshing the place of a goal object in view)."""
        mem = self.mem
        if mem.goal in ("resource", "base"):
            index = self._find_kind(DiscKind.RESOURCE if mem.goal == "resource" else DiscKind.BASE)
            if index >= 0:
                px, py, _ = self._seen_positions()
                mem.goal_xy = (float(px[index]), float(py[index]))
        gx, gy = mem.goal_xy
        mem.desired_deg = math.degrees(math.atan2(gx - mem.ex, gy - mem.ey)) % 360.0

    def act_track(self, _: str = "") -> None:
        """Refresh the tracked landmark's objects from the sightings that fit them."""
        track = self.mem.track
        seen = self.percept.seen
        if track is None or len(seen) == 0:
            return
        px, py, radius = self._seen_positions()
        ids = [self.id_strings[int(i)] for i in seen.index]
        for k, object_id in enumerate(track.ids):
            best, best_d = -1, self.cc.track_gate_cells
            for j, seen_id in enumerate(ids):
                if seen_id != object_id:
                    continue
                d = math.hypot(px[j] - track.xs[k], py[j] - track.ys[k])
                if d < best_d:
                    best, best_d = j, d
            if best >= 0:
                track.xs[k] = float(px[best])
                track.ys[k] = float(py[best])
                track.rs[k] = float(radius[best])

    def act_aim_tangent(self, _: str = "") -> None:
        """Aim past the tracked landmark on its bypass side, at the clearance distance."""
        mem = self.mem
        track = mem.track
        if track is None:
            return
        cx, cy, radius = track.disc()
        dx, dy = cx - mem.ex, cy - mem.ey
        dist = math.hypot(dx, dy)
        bearing = math.degrees(math.atan2(dx, dy))
        reach = radius + self.cc.clearance_cells
        if dist > reach:
            offset = math.degrees(math.asin(reach / dist))
        else:
            offset = 90.0 + min(45.0, 15.0 * (reach - dist))
        sign = -1.0 if track.bypass is Bypass.LEFT else 1.0
        mem.desired_deg = (bearing + sign * offset) % 360.0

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

    def act_aim_away(self, _: str = "") -> None:
        """Turn on the spot to the chosen side."""
        mem = self.mem
        mem.desired_deg = wrap_heading_deg(
            self.percept.compass_deg + mem.avoid_side * self.turn_rate
        )
        mem.avoid_turned_deg += self.turn_rate
        mem.avoid_tick = self.tick

    def act_hold_heading(self, _: str = "") -> None:
        """Keep the present heading (the side-step)."""
        self.mem.desired_deg = self.percept.compass_deg
        self.mem.sidestep_start = self.tick

    def act_aim_scan(self, _: str = "") -> None:
        """Turn on by one step (clockwise) to scan."""
        mem = self.mem
        mem.desired_deg = wrap_heading_deg(self.percept.compass_deg + self.turn_rate)
        mem.scan_turned_deg += self.turn_rate

    def act_aim_heading(self, _: str = "") -> None:
        """Aim at the heading to turn to."""
        self.mem.desired_deg = self.mem.turn_target_deg

    # -- actions: basic --------------------------------------------------------------------
    def act_halt(self, _: str = "") -> None:
        """Motors off."""
        self.command = (0.0, 0.0)

    def act_forward(self, _: str = "") -> None:
        """Steer to the desired heading and move; slow down or stop for big corrections."""
        error = wrap_dir_deg(self.mem.desired_deg - self.percept.compass_deg)
        turn = max(-self.turn_rate, min(self.turn_rate, error))
        size = abs(error)
        forward = self.speed if size < 30 else (0.5 * self.speed if size < 60 else 0.0)
        self.command = (turn, forward)

    def act_turn(self, _: str = "") -> None:
        """Turn on the spot towards the desired heading."""
        error = wrap_dir_deg(self.mem.desired_deg - self.percept.compass_deg)
        if self.basic.automaton.name == "move":  # bumped: turn away by the avoidance side
            error = self.mem.avoid_side * self.turn_rate
        self.command = (max(-self.turn_rate, min(self.turn_rate, error)), 0.0)

    def act_count_rest(self, _: str = "") -> None:
        """Count a tick of rest."""
        self.mem.rest_done += 1


def wrap_dir(values: np.ndarray) -> np.ndarray:
    """Wrap bearings into [-180, 180)."""
    return (values + 180.0) % 360.0 - 180.0


def spiral_corner(k: int, step_cells: float) -> tuple[float, float]:
    """Corner ``k`` (1, 2, ...) of a square spiral around (0, 0): legs north, east, south,
    west, ..., of lengths step, step, 2 step, 2 step, 3 step, ..."""
    x = y = 0.0
    for leg in range(1, k + 1):
        length = step_cells * ((leg + 1) // 2)
        dx, dy = ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))[(leg - 1) % 4]
        x, y = x + length * dx, y + length * dy
    return x, y


def _route_of(scenes: list[Scene], tick: int) -> Route:
    return Route(
        kind=RouteKind.DIRECT,
        goal=Goal.RESOURCE,
        scenes=tuple(scenes),
        meta={"source": "sim", "memorised_until_tick": tick},
    )
