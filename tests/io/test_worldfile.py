"""The world format: every problem reported with its path; YAML errors with their line;
the typed World read back from a document (a run's meta.json holds one)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.errors import ValidationError
from routetools.io.worldfile import (
    dumps_world,
    load_world,
    parse_world,
    run_world,
    world_document,
    world_from_document,
)
from routetools.model import AnimatConfig, Disc, Run, World, WorldLandmark, empty_sightings
from tests.factories.sim import BAD, STRAIGHT, make_world

GOOD = """\
format: routetools.world
version: 1
name: cfg01
size: [200, 200]
base: {x: 30, y: 30, radius: 3}
resource: {x: 160, y: 150, radius: 2}
landmarks:
  - {id: 1, x: 60, y: 55, radius: 3}
obstacles:
  - {x: 100, y: 90, radius: 5}
animat:
  fov_deg: 90
  range: 40
"""


def test_good_world_loads_with_defaults_filled(tmp_path):
    path = tmp_path / "w.yaml"
    path.write_text(GOOD)
    world = load_world(path)
    assert world.animat.fov_deg == 90 and world.animat.range_cells == 40
    assert world.animat.turn_deg_per_tick == 1.5  # default (the calibration of docs/sim.md)
    doc = world_document(world)
    assert doc["base"] == {"x": 30.0, "y": 30.0, "radius": 3.0}
    assert doc["animat"]["range"] == 40 and doc["animat"]["speed"] == 0.5
    assert parse_world(dumps_world(world), "again") == world


def test_every_problem_is_reported_with_its_path():
    with pytest.raises(ValidationError) as info:
        parse_world(BAD, "bad.yaml")
    problems = info.value.problems
    text = "\n".join(problems)
    for path in (
        "name:",
        "base.radius: missing",
        "resource: expected a disc inside",
        "landmarks[1].id:",
        "landmarks[1].radius:",
        "landmarks[2]: overlaps landmarks[0]",
        "obstacles[0].colour: unknown key",
        "animat.fov_deg:",
        "animat.rnage: unknown key",
    ):
        assert any(p.startswith(path) for p in problems), (path, text)
    assert "bad.yaml is not valid (" in str(info.value)


def test_wrong_version_is_reported_alone():
    with pytest.raises(ValidationError) as info:
        parse_world(GOOD.replace("version: 1", "version: 2"), "w")
    assert info.value.problems == ["version: expected 1, got 2"]


def test_yaml_syntax_error_names_the_line():
    with pytest.raises(ValidationError) as info:
        parse_world("format: routetools.world\nname: [unclosed\nsize: 3\n", "broken.yaml")
    assert "line" in info.value.problems[0] and "not valid YAML" in info.value.problems[0]


def test_cli_validate_and_schema(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD)
    good = tmp_path / "good.yaml"
    good.write_text(dumps_world(make_world(**STRAIGHT)))
    runner = CliRunner()
    result = runner.invoke(app, ["validate", str(good), str(bad)])
    assert result.exit_code == 1
    assert "good.yaml: valid routetools.world" in result.output
    assert "landmarks[2]: overlaps landmarks[0]" in result.output
    schema = runner.invoke(app, ["schema", "world"])
    assert schema.exit_code == 0 and '"routetools.world version 1"' in schema.output


HAND_WRITTEN = {
    "format": "routetools.world",
    "version": 1,
    "name": "hand",
    "size": [50, 40],
    "base": {"x": 5, "y": 5, "radius": 2},
    "resource": {"x": 45, "y": 35, "radius": 1.5},
    "landmarks": [
        {"id": 7, "x": 20, "y": 20, "radius": 3},
        {"id": "red", "x": 30, "y": 10, "radius": 1},
    ],
    "obstacles": [{"x": 10, "y": 30, "radius": 4}],
    "animat": {"range": 25},
}


def test_world_from_a_hand_written_document():
    world = world_from_document(HAND_WRITTEN)
    assert world == World(
        name="hand",
        width_cells=50.0,
        height_cells=40.0,
        base=Disc(5.0, 5.0, 2.0),
        resource=Disc(45.0, 35.0, 1.5),
        landmarks=(
            WorldLandmark(7, Disc(20.0, 20.0, 3.0)),
            WorldLandmark("red", Disc(30.0, 10.0, 1.0)),
        ),
        obstacles=(Disc(10.0, 30.0, 4.0),),
        animat=AnimatConfig(range_cells=25.0),
    )


def test_world_document_round_trip_through_meta_json():
    world = world_from_document(HAND_WRITTEN)
    stored = json.loads(json.dumps(world_document(world)))  # as a run's meta.json holds it
    assert stored["animat"]["fov_deg"] == 120.0  # every default filled in
    assert world_from_document(stored) == world
    assert parse_world(dumps_world(world), "again") == world


def test_a_bad_world_document_is_one_clear_error():
    document = {**HAND_WRITTEN, "base": {"x": 5, "y": 5, "r": 2}}
    with pytest.raises(ValidationError) as info:
        world_from_document(document, "the world in run/meta.json")
    assert info.value.problems == [
        "base.radius: missing",
        "base.r: unknown key (allowed: x, y, radius)",
    ]
    assert str(info.value).startswith("the world in run/meta.json is not valid (2 problems):")


def test_a_runs_world_is_typed_and_absent_for_a_recording():
    meta = {"format": "routetools.run", "version": 1, "source": {}, "tick_s": 0.1, "cell_m": 0.1}
    recording = Run(meta=meta, frames=pd.DataFrame(), sightings=empty_sightings())
    assert run_world(recording) is None
    simulated = replace(recording, meta={**meta, "world": HAND_WRITTEN})
    assert run_world(simulated) == world_from_document(HAND_WRITTEN)
    broken = replace(recording, meta={**meta, "world": {"size": [10, 10]}}, path=Path("run"))
    with pytest.raises(ValidationError, match=r"the world in run/meta.json is not valid"):
        run_world(broken)
