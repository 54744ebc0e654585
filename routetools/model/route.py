"""Records of a route: scenes of landmarks made of objects seen with edge geometry.

Conventions (binding, see ``method.md``): ``dir_deg`` is a bearing relative to the
animat's heading, positive clockwise, in [-180, 180); distances are in cells; headings and
compass readings are in [0, 360), clockwise from north; ticks are integers. Landmarks of a
scene, and objects of a landmark, are ordered left to right (increasing ``dir_deg``).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

ObjectId = int | str


class RouteKind(enum.StrEnum):
    """Whether a route was memorised going out or computed to come back."""

    DIRECT = "direct"
    REVERSE = "reverse"


class Goal(enum.StrEnum):
    """What the last scene of a route leads to."""

    RESOURCE = "resource"
    BASE = "base"


class ObjectKind(enum.StrEnum):
    """What an observed object is."""

    LANDMARK = "landmark"
    RESOURCE = "resource"
    BASE = "base"


class Bypass(enum.StrEnum):
    """How the reference landmark of a scene is gone around.

    ``LEFT`` means the animat passes the landmark's left side, keeping it on its right.
    ``NONE`` means the reference is the goal object itself (resource or base).
    """

    LEFT = "left"
    RIGHT = "right"
    NONE = "none"

    @classmethod
    def of_bearing(cls, dir_deg: float) -> Bypass:
        """The side a landmark at bearing ``dir_deg`` (degrees, + to the right of where the
        animat goes) is gone around on: on the right, kept on the animat's right, it passes
        the landmark's left side (``LEFT``); else ``RIGHT``."""
        return cls.LEFT if dir_deg >= 0 else cls.RIGHT

    def mirrored(self) -> Bypass:
        """The side as seen in the mirrored (reverse) view."""
        if self is Bypass.LEFT:
            return Bypass.RIGHT
        if self is Bypass.RIGHT:
            return Bypass.LEFT
        return self


def wrap_dir_deg(value: float) -> float:
    """Wrap a relative bearing into [-180, 180) (values already in range are kept exactly)."""
    if -180.0 <= value < 180.0:
        return value + 0.0  # + 0.0 turns -0.0 into 0.0
    wrapped = math.fmod(value + 180.0, 360.0)
    if wrapped < 0:
        wrapped += 360.0
    result = wrapped - 180.0 + 0.0
    return -180.0 if result >= 180.0 else result


def wrap_heading_deg(value: float) -> float:
    """Wrap a heading or compass reading into [0, 360)."""
    if 0.0 <= value < 360.0:
        return value + 0.0
    wrapped = math.fmod(value, 360.0)
    if wrapped < 0:
        wrapped += 360.0
    return 0.0 if wrapped >= 360.0 else wrapped + 0.0


@dataclass(frozen=True, slots=True)
class Edge:
    """Bearing (relative to the heading, clockwise positive) and distance of one point."""

    dir_deg: float
    dist_cells: float

    def mirrored(self) -> Edge:
        """The same point seen in the left-right mirrored view."""
        return Edge(wrap_dir_deg(-self.dir_deg), self.dist_cells)


@dataclass(frozen=True, slots=True)
class SceneObject:
    """One object seen, with its left edge, centre and right edge.

    The three edges are all ``None`` only for the base object of a base scene.
    """

    id: ObjectId
    kind: ObjectKind
    left: Edge | None
    center: Edge | None
    right: Edge | None

    @property
    def has_geometry(self) -> bool:
        """Whether the object carries edge geometry."""
        return self.center is not None

    def mirrored(self) -> SceneObject:
        """Mirror the view: new left = old right negated, and so on."""
        return SceneObject(
            id=self.id,
            kind=self.kind,
            left=self.right.mirrored() if self.right is not None else None,
            center=self.center.mirrored() if self.center is not None else None,
            right=self.left.mirrored() if self.left is not None else None,
        )


@dataclass(frozen=True, slots=True)
class Landmark:
    """One object or a compact group of objects; ``bypass`` is set on the reference only."""

    objects: tuple[SceneObject, ...]
    bypass: Bypass | None = None

    @property
    def is_reference(self) -> bool:
        """Whether this landmark is the scene's reference landmark."""
        return self.bypass is not None


@dataclass(frozen=True, slots=True)
class Scene:
    """What was seen at the start of one straight segment, and how the segment went."""

    t_start_tick: int
    t_end_tick: int
    heading_deg: float
    compass_deg: float
    landmarks: tuple[Landmark, ...]

    @property
    def period_ticks(self) -> int:
        """Length of the segment in ticks."""
        return self.t_end_tick - self.t_start_tick

    @property
    def reference_index(self) -> int:
        """Index of the reference landmark (exactly one exists in a valid scene)."""
        for index, landmark in enumerate(self.landmarks):
            if landmark.is_reference:
                return index
        raise ValueError("scene has no reference landmark")

    @property
    def reference(self) -> Landmark:
        """The reference landmark."""
        return self.landmarks[self.reference_index]


@dataclass(frozen=True, slots=True)
class Route:
    """A route: a sequence of scenes, one per straight segment.

    ``meta`` is free-form provenance (source, tick_s, cell_m, scales used...); treat it as
    read-only, functions that derive a route build a new dict.
    """

    kind: RouteKind
    goal: Goal
    scenes: tuple[Scene, ...]
    meta: dict[str, Any] = field(default_factory=dict)
