"""Scaling out: the cost of a run, a replay and a bag, the local pool against a Dask cluster
on this machine, the overhead of a task, and what the issue's grids would take on N workers.

Everything is timed in one run of this script, in rounds that interleave the executors; the
machine is shared, so absolute times drift: each figure is the least of its rounds (the
least disturbed one), and the load average is printed:

(a) the bare baseline: the tasks called one after the other in this process, with no
    executor (``simulate`` per run, ``replay_observations`` per replay, ``ingest_bag`` per
    bag);
(b) the 2-process ceiling: two bare loops in two processes at the same time, i.e. what
    the machine gives two processes now (less than 2 x when other work runs on it);
(c) the same tasks through :mod:`routetools.executor`: the local pool with 1 and 2
    processes, and a ``LocalCluster`` (real Dask scheduler and worker processes over TCP on
    127.0.0.1) with 1 and 2 one-thread workers; the cluster's start-up is timed apart;
(d) the overhead of one batch with no work in it (a no-op task), on the local pool and on
    the cluster, from which the smallest batch that keeps the overhead under 10 % of the work
    follows;
(e) the projection: wall time of the issue's grids on N workers, from (a), (c) and (d).

Usage: python benchmarks/bench_scale.py [--rounds 2] [--sim-ticks 20000] [--frames 200]
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.cli.main import app
from routetools.executor import DaskExecutor, Executor, LocalExecutor, run_ordered

WORLDS = sample_path("worlds")
LOAD = [f"{os.getloadavg()[0]:.1f}"]


def _noop(context: None, task: int) -> int:
    return task


def _warm() -> None:
    """What a worker imports when it first runs each kind of task (timed apart)."""
    import cv2  # noqa: F401

    import routetools.ingest.batch
    import routetools.ingest.core
    import routetools.io.rundir
    import routetools.replay.sweep
    import routetools.sim.experiment  # noqa: F401


def invoke(args: list[object]) -> None:
    result = CliRunner().invoke(app, [str(a) for a in args])
    if result.exit_code != 0:
        raise SystemExit(result.output)


def timed(func: Callable[[], Any]) -> float:
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


class Workload:
    """One kind of task: its list, its function, and the bare loop over it."""

    def __init__(
        self,
        name: str,
        fn: Callable[[Any, Any], Any],
        context: Any,
        tasks: list[Any],
        min_batch: int,
        same: Callable[[Any], Any] = lambda result: result,
    ) -> None:
        self.name, self.fn, self.context, self.tasks = name, fn, context, tasks
        self.min_batch, self.same = min_batch, same
        self.reference: list[Any] | None = None

    @staticmethod
    def cold() -> None:
        """Empty this process's cache of runs read: the pool's forks would inherit it warm,
        while a new cluster's workers start cold."""
        from routetools.replay.sweep import _observations

        _observations.cache_clear()

    def bare(self) -> float:
        self.cold()

        def loop() -> None:
            self.reference = [self.same(self.fn(self.context, t)) for t in self.tasks]

        return timed(loop)

    def side_by_side(self) -> float:
        """Wall time of two processes doing the bare loop at the same time."""
        import multiprocessing

        context = multiprocessing.get_context("fork")
        start = time.perf_counter()
        workers = [context.Process(target=self.bare) for _ in range(2)]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
        return time.perf_counter() - start

    def on(self, executor: Executor) -> float:
        self.cold()

        def run() -> None:
            results, _ = run_ordered(executor, self.fn, self.context, self.tasks, self.min_batch)
            assert [self.same(r) for r in results] == self.reference, self.name

        return timed(run)


def workloads(root: Path, ticks: int, frames: int) -> list[Workload]:
    from routetools.ingest.batch import _ingest_task
    from routetools.ingest.options import IngestOptions
    from routetools.io.worldfile import load_world
    from routetools.replay import ReplayConfig
    from routetools.replay.sweep import MIN_REPLAYS_PER_BATCH, FrameWindow, _run_task, _Task
    from routetools.scene import default_scene_config
    from routetools.sim.config import SimOptions
    from routetools.sim.experiment import _Context, _simulate_task, run_specs

    # runs: the ten sample worlds, one run each, the paper's 20000 ticks
    worlds = tuple(load_world(p) for p in sorted(WORLDS.glob("cfg*.yaml")))
    context = _Context(
        worlds,
        (None,) * len(worlds),
        SimOptions(ticks=ticks, record=False),
        False,
        (("paper", "none"),),
    )
    sims = [(0, spec) for spec in run_specs(len(worlds), 1, 0)]
    # replays: a route over three recorded runs of its world (3000 ticks each), 8 settings
    runs = []
    for seed, heading in ((0, 0), (4, 120), (2, 0)):
        out = root / f"run{seed}"
        invoke(
            [
                "sim",
                "run",
                WORLDS / "cfg03_straight.yaml",
                "-o",
                out,
                "--ticks",
                3000,
                "--seed",
                seed,
                "--heading",
                heading,
                "-q",
            ]
        )
        runs.append(out)
    from dataclasses import replace

    from routetools.io.routefile import load_route

    route = load_route(runs[0] / "route.json")
    scene = default_scene_config()
    replays = [
        _Task(
            route,
            str(r),
            str(r),
            FrameWindow(),
            replace(scene, match_threshold=t),
            ReplayConfig(),
            (str(t),),
        )
        for t in (0.4, 0.5, 0.6, 0.65, 0.7, 0.8, 0.9, 0.95)
        for r in runs
    ]
    # bags: one rendered recording of `frames` 640 x 480 frames, ingested as four inputs
    invoke(
        ["sim", "run", WORLDS / "cfg03_straight.yaml", "-o", root / "walk", "--ticks", frames, "-q"]
    )
    invoke(["sim", "render", root / "walk", "-o", root / "walk.mcap", "-q"])
    bags = []
    for n in range(4):
        (root / f"bag{n}.mcap").symlink_to(root / "walk.mcap")
        bags.append(str(root / f"bag{n}.mcap"))
    return [
        Workload("sim run", _simulate_task, context, sims, 1),
        Workload("replay", _run_task, None, replays, MIN_REPLAYS_PER_BATCH),
        # the run's meta (with its counts), not the seconds it took
        Workload(
            "ingest bag", _ingest_task, IngestOptions(), bags, 1, same=lambda result: result[0].meta
        ),
    ]


def batch_overhead(executor: Executor, count: int = 200) -> float:
    """Seconds per batch of one no-op task (``count`` batches in flight at once)."""
    if isinstance(executor, DaskExecutor):
        from routetools.executor import _dask_batch

        client = executor.client
        shared = client.submit(lambda: None, pure=False)
        start = time.perf_counter()
        futures = [client.submit(_dask_batch, _noop, shared, [i], pure=False) for i in range(count)]
        client.gather(futures)
        return (time.perf_counter() - start) / count
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from routetools.executor import _local_batch, _set_context

    with ProcessPoolExecutor(
        executor.slots,
        mp_context=multiprocessing.get_context("fork"),
        initializer=_set_context,
        initargs=(None,),
    ) as pool:
        list(pool.map(_noop, [None] * executor.slots, range(executor.slots)))  # started
        start = time.perf_counter()
        futures = [pool.submit(_local_batch, _noop, [i]) for i in range(count)]
        [f.result() for f in futures]
        return (time.perf_counter() - start) / count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--sim-ticks", type=int, default=20000)
    parser.add_argument("--frames", type=int, default=200)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        loads = workloads(Path(tmp), args.sim_ticks, args.frames)
        times: dict[tuple[str, str], list[float]] = {}
        startup: dict[str, list[float]] = {}
        overhead: dict[str, list[float]] = {}
        for _ in range(args.rounds):
            for load in loads:
                times.setdefault((load.name, "bare"), []).append(load.bare())
                # what the machine gives two processes now: two bare loops at once
                times.setdefault((load.name, "ceiling"), []).append(load.side_by_side() / 2)
            for jobs in (1, 2):
                with LocalExecutor(jobs) as local:
                    for load in loads:
                        times.setdefault((load.name, f"pool {jobs}"), []).append(load.on(local))
                    if jobs == 2:
                        overhead.setdefault("pool 2", []).append(batch_overhead(local))
                start = time.perf_counter()
                with DaskExecutor("local", jobs) as cluster:
                    startup.setdefault(f"start {jobs}", []).append(time.perf_counter() - start)
                    startup.setdefault(f"imports {jobs}", []).append(
                        timed(lambda c=cluster: c.client.run(_warm))
                    )
                    for load in loads:
                        times.setdefault((load.name, f"dask {jobs}"), []).append(load.on(cluster))
                    if jobs == 2:
                        overhead.setdefault("dask 2", []).append(batch_overhead(cluster))
    report(args, loads, times, startup, overhead)


def report(
    args: Any,
    loads: list[Workload],
    times: dict[tuple[str, str], list[float]],
    startup: dict[str, list[float]],
    overhead: dict[str, list[float]],
) -> None:
    """Print the tables of docs/scale.md."""
    med = min  # the least disturbed of the rounds: the machine is shared

    def ratio(name: str, top: str, bottom: str) -> float:
        """time(top) / time(bottom), each the least of its rounds."""
        return med(times[(name, top)]) / med(times[(name, bottom)])

    print(
        f"best of {args.rounds} rounds; speed-ups are bare-loop time / time (the ceiling: "
        "twice the work of the bare loop in two processes at once); load average "
        f"{LOAD[0]} before, {os.getloadavg()[0]:.1f} after\n"
    )
    print(
        "| tasks | bare loop | per task | 2-process ceiling | pool 1 | pool 2 | dask 1 "
        "| dask 2 | dask 1 -> 2 workers | overhead per task, dask 1 - pool 1 |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    costs, efficiency = {}, {}
    for load in loads:
        n = len(load.tasks)
        bare = med(times[(load.name, "bare")])
        costs[load.name] = bare / n
        efficiency[load.name] = ratio(load.name, "dask 1", "dask 2") / 2
        speed = {
            k: 1 / ratio(load.name, k, "bare")
            for k in ("ceiling", "pool 1", "pool 2", "dask 1", "dask 2")
        }
        extra = (med(times[(load.name, "dask 1")]) - med(times[(load.name, "pool 1")])) / n
        print(
            f"| {n} x {load.name} | {bare:.2f} s | {bare / n * 1e3:.0f} ms "
            + " ".join(f"| {speed[k]:.2f} x" for k in speed)
            + f" | {2 * efficiency[load.name]:.2f} x | {extra * 1e3:+.0f} ms "
            f"({extra / (bare / n):+.1%}) |"
        )
    print(
        f"\nLocalCluster start-up and connect: {med(startup['start 1']):.1f} s (1 worker), "
        f"{med(startup['start 2']):.1f} s (2 workers); first imports on the workers "
        f"{med(startup['imports 2']):.1f} s"
    )
    print("\n| batch of one no-op task, 200 in flight | seconds per batch |")
    print("|---|---|")
    for name, values in overhead.items():
        print(f"| {name} | {med(values) * 1e3:.2f} ms |")
    per_batch = med(overhead["dask 2"])
    print("\nsmallest batch for < 10 % overhead on the cluster, per-batch overhead / (0.1 x task):")
    for name, per in costs.items():
        print(
            f"  {name}: {per * 1e3:.1f} ms a task -> "
            f"{max(1, math.ceil(per_batch / (0.1 * per)))} a batch"
        )
    print(
        "\nprojected wall time on N one-core workers: tasks x bare cost per task "
        "/ (N x the 2-worker efficiency), plus the per-batch overhead at batch sizes of "
        "batch_sizes()"
    )
    grids = (
        ("ablation grid, 4,800 runs", 4800, "sim run", 1),
        ("sweep, 156,250 replays", 156_250, "replay", 8),
        ("500 bags", 500, "ingest bag", 1),
    )
    print("| grid | core-hours (bare) | 2-worker efficiency | 1 worker | 8 | 32 | 128 |")
    print("|---|---|---|---|---|---|---|")
    from routetools.executor import batch_sizes

    for name, count, kind, min_batch in grids:
        eff = efficiency[kind]
        cells = []
        for workers in (1, 8, 32, 128):
            batches = len(batch_sizes(count, workers, min_batch))
            seconds = (count * costs[kind] + batches * per_batch) / (
                workers * (eff if workers > 1 else 1.0)
            )
            cells.append(f"{seconds / 3600:.2f} h")
        print(f"| {name} | {count * costs[kind] / 3600:.2f} | {eff:.2f} | {' | '.join(cells)} |")


if __name__ == "__main__":
    main()
