"""Scene matching: the properties the method needs, on hand-made and generated scenes."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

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
)
from routetools.reverse import reverse_route
from routetools.scene import default_scene_config, group_landmarks, match_scene
from tests.factories.scene import Disc, Pose, seen_object, visible

CONFIG = default_scene_config()


def obj(oid, dir_deg: float, dist: float, kind: str = "landmark", half: float = 2.0) -> SceneObject:
    return SceneObject(
        oid,
        ObjectKind(kind),
        Edge(dir_deg - half, dist + 0.3),
        Edge(dir_deg, dist),
        Edge(dir_deg + half, dist + 0.3),
    )


def lm(*objects: SceneObject, bypass: Bypass | None = None) -> Landmark:
    return Landmark(objects=tuple(objects), bypass=bypass)


def scene(landmarks, compass: float = 40.0) -> Scene:
    return Scene(0, 100, compass, compass, tuple(landmarks))


# A memorised scene: {2} left and far, reference {1,3} ahead, {4} right and close.
MEMORISED = scene(
    [
        lm(obj(2, -35, 30)),
        lm(obj(1, -3, 22), obj(3, 4, 23), bypass=Bypass.LEFT),
        lm(obj(4, 40, 12)),
    ]
)


def test_a_scene_matches_itself_with_the_top_score() -> None:
    result = match_scene(MEMORISED, MEMORISED.landmarks, 40.0, CONFIG)
    assert result.matched
    assert result.score == 1.0
    assert result.correspondence == ((0, 0), (1, 1), (2, 2))
    assert result.reference_index == 1
    assert "reference landmark {1,3} found as observed #1" in result.reasons
    assert "order {2} left of {1,3} held" in result.reasons
    assert result.reasons[-1].startswith("matched: score 1.00")


def test_unrelated_objects_lower_the_score_but_keep_the_match() -> None:
    extra = [lm(obj(9, -55, 40)), *MEMORISED.landmarks, lm(obj(8, 55, 35))]
    result = match_scene(MEMORISED, extra, 40.0, CONFIG)
    assert result.matched
    assert 0.6 <= result.score < 1.0
    assert result.reference_index == 2  # shifted by the unrelated landmark on the left
    assert result.correspondence == ((0, 1), (1, 2), (2, 3))
    assert "observed #0 {9} is not in the memorised scene" in result.reasons
    more = match_scene(MEMORISED, [*extra, lm(obj(7, 58, 50))], 40.0, CONFIG)
    assert more.matched and more.score < result.score


def test_removing_the_reference_breaks_the_match() -> None:
    without = [MEMORISED.landmarks[0], MEMORISED.landmarks[2]]
    result = match_scene(MEMORISED, without, 40.0, CONFIG)
    assert not result.matched
    assert result.reference_index is None
    assert result.correspondence[1] == (1, None)
    assert "reference landmark {1,3} not found" in result.reasons[-1]


def test_left_right_swap_is_detected_and_named() -> None:
    # {2} and {4} exchange places: {4} now far left, {2} right.
    swapped = [lm(obj(4, -35, 30)), MEMORISED.landmarks[1], lm(obj(2, 40, 12))]
    result = match_scene(MEMORISED, swapped, 40.0, CONFIG)
    assert not result.matched
    assert result.correspondence == ((0, 2), (1, 1), (2, 0))
    failed = [r for r in result.reasons if "failed" in r and r.startswith("order")]
    assert "order {2} left of {4} failed: observed #2 is right of #0 (swapped left-right)" in failed
    assert any("{2} left of {1,3} failed" in r for r in failed)
    assert "left-right order violation" in result.reasons[-1]
    assert result.score < 1.0


def test_small_bearing_noise_is_not_a_swap() -> None:
    # Two landmarks 3 degrees apart exchange order: within order_tolerance_deg (5).
    memorised = scene([lm(obj(1, -1, 20), bypass=Bypass.RIGHT), lm(obj(2, 2, 30))])
    observed = [lm(obj(2, -0.5, 30)), lm(obj(1, 0.5, 20))]
    result = match_scene(memorised, observed, 40.0, CONFIG)
    assert result.matched
    assert result.correspondence == ((0, 1), (1, 0))


@pytest.mark.parametrize(
    ("compass", "matched", "reason"),
    [
        (40.0, True, "compass 40.0 vs 40.0 within tolerance 30"),
        (69.0, True, "compass 69.0 vs 40.0 within tolerance 30"),
        (71.0, False, "compass 71.0 vs 40.0 beyond tolerance 30"),
        (12.0, True, "compass 12.0 vs 40.0 within tolerance 30"),
        (5.0, False, "compass 5.0 vs 40.0 beyond tolerance 30"),
        (None, True, "compass unknown (observed reading missing), not checked"),
        (math.nan, True, "compass unknown (observed reading missing), not checked"),
    ],
)
def test_compass_tolerance(compass, matched: bool, reason: str) -> None:
    result = match_scene(MEMORISED, MEMORISED.landmarks, compass, CONFIG)
    assert result.matched is matched
    assert any(reason in r for r in result.reasons)


@pytest.mark.parametrize(
    ("memorised_deg", "compass"),
    [(40.0, 70.0), (40.0, 10.0), (350.0, 20.0), (20.0, 350.0)],
    ids=["30-right", "30-left", "30-across-north", "30-across-north-left"],
)
def test_compass_exactly_at_the_tolerance_matches(memorised_deg: float, compass: float) -> None:
    # the tolerance (30) is the largest difference that still matches: readings exactly 30
    # degrees apart (exact in binary floating point) are within it
    memorised = dataclasses.replace(MEMORISED, compass_deg=memorised_deg)
    assert CONFIG.compass_tolerance_deg == 30.0
    result = match_scene(memorised, memorised.landmarks, compass, CONFIG)
    assert result.matched
    assert any(
        f"compass {compass:.1f} vs {memorised_deg:.1f} within tolerance 30" in r
        for r in result.reasons
    )
    # one hundredth of a degree more is beyond it
    beyond = compass + (0.01 if wrap_dir_deg(compass - memorised_deg) > 0 else -0.01)
    assert not match_scene(memorised, memorised.landmarks, beyond % 360.0, CONFIG).matched


def test_compass_wraps_around_north() -> None:
    north = dataclasses.replace(MEMORISED, compass_deg=350.0)
    assert match_scene(north, north.landmarks, 15.0, CONFIG).matched  # 25 degrees apart
    assert not match_scene(north, north.landmarks, 25.0, CONFIG).matched  # 35 apart


def test_identical_landmarks_get_the_order_consistent_assignment() -> None:
    # Ids need not be unique: three markers "5" and the reference is the middle one.
    memorised = scene(
        [lm(obj(5, -30, 20)), lm(obj(5, 0, 25), bypass=Bypass.RIGHT), lm(obj(5, 30, 20))]
    )
    observed = [lm(obj(5, -24, 21)), lm(obj(5, 6, 24)), lm(obj(5, 36, 22))]
    result = match_scene(memorised, observed, 40.0, CONFIG)
    assert result.matched
    assert result.correspondence == ((0, 0), (1, 1), (2, 2))
    assert result.reference_index == 1


def test_goal_objects_match_by_kind() -> None:
    memorised = scene([lm(obj("resource", 0, 15, kind="resource"), bypass=Bypass.NONE)])
    observed = [lm(obj(3, -30, 20)), lm(obj("food", 5, 14, kind="resource"))]
    result = match_scene(memorised, observed, 40.0, CONFIG)
    assert result.matched and result.reference_index == 1
    not_goal = [lm(obj("resource", 5, 14))]  # same id, but a plain landmark
    assert not match_scene(memorised, not_goal, 40.0, CONFIG).matched


def test_a_split_group_still_finds_the_reference() -> None:
    # The reference {1,3} is seen as two landmarks {1} and {3}: similarity 2*1/(2+1).
    observed = [
        MEMORISED.landmarks[0],
        lm(obj(1, -3, 22)),
        lm(obj(3, 9, 23)),
        MEMORISED.landmarks[2],
    ]
    result = match_scene(MEMORISED, observed, 40.0, CONFIG)
    assert result.reference_index in (1, 2)
    assert any("similarity 0.67" in r for r in result.reasons)


def test_nothing_seen() -> None:
    result = match_scene(MEMORISED, [], 40.0, CONFIG)
    assert not result.matched and result.score < 0.5
    assert result.correspondence == ((0, None), (1, None), (2, None))


def test_explain_false_gives_the_same_verdict() -> None:
    observed = [lm(obj(9, -55, 40)), *MEMORISED.landmarks]
    full = match_scene(MEMORISED, observed, 50.0, CONFIG)
    quiet = match_scene(MEMORISED, observed, 50.0, CONFIG, explain=False)
    assert (quiet.matched, quiet.score, quiet.correspondence) == (
        full.matched,
        full.score,
        full.correspondence,
    )
    assert len(quiet.reasons) < len(full.reasons)


@st.composite
def scenes(draw):
    count = draw(st.integers(1, 6))
    dirs = sorted(draw(st.lists(st.floats(-58, 58), min_size=count, max_size=count, unique=True)))
    landmarks = []
    for d in dirs:
        oid = draw(st.integers(1, 4))
        landmarks.append(lm(obj(oid, d, draw(st.floats(2, 60)), half=0.5)))
    ref = draw(st.integers(0, count - 1))
    landmarks[ref] = dataclasses.replace(
        landmarks[ref], bypass=draw(st.sampled_from([Bypass.LEFT, Bypass.RIGHT]))
    )
    return scene(landmarks, compass=draw(st.floats(0, 359.9)))


@settings(max_examples=80, deadline=None)
@given(scenes())
def test_every_scene_matches_itself_exactly(memorised: Scene) -> None:
    result = match_scene(memorised, memorised.landmarks, memorised.compass_deg, CONFIG)
    assert result.matched
    assert result.score == 1.0
    assert result.reference_index == memorised.reference_index


@settings(max_examples=80, deadline=None)
@given(scenes(), scenes(), st.floats(0, 359.9) | st.none())
def test_scores_stay_in_range(memorised: Scene, other: Scene, compass) -> None:
    result = match_scene(memorised, other.landmarks, compass, CONFIG)
    assert 0.0 <= result.score <= 1.0
    if result.matched:
        assert result.reference_index is not None
    assert len(result.correspondence) == len(memorised.landmarks)
    observed = [j for _, j in result.correspondence if j is not None]
    assert len(observed) == len(set(observed))


def test_a_mirrored_view_matches_the_reversed_routes_scene() -> None:
    # Landmarks on the line y = 50. Going out the animat is at (0, 20) heading north; coming
    # back it is at (0, 80) heading south. Reflection in y = 50 maps one pose onto the other
    # and keeps the landmarks in place, so every bearing is negated: the mirrored view.
    discs = [
        Disc("1", "landmark", -20, 50),
        Disc("2", "landmark", -3, 50),
        Disc("3", "landmark", 1, 50),
        Disc("4", "landmark", 25, 50),
    ]
    out_pose, back_pose = Pose(0, 0.0, 20.0, 0.0), Pose(500, 0.0, 80.0, 180.0)
    assert all(visible(out_pose, d) and visible(back_pose, d) for d in discs)
    out_view = group_landmarks([seen_object(out_pose, d) for d in discs], CONFIG)
    assert [[o.id for o in x.objects] for x in out_view] == [[1], [2, 3], [4]]
    first = Scene(
        0,
        120,
        0.0,
        0.0,
        (out_view[0], dataclasses.replace(out_view[1], bypass=Bypass.LEFT), out_view[2]),
    )
    goal = Scene(
        120, 200, 90.0, 90.0, (lm(obj("resource", 0, 10, kind="resource"), bypass=Bypass.NONE),)
    )
    direct = Route(RouteKind.DIRECT, Goal.RESOURCE, (first, goal))
    back = reverse_route(direct, min_period_ticks=0)
    reversed_scene = back.scenes[0]
    back_view = group_landmarks([seen_object(back_pose, d) for d in discs], CONFIG)
    # Coming back, {4} is on the left and {1} on the right.
    assert [[o.id for o in x.objects] for x in back_view] == [[4], [3, 2], [1]]
    result = match_scene(reversed_scene, back_view, 180.0, CONFIG)
    assert result.matched
    assert result.score == pytest.approx(1.0)
    assert result.reference_index == 1
    assert reversed_scene.reference.bypass is Bypass.RIGHT  # mirrored from left
    # The direct scene itself does not match the view from the other side.
    assert not match_scene(first, back_view, 180.0, CONFIG).matched
