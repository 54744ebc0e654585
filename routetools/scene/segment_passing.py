"""The ``passing`` segmentation (:mod:`routetools.scene.build`, step 2): a segment starts
where a landmark was gone around; and the track tests the scenes' rules share
(:func:`approached_in`, :func:`seen_again`)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routetools.scene.config import SceneConfig
from routetools.scene.scout import APPROACH_CELLS, back_deg
from routetools.scene.scout_rules import Passed, behind
from routetools.scene.tracks import LandmarkTrack

__all__ = ["approached_in", "passing_starts", "seen_again"]


def passing_starts(
    ticks: np.ndarray,
    headings: np.ndarray,
    tracks: Sequence[LandmarkTrack],
    config: SceneConfig,
) -> list[int]:
    """Frame indices where segments start because a landmark was gone around.

    A segment ends at the first frame after a landmark, having come within
    ``passed_max_cells`` during the segment, leaves the view at a side (its track ends with
    a sighting at ``|bearing| >= fov_deg / 4``); the next segment starts at the following
    frame. The first frame always starts a segment.
    """
    n = ticks.size
    if n == 0:
        return []
    side_limit = config.fov_deg / 4
    exits = sorted(
        (
            (t.frames[-1], t)
            for t in tracks
            if t.frames[-1] + 1 < n and abs(t.dirs[-1]) >= side_limit
        ),
        key=lambda item: item[0],
    )
    starts = [0]
    passed: frozenset[str] = frozenset()
    left: list[Passed] = []
    for last, track in exits:
        start = starts[-1]
        if last < start:
            continue
        span = track.span(start, last)
        nearest = min(track.dists[k] for k in span)
        if (
            nearest <= config.passed_max_cells
            and approached_in(track, span)
            and not seen_again(track, span, passed, config)
            and not behind(track.keys, track.azimuths[span[0]], left, config.passed_cone_deg)
        ):
            starts.append(last + 1)
            passed = track.keys
            left.append((track.keys, back_deg(headings, last + 1)))
    return starts


def approached_in(track: LandmarkTrack, span: list[int]) -> bool:
    """Whether the landmark came nearer during the span (a landmark that only recedes, such
    as the one just gone around coming back into view, is not approached)."""
    nearest = min(track.dists[k] for k in span)
    return track.dists[span[0]] - nearest >= APPROACH_CELLS


def seen_again(
    track: LandmarkTrack, span: list[int], passed: frozenset[str], config: SceneConfig
) -> bool:
    """Whether the track is the landmark just gone around coming back into view: it shares
    an id with it and is first seen in the span within ``2 * passed_max_cells``."""
    return bool(track.keys & passed) and track.dists[span[0]] <= 2 * config.passed_max_cells
