"""Robot-like recordings laid out by hand, with the routes worked out by hand.

A teleoperated or scripted robot does not behave like the simulated scout: it drives
straight legs, turns while it moves, swerves round obstacles, stops and goes on, and
gives up a search and sets out again. Each run here is a path of poses through discs placed
by hand, seen through the camera model of :mod:`tests.factories.scene` (bearings and
distances from the geometry, a 120 degree view, 60 cells of range), with a slightly noisy
compass (seeded), as a recording without events, passes or positions. Its ``expected``
route is worked out from the layout alone: each landmark the robot *went around* (came near
and passed, leaving it on one side) is a scene's reference, in the order passed, with the
side it was kept on (kept on the robot's right -> bypass ``left``), then the resource.

Used by ``tests/scene/test_robot_runs.py`` and ``benchmarks/bench_route_building.py``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from routetools.model import Run
from tests.factories.scene import Disc, Pose, make_run, straight, turn

RESOURCE = "resource"


@dataclass(frozen=True)
class RobotRun:
    """A hand-laid run: its name, what it shows, the run and the hand-worked route
    (reference label, bypass side) per scene."""

    name: str
    what: str
    run: Run
    expected: tuple[tuple[str, str], ...]


def arc(start: Pose, total_deg: float, rate_deg: float, speed: float = 1.0) -> list[Pose]:
    """Poses turning by ``total_deg`` at ``rate_deg`` per tick while moving ``speed`` cells
    a tick (a robot's turn on the move; ``start`` excluded)."""
    steps = round(abs(total_deg) / rate_deg)
    sign = 1 if total_deg > 0 else -1
    out, pose = [], start
    for _ in range(steps):
        heading = (pose.heading + sign * rate_deg) % 360
        rad = math.radians(heading)
        pose = Pose(
            pose.tick + 1,
            pose.x + speed * math.sin(rad),
            pose.y + speed * math.cos(rad),
            heading,
        )
        out.append(pose)
    return out


def stop(start: Pose, ticks: int) -> list[Pose]:
    """The robot standing still for ``ticks`` ticks."""
    return [dataclasses.replace(start, tick=start.tick + k) for k in range(1, ticks + 1)]


def _chain(start: Pose, *parts: Callable[[Pose], list[Pose]]) -> list[Pose]:
    poses = [start]
    for part in parts:
        poses.extend(part(poses[-1]))
    return poses


def _recording(
    poses: Sequence[Pose], discs: Sequence[Disc], seed: int, odometry: bool = False
) -> Run:
    """The run as a robot records it: compass with 1.5 degrees of noise (seeded), no yaw,
    no positions (with ``odometry``: the true positions and yaw, as a robot's odometry gives
    them over a short run)."""
    run = make_run(poses, discs, with_yaw=odometry)
    rng = np.random.default_rng(seed)
    compass = (run.frames["compass_deg"] + rng.normal(0.0, 1.5, len(run.frames))) % 360.0
    frames = run.frames.assign(compass_deg=compass)
    # with odometry, yaw as the run format types it (the poses' headings are whole degrees)
    frames = frames.astype({"yaw_deg": "float64"}) if odometry else frames.drop(columns=["x", "y"])
    return dataclasses.replace(run, frames=frames)


def straight_leg() -> RobotRun:
    # north 100 cells; landmark 1 passed 4 cells to the right at y = 30; the resource ahead
    # (in view from y = 48 on: after 1 was passed)
    poses = _chain(Pose(0, 0, 0, 0), lambda p: straight(p, 100))
    discs = [Disc("1", "landmark", 4, 30), Disc(RESOURCE, "resource", 0, 108)]
    return RobotRun(
        "straight",
        "a straight leg past one landmark",
        _recording(poses, discs, 1),
        (("{1}", "left"), ("{resource}", "none")),
    )


def corner(odometry: bool = False) -> RobotRun:
    # the robot: north past landmark 3 (4 cells to the left), an arc to the east,
    # east past landmark 5 (4 cells to the left, north of the path) to the resource; 5 is
    # in view at +57 degrees while the robot still drives north
    poses = _chain(
        Pose(0, 0, 0, 0),
        lambda p: straight(p, 60),
        lambda p: arc(p, 90, 6),
        lambda p: straight(p, 120),
    )
    end = poses[-1]
    discs = [
        Disc("3", "landmark", -4, 30),
        Disc("5", "landmark", 40, end.y + 4),
        Disc(RESOURCE, "resource", end.x + 8, end.y),
    ]
    return RobotRun(
        "corner",
        "north past 3, a turn on the move to the east, east past 5 to the resource",
        _recording(poses, discs, 2, odometry),
        (("{3}", "right"), ("{5}", "right"), ("{resource}", "none")),
    )


def corner_on_the_spot() -> RobotRun:
    # north past 1 on the right, a right-angle turn on the spot, east past 2 on the left
    poses = _chain(
        Pose(0, 0, 0, 0),
        lambda p: straight(p, 60),
        lambda p: turn(p, 90, 10),
        lambda p: straight(p, 100),
    )
    discs = [
        Disc("1", "landmark", 4, 40),
        Disc("2", "landmark", 30, 64),
        Disc(RESOURCE, "resource", 108, 60),
    ]
    return RobotRun(
        "corner-on-the-spot",
        "north past 1, a right-angle turn on the spot, east past 2",
        _recording(poses, discs, 3),
        (("{1}", "left"), ("{2}", "right"), ("{resource}", "none")),
    )


def u_turn() -> RobotRun:
    # north past 1 on the right; landmark 9 ahead beyond the turn is approached but never
    # passed: the robot makes a U-turn to the left (on the move) 35 cells short of it and
    # drives south past 2 (4 cells to its right, west of the path) to the resource
    poses = _chain(
        Pose(0, 0, 0, 0),
        lambda p: straight(p, 60),
        lambda p: arc(p, -180, 6, 0.5),
        lambda p: straight(p, 140),
    )
    end = poses[-1]
    discs = [
        Disc("1", "landmark", 4, 30),
        Disc("9", "landmark", 6, 95),
        Disc("2", "landmark", end.x - 4, -5),
        Disc(RESOURCE, "resource", end.x, end.y - 8),
    ]
    return RobotRun(
        "u-turn",
        "north past 1, a U-turn short of 9, south past 2",
        _recording(poses, discs, 4),
        (("{1}", "left"), ("{2}", "left"), ("{resource}", "none")),
    )


def swerves() -> RobotRun:
    # north past 1 (on the right) and 4 (on the left); two obstacle swerves of 30 degrees
    # (out 8 ticks, back 8 ticks) on the way, none near a landmark
    def swerve(sign: int) -> Callable[[Pose], list[Pose]]:
        return lambda p: _chain(
            p,
            lambda q: turn(q, sign * 30, 10),
            lambda q: straight(q, 8),
            lambda q: turn(q, -sign * 30, 10),
            lambda q: straight(q, 1),
        )[1:]

    poses = _chain(
        Pose(0, 0, 0, 0),
        lambda p: straight(p, 15),
        swerve(1),
        lambda p: straight(p, 40),
        swerve(-1),
        lambda p: straight(p, 100),
    )
    end = poses[-1]
    discs = [
        Disc("1", "landmark", 8, 40),
        Disc("4", "landmark", -2, 85),
        Disc(RESOURCE, "resource", end.x, end.y + 8),
    ]
    return RobotRun(
        "swerves",
        "two obstacle swerves on a straight leg past 1 and 4",
        _recording(poses, discs, 5),
        (("{1}", "left"), ("{4}", "right"), ("{resource}", "none")),
    )


def stop_and_go() -> RobotRun:
    # north, a stop of 40 ticks with landmark 1 ahead-right, on past it, past 2 to the resource
    poses = _chain(
        Pose(0, 0, 0, 0),
        lambda p: straight(p, 20),
        lambda p: stop(p, 40),
        lambda p: straight(p, 125),
    )
    end = poses[-1]
    discs = [
        Disc("1", "landmark", 4, 40),
        Disc("2", "landmark", -4, 75),
        Disc(RESOURCE, "resource", end.x, end.y + 8),
    ]
    return RobotRun(
        "stop-and-go",
        "a stop on the way, then on past 1 and 2",
        _recording(poses, discs, 6),
        (("{1}", "left"), ("{2}", "right"), ("{resource}", "none")),
    )


def restart() -> RobotRun:
    # a failed search: west past 7 (on the left, south of the path), a U-turn on the spot,
    # back to the base (the base marker in view), a turn on the spot to the north, then
    # north past 1 (on the right) to the resource; the route is the last leg only
    poses = _chain(
        Pose(0, 0, 0, 270),
        lambda p: straight(p, 50),
        lambda p: turn(p, 180, 10),
        lambda p: straight(p, 49),
        lambda p: turn(p, -90, 10),
        lambda p: straight(p, 100),
    )
    end = poses[-1]
    discs = [
        Disc("7", "landmark", -30, -4),
        Disc("base", "base", 3, 0),
        Disc("1", "landmark", 3, 30),
        Disc(RESOURCE, "resource", end.x, end.y + 8),
    ]
    return RobotRun(
        "restart",
        "a search that gave up and came back to the base, then set out north past 1",
        _recording(poses, discs, 7),
        (("{1}", "left"), ("{resource}", "none")),
    )


def zigzag() -> RobotRun:
    # north-east past 1 (on the left), a turn on the move to north-west, past 2 (on the
    # right), to the resource
    poses = _chain(
        Pose(0, 0, 0, 30),
        lambda p: straight(p, 50),
        lambda p: arc(p, -60, 5),
        lambda p: straight(p, 90),
    )
    # 1 lies 4 cells left of the first leg (heading 30) at its 40th cell, 2 4 cells right
    # of the last leg (heading 330) at its 30th cell
    a, b, end = poses[40], poses[50 + 12 + 30], poses[-1]
    discs = [
        Disc("1", "landmark", a.x - 4 * math.cos(math.radians(30)), a.y + 2),
        Disc("2", "landmark", b.x + 4 * math.cos(math.radians(30)), b.y + 2),
        Disc(RESOURCE, "resource", end.x - 4, end.y + 7),
    ]
    return RobotRun(
        "zigzag",
        "north-east past 1, a turn on the move to north-west, past 2",
        _recording(poses, discs, 8),
        (("{1}", "right"), ("{2}", "left"), ("{resource}", "none")),
    )


ROBOT_RUNS: tuple[Callable[[], RobotRun], ...] = (
    straight_leg,
    corner,
    corner_on_the_spot,
    u_turn,
    swerves,
    stop_and_go,
    restart,
    zigzag,
)
"""The hand-laid robot-like runs, each a function that lays it out."""
