"""Render a hand-placed world to every bag format, ingest it back, compare with trigonometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from routetools.ingest import IngestOptions, ingest_bag
from routetools.io.rundir import read_run, write_run
from routetools.render import BagFormat, RenderOptions, render_run

FORMATS = [
    (BagFormat.ROS2_MCAP, "rec.mcap"),
    (BagFormat.ROS2_SQLITE3, "rec_sqlite"),
    (BagFormat.ROS1, "rec.bag"),
]


def _match(run, expected):
    s = run.sightings
    found, dir_err, dist_err, edge_err = 0, [], [], []
    for e in expected:
        rows = s[(s["tick"] == e["tick"]) & (s["id"] == e["id"])]
        if len(rows) != 1:
            continue
        found += 1
        row = rows.iloc[0]
        dir_err.append(abs(row["center_dir_deg"] - e["dir_deg"]))
        dist_err.append(abs(row["center_dist"] / e["dist_cells"] - 1))
        edge_err.append(
            max(
                abs(row["left_dir_deg"] - e["left_dir_deg"]),
                abs(row["right_dir_deg"] - e["right_dir_deg"]),
            )
        )
        assert row["left_dist"] == pytest.approx(e["edge_dist_cells"], rel=0.1)
        assert row["right_dist"] == pytest.approx(e["edge_dist_cells"], rel=0.1)
    return found, np.array(dir_err), np.array(dist_err), np.array(edge_err)


@pytest.mark.parametrize(("fmt", "name"), FORMATS, ids=[f.value for f, _ in FORMATS])
def test_render_ingest_matches_trigonometry(tmp_path, world_run, marker_truth, fmt, name):
    bag = tmp_path / name
    render_run(world_run, bag, RenderOptions(bag_format=fmt))
    run = ingest_bag(bag)  # no options: the renderer's defaults are ingest's
    expected = marker_truth(world_run)
    assert len(expected) > 40
    found, dir_err, dist_err, edge_err = _match(run, expected)
    assert found >= 0.95 * len(expected)
    assert np.median(dir_err) <= 0.5 and dir_err.max() < 1.5
    assert np.median(dist_err) <= 0.05 and dist_err.max() < 0.15
    assert np.median(edge_err) <= 0.5
    # only integer ids in the dictionary are drawn: never the colour landmark "red"
    assert set(run.sightings["id"]) <= {"1", "2", "3", "9"}
    # one tick per frame, stamps, compass from the Imu, pose from the odometry
    frames = run.frames
    assert frames["tick"].tolist() == list(range(len(world_run.frames)))
    assert frames["t_ns"].tolist() == world_run.frames["t_ns"].tolist()
    assert np.allclose(frames["compass_deg"], world_run.frames["compass_deg"], atol=1e-6)
    assert np.allclose(frames["x"], world_run.frames["x"], atol=1e-6)
    assert np.allclose(frames["y"], world_run.frames["y"], atol=1e-6)
    assert np.allclose(frames["yaw_deg"], world_run.frames["yaw_deg"], atol=1e-6)
    assert run.meta["tick_s"] == pytest.approx(0.1)
    assert run.meta["cell_m"] == pytest.approx(0.1)
    assert run.meta["counts"] == {
        "frames_read": 24,
        "frames_decoded": 24,
        "frames_failed": 0,
        "sightings": len(run.sightings),
        "goal_sightings": {"resource": 0, "base": 0},
    }
    assert run.meta["source"]["kind"] == "bag"
    assert run.meta["source"]["dictionary"] == "DICT_4X4_50"


def test_written_run_reads_back_and_jobs_are_deterministic(tmp_path, world_run):
    bag = tmp_path / "rec.mcap"
    render_run(world_run, bag)
    one = ingest_bag(bag, IngestOptions(jobs=1))
    two = ingest_bag(bag, IngestOptions(jobs=2, chunk_frames=5))
    assert one.sightings.equals(two.sightings)
    assert one.frames.equals(two.frames)
    write_run(tmp_path / "a", one)
    write_run(tmp_path / "b", two)
    for name in ("meta.json", "frames.parquet", "sightings.parquet"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    back = read_run(tmp_path / "a")
    assert back.sightings["id"].dtype == "string"
    assert set(back.sightings["kind"]) == {"landmark"}


def test_cell_size_of_the_simulated_run_travels_in_the_bag(tmp_path, run_factory, marker_truth):
    run = run_factory(n=6, cell_m=0.05)
    bag = tmp_path / "rec.bag"
    render_run(run, bag, RenderOptions(bag_format=BagFormat.ROS1))
    ingested = ingest_bag(bag)
    assert ingested.meta["cell_m"] == 0.05
    assert np.allclose(ingested.frames["x"], run.frames["x"])
    expected = marker_truth(run)
    found, _, dist_err, _ = _match(ingested, expected)
    assert found >= 0.9 * len(expected) > 0
    assert np.median(dist_err) <= 0.05


def test_tick_resampling_and_time_range(tmp_path, world_run):
    bag = tmp_path / "rec.mcap"
    render_run(world_run, bag)
    run = ingest_bag(bag, IngestOptions(tick_s=0.2))
    # frame k (at 0.1 k s) -> tick floor(k / 2 + 1/2): 0 | 1, 2 | 3, 4 | ... | 23 -> 13 ticks,
    # the later frame of each tick wins, and tick k is stamped t0 + 0.2 k s
    assert run.meta["tick_s"] == 0.2
    assert run.frames["tick"].tolist() == list(range(13))
    assert run.frames["t_ns"].tolist() == [1_000_000_000 + k * 200_000_000 for k in range(13)]
    assert run.frames["compass_deg"][1] == pytest.approx(world_run.frames["compass_deg"][2])
    one_per_frame = ingest_bag(bag)
    s1 = run.sightings[run.sightings["tick"] == 3].reset_index(drop=True)
    s6 = one_per_frame.sightings[one_per_frame.sightings["tick"] == 6].reset_index(drop=True)
    assert s1.drop(columns="tick").equals(s6.drop(columns="tick"))
    ranged = ingest_bag(bag, IngestOptions(start_s=0.5, end_s=1.0))
    assert ranged.meta["counts"]["frames_read"] == 6  # frames at 0.5, 0.6, ..., 1.0 s
    assert ranged.frames["t_ns"].iloc[0] == 1_500_000_000
    assert math.isclose(ranged.frames["compass_deg"].iloc[0], world_run.frames["compass_deg"][5])
