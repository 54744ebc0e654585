"""A one-landmark world and a straight walk for the renderer tests."""

from __future__ import annotations

import numpy as np
import pytest

from routetools.model.run import Run
from tests.factories.runs import ANIMAT, frames_table, hand_run, sighting, world_doc

WORLD = world_doc([(4, 50, 80, 2), ("blue", 10, 90, 2)], animat=ANIMAT)


def make_run(n: int = 5) -> Run:
    """Walking north towards landmark 4, which is straight ahead (x = 50)."""
    t = np.arange(n)
    frames = frames_table(
        t, 3.0 + t, t0_ns=5_000_000_000, x=np.full(n, 50.0), y=40.0 + 2.0 * t, yaw_deg=np.zeros(n)
    )
    sightings = [
        sighting(tick, 4, "landmark", 0.0, 40.0 - 2 * tick, edge_deg=2.0, edge_dist=0.0)
        for tick in t.tolist()
    ]
    return hand_run(frames, sightings, source="sim", world=WORLD)


@pytest.fixture
def walk_run() -> Run:
    """Five frames walking straight at a marker."""
    return make_run()
