"""Ingest throughput, memory and accuracy on rendered recordings.

Renders a seeded walk through a hand-placed world (or a simulated run given with --run) to a
ROS 2 MCAP bag, then measures, in this one run:

- ingest --jobs 1 frame rate vs a bare loop that only reads, decodes and detects the same
  frames with the same detector (target >= 0.90);
- ingest --jobs 2 vs --jobs 1 (target >= 1.7 on 2 cores);
- the pool start-up cost on its own (a fresh process: forkserver, preloads, workers up) and
  whole ingests in fresh processes, as a user's command sees them;
- the machine's own 2-process ceiling now: two bare loops side by side vs one (on a shared
  machine other work takes cores, and no --jobs 2 can beat this ceiling);
- peak RSS of a fresh process ingesting a bag of N/4 and of N frames (flat = streaming);
- quality against the truth: detected fraction of markers >= 15 px wide, fully in the image
  and not hidden by a nearer one; median centre-bearing error; median distance error.

Rates are steady-state rates: frames after the first quarter divided by the time they took
(so pool start-up, measured separately, is not in them). A round measures bare, --jobs 1,
--jobs 2 and the ceiling one after the other; --rounds rounds are run and the quietest one
(highest ceiling) is reported, with the medians of the per-round ratios beside it and every
round in the JSON line on stderr. On a machine whose kernel groups CPU time by session
(``/proc/sys/kernel/sched_autogroup_enabled``), a busy other session leaves this one about
one core however many processes it runs: the ceiling shows that.

Usage: python benchmarks/bench_ingest.py [--frames 1200] [--rounds 5] [--run SIM_RUN_DIR]
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import os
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


class Clock:
    """Time stamps of every result, for steady-state rates and the time to the first one."""

    def __init__(self) -> None:
        self.started = time.perf_counter()
        self.stamps: list[float] = []

    def tick(self, *_: object) -> None:
        self.stamps.append(time.perf_counter())

    def steady(self) -> float:
        """Frames per second after the first quarter of the frames."""
        k = len(self.stamps)
        q = k // 4
        return (k - 1 - q) / (self.stamps[-1] - self.stamps[q])

    def first_s(self) -> float:
        return self.stamps[0] - self.started


def bare_loop(bag: Path) -> Clock:
    """Read + deserialise + decode + detect, nothing else (one OpenCV thread)."""
    import cv2
    from rosbags.highlevel import AnyReader

    from routetools.ingest import pinhole_camera
    from routetools.ingest.detect import DetectConfig, MarkerDetector
    from routetools.ingest.options import IdFilter, MarkerSizes

    cv2.setNumThreads(1)
    detector = MarkerDetector(DetectConfig("DICT_4X4_50", IdFilter(), MarkerSizes(),
                                           pinhole_camera(640, 480, 120)))
    clock = Clock()
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic == "/camera/image/compressed"]
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            gray = cv2.imdecode(msg.data, cv2.IMREAD_GRAYSCALE)
            detector.detect_markers(gray)  # OpenCV's detection, as ingest pads it
            clock.tick()
    return clock


def _bare_worker(bag: str, out: object) -> None:
    out.put(bare_loop(Path(bag)).steady())  # type: ignore[attr-defined]


def ceiling(bag: Path) -> float:
    """Frames per second of two bare loops running side by side (separate processes)."""
    context = multiprocessing.get_context("fork")
    out = context.Queue()
    procs = [context.Process(target=_bare_worker, args=(str(bag), out)) for _ in range(2)]
    for p in procs:
        p.start()
    rates = [out.get() for _ in procs]
    for p in procs:
        p.join()
    return float(sum(rates))


def ingest_clock(bag: Path, jobs: int) -> tuple[Clock, Run]:
    from routetools.ingest import IngestOptions, ingest_bag

    clock = Clock()
    run = ingest_bag(bag, IngestOptions(jobs=jobs), progress=clock.tick)
    return clock, run


def fresh(code: str, *args: str) -> str:
    """Run ``code`` in a fresh interpreter; its last line of output."""
    out = subprocess.run([sys.executable, "-c", code, *args], check=True,
                         capture_output=True, text=True)
    return out.stdout.strip().splitlines()[-1]


def pool_startup_s() -> float:
    """Seconds until two workers are up, in a fresh process (forkserver start included)."""
    code = ("import time; t = time.perf_counter(); "
            "from routetools.ingest.frames import _BackgroundPool; p = _BackgroundPool(2); "
            "p.wait(); print(time.perf_counter() - t); p.close()")
    return float(fresh(code))


def fresh_ingest_s(bag: Path, jobs: int) -> float:
    """Wall seconds of a whole ingest in a fresh process, as a user's command runs it."""
    code = ("import sys, time; from pathlib import Path; "
            "from routetools.ingest import IngestOptions, ingest_bag; t = time.perf_counter(); "
            "ingest_bag(Path(sys.argv[1]), IngestOptions(jobs=int(sys.argv[2]))); "
            "print(time.perf_counter() - t)")
    return float(fresh(code, str(bag), str(jobs)))


def peak_rss_mb(bag: Path) -> float:
    code = ("import resource, sys; from pathlib import Path; "
            "from routetools.ingest import ingest_bag; ingest_bag(Path(sys.argv[1])); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)")
    return float(fresh(code, str(bag)))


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
    parser.add_argument("--frames", type=int, default=1200)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--run", type=Path, help="a simulated run directory to render instead")
    args = parser.parse_args()
    from routetools.render import render_run

    if args.run:
        from routetools.io.rundir import read_run

        source = read_run(args.run)
    else:
        source = hand_placed_run(args.frames)
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "rec.mcap"
        t0 = time.perf_counter()
        render_run(source, bag)
        render_s = time.perf_counter() - t0
        n = len(source.frames)
        short_bag = Path(tmp) / "short.mcap"
        short_n = max(1, n // 4)
        render_run(Run(meta=source.meta, frames=source.frames.iloc[:short_n],
                       sightings=source.sightings), short_bag)
        ingest_clock(short_bag, 2)  # warm the page cache and this process's forkserver
        rounds: list[dict[str, float]] = []
        run = run2 = None
        for _ in range(args.rounds):
            one: dict[str, float] = {"bare": bare_loop(bag).steady()}
            clock1, run = ingest_clock(bag, 1)
            one["jobs1"] = clock1.steady()
            clock2, run2 = ingest_clock(bag, 2)
            one["jobs2"] = clock2.steady()
            one["ceiling"] = ceiling(bag)
            one["load"] = os.getloadavg()[0]
            rounds.append(one)
        assert run is not None and run2 is not None
        assert run.sightings.equals(run2.sightings)
        startup = min(pool_startup_s() for _ in range(3))
        whole = {(name, jobs): min(fresh_ingest_s(b, jobs) for _ in range(2))
                 for name, b in (("short", short_bag), ("long", bag)) for jobs in (1, 2)}
        rss_short = peak_rss_mb(short_bag)
        rss_long = peak_rss_mb(bag)
        q = quality(source, run)
    # the quietest round: the one where two processes side by side got the most done
    best = max(rounds, key=lambda r: r["ceiling"] / r["bare"])
    ratios = {
        "jobs1_vs_bare": [r["jobs1"] / r["bare"] for r in rounds],
        "jobs2_vs_jobs1": [r["jobs2"] / r["jobs1"] for r in rounds],
        "ceiling_vs_bare": [r["ceiling"] / r["bare"] for r in rounds],
        "jobs2_vs_ceiling": [r["jobs2"] / r["ceiling"] for r in rounds],
    }
    med = {k: float(np.median(v)) for k, v in ratios.items()}
    bare_rate, rate1, rate2, cap = best["bare"], best["jobs1"], best["jobs2"], best["ceiling"]
    rows = [
        ("frames", f"{n} (640x480 PNG, rendered in {render_s:.1f} s); quietest of "
                   f"{args.rounds} rounds shown (load average {best['load']:.1f} on "
                   f"{os.cpu_count()} cores; {load:.1f} at start)"),
        ("bare read+decode+detect", f"{bare_rate:.0f} frames/s"),
        ("ingest --jobs 1", f"{rate1:.0f} frames/s = {rate1 / bare_rate:.2f} x bare "
                            f"(target >= 0.90; median of rounds {med['jobs1_vs_bare']:.2f})"),
        ("ingest --jobs 2", f"{rate2:.0f} frames/s = {rate2 / rate1:.2f} x jobs 1 "
                            f"(target >= 1.7; median {med['jobs2_vs_jobs1']:.2f})"),
        ("2-process ceiling", f"{cap:.0f} frames/s = {cap / bare_rate:.2f} x bare "
                              f"(two bare loops side by side; median "
                              f"{med['ceiling_vs_bare']:.2f})"),
        ("--jobs 2 against the ceiling", f"{rate2 / cap:.2f} (median "
                                         f"{med['jobs2_vs_ceiling']:.2f})"),
        ("pool start-up (fresh process)", f"{startup:.2f} s until 2 workers are up (frames "
                                          "are detected in-process meanwhile)"),
        ("whole ingest, fresh process", f"{short_n} frames: {whole['short', 1]:.2f} s "
                                        f"(jobs 1) / {whole['short', 2]:.2f} s (jobs 2); {n} "
                                        f"frames: {whole['long', 1]:.2f} s / "
                                        f"{whole['long', 2]:.2f} s"),
        ("peak RSS", f"{rss_short:.0f} MB at {short_n} frames, {rss_long:.0f} MB at {n} "
                     "frames"),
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
    print(json.dumps({"quietest": best, "median_ratios": med, "ratios": ratios,
                      "rounds": rounds, "startup_s": startup,
                      "whole_s": {f"{k[0]}_jobs{k[1]}": v for k, v in whole.items()},
                      "rss_short": rss_short, "rss_long": rss_long, "load": load, **q}),
          file=sys.stderr)


if __name__ == "__main__":
    main()
