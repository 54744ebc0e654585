"""Direct route -> reverse route (the paper's algorithm)."""

from routetools.reverse.core import (
    BASE_OBJECT,
    DEFAULT_MIN_PERIOD_TICKS,
    mirror_landmark,
    mirror_landmarks,
    reverse_route,
)

__all__ = [
    "BASE_OBJECT",
    "DEFAULT_MIN_PERIOD_TICKS",
    "mirror_landmark",
    "mirror_landmarks",
    "reverse_route",
]
