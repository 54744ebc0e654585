"""Errors name parameters as a Python caller knows them; the CLI renders its flags."""

from __future__ import annotations

import ast
import pickle
import re
from pathlib import Path

import pytest

import routetools
from routetools.errors import (
    IngestError,
    Param,
    ReportError,
    ReverseError,
    RouteToolsError,
    SceneError,
    SimError,
    ValidationError,
    render,
)

FLAGS = {"seed": ("--seed", False), "force": ("--force", True), "ids": ("--ids", False)}


def test_a_parameter_reads_as_a_keyword_or_as_a_flag():
    err = SimError(Param("seed", -1), " must be >= 0; ", Param("force", True), " is no help.")
    assert str(err) == "seed=-1 must be >= 0; force=True is no help."
    assert err.render(FLAGS.get) == "--seed -1 must be >= 0; --force is no help."
    assert err.parameter == "seed"
    # a value as the shell takes it: quoted only when it must be
    assert Param("ids", "1-9").text("--ids") == "--ids 1-9"
    assert Param("ids", "1 9").text("--ids") == "--ids '1 9'"
    assert Param("ids", "1 9").text() == "ids='1 9'"
    assert Param("ids").text() == "ids" and Param("ids").text("--ids") == "--ids"
    # a parameter the command has no flag for keeps its Python name
    assert SimError(Param("cell_m", 0.0), " is bad.").render(FLAGS.get) == "cell_m=0.0 is bad."


def test_parameters_survive_nesting_and_pickling():
    inner = SimError("the run: ", Param("seed", 3), " is taken.")
    outer = ReportError(inner)
    assert outer.parameter == "seed" and outer.render(FLAGS.get) == "the run: --seed 3 is taken."
    again = pickle.loads(pickle.dumps(outer))
    assert type(again) is ReportError and again.render(FLAGS.get) == "the run: --seed 3 is taken."
    invalid = ValidationError(Param("settings"), ["delta_cells: expected a number"])
    back = pickle.loads(pickle.dumps(invalid))
    assert back.problems == ["delta_cells: expected a number"]
    assert str(back) == "settings is not valid (1 problem):\n  delta_cells: expected a number"
    assert render(["rerun with ", Param("ids", "1-9")], FLAGS.get) == "rerun with --ids 1-9"
    assert SimError("plain").parameter is None and str(SimError("plain")) == "plain"
    assert SimError("x", parameter="width_px").parameter == "width_px"


def _raised(make) -> RouteToolsError:
    with pytest.raises(RouteToolsError) as caught:
        make()
    return caught.value


@pytest.mark.parametrize(
    ("make", "parameter", "message"),
    [
        (lambda: _sim_options(seed=-1), "seed", "seed must be an integer >= 0, got -1."),
        (lambda: _sim_options(ticks=0), "ticks", "ticks (per run) must be at least 1, got 0."),
        (lambda: _ingest_options(jobs=0), "jobs", "jobs=0 must be at least 1."),
        (
            lambda: _ingest_options(start_s=5.0, end_s=2.5),
            "end_s",
            "end_s=2.5 must be after start_s=5.0 (seconds from the recording's start).",
        ),
        (
            lambda: _render_options(fov_deg=200.0),
            "fov_deg",
            "fov_deg=200.0 must be between 1 and 170 degrees.",
        ),
        (
            lambda: _render_options(marker_size_m=0.0),
            "marker_size_m",
            "marker_size_m=0.0 must be a positive number of metres.",
        ),
        (
            lambda: _parse_formats("jpg"),
            "formats",
            "formats='jpg' is not a list of pdf, png, svg; write e.g. formats='pdf,png'.",
        ),
        (
            lambda: _parse_ids("4-2"),
            "ids",
            "ids='4-2': the range '4-2' ends before it starts; write it as 2-4.",
        ),
        (
            lambda: _parse_set(["delta_cells"]),
            "settings",
            "settings='delta_cells' is not KEY=VALUE; write e.g. settings='delta_cells=6'.",
        ),
    ],
)
def test_a_library_call_names_the_parameter(make, parameter, message):
    err = _raised(make)
    assert err.parameter == parameter
    assert str(err) == message and "--" not in str(err)


def test_reverse_route_names_its_keywords():
    from routetools.api import load_route, sample_path
    from routetools.reverse import Predicted, reverse_route

    route = load_route(sample_path("route.json"))
    err = _raised(lambda: Predicted(speed_cells_per_tick=0.0))
    assert isinstance(err, ReverseError) and err.parameter == "speed_cells_per_tick"
    err = _raised(lambda: reverse_route(route, now_tick=-1))
    assert err.parameter == "now_tick" and str(err) == "now_tick must be a tick >= 0, got -1."


def test_force_advice_names_the_keyword(tmp_path):
    from routetools.io.files import check_output

    (tmp_path / "out.json").write_text("{}", encoding="utf-8")
    err = _raised(lambda: check_output(tmp_path / "out.json", False))
    assert err.parameter == "force"
    assert str(err) == f"{tmp_path / 'out.json'} already exists; use force=True to replace it."


def test_dictionary_hint_names_the_keyword():
    from routetools.ingest.survey import DictionaryCount, DictionarySurvey

    survey = DictionarySurvey(2, (DictionaryCount("DICT_5X5_1000", 1, (3,)),))
    advice = "0 sightings with DICT_4X4_50; DICT_5X5_1000 finds markers in 1 of 2 sampled frames"
    assert survey.hint("DICT_4X4_50") == f"{advice}: rerun with dictionary='DICT_5X5_1000'"
    flags = {"dictionary": ("--dictionary", False)}.get
    assert survey.hint("DICT_4X4_50", flag_of=flags) == (
        f"{advice}: rerun with --dictionary DICT_5X5_1000"
    )


FLAG = re.compile(r"(?<![\w-])--[a-z]")


def _message_strings(source: str) -> list[tuple[int, str]]:
    """The string constants of a module that are not docstrings (f-string parts included)."""
    tree = ast.parse(source)
    docs = {
        id(node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)
    }
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs
    ]


def test_no_library_message_names_a_flag():
    """Flags are the CLI's words: outside routetools/cli the messages name parameters (no
    string needs an exception; docstrings and comments may still tell of the commands)."""
    package = Path(routetools.__file__).parent
    found = [
        f"{path.relative_to(package)}:{line}: {text!r}"
        for path in sorted(package.rglob("*.py"))
        if "cli" not in path.relative_to(package).parts
        for line, text in _message_strings(path.read_text(encoding="utf-8"))
        if FLAG.search(text)
    ]
    assert found == []


def test_the_flag_test_sees_flags():
    """The check above finds a flag in a message but not in a docstring or in ``a--b``."""
    source = '"""Run with --seed."""\nraise SimError(f"give --seed {x}")\nA = "a--b"\n'
    assert [text for _, text in _message_strings(source) if FLAG.search(text)] == ["give --seed "]


def _sim_options(**kwargs):
    from routetools.sim.config import SimOptions

    return SimOptions(**kwargs)


def _ingest_options(**kwargs):
    from routetools.ingest import IngestOptions

    return IngestOptions(**kwargs)


def _render_options(**kwargs):
    from routetools.render import RenderOptions

    return RenderOptions(**kwargs)


def _parse_formats(text):
    from routetools.report.core import parse_formats

    return parse_formats(text)


def _parse_ids(text):
    from routetools.ingest import parse_ids

    return parse_ids(text)


def _parse_set(items):
    from routetools.scene import parse_set_options

    return parse_set_options(items)


def test_errors_are_of_their_stage():
    assert isinstance(_raised(lambda: _ingest_options(jobs=0)), IngestError)
    assert isinstance(_raised(lambda: _render_options(fov_deg=0.5)), SimError)
    assert isinstance(_raised(lambda: _parse_set(["x"])), SceneError)


def test_unknown_keywords_are_the_parameter():
    from routetools.replay import ReplayConfig, split_overrides
    from routetools.scene import SceneConfig, config_with_overrides

    err = _raised(
        lambda: split_overrides(SceneConfig(), ReplayConfig(), {"bogus": 1}, "the settings")
    )
    assert isinstance(err, ValidationError) and err.parameter == "bogus"
    err = _raised(lambda: config_with_overrides(SceneConfig(), {"delta_cells": "x"}, "a file"))
    assert err.parameter == "delta_cells"
    # given by the CLI's --set (the parameter settings), the error is about that parameter
    err = _raised(lambda: config_with_overrides(SceneConfig(), {"bogus": 1}))
    assert err.parameter == "settings"
    back = pickle.loads(pickle.dumps(ValidationError("the settings", ["x: bad"], key="x")))
    assert back.parameter == "x" and back.problems == ["x: bad"]


def test_replay_names_an_unknown_setting():
    import routetools as rt

    route = rt.load_route(rt.sample_path("route.json"))
    with pytest.raises(ValidationError, match="bogus_setting: unknown setting") as caught:
        rt.replay_route(route, rt.sample_path("recordings/out.csv"), settings={"bogus_setting": 3})
    assert caught.value.parameter == "settings"


def test_built_in_types_where_they_fit(tmp_path):
    from routetools.api import ingest_bag, ingest_log, load_route, read_run
    from routetools.errors import MissingFileError, MissingRecordingError, RunFormatError

    missing = tmp_path / "nothing"
    for load, stage in (
        (load_route, RouteToolsError),
        (read_run, RunFormatError),
        (ingest_bag, IngestError),
        (ingest_log, IngestError),
    ):
        with pytest.raises(FileNotFoundError) as caught:
            load(missing)
        assert isinstance(caught.value, stage), load
        assert str(missing) in str(caught.value) and caught.value.args == (str(caught.value),)
    assert issubclass(MissingFileError, FileNotFoundError)
    assert issubclass(MissingRecordingError, IngestError)
    with pytest.raises(ValueError):
        _sim_options(seed=-1)
    assert issubclass(ValidationError, ValueError) and issubclass(ReverseError, ValueError)
    # an OSError's several arguments would be an errno and a file name: the parts are kept
    err = MissingRecordingError("the file ", Param("camera_info", "c.yaml"), " does not exist.")
    assert str(err) == "the file camera_info='c.yaml' does not exist."
    assert err.parameter == "camera_info" and err.errno is None
    again = pickle.loads(pickle.dumps(err))
    assert again.render(FLAGS.get) == err.render(FLAGS.get) and again.parameter == "camera_info"
