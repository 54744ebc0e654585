"""What a replay records (:mod:`routetools.replay.core` follows the route): each tick's
verdict, the scenes recognised, the losses, and the result with its timeline."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import pandas as pd

from routetools.model import EventType, SceneObject

__all__ = [
    "TIMELINE_COLUMNS",
    "Ending",
    "Loss",
    "Observations",
    "Recognition",
    "ReplayResult",
    "TickRecord",
    "Verdict",
]


class Verdict(enum.StrEnum):
    """What a tick of the replay concluded."""

    MATCHED = "matched"
    ADVANCED = "advanced"
    PASSED = "passed"
    SEARCHING = "searching"
    LOST = "lost"
    REACHED_GOAL = "reached_goal"


class Ending(enum.StrEnum):
    """How a replay ended."""

    REACHED_GOAL = "reached_goal"
    LOST = "lost"
    RUN_ENDED = "run_ended"


TIMELINE_COLUMNS: dict[str, str] = {
    "tick": "int64",
    "scene": "int64",
    "score": "float64",
    "next_score": "float64",
    "verdict": "string",
    "reasons": "string",
}
"""Columns of ``timeline.parquet``: ``scene`` is the active scene's index (0-based, into the
route's ``scenes``) after the tick's verdict, ``score`` its match score, ``next_score`` the
score of the scene after it (NaN when there is none or it was not compared)."""


@dataclass(frozen=True, slots=True)
class Observations:
    """A run's observations prepared once for any number of replays.

    Attributes:
        ticks: frame ticks, increasing.
        compass_deg: the compass reading of each frame (NaN when unknown).
        objects: the objects seen at each frame, left to right.
        goal_event_ticks: ticks of ``reached_resource`` / ``reached_base`` events by type.
        source: what the observations came from (the run directory), for messages.
    """

    ticks: tuple[int, ...]
    compass_deg: tuple[float, ...]
    objects: tuple[tuple[SceneObject, ...], ...]
    goal_event_ticks: dict[EventType, tuple[int, ...]]
    source: str = "the run"


@dataclass(frozen=True, slots=True)
class TickRecord:
    """One row of the timeline."""

    tick: int
    scene: int
    score: float
    next_score: float
    verdict: Verdict
    reasons: str


@dataclass(frozen=True, slots=True)
class Recognition:
    """A route scene recognised at a tick."""

    scene: int
    tick: int


@dataclass(frozen=True, slots=True)
class Loss:
    """Where and why the route was lost."""

    scene: int
    tick: int
    why: str


@dataclass(frozen=True, slots=True)
class ReplayResult:
    """The outcome of one replay."""

    scene_count: int
    timeline: tuple[TickRecord, ...]
    recognised: tuple[Recognition, ...]
    ending: Ending
    goal_tick: int | None
    goal_how: str | None
    losses: tuple[Loss, ...] = ()
    followed: bool = False
    """The goal was reached after the route's last non-goal scene was recognised, with no
    loss after that (see :func:`routetools.replay.core.route_followed`)."""

    @property
    def lost(self) -> Loss | None:
        """The first loss (where the route was lost), ``None`` if it never was."""
        return self.losses[0] if self.losses else None

    @property
    def reached_goal(self) -> bool:
        """Whether the log reached the route's goal (however it got there: the route may
        have been lost on the way; :attr:`followed` says whether the route led there)."""
        return self.ending is Ending.REACHED_GOAL

    @property
    def scenes_recognised(self) -> int:
        """How many route scenes were recognised."""
        return len(self.recognised)

    def timeline_frame(self) -> pd.DataFrame:
        """The timeline as a table with :data:`TIMELINE_COLUMNS`."""
        rows = self.timeline
        return pd.DataFrame(
            {
                "tick": pd.Series([r.tick for r in rows], dtype="int64"),
                "scene": pd.Series([r.scene for r in rows], dtype="int64"),
                "score": pd.Series([r.score for r in rows], dtype="float64"),
                "next_score": pd.Series([r.next_score for r in rows], dtype="float64"),
                "verdict": pd.Series([r.verdict.value for r in rows], dtype="string"),
                "reasons": pd.Series([r.reasons for r in rows], dtype="string"),
            }
        )
