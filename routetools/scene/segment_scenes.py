"""Steps 3-5 of route building (:mod:`routetools.scene.build`) for a run cut into segments
(by its ``scene_memorised`` events, or the ``passing``, ``heading`` or ``both``
segmentation): each segment's scene, reference and bypass side, up to the goal scene."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from routetools.errors import SceneError
from routetools.model import Bypass, Landmark, ObjectKind, Scene, wrap_dir_deg
from routetools.scene.config import SceneConfig
from routetools.scene.observe import id_key, landmark_bearing, landmark_kind
from routetools.scene.reference import choose_reference
from routetools.scene.scout import APPROACH_CELLS, back_deg, choose_open, resource_index
from routetools.scene.scout_rules import Passed, behind, open_indices
from routetools.scene.segment_passing import approached_in, seen_again
from routetools.scene.segmentation import ReferenceRecord, ReferenceRule
from routetools.scene.tracks import LandmarkTrack
from routetools.scene.window import Window, compass_of, heading_of, with_reference

__all__ = ["memorise_frames", "segment_scenes"]


def memorise_frames(window: Window, starts: list[int], where: str) -> list[tuple[int, int, int]]:
    """(start, end, memorise) frame indices of each segment, memorised at its first frame
    with sightings; a segment in which nothing is seen is merged into the previous one."""
    bounds = [*starts, window.ticks.size]
    segments: list[tuple[int, int, int]] = []
    for k in range(len(starts)):
        start, end = bounds[k], bounds[k + 1]
        memorise = next((i for i in range(start, end) if window.view(i)), None)
        if memorise is None:
            if segments:
                s0, _, m0 = segments[-1]
                segments[-1] = (s0, end, m0)
            continue
        segments.append((start, end, memorise))
    if not segments:
        raise SceneError(
            f"{where} shows no landmark or resource in any segment; there is no scene to memorise."
        )
    return segments


def segment_scenes(
    window: Window,
    segments: list[tuple[int, int, int]],
    from_events: bool,
    tracks: Sequence[LandmarkTrack] | None,
    config: SceneConfig,
) -> tuple[list[Scene], list[ReferenceRecord], bool]:
    """Steps 3-5: a scene per segment, up to the goal scene; the references chosen, and
    whether the resource was seen."""
    ticks, seen = window.ticks, window.seen
    resource_ticks = [t for t in sorted(seen) if resource_index(seen[t]) is not None]
    resource_tick = resource_ticks[0] if resource_ticks else None
    detours = window.visits.detours if window.visits is not None else {}
    if window.visits is not None:
        resource_tick = window.visits.approach_tick
    final_index = ticks.size - 1
    scenes: list[Scene] = []
    references: list[ReferenceRecord] = []
    left: list[Passed] = []
    goal_at = [resource_index(window.view(memorise)) is not None for *_, memorise in segments]
    for k, (start, end, memorise) in enumerate(segments):
        landmarks = window.view(memorise)
        end_index = min(end, final_index)  # the next segment's first frame ends this one
        if start in detours:  # a resource scene before the final approach
            goal_index = resource_index(landmarks)
            assert goal_index is not None
            scenes.append(
                _goal_scene(
                    window, start, end_index, memorise, landmarks, goal_index, config, references
                )
            )
            continue
        goal_index = resource_index(landmarks)
        # With events, a later memorised scene that shows the resource is the goal scene;
        # otherwise the segment is cut where the resource first comes into view.
        wait_for_event = from_events and any(goal_at[k + 1 :])
        if (
            resource_tick is not None
            and goal_index is None
            and resource_tick <= int(ticks[end_index])
            and not wait_for_event
        ):
            # The resource comes into view during this segment: close it there and add a
            # last scene memorised where the resource is first seen.
            cut = int(np.searchsorted(ticks, resource_tick, side="left"))
            # (a segment shorter than min_segment_ticks before it becomes the goal scene)
            if cut > memorise and ticks[cut] - ticks[start] >= config.min_segment_ticks:
                scenes.extend(
                    _scenes_of(
                        window, start, cut, memorise, landmarks, config, references, left, tracks
                    )
                )
                start = cut
            landmarks = window.view(cut)
            goal_index = resource_index(landmarks)
            memorise = cut
        if goal_index is not None:
            scenes.append(
                _goal_scene(
                    window, start, final_index, memorise, landmarks, goal_index, config, references
                )
            )
            break
        scenes.extend(
            _scenes_of(
                window, start, end_index, memorise, landmarks, config, references, left, tracks
            )
        )
    return scenes, references, resource_tick is not None


def _scenes_of(
    window: Window,
    start: int,
    end_index: int,
    memorise: int,
    landmarks: tuple[Landmark, ...],
    config: SceneConfig,
    references: list[ReferenceRecord],
    left: list[Passed],
    tracks: Sequence[LandmarkTrack] | None,
) -> list[Scene]:
    """The scene of a segment, or two when its reference is taken again (:func:`_retaken`)."""
    if tracks is None:
        split = None
    else:
        _leave(window, start, references, left)
        split = _retaken(
            tracks,
            window.ticks,
            memorise,
            end_index,
            config,
            _gone_around(window, start, references),
            left,
        )
    if split is None:
        return [
            _scene(window, start, end_index, memorise, landmarks, config, references, left, tracks)
        ]
    frame, reference = split
    later = window.view(frame)
    return [
        _scene(
            window, start, frame, memorise, landmarks, config, references, left, tracks, reference
        ),
        _scene(window, frame, end_index, frame, later, config, references, left, tracks),
    ]


def _gone_around(window: Window, start: int, references: list[ReferenceRecord]) -> frozenset[str]:
    """The ids of the landmark just gone around when a segment starts at ``start``: the
    last reference, unless the segment follows the resource lost or glimpsed."""
    return frozenset() if window.resumed(start) else _passed_keys(references)


def _leave(
    window: Window, start: int, references: list[ReferenceRecord], left: list[Passed]
) -> None:
    """A segment starts at frame ``start``: the last reference chosen was left there."""
    if len(left) < len(references):
        left.append((_passed_keys(references), back_deg(window.headings, start)))


def _passed_keys(references: list[ReferenceRecord]) -> frozenset[str]:
    """The ids of the last reference chosen (the landmark just gone around)."""
    return frozenset(id_key(i) for i in references[-1].ids) if references else frozenset()


def _scene(
    window: Window,
    start: int,
    end_index: int,
    memorise: int,
    landmarks: tuple[Landmark, ...],
    config: SceneConfig,
    references: list[ReferenceRecord],
    left: list[Passed],
    tracks: Sequence[LandmarkTrack] | None,
    reference: _Reference | None = None,
) -> Scene:
    index: int | None
    bypass: Bypass | None
    if reference is None and tracks is not None:
        _leave(window, start, references, left)
        closest = _closest_track(
            tracks, memorise, end_index, config, _gone_around(window, start, references), left
        )
        if closest is not None:
            track, position, side = closest
            # a later segment starts where the animat left a landmark (not the resource)
            if start > 0 and not window.resumed(start):
                reference = (*_departed(window, track, position, start, end_index, config), side)
            else:
                reference = (track.frames[position], track.members[position], side)
    if reference is not None:
        # the scene is memorised where the scout would see its reference
        memorise, index, bypass = reference
        landmarks = window.view(memorise)
        rule = ReferenceRule.CLOSEST
    else:
        frame_ticks = [int(t) for t in window.ticks[memorise : end_index + 1]]
        keep = list(range(len(landmarks)))
        if tracks is not None:
            keep = open_indices(landmarks, window.headings[memorise], left, config.passed_cone_deg)
        chosen = _choose_passed(
            tuple(landmarks[i] for i in keep),
            frame_ticks,
            window.seen,
            config,
            closest_first=tracks is None,
        )
        index = None
        if chosen is not None:
            position, bypass, rule = chosen
            index = keep[position]
    if index is None:
        used = [i for ref in references for i in ref.ids]
        if tracks is None:
            index = choose_reference(landmarks, config, exclude=used, goal_kind=None)
        else:
            # the scout memorises when it sees a landmark it may take (not behind it)
            for later in range(memorise, end_index + 1):
                view = window.view(later)
                index = choose_open(view, float(window.headings[later]), left, config)
                if index is not None:
                    memorise, landmarks = later, view
                    break
        if index is None:
            index = choose_reference(landmarks, config, goal_kind=None)
        rule = ReferenceRule.CHOOSE_REFERENCE
        if index is None:
            index, rule = 0, ReferenceRule.FIRST
        where = landmark_bearing(landmarks[index])
        bypass = Bypass.of_bearing(where.dir_deg) if where is not None else Bypass.LEFT
    assert bypass is not None
    heading = heading_of(window.headings, memorise, end_index, config)
    references.append(
        ReferenceRecord(
            len(references), rule, tuple(obj.id for obj in landmarks[index].objects), bypass
        )
    )
    return Scene(
        t_start_tick=int(window.ticks[start]),
        t_end_tick=int(window.ticks[end_index]),
        heading_deg=heading,
        compass_deg=compass_of(window.compass, memorise, end_index + 1, heading),
        landmarks=with_reference(landmarks, index, bypass),
    )


def _goal_scene(
    window: Window,
    start: int,
    end_index: int,
    memorise: int,
    landmarks: tuple[Landmark, ...],
    goal_index: int,
    config: SceneConfig,
    references: list[ReferenceRecord],
) -> Scene:
    ticks = window.ticks
    heading = heading_of(window.headings, memorise, end_index, config)
    references.append(
        ReferenceRecord(
            len(references),
            ReferenceRule.GOAL,
            tuple(obj.id for obj in landmarks[goal_index].objects),
            Bypass.NONE,
        )
    )
    return Scene(
        t_start_tick=int(ticks[start]),
        t_end_tick=int(ticks[end_index]),
        heading_deg=heading,
        compass_deg=compass_of(window.compass, memorise, end_index + 1, heading),
        landmarks=with_reference(landmarks, goal_index, Bypass.NONE),
    )


def _choose_passed(
    landmarks: tuple[Landmark, ...],
    frame_ticks: Sequence[int],
    seen: dict[int, tuple[Landmark, ...]],
    config: SceneConfig,
    closest_first: bool = True,
) -> tuple[int, Bypass, ReferenceRule] | None:
    """The landmark the run shows being gone around, its bypass side, and the rule that chose
    it; ``None`` when none was.

    With ``closest_first``: of the landmarks approached (distance fallen by
    ``APPROACH_CELLS``) to within "close", the one that came closest (rule ``closest``).
    Otherwise, or when there is none: a landmark is *approached* when its distance falls by
    at least Delta; it is *passed* when, approached, it then leaves the view at a side (the
    frame after it was last seen at ``|dir| >= fov_deg / 4`` does not show it); the passed
    one that came closest wins, then the approached one. Only the first exit counts: a
    landmark that sweeps back through the view while the animat turns is still passed on
    the side where it first left.
    """
    next_tick = {tick: frame_ticks[i + 1] for i, tick in enumerate(frame_ticks[:-1])}
    side_limit = config.fov_deg / 4
    passed: list[tuple[float, int, int, Bypass]] = []
    approached: list[tuple[float, int, Bypass]] = []
    close: list[tuple[float, int, Bypass]] = []
    for index, landmark in enumerate(landmarks):
        if landmark_kind(landmark) is not ObjectKind.LANDMARK:
            continue
        track = _track(landmark, frame_ticks, seen)
        if len(track.ticks) < 2:
            continue
        start_dist = track.dists[0]
        nearest = min(track.dists)
        if nearest <= config.close_max_cells and start_dist - nearest >= APPROACH_CELLS:
            close.append((nearest, index, _exit_side(track, next_tick, config)))
        nearest = start_dist
        nearest_dir = track.dirs[0]
        exit_found = False
        for k, tick in enumerate(track.ticks):
            if track.dists[k] < nearest:
                nearest, nearest_dir = track.dists[k], track.dirs[k]
            if start_dist - nearest < config.delta_cells:
                continue
            following = next_tick.get(tick)
            gone = following is not None and (
                k + 1 >= len(track.ticks) or track.ticks[k + 1] != following
            )
            if gone and abs(track.dirs[k]) >= side_limit:
                passed.append(
                    (-(start_dist - nearest), tick, index, Bypass.of_bearing(track.dirs[k]))
                )
                exit_found = True
                break
        if not exit_found and start_dist - nearest >= config.delta_cells:
            approached.append((nearest, index, Bypass.of_bearing(nearest_dir)))
    if close and closest_first:
        _, index, side = min(close)
        return index, side, ReferenceRule.CLOSEST
    if passed:
        _, _, index, side = min(passed)
        return index, side, ReferenceRule.PASSED
    if approached:
        _, index, side = min(approached)
        return index, side, ReferenceRule.APPROACHED
    return None


@dataclass(slots=True)
class _Track:
    dists: list[float]
    dirs: list[float]
    ticks: list[int]


def _track(
    landmark: Landmark,
    frame_ticks: Sequence[int],
    seen: dict[int, tuple[Landmark, ...]],
) -> _Track:
    """Follow one memorised landmark through frames: same ids, nearest bearing."""
    keys = {id_key(obj.id) for obj in landmark.objects}
    where = landmark_bearing(landmark)
    track = _Track([], [], [])
    if where is None:
        return track
    previous = where.dir_deg
    for tick in frame_ticks:
        best: tuple[float, float, float] | None = None
        for candidate in seen.get(tick, ()):
            if landmark_kind(candidate) is not ObjectKind.LANDMARK:
                continue
            if not keys.intersection(id_key(obj.id) for obj in candidate.objects):
                continue
            pos = landmark_bearing(candidate)
            if pos is None:
                continue
            jump = abs(wrap_dir_deg(pos.dir_deg - previous))
            if best is None or jump < best[0]:
                best = (jump, pos.dir_deg, pos.dist_cells)
        if best is not None:
            previous = best[1]
            track.ticks.append(tick)
            track.dirs.append(best[1])
            track.dists.append(best[2])
    return track


def _exit_side(track: _Track, next_tick: dict[int, int], config: SceneConfig) -> Bypass:
    """The bypass side of a tracked landmark: where it first left the view at a side, else
    its side at its closest approach."""
    for k, tick in enumerate(track.ticks):
        following = next_tick.get(tick)
        gone = following is not None and (
            k + 1 >= len(track.ticks) or track.ticks[k + 1] != following
        )
        if gone and abs(track.dirs[k]) >= config.fov_deg / 4:
            return Bypass.of_bearing(track.dirs[k])
    return Bypass.of_bearing(track.dirs[int(np.argmin(track.dists))])


def _closest_track(
    tracks: Sequence[LandmarkTrack],
    first: int,
    last: int,
    config: SceneConfig,
    passed: frozenset[str] = frozenset(),
    left: Sequence[Passed] = (),
) -> tuple[LandmarkTrack, int, Bypass] | None:
    """The landmark that came closest in frames ``first..last``, if it came within "close"
    (leaving out those the scout would not take, :func:`~routetools.scene.scout_rules.behind`).

    Returns its track, the position (into the track's lists) of its first sighting in that
    span, and its bypass side: the side where it left the view (when it did so at a side
    within the span), else its side at the closest approach.
    """
    side_limit = config.fov_deg / 4
    best: tuple[float, int, int, Bypass, LandmarkTrack, int] | None = None
    for track in tracks:
        span = track.span(first, last)
        if not span:
            continue
        nearest = min(span, key=lambda k: track.dists[k])
        if (
            track.dists[nearest] > config.close_max_cells
            or not approached_in(track, span)
            or seen_again(track, span, passed, config)
            or behind(track.keys, track.azimuths[span[0]], left, config.passed_cone_deg)
        ):
            continue
        end = span[-1]
        left_view = end == len(track.frames) - 1 and abs(track.dirs[end]) >= side_limit
        side = Bypass.of_bearing(track.dirs[end] if left_view else track.dirs[nearest])
        key = (track.dists[nearest], track.frames[span[0]], track.members[span[0]])
        if best is None or key < best[:3]:
            best = (*key, side, track, span[0])
    if best is None:
        return None
    return best[4], best[5], best[3]


RETAKE_TICKS = 120
"""The scout takes a reference again within this many ticks of losing it (it looks for it
and scans on the spot, a full turn at most)."""

RETAKE_CELLS = 5.0
"""A reference taken again is seen at about the distance it left the view at (within this
many cells): the animat scanned on the spot, it did not walk on."""

_Reference = tuple[int, int, Bypass]
"""A scene's reference as the run shows it: the frame it is memorised at, its index in
that frame's landmarks, and its bypass side."""


def _retaken(
    tracks: Sequence[LandmarkTrack],
    ticks: np.ndarray,
    first: int,
    last: int,
    config: SceneConfig,
    passed: frozenset[str],
    left: Sequence[Passed],
) -> tuple[int, _Reference] | None:
    """Where the segment's reference is taken again after it left the view at its edge.

    The scout goes around its reference until the reference leaves the view on that side;
    when an obstacle turns the reference out of view there, it takes the landmark for gone
    around (or lost) and, having scanned, memorises a new scene of the same landmark. So
    when the landmark that comes closest in frames ``first..last`` (its track ``T``) was
    seen before on an earlier track sharing an id with it, which ended at the edge of the
    view (``|bearing| >= 3/8 fov_deg``, within an eighth of the view of the edge) at least
    ``swerve_ticks`` (not an obstacle swerve) and at most :data:`RETAKE_TICKS` before ``T``
    starts, at a distance within :data:`RETAKE_CELLS` of ``T``'s first one, the segment
    splits at ``T``'s first frame. Returns that frame and the first part's reference: the
    earlier track, memorised where it is first seen in the segment, with the bypass side
    it left the view on. ``None`` when there is no such split (or a part would be shorter
    than ``min_segment_ticks``).
    """
    closest = _closest_track(tracks, first, last, config, passed, left)
    if closest is None:
        return None
    track, position, _ = closest
    split = track.frames[position]
    if (
        ticks[split] - ticks[first] < config.min_segment_ticks
        or ticks[last] - ticks[split] < config.min_segment_ticks
    ):
        return None
    edge = 3 * config.fov_deg / 8
    for earlier in tracks:
        if earlier is track or not earlier.keys & track.keys:
            continue
        span = earlier.span(first, split - 1)
        end = len(earlier.frames) - 1
        if (
            span
            and span[-1] == end
            and abs(earlier.dirs[end]) >= edge
            and config.swerve_ticks <= ticks[split] - ticks[earlier.frames[end]] <= RETAKE_TICKS
            and abs(earlier.dists[end] - track.dists[position]) <= RETAKE_CELLS
            and not seen_again(earlier, span, passed, config)
        ):
            seen = span[0]
            return split, (
                earlier.frames[seen],
                earlier.members[seen],
                Bypass.of_bearing(earlier.dirs[end]),
            )
    return None


def _departed(
    window: Window,
    track: LandmarkTrack,
    position: int,
    start: int,
    end_index: int,
    config: SceneConfig,
) -> tuple[int, int]:
    """The frame where the scout memorises a segment's reference (``track``, first seen in
    the segment at ``position``), and its index there.

    After going around a landmark the scout moves clear of it for ``depart_ticks`` before
    it memorises the next scene, so the view is taken no earlier: where the reference's
    track is seen from then on, or, when that track starts later, the first frame from then
    on where a landmark sharing an id with it is seen in the compass direction the track
    starts in (within ``ahead_max_deg``: the same landmark, grouped or tracked apart).
    """
    frame = track.frames[position]
    ready = int(np.searchsorted(window.ticks, window.ticks[start] + config.depart_ticks))
    if frame < ready:
        later = next(
            (k for k in range(position, len(track.frames)) if ready <= track.frames[k]), None
        )
        if later is None or track.frames[later] > end_index:
            return frame, track.members[position]
        return track.frames[later], track.members[later]
    azimuth = track.azimuths[position]
    for index in range(ready, frame):
        for member, landmark in enumerate(window.view(index)):
            where = landmark_bearing(landmark)
            if (
                where is not None
                and landmark_kind(landmark) is ObjectKind.LANDMARK
                and track.keys & {id_key(obj.id) for obj in landmark.objects}
                and abs(wrap_dir_deg(window.headings[index] + where.dir_deg - azimuth))
                <= config.ahead_max_deg
            ):
                return index, member
    return frame, track.members[position]
