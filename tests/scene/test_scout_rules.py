"""The scout's reference rules (routetools/scene/scout_rules.py), worked by hand, and the
one set of defaults that the animat's settings and route building's share."""

from __future__ import annotations

import dataclasses

import pytest

from routetools.model import Bypass, Edge, Landmark, ObjectKind, SceneObject
from routetools.scene.config import SceneConfig
from routetools.scene.scout_rules import (
    at_edge,
    behind,
    follow,
    landmark_ids,
    lost,
    open_indices,
    way_back_deg,
)
from routetools.sim.config import ControlConfig


def seen(
    object_id: int | str, dir_deg: float, dist: float, kind: ObjectKind = ObjectKind.LANDMARK
) -> Landmark:
    """A landmark of one object seen as a point at ``dir_deg``, ``dist``."""
    point = Edge(dir_deg, dist)
    return Landmark(objects=(SceneObject(object_id, kind, point, point, point),))


def test_the_bypass_side_of_a_bearing_and_the_way_back() -> None:
    # on the right (or straight ahead) it is kept on the right: its left side is passed
    assert Bypass.of_bearing(10.0) is Bypass.LEFT
    assert Bypass.of_bearing(0.0) is Bypass.LEFT
    assert Bypass.of_bearing(-0.5) is Bypass.RIGHT
    # left on heading 90 (east), it lies back to the west, 270; 270 -> 90; 180 -> 0
    assert way_back_deg(90.0) == 270.0
    assert way_back_deg(270.0) == 90.0
    assert way_back_deg(180.0) == 0.0


def test_behind_leaves_out_a_reference_gone_around_back_the_way_the_scout_came() -> None:
    passed = [(frozenset({"3"}), 270.0)]  # 3 left on heading 90: the way back is 270
    assert behind(frozenset({"3"}), 300.0, passed, 60.0)  # 30 off the way back
    assert behind(frozenset({"3", "8"}), 210.0, passed, 60.0)  # 60 off, the cone's edge
    assert not behind(frozenset({"3"}), 200.0, passed, 60.0)  # 70 off: another 3
    assert not behind(frozenset({"4"}), 270.0, passed, 60.0)  # no id in common
    assert not behind(frozenset({"3"}), 270.0, passed, 0.0)  # 0: off, even dead on


def test_open_indices_on_a_heading() -> None:
    # heading 250: 3 at bearing 20 lies at 270, the way back to 3; 5 at -10 is new; 3 at
    # -60 lies at 190, 80 off the way back: another landmark with the same id
    view = (seen(3, 20.0, 10.0), seen(5, -10.0, 12.0), seen(3, -60.0, 20.0))
    passed = [(frozenset({"3"}), 270.0)]
    assert open_indices(view, 250.0, passed, 60.0) == [1, 2]
    assert open_indices(view, 250.0, passed, 0.0) == [0, 1, 2]
    assert open_indices(view, 250.0, (), 60.0) == [0, 1, 2]


def test_follow_takes_the_landmark_nearest_where_it_was_within_the_gate() -> None:
    right, left = seen(3, 10.0, 8.0), seen(3, -40.0, 15.0)
    resource = seen(3, 5.0, 6.0, ObjectKind.RESOURCE)  # never the reference, whatever its id
    view = (left, resource, right, seen(4, 6.0, 9.0))
    ids = frozenset({"3"})
    # heading 100, last seen at 105: 3 at bearing 10 is at 110 (gap 5), at -40 at 60 (45)
    assert follow(view, ids, 100.0, 105.0, 30.0) == (right, Edge(10.0, 8.0))
    # last seen at 80: gaps 30 (at 110, on the gate: kept) and 20 (at 60): the nearer
    assert follow(view, ids, 100.0, 80.0, 30.0) == (left, Edge(-40.0, 15.0))
    # last seen at 150: both beyond the gate
    assert follow(view, ids, 100.0, 150.0, 30.0) is None
    # across north: heading 350, bearing 10 is at 0; last seen at 355 is 5 off
    assert follow((right,), ids, 350.0, 355.0, 30.0) == (right, Edge(10.0, 8.0))
    assert follow(view, frozenset({"9"}), 100.0, 105.0, 30.0) is None
    # the animat's rule takes a goal object sharing the id too: the resource at 105, gap 0
    assert follow(view, ids, 100.0, 105.0, 30.0, goals_too=True) == (resource, Edge(5.0, 6.0))


def test_at_edge_of_the_view_on_the_bypass_side() -> None:
    # a 120 degree view with a margin of 15: within 15 of an edge is |bearing| >= 45
    assert at_edge(50.0, Bypass.LEFT, 120.0, 15.0)  # passed on its left, kept on the right
    assert at_edge(45.0, Bypass.LEFT, 120.0, 15.0)
    assert not at_edge(40.0, Bypass.LEFT, 120.0, 15.0)
    assert not at_edge(50.0, Bypass.RIGHT, 120.0, 15.0)  # the other edge
    assert at_edge(-45.0, Bypass.RIGHT, 120.0, 15.0)
    assert not at_edge(-50.0, Bypass.LEFT, 120.0, 15.0)


def test_lost_after_more_than_the_ticks_out_of_view() -> None:
    assert not lost(100, 140, 40)  # 40 ticks out of view: not yet
    assert lost(100, 141, 40)


def test_landmark_ids_compare_as_strings() -> None:
    group = Landmark(
        objects=(
            SceneObject(7, ObjectKind.LANDMARK, None, None, None),
            SceneObject("a", ObjectKind.LANDMARK, None, None, None),
        )
    )
    assert landmark_ids(group) == frozenset({"7", "a"})


@pytest.mark.parametrize(
    ("name", "documented"),  # docs/scene.md and docs/sim.md
    [
        ("passed_cone_deg", 60.0),
        ("lost_sight_ticks", 40),
        ("track_gate_deg", 30.0),
        ("pass_margin_deg", 15.0),
    ],
)
def test_the_animat_and_route_building_share_the_defaults(name: str, documented: float) -> None:
    def default(cls: type) -> object:
        return next(f.default for f in dataclasses.fields(cls) if f.name == name)

    assert default(ControlConfig) == default(SceneConfig) == documented
