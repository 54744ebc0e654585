"""Objects placed on the map from pose + sightings, worked by hand."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from routetools.model.run import Run
from routetools.report.runplots import estimated_objects


def test_place_and_radius_of_a_disc_seen_from_two_poses():
    # A disc of radius 3 at (20, 0). From (0, 0) facing east (yaw 90) it is dead ahead at 20
    # cells, its edges at -/+ asin(3/20); from (20, -10) facing north it is ahead at 10,
    # edges at -/+ asin(3/10). Both sightings put it at (20, 0) with radius 3.
    half_far = math.degrees(math.asin(3 / 20))
    half_near = math.degrees(math.asin(3 / 10))
    frames = pd.DataFrame(
        {
            "tick": [0, 1],
            "t_ns": [0, 100],
            "compass_deg": [90.0, 0.0],
            "x": [0.0, 20.0],
            "y": [0.0, -10.0],
            "yaw_deg": [90.0, 0.0],
        }
    )
    sightings = pd.DataFrame(
        {
            "tick": [0, 1],
            "id": ["7", "7"],
            "kind": ["landmark", "landmark"],
            "left_dir_deg": [-half_far, -half_near],
            "left_dist": [20.0, 10.0],
            "center_dir_deg": [0.0, 0.0],
            "center_dist": [20.0, 10.0],
            "right_dir_deg": [half_far, half_near],
            "right_dist": [20.0, 10.0],
        }
    )
    run = Run(meta={"tick_s": 0.1, "cell_m": 0.1}, frames=frames, sightings=sightings)
    x, y, radius = estimated_objects(run)["7"]
    assert x == pytest.approx(20.0, abs=1e-9)
    assert y == pytest.approx(0.0, abs=1e-9)
    assert radius == pytest.approx(3.0, abs=1e-9)


def test_radius_is_at_least_one_cell_and_needs_the_pose():
    frames = pd.DataFrame(
        {"tick": [0], "t_ns": [0], "compass_deg": [0.0], "x": [0.0], "y": [0.0], "yaw_deg": [0.0]}
    )
    sightings = pd.DataFrame(
        {
            "tick": [0],
            "id": ["resource"],
            "kind": ["resource"],
            "left_dir_deg": [0.0],
            "left_dist": [5.0],
            "center_dir_deg": [0.0],
            "center_dist": [5.0],
            "right_dir_deg": [0.0],
            "right_dist": [5.0],
        }
    )
    run = Run(meta={}, frames=frames, sightings=sightings)
    assert estimated_objects(run)["resource"] == pytest.approx((0.0, 5.0, 1.0))
    assert (
        estimated_objects(
            Run(meta={}, frames=frames.drop(columns=["yaw_deg"]), sightings=sightings)
        )
        == {}
    )
