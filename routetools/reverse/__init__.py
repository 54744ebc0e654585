"""Direct route -> reverse route (the paper's algorithm)."""

from routetools.reverse.core import (
    BASE_OBJECT,
    DEFAULT_MIN_PERIOD_TICKS,
    landmark_point,
    mirror_landmark,
    mirror_landmarks,
    predicted_landmarks,
    reverse_route,
    reverse_sources,
    route_positions,
)
from routetools.reverse.method import (
    DEFAULT_SPEED_CELLS_PER_TICK,
    Method,
    Mirror,
    Predicted,
    ReverseMethod,
    method_named,
)

__all__ = [
    "BASE_OBJECT",
    "DEFAULT_MIN_PERIOD_TICKS",
    "DEFAULT_SPEED_CELLS_PER_TICK",
    "Method",
    "Mirror",
    "Predicted",
    "ReverseMethod",
    "landmark_point",
    "method_named",
    "mirror_landmark",
    "mirror_landmarks",
    "predicted_landmarks",
    "reverse_route",
    "reverse_sources",
    "route_positions",
]
