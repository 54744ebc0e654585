"""The ``paper`` profile: no odometer, homing by the reverse route, the presumed base direction
from the route's compass readings and timers, and the calibration of a tick."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from routetools.api import sample_path
from routetools.io.worldfile import check_world, load_world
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
)
from routetools.model.world import AnimatConfig
from routetools.reverse import reverse_route, reverse_sources
from routetools.sim import odometry
from routetools.sim.config import SimOptions
from routetools.sim.paper import PaperController, PaperMemory, segments_vector
from routetools.sim.simulate import simulate
from tests.factories.sim import STRAIGHT, events_of, make_world, pass_frames


def test_the_paper_controller_has_no_odometry():
    assert not hasattr(PaperController, "odometry")
    fields = set(PaperMemory.__dataclass_fields__)
    assert not fields & {"ex", "ey", "goal_xy", "places", "used", "tried"}


def test_a_paper_run_never_touches_the_odometer(monkeypatch):
    world = make_world(**STRAIGHT)
    options = SimOptions(seed=4, ticks=3000)
    plain = simulate(world, options)

    def broken(*_args, **_kwargs):
        raise AssertionError("the paper profile read the odometer")

    monkeypatch.setattr(odometry.Odometer, "__init__", broken)
    monkeypatch.setattr(odometry.Odometer, "read", broken)
    untouched = simulate(world, options)
    pd.testing.assert_frame_equal(plain.frames, untouched.frames)
    # an odometer with enormous errors changes nothing either
    wild = replace(
        world,
        animat=replace(
            world.animat,
            odometry_noise=0.5,
            odometry_bias=0.5,
            odometry_drift_deg=90.0,
            odometry_drift_ticks=1.0,
        ),
    )
    monkeypatch.undo()
    noisy = simulate(wild, options)
    pd.testing.assert_frame_equal(plain.frames, noisy.frames)
    pd.testing.assert_frame_equal(plain.sightings, noisy.sightings)
    assert plain.events == noisy.events and plain.outcome == noisy.outcome
    assert plain.direct == noisy.direct and plain.back == noisy.back
    # while the odometry profile does depend on it
    odo = simulate(world, replace(options, profile="odometry"))
    odo_wild = simulate(wild, replace(options, profile="odometry"))
    assert not odo.frames["x"].equals(odo_wild.frames["x"])


@pytest.mark.parametrize("seed", [1, 5])
def test_the_route_alone_brings_the_animat_home(seed):
    world = make_world(**STRAIGHT)
    result = simulate(world, SimOptions(seed=seed, ticks=8000))
    outcome = result.outcome
    assert outcome.category.value == "full"
    # both returns by the route: no tick in a fallback state
    assert outcome.returned == outcome.returned_by_route == 2
    assert outcome.fallback_ticks == 0
    assert all(t.by_route for t in outcome.trips)
    scout = next(iter(pass_frames(result, "scout").values()))[["x", "y"]].to_numpy()
    for frames in pass_frames(result, "homing").values():
        states = frames["state"].str.split("/").str[0]
        assert not states.isin(["homing_fallback", "homing_look", "homing_onward"]).any()
        # reverse-route scenes are recognised one after the other (the last may be left
        # out when the base comes into view first)
        first, last = frames["tick"].min(), frames["tick"].max()
        matched = [
            e.payload["scene"]
            for e in events_of(result, "scene_matched")
            if e.payload["route"] == "back" and first <= e.tick <= last
        ]
        assert matched == list(range(len(matched))) and len(matched) >= 2
        # ... and the way home keeps close to the way out (true positions, for the test)
        xy = frames[["x", "y"]].to_numpy()
        gaps = np.min(
            np.hypot(xy[:, None, 0] - scout[None, :, 0], xy[:, None, 1] - scout[None, :, 1]), axis=1
        )
        assert np.median(gaps) < 4.0
        end = xy[-1]
        assert math.hypot(end[0] - 100, end[1] - 20) <= 3 + 1


def wall_world():
    """A wall of touching obstacle discs across the field at y = 100, from x = 45 to the east
    edge; the route from the base (south) to the resource (north) goes around its west end
    by four landmarks. The wall hides what is behind it."""
    wall = [(50 + 10 * k, 100, 4.9) for k in range(15)]
    landmarks = [(1, 60, 55, 3), (2, 25, 80, 3), (3, 25, 125, 3), (4, 60, 150, 3)]
    return check_world(
        make_world(landmarks=landmarks, obstacles=wall, base=(100, 20), resource=(100, 175))
    )


def test_without_the_reverse_route_the_animat_does_not_get_home():
    # (seeds 1-8, 6000 ticks, one trip: with the route 8 of 8 return with the ideal animat,
    # 6 of 8 with the default error model (22 Dec 2026); without it 0 of 8 either way)
    world = wall_world()
    for seed in (3, 4, 5):
        options = SimOptions(seed=seed, ticks=6000, passes=2, record=False)
        with_route = simulate(world, options).outcome
        without = simulate(world, replace(options, ablation="no-reverse-route")).outcome
        assert with_route.trips[0].found and with_route.returned == 1
        assert without.trips[0].found and without.returned == 0
        # the presumed direction alone leads into the wall, again and again
        assert without.fallback_ticks > 3000 and without.returned_by_route == 0


def _scene(t0: int, t1: int, heading: float) -> Scene:
    obj = SceneObject(
        id=1,
        kind=ObjectKind.LANDMARK,
        left=Edge(-5.0, 20.0),
        center=Edge(0.0, 19.0),
        right=Edge(5.0, 20.0),
    )
    return Scene(
        t_start_tick=t0,
        t_end_tick=t1,
        heading_deg=heading,
        compass_deg=heading,
        landmarks=(Landmark(objects=(obj,), bypass=Bypass.LEFT),),
    )


def test_reverse_sources_and_the_presumed_position_by_hand():
    # periods 60, 30, 80, 10 on headings 0, 90, 180, 270. The reversal starts from the
    # second-to-last scene with the last period (10 < 50: scene 2 skipped), then scene 1
    # gets period 80 (kept), scene 0 gets 30 (skipped): one kept scene, from scene 1.
    scenes = (
        _scene(0, 60, 0.0),
        _scene(60, 90, 90.0),
        _scene(90, 170, 180.0),
        _scene(170, 180, 270.0),
    )
    route = Route(kind=RouteKind.DIRECT, goal=Goal.RESOURCE, scenes=scenes)
    back = reverse_route(route, min_period_ticks=50)
    assert reverse_sources(back) == (1,)
    assert back.meta["reverse"]["sources"] == [1]
    assert len(back.scenes) == 2  # + the base scene
    assert reverse_sources(reverse_route(route, min_period_ticks=0)) == (2, 1, 0)
    # at 0.5 cells a tick: 30 north, 15 east, 40 south, 5 west
    assert segments_vector(scenes, 4, 0.5) == pytest.approx((15 - 5, 30 - 40))
    # recognising the reverse scene from direct scene 1 presumes the animat at the end of
    # segments 0 and 1: (15, 30) from the base
    assert segments_vector(scenes, 2, 0.5) == pytest.approx((15.0, 30.0))
    assert segments_vector(scenes, 0, 0.5) == (0.0, 0.0)


def test_calibration_a_hidden_base_run_makes_14_to_48_passes():
    # Table 1, row 5 of the paper: runs that never find the resource make 14-48 passes in
    # 20000 ticks; cfg07's base sees no landmark, so the scout gives up at once each time.
    # The tick was calibrated on the ideal animat (noise scale 0); with the error model the
    # same run makes 48-49 passes (test_robot.py)
    worlds = sample_path("worlds")
    world = load_world(Path(str(worlds / "cfg07_hidden_base.yaml")))
    assert world.animat == AnimatConfig()  # the sample worlds use the calibrated defaults
    outcome = simulate(world, SimOptions(seed=3, record=False, noise_scale=0.0)).outcome
    assert outcome.category.value == "never_found"
    assert 14 <= outcome.passes <= 48
