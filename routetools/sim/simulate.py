"""One simulated foraging run: the tick loop, the physics, and what the run produced."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from routetools._version import __version__
from routetools.io.worldfile import world_document
from routetools.model import RUN_FORMAT, RUN_VERSION, Event, Route, Run
from routetools.model.outcome import RunResult
from routetools.model.run import SIGHTING_COLUMNS
from routetools.model.world import World
from routetools.reverse import reverse_route
from routetools.scene import SceneConfig, default_scene_config
from routetools.sim.automata import Automaton
from routetools.sim.choices import PassKind
from routetools.sim.config import CELL_M, TICK_S, SimOptions
from routetools.sim.controller import BaseController
from routetools.sim.geometry import DiscKind, Field, Seen
from routetools.sim.odometry import Odometer
from routetools.sim.passes import Outcome
from routetools.sim.pathint import OdometryController
from routetools.sim.perception import Percept
from routetools.sim.profiles import make_controller, profile_automata
from routetools.sim.robot import DISPLACE_STREAM, Robot, displaced


@dataclass(frozen=True, slots=True)
class SimResult:
    """A finished run: the tables (empty unless recorded), the routes and the outcome."""

    world: World
    options: SimOptions
    outcome: Outcome
    direct: Route | None
    back: Route | None
    frames: pd.DataFrame | None
    sightings: pd.DataFrame | None
    events: tuple[Event, ...]

    def result_row(self, run: int = 0) -> RunResult:
        """The run as one row of ``results.csv``."""
        o = self.outcome
        return RunResult(
            world=self.world.name,
            run=run,
            seed=self.options.seed,
            heading_deg=self.options.heading_deg,
            category=o.category,
            passes=o.passes,
            round_trips=o.round_trips,
            returned=o.returned,
            not_returned=o.not_returned,
            ticks=o.ticks,
            profile=self.options.profile,
            ablation=self.options.ablation,
            returned_by_route=o.returned_by_route,
            fallback_ticks=o.fallback_ticks,
            returned_by_scenes=o.returned_by_scenes,
        )

    def to_run(self, world_file: str | None = None) -> Run:
        """The run in the ``routetools.run`` format (needs ``options.record``)."""
        if self.frames is None or self.sightings is None:
            raise ValueError("the run was simulated without recording")
        meta = {
            "format": RUN_FORMAT,
            "version": RUN_VERSION,
            "source": {
                "kind": "sim",
                "world": self.world.name,
                "world_file": world_file,
                "seed": self.options.seed,
                "heading_deg": self.options.heading_deg,
                "options": self.options.document(),
                "version": __version__,
            },
            "tick_s": TICK_S,
            "cell_m": CELL_M,
            "units": "conventional: 1 cell = the robot's size, 1 tick = one control step",
            "world": world_document(self.world),
            "counts": {
                "frames": len(self.frames),
                "sightings": len(self.sightings),
                "events": len(self.events),
            },
        }
        return Run(meta=meta, frames=self.frames, sightings=self.sightings, events=self.events)


def simulate(
    world: World,
    options: SimOptions,
    scene_config: SceneConfig | None = None,
    automata: Mapping[str, Automaton] | None = None,
) -> SimResult:
    """Run the foraging task in ``world`` until the passes are done or the ticks run out.

    ``options.profile`` picks the controller (``paper``: no odometer is even built;
    ``odometry``: it gets the odometer's readings every tick) and ``options.ablation`` the
    tables; ``automata`` replaces the tables outright (the behaviour is its one level-3
    automaton).

    Everything random (compass, locator and odometry noise) comes from one generator
    seeded with ``options.seed``: the same world, seed and options give the same result.
    """
    config = scene_config or default_scene_config()
    animat = world.animat
    field_ = Field(world)
    rng = np.random.default_rng(options.seed)
    if automata is None:
        automata = profile_automata(options.profile, options.ablation)
    controller = make_controller(
        options.profile,
        world,
        field_,
        options,
        config,
        automata=automata,
        record_events=options.record,
    )
    odometric = controller if isinstance(controller, OdometryController) else None
    odometer = Odometer(animat, rng) if odometric is not None else None
    x, y, yaw = world.base.x, world.base.y, options.heading_deg
    blocked = False
    recorder = _Recorder(field_) if options.record else None
    robot = (
        Robot(options.errors, options.noise_scale, animat, field_, CELL_M, options.seed)
        if options.noise_scale > 0
        else None
    )
    carry = np.random.default_rng([options.seed, DISPLACE_STREAM])
    base_index = int(np.flatnonzero(field_.kinds == DiscKind.BASE)[0])
    pass_number = controller.book.number
    tick = 0
    for tick in range(options.ticks):
        percept = _sense(world, field_, options, robot, rng, base_index, (x, y, yaw), blocked)
        compass, seen = percept.compass_deg, percept.seen
        turn, forward = controller.step(tick, percept)
        if recorder is not None:
            recorder.add(tick, compass, x, y, yaw, controller, seen)
        if controller.finished:
            break
        if controller.book.number != pass_number:
            pass_number = controller.book.number
            if options.displace_cells > 0 and _homing_from_resource(controller):
                x, y = displaced(field_, x, y, options.displace_cells, carry)
        # physics: turn (limited), then move forward unless blocked
        turn = max(-animat.turn_deg_per_tick, min(animat.turn_deg_per_tick, turn))
        step = max(0.0, min(forward, animat.speed_cells_per_tick))
        if robot is not None:
            yaw = (yaw + robot.turn_deg(turn)) % 360.0
            step = robot.step_cells(step)
        else:
            yaw = (yaw + turn) % 360.0
        x, y, moved, blocked = _move(field_, x, y, yaw, step)
        if blocked and robot is not None:
            yaw = (yaw + robot.slip_deg()) % 360.0
        if odometric is not None and odometer is not None:
            odometric.odometry(*odometer.read(moved, (compass + turn) % 360.0))
    return _result(world, options, controller, recorder, tick)


def _sense(
    world: World,
    field_: Field,
    options: SimOptions,
    robot: Robot | None,
    rng: np.random.Generator,
    base_index: int,
    pose: tuple[float, float, float],
    blocked: bool,
) -> Percept:
    """What the controller is given at the pose ``(x, y, yaw)``: the compass reading and
    the sightings with their noise (drawn from ``rng`` and the robot's generators, always
    in this order), the range finder's clearance, the goals reached, the bump."""
    x, y, yaw = pose
    animat = world.animat
    base, resource = world.base, world.resource
    compass = (yaw + rng.normal(0.0, animat.compass_noise_deg)) % 360.0
    seen = field_.sense(x, y, yaw, rng, animat.bearing_noise_deg, animat.distance_noise)
    if robot is not None:
        compass = (compass + robot.compass_error_deg(yaw)) % 360.0
        seen = robot.detect(seen, field_, CELL_M)
    if options.base_view_cells is not None:
        seen = _base_within(seen, base_index, options.base_view_cells)
    free, side = field_.clearance_ahead(x, y, yaw, options.control.corridor_margin_cells)
    return Percept(
        compass_deg=compass,
        seen=seen,
        free_ahead_cells=free,
        block_dir_deg=side,
        at_base=math.hypot(x - base.x, y - base.y) <= base.radius_cells + animat.radius_cells,
        at_resource=math.hypot(x - resource.x, y - resource.y)
        <= resource.radius_cells + animat.radius_cells + 0.5,
        blocked=blocked,
    )


def _result(
    world: World,
    options: SimOptions,
    controller: BaseController,
    recorder: _Recorder | None,
    tick: int,
) -> SimResult:
    """The result of a run that ended at ``tick``: its outcome, its routes, and what was
    recorded."""
    outcome = controller.book.outcome(tick + 1)
    mem = controller.mem
    direct = mem.direct
    back = (
        reverse_route(
            direct,
            options.control.min_period_ticks,
            method=options.reverse_method_for(world.animat),
        )
        if direct is not None
        else None
    )
    return SimResult(
        world=world,
        options=options,
        outcome=outcome,
        direct=direct,
        back=back,
        frames=recorder.frames() if recorder is not None else None,
        sightings=recorder.sightings() if recorder is not None else None,
        events=tuple(controller.events),
    )


def _homing_from_resource(controller: BaseController) -> bool:
    """The pass just begun is a homing pass that starts at the resource."""
    passes = controller.book.passes
    return passes[-1].kind == PassKind.HOMING and len(passes) > 1 and passes[-2].found


def _base_within(seen: Seen, base_index: int, view_cells: float) -> Seen:
    """The sightings without the base when it is farther than ``view_cells``."""
    far = (seen.index == base_index) & (seen.center_dist > view_cells)
    return seen.subset(~far) if far.any() else seen


def _move(
    field_: Field, x: float, y: float, yaw: float, step: float
) -> tuple[float, float, float, bool]:
    """Move ``step`` cells on ``yaw`` unless that collides: the new position, the distance
    moved and whether the move was blocked."""
    if step <= 0:
        return x, y, 0.0, False
    rad = math.radians(yaw)
    nx, ny = x + step * math.sin(rad), y + step * math.cos(rad)
    if field_.collides(nx, ny):
        return x, y, 0.0, True
    return nx, ny, step, False


class _Recorder:
    """The frames and sightings tables of a simulated run, tick by tick."""

    def __init__(self, field_: Field) -> None:
        self.field = field_
        self.columns: defaultdict[str, list[Any]] = defaultdict(list)
        self.rows: list[tuple[Any, ...]] = []

    def add(
        self,
        tick: int,
        compass: float,
        x: float,
        y: float,
        yaw: float,
        controller: BaseController,
        seen: Seen,
    ) -> None:
        """One tick: the pose, pass and state, and every object seen."""
        row = {
            "tick": tick,
            "compass_deg": compass,
            "x": x,
            "y": y,
            "yaw_deg": yaw,
            "pass": controller.book.number,
            "state": controller.state_label(),
        }
        for name, value in row.items():
            self.columns[name].append(value)
        for k in range(len(seen)):
            index = int(seen.index[k])
            self.rows.append(
                (
                    tick,
                    self.field.id_strings[index] if seen.ids is None else str(seen.ids[k]),
                    self.field.kind_names[index],
                    float(seen.left_dir[k]),
                    float(seen.left_dist[k]),
                    float(seen.center_dir[k]),
                    float(seen.center_dist[k]),
                    float(seen.right_dir[k]),
                    float(seen.right_dist[k]),
                )
            )

    def frames(self) -> pd.DataFrame:
        c = self.columns
        return pd.DataFrame(
            {
                "tick": np.asarray(c["tick"], dtype=np.int64),
                "t_ns": np.asarray([round(t * TICK_S * 1e9) for t in c["tick"]], dtype=np.int64),
                "compass_deg": np.asarray(c["compass_deg"], dtype=float),
                "x": np.asarray(c["x"], dtype=float),
                "y": np.asarray(c["y"], dtype=float),
                "yaw_deg": np.asarray(c["yaw_deg"], dtype=float),
                "pass": np.asarray(c["pass"], dtype=np.int64),
                "state": pd.array(c["state"], dtype="string"),
            }
        )

    def sightings(self) -> pd.DataFrame:
        sightings = pd.DataFrame.from_records(self.rows, columns=list(SIGHTING_COLUMNS))
        return sightings.astype(dict(SIGHTING_COLUMNS))
