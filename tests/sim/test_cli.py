"""`routetools sim run` and `sim experiment`: the files they write, and bad input."""

from __future__ import annotations

import csv
import json

import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.io.rundir import read_run
from routetools.io.worldfile import dumps_world
from tests.factories.sim import BAD, STRAIGHT, make_world

runner = CliRunner()


def world_file(tmp_path, name="straight", **layout):
    path = tmp_path / f"{name}.yaml"
    path.write_text(dumps_world(make_world(name=name, **(layout or STRAIGHT))))
    return path


def test_sim_run_writes_a_run_with_routes_and_outcome(tmp_path):
    world = world_file(tmp_path)
    out = tmp_path / "run"
    result = runner.invoke(
        app, ["sim", "run", str(world), "-o", str(out), "--seed", "6", "--ticks", "4000", "--quiet"]
    )
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} >= {
        "meta.json",
        "frames.parquet",
        "sightings.parquet",
        "events.jsonl",
        "route.json",
        "back.json",
        "outcome.json",
    }
    outcome = json.loads((out / "outcome.json").read_text())
    assert outcome["category"] == "full"
    assert (outcome["passes"], outcome["round_trips"], outcome["returned"]) == (4, 2, 2)
    assert outcome["pass_kinds"] == ["scout", "homing", "forager", "homing"]
    run = read_run(out)
    # the state trace: behaviour / meta-automaton:state / basic automaton, every tick
    states = run.frames["state"]
    assert len(states) == outcome["ticks"]
    assert states.str.fullmatch(r"[a-z_]+/([a-z_]+:[a-z_]+|-)/[a-z_]+").all()
    assert run.meta["source"]["seed"] == 6
    # the same command again: refused without --force, byte-identical with it
    again = runner.invoke(
        app, ["sim", "run", str(world), "-o", str(out), "--seed", "6", "--ticks", "4000", "--quiet"]
    )
    assert again.exit_code == 1 and "already exists" in again.output
    assert "Traceback" not in again.output
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    forced = runner.invoke(
        app,
        [
            "sim",
            "run",
            str(world),
            "-o",
            str(out),
            "--seed",
            "6",
            "--ticks",
            "4000",
            "--quiet",
            "--force",
        ],
    )
    assert forced.exit_code == 0
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_sim_run_rejects_a_broken_world_with_paths(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD)
    out = tmp_path / "run"
    result = runner.invoke(app, ["sim", "run", str(bad), "-o", str(out), "--quiet"])
    assert result.exit_code == 1
    assert "landmarks[2]: overlaps landmarks[0]" in result.output
    assert "base.radius" in result.output
    assert "Traceback" not in result.output
    assert not out.exists()


def test_sim_experiment_writes_results_and_table(tmp_path):
    worlds = [world_file(tmp_path), world_file(tmp_path, "empty", landmarks=[])]
    tables = {}
    for jobs in (1, 2):
        out = tmp_path / f"exp{jobs}"
        result = runner.invoke(
            app,
            [
                "sim",
                "experiment",
                *map(str, worlds),
                "-o",
                str(out),
                "--runs",
                "2",
                "--ticks",
                "3000",
                "--jobs",
                str(jobs),
                "--quiet",
            ],
        )
        assert result.exit_code == 0, result.output
        tables[jobs] = (out / "results.csv").read_text()
        assert {p.name for p in out.iterdir()} == {
            ".routetools-files",
            "results.csv",
            "table1.md",
            "ablation.md",
            "ablation.csv",
            "outcomes.json",
            "meta.json",
        }
    assert tables[1] == tables[2]  # the seeds of the runs do not depend on --jobs
    rows = list(csv.DictReader(tables[1].splitlines()))
    assert list(rows[0]) == [
        "world",
        "run",
        "seed",
        "heading",
        "category",
        "passes",
        "round_trips",
        "returned",
        "not_returned",
        "ticks",
        "profile",
        "ablation",
        "returned_by_route",
        "fallback_ticks",
        "returned_by_scenes",
    ]
    assert {(r["profile"], r["ablation"]) for r in rows} == {("paper", "none")}
    meta = json.loads((tmp_path / "exp1" / "meta.json").read_text())
    assert meta["min_period_ticks"] == 50 and meta["options"]["profile"] == "paper"
    assert [(r["world"], r["run"], r["heading"]) for r in rows] == [
        ("straight", "0", "0"),
        ("straight", "1", "180"),
        ("empty", "0", "0"),
        ("empty", "1", "180"),
    ]
    assert {r["category"] for r in rows if r["world"] == "empty"} == {"never_found"}
    for r in rows:
        assert int(r["returned"]) + int(r["not_returned"]) == int(r["round_trips"])
    table = (tmp_path / "exp1" / "table1.md").read_text()
    found = [r for r in rows if r["category"] != "never_found"]
    returned = sum(int(r["returned"]) for r in found)
    trips = sum(int(r["round_trips"]) for r in found)
    assert f"({returned} of {trips} round trips ended at the base" in table
    full = sum(r["category"] in ("full", "full_late") for r in found)
    assert f"({full} of {len(found)} runs were full or full_late" in table


def test_sim_experiment_runs_every_profile_and_ablation(tmp_path):
    worlds = [world_file(tmp_path)]
    out = tmp_path / "exp"
    result = runner.invoke(
        app,
        [
            "sim",
            "experiment",
            *map(str, worlds),
            "-o",
            str(out),
            "--runs",
            "2",
            "--ticks",
            "3000",
            "--quiet",
            "--profile",
            "paper,odometry",
            "--ablate",
            "none,no-fallback",
        ],
    )
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((out / "results.csv").read_text().splitlines()))
    combos = [
        ("paper", "none"),
        ("paper", "no-fallback"),
        ("odometry", "none"),
        ("odometry", "no-fallback"),
    ]
    # a row per run and combination, in the order asked for, each on the same seeds
    assert [(r["profile"], r["ablation"]) for r in rows] == [c for c in combos for _ in (0, 1)]
    assert (
        len({tuple(r["seed"] for r in rows if (r["profile"], r["ablation"]) == c) for c in combos})
        == 1
    )
    for r in rows:
        assert 0 <= int(r["returned_by_route"]) <= int(r["returned"])
    # ablation.csv: the figures counted again here from results.csv
    table = list(csv.DictReader((out / "ablation.csv").read_text().splitlines()))
    assert [(t["profile"], t["ablation"]) for t in table] == combos
    for t in table:
        mine = [
            r
            for r in rows
            if (r["profile"], r["ablation"]) == (t["profile"], t["ablation"])
            and r["category"] != "never_found"
        ]
        returned = sum(int(r["returned"]) for r in mine)
        trips = returned + sum(int(r["not_returned"]) for r in mine)
        by_route = sum(int(r["returned_by_route"]) for r in mine)
        full = sum(r["category"] in ("full", "full_late") for r in mine)
        assert (int(t["return_rate_successes"]), int(t["return_rate_total"])) == (returned, trips)
        assert (int(t["full_success_successes"]), int(t["full_success_total"])) == (full, len(mine))
        assert (int(t["route_share_successes"]), int(t["route_share_total"])) == (
            by_route,
            returned,
        )
        assert int(t["runs"]) == 2
    assert "| paper | no-fallback | 2 |" in (out / "ablation.md").read_text()
    bad = runner.invoke(
        app,
        [
            "sim",
            "experiment",
            *map(str, worlds),
            "-o",
            str(tmp_path / "bad"),
            "--profile",
            "paper,ant",
        ],
    )
    assert bad.exit_code == 2 and "'ant' is not one of paper, odometry" in bad.output
    assert not (tmp_path / "bad").exists()


def test_sim_run_homes_by_a_predicted_reverse_route(tmp_path):
    from routetools.errors import SimError
    from routetools.sim.config import SimOptions

    world = world_file(tmp_path)
    out = tmp_path / "run"
    result = runner.invoke(
        app,
        [
            "sim",
            "run",
            str(world),
            "-o",
            str(out),
            "--seed",
            "6",
            "--ticks",
            "4000",
            "--quiet",
            "--reverse-method",
            "predicted",
        ],
    )
    assert result.exit_code == 0, result.output
    back = json.loads((out / "back.json").read_text())
    assert back["meta"]["reverse"]["method"] == "predicted"
    meta = json.loads((out / "meta.json").read_text())
    assert meta["source"]["options"]["reverse_method"] == "predicted"
    with pytest.raises(SimError, match="unknown reverse method 'guessed'"):
        SimOptions(reverse_method="guessed")


def test_sim_options_make_a_choices_name_its_member_and_refuse_another_name():
    from routetools.errors import SimError
    from routetools.reverse import ReverseMethod
    from routetools.sim.choices import Ablation, Profile
    from routetools.sim.config import SimOptions

    options = SimOptions(profile="odometry", ablation="no-fallback", reverse_method="predicted")
    assert options.profile is Profile.ODOMETRY
    assert options.ablation is Ablation.NO_FALLBACK
    assert options.reverse_method is ReverseMethod.PREDICTED
    document = options.document()
    assert json.dumps([document["profile"], document["ablation"], document["reverse_method"]]) == (
        '["odometry", "no-fallback", "predicted"]'
    )
    for name, value, sentence in [
        ("profile", "paperr", "unknown profile 'paperr'; expected one of paper, odometry."),
        (
            "ablation",
            "no-route",
            "unknown ablation 'no-route'; expected one of none, no-reverse-route, no-fallback.",
        ),
        (
            "reverse_method",
            "guessed",
            "unknown reverse method 'guessed'; expected one of mirror, predicted.",
        ),
    ]:
        with pytest.raises(SimError) as caught:
            SimOptions(**{name: value})
        assert str(caught.value) == sentence and caught.value.parameter == name


def test_sim_run_takes_one_profile_and_the_parser_knows_them_all(tmp_path):
    import typer

    root = typer.main.get_command(app)
    with typer.Context(root) as ctx:
        command = root.get_command(ctx, "sim").get_command(ctx, "run")  # type: ignore[attr-defined]
    choices = {p.name: tuple(getattr(p.type, "choices", ())) for p in command.params}
    assert choices["profile"] == ("paper", "odometry")
    assert choices["ablate"] == ("none", "no-reverse-route", "no-fallback")
    assert choices["reverse_method"] == ("mirror", "predicted")
    world = world_file(tmp_path)
    out = tmp_path / "run"
    both = runner.invoke(
        app, ["sim", "run", str(world), "-o", str(out), "--profile", "paper,odometry"]
    )
    assert both.exit_code == 2 and "'paper,odometry' is not one of" in both.output
    assert not out.exists()
