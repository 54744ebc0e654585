"""The documented CSV and JSONL simulation-log layouts."""

from __future__ import annotations

import json
import math

import pytest

from routetools.errors import IngestError
from routetools.ingest import IngestOptions, ingest_log, parse_ids

CSV = (
    "tick,t_s,x,y,yaw_deg,compass_deg,id,kind,"
    "left_dir_deg,left_dist,center_dir_deg,center_dist,right_dir_deg,right_dist\n"
    """0,0.0,10,5,90,91.5,3,landmark,-12,8.1,-8,8,-4,8.1
0,0.0,10,5,90,91.5,1,landmark,-30,5.2,-25,5,-20,5.2
1,0.1,11,5,90,,,,,,,,,
2,0.2,12,5,95,96,red,resource,,,10,3,,
"""
)


def test_csv_log(tmp_path):
    path = tmp_path / "sim.csv"
    path.write_text(CSV, encoding="utf-8")
    before = path.read_bytes()
    run = ingest_log(path, IngestOptions(cell_m=0.2))
    assert path.read_bytes() == before
    assert run.frames["tick"].tolist() == [0, 1, 2]
    assert run.frames["t_ns"].tolist() == [0, 100_000_000, 200_000_000]
    assert run.frames["compass_deg"][0] == 91.5 and math.isnan(run.frames["compass_deg"][1])
    assert run.frames["x"].tolist() == [10, 11, 12]
    s = run.sightings
    assert s["id"].tolist() == ["1", "3", "red"]  # left to right within a tick
    assert s["center_dir_deg"].tolist() == [-25, -8, 10]
    assert s["kind"].tolist() == ["landmark", "landmark", "resource"]
    assert math.isnan(s["left_dir_deg"][2])
    assert run.meta["cell_m"] == 0.2 and run.meta["tick_s"] == 0.1
    assert run.meta["source"]["kind"] == "log"


def test_jsonl_log_with_units_and_ids(tmp_path):
    path = tmp_path / "sim.jsonl"
    lines = [
        {"format": "routetools.log", "tick_s": 0.5, "cell_m": 0.05},
        {
            "tick": 0,
            "compass_deg": 350,
            "objects": [
                {"id": 12, "center_dir_deg": 3, "center_dist": 9},
                {
                    "id": 4,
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
    path.write_text("\n".join(json.dumps(x) for x in lines) + "\n", encoding="utf-8")
    run = ingest_log(path, IngestOptions(ids=parse_ids("1-9")))
    assert run.meta["tick_s"] == 0.5 and run.meta["cell_m"] == 0.05
    assert run.frames["t_ns"].tolist() == [0, 1_000_000_000]
    assert run.sightings["id"].tolist() == ["4"]  # 12 is outside --ids 1-9
    assert "x" not in run.frames.columns


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("tick,compass_deg,id\nx,1,\n", "line 2: tick 'x' is not"),
        ("tick,compass_deg,id,center_dir_deg,center_dist\n0,1,5,,3\n", "center_dir_deg is missing"),
        ("x,y\n1,2\n", "no compass_deg or tick column"),
    ],
)
def test_bad_logs(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(IngestError, match=message):
        ingest_log(path)
