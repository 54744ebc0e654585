"""Reports of simulated experiments, runs, replays and sweeps, and of an ingested recording.

Every figure must be written in every format and be non-empty, ``index.html`` must link
only files that exist and nothing online, and the tables must agree with counts made here
from ``results.csv`` with the csv module.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections import defaultdict

import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.io.rundir import read_run
from routetools.report import write_report
from tests.factories.figures import at, legend_texts, marker_lines, points, texts, tick_texts
from tests.factories.report import check_figures, check_index, wilson_by_quadratic

runner = CliRunner()
RUN_FIGURES = ["map", "compass", "sightings", "states"]


def invoke(*args):
    result = runner.invoke(app, [str(a) for a in args], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return result


def every_file_linked(out, index):
    """Every file of the report is linked from index.html (and index links only those), but
    for the list of routetools' own files (:data:`~routetools.io.files.FILE_LIST`)."""
    from routetools.io.files import FILE_LIST

    names = {p.name for p in out.iterdir()} - {"index.html", FILE_LIST}
    for name in names:
        assert f'href="{name}"' in index, name


def natural(name):
    """``w2`` before ``w10``: digits compared as numbers."""
    return [(0, int(p)) if p.isdigit() else (1, p) for p in re.split(r"(\d+)", name) if p]


def pass_segments(frames):
    """How many frames each stretch of one pass number holds, in order."""
    lengths = []
    previous = None
    for number in frames["pass"].tolist():
        if number != previous:
            lengths.append(0)
            previous = number
        lengths[-1] += 1
    return lengths


def check_lanes(ax, sightings):
    """A lane per object id seen (natural order), its kind in the legend once."""
    ids = sorted({str(i) for i in sightings["id"]}, key=natural)
    assert tick_texts(ax.get_yticklabels()) == ids
    assert len(ax.collections) == len(ids)
    kinds = dict(zip(sightings["id"].astype(str), sightings["kind"].astype(str), strict=True))
    seen = list(dict.fromkeys(kinds[i] for i in ids))
    texts = legend_texts(ax)
    assert texts[: len(seen)] == seen
    assert all("pass" in t for t in texts[len(seen) :])  # the tinted passes, if any


def test_simulated_experiment_report_counts_match_results_csv(sim, tmp_path, drawn):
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
    # The figures: a bar stack per world, as tall as its runs, labelled full / runs.
    ax = drawn["success_by_world"].axes[0]
    worlds = sorted({r["world"] for r in rows}, key=natural)
    assert tick_texts(ax.get_xticklabels()) == worlds
    categories = {r["category"] for r in rows}
    assert len(legend_texts(ax)) == len(categories)
    heights = [bar.get_height() for bar in ax.patches]
    assert len(heights) == len(categories) * len(worlds)
    for k, world in enumerate(worlds):
        of_world = [r for r in rows if r["world"] == world]
        assert sum(heights[k :: len(worlds)]) == len(of_world)
        full_here = sum(r["category"] in ("full", "full_late") for r in of_world)
        assert texts(ax)[k] == f"{full_here}/{len(of_world)}"
    ax = drawn["ablation"].axes[0]
    combos = {}
    for r in rows:
        key = f"{r['profile']}\n{r['ablation']}"
        combos[key] = combos.get(key, 0) + 1
    assert tick_texts(ax.get_xticklabels()) == [f"{k}\nn = {n} runs" for k, n in combos.items()]
    assert [t.get_text() for t in ax.texts] == [
        f"{returned}/{attempted}",
        f"{full}/{len(solvable)}",
        f"{by_route}/{returned}",
    ]
    assert legend_texts(ax) == ["return rate", "full success", "route share"]
    assert [bar.get_height() for bar in ax.patches] == pytest.approx(
        [returned / attempted, full / len(solvable), by_route / returned]
    )


def test_simulated_run_report_is_complete(sim, tmp_path, drawn):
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
    run = sim.run
    ax = drawn["map"].axes[0]
    # a disc and its id per landmark of the world, the world's size as the limits
    landmarks = sim.world.landmarks
    assert texts(ax)[: len(landmarks)] == [str(lm.id) for lm in landmarks]
    centres = {(p.center, p.radius) for p in ax.patches if hasattr(p, "center")}
    for lm in landmarks:
        assert ((lm.disc.x, lm.disc.y), lm.disc.radius_cells) in centres
    assert ax.get_xlim() == (0.0, sim.world.width_cells)
    # a line per stretch of one pass (one frame more, to join the next), a triangle per
    # memorised scene, a purple one per reverse scene matched on the way home
    lines = [line for line in ax.get_lines() if line.get_linestyle() == "-"]
    segments = pass_segments(run.frames)
    assert [len(line.get_xdata()) for line in lines] == [n + 1 for n in segments[:-1]] + [
        segments[-1]
    ]
    memorised = [e for e in run.events if e.type == "scene_memorised"]
    homed = [
        e for e in run.events if e.type == "scene_matched" and e.payload.get("route") == "back"
    ]
    assert len(marker_lines(ax, "^")) == len(memorised) > 0
    assert len(marker_lines(ax, "v")) == len(homed) > 0
    kinds = [(e.payload["pass"], e.payload["kind"]) for e in run.events if e.type == "pass_start"]
    entries = legend_texts(ax)
    assert [t for t in entries if t.startswith("pass ")] == [f"pass {n} ({k})" for n, k in kinds]
    assert f"memorised scene (S0-S{len(memorised) - 1})" in entries
    assert f"reference (reverse route, R0-R{len(sim.back.scenes) - 1})" in entries
    check_lanes(drawn["sightings"].axes[0], run.sightings)
    # a row per state of each level (behaviour / meta-automaton / basic automaton)
    levels = [str(v).split("/") for v in run.frames["state"]]
    rows = [
        value.replace("_", " ")
        for level in range(3)
        for value in dict.fromkeys(parts[level] for parts in levels)
    ]
    assert tick_texts(drawn["states"].axes[0].get_yticklabels()) == rows
    (dots,) = marker_lines(drawn["compass"].axes[0], ".")
    assert list(dots.get_ydata()) == pytest.approx(run.frames["compass_deg"].tolist())


def test_ingested_recording_report_says_what_is_missing(sim, tmp_path, drawn):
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
    # no world: an object per id seen, placed from the sightings, on one trajectory
    ingested = read_run(sim.ingested_dir)
    ax = drawn["map"].axes[0]
    ids = sorted({str(i) for i in ingested.sightings["id"]}, key=natural)
    assert texts(ax) == ids  # landmark ids; the base and the resource by their kind
    assert len(ax.patches) == len(ids)
    assert legend_texts(ax) == ["object (id), placed from sightings", "trajectory", "start", "end"]
    (line,) = [line for line in ax.get_lines() if line.get_linestyle() == "-"]
    assert len(line.get_xdata()) == len(ingested.frames)
    check_lanes(drawn["sightings"].axes[0], ingested.sightings)


def test_ingested_recording_without_pose_has_no_map(sim, tmp_path, drawn):
    out = tmp_path / "rep"
    invoke("report", sim.bare_dir, "-o", out, "-q", "--format", "svg")
    check_figures(out, ["compass", "sightings"], formats=("png", "svg"))
    assert not (out / "map.png").exists()
    index, images = check_index(out)
    assert images == ["compass.png", "sightings.png"]
    assert "No map: the run has no pose" in index
    assert "pose (x, y)" in index
    bare = read_run(sim.bare_dir)
    ax = drawn["compass"].axes[0]
    assert legend_texts(ax) == ["compass"]  # no yaw without a pose
    assert [line.get_linestyle() for line in ax.get_lines()] == ["None"]
    check_lanes(drawn["sightings"].axes[0], bare.sightings)


def test_objects_placed_from_sightings_are_where_the_world_has_them(sim):
    """The ingested run has no world; the map places the markers from pose + sightings."""
    from routetools.report.mapobjects import estimated_objects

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
def test_replay_reports_of_simulated_legs(sim, tmp_path, number, lost, drawn):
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
    # what the figures draw is what outcome.json says
    recognised = [(r["tick"], r["scene"]) for r in outcome["recognised"]]
    scenes, scores = drawn["replay"].axes
    assert points(marker_lines(scenes, "o")) == at(*recognised)
    route_scenes = len(sim.back.scenes)
    assert [t.get_text().split(" ")[0] for t in scenes.get_yticklabels()] == [
        str(i) for i in range(route_scenes)
    ]
    losses = [(x["tick"], x["scene"]) for x in outcome["losses"]]
    crosses = points(marker_lines(scenes, "X"))
    assert sorted(map(tuple, crosses)) == sorted(losses)
    verdicts = [line for line in scores.get_lines() if line.get_linestyle() == "None"]
    assert sum(len(line.get_xdata()) for line in verdicts) == outcome["ticks_replayed"]
    ax = drawn["replay_map"].axes[0]
    first = outcome["lost"]
    tail = [str(scene) for _, scene in recognised]
    tail += [f"lost: scene {first['scene']}, tick {first['tick']}"] if lost else []
    drawn_texts = texts(ax)
    on_dots = [t.get_text() for t in ax.texts if t.get_color() == "white"]  # in the green dots
    assert on_dots == tail[: len(recognised)]
    if lost:
        assert drawn_texts.count(tail[-1]) == 1
    assert len(marker_lines(ax, "X")) == len(losses)
    entries = legend_texts(ax)
    assert ("route lost (first)" in entries) is lost
    assert ("lost again" in entries) is (len(losses) > 1)
    goal = bool(outcome["reached_goal"]) and outcome["goal_tick"] is not None
    assert ("log reached the goal" in entries) is goal
    assert len(marker_lines(ax, "*")) == int(goal)


def test_sweep_report_of_simulated_runs(sim, tmp_path, drawn):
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
    ax = drawn["sweep"].axes[0]
    assert tick_texts(ax.get_yticklabels()) == ["0.6", "1"]
    assert ax.get_ylabel() == "match threshold"
    assert ax.get_title() == "Sweep: 2 combinations x 2 runs"
    followed = [
        sum(r["followed"] == "true" for r in rows if r["match_threshold"] == value) / 2
        for value in ("0.6", "1")
    ]
    assert [bar.get_width() for bar in ax.patches] == pytest.approx(followed)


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
