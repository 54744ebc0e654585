"""Replay speed, as ratios against a bare baseline measured in the same run.

A simulated run of a sample world (4 passes) is replayed with its own direct route (on the
forager leg) and its reverse route (on the homing legs). The bare baseline does, for every
tick, only what any scene-matching replay has to do: group the tick's objects into
landmarks and match them once against the memorised scene. The replay also matches the
next scene, keeps the timeline and applies the loss and goal rules; its cost is printed as
a multiple of the baseline, with ticks per second. ``prepare_observations`` (splitting the
sightings by frame, once per run) is compared with a pandas ``groupby`` that only counts rows.

Usage: python benchmarks/bench_replay.py [--world cfg09_long_diagonal] [--seed 0] [--rounds 5]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.cli.main import app
from routetools.io.routefile import load_route
from routetools.io.rundir import read_run
from routetools.replay import ReplayConfig, prepare_observations, replay_observations
from routetools.scene import default_scene_config, group_landmarks, match_scene

WORLDS = sample_path("worlds")


def best(func, rounds: int) -> float:
    """Least wall time of ``rounds`` calls (the least disturbed one on a noisy machine)."""
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="cfg09_long_diagonal")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        result = CliRunner().invoke(
            app,
            [
                "sim",
                "run",
                str(WORLDS / f"{args.world}.yaml"),
                "-o",
                str(run_dir),
                "--seed",
                str(args.seed),
                "--quiet",
            ],
        )
        if result.exit_code != 0:
            raise SystemExit(result.output)
        run = read_run(run_dir)
        direct = load_route(run_dir / "route.json")
        back = load_route(run_dir / "back.json")

    scene_config = default_scene_config()
    config = ReplayConfig()
    observations = prepare_observations(run)
    ticks = len(observations.ticks)

    def baseline(route, count: int) -> None:
        scene = route.scenes[0]
        for objects, compass in zip(
            observations.objects[:count], observations.compass_deg[:count], strict=True
        ):
            match_scene(
                scene, group_landmarks(objects, scene_config), compass, scene_config, explain=False
            )

    def groupby() -> None:
        run.sightings.groupby("tick").size()

    print(
        f"{args.world} seed {args.seed}: {ticks} ticks, {len(run.sightings)} sightings; "
        f"best of {args.rounds} rounds"
    )
    print("| measure | time | x baseline | ticks/s |")
    print("|---|---|---|---|")
    for name, route in (("direct route", direct), ("reverse route", back)):
        # a replay ends at its goal: the baseline covers the same ticks
        count = len(replay_observations(route, observations, scene_config, config).timeline)
        bare = best(lambda route=route, count=count: baseline(route, count), args.rounds)
        full = best(
            lambda route=route: replay_observations(
                route, observations, scene_config, config, explain=False
            ),
            args.rounds,
        )
        explained = best(
            lambda route=route: replay_observations(
                route, observations, scene_config, config, explain=True
            ),
            args.rounds,
        )
        print(
            f"| bare group + match, {name} ({count} ticks) | {bare * 1e3:.0f} ms | 1.00 "
            f"| {count / bare:,.0f} |"
        )
        print(f"| replay, {name} | {full * 1e3:.0f} ms | {full / bare:.2f} | {count / full:,.0f} |")
        print(
            f"| replay --explain, {name} | {explained * 1e3:.0f} ms | {explained / bare:.2f} "
            f"| {count / explained:,.0f} |"
        )
    bare = best(groupby, args.rounds)
    prep = best(lambda: prepare_observations(run), args.rounds)
    print(f"| pandas groupby count | {bare * 1e3:.1f} ms | 1.00 | |")
    print(f"| prepare_observations | {prep * 1e3:.1f} ms | {prep / bare:.1f} | |")


if __name__ == "__main__":
    main()
