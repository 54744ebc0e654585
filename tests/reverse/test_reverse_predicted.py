"""``reverse_route(..., method=Predicted(...))`` against geometry worked out by hand.

Direct route, speed 1 cell per tick, laid out from P0 = (0, 0) (x east, y north):
  S0 [0,10]  heading 0 (north), compass 0, from P0 = (0, 0):
       A{1} ref left at (10, 12):  bearing atan2(10, 12) = 39.806, distance sqrt(244) = 15.620
       B{2}         at (-10, 17.3205): bearing -30.0, distance 20.0
       C{3}         at (30, 0):    bearing 90, distance 30
  S1 [10,30] heading 90 (east), compass 90, from P1 = (0, 10):
       D{4} ref right at (25, 14): bearing atan2(25, 4) - 90 = -9.090, distance sqrt(641) = 25.318
  S2 [30,40] heading 90, compass 90, from P2 = (20, 10): the resource ahead; ends at P3 = (30, 10)

Reverse (min period 0): the scene of S1 is followed from P3 on 90 + 180 = 270 (west), the
scene of S0 from where that walk ends, P3 + 10 cells west = P2, on 270 (S1's heading turned
round); the base scene gets S0's heading turned round, 180. At the start of each, the
animat faces the scene's reference, turned from the heading by at most 30 degrees:
  from P3 = (30, 10): D is 5 west and 4 north, at azimuth 360 - atan2(5, 4) = 308.660,
      distance sqrt(41) = 6.403, +38.660 right of the movement (270) -> kept on the right
      -> bypass "left"; the facing turns 30 of those: compass 300, D at bearing +8.660
      (with no limit on the turn: compass 308.660, D at bearing 0)
  from P2 = (20, 10): A is 10 west, 2 north: azimuth 360 - atan2(10, 2) = 281.310,
      distance sqrt(104) = 10.198, +11.310 right of 270 -> bypass "left";
      B is 30 west, 7.3205 north: azimuth 283.713, so +2.403 right of the facing,
      distance 30.880; C is 10 east, 10 south: azimuth 135, -146.3 off the facing,
      behind: dropped. Left to right: A, B.
The mirror method gives instead, for S0: B at +30, A at -39.8 (order A, B), A's bypass
"right", compass 180.
"""

from __future__ import annotations

import math

import pytest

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
from routetools.reverse import Mirror, Predicted, method_named, reverse_route, route_positions
from routetools.scene import landmark_label


def thing(object_id, dir_deg: float, dist: float, kind=ObjectKind.LANDMARK) -> SceneObject:
    return SceneObject(
        object_id, kind, Edge(dir_deg - 2, dist), Edge(dir_deg, dist), Edge(dir_deg + 2, dist)
    )


DIRECT = Route(
    kind=RouteKind.DIRECT,
    goal=Goal.RESOURCE,
    meta={"source": "hand"},
    scenes=(
        Scene(
            0,
            10,
            0.0,
            0.0,
            (
                Landmark((thing(2, -30.0, 20.0),)),
                Landmark(
                    (thing(1, math.degrees(math.atan2(10, 12)), math.hypot(10, 12)),), Bypass.LEFT
                ),
                Landmark((thing(3, 90.0, 30.0),)),
            ),
        ),
        Scene(
            10,
            30,
            90.0,
            90.0,
            (
                Landmark(
                    (thing(4, math.degrees(math.atan2(25, 4)) - 90, math.hypot(25, 4)),),
                    Bypass.RIGHT,
                ),
            ),
        ),
        Scene(
            30,
            40,
            90.0,
            90.0,
            (Landmark((thing("resource", 0.0, 10.0, ObjectKind.RESOURCE),), Bypass.NONE),),
        ),
    ),
)


def centres(scene: Scene) -> list[tuple[str, float, float]]:
    return [
        (landmark_label(lm), lm.objects[0].center.dir_deg, lm.objects[0].center.dist_cells)
        for lm in scene.landmarks
    ]


def test_the_layout_by_dead_reckoning() -> None:
    points = route_positions(DIRECT, 1.0)
    flat = [value for point in points for value in point]
    assert flat == pytest.approx([0, 0, 0, 10, 20, 10, 30, 10])


def test_predicted_scenes_match_the_hand_worked_geometry() -> None:
    back = reverse_route(DIRECT, min_period_ticks=0, method=Predicted(speed_cells_per_tick=1.0))
    # the base scene: S0's heading turned round
    assert [s.heading_deg for s in back.scenes] == [270.0, 270.0, 180.0]
    first, second, base = back.scenes
    towards_d = 360 - math.degrees(math.atan2(5, 4))  # 308.66
    assert first.compass_deg == pytest.approx(300.0)
    [(label, bearing, dist)] = centres(first)
    assert label == "{4}"
    assert bearing == pytest.approx(towards_d - 300.0)  # 8.66
    assert dist == pytest.approx(math.sqrt(41))
    assert first.reference.bypass is Bypass.LEFT
    facing = 360 - math.degrees(math.atan2(10, 2))  # 281.31
    assert second.compass_deg == pytest.approx(facing)
    (a_label, a_dir, a_dist), (b_label, b_dir, b_dist) = centres(second)
    assert (a_label, b_label) == ("{1}", "{2}")
    assert a_dir == pytest.approx(0.0, abs=1e-9)
    assert a_dist == pytest.approx(math.sqrt(104))
    north = 20 * math.cos(math.radians(30)) - 10
    assert b_dir == pytest.approx(360 - math.degrees(math.atan2(30, north)) - facing)  # 2.403
    assert b_dist == pytest.approx(math.hypot(30, north))  # 30.880
    assert second.reference.objects[0].id == 1 and second.reference.bypass is Bypass.LEFT
    for landmark in second.landmarks:  # edges stay left of the centre, right of it
        obj = landmark.objects[0]
        assert obj.left.dir_deg < obj.center.dir_deg < obj.right.dir_deg
    assert base.landmarks[0].objects[0].kind is ObjectKind.BASE
    # the record, key for key and in order: the method's parameters after the paper's
    assert list(back.meta["reverse"].items()) == [
        ("method", "predicted"),
        ("min_period_ticks", 0),
        ("now_tick", 40),  # the last scene's end
        ("direct_scenes", 3),
        ("kept_scenes", 2),
        ("sources", [1, 0]),
        ("speed_cells_per_tick", 1.0),
        ("fov_deg", 120.0),
        ("range_cells", 60.0),
        ("max_turn_deg", 30.0),
        ("mirrored_scenes", 0),
    ]
    # Ticks and periods are those of the paper's algorithm, whatever the method.
    mirror = reverse_route(DIRECT, min_period_ticks=0)
    assert [(s.t_start_tick, s.t_end_tick) for s in back.scenes] == [
        (s.t_start_tick, s.t_end_tick) for s in mirror.scenes
    ]


def test_the_turn_towards_the_reference_may_be_unlimited() -> None:
    back = reverse_route(
        DIRECT, min_period_ticks=0, method=Predicted(speed_cells_per_tick=1.0, max_turn_deg=180)
    )
    first = back.scenes[0]
    assert first.compass_deg == pytest.approx(360 - math.degrees(math.atan2(5, 4)))  # 308.66
    assert centres(first)[0][1] == pytest.approx(0.0, abs=1e-9)
    assert back.meta["reverse"]["max_turn_deg"] == 180
    with pytest.raises(ReverseError, match=r"^max_turn_deg must be in \[0, 180\] degrees"):
        Predicted(max_turn_deg=-1)


def test_a_skipped_scene_is_not_walked() -> None:
    # With a minimum period of 15 the scene of S1 (assigned S2's 10 ticks) is skipped, so the
    # walk home starts with S0's scene at P3 = (30, 10), not at P2: A is 20 west and 2 north,
    # azimuth 360 - atan2(20, 2) = 275.711 (+5.711 right of 270: faced fully), distance
    # sqrt(404); B is 40 west and 7.3205 north, +4.660 right of the facing; C is due south of
    # P3 (behind): dropped.
    back = reverse_route(DIRECT, min_period_ticks=15, method=Predicted(speed_cells_per_tick=1.0))
    kept, base = back.scenes
    facing = 360 - math.degrees(math.atan2(20, 2))
    assert kept.compass_deg == pytest.approx(facing)
    north = 20 * math.cos(math.radians(30)) - 10
    assert centres(kept) == [
        ("{1}", pytest.approx(0.0, abs=1e-9), pytest.approx(math.sqrt(404))),
        (
            "{2}",
            pytest.approx(360 - math.degrees(math.atan2(40, north)) - facing),
            pytest.approx(math.hypot(40, north)),
        ),
    ]
    assert kept.heading_deg == 270.0 and kept.reference.bypass is Bypass.LEFT
    assert base.landmarks[0].objects[0].kind is ObjectKind.BASE


def test_mirror_is_the_default_and_differs() -> None:
    mirror = reverse_route(DIRECT, min_period_ticks=0)
    assert mirror.meta["reverse"]["method"] == "mirror"
    second = mirror.scenes[1]
    assert [landmark_label(lm) for lm in second.landmarks] == ["{3}", "{1}", "{2}"]
    assert second.reference.bypass is Bypass.RIGHT and second.compass_deg == 180.0


def test_speed_scales_the_layout() -> None:
    # At 2 cells per tick P3 = (60, 10): D is 35 west and 4 north, 6.5 deg right of west.
    back = reverse_route(DIRECT, min_period_ticks=0, method=Predicted(speed_cells_per_tick=2.0))
    [(_, _, dist)] = centres(back.scenes[0])
    assert dist == pytest.approx(math.hypot(35, 4))
    assert back.scenes[0].compass_deg == pytest.approx(360 - math.degrees(math.atan2(35, 4)))


def test_a_reference_beyond_range_is_predicted_from_where_it_comes_into_range() -> None:
    # With a 5-cell range, A (10.2 cells from P2) is out of range where the S0 scene starts;
    # 6 cells on (steps of 2), at (14, 10), it is sqrt(20) = 4.47 away, and B (25.1 away)
    # is dropped. D, 6.4 cells from P3, is 5 cells away 2 cells on, at (28, 10).
    back = reverse_route(
        DIRECT, min_period_ticks=0, method=Predicted(range_cells=5.0, speed_cells_per_tick=1.0)
    )
    first, second, _ = back.scenes
    assert [lm.objects[0].id for lm in second.landmarks] == [1]
    assert centres(second)[0][2] == pytest.approx(math.sqrt(20))
    assert centres(first)[0][2] == pytest.approx(5.0)
    assert back.meta["reverse"]["mirrored_scenes"] == 0
    # With a 1-cell range nothing is ever in range: both scenes are mirrored.
    never = reverse_route(
        DIRECT, min_period_ticks=0, method=Predicted(range_cells=1.0, speed_cells_per_tick=1.0)
    )
    mirror = reverse_route(DIRECT, min_period_ticks=0)
    assert never.scenes[:2] == mirror.scenes[:2]
    assert never.meta["reverse"]["mirrored_scenes"] == 2


def test_bad_method_and_speed_are_refused() -> None:
    with pytest.raises(ReverseError, match="method must be one of mirror, predicted") as caught:
        method_named("flip")
    assert caught.value.parameter == "method"
    with pytest.raises(
        ReverseError, match=r"^speed_cells_per_tick must be a number of cells per tick > 0"
    ) as caught:
        Predicted(speed_cells_per_tick=0)
    assert caught.value.parameter == "speed_cells_per_tick"


def test_the_reverse_command_takes_the_method(tmp_path) -> None:
    from typer.testing import CliRunner

    from routetools.cli.main import app
    from routetools.io.routefile import dumps_route, load_route

    direct = tmp_path / "direct.json"
    direct.write_text(dumps_route(DIRECT), encoding="utf-8")
    runner = CliRunner()
    methods = {"mirror": ([], Mirror()), "predicted": (["--speed", "1"], Predicted(1.0))}
    for name, (speed, method) in methods.items():
        out = tmp_path / f"{name}.json"
        args = ["reverse", str(direct), "-o", str(out), "--min-period", "0", "--method", name]
        result = runner.invoke(app, [*args, *speed])
        assert result.exit_code == 0, result.output
        expected = reverse_route(load_route(direct), min_period_ticks=0, method=method)
        assert out.read_text(encoding="utf-8") == dumps_route(expected)
    bad = runner.invoke(
        app, ["reverse", str(direct), "-o", str(tmp_path / "x.json"), "--method", "flip"]
    )
    # a bad option value is a usage error, refused by the parser
    assert bad.exit_code == 2 and "'flip' is not one of 'mirror', 'predicted'" in bad.output
    assert not (tmp_path / "x.json").exists()


def test_the_reverse_command_refuses_a_speed_for_the_mirror(tmp_path) -> None:
    """``--speed`` is the predicted method's: given with the mirror (the default method),
    it would change nothing, so the command says so instead of ignoring it."""
    from typer.testing import CliRunner

    from routetools.cli.main import app
    from routetools.io.routefile import dumps_route

    direct = tmp_path / "direct.json"
    direct.write_text(dumps_route(DIRECT), encoding="utf-8")
    for method in ([], ["--method", "mirror"]):
        args = ["reverse", str(direct), "-o", str(tmp_path / "x.json"), *method, "--speed", "1"]
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 2 and "Traceback" not in result.output
        assert (
            "--speed applies only with --method predicted (the mirrored views need no speed); "
            "add --method predicted or drop --speed."
        ) in " ".join(result.stderr.split())
        assert not (tmp_path / "x.json").exists()


def test_a_scene_of_the_resource_on_the_way_gets_a_landmark_for_the_way_home() -> None:
    # S0 as above but memorised with the resource (a glimpse, at A's place (10, 12)) as its
    # reference and B{2} as its only other landmark. The way home passes no resource: from
    # P2 = (20, 10) on 270 the reference is B, the landmark nearest P2 (30.880 cells;
    # azimuth 283.713, +13.713 right of 270: faced fully, kept on the right -> "left"); the
    # resource, 10 west and 2 north (azimuth 281.310), is seen 2.403 left of B.
    glimpse = Scene(
        0,
        10,
        0.0,
        0.0,
        (
            Landmark((thing(2, -30.0, 20.0),)),
            Landmark(
                (
                    thing(
                        "resource",
                        math.degrees(math.atan2(10, 12)),
                        math.hypot(10, 12),
                        ObjectKind.RESOURCE,
                    ),
                ),
                Bypass.NONE,
            ),
        ),
    )
    direct = Route(DIRECT.kind, DIRECT.goal, (glimpse, *DIRECT.scenes[1:]), DIRECT.meta)
    back = reverse_route(direct, min_period_ticks=0, method=Predicted(speed_cells_per_tick=1.0))
    second = back.scenes[1]
    north = 20 * math.cos(math.radians(30)) - 10
    facing = 360 - math.degrees(math.atan2(30, north))
    assert second.compass_deg == pytest.approx(facing)
    assert centres(second) == [
        (
            "{resource}",
            pytest.approx(360 - math.degrees(math.atan2(10, 2)) - facing),
            pytest.approx(math.sqrt(104)),
        ),
        ("{2}", pytest.approx(0.0, abs=1e-9), pytest.approx(math.hypot(30, north))),
    ]
    assert second.reference.objects[0].id == 2 and second.reference.bypass is Bypass.LEFT
    # the paper's mirror keeps the resource as the reference
    mirrored = reverse_route(direct, min_period_ticks=0).scenes[1]
    assert mirrored.reference.objects[0].kind is ObjectKind.RESOURCE
