"""``import routetools as rt``: each function of the API, with expected values worked out here
(from the sample files read with the standard library, or by hand), not by the code under
test."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

import routetools as rt
from routetools.errors import (
    IngestError,
    OutputExistsError,
    ReplayError,
    RouteToolsError,
    SimError,
    ValidationError,
)

SAMPLES = rt.sample_path()
LOG = SAMPLES / "recordings" / "out.csv"


def _log_rows() -> list[dict[str, str]]:
    with LOG.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


@pytest.fixture(scope="module")
def log_run():
    return rt.ingest_log(rt.sample_path("recordings/out.csv"))


@pytest.fixture(scope="module")
def route(log_run):
    return rt.build_route(log_run)


def test_import_is_light_and_names_load_on_use():
    code = (
        "import sys, routetools as rt\n"
        "before = [m for m in ('routetools.api', 'pandas', 'numpy') if m in sys.modules]\n"
        "rt.load_route\n"
        "print(before, 'routetools.api' in sys.modules, 'pandas' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["[]", "True", "False"]
    assert set(rt.__all__) <= set(dir(rt))
    from routetools import api

    assert set(rt.__all__) - {"__version__"} == set(api.__all__)
    with pytest.raises(AttributeError):
        rt.no_such_name  # noqa: B018


def test_no_module_is_callable():
    """``rt.replay_route`` is a function; the replay package is a plain module."""
    import types

    import routetools.replay

    assert type(routetools.replay) is types.ModuleType and not callable(routetools.replay)
    assert rt.replay_route.__module__ == "routetools.api.routes" and "replay" not in rt.__all__
    assert rt.Replay is routetools.replay.Replay and rt.Sweep is routetools.replay.Sweep


def test_sample_path():
    assert rt.sample_path("recordings/out.mcap") == SAMPLES / "recordings" / "out.mcap"
    assert rt.sample_path("worlds").is_dir()
    with pytest.raises(RouteToolsError, match=r"no sample 'nope\.mcap'.*recordings/out\.mcap"):
        rt.sample_path("nope.mcap")


def test_readers():
    document = json.loads((SAMPLES / "route.json").read_text(encoding="utf-8"))
    route = rt.load_route(SAMPLES / "route.json")
    assert len(route.scenes) == len(document["scenes"])
    assert route.goal.value == document["goal"]
    world_file = SAMPLES / "worlds" / "cfg03_straight.yaml"
    world = rt.load_world(str(world_file))
    assert world.name == "cfg03_straight"
    assert world.base.x == 100 and world.base.y == 20  # make_worlds.py: base (100, 20)


def test_ingest_log_counts_and_options(tmp_path):
    rows = _log_rows()
    ticks = {r["tick"] for r in rows}
    run = rt.ingest_log(LOG, tmp_path / "run")
    assert len(run.frames) == len(ticks)
    assert len(run.sightings) == sum(1 for r in rows if r["id"])
    assert run.path == tmp_path / "run"
    assert len(rt.read_run(tmp_path / "run").sightings) == len(run.sightings)
    with pytest.raises(OutputExistsError):
        rt.ingest_log(LOG, tmp_path / "run")
    rt.ingest_log(LOG, tmp_path / "run", force=True)
    # landmark ids filtered as --ids says; goals are no landmarks
    kept = rt.ingest_log(LOG, ids="1-3").sightings
    expected = sum(1 for r in rows if r["id"] and (r["kind"] != "landmark" or r["id"] in "123"))
    assert len(kept) == expected
    assert set(kept.loc[kept["kind"] == "landmark", "id"]) <= {"1", "2", "3"}
    assert rt.ingest_log(LOG, ids=[1, 2, 3]).sightings.equals(kept)


def test_ingest_bag_takes_typed_options():
    from routetools.ingest import IngestOptions, parse_ids

    # the sample is stamped with the simulation clock, 0.1 s a frame from 0: 0.0 ... 1.0 s
    options = IngestOptions(end_s=1.0, ids=parse_ids("1-9"))
    run = rt.ingest_bag(rt.sample_path("recordings/out.mcap"), options=options)
    assert len(run.frames) == 11
    assert run.frames["compass_deg"].notna().all()
    with pytest.raises(TypeError):
        rt.ingest_bag(rt.sample_path("recordings/out.mcap"), end=1.0)  # no keyword bag


def test_ingest_batch_ingests_resumes_and_reports(tmp_path):
    import shutil

    from routetools.ingest import IngestOptions
    from routetools.ingest.batch import BatchStatus

    bags = tmp_path / "bags"
    bags.mkdir()
    for name in ("day1", "day2"):
        shutil.copy(rt.sample_path("recordings/out.mcap"), bags / f"{name}.mcap")
    (bags / "broken.mcap").write_bytes(b"\x89MCAP0\r\n but then nothing")
    options = IngestOptions(end_s=1.0)  # 11 frames of 0.1 s each
    started: list[int] = []
    done: list[str] = []
    batch = rt.ingest_batch(
        bags / "*.mcap",
        tmp_path / "batch",
        options=options,
        jobs=1,
        on_start=started.append,
        on_done=lambda item: done.append(item.run),
    )
    assert started == [3] and sorted(done) == ["broken", "day1", "day2"]
    assert [(i.run, i.status, i.frames) for i in batch.items] == [
        ("broken", BatchStatus.FAILED, None),
        ("day1", BatchStatus.INGESTED, 11),
        ("day2", BatchStatus.INGESTED, 11),
    ]
    assert (batch.count(BatchStatus.INGESTED), batch.count(BatchStatus.FAILED)) == (2, 1)
    with batch.manifest.open(newline="", encoding="utf-8") as handle:
        assert [r["status"] for r in csv.DictReader(handle)] == ["failed", "ingested", "ingested"]
    assert len(rt.read_run(tmp_path / "batch" / "day1").frames) == 11
    again = rt.ingest_batch(
        [bags / "day1.mcap", bags / "day2.mcap"], tmp_path / "batch", options=options, jobs=1
    )
    assert [i.status for i in again.items] == [BatchStatus.SKIPPED, BatchStatus.SKIPPED]
    with pytest.raises(IngestError, match="other options"):
        rt.ingest_batch(bags / "day1.mcap", tmp_path / "batch", jobs=1)


def test_inspect_recording_lists_the_samples_topics():
    # the sample's README: 502 frames, each with camera info, compass, odometry and a
    # velocity command, and one render-info message
    inspection = rt.inspect_recording(rt.sample_path("recordings/out.mcap"))
    listing = inspection.listing
    assert inspection.survey is None
    assert listing.messages == 5 * 502 + 1
    assert {t.topic: t.count for t in listing.topics}["/camera/image/compressed"] == 502
    assert (listing.camera, listing.camera_info, listing.compass, listing.odom) == (
        "/camera/image/compressed",
        "/camera/camera_info",
        "/imu/data",
        "/odom",
    )


def test_inspect_recording_finds_the_dictionary():
    # rendered with DICT_4X4_50, a prefix of the 4x4 family the survey tries
    survey = rt.inspect_recording(rt.sample_path("recordings/out.mcap"), detect=True).survey
    assert survey is not None and survey.sampled_frames == 30
    assert survey.best is not None and survey.best.dictionary == "DICT_4X4_1000"
    assert {1, 2, 48} <= set(survey.best.ids)  # landmarks and the resource


def test_build_route_is_what_scene_build_writes(route, tmp_path):
    from typer.testing import CliRunner

    from routetools.cli.main import app
    from routetools.io.routefile import dumps_route

    rt.ingest_log(LOG, tmp_path / "run")
    result = CliRunner().invoke(
        app, ["scene", "build", str(tmp_path / "run"), "-o", str(tmp_path / "route.json")]
    )
    assert result.exit_code == 0, result.output
    built_here = rt.build_route(tmp_path / "run")
    assert (tmp_path / "route.json").read_text(encoding="utf-8") == dumps_route(built_here)
    assert built_here.scenes == route.scenes  # the run in memory: the same scenes
    # a scene configuration file (the sample) is read as `scene build --config` reads it
    config = SAMPLES / "scene-config.toml"
    built = CliRunner().invoke(
        app,
        [
            "scene",
            "build",
            str(tmp_path / "run"),
            "-o",
            str(tmp_path / "configured.json"),
            "-c",
            str(config),
        ],
    )
    assert built.exit_code == 0, built.output
    assert dumps_route(rt.build_route(tmp_path / "run", config)) == (
        tmp_path / "configured.json"
    ).read_text(encoding="utf-8")


def _edge(dir_deg: float, dist: float) -> dict[str, float]:
    return {"dir_deg": dir_deg, "dist": dist}


def test_reverse_route_hand_worked(tmp_path):
    """Two direct scenes of 100 ticks, headings 10 and 50 deg. The paper's algorithm: the
    last scene is dropped; scene 0 comes back mirrored with heading 50 + 180 = 230 and the
    last scene's period, over ticks [200, 300]; the base scene gets heading 10 + 180 = 190
    and period 100. With a minimum period of 150 scene 0 is skipped: the base scene alone."""

    def scene(t0: int, heading: float, ident: int) -> dict[str, object]:
        return {
            "t_start": t0,
            "t_end": t0 + 100,
            "heading_deg": heading,
            "compass_deg": heading,
            "landmarks": [
                {
                    "bypass": "left",
                    "objects": [
                        {
                            "id": ident,
                            "kind": "landmark",
                            "left": _edge(-12.0, 20.0),
                            "center": _edge(-9.0, 19.5),
                            "right": _edge(-6.0, 20.0),
                        }
                    ],
                }
            ],
        }

    path = tmp_path / "direct.json"
    path.write_text(
        json.dumps(
            {
                "format": "routetools.route",
                "version": 1,
                "kind": "direct",
                "goal": "resource",
                "meta": {},
                "scenes": [scene(0, 10.0, 1), scene(100, 50.0, 2)],
            }
        ),
        encoding="utf-8",
    )
    back = rt.reverse_route(path)
    assert back.kind.value == "reverse" and back.goal.value == "base"
    first, base = back.scenes
    assert (first.t_start_tick, first.t_end_tick, first.heading_deg) == (200, 300, 230.0)
    assert first.compass_deg == pytest.approx(190.0)  # 10 + 180
    (landmark,) = first.landmarks
    assert landmark.bypass.value == "right"
    (obj,) = landmark.objects
    assert obj.id == 1
    assert (obj.left.dir_deg, obj.center.dir_deg, obj.right.dir_deg) == (6.0, 9.0, 12.0)
    assert (base.heading_deg, base.period_ticks) == (190.0, 100)
    assert base.landmarks[0].objects[0].kind.value == "base"
    (alone,) = rt.reverse_route(rt.load_route(path), min_period_ticks=150).scenes
    assert alone.heading_deg == 190.0 and alone.landmarks[0].objects[0].kind.value == "base"


def test_replay_on_the_log(log_run, route, tmp_path):
    from routetools.replay import ReplayConfig

    result = rt.replay_route(route, log_run)
    assert result.followed and result.reached_goal and result.lost is None
    # the goal is the first tick the resource is seen within 6 cells (the default reach)
    close = [
        int(r["tick"])
        for r in _log_rows()
        if r["kind"] == "resource" and float(r["center_dist"]) <= 6.0
    ]
    assert result.goal_tick == min(close)
    timeline = result.timeline
    assert list(timeline.columns) == ["tick", "scene", "score", "next_score", "verdict", "reasons"]
    assert timeline["tick"].tolist() == list(range(result.goal_tick + 1))
    assert timeline["verdict"].iloc[-1] == "reached_goal"
    assert result.scenes_recognised == len(route.scenes)

    short = rt.replay_route(route, log_run, to_tick=100)
    assert short.timeline["tick"].max() == 100 and not short.reached_goal
    strict = rt.replay_route(route, log_run, ReplayConfig(goal_dist_cells=1.0))
    assert strict.goal_tick is None or strict.goal_tick > result.goal_tick
    by_key = rt.replay_route(route, log_run, settings={"goal_dist_cells": "1.0"})
    assert by_key.goal_tick == strict.goal_tick

    written = rt.replay_route(route, log_run, out_dir=tmp_path / "replay")
    outcome = json.loads((tmp_path / "replay" / "outcome.json").read_text(encoding="utf-8"))
    assert outcome["followed"] is True and outcome["goal_tick"] == result.goal_tick
    assert written.out_dir == tmp_path / "replay"
    assert written.document()["goal_tick"] == result.goal_tick

    with pytest.raises(ValidationError, match="no_such_key"):
        rt.replay_route(route, log_run, settings={"no_such_key": 1})
    with pytest.raises(ReplayError, match="only with reverse=True") as caught:
        rt.replay_route(route, log_run, settings={"min_period": 30})
    assert caught.value.parameter == "reverse"


def test_replay_sweep_on_the_log(route, tmp_path):
    run = rt.ingest_log(LOG, tmp_path / "run")
    sweep = rt.replay_sweep(
        route, [run.path], {"goal_dist_cells": ["1", "6"]}, tmp_path / "sweep", jobs=1
    )
    assert sweep.keys == ("goal_dist_cells",) and sweep.combinations == 2
    single = [rt.replay_route(route, run, settings={"goal_dist_cells": v}) for v in ("1", "6")]
    assert [r.goal_tick for r in sweep.rows] == [r.goal_tick for r in single]
    assert sweep.followed == sum(r.followed for r in single)
    with (tmp_path / "sweep" / "sweep.csv").open(newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["goal_dist_cells"] for r in rows] == ["1", "6"]
    assert [r["run"] for r in rows] == [str(run.path)] * 2
    with pytest.raises(ReplayError, match="both settings and sweeps"):
        rt.replay_sweep(
            route, [run.path], {"delta_cells": ["4"]}, settings={"delta_cells": "5"}, jobs=1
        )


def test_simulate_is_the_run_the_samples_come_from(tmp_path):
    rows = _log_rows()
    first_pose = {int(r["tick"]): (float(r["x"]), float(r["y"])) for r in rows}
    world = rt.sample_path("worlds/cfg09_long_diagonal.yaml")
    result = rt.simulate(world, seed=3, passes=2, out_dir=tmp_path / "sim")
    frames = result.to_run().frames
    leg = frames[frames["pass"] == 1]
    assert len(leg) == len(first_pose)
    for tick in (0, 100, max(first_pose)):
        row = leg[leg["tick"] == tick].iloc[0]
        assert (round(row["x"], 3), round(row["y"], 3)) == first_pose[tick]
    assert result.outcome.passes == 2 and result.direct is not None
    outcome = json.loads((tmp_path / "sim" / "outcome.json").read_text(encoding="utf-8"))
    assert outcome["category"] == result.outcome.category.value and outcome["seed"] == 3
    with pytest.raises(SimError):
        rt.simulate(world, profile="nope")


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    out = tmp_path_factory.mktemp("experiment") / "exp"
    worlds = [
        rt.sample_path("worlds/cfg01_sparse.yaml"),
        rt.sample_path("worlds/cfg03_straight.yaml"),
    ]
    return rt.run_experiment(
        worlds, runs=1, profile="paper,odometry", jobs=1, ticks=3000, out_dir=out
    )


def test_experiment_results_and_table(experiment):
    results = experiment.results
    assert len(results) == 4
    assert results[["profile", "world"]].values.tolist() == [
        ["paper", "cfg01_sparse"],
        ["paper", "cfg03_straight"],
        ["odometry", "cfg01_sparse"],
        ["odometry", "cfg03_straight"],
    ]
    with (experiment.out_dir / "results.csv").open(newline="", encoding="utf-8") as handle:
        written = list(csv.DictReader(handle))
    assert [r["category"] for r in written] == results["category"].tolist()
    assert [int(r["returned"]) for r in written] == results["returned"].tolist()
    for profile in ("paper", "odometry"):
        rows = [r for r in written if r["profile"] == profile and r["category"] != "never_found"]
        returned = sum(int(r["returned"]) for r in rows)
        trips = returned + sum(int(r["not_returned"]) for r in rows)
        full = sum(r["category"] in ("full", "full_late") for r in rows)
        table = experiment.table1(profile)
        assert (table.return_rate.successes, table.return_rate.total) == (returned, trips)
        assert (table.full_success_rate.successes, table.full_success_rate.total) == (
            full,
            len(rows),
        )
        summary = experiment.summary(profile)
        assert summary["profile"] == profile and summary["experiments"] == 2
        assert summary["return_rate"]["successes"] == returned
    assert [c["profile"] for c in experiment.summary()["combinations"]] == ["paper", "odometry"]
    with pytest.raises(SimError, match="ran no profile"):
        experiment.table1("paper", "no-fallback")


def test_experiment_rejects_bad_names_and_no_runs(tmp_path):
    world = rt.sample_path("worlds/cfg01_sparse.yaml")
    with pytest.raises(SimError, match="profile 'nope' is not one of paper, odometry"):
        rt.run_experiment([world], profile="nope")
    with pytest.raises(SimError, match="ablation needs at least one of") as caught:
        rt.run_experiment([world], ablation=" , ")
    assert caught.value.parameter == "ablation"
    # no run would make every rate 0 of 0 (NaN): refused before anything is written
    with pytest.raises(SimError) as caught:
        rt.run_experiment([world], runs=0, out_dir=tmp_path / "exp")
    assert str(caught.value) == "runs must be an integer >= 1 (runs per world), got 0."
    assert caught.value.parameter == "runs" and not (tmp_path / "exp").exists()
    with pytest.raises(SimError, match="runs must be"):
        rt.run_sensitivity([world], tmp_path / "sens", ["noise_scale=0"], runs=0)


def test_pipeline_and_report_on_the_log(route, tmp_path):
    made = rt.run_pipeline(LOG, out_dir=tmp_path / "out", formats="png")
    summary = json.loads((tmp_path / "out" / "summary.json").read_text(encoding="utf-8"))
    assert made.summary == summary
    assert summary["route_scenes"] == len(route.scenes)
    assert summary["replays"]["replay-route"]["followed"] is True
    assert list(made.replays) == ["replay-route"] and made.replays["replay-route"].followed
    assert (tmp_path / "out" / "report" / "replay-route" / "index.html").is_file()
    with pytest.raises(OutputExistsError):
        rt.run_pipeline(LOG, out_dir=tmp_path / "out")
    with pytest.raises(RouteToolsError, match="does not exist"):
        rt.run_pipeline(tmp_path / "missing.mcap", out_dir=tmp_path / "other")


def test_the_api_builds_with_the_scene_package_default_segmentation() -> None:
    import inspect

    from routetools.scene.segmentation import DEFAULT_SEGMENTATION

    for function in (rt.build_route, rt.build_routes):
        assert (
            inspect.signature(function).parameters["segmentation"].default == DEFAULT_SEGMENTATION
        )
