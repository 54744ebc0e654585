"""Every report writes every figure (non-empty, every format), an offline index, same bytes."""

from __future__ import annotations

import json

import matplotlib as mpl
import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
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
from tests.factories.replay import SAMPLE_ROUTE, following_run
from tests.factories.report import check_figures, check_index, write_sim_like_run

runner = CliRunner()


def report(path, out, *extra):
    result = runner.invoke(
        app, ["report", str(path), "-o", str(out), "-q", *extra], catch_exceptions=False
    )
    assert result.exit_code == 0, result.output
    return result


def test_experiment_report_files(experiment_dir, tmp_path):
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
    assert bad.exit_code == 2 and "--format 'jpg'" in bad.output
    assert not (tmp_path / "x").exists()


def test_run_report_draws_map_compass_sightings_and_states(sim_like_run, tmp_path):
    # Every format of a run report is checked on a simulated run in test_sim_reports.py.
    out = tmp_path / "rep"
    report(sim_like_run, out, "--format", "svg")
    stems = ["map", "compass", "sightings", "states"]
    check_figures(out, stems, formats=("png", "svg"))
    index, images = check_index(out)
    assert images == [f"{s}.png" for s in stems]
    assert "Reverse route (back.json)" in index and "reached_base" in index


def test_run_without_pose_or_world_skips_the_map_with_a_note(tmp_path):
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


def test_run_with_pose_but_no_world_draws_the_trajectory(tmp_path):
    run = write_sim_like_run(tmp_path / "run", with_world=False)
    out = tmp_path / "rep"
    report(run, out, "--format", "png")
    check_figures(out, ["map", "compass", "sightings", "states"], formats=("png",))
    assert "has no world" in (out / "index.html").read_text()


def test_replay_report_shows_scenes_scores_and_loss(tmp_path):
    from routetools.io.routefile import load_route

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


def test_sweep_report(tmp_path):
    from routetools.io.routefile import load_route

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
    from routetools.report.runplots import PASS_COLOURS, ROLE_COLOURS, pass_colours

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
