"""The pure data model every stage builds on (no I/O here).

Names are imported on first use: ``Route`` and the scene records do not import pandas;
``Run`` and the run columns do.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from routetools._lazy import exports, lazy_module

if TYPE_CHECKING:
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
        FRAME_COLUMNS,
        FRAME_OPTIONAL_COLUMNS,
        RUN_FORMAT,
        RUN_VERSION,
        SIGHTING_COLUMNS,
        Event,
        EventType,
        Run,
        empty_sightings,
    )
    from routetools.model.world import AnimatConfig, Disc, World, WorldLandmark

_EXPORTS = exports(
    {
        "routetools.model.route": (
            "Bypass",
            "Edge",
            "Goal",
            "Landmark",
            "ObjectId",
            "ObjectKind",
            "Route",
            "RouteKind",
            "Scene",
            "SceneObject",
            "wrap_dir_deg",
            "wrap_heading_deg",
        ),
        "routetools.model.run": (
            "FRAME_COLUMNS",
            "FRAME_OPTIONAL_COLUMNS",
            "RUN_FORMAT",
            "RUN_VERSION",
            "SIGHTING_COLUMNS",
            "Event",
            "EventType",
            "Run",
            "empty_sightings",
        ),
        "routetools.model.world": ("AnimatConfig", "Disc", "World", "WorldLandmark"),
    }
)

__all__ = [
    "FRAME_COLUMNS",
    "FRAME_OPTIONAL_COLUMNS",
    "RUN_FORMAT",
    "RUN_VERSION",
    "SIGHTING_COLUMNS",
    "AnimatConfig",
    "Bypass",
    "Disc",
    "Edge",
    "Event",
    "EventType",
    "Goal",
    "Landmark",
    "ObjectId",
    "ObjectKind",
    "Route",
    "RouteKind",
    "Run",
    "Scene",
    "SceneObject",
    "World",
    "WorldLandmark",
    "empty_sightings",
    "wrap_dir_deg",
    "wrap_heading_deg",
]

__getattr__, __dir__ = lazy_module(__name__, _EXPORTS)
