"""Bare MCAP files read with the ``mcap`` package, one schema at a time.

rosbags parses every schema of an MCAP file when it opens it and refuses the whole file when
one of them does not parse (e.g. the raw ``SRV:`` text that rosbag2 writes for service-event
topics). :class:`McapSource` reads such a file instead: each schema is parsed on its own,
the channels of a schema that does not parse (or is not a ROS 2 ``ros2msg``/``ros2idl``
schema with ``cdr`` messages) are left out with one warning each, and the rest is read. It
offers the part of rosbags' ``AnyReader`` that :mod:`routetools.ingest.readers.bag` uses.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

from routetools.errors import IngestError, IngestWarning

MCAP_MAGIC = b"\x89MCAP0\r\n"


def is_mcap(path: Path) -> bool:
    """Whether ``path`` is a file that starts with the MCAP magic bytes."""
    try:
        with Path(path).open("rb") as f:
            return f.read(len(MCAP_MAGIC)) == MCAP_MAGIC
    except OSError:
        return False


def normalize_msgtype(name: str) -> str:
    """``pkg/Type`` -> ``pkg/msg/Type`` (some ROS 2 recorders leave ``msg`` out); other
    names (``pkg/msg/Type``, ``pkg/srv/Type_Event``) are returned unchanged."""
    parts = name.strip().split("/")
    if len(parts) == 2 and all(parts):
        return f"{parts[0]}/msg/{parts[1]}"
    return name.strip()


@dataclass(frozen=True, slots=True)
class McapConnection:
    """One readable channel (the fields of a rosbags connection that ingest uses)."""

    id: int
    topic: str
    msgtype: str
    msgcount: int


def _parse_schema(schema: Any) -> dict[str, Any]:
    """The rosbags type definitions of one MCAP schema (raises on an unusable schema)."""
    from rosbags.typesys import get_types_from_idl, get_types_from_msg

    text = bytes(schema.data).decode("utf-8")
    if schema.encoding == "ros2msg":
        return dict(get_types_from_msg(text, normalize_msgtype(schema.name)))
    if schema.encoding == "ros2idl":
        return dict(get_types_from_idl(text))
    raise ValueError(f"schema encoding {schema.encoding!r} is not ros2msg or ros2idl")


class McapSource:
    """A bare MCAP file (ROS 2 profile, ``cdr`` messages) opened with the ``mcap`` package.

    Raises:
        IngestError: the file has no summary (an unfinished recording) or cannot be read.
    """

    def __init__(self, path: Path) -> None:
        from mcap.reader import make_reader
        from rosbags.typesys import Stores, get_typestore

        self.path = Path(path)
        self._file: BinaryIO | None = self.path.open("rb")
        try:
            self._reader = make_reader(self._file)
            summary = self._reader.get_summary()
        except Exception as err:
            self.close()
            raise IngestError(
                f"{self.path} cannot be read as an MCAP file ({err}); it may be truncated or "
                "corrupt."
            ) from err
        if summary is None or summary.statistics is None:
            self.close()
            raise IngestError(
                f"{self.path} has no MCAP summary (the recording was not finished); "
                "re-index it with `mcap recover` and try again."
            )
        self.typestore = get_typestore(Stores.ROS2_HUMBLE)
        usable: dict[int, str] = {}
        for schema_id, schema in sorted(summary.schemas.items()):
            name = normalize_msgtype(schema.name)
            try:
                types = _parse_schema(schema)
                self.typestore.register(types)
            except Exception as err:
                text = str(err).strip().splitlines()
                reason = text[0] if text and text[0] else type(err).__name__
                topics = sorted(
                    c.topic for c in summary.channels.values() if c.schema_id == schema_id
                )
                warnings.warn(
                    f"{self.path}: skipped topic{'s' if len(topics) != 1 else ''} "
                    f"{', '.join(topics) or '(none)'}: the schema {schema.name} cannot be "
                    f"parsed ({reason.rstrip('.:')}).",
                    IngestWarning,
                    stacklevel=2,
                )
                continue
            usable[schema_id] = name
        counts = summary.statistics.channel_message_counts
        self.connections: list[McapConnection] = []
        for channel_id, channel in sorted(summary.channels.items()):
            if channel.schema_id not in usable:
                continue
            if channel.message_encoding != "cdr":
                warnings.warn(
                    f"{self.path}: skipped topic {channel.topic}: its messages are "
                    f"{channel.message_encoding!r}, not ROS 2 'cdr'.",
                    IngestWarning,
                    stacklevel=2,
                )
                continue
            self.connections.append(
                McapConnection(
                    channel_id,
                    channel.topic,
                    usable[channel.schema_id],
                    int(counts.get(channel_id, 0)),
                )
            )
        self.start_time = int(summary.statistics.message_start_time)
        self.end_time = int(summary.statistics.message_end_time) + 1

    def messages(
        self,
        connections: list[McapConnection],
        start: int | None = None,
        stop: int | None = None,
    ) -> Iterator[tuple[McapConnection, int, bytes]]:
        """``(connection, log_time_ns, raw_cdr)`` of the given connections in log-time order,
        ``start <= log_time < stop``."""
        by_id = {c.id: c for c in connections}
        topics = sorted({c.topic for c in connections})
        for _, channel, message in self._reader.iter_messages(
            topics=topics, starting_at=start, ending_before=stop, log_time_order=True
        ):
            conn = by_id.get(channel.id)
            if conn is not None:
                yield conn, int(message.log_time), message.data

    def deserialize(self, raw: bytes, msgtype: str) -> Any:
        """A CDR message as a rosbags message object."""
        return self.typestore.deserialize_cdr(raw, msgtype)

    def close(self) -> None:
        """Close the file."""
        if self._file is not None:
            self._file.close()
            self._file = None
