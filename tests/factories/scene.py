"""Hand-built worlds for scene tests: discs placed by hand, views computed with plain math.

The geometry here is written independently of ``routetools.scene``: bearings are
``atan2(dx, dy)`` (clockwise from north) minus the heading, wrapped to [-180, 180); a disc of
radius r at centre distance D is seen with its centre at (bearing, D) and its edges at
(bearing -/+ asin(r / D), sqrt(D^2 - r^2)); it is visible when its centre's bearing is within
half the field of view and D is within range.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest

from routetools.io.rundir import write_run
from routetools.model import Edge, ObjectKind, Run, SceneObject
from tests.factories.runs import frames_table, hand_run


def wrap(angle: float) -> float:
    """Wrap to [-180, 180)."""
    return (angle + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class Disc:
    id: str
    kind: str
    x: float
    y: float
    r: float = 0.5


@dataclass(frozen=True)
class Pose:
    tick: int
    x: float
    y: float
    heading: float


def view(pose: Pose, disc: Disc) -> tuple[float, float, float, float, float, float]:
    """(left_dir, left_dist, center_dir, center_dist, right_dir, right_dist)."""
    dx, dy = disc.x - pose.x, disc.y - pose.y
    dist = math.hypot(dx, dy)
    bearing = wrap(math.degrees(math.atan2(dx, dy)) - pose.heading)
    half = math.degrees(math.asin(min(1.0, disc.r / dist)))
    edge = math.sqrt(max(dist * dist - disc.r * disc.r, 0.0))
    return (wrap(bearing - half), edge, bearing, dist, wrap(bearing + half), edge)


def visible(pose: Pose, disc: Disc, fov: float = 120.0, reach: float = 60.0) -> bool:
    v = view(pose, disc)
    return abs(v[2]) <= fov / 2 and v[3] <= reach


def seen_object(pose: Pose, disc: Disc) -> SceneObject:
    """The object as the route model stores it (integer ids when numeric)."""
    ld, lr, cd, cr, rd, rr = view(pose, disc)
    oid: int | str = int(disc.id) if disc.id.isdigit() else disc.id
    return SceneObject(oid, ObjectKind(disc.kind), Edge(ld, lr), Edge(cd, cr), Edge(rd, rr))


def straight(start: Pose, ticks: int, speed: float = 1.0) -> list[Pose]:
    """Poses after ``start`` moving straight on ``start.heading`` (start itself excluded)."""
    out = []
    for step in range(1, ticks + 1):
        rad = math.radians(start.heading)
        out.append(
            Pose(
                start.tick + step,
                start.x + speed * step * math.sin(rad),
                start.y + speed * step * math.cos(rad),
                start.heading,
            )
        )
    return out


def turn(start: Pose, total_deg: float, rate_deg: float) -> list[Pose]:
    """Poses turning in place by ``total_deg`` at ``rate_deg`` per tick."""
    steps = round(abs(total_deg) / rate_deg)
    sign = 1 if total_deg > 0 else -1
    return [
        Pose(start.tick + k, start.x, start.y, (start.heading + sign * rate_deg * k) % 360)
        for k in range(1, steps + 1)
    ]


def make_run(
    poses: Sequence[Pose],
    discs: Iterable[Disc],
    events: Sequence[dict] = (),
    with_yaw: bool = True,
) -> Run:
    """A run (frames with compass = heading, sightings of the visible discs)."""
    discs = list(discs)
    headings = [p.heading % 360 for p in poses]
    yaw = {"yaw_deg": headings} if with_yaw else {}
    frames = frames_table(
        [p.tick for p in poses],
        headings,
        x=[p.x for p in poses],
        y=[p.y for p in poses],
        **yaw,
    )
    rows = [
        (pose.tick, disc.id, disc.kind, *view(pose, disc))
        for pose in poses
        for disc in discs
        if visible(pose, disc)
    ]
    return hand_run(frames, rows, events, source="test layout")


@dataclass(frozen=True)
class LShape:
    """North 60 cells, turn right in place to east (10 deg/tick), east 60 cells.

    Landmark 1 at (4, 50) is passed on the animat's right during leg 1 (so it leaves the
    view on the right: bypass "left"); a group {3, 4} at (-20, 40)/(-18, 41) is passed
    farther away on the left. Landmark 2 at (50, 64) is passed on the left during leg 2
    (bypass "right"); the resource at (110, 58) comes into view at x = 50 on leg 2.
    """

    poses: tuple[Pose, ...]
    discs: tuple[Disc, ...]
    turn_end_tick: int
    resource_first_tick: int


@pytest.fixture
def lshape() -> LShape:
    start = Pose(0, 0.0, 0.0, 0.0)
    leg1 = straight(start, 60)
    turning = turn(leg1[-1], 90, 10)
    leg2 = straight(turning[-1], 60)
    poses = (start, *leg1, *turning, *leg2)
    discs = (
        Disc("1", "landmark", 4, 50),
        Disc("3", "landmark", -20, 40),
        Disc("4", "landmark", -18, 41),
        Disc("2", "landmark", 50, 64),
        Disc("resource", "resource", 110, 58),
    )
    resource = discs[-1]
    first_res = next(p.tick for p in poses if visible(p, resource))
    return LShape(poses, discs, turning[-1].tick, first_res)


@pytest.fixture
def write_lshape(tmp_path: Path, lshape: LShape):
    """Write the L-shaped run into tmp_path/run with the project's writer."""

    def write(events: Sequence[dict] = ()) -> Path:
        path = tmp_path / "run"
        write_run(path, make_run(lshape.poses, lshape.discs, events))
        return path

    return write
