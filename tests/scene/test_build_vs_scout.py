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


@pytest.fixture(scope="module")
def agreements() -> list[tuple[str, int, int, float]]:
    rows = []
    config = default_scene_config()
    for name, world, seed, heading in cases():
        result = simulate(world, SimOptions(seed=seed, heading_deg=heading))
        assert result.direct is not None, f"{name}: the scout found nothing"
        found = next(e.payload["pass"] for e in result.events if e.type == "reached_resource")
        outbound = replace(select_frames(result.to_run(), pass_number=found), events=())
        built = build_route(outbound, config)
        ours = [landmark_label(s.reference) for s in built.scenes]
        scout = [landmark_label(s.reference) for s in result.direct.scenes]
        rows.append((name, len(ours), len(scout), lcs(ours, scout) / max(len(ours), len(scout))))
    return rows


def test_built_routes_agree_with_the_scout(agreements) -> None:
    # Measured 15 December 2026 (paper animat, the default `scout` segmentation):
    # agreements 1, 1, 1, 0.92, 1, every scene count within 1 (`passing`: 0.9, 1, 0.86,
    # 0.82, 1, mean 0.915).
    for name, _, _, agreement in agreements:
        assert agreement >= 0.85, f"{name}: agreement {agreement:.2f}"
    within = [name for name, built, scout, _ in agreements if abs(built - scout) <= 1]
    assert len(within) == len(agreements), agreements
    mean = sum(row[3] for row in agreements) / len(agreements)
    assert mean >= 0.95
