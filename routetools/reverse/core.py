"""The reverse-route algorithm of ``method.md`` as a pure function."""

from __future__ import annotations

from routetools.errors import ReverseError
from routetools.model import (
    Bypass,
    Goal,
    Landmark,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
    wrap_heading_deg,
)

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


def reverse_route(
    route: Route,
    min_period_ticks: int = DEFAULT_MIN_PERIOD_TICKS,
    now_tick: int | None = None,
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

    Raises:
        ReverseError: the route is empty, already a reverse route, or a parameter is bad.
    """
    if route.kind is not RouteKind.DIRECT:
        raise ReverseError(
            "this route is already a reverse route; reverse the direct route it came from."
        )
    if not route.scenes:
        raise ReverseError("the route has no scenes; an empty route cannot be reversed.")
    if min_period_ticks < 0:
        raise ReverseError(f"min_period must be >= 0 ticks, got {min_period_ticks}.")
    last = route.scenes[-1]
    now = last.t_end_tick if now_tick is None else now_tick
    if now < 0:
        raise ReverseError(f"now must be a tick >= 0, got {now}.")

    period2 = last.period_ticks
    heading2 = last.heading_deg
    back: list[Scene] = []
    for line in reversed(route.scenes[:-1]):
        heading2 = wrap_heading_deg(heading2 + 180.0)
        heading1, period1 = line.heading_deg, line.period_ticks
        t = now + period2
        if period2 >= min_period_ticks:
            back.append(
                Scene(
                    t_start_tick=t - period2,
                    t_end_tick=t,
                    heading_deg=heading2,
                    compass_deg=wrap_heading_deg(line.compass_deg + 180.0),
                    landmarks=mirror_landmarks(line.landmarks),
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
    meta = {
        **route.meta,
        "reverse": {
            "min_period_ticks": min_period_ticks,
            "now_tick": last.t_end_tick if now_tick is None else now_tick,
            "direct_scenes": len(route.scenes),
            "kept_scenes": len(back) - 1,
        },
    }
    return Route(kind=RouteKind.REVERSE, goal=Goal.BASE, scenes=tuple(back), meta=meta)
