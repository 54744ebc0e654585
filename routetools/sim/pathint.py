"""The ``odometry`` profile: the animat with path integration, an extension beyond the paper.

Besides the paper's sensors this controller is given the odometer's readings and keeps a
path-integration frame (origin = the base, reset on every arrival there). It uses it where
the paper's animat has nothing: the home vector and a square spiral search when homing is
lost, the place where the scout memorised the next scene when the forager is lost, the
tracked position of a landmark while going around it, and the positions of the references
already used when the scout picks a new one. The frame is built from the odometer's
imperfect readings; the controller is never given the true pose or the world's objects.

It is the controller routetools shipped before the ``paper`` profile existed, kept so that
what path integration earns can be measured beside the paper's method (``--profile
paper,odometry`` with the ablations in ``docs/sim.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from routetools.model import (
    Bypass,
    EventType,
    Landmark,
    ObjectKind,
    Route,
    SceneObject,
    wrap_dir_deg,
)
from routetools.scene import choose_reference
from routetools.sim.automata import Registry
from routetools.sim.choices import Candidate, OdometryBudget, OdometryGoal, PassKind, RouteName
from routetools.sim.controller import BaseController, Memory
from routetools.sim.geometry import DiscKind, wrap_dir

_IN_VIEW = {OdometryGoal.RESOURCE: DiscKind.RESOURCE, OdometryGoal.BASE: DiscKind.BASE}
"""The goals that are gone to as seen (by the kind of their disc); the others are places
known by path integration only."""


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

    route: RouteName
    scene_index: int
    score: float
    track: Track | None


@dataclass(slots=True)
class OdometryMemory(Memory):
    """The shared memory plus the path-integration frame and what is placed in it."""

    ex: float = 0.0
    ey: float = 0.0
    found: MatchRecord | None = None
    goal: OdometryGoal = OdometryGoal.HOME
    goal_xy: tuple[float, float] = (0.0, 0.0)
    track: Track | None = None
    places: list[tuple[float, float]] = field(default_factory=list)
    used: list[tuple[float, float, float]] = field(default_factory=list)
    tried: list[tuple[float, float, float]] = field(default_factory=list)
    relaxed: bool = False
    direct_places: list[tuple[float, float]] = field(default_factory=list)
    spiral: int = 0


class OdometryController(BaseController):
    """Scout, homing and forager with a path-integration frame (``--profile odometry``)."""

    registry: ClassVar[Registry] = Registry(BaseController.registry)
    memory_type: ClassVar[type[Memory]] = OdometryMemory
    mem: OdometryMemory

    def odometry(self, moved_cells: float, heading_deg: float) -> None:
        """Path integration of one tick's movement (the odometer's reading)."""
        rad = math.radians(heading_deg)
        self.mem.ex += moved_cells * math.sin(rad)
        self.mem.ey += moved_cells * math.cos(rad)

    # -- places of what is seen ----------------------------------------------------------
    def _seen_positions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        def compute() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            seen = self.percept.seen
            az = np.radians(self.percept.compass_deg + seen.center_dir)
            px = self.mem.ex + seen.center_dist * np.sin(az)
            py = self.mem.ey + seen.center_dist * np.cos(az)
            half = np.radians(np.abs(wrap_dir(seen.right_dir - seen.left_dir)) / 2.0)
            return px, py, seen.center_dist * np.sin(half)

        return self.view.cached("positions", compute)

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
        def compute() -> int | None:
            observed = self.view.observed()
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
            return None if choice is None else keep[choice]

        return self.view.cached("reference", compute)

    def _match(self, route: Route, index: int, which: RouteName) -> MatchRecord | None:
        def compute() -> MatchRecord | None:
            result = self.view.match(route, index)
            if result is None:
                return None
            track = None
            ref = route.scenes[index].reference
            if result.reference_index is not None and ref.bypass in (Bypass.LEFT, Bypass.RIGHT):
                track = self._track_of(self.view.observed()[result.reference_index], ref.bypass)
            return MatchRecord(which, index, float(result.score), track)

        return self.view.cached(("record", which, index), compute)

    def _home_bearing(self) -> float:
        return math.degrees(math.atan2(-self.mem.ex, -self.mem.ey)) % 360.0

    # -- which scene matches -------------------------------------------------------------
    def _back_match(self, first: int, stop: int) -> MatchRecord | None:
        """The first reverse-route scene in [first, stop) that matches the view."""
        back = self.mem.back
        if back is None:
            return None
        for index in range(max(0, first), min(stop, len(back.scenes) - 1)):
            record = self._match(back, index, RouteName.BACK)
            if record is not None and record.track is not None:
                return record
        return None

    def _forager_candidate(self, include_next: bool) -> MatchRecord | None:
        direct = self.mem.direct
        if direct is None:
            return None
        record = self._match(direct, self.mem.scene_index, RouteName.DIRECT)
        if record is None and include_next:
            record = self._match(direct, self.mem.scene_index + 1, RouteName.DIRECT)
        if record is not None and record.track is None:
            return None
        return record

    def _candidate(self, which: Candidate) -> MatchRecord | None:
        """The scene that matches now: ``near`` (the reverse route's current scene or the
        next), ``later`` (any reverse scene not passed yet), ``scene`` (the forager's
        current scene) or ``either`` (its current scene or the next)."""
        index = self.mem.back_index
        if which == Candidate.NEAR:
            return self._back_match(index, index + 2)
        if which == Candidate.LATER:
            back = self.mem.back
            return None if back is None else self._back_match(index, len(back.scenes))
        return self._forager_candidate(include_next=which == Candidate.EITHER)

    # -- conditions ------------------------------------------------------------------------
    @registry.condition("can_relax")
    def cond_can_relax(self) -> bool:
        """Landmarks tried in earlier searches are still excluded (they may be used again)."""
        return not self.mem.relaxed and bool(self.mem.tried)

    @registry.condition("goal_reached")
    def cond_goal_reached(self) -> bool:
        """The goal of move_on_bearing is reached."""
        mem = self.mem
        if mem.goal is OdometryGoal.RESOURCE and self.percept.at_resource:
            return True
        if mem.goal is OdometryGoal.BASE and self.percept.at_base:
            return True
        gx, gy = mem.goal_xy
        reach = 0.5 if mem.goal in _IN_VIEW else 1.5
        return math.hypot(gx - mem.ex, gy - mem.ey) < reach

    @registry.condition("abeam")
    def cond_abeam(self) -> bool:
        """The reference landmark is beside the animat: it has been gone around."""
        track = self.mem.track
        if track is None:
            return True
        cx, cy, _ = track.disc()
        bearing = math.degrees(math.atan2(cx - self.mem.ex, cy - self.mem.ey))
        rel = abs(wrap_dir_deg(bearing - self.percept.compass_deg))
        return rel >= 80.0

    # -- actions ---------------------------------------------------------------------------
    def prepare_pass(self, kind: PassKind) -> None:
        """Set the scout's exclusions, or homing's first turn."""
        mem = self.mem
        if kind == PassKind.SCOUT:
            mem.tried.extend(mem.used)
            mem.places, mem.used = [], []
            mem.relaxed = False
        elif kind == PassKind.HOMING:
            mem.found = None
            mem.spiral = 0
            self.act_next_back_scene()

    def pass_ended(self, kind: PassKind) -> None:
        """On the base the home vector is zero; keep where the scout memorised its scenes."""
        mem = self.mem
        if kind == PassKind.HOMING:
            # on the base the home vector is known to be zero: path integration restarts
            mem.ex = mem.ey = 0.0
        elif kind == PassKind.SCOUT and mem.direct is not None and not mem.direct_places:
            mem.direct_places = list(mem.places)

    @registry.action("budget", OdometryBudget)
    def act_budget(self, kind: OdometryBudget) -> None:
        """Give the meta-automaton just started its budget of ticks: ``around`` (going
        around the tracked landmark: 4 x its distance / speed + 200; the default budget
        when no landmark is tracked) or ``place`` (to the goal's place: about twice the
        way there, at most the default budget)."""
        mem = self.mem
        if kind == OdometryBudget.AROUND and mem.track is not None:
            cx, cy, _ = mem.track.disc()
            self.budget_ticks = int(4 * math.hypot(cx - mem.ex, cy - mem.ey) / self.speed) + 200
        elif kind == OdometryBudget.PLACE:
            # a place known by path integration only may be out of reach (inside a
            # landmark, say): give up after about twice the way there
            gx, gy = mem.goal_xy
            dist = math.hypot(gx - mem.ex, gy - mem.ey)
            self.budget_ticks = min(self.cc.move_timeout_ticks, int(2 * dist / self.speed) + 100)

    @registry.action("relax")
    def act_relax(self, _: str = "") -> None:
        """Allow the landmarks of earlier, failed searches again."""
        self.mem.relaxed = True

    @registry.action("follow_match")
    def act_follow_match(self, _: str = "") -> None:
        """Take the kept match: follow its reference landmark, record it."""
        mem = self.mem
        record = mem.found
        if record is None:
            return
        mem.track = record.track
        if record.route is RouteName.BACK:
            self.note_back_match(record.scene_index)
            mem.back_index = record.scene_index + 1
        else:
            mem.scene_index = record.scene_index
        self._event(
            EventType.SCENE_MATCHED,
            scene=record.scene_index,
            score=round(record.score, 6),
            route=record.route,
        )

    @registry.action("memorise_scene")
    def act_memorise_scene(self, _: str = "") -> None:
        """Memorise the scene in view with its reference landmark and bypass side."""
        mem = self.mem
        observed = self.view.observed()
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
            bypass = Bypass.of_bearing(centre_dir)
            track = self._track_of(reference, bypass)
            cx, cy, radius = track.disc()
            dist = max(math.hypot(cx - mem.ex, cy - mem.ey), 1e-6)
            offset = math.degrees(math.asin(min(1.0, (radius + self.cc.clearance_cells) / dist)))
            heading = (
                self.percept.compass_deg
                + centre_dir
                + (-offset if bypass is Bypass.LEFT else offset)
            )
            mem.track = track
            mem.used.append((cx, cy, radius))
        mem.relaxed = False
        mem.places.append((mem.ex, mem.ey))
        self.add_scene(observed, choice, bypass, heading)

    @registry.action("set_goal", OdometryGoal)
    def act_set_goal(self, kind: OdometryGoal) -> None:
        """Set the goal of move_on_bearing."""
        mem = self.mem
        mem.goal = kind
        if kind is OdometryGoal.HOME:
            mem.goal_xy = (0.0, 0.0)
        elif kind in _IN_VIEW:
            index = self.view.kind_index(_IN_VIEW[kind])
            if index >= 0:
                px, py, _radius = self._seen_positions()
                mem.goal_xy = (float(px[index]), float(py[index]))
            elif kind is OdometryGoal.BASE:
                mem.goal_xy = (0.0, 0.0)
        elif kind is OdometryGoal.SPIRAL:
            mem.spiral += 1
            mem.goal_xy = spiral_corner(mem.spiral, self.cc.spiral_step_cells)
        elif kind is OdometryGoal.NEXT_PLACE:
            # the lost scene is skipped: go where the scout memorised the next one
            places = mem.direct_places
            mem.scene_index = min(mem.scene_index + 1, len(places) - 1)
            mem.goal_xy = places[mem.scene_index]
            mem.turn_target_deg = self.direct_route().scenes[mem.scene_index].compass_deg

    @registry.action("next_back_scene")
    def act_next_back_scene(self, _: str = "") -> None:
        """Turn to the compass reading of the reverse route's next scene (home if none)."""
        mem = self.mem
        back = mem.back
        if back is not None and mem.back_index < len(back.scenes):
            mem.turn_target_deg = back.scenes[mem.back_index].compass_deg
        else:
            mem.turn_target_deg = self._home_bearing()

    @registry.action("aim_goal")
    def act_aim_goal(self, _: str = "") -> None:
        """Aim at the goal (refreshing the place of a goal object in view)."""
        mem = self.mem
        disc = _IN_VIEW.get(mem.goal)
        if disc is not None:
            index = self.view.kind_index(disc)
            if index >= 0:
                px, py, _radius = self._seen_positions()
                mem.goal_xy = (float(px[index]), float(py[index]))
        gx, gy = mem.goal_xy
        mem.desired_deg = math.degrees(math.atan2(gx - mem.ex, gy - mem.ey)) % 360.0

    @registry.action("track")
    def act_track(self, _: str = "") -> None:
        """Refresh the tracked landmark's objects from the sightings that fit them."""
        track = self.mem.track
        seen = self.percept.seen
        if track is None or len(seen) == 0:
            return
        px, py, radius = self._seen_positions()
        ids = [str(seen.id_of(k, self.view.field)) for k in range(len(seen))]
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

    @registry.action("aim_tangent")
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


def spiral_corner(k: int, step_cells: float) -> tuple[float, float]:
    """Corner ``k`` (1, 2, ...) of a square spiral around (0, 0): legs north, east, south,
    west, ..., of lengths step, step, 2 step, 2 step, 3 step, ..."""
    x = y = 0.0
    for leg in range(1, k + 1):
        length = step_cells * ((leg + 1) // 2)
        dx, dy = ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))[(leg - 1) % 4]
        x, y = x + length * dx, y + length * dy
    return x, y
