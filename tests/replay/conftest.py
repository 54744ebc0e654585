"""Fixtures of the replay tests (defined in tests/factories/)."""

from tests.factories.replay import (  # noqa: F401
    build_following,
    build_run,
    one_sighting,
    sample_route,
    scene_sightings,
)
from tests.factories.simdata import sim  # noqa: F401
