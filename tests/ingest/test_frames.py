"""Detection in worker processes: the same results, in order, as in this process."""

from __future__ import annotations

import time

from routetools.ingest.detect import DetectConfig
from routetools.ingest.frames import MIN_POOL_FRAMES, DetectStats, FramePayload, detect_frames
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


def test_pool_gives_the_inline_results_in_order(tmp_path, world_run):
    frames, config = _frames(tmp_path, world_run, copies=3)
    inline = list(detect_frames(iter(frames), config, jobs=1, chunk_frames=4))
    assert [r.index for r in inline] == list(range(len(frames)))
    assert not inline[5].decoded and sum(len(r.sightings) for r in inline) > 40
    stats = DetectStats()

    def slow_start():
        # hand out a few frames, then wait until the workers are up, so that both the
        # in-process phase (during the pool's start-up) and the pool phase are exercised
        for k, frame in enumerate(frames):
            if k == 12:
                deadline = time.monotonic() + 30
                while stats.startup_s is None and time.monotonic() < deadline:
                    time.sleep(0.01)
            yield frame

    done = []
    pooled = list(
        detect_frames(
            slow_start(), config, jobs=2, chunk_frames=4, on_result=done.append, stats=stats
        )
    )
    assert pooled == inline
    assert done == inline
    assert stats.startup_s is not None and stats.startup_s > 0
    assert stats.inline_frames >= 12 and stats.pool_frames > 0
    assert stats.inline_frames + stats.pool_frames == len(frames)


def test_short_inputs_skip_the_pool(tmp_path, world_run):
    frames, config = _frames(tmp_path, world_run, copies=1)
    stats = DetectStats()
    results = list(
        detect_frames(iter(frames), config, jobs=2, expected_frames=len(frames), stats=stats)
    )
    assert len(frames) < MIN_POOL_FRAMES
    assert stats.inline_frames == len(results) == len(frames) and stats.startup_s is None
