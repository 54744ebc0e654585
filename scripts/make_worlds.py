"""Regenerate the ten sample worlds: ``python scripts/make_worlds.py`` (writes cfg*.yaml to
``data/samples/worlds/``).

The layouts are in the spirit of the paper's ten configurations: sparse and dense fields,
straight routes and sharp turns, identical landmarks, obstacles, compact groups, and one
layout where no landmark can be seen from the base (it is expected to end ``never_found``).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from routetools.io.worldfile import check_world, dumps_world
from routetools.model.world import AnimatConfig, Disc, World, WorldLandmark
from routetools.sim.generate import generate_world

HERE = Path(__file__).resolve().parents[1] / "data" / "samples" / "worlds"


def world(name, base, resource, landmarks, obstacles=()):
    return check_world(
        World(
            name=name,
            width_cells=200.0,
            height_cells=200.0,
            base=Disc(*base, 3.0),
            resource=Disc(*resource, 2.0),
            landmarks=tuple(WorldLandmark(i, Disc(x, y, r)) for i, x, y, r in landmarks),
            obstacles=tuple(Disc(x, y, r) for x, y, r in obstacles),
            animat=AnimatConfig(),
        )
    )


def scatter(seed, count, avoid, ids=9, gap=6.0, box=(12, 188, 12, 188)):
    rng = np.random.default_rng(seed)
    out = []
    taken = list(avoid)
    while len(out) < count:
        x = round(float(rng.uniform(box[0], box[1])), 1)
        y = round(float(rng.uniform(box[2], box[3])), 1)
        r = round(float(rng.uniform(2.0, 3.5)), 1)
        if all(math.hypot(x - a, y - b) >= r + c + gap for a, b, c in taken):
            taken.append((x, y, r))
            out.append((int(rng.integers(1, ids + 1)), x, y, r))
    return out


def samples():
    yield world(
        "cfg01_sparse",
        (30, 30),
        (160, 150),
        [
            (1, 50, 60, 3),
            (2, 80, 80, 3),
            (3, 110, 100, 3),
            (4, 130, 130, 3),
            (5, 75, 40, 3),
            (6, 40, 100, 3),
            (7, 150, 90, 3),
            (8, 100, 150, 3),
        ],
    )
    yield world(
        "cfg02_dense",
        (30, 170),
        (170, 30),
        scatter(2, 45, [(30, 170, 8), (170, 30, 8)]),
    )
    yield world(
        "cfg03_straight",
        (100, 20),
        (100, 182),
        [
            (1, 106, 50, 3),
            (2, 94, 80, 3),
            (3, 106, 110, 3),
            (4, 94, 140, 3),
            (5, 60, 60, 3),
            (6, 140, 100, 3),
        ],
    )
    yield world(
        "cfg04_sharp_turns",
        (20, 20),
        (40, 175),
        [
            (1, 60, 35, 3),
            (2, 110, 45, 3),
            (3, 150, 75, 3),
            (4, 120, 110, 3),
            (5, 70, 120, 3),
            (6, 40, 145, 3),
            (7, 25, 60, 3),
        ],
    )
    yield world(
        "cfg05_repeated_ids",
        (20, 100),
        (180, 100),
        [
            (1, x, y, 3)
            for x, y in (
                (50, 110),
                (80, 90),
                (110, 112),
                (140, 88),
                (60, 70),
                (95, 140),
                (130, 60),
                (160, 130),
            )
        ],
    )
    yield world(
        "cfg06_obstacles",
        (30, 30),
        (165, 165),
        [
            (1, 55, 55, 3),
            (2, 95, 70, 3),
            (3, 75, 105, 3),
            (4, 120, 115, 3),
            (5, 140, 145, 3),
            (6, 160, 100, 3),
            (7, 100, 160, 3),
        ],
        [(75, 75, 6), (110, 95, 5), (130, 130, 4), (50, 90, 5), (150, 120, 4)],
    )
    yield world(
        "cfg07_hidden_base",
        (20, 20),
        (150, 160),
        [(1, 110, 90, 3), (2, 130, 120, 3), (3, 90, 130, 3), (4, 160, 110, 3), (5, 120, 170, 3)],
    )
    yield world(
        "cfg08_groups",
        (170, 30),
        (30, 170),
        [
            (1, 140, 55, 2),
            (2, 145, 60, 2),
            (3, 105, 70, 2),
            (3, 100, 75, 2),
            (4, 104, 80, 2),
            (5, 80, 105, 2),
            (6, 86, 110, 2),
            (7, 50, 130, 2),
            (8, 45, 124, 2),
            (9, 120, 120, 3),
            (1, 60, 80, 3),
        ],
    )
    yield world(
        "cfg09_long_diagonal",
        (15, 15),
        (185, 185),
        [
            (1, 40, 45, 3),
            (2, 70, 60, 3),
            (3, 85, 95, 3),
            (4, 115, 105, 3),
            (5, 130, 140, 3),
            (6, 160, 150, 3),
            (7, 30, 90, 3),
            (8, 100, 30, 3),
            (9, 170, 100, 3),
        ],
    )
    mixed = generate_world(2024, landmarks=25, obstacles=4, name="cfg10_mixed")
    yield mixed


def main() -> None:
    for index, w in enumerate(samples(), start=1):
        assert w.name.startswith(f"cfg{index:02d}")
        (HERE / f"{w.name}.yaml").write_text(dumps_world(w), encoding="utf-8")


if __name__ == "__main__":
    main()
