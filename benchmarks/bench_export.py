"""Export throughput against the bare loop a user writes by hand.

Ingests the bundled sample recording (``recordings/out.mcap``: 518 frames, 640x480 PNG) once,
then measures in this one process, in alternating rounds:

- **bare**: rosbags ``AnyReader`` over the camera topic -> ``cv2.imdecode(GRAYSCALE)`` ->
  ``ArucoDetector(DetectorParameters())``: the work no export of the frames can skip;
- ``write_foxglove`` (the MCAP file with every topic) and ``write_frames`` (annotated PNGs).

It prints each one's median wall time and the ratio bare / export (= export throughput
over the bare loop's; 1.0 would mean the export costs nothing beyond decoding and
detecting). Usage: python benchmarks/bench_export.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from routetools.api import sample_path

SAMPLE = sample_path("recordings/out.mcap")


def bare(bag: Path) -> int:
    """Decode and detect every camera frame of ``bag``; returns the markers found."""
    import cv2
    import numpy as np
    from rosbags.highlevel import AnyReader

    detector = cv2.aruco.ArucoDetector(
        cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50), cv2.aruco.DetectorParameters()
    )
    found = 0
    with AnyReader([bag]) as reader:
        connections = [
            c for c in reader.connections if c.msgtype == "sensor_msgs/msg/CompressedImage"
        ]
        for connection, _, raw in reader.messages(connections=connections):
            msg = reader.deserialize(raw, connection.msgtype)
            gray = cv2.imdecode(np.asarray(msg.data, dtype=np.uint8), cv2.IMREAD_GRAYSCALE)
            _, ids, _ = detector.detectMarkers(gray)
            found += 0 if ids is None else len(ids)
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()

    import cv2

    from routetools.export import write_foxglove, write_frames
    from routetools.ingest import ingest_bag

    cv2.setNumThreads(1)  # one core each, as ingest --jobs 1
    run = ingest_bag(SAMPLE)
    times: dict[str, list[float]] = {"bare": [], "foxglove": [], "frames": []}
    with tempfile.TemporaryDirectory() as tmp:
        for round_number in range(args.rounds):
            for name in times:
                out = Path(tmp) / f"{name}-{round_number}"
                t0 = time.perf_counter()
                if name == "bare":
                    bare(SAMPLE)
                elif name == "foxglove":
                    write_foxglove(run, out.with_suffix(".mcap"), bag=SAMPLE)
                else:
                    write_frames(run, out, bag=SAMPLE)
                times[name].append(time.perf_counter() - t0)
    base = statistics.median(times["bare"])
    print(f"{len(run.frames)} frames, {args.rounds} rounds, medians:")
    for name, values in times.items():
        median = statistics.median(values)
        print(
            f"  {name:9s} {median:6.2f} s  {len(run.frames) / median:6.1f} frames/s  "
            f"bare/{name} = {base / median:.2f}"
        )


if __name__ == "__main__":
    main()
