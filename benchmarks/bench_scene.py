"""Speed of the scene module's hot paths, as ratios against bare baselines in the same run.

- match_scene on scenes of n landmarks (observed = the scene plus n/2 unrelated landmarks),
  against a bare baseline loop that only computes the n x n law-of-cosines distances;
- group_landmarks on 2n objects, same baseline;
- objects_by_tick over a 20000-tick sightings table (5 objects a tick), against a pandas
  groupby that only counts the rows of each tick.

Run: python benchmarks/bench_scene.py
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from routetools.model import Bypass, Edge, Landmark, ObjectKind, Scene, SceneObject
from routetools.model.run import SIGHTING_GEOMETRY_COLUMNS
from routetools.scene import default_scene_config, group_landmarks, match_scene, objects_by_tick


def best_of(func, repeat: int = 5, number: int = 200) -> float:
    """Best mean seconds per call over ``repeat`` rounds of ``number`` calls."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            func()
        times.append((time.perf_counter() - start) / number)
    return min(times)


def make_landmark(oid: int, dir_deg: float, dist: float, bypass=None) -> Landmark:
    edge = Edge(dir_deg, dist)
    left, right = Edge(dir_deg - 2, dist), Edge(dir_deg + 2, dist)
    obj = SceneObject(oid, ObjectKind.LANDMARK, left, edge, right)
    return Landmark((obj,), bypass)


def baseline_pairs(points: list[tuple[float, float]]) -> float:
    total = 0.0
    for a_dir, a_dist in points:
        for b_dir, b_dist in points:
            angle = math.radians(a_dir - b_dir)
            squared = a_dist**2 + b_dist**2 - 2 * a_dist * b_dist * math.cos(angle)
            total += math.sqrt(max(squared, 0.0))
    return total


def bench_size(n: int, config, rng: np.random.Generator) -> str:
    """One line of timings for scenes of ``n`` landmarks."""
    dirs = np.sort(rng.uniform(-55, 55, n))
    landmarks = [make_landmark(i, float(d), float(rng.uniform(5, 60))) for i, d in enumerate(dirs)]
    landmarks[n // 2] = Landmark(landmarks[n // 2].objects, Bypass.LEFT)
    scene = Scene(0, 100, 10.0, 10.0, tuple(landmarks))
    extra = [make_landmark(100 + i, float(rng.uniform(-55, 55)), 30.0) for i in range(n // 2)]
    observed = sorted([*landmarks, *extra], key=lambda lm: lm.objects[0].center.dir_deg)
    points = [(lm.objects[0].center.dir_deg, lm.objects[0].center.dist_cells) for lm in observed]
    objects = [lm.objects[0] for lm in observed]
    base = best_of(lambda: baseline_pairs(points))
    explain = best_of(lambda: match_scene(scene, observed, 12.0, config))
    quiet = best_of(lambda: match_scene(scene, observed, 12.0, config, explain=False))
    grouping = best_of(lambda: group_landmarks(objects, config))
    return (
        f"n={n:2d}: match {explain * 1e6:7.1f} us ({explain / base:5.1f}x baseline), "
        f"explain=False {quiet * 1e6:7.1f} us ({quiet / base:5.1f}x), "
        f"group {grouping * 1e6:6.1f} us ({grouping / base:5.1f}x); baseline {base * 1e6:.1f} us"
    )


def main() -> None:
    config = default_scene_config()
    rng = np.random.default_rng(7)
    print("match_scene / group_landmarks (per call)")
    for n in (3, 6, 12):
        row = bench_size(n, config, rng)
        print("  " + row)
    ticks = 20000
    table = pd.DataFrame(
        {
            "tick": np.repeat(np.arange(ticks), 5),
            "id": pd.Series([str(i) for i in range(5)] * ticks, dtype="string"),
            "kind": pd.Series(["landmark"] * 5 * ticks, dtype="string"),
            **{name: rng.uniform(1, 50, 5 * ticks) for name in SIGHTING_GEOMETRY_COLUMNS},
        }
    )
    base = best_of(lambda: table.groupby("tick").size(), repeat=3, number=1)
    full = best_of(lambda: objects_by_tick(table), repeat=3, number=1)
    print(
        f"objects_by_tick, {ticks} ticks x 5 objects: {full:.3f} s "
        f"({full / base:.1f}x a pandas groupby count, {base:.4f} s)"
    )


if __name__ == "__main__":
    main()
