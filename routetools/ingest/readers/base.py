"""The interface every frame-based input format implements, and the registry of formats.

A reader opens its input, answers :meth:`FrameReader.recording` (camera, heading and pose
samples, provenance) and then streams :meth:`FrameReader.frames` one encoded frame at a time.
A new input format is one new module with one :class:`FrameReader` subclass registered in
:data:`READERS`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any, ClassVar

import numpy as np

from routetools.ingest.camera import CameraModel
from routetools.ingest.frames import FramePayload
from routetools.ingest.options import IngestOptions


@dataclass(frozen=True, slots=True)
class Samples:
    """Time-stamped samples: ``t_ns`` and one or more value columns of the same length."""

    t_ns: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    values: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.t_ns)


@dataclass(frozen=True, slots=True)
class Recording:
    """What a reader knows besides the frames.

    Attributes:
        source: provenance for the run's ``meta.source`` (kind, path, topics, storage...).
        camera: intrinsics from the recording (``None`` when it has none).
        headings: compass samples, column ``compass_deg``.
        poses: pose samples, columns ``x_m``, ``y_m``, ``yaw_deg`` (compass convention).
        frame_count: frames in the selected range when known in advance (for progress).
        hints: settings recorded in the input by the renderer (``dictionary``,
            ``marker_size_m``, ``cell_m``), used when the options do not say otherwise.
    """

    source: dict[str, Any]
    camera: CameraModel | None
    headings: Samples
    poses: Samples
    frame_count: int | None
    hints: dict[str, Any] = field(default_factory=dict)


class FrameReader(ABC):
    """One input format that holds camera frames."""

    kind: ClassVar[str]
    video: ClassVar[bool] = False
    """Whether the frames are a video (consecutive views, so markers can be tracked)."""

    def __init__(self, path: Path, options: IngestOptions) -> None:
        self.path = Path(path)
        self.options = options

    def __enter__(self) -> FrameReader:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def open(self) -> None:  # noqa: B027 - optional hook
        """Open the input (raise :class:`~routetools.errors.IngestError` when unusable)."""

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the input."""

    @abstractmethod
    def recording(self) -> Recording:
        """Camera, heading and pose samples and provenance (read before the frames)."""

    @abstractmethod
    def frames(self) -> Iterator[FramePayload]:
        """The encoded frames of the selected time range, in recording order."""


READERS: dict[str, type[FrameReader]] = {}
"""Input kind (``bag``, ``images``) -> reader class; filled by the reader modules."""


def register(cls: type[FrameReader]) -> type[FrameReader]:
    """Class decorator that registers a reader under its ``kind``."""
    READERS[cls.kind] = cls
    return cls
