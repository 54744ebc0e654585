"""The camera frames of a run, with their marks: read from the original bag, or rendered.

A recorded run's frames come from the bag it was ingested from (``--bag``), matched to the
run's ticks by time stamp (a frame whose stamp is within half a tick of a run frame's
``t_ns``; the first such frame wins). A simulated run (one with ``meta.world``) is rendered
by :mod:`routetools.render` as ``routetools sim render`` would render it. In both cases the
markers are detected again in every image (OpenCV ArUco, the run's dictionary) to find their
outlines, and :func:`~routetools.export.annotate.frame_marks` pairs them with the run's
sightings of the tick.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from routetools.errors import ExportError, Param, RouteToolsError
from routetools.export.annotate import MarkerMark, frame_marks
from routetools.ingest.camera import CameraModel
from routetools.io.worldfile import run_world
from routetools.model.run import Run

if TYPE_CHECKING:
    from routetools.ingest.readers.bag import BagReader


@dataclass(frozen=True, slots=True)
class CameraFrame:
    """One camera frame of a run.

    Attributes:
        tick, t_ns: the run frame it shows.
        image: the frame as an 8-bit grayscale image.
        data: the encoded image (the bag's own bytes when they are PNG or JPEG).
        format: ``png`` or ``jpeg``.
        marks: the sightings of the tick, to draw.
    """

    tick: int
    t_ns: int
    image: np.ndarray
    data: bytes
    format: str
    marks: tuple[MarkerMark, ...]


def _image_format(data: bytes) -> str | None:
    if data.startswith(b"\x89PNG"):
        return "png"
    if data.startswith(b"\xff\xd8"):
        return "jpeg"
    return None


def encode_png(image: np.ndarray) -> bytes:
    """``image`` as PNG, fast: zlib level 1 with the ``Sub`` filter (measured 3.0 ms for a
    640x480 colour frame, against 7.2 ms at level 3 with the default filters, for a file
    4% larger)."""
    import cv2

    params = [cv2.IMWRITE_PNG_COMPRESSION, 1]
    if hasattr(cv2, "IMWRITE_PNG_FILTER"):  # OpenCV >= 4.10
        params += [cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_SUB]
    ok, buffer = cv2.imencode(".png", image, params)
    if not ok:
        raise ExportError("OpenCV could not encode a camera frame as PNG.")
    return bytes(buffer.tobytes())


def _sightings_by_tick(run: Run) -> dict[int, list[dict[str, Any]]]:
    out: dict[int, list[dict[str, Any]]] = {}
    # the sightings' column labels are strings (pandas types them as any hashable)
    for row in cast("list[dict[str, Any]]", run.sightings.to_dict("records")):
        out.setdefault(int(row["tick"]), []).append(row)
    return out


def _goal_ids(source: dict[str, Any]) -> dict[int, str]:
    """Marker id -> goal kind, from ``meta.source.goal_marker_ids`` (ingested runs)."""
    out: dict[int, str] = {}
    for kind, ids in (source.get("goal_marker_ids") or {}).items():
        for marker_id in ids if isinstance(ids, list) else []:
            if isinstance(marker_id, int):
                out[marker_id] = str(kind)
    return out


class FrameSource:
    """The frames of ``run`` (from ``bag``, or rendered when ``bag`` is ``None``), every
    ``every``-th one (of the run's frames; of the bag's frames that are the run's);
    iterate to get :class:`CameraFrame` objects in tick order.

    Raises:
        ExportError: no bag for a run that is not simulated, a bag whose frames are not
            the run's, or a run without the pose the renderer needs.
    """

    def __init__(self, run: Run, bag: Path | None = None, every: int = 1) -> None:
        from routetools.ingest.defaults import DEFAULT_DICTIONARY

        if every < 1:
            raise ExportError(Param("every", every), " must be at least 1.")
        self.run, self.bag, self.every = run, bag, every
        source = run.meta.get("source") or {}
        self._by_tick = _sightings_by_tick(run)
        if bag is None:
            self._check_simulated()
            from routetools.render import RenderOptions, render_camera

            options = RenderOptions()
            self.camera = self._rendering(lambda: render_camera(run, options))
            self.dictionary = options.dictionary
            self.goal_ids = {marker_id: kind for kind, marker_id in options.goal_marker_ids.items()}
        else:
            self.camera = self._bag_camera(source)
            self.dictionary = str(source.get("dictionary") or DEFAULT_DICTIONARY)
            self.goal_ids = _goal_ids(source)
        self.total = (len(run.frames) + every - 1) // every
        """How many frames iterating gives at most."""

    def _check_simulated(self) -> None:
        if run_world(self.run) is None:
            where = self.run.path or "the run"
            raise ExportError(
                f"{where} is not a simulated run (its meta.json has no world), so its frames "
                "cannot be rendered; give the bag it was ingested from with ",
                Param("bag"),
                ".",
            )

    @staticmethod
    def _rendering(make: Any) -> Any:
        try:
            return make()
        except RouteToolsError as err:
            raise ExportError(err) from err

    def _bag_camera(self, source: dict[str, Any]) -> CameraModel:
        camera = source.get("camera")
        if isinstance(camera, dict) and isinstance(camera.get("k"), list):
            return CameraModel(
                int(camera.get("width") or 0),
                int(camera.get("height") or 0),
                tuple(float(v) for v in camera["k"]),
                tuple(float(v) for v in camera.get("d") or ()),
                str(camera.get("distortion_model") or "plumb_bob"),
            )
        with self._open_bag() as reader:
            recorded = reader.recording().camera
        if recorded is None:
            raise ExportError(
                f"neither the run's meta.json nor {self.bag} has camera intrinsics, so the "
                "bearings cannot be drawn; ingest the bag again with ",
                Param("camera_info"),
                ".",
            )
        return recorded

    def _open_bag(self) -> BagReader:
        from routetools.ingest.options import IngestOptions, TopicChoice
        from routetools.ingest.readers.bag import BagReader

        if self.bag is None:  # only a run with a bag reads its frames from one
            raise ExportError("the run's frames are rendered, not read from a bag.")
        topics = (self.run.meta.get("source") or {}).get("topics") or {}
        camera_topic = topics.get("camera") if isinstance(topics.get("camera"), str) else None
        return BagReader(Path(self.bag), IngestOptions(topics=TopicChoice(camera=camera_topic)))

    def __iter__(self) -> Iterator[CameraFrame]:
        from routetools.ingest.detect import DetectConfig, MarkerDetector
        from routetools.ingest.options import IdFilter, MarkerSizes

        detector = MarkerDetector(
            DetectConfig(self.dictionary, IdFilter(), MarkerSizes(), self.camera)
        )
        frames = self._rendered() if self.bag is None else self._from_bag()
        for tick, t_ns, image, data, fmt in frames:
            marks = frame_marks(
                self._by_tick.get(tick, []),
                detector.detect_markers(image),
                self.camera,
                self.goal_ids,
            )
            yield CameraFrame(tick, t_ns, image, data, fmt, marks)

    def _rendered(self) -> Iterator[tuple[int, int, np.ndarray, bytes, str]]:
        from routetools.render import RenderOptions, rendered_frames

        frames = self.run.frames.iloc[:: self.every].reset_index(drop=True)
        chosen = Run(
            meta=self.run.meta, frames=frames, sightings=self.run.sightings, path=self.run.path
        )
        images = self._rendering(lambda: rendered_frames(chosen, RenderOptions()))
        ticks = frames["tick"].to_numpy(dtype=np.int64)
        stamps = frames["t_ns"].to_numpy(dtype=np.int64)
        for i, (image, _views) in enumerate(images):
            yield int(ticks[i]), int(stamps[i]), image, encode_png(image), "png"

    def _from_bag(self) -> Iterator[tuple[int, int, np.ndarray, bytes, str]]:
        from routetools.ingest.frames import decode_gray

        frames = self.run.frames
        ticks = frames["tick"].to_numpy(dtype=np.int64)
        stamps = frames["t_ns"].to_numpy(dtype=np.int64)
        order = np.argsort(stamps, kind="stable")
        stamps, ticks = stamps[order], ticks[order]
        half_tick_ns = self.run.tick_s * 5e8
        used: set[int] = set()
        read = 0
        with self._open_bag() as reader:
            for payload in reader.frames():
                read += 1
                i = int(np.searchsorted(stamps, payload.t_ns))
                near = [j for j in (i - 1, i) if 0 <= j < len(stamps)]
                if not near:
                    continue
                j = min(near, key=lambda j: abs(int(stamps[j]) - payload.t_ns))
                tick = int(ticks[j])
                if abs(int(stamps[j]) - payload.t_ns) > half_tick_ns or tick in used:
                    continue
                used.add(tick)
                if (len(used) - 1) % self.every:
                    continue
                gray = decode_gray(payload)
                if gray is None:
                    continue
                fmt = _image_format(payload.data) if payload.encoding == "compressed" else None
                if fmt is None:
                    yield tick, int(stamps[j]), gray, encode_png(gray), "png"
                else:
                    yield tick, int(stamps[j]), gray, payload.data, fmt
        if not used:
            raise ExportError(
                f"none of the {read} camera frames of {self.bag} is at a time of a frame of "
                f"the run {self.run.path}; give the bag the run was ingested from."
            )
