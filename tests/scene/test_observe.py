"""Objects from sightings, and landmarks as compact groups, on hand-placed layouts."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routetools.errors import SceneError
from routetools.io.rundir import read_run, write_run
from routetools.model import Edge, ObjectKind, SceneObject
from routetools.scene import (
    SceneConfig,
    default_scene_config,
    group_landmarks,
    object_distance_cells,
    objects_from_sightings,
    observe,
)
from tests.factories.runs import sightings_table
from tests.factories.scene import Disc, Pose, make_run, seen_object, view

ORIGIN = Pose(0, 0.0, 0.0, 0.0)


def ids_of(landmarks) -> list[list]:
    return [[obj.id for obj in lm.objects] for lm in landmarks]


def world_points(obj: SceneObject, pose: Pose = ORIGIN) -> list[tuple[float, float]]:
    """Edge points back in world coordinates (sin/cos, not the law of cosines)."""
    out = []
    for edge in (obj.left, obj.center, obj.right):
        angle = math.radians(pose.heading + edge.dir_deg)
        dist = edge.dist_cells
        out.append((pose.x + dist * math.sin(angle), pose.y + dist * math.cos(angle)))
    return out


def world_gap(a: SceneObject, b: SceneObject) -> float:
    return min(math.dist(p, q) for p in world_points(a) for q in world_points(b))


def test_hand_layout_groups_a_chain_and_keeps_goals_apart() -> None:
    # Discs (radius 0.5) seen from the origin looking north; Delta = 8 cells.
    # 1 (-12, 30) and 2 (-7, 31) are ~5 apart, 2 and 3 (-1, 32) ~6 apart, 1 and 3 ~11 apart:
    # one landmark because every member has another within Delta (a chain).
    # 4 (15, 30) is 16 from 3: alone. The resource (16, 31) is 1.4 from 4 but a goal object,
    # never grouped. The landmark 5 (-30, -10) is behind the animat but still an object.
    discs = [
        Disc("3", "landmark", -1, 32),
        Disc("resource", "resource", 16, 31),
        Disc("1", "landmark", -12, 30),
        Disc("4", "landmark", 15, 30),
        Disc("2", "landmark", -7, 31),
    ]
    objects = [seen_object(ORIGIN, d) for d in discs]
    a, c = objects[2], objects[0]
    assert world_gap(a, c) > 8.0  # 1 and 3 are not within Delta of each other directly
    landmarks = group_landmarks(objects, default_scene_config())
    assert ids_of(landmarks) == [[1, 2, 3], [4], ["resource"]]
    assert all(lm.bypass is None for lm in landmarks)
    # Left to right inside the group: bearings atan2(-12,30) < atan2(-7,31) < atan2(-1,32).
    dirs = [obj.center.dir_deg for obj in landmarks[0].objects]
    assert dirs == pytest.approx(
        [
            math.degrees(math.atan2(-12, 30)),
            math.degrees(math.atan2(-7, 31)),
            math.degrees(math.atan2(-1, 32)),
        ]
    )


def test_smaller_delta_splits_the_chain() -> None:
    discs = [
        Disc("1", "landmark", -12, 30),
        Disc("2", "landmark", -7, 31),
        Disc("3", "landmark", -1, 32),
    ]
    objects = [seen_object(ORIGIN, d) for d in discs]
    # Gaps (edge points, world coordinates): 1-2 about 4.6 and 2-3 about 5.5.
    gap12, gap23 = world_gap(objects[0], objects[1]), world_gap(objects[1], objects[2])
    assert 4.0 < gap12 < 5.0 < gap23 < 6.0
    assert ids_of(group_landmarks(objects, SceneConfig(delta_cells=5.0))) == [[1, 2], [3]]
    assert ids_of(group_landmarks(objects, SceneConfig(delta_cells=4.0))) == [[1], [2], [3]]


def test_law_of_cosines_distance() -> None:
    def point(dir_deg: float, dist: float) -> SceneObject:
        edge = Edge(dir_deg, dist)
        return SceneObject(1, ObjectKind.LANDMARK, edge, edge, edge)

    # 10 cells ahead and 10 cells to the right: sqrt(10^2 + 10^2).
    assert object_distance_cells(point(0, 10), point(90, 10)) == pytest.approx(math.sqrt(200))
    # Same bearing: the difference of the distances.
    assert object_distance_cells(point(-20, 10), point(-20, 14)) == pytest.approx(4.0)
    # 60 degrees apart at equal distance: an equilateral triangle.
    assert object_distance_cells(point(-30, 7), point(30, 7)) == pytest.approx(7.0)
    # Exactly Delta apart is grouped, a little more is not.
    config = SceneConfig(delta_cells=7.0)
    assert len(group_landmarks([point(-30, 7), point(30, 7)], config)) == 1
    assert len(group_landmarks([point(-30, 7), point(30.2, 7)], config)) == 2
    base = SceneObject("base", ObjectKind.BASE, None, None, None)
    assert object_distance_cells(point(0, 1), base) == math.inf


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-40, 40), st.floats(3, 60), st.floats(0.2, 2.0)),
        min_size=1,
        max_size=9,
    ),
    st.floats(2.0, 12.0),
)
def test_groups_are_compact_and_separated(positions, delta: float) -> None:
    discs = [Disc(str(i % 4), "landmark", x, y, r) for i, (x, y, r) in enumerate(positions)]
    objects = [seen_object(ORIGIN, d) for d in discs]
    landmarks = group_landmarks(objects, SceneConfig(delta_cells=delta))
    assert sorted(id(o) for lm in landmarks for o in lm.objects) == sorted(id(o) for o in objects)
    for lm in landmarks:
        centres = [o.center.dir_deg for o in lm.objects]
        assert centres == sorted(centres)
        if len(lm.objects) > 1:
            for obj in lm.objects:
                others = [o for o in lm.objects if o is not obj]
                assert min(world_gap(obj, o) for o in others) <= delta + 1e-6
    for i, first in enumerate(landmarks):
        for second in landmarks[i + 1 :]:
            for a in first.objects:
                for b in second.objects:
                    assert world_gap(a, b) > delta - 1e-6
    firsts = [lm.objects[0].center.dir_deg for lm in landmarks]
    assert firsts == sorted(firsts)


def test_objects_from_sightings_ids_edges_and_order() -> None:
    nan = float("nan")
    rows = sightings_table(
        [
            (5, "7", "landmark", 10.0, 20.0, 12.0, 19.0, 14.0, 20.0),
            (5, "red", "landmark", -30.0, 10.0, nan, nan, -26.0, 12.0),
            (5, "resource", "resource", nan, nan, 40.0, 30.0, nan, nan),
            (5, "007", "landmark", -50.0, 5.0, -49.0, 5.0, -48.0, 5.0),
            (5, "base", "base", nan, nan, nan, nan, nan, nan),
        ]
    )
    objects = objects_from_sightings(rows)
    assert [o.id for o in objects] == [7, "red", 7, "resource", "base"]
    red = objects[1]
    assert red.center == Edge(-28.0, 11.0)  # midpoint of the edges
    resource = objects[3]
    assert resource.kind is ObjectKind.RESOURCE
    assert resource.left == resource.center == resource.right == Edge(40.0, 30.0)
    assert objects[4].left is None and objects[4].center is None
    assert objects_from_sightings(rows.iloc[:0]) == ()


def test_bad_kind_is_a_scene_error() -> None:
    rows = sightings_table([(0, "1", "tree", 0.0, 1.0, 0.0, 1.0, 0.0, 1.0)])
    with pytest.raises(SceneError, match="kind 'tree'"):
        objects_from_sightings(rows)


def test_observe_on_a_run_read_back_from_disk(tmp_path: Path) -> None:
    # Two markers 1.5 cells apart at 20 cells ahead-left, one alone to the right.
    pose = Pose(0, 0.0, 0.0, 30.0)
    discs = [
        Disc("1", "landmark", 2, 20),
        Disc("2", "landmark", 3.5, 20),
        Disc("9", "landmark", 25, 10),
    ]
    write_run(tmp_path / "r", make_run([pose], discs))
    run = read_run(tmp_path / "r")
    landmarks = observe(run.sightings[run.sightings["tick"] == 0], default_scene_config())
    assert ids_of(landmarks) == [[1, 2], [9]]
    expected = view(pose, discs[2])[2]  # bearing of 9 from a 30 degree heading
    assert landmarks[1].objects[0].center.dir_deg == pytest.approx(expected)
    assert np.isclose(expected, math.degrees(math.atan2(25, 10)) - 30)
