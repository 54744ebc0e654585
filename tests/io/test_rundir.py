"""Run directories: a written run reads back; every kind of broken run is rejected with the
file and the column (or line) named."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from routetools.errors import RouteToolsError, RunFormatError
from routetools.io.rundir import read_run, write_run
from routetools.model import Event, EventType, Run
from tests.factories.runs import hand_run


def good_run() -> Run:
    frames = pd.DataFrame(
        {
            "tick": np.array([0, 1, 2, 3], dtype=np.int64),
            "t_ns": np.array([0, 100, 200, 300], dtype=np.int64),
            "compass_deg": [10.0, 11.0, math.nan, 12.5],
            "x": [0.0, 1.0, 2.0, 3.0],
            "y": [0.0, 0.0, 0.0, 0.0],
            "yaw_deg": [90.0, 90.0, 90.0, 90.0],
            "state": pd.Series(["scout", "scout", None, "homing"], dtype="string"),
        }
    )
    sightings = pd.DataFrame(
        {
            "tick": np.array([0, 0, 2], dtype=np.int64),
            "id": pd.Series(["7", "resource", "7"], dtype="string"),
            "kind": pd.Series(["landmark", "resource", "landmark"], dtype="string"),
            "left_dir_deg": [-5.0, 20.0, -3.0],
            "left_dist": [10.0, 30.0, 9.0],
            "center_dir_deg": [-4.0, 21.0, -2.0],
            "center_dist": [9.9, 29.9, 8.9],
            "right_dir_deg": [-3.0, 22.0, -1.0],
            "right_dist": [10.0, 30.0, 9.0],
        }
    )
    events = ({"tick": 0, "type": "scene_memorised", "scene": 0}, {"tick": 3, "type": "lost"})
    return hand_run(frames, sightings, events, cell_m=0.05)


@pytest.fixture
def run_dir(tmp_path: Path) -> Path:
    path = tmp_path / "run"
    write_run(path, good_run())
    return path


def rewrite_parquet(path: Path, change) -> None:
    table = pq.read_table(path).to_pandas()
    table = change(table)
    pq.write_table(pa.Table.from_pandas(table, preserve_index=False), path)


def test_round_trip(run_dir: Path) -> None:
    run = read_run(run_dir)
    assert run.meta["cell_m"] == 0.05
    assert run.frames["tick"].tolist() == [0, 1, 2, 3]
    assert str(run.frames["tick"].dtype) == "int64"
    assert math.isnan(run.frames["compass_deg"].iloc[2])
    assert run.frames["state"].isna().tolist() == [False, False, True, False]
    assert run.sightings["id"].tolist() == ["7", "resource", "7"]
    assert run.sightings["center_dist"].tolist() == [9.9, 29.9, 8.9]
    assert run.events == (Event(0, "scene_memorised", {"scene": 0}), Event(3, "lost"))
    assert (run_dir / "events.jsonl").read_text() == (
        '{"tick":0,"type":"scene_memorised","scene":0}\n{"tick":3,"type":"lost"}\n'
    )
    assert run.path == run_dir


def test_unsorted_frames_are_sorted_by_tick(tmp_path: Path) -> None:
    run = good_run()
    shuffled = run.frames.iloc[[2, 0, 3, 1]].reset_index(drop=True)
    write_run(tmp_path / "r", Run(run.meta, shuffled, run.sightings))
    assert read_run(tmp_path / "r").frames["t_ns"].tolist() == [0, 100, 200, 300]


@pytest.mark.parametrize("name", ["meta.json", "frames.parquet", "sightings.parquet"])
def test_missing_file(run_dir: Path, name: str) -> None:
    (run_dir / name).unlink()
    with pytest.raises(RunFormatError, match=rf"{run_dir}.*has no {name}"):
        read_run(run_dir)


def test_not_a_directory(tmp_path: Path) -> None:
    with pytest.raises(RunFormatError, match="not a run directory"):
        read_run(tmp_path / "nothing")
    (tmp_path / "file").write_text("x")
    with pytest.raises(RunFormatError, match="not a run directory"):
        read_run(tmp_path / "file")


@pytest.mark.parametrize(
    ("name", "column"),
    [
        ("frames.parquet", "tick"),
        ("frames.parquet", "t_ns"),
        ("frames.parquet", "compass_deg"),
        ("sightings.parquet", "id"),
        ("sightings.parquet", "kind"),
        ("sightings.parquet", "center_dist"),
        ("sightings.parquet", "right_dir_deg"),
    ],
)
def test_missing_column(run_dir: Path, name: str, column: str) -> None:
    rewrite_parquet(run_dir / name, lambda t: t.drop(columns=[column]))
    with pytest.raises(RunFormatError, match=rf"{name}: column '{column}' is missing"):
        read_run(run_dir)


@pytest.mark.parametrize(
    ("name", "column", "values", "word"),
    [
        ("frames.parquet", "tick", [0.0, 1.5, 2.0, 3.0], "integers"),
        ("frames.parquet", "t_ns", ["a", "b", "c", "d"], "integers"),
        ("frames.parquet", "compass_deg", ["n", "e", "s", "w"], "numbers"),
        ("frames.parquet", "compass_deg", [True, False, True, False], "numbers"),
        ("frames.parquet", "yaw_deg", ["n", "e", "s", "w"], "numbers"),
        ("frames.parquet", "state", [1, 2, 3, 4], "strings"),
        ("sightings.parquet", "id", [7, 8, 7], "strings"),
        ("sightings.parquet", "center_dist", ["far", "near", "far"], "numbers"),
    ],
)
def test_wrong_dtype(run_dir: Path, name: str, column: str, values: list, word: str) -> None:
    def change(table: pd.DataFrame) -> pd.DataFrame:
        table[column] = values
        return table

    rewrite_parquet(run_dir / name, change)
    with pytest.raises(RunFormatError, match=rf"{name}: column '{column}' must hold {word}"):
        read_run(run_dir)


def test_integer_numbers_are_accepted_as_floats(run_dir: Path) -> None:
    def change(table: pd.DataFrame) -> pd.DataFrame:
        table["compass_deg"] = [1, 2, 3, 4]
        return table

    rewrite_parquet(run_dir / "frames.parquet", change)
    frames = read_run(run_dir).frames
    assert str(frames["compass_deg"].dtype) == "float64"
    assert frames["compass_deg"].tolist() == [1.0, 2.0, 3.0, 4.0]


@pytest.mark.parametrize(
    ("key", "value", "expected"),
    [
        ("version", 2, r"version: expected 1, got 2"),
        ("version", "1", r'version: expected 1, got "1"'),
        ("format", "routetools.route", r'format: expected "routetools.run"'),
        ("tick_s", 0, r"tick_s: expected a number > 0, got 0"),
        ("cell_m", None, r"cell_m: expected a number > 0, got null"),
    ],
)
def test_bad_meta(run_dir: Path, key: str, value, expected: str) -> None:
    meta_path = run_dir / "meta.json"
    meta = json.loads(meta_path.read_text())
    meta[key] = value
    meta_path.write_text(json.dumps(meta))
    with pytest.raises(RunFormatError, match=rf"meta.json is not valid.*\n.*{expected}"):
        read_run(run_dir)


def test_meta_missing_key_and_bad_json(run_dir: Path) -> None:
    meta_path = run_dir / "meta.json"
    meta = json.loads(meta_path.read_text())
    del meta["tick_s"]
    meta_path.write_text(json.dumps(meta))
    with pytest.raises(RunFormatError, match=r"tick_s: missing"):
        read_run(run_dir)
    meta_path.write_text('{"format": "routetools.run",')
    with pytest.raises(RunFormatError, match=r"meta.json is not valid JSON.*truncated"):
        read_run(run_dir)


def test_non_unique_tick(run_dir: Path) -> None:
    def change(table: pd.DataFrame) -> pd.DataFrame:
        table["tick"] = np.array([0, 1, 1, 3], dtype=np.int64)
        return table

    rewrite_parquet(run_dir / "frames.parquet", change)
    with pytest.raises(
        RunFormatError, match=r"frames.parquet: column 'tick' must be unique, tick 1 repeats"
    ):
        read_run(run_dir)


def test_negative_tick(run_dir: Path) -> None:
    def change(table: pd.DataFrame) -> pd.DataFrame:
        table["tick"] = np.array([-1, 1, 2, 3], dtype=np.int64)
        return table

    rewrite_parquet(run_dir / "frames.parquet", change)
    with pytest.raises(RunFormatError, match=r"frames.parquet: column 'tick' has negative"):
        read_run(run_dir)


def test_sightings_tick_not_in_frames(run_dir: Path) -> None:
    def change(table: pd.DataFrame) -> pd.DataFrame:
        table["tick"] = np.array([0, 0, 9], dtype=np.int64)
        return table

    rewrite_parquet(run_dir / "sightings.parquet", change)
    with pytest.raises(
        RunFormatError,
        match=r"sightings.parquet: column 'tick' refers to tick 9, which is not in frames",
    ):
        read_run(run_dir)


def test_bad_kind_and_missing_id(run_dir: Path) -> None:
    def bad_kind(table: pd.DataFrame) -> pd.DataFrame:
        table["kind"] = ["landmark", "food", "landmark"]
        return table

    rewrite_parquet(run_dir / "sightings.parquet", bad_kind)
    with pytest.raises(RunFormatError, match=r"column 'kind' must be one of .*found 'food'"):
        read_run(run_dir)

    def missing_id(table: pd.DataFrame) -> pd.DataFrame:
        table["kind"] = ["landmark", "resource", "landmark"]
        table["id"] = pd.Series(["7", None, "7"], dtype="string")
        return table

    rewrite_parquet(run_dir / "sightings.parquet", missing_id)
    with pytest.raises(RunFormatError, match=r"sightings.parquet: column 'id' has missing"):
        read_run(run_dir)


@pytest.mark.parametrize(
    ("lines", "expected"),
    [
        (['{"tick": 0, "type": "lost"}', '{"tick": 1, "type": '], r"line 2.*not valid JSON"),
        (['{"tick": 0}'], r"events.jsonl line 1: type: missing"),
        (['{"tick": "0", "type": "lost"}'], r"events.jsonl line 1: tick: expected an integer"),
        (['{"tick": 0, "type": "lost"}', "[1, 2]"], r"events.jsonl line 2: .*expected an object"),
        (['{"tick": 0, "type": "lost", "x": NaN}'], r"line 1.*NaN is not allowed"),
    ],
)
def test_bad_events_line(run_dir: Path, lines: list[str], expected: str) -> None:
    (run_dir / "events.jsonl").write_text("\n".join(lines) + "\n")
    with pytest.raises(RunFormatError, match=expected):
        read_run(run_dir)


def test_blank_event_lines_are_skipped_and_events_optional(run_dir: Path) -> None:
    (run_dir / "events.jsonl").write_text('\n{"tick": 2, "type": "custom"}\n\n')
    assert read_run(run_dir).events == (Event(2, "custom"),)
    (run_dir / "events.jsonl").unlink()
    assert read_run(run_dir).events == ()


def test_events_not_utf8(run_dir: Path) -> None:
    (run_dir / "events.jsonl").write_bytes(b'{"tick": 0, "type": "\xff"}\n')
    with pytest.raises(RunFormatError, match=r"events.jsonl is not UTF-8"):
        read_run(run_dir)


def test_corrupt_parquet(run_dir: Path) -> None:
    (run_dir / "frames.parquet").write_bytes(b"PAR1 this is not parquet")
    with pytest.raises(
        RunFormatError, match=r"frames.parquet is not a readable Parquet table: it is truncated"
    ):
        read_run(run_dir)


def test_writer_rejects_what_the_reader_rejects(tmp_path: Path) -> None:
    run = good_run()
    dup = run.frames.assign(tick=np.array([0, 0, 1, 2], dtype=np.int64))
    with pytest.raises(RunFormatError, match="must be unique"):
        write_run(tmp_path / "a", Run(run.meta, dup, run.sightings))
    assert not (tmp_path / "a").exists()
    missing = pd.array([0, 1, None, 3], dtype="Int64")
    with pytest.raises(RunFormatError, match=r"column 'tick' has missing values"):
        write_run(tmp_path / "b", Run(run.meta, run.frames.assign(tick=missing), run.sightings))
    assert not (tmp_path / "b").exists()


def test_run_errors_are_routetools_errors() -> None:
    assert issubclass(RunFormatError, RouteToolsError)


def test_an_events_payload_keeps_its_keys_in_order(tmp_path: Path) -> None:
    line = '{"tick":7,"type":"scene_matched","route":"back","scene":2,"why":"ok"}\n'
    event = Event.from_document(json.loads(line))
    assert event == Event(7, "scene_matched", {"route": "back", "scene": 2, "why": "ok"})
    assert list(event.payload) == ["route", "scene", "why"]
    write_run(tmp_path / "r", replace(good_run(), events=(event,)))
    assert (tmp_path / "r" / "events.jsonl").read_text() == line


def test_known_event_types_are_read_as_members_and_others_kept_as_text(tmp_path: Path) -> None:
    lines = '{"tick":1,"type":"reached_base","pass":2}\n{"tick":4,"type":"battery_low"}\n'
    write_run(tmp_path / "r", good_run())
    (tmp_path / "r" / "events.jsonl").write_text(lines)
    known, other = read_run(tmp_path / "r").events
    assert known.type is EventType.REACHED_BASE
    assert type(other.type) is str and other.type == "battery_low"
    write_run(tmp_path / "again", replace(good_run(), events=(known, other)))
    assert (tmp_path / "again" / "events.jsonl").read_text() == lines
