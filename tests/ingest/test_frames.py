"""Detection on several threads: the same results, in order, as on one."""

from __future__ import annotations

import threading

import cv2
import pytest

from routetools.ingest.detect import DetectConfig
from routetools.ingest.frames import FramePayload, detect_frames
from routetools.ingest.options import IdFilter, IngestOptions, MarkerSizes
from routetools.ingest.readers.bag import BagReader
from routetools.render import render_run


def _frames(tmp_path, world_run, copies: int) -> tuple[list[FramePayload], DetectConfig]:
    bag = tmp_path / "rec.mcap"
    render_run(world_run, bag)
    with BagReader(bag, IngestOptions()) as reader:
        camera = reader.recording().camera
        base = list(reader.frames())
    frames = [
        f._replace(index=i, t_ns=i) for i, f in enumerate(f for _ in range(copies) for f in base)
    ]
    frames.insert(5, FramePayload(5, -1, b"not an image"))  # a frame that does not decode
    frames = [f._replace(index=i) for i, f in enumerate(frames)]
    return frames, DetectConfig("DICT_4X4_50", IdFilter(), MarkerSizes(), camera)


def _detect_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("ingest-detect")]


def test_threads_give_the_one_thread_results_in_order(tmp_path, world_run):
    frames, config = _frames(tmp_path, world_run, copies=3)
    one = list(detect_frames(iter(frames), config, jobs=1, chunk_frames=4))
    assert [r.index for r in one] == list(range(len(frames)))
    assert not one[5].decoded and sum(len(r.sightings) for r in one) > 40
    for jobs in (2, 3):
        done = []
        threaded = list(
            detect_frames(iter(frames), config, jobs=jobs, chunk_frames=4, on_result=done.append)
        )
        assert threaded == one
        assert done == one
    assert not _detect_threads()


def test_opencv_threads_are_restored(tmp_path, world_run):
    frames, config = _frames(tmp_path, world_run, copies=1)
    before = cv2.getNumThreads()
    seen = []
    list(
        detect_frames(
            iter(frames), config, jobs=2, on_result=lambda _: seen.append(cv2.getNumThreads())
        )
    )
    assert set(seen) == {1}  # each detection thread runs OpenCV on one thread
    assert cv2.getNumThreads() == before


def test_an_error_in_the_input_stops_every_thread(tmp_path, world_run):
    frames, config = _frames(tmp_path, world_run, copies=3)

    def broken():
        yield from frames[:40]
        raise OSError("the bag ends in the middle of a chunk")

    with pytest.raises(OSError, match="middle of a chunk"):
        list(detect_frames(broken(), config, jobs=2, chunk_frames=4))
    assert not _detect_threads()


def test_a_consumer_that_stops_early_stops_every_thread(tmp_path, world_run):
    frames, config = _frames(tmp_path, world_run, copies=3)
    results = detect_frames(iter(frames), config, jobs=2, chunk_frames=4)
    assert next(results).index == 0
    results.close()
    assert not _detect_threads()
