"""Objects placed on the map from pose + sightings, worked by hand."""

from __future__ import annotations

import math

import pytest

from routetools.report.mapobjects import estimated_objects
from tests.factories.runs import frames_table, hand_run, sighting


def test_place_and_radius_of_a_disc_seen_from_two_poses():
    # A disc of radius 3 at (20, 0). From (0, 0) facing east (yaw 90) it is dead ahead at 20
    # cells, its edges at -/+ asin(3/20); from (20, -10) facing north it is ahead at 10,
    # edges at -/+ asin(3/10). Both sightings put it at (20, 0) with radius 3.
    half_far = math.degrees(math.asin(3 / 20))
    half_near = math.degrees(math.asin(3 / 10))
    frames = frames_table([0, 1], [90.0, 0.0], x=[0.0, 20.0], y=[0.0, -10.0], yaw_deg=[90.0, 0.0])
    sightings = [
        sighting(0, 7, "landmark", 0.0, 20.0, edge_deg=half_far, edge_dist=0.0),
        sighting(1, 7, "landmark", 0.0, 10.0, edge_deg=half_near, edge_dist=0.0),
    ]
    run = hand_run(frames, sightings)
    x, y, radius = estimated_objects(run)["7"]
    assert x == pytest.approx(20.0, abs=1e-9)
    assert y == pytest.approx(0.0, abs=1e-9)
    assert radius == pytest.approx(3.0, abs=1e-9)


def test_radius_is_at_least_one_cell_and_needs_the_pose():
    frames = frames_table([0], [0.0], x=[0.0], y=[0.0], yaw_deg=[0.0])
    sightings = [sighting(0, "resource", "resource", 0.0, 5.0, edge_deg=0.0, edge_dist=0.0)]
    assert estimated_objects(hand_run(frames, sightings))["resource"] == pytest.approx(
        (0.0, 5.0, 1.0)
    )
    assert estimated_objects(hand_run(frames.drop(columns=["yaw_deg"]), sightings)) == {}
