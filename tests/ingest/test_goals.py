"""Goal markers: the rendered resource and base come back from ingest as resource/base objects
at the bearings that plain trigonometry on the world gives."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.errors import IngestError, SimError
from routetools.ingest import IngestOptions, ingest_bag, parse_ids
from routetools.ingest.options import GoalMarkers, MarkerIds, parse_goal_ids
from routetools.io.rundir import read_run, write_run
from routetools.model.run import Run
from routetools.render import RenderOptions, render_run
from tests.factories.runs import ANIMAT, frames_table, hand_run, world_doc

runner = CliRunner()
CELL_M = 0.1

WORLD = world_doc(
    [(1, 20, 85, 2), (2, 70, 60, 2)],
    size=(120, 120),
    base=(20, 20, 3),
    resource=(80, 90, 2),
    animat=ANIMAT,
)


def _azimuth(dx: float, dy: float) -> float:
    return math.degrees(math.atan2(dx, dy)) % 360


def goal_walk() -> Run:
    """Ten frames towards the resource (looking a little beside it), then ten towards the base."""
    rows = []
    res, base = WORLD["resource"], WORLD["base"]
    for i in range(10):  # from (45, 50) towards the resource, the heading 12 deg off it
        x, y = 45.0 + 2.0 * i, 50.0 + 2.3 * i
        yaw = (_azimuth(res["x"] - x, res["y"] - y) + (12.0 if i % 2 else -9.0)) % 360
        rows.append((x, y, yaw))
    for i in range(10):  # from (55, 60) back towards the base, the heading 7 deg off it
        x, y = 55.0 - 3.0 * i, 60.0 - 3.4 * i
        yaw = (_azimuth(base["x"] - x, base["y"] - y) - 7.0) % 360
        rows.append((x, y, yaw))
    t = np.arange(len(rows))
    x, y, yaw = (list(column) for column in zip(*rows, strict=True))
    frames = frames_table(
        t, yaw, t0_ns=2_000_000_000, x=x, y=y, yaw_deg=yaw, **{"pass": np.where(t < 10, 1, 2)}
    )
    return hand_run(frames, source="sim", cell_m=CELL_M, world=WORLD)


def goal_truth(run: Run, kind: str) -> dict[int, tuple[float, float]]:
    """Tick -> (bearing clockwise from the heading, distance in cells) of the goal ``kind``,
    for frames where it is in range, within 40 deg of the heading and at least 8 cells away."""
    goal = WORLD[kind]
    out = {}
    for tick, x, y, yaw in run.frames[["tick", "x", "y", "yaw_deg"]].itertuples(index=False):
        dx, dy = goal["x"] - x, goal["y"] - y
        h = math.radians(yaw)
        bearing = math.degrees(
            math.atan2(dx * math.cos(h) - dy * math.sin(h), dx * math.sin(h) + dy * math.cos(h))
        )
        dist = math.hypot(dx, dy)
        if 8 <= dist <= 60 and abs(bearing) <= 40:
            out[int(tick)] = (bearing, dist)
    return out


@pytest.fixture(scope="module")
def goal_bag(tmp_path_factory):
    run = goal_walk()
    bag = tmp_path_factory.mktemp("goals") / "goals.mcap"
    render_run(run, bag)
    return run, bag


def _goal_rows(run: Run, kind: str) -> pd.DataFrame:
    return run.sightings[run.sightings["kind"] == kind]


@pytest.mark.parametrize("ids", [None, "1-9"], ids=["all-ids", "ids-1-9"])
def test_goal_markers_come_back_at_the_true_bearings(goal_bag, ids):
    truth_run, bag = goal_bag
    run = ingest_bag(bag, IngestOptions(ids=parse_ids(ids)))  # no goal options: defaults
    for kind in ("resource", "base"):
        expected = goal_truth(truth_run, kind)
        assert len(expected) >= 8  # the resource on the way out, the base on the way home
        rows = _goal_rows(run, kind)
        assert set(rows["id"]) == {kind}
        for tick, (bearing, dist) in expected.items():
            row = rows[rows["tick"] == tick]
            assert len(row) == 1, (kind, tick)
            assert row["center_dir_deg"].iloc[0] == pytest.approx(bearing, abs=0.5)
            assert row["center_dist"].iloc[0] == pytest.approx(dist, rel=0.05)
            # the marker's edges straddle the centre, half its side away
            half = math.degrees(math.atan(0.25 / (dist * CELL_M)))
            assert row["left_dir_deg"].iloc[0] == pytest.approx(bearing - half, abs=0.6)
            assert row["right_dir_deg"].iloc[0] == pytest.approx(bearing + half, abs=0.6)
        # never seen when it is behind the animat
        behind = [t for t in run.frames["tick"] if (t < 10) == (kind == "base")]
        assert not rows["tick"].isin(behind).any()
    # goal markers never show up as landmarks 48/49, and the meta records the goal ids
    assert not run.sightings["id"].isin(["48", "49"]).any()
    assert set(run.sightings.loc[run.sightings["kind"] == "landmark", "id"]) <= {"1", "2"}
    assert run.meta["source"]["goal_marker_ids"] == {"resource": [48], "base": [49]}
    counts = run.meta["counts"]["goal_sightings"]
    assert counts == {
        "resource": len(_goal_rows(run, "resource")),
        "base": len(_goal_rows(run, "base")),
    }


def test_goal_markers_turned_off_are_plain_markers(goal_bag):
    _, bag = goal_bag
    run = ingest_bag(bag, IngestOptions(resource_ids=MarkerIds(), base_ids=MarkerIds()))
    assert set(run.sightings["kind"]) == {"landmark"}
    assert {"48", "49"} <= set(run.sightings["id"])
    assert run.meta["source"]["goal_marker_ids"] == {"resource": [], "base": []}
    off = ingest_bag(
        bag, IngestOptions(ids=parse_ids("1-9"), resource_ids=MarkerIds(), base_ids=MarkerIds())
    )
    assert set(off.sightings["id"]) <= {"1", "2"}


def test_other_goal_ids_travel_in_the_render_info(tmp_path):
    run = goal_walk()
    bag = tmp_path / "other.mcap"
    render_run(run, bag, RenderOptions(resource_marker_id=7, base_marker_id=None))
    ingested = ingest_bag(bag)
    assert ingested.meta["source"]["goal_marker_ids"] == {"resource": [7], "base": []}
    assert len(_goal_rows(ingested, "resource")) >= len(goal_truth(run, "resource"))
    assert len(_goal_rows(ingested, "base")) == 0  # no marker drawn on the base
    # options beat the render info: marker 7 as a landmark
    plain = ingest_bag(bag, IngestOptions(resource_ids=parse_goal_ids("none")))
    assert "7" in set(plain.sightings["id"])


def test_goal_id_parsing_and_clashes(tmp_path):
    assert parse_goal_ids(None) is None
    assert parse_goal_ids("none") == MarkerIds()
    assert parse_goal_ids("48-49,3") == MarkerIds(((3, 3), (48, 49)))
    assert GoalMarkers().kind_of(48) == "resource" and GoalMarkers().kind_of(49) == "base"
    assert GoalMarkers().kind_of(1) is None
    with pytest.raises(IngestError, match="base_ids='all' would make every marker"):
        parse_goal_ids("all", "base_ids")
    with pytest.raises(IngestError, match="resource_ids='x'") as caught:
        parse_goal_ids("x")
    assert caught.value.parameter == "resource_ids"
    with pytest.raises(IngestError, match="share an id"):
        GoalMarkers(MarkerIds.of([5, 6]), MarkerIds.of([6]))
    clash = {**WORLD, "landmarks": [*WORLD["landmarks"], {"id": 48, "x": 5, "y": 5, "radius": 2}]}
    run = goal_walk()
    bad = Run(meta={**run.meta, "world": clash}, frames=run.frames, sightings=run.sightings)
    with pytest.raises(
        SimError, match="landmark 48 of the world has ArUco id 48, which marks the resource"
    ):
        render_run(bad, tmp_path / "x.mcap")
    with pytest.raises(SimError, match="not in the dictionary"):
        render_run(run, tmp_path / "y.mcap", RenderOptions(base_marker_id=50))
    with pytest.raises(SimError, match="different ids"):
        RenderOptions(resource_marker_id=3, base_marker_id=3)
    assert not list(tmp_path.iterdir())


def test_cli_goal_options(tmp_path, goal_bag):
    _, bag = goal_bag
    out = tmp_path / "run"
    result = runner.invoke(app, ["ingest", "bag", str(bag), "-o", str(out), "-q", "--ids", "1-9"])
    assert result.exit_code == 0, result.output
    meta = json.loads((out / "meta.json").read_text())
    assert meta["source"]["goal_marker_ids"] == {"resource": [48], "base": [49]}
    kinds = set(read_run(out).sightings["kind"])
    assert kinds == {"landmark", "resource", "base"}
    for args, match in (
        (["--resource-ids", "all"], "--resource-ids all would make"),
        (["--base-ids", "4-2"], "--base-ids 4-2"),
        (["--resource-ids", "5", "--base-ids", "5"], "share an id"),
    ):
        bad = tmp_path / "bad"
        res = runner.invoke(app, ["ingest", "bag", str(bag), "-o", str(bad), "-q", *args])
        assert res.exit_code == 2 and "Usage: " in res.output and match in res.output
        assert "Traceback" not in res.output and not bad.exists()


def test_sim_render_pass_and_goal_ids_cli(tmp_path):
    run_dir = tmp_path / "sim"
    write_run(run_dir, goal_walk())
    out = tmp_path / "back.mcap"
    result = runner.invoke(
        app,
        [
            "sim",
            "render",
            str(run_dir),
            "-o",
            str(out),
            "--pass",
            "2",
            "-q",
            "--resource-id",
            "none",
            "--base-id",
            "30",
        ],
    )
    assert result.exit_code == 0, result.output
    ingested = ingest_bag(out)
    # only the ten homing frames, stamped as in the run (ticks 10..19 of the run)
    assert ingested.meta["counts"]["frames_read"] == 10
    assert ingested.frames["t_ns"].tolist() == [
        2_000_000_000 + k * 100_000_000 for k in range(10, 20)
    ]
    assert set(ingested.sightings["kind"]) <= {"landmark", "base"}
    assert len(_goal_rows(ingested, "base")) >= 8
    assert ingested.meta["source"]["goal_marker_ids"] == {"resource": [], "base": [30]}
