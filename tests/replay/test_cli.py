"""`routetools replay` on hand-built runs: output files, summary, sweeps, bad input."""

from __future__ import annotations

import csv
import json

import pyarrow.parquet as pq
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.io.routefile import dumps_route
from routetools.reverse import Mirror, Predicted, reverse_route
from tests.factories.replay import SAMPLE_ROUTE

runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, [str(a) for a in args], catch_exceptions=False)


def test_single_replay_writes_timeline_outcome_and_route(tmp_path, sample_route, build_following):
    run = build_following(tmp_path / "run", sample_route)
    out = tmp_path / "replay"
    result = invoke("replay", SAMPLE_ROUTE, run, "-o", out, "--quiet")
    assert result.exit_code == 0, result.output
    assert "followed: yes" in result.output
    assert "log reached the goal at tick 325" in result.output
    assert sorted(p.name for p in out.iterdir()) == [
        ".routetools-files",
        "outcome.json",
        "route.json",
        "timeline.parquet",
    ]
    # the list of what routetools wrote (--force replaces nothing else)
    listed = (out / ".routetools-files").read_text(encoding="utf-8")
    assert listed == "outcome.json\nroute.json\ntimeline.parquet\n"
    table = pq.read_table(out / "timeline.parquet")
    assert table.column_names == ["tick", "scene", "score", "next_score", "verdict", "reasons"]
    assert table.num_rows == 326
    outcome = json.loads((out / "outcome.json").read_text())
    assert outcome["format"] == "routetools.replay"
    assert list(outcome)[2:4] == ["followed", "reached_goal"]
    assert outcome["followed"] is True and outcome["reached_goal"] is True
    assert outcome["scenes_recognised"] == 4
    assert outcome["recognised"] == [
        {"scene": 0, "tick": 0},
        {"scene": 1, "tick": 120},
        {"scene": 2, "tick": 150},
        {"scene": 3, "tick": 260},
    ]
    assert outcome["lost"] is None
    assert outcome["settings"]["replay"]["lost_after_ticks"] == 60
    assert outcome["settings"]["scene"]["delta_cells"] == 8.0

    again = invoke("replay", SAMPLE_ROUTE, run, "-o", out, "--quiet")
    assert again.exit_code == 1
    assert "already exists; use --force" in again.output


def test_replay_is_deterministic(tmp_path, sample_route, build_following):
    run = build_following(
        tmp_path / "run", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    for name in ("a", "b"):
        assert invoke("replay", SAMPLE_ROUTE, run, "-o", tmp_path / name, "-q").exit_code == 0
    for name in ("outcome.json", "timeline.parquet", "route.json"):
        first = (tmp_path / "a" / name).read_bytes()
        assert first == (tmp_path / "b" / name).read_bytes()
    outcome = json.loads((tmp_path / "a" / "outcome.json").read_text())
    assert outcome["lost"]["scene"] == 1 and outcome["lost"]["tick"] == 235
    assert "neither scene 1 nor scene 2" in outcome["lost"]["why"]


def test_set_changes_the_outcome_and_bad_keys_are_refused(tmp_path, sample_route, build_following):
    run = build_following(
        tmp_path / "run", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    out = tmp_path / "r"
    ok = invoke(
        "replay",
        SAMPLE_ROUTE,
        run,
        "-o",
        out,
        "-q",
        "--set",
        "lost_after_ticks=10",
        "--set",
        "period_factor=0",
    )
    assert ok.exit_code == 0, ok.output
    assert json.loads((out / "outcome.json").read_text())["lost"]["tick"] == 20

    bad = invoke("replay", SAMPLE_ROUTE, run, "-o", tmp_path / "x", "--set", "nonsense=1")
    assert bad.exit_code == 2
    assert "nonsense: unknown setting" in bad.output and "delta_cells" in bad.output
    assert not (tmp_path / "x").exists()
    worse = invoke("replay", SAMPLE_ROUTE, run, "-o", tmp_path / "x", "--set", "delta_cells")
    assert worse.exit_code == 2 and "is not KEY=VALUE" in worse.output
    value = invoke(
        "replay", SAMPLE_ROUTE, run, "-o", tmp_path / "x", "--set", "lost_after_ticks=-3"
    )
    assert value.exit_code == 2 and "lost_after_ticks" in value.output
    mp = invoke("replay", SAMPLE_ROUTE, run, "-o", tmp_path / "x", "--set", "min_period=10")
    assert mp.exit_code == 2 and "only with --reverse" in mp.output
    assert "Traceback" not in bad.output + worse.output + value.output + mp.output


def test_sweep_writes_one_row_per_combination_and_run(tmp_path, sample_route, build_following):
    good = build_following(tmp_path / "good", sample_route)
    lost = build_following(
        tmp_path / "lost", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    out1, out2 = tmp_path / "s1", tmp_path / "s2"
    args = [
        "--sweep",
        "lost_after_ticks=10,60,200",
        "--sweep",
        "match_threshold=0.5,0.9",
        "--set",
        "period_factor=0",
        "-q",
    ]
    r1 = invoke("replay", SAMPLE_ROUTE, good, lost, "-o", out1, "--jobs", "1", *args)
    assert r1.exit_code == 0, r1.output
    r2 = invoke("replay", SAMPLE_ROUTE, good, lost, "-o", out2, "--jobs", "2", *args)
    assert r2.exit_code == 0, r2.output
    assert (out1 / "sweep.csv").read_bytes() == (out2 / "sweep.csv").read_bytes()
    rows = list(csv.DictReader((out1 / "sweep.csv").open()))
    assert len(rows) == 3 * 2 * 2
    assert list(rows[0]) == [
        "lost_after_ticks",
        "match_threshold",
        "run",
        "followed",
        "scenes",
        "recognised",
        "log_reached_goal",
        "ending",
        "lost_scene",
        "lost_tick",
        "losses",
        "goal_tick",
    ]
    order = [(r["lost_after_ticks"], r["match_threshold"], r["run"]) for r in rows]
    expected = [
        (a, m, str(p)) for a in ("10", "60", "200") for m in ("0.5", "0.9") for p in (good, lost)
    ]
    assert order == expected
    # Exact copies of the memorised scenes score 1.0, so both thresholds behave alike.
    by = {(r["lost_after_ticks"], r["match_threshold"], r["run"]): r for r in rows}
    # lost_after 10: scene 0 seen at 0..9, scene 1 only from 120 -> lost at scene 0, tick 20.
    # The replay goes on after a loss, so the good run still reaches the goal.
    assert by[("10", "0.5", str(good))]["lost_tick"] == "20"
    assert by[("10", "0.5", str(good))]["log_reached_goal"] == "true"
    # It is lost again in the gap 160 -> 260, after its last landmark scene (2, recognised
    # at 150): not followed. With lost_after 200 it never is.
    assert by[("10", "0.5", str(good))]["followed"] == "false"
    assert by[("200", "0.9", str(good))]["followed"] == "true"
    assert by[("200", "0.9", str(good))]["losses"] == "0"
    # lost_after 200 covers every gap of the good run (largest: 160 -> 260, 100 ticks).
    assert by[("200", "0.9", str(good))]["log_reached_goal"] == "true"
    assert by[("200", "0.9", str(good))]["recognised"] == "4"
    assert by[("200", "0.9", str(good))]["goal_tick"] == "325"
    # lost_after 60 without period allowance: scene 0 seen at 0..9 -> lost at tick 70.
    lost_row = by[("60", "0.5", str(lost))]
    assert (lost_row["lost_scene"], lost_row["lost_tick"]) == ("0", "70")
    meta = json.loads((out1 / "sweep.json").read_text())
    assert meta["rows"] == 12 and meta["sweep"]["match_threshold"] == ["0.5", "0.9"]


def test_reverse_flag_reverses_the_direct_route_and_sweeps_min_period(
    tmp_path, sample_route, build_run, scene_sightings
):
    # Show the reverse route's scenes (min_period 50 keeps scenes 2 and 0 of the direct
    # route, then the base scene) and log the arrival at the base.
    back = reverse_route(sample_route, min_period_ticks=50)
    assert len(back.scenes) == 3
    rows, compass = [], []
    ticks = list(range(back.scenes[0].t_start_tick, back.scenes[-1].t_end_tick + 1))
    for t in ticks:
        current = max(i for i, s in enumerate(back.scenes) if s.t_start_tick <= t or i == 0)
        compass.append(back.scenes[current].compass_deg)
    for scene in back.scenes[:-1]:
        for t in range(scene.t_start_tick, scene.t_start_tick + 5):
            rows.extend(scene_sightings(scene, t))
    arrival = back.scenes[-1].t_start_tick + 20
    run = build_run(
        tmp_path / "run", ticks, compass, rows, events=[{"tick": arrival, "type": "reached_base"}]
    )
    out = tmp_path / "rev"
    result = invoke("replay", SAMPLE_ROUTE, run, "-o", out, "--reverse", "-q")
    assert result.exit_code == 0, result.output
    outcome = json.loads((out / "outcome.json").read_text())
    assert outcome["reached_goal"] is True and outcome["goal_tick"] == arrival
    assert outcome["route"]["kind"] == "reverse" and outcome["route"]["scenes"] == 3
    assert (out / "route.json").read_text() == dumps_route(back)

    sweep = invoke(
        "replay",
        SAMPLE_ROUTE,
        run,
        "-o",
        tmp_path / "sw",
        "--reverse",
        "-q",
        "--sweep",
        "min_period=0,50,200",
        "-j",
        "1",
    )
    assert sweep.exit_code == 0, sweep.output
    rows = list(csv.DictReader((tmp_path / "sw" / "sweep.csv").open()))
    # Scenes kept: min_period 0 -> all 3 direct scenes but the last, + base = 4; 50 -> 3;
    # 200 -> only the base scene.
    assert [r["scenes"] for r in rows] == ["4", "3", "1"]

    again = invoke("replay", out / "route.json", run, "-o", tmp_path / "y", "--reverse")
    assert again.exit_code == 1 and "already a reverse route" in again.output


def test_a_foreign_run_says_not_followed_though_the_log_reached_the_goal(
    tmp_path, sample_route, build_following
):
    run = build_following(tmp_path / "run", sample_route, until_scene=-1, elsewhere=True)
    result = invoke("replay", SAMPLE_ROUTE, run, "-o", tmp_path / "out", "-q")
    assert result.exit_code == 0, result.output
    assert "followed: no" in result.output
    assert "log reached the goal at tick 325" in result.output
    outcome = json.loads((tmp_path / "out" / "outcome.json").read_text())
    assert outcome["followed"] is False and outcome["reached_goal"] is True


def test_reverse_method_is_a_replay_setting_used_with_reverse(
    tmp_path, sample_route, build_following
):
    run = build_following(tmp_path / "run", sample_route)
    for method, made_by in {"mirror": Mirror(), "predicted": Predicted()}.items():
        out = tmp_path / method
        result = invoke(
            "replay",
            SAMPLE_ROUTE,
            run,
            "--reverse",
            "--set",
            f"reverse_method={method}",
            "-o",
            out,
            "-q",
        )
        assert result.exit_code == 0, result.output
        followed = json.loads((out / "route.json").read_text())
        assert followed["meta"]["reverse"]["method"] == method
        expected = reverse_route(sample_route, method=made_by)
        assert (out / "route.json").read_text() == dumps_route(expected)
    refused = invoke(
        "replay",
        SAMPLE_ROUTE,
        run,
        "--set",
        "reverse_method=predicted",
        "-o",
        tmp_path / "no",
        "-q",
    )
    assert refused.exit_code == 2 and "applies only with --reverse" in refused.output
    bad = invoke(
        "replay",
        SAMPLE_ROUTE,
        run,
        "--reverse",
        "--set",
        "reverse_method=flip",
        "-o",
        tmp_path / "bad",
        "-q",
    )
    assert bad.exit_code == 2 and "reverse_method: expected one of mirror, predicted" in bad.output
