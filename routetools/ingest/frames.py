"""Decoding and detection of camera frames, in this process or in a pool of worker processes.

Frames travel as :class:`FramePayload` (the encoded bytes, never a decoded image) in chunks;
results come back in submission order, so ``--jobs N`` gives the same output as ``--jobs 1``.
At most ``2 * jobs`` chunks are in flight, so memory does not grow with the recording. While
the worker pool starts (in a background thread), this process detects frames itself.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from routetools._pools import helpers_running, shutdown_and_join, stop_helper_processes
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


@dataclass(slots=True)
class DetectStats:
    """Where the frames of one :func:`detect_frames` call went (filled in as it runs).

    ``startup_s`` is the pool's start-up time, set (from the starting thread) once the workers
    are up; ``None`` when no pool was started or it is still starting.
    """

    inline_frames: int = 0
    pool_frames: int = 0
    startup_s: float | None = None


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
        ("bgr8", 3): cv2.COLOR_BGR2GRAY,
        ("8uc3", 3): cv2.COLOR_BGR2GRAY,
        ("rgb8", 3): cv2.COLOR_RGB2GRAY,
        ("bgra8", 4): cv2.COLOR_BGRA2GRAY,
        ("8uc4", 4): cv2.COLOR_BGRA2GRAY,
        ("rgba8", 4): cv2.COLOR_RGBA2GRAY,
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
    """Decode and detect a chunk of frames (runs in a worker or in this process); frames of a
    video whose index is not a multiple of ``config.full_pass_every`` are tracked from the
    frame before (:meth:`MarkerDetector.detect_markers`), the first of a chunk never is."""
    detector = _detector(config)
    out = []
    every = max(1, config.full_pass_every)
    # tracking state never crosses a chunk: results do not depend on which process ran it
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


def _worker_init() -> None:
    import cv2

    from routetools.io.signals import worker_init

    worker_init()  # Ctrl-C and SIGTERM are the parent's to handle
    cv2.setNumThreads(1)


def _ready() -> int:
    """A no-op task: its result says a worker process is up."""
    import os

    return os.getpid()


class WorkerPool:
    """A process pool started in a background thread.

    Starting the pool blocks for the forkserver's start-up (a fresh interpreter importing
    OpenCV and numpy, ~0.2-0.8 s); meanwhile this process keeps detecting frames itself, so
    the start-up costs no throughput (see :func:`detect_frames`).
    """

    def __init__(self, jobs: int, stats: DetectStats | None = None) -> None:
        import threading

        self.jobs = jobs
        self.stats = stats
        self.startup_s: float | None = None
        self._helpers_running = helpers_running()
        self.executor: ProcessPoolExecutor | None = None
        self.error: BaseException | None = None
        self._done = threading.Event()
        self._spawn_forkserver()
        self._thread = threading.Thread(target=self._start, name="ingest-pool-start", daemon=True)
        self._thread.start()

    @staticmethod
    def _spawn_forkserver() -> None:
        """Spawn the forkserver now (it preloads in the background) with SIGINT ignored, so
        that a Ctrl-C while it imports OpenCV makes it print no traceback.

        The server preloads OpenCV, this module and the main script once, so each worker is
        a fork that imports nothing more (routetools.ingest is lazy: no pandas in workers).
        """
        from multiprocessing import forkserver

        from routetools.io.signals import sigint_ignored

        try:
            forkserver.set_forkserver_preload(
                ["__main__", "cv2", "numpy", "routetools.ingest.frames"]
            )
            with sigint_ignored():
                forkserver.ensure_running()
        except (OSError, ValueError):
            pass  # _start reports what goes wrong

    def _start(self) -> None:
        import multiprocessing
        import time

        t0 = time.perf_counter()
        try:
            # forkserver: workers start clean (no inherited threads or open bags)
            context = multiprocessing.get_context("forkserver")
            executor = ProcessPoolExecutor(
                max_workers=self.jobs, mp_context=context, initializer=_worker_init
            )
            self.executor = executor
            for future in [executor.submit(_ready) for _ in range(self.jobs)]:
                future.result()
        except BaseException as err:  # reported to the caller's thread
            self.error = err
        finally:
            self.startup_s = time.perf_counter() - t0
            if self.stats is not None:
                self.stats.startup_s = self.startup_s
            self._done.set()

    def ready(self) -> bool:
        """Whether the workers are up (or starting them failed)."""
        return self._done.is_set()

    def wait(self) -> ProcessPoolExecutor:
        """The started executor (raises what starting it raised)."""
        self._done.wait()
        if self.error is not None:
            raise self.error
        assert self.executor is not None
        return self.executor

    def close(self, stop: bool = False) -> None:
        """Wait for the start-up to end, shut the workers down and join them (with
        ``stop``, after an error or an interrupt: terminate them at once), then stop the
        forkserver and the resource tracker, so that no process outlives the ingest."""
        from routetools.io.signals import stop_workers

        self._thread.join()
        executor, self.executor = self.executor, None
        if executor is not None:
            if stop:
                # interrupted or failed: the unwinding still holds the pool's semaphores, and
                # a resource tracker stopped now would report them leaked; stop it (and the
                # forkserver) at exit, once they are freed
                import atexit

                stop_workers(executor)
                del executor
                atexit.register(stop_helper_processes, self._helpers_running)
                return
            shutdown_and_join(executor)
            del executor
            stop_helper_processes(keep=self._helpers_running)


def _inline(
    chunks: Iterator[list[FramePayload]],
    config: DetectConfig,
    until: Callable[[], bool] | None = None,
) -> Iterator[list[FrameResult]]:
    """Process chunks in this process with one OpenCV thread; with ``until``, stop (leaving
    the rest of ``chunks`` unread) as soon as it says so."""
    import cv2

    # one job = one core: OpenCV's own threads would blur the --jobs comparison
    threads = cv2.getNumThreads()
    cv2.setNumThreads(1)
    try:
        while until is None or not until():
            chunk = next(chunks, None)
            if chunk is None:
                return
            yield process_chunk(config, chunk)
    finally:
        cv2.setNumThreads(threads)


def _chunks(frames: Iterable[FramePayload], size: int) -> Iterator[list[FramePayload]]:
    chunk: list[FramePayload] = []
    for frame in frames:
        chunk.append(frame)
        if len(chunk) >= size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk


MIN_POOL_FRAMES = 300
"""Inputs known to have fewer frames are detected in this process whatever ``jobs`` says:
the pool's start-up (~0.3-0.6 s, a fresh interpreter importing OpenCV) is longer than one
core takes for them (~450 frames/s at 640x480)."""


def detect_frames(
    frames: Iterable[FramePayload],
    config: DetectConfig,
    jobs: int = 1,
    chunk_frames: int = 16,
    on_result: Callable[[FrameResult], None] | None = None,
    expected_frames: int | None = None,
    stats: DetectStats | None = None,
    pool: WorkerPool | None = None,
) -> Iterator[FrameResult]:
    """Decode and detect ``frames`` in order, with ``jobs`` worker processes (1 = inline).

    With ``jobs > 1`` the pool starts in the background (or ``pool``, started earlier by the
    caller with :func:`worker_pool`, is used) while this process detects the first chunks
    itself; once the workers are up, chunks go to them (at most ``2 * jobs`` in flight) and
    this process only reads and hands out frames; when ``expected_frames`` says the input is
    shorter than :data:`MIN_POOL_FRAMES`, no pool is used. ``frames`` is consumed lazily;
    ``on_result`` is called for every result (progress); ``stats`` records how many frames
    went where. A pool started here is shut down here; a given one is left to its owner.
    """
    chunks = _chunks(frames, chunk_frames)
    stats = stats if stats is not None else DetectStats()

    def emit(results: list[FrameResult], inline: bool = False) -> Iterator[FrameResult]:
        if inline:
            stats.inline_frames += len(results)
        else:
            stats.pool_frames += len(results)
        for result in results:
            if on_result:
                on_result(result)
            yield result

    if jobs <= 1 or (expected_frames is not None and expected_frames < MIN_POOL_FRAMES):
        for results in _inline(chunks, config):
            yield from emit(results, inline=True)
        return
    own = pool is None
    if pool is None:
        pool = WorkerPool(jobs, stats)
    elif pool.jobs != jobs:
        raise ValueError(f"the pool has {pool.jobs} workers, not jobs={jobs}")
    else:
        pool.stats = stats
        if pool.startup_s is not None:
            stats.startup_s = pool.startup_s
    pending: deque[Future[list[FrameResult]]] = deque()
    try:
        for results in _inline(chunks, config, until=pool.ready):
            yield from emit(results, inline=True)
        if pool.error is not None:  # no worker processes here (e.g. no forkserver): go on
            for results in _inline(chunks, config):
                yield from emit(results, inline=True)
        else:
            executor = pool.wait()
            for chunk in chunks:
                pending.append(executor.submit(process_chunk, config, chunk))
                while len(pending) >= 2 * jobs:
                    yield from emit(pending.popleft().result())
            while pending:
                yield from emit(pending.popleft().result())
    except BaseException:  # an error, an interrupt, or the consumer closing us early
        for future in pending:
            future.cancel()
        if own:
            pool.close(stop=True)
        raise
    if own:
        pool.close()


@contextmanager
def worker_pool(jobs: int) -> Iterator[WorkerPool | None]:
    """A :class:`WorkerPool` of ``jobs`` workers, started now (so that they start while the
    caller opens its input) and closed on leaving (stopped at once after an error or an
    interrupt); ``None`` for ``jobs <= 1``."""
    if jobs <= 1:
        yield None
        return
    pool = WorkerPool(jobs)
    try:
        yield pool
    except BaseException:
        pool.close(stop=True)
        raise
    pool.close()
