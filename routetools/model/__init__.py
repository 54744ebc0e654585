"""The pure data model every stage builds on (no I/O here)."""

from routetools.model.route import (
    Bypass,
    Edge,
    Goal,
    Landmark,
    ObjectId,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
    wrap_dir_deg,
    wrap_heading_deg,
)
from routetools.model.run import (
    EVENT_TYPES,
    FRAME_COLUMNS,
    FRAME_OPTIONAL_COLUMNS,
    RUN_FORMAT,
    RUN_VERSION,
    SIGHTING_COLUMNS,
    Run,
    empty_sightings,
)

__all__ = [
    "EVENT_TYPES",
    "FRAME_COLUMNS",
    "FRAME_OPTIONAL_COLUMNS",
    "RUN_FORMAT",
    "RUN_VERSION",
    "SIGHTING_COLUMNS",
    "Bypass",
    "Edge",
    "Goal",
    "Landmark",
    "ObjectId",
    "ObjectKind",
    "Route",
    "RouteKind",
    "Run",
    "Scene",
    "SceneObject",
    "empty_sightings",
    "wrap_dir_deg",
    "wrap_heading_deg",
]
