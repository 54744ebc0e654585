"""Replay over hand-built runs whose expected verdicts are worked out by hand.

The sample route's scenes start at ticks 0, 120, 150 and 260 with periods 120, 30, 110 and
70; default settings: lost after 60 + 1.5 * period of the last recognised scene.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from routetools.io.rundir import read_run
from routetools.model import Bypass, Goal, Landmark, Route, RouteKind, Scene
from routetools.replay import (
    Ending,
    ReplayConfig,
    Verdict,
    replay_route,
    select_frames,
)
from routetools.replay.core import (
    last_route_scene,
    loss_limit_ticks,
    outcome_document,
    route_followed,
)
from routetools.replay.records import Loss
from routetools.reverse import BASE_OBJECT, reverse_route
from routetools.scene import default_scene_config


def test_run_that_follows_the_route_reaches_the_goal(tmp_path, sample_route, build_following):
    run = read_run(build_following(tmp_path / "run", sample_route))
    result = replay_route(sample_route, run, default_scene_config(), ReplayConfig())

    assert [(r.scene, r.tick) for r in result.recognised] == [(0, 0), (1, 120), (2, 150), (3, 260)]
    assert result.reached_goal is True
    assert result.ending is Ending.REACHED_GOAL
    assert result.goal_tick == 325 and result.goal_how == "sighting"
    assert result.lost is None
    frame = result.timeline_frame()
    assert list(frame.columns) == ["tick", "scene", "score", "next_score", "verdict", "reasons"]
    # Replay stops at the goal: ticks 0..325.
    assert frame["tick"].tolist() == list(range(326))
    by_tick = frame.set_index("tick")
    assert by_tick.loc[0, "verdict"] == "matched" and by_tick.loc[0, "score"] == 1.0
    assert by_tick.loc[9, "verdict"] == "matched"
    assert by_tick.loc[10, "verdict"] == "searching"
    for tick, scene in ((120, 1), (150, 2), (260, 3)):
        assert by_tick.loc[tick, "verdict"] == "advanced"
        assert by_tick.loc[tick, "scene"] == scene
        assert by_tick.loc[tick - 1, "scene"] == scene - 1
    assert by_tick.loc[325, "verdict"] == "reached_goal"
    assert "goal (resource) seen 2.0 cells away" in by_tick.loc[325, "reasons"]
    assert "reference landmark {1,3} not found" in by_tick.loc[10, "reasons"]


def test_run_that_went_elsewhere_is_lost_at_the_expected_scene_and_tick(
    tmp_path, sample_route, build_following
):
    # Scenes 0 and 1 seen (scene 1 at ticks 120..129); from tick 150 only landmarks 7, 8.
    path = build_following(
        tmp_path / "run", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    result = replay_route(sample_route, read_run(path), default_scene_config(), ReplayConfig())
    # Last progress at tick 129; allowance 60 + 1.5 * 30 = 105 ticks: lost at 129 + 106.
    assert result.lost is not None
    assert (result.lost.scene, result.lost.tick) == (1, 235)
    assert "neither scene 1 nor scene 2 matched for 106 ticks (allowed 105)" in result.lost.why
    assert "reference landmark {4} not found" in result.lost.why
    assert result.reached_goal is False and result.ending is Ending.LOST
    assert [(r.scene, r.tick) for r in result.recognised] == [(0, 0), (1, 120)]
    # The replay goes on searching; a second loss would need 105 more ticks (340 > 330).
    assert len(result.losses) == 1
    frame = result.timeline_frame().set_index("tick")
    assert frame.index[-1] == 330 and frame.loc[330, "verdict"] == "searching"
    assert frame.loc[235, "verdict"] == "lost"
    assert (frame["verdict"] == "lost").sum() == 1

    strict = replay_route(
        sample_route, read_run(path), default_scene_config(), ReplayConfig(stop_at_loss=True)
    )
    assert strict.timeline[-1].tick == 235 and strict.ending is Ending.LOST


def test_lost_allowance_follows_the_settings(tmp_path, sample_route, build_following):
    path = build_following(
        tmp_path / "run", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    config = ReplayConfig(lost_after_ticks=10, period_factor=0.0)
    result = replay_route(sample_route, read_run(path), default_scene_config(), config)
    # Scene 0 is seen at ticks 0..9 and scene 1 only from tick 120: lost at 9 + 11, then
    # every 11 ticks (31, 42, ..., 119) until scene 1 matches at 120; lost again at 140.
    assert [(x.scene, x.tick) for x in result.losses[:3]] == [(0, 20), (0, 31), (0, 42)]
    assert (1, 120) in [(r.scene, r.tick) for r in result.recognised]
    assert (1, 140) in [(x.scene, x.tick) for x in result.losses]
    assert [x.tick for x in result.losses if x.tick < 120] == list(range(20, 120, 11))
    config = ReplayConfig(lost_after_ticks=100, period_factor=0.1)
    result = replay_route(sample_route, read_run(path), default_scene_config(), config)
    # Allowance after scene 0: 100 + 0.1 * 120 = 112 >= 110; after scene 1: 100 + 3 = 103.
    assert (result.lost.scene, result.lost.tick) == (1, 233)  # 129 + 104


def test_the_loss_limit_is_whole_ticks_rounded_up() -> None:
    # 60 + 1.5 * 103 = 214.5: a wait of 215 ticks is allowed (the sample demo's edge)
    assert loss_limit_ticks(ReplayConfig(), 103) == 215
    assert loss_limit_ticks(ReplayConfig(), 100) == 210
    # 60 + 0.1 * 30 is 63.000000000000004 in floating point: still 63
    assert loss_limit_ticks(ReplayConfig(period_factor=0.1), 30) == 63


def test_a_wait_at_the_loss_limit_is_not_a_loss(tmp_path, sample_route, build_following):
    path = build_following(
        tmp_path / "run", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    # Last progress at tick 129; after scene 1 (gap 30): 60 + 1.25 * 30 = 97.5, 98 whole
    # ticks: tick 227 (a wait of 98) still searching, lost at tick 228 (99)
    config = ReplayConfig(period_factor=1.25)
    result = replay_route(sample_route, read_run(path), default_scene_config(), config)
    assert (result.lost.scene, result.lost.tick) == (1, 228)
    assert "matched for 99 ticks (allowed 98)" in result.lost.why
    frame = result.timeline_frame().set_index("tick")
    assert frame.loc[227, "verdict"] == "searching"


def test_first_scene_never_seen_is_lost_at_scene_zero(
    tmp_path, sample_route, build_run, one_sighting
):
    rows = [one_sighting(t, 9, "landmark", 0.0, 20.0) for t in range(100)]
    run = read_run(build_run(tmp_path / "run", range(100), [40.0] * 100, rows))
    result = replay_route(sample_route, run, default_scene_config(), ReplayConfig())
    assert (result.lost.scene, result.lost.tick) == (0, 61)  # allowance 60 from tick 0
    assert "scene 0 was never recognised" in result.lost.why
    assert result.recognised == ()


def test_mirror_reverse_scene_is_awaited_for_its_period(
    tmp_path, sample_route, build_run, one_sighting
):
    # The sample route reversed at its end (tick 330, min period 50): scene 2 mirrored on
    # [330, 400], scene 1 on [400, 510], scene 0 skipped (30 < 50), the base from 540. The
    # mirrored view is memorised at the far end of its segment: before anything is
    # recognised the allowance is 60 + 1.5 * (400 - 330) = 165 ticks. A ``predicted``
    # first scene is expected where the return starts: 60 + 1.5 * 0.
    back = reverse_route(sample_route)
    assert [(s.t_start_tick, s.period_ticks) for s in back.scenes[:2]] == [(330, 70), (400, 110)]
    ticks = range(330, 600)
    rows = [one_sighting(t, 9, "landmark", 0.0, 20.0) for t in ticks]
    run = read_run(build_run(tmp_path / "run", ticks, [40.0] * len(ticks), rows))
    mirror = replay_route(back, run, default_scene_config(), ReplayConfig())
    assert (mirror.lost.scene, mirror.lost.tick) == (0, 330 + 166)
    meta = {**back.meta, "reverse": {**back.meta["reverse"], "method": "predicted"}}
    predicted = replay_route(
        dataclasses.replace(back, meta=meta), run, default_scene_config(), ReplayConfig()
    )
    assert (predicted.lost.scene, predicted.lost.tick) == (0, 330 + 61)


def test_a_glimpse_of_the_next_scene_does_not_skip_the_active_one(
    tmp_path, sample_route, build_run, scene_sightings
):
    # Scene 1's view at ticks 10-19 (before scene 0 was recognised), scene 0's at 30-39,
    # scene 1's again at 120-129; the compass reads each scene's own compass while it is
    # shown. The route's gap from scene 0 to scene 1 is 120 ticks (t_start 0 -> 120): with
    # skip_fraction 0.5 the next scene may replace an unrecognised active one from tick 60.
    scenes = sample_route.scenes
    shown = {
        **dict.fromkeys(range(10, 20), 1),
        **dict.fromkeys(range(30, 40), 0),
        **dict.fromkeys(range(120, 130), 1),
    }
    ticks = range(0, 140)
    compass = [scenes[shown.get(t, 0)].compass_deg for t in ticks]
    rows = [row for t, k in shown.items() for row in scene_sightings(scenes[k], t)]
    run = read_run(build_run(tmp_path / "run", ticks, compass, rows))
    result = replay_route(sample_route, run, default_scene_config(), ReplayConfig())
    assert [(r.scene, r.tick) for r in result.recognised] == [(0, 30), (1, 120)]
    eager = replay_route(sample_route, run, default_scene_config(), ReplayConfig(skip_fraction=0.0))
    assert [(r.scene, r.tick) for r in eager.recognised] == [(1, 10)]
    frame = result.timeline_frame().set_index("tick")
    assert frame.loc[10, "verdict"] == "searching" and frame.loc[10, "scene"] == 0


def test_run_that_ends_early_reports_neither_goal_nor_loss(tmp_path, sample_route, build_following):
    path = build_following(tmp_path / "run", sample_route, end_tick=200, goal_tick=None)
    result = replay_route(sample_route, read_run(path), default_scene_config(), ReplayConfig())
    assert result.ending is Ending.RUN_ENDED
    assert result.lost is None and not result.reached_goal
    assert result.scenes_recognised == 3


def test_passing_the_reference_makes_the_next_scene_active(
    tmp_path, sample_route, build_run, scene_sightings, one_sighting
):
    first = sample_route.scenes[0]
    rows = scene_sightings(first, 0)
    # Reference {1,3}: object 1 approached to 3 cells at tick 5, then out of sight.
    rows += [one_sighting(t, 1, "landmark", 30.0, 3.0) for t in range(1, 6)]
    run = read_run(build_run(tmp_path / "run", range(40), [first.compass_deg] * 40, rows))
    result = replay_route(sample_route, run, default_scene_config(), ReplayConfig())
    frame = result.timeline_frame().set_index("tick")
    # Last seen at tick 5, passed_gap_ticks 5: passed at tick 10.
    assert frame.loc[9, "scene"] == 0
    assert frame.loc[10, "verdict"] == Verdict.PASSED.value
    assert frame.loc[10, "scene"] == 1
    assert math.isnan(frame.loc[10, "score"])
    assert "reference landmark of scene 0 passed" in frame.loc[10, "reasons"]
    assert [r.scene for r in result.recognised] == [0]
    # With the rule off the active scene stays 0.
    off = replay_route(
        sample_route, run, default_scene_config(), ReplayConfig(passed_dist_cells=0.0)
    )
    assert set(off.timeline_frame()["scene"]) == {0}


def _base_route() -> Route:
    base = Scene(0, 50, 180.0, 180.0, (Landmark(objects=(BASE_OBJECT,), bypass=Bypass.NONE),))
    return Route(kind=RouteKind.REVERSE, goal=Goal.BASE, scenes=(base,), meta={})


def test_base_reached_by_the_runs_event(tmp_path, build_run, one_sighting):
    events = [{"tick": 30, "type": "reached_base"}]
    rows = [one_sighting(2, 99, "landmark", 0.0, 50.0)]
    run = read_run(build_run(tmp_path / "run", range(50), [180.0] * 50, rows, events=events))
    result = replay_route(_base_route(), run, default_scene_config(), ReplayConfig())
    assert result.reached_goal and result.goal_tick == 30 and result.goal_how == "event"
    ignored = replay_route(
        _base_route(),
        run,
        default_scene_config(),
        ReplayConfig(goal_events=False, lost_after_ticks=100),
    )
    assert not ignored.reached_goal and ignored.ending is Ending.RUN_ENDED


def test_goal_counts_only_after_being_away_from_it(tmp_path, build_run, one_sighting):
    # On the base at ticks 0-2 (as a route home replayed over a whole run starts), away,
    # back on it at tick 40.
    rows = [one_sighting(t, "base", "base", 0.0, 1.0) for t in (0, 1, 2, 40)]
    rows.append(one_sighting(20, 99, "landmark", 0.0, 50.0))
    run = read_run(build_run(tmp_path / "run", range(50), [180.0] * 50, rows))
    config = ReplayConfig(lost_after_ticks=100)
    result = replay_route(_base_route(), run, default_scene_config(), config)
    assert result.goal_tick == 40 and result.goal_how == "sighting"


def test_base_reached_by_a_close_sighting(tmp_path, build_run, one_sighting):
    rows = [one_sighting(12, "base", "base", 5.0, 3.5), one_sighting(8, "base", "base", 0.0, 9.0)]
    run = read_run(build_run(tmp_path / "run", range(50), [180.0] * 50, rows))
    result = replay_route(_base_route(), run, default_scene_config(), ReplayConfig())
    assert result.goal_tick == 12 and result.goal_how == "sighting"


def test_select_frames_by_pass_and_ticks(tmp_path, build_run, one_sighting):
    passes = [1] * 10 + [2] * 10
    rows = [one_sighting(t, 1, "landmark", 0.0, 10.0) for t in range(20)]
    events = [{"tick": 3, "type": "x"}, {"tick": 15, "type": "reached_base"}]
    run = read_run(
        build_run(tmp_path / "run", range(20), [0.0] * 20, rows, events, extra={"pass": passes})
    )
    leg = select_frames(run, pass_number=2)
    assert leg.frames["tick"].tolist() == list(range(10, 20))
    assert leg.sightings["tick"].tolist() == list(range(10, 20))
    assert [e.tick for e in leg.events] == [15]
    assert select_frames(run, from_tick=5, to_tick=7).frames["tick"].tolist() == [5, 6, 7]
    with pytest.raises(Exception, match="no frames"):
        select_frames(run, pass_number=3)


def test_a_foreign_run_that_reaches_the_goal_did_not_follow_the_route(
    tmp_path, sample_route, build_following
):
    # Nothing of the route is ever seen (landmarks 7 and 8 instead), yet the resource is
    # seen 2 cells away at tick 325: the log reached the goal, the route was not followed.
    # No scene ever matches, so the allowance is 60 ticks (a direct route has no time
    # before its first scene): lost at 61, 122, ..., 305.
    path = build_following(tmp_path / "run", sample_route, until_scene=-1, elsewhere=True)
    result = replay_route(sample_route, read_run(path), default_scene_config(), ReplayConfig())
    assert result.recognised == ()
    assert [x.tick for x in result.losses] == [61, 122, 183, 244, 305]
    assert result.reached_goal is True and result.goal_tick == 325
    assert result.followed is False
    outcome = outcome_document(result)
    assert list(outcome)[:2] == ["followed", "reached_goal"]
    assert outcome["followed"] is False and outcome["reached_goal"] is True


def test_followed_needs_the_last_landmark_scene_and_no_loss_after_it(
    tmp_path, sample_route, build_following
):
    # Scenes 0 and 1 seen, then landmarks 7 and 8: lost at 235 (see above); the resource
    # at 325 is reached, but scene 2 (the last landmark scene) was never recognised.
    path = build_following(tmp_path / "run", sample_route, until_scene=1, elsewhere=True)
    result = replay_route(sample_route, read_run(path), default_scene_config(), ReplayConfig())
    assert result.reached_goal and not result.followed
    # The whole route seen: followed.
    good = read_run(build_following(tmp_path / "good", sample_route))
    assert replay_route(sample_route, good, default_scene_config(), ReplayConfig()).followed
    # The rule itself: the last landmark scene of the sample route is scene 2.
    assert last_route_scene(sample_route) == 2
    seen = {0: 0, 1: 120, 2: 150}
    assert route_followed(sample_route, seen, [], goal_tick=325)
    assert route_followed(sample_route, seen, [Loss(1, 140, "")], goal_tick=325)
    assert not route_followed(sample_route, seen, [Loss(2, 200, "")], goal_tick=325)
    assert not route_followed(sample_route, seen, [], goal_tick=None)
    assert not route_followed(sample_route, {0: 0, 1: 120}, [], goal_tick=325)


def _hand_reverse(direct: Route) -> Route:
    """Direct scenes 0-2 of the sample route as a reverse route (their views as they are),
    ``predicted`` (each scene awaited from its t_start: 0, 120, 150), then the base."""
    base = Scene(260, 330, 200.0, 200.0, (Landmark((BASE_OBJECT,), Bypass.NONE),))
    return Route(
        kind=RouteKind.REVERSE,
        goal=Goal.BASE,
        scenes=(*direct.scenes[:3], base),
        meta={"reverse": {"method": "predicted", "now_tick": 0}},
    )


def _shown(tmp_path, build_run, scene_sightings, route: Route, shown: dict[int, int]):
    """A run of ticks 0-399 that sees scene ``shown[t]`` of ``route`` at tick ``t`` (the
    compass reading that scene's compass), nothing but landmark 9 otherwise."""
    scenes = route.scenes
    ticks = range(400)
    compass = [scenes[shown.get(t, 0)].compass_deg for t in ticks]
    rows = [row for t, k in shown.items() for row in scene_sightings(scenes[k], t)]
    rows += [
        {"tick": t, "id": "9", "kind": "landmark", "center_dir_deg": 0.0, "center_dist": 50.0}
        for t in ticks
        if t not in shown
    ]
    return read_run(build_run(tmp_path / "run", ticks, compass, rows))


def test_a_lost_reverse_route_is_rejoined_at_a_later_scene(
    tmp_path, sample_route, build_run, scene_sightings
):
    # Scene 0 seen at ticks 0-9 (recognised at 0), then neither it nor scene 1 for more than
    # the allowance, 60 + 1.5 * (120 - 0) = 240 ticks after tick 9: lost at 250. Scene 2,
    # two scenes on, comes into view at 300: the lost homing animat, heading for the base,
    # watches for any later scene, and so does the replay of a reverse route.
    back = _hand_reverse(sample_route)
    shown = {**dict.fromkeys(range(10), 0), **dict.fromkeys(range(300, 310), 2)}
    run = _shown(tmp_path, build_run, scene_sightings, back, shown)
    result = replay_route(back, run, default_scene_config(), ReplayConfig())
    assert [(loss.scene, loss.tick) for loss in result.losses] == [(0, 250)]
    assert [(r.scene, r.tick) for r in result.recognised] == [(0, 0), (2, 300)]
    frame = result.timeline_frame().set_index("tick")
    assert frame.loc[300, "verdict"] == "advanced" and frame.loc[300, "scene"] == 2
    assert "rejoined the route at scene 2 after a loss" in frame.loc[300, "reasons"]
    # A direct route is not rejoined so: the lost forager looks for its current or next
    # scene only (scene 2 of the direct sample route is never recognised).
    direct = replay_route(sample_route, run, default_scene_config(), ReplayConfig())
    assert [(r.scene, r.tick) for r in direct.recognised] == [(0, 0)]


def test_a_reverse_route_never_picked_up_is_not_rejoined(
    tmp_path, sample_route, build_run, scene_sightings
):
    # Scene 0 never seen: lost at tick 61 (a predicted first scene is awaited from the
    # start). Scene 2's view at 100-109 is no sign of progress on a route not yet picked up.
    back = _hand_reverse(sample_route)
    run = _shown(tmp_path, build_run, scene_sightings, back, dict.fromkeys(range(100, 110), 2))
    result = replay_route(back, run, default_scene_config(), ReplayConfig())
    assert result.losses[0].tick == 61
    assert result.recognised == ()
