"""The public recordings of ../shared/realdata (skipped when that folder is absent)."""

from __future__ import annotations

import shutil

import pyarrow.parquet as pq
import pytest

from routetools.errors import IngestError
from routetools.ingest import IngestOptions, ingest_bag, ingest_images, inspect_bag
from routetools.io.rundir import read_run, write_run


def test_aruco_marker_bag_finds_marker_1(realdata):
    run = ingest_bag(
        realdata / "fiducials" / "aruco_marker.bag", IngestOptions(dictionary="DICT_5X5_1000")
    )
    # The frame also shows marker 47 at its bottom edge (whole, but its lower corners 1.8 and
    # 4.1 px above the last row): OpenCV's 3 px border rule drops it (see MarkerDetector).
    assert run.sightings["id"].tolist() == ["1"]
    assert run.meta["source"]["camera"]["width"] == 1280
    assert run.meta["source"]["camera"]["k"][0] == pytest.approx(1276.70462, rel=1e-6)
    assert run.meta["source"]["storage"] == "ros1"
    assert run.frames["t_ns"].tolist() == [1480460739410128053]
    row = run.sightings.iloc[0]
    assert row["left_dir_deg"] < row["center_dir_deg"] < row["right_dir_deg"]


def test_non_aruco_fiducial_gives_no_sightings_and_a_valid_run(realdata, tmp_path):
    run = ingest_bag(
        realdata / "fiducials" / "fiducial_board_611.bag", IngestOptions(dictionary="DICT_5X5_1000")
    )
    assert len(run.sightings) == 0
    assert run.meta["counts"]["frames_decoded"] == 1
    assert run.meta["source"]["topics"]["camera"] == "raspicam_node/camera/image/compressed"
    assert run.meta["source"]["topics"]["camera_info"] == "/raspicam_node/camera/camera_info"
    write_run(tmp_path / "run", run)
    assert pq.read_table(tmp_path / "run" / "sightings.parquet").num_rows == 0


def test_run_without_sightings_reads_back(realdata, tmp_path):
    run = ingest_bag(
        realdata / "fiducials" / "fiducial_board_611.bag", IngestOptions(dictionary="DICT_5X5_1000")
    )
    write_run(tmp_path / "run", run)
    assert len(read_run(tmp_path / "run").sightings) == 0


@pytest.mark.parametrize(
    "name",
    [
        "rosbagjs/example-lz4.bag",
        "rosbag2/sqlite3_talker",
        "rosbag2/mcap_talker",
        "rosbag2/mcap_talker/talker.mcap",
    ],
)
def test_bags_without_camera_list_their_topics(realdata, name):
    with pytest.raises(IngestError, match="has no camera topic") as err:
        ingest_bag(realdata / name)
    assert "/topic (std_msgs/msg/String, 10)" in str(
        err.value
    ) or "/turtle1/pose (turtlesim/msg/Pose, 1344)" in str(err.value)


def test_empty_bag(realdata):
    with pytest.raises(IngestError, match="empty bag"):
        ingest_bag(realdata / "rosbagjs" / "no-messages.bag")


def test_heading_source_found_by_inspect(realdata):
    listing = inspect_bag(realdata / "robot_localization" / "test2.bag")
    assert listing.compass == "/imu/data"
    assert listing.compass_type == "sensor_msgs/msg/Imu"
    assert listing.odom == "/jackal_velocity_controller/odom"
    assert listing.camera is None
    assert listing.messages == 3061 + 3060
    assert listing.duration_s == pytest.approx(61.2, abs=0.01)


def test_charuco_photos(realdata, tmp_path):
    folder = tmp_path / "photos"
    folder.mkdir()
    for name in ("img_00.jpg", "img_02.jpg"):
        shutil.copy(realdata / "opencv_contrib_aruco" / name, folder / name)
    (tmp_path / "times.csv").write_text(
        "file,t_s,compass_deg\nimg_00.jpg,1.0,10\nimg_02.jpg,1.5,20\n", encoding="utf-8"
    )
    run = ingest_images(
        folder,
        IngestOptions(
            dictionary="DICT_6X6_250",
            marker_sizes=None,
            camera_info=realdata / "opencv_contrib_aruco" / "tutorial_camera_charuco.yml",
            timestamps=tmp_path / "times.csv",
        ),
    )
    ids = {int(i) for i in run.sightings["id"]}
    assert ids and ids <= set(range(17))
    assert len(ids) >= 10
    assert set(run.sightings["tick"]) == {0, 1}
    assert run.frames["t_ns"].tolist() == [1_000_000_000, 1_500_000_000]
    assert run.frames["compass_deg"].tolist() == [10.0, 20.0]
    assert run.meta["tick_s"] == 0.5
