"""A run's outbound legs: where a direct route starts and where it ends.

A direct route runs from the base to the resource. In a run that holds more (a whole
simulated run of four passes, a robot's long recording with its way back, a search that
gave up, went home and set out again) the route is one *outbound leg*:

- it ends at an **arrival at the resource**: the first frame where the resource is within
  Delta (``delta_cells``) after a frame where it was not; with ``reached_resource`` events
  (a simulated run), the last frame at or before such an event instead;
- it starts at the **last departure from the base** before that arrival (and after the
  previous one): the last frame of the last stay at the base, a stretch of frames where
  the base is within half of Delta (:data:`BASE_FRACTION`; seen so, or, when the frames
  have positions, that near the run's first position, where the robot started; gaps of at
  most ``lost_sight_ticks`` ticks joined); a stay that holds the first frame departs
  there. A later stay found by position counts only when the robot turned in it by
  :data:`RESTART_TURN_DEG` (driving over the base on the way is no return). With
  ``reached_base`` events, their frames are the stays. A search that came
  back to the base and set out again is a *restart*: its route starts where it set out the
  last time. Without any stay, the first leg starts at the first frame; a stretch that
  starts with the resource within Delta (a way back) has no leg until the base is reached.

With a ``pass`` column (a simulated run) the default leg is the first such leg of the
first pass that has one and sets out from the base (the first pass, or one that starts at
the base: a way home that passes by the resource is no outbound leg); ``pass_number``
takes the pass asked for. Without any arrival the leg is the whole stretch (the first
pass, or the run, up to its first return to the base) and it does not reach the
resource.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from routetools.errors import Param, SceneError
from routetools.model import EventType, ObjectKind, Run
from routetools.scene.config import SceneConfig

__all__ = ["Leg", "outbound_legs", "route_leg"]


@dataclass(frozen=True, slots=True)
class Leg:
    """One outbound leg: its first and last frame's ticks (inclusive), the pass it lies in
    (``None`` without a ``pass`` column) and whether it ends at the resource."""

    first_tick: int
    last_tick: int
    pass_number: int | None
    reached_resource: bool


def _nearest(run: Run, ticks: np.ndarray, kind: ObjectKind) -> np.ndarray:
    """Per frame: the distance of the nearest object of ``kind`` seen (``inf``: none)."""
    sightings = run.sightings
    rows = sightings[sightings["kind"] == kind.value]
    nearest = rows.groupby("tick")["center_dist"].min()
    out = np.full(ticks.size, np.inf)
    found = np.isin(ticks, nearest.index.to_numpy())
    out[found] = nearest.loc[ticks[found]].to_numpy(dtype=float)
    return out


def _at_event(ticks: np.ndarray, run: Run, kind: EventType) -> np.ndarray:
    """Per frame: 0 at the last frame at or before an event of type ``kind``, else ``inf``."""
    out = np.full(ticks.size, np.inf)
    for event in run.events:
        if event.type == kind:
            index = int(np.searchsorted(ticks, event.tick, side="right")) - 1
            if index >= 0:
                out[index] = 0.0
    return out


def _from_start(frames: pd.DataFrame, run: Run) -> np.ndarray:
    """Per frame: the distance from the run's first position, where the robot started
    (``inf`` where unknown, or when the frames have no positions)."""
    if "x" not in frames.columns or "y" not in frames.columns:
        return np.full(len(frames), np.inf)
    x = frames["x"].to_numpy(dtype=float, na_value=np.nan)
    y = frames["y"].to_numpy(dtype=float, na_value=np.nan)
    x0, y0 = float(run.frames["x"].iloc[0]), float(run.frames["y"].iloc[0])
    with np.errstate(invalid="ignore"):
        dist = np.hypot(x - x0, y - y0)
    return np.where(np.isnan(dist), np.inf, dist)


def _legs_of(
    run: Run,
    frames: pd.DataFrame,
    pass_number: int | None,
    config: SceneConfig,
    at_base: bool = True,
) -> list[Leg]:
    """The outbound legs within ``frames`` (sorted by tick); one leg that does not reach the
    resource when none does. ``at_base``: the stretch starts at the base (a leg may start
    at its first frame without a stay there)."""
    ticks = frames["tick"].to_numpy().astype(np.int64)
    if ticks.size == 0:
        return []
    compass = None
    if any(e.type in (EventType.REACHED_RESOURCE, EventType.REACHED_BASE) for e in run.events):
        at_resource = _at_event(ticks, run, EventType.REACHED_RESOURCE) == 0
        base = _at_event(ticks, run, EventType.REACHED_BASE)
        gap = 0
    else:
        at_resource = _nearest(run, ticks, ObjectKind.RESOURCE) <= config.delta_cells
        base = np.minimum(_nearest(run, ticks, ObjectKind.BASE), _from_start(frames, run))
        gap = config.lost_sight_ticks
        if "x" in frames.columns:  # the stays are where the robot is, not where it looks
            compass = frames["compass_deg"].to_numpy(dtype=float, na_value=np.nan)
    departures = _departures(ticks, base, BASE_FRACTION * config.delta_cells, gap, compass)
    legs: list[Leg] = []
    after = -1  # the previous arrival's frame
    for arrival in np.flatnonzero(at_resource[1:] & ~at_resource[:-1]) + 1:
        before = [frame for frame in departures if after < frame < arrival]
        if before:
            legs.append(Leg(int(ticks[before[-1]]), int(ticks[arrival]), pass_number, True))
        elif after < 0 and at_base and not at_resource[0]:  # it started at the base
            legs.append(Leg(int(ticks[0]), int(ticks[arrival]), pass_number, True))
        after = int(arrival)  # (else it did not set out from the base: no leg)
    if legs:
        return legs
    # no arrival: up to the first return to the base after setting out
    later = [frame for frame in departures if frame > 0]
    end = later[0] if later else ticks.size - 1
    return [Leg(int(ticks[0]), int(ticks[end]), pass_number, False)]


BASE_FRACTION = 0.5
"""The base is reached within this fraction of Delta (half of "very close"): a search that
passes by the base, as the scout going around a landmark near it does, is not a return."""


RESTART_TURN_DEG = 60.0
"""A stay at the base seen in the frames (not told by events) is a return only when the
compass turned by at least this much during it (the range of its unwrapped readings): a
robot that came home turns to set out again, a search that drives over the base on its
way keeps its heading."""


def _departures(
    ticks: np.ndarray,
    dist: np.ndarray,
    within: float,
    gap_ticks: int,
    compass: np.ndarray | None = None,
) -> list[int]:
    """Where the robot sets out from the base each time: the last frame of each stay (a
    stretch of frames within ``within`` of the base, gaps of at most ``gap_ticks`` ticks
    joined); a stay that holds the first frame, where the robot started, departs there.
    With ``compass`` (per frame), a later stay counts only when the robot turned in it by
    :data:`RESTART_TURN_DEG`."""
    stays: list[list[int]] = []
    for index in np.flatnonzero(dist <= within):
        if stays and ticks[index] - ticks[stays[-1][1]] <= max(gap_ticks, 1):
            stays[-1][1] = int(index)
        else:
            stays.append([int(index), int(index)])
    return [
        0 if first == 0 else last
        for first, last in stays
        if first == 0 or compass is None or _turn_deg(compass[first : last + 1]) >= RESTART_TURN_DEG
    ]


def _turn_deg(compass: np.ndarray) -> float:
    """How far a heading turned over a stretch: the range of its unwrapped readings
    (missing readings left out; 0 without any)."""
    known = compass[~np.isnan(compass)]
    if known.size == 0:
        return 0.0
    unwrapped = np.degrees(np.unwrap(np.radians(known)))
    return float(unwrapped.max() - unwrapped.min())


def _passes(run: Run) -> list[int] | None:
    if "pass" not in run.frames.columns:
        return None
    return sorted(int(p) for p in pd.unique(run.frames["pass"]))


def outbound_legs(run: Run, config: SceneConfig, pass_number: int | None = None) -> list[Leg]:
    """Every outbound leg of the run that reaches the resource, in order (see the module
    doc); with ``pass_number`` only that pass's. When none reaches it: the one leg
    :func:`route_leg` takes.

    Raises:
        SceneError: ``pass_number`` is given but the run has no ``pass`` column or no such
            pass.
    """
    frames = run.frames.sort_values("tick", kind="stable")
    passes = _passes(run)
    if pass_number is not None:
        if passes is None:
            raise SceneError(
                f"{run.path or 'the run'} has no 'pass' column, so ",
                Param("pass_number", pass_number),
                " cannot select a leg; leave it out to take the first leg that reaches "
                "the resource.",
            )
        if pass_number not in passes:
            raise SceneError(
                Param("pass_number", pass_number),
                f" is not a pass of {run.path or 'the run'}; its passes are "
                f"{', '.join(str(p) for p in passes)}.",
            )
        return _legs_of(run, frames[frames["pass"] == pass_number], pass_number, config)
    if passes is None:
        return _legs_of(run, frames, None, config)
    legs = []
    for number in passes:
        part = frames[frames["pass"] == number]
        at_base = number == passes[0] or _starts_at_base(run, part, config)
        legs += [
            leg for leg in _legs_of(run, part, number, config, at_base) if leg.reached_resource
        ]
    return legs or _legs_of(run, frames[frames["pass"] == passes[0]], passes[0], config)


def _starts_at_base(run: Run, frames: pd.DataFrame, config: SceneConfig) -> bool:
    """Whether a pass (its frames) sets out from the base: a ``reached_base`` event at its
    first tick or the tick before, or the base within half of Delta at its first frame
    (seen so, or by position). A way home after a failed search does not."""
    first = frames.iloc[:1]
    tick = int(first["tick"].iloc[0])
    if any(e.type == EventType.REACHED_BASE and tick - 1 <= e.tick <= tick for e in run.events):
        return True
    ticks = first["tick"].to_numpy().astype(np.int64)
    dist = min(_nearest(run, ticks, ObjectKind.BASE)[0], _from_start(first, run)[0])
    return bool(dist <= BASE_FRACTION * config.delta_cells)


def route_leg(run: Run, config: SceneConfig, pass_number: int | None = None) -> Leg:
    """The leg a direct route is built from: the first outbound leg that reaches the
    resource (of ``pass_number`` when given), else the first stretch (module doc)."""
    return outbound_legs(run, config, pass_number)[0]
