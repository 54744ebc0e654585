"""What the animat senses at one tick, and the queries both controllers ask of it.

:class:`Percept` is the whole of a tick's sensor readings: the compass, the locator's
sightings (id, kind, bearings and distances of the left edge, centre and right edge), the
range finder, contact with the base or the resource, and the bump sensor. The odometer is
not part of it: only the ``odometry`` profile's controller is given odometer readings, by a
separate call.

:class:`View` answers questions about one percept (the landmarks grouped as the scene
module groups them, where a goal object is, whether a memorised scene matches) and caches
the answers until the next tick, so that a condition and the action that follows it see the
same result without either of them storing anything.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from routetools.model import Edge, Landmark, ObjectKind, Route, SceneObject
from routetools.scene import (
    MatchResult,
    SceneConfig,
    group_landmarks,
    landmark_bearing,
    match_scene,
)
from routetools.sim.geometry import EMPTY_SEEN, DiscKind, Field, Seen

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Percept:
    """What the sensors report at one tick."""

    compass_deg: float
    seen: Seen
    free_ahead_cells: float
    block_dir_deg: float
    at_base: bool
    at_resource: bool
    blocked: bool


START_PERCEPT = Percept(0.0, EMPTY_SEEN, 99.0, 0.0, True, False, False)
"""The percept before the first tick: standing on the base, nothing seen."""


@dataclass(frozen=True, slots=True)
class Sighting:
    """Where one seen object (or landmark) is in the view: centre bearing, distance, size."""

    dir_deg: float
    dist_cells: float
    radius_cells: float


def landmark_extent(landmark: Landmark) -> Sighting | None:
    """Centre bearing, nearest centre distance (the scene module's
    :func:`~routetools.scene.landmark_bearing`) and apparent radius of a seen landmark.

    The radius is what the angular width from the leftmost to the rightmost edge subtends
    at that distance: ``dist * sin(width / 2)``. ``None`` for a landmark without geometry.
    """
    where = landmark_bearing(landmark)
    if where is None:
        return None
    centre, dist = where.dir_deg, where.dist_cells
    objects = [o for o in landmark.objects if o.center is not None]
    left = min((o.left.dir_deg for o in objects if o.left is not None), default=centre)
    right = max((o.right.dir_deg for o in objects if o.right is not None), default=centre)
    radius = dist * math.sin(math.radians(min(179.0, abs(right - left)) / 2.0))
    return Sighting(centre, dist, radius)


class View:
    """One tick's percept with cached queries (cleared by :meth:`update`)."""

    __slots__ = ("_cache", "config", "field", "percept")

    def __init__(self, field_: Field, config: SceneConfig) -> None:
        self.field = field_
        self.config = config
        self.percept = START_PERCEPT
        self._cache: dict[object, object] = {}

    def update(self, percept: Percept) -> None:
        """Take the next tick's percept; forget every cached answer."""
        self.percept = percept
        self._cache.clear()

    def cached(self, key: object, compute: Callable[[], T]) -> T:
        """``compute()`` once per tick for ``key``; later calls in the tick get its answer."""
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]  # type: ignore[return-value]  # each key holds its compute's type

    def kind_index(self, kind: DiscKind) -> int:
        """Index (into the sightings) of the first seen object of ``kind``, or -1."""

        def compute() -> int:
            kinds = self.field.kinds[self.percept.seen.index.astype(int)]
            hits = np.flatnonzero(kinds == kind)
            return int(hits[0]) if hits.size else -1

        return self.cached(("kind", int(kind)), compute)

    def sighting_of(self, kind: DiscKind) -> Sighting | None:
        """Where the first seen object of ``kind`` is, or ``None`` when none is in view."""
        k = self.kind_index(kind)
        if k < 0:
            return None
        seen = self.percept.seen
        half = math.radians(abs(float(seen.right_dir[k] - seen.left_dir[k])) / 2.0)
        dist = float(seen.center_dist[k])
        return Sighting(float(seen.center_dir[k]), dist, dist * math.sin(half))

    def observed(self) -> tuple[Landmark, ...]:
        """The landmarks (and the resource) seen now, grouped by the scene module."""

        def compute() -> tuple[Landmark, ...]:
            seen = self.percept.seen
            objects = []
            for k in range(len(seen)):
                index = int(seen.index[k])
                kind = self.field.kinds[index]
                if kind == DiscKind.BASE:
                    continue
                objects.append(
                    SceneObject(
                        id=seen.id_of(k, self.field),
                        kind=(
                            ObjectKind.RESOURCE
                            if kind == DiscKind.RESOURCE
                            else ObjectKind.LANDMARK
                        ),
                        left=Edge(float(seen.left_dir[k]), float(seen.left_dist[k])),
                        center=Edge(float(seen.center_dir[k]), float(seen.center_dist[k])),
                        right=Edge(float(seen.right_dir[k]), float(seen.right_dist[k])),
                    )
                )
            return group_landmarks(objects, self.config)

        return self.cached("observed", compute)

    def match(self, route: Route, index: int) -> MatchResult | None:
        """The matcher's verdict on scene ``index`` of ``route`` against the view, when it
        matched; ``None`` when it did not, nothing is in view or there is no such scene."""

        def compute() -> MatchResult | None:
            observed = self.observed()
            if not observed or not 0 <= index < len(route.scenes):
                return None
            verdict = match_scene(
                route.scenes[index], observed, self.percept.compass_deg, self.config, explain=False
            )
            return verdict if verdict.matched else None

        return self.cached(("match", id(route), index), compute)
