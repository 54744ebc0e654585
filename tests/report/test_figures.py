"""Every report writes every figure (non-empty, every format), an offline index, same bytes."""

from __future__ import annotations

import json

import matplotlib as mpl
import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.io.routefile import load_route
from routetools.io.rundir import read_run
from routetools.model import Event
from routetools.model.outcome import ablation_table
from routetools.report import (
    plot_ablation,
    plot_compass,
    plot_run_map,
    plot_sightings,
    plot_states,
    plot_success_by_world,
    read_results,
    write_report,
)
from routetools.report.style import new_figure
from tests.factories.figures import (
    at,
    legend_texts,
    legend_title,
    marker_lines,
    points,
    spans,
    texts,
    tick_texts,
)
from tests.factories.replay import SAMPLE_ROUTE, following_run
from tests.factories.report import (
    SIM_LIKE_TICKS,
    check_figures,
    check_index,
    sim_like_frame,
    write_sim_like_run,
)

runner = CliRunner()


def report(path, out, *extra):
    result = runner.invoke(
        app, ["report", str(path), "-o", str(out), "-q", *extra], catch_exceptions=False
    )
    assert result.exit_code == 0, result.output
    return result


def test_experiment_report_files(experiment_dir, tmp_path, drawn):
    out = tmp_path / "rep"
    result = report(experiment_dir, out)
    assert "experiment report" in result.output
    check_figures(out, ["ablation", "success_by_world"])
    index, images = check_index(out)
    assert images == ["ablation.png", "success_by_world.png"]
    assert "94.1%" in index and "Table 1" in index and "Ablation" in index
    for name in (
        "table1.md",
        "table1.csv",
        "table1.tex",
        "summary.json",
        "ablation.md",
        "ablation.csv",
    ):
        assert (out / name).stat().st_size > 0
    check_success_by_world(drawn["success_by_world"].axes[0])
    check_ablation(drawn["ablation"].axes[0])


def check_success_by_world(ax):
    """RESULT_ROWS by world (w10 last): w1 full 2, repeat_lost 1; w2 full_late 2,
    never_found 1; w10 full 1, repeat_failed_returned 1."""
    assert tick_texts(ax.get_xticklabels()) == ["w1", "w2", "w10"]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("world (landmark configuration)", "runs")
    assert ax.get_title() == "Outcome by world (label: full successes / runs)"
    # a stack per category present (the order of Table 1), a bar per world in each
    expected = {
        "full": [2, 0, 1],
        "full, found late": [0, 2, 0],
        "2nd search failed, lost": [1, 0, 0],
        "2nd search failed, returned": [0, 0, 1],
        "never found": [0, 1, 0],
    }
    assert legend_texts(ax) == list(expected)
    assert legend_title(ax) == "outcome"
    heights = [bar.get_height() for bar in ax.patches]
    assert heights == [h for stack in expected.values() for h in stack]
    assert texts(ax) == ["2/3", "2/3", "1/2"]  # full successes / runs per world
    assert list(ax.get_yticks()) == [0, 1, 2, 3]


def check_ablation(ax):
    """One combination (paper, none) of 8 runs: return rate 16/17, full success 5/7, route
    share 0/16, each bar's counts above it."""
    assert tick_texts(ax.get_xticklabels()) == ["paper\nnone\nn = 8 runs"]
    assert [t.get_text() for t in ax.texts] == ["16/17", "5/7", "0/16"]
    assert legend_texts(ax) == ["return rate", "full success", "route share"]
    assert [bar.get_height() for bar in ax.patches] == pytest.approx([16 / 17, 5 / 7, 0.0])
    assert ax.get_ylabel() == "fraction"
    assert ax.get_title() == "Ablation (runs that found the resource at least once)"


def test_reports_are_not_overwritten_without_force(experiment_dir, tmp_path):
    # Byte-identical output is checked across processes in test_determinism.py.
    report(experiment_dir, tmp_path / "e1", "--format", "png")
    before = (tmp_path / "e1" / "index.html").read_bytes()
    again = runner.invoke(app, ["report", str(experiment_dir), "-o", str(tmp_path / "e1")])
    assert again.exit_code == 1 and "use --force" in again.output
    assert (tmp_path / "e1" / "index.html").read_bytes() == before
    forced = runner.invoke(
        app, ["report", str(experiment_dir), "-o", str(tmp_path / "e1"), "--force", "-q"]
    )
    assert forced.exit_code == 0
    assert (tmp_path / "e1" / "success_by_world.pdf").is_file()


def test_format_option_limits_the_vector_formats(experiment_dir, tmp_path):
    out = tmp_path / "rep"
    report(experiment_dir, out, "--format", "svg")
    assert (out / "success_by_world.svg").is_file() and (out / "success_by_world.png").is_file()
    assert not (out / "success_by_world.pdf").exists()
    bad = runner.invoke(
        app, ["report", str(experiment_dir), "-o", str(tmp_path / "x"), "--format", "jpg"]
    )
    assert bad.exit_code == 2 and "--format jpg is not a list" in bad.output
    assert not (tmp_path / "x").exists()


def test_run_report_draws_map_compass_sightings_and_states(sim_like_run, tmp_path, drawn):
    # Every format of a run report is checked on a simulated run in test_sim_reports.py.
    out = tmp_path / "rep"
    report(sim_like_run, out, "--format", "svg")
    stems = ["map", "compass", "sightings", "states"]
    check_figures(out, stems, formats=("png", "svg"))
    index, images = check_index(out)
    assert images == [f"{s}.png" for s in stems]
    assert "Reverse route (back.json)" in index and "reached_base" in index
    check_sim_like_map(drawn["map"].axes[0], len(load_route(sim_like_run / "back.json").scenes))
    check_sim_like_compass(drawn["compass"].axes[0], with_pose=True)
    check_sim_like_sightings(drawn["sightings"].axes[0])
    check_sim_like_states(drawn["states"].axes[0])


def _sim_like_xy(tick):
    return sim_like_frame(tick)[:2]


def check_sim_like_map(ax, back_scenes):
    """The hand-laid WORLD (field, an obstacle, landmarks 1-3, base, resource), two passes,
    the three memorised scenes (events at ticks 0, 60, 120) and the rings of the route's
    references (landmark 1, 2, the resource) and of back.json's."""
    from matplotlib.patches import Circle, Rectangle, RegularPolygon

    kinds = [type(p) for p in ax.patches]
    assert kinds[:7] == [Rectangle, Circle, Circle, Circle, Circle, RegularPolygon, Circle]
    field, obstacle, *landmarks = ax.patches[:5]
    assert (field.get_width(), field.get_height()) == (200.0, 200.0)
    assert obstacle.center == (80.0, 130.0) and obstacle.radius == 4.0
    assert [lm.center for lm in landmarks] == [(120.0, 125.0), (140.0, 140.0), (60.0, 150.0)]
    assert ax.patches[5].xy == (100.0, 100.0)  # the base
    assert ax.patches[6].center == (150.0, 160.0)  # the resource
    rings = ax.patches[7:]
    direct = [r.center for r in rings if r.get_linestyle() == "-"]
    assert direct == [(120.0, 125.0), (140.0, 140.0), (150.0, 160.0)]
    assert all(r.get_linestyle() == "--" for r in rings[3:]) and rings[3:]
    assert texts(ax) == ["1", "2", "3", "S0", "S1", "S2", *(f"R{i}" for i in range(back_scenes))]
    trajectories = [line for line in ax.get_lines() if line.get_linestyle() == "-"]
    assert [len(line.get_xdata()) for line in trajectories] == [161, 160]  # + 1 joining frame
    assert points(trajectories[:1])[:1] == at(_sim_like_xy(0))
    assert points(trajectories[1:])[-1:] == at(_sim_like_xy(319))
    assert points(marker_lines(ax, "^")) == at(*(_sim_like_xy(t) for t in (0, 60, 120)))
    assert points(marker_lines(ax, "s")) == at(_sim_like_xy(0), _sim_like_xy(319))
    assert legend_texts(ax) == [
        "obstacle",
        "base",
        "resource",
        "landmark (id)",
        "pass 1",
        "pass 2",
        "start",
        "end",
        "memorised scene (S0-S2)",
        "reference (direct)",
        f"reference (reverse route, R0-R{back_scenes - 1})",
    ]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == (
        "x (cells)",
        "y (cells)",
        "Run map",
    )
    assert ax.get_xlim() == (0.0, 200.0) and ax.get_ylim() == (0.0, 200.0)


def check_sim_like_compass(ax, with_pose):
    """320 compass readings as dots, the yaw (= the compass) as a line when there is a pose,
    the two passes tinted and named."""
    compass = [sim_like_frame(t)[2] for t in range(SIM_LIKE_TICKS)]
    (dots,) = marker_lines(ax, ".")
    assert list(dots.get_xdata()) == list(range(SIM_LIKE_TICKS))
    assert list(dots.get_ydata()) == pytest.approx(compass)
    yaw = [line for line in ax.get_lines() if line.get_linestyle() == "-"]
    assert [list(line.get_ydata()) for line in yaw] == (
        [pytest.approx(compass)] if with_pose else []
    )
    bands = ["pass 1", "pass 2"]  # the tints of the two passes
    assert legend_texts(ax) == (["compass", "yaw (pose)"] if with_pose else ["compass"]) + bands
    if with_pose:  # the yaw line is drawn over the dots (under them it was hidden)
        assert yaw[0].get_zorder() > dots.get_zorder()
    assert tick_texts(ax.get_yticklabels()) == ["0 N", "90 E", "180 S", "270 W", "360 N"]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == (
        "tick",
        "heading (deg)",
        "Compass",
    )
    assert texts(ax) == ["pass 1", "pass 2"]
    assert len(ax.patches) == 2  # a tint per pass


def check_sim_like_sightings(ax):
    """A lane per id (natural order), a bar per run of frames in which it was seen:
    landmark 1 while tick % 40 < 25, landmark 2 in 50-149, the resource 120-159, the base
    from 300."""
    assert tick_texts(ax.get_yticklabels()) == ["1", "2", "base", "resource"]
    assert [spans(c) for c in ax.collections] == [
        [(40.0 * k, 25.0) for k in range(8)],
        [(50.0, 100.0)],
        [(300.0, 20.0)],
        [(120.0, 40.0)],
    ]
    assert legend_texts(ax) == ["landmark", "base", "resource", "pass 1", "pass 2"]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("tick", "object id")
    assert ax.get_title() == "Sightings per marker"


def check_sim_like_states(ax):
    """States by level in order of appearance: scout (0-159) and homing (160-319); move on
    bearing except at tick % 60 in 45-59 before 160 (go around); move and turn alike."""
    assert tick_texts(ax.get_yticklabels()) == [
        "scout",
        "homing",
        "move on bearing",
        "go around",
        "move",
        "turn",
    ]
    on_bearing = [(0.0, 45.0), (60.0, 45.0), (120.0, 200.0)]
    around = [(45.0, 15.0), (105.0, 15.0)]
    assert [spans(c) for c in ax.collections] == [
        [(0.0, 160.0)],
        [(160.0, 160.0)],
        on_bearing,
        around,
        on_bearing,
        around,
    ]
    from matplotlib.legend import Legend

    (levels,) = [a for a in ax.artists if isinstance(a, Legend)]
    assert [t.get_text() for t in levels.get_texts()] == [
        "behaviour",
        "meta-automaton",
        "basic automaton",
    ]
    assert levels.get_title().get_text() == "level"
    # the tinted bands behind the bars have their own legend (issue 24)
    assert legend_texts(ax) == ["pass 1", "pass 2"]
    assert legend_title(ax) == "background: pass"
    assert ax.get_title() == "Automaton states"


def test_run_without_pose_or_world_skips_the_map_with_a_note(tmp_path, drawn):
    run = write_sim_like_run(tmp_path / "run", with_pose=False, with_world=False, with_state=False)
    out = tmp_path / "rep"
    result = report(run, out)
    assert not (out / "map.png").exists()
    check_figures(out, ["compass", "sightings"])
    index, images = check_index(out)
    assert images == ["compass.png", "sightings.png"]
    assert "No map: the run has no pose" in index
    assert "no state column" in index
    assert "note: No map" in result.output
    assert set(drawn) == {"compass", "sightings"}
    check_sim_like_compass(drawn["compass"].axes[0], with_pose=False)
    check_sim_like_sightings(drawn["sightings"].axes[0])


def test_run_with_pose_but_no_world_draws_the_trajectory(tmp_path, drawn):
    from matplotlib.patches import Circle, RegularPolygon

    run = write_sim_like_run(tmp_path / "run", with_world=False)
    out = tmp_path / "rep"
    report(run, out, "--format", "png")
    check_figures(out, ["map", "compass", "sightings", "states"], formats=("png",))
    assert "has no world" in (out / "index.html").read_text()
    ax = drawn["map"].axes[0]
    # no field: the four objects seen (1, 2, base, resource), placed from the sightings
    # (the base a hexagon), then the rings of route.json's three references
    placed = ax.patches[:4]
    assert [type(p) for p in placed] == [Circle, Circle, RegularPolygon, Circle]
    assert all(p.get_alpha() < 1 for p in placed)
    assert [r.get_linestyle() for r in ax.patches[4:7]] == ["-", "-", "-"]
    assert texts(ax)[:7] == ["1", "2", "base", "resource", "S0", "S1", "S2"]
    entries = legend_texts(ax)
    assert entries[:6] == [
        "object (id), placed from sightings",
        "pass 1",
        "pass 2",
        "start",
        "end",
        "memorised scene (S0-S2)",
    ]
    assert "obstacle" not in entries and "landmark (id)" not in entries
    assert points(marker_lines(ax, "^")) == at(*(_sim_like_xy(t) for t in (0, 60, 120)))


def test_replay_report_shows_scenes_scores_and_loss(tmp_path, drawn):

    route = load_route(SAMPLE_ROUTE)
    run = following_run(tmp_path / "run", route, until_scene=1, elsewhere=True, goal_tick=None)
    replay_dir = tmp_path / "replay"
    result = runner.invoke(
        app,
        ["replay", str(SAMPLE_ROUTE), str(run), "-o", str(replay_dir), "-q"],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.output
    out = tmp_path / "rep"
    assert "replay report" in report(replay_dir, out).output
    check_figures(out, ["replay"])
    index, images = check_index(out)
    assert images == ["replay.png"]
    assert "Why it was lost: neither scene 1 nor scene 2 matched" in index
    assert '<td class="num">235</td>' in index
    # the run showed scene 0 from tick 0 and scene 1 from tick 120, then other landmarks
    assert set(drawn) == {"replay"}  # the hand-built run has no pose: no map
    scenes, scores = drawn["replay"].axes
    assert tick_texts(scenes.get_yticklabels()) == ["0 {1,3}", "1 {4}", "2 {5}", "3 {resource}"]
    assert scenes.get_ylabel() == "route scene" and scores.get_ylabel() == "match score"
    assert legend_texts(scenes) == ["active scene", "scene recognised", "route lost (first)"]
    (active,) = [line for line in scenes.get_lines() if line.get_linestyle() == "-"]
    assert list(active.get_xdata()) == list(range(331))  # ticks 0-330
    assert points(marker_lines(scenes, "o")) == at((0, 0), (120, 1))
    assert points(marker_lines(scenes, "X")) == at((235, 1))
    assert texts(scenes) == ["lost: scene 1, tick 235"]
    (top,) = scenes.child_axes
    assert top.get_xlabel() == "time (s; 0.1 s per tick)"
    # a verdict marker per tick; the loss among them; the default threshold 0.6
    verdicts = [line for line in scores.get_lines() if line.get_linestyle() == "None"]
    assert sum(len(line.get_xdata()) for line in verdicts) == 331
    assert list(marker_lines(scores, "X")[0].get_xdata()) == [235]
    entries = legend_texts(scores)
    assert "lost" in entries and "match threshold 0.6" in entries
    assert scores.get_title() == "Match scores (active scene)"


def test_sweep_report(tmp_path, drawn):
    route = load_route(SAMPLE_ROUTE)
    run = following_run(tmp_path / "run", route)
    sweep_dir = tmp_path / "sweep"
    result = runner.invoke(
        app,
        [
            "replay",
            str(SAMPLE_ROUTE),
            str(run),
            "-o",
            str(sweep_dir),
            "-q",
            "-j",
            "1",
            "--sweep",
            "lost_after_ticks=10,200",
        ],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.output
    out = tmp_path / "rep"
    report(sweep_dir, out)
    check_figures(out, ["sweep"])
    check_index(out)
    # the run shows every scene of the route and the resource: followed under both settings
    ax = drawn["sweep"].axes[0]
    assert tick_texts(ax.get_yticklabels()) == ["10", "200"]
    assert ax.get_ylabel() == "lost after ticks"
    assert ax.get_title() == "Sweep: 2 combinations x 1 run"
    assert [bar.get_width() for bar in ax.patches] == [1.0, 1.0]  # followed: 1 of 1
    assert points(marker_lines(ax, "D")) == at((1.0, 0), (1.0, 1))  # 4 of 4 scenes
    assert len(points(marker_lines(ax, "X"))) == 0  # never lost
    assert legend_texts(ax) == [
        "route followed",
        "scenes recognised (mean)",
        "lost at least once (none: no cross)",
    ]


def test_unknown_directory_is_refused(tmp_path):
    (tmp_path / "empty").mkdir()
    result = runner.invoke(app, ["report", str(tmp_path / "empty"), "-o", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert "holds none of results.csv" in result.output
    assert not (tmp_path / "o").exists()


def test_plot_functions_draw_on_a_given_axes_and_leave_rc_alone(experiment_dir, sim_like_run):
    before = dict(mpl.rcParams)
    run = read_run(sim_like_run)
    results = read_results(experiment_dir / "results.csv")
    for plot, args in (
        (plot_success_by_world, (results,)),
        (plot_ablation, (ablation_table(results),)),
        (plot_run_map, (run,)),
        (plot_compass, (run,)),
        (plot_sightings, (run,)),
        (plot_states, (run,)),
    ):
        fig, ax = new_figure()
        assert plot(*args, ax=ax) is fig
        assert ax.has_data() or ax.patches
        own = plot(*args)
        assert own is not fig and own.axes
    after = dict(mpl.rcParams)
    assert {k for k in before if before[k] != after[k]} == set()


def test_write_report_api(experiment_dir, tmp_path):
    summary = write_report(experiment_dir, tmp_path / "api", formats=("pdf",))
    assert summary.kind.value == "experiment"
    assert "success_by_world.pdf" in summary.files and "index.html" in summary.files
    assert json.loads((tmp_path / "api" / "summary.json").read_text())["experiments"] == 8
    with pytest.raises(Exception, match="is the input"):
        write_report(experiment_dir, experiment_dir)


def test_pass_colours_few_by_number_many_by_kind(tmp_path):
    from routetools.report.passes import PASS_COLOURS, ROLE_COLOURS, pass_colours

    run = read_run(write_sim_like_run(tmp_path / "run"))
    colours, legend = pass_colours(run, [1, 2])
    assert colours == {1: PASS_COLOURS[0], 2: PASS_COLOURS[1]}
    assert [label for label, _ in legend] == ["pass 1", "pass 2"]
    # Eight passes without pass_start events: odd ones outbound, even ones return.
    colours, legend = pass_colours(run, list(range(1, 9)))
    assert legend == [
        ("outbound passes (4)", ROLE_COLOURS["outbound"]),
        ("return passes (4)", ROLE_COLOURS["return"]),
    ]
    assert colours[3] == ROLE_COLOURS["outbound"] and colours[8] == ROLE_COLOURS["return"]
    kinds = ["scout", "homing", "scout", "homing", "scout", "homing", "forager", "homing"]
    events = tuple(Event(i, "pass_start", {"pass": i + 1, "kind": k}) for i, k in enumerate(kinds))
    from dataclasses import replace

    colours, legend = pass_colours(replace(run, events=events), list(range(1, 9)))
    assert legend == [
        ("scout passes (3)", ROLE_COLOURS["scout"]),
        ("homing passes (4)", ROLE_COLOURS["homing"]),
        ("forager passes (1)", ROLE_COLOURS["forager"]),
    ]
    _, legend = pass_colours(replace(run, events=events[:2]), [1, 2])
    assert [label for label, _ in legend] == ["pass 1 (scout)", "pass 2 (homing)"]
