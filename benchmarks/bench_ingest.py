"""Ingest throughput against the bare loop a user writes by hand, accuracy, memory, start-up.

Renders a seeded walk through a hand-placed world (or a simulated run given with --run) to a
ROS 2 MCAP bag of 640x480 JPEG frames, then measures, in this one run:

- **throughput**: whole processes, timed from start to exit (start-up, imports, writing the
  run included), in alternating rounds: the bare loop (rosbags ``AnyReader`` -> deserialise
  -> ``cv2.imdecode(GRAYSCALE)`` -> ``ArucoDetector(DetectorParameters())``, every default
  left as it is), ``routetools ingest bag --jobs 1`` and ``--jobs 2``. The ratios are
  bare wall time / ingest wall time (= ingest throughput / bare throughput), medians of the
  per-round ratios (targets: >= 0.9 with one job, >= 1.7 with two). For reference, the
  same loop with OpenCV's own threads off (``cv2.setNumThreads(1)``) runs in the same
  rounds: it shows how much of the baseline's speed comes from OpenCV using every core.
  CPU seconds (user + system, every thread) are printed beside them: they show the work
  done, which the machine's other load changes much less than the wall time. Each round
  also runs two bare loops side by side: their throughput over one loop's is what the
  machine gave two processes at that moment (2.0 on two free cores), the ceiling of ``--jobs 2``;
- **accuracy** against the truth (plain trigonometry on the true pose): recall of the markers
  >= 15 px wide whose quiet zone is wholly in the image and not hidden by a nearer one
  (target >= 99.5 %); centre-bearing error (target median <= 0.1 deg); distance error;
- **peak memory** (max RSS) of ``ingest bag --jobs 1`` on a bag of N/4 and of N frames
  (target: within 15 %);
- **start-up** wall time of ``import routetools``, ``--help``, ``reverse``, ``validate``,
  ``schema`` and ``scene show`` beside ``python -c pass`` (best of --startup-runs,
  alternating; target <= 0.2 s).

Every command runs from cached bytecode, as an installed package does (the environment's
``PYTHONDONTWRITEBYTECODE`` is dropped for them).

Usage: python benchmarks/bench_ingest.py [--frames 2000] [--rounds 5] [--run SIM_RUN_DIR]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from routetools.api import sample_path
from routetools.model.run import Run, empty_sightings

SAMPLE_ROUTE = sample_path("route.json")

BARE_LOOP = """
import sys
from pathlib import Path

import cv2
from rosbags.highlevel import AnyReader

detector = cv2.aruco.ArucoDetector(cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50),
                                   cv2.aruco.DetectorParameters())
found = 0
with AnyReader([Path(sys.argv[1])]) as reader:
    images = [c for c in reader.connections if c.msgtype == "sensor_msgs/msg/CompressedImage"]
    for connection, _, raw in reader.messages(connections=images):
        msg = reader.deserialize(raw, connection.msgtype)
        gray = cv2.imdecode(msg.data, cv2.IMREAD_GRAYSCALE)
        corners, ids, _ = detector.detectMarkers(gray)
        found += len(ids)
print(found)
"""
"""The baseline, verbatim: what a user writes by hand with the libraries' defaults."""

BARE_ONE_THREAD = BARE_LOOP.replace("import cv2\n", "import cv2\ncv2.setNumThreads(1)\n")
"""For reference only: the same loop with OpenCV's own threads off (how much of the
baseline's speed its threads give on this machine)."""

PEAK_RSS = """
import resource, sys
from routetools.cli.main import app
from routetools.api import sample_path
try:
    app(sys.argv[1:])
except SystemExit as end:
    assert not end.code, end.code
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def hand_placed_run(n: int, seed: int = 7) -> Run:
    """A seeded random walk (1 cell per tick, smooth turns) among 9 markers."""
    rng = np.random.default_rng(seed)
    landmarks = [
        {"id": i + 1, "x": float(x), "y": float(y), "radius": 2.0}
        for i, (x, y) in enumerate(
            [
                (30, 30),
                (60, 25),
                (95, 35),
                (25, 65),
                (60, 60),
                (95, 70),
                (35, 100),
                (65, 95),
                (100, 105),
            ]
        )
    ]
    world = {
        "format": "routetools.world",
        "version": 1,
        "name": "bench-ingest",
        "size": [130, 130],
        "base": {"x": 5, "y": 5, "radius": 2},
        "resource": {"x": 125, "y": 125, "radius": 2},
        "landmarks": landmarks,
        "obstacles": [],
        "animat": {"fov_deg": 120, "range": 60},
    }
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
    meta = {
        "format": "routetools.run",
        "version": 1,
        "source": {"kind": "bench"},
        "tick_s": 0.1,
        "cell_m": 0.1,
        "world": world,
    }
    return Run(meta=meta, frames=frames, sightings=empty_sightings())


def timed(args: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds (user + system, its children included) of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def timed_pair(args: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of two copies of one command running side by side."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    procs = [
        subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(2)
    ]
    if any(p.wait() for p in procs):
        raise RuntimeError(f"{args} failed")
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def ingest_args(bag: Path, out: Path, jobs: int) -> list[str]:
    return [
        sys.executable,
        "-m",
        "routetools.cli.main",
        "ingest",
        "bag",
        str(bag),
        "-o",
        str(out),
        "--jobs",
        str(jobs),
        "--force",
        "--quiet",
    ]


def peak_rss_mb(bag: Path, out: Path) -> float:
    """Max RSS of a fresh process running ``ingest bag --jobs 1``."""
    args = ["ingest", "bag", str(bag), "-o", str(out), "--force", "--quiet"]
    done = subprocess.run(
        [sys.executable, "-c", PEAK_RSS, *args], check=True, capture_output=True, text=True
    )
    return float(done.stdout.strip().splitlines()[-1])


def startup(runs: int) -> dict[str, tuple[float, float]]:
    """Best wall and best CPU seconds of each light command and of ``python -c pass``,
    alternating."""
    cli = [sys.executable, "-m", "routetools.cli.main"]
    commands = {
        "python -c pass": [sys.executable, "-c", "pass"],
        "import routetools": [sys.executable, "-c", "import routetools"],
        "--help": [*cli, "--help"],
        "reverse": [*cli, "reverse", str(SAMPLE_ROUTE), "-o", "-"],
        "validate": [*cli, "validate", str(SAMPLE_ROUTE)],
        "schema": [*cli, "schema", "route"],
        "scene show": [*cli, "scene", "show", str(SAMPLE_ROUTE)],
    }
    best = dict.fromkeys(commands, (math.inf, math.inf))
    for _ in range(runs):
        for name, args in commands.items():
            wall, cpu = timed(args)
            best[name] = (min(best[name][0], wall), min(best[name][1], cpu))
    return best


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
            lm = (
                world["landmarks"][view.landmark_index]
                if view.kind == "landmark"
                else world[view.kind]
            )
            dx, dy = (lm["x"] - x) * cell_m, (lm["y"] - y) * cell_m
            h = math.radians(yaw)
            bearing = math.degrees(
                math.atan2(dx * math.cos(h) - dy * math.sin(h), dx * math.sin(h) + dy * math.cos(h))
            )
            dist = math.hypot(lm["x"] - x, lm["y"] - y)
            if seen is None:
                continue
            rows = seen[
                seen["id"] == (str(view.marker_id) if view.kind == "landmark" else view.kind)
            ]
            if len(rows) == 0:
                continue
            found += 1
            k = int(np.argmin(np.abs(rows["center_dir_deg"].to_numpy() - bearing)))
            dir_err.append(abs(rows["center_dir_deg"].iloc[k] - bearing))
            dist_err.append(abs(rows["center_dist"].iloc[k] / dist - 1))
    return {
        "markers": want,
        "recall": found / want if want else math.nan,
        "dir_med": float(np.median(dir_err)),
        "dir_p95": float(np.percentile(dir_err, 95)),
        "dist_med": float(np.median(dist_err)),
        "dist_p95": float(np.percentile(dist_err, 95)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--startup-runs", type=int, default=7)
    parser.add_argument("--run", type=Path, help="a simulated run directory to render instead")
    args = parser.parse_args()
    # every command runs from cached bytecode, as an installed package does (pip compiles
    # it); a PYTHONDONTWRITEBYTECODE environment would have each start compile its sources
    os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
    from routetools.io.rundir import read_run
    from routetools.render import ImageFormat, RenderOptions, render_run

    source = read_run(args.run) if args.run else hand_placed_run(args.frames)
    options = RenderOptions(image_format=ImageFormat.JPEG)
    load_start = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        bag, short_bag = Path(tmp) / "rec.mcap", Path(tmp) / "short.mcap"
        n = len(source.frames)
        short_n = max(1, n // 4)
        render_run(source, bag, options)
        render_run(
            Run(meta=source.meta, frames=source.frames.iloc[:short_n], sightings=source.sightings),
            short_bag,
            options,
        )
        out1, out2 = Path(tmp) / "run1", Path(tmp) / "run2"
        bare = [sys.executable, "-c", BARE_LOOP, str(bag)]
        commands = {
            "bare": bare,
            "bare1": [sys.executable, "-c", BARE_ONE_THREAD, str(bag)],
            "jobs1": ingest_args(bag, out1, 1),
            "jobs2": ingest_args(bag, out2, 2),
        }
        for command in commands.values():  # warm the page cache and the bytecode caches
            timed(command)
        rounds: list[dict[str, float]] = []
        for r in range(args.rounds):
            names = list(commands) if r % 2 == 0 else list(reversed(commands))
            one: dict[str, float] = {}
            for name in names:
                one[name], one[name + "_cpu"] = timed(commands[name])
            one["pair"], one["pair_cpu"] = timed_pair(bare)
            one["load"] = os.getloadavg()[0]
            rounds.append(one)
        run1, run2 = read_run(out1), read_run(out2)
        assert run1.sightings.equals(run2.sightings), "--jobs 2 differs from --jobs 1"
        q = quality(source, run1)
        rss_short = peak_rss_mb(short_bag, Path(tmp) / "rss_short")
        rss_long = peak_rss_mb(bag, Path(tmp) / "rss_long")
        start = startup(args.startup_runs)
    ratios = {
        "jobs1_vs_bare": [r["bare"] / r["jobs1"] for r in rounds],
        "jobs2_vs_bare": [r["bare"] / r["jobs2"] for r in rounds],
        "jobs2_vs_jobs1": [r["jobs1"] / r["jobs2"] for r in rounds],
        "cpu_jobs1_vs_bare": [r["bare_cpu"] / r["jobs1_cpu"] for r in rounds],
        "bare1_vs_bare": [r["bare"] / r["bare1"] for r in rounds],
        "jobs1_vs_bare1": [r["bare1"] / r["jobs1"] for r in rounds],
        "ceiling_vs_bare": [2 * r["bare"] / r["pair"] for r in rounds],
        "jobs2_vs_ceiling": [r["pair"] / (2 * r["jobs2"]) for r in rounds],
    }
    med = {k: float(np.median(v)) for k, v in ratios.items()}
    wall = {k: float(np.median([r[k] for r in rounds])) for k in commands}
    cpu = {k: float(np.median([r[k + "_cpu"] for r in rounds])) for k in commands}
    spread = {k: f"{min(v):.2f}-{max(v):.2f}" for k, v in ratios.items()}
    markers = len(run1.sightings) / max(1, len(run1.frames))
    base = start["python -c pass"][0]
    rows = [
        (
            "recording",
            f"{n} frames, 640x480 JPEG, {markers:.1f} markers detected a frame; "
            f"{args.rounds} alternating rounds; load average {load_start:.1f} at "
            f"start, {min(r['load'] for r in rounds):.1f}-"
            f"{max(r['load'] for r in rounds):.1f} during, {os.cpu_count()} cores",
        ),
        (
            "bare loop (baseline)",
            f"{wall['bare']:.2f} s wall, {cpu['bare']:.2f} s CPU (median of rounds)",
        ),
        (
            "bare loop, OpenCV on one thread (reference)",
            f"{wall['bare1']:.2f} s wall, {cpu['bare1']:.2f} s CPU: "
            f"{med['bare1_vs_bare']:.2f} x bare (rounds {spread['bare1_vs_bare']}): what "
            "OpenCV's own threads give the baseline",
        ),
        (
            "ingest --jobs 1",
            f"{wall['jobs1']:.2f} s wall, {cpu['jobs1']:.2f} s CPU: "
            f"**{med['jobs1_vs_bare']:.2f} x bare** (target >= 0.9; rounds "
            f"{spread['jobs1_vs_bare']}; by CPU time "
            f"{med['cpu_jobs1_vs_bare']:.2f} x; {med['jobs1_vs_bare1']:.2f} x the "
            "one-thread loop)",
        ),
        (
            "ingest --jobs 2",
            f"{wall['jobs2']:.2f} s wall, {cpu['jobs2']:.2f} s CPU: "
            f"**{med['jobs2_vs_bare']:.2f} x bare** (target >= 1.7; rounds "
            f"{spread['jobs2_vs_bare']}), {med['jobs2_vs_jobs1']:.2f} x "
            f"--jobs 1",
        ),
        (
            "2-process ceiling",
            f"two bare loops side by side: {med['ceiling_vs_bare']:.2f} x "
            f"bare (rounds {spread['ceiling_vs_bare']}): what the machine "
            f"gave two processes; --jobs 2 reached "
            f"{med['jobs2_vs_ceiling']:.2f} of it",
        ),
        (
            "markers >= 15 px wholly in view detected",
            f"{q['recall']:.2%} of {q['markers']} (target >= 99.5 %)",
        ),
        (
            "centre bearing error",
            f"median {q['dir_med']:.3f} deg, p95 {q['dir_p95']:.3f} deg (target median <= 0.1)",
        ),
        ("distance error", f"median {q['dist_med']:.2%}, p95 {q['dist_p95']:.2%}"),
        (
            "peak RSS, ingest --jobs 1",
            f"{rss_short:.0f} MB at {short_n} frames, {rss_long:.0f} "
            f"MB at {n} frames ({rss_long / rss_short - 1:+.1%}; "
            "target within 15 %)",
        ),
    ]
    rows += [
        (
            f"start-up `{name}`",
            f"{wall_s:.3f} s wall, {cpu_s:.2f} s CPU ({wall_s - base:+.3f} "
            "s over `python -c pass`; target <= 0.2 s wall)",
        )
        for name, (wall_s, cpu_s) in start.items()
        if name != "python -c pass"
    ]
    rows.append(
        ("start-up `python -c pass`", f"{base:.3f} s wall, {start['python -c pass'][1]:.2f} s CPU")
    )
    print("| measure | result |\n|---|---|")
    for name, value in rows:
        print(f"| {name} | {value} |")
    print(
        json.dumps(
            {
                "rounds": rounds,
                "median_ratios": med,
                "ratios": ratios,
                "quality": q,
                "rss_mb": [rss_short, rss_long],
                "startup_s": start,
                "load_start": load_start,
            }
        ),
        file=sys.stderr,
    )


if __name__ == "__main__":
    main()
