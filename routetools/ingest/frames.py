"""Decoding and detection of camera frames, on one or more threads of this process.

Frames travel as :class:`FramePayload` (the encoded bytes, never a decoded image) in chunks;
results come back in submission order, so ``--jobs N`` gives the same output as ``--jobs 1``.
At most ``2 * jobs`` chunks are in flight, so memory does not grow with the recording.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future
from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

from routetools.ingest.detect import DetectConfig, MarkerDetector, MarkerSighting


class FramePayload(NamedTuple):
    """One encoded camera frame.

    ``encoding`` is ``"compressed"`` for CompressedImage/JPEG/PNG bytes, otherwise a
    sensor_msgs/Image encoding (``mono8``, ``bgr8``, ``rgb8``, ``bgra8``, ``rgba8``,
    ``mono16``) with ``width``, ``height`` and ``step``.
    """

    index: int  # type: ignore[assignment]  # the frame's number: shadows tuple.index, which no caller uses
    t_ns: int
    data: bytes
    encoding: str = "compressed"
    width: int = 0
    height: int = 0
    step: int = 0


class FrameResult(NamedTuple):
    """What became of one frame: decoded or not, and the markers found."""

    index: int  # type: ignore[assignment]  # the frame's number: shadows tuple.index, which no caller uses
    t_ns: int
    decoded: bool
    sightings: tuple[MarkerSighting, ...]


_CHANNELS = {
    "mono8": 1,
    "8uc1": 1,
    "bgr8": 3,
    "rgb8": 3,
    "8uc3": 3,
    "bgra8": 4,
    "rgba8": 4,
    "8uc4": 4,
}


def decode_gray(frame: FramePayload) -> np.ndarray | None:
    """Decode a frame to an 8-bit grayscale image, or ``None`` when it does not decode."""
    import cv2

    buffer = np.frombuffer(frame.data, dtype=np.uint8)
    if frame.encoding == "compressed":
        if buffer.size == 0:
            return None
        try:
            return cv2.imdecode(buffer, cv2.IMREAD_GRAYSCALE)
        except cv2.error:
            return None
    enc = frame.encoding.lower()
    h, w, step = frame.height, frame.width, frame.step or 0
    try:
        if enc in {"mono16", "16uc1"}:
            rows = buffer[: h * step].reshape(h, step)[:, : w * 2]
            return (rows.copy().view(np.dtype("<u2")) >> 8).astype(np.uint8)
        channels = _CHANNELS.get(enc)
        if channels is None or h <= 0 or w <= 0:
            return None
        step = step or w * channels
        rows = buffer[: h * step].reshape(h, step)[:, : w * channels]
        image = np.ascontiguousarray(rows).reshape(h, w, channels)
    except ValueError:
        return None
    if channels == 1:
        return image[:, :, 0]
    code = {
        ("bgr8", 3): cv2.COLOR_BGR2GRAY,
        ("8uc3", 3): cv2.COLOR_BGR2GRAY,
        ("rgb8", 3): cv2.COLOR_RGB2GRAY,
        ("bgra8", 4): cv2.COLOR_BGRA2GRAY,
        ("8uc4", 4): cv2.COLOR_BGRA2GRAY,
        ("rgba8", 4): cv2.COLOR_RGBA2GRAY,
    }[(enc, channels)]
    return cv2.cvtColor(image, code)


def process_chunk(
    config: DetectConfig, chunk: list[FramePayload], detector: MarkerDetector | None = None
) -> list[FrameResult]:
    """Decode and detect one chunk of consecutive frames (with ``detector``, else a new one).

    Markers are tracked from frame to frame (``config.full_pass_every``); the tracking state
    never crosses a chunk, so the results do not depend on which thread ran it.
    """
    detector = detector or MarkerDetector(config)
    out = []
    every = max(1, config.full_pass_every)
    previous: list[tuple[int, np.ndarray]] | None = None
    for frame in chunk:
        gray = decode_gray(frame)
        if gray is None or gray.size == 0:
            out.append(FrameResult(frame.index, frame.t_ns, False, ()))
            previous = None
            continue
        markers = detector.detect_markers(gray, None if frame.index % every == 0 else previous)
        previous = markers
        out.append(FrameResult(frame.index, frame.t_ns, True, tuple(detector.sightings(markers))))
    return out


def _chunks(frames: Iterable[FramePayload], size: int) -> Iterator[list[FramePayload]]:
    chunk: list[FramePayload] = []
    for frame in frames:
        chunk.append(frame)
        if len(chunk) >= size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk


@contextmanager
def _one_opencv_thread() -> Iterator[None]:
    """OpenCV's own thread pool held to one thread meanwhile (its setting is global)."""
    import cv2

    before = cv2.getNumThreads()
    cv2.setNumThreads(1)
    try:
        yield
    finally:
        cv2.setNumThreads(before)


def detect_frames(
    frames: Iterable[FramePayload],
    config: DetectConfig,
    jobs: int = 1,
    chunk_frames: int = 16,
    on_result: Callable[[FrameResult], None] | None = None,
) -> Iterator[FrameResult]:
    """Decode and detect ``frames`` in order: in this thread (``jobs=1``) or on ``jobs``
    detection threads.

    ``frames`` is read lazily in chunks of ``chunk_frames``. With threads, this thread hands
    the chunks out, at most ``2 * jobs`` in flight (memory stays flat), and results come
    back in order, so every ``jobs`` gives the same output; decoding and detection run in
    OpenCV, which releases the GIL, so the threads use the cores without worker processes.
    OpenCV is held to one thread of its own meanwhile (its threads cost more than they earn
    on the fast passes of tracked frames). ``on_result`` is called for every result
    (progress). An error or an interrupt drops the chunks not started and waits for the
    running ones (at most one per thread) before it propagates.
    """
    import threading
    from concurrent.futures import ThreadPoolExecutor

    def emit(results: list[FrameResult]) -> Iterator[FrameResult]:
        for result in results:
            if on_result:
                on_result(result)
            yield result

    chunks = _chunks(frames, chunk_frames)
    if jobs <= 1:  # handing chunks to one other thread would cost ~10% (GIL hand-offs)
        with _one_opencv_thread():
            detector = MarkerDetector(config)
            for chunk in chunks:
                yield from emit(process_chunk(config, chunk, detector))
        return

    local = threading.local()

    def work(chunk: list[FramePayload]) -> list[FrameResult]:
        detector = getattr(local, "detector", None)
        if detector is None:  # one detector per thread: OpenCV's objects are not shared
            detector = local.detector = MarkerDetector(config)
        return process_chunk(config, chunk, detector)

    pending: deque[Future[list[FrameResult]]] = deque()
    with (
        _one_opencv_thread(),
        ThreadPoolExecutor(jobs, thread_name_prefix="ingest-detect") as executor,
    ):
        try:
            for chunk in chunks:
                pending.append(executor.submit(work, chunk))
                while len(pending) >= 2 * jobs:
                    yield from emit(pending.popleft().result())
            while pending:
                yield from emit(pending.popleft().result())
        except BaseException:  # an error, an interrupt, or the consumer closing us early
            executor.shutdown(wait=True, cancel_futures=True)
            raise
