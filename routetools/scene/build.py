"""Building a direct route from a recorded or simulated run.

The steps (documented in ``docs/scene.md``):

1. **Window** (:mod:`routetools.scene.window`). One outbound leg
   (:mod:`routetools.scene.legs`): from the last departure from the base to the first
   arrival at the resource (the resource within Delta, or a ``reached_resource`` event)
   after it; with a ``pass`` column, in the first pass that has one (or in
   ``pass_number``); :func:`build_routes` builds one route per such leg.
2. **Segments.** From the ``scene_memorised`` events in the window when there are any, else
   by ``segmentation`` (:class:`~routetools.scene.segmentation.Segmentation`):

   - ``scout`` (default): the scout's own online rules replayed on the frames
     (:mod:`routetools.scene.scout_scenes`): where it looks (not while turning on the
     spot), the reference it takes, how it goes around it and moves clear, how the
     resource interrupts it. This gives the scenes, references and bypass sides at once;
     steps 3 and 4 are for the other segmentations.
   - ``passing``: landmarks are tracked from frame to frame
     (:mod:`routetools.scene.tracks`); a segment ends when a landmark approached during it
     (distance fallen by ``APPROACH_CELLS``) to within ``passed_max_cells`` leaves the view
     at a side (its track ends at ``|bearing| >= fov_deg / 4``): it has been gone around
     (:func:`routetools.scene.segment_passing.passing_starts`). The landmark just gone
     around, seen again with the same ids within ``2 * passed_max_cells``, does not count
     again, nor does one the scout would not take for a reference
     (:func:`routetools.scene.scout_rules.behind`).
   - ``heading``: the heading (``yaw_deg`` where known, else ``compass_deg``) is smoothed
     by a running median of ``heading_smooth_ticks`` frames; a change of course of more
     than ``heading_change_deg`` from the segment's heading ends the segment, and the next
     one starts where the turn settles (the heading changes by less than
     ``settle_rate_deg_per_tick``), unless the course comes back within ``swerve_ticks``
     (an obstacle swerve) (:func:`routetools.scene.segment_heading.segment_starts`).
   - ``both``: the starts of both.

   A route built at the run's ``scene_memorised`` events records the segmentation
   ``events``.

   Starts closer than ``min_segment_ticks`` to the previous one or to the end are dropped.
   Without events a segment also splits where its reference is taken again after it left
   the view at its edge (the scout scanned for it and memorised it again, ``_retaken``).
3. **Scenes** (:mod:`routetools.scene.segment_scenes`). Each segment's scene is what was
   seen at its first frame with sightings (:func:`routetools.scene.observe.observe`; base
   objects are left out: the base is where a direct route starts, not one of its landmarks)
   or, without events, at the first frame where its reference is seen, no earlier than
   ``depart_ticks`` after the start of a segment that begins where a landmark was gone
   around (``_departed``); a segment in which nothing is seen is merged into the previous
   one. The heading is the segment's dominant heading (the median of the frames around the
   heading held by most frames, within ``ahead_max_deg``); the compass is the reading at
   the memorised frame (or the first known one, or the heading when the run has no
   compass).
4. **Reference and bypass side.** The reference is the landmark gone around: among the
   landmarks approached to within "close" (``close_max_cells``) during the segment, the one
   that came closest (without events: every track in the segment; with events: the
   memorised landmarks, each tracked by ids and nearest bearing). Only when none comes
   within "close": the *passed* landmark (distance fallen by Delta, then out of view at a
   side) that came closest; failing that, the approached one that came closest; failing
   that, :func:`routetools.scene.reference.choose_reference`, excluding the ids of the
   earlier references (without events: every rule leaves out the landmarks the scout would
   not take, :func:`routetools.scene.scout_rules.behind`, instead). The side it left the view on
   gives the bypass: lost on the right ->
   the animat kept it on its right -> ``left``; lost on the left -> ``right`` (when it did
   not leave at a side: its side at the closest approach; for a chosen one: its side when
   memorised).
5. **Goal.** When a resource is seen in the window, the scene that first shows it leads to
   it: if it is visible when a scene is memorised, that scene's reference is the resource
   (``bypass: none``); if it comes into view mid-segment (and, with events, no later
   ``scene_memorised`` shows it), a last scene is memorised where it is first seen. Later
   scenes are dropped. Without events the resource is met as the scout meets it
   (:func:`routetools.scene.scout.resource_visits`): every stretch of frames showing it
   (gaps of at most ``lost_sight_ticks``) is a resource scene, up to where it counts as
   lost; only the last one ends the route; a resource seen for one frame only ends the
   scene it interrupts, and a new one starts at once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from routetools.errors import SceneError
from routetools.model import EventType, Goal, Route, RouteKind, Run
from routetools.scene.config import SceneConfig, config_to_dict
from routetools.scene.legs import Leg, outbound_legs, route_leg
from routetools.scene.scout import resource_index, resource_visits
from routetools.scene.scout_scenes import scout_scenes
from routetools.scene.segment_heading import merge_short, segment_starts
from routetools.scene.segment_passing import passing_starts
from routetools.scene.segment_scenes import memorise_frames, segment_scenes
from routetools.scene.segmentation import (
    DEFAULT_SEGMENTATION,
    Segmentation,
    check_segmentation,
)
from routetools.scene.tracks import LandmarkTrack, track_landmarks
from routetools.scene.window import Window, observe_window

__all__ = ["build_route", "build_routes"]


def build_route(
    run: Run,
    config: SceneConfig,
    segmentation: str = DEFAULT_SEGMENTATION,
    pass_number: int | None = None,
    leg: Leg | None = None,
) -> Route:
    """Build the direct route a run shows (see the module docstring for every rule), on
    ``leg`` (one of :func:`routetools.scene.legs.outbound_legs`), by default the first
    outbound leg that reaches the resource (of pass ``pass_number`` when given).

    Raises:
        SceneError: the run is unusable: no frames, no such pass, no heading or compass to
            segment it, or no landmark seen at all.
    """
    asked = check_segmentation(segmentation)
    where = f"the run {run.path}" if run.path is not None else "the run"
    if len(run.frames) == 0:
        raise SceneError(f"{where} has no frames; record or simulate a run with frames.")
    if leg is None:
        leg = route_leg(run, config, pass_number)
    window = observe_window(run, config, where, leg)
    window, used_segmentation, starts, tracks = _segment_window(run, window, asked, config)
    if used_segmentation is Segmentation.SCOUT:
        scenes, references = scout_scenes(window, config, where)
        resource_seen = any(resource_index(view) is not None for view in window.seen.values())
    else:
        segments = memorise_frames(window, starts, where)
        scenes, references, resource_seen = segment_scenes(
            window, segments, used_segmentation is Segmentation.EVENTS, tracks, config
        )
    meta: dict[str, Any] = {
        "built_by": "routetools scene build",
        "run": str(run.path) if run.path is not None else None,
        "source": run.meta.get("source"),
        "tick_s": run.meta.get("tick_s"),
        "cell_m": run.meta.get("cell_m"),
        "window_ticks": [int(window.ticks[0]), int(window.ticks[-1])],
        "pass": leg.pass_number,
        "segmentation": used_segmentation.value,
        "heading_from": window.heading_source,
        "resource_seen": resource_seen,
        "resource_reached": leg.reached_resource,
        "references": [record.to_dict() for record in references],
        "scene_config": config_to_dict(config),
    }
    return Route(kind=RouteKind.DIRECT, goal=Goal.RESOURCE, scenes=tuple(scenes), meta=meta)


def build_routes(
    run: Run,
    config: SceneConfig,
    segmentation: str = DEFAULT_SEGMENTATION,
    pass_number: int | None = None,
) -> list[Route]:
    """One direct route per outbound leg that reaches the resource
    (:func:`routetools.scene.legs.outbound_legs`), in order; when none does, the one route
    :func:`build_route` builds."""
    check_segmentation(segmentation)
    if len(run.frames) == 0:
        return [build_route(run, config, segmentation)]  # raises: no frames
    return [
        build_route(run, config, segmentation, leg=leg)
        for leg in outbound_legs(run, config, pass_number)
    ]


def _segment_window(
    run: Run, window: Window, segmentation: Segmentation, config: SceneConfig
) -> tuple[Window, Segmentation, list[int], list[LandmarkTrack] | None]:
    """Step 2: the segments' first frames, from the events or by ``segmentation``; the
    window (without events: with the resource's visits), the segmentation used and the
    landmark tracks (``None`` with events; with ``scout`` no starts or tracks either: its
    replay makes the scenes, :func:`~routetools.scene.scout_scenes.scout_scenes`)."""
    ticks = window.ticks
    memorised = sorted(
        {
            e.tick
            for e in run.events
            if e.type == EventType.SCENE_MEMORISED and ticks[0] <= e.tick <= ticks[-1]
        }
    )
    if memorised:
        starts = sorted({int(np.searchsorted(ticks, t, side="left")) for t in memorised})
        return window, Segmentation.EVENTS, [s for s in starts if s < ticks.size], None
    visits = resource_visits(ticks, window.seen, config)
    window = dataclasses.replace(window, visits=visits)
    if segmentation is Segmentation.SCOUT:
        return window, segmentation, [], None
    tracks = track_landmarks(ticks.tolist(), window.headings, window.seen)
    kept = {*_segment(segmentation, ticks, window.headings, tracks, config), *visits.glimpses}
    for first, lost in visits.detours.items():  # going to the resource it memorises nothing
        kept = {s for s in kept if not first < s < lost} | {first, lost}
    return window, segmentation, sorted(kept), tracks


def _segment(
    segmentation: Segmentation,
    ticks: np.ndarray,
    headings: np.ndarray,
    tracks: Sequence[LandmarkTrack],
    config: SceneConfig,
) -> list[int]:
    if segmentation is Segmentation.HEADING:
        return segment_starts(ticks, headings, config)
    passing = passing_starts(ticks, headings, tracks, config)
    if segmentation is Segmentation.PASSING:
        return merge_short(ticks, passing, config)
    return merge_short(ticks, sorted({*passing, *segment_starts(ticks, headings, config)}), config)
