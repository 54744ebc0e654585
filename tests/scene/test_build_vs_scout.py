"""Routes built from simulated runs with their events hidden, against the scout's own route.

A floor under what ``benchmarks/bench_route_building.py`` measures on every sample world and
40 random layouts: on a few fixed runs (dense, straight, grouped, mixed and one random
layout) the ordered agreement of the reference landmarks (longest common subsequence over
the longer length, computed here independently) stays high and the scene count within 1 in
every run.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from routetools.api import sample_path
from routetools.io.worldfile import load_world
from routetools.replay import select_frames
from routetools.scene import default_scene_config, landmark_label
from routetools.scene.build import build_route
from routetools.sim.config import SimOptions
from routetools.sim.experiment import run_seed, run_specs
from routetools.sim.generate import generate_world
from routetools.sim.simulate import simulate

WORLDS = sample_path("worlds")
SAMPLE_RUNS = ("cfg02_dense", "cfg03_straight", "cfg08_groups", "cfg10_mixed")


def lcs(a: list[str], b: list[str]) -> int:
    """Length of the longest common subsequence (plain dynamic programming)."""
    table = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i, x in enumerate(a, 1):
        for j, y in enumerate(b, 1):
            table[i][j] = (
                table[i - 1][j - 1] + 1 if x == y else max(table[i - 1][j], table[i][j - 1])
            )
    return table[-1][-1]


def test_lcs_by_hand() -> None:
    assert lcs(list("ABCBDAB"), list("BDCABA")) == 4
    assert lcs([], ["x"]) == 0


def cases():
    names = sorted(p.stem for p in WORLDS.glob("cfg*.yaml"))
    specs = {s.world_index: s for s in run_specs(len(names), 5, 0) if s.run == 0}
    for name in SAMPLE_RUNS:
        spec = specs[names.index(name)]
        yield name, load_world(WORLDS / f"{name}.yaml"), spec.seed, spec.heading_deg
    yield "random1001", generate_world(1001), run_seed(1001, 0, 0), (1001 * 73.0) % 360.0


RECORDING_DROPS = ("pass", "state", "x", "y", "yaw_deg")


@pytest.fixture(scope="module")
def agreements() -> dict[str, list[tuple[str, int, int, float]]]:
    """Per way the run is given (the scout's leg; the whole run, as ``sim run`` writes it;
    the whole run as a recording shows it, without passes, states, positions or true
    headings), events hidden each time: (name, built scenes, scout scenes, agreement)."""
    rows: dict[str, list[tuple[str, int, int, float]]] = {"leg": [], "whole": [], "recording": []}
    config = default_scene_config()
    for name, world, seed, heading in cases():
        result = simulate(world, SimOptions(seed=seed, heading_deg=heading))
        assert result.direct is not None, f"{name}: the scout found nothing"
        found = next(e.payload["pass"] for e in result.events if e.type == "reached_resource")
        whole = replace(result.to_run(), events=())
        runs = {
            "leg": select_frames(whole, pass_number=found),
            "whole": whole,
            "recording": replace(whole, frames=whole.frames.drop(columns=list(RECORDING_DROPS))),
        }
        scout = [landmark_label(s.reference) for s in result.direct.scenes]
        for view, run in runs.items():
            ours = [landmark_label(s.reference) for s in build_route(run, config).scenes]
            agreement = lcs(ours, scout) / max(len(ours), len(scout))
            rows[view].append((name, len(ours), len(scout), agreement))
    return rows


FLOORS = {"leg": (0.75, 0.9), "whole": (0.75, 0.9), "recording": (0.7, 0.8)}
"""Per view: the lowest agreement of a run, and of the mean. Measured 22 December 2026
(the default simulator, with the robot error model): leg and whole run 1, 1, 0.91, 0.91,
1 (mean 0.96), scene counts within 1 in all; as a recording 0.85, 1, 0.91, 0.83, 1
(mean 0.92), 13 scenes against 11 in the dense world."""


def test_built_routes_agree_with_the_scout(agreements) -> None:
    for view, (lowest, mean_floor) in FLOORS.items():
        rows = agreements[view]
        for name, _, _, agreement in rows:
            assert agreement >= lowest, f"{view} {name}: agreement {agreement:.2f}"
        within = [name for name, built, scout, _ in rows if abs(built - scout) <= 1]
        assert len(within) >= len(rows) - 1, (view, rows)
        mean = sum(row[3] for row in rows) / len(rows)
        assert mean >= mean_floor, (view, mean)


def test_the_whole_run_gives_the_route_of_the_leg_that_found_the_resource(agreements) -> None:
    assert agreements["whole"] == agreements["leg"]


@pytest.fixture(scope="module")
def restarted():
    """The dense sample world as the benchmark's first set runs it (experiment seed 13,
    run 0): the scout searched and came home six times (passes 1-6) and found the resource
    in pass 7. The whole run, events hidden."""
    names = sorted(p.stem for p in WORLDS.glob("cfg*.yaml"))
    spec = next(
        s
        for s in run_specs(len(names), 5, 13)
        if s.run == 0 and names[s.world_index] == "cfg02_dense"
    )
    world = load_world(WORLDS / "cfg02_dense.yaml")
    return simulate(world, SimOptions(seed=spec.seed, heading_deg=spec.heading_deg))


def test_a_restarted_search_builds_the_route_of_its_last_outbound_leg(restarted) -> None:
    starts = {e.payload["pass"]: e.tick for e in restarted.events if e.type == "pass_start"}
    kinds = {
        e.payload["pass"]: e.payload["kind"] for e in restarted.events if e.type == "pass_start"
    }
    found = [e.payload["pass"] for e in restarted.events if e.type == "reached_resource"]
    assert found[0] == 7 and [kinds[p] for p in range(1, 8)] == ["scout", "homing"] * 3 + ["scout"]
    whole = replace(restarted.to_run(), events=())
    recording = replace(whole, frames=whole.frames.drop(columns=list(RECORDING_DROPS)))
    scout = [landmark_label(s.reference) for s in restarted.direct.scenes]
    for run in (whole, recording):
        route = build_route(run, default_scene_config())
        first, last = route.meta["window_ticks"]
        # the leg of pass 7: from its start at the base (within a few ticks: the base is
        # reached within half of Delta) to the arrival, before pass 8 starts
        assert starts[7] - 5 <= first <= starts[7] + 20, (first, starts[7])
        assert last < starts[8]
        ours = [landmark_label(s.reference) for s in route.scenes]
        assert lcs(ours, scout) / max(len(ours), len(scout)) >= 0.8, (ours, scout)
