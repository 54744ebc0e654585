"""The scout's online rules, as route building without events imitates them.

The simulated scout (``routetools.sim``, ``docs/sim.md``) memorises a scene, takes a
reference landmark with :func:`routetools.scene.reference.choose_reference` (leaving out
the references it has gone around that lie back the way it came), follows that landmark
from frame to frame by its ids and compass direction, and ends the segment when the
landmark leaves the view on its bypass side (gone around) or has been out of view too long
(lost). Then it moves clear of it, looks, scans when nothing may be taken, and memorises
the next scene. The resource in view makes it leave its scene and go to the resource.

Everything here works on frames alone (ticks, headings, the landmarks seen at each tick):
no events, no positions. :func:`replay_scout` replays the whole of it (the ``scout``
segmentation of ``scene build``); the other segmentations use the pieces
(:func:`resource_visits`, :func:`choose_open`). The rules the animat applies too are
:mod:`routetools.scene.scout_rules`'s.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from routetools.model import Bypass, Landmark, ObjectKind, wrap_dir_deg
from routetools.scene.config import SceneConfig
from routetools.scene.observe import landmark_bearing, landmark_kind
from routetools.scene.reference import choose_reference
from routetools.scene.scout_rules import (
    Passed,
    at_edge,
    follow,
    landmark_ids,
    lost,
    open_indices,
    way_back_deg,
)

Seen = Mapping[int, tuple[Landmark, ...]]
"""The landmarks seen at each tick."""


def back_deg(headings: np.ndarray, frame: int) -> float:
    """The way back to a landmark left at ``frame`` (:func:`way_back_deg` of the heading)."""
    return way_back_deg(float(headings[min(frame, headings.size - 1)]))


def choose_open(
    landmarks: tuple[Landmark, ...],
    heading_deg: float,
    left: Sequence[Passed],
    config: SceneConfig,
    gone: tuple[frozenset[str], Bypass] | None = None,
) -> int | None:
    """The scout's reference choice: :func:`choose_reference` among the landmarks seen on
    ``heading_deg`` that are :func:`~routetools.scene.scout_rules.open_indices`
    (``passed_cone_deg``; ``None``: none may be taken), and not the
    previous scene's reference (``gone``: its ids and bypass) seen again near by on its
    other side: a landmark gone around on one side is not the next scene's reference on
    the other (:func:`_other_side`)."""
    keep = open_indices(landmarks, heading_deg, left, config.passed_cone_deg)
    if gone is not None:
        keep = [i for i in keep if not _other_side(landmarks[i], *gone, config)]
    index = choose_reference([landmarks[i] for i in keep], config, goal_kind=None)
    return None if index is None else keep[index]


def _other_side(
    landmark: Landmark, ids: frozenset[str], bypass: Bypass, config: SceneConfig
) -> bool:
    """Whether ``landmark`` is the one gone around (``ids``, ``bypass``) seen again on its
    other side: it shares an id with it, is within ``close_max_cells`` (the landmark just
    passed, not another with the same id farther off) and lies on the side that would give
    it the other bypass."""
    where = landmark_bearing(landmark)
    return (
        where is not None
        and bool(landmark_ids(landmark) & ids)
        and where.dist_cells <= config.close_max_cells
        and Bypass.of_bearing(where.dir_deg) is not bypass
    )


def resource_index(landmarks: tuple[Landmark, ...]) -> int | None:
    """The index of the resource among ``landmarks`` (``None`` when it is not in view)."""
    for index, landmark in enumerate(landmarks):
        if landmark_kind(landmark) is ObjectKind.RESOURCE and landmark_bearing(landmark):
            return index
    return None


@dataclass(frozen=True, slots=True)
class Visits:
    """The resource as the scout meets it in a run without events (frame indices)."""

    detours: dict[int, int]
    """Each resource scene before the final approach: its first frame -> the frame where
    the resource counts as lost."""
    glimpses: tuple[int, ...]
    """Frames where a segment starts because the resource was seen for one frame only."""
    approach_tick: int | None
    """Where the final approach (the route's last scene) starts; ``None``: never seen."""

    def resumed(self, index: int) -> bool:
        """Whether a segment starting at frame ``index`` follows the resource lost or
        glimpsed (the scout memorises at once: it has no landmark to move clear of)."""
        return index in self.glimpses or index in self.detours.values()


def resource_visits(ticks: np.ndarray, seen: Seen, config: SceneConfig) -> Visits:
    """Where the scout memorises resource scenes, from the frames alone.

    The resource in view makes the scout leave its scene; seen still at the next frame, it
    memorises a scene with the resource as reference and goes to it (until the resource
    has been out of view for more than ``lost_sight_ticks``: it is lost, and a new scene
    follows); gone at the next frame, it was only glimpsed, and the scout memorises a new
    scene there with the landmarks in view. The last stretch of frames showing the
    resource (gaps of at most ``lost_sight_ticks``) is the approach the route leads to
    (failing a stretch, the last glimpse); the stretches before it are *detours*.
    """
    n = ticks.size
    visible = [resource_index(seen.get(int(t), ())) is not None for t in ticks]
    stretches: list[tuple[int, int]] = []  # first frame, frame where it is lost
    glimpses: list[int] = []
    going: list[int] | None = None  # first and last frame showing it, going to it
    for index in range(n):
        if going is None:
            if visible[index] and index + 1 < n and not visible[index + 1]:
                glimpses.append(index + 1)
            elif visible[index]:
                going = [index, index]
        elif visible[index]:
            going[1] = index
        elif lost(int(ticks[going[1]]), int(ticks[index]), config.lost_sight_ticks):
            stretches.append((going[0], index))
            going = None
    if going is not None:
        approach: int | None = going[0]
    elif stretches:
        approach = stretches.pop()[0]
    elif glimpses:
        approach = glimpses.pop() - 1
    else:
        approach = None
    return Visits(
        detours=dict(stretches),
        glimpses=tuple(g for g in glimpses if approach is None or g <= approach),
        approach_tick=None if approach is None else int(ticks[approach]),
    )


def _joins(
    ticks: np.ndarray, visits: Visits, frame: int, approach: int, config: SceneConfig
) -> bool:
    """Whether the resource, in view at ``frame``, stays in view up to the final approach
    (glimpses at most ``lost_sight_ticks`` apart): a scout that sees it while it looks
    goes to it then, and that is the approach."""
    if approach >= ticks.size:
        return False
    shown = [frame, *(g - 1 for g in visits.glimpses if frame < g - 1 < approach), approach]
    return not any(
        lost(int(ticks[a]), int(ticks[b]), config.lost_sight_ticks)
        for a, b in itertools.pairwise(shown)
    )


@dataclass(frozen=True, slots=True)
class Memorised:
    """A scene as the replayed scout memorises it: the frame, the reference's index in that
    frame's landmarks, its bypass side (``none`` for the resource)."""

    frame: int
    index: int
    bypass: Bypass


def replay_scout(
    ticks: np.ndarray,
    headings: np.ndarray,
    seen: Seen,
    visits: Visits,
    steady: np.ndarray,
    config: SceneConfig,
) -> list[Memorised]:
    """The scenes the scout memorised, replayed on the frames.

    The scout looks only where it is not turning on the spot (``steady``, per frame: it
    turns to its search heading, or away from an obstacle, before it looks, and a scan
    stops when it finds a reference). Where it looks the reference is
    :func:`choose_open`'s (it scans, frame after frame, while there is none; the landmark
    just gone around is not taken again near by on its other side); it is followed by its
    ids and compass direction (within ``track_gate_deg`` of where it was last seen,
    :func:`_go_around`) until it leaves the view within ``pass_margin_deg`` of the view's
    edge (gone around, on the side it left on: the scout moves clear for ``depart_ticks``
    and looks again, :func:`_departed`) or has been out of view for more than
    ``lost_sight_ticks`` (lost: it looks again at once). A candidate that left the view at
    an edge without coming near or being turned towards is not a reference the robot went
    around: no scene is memorised, and it looks again at once.
    The resource (:func:`resource_visits`) ends the scene it comes into view in: a detour
    is a resource scene up to where the resource is lost, a glimpse a new scene at once
    (where the scout looks even if it turns: it is moving, not scanning), the final
    approach the last scene. Seen where the scout looks, the resource is the approach at
    once when it stays in view up to the final approach (:func:`_joins`): a scout that
    sees it while it looks goes to it there.
    """
    n = ticks.size
    approach = (
        n if visits.approach_tick is None else int(np.searchsorted(ticks, visits.approach_tick))
    )
    out: list[Memorised] = []
    left: list[Passed] = []
    frame = 0
    while frame < n:
        if frame >= approach or frame in visits.detours:
            goal = min(frame, approach)
            index = resource_index(seen.get(int(ticks[goal]), ()))
            assert index is not None
            out.append(Memorised(goal, index, Bypass.NONE))
            if goal == approach:
                break
            frame = visits.detours[goal]
            continue
        view = seen.get(int(ticks[frame]), ())
        gone = _gone(out[-1], ticks, seen) if out else None
        looks = steady[frame] or visits.resumed(frame)  # after a glimpse, at once
        in_view = resource_index(view)
        if looks and in_view is not None and _joins(ticks, visits, frame, approach, config):
            out.append(Memorised(frame, in_view, Bypass.NONE))  # looking, it goes at once
            break
        index = choose_open(view, float(headings[frame]), left, config, gone) if looks else None
        if index is None:  # turning, or scanning
            frame += 1
            continue
        landmark = view[index]
        where = landmark_bearing(landmark)
        assert where is not None
        followed = _go_around(ticks, headings, seen, visits, approach, frame, landmark, config)
        end = followed.end
        if followed.dropped:  # not the robot's reference: it looks again at once
            frame = end
            continue
        bypass = Bypass.of_bearing(where.dir_deg) if followed.passed is None else followed.passed
        out.append(Memorised(frame, index, bypass))
        if end >= n:
            break
        frame = end
        if followed.passed is not None:  # it moves clear (unless the resource comes into view)
            resource = min(
                (f for f in (approach, *visits.detours, *visits.glimpses) if f >= end), default=n
            )
            frame = min(_departed(ticks, headings, end, config), resource)
        left.append((landmark_ids(landmark), back_deg(headings, frame)))
    return out


FLICKER_TICKS = 2
"""A followed landmark back in view within this many ticks was missed by the camera for
a moment, it did not leave the view."""


def _gone(last: Memorised, ticks: np.ndarray, seen: Seen) -> tuple[frozenset[str], Bypass] | None:
    """The reference of the scene memorised last (its ids and bypass side), which the scout
    does not take again near by on its other side; ``None`` for a resource scene."""
    if last.bypass is Bypass.NONE:
        return None
    return landmark_ids(seen.get(int(ticks[last.frame]), ())[last.index]), last.bypass


@dataclass(frozen=True, slots=True)
class _Followed:
    """How a reference memorised by the scout was followed: the frame where its segment
    ends (``ticks.size``: at the window's end), the side it was gone around on (``None``:
    lost, or the resource came into view), and whether it is dropped: not the robot's
    reference (it left the view at an edge, never near, without the robot turning
    towards it)."""

    end: int
    passed: Bypass | None
    dropped: bool = False


def _go_around(
    ticks: np.ndarray,
    headings: np.ndarray,
    seen: Seen,
    visits: Visits,
    approach: int,
    frame: int,
    landmark: Landmark,
    config: SceneConfig,
) -> _Followed:
    """Follow the reference memorised at ``frame`` (see :func:`replay_scout`) until it
    leaves the view at an edge, is lost, or the resource comes into view.

    It is *near* once it came within ``close_max_cells``, turned *towards* once its bearing
    came ``ahead_max_deg`` nearer straight ahead than where it was memorised (or near).
    Out of view, last seen within ``pass_margin_deg`` of an edge: near, it is gone around
    on the side it left on; neither near nor turned towards (the robot drove on, or
    turned away), it is dropped, unless it is back in view within :data:`FLICKER_TICKS`
    (a missed detection: the scout takes that for gone around too); otherwise it is gone
    around (wide) when it left on its bypass side, and followed on when it left on the
    other side. Out of view for more than ``lost_sight_ticks``, it is lost."""
    ids = landmark_ids(landmark)
    where = landmark_bearing(landmark)
    assert where is not None
    last_dir, seen_tick = where.dir_deg, int(ticks[frame])
    nearest, central = where.dist_cells, abs(where.dir_deg)
    azimuth = float(headings[frame]) + where.dir_deg
    side = Bypass.of_bearing(where.dir_deg)
    for index in range(frame + 1, ticks.size):
        if index >= approach or index in visits.detours or index in visits.glimpses:
            return _Followed(index, None)
        heading = float(headings[index])
        found = follow(
            seen.get(int(ticks[index]), ()), ids, heading, azimuth, config.track_gate_deg
        )
        if found is not None:
            pos = found[1]
            last_dir, seen_tick = pos.dir_deg, int(ticks[index])
            nearest, central = min(nearest, pos.dist_cells), min(central, abs(pos.dir_deg))
            azimuth = heading + last_dir
            continue
        near = nearest <= config.close_max_cells
        if at_edge(last_dir, Bypass.of_bearing(last_dir), config.fov_deg, config.pass_margin_deg):
            if near:
                return _Followed(index, Bypass.of_bearing(last_dir))
            towards = central <= abs(where.dir_deg) - config.ahead_max_deg
            if not towards and not _back_in_view(
                ticks, headings, seen, ids, azimuth, index, config
            ):
                return _Followed(index, None, dropped=True)
            if Bypass.of_bearing(last_dir) is side:
                return _Followed(index, side)
        if lost(seen_tick, int(ticks[index]), config.lost_sight_ticks):
            return _Followed(index, None)
    return _Followed(ticks.size, None)


def _back_in_view(
    ticks: np.ndarray,
    headings: np.ndarray,
    seen: Seen,
    ids: frozenset[str],
    azimuth_deg: float,
    index: int,
    config: SceneConfig,
) -> bool:
    """Whether the followed landmark, missing at frame ``index``, is back in view within
    :data:`FLICKER_TICKS` ticks."""
    for later in range(index + 1, ticks.size):
        if ticks[later] - ticks[index] > FLICKER_TICKS:
            return False
        view = seen.get(int(ticks[later]), ())
        if (
            follow(view, ids, float(headings[later]), azimuth_deg, config.track_gate_deg)
            is not None
        ):
            return True
    return False


APPROACH_CELLS = 2.0
"""A landmark is approached when its distance falls by at least this much."""


def memorised_at_once(
    ticks: np.ndarray, headings: np.ndarray, seen: Seen, last: int, config: SceneConfig
) -> bool:
    """Whether a run that starts turning (frames ``0..last``) starts with the scout's first
    scene: it memorised at the first frame and turns while it moves, to pass the landmark
    it took there, which then comes nearer by at least :data:`APPROACH_CELLS` (the median
    of its first three sightings against that of its last three in the turn). A search
    that starts by turning on the spot to its search heading keeps the distances."""
    first = seen.get(int(ticks[0]), ())
    index = choose_open(first, float(headings[0]), (), config)
    if index is None:
        return False
    where = landmark_bearing(first[index])
    assert where is not None
    ids = landmark_ids(first[index])
    azimuth, dists = float(headings[0]) + where.dir_deg, []
    for frame in range(min(last, ticks.size - 1) + 1):
        heading = float(headings[frame])
        found = follow(
            seen.get(int(ticks[frame]), ()), ids, heading, azimuth, config.track_gate_deg
        )
        if found is not None:
            azimuth = heading + found[1].dir_deg
            dists.append(found[1].dist_cells)
    return len(dists) >= 6 and float(np.median(dists[:3]) - np.median(dists[-3:])) >= APPROACH_CELLS


def _departed(ticks: np.ndarray, headings: np.ndarray, end: int, config: SceneConfig) -> int:
    """Where the scout looks again after going around a landmark (left the view at frame
    ``end``): ``depart_ticks`` later, having moved clear on the heading it held; when an
    obstacle swerve is under way then (the heading is off that course by more than
    ``ahead_max_deg``), where it is back on it, if that is within ``swerve_ticks``."""
    look = int(np.searchsorted(ticks, ticks[end] + config.depart_ticks))
    held = float(headings[min(end, ticks.size - 1)])
    for index in range(look, ticks.size):
        if ticks[index] - ticks[look] > config.swerve_ticks:
            break
        if abs(wrap_dir_deg(float(headings[index]) - held)) <= config.ahead_max_deg:
            return index
    return look
