"""Ingest throughput, memory and accuracy on rendered recordings.

Renders a seeded walk through a hand-placed world (or a simulated run given with --run) to a
ROS 2 MCAP bag, then measures, in this one run:

- ingest --jobs 1 frame rate vs a bare loop that only reads, decodes and detects the same
  frames with the same detector (target >= 0.90);
- ingest --jobs 2 vs --jobs 1 (target >= 1.7 on 2 cores);
- peak RSS of a fresh process ingesting a bag of N and of 4N frames (flat = streaming);
- quality against the truth: detected fraction of markers >= 15 px wide, fully in the image
  and not hidden by a nearer one; median centre-bearing error; median distance error.

Usage: python benchmarks/bench_ingest.py [--frames 400] [--run SIM_RUN_DIR]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from routetools.model.run import Run


def hand_placed_run(n: int, seed: int = 7) -> Run:
    """A seeded random walk (1 cell per tick, smooth turns) among 9 markers."""
    rng = np.random.default_rng(seed)
    landmarks = [{"id": i + 1, "x": float(x), "y": float(y), "radius": 2.0}
                 for i, (x, y) in enumerate([(30, 30), (60, 25), (95, 35), (25, 65), (60, 60),
                                             (95, 70), (35, 100), (65, 95), (100, 105)])]
    world = {"size": [130, 130], "base": {"x": 5, "y": 5, "radius": 2},
             "resource": {"x": 125, "y": 125, "radius": 2}, "landmarks": landmarks,
             "obstacles": [], "animat": {"fov_deg": 120, "range": 60}}
    x, y, yaw = 65.0, 10.0, 0.0
    rows = []
    for tick in range(n):
        rows.append((tick, tick * 100_000_000, (yaw + rng.normal(0, 1.0)) % 360, x, y, yaw))
        yaw = (yaw + rng.normal(0, 4.0)) % 360
        nx, ny = x + math.sin(math.radians(yaw)), y + math.cos(math.radians(yaw))
        if not (5 < nx < 125 and 5 < ny < 125):
            yaw = (yaw + 180) % 360
            nx, ny = x, y
        x, y = nx, ny
    frames = pd.DataFrame(rows, columns=["tick", "t_ns", "compass_deg", "x", "y", "yaw_deg"])
    meta = {"format": "routetools.run", "version": 1, "source": {"kind": "bench"},
            "tick_s": 0.1, "cell_m": 0.1, "world": world}
    sightings = pd.DataFrame({c: pd.Series(dtype=object if c in ("id", "kind") else float)
                              for c in ("tick", "id", "kind", "left_dir_deg", "left_dist",
                                        "center_dir_deg", "center_dist", "right_dir_deg",
                                        "right_dist")}).astype({"tick": "int64"})
    return Run(meta=meta, frames=frames, sightings=sightings)


def bare_loop(bag: Path) -> float:
    """Frames per second of read + deserialise + decode + detect, nothing else."""
    import cv2
    from rosbags.highlevel import AnyReader

    from routetools.ingest import pinhole_camera
    from routetools.ingest.detect import DetectConfig, MarkerDetector
    from routetools.ingest.options import IdFilter, MarkerSizes

    cv2.setNumThreads(1)
    detector = MarkerDetector(DetectConfig("DICT_4X4_50", IdFilter(), MarkerSizes(),
                                           pinhole_camera(640, 480, 120)))._detector
    started = time.perf_counter()
    count = 0
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic == "/camera/image/compressed"]
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            gray = cv2.imdecode(msg.data, cv2.IMREAD_GRAYSCALE)
            detector.detectMarkers(gray)
            count += 1
    return count / (time.perf_counter() - started)


def ingest_rate(bag: Path, jobs: int) -> tuple[float, Run]:
    from routetools.ingest import IngestOptions, ingest_bag

    started = time.perf_counter()
    run = ingest_bag(bag, IngestOptions(jobs=jobs))
    return run.meta["counts"]["frames_read"] / (time.perf_counter() - started), run


def peak_rss_mb(bag: Path) -> float:
    code = ("import resource, sys; from pathlib import Path; "
            "from routetools.ingest import ingest_bag; ingest_bag(Path(sys.argv[1])); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)")
    out = subprocess.run([sys.executable, "-c", code, str(bag)], check=True,
                         capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1])


def quality(truth_run: Run, run: Run) -> dict[str, float]:
    """Compare detections with the world's truth (trigonometry on the true pose)."""
    from routetools.render import frame_views
    from routetools.render.scene import occluded

    world = truth_run.meta["world"]
    cell_m = truth_run.cell_m
    by_tick = {t: g for t, g in run.sightings.groupby("tick")}
    want = found = 0
    dir_err, dist_err = [], []
    frames = truth_run.frames.reset_index(drop=True)
    for i, views in enumerate(frame_views(truth_run)):
        hidden = occluded(views)
        x, y, yaw = frames.loc[i, ["x", "y", "yaw_deg"]]
        seen = by_tick.get(int(frames.loc[i, "tick"]))
        for j, view in enumerate(views):
            if j in hidden or not view.inside or view.width_px < 15:
                continue
            want += 1
            lm = (world["landmarks"][view.landmark_index] if view.kind == "landmark"
                  else world[view.kind])
            dx, dy = (lm["x"] - x) * cell_m, (lm["y"] - y) * cell_m
            h = math.radians(yaw)
            bearing = math.degrees(math.atan2(dx * math.cos(h) - dy * math.sin(h),
                                              dx * math.sin(h) + dy * math.cos(h)))
            dist = math.hypot(lm["x"] - x, lm["y"] - y)
            if seen is None:
                continue
            rows = seen[seen["id"] == (str(view.marker_id) if view.kind == "landmark"
                                       else view.kind)]
            if len(rows) == 0:
                continue
            found += 1
            k = int(np.argmin(np.abs(rows["center_dir_deg"].to_numpy() - bearing)))
            dir_err.append(abs(rows["center_dir_deg"].iloc[k] - bearing))
            dist_err.append(abs(rows["center_dist"].iloc[k] / dist - 1))
    return {"markers": want, "detected": found / want if want else math.nan,
            "dir_med": float(np.median(dir_err)), "dir_p95": float(np.percentile(dir_err, 95)),
            "dist_med": float(np.median(dist_err)),
            "dist_p95": float(np.percentile(dist_err, 95))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=400)
    parser.add_argument("--run", type=Path, help="a simulated run directory to render instead")
    args = parser.parse_args()
    from routetools.render import render_run

    if args.run:
        from routetools.io.rundir import read_run

        source = read_run(args.run)
    else:
        source = hand_placed_run(args.frames)
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "rec.mcap"
        t0 = time.perf_counter()
        render_run(source, bag)
        render_s = time.perf_counter() - t0
        n = len(source.frames)
        bare = bare_loop(bag)
        rate1, run = ingest_rate(bag, 1)
        bare2 = bare_loop(bag)  # again, so neither side is favoured by a warm cache
        rate2, run2 = ingest_rate(bag, 2)
        assert run.sightings.equals(run2.sightings)
        long_source = hand_placed_run(4 * n) if not args.run else None
        rss_short = peak_rss_mb(bag)
        rss_long = math.nan
        if long_source is not None:
            long_bag = Path(tmp) / "long.mcap"
            render_run(long_source, long_bag)
            rss_long = peak_rss_mb(long_bag)
        q = quality(source, run)
    bare_rate = max(bare, bare2)
    rows = [
        ("frames", f"{n} (640x480 PNG, rendered in {render_s:.1f} s)"),
        ("bare read+decode+detect", f"{bare_rate:.0f} frames/s"),
        ("ingest --jobs 1", f"{rate1:.0f} frames/s = {rate1 / bare_rate:.2f} x bare "
                            "(target >= 0.90)"),
        ("ingest --jobs 2", f"{rate2:.0f} frames/s = {rate2 / rate1:.2f} x jobs 1 "
                            "(target >= 1.7)"),
        ("peak RSS", f"{rss_short:.0f} MB at {n} frames, {rss_long:.0f} MB at {4 * n} frames"),
        ("markers >= 15 px detected", f"{q['detected']:.1%} of {q['markers']} "
                                      "(target: all)"),
        ("centre bearing error", f"median {q['dir_med']:.3f} deg, p95 {q['dir_p95']:.3f} deg "
                                 "(target median <= 0.5)"),
        ("distance error", f"median {q['dist_med']:.2%}, p95 {q['dist_p95']:.2%} "
                           "(target median <= 5%)"),
    ]
    print("| measure | result |\n|---|---|")
    for name, value in rows:
        print(f"| {name} | {value} |")
    print(json.dumps({"bare": bare_rate, "jobs1": rate1, "jobs2": rate2, "rss_short": rss_short,
                      "rss_long": rss_long, **q}), file=sys.stderr)


if __name__ == "__main__":
    main()
