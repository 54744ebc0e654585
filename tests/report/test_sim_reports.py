"""Reports of simulated experiments, runs, replays and sweeps, and of an ingested recording.

Every figure must be written in every format and be non-empty, ``index.html`` must link
only files that exist and nothing online, and the tables must agree with counts made here
from ``results.csv`` with the csv module.
"""

from __future__ import annotations

import csv
import json
import math
from collections import defaultdict

import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.report import write_report
from tests.factories.report import check_figures, check_index, wilson_by_quadratic

runner = CliRunner()
RUN_FIGURES = ["map", "compass", "sightings", "states"]


def invoke(*args):
    result = runner.invoke(app, [str(a) for a in args], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return result


def every_file_linked(out, index):
    """Every file of the report is linked from index.html (and index links only those)."""
    names = {p.name for p in out.iterdir()} - {"index.html"}
    for name in names:
        assert f'href="{name}"' in index, name


def test_simulated_experiment_report_counts_match_results_csv(sim, tmp_path):
    out = tmp_path / "rep"
    invoke("report", sim.experiment_dir, "-o", out, "-q")
    check_figures(out, ["ablation", "success_by_world"])
    index, images = check_index(out)
    every_file_linked(out, index)
    assert images == ["ablation.png", "success_by_world.png"]

    # Count results.csv independently.
    rows = list(csv.DictReader((sim.experiment_dir / "results.csv").open()))
    assert len(rows) == 4  # 2 worlds x 2 runs
    by = defaultdict(list)
    for row in rows:
        by[row["category"]].append(row)
    table = {r["category"]: r for r in csv.DictReader((out / "table1.csv").open())}
    for category, members in by.items():
        got = table[category]
        assert int(got["experiments"]) == len(members)
        for column in ("passes", "round_trips"):
            values = [int(m[column]) for m in members]
            assert int(got[f"{column}_min"]) == min(values)
            assert int(got[f"{column}_max"]) == max(values)
        assert int(got["returned"]) == sum(int(m["returned"]) for m in members)
        assert int(got["not_returned"]) == sum(int(m["not_returned"]) for m in members)
    for category in set(table) - set(by):
        assert table[category]["experiments"] == "0"
    solvable = [r for r in rows if r["category"] != "never_found"]
    returned = sum(int(r["returned"]) for r in solvable)
    attempted = returned + sum(int(r["not_returned"]) for r in solvable)
    full = sum(r["category"] in ("full", "full_late") for r in solvable)
    by_route = sum(int(r["returned_by_route"]) for r in solvable)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["experiments"] == 4 and summary["worlds"] == 2
    for key, (k, n) in (
        ("return_rate", (returned, attempted)),
        ("full_success_rate", (full, len(solvable))),
        ("route_share", (by_route, returned)),
    ):
        assert (summary[key]["successes"], summary[key]["total"]) == (k, n)
        assert summary[key]["value"] == pytest.approx(k / n)
        low, high = wilson_by_quadratic(k, n)
        assert summary[key]["ci95_low"] == pytest.approx(low, abs=1e-9)
        assert summary[key]["ci95_high"] == pytest.approx(high if k < n else 1.0, abs=1e-9)
    # The experiment's settings are shown, and the world names.
    assert "Experiment settings (meta.json)" in index
    for row in rows:
        assert row["world"] in index


def test_simulated_run_report_is_complete(sim, tmp_path):
    out = tmp_path / "rep"
    invoke("report", sim.run_dir, "-o", out, "-q")
    check_figures(out, RUN_FIGURES)
    index, images = check_index(out)
    every_file_linked(out, index)
    assert images == [f"{s}.png" for s in RUN_FIGURES]
    assert "Not in this run" not in index  # a simulated run has everything
    assert "Reverse route (back.json)" in index and "Route (route.json)" in index
    # The outcome table shows the simulator's category.
    assert sim.result.outcome.category.value in index


def test_ingested_recording_report_says_what_is_missing(sim, tmp_path):
    """A run made by rendering a simulated leg to a bag and ingesting it: no world, pass,
    state or events, but a pose (from the bag's odometry)."""
    out = tmp_path / "rep"
    result = invoke("report", sim.ingested_dir, "-o", out, "-q")
    stems = ["map", "compass", "sightings"]
    check_figures(out, stems)
    assert not (out / "states.png").exists()
    index, images = check_index(out)
    every_file_linked(out, index)
    assert images == [f"{s}.png" for s in stems]
    assert (
        "Not in this run (so not shown): pass column, state column, events, world in "
        "meta.json, route.json, back.json, outcome.json."
    ) in index
    assert "no state column" in index and "has no world" in index
    assert "note: Not in this run" in result.output


def test_ingested_recording_without_pose_has_no_map(sim, tmp_path):
    out = tmp_path / "rep"
    invoke("report", sim.bare_dir, "-o", out, "-q", "--format", "svg")
    check_figures(out, ["compass", "sightings"], formats=("png", "svg"))
    assert not (out / "map.png").exists()
    index, images = check_index(out)
    assert images == ["compass.png", "sightings.png"]
    assert "No map: the run has no pose" in index
    assert "pose (x, y)" in index


def test_objects_placed_from_sightings_are_where_the_world_has_them(sim):
    """The ingested run has no world; the map places the markers from pose + sightings."""
    from routetools.io.rundir import read_run
    from routetools.report.runplots import estimated_objects

    placed = estimated_objects(read_run(sim.ingested_dir))
    truth = {str(lm.id): lm.disc for lm in sim.world.landmarks}
    landmarks = [k for k in placed if k in truth]
    assert len(landmarks) >= 4
    for key in landmarks:
        x, y, _ = placed[key]
        assert math.hypot(x - truth[key].x, y - truth[key].y) < 3.0, key
    if "base" in placed:
        base = sim.world.base
        assert math.hypot(placed["base"][0] - base.x, placed["base"][1] - base.y) < 4.0


@pytest.mark.parametrize(("number", "lost"), [(2, False), (1, True)])
def test_replay_reports_of_simulated_legs(sim, tmp_path, number, lost):
    replay_dir = tmp_path / "replay"
    # (on the outbound leg, without the period allowance the route is lost every 61 ticks)
    tighter = ("--set", "period_factor=0") if lost else ()
    invoke(
        "replay",
        sim.run_dir / "back.json",
        sim.run_dir,
        "--pass",
        number,
        "-o",
        replay_dir,
        "-q",
        *tighter,
    )
    outcome = json.loads((replay_dir / "outcome.json").read_text())
    out = tmp_path / "rep"
    formats = ("png", "pdf", "svg") if lost else ("png",)
    invoke("report", replay_dir, "-o", out, "-q", "--format", ",".join(formats))
    check_figures(out, ["replay", "replay_map"], formats=formats)
    index, images = check_index(out)
    every_file_linked(out, index)
    assert images == ["replay.png", "replay_map.png"]
    if lost:
        assert outcome["lost"] is not None
        assert f"Why it was lost: {outcome['lost']['why'][:40]}" in index
        assert f'<td class="num">{outcome["lost"]["tick"]}</td>' in index
        assert len(outcome["losses"]) > 1  # the outbound leg is lost again and again
        assert f"The route was lost {len(outcome['losses'])} times" in index
        for number, loss in enumerate(outcome["losses"], start=1):
            assert (
                f'<tr><td class="num">{number}</td><td class="num">{loss["scene"]}</td>'
                f'<td class="num">{loss["tick"]}</td></tr>'
            ) in index
    else:
        assert outcome["reached_goal"] and "<td>yes</td>" in index
    for scene in outcome["recognised"]:
        assert f'<td class="num">{scene["tick"]}</td>' in index


def test_sweep_report_of_simulated_runs(sim, tmp_path):
    sweep_dir = tmp_path / "sweep"
    invoke(
        "replay",
        sim.run_dir / "route.json",
        sim.run_dir,
        sim.other_dir,
        "--pass",
        "3",
        "--sweep",
        "match_threshold=0.6,1",
        "-o",
        sweep_dir,
        "-q",
        "-j",
        "1",
    )
    out = tmp_path / "rep"
    invoke("report", sweep_dir, "-o", out, "-q")
    check_figures(out, ["sweep"])
    index, _ = check_index(out)
    every_file_linked(out, index)
    rows = list(csv.DictReader((sweep_dir / "sweep.csv").open()))
    assert len(rows) == 4
    # The rows table: every row of sweep.csv, each naming its run.
    assert index.count(f"<td>{sim.other_dir}</td>") == 2
    assert index.count(f"<td>{sim.run_dir}</td>") == 2


def test_write_report_is_callable_from_python_for_every_kind(sim, tmp_path):
    kinds = {}
    for name, path in (("experiment", sim.experiment_dir), ("ingested", sim.ingested_dir)):
        summary = write_report(path, tmp_path / name, formats=("svg",))
        kinds[name] = summary.kind.value
        assert "index.html" in summary.files
        for file in summary.files:
            assert (tmp_path / name / file).stat().st_size > 0
    assert kinds == {"experiment": "experiment", "ingested": "run"}


def test_replay_report_without_its_run_says_there_is_no_map(sim, tmp_path):
    import shutil

    run = tmp_path / "moved-run"
    shutil.copytree(sim.run_dir, run)
    replay_dir = tmp_path / "replay"
    invoke("replay", run / "back.json", run, "--pass", "2", "-o", replay_dir, "-q")
    shutil.rmtree(run)
    out = tmp_path / "rep"
    result = invoke("report", replay_dir, "-o", out, "-q", "--format", "png")
    assert not (out / "replay_map.png").exists() and (out / "replay.png").is_file()
    assert "No map: the replayed run" in (out / "index.html").read_text()
    assert "note: No map: the replayed run" in result.output
