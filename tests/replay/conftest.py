"""Fixtures of the replay tests (defined in tests/factories/replay.py)."""

from tests.factories.replay import (  # noqa: F401
    build_following,
    build_run,
    one_sighting,
    sample_route,
    scene_sightings,
    sim,
)
