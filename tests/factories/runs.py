"""Hand-built runs and their parts: ``meta.json``, frames, sightings, a world document.

Every test that lays out a run by hand builds it from these, so that the run format's
fixed parts (format tag, version, units, the sightings' columns) are written once.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import pandas as pd

from routetools.model import Event
from routetools.model.run import SIGHTING_COLUMNS, Run

TICK_NS = 100_000_000
"""Nanoseconds per tick of a hand-built run (0.1 s, the ``tick_s`` of :func:`run_meta`)."""


def run_meta(
    *,
    source: str | Mapping[str, Any] = "test",
    tick_s: float = 0.1,
    cell_m: float = 0.1,
    world: Mapping[str, Any] | None = None,
    **extra: Any,
) -> dict[str, Any]:
    """A run's ``meta.json``: format tag, version, ``source`` (a string is its ``kind``),
    units, the world when given, and any ``extra`` keys."""
    meta: dict[str, Any] = {
        "format": "routetools.run",
        "version": 1,
        "source": {"kind": source} if isinstance(source, str) else dict(source),
        "tick_s": tick_s,
        "cell_m": cell_m,
    }
    if world is not None:
        meta["world"] = world
    meta.update(extra)
    return meta


def frames_table(
    ticks: Iterable[int], compass_deg: Any, *, t0_ns: int = 0, **columns: Any
) -> pd.DataFrame:
    """Frames at ``ticks`` (``t_ns`` = ``t0_ns`` + tick x 0.1 s) with the compass readings
    and further columns (``x``, ``y``, ``yaw_deg``, ``pass``, ``state``) in the order given."""
    ticks = pd.Series(list(ticks), dtype="int64")
    return pd.DataFrame(
        {"tick": ticks, "t_ns": t0_ns + ticks * TICK_NS, "compass_deg": compass_deg, **columns}
    )


def sighting(
    tick: int,
    object_id: Any,
    kind: str,
    dir_deg: float,
    dist: float,
    edge_deg: float = 3.0,
    edge_dist: float = 0.5,
) -> dict[str, Any]:
    """One sighting row: centre at (``dir_deg``, ``dist``), edges ``edge_deg`` either side
    and ``edge_dist`` farther."""
    return {
        "tick": tick,
        "id": str(object_id),
        "kind": kind,
        "left_dir_deg": dir_deg - edge_deg,
        "left_dist": dist + edge_dist,
        "center_dir_deg": dir_deg,
        "center_dist": dist,
        "right_dir_deg": dir_deg + edge_deg,
        "right_dist": dist + edge_dist,
    }


def sightings_table(rows: Iterable[Mapping[str, Any] | Sequence[Any]] = ()) -> pd.DataFrame:
    """A sightings table from rows (dicts by column, or tuples in column order); with no
    rows, an empty table of the right dtypes."""
    return pd.DataFrame(list(rows), columns=list(SIGHTING_COLUMNS)).astype(SIGHTING_COLUMNS)


def hand_run(
    frames: pd.DataFrame,
    sightings: pd.DataFrame | Iterable[Mapping[str, Any] | Sequence[Any]] = (),
    events: Iterable[Event | Mapping[str, Any]] = (),
    **meta: Any,
) -> Run:
    """A run of the given frames, sightings (a table, or rows for :func:`sightings_table`)
    and events (:class:`Event`, or their ``events.jsonl`` documents), its meta
    :func:`run_meta` of the keywords (``source``, ``world``, ...)."""
    if not isinstance(sightings, pd.DataFrame):
        sightings = sightings_table(sightings)
    return Run(
        meta=run_meta(**meta),
        frames=frames,
        sightings=sightings,
        events=tuple(e if isinstance(e, Event) else Event.from_document(e) for e in events),
    )


ANIMAT = {"fov_deg": 120, "range": 60}
"""The rendered animat of the hand-laid worlds: a 120 deg field of view, 60 cells of range."""


def disc(x: float, y: float, radius: float, **keys: Any) -> dict[str, Any]:
    """A disc of a world document (``id`` and other keys as given, first)."""
    return {**keys, "x": x, "y": y, "radius": radius}


def world_doc(
    landmarks: Iterable[tuple[Any, float, float, float]],
    *,
    size: tuple[float, float] = (100, 100),
    base: tuple[float, float, float] = (5, 5, 2),
    resource: tuple[float, float, float] = (95, 95, 2),
    obstacles: Iterable[tuple[float, float, float]] = (),
    animat: Mapping[str, Any] | None = None,
    name: str = "hand-laid",
) -> dict[str, Any]:
    """A ``routetools.world`` document as a run's ``meta["world"]`` holds it: ``(id, x, y,
    radius)`` landmarks, ``(x, y, radius)`` goals and obstacles; ``animat`` (field of view
    and range) when given."""
    world: dict[str, Any] = {
        "format": "routetools.world",
        "version": 1,
        "name": name,
        "size": list(size),
        "base": disc(*base),
        "resource": disc(*resource),
        "landmarks": [disc(x, y, r, id=i) for i, x, y, r in landmarks],
        "obstacles": [disc(*o) for o in obstacles],
    }
    if animat is not None:
        world["animat"] = dict(animat)
    return world
