"""Outbound legs: where a route starts (the last departure from the base) and ends (the
first arrival at the resource), worked out by hand on frames laid out tick by tick."""

from __future__ import annotations

import numpy as np
import pytest

from routetools.errors import SceneError
from routetools.scene import default_scene_config
from routetools.scene.legs import Leg, outbound_legs, route_leg
from tests.factories.runs import frames_table, hand_run, sighting

CONFIG = default_scene_config()  # Delta = 8 cells, lost_sight_ticks = 40


def run_of(n: int, resource: dict[int, float], base: dict[int, float], compass=None, **columns):
    """``n`` frames (one a tick, heading north unless ``compass`` is given); the resource
    and the base seen at the given ticks at the given distances, straight ahead."""
    rows = [sighting(t, "resource", "resource", 0.0, d) for t, d in resource.items()]
    rows += [sighting(t, "base", "base", 0.0, d) for t, d in base.items()]
    headings = np.zeros(n) if compass is None else np.asarray(compass, dtype=float)
    return hand_run(frames_table(range(n), headings, **columns), rows)


def test_a_recording_ends_at_the_first_arrival_and_starts_at_the_base() -> None:
    # the resource comes into view at tick 50 at 30 cells, nearer each tick by 1 cell: it is
    # within Delta (8) from tick 72 on; the robot stays there, then goes home
    resource = {t: 30.0 - (t - 50) for t in range(50, 76)} | {t: 5.0 for t in range(76, 90)}
    run = run_of(200, resource, {0: 0.0})
    assert route_leg(run, CONFIG) == Leg(0, 72, None, True)


def test_a_restart_starts_at_the_last_departure_from_the_base() -> None:
    # searched ticks 0-99, back at the base ticks 100-130 (seen at 3 cells, within half
    # of Delta, with a gap of 20 ticks while it turns: one stay), set out again from tick
    # 130 (its last frame there), arrived at tick 180
    base = {0: 0.0, **{t: 3.0 for t in range(100, 106)}, **{t: 3.0 for t in range(126, 131)}}
    resource = {t: 20.0 - (t - 168) for t in range(168, 185)}  # within 8 from tick 180
    run = run_of(260, resource, base)
    assert route_leg(run, CONFIG) == Leg(130, 180, None, True)


def test_positions_near_the_start_count_as_the_base() -> None:
    # no base in view; the robot comes back within half of Delta of where it started at
    # ticks 100-110 (2 cells), turns there from west (270) through north to east (90),
    # 18 degrees a tick, 180 in all, and sets out again from tick 110
    x = [0.0] * 5 + [20.0] * 95 + [2.0] * 11 + [30.0] * 89
    compass = [270.0] * 100 + [(270.0 + 18.0 * k) % 360 for k in range(11)] + [90.0] * 89
    resource = {t: 20.0 - (t - 168) for t in range(168, 185)}
    run = run_of(200, resource, {}, compass, x=x, y=[0.0] * 200)
    assert route_leg(run, CONFIG) == Leg(110, 180, None, True)


def test_driving_over_the_start_on_the_way_is_no_return() -> None:
    # the same positions, but the robot keeps its heading over the start at ticks 100-110
    # (it turns by 50 degrees there, less than RESTART_TURN_DEG = 60): one leg from tick 0
    x = [0.0] * 5 + [20.0] * 95 + [2.0] * 11 + [30.0] * 89
    compass = [0.0] * 100 + [5.0 * k for k in range(11)] + [50.0] * 89
    resource = {t: 20.0 - (t - 168) for t in range(168, 185)}
    run = run_of(200, resource, {}, compass, x=x, y=[0.0] * 200)
    assert route_leg(run, CONFIG) == Leg(0, 180, None, True)


def test_every_leg_that_reaches_the_resource() -> None:
    # out 0-72, back at the base 150-160 (sets out at 160), out again, arrived at 230; a
    # re-arrival at tick 240 (flicker) without a base visit in between is no leg
    resource = {t: 30.0 - (t - 50) for t in range(50, 80)}
    resource |= {t: 30.0 - (t - 208) for t in range(208, 235)} | {240: 6.0}
    base = {0: 0.0, **{t: 2.0 for t in range(150, 161)}}
    legs = outbound_legs(run_of(300, resource, base), CONFIG)
    assert legs == [Leg(0, 72, None, True), Leg(160, 230, None, True)]


def test_a_search_passing_by_the_base_is_no_return() -> None:
    # the base seen at 5 cells (within Delta, beyond half of it) at ticks 60-70
    resource = {t: 20.0 - (t - 168) for t in range(168, 185)}
    run = run_of(200, resource, {0: 0.0, **{t: 5.0 for t in range(60, 71)}})
    assert route_leg(run, CONFIG) == Leg(0, 180, None, True)


def test_without_an_arrival_up_to_the_first_return_to_the_base() -> None:
    run = run_of(200, {}, {0: 0.0, 150: 4.0})
    assert route_leg(run, CONFIG) == Leg(0, 150, None, False)


def test_passes_by_default_the_first_that_reaches_the_resource() -> None:
    # pass 1 (0-99) a failed search, pass 2 (100-149) home, pass 3 (150-249) sets out from
    # the base (seen at 3 cells at tick 150) and arrives at tick 200, pass 4 (250-299)
    # starts at the resource (within Delta) and goes home; pass 2 passes by the resource
    # (at 6 cells at tick 120): a way home, not an outbound leg
    passes = [1] * 100 + [2] * 50 + [3] * 100 + [4] * 50
    resource = {t: 20.0 - (t - 188) for t in range(188, 205)} | {250: 3.0, 251: 4.0}
    resource |= {119: 9.0, 120: 6.0, 121: 9.0}
    run = run_of(300, resource, {0: 0.0, 150: 3.0}, **{"pass": passes})
    assert route_leg(run, CONFIG) == Leg(150, 200, 3, True)
    assert outbound_legs(run, CONFIG) == [Leg(150, 200, 3, True)]
    assert route_leg(run, CONFIG, pass_number=1) == Leg(0, 99, 1, False)
    with pytest.raises(SceneError, match="is not a pass of the run; its passes are 1, 2, 3, 4"):
        route_leg(run, CONFIG, pass_number=5)
    with pytest.raises(SceneError, match="has no 'pass' column"):
        route_leg(run_of(10, {}, {}), CONFIG, pass_number=1)


def test_events_give_the_arrivals_of_a_simulated_run() -> None:
    frames = frames_table(range(200), np.zeros(200))
    events = [
        {"tick": 40, "type": "reached_base"},
        {"tick": 120, "type": "reached_resource"},
        {"tick": 180, "type": "reached_base"},
    ]
    run = hand_run(frames, [sighting(60, "resource", "resource", 0.0, 3.0)], events)
    assert route_leg(run, CONFIG) == Leg(40, 120, None, True)
