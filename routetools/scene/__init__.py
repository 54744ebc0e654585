"""Scenes: ordinal scales, landmarks from objects, route building, scene matching.

The names below are the stable API that the simulator, ingest and replay call;
:func:`routetools.scene.build.build_route` builds a direct route from a run.
"""

from typing import TYPE_CHECKING

from routetools._lazy import exports, lazy_module
from routetools.scene.config import (
    DIRECTION_CATEGORIES,
    DISTANCE_CATEGORIES,
    SceneConfig,
    cells_to_metres,
    config_to_dict,
    config_with_overrides,
    default_scene_config,
    load_scene_config,
    metres_to_cells,
    parse_set_options,
    seconds_to_ticks,
    ticks_to_seconds,
)

# imported here, not on first use: the function `observe` shares its module's name, which
# an import of the module would otherwise bind on this package in the function's place
from routetools.scene.observe import (
    group_landmarks,
    landmark_bearing,
    landmark_label,
    object_distance_cells,
    objects_by_tick,
    objects_from_sightings,
    observe,
    parse_object_id,
)

# the matcher and the builder (numpy) are imported on first use: `scene show` needs neither
_EXPORTS = exports(
    {
        "routetools.scene.match": ["MatchResult", "match_scene"],
        "routetools.scene.reference": ["choose_reference"],
        "routetools.scene.build": ["build_route"],
    }
)

if TYPE_CHECKING:
    from routetools.scene.build import build_route
    from routetools.scene.match import MatchResult, match_scene
    from routetools.scene.reference import choose_reference

__all__ = [
    "DIRECTION_CATEGORIES",
    "DISTANCE_CATEGORIES",
    "MatchResult",
    "SceneConfig",
    "build_route",
    "cells_to_metres",
    "choose_reference",
    "config_to_dict",
    "config_with_overrides",
    "default_scene_config",
    "group_landmarks",
    "landmark_bearing",
    "landmark_label",
    "load_scene_config",
    "match_scene",
    "metres_to_cells",
    "object_distance_cells",
    "objects_by_tick",
    "objects_from_sightings",
    "observe",
    "parse_object_id",
    "parse_set_options",
    "seconds_to_ticks",
    "ticks_to_seconds",
]

__getattr__, __dir__ = lazy_module(__name__, _EXPORTS)
