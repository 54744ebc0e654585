"""Ingest options: one frozen config object, and the parsers of id lists and marker sizes."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from routetools.errors import IngestError, Param
from routetools.ingest.defaults import (
    DEFAULT_BASE_MARKER_IDS,
    DEFAULT_CELL_M,
    DEFAULT_DICTIONARY,
    DEFAULT_MARKER_SIZE_M,
    DEFAULT_RESOURCE_MARKER_IDS,
)


def _ranges_text(ranges: tuple[tuple[int, int], ...]) -> str:
    """Id ranges in the syntax of ``ids``: ``1-4,7``."""
    return ",".join(str(lo) if lo == hi else f"{lo}-{hi}" for lo, hi in ranges)


@dataclass(frozen=True, slots=True)
class IdFilter:
    """Accepted marker ids as inclusive ranges; no ranges means every id is accepted."""

    ranges: tuple[tuple[int, int], ...] = ()

    def accepts(self, marker_id: int) -> bool:
        """Whether ``marker_id`` is accepted."""
        return not self.ranges or any(lo <= marker_id <= hi for lo, hi in self.ranges)

    def describe(self) -> str:
        """The filter in the syntax of ``ids`` (``all`` when everything is accepted)."""
        return _ranges_text(self.ranges) if self.ranges else "all"


_RANGE = re.compile(r"^\s*(\d+)\s*(?:-\s*(\d+)\s*)?$")


def parse_ids(text: str | None, parameter: str = "ids") -> IdFilter:
    """Parse ``ids``: ``all``, ``7``, ``1-9`` or a comma list of those (``1-4,7,9``);
    ``parameter`` is the name the errors give it.

    Raises:
        IngestError: naming the part that is not a non-negative id or an ascending range.
    """
    if text is None or text.strip().lower() in {"", "all"}:
        return IdFilter()
    ranges: list[tuple[int, int]] = []
    for part in text.split(","):
        match = _RANGE.match(part)
        if not match:
            raise IngestError(
                Param(parameter, text),
                f": {part.strip()!r} is not a marker id or a range like 1-9; "
                "give ids and ranges separated by commas, e.g. ",
                Param(parameter, "1-9"),
                " or ",
                Param(parameter, "1,3,5-7"),
                ".",
            )
        lo = int(match.group(1))
        hi = int(match.group(2)) if match.group(2) is not None else lo
        if hi < lo:
            raise IngestError(
                Param(parameter, text),
                f": the range {part.strip()!r} ends before it starts; write it as {hi}-{lo}.",
            )
        ranges.append((lo, hi))
    return IdFilter(tuple(sorted(ranges)))


@dataclass(frozen=True, slots=True)
class MarkerIds:
    """A set of marker ids as inclusive ranges; no ranges means no id (``none``)."""

    ranges: tuple[tuple[int, int], ...] = ()

    @classmethod
    def of(cls, ids: tuple[int, ...] | list[int]) -> MarkerIds:
        """The set of the given ids (one range per id)."""
        return cls(tuple(sorted((int(i), int(i)) for i in set(ids))))

    def contains(self, marker_id: int) -> bool:
        """Whether ``marker_id`` is in the set."""
        return any(lo <= marker_id <= hi for lo, hi in self.ranges)

    def overlaps(self, other: MarkerIds) -> bool:
        """Whether the two sets share an id."""
        return any(lo <= ohi and olo <= hi for lo, hi in self.ranges for olo, ohi in other.ranges)

    def ids(self) -> list[int]:
        """The ids in ascending order (for meta.json)."""
        return sorted({i for lo, hi in self.ranges for i in range(lo, hi + 1)})

    def describe(self) -> str:
        """The set in the syntax of ``ids`` (``none`` when empty)."""
        return _ranges_text(self.ranges) if self.ranges else "none"


def parse_goal_ids(text: str | None, parameter: str = "resource_ids") -> MarkerIds | None:
    """Parse ``resource_ids`` / ``base_ids`` (``parameter``, the name the errors give it):
    ``48``, ``48-49``, ``1,5-7`` or ``none``.

    ``None`` (option not given) stays ``None``: the recording's or the shared default applies.

    Raises:
        IngestError: ``all`` (every marker cannot be a goal) or a malformed id list.
    """
    if text is None:
        return None
    if text.strip().lower() in {"none", ""}:
        return MarkerIds()
    if text.strip().lower() == "all":
        raise IngestError(
            Param(parameter, text.strip()),
            " would make every marker the goal; give the goal's marker ids (e.g. ",
            Param(parameter, "48"),
            " or 48-49) or none.",
        )
    return MarkerIds(parse_ids(text, parameter).ranges)


@dataclass(frozen=True, slots=True)
class GoalMarkers:
    """Which marker ids mark the resource and the base (empty sets = no goal markers)."""

    resource: MarkerIds = field(default_factory=lambda: MarkerIds.of(DEFAULT_RESOURCE_MARKER_IDS))
    base: MarkerIds = field(default_factory=lambda: MarkerIds.of(DEFAULT_BASE_MARKER_IDS))

    def __post_init__(self) -> None:
        if self.resource.overlaps(self.base):
            raise IngestError(
                Param("resource_ids", self.resource.describe()),
                " and ",
                Param("base_ids", self.base.describe()),
                " share an id; a marker can mark only one goal.",
            )

    def kind_of(self, marker_id: int) -> str | None:
        """``"resource"``, ``"base"`` or ``None`` (not a goal marker)."""
        if self.resource.contains(marker_id):
            return "resource"
        if self.base.contains(marker_id):
            return "base"
        return None

    def describe(self) -> dict[str, list[int]]:
        """A JSON-friendly form: ``{"resource": [48], "base": [49]}``."""
        return {"resource": self.resource.ids(), "base": self.base.ids()}


def _hint_ids(value: object) -> MarkerIds | None:
    if isinstance(value, list) and all(
        isinstance(i, int) and not isinstance(i, bool) and i >= 0 for i in value
    ):
        return MarkerIds.of(value)
    return None


@dataclass(frozen=True, slots=True)
class MarkerSizes:
    """Marker side lengths in metres: a default and optional per-id sizes."""

    default_m: float = DEFAULT_MARKER_SIZE_M
    per_id_m: tuple[tuple[int, float], ...] = ()

    def size_m(self, marker_id: int) -> float:
        """The side of marker ``marker_id`` in metres."""
        for key, value in self.per_id_m:
            if key == marker_id:
                return value
        return self.default_m

    def describe(self) -> dict[str, float]:
        """A JSON-friendly form: ``{"default": s, "7": s7, ...}``."""
        return {"default": self.default_m, **{str(k): v for k, v in self.per_id_m}}


def _positive_size(text: str, whole: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value <= 0:
        raise IngestError(
            Param("marker_size", whole),
            f": {text.strip()!r} is not a positive size in metres; "
            "give one size (0.1) or per-id sizes (1=0.1,2=0.15, optionally default=0.1).",
        )
    return value


def parse_marker_size(text: str | None) -> MarkerSizes:
    """Parse ``marker_size``: ``0.1`` for all markers, or ``1=0.1,2=0.15[,default=0.1]``.

    Raises:
        IngestError: naming the part that is not a positive size or not ``id=size``.
    """
    if text is None or not text.strip():
        return MarkerSizes()
    if "=" not in text:
        return MarkerSizes(default_m=_positive_size(text, text))
    default = DEFAULT_MARKER_SIZE_M
    per_id: dict[int, float] = {}
    for part in text.split(","):
        key, sep, value = part.partition("=")
        key = key.strip()
        if not sep:
            raise IngestError(
                Param("marker_size", text),
                f": {part.strip()!r} is not of the form id=size; write per-id sizes as "
                "1=0.1,2=0.15.",
            )
        size = _positive_size(value, text)
        if key.lower() == "default":
            default = size
        elif key.isdigit():
            per_id[int(key)] = size
        else:
            raise IngestError(
                Param("marker_size", text),
                f": {key!r} is not a marker id (a non-negative integer) or 'default'.",
            )
    return MarkerSizes(default_m=default, per_id_m=tuple(sorted(per_id.items())))


@dataclass(frozen=True, slots=True)
class TopicChoice:
    """Topics named on the command line; ``None`` means found by message type."""

    camera: str | None = None
    camera_info: str | None = None
    compass: str | None = None
    odom: str | None = None


@dataclass(frozen=True, slots=True)
class IngestOptions:
    """Everything that steers an ingest (all inputs).

    Attributes:
        dictionary: OpenCV predefined ArUco dictionary name (``DICT_4X4_50``...); ``None`` =
            what the recording says (a rendered bag's render info) or the shared default.
        ids: accepted landmark marker ids (goal markers are kept whatever this says).
        resource_ids, base_ids: marker ids of the resource / the base; ``None`` = what the
            recording says (a rendered bag's render info) or the shared defaults
            (:data:`~routetools.ingest.defaults.DEFAULT_RESOURCE_MARKER_IDS`...); an empty
            set turns them off.
        marker_sizes: marker sides in metres; ``None`` = recording's or shared default.
        camera_info: a calibration file used instead of the recording's CameraInfo.
        cell_m: metres per cell; ``None`` = recording's or shared default.
        tick_s: resample to this clock (seconds per tick); ``None`` = one tick per frame.
        jobs: threads decoding and detecting the frames (1 = the calling thread); the run
            is the same for every value.
        start_s, end_s: time range relative to the recording's first message, in seconds.
        topics: topics named explicitly.
        timestamps: timestamps CSV of an image folder.
        chunk_frames: frames per work unit handed to a worker.
        full_pass_every: in a video (a bag), every this many frames get OpenCV's full
            detection and the frames between are tracked (a fast pass plus the full
            detection around the markers of the frame before); 1 = the full detection on
            every frame. Image folders always get the full detection.
    """

    dictionary: str | None = None
    ids: IdFilter = field(default_factory=IdFilter)
    resource_ids: MarkerIds | None = None
    base_ids: MarkerIds | None = None
    marker_sizes: MarkerSizes | None = None
    camera_info: Path | None = None
    cell_m: float | None = None
    tick_s: float | None = None
    jobs: int = 1
    start_s: float | None = None
    end_s: float | None = None
    topics: TopicChoice = field(default_factory=TopicChoice)
    timestamps: Path | None = None
    chunk_frames: int = 16
    full_pass_every: int = 4

    def __post_init__(self) -> None:
        if self.cell_m is not None and not (math.isfinite(self.cell_m) and self.cell_m > 0):
            raise IngestError(Param("cell_m", self.cell_m), " must be a positive number of metres.")
        if self.tick_s is not None and not (math.isfinite(self.tick_s) and self.tick_s > 0):
            raise IngestError(
                Param("tick_s", self.tick_s), " must be a positive number of seconds."
            )
        if self.jobs < 1:
            raise IngestError(Param("jobs", self.jobs), " must be at least 1.")
        if self.full_pass_every < 1:
            raise IngestError(
                Param("full_pass_every", self.full_pass_every), " must be at least 1."
            )
        if self.start_s is not None and self.end_s is not None and self.end_s <= self.start_s:
            raise IngestError(
                Param("end_s", self.end_s),
                " must be after ",
                Param("start_s", self.start_s),
                " (seconds from the recording's start).",
            )
        if self.resource_ids is not None and self.base_ids is not None:
            self.goals()  # the two sets must not share an id

    def resolved(
        self,
        dictionary: str | None = None,
        marker_sizes: MarkerSizes | None = None,
        cell_m: float | None = None,
    ) -> tuple[str, MarkerSizes, float]:
        """Dictionary, marker sizes and cell size: the options', else the recording's (the
        arguments), else the shared defaults."""
        return (
            self.dictionary or dictionary or DEFAULT_DICTIONARY,
            self.marker_sizes or marker_sizes or MarkerSizes(),
            self.cell_m or cell_m or DEFAULT_CELL_M,
        )

    def goals(self, hints: dict[str, object] | None = None) -> GoalMarkers:
        """Goal marker ids: the options', else the recording's render info, else the defaults."""
        hints = hints or {}

        def pick(given: MarkerIds | None, key: str, default: tuple[int, ...]) -> MarkerIds:
            if given is not None:
                return given
            return _hint_ids(hints.get(key)) or MarkerIds.of(default)

        return GoalMarkers(
            pick(self.resource_ids, "resource_marker_ids", DEFAULT_RESOURCE_MARKER_IDS),
            pick(self.base_ids, "base_marker_ids", DEFAULT_BASE_MARKER_IDS),
        )
