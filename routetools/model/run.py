"""The ``routetools.run`` record: one recorded or simulated run, as tables.

A run is what ingest and the simulator produce and what scene building, replay and report
consume. On disk it is a directory (see :mod:`routetools.io.rundir`):

- ``meta.json``: format tag, provenance (``source``), units (``tick_s``, ``cell_m``), counts.
- ``frames.parquet``: one row per observation instant (:data:`FRAME_COLUMNS`).
- ``sightings.parquet``: one row per object seen per instant (:data:`SIGHTING_COLUMNS`).
- ``events.jsonl`` (optional): one JSON object a line, each with ``tick`` and ``type``.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:  # imported where used: `from routetools.model import Run` is light
    import pandas as pd

RUN_FORMAT = "routetools.run"
RUN_VERSION = 1

ColumnDtype = Literal["int64", "float64", "string"]
"""The dtypes of a run's columns (pandas names)."""

FRAME_COLUMNS: dict[str, ColumnDtype] = {"tick": "int64", "t_ns": "int64", "compass_deg": "float64"}
"""Required columns of ``frames.parquet`` and their dtypes."""

FRAME_OPTIONAL_COLUMNS: dict[str, ColumnDtype] = {
    "x": "float64",
    "y": "float64",
    "yaw_deg": "float64",
    "pass": "int64",
    "state": "string",
}
"""Optional columns of ``frames.parquet`` with a fixed dtype (pose in cells, compass-style
``yaw_deg`` clockwise from north, the simulator's pass number and automaton states)."""

SIGHTING_COLUMNS: dict[str, ColumnDtype] = {
    "tick": "int64",
    "id": "string",
    "kind": "string",
    "left_dir_deg": "float64",
    "left_dist": "float64",
    "center_dir_deg": "float64",
    "center_dist": "float64",
    "right_dir_deg": "float64",
    "right_dist": "float64",
}
"""Columns of ``sightings.parquet`` (bearings relative to the heading, clockwise positive,
degrees; distances in cells)."""

SIGHTING_GEOMETRY_COLUMNS: tuple[str, ...] = tuple(
    name for name in SIGHTING_COLUMNS if name not in ("tick", "id", "kind")
)
"""The six geometry columns of a sighting: left edge, centre and right edge, each as a
bearing (``*_dir_deg``) and a distance (``*_dist``)."""


class EventType(enum.StrEnum):
    """The types of event that routetools records and reads (``events.jsonl``'s ``type``).

    The simulator records them all; scene building reads ``scene_memorised``, replay and
    route building ``reached_resource`` and ``reached_base``, the report ``pass_start``,
    ``scene_memorised`` and ``scene_matched``. A run from another tool may have types of
    its own: they are kept as their text (:attr:`Event.type`).
    """

    PASS_START = "pass_start"
    """A pass begins (``pass``, ``kind``, ``route_scenes``: the scenes it has to follow)."""
    PASS_END = "pass_end"
    """A pass ends (``pass``, ``kind``)."""
    SCENE_MEMORISED = "scene_memorised"
    """The scout memorised a scene (``scene``, ``pass``): route building's segments."""
    SCENE_MATCHED = "scene_matched"
    """A memorised scene was recognised (``scene``, ``score``, ``route``)."""
    LOST = "lost"
    """The scene and the next were not found (``scene``, ``route``, ``why``)."""
    SEARCH_FAILED = "search_failed"
    """The search gave up: the pass ends and homing begins (``pass``)."""
    REACHED_RESOURCE = "reached_resource"
    """The resource was reached (``pass``)."""
    REACHED_BASE = "reached_base"
    """The base was reached (``pass``)."""
    ROUTE_END = "route_end"
    """Homing has no scene of the reverse route left to follow (``pass``)."""


def event_type(name: str) -> EventType | str:
    """The :class:`EventType` called ``name``, or ``name`` itself when routetools does not
    know it (another tool's own type, kept as it is)."""
    try:
        return EventType(name)
    except ValueError:
        return name


@dataclass(frozen=True, slots=True)
class Event:
    """One line of ``events.jsonl``: what happened at a tick.

    ``type`` is an :class:`EventType` when routetools knows it, else the text as written
    (types of other tools are allowed and kept: no type is refused). ``payload`` holds the
    event's other fields (``scene``, ``route``, ``pass``, ``kind``...) as they were written;
    :meth:`document` gives the line back with ``tick`` and ``type`` first.
    """

    tick: int
    type: EventType | str
    payload: Mapping[str, Any] = field(default_factory=dict)

    def document(self) -> dict[str, Any]:
        """The event as the JSON object of its ``events.jsonl`` line."""
        return {"tick": self.tick, "type": self.type, **self.payload}

    @classmethod
    def from_document(cls, document: Mapping[str, Any]) -> Event:
        """The event of a JSON object with an integer ``tick`` and a string ``type``
        (checked by :func:`routetools.io.rundir.validate_events`)."""
        payload = {k: v for k, v in document.items() if k not in ("tick", "type")}
        return cls(int(document["tick"]), event_type(str(document["type"])), payload)


@dataclass(frozen=True, slots=True)
class Run:
    """One run in memory. The tables are sorted by ``tick``; treat them as read-only."""

    meta: dict[str, Any]
    frames: pd.DataFrame
    sightings: pd.DataFrame
    events: tuple[Event, ...] = ()
    path: Path | None = field(default=None, compare=False)

    @property
    def tick_s(self) -> float:
        """Seconds per tick."""
        return float(self.meta["tick_s"])

    @property
    def cell_m(self) -> float:
        """Metres per cell."""
        return float(self.meta["cell_m"])


def empty_sightings() -> pd.DataFrame:
    """A sightings table with no rows and the right dtypes."""
    import pandas as pd

    return pd.DataFrame({name: pd.Series(dtype=dtype) for name, dtype in SIGHTING_COLUMNS.items()})
