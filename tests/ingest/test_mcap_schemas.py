"""MCAP files as other ROS 2 tools write them, made here with the ``mcap`` writer.

- schema names without ``/msg/`` (``sensor_msgs/CompressedImage``), as some recorders write;
- a service-event topic whose schema is rosbag2's raw ``SRV:`` text, which rosbags cannot
  parse (it then refuses the whole file): that topic is skipped with one warning;
- payloads compressed one by one with zstd (rosbag2's per-message compression).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
import zstandard
from mcap.reader import make_reader
from mcap.writer import Writer
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.errors import IngestWarning
from routetools.ingest import IngestOptions, TopicChoice, ingest_bag, inspect_bag
from routetools.ingest.readers.mcapfile import normalize_msgtype
from routetools.render import RenderOptions, render_run

SERVICE_TOPIC = "/add_two_ints/_service_event"
# what rosbag2 stores as the schema of a service-event topic (ros2/rosbag2#2365)
SRV_SCHEMA = (
    "=" * 80 + "\nSRV: example_interfaces/srv/AddTwoInts\nint64 a\nint64 b\n---\nint64 sum\n"
)


def _rewrite(
    src: Path, dst: Path, *, short_names: bool, service_event: bool, zstd_payloads: bool = False
) -> None:
    """Copy the MCAP ``src`` to ``dst`` message by message with the mcap writer."""
    compressor = zstandard.ZstdCompressor()
    with src.open("rb") as f_in, dst.open("wb") as f_out:
        reader = make_reader(f_in)
        writer = Writer(f_out)
        writer.start(profile="ros2", library="a ROS 2 recorder")
        schema_ids: dict[int, int] = {}
        channel_ids: dict[int, int] = {}
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            if schema.id not in schema_ids:
                name = schema.name.replace("/msg/", "/") if short_names else schema.name
                schema_ids[schema.id] = writer.register_schema(name, schema.encoding, schema.data)
            if channel.id not in channel_ids:
                channel_ids[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding, schema_ids[schema.id]
                )
            data = compressor.compress(message.data) if zstd_payloads else message.data
            writer.add_message(
                channel_ids[channel.id],
                log_time=message.log_time,
                publish_time=message.publish_time,
                data=data,
            )
        if service_event:
            sid = writer.register_schema(
                "example_interfaces/srv/AddTwoInts_Event", "ros2msg", SRV_SCHEMA.encode()
            )
            cid = writer.register_channel(SERVICE_TOPIC, "cdr", sid)
            for i in range(3):
                writer.add_message(
                    cid,
                    log_time=1_000_000_000 + i,
                    publish_time=0,
                    data=b"\x00\x01\x00\x00" + bytes(40),
                )
        writer.finish()


@pytest.fixture
def original(tmp_path, world_run) -> Path:
    bag = tmp_path / "rec.mcap"
    render_run(world_run, bag, RenderOptions())
    return bag


def test_type_names_are_normalised():
    assert normalize_msgtype("sensor_msgs/Image") == "sensor_msgs/msg/Image"
    assert normalize_msgtype("sensor_msgs/msg/Image") == "sensor_msgs/msg/Image"
    assert normalize_msgtype("test_msgs/srv/BasicTypes_Event") == "test_msgs/srv/BasicTypes_Event"
    assert normalize_msgtype("Image") == "Image"


@pytest.mark.parametrize("zstd_payloads", [False, True], ids=["plain", "zstd-per-message"])
def test_short_type_names_and_an_unparseable_schema(tmp_path, original, world_run, zstd_payloads):
    odd = tmp_path / "odd.mcap"
    _rewrite(original, odd, short_names=True, service_event=True, zstd_payloads=zstd_payloads)
    want = ingest_bag(original)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        got = ingest_bag(odd)
    ours = [w for w in caught if issubclass(w.category, IngestWarning)]
    assert len(ours) == 1
    assert SERVICE_TOPIC in str(ours[0].message)
    assert "\n" not in str(ours[0].message)
    assert len(got.frames) == len(world_run.frames) == 24
    assert (
        got.frames["compass_deg"].round(6).tolist()
        == world_run.frames["compass_deg"].round(6).tolist()
    )
    assert len(got.sightings) > 40
    assert got.sightings.equals(want.sightings)
    assert got.frames.equals(want.frames)


@pytest.mark.parametrize("zstd_payloads", [False, True], ids=["plain", "zstd-per-message"])
def test_short_type_names_without_unparseable_schema_use_rosbags(tmp_path, original, zstd_payloads):
    odd = tmp_path / "short.mcap"
    _rewrite(original, odd, short_names=True, service_event=False, zstd_payloads=zstd_payloads)
    listing = inspect_bag(odd)
    assert listing.camera == "/camera/image/compressed"
    assert listing.camera_info == "/camera/camera_info"
    assert listing.compass == "/imu/data" and listing.odom == "/odom"
    assert {t.msgtype for t in listing.topics} >= {
        "sensor_msgs/msg/CompressedImage",
        "sensor_msgs/msg/CameraInfo",
    }
    named = IngestOptions(topics=TopicChoice(camera="/camera/image/compressed"))
    assert ingest_bag(odd, named).sightings.equals(ingest_bag(original).sightings)


def test_cli_warns_in_one_line_and_reads_the_rest(tmp_path, original):
    odd = tmp_path / "odd.mcap"
    _rewrite(original, odd, short_names=True, service_event=True)
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["ingest", "bag", str(odd), "-o", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    warned = [line for line in result.output.splitlines() if line.startswith("warning: ")]
    assert len(warned) == 1 and SERVICE_TOPIC in warned[0]
    assert "wrote " in result.output and "24 frames" in result.output
    assert (out / "sightings.parquet").is_file()
    listed = CliRunner().invoke(app, ["ingest", "inspect", str(odd)])
    assert listed.exit_code == 0
    assert "camera: /camera/image/compressed" in listed.output
