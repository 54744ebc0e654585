"""Property tests of reversal over random valid direct routes."""

from __future__ import annotations

import copy

from hypothesis import given, settings
from hypothesis import strategies as st

from routetools.errors import ReverseError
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
)
from routetools.reverse import mirror_landmarks, reverse_route

dirs = st.floats(min_value=-180, max_value=180, exclude_max=True, allow_nan=False)
dists = st.floats(min_value=0, max_value=500, allow_nan=False)
headings = st.floats(min_value=0, max_value=360, exclude_max=True, allow_nan=False)


@st.composite
def objects(draw):
    a, b, c = sorted(draw(st.lists(dirs, min_size=3, max_size=3)))
    return SceneObject(
        id=draw(st.one_of(st.integers(0, 20), st.sampled_from(["red", "blue"]))),
        kind=ObjectKind.LANDMARK,
        left=Edge(a, draw(dists)),
        center=Edge(b, draw(dists)),
        right=Edge(c, draw(dists)),
    )


@st.composite
def scenes(draw, start):
    count = draw(st.integers(1, 4))
    ref = draw(st.integers(0, count - 1))
    landmarks = tuple(
        Landmark(
            objects=tuple(draw(st.lists(objects(), min_size=1, max_size=3))),
            bypass=draw(st.sampled_from([Bypass.LEFT, Bypass.RIGHT])) if i == ref else None,
        )
        for i in range(count)
    )
    period = draw(st.integers(0, 200))
    return Scene(start, start + period, draw(headings), draw(headings), landmarks)


@st.composite
def routes(draw):
    n = draw(st.integers(1, 8))
    out, t = [], draw(st.integers(0, 1000))
    for _ in range(n):
        scene = draw(scenes(t))
        out.append(scene)
        t = scene.t_end_tick + draw(st.integers(0, 5))
    return Route(RouteKind.DIRECT, Goal.RESOURCE, tuple(out), {"k": [1, 2]})


def periods_assigned(route):
    """By the algorithm: direct scene i (i < last) is assigned the period of scene i+1."""
    return [route.scenes[i + 1].period_ticks for i in range(len(route.scenes) - 1)]


@settings(max_examples=200, deadline=None)
@given(routes(), st.integers(0, 120))
def test_reverse_properties(route, min_period):
    snapshot = copy.deepcopy(route)
    back = reverse_route(route, min_period_ticks=min_period)
    kept = sum(p >= min_period for p in periods_assigned(route))
    assert len(back.scenes) == kept + 1
    last = back.scenes[-1]
    assert [o.kind for lm in last.landmarks for o in lm.objects] == [ObjectKind.BASE]
    assert last.landmarks[0].bypass is Bypass.NONE
    assert back.kind is RouteKind.REVERSE and back.goal is Goal.BASE
    for scene in back.scenes:
        assert 0 <= scene.heading_deg < 360
        assert 0 <= scene.compass_deg < 360
        assert scene.t_end_tick >= scene.t_start_tick
        assert sum(lm.bypass is not None for lm in scene.landmarks) == 1
        for lm in scene.landmarks:
            for o in lm.objects:
                for e in (o.left, o.center, o.right):
                    assert e is None or -180 <= e.dir_deg < 180
    starts = [s.t_start_tick for s in back.scenes]
    assert starts == sorted(starts)
    assert route == snapshot


@settings(max_examples=200, deadline=None)
@given(routes())
def test_mirroring_twice_restores_geometry(route):
    for scene in route.scenes:
        assert mirror_landmarks(mirror_landmarks(scene.landmarks)) == scene.landmarks


@given(routes())
def test_reverse_of_reverse_is_refused(route):
    back = reverse_route(route)
    try:
        reverse_route(back)
    except ReverseError as err:
        assert "already a reverse route" in str(err)
    else:
        raise AssertionError("reversing a reverse route must fail")


def test_one_scene_route_reverses_to_base_scene_alone():
    scene = Scene(
        10,
        60,
        90.0,
        91.0,
        (
            Landmark(
                (
                    SceneObject(
                        "resource", ObjectKind.RESOURCE, Edge(-1, 5), Edge(0, 4), Edge(1, 5)
                    ),
                ),
                Bypass.NONE,
            ),
        ),
    )
    back = reverse_route(Route(RouteKind.DIRECT, Goal.RESOURCE, (scene,)))
    assert len(back.scenes) == 1
    base = back.scenes[0]
    assert (base.t_start_tick, base.t_end_tick, base.heading_deg, base.compass_deg) == (
        60,
        110,
        270.0,
        270.0,
    )


def test_empty_route_is_an_error():
    try:
        reverse_route(Route(RouteKind.DIRECT, Goal.RESOURCE, ()))
    except ReverseError as err:
        assert "no scenes" in str(err)
    else:
        raise AssertionError("an empty route must fail")


def test_mirror_of_minus_180_stays_in_range():
    assert Edge(-180.0, 1.0).mirrored() == Edge(-180.0, 1.0)
    assert Edge(0.0, 1.0).mirrored().dir_deg == 0.0
