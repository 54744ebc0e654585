"""The renderer: pixels where the pinhole model puts them, real bags, the `sim render` command."""

from __future__ import annotations

import json
import math

import cv2
import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.errors import SimError
from routetools.io.rundir import write_run
from routetools.render import BagFormat, RenderOptions, frame_views, render_run

runner = CliRunner()
FX = 320 / math.tan(math.radians(60))


def _messages(path):
    out = {}
    with AnyReader([path]) as reader:
        for conn, t, raw in reader.messages():
            out.setdefault(conn.topic, []).append((t, reader.deserialize(raw, conn.msgtype)))
    return out


@pytest.mark.parametrize("fmt", list(BagFormat))
def test_bag_contents(tmp_path, walk_run, fmt):
    name = {"ros1": "r.bag", "ros2-mcap": "r.mcap", "ros2-sqlite3": "r_dir"}[fmt.value]
    bag = tmp_path / name
    render_run(walk_run, bag, RenderOptions(bag_format=fmt))
    msgs = _messages(bag)
    assert set(msgs) == {
        "/camera/image/compressed",
        "/camera/camera_info",
        "/imu/data",
        "/odom",
        "/cmd_vel",
        "/routetools/render_info",
    }
    stamps = walk_run.frames["t_ns"].tolist()
    for topic in ("/camera/image/compressed", "/camera/camera_info", "/imu/data", "/odom"):
        assert [t for t, _ in msgs[topic]] == stamps
        assert [
            m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for _, m in msgs[topic]
        ] == stamps
    assert [t for t, _ in msgs["/cmd_vel"]] == stamps
    info = msgs["/camera/camera_info"][0][1]
    k = info.K if fmt is BagFormat.ROS1 else info.k
    assert k[0] == pytest.approx(FX) and k[2] == 320 and k[5] == 240
    assert (info.width, info.height) == (640, 480)
    # Imu: the compass heading 3 deg (clockwise from north) = ENU yaw 87 deg
    q = msgs["/imu/data"][0][1].orientation
    assert (q.z, q.w) == pytest.approx((math.sin(math.radians(43.5)), math.cos(math.radians(43.5))))
    # Odometry: the true pose in metres, facing north = ENU yaw 90 deg
    odom = msgs["/odom"][2][1]
    assert (odom.pose.pose.position.x, odom.pose.pose.position.y) == pytest.approx((5.0, 4.4))
    assert odom.pose.pose.orientation.z == pytest.approx(math.sqrt(0.5))
    assert odom.twist.twist.linear.x == pytest.approx(2.0)  # 2 cells of 0.1 m per 0.1 s
    hints = json.loads(msgs["/routetools/render_info"][0][1].data)
    assert hints["dictionary"] == "DICT_4X4_50" and hints["cell_m"] == 0.1


def test_marker_pixels_follow_the_pinhole_model(tmp_path, walk_run):
    bag = tmp_path / "r.mcap"
    render_run(walk_run, bag)
    first = _messages(bag)["/camera/image/compressed"][0][1]
    assert "png" in first.format
    image = cv2.imdecode(first.data, cv2.IMREAD_GRAYSCALE)
    assert image.shape == (480, 640)
    # landmark 4 is 4 m straight ahead: the 0.5 m black square spans FX * 0.5 / 4 px,
    # centred on column 320 (pixel centres at integers: columns 320 +- w/2 - 0.5)
    dark = np.where((image < 60).any(axis=0))[0]
    width = FX * 0.5 / 4.0
    assert dark.min() == pytest.approx(320 - width / 2, abs=1.0)
    assert dark.max() == pytest.approx(320 + width / 2 - 1, abs=1.0)
    rows = np.where((image < 60).any(axis=1))[0]
    assert (rows.min() + rows.max()) / 2 == pytest.approx(239.5, abs=1.0)
    # the detector reads id 4 in every frame; "blue" is not drawn
    detector = cv2.aruco.ArucoDetector(
        cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50), cv2.aruco.DetectorParameters()
    )
    for _, msg in _messages(bag)["/camera/image/compressed"]:
        _, ids, _ = detector.detectMarkers(cv2.imdecode(msg.data, cv2.IMREAD_GRAYSCALE))
        assert np.asarray(ids).ravel().tolist() == [4]
    views = frame_views(walk_run)
    assert [v.marker_id for vs in views for v in vs] == [4] * 5
    assert views[0][0].center_dist_cells == pytest.approx(40.0)


def test_render_is_deterministic(tmp_path, walk_run):
    for fmt, name in ((BagFormat.ROS1, "x.bag"), (BagFormat.ROS2_MCAP, "x.mcap")):
        render_run(walk_run, tmp_path / ("a" + name), RenderOptions(bag_format=fmt))
        render_run(walk_run, tmp_path / ("b" + name), RenderOptions(bag_format=fmt))
        assert (tmp_path / ("a" + name)).read_bytes() == (tmp_path / ("b" + name)).read_bytes()


def test_render_needs_a_world_and_poses(tmp_path, walk_run):
    from dataclasses import replace

    no_world = replace(walk_run, meta={k: v for k, v in walk_run.meta.items() if k != "world"})
    with pytest.raises(SimError, match=r"meta\.world"):
        render_run(no_world, tmp_path / "a.mcap")
    world = {k: v for k, v in walk_run.meta["world"].items() if k != "size"}
    broken = replace(walk_run, meta={**walk_run.meta, "world": world})
    with pytest.raises(SimError, match=r"(?s)render needs the run's world: .* size: missing"):
        render_run(broken, tmp_path / "c.mcap")
    no_yaw = replace(walk_run, frames=walk_run.frames.drop(columns="yaw_deg"))
    with pytest.raises(SimError, match="yaw_deg"):
        render_run(no_yaw, tmp_path / "b.mcap")
    assert not list(tmp_path.iterdir())


def test_sim_render_cli(tmp_path, walk_run):
    run_dir = tmp_path / "simrun"
    write_run(run_dir, walk_run)
    out = tmp_path / "rec.bag"
    result = runner.invoke(
        app,
        [
            "sim",
            "render",
            str(run_dir),
            "-o",
            str(out),
            "--format",
            "ros1",
            "--size",
            "320x240",
            "--quiet",
        ],
    )
    assert result.exit_code == 0, result.output
    info = _messages(out)["/camera/camera_info"][0][1]
    assert (info.width, info.height) == (320, 240)
    again = runner.invoke(app, ["sim", "render", str(run_dir), "-o", str(out)])
    assert again.exit_code == 1 and "--force" in again.output
    for args, match in (
        (["--format", "ros3"], "'ros3' is not one of"),
        (["--size", "big"], "--size big is not WIDTHxHEIGHT"),
        (["--dictionary", "nope"], "not an OpenCV predefined"),
    ):
        bad = runner.invoke(
            app, ["sim", "render", str(run_dir), "-o", str(tmp_path / "n.mcap"), *args]
        )
        assert bad.exit_code == 2 and "Usage: " in bad.output and match in bad.output
        assert not (tmp_path / "n.mcap").exists()
    ingest = runner.invoke(app, ["ingest", "bag", str(out), "-o", str(tmp_path / "run"), "-q"])
    assert ingest.exit_code == 0, ingest.output


def test_sim_render_one_pass(tmp_path, walk_run):
    from dataclasses import replace

    from routetools.render import select_pass

    frames = walk_run.frames.assign(**{"pass": [1, 1, 2, 2, 2]})
    legs = replace(walk_run, frames=frames)
    second = select_pass(legs, 2)
    assert second.frames["tick"].tolist() == [2, 3, 4]
    assert set(second.sightings["tick"]) == {2, 3, 4}
    with pytest.raises(SimError, match="no pass 3; its passes are: 1, 2"):
        select_pass(legs, 3)
    with pytest.raises(SimError, match="no 'pass' column"):
        select_pass(walk_run, 1)
    run_dir = tmp_path / "legs"
    write_run(run_dir, legs)
    out = tmp_path / "leg.mcap"
    result = runner.invoke(
        app, ["sim", "render", str(run_dir), "-o", str(out), "--pass", "1", "-q"]
    )
    assert result.exit_code == 0, result.output
    stamps = [t for t, _ in _messages(out)["/camera/image/compressed"]]
    assert stamps == walk_run.frames["t_ns"].tolist()[:2]
    flat = tmp_path / "flat"
    write_run(flat, walk_run)
    for run_path, number, match in ((run_dir, "7", "no pass 7"), (flat, "1", "no 'pass'")):
        bad = runner.invoke(
            app, ["sim", "render", str(run_path), "-o", str(tmp_path / "n.mcap"), "--pass", number]
        )
        assert bad.exit_code == 1 and "error: " in bad.output and match in bad.output
        assert "Traceback" not in bad.output and not (tmp_path / "n.mcap").exists()
