"""Routes built from recordings against what the scout memorised, and reverse scenes replayed.

(a) **Route building.** Simulated runs (the ten sample worlds x 5 runs, and random 200 x 200
    layouts from ``routetools.sim.generate``, one run each) are cut to the scout's leg that
    found the resource, their events are hidden (as in a recording), and ``scene build`` is
    run on them with each ``--segmentation``. Each built route is compared with the scout's
    own ``route.json``: the *ordered agreement* of the reference landmarks (the longest
    common subsequence of the two sequences of reference ids, over the longer length) and
    whether the scene count is within 1 of the scout's.
(b) **Reverse scenes.** The same runs are simulated again with the animat homing by
    ``predicted`` reverse routes (``SimOptions(reverse_method="predicted")``). In both sets
    the scout's direct route is reversed with each ``--method`` as the animat did when its
    return started (the simulator's minimum period, the start tick of the return, the
    animat's speed, view and range) and replayed on that return leg (the pass after the
    find): the share of reverse scenes recognised (base scene not counted), of all of them
    and of those the return leg reached (:func:`reached_scenes`: the reference landmark was
    in the animat's view before it set off for a base it saw; once it sees the base it
    leaves the route, and no method can be recognised where the animat never looked). Then
    the simulator's outcomes per homing method: return rate, full-success rate, share of
    homing ticks spent following the route, reverse scenes matched per homing pass.

Seeds: by default the sample worlds with experiment seed 13 and random layouts 5001-5040.
Tuning (15 December 2026) used the sample worlds with experiment seeds 7, 0 and 11 and
random layouts 2001-2060, 1001-1040 and 3001-3040; issue 22's rules (22 December 2026)
were chosen on the default set (seed 13 / 5001), at noise scale 1 and 0, and measured on
the fresh sets 23 / 8001, 29 / 9001 and 31 / 10001 (docs/scene.md); its second session's
rules (the restart's turn, the glimpse and look rules) on the default set and 23 / 8001,
measured on the fresh sets 37 / 11001, 41 / 12001 and 43 / 13001. The simulator is taken
as it is (profile and settings at their defaults, the robot error model at
``--noise-scale``). Everything is deterministic.

(c) **Hand-laid robot-like runs** (``tests/factories/robot_runs.py``): each segmentation
    against the routes worked out by hand (target: the default exact on every one).

Route building is measured on three views of each run (events hidden every time): the
scout's successful leg (``leg``), the whole run with its ``pass`` column (``whole``, as
``sim run`` writes it: the target, >= 0.90 and within 1 in >= 90%) and the whole run as a
recording shows it (``recording``: no passes, states, positions or true headings).

Run: python benchmarks/bench_route_building.py [--random 40] [--first-seed 5001]
     [--sample-seed 13] [--jobs 2] [--noise-scale 1] [--building-only] [--verbose]
"""

from __future__ import annotations

import argparse
import functools
import multiprocessing
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from routetools.api import sample_path
from routetools.io.worldfile import load_world
from routetools.model import Route, Run
from routetools.model.outcome import RunResult, table1
from routetools.model.world import World
from routetools.replay import ReplayConfig, replay_route, select_frames
from routetools.reverse import (
    ReverseMethod,
    landmark_point,
    method_named,
    reverse_route,
    reverse_sources,
)
from routetools.scene import default_scene_config, landmark_label
from routetools.scene.build import build_route
from routetools.scene.segmentation import DEFAULT_SEGMENTATION, SEGMENTATIONS
from routetools.sim.config import SimOptions
from routetools.sim.experiment import run_seed, run_specs
from routetools.sim.generate import generate_world
from routetools.sim.simulate import simulate
from routetools.sim.usage import PassUsage, UsageSummary, pass_usage

SAMPLES = sample_path("worlds")
TARGET_AGREEMENT = 0.90
TARGET_WITHIN_ONE = 0.90


@dataclass(frozen=True)
class Case:
    """One simulated run, ready for comparison."""

    label: str
    outbound: Run | None  # the scout leg that found the resource, events hidden
    whole: Run | None  # the whole run (every pass), events hidden
    scout: Route | None  # what the scout memorised
    homing: Run | None  # the return leg right after it
    animat: dict[str, float]  # what ``predicted`` needs of the animat (see predicted_options)
    method: str = "mirror"  # how the animat's reverse routes were made
    result: RunResult | None = None
    usage: tuple[PassUsage, ...] = ()


def references(route: Route) -> list[str]:
    """The route's reference landmarks, in order, as id labels."""
    return [landmark_label(scene.reference) for scene in route.scenes]


def ordered_agreement(a: Sequence[str], b: Sequence[str]) -> float:
    """Longest common subsequence of two sequences over the longer length (1 when both are
    empty)."""
    if not a and not b:
        return 1.0
    previous = [0] * (len(b) + 1)
    for x in a:
        current = [0]
        for j, y in enumerate(b):
            current.append(previous[j] + 1 if x == y else max(previous[j + 1], current[j]))
        previous = current
    return previous[-1] / max(len(a), len(b))


def _pass_of(result, kind: str, found: bool) -> int | None:
    starts = {e.payload["pass"]: e.payload["kind"] for e in result.events if e.type == "pass_start"}
    reached = {e.payload["pass"] for e in result.events if e.type == "reached_resource"}
    for number, pass_kind in sorted(starts.items()):
        if pass_kind == kind and (number in reached) == found:
            return number
    return None


def predicted_options(world: World) -> dict[str, float]:
    """The animat's speed (cells per tick), field of view and locator range, as
    ``Predicted`` takes them."""
    animat = world.animat
    return {
        "speed_cells_per_tick": animat.speed_cells_per_tick,
        "fov_deg": animat.fov_deg,
        "range_cells": animat.range_cells,
    }


def simulate_case(
    spec: tuple[str, World, int, float], method: str = "mirror", noise_scale: float = 1.0
) -> Case:
    """Simulate one run and cut out the scout's successful leg and the return after it."""
    label, world, seed, heading = spec
    animat = predicted_options(world)
    options = SimOptions(
        seed=seed, heading_deg=heading, reverse_method=method, noise_scale=noise_scale
    )
    result = simulate(world, options)
    scout_pass = _pass_of(result, "scout", found=True)
    if result.direct is None or scout_pass is None:
        return Case(
            label,
            None,
            None,
            None,
            None,
            animat,
            method,
            result.result_row(),
            tuple(pass_usage(result)),
        )
    run = result.to_run()
    outbound = replace(select_frames(run, pass_number=scout_pass), events=())
    homing = None
    if scout_pass + 1 in set(run.frames["pass"].tolist()):
        homing = select_frames(run, pass_number=scout_pass + 1)
    return Case(
        label,
        outbound,
        replace(run, events=()),
        result.direct,
        homing,
        animat,
        method,
        result.result_row(),
        tuple(pass_usage(result)),
    )


def sample_specs(seed: int) -> list[tuple[str, World, int, float]]:
    """The ten sample worlds x 5 runs in evenly spaced headings (as ``sim experiment``)."""
    worlds = [load_world(path) for path in sorted(SAMPLES.glob("cfg*.yaml"))]
    return [
        (f"{worlds[s.world_index].name}-run{s.run}", worlds[s.world_index], s.seed, s.heading_deg)
        for s in run_specs(len(worlds), 5, seed)
    ]


def random_specs(first: int, count: int) -> list[tuple[str, World, int, float]]:
    """``count`` random layouts from seed ``first`` on, one run each."""
    out = []
    for layout in range(first, first + count):
        world = generate_world(layout)
        out.append((world.name, world, run_seed(layout, 0, 0), (layout * 73.0) % 360.0))
    return out


def simulate_cases(
    specs: list[tuple[str, World, int, float]],
    jobs: int,
    method: str = "mirror",
    noise_scale: float = 1.0,
) -> list[Case]:
    """Every case, in the order of ``specs``, the animat homing by ``method``."""
    one = functools.partial(simulate_case, method=method, noise_scale=noise_scale)
    if jobs <= 1:
        return [one(s) for s in specs]
    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        return pool.map(one, specs, chunksize=1)


@dataclass(frozen=True)
class Agreement:
    """Route building against the scout, over a set of cases."""

    runs: int
    mean_agreement: float
    within_one: int
    rows: tuple[tuple[str, int, int, float], ...]  # label, built, scout scenes, agreement


RECORDING_DROPS = ("pass", "state", "x", "y", "yaw_deg")
"""What a robot's recording does not have of a simulated run's frames."""

RUN_VIEWS = ("leg", "whole", "recording")
"""What route building is given: the scout's successful leg (``leg``), the whole run with
its ``pass`` column (``whole``, as ``sim run`` writes it), or the whole run as a recording
shows it (``recording``: no passes, states, positions or true headings, only the compass
and the sightings)."""


def run_view(case: Case, view: str) -> Run | None:
    """The run of ``case`` that route building is given in ``view`` (:data:`RUN_VIEWS`)."""
    if view == "leg" or case.whole is None:
        return case.outbound
    if view == "whole":
        return case.whole
    frames = case.whole.frames.drop(columns=[c for c in RECORDING_DROPS if c in case.whole.frames])
    return replace(case.whole, frames=frames)


def compare_building(cases: Sequence[Case], segmentation: str, view: str = "leg") -> Agreement:
    """Build every case's route with ``segmentation`` on its ``view`` (:func:`run_view`)
    and compare it with the scout's."""
    config = default_scene_config()
    rows = []
    for case in cases:
        run = run_view(case, view)
        if run is None or case.scout is None:
            continue
        built = build_route(run, config, segmentation=segmentation)
        score = ordered_agreement(references(built), references(case.scout))
        rows.append((case.label, len(built.scenes), len(case.scout.scenes), score))
    within = sum(abs(b - s) <= 1 for _, b, s, _ in rows)
    mean = sum(r[3] for r in rows) / len(rows) if rows else float("nan")
    return Agreement(len(rows), mean, within, tuple(rows))


@dataclass(frozen=True)
class ReverseCount:
    """Reverse scenes (base scene not counted) replayed on return legs."""

    recognised: int
    scenes: int
    reached_recognised: int  # of the scenes the return leg reached (see reached_scenes)
    reached: int
    runs: int


def reached_scenes(case: Case, min_period_ticks: int) -> list[bool]:
    """For each reverse scene (in the reverse route's order, base scene not included): did
    the return leg reach it? Yes when its reference landmark was, at some frame before the
    animat set off for a base it saw (the simulator's ``homing_final`` state), within the
    locator's range and half the field of view of the animat's true position and heading.
    A scene the leg never reached cannot be recognised by any method: once the homing animat
    sees the base it leaves the route for it, and the scenes after that are never needed."""
    assert case.scout is not None and case.homing is not None and case.outbound is not None
    scenes = case.scout.scenes
    frames = case.homing.frames
    final = frames["state"].astype(str).str.startswith("homing_final").cummax()
    before = frames.loc[~final]
    scout = case.outbound.frames.set_index("tick")
    half, reach = case.animat["fov_deg"] / 2, case.animat["range_cells"]
    out = []
    for i in reverse_sources(reverse_route(case.scout, min_period_ticks=min_period_ticks)):
        tick = scenes[i].t_start_tick
        where = (float(scout.at[tick, "x"]), float(scout.at[tick, "y"]))
        place = landmark_point(scenes[i], scenes[i].reference, where)
        if place is None or before.empty:
            out.append(False)
            continue
        dx = place[0] - before["x"].to_numpy()
        dy = place[1] - before["y"].to_numpy()
        bearing = (np.degrees(np.arctan2(dx, dy)) - before["yaw_deg"].to_numpy() + 180) % 360 - 180
        out.append(bool(np.any((np.hypot(dx, dy) <= reach) & (np.abs(bearing) <= half))))
    return out


def compare_reverse(cases: Sequence[Case], method: str) -> ReverseCount:
    """The scout's route reversed with ``method`` as the animat did at the start of its
    return (same minimum period and start tick), replayed on that return leg: reverse scenes
    recognised, of all and of those the leg reached (:func:`reached_scenes`; a recognised
    scene counts as reached); the base scene is not counted."""
    config, replay_config = default_scene_config(), ReplayConfig()
    min_period = SimOptions().control.min_period_ticks
    recognised = total = reached_recognised = reached = runs = 0
    for case in cases:
        if case.scout is None or case.homing is None:
            continue
        back = reverse_route(
            case.scout,
            min_period_ticks=min_period,
            now_tick=int(case.homing.frames["tick"].iloc[0]),
            method=method_named(method, **case.animat),
        )
        result = replay_route(back, case.homing, config, replay_config)
        seen = {r.scene for r in result.recognised}
        for scene, was_reached in enumerate(reached_scenes(case, min_period)):
            total += 1
            recognised += scene in seen
            if was_reached or scene in seen:
                reached += 1
                reached_recognised += scene in seen
        runs += 1
    return ReverseCount(recognised, total, reached_recognised, reached, runs)


def report_building(name: str, cases: Sequence[Case], verbose: bool, views=RUN_VIEWS) -> None:
    print(f"\n{name}: route building vs the scout (events hidden)")
    print("| --segmentation | given | runs | mean ordered agreement | scene count within 1 |")
    print("|---|---|---|---|---|")
    for segmentation in SEGMENTATIONS:
        for view in views if segmentation == DEFAULT_SEGMENTATION else ("leg",):
            result = compare_building(cases, segmentation, view)
            print(
                f"| {segmentation} | {view} | {result.runs} | {result.mean_agreement:.3f} "
                f"| {result.within_one}/{result.runs} ({result.within_one / result.runs:.0%}) |"
            )
            if verbose:
                for label, built, scout, score in result.rows:
                    if score < 1 or abs(built - scout) > 1:
                        print(f"    {label}: built {built}, scout {scout}, agreement {score:.2f}")


def report_robot_runs() -> None:
    """The hand-laid robot-like runs (``tests/factories/robot_runs.py``): the default
    segmentation against the hand-worked routes (target: every one exact)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.factories.robot_runs import ROBOT_RUNS

    config = default_scene_config()
    print("\nhand-laid robot-like runs (no events, passes or positions; a noisy compass)")
    print("| run | what | --segmentation | hand-worked route | built | exact |")
    print("|---|---|---|---|---|---|")
    exact = {segmentation: 0 for segmentation in SEGMENTATIONS}
    for make in ROBOT_RUNS:
        robot = make()
        want = " ".join(f"{label} {side}" for label, side in robot.expected)
        for segmentation in SEGMENTATIONS:
            built = build_route(robot.run, config, segmentation=segmentation)
            got = tuple(
                (landmark_label(s.reference), s.reference.bypass.value) for s in built.scenes
            )
            exact[segmentation] += got == robot.expected
            if segmentation == DEFAULT_SEGMENTATION or got != robot.expected:
                shown = " ".join(f"{label} {side}" for label, side in got)
                print(
                    f"| {robot.name} | {robot.what} | {segmentation} | {want} | {shown} "
                    f"| {'yes' if got == robot.expected else 'no'} |"
                )
    print(
        "exact: "
        + ", ".join(f"{seg} {n}/{len(ROBOT_RUNS)}" for seg, n in exact.items())
        + f" (target: {DEFAULT_SEGMENTATION} {len(ROBOT_RUNS)}/{len(ROBOT_RUNS)})"
    )


def report_reverse(by_method: dict[str, list[Case]]) -> None:
    print(
        "\nreverse scenes recognised, replayed on the return leg after the find "
        "(base scene not counted)"
    )
    print(
        "| animat homed by | route replayed | runs | reverse scenes recognised "
        "| of the scenes the return leg reached |"
    )
    print("|---|---|---|---|---|")
    for homed, cases in by_method.items():
        for method in ReverseMethod:
            n = compare_reverse(cases, method)
            print(
                f"| {homed} | {method} | {n.runs} | {n.recognised}/{n.scenes} "
                f"({n.recognised / max(n.scenes, 1):.1%}) | {n.reached_recognised}/{n.reached} "
                f"({n.reached_recognised / max(n.reached, 1):.1%}) |"
            )
    print("\nthe simulator homing by each method (all runs)")
    print(
        "| homed by | runs | return rate | full success | homing ticks on the route "
        "| reverse scenes matched per homing pass |"
    )
    print("|---|---|---|---|---|---|")
    for homed, cases in by_method.items():
        table = table1([c.result for c in cases if c.result is not None])
        summary = UsageSummary()
        for case in cases:
            summary.add(case.usage)
        d = summary.document()
        rr, fs = table.return_rate, table.full_success_rate
        print(
            f"| {homed} | {len(cases)} | {rr.value:.1%} ({rr.successes}/{rr.total}) "
            f"| {fs.value:.1%} ({fs.successes}/{fs.total}) "
            f"| {d['homing_tick_share']['route']:.0%} "
            f"| {d['homing_matches_per_pass']:.1f} of {d['homing_route_scenes_per_pass']:.1f} |"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--random", type=int, default=40, help="random layouts")
    parser.add_argument("--first-seed", type=int, default=5001, help="first layout seed")
    parser.add_argument(
        "--sample-seed", type=int, default=13, help="experiment seed of the sample-world runs"
    )
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument(
        "--noise-scale", type=float, default=1.0, help="the robot error model's K (0: ideal)"
    )
    parser.add_argument(
        "--building-only", action="store_true", help="route building only, no reverse scenes"
    )
    parser.add_argument("--verbose", action="store_true", help="list every disagreeing run")
    args = parser.parse_args()

    report_robot_runs()
    start = time.perf_counter()
    k = args.noise_scale
    samples = simulate_cases(sample_specs(args.sample_seed), args.jobs, noise_scale=k)
    randoms = simulate_cases(random_specs(args.first_seed, args.random), args.jobs, noise_scale=k)
    print(
        f"simulated {len(samples) + len(randoms)} runs in {time.perf_counter() - start:.0f} s; "
        f"targets: mean agreement >= {TARGET_AGREEMENT}, within 1 in >= {TARGET_WITHIN_ONE:.0%}"
    )
    sample_name = f"sample worlds x 5 runs (experiment seed {args.sample_seed})"
    random_name = (
        f"{args.random} random layouts (seeds {args.first_seed}-"
        f"{args.first_seed + args.random - 1})"
    )
    for name, cases in (
        (sample_name, samples),
        (random_name, randoms),
        ("all", [*samples, *randoms]),
    ):
        report_building(name, cases, args.verbose)
    if args.building_only:
        return
    start = time.perf_counter()
    predicted = [
        *simulate_cases(sample_specs(args.sample_seed), args.jobs, "predicted", k),
        *simulate_cases(random_specs(args.first_seed, args.random), args.jobs, "predicted", k),
    ]
    print(
        f"\nsimulated the same {len(predicted)} runs homing by predicted reverse routes in "
        f"{time.perf_counter() - start:.0f} s"
    )
    report_reverse({"mirror": [*samples, *randoms], "predicted": predicted})


if __name__ == "__main__":
    main()
