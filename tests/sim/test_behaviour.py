"""The ``odometry`` profile's behaviours, checked on small worlds against independent geometry
(at the speed and turn rate it was written for: ``helpers.legacy``)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from routetools.model.outcome import Category
from routetools.model.world import AnimatConfig
from routetools.sim.pathint import spiral_corner
from routetools.sim.profiles import profile_automata, profile_problems
from routetools.sim.simulate import simulate
from routetools.sim.tables import ODOMETRY_FORAGE
from tests.factories.sim import (
    STRAIGHT,
    events_of,
    legacy,
    make_world,
    odometry_options,
    pass_frames,
)


def test_scout_in_an_empty_world_gives_up_and_returns():
    world = make_world(landmarks=[], base=(100, 100), resource=(100, 190))
    result = simulate(legacy(world), odometry_options(seed=1, ticks=1500))
    failed = events_of(result, "search_failed")
    assert failed, "the scout must give its search up"
    assert len(events_of(result, "reached_base")) >= len(failed) - 1
    assert not events_of(result, "scene_memorised")
    # it never left the base (nothing to go to) and every round trip ended there
    xy = result.frames[["x", "y"]].to_numpy()
    assert np.hypot(xy[:, 0] - 100, xy[:, 1] - 100).max() < 1e-9
    assert result.outcome.category is Category.NEVER_FOUND
    assert result.outcome.not_returned == 0 and result.outcome.returned >= 1
    # it searched again after resting: several scout passes
    assert result.outcome.pass_kinds.count("scout") >= 2


def test_forager_replays_a_straight_route():
    world = make_world(**STRAIGHT)
    result = simulate(legacy(world), odometry_options(seed=3, heading_deg=0.0, ticks=4000))
    assert result.outcome.category is Category.FULL
    assert result.direct is not None and len(result.direct.scenes) >= 4
    scouts = pass_frames(result, "scout")
    foragers = pass_frames(result, "forager")
    assert len(scouts) == 1 and len(foragers) == 1
    scout = next(iter(scouts.values()))[["x", "y"]].to_numpy()
    forager = next(iter(foragers.values()))[["x", "y"]].to_numpy()
    # the forager ends on the resource ...
    end = forager[-1]
    assert math.hypot(end[0] - 100, end[1] - 180) <= 2 + 1 + 0.5 + 1
    # ... having stayed close to the scout's path all the way
    gaps = np.min(
        np.hypot(forager[:, None, 0] - scout[None, :, 0], forager[:, None, 1] - scout[None, :, 1]),
        axis=1,
    )
    assert gaps.max() < 6.0
    matched = [
        e.payload["scene"]
        for e in events_of(result, "scene_matched")
        if e.payload["route"] == "direct"
    ]
    assert matched == sorted(matched) and len(matched) >= 3


def test_homing_by_the_reverse_route_reaches_the_base():
    world = make_world(**STRAIGHT)
    result = simulate(legacy(world), odometry_options(seed=5, heading_deg=0.0, ticks=4000))
    assert result.back is not None
    assert result.back.scenes[-1].landmarks[0].objects[0].kind.value == "base"
    homing = pass_frames(result, "homing")
    assert len(homing) == 2
    for frames in homing.values():
        x, y = frames["x"].to_numpy()[-1], frames["y"].to_numpy()[-1]
        assert math.hypot(x - 100, y - 20) <= 3 + 1  # on the base disc
    back_matches = [e for e in events_of(result, "scene_matched") if e.payload["route"] == "back"]
    assert back_matches, "homing should recognise reverse-route scenes on the way"
    assert result.outcome.returned == 2 and result.outcome.not_returned == 0


def test_an_obstacle_on_the_bearing_is_gone_around():
    # the resource is in view from the base, an obstacle sits on the straight line to it
    world = make_world(landmarks=[], obstacles=[(95, 45, 5)], base=(100, 20), resource=(101, 75))
    result = simulate(legacy(world), odometry_options(seed=2, ticks=600, passes=2))
    assert events_of(result, "reached_resource") and events_of(result, "reached_base")
    xy = result.frames[["x", "y"]].to_numpy()
    clearance = np.hypot(xy[:, 0] - 95, xy[:, 1] - 45) - 5
    assert clearance.min() > 1.0 - 1e-9  # the body (radius 1) never overlaps the disc
    assert result.frames["state"].str.contains("go_around_obstacle").any()
    assert result.outcome.category in (Category.FOUND_ONCE, Category.FULL)


def test_positions_never_inside_a_disc_or_outside_the_field():
    world = make_world(**STRAIGHT, obstacles=[(100, 65, 4), (100, 125, 4)])
    result = simulate(legacy(world), odometry_options(seed=9, ticks=3000))
    xy = result.frames[["x", "y"]].to_numpy()
    for lm in world.landmarks:
        d = np.hypot(xy[:, 0] - lm.disc.x, xy[:, 1] - lm.disc.y)
        assert d.min() >= lm.disc.radius_cells + 1 - 1e-9
    for ob in world.obstacles:
        d = np.hypot(xy[:, 0] - ob.x, xy[:, 1] - ob.y)
        assert d.min() >= ob.radius_cells + 1 - 1e-9
    assert xy.min() >= 1 and xy.max() <= 199


def homing_states(result, number):
    frames = result.frames[result.frames["pass"] == number]
    states = frames["state"].str.split("/").str[0]
    return frames[states.str.startswith("homing")], states[states.str.startswith("homing")]


def test_homing_follows_the_reverse_route_not_the_home_vector():
    world = make_world(**STRAIGHT)
    result = simulate(legacy(world), odometry_options(seed=6, ticks=4000))
    homing = [n for n, k in enumerate(result.outcome.pass_kinds, start=1) if k == "homing"]
    assert len(homing) == 2 and result.outcome.returned == 2
    scout = result.frames[result.frames["pass"] == 1]
    for number in homing:
        frames, states = homing_states(result, number)
        # path integration alone (the home vector, the spiral search) is never needed here
        assert not states.isin(["homing_vector", "homing_spiral"]).any()
        assert (states == "homing_go").sum() > 0.4 * len(states)
        start, end = frames["tick"].min(), frames["tick"].max()
        back = [
            e.payload["scene"]
            for e in result.events
            if e.type == "scene_matched" and e.payload["route"] == "back" and start <= e.tick <= end
        ]
        assert back == sorted(back) and len(back) >= 2
        # every landmark is passed on the same side of the field as on the way out: the
        # reverse route mirrors the bypass side along with the view
        for lm in world.landmarks:
            for path in (scout, frames):
                level = path[(path["y"] - lm.disc.y).abs() < 1.0]
                if len(level):
                    west = bool((level["x"] < lm.disc.x).all())
                    assert west == (lm.disc.x > 100), (lm, path["pass"].iloc[0])


def test_home_by_the_route_when_path_integration_is_badly_off():
    animat = AnimatConfig(odometry_bias=0.3, odometry_drift_deg=30.0, odometry_noise=0.1)
    world = make_world(**STRAIGHT, animat=animat)
    result = simulate(legacy(world), odometry_options(seed=6, ticks=4000))
    assert result.outcome.category is Category.FULL
    assert result.outcome.returned == 2
    assert (
        sum(1 for e in result.events if e.type == "scene_matched" and e.payload["route"] == "back")
        >= 4
    )


def test_behaviour_changes_with_the_tables_alone():
    """Without its reverse-route rows the homing automaton goes by the home vector only."""
    automata = profile_automata("odometry", "no-reverse-route")
    assert len(automata["forage"].transitions) < len(ODOMETRY_FORAGE.transitions)
    assert not profile_problems("odometry", "no-reverse-route")
    world = make_world(**STRAIGHT)
    result = simulate(legacy(world), odometry_options(seed=6, ticks=4000), automata=automata)
    assert result.outcome.returned == 2
    assert not [
        e for e in result.events if e.type == "scene_matched" and e.payload["route"] == "back"
    ]
    _, states = homing_states(result, 2)
    assert (states == "homing_vector").any() and not (states == "homing_go").any()


def test_runs_are_deterministic_per_seed():
    world = make_world(**STRAIGHT, obstacles=[(100, 65, 4)])
    first = simulate(legacy(world), odometry_options(seed=11, ticks=1500))
    again = simulate(legacy(world), odometry_options(seed=11, ticks=1500))
    pd.testing.assert_frame_equal(first.frames, again.frames)
    pd.testing.assert_frame_equal(first.sightings, again.sightings)
    assert first.events == again.events and first.outcome == again.outcome
    other = simulate(legacy(world), odometry_options(seed=12, ticks=1500))
    assert not np.array_equal(
        first.frames["compass_deg"].to_numpy()[:100], other.frames["compass_deg"].to_numpy()[:100]
    )


def test_spiral_search_corners():
    # legs N 20, E 20, S 40, W 40, N 60: corners worked out by hand
    corners = [spiral_corner(k, 20.0) for k in range(1, 6)]
    assert corners == [(0, 20), (20, 20), (20, -20), (-20, -20), (-20, 40)]
