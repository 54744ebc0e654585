"""Fuzzed readers: generated and mutated inputs for every file format routetools reads.

Each reader gets well-formed documents with random values put in random places, and valid
files with random byte-level damage (flips, cuts, insertions, deletions, repeats). A reader
may accept an input or refuse it with a :class:`RouteToolsError` (exit 1 on the command
line); any other exception is a bug. ``ROUTETOOLS_FUZZ_EXAMPLES`` sets the examples per test
(default 150: about 2,500 inputs in all, some 25 s of CPU time); the examples are
derandomised, so a run is repeatable.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.errors import RouteToolsError

SAMPLES = sample_path()
EXAMPLES = int(os.environ.get("ROUTETOOLS_FUZZ_EXAMPLES", "150"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    database=None,
    derandomize=True,
    suppress_health_check=list(HealthCheck),
)

# -- strategies --------------------------------------------------------------------------

SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
    | st.sampled_from(
        [
            "",
            "left",
            "right",
            "landmark",
            "resource",
            "base",
            "direct",
            "reverse",
            "routetools.route",
            "routetools.run",
            "1e400",
            "-0",
        ]
    )
)
VALUES = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=8,
)


def _paths(document: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path to a value inside a JSON-like document."""
    out = [prefix]
    if isinstance(document, dict):
        for key, value in document.items():
            out += _paths(value, (*prefix, key))
    elif isinstance(document, list):
        for index, value in enumerate(document):
            out += _paths(value, (*prefix, index))
    return out


@st.composite
def changed_documents(draw: Any, document: Any) -> Any:
    """``document`` with one to three values replaced, removed or added."""
    document = json.loads(json.dumps(document))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(_paths(document)))
        if not path:
            document = draw(VALUES)
            continue
        parent = document
        try:
            for step in path[:-1]:
                parent = parent[step]
            action = draw(st.sampled_from(["replace", "remove", "add"]))
            if action == "replace":
                parent[path[-1]] = draw(VALUES)
            elif action == "remove":
                del parent[path[-1]]
            elif isinstance(parent, dict):
                parent[draw(st.text(max_size=8))] = draw(VALUES)
            else:
                parent.insert(path[-1], draw(VALUES))
        except (KeyError, IndexError, TypeError):
            continue  # the path went away with an earlier change
    return document


@st.composite
def damaged_bytes(draw: Any, data: bytes) -> bytes:
    """``data`` with one to four byte-level changes."""
    out = bytearray(data)
    for _ in range(draw(st.integers(1, 4))):
        if not out:
            out += draw(st.binary(max_size=8))
            continue
        at = draw(st.integers(0, len(out) - 1))
        action = draw(st.sampled_from(["flip", "cut", "insert", "delete", "repeat"]))
        if action == "flip":
            out[at] ^= 1 << draw(st.integers(0, 7))
        elif action == "cut":
            del out[at:]
        elif action == "insert":
            out[at:at] = draw(
                st.binary(min_size=1, max_size=8)
                | st.sampled_from([b"\x00", b"\xff\xfe", b'"', b"{", b"\n", b"NaN"])
            )
        elif action == "delete":
            del out[at : at + draw(st.integers(1, 16))]
        else:
            end = min(len(out), at + draw(st.integers(1, 64)))
            out[at:at] = out[at:end]
    return bytes(out)


def refused_or_read(read: Any, path: Path) -> None:
    """The reader returns, or raises one of ours with a message."""
    try:
        read(path)
    except RouteToolsError as err:
        assert str(err).strip()


def as_yaml(document: Any) -> str:
    return yaml.safe_dump(document, sort_keys=False, allow_unicode=True)


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


# -- route JSON --------------------------------------------------------------------------

ROUTE_TEXT = (SAMPLES / "route.json").read_text(encoding="utf-8")
ROUTE = json.loads(ROUTE_TEXT)


@FUZZ
@given(document=changed_documents(ROUTE))
def test_route_documents(scratch, document):
    from routetools.io.routefile import load_route

    path = scratch / "route.json"
    path.write_text(json.dumps(document), encoding="utf-8")
    refused_or_read(load_route, path)


@FUZZ
@given(data=damaged_bytes(ROUTE_TEXT.encode()))
def test_route_bytes(scratch, data):
    from routetools.io.routefile import load_route

    path = scratch / "route.json"
    path.write_bytes(data)
    refused_or_read(load_route, path)


# -- world YAML --------------------------------------------------------------------------

WORLD_TEXT = (SAMPLES / "worlds" / "cfg08_groups.yaml").read_text(encoding="utf-8")
WORLD = yaml.safe_load(WORLD_TEXT)


@FUZZ
@given(document=changed_documents(WORLD))
def test_world_documents(scratch, document):
    from routetools.io.worldfile import load_world

    path = scratch / "world.yaml"
    path.write_text(as_yaml(document), encoding="utf-8")
    refused_or_read(load_world, path)


@FUZZ
@given(data=damaged_bytes(WORLD_TEXT.encode()))
def test_world_bytes(scratch, data):
    from routetools.io.worldfile import load_world

    path = scratch / "world.yaml"
    path.write_bytes(data)
    refused_or_read(load_world, path)


# -- scene configuration TOML / YAML -----------------------------------------------------

CONFIG_TEXT = (SAMPLES / "scene-config.toml").read_text(encoding="utf-8")


@FUZZ
@given(
    document=changed_documents(
        {
            "scene": {
                "delta_cells": 8.0,
                "close_max_cells": 20.0,
                "match_threshold": 0.6,
                "ahead_max_deg": 10,
            }
        }
    ),
    toml=st.booleans(),
)
def test_scene_config_documents(scratch, document, toml):
    from routetools.scene import load_scene_config

    if toml:
        path = scratch / "scene.toml"
        path.write_text(_toml(document), encoding="utf-8")
    else:
        path = scratch / "scene.yaml"
        path.write_text(as_yaml(document), encoding="utf-8")
    refused_or_read(load_scene_config, path)


def _toml(document: Any) -> str:
    """A rough TOML writer for flat and one-level tables (strings quoted with JSON)."""

    def value(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float) and not math.isfinite(v):
            return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        if isinstance(v, int | float):
            return repr(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v if x is not None) + "]"
        return json.dumps(str(v))

    if not isinstance(document, dict):
        return value(document)
    lines, tables = [], []
    for key, v in document.items():
        if isinstance(v, dict):
            tables.append(
                f"[{json.dumps(key)}]\n"
                + "".join(
                    f"{json.dumps(k)} = {value(x)}\n"
                    for k, x in v.items()
                    if not isinstance(x, dict) and x is not None
                )
            )
        elif v is not None:
            lines.append(f"{json.dumps(key)} = {value(v)}\n")
    return "".join(lines) + "\n".join(tables)


@FUZZ
@given(data=damaged_bytes(CONFIG_TEXT.encode()), suffix=st.sampled_from([".toml", ".yaml"]))
def test_scene_config_bytes(scratch, data, suffix):
    from routetools.scene import load_scene_config

    path = scratch / f"scene{suffix}"
    path.write_bytes(data)
    refused_or_read(load_scene_config, path)


# -- simulation logs CSV / JSONL -------------------------------------------------------

LOG_CSV = (
    "tick,t_s,x,y,yaw_deg,compass_deg,id,kind,"
    "left_dir_deg,left_dist,center_dir_deg,center_dist,right_dir_deg,right_dist\n"
    "0,0.0,10,5,90,91.5,3,landmark,-12,8.1,-8,8,-4,8.1\n"
    "0,0.0,10,5,90,91.5,1,landmark,-30,5.2,-25,5,-20,5.2\n"
    "1,0.1,11,5,90,,,,,,,,,\n"
    "2,0.2,12,5,95,96,red,resource,,,10,3,,\n"
)
LOG_LINES = [
    {"format": "routetools.log", "tick_s": 0.5, "cell_m": 0.05},
    {
        "tick": 0,
        "compass_deg": 350,
        "x": 1,
        "y": 2,
        "objects": [
            {"id": 12, "center_dir_deg": 3, "center_dist": 9},
            {
                "id": 4,
                "kind": "landmark",
                "left_dir_deg": -5,
                "left_dist": 4.1,
                "center_dir_deg": -2,
                "center_dist": 4,
                "right_dir_deg": 1,
                "right_dist": 4.1,
            },
        ],
    },
    {"tick": 2, "compass_deg": None, "objects": []},
]


CELLS = st.sampled_from(
    [
        "",
        "0",
        "1",
        "-1",
        "2.5",
        "1e400",
        "nan",
        "inf",
        "-0",
        "x",
        "red",
        "landmark",
        "resource",
        "base",
        "kind",
        "9" * 30,
        "0x1F",
        " 3 ",
    ]
)


def _ingest_log(path: Path) -> Any:
    from routetools.ingest import ingest_log

    return ingest_log(path)


@FUZZ
@given(lines=changed_documents(LOG_LINES))
def test_jsonl_log_documents(scratch, lines):
    path = scratch / "log.jsonl"
    rows = lines if isinstance(lines, list) else [lines]
    path.write_text("".join(json.dumps(row) + "\n" for row in rows), encoding="utf-8")
    refused_or_read(_ingest_log, path)


@FUZZ
@given(
    data=damaged_bytes(LOG_CSV.encode()),
    jsonl=damaged_bytes("".join(json.dumps(r) + "\n" for r in LOG_LINES).encode()),
)
def test_log_bytes(scratch, data, jsonl):
    csv_path = scratch / "log.csv"
    csv_path.write_bytes(data)
    refused_or_read(_ingest_log, csv_path)
    jsonl_path = scratch / "log.jsonl"
    jsonl_path.write_bytes(jsonl)
    refused_or_read(_ingest_log, jsonl_path)


@FUZZ
@given(cells=st.lists(st.lists(CELLS, min_size=14, max_size=14), max_size=6))
def test_csv_log_generated_cells(scratch, cells):
    path = scratch / "log.csv"
    body = "".join(
        ",".join(c.replace(",", ";").replace("\n", " ") for c in row) + "\n" for row in cells
    )
    path.write_text(LOG_CSV.splitlines()[0] + "\n" + body, encoding="utf-8")
    refused_or_read(_ingest_log, path)


# -- camera calibration: ROS camera_info YAML, OpenCV FileStorage ------------------------

CAMERA_INFO = {
    "image_width": 640,
    "image_height": 480,
    "camera_name": "cam",
    "camera_matrix": {"rows": 3, "cols": 3, "data": [400, 0, 320, 0, 400, 240, 0, 0, 1]},
    "distortion_model": "plumb_bob",
    "distortion_coefficients": {"rows": 1, "cols": 5, "data": [0.1, -0.05, 0, 0, 0]},
}
OPENCV = """%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 400., 0., 320., 0., 400., 240., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0.1, -0.05, 0., 0., 0. ]
"""


def _camera(path: Path) -> Any:
    from routetools.ingest.camera import load_camera_file

    return load_camera_file(path)


@FUZZ
@given(document=changed_documents(CAMERA_INFO))
def test_camera_info_documents(scratch, document):
    path = scratch / "camera.yaml"
    path.write_text(as_yaml(document), encoding="utf-8")
    refused_or_read(_camera, path)


@FUZZ
@given(data=damaged_bytes(as_yaml(CAMERA_INFO).encode()))
def test_camera_info_bytes(scratch, data):
    path = scratch / "camera.yaml"
    path.write_bytes(data)
    refused_or_read(_camera, path)


@FUZZ
@given(data=damaged_bytes(OPENCV.encode()))
def test_opencv_calibration_bytes(scratch, data):
    path = scratch / "camera.yml"
    path.write_bytes(data)
    refused_or_read(_camera, path)


# -- run directories: meta.json, frames / sightings tables, events.jsonl ---------------


@pytest.fixture(scope="module")
def good_run(tmp_path_factory) -> Path:
    from routetools.cli.main import app

    out = tmp_path_factory.mktemp("fuzzrun") / "run"
    world = SAMPLES / "worlds" / "cfg01_sparse.yaml"
    result = CliRunner().invoke(
        app, ["sim", "run", str(world), "-o", str(out), "-q", "--ticks", "120"]
    )
    assert result.exit_code == 0, result.output
    return out


def _run_copy(good_run: Path, scratch: Path) -> Path:
    target = scratch / "run"
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(good_run, target)
    return target


def _read_run(path: Path) -> Any:
    from routetools.io.rundir import read_run

    return read_run(path)


@FUZZ
@given(data=st.data())
def test_run_meta_documents(good_run, scratch, data):
    run = _run_copy(good_run, scratch)
    meta = json.loads((run / "meta.json").read_text(encoding="utf-8"))
    (run / "meta.json").write_text(json.dumps(data.draw(changed_documents(meta))), encoding="utf-8")
    refused_or_read(_read_run, run)


@FUZZ
@given(
    data=st.data(),
    name=st.sampled_from(["meta.json", "frames.parquet", "sightings.parquet", "events.jsonl"]),
)
def test_run_file_bytes(good_run, scratch, data, name):
    run = _run_copy(good_run, scratch)
    target = run / name
    target.write_bytes(data.draw(damaged_bytes(target.read_bytes())))
    refused_or_read(_read_run, run)


COLUMN_VALUES = st.sampled_from([None, math.nan, math.inf, -1, 0, 2**62, 1.5, "x", "", True])


@FUZZ
@given(data=st.data(), name=st.sampled_from(["frames.parquet", "sightings.parquet"]))
def test_run_tables(good_run, scratch, data, name):
    """Tables with a column dropped, retyped or given odd values, or rows repeated."""
    import pandas as pd

    run = _run_copy(good_run, scratch)
    table = pd.read_parquet(run / name)
    column = data.draw(st.sampled_from(list(table.columns)))
    action = data.draw(st.sampled_from(["drop", "value", "retype", "repeat", "empty"]))
    if action == "drop":
        table = table.drop(columns=[column])
    elif action == "value" and len(table):
        row = data.draw(st.integers(0, len(table) - 1))
        table[column] = table[column].astype(object)
        table.loc[row, column] = data.draw(COLUMN_VALUES)
        with contextlib.suppress(TypeError, ValueError):
            table[column] = table[column].infer_objects()
    elif action == "retype":
        table[column] = table[column].astype(str)
    elif action == "repeat":
        table = pd.concat([table, table.head(2)], ignore_index=True)
    else:
        table = table.head(0)
    try:
        table.to_parquet(run / name)
    except Exception:  # a mix pyarrow cannot store is no input anyone can give us
        return
    refused_or_read(_read_run, run)


# -- the command line: only exit statuses 0 and 1, never a traceback -------------------


@settings(
    max_examples=max(20, EXAMPLES // 10),
    deadline=None,
    database=None,
    derandomize=True,
    suppress_health_check=list(HealthCheck),
)
@given(route=damaged_bytes(ROUTE_TEXT.encode()), world=changed_documents(WORLD))
def test_validate_exits_0_or_1(scratch, route, world):
    from routetools.cli.main import app

    (scratch / "v-route.json").write_bytes(route)
    (scratch / "v-world.yaml").write_text(as_yaml(world), encoding="utf-8")
    result = CliRunner().invoke(
        app, ["validate", str(scratch / "v-route.json"), str(scratch / "v-world.yaml")]
    )
    assert result.exit_code in (0, 1), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output


# -- inputs that broke PyYAML / json callers before: bad scalars, deep nesting ----------

NASTY = [
    "a: 2021-13-45\n",
    "a: !!int abc\n",
    "a: !!float x\n",
    "a: !!timestamp 2020-99-99\n",
    "[" * 600 + "]" * 600,
    '{"a":' * 1200 + "1" + "}" * 1200,
    "image_width: [1]\ncamera_matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n",
    "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   data: [ [ ] ]\n",
    "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix [1, 2\n",
    '<?xml version="1.0"?><opencv_storage><camera_matrix type_id="opencv-matrix">'
    "<data>1 0 0 0 1 0 0 0 x</data></camera_matrix></opencv_storage>",
]


@pytest.mark.parametrize("text", NASTY, ids=range(len(NASTY)))
def test_nasty_texts_in_every_reader(scratch, text):
    from routetools.io.routefile import load_route
    from routetools.io.worldfile import load_world
    from routetools.scene import load_scene_config

    readers = [
        (load_route, "route.json"),
        (load_world, "world.yaml"),
        (load_scene_config, "scene.yaml"),
        (load_scene_config, "scene.toml"),
        (_camera, "camera.yaml"),
        (_camera, "camera.yml"),
        (_ingest_log, "log.jsonl"),
        (_ingest_log, "log.csv"),
    ]
    for read, name in readers:
        path = scratch / name
        path.write_text(text, encoding="utf-8")
        refused_or_read(read, path)
