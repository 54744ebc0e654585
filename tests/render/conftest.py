"""A one-landmark world and a straight walk for the renderer tests."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from routetools.model.run import Run

WORLD = {
    "format": "routetools.world",
    "version": 1,
    "name": "render-conftest",
    "size": [100, 100],
    "base": {"x": 5, "y": 5, "radius": 2},
    "resource": {"x": 95, "y": 95, "radius": 2},
    "landmarks": [
        {"id": 4, "x": 50, "y": 80, "radius": 2},
        {"id": "blue", "x": 10, "y": 90, "radius": 2},
    ],
    "obstacles": [],
    "animat": {"fov_deg": 120, "range": 60},
}


def make_run(n: int = 5) -> Run:
    """Walking north towards landmark 4, which is straight ahead (x = 50)."""
    t = np.arange(n)
    frames = pd.DataFrame(
        {
            "tick": t,
            "t_ns": 5_000_000_000 + t * 100_000_000,
            "compass_deg": 3.0 + t,
            "x": np.full(n, 50.0),
            "y": 40.0 + 2.0 * t,
            "yaw_deg": np.zeros(n),
        }
    )
    sightings = pd.DataFrame(
        {
            "tick": t,
            "id": ["4"] * n,
            "kind": ["landmark"] * n,
            "left_dir_deg": -2.0,
            "left_dist": 40.0 - 2 * t,
            "center_dir_deg": 0.0,
            "center_dist": 40.0 - 2 * t,
            "right_dir_deg": 2.0,
            "right_dist": 40.0 - 2 * t,
        }
    )
    meta = {
        "format": "routetools.run",
        "version": 1,
        "source": {"kind": "sim"},
        "tick_s": 0.1,
        "cell_m": 0.1,
        "world": WORLD,
    }
    return Run(meta=meta, frames=frames, sightings=sightings)


@pytest.fixture
def walk_run() -> Run:
    """Five frames walking straight at a marker."""
    return make_run()
