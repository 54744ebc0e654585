"""The thin CLI: reverse, validate, schema, --version; errors as one line, exit codes."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from routetools import __version__
from routetools.api import sample_path
from routetools.cli.main import app

SAMPLE = sample_path("route.json")
runner = CliRunner()


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.stdout.strip() == f"routetools {__version__}"


def test_reverse_writes_file_and_refuses_overwrite(tmp_path):
    out = tmp_path / "back.json"
    before = SAMPLE.read_bytes()
    result = runner.invoke(app, ["reverse", str(SAMPLE), "-o", str(out)])
    assert result.exit_code == 0, result.output
    back = json.loads(out.read_text(encoding="utf-8"))
    assert back["kind"] == "reverse"
    # sample periods: 120, 30, 110, 70 -> scenes 3,2,1 get periods 70,110,30: two kept + base
    assert len(back["scenes"]) == 3
    assert SAMPLE.read_bytes() == before
    again = runner.invoke(app, ["reverse", str(SAMPLE), "-o", str(out)])
    assert again.exit_code == 1
    assert "already exists; use --force" in again.stderr
    assert runner.invoke(app, ["reverse", str(SAMPLE), "-o", str(out), "--force"]).exit_code == 0


def test_reverse_to_stdout_is_deterministic():
    first = runner.invoke(app, ["reverse", str(SAMPLE), "-o", "-", "--min-period", "0"])
    second = runner.invoke(app, ["reverse", str(SAMPLE), "-o", "-", "--min-period", "0"])
    assert first.exit_code == 0
    assert first.stdout == second.stdout
    assert len(json.loads(first.stdout)["scenes"]) == 4


def test_reverse_of_reverse_is_one_line_error(tmp_path):
    back = tmp_path / "back.json"
    runner.invoke(app, ["reverse", str(SAMPLE), "-o", str(back)])
    result = runner.invoke(app, ["reverse", str(back), "-o", str(tmp_path / "x.json")])
    assert result.exit_code == 1
    assert result.stderr.startswith("error: this route is already a reverse route")
    assert "Traceback" not in result.output
    assert not (tmp_path / "x.json").exists()


def test_bad_input_no_traceback_and_debug_shows_it(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "routetools.route"', encoding="utf-8")
    result = runner.invoke(app, ["reverse", str(bad), "-o", str(tmp_path / "o.json")])
    assert result.exit_code == 1
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("error: ")
    debug = runner.invoke(app, ["--debug", "reverse", str(bad), "-o", str(tmp_path / "o.json")])
    assert debug.exit_code == 1
    assert debug.exception is not None


def test_usage_error_exits_2():
    assert runner.invoke(app, ["reverse"]).exit_code == 2


def test_validate_lists_every_problem_of_every_file(tmp_path):
    doc = json.loads(SAMPLE.read_text(encoding="utf-8"))
    doc["scenes"][0]["heading_deg"] = "north"
    doc["scenes"][1]["compass_deg"] = -1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc), encoding="utf-8")
    cut = tmp_path / "cut.json"
    cut.write_text("{", encoding="utf-8")
    result = runner.invoke(app, ["validate", str(SAMPLE), str(bad), str(cut)])
    assert result.exit_code == 1
    assert f"{SAMPLE}: valid routetools.route" in result.stdout
    assert 'scenes[0].heading_deg: expected a number in [0, 360), got "north"' in result.stderr
    assert "scenes[1].compass_deg: expected a number in [0, 360), got -1" in result.stderr
    assert "cut.json is not valid JSON" in result.stderr
    assert "2 of 3 files are not valid." in result.stderr
    assert "Traceback" not in result.output


def test_validate_all_good_exits_0():
    assert runner.invoke(app, ["validate", str(SAMPLE)]).exit_code == 0


def test_schema_route_prints_json_schema():
    result = runner.invoke(app, ["schema", "route"])
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["properties"]["format"] == {"const": "routetools.route"}
    assert runner.invoke(app, ["schema", "nope"]).exit_code == 2


def test_schema_help_names_every_schema():
    from routetools.cli.formats import SCHEMAS

    text = " ".join(runner.invoke(app, ["schema", "--help"], env={"COLUMNS": "200"}).output.split())
    assert "Which format: route or world." in text
    assert sorted(SCHEMAS) == ["route", "world"]
    world = json.loads(runner.invoke(app, ["schema", "world"]).stdout)
    assert world["title"] == "routetools.world version 1"


def test_output_is_the_input_is_refused(tmp_path):
    copy = tmp_path / "r.json"
    copy.write_bytes(SAMPLE.read_bytes())
    result = runner.invoke(app, ["reverse", str(copy), "-o", str(copy), "--force"])
    assert result.exit_code == 1
    assert copy.read_bytes() == SAMPLE.read_bytes()
