"""Decoding and detection of camera frames, in this process or in a pool of worker processes.

Frames travel as :class:`FramePayload` (the encoded bytes, never a decoded image) in chunks;
results come back in submission order, so ``--jobs N`` gives the same output as ``--jobs 1``.
At most ``2 * jobs`` chunks are in flight, so memory does not grow with the recording.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from typing import NamedTuple

import numpy as np

from routetools.ingest.detect import DetectConfig, MarkerDetector, MarkerSighting


class FramePayload(NamedTuple):
    """One encoded camera frame.

    ``encoding`` is ``"compressed"`` for CompressedImage/JPEG/PNG bytes, otherwise a
    sensor_msgs/Image encoding (``mono8``, ``bgr8``, ``rgb8``, ``bgra8``, ``rgba8``,
    ``mono16``) with ``width``, ``height`` and ``step``.
    """

    index: int
    t_ns: int
    data: bytes
    encoding: str = "compressed"
    width: int = 0
    height: int = 0
    step: int = 0


class FrameResult(NamedTuple):
    """What became of one frame: decoded or not, and the markers found."""

    index: int
    t_ns: int
    decoded: bool
    sightings: tuple[MarkerSighting, ...]


_CHANNELS = {"mono8": 1, "8uc1": 1, "bgr8": 3, "rgb8": 3, "8uc3": 3, "bgra8": 4, "rgba8": 4,
             "8uc4": 4}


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
            return (rows.copy().view("<u2") >> 8).astype(np.uint8)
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
        ("bgr8", 3): cv2.COLOR_BGR2GRAY, ("8uc3", 3): cv2.COLOR_BGR2GRAY,
        ("rgb8", 3): cv2.COLOR_RGB2GRAY, ("bgra8", 4): cv2.COLOR_BGRA2GRAY,
        ("8uc4", 4): cv2.COLOR_BGRA2GRAY, ("rgba8", 4): cv2.COLOR_RGBA2GRAY,
    }[(enc, channels)]
    return cv2.cvtColor(image, code)


_DETECTORS: dict[DetectConfig, MarkerDetector] = {}
"""Per-process cache of detectors (a worker builds its detector once, not per chunk)."""


def _detector(config: DetectConfig) -> MarkerDetector:
    detector = _DETECTORS.get(config)
    if detector is None:
        _DETECTORS.clear()
        detector = _DETECTORS[config] = MarkerDetector(config)
    return detector


def process_chunk(config: DetectConfig, chunk: list[FramePayload]) -> list[FrameResult]:
    """Decode and detect a chunk of frames (runs in a worker or in this process)."""
    detector = _detector(config)
    out = []
    for frame in chunk:
        gray = decode_gray(frame)
        if gray is None or gray.size == 0:
            out.append(FrameResult(frame.index, frame.t_ns, False, ()))
            continue
        out.append(FrameResult(frame.index, frame.t_ns, True, tuple(detector.detect(gray))))
    return out


def _worker_init() -> None:
    import cv2

    cv2.setNumThreads(1)


def _chunks(frames: Iterable[FramePayload], size: int) -> Iterator[list[FramePayload]]:
    chunk: list[FramePayload] = []
    for frame in frames:
        chunk.append(frame)
        if len(chunk) >= size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk


def detect_frames(
    frames: Iterable[FramePayload],
    config: DetectConfig,
    jobs: int = 1,
    chunk_frames: int = 16,
    on_result: Callable[[FrameResult], None] | None = None,
) -> Iterator[FrameResult]:
    """Decode and detect ``frames`` in order, with ``jobs`` worker processes (1 = inline).

    ``frames`` is consumed lazily; ``on_result`` is called for every result (progress).
    """
    if jobs <= 1:
        import cv2

        # one job = one core: OpenCV's own threads would blur the --jobs comparison
        threads = cv2.getNumThreads()
        cv2.setNumThreads(1)
        try:
            for chunk in _chunks(frames, chunk_frames):
                for result in process_chunk(config, chunk):
                    if on_result:
                        on_result(result)
                    yield result
        finally:
            cv2.setNumThreads(threads)
        return
    import multiprocessing

    # forkserver: workers start clean (no inherited threads or open bags); the server
    # preloads OpenCV and this module once, so each worker starts fast.
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["cv2", "numpy", "routetools.ingest.frames"])
    pending: deque[Future[list[FrameResult]]] = deque()
    with ProcessPoolExecutor(max_workers=jobs, mp_context=context,
                             initializer=_worker_init) as pool:
        try:
            for chunk in _chunks(frames, chunk_frames):
                pending.append(pool.submit(process_chunk, config, chunk))
                while len(pending) >= 2 * jobs:
                    for result in pending.popleft().result():
                        if on_result:
                            on_result(result)
                        yield result
            while pending:
                for result in pending.popleft().result():
                    if on_result:
                        on_result(result)
                    yield result
        finally:
            for future in pending:
                future.cancel()
