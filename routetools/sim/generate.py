"""Random world layouts (for benchmarks and tests on layouts nobody tuned on)."""

from __future__ import annotations

import math

import numpy as np

from routetools.io.worldfile import check_world
from routetools.model.world import AnimatConfig, Disc, World, WorldLandmark


def generate_world(
    seed: int,
    landmarks: int = 20,
    obstacles: int = 3,
    size_cells: float = 200.0,
    ids: int = 9,
    min_resource_cells: float = 90.0,
    max_resource_cells: float = 160.0,
    name: str | None = None,
) -> World:
    """A random layout: base, a resource far from it, landmarks and obstacles scattered.

    Landmark ids are drawn from ``1..ids`` (so ids repeat, as with the robots' markers
    1..9); discs never overlap and keep a gap of at least 4 cells between them. The same
    seed gives the same world.
    """
    rng = np.random.default_rng(seed)
    margin = 12.0
    discs: list[tuple[float, float, float]] = []

    def free(x: float, y: float, r: float, gap: float) -> bool:
        return all(math.hypot(x - a, y - b) >= r + c + gap for a, b, c in discs)

    def uniform(r: float) -> tuple[float, float]:
        return (
            float(rng.uniform(margin, size_cells - margin)),
            float(rng.uniform(margin, size_cells - margin)),
        )

    bx, by = uniform(3.0)
    base = Disc(round(bx, 1), round(by, 1), 3.0)
    discs.append((base.x, base.y, 3.0))
    for _ in range(10_000):
        rx, ry = uniform(2.0)
        d = math.hypot(rx - base.x, ry - base.y)
        if min_resource_cells <= d <= max_resource_cells:
            break
    else:  # pragma: no cover - the field always has room for this
        rx, ry = size_cells - margin, size_cells - margin
    resource = Disc(round(rx, 1), round(ry, 1), 2.0)
    discs.append((resource.x, resource.y, 2.0 + 6.0))
    placed: list[WorldLandmark] = []
    tries = 0
    while len(placed) < landmarks and tries < 200 * (landmarks + 1):
        tries += 1
        r = round(float(rng.uniform(2.0, 4.0)), 1)
        x, y = uniform(r)
        x, y = round(x, 1), round(y, 1)
        if free(x, y, r, 4.0) and math.hypot(x - base.x, y - base.y) > 10:
            discs.append((x, y, r))
            placed.append(WorldLandmark(id=int(rng.integers(1, ids + 1)), disc=Disc(x, y, r)))
    blocks: list[Disc] = []
    tries = 0
    while len(blocks) < obstacles and tries < 200 * (obstacles + 1):
        tries += 1
        r = round(float(rng.uniform(3.0, 6.0)), 1)
        x, y = uniform(r)
        x, y = round(x, 1), round(y, 1)
        if free(x, y, r, 5.0) and math.hypot(x - base.x, y - base.y) > 15:
            discs.append((x, y, r))
            blocks.append(Disc(x, y, r))
    world = World(
        name=name or f"random{seed}",
        width_cells=size_cells,
        height_cells=size_cells,
        base=base,
        resource=resource,
        landmarks=tuple(placed),
        obstacles=tuple(blocks),
        animat=AnimatConfig(),
    )
    return check_world(world)
