"""How a run is cut into scenes (:class:`Segmentation`), and the record of the reference
each scene of a built route was given (:class:`ReferenceRecord`, ``meta.references``)."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from routetools.errors import Param, SceneError
from routetools.model import Bypass, ObjectId

__all__ = [
    "DEFAULT_SEGMENTATION",
    "SEGMENTATIONS",
    "ReferenceRecord",
    "Segmentation",
    "check_segmentation",
]


class Segmentation(enum.StrEnum):
    """How ``scene build`` finds a run's segments (``meta.segmentation`` of the route).

    The run's ``scene_memorised`` events give the segments when there are any
    (``events``, recorded, never asked for); without them the segmentation asked for:
    the scout's own rules replayed on the frames (``scout``), a landmark gone around
    (``passing``), a change of course (``heading``), or both of the last two (``both``).
    """

    HEADING = "heading"
    PASSING = "passing"
    BOTH = "both"
    SCOUT = "scout"
    EVENTS = "events"


SEGMENTATIONS = (
    Segmentation.HEADING,
    Segmentation.PASSING,
    Segmentation.BOTH,
    Segmentation.SCOUT,
)
"""The ways ``scene build`` segments a run without ``scene_memorised`` events."""

DEFAULT_SEGMENTATION = Segmentation.SCOUT


def check_segmentation(segmentation: str) -> Segmentation:
    """``segmentation`` (a :class:`Segmentation` or its value) as a :class:`Segmentation`;
    :class:`SceneError` unless it is one of :data:`SEGMENTATIONS`."""
    if segmentation not in SEGMENTATIONS:
        raise SceneError(
            Param("segmentation"),
            f" must be one of {', '.join(SEGMENTATIONS)}, got {segmentation!r}.",
        )
    return Segmentation(segmentation)


class ReferenceRule(enum.StrEnum):
    """The rule that chose a built scene's reference (``meta.references[].rule``)."""

    GOAL = "goal"
    """The goal's scene: the resource is the reference."""
    CLOSEST = "closest"
    """The landmark the robot came closest to (a track, or the run's nearest approach)."""
    PASSED = "passed"
    """The landmark that left the view at the side after it was approached."""
    APPROACHED = "approached"
    """The landmark that was approached by at least Delta."""
    CHOOSE_REFERENCE = "choose_reference"
    """The scout's choice of a reference in view (method.md)."""
    FIRST = "first"
    """No rule chose one: the first landmark in view."""


@dataclass(frozen=True, slots=True)
class ReferenceRecord:
    """The reference a built route's scene was given: the scene's index, the rule that
    chose it, the reference's object ids and its bypass side."""

    scene: int
    rule: ReferenceRule
    ids: tuple[ObjectId, ...]
    bypass: Bypass

    def to_dict(self) -> dict[str, Any]:
        """The record as the route's ``meta.references`` holds it."""
        return {
            "scene": self.scene,
            "rule": self.rule.value,
            "ids": list(self.ids),
            "bypass": self.bypass.value,
        }
