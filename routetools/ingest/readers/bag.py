"""ROS 1 ``.bag``, ROS 2 bags (directory, ``.db3``, ``.mcap``) and bare MCAP, via rosbags.

Topics are found by message type unless named; heading sources in order of preference:
Imu orientation, MagneticField, a Float32/Float64 topic whose name mentions heading, compass
or yaw, Odometry orientation. The pose comes from Odometry (metres, ENU).
"""

from __future__ import annotations

import json
import logging
import math
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from routetools.errors import IngestError, IngestWarning, MissingRecordingError, Param
from routetools.ingest.camera import CameraModel, camera_from_message
from routetools.ingest.frames import FramePayload
from routetools.ingest.heading import (
    enu_yaw_to_compass_deg,
    magnetic_compass_deg,
    quaternion_yaw_enu_deg,
)
from routetools.ingest.readers.base import FrameReader, Recording, Samples, register
from routetools.ingest.readers.mcapfile import McapSource, is_mcap, normalize_msgtype
from routetools.ingest.readers.ros1scan import Ros1Scan, is_ros1

if TYPE_CHECKING:
    from routetools.ingest.options import TopicChoice

logger = logging.getLogger(__name__)

IMAGE_TYPES = ("sensor_msgs/msg/CompressedImage", "sensor_msgs/msg/Image")
CAMERA_INFO_TYPE = "sensor_msgs/msg/CameraInfo"
IMU_TYPE = "sensor_msgs/msg/Imu"
MAG_TYPE = "sensor_msgs/msg/MagneticField"
ODOM_TYPE = "nav_msgs/msg/Odometry"
FLOAT_TYPES = ("std_msgs/msg/Float32", "std_msgs/msg/Float64")
HEADING_TYPES = (IMU_TYPE, MAG_TYPE, *FLOAT_TYPES, ODOM_TYPE)
ZSTD_MAGIC = b"\x28\xb5\x2f\xfd"
"""First bytes of a zstd frame."""
RENDER_INFO_TOPIC = "/routetools/render_info"
"""A std_msgs/String topic (JSON) in which the renderer records its dictionary, marker size
and cell size."""


@dataclass(frozen=True, slots=True)
class TopicInfo:
    """One topic of a bag."""

    topic: str
    msgtype: str
    count: int


@dataclass(frozen=True, slots=True)
class BagListing:
    """What ``ingest inspect`` prints: the topics and what ingest would use for what."""

    path: str
    storage: str
    topics: tuple[TopicInfo, ...]
    messages: int
    duration_s: float
    start_ns: int
    camera: str | None
    camera_info: str | None
    compass: str | None
    compass_type: str | None
    odom: str | None

    def topic_lines(self) -> str:
        """The topics as ``topic (type, N messages)``, joined by ``; ``."""
        if not self.topics:
            return "none"
        return "; ".join(f"{t.topic} ({t.msgtype}, {t.count})" for t in self.topics)


def _storage(path: Path) -> str:
    if path.is_dir():
        meta = path / "metadata.yaml"
        if meta.is_file():
            text = meta.read_text(encoding="utf-8", errors="replace")
            return "ros2-mcap" if "storage_identifier: mcap" in text else "ros2-sqlite3"
        return "ros2"
    suffix = path.suffix.lower()
    return {".bag": "ros1", ".db3": "ros2-sqlite3", ".mcap": "ros2-mcap"}.get(suffix, "unknown")


def _open_reader(path: Path) -> Any:
    """rosbags' AnyReader on ``path``; a bare MCAP file that rosbags refuses (one of its
    schemas does not parse) is read with :class:`~routetools.ingest.readers.mcapfile.McapSource`
    instead, which leaves only the unparseable topics out."""
    from rosbags.highlevel import AnyReader

    if not path.exists():
        raise MissingRecordingError(f"the recording {path} does not exist; check the path.")
    try:
        try:
            reader = AnyReader([path])
            reader.open()
        except Exception as err:
            if "no type definitions" not in str(err):
                raise
            # an old bag without embedded definitions: ROS's standard ones (building the
            # store costs ~0.1 s, so only then)
            from rosbags.typesys import Stores, get_typestore

            store = Stores.ROS1_NOETIC if path.suffix.lower() == ".bag" else Stores.ROS2_HUMBLE
            reader = AnyReader([path], default_typestore=get_typestore(store))
            reader.open()
    except Exception as err:
        inner = sorted(path.glob("*.mcap")) if path.is_dir() else [path]
        if len(inner) == 1 and is_mcap(inner[0]):  # a bare file or a rosbag2 directory's
            return McapSource(inner[0])  # read up to a cut, when there is one
        if path.is_file() and is_ros1(path):
            return Ros1Scan(path)  # indexed again in memory, up to a cut
        raise IngestError(
            f"{path} cannot be read as a ROS bag or MCAP file ({_why(err)}); it may be truncated "
            "or corrupt, or not a bag at all."
        ) from err
    return reader


def _why(err: BaseException) -> str:
    text = str(err).strip().rstrip(".") or type(err).__name__
    return text.splitlines()[0]


def _pick(candidates: list[TopicInfo]) -> TopicInfo | None:
    if not candidates:
        return None
    return sorted(candidates, key=lambda t: (-t.count, t.topic))[0]


def _namespace(topic: str) -> str:
    return topic.strip("/").split("/")[0] if topic.strip("/") else ""


class BagTopics:
    """Topic selection by message type, honouring topics named in the options."""

    def __init__(self, topics: list[TopicInfo], path: Path, named: TopicChoice) -> None:
        self.topics = topics
        self.path = path
        by_topic = {t.topic: t for t in topics}

        def named_topic(name: str | None, types: tuple[str, ...], role: str) -> TopicInfo | None:
            if name is None:
                return None
            info = (
                by_topic.get(name)
                or by_topic.get(name.lstrip("/"))
                or by_topic.get("/" + name.lstrip("/"))
            )
            if info is None:
                raise IngestError(
                    f"{path} has no topic {name!r} (given as the {role} topic); its topics are: "
                    f"{_listing(topics)}."
                )
            if info.msgtype not in types:
                raise IngestError(
                    f"topic {info.topic} of {path} has type {info.msgtype}, which is not a "
                    f"{role} message type ({', '.join(types)})."
                )
            return info

        self.camera = (
            named_topic(named.camera, IMAGE_TYPES, "camera")
            or _pick([t for t in topics if t.msgtype == IMAGE_TYPES[0] and t.count])
            or _pick([t for t in topics if t.msgtype == IMAGE_TYPES[1] and t.count])
        )
        self.camera_info = named_topic(named.camera_info, (CAMERA_INFO_TYPE,), "camera info")
        if self.camera_info is None:
            infos = [t for t in topics if t.msgtype == CAMERA_INFO_TYPE and t.count]
            if self.camera is not None:
                same = [t for t in infos if _namespace(t.topic) == _namespace(self.camera.topic)]
                infos = same or infos
            self.camera_info = _pick(infos)
        self.compass = named_topic(named.compass, HEADING_TYPES, "compass")
        if self.compass is None:
            for kind in (IMU_TYPE, MAG_TYPE, "float", ODOM_TYPE):
                if kind == "float":
                    pool = [
                        t
                        for t in topics
                        if t.msgtype in FLOAT_TYPES
                        and any(w in t.topic.lower() for w in ("heading", "compass", "yaw"))
                    ]
                else:
                    pool = [t for t in topics if t.msgtype == kind]
                self.compass = _pick([t for t in pool if t.count])
                if self.compass:
                    break
        self.odom = named_topic(named.odom, (ODOM_TYPE,), "odometry") or _pick(
            [t for t in topics if t.msgtype == ODOM_TYPE and t.count]
        )


def _listing(topics: list[TopicInfo]) -> str:
    if not topics:
        return "none"
    return "; ".join(f"{t.topic} ({t.msgtype}, {t.count})" for t in topics)


def _topics(reader: Any) -> list[TopicInfo]:
    counts: dict[tuple[str, str], int] = {}
    for conn in reader.connections:
        key = (conn.topic, normalize_msgtype(conn.msgtype))
        counts[key] = counts.get(key, 0) + int(conn.msgcount)
    return [TopicInfo(topic, msgtype, n) for (topic, msgtype), n in sorted(counts.items())]


def inspect_bag(path: Path, named: TopicChoice | None = None) -> BagListing:
    """List a bag's topics, types, counts and duration, and which topics ingest would use."""
    from routetools.ingest.options import TopicChoice

    path = Path(path)
    reader = _open_reader(path)
    try:
        topics = _topics(reader)
        total = sum(t.count for t in topics)
        chosen = BagTopics(topics, path, named or TopicChoice())
        start = int(reader.start_time) if total else 0
        duration = (int(reader.end_time) - start) / 1e9 if total else 0.0
    finally:
        reader.close()
    return BagListing(
        path=str(path),
        storage=_storage(path),
        topics=tuple(topics),
        messages=total,
        duration_s=duration,
        start_ns=start,
        camera=chosen.camera.topic if chosen.camera else None,
        camera_info=chosen.camera_info.topic if chosen.camera_info else None,
        compass=chosen.compass.topic if chosen.compass else None,
        compass_type=chosen.compass.msgtype if chosen.compass else None,
        odom=chosen.odom.topic if chosen.odom else None,
    )


def _stamp_ns(msg: Any, log_ns: int) -> int:
    header = getattr(msg, "header", None)
    stamp = getattr(header, "stamp", None)
    if stamp is None:
        return int(log_ns)
    sec: Any = getattr(stamp, "sec", None)
    nsec = getattr(stamp, "nanosec", None)
    if sec is None:
        sec, nsec = getattr(stamp, "secs", 0), getattr(stamp, "nsecs", 0)
    value = int(sec) * 1_000_000_000 + int(nsec or 0)
    return value if value > 0 else int(log_ns)


def heading_of(msg: Any, msgtype: str) -> float | None:
    """Compass heading (degrees, clockwise from north) of one heading message, or ``None``."""
    if msgtype == IMU_TYPE:
        cov = getattr(msg, "orientation_covariance", None)
        if cov is not None and len(cov) and float(cov[0]) == -1.0:
            return None
        q = msg.orientation
        if q.x == q.y == q.z == q.w == 0:
            return None
        return enu_yaw_to_compass_deg(quaternion_yaw_enu_deg(q.x, q.y, q.z, q.w))
    if msgtype == MAG_TYPE:
        field = msg.magnetic_field
        if field.x == field.y == 0:
            return None
        return magnetic_compass_deg(field.x, field.y)
    if msgtype in FLOAT_TYPES:
        value = float(msg.data)
        return value % 360.0 if math.isfinite(value) else None
    if msgtype == ODOM_TYPE:
        q = msg.pose.pose.orientation
        if q.x == q.y == q.z == q.w == 0:
            return None
        return enu_yaw_to_compass_deg(quaternion_yaw_enu_deg(q.x, q.y, q.z, q.w))
    return None


@register
class BagReader(FrameReader):
    """Camera frames, CameraInfo, heading and odometry from a ROS bag or MCAP file."""

    kind = "bag"
    video = True

    def open(self) -> None:
        """Open the bag and choose its topics (errors list the topics when nothing fits)."""
        self._reader = _open_reader(self.path)
        self._typenames: dict[str, str] = {}
        topics = _topics(self._reader)
        truncated = getattr(self._reader, "truncated_at_byte", None)
        cameras = [t for t in topics if t.msgtype in IMAGE_TYPES]
        nothing = not any(t.count for t in topics) or (
            cameras and not any(c.count for c in cameras)
        )
        if truncated is not None and nothing:
            self.close()
            raise IngestError(
                f"{self.path} cannot be read: it is truncated at byte {truncated}, before its "
                "first whole camera frame."
            )
        if not topics or sum(t.count for t in topics) == 0:
            self.close()
            raise IngestError(
                f"{self.path} is an empty bag (no messages); record the camera topic and try again."
            )
        try:
            self.topics = BagTopics(topics, self.path, self.options.topics)
        except IngestError:
            self.close()
            raise
        camera = self.topics.camera
        if camera is None:
            self.close()
            raise IngestError(
                f"{self.path} has no camera topic (sensor_msgs Image or CompressedImage); its "
                f"topics are: {_listing(topics)}. Name one with ",
                Param("camera_topic"),
                " if it is there.",
            )
        self._camera: TopicInfo = camera
        chosen = self.topics
        logger.debug(
            "%s: camera %s, camera info %s, compass %s, odometry %s",
            self.path,
            camera.topic,
            *(t.topic if t else "none" for t in (chosen.camera_info, chosen.compass, chosen.odom)),
        )
        start = int(self._reader.start_time)
        self._start_ns = start + (
            int(self.options.start_s * 1e9) if self.options.start_s is not None else 0
        )
        self._end_ns = (
            start + int(self.options.end_s * 1e9) if self.options.end_s is not None else None
        )

    def close(self) -> None:
        """Close the bag."""
        reader = getattr(self, "_reader", None)
        if reader is not None:
            reader.close()
            self._reader = None

    def _connections(self, info: Any) -> list[Any]:
        return [
            c
            for c in self._reader.connections
            if c.topic == info.topic and normalize_msgtype(c.msgtype) == info.msgtype
        ]

    def _messages(
        self, infos: list[Any], start: int | None = None, stop: int | None = None
    ) -> Iterator[tuple[Any, int, Any]]:
        """Deserialised messages of the given topics; corrupt data -> IngestError."""
        conns = [c for info in infos for c in self._connections(info)]
        if not conns:
            return
        iterator = self._reader.messages(connections=conns, start=start, stop=stop)
        while True:
            try:
                conn, log_ns, raw = next(iterator)
            except StopIteration:
                return
            except Exception as err:
                raise IngestError(
                    f"{self.path} is truncated or corrupt: reading its messages failed "
                    f"({_why(err)})."
                ) from err
            try:
                msg = self._deserialize(raw, conn.msgtype)
            except Exception as err:
                raise IngestError(
                    f"a {conn.msgtype} message on {conn.topic} of {self.path} cannot be decoded "
                    f"({_why(err)}); the bag is corrupt or uses an unknown message definition."
                ) from err
            yield conn, int(log_ns), msg

    def _deserialize(self, raw: Any, msgtype: str) -> Any:
        """One message; zstd-compressed payloads (rosbag2's per-message compression) are
        decompressed first, and a ``pkg/Type`` name is tried as ``pkg/msg/Type`` too."""
        # (a CDR payload starts with its encapsulation header, never with this; ROS 1 has no
        # per-message compression, and a ROS 1 message might start with any 4 bytes)
        if getattr(self._reader, "is2", True) and bytes(raw[:4]) == ZSTD_MAGIC:
            import zstandard

            raw = zstandard.ZstdDecompressor().decompress(bytes(raw), max_output_size=1 << 30)
        name = self._typenames.get(msgtype)
        if name is None:
            # rosbags registers a schema named ``pkg/Type`` as ``pkg/msg/Type``
            known = self._reader.typestore.fielddefs
            normal = normalize_msgtype(msgtype)
            name = self._typenames[msgtype] = (
                normal if msgtype not in known and normal in known else msgtype
            )
        return self._reader.deserialize(raw, name)

    def recording(self) -> Recording:
        """Read CameraInfo, heading and odometry samples (a pass that skips the images)."""
        t = self.topics
        wanted = [
            x
            for x in {
                id(i): i for i in (t.camera_info, t.compass, t.odom) if i is not None
            }.values()
        ]
        render_info = [
            c
            for c in t.topics
            if c.topic == RENDER_INFO_TOPIC and c.msgtype == "std_msgs/msg/String"
        ]
        camera: CameraModel | None = None
        head_t: list[int] = []
        head_v: list[float] = []
        pose_t: list[int] = []
        px: list[float] = []
        py: list[float] = []
        pyaw: list[float] = []
        hints: dict[str, Any] = {}
        no_heading = 0
        # only the first CameraInfo is used: read it on its own and stop
        if t.camera_info is not None:
            for conn, _, msg in self._messages([t.camera_info]):
                camera = camera_from_message(msg, f"the CameraInfo on {conn.topic} of {self.path}")
                break
        wanted = [x for x in wanted if x.msgtype != CAMERA_INFO_TYPE]
        for conn, log_ns, msg in self._messages(wanted + render_info):
            if conn.topic == RENDER_INFO_TOPIC:
                hints = self._render_hints(msg)
                continue
            stamp = _stamp_ns(msg, log_ns)
            if t.compass is not None and conn.topic == t.compass.topic:
                heading = heading_of(msg, normalize_msgtype(conn.msgtype))
                if heading is not None:
                    head_t.append(stamp)
                    head_v.append(heading)
                else:
                    no_heading += 1
            if t.odom is not None and conn.topic == t.odom.topic:
                pos = msg.pose.pose.position
                pose_t.append(stamp)
                px.append(float(pos.x))
                py.append(float(pos.y))
                q = msg.pose.pose.orientation
                pyaw.append(enu_yaw_to_compass_deg(quaternion_yaw_enu_deg(q.x, q.y, q.z, q.w)))
        if no_heading:
            logger.info(
                "%s: %d of %d messages on the compass topic %s carry no heading (an "
                "unset orientation or field) and were skipped",
                self.path,
                no_heading,
                no_heading + len(head_v),
                t.compass.topic if t.compass else "?",
            )
        count = (
            self._camera.count
            if self.options.start_s is None and self.options.end_s is None
            else None
        )
        return Recording(
            source=self._source(),
            camera=camera,
            headings=Samples(
                np.asarray(head_t, dtype=np.int64),
                {"compass_deg": np.asarray(head_v, dtype=np.float64)},
            ),
            poses=Samples(
                np.asarray(pose_t, dtype=np.int64),
                {
                    "x_m": np.asarray(px, dtype=np.float64),
                    "y_m": np.asarray(py, dtype=np.float64),
                    "yaw_deg": np.asarray(pyaw, dtype=np.float64),
                },
            ),
            frame_count=count,
            hints=hints,
        )

    def _render_hints(self, msg: Any) -> dict[str, Any]:
        """The renderer's hints (dictionary, marker and cell size) of a message on
        ``RENDER_INFO_TOPIC``: its JSON object, or none (with a warning)."""
        try:
            doc = json.loads(msg.data)
        except ValueError:
            doc = None
        if not isinstance(doc, dict):
            logger.warning(
                "%s: the message on %s is not a JSON object; its hints "
                "(dictionary, marker and cell size) are not used",
                self.path,
                RENDER_INFO_TOPIC,
            )
            return {}
        return doc

    def _source(self) -> dict[str, Any]:
        """Where the recording came from: the bag, its storage and the topics read."""
        t = self.topics
        source = {
            "kind": "bag",
            "path": str(self.path),
            "storage": _storage(self.path),
            "topics": {
                "camera": self._camera.topic,
                "camera_type": self._camera.msgtype,
                "camera_info": t.camera_info.topic if t.camera_info else None,
                "compass": t.compass.topic if t.compass else None,
                "compass_type": t.compass.msgtype if t.compass else None,
                "odom": t.odom.topic if t.odom else None,
            },
        }
        truncated = getattr(self._reader, "truncated_at_byte", None)
        if truncated is not None:
            source["truncated_at_byte"] = truncated
        return source

    def frames(self) -> Iterator[FramePayload]:
        """Stream the camera frames of the selected range."""
        compressed = self._camera.msgtype == IMAGE_TYPES[0]
        stop = self._end_ns + 1 if self._end_ns is not None else None
        messages = self._messages([self._camera], self._start_ns, stop)
        index = -1
        for index, (_conn, _log_ns, msg) in enumerate(messages):
            stamp = _stamp_ns(msg, _log_ns)
            data = np.asarray(msg.data, dtype=np.uint8).tobytes()
            if compressed:
                yield FramePayload(index, stamp, data)
            else:
                yield FramePayload(
                    index,
                    stamp,
                    data,
                    str(msg.encoding),
                    int(msg.width),
                    int(msg.height),
                    int(msg.step),
                )
        truncated = getattr(self._reader, "truncated_at_byte", None)
        if truncated is not None:
            warnings.warn(
                f"{self.path} is truncated at byte {truncated}: read {index + 1} frames, "
                "what was recorded before the cut.",
                IngestWarning,
                stacklevel=2,
            )
