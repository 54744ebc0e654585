"""The replay directory (``routetools.replay``, version 1): writing and reading it back.

A replay directory holds ``timeline.parquet`` (one row per replayed tick),
``outcome.json`` (the verdicts, the route replayed, the run and every setting) and the
replayed ``route.json``. :func:`write_replay_dir` writes it atomically;
:func:`read_replay_dir` validates ``outcome.json`` against :data:`OUTCOME_SPEC` and returns
it as a :class:`ReplayOutcome`, with the timeline.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.errors import ReplayError, RouteToolsError, ValidationError
from routetools.io.files import atomic_directory, dump_json, parse_json, read_text
from routetools.io.routefile import dumps_route
from routetools.io.spec import (
    Array,
    Boolean,
    Const,
    Field,
    FreeObject,
    Integer,
    Nullable,
    Object,
    String,
)
from routetools.model import Goal, Route, RouteKind

if TYPE_CHECKING:
    import pandas as pd

REPLAY_FORMAT = "routetools.replay"
REPLAY_VERSION = 1
TIMELINE_FILE = "timeline.parquet"
OUTCOME_FILE = "outcome.json"
ROUTE_FILE = "route.json"
TIMELINE_NEEDS = ("tick", "scene", "score", "verdict")
"""The timeline columns a reader relies on."""

ENDINGS = ("reached_goal", "lost", "run_ended")

_TICK = Integer(minimum=0)
SCENE_TICK_SPEC = Object({"scene": Field(Integer(minimum=0)), "tick": Field(_TICK)})
LOST_SPEC = Object(
    {
        "scene": Field(Integer(minimum=0)),
        "tick": Field(_TICK),
        "why": Field(String(), description="Why the route was lost, in words."),
    }
)
ROUTE_SUMMARY_SPEC = Object(
    {
        "path": Field(Nullable(String()), description="The route file replayed (null: in memory)."),
        "kind": Field(String(tuple(k.value for k in RouteKind))),
        "goal": Field(String(tuple(g.value for g in Goal))),
        "scenes": Field(Integer(minimum=0)),
        "periods_ticks": Field(Array(Integer(minimum=0))),
    }
)
OUTCOME_SPEC = Object(
    {
        "format": Field(Const(REPLAY_FORMAT)),
        "version": Field(Const(REPLAY_VERSION)),
        "followed": Field(Boolean(), description="The route led to its goal."),
        "reached_goal": Field(Boolean(), description="The log reached the route's goal."),
        "ending": Field(String(ENDINGS)),
        "goal_tick": Field(Nullable(_TICK)),
        "goal_how": Field(Nullable(String())),
        "scenes": Field(Integer(minimum=0), description="Scenes of the route replayed."),
        "scenes_recognised": Field(Integer(minimum=0)),
        "recognised": Field(Array(SCENE_TICK_SPEC), description="First recognition per scene."),
        "lost": Field(Nullable(LOST_SPEC), description="The first loss."),
        "losses": Field(Array(SCENE_TICK_SPEC), description="Every loss, in order."),
        "ticks_replayed": Field(Integer(minimum=0)),
        "first_tick": Field(Nullable(_TICK)),
        "last_tick": Field(Nullable(_TICK)),
        "route": Field(ROUTE_SUMMARY_SPEC),
        "run": Field(String(), description="The run replayed (its path as given)."),
        "settings": Field(FreeObject(), description="How the replay was asked for, every value."),
    },
    title="routetools.replay outcome version 1",
    open=True,
)
"""``outcome.json``; keys beyond these are kept in :attr:`ReplayOutcome.document`."""


@dataclass(frozen=True, slots=True)
class SceneTick:
    """A route scene at a tick (a recognition or a loss)."""

    scene: int
    tick: int


@dataclass(frozen=True, slots=True)
class LostAt:
    """Where the route was first lost, and why."""

    scene: int
    tick: int
    why: str


@dataclass(frozen=True, slots=True)
class RouteSummary:
    """What ``outcome.json`` says of the route replayed."""

    path: str | None
    kind: RouteKind
    goal: Goal
    scenes: int
    periods_ticks: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class ReplayOutcome:
    """A replay's ``outcome.json``, validated."""

    followed: bool
    reached_goal: bool
    ending: str
    goal_tick: int | None
    goal_how: str | None
    scenes: int
    scenes_recognised: int
    recognised: tuple[SceneTick, ...]
    lost: LostAt | None
    losses: tuple[SceneTick, ...]
    ticks_replayed: int
    first_tick: int | None
    last_tick: int | None
    route: RouteSummary
    run: str
    settings: Mapping[str, Any]
    """How the replay was asked for (``reverse``, ``pass``, ...) and every setting
    (``replay``, ``scene``)."""
    document: Mapping[str, Any]
    """The whole document as read (in its key order)."""

    @property
    def match_threshold(self) -> float | None:
        """The scene setting ``match_threshold`` the replay ran with (``None`` if absent)."""
        scene = self.settings.get("scene")
        value = scene.get("match_threshold") if isinstance(scene, Mapping) else None
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
        return None


@dataclass(frozen=True, slots=True)
class ReplayDir:
    """A replay directory read back: its outcome and its timeline (a table with at least
    :data:`TIMELINE_NEEDS`)."""

    outcome: ReplayOutcome
    timeline: pd.DataFrame


def outcome_from_document(document: Any, source: str = OUTCOME_FILE) -> ReplayOutcome:
    """Validate a parsed ``outcome.json`` and return it typed.

    Raises:
        ValidationError: every problem of the document, under ``source``.
    """
    problems: list[str] = []
    OUTCOME_SPEC.check(document, "", problems)
    if problems:
        raise ValidationError(source, problems)

    def scene_ticks(items: list[dict[str, int]]) -> tuple[SceneTick, ...]:
        return tuple(SceneTick(item["scene"], item["tick"]) for item in items)

    lost = document["lost"]
    route = document["route"]
    return ReplayOutcome(
        followed=document["followed"],
        reached_goal=document["reached_goal"],
        ending=document["ending"],
        goal_tick=document["goal_tick"],
        goal_how=document["goal_how"],
        scenes=document["scenes"],
        scenes_recognised=document["scenes_recognised"],
        recognised=scene_ticks(document["recognised"]),
        lost=None if lost is None else LostAt(lost["scene"], lost["tick"], lost["why"]),
        losses=scene_ticks(document["losses"]),
        ticks_replayed=document["ticks_replayed"],
        first_tick=document["first_tick"],
        last_tick=document["last_tick"],
        route=RouteSummary(
            path=route["path"],
            kind=RouteKind(route["kind"]),
            goal=Goal(route["goal"]),
            scenes=route["scenes"],
            periods_ticks=tuple(route["periods_ticks"]),
        ),
        run=document["run"],
        settings=dict(document["settings"]),
        document=dict(document),
    )


def write_replay_dir(
    out_dir: Path,
    timeline: pd.DataFrame,
    route: Route,
    document: Mapping[str, Any],
    force: bool = False,
) -> None:
    """Write ``timeline.parquet``, ``outcome.json`` (``document``, checked against
    :data:`OUTCOME_SPEC` first) and the replayed ``route.json``, atomically.

    Raises:
        ValidationError: ``document`` is not an outcome document; nothing is written.
        OutputExistsError: ``out_dir`` exists and ``force`` is not set.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    outcome_from_document(document, "the replay outcome to be written")
    table = pa.Table.from_pandas(timeline, preserve_index=False)
    with atomic_directory(Path(out_dir), force=force) as tmp:
        pq.write_table(table, tmp / TIMELINE_FILE, compression="zstd")
        (tmp / OUTCOME_FILE).write_text(dump_json(document), encoding="utf-8")
        (tmp / ROUTE_FILE).write_text(dumps_route(route), encoding="utf-8")


def read_replay_dir(path: Path) -> ReplayDir:
    """Read a directory written by ``routetools replay``.

    Raises:
        ReplayError: no such directory, or its outcome or timeline is missing or broken.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = Path(path)
    outcome_path, timeline_path = path / OUTCOME_FILE, path / TIMELINE_FILE
    if not outcome_path.is_file() or not timeline_path.is_file():
        raise ReplayError(
            f"{path} is not a replay directory (it needs {OUTCOME_FILE} and "
            f"{TIMELINE_FILE}); give a directory written by `routetools replay`."
        )
    try:
        document = parse_json(read_text(outcome_path, "replay outcome"), str(outcome_path))
    except RouteToolsError as err:
        raise ReplayError(err) from err
    if not isinstance(document, dict) or document.get("format") != REPLAY_FORMAT:
        raise ReplayError(
            f"{outcome_path} is not a {REPLAY_FORMAT} outcome; give the "
            "directory written by `routetools replay`."
        )
    try:
        outcome = outcome_from_document(document, str(outcome_path))
    except ValidationError as err:
        raise ReplayError(err) from err
    try:
        timeline: pd.DataFrame = pq.read_table(timeline_path).to_pandas()
    except (pa.ArrowException, OSError) as err:
        raise ReplayError(
            f"{timeline_path} cannot be read as a Parquet table; write the replay again."
        ) from err
    missing = [c for c in TIMELINE_NEEDS if c not in timeline.columns]
    if missing:
        raise ReplayError(f"{timeline_path} lacks the column {missing[0]!r}.")
    return ReplayDir(outcome, timeline)
