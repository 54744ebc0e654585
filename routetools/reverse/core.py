"""The reverse-route algorithm of ``method.md`` as a pure function.

Two ways to make a reverse scene from a direct one (``method``, see
:mod:`routetools.reverse.method`):

- ``mirror`` (the paper's, :class:`Mirror`): the direct scene's landmarks mirrored left
  to right, bypass sides swapped, compass turned by 180 degrees;
- ``predicted`` (beyond the paper, :class:`Predicted`): the view expected where the reverse
  segment *starts*. The direct route is laid out by dead reckoning from its own data (scene
  ``j`` memorised at ``P_j``; ``P_{j+1} = P_j + speed * period_j`` along ``heading_j``; the
  route ends at ``P_L``), and so is the walk home: the first reverse segment starts at
  ``P_L``, and each starts where the one before ends, ``speed * period`` along its heading
  (the animat walks each kept reverse segment; the segments of skipped scenes are not
  walked). There the animat walks on the segment's heading and is expected to face that
  scene's reference landmark, turned from the heading by at most ``max_turn_deg`` (default
  30, the matcher's compass tolerance: the scene can match while the animat walks). Every
  edge point of the direct scene's objects (bearing relative to its compass reading,
  distance) is placed in that layout and seen again from there; objects whose centre falls
  outside the field of view or beyond the locator's range are dropped, landmarks with no
  object left are dropped, and the rest are ordered left to right. When the reference is not
  in view there, the view is predicted from the first point of the reverse segment (in steps
  of 2 cells) where it is. The reference keeps its landmark (but a scene whose reference is
  the resource, a glimpse the scout memorised on the way, takes its landmark nearest where
  the reverse segment starts: the way home goes around no resource); its bypass side is the
  side of the movement direction where it lies (on the right -> kept on the right ->
  ``left``). The scene's compass reading is the facing. When the reference is out of view
  all along the segment, that scene is mirrored instead (``meta.reverse.mirrored_scenes``).
"""

from __future__ import annotations

import dataclasses
import math

from routetools.errors import Param, ReverseError
from routetools.model import (
    Bypass,
    Edge,
    Goal,
    Landmark,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
    wrap_dir_deg,
    wrap_heading_deg,
)
from routetools.reverse.method import Method, Mirror, Predicted

DEFAULT_MIN_PERIOD_TICKS = 50

BASE_OBJECT = SceneObject(id="base", kind=ObjectKind.BASE, left=None, center=None, right=None)


def mirror_landmark(landmark: Landmark) -> Landmark:
    """The landmark as seen in the mirrored view: objects reversed, edges mirrored."""
    return Landmark(
        objects=tuple(obj.mirrored() for obj in reversed(landmark.objects)),
        bypass=landmark.bypass.mirrored() if landmark.bypass is not None else None,
    )


def mirror_landmarks(landmarks: tuple[Landmark, ...]) -> tuple[Landmark, ...]:
    """A scene's landmarks in the mirrored view, left to right again."""
    return tuple(mirror_landmark(lm) for lm in reversed(landmarks))


Point = tuple[float, float]


def _ahead(origin: Point, heading_deg: float, dist: float) -> Point:
    rad = math.radians(heading_deg)
    return origin[0] + dist * math.sin(rad), origin[1] + dist * math.cos(rad)


def route_positions(route: Route, speed_cells_per_tick: float) -> list[Point]:
    """Where each scene of a direct route was memorised, and where the route ends, by dead
    reckoning: ``P_0 = (0, 0)``, ``P_{j+1} = P_j + speed * period_j`` along ``heading_j``
    (x east, y north, in cells)."""
    points = [(0.0, 0.0)]
    for scene in route.scenes:
        points.append(
            _ahead(points[-1], scene.heading_deg, speed_cells_per_tick * scene.period_ticks)
        )
    return points


def _reproject(
    edge: Edge | None, origin: Point, compass_deg: float, viewer: Point, facing_deg: float
) -> Edge | None:
    if edge is None:
        return None
    x, y = _ahead(origin, compass_deg + edge.dir_deg, edge.dist_cells)
    dx, dy = x - viewer[0], y - viewer[1]
    bearing = wrap_dir_deg(math.degrees(math.atan2(dx, dy)) - facing_deg)
    return Edge(bearing, math.hypot(dx, dy))


def predicted_landmarks(
    scene: Scene,
    origin: Point,
    viewer: Point,
    facing_deg: float,
    fov_deg: float = 120.0,
    range_cells: float = math.inf,
    heading_deg: float | None = None,
) -> tuple[Landmark, ...] | None:
    """The landmarks of ``scene`` (memorised at ``origin``) as expected from ``viewer``
    facing ``facing_deg``, left to right; ``None`` when its reference would not be in view.

    Objects whose centre is more than ``fov_deg / 2`` off the facing or farther than
    ``range_cells`` are dropped. The reference's bypass side is the side of the movement
    direction ``heading_deg`` (default: the facing) where it is seen: on the right -> kept
    on the right -> ``left``.
    """
    half = fov_deg / 2
    out: list[tuple[float, Landmark]] = []
    reference_kept = False
    for landmark in scene.landmarks:
        placed: list[tuple[float, SceneObject]] = []  # (centre bearing, object)
        for obj in landmark.objects:
            edges = [
                _reproject(e, origin, scene.compass_deg, viewer, facing_deg)
                for e in (obj.left, obj.center, obj.right)
            ]
            left, center, right = edges
            if center is None or abs(center.dir_deg) > half or center.dist_cells > range_cells:
                continue
            if left is not None and right is not None and left.dir_deg > right.dir_deg:
                left, right = right, left
            placed.append((center.dir_deg, SceneObject(obj.id, obj.kind, left, center, right)))
        if not placed:
            continue
        placed.sort(key=lambda p: p[0])
        objects = [o for _, o in placed]
        bearing = sum(d for d, _ in placed) / len(placed)
        bypass = landmark.bypass
        if bypass is not None:
            reference_kept = True
            if bypass is not Bypass.NONE:
                moving = facing_deg if heading_deg is None else heading_deg
                side = wrap_dir_deg(bearing + facing_deg - moving)
                bypass = Bypass.of_bearing(side)
        out.append((bearing, Landmark(objects=tuple(objects), bypass=bypass)))
    if not reference_kept:
        return None
    out.sort(key=lambda item: item[0])
    return tuple(lm for _, lm in out)


def landmark_point(scene: Scene, landmark: Landmark, origin: Point) -> Point | None:
    """Where a landmark of ``scene`` memorised at ``origin`` (x east, y north, cells) is:
    the mean of its objects' centres, placed by their bearing from the scene's compass
    reading and their distance (``None`` when it has no geometry)."""
    places = [
        _ahead(origin, scene.compass_deg + o.center.dir_deg, o.center.dist_cells)
        for o in landmark.objects
        if o.center is not None
    ]
    if not places:
        return None
    return sum(p[0] for p in places) / len(places), sum(p[1] for p in places) / len(places)


def _landmark_reference(scene: Scene, origin: Point, start: Point) -> Scene:
    """``scene`` with the resource as its reference (a glimpse the scout memorised on the
    way) given, for the way home, the landmark nearest ``start`` as its reference: the
    resource lies where the return starts and is not gone around on it. Unchanged when
    the reference is a landmark, or the scene has no other landmark with geometry."""
    reference = scene.reference
    if all(obj.kind is ObjectKind.LANDMARK for obj in reference.objects):
        return scene
    nearest: tuple[float, int] | None = None
    for index, landmark in enumerate(scene.landmarks):
        if any(obj.kind is not ObjectKind.LANDMARK for obj in landmark.objects):
            continue
        place = landmark_point(scene, landmark, origin)
        if place is None:
            continue
        dist = math.dist(place, start)
        if nearest is None or dist < nearest[0]:
            nearest = (dist, index)
    if nearest is None:
        return scene
    landmarks = tuple(
        Landmark(lm.objects, Bypass.LEFT if index == nearest[1] else None)  # side: re-projected
        for index, lm in enumerate(scene.landmarks)
    )
    return dataclasses.replace(scene, landmarks=landmarks)


def _predict(
    line: Scene,
    origin: Point,
    start: Point,
    heading_deg: float,
    length_cells: float,
    predicted: Predicted,
) -> tuple[tuple[Landmark, ...] | None, float]:
    """The predicted view of ``line`` (memorised at ``origin``) for a reverse segment from
    ``start`` on ``heading_deg``, facing the reference as far as ``predicted.max_turn_deg``
    from the heading allows: where the segment starts, or as soon after (every 2 cells) as
    the reference is in view; and the facing. ``None`` when the reference is never in
    view."""
    target = landmark_point(line, line.reference, origin)
    if target is None:
        return None, heading_deg
    for step in range(0, max(1, math.ceil(length_cells)) + 1, 2):
        viewer = _ahead(start, heading_deg, min(step, length_cells))
        towards = math.degrees(math.atan2(target[0] - viewer[0], target[1] - viewer[1]))
        max_turn = predicted.max_turn_deg
        turn = max(-max_turn, min(max_turn, wrap_dir_deg(towards - heading_deg)))
        facing = heading_deg + turn
        landmarks = predicted_landmarks(
            line, origin, viewer, facing, predicted.fov_deg, predicted.range_cells, heading_deg
        )
        if landmarks is not None:
            return landmarks, facing
    return None, heading_deg


def reverse_route(
    route: Route,
    min_period_ticks: int = DEFAULT_MIN_PERIOD_TICKS,
    now_tick: int | None = None,
    *,
    method: Method = Mirror(),
) -> Route:
    """Compute the reverse route (home to base) of a direct route.

    Follows ``method.md`` exactly: scenes are visited from the second-to-last back to the
    first; each kept scene is mirrored, gets the heading (turned by 180 degrees) and period
    of the direct segment after it, a compass reading turned by 180 degrees, and the ticks
    ``[t - period, t]``; a scene whose assigned period is shorter than ``min_period_ticks``
    is skipped; a base scene closes the route. The input is not modified.

    Args:
        route: a direct route with at least one scene.
        min_period_ticks: scenes whose assigned period is shorter than this are skipped.
        now_tick: the model time the return starts at; default ``t_end`` of the last scene.
        method: :class:`Mirror` (the paper's) or :class:`Predicted` (the view expected where
            each reverse segment starts, see the module docstring), with its parameters.

    Raises:
        ReverseError: the route is empty, already a reverse route, or a parameter is bad.
    """
    _check_arguments(route, min_period_ticks)
    last = route.scenes[-1]
    now = last.t_end_tick if now_tick is None else now_tick
    if now < 0:
        raise ReverseError(Param("now_tick"), f" must be a tick >= 0, got {now}.")

    back, mirrored, sources = _reversed_scenes(route, now, min_period_ticks, method)
    record: dict[str, object] = {
        "method": method.name.value,
        "min_period_ticks": min_period_ticks,
        "now_tick": last.t_end_tick if now_tick is None else now_tick,
        "direct_scenes": len(route.scenes),
        "kept_scenes": len(back) - 1,
        "sources": sources,
    }
    if isinstance(method, Predicted):
        record.update(dataclasses.asdict(method), mirrored_scenes=mirrored)
    meta = {**route.meta, "reverse": record}
    return Route(kind=RouteKind.REVERSE, goal=Goal.BASE, scenes=tuple(back), meta=meta)


def _check_arguments(route: Route, min_period_ticks: int) -> None:
    """Raise :class:`ReverseError` unless :func:`reverse_route` can reverse ``route`` with
    ``min_period_ticks`` (a method checks its own parameters)."""
    if route.kind is not RouteKind.DIRECT:
        raise ReverseError(
            "this route is already a reverse route; reverse the direct route it came from."
        )
    if not route.scenes:
        raise ReverseError("the route has no scenes; an empty route cannot be reversed.")
    if min_period_ticks < 0:
        raise ReverseError(
            Param("min_period_ticks"), f" must be >= 0 ticks, got {min_period_ticks}."
        )


def _reversed_scenes(
    route: Route, now: int, min_period_ticks: int, method: Method
) -> tuple[list[Scene], int, list[int]]:
    """The reverse route's scenes, the base scene last; how many of them ``predicted``
    left mirrored; and the direct scene each kept reverse scene comes from (see
    :func:`reverse_route`)."""
    last = route.scenes[-1]
    period2 = last.period_ticks
    heading2 = last.heading_deg
    predicted = method if isinstance(method, Predicted) else None
    points = [] if predicted is None else route_positions(route, predicted.speed_cells_per_tick)
    start = points[-1] if points else (0.0, 0.0)  # where the next reverse segment starts
    mirrored = 0
    back: list[Scene] = []
    sources: list[int] = []  # the direct scene each kept reverse scene comes from
    for i in range(len(route.scenes) - 2, -1, -1):
        line = route.scenes[i]
        heading2 = wrap_heading_deg(heading2 + 180.0)
        heading1, period1 = line.heading_deg, line.period_ticks
        t = now + period2
        if period2 >= min_period_ticks:
            sources.append(i)
            compass = wrap_heading_deg(line.compass_deg + 180.0)
            landmarks = None
            if predicted is not None:
                length = predicted.speed_cells_per_tick * period2
                landmarks, facing = _predict(
                    _landmark_reference(line, points[i], start),
                    points[i],
                    start,
                    heading2,
                    length,
                    predicted,
                )
                start = _ahead(start, heading2, length)
                if landmarks is None:
                    mirrored += 1
                else:
                    compass = wrap_heading_deg(facing)
            back.append(
                Scene(
                    t_start_tick=t - period2,
                    t_end_tick=t,
                    heading_deg=heading2,
                    compass_deg=compass,
                    landmarks=landmarks or mirror_landmarks(line.landmarks),
                )
            )
        heading2, period2, now = heading1, period1, t

    base_heading = wrap_heading_deg(heading2 + 180.0)
    back.append(
        Scene(
            t_start_tick=now,
            t_end_tick=now + period2,
            heading_deg=base_heading,
            compass_deg=base_heading,
            landmarks=(Landmark(objects=(BASE_OBJECT,), bypass=Bypass.NONE),),
        )
    )
    return back, mirrored, sources


def reverse_sources(back: Route) -> tuple[int, ...]:
    """For each non-base scene of a reverse route (in its order), the index of the direct
    scene it was made from, as :func:`reverse_route` records it (``meta.reverse.sources``).

    Raises:
        ReverseError: ``back`` is not a reverse route made by :func:`reverse_route` that
            records its sources.
    """
    record = back.meta.get("reverse") if back.kind is RouteKind.REVERSE else None
    sources = record.get("sources") if isinstance(record, dict) else None
    if not isinstance(sources, list) or len(sources) != len(back.scenes) - 1:
        raise ReverseError(
            "the route does not record which direct scene each reverse scene comes from "
            "(meta.reverse.sources); reverse its direct route again with this version."
        )
    return tuple(int(i) for i in sources)
