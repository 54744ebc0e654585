"""Building a direct route from runs with a known, hand-placed layout."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from routetools.errors import SceneError
from routetools.io.routefile import dumps_route, parse_route
from routetools.io.rundir import read_run
from routetools.model import Bypass, Goal, ObjectKind
from routetools.scene import SceneConfig, default_scene_config, landmark_label
from routetools.scene.build import build_route
from routetools.scene.segment_heading import segment_starts
from routetools.scene.segmentation import Segmentation
from routetools.scene.window import route_window
from tests.factories.runs import hand_run
from tests.factories.scene import Disc, LShape, Pose, make_run, straight, turn

CONFIG = default_scene_config()


def summary(route) -> list[tuple[str, str | None]]:
    """(reference label, bypass) per scene."""
    return [(landmark_label(s.reference), s.reference.bypass.value) for s in route.scenes]


def test_heading_segmentation_reference_and_bypass(write_lshape, lshape: LShape) -> None:
    path = write_lshape()
    route = build_route(read_run(path), CONFIG, segmentation="heading")
    assert route.goal is Goal.RESOURCE
    assert route.scenes[0].t_start_tick == 0
    # The turn ends at tick 69; the running median (5 frames) may shift it by 2 ticks.
    assert abs(route.scenes[1].t_start_tick - lshape.turn_end_tick) <= 2
    # The last scene starts where the resource first comes into view.
    assert route.scenes[2].t_start_tick == lshape.resource_first_tick
    assert route.scenes[2].t_end_tick == lshape.poses[-1].tick
    # Landmark 1 leaves the view on the right (bypass left); landmark 2 on the left.
    assert summary(route) == [("{1}", "left"), ("{2}", "right"), ("{resource}", "none")]
    # The group {3,4} is memorised with the first scene, left of {1}.
    assert [landmark_label(lm) for lm in route.scenes[0].landmarks] == ["{3,4}", "{1}"]
    assert route.scenes[0].heading_deg == pytest.approx(0.0)
    assert route.scenes[1].heading_deg == pytest.approx(90.0)
    assert route.scenes[2].landmarks[0].objects[0].kind is ObjectKind.RESOURCE
    assert [s.t_end_tick for s in route.scenes[:-1]] == [s.t_start_tick for s in route.scenes[1:]]
    meta = route.meta
    assert meta["segmentation"] == "heading"
    assert meta["run"] == str(path)
    assert meta["scene_config"]["delta_cells"] == CONFIG.delta_cells
    assert meta["resource_seen"] is True
    assert [r["rule"] for r in meta["references"]] == ["closest", "closest", "goal"]
    # A valid route file that reads back to the same route, byte-identical when rebuilt.
    text = dumps_route(route)
    assert parse_route(text, "built") == route
    assert dumps_route(build_route(read_run(path), CONFIG, segmentation="heading")) == text


def test_segments_from_events(write_lshape, lshape: LShape) -> None:
    events = [
        {"tick": 0, "type": "scene_memorised"},
        {"tick": 75, "type": "scene_memorised"},
        {"tick": lshape.poses[-1].tick, "type": "reached_resource"},
    ]
    route = build_route(read_run(write_lshape(events)), CONFIG)
    assert route.meta["segmentation"] == "events"
    assert route.meta["resource_reached"] is True
    assert [s.t_start_tick for s in route.scenes] == [0, 75, lshape.resource_first_tick]
    assert summary(route) == [("{1}", "left"), ("{2}", "right"), ("{resource}", "none")]


def mirrored(poses, discs):
    """The layout reflected in x = 0: headings h -> -h, positions x -> -x."""
    return (
        [Pose(p.tick, -p.x, p.y, (360.0 - p.heading) % 360.0) for p in poses],
        [dataclasses.replace(d, x=-d.x) for d in discs],
    )


def test_mirrored_layout_swaps_the_bypass_sides(lshape: LShape) -> None:
    poses, discs = mirrored(lshape.poses, lshape.discs)
    route = build_route(make_run(poses, discs), CONFIG, segmentation="passing")
    assert summary(route) == [("{1}", "right"), ("{2}", "left"), ("{resource}", "none")]
    assert route.scenes[1].heading_deg == pytest.approx(270.0)
    # Mirrored, the group lies to the right and its members swap: 4 is now left of 3.
    assert [landmark_label(lm) for lm in route.scenes[0].landmarks] == ["{1}", "{4,3}"]


def test_compass_only_and_noisy_compass(lshape: LShape, rng: np.random.Generator) -> None:
    run = make_run(lshape.poses, lshape.discs, with_yaw=False)
    route = build_route(run, CONFIG, segmentation="heading")
    assert route.meta["heading_from"] == "compass_deg"
    assert summary(route) == [("{1}", "left"), ("{2}", "right"), ("{resource}", "none")]
    noise = rng.uniform(-4.0, 4.0, size=len(run.frames))
    noisy_frames = run.frames.assign(compass_deg=(run.frames["compass_deg"] + noise) % 360)
    noisy = build_route(
        dataclasses.replace(run, frames=noisy_frames), CONFIG, segmentation="heading"
    )
    assert summary(noisy) == summary(route)
    assert abs(noisy.scenes[1].t_start_tick - lshape.turn_end_tick) <= 3
    assert abs(noisy.scenes[1].heading_deg - 90.0) < 3.0
    # The scout replayed on the noisy compass looks where it did on the clean one (after
    # the turn, which ends at tick 69), within a frame or two.
    clean = build_route(run, CONFIG)
    noisy = build_route(dataclasses.replace(run, frames=noisy_frames), CONFIG)
    assert summary(noisy) == summary(clean) == summary(route)
    starts = [s.t_start_tick for s in clean.scenes]
    assert starts[1] > lshape.turn_end_tick
    shifts = [a - s.t_start_tick for a, s in zip(starts, noisy.scenes, strict=True)]
    assert all(abs(shift) <= 2 for shift in shifts)


def test_missing_compass_readings_fall_back_to_the_heading(lshape: LShape) -> None:
    run = make_run(lshape.poses, lshape.discs)
    frames = run.frames.assign(compass_deg=np.nan)
    route = build_route(dataclasses.replace(run, frames=frames), CONFIG)
    assert [round(s.compass_deg) for s in route.scenes] == [0, 90, 90]


def test_resource_in_view_at_the_start_is_the_reference() -> None:
    start = Pose(0, 0.0, 0.0, 45.0)
    poses = [start, *straight(start, 20)]
    discs = [Disc("resource", "resource", 20, 22), Disc("6", "landmark", -5, 30)]
    route = build_route(make_run(poses, discs), CONFIG)
    assert len(route.scenes) == 1
    assert summary(route) == [("{resource}", "none")]
    assert [landmark_label(lm) for lm in route.scenes[0].landmarks] == ["{6}", "{resource}"]


def test_without_a_resource_the_route_ends_with_a_landmark_scene(lshape: LShape) -> None:
    discs = [d for d in lshape.discs if d.kind != "resource"]
    route = build_route(make_run(lshape.poses, discs), CONFIG, segmentation="passing")
    assert route.meta["resource_seen"] is False
    assert summary(route) == [("{1}", "left"), ("{2}", "right")]
    assert route.scenes[-1].t_end_tick == lshape.poses[-1].tick


def test_a_landmark_still_in_view_takes_its_side_from_the_last_bearing() -> None:
    # Straight north with a landmark that stays ahead-left until the end (never lost).
    start = Pose(0, 0.0, 0.0, 0.0)
    poses = [start, *straight(start, 20)]
    route = build_route(
        make_run(poses, [Disc("5", "landmark", -6, 40)]), CONFIG, segmentation="passing"
    )
    assert summary(route) == [("{5}", "right")]
    assert route.meta["references"][0]["rule"] == "approached"


def test_two_turns_give_three_segments_and_short_wiggles_are_merged() -> None:
    start = Pose(0, 0.0, 0.0, 0.0)
    leg1 = straight(start, 40)
    t1 = turn(leg1[-1], 60, 15)
    leg2 = straight(t1[-1], 40)
    t2 = turn(leg2[-1], -90, 15)
    leg3 = straight(t2[-1], 40)
    poses = [start, *leg1, *t1, *leg2, *t2, *leg3]
    ticks = np.array([p.tick for p in poses])
    headings = np.array([p.heading for p in poses])
    starts = segment_starts(ticks, headings, CONFIG)
    assert len(starts) == 3
    assert abs(ticks[starts[1]] - t1[-1].tick) <= 2
    assert abs(ticks[starts[2]] - t2[-1].tick) <= 2
    # A segment shorter than min_segment_ticks is merged away.
    strict = SceneConfig(min_segment_ticks=50)
    assert len(segment_starts(ticks, headings, strict)) == 1


def test_route_window_follows_the_events() -> None:
    frames = pd.DataFrame(
        {"tick": np.arange(200), "t_ns": np.arange(200) * 10, "compass_deg": np.zeros(200)}
    )

    def window(events):
        return route_window(hand_run(frames, events=events, source={}, tick_s=1, cell_m=1))

    assert window([]) == (0, 199)
    failed_then_found = [
        {"tick": 40, "type": "reached_base"},
        {"tick": 120, "type": "reached_resource"},
        {"tick": 180, "type": "reached_base"},
    ]
    assert window(failed_then_found) == (40, 120)
    assert window([{"tick": 90, "type": "reached_base"}]) == (0, 90)


def test_unusable_runs_are_rejected_with_a_sentence(lshape: LShape) -> None:
    run = make_run(lshape.poses, lshape.discs)
    with pytest.raises(SceneError, match="has no frames"):
        build_route(dataclasses.replace(run, frames=run.frames.iloc[:0]), CONFIG)
    with pytest.raises(SceneError, match="shows no landmark or resource"):
        build_route(dataclasses.replace(run, sightings=run.sightings.iloc[:0]), CONFIG)
    blind = run.frames.assign(compass_deg=np.nan, yaw_deg=np.nan)
    with pytest.raises(SceneError, match="has no compass_deg or yaw_deg reading"):
        build_route(dataclasses.replace(run, frames=blind), CONFIG)


def test_the_route_starts_at_the_first_scene_with_sightings(lshape: LShape) -> None:
    # Drop every sighting before tick 10: the first scene is memorised at tick 10 but
    # still starts with the segment.
    run = make_run(lshape.poses, lshape.discs)
    late = run.sightings[run.sightings["tick"] >= 10]
    route = build_route(dataclasses.replace(run, sightings=late), CONFIG, segmentation="passing")
    first = route.scenes[0]
    assert first.t_start_tick == 0
    d = 50 - 10  # landmark 1 at (4, 50), animat at (0, 10): centre distance sqrt(4^2 + 40^2)
    assert first.reference.objects[0].center.dist_cells == pytest.approx(np.hypot(4, d))
    assert first.reference.bypass is Bypass.LEFT


def test_output_paths_in_meta_are_as_given(tmp_path: Path, write_lshape) -> None:
    route = build_route(read_run(write_lshape()), CONFIG)
    assert route.meta["run"].endswith("run")
    assert route.meta["tick_s"] == 0.1 and route.meta["cell_m"] == 0.1


def test_a_landmark_approached_within_close_beats_a_far_passed_one() -> None:
    # North from (0, 0) to (0, 72). Landmark 1 at (25, 40) is approached from 47 cells and
    # leaves the view on the right at 60 degrees about 29 cells away (never within "close",
    # 20); landmark 2 at (-2, 78) comes into view at 60 cells and is 6.3 cells ahead-left at
    # the end. The old rule took the passed landmark 1; the new one takes 2, which came
    # within close (and within Delta), kept on the left: bypass "right".
    start = Pose(0, 0.0, 0.0, 0.0)
    poses = [start, *straight(start, 72)]
    discs = [Disc("1", "landmark", 25, 40), Disc("2", "landmark", -2, 78)]
    route = build_route(make_run(poses, discs), CONFIG, segmentation="passing")
    assert summary(route) == [("{2}", "right")]
    assert route.meta["references"][0]["rule"] == "closest"
    # The scene is memorised where its reference is first seen: 60 cells away at y = 18.
    first_seen = next(p.tick for p in poses if math.hypot(2, 78 - p.y) <= 60)
    reference = route.scenes[0].reference.objects[0]
    assert reference.center.dist_cells == pytest.approx(math.hypot(2, 78 - first_seen))
    assert route.scenes[0].t_start_tick == 0


def three_landmarks_run(with_swerves: bool) -> tuple[list[Pose], list[Disc]]:
    """North past landmarks 1 (right), 2 (left), 3 (right), each 4 cells off the path.

    With swerves, two obstacle swerves (45 degrees right at 15 degrees a tick, 6 ticks on,
    back at the same rate: the course is taken up again 12 ticks later) and clutter:
    landmarks 4, 5, 6 passed 18-22 cells off the path, beyond ``passed_max_cells``.
    """
    poses = [Pose(0, 0.0, 0.0, 0.0)]

    def go(ticks: int) -> None:
        poses.extend(straight(poses[-1], ticks))

    def swerve() -> None:
        poses.extend(turn(poses[-1], 45, 15))
        go(6)
        poses.extend(turn(poses[-1], -45, 15))

    go(25)
    if with_swerves:
        swerve()
    go(50)
    if with_swerves:
        swerve()
    go(50)

    def off_path(object_id: str, side: float, y: float) -> Disc:
        x = min(poses, key=lambda p: abs(p.y - y)).x  # the path's x where it passes y
        return Disc(object_id, "landmark", x + side, y)

    discs = [off_path("1", 4, 32), off_path("2", -4, 72), off_path("3", 4, 112)]
    if with_swerves:
        discs += [off_path("4", 22, 45), off_path("5", -18, 60), off_path("6", 20, 95)]
    # end a few ticks after landmark 3 has left the view (a tail shorter than
    # min_segment_ticks is no segment of its own)
    end = max(i for i, p in enumerate(poses) if p.y <= 115)
    return poses[: end + 1], discs


def test_a_straight_run_past_three_landmarks_builds_three_scenes() -> None:
    poses, discs = three_landmarks_run(with_swerves=False)
    route = build_route(make_run(poses, discs), CONFIG, segmentation="passing")
    assert route.meta["segmentation"] == "passing"
    assert summary(route) == [("{1}", "left"), ("{2}", "right"), ("{3}", "left")]
    # Each segment ends at the frame after its landmark was last seen, at 60 degrees: the
    # landmark 4 cells off the path is then 4 / tan(60) = 2.31 cells ahead.
    exits = [math.floor(y - 4 / math.tan(math.radians(60))) + 1 for y in (32, 72)]
    assert exits == [30, 70]
    assert [s.t_start_tick for s in route.scenes] == [0, *exits]
    # The scout (the default) memorises landmark 1 at tick 0 (32 cells, 7 degrees right:
    # bypass left); it leaves the view at its right edge (last seen at tick 29, at
    # atan2(4, 3) = 53 degrees, beyond 60 - pass_margin_deg = 45): gone around; the scout
    # moves clear for depart_ticks (18) and memorises landmark 2 at tick 48 (24.3 cells,
    # -9.5 degrees: bypass right); the same for landmark 3 at tick 70 + 18 = 88.
    scout = build_route(make_run(poses, discs), CONFIG)
    assert scout.meta["segmentation"] == "scout"
    assert summary(scout) == summary(route)
    assert [s.t_start_tick for s in scout.scenes] == [0, 48, 88]
    assert [s.t_end_tick for s in scout.scenes] == [48, 88, poses[-1].tick]
    assert scout.scenes[1].reference.objects[0].center.dist_cells == pytest.approx(
        math.hypot(4, 72 - 48)
    )
    # Heading segmentation sees one straight segment.
    assert len(build_route(make_run(poses, discs), CONFIG, segmentation="heading").scenes) == 1


def test_a_resource_glimpsed_and_lost_again_is_a_scene_but_does_not_end_the_route() -> None:
    # The resource at (-30, 20) is in view from (0, y) while atan2(30, 20 - y) <= 60
    # degrees, i.e. y <= 20 - 30 / tan(60) = 2.68: ticks 0-2; the animat goes on north past
    # the three landmarks, and the resource at (0, 170) comes into view 60 cells away, at
    # y = 110 (tick 110). The scout memorises a resource scene at tick 0 and goes for it;
    # out of view for more than lost_sight_ticks (40) it is lost at tick 43, the first frame
    # more than 40 ticks after tick 2. Landmark 1, passed meanwhile (it leaves the view at
    # tick 30), makes no scene; landmarks 2 and 3 do (2 leaves the view at tick
    # floor(72 - 4 / tan(60)) + 1 = 70). Only the last approach ends the route.
    poses, discs = three_landmarks_run(with_swerves=False)
    resources = [Disc("resource", "resource", -30, 20), Disc("resource", "resource", 0, 170)]
    run = make_run(poses, [*discs, *resources])
    shown = sorted(set(run.sightings.loc[run.sightings["kind"] == "resource", "tick"]))
    assert shown == [0, 1, 2, *range(110, poses[-1].tick + 1)]
    # The scout memorises landmark 2 at once at tick 43 (nothing to move clear of), and
    # landmark 3 depart_ticks (18) after landmark 2 left the view: at tick 88.
    for segmentation, starts in (("passing", [0, 43, 70, 110]), ("scout", [0, 43, 88, 110])):
        route = build_route(run, CONFIG, segmentation=segmentation)
        assert summary(route) == [
            ("{resource}", "none"),
            ("{2}", "right"),
            ("{3}", "left"),
            ("{resource}", "none"),
        ], segmentation
        assert [s.t_start_tick for s in route.scenes] == starts
        assert route.scenes[0].t_end_tick == 43
    # With the scout's events the memorised scenes decide: one at tick 0, which shows it.
    events = [{"tick": 0, "type": "scene_memorised"}]
    assert summary(build_route(make_run(poses, [*discs, *resources], events), CONFIG)) == [
        ("{resource}", "none")
    ]


def test_a_resource_glimpsed_for_one_frame_starts_a_new_scene_at_once() -> None:
    # A resource at (-20, 100) is seen at tick 55 only (through a gap, say), 49 cells away
    # at -24 degrees: the scout leaves its scene of landmark 2 (at (-4, 72)), does not see
    # the resource at the next frame, and memorises a new scene there, at tick 56, at once
    # (nothing to move clear of): landmark 2 again, hypot(4, 72 - 56) = 16.49 cells ahead.
    # The scene of landmark 2 before it is memorised depart_ticks (18) after landmark 1
    # left the view at tick 30: hypot(4, 72 - 48) = 24.33 cells away.
    poses, discs = three_landmarks_run(with_swerves=False)
    resources = [Disc("resource", "resource", -20, 100), Disc("resource", "resource", 0, 170)]
    run = make_run(poses, [*discs, *resources])
    sightings = run.sightings
    keep = (sightings["kind"] != "resource") | sightings["tick"].isin([55, *range(110, 116)])
    run = dataclasses.replace(run, sightings=sightings[keep].reset_index(drop=True))
    # (passing starts its segments where the landmarks left the view, at ticks 30 and 70;
    # the scout memorises 18 ticks later: 48 and 88.)
    for segmentation, starts in (
        ("passing", [0, 30, 56, 70, 110]),
        ("scout", [0, 48, 56, 88, 110]),
    ):
        route = build_route(run, CONFIG, segmentation=segmentation)
        assert summary(route) == [
            ("{1}", "left"),
            ("{2}", "right"),
            ("{2}", "right"),
            ("{3}", "left"),
            ("{resource}", "none"),
        ], segmentation
        assert [s.t_start_tick for s in route.scenes] == starts
        distances = [route.scenes[k].reference.objects[0].center.dist_cells for k in (1, 2)]
        assert distances == pytest.approx([math.hypot(4, 24), math.hypot(4, 16)])


def test_obstacle_swerves_in_clutter_build_no_extra_scenes() -> None:
    poses, discs = three_landmarks_run(with_swerves=True)
    run = make_run(poses, discs)
    for segmentation in ("passing", "both", "scout"):
        route = build_route(run, CONFIG, segmentation=segmentation)
        assert summary(route) == [("{1}", "left"), ("{2}", "right"), ("{3}", "left")]
    assert len(build_route(run, CONFIG, segmentation="heading").scenes) == 1
    # Without the swerve rule each swerve starts segments of its own.
    no_swerves = dataclasses.replace(CONFIG, swerve_ticks=0)
    assert len(build_route(run, no_swerves, segmentation="heading").scenes) > 1


def test_an_unknown_segmentation_is_refused() -> None:
    start = Pose(0, 0.0, 0.0, 0.0)
    run = make_run([start, *straight(start, 20)], [Disc("5", "landmark", -6, 40)])
    with pytest.raises(
        SceneError, match="segmentation must be one of heading, passing, both, scout"
    ):
        build_route(run, CONFIG, segmentation="turns")
    # the events are where a route's segments come from, not a segmentation to ask for
    with pytest.raises(SceneError, match="got 'events'"):
        build_route(run, CONFIG, segmentation="events")


def test_a_segmentation_is_its_enum_or_its_value(write_lshape) -> None:
    run = read_run(write_lshape())
    by_name = build_route(run, CONFIG, segmentation="passing")
    assert build_route(run, CONFIG, segmentation=Segmentation.PASSING) == by_name
    assert type(by_name.meta["segmentation"]) is str
    # the references are plain JSON in the route's meta
    assert by_name.meta["references"][0] == {
        "scene": 0,
        "rule": "closest",
        "ids": [1],
        "bypass": "left",
    }


def test_a_reference_taken_again_after_a_scan_starts_a_new_scene() -> None:
    # Landmark 1 at (40, 40) is 45 degrees right of the animat at the origin facing north.
    # Turning left on the spot at 4.5 degrees a tick, it sees it at 45 + 4.5 k degrees:
    # out of view (beyond 60) from tick 4, last seen at tick 3 (58.5, at the view's edge);
    # it comes back on the left once 45 + 4.5 k - 360 >= -60, at tick 57, from the same
    # place (same distance), 54 ticks later. The animat then walks on at 49.5 degrees and
    # passes it 4.5 degrees to its left: a second scene of the same landmark, kept on the
    # left (bypass right), as the scout memorises one after scanning for its reference.
    poses = [Pose(0, 0.0, 0.0, 0.0)]
    poses.extend(turn(poses[-1], -310, 4.5))
    poses.extend(straight(poses[-1], 75))
    run = make_run(poses, [Disc("1", "landmark", 40, 40)])
    shown = sorted(set(run.sightings["tick"]))
    assert shown[:5] == [0, 1, 2, 3, 57]
    route = build_route(run, CONFIG, segmentation="passing")
    assert summary(route) == [("{1}", "left"), ("{1}", "right")]
    assert [s.t_start_tick for s in route.scenes] == [0, 57]
    # Back within swerve_ticks it is an obstacle swerve, not a new scene.
    slow = dataclasses.replace(CONFIG, swerve_ticks=60)
    assert summary(build_route(run, slow, segmentation="passing")) == [("{1}", "right")]


def there_and_back_run() -> tuple[list[Pose], list[Disc]]:
    """North from (0, 0) to (0, 70) past landmark 1 at (4, 32), a half turn on the spot to
    the right at 4.5 degrees a tick (40 ticks, to tick 110), south to (0, 10) past
    landmark 2 at (-12, 20) (12 cells off the path: beyond passed_max_cells, within
    "close")."""
    poses = [Pose(0, 0.0, 0.0, 0.0)]
    poses.extend(straight(poses[-1], 70))
    poses.extend(turn(poses[-1], 180, 4.5))
    poses.extend(straight(poses[-1], 60))
    return poses, [Disc("1", "landmark", 4, 32), Disc("2", "landmark", -12, 20)]


def test_a_landmark_gone_around_lying_back_the_way_the_animat_came_is_not_taken_again() -> None:
    # Landmark 1 is gone around on the way north (it leaves the view on the right at tick
    # 30, heading 0: the way back to it is 180 degrees). Turning back at (0, 70), the
    # animat sees it again from 37-38 cells (beyond 2 * passed_max_cells: not "just gone
    # around"), in compass direction 174 degrees (atan2(4, -37) at (0, 69)): within
    # passed_cone_deg (60) of the way back, so the scout takes it for no new reference.
    # The scout looks once the half turn is over (the heading holds 180 from tick 110 to
    # 111): at (0, 69) landmark 2 is 50.4 cells away, 13.8 degrees right (bypass left).
    # `passing` ends no segment where landmark 1 leaves the view again, and takes 2, which
    # comes within 12 cells.
    poses, discs = there_and_back_run()
    run = make_run(poses, discs)
    for segmentation, starts in (("passing", [0, 30]), ("scout", [0, 111])):
        route = build_route(run, CONFIG, segmentation=segmentation)
        assert summary(route) == [("{1}", "left"), ("{2}", "left")], segmentation
        assert [s.t_start_tick for s in route.scenes] == starts
    scout = build_route(run, CONFIG, segmentation="scout")
    reference = scout.scenes[1].reference.objects[0].center
    assert (reference.dist_cells, reference.dir_deg) == pytest.approx(
        (math.hypot(12, 49), math.degrees(math.atan2(12, 49)))
    )
    # Without the rule landmark 1 is taken again: by `passing` as the landmark that comes
    # closest (4 cells) in the second segment, which then ends where it leaves the view;
    # by the scout at tick 111, 37.2 cells ("medium", nearer than 2) and 6 degrees left
    # (bypass right).
    off = dataclasses.replace(CONFIG, passed_cone_deg=0.0)
    again = build_route(run, off, segmentation="passing")
    assert [landmark_label(s.reference) for s in again.scenes] == ["{1}", "{1}", "{2}"]
    again = build_route(run, off, segmentation="scout")
    assert summary(again) == [("{1}", "left"), ("{1}", "right")]
    assert again.scenes[1].t_start_tick == 111


def test_the_scout_memorises_its_first_scene_after_the_turn_a_search_starts_with() -> None:
    # Turning left on the spot from north at 4.5 degrees a tick (69 ticks, to heading
    # -310.5 = 49.5), the animat sees landmark 1 at (40, 40) at ticks 0-3
    # (45 + 4.5 k <= 60) and again from tick 57; the scout turns to its search heading
    # first and looks only then: the smoothed heading (a running median of 5 frames)
    # changes by at most settle_rate_deg_per_tick from tick 69 on (the median of ticks
    # 67-71 is already the last heading). It memorises landmark 1 there, at
    # 45 - 49.5 = -4.5 degrees (kept on the left: bypass right), and walks on past it.
    poses = [Pose(0, 0.0, 0.0, 0.0)]
    poses.extend(turn(poses[-1], -310, 4.5))
    poses.extend(straight(poses[-1], 75))
    run = make_run(poses, [Disc("1", "landmark", 40, 40)])
    assert sorted(set(run.sightings["tick"]))[:5] == [0, 1, 2, 3, 57]
    route = build_route(run, CONFIG)
    assert summary(route) == [("{1}", "right")]
    assert route.scenes[0].t_start_tick == 69
    assert route.scenes[0].reference.objects[0].center.dir_deg == pytest.approx(-4.5, abs=0.01)


def test_a_run_that_starts_turning_while_it_moves_starts_with_a_scene() -> None:
    # From the origin facing north, landmark 1 at (15, 45) is 47.43 cells away, 18.43
    # degrees right. The animat turns right at 1.5 degrees a tick to 30 (ticks 1-20),
    # then goes straight. Turned on the spot, the distance holds: that is the turn to the
    # search heading, and the scout looks where it is over (the smoothed heading holds
    # from tick 20 to 21): landmark 1 at 18.43 - 30 = -11.57 degrees, bypass right. Turned
    # while moving 0.5 cells a tick, the landmark comes nearer (to about 38 cells): the
    # scout memorised it at tick 0 and turns to pass it (bypass left).
    def run_turning(speed: float):
        poses = [Pose(0, 0.0, 0.0, 0.0)]
        for k in range(1, 21):
            rad = math.radians(1.5 * k)
            last = poses[-1]
            poses.append(
                Pose(k, last.x + speed * math.sin(rad), last.y + speed * math.cos(rad), 1.5 * k)
            )
        poses.extend(straight(poses[-1], 40, speed=0.5))
        return make_run(poses, [Disc("1", "landmark", 15, 45)])

    for speed, start, dir_deg, bypass in ((0.0, 20, -11.57, "right"), (0.5, 0, 18.43, "left")):
        route = build_route(run_turning(speed), CONFIG)
        assert summary(route) == [("{1}", bypass)]
        first = route.scenes[0]
        assert first.t_start_tick == start
        centre = first.reference.objects[0].center
        assert (centre.dir_deg, centre.dist_cells) == pytest.approx(
            (dir_deg, math.hypot(15, 45)), abs=0.01
        )


def test_after_a_glimpse_the_scout_memorises_at_once_even_while_it_turns() -> None:
    # The run of the test above, the compass swinging from tick 50 to 70 as in a turn on
    # the move (4 degrees a tick, out and back: the smoothed heading changes by 4 degrees
    # a tick at tick 56, more than settle_rate_deg_per_tick): the scout, which does not
    # look while it turns on the spot, does not wait for the heading to settle after a
    # glimpse (it memorises at the next frame, moving): landmark 2 again at tick 56.
    poses, discs = three_landmarks_run(with_swerves=False)
    resources = [Disc("resource", "resource", -20, 100), Disc("resource", "resource", 0, 170)]
    run = make_run(poses, [*discs, *resources])
    sightings = run.sightings
    keep = (sightings["kind"] != "resource") | sightings["tick"].isin([55, *range(110, 116)])
    swing = {t: 4.0 * min(t - 50, 70 - t) for t in range(50, 71)}
    heading = [
        swing.get(int(t), c)
        for t, c in zip(run.frames["tick"], run.frames["compass_deg"], strict=True)
    ]
    frames = run.frames.assign(compass_deg=heading, yaw_deg=heading)
    run = dataclasses.replace(run, frames=frames, sightings=sightings[keep].reset_index(drop=True))
    route = build_route(run, CONFIG)
    assert [landmark_label(s.reference) for s in route.scenes] == [
        "{1}",
        "{2}",
        "{2}",
        "{3}",
        "{resource}",
    ]
    assert route.scenes[2].t_start_tick == 56


def test_a_resource_in_view_where_the_scout_looks_is_the_approach() -> None:
    # The run of the glimpse test: the scout looks again at tick 48, depart_ticks (18)
    # after landmark 1 left the view. The resource (0, 170) is in view there for one frame,
    # again at tick 80 (32 ticks later) and from tick 110 on (30 later), never out of view
    # for more than lost_sight_ticks (40): seen while it looks, the scout goes to it at
    # once, and the approach, the route's last scene, starts at tick 48.
    poses, discs = three_landmarks_run(with_swerves=False)
    run = make_run(poses, [*discs, Disc("resource", "resource", 0, 170)])
    sightings = run.sightings
    resource = sightings["kind"] == "resource"
    shown = sightings[resource & (sightings["tick"] >= 110)]
    # the resource where the scout looks, for one frame at ticks 48 and 80 (as seen at 110)
    glimpses = shown.iloc[[0, 0]].assign(tick=[48, 80])
    run = dataclasses.replace(
        run,
        sightings=pd.concat([sightings[~resource], glimpses, shown])
        .sort_values("tick", kind="stable")
        .reset_index(drop=True),
    )
    route = build_route(run, CONFIG)
    assert summary(route) == [("{1}", "left"), ("{resource}", "none")]
    assert [s.t_start_tick for s in route.scenes] == [0, 48]
    # seen at tick 48 only, then not for 62 ticks: not the approach, which starts at 110,
    # and the route goes on past landmarks 2 and 3
    rows = run.sightings
    lone = dataclasses.replace(
        run,
        sightings=rows[(rows["tick"] != 80) | (rows["kind"] != "resource")].reset_index(drop=True),
    )
    route = build_route(lone, CONFIG)
    assert route.scenes[-1].t_start_tick == 110
    assert {"{2}", "{3}"} <= {landmark_label(s.reference) for s in route.scenes}
