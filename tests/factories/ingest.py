"""Hand-placed world and runs for the ingest tests; the truth by plain trigonometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from routetools.model.run import Run
from tests.factories.runs import ANIMAT, frames_table, hand_run, world_doc

WORLD = world_doc(
    [(1, 40, 60, 2), (2, 70, 55, 2), (3, 55, 85, 3), ("red", 85, 80, 2), (9, 25, 85, 2)],
    size=(120, 120),
    base=(10, 10, 2),
    resource=(100, 100, 2),
    animat=ANIMAT,
)

MARKER_M = 0.5
QUIET = 0.25
CELL_M = 0.1
WIDTH, HEIGHT = 640, 480
FX = (WIDTH / 2) / math.tan(math.radians(60))


def make_run(n: int = 24, cell_m: float = CELL_M) -> Run:
    """An animat walking north-east through the hand-placed world, turning slowly."""
    t = np.arange(n)
    yaw = (20.0 + 2.0 * t) % 360 - 30.0 * (t >= n // 2)
    frames = frames_table(
        t,
        (20.0 + 2.0 * t + 1.5) % 360,
        t0_ns=1_000_000_000,
        x=50.0 + 0.4 * t,
        y=30.0 + 1.0 * t,
        yaw_deg=yaw % 360,
    )
    return hand_run(frames, source="sim", cell_m=cell_m, world=WORLD)


def truth(run: Run, marker_m: float = MARKER_M) -> list[dict]:
    """Every marker that should be detectable, per frame, by plain trigonometry.

    Detectable: integer id, within the animat's range, in front, the whole quiet zone inside
    the image, black square >= 15 px wide, and no overlap with a nearer billboard.
    """
    cell_m = run.cell_m
    out = []
    half = marker_m / 2
    quiet_half = marker_m * (1 + 2 * QUIET) / 2
    for tick, x, y, yaw in run.frames[["tick", "x", "y", "yaw_deg"]].itertuples(index=False):
        h = math.radians(yaw)
        seen = []
        for lm in WORLD["landmarks"]:
            if not isinstance(lm["id"], int):
                continue
            dx, dy = (lm["x"] - x) * cell_m, (lm["y"] - y) * cell_m
            side = dx * math.cos(h) - dy * math.sin(h)
            ahead = dx * math.sin(h) + dy * math.cos(h)
            d = math.hypot(dx, dy)
            if d / cell_m > WORLD["animat"]["range"] or ahead <= 0:
                continue
            bearing = math.atan2(side, ahead)
            edge = math.atan(half / d)
            qedge = math.atan(quiet_half / d)
            lq, rq = bearing - qedge, bearing + qedge
            if abs(lq) >= math.pi / 2 or abs(rq) >= math.pi / 2:
                continue
            u = [WIDTH / 2 + FX * math.tan(a) for a in (lq, rq)]
            width = FX * (math.tan(bearing + edge) - math.tan(bearing - edge))
            # the nearest quiet-zone corner's depth bounds the vertical extent
            depth = math.sqrt(d * d + quiet_half * quiet_half) * math.cos(abs(bearing) + qedge)
            top = HEIGHT / 2 - FX * quiet_half / depth
            inside = u[0] >= 0 and u[1] <= WIDTH - 1 and top >= 0
            seen.append(
                {
                    "tick": tick,
                    "id": str(lm["id"]),
                    "dist": d,
                    "lq": lq,
                    "rq": rq,
                    "dir_deg": math.degrees(bearing),
                    "dist_cells": d / cell_m,
                    "left_dir_deg": math.degrees(bearing - edge),
                    "right_dir_deg": math.degrees(bearing + edge),
                    "edge_dist_cells": math.hypot(d, half) / cell_m,
                    "ok": inside and width >= 15,
                }
            )
        for s in seen:
            overlapped = any(
                o is not s and o["dist"] < s["dist"] and o["lq"] < s["rq"] and s["lq"] < o["rq"]
                for o in seen
            )
            if s["ok"] and not overlapped:
                out.append(s)
    return out


@pytest.fixture
def world_run() -> Run:
    """The hand-placed world's run (24 frames)."""
    return make_run()


@pytest.fixture
def run_factory():
    """``make_run(n, cell_m)``: runs through the hand-placed world."""
    return make_run


@pytest.fixture
def marker_truth():
    """``truth(run)``: the detectable markers per frame, by trigonometry."""
    return truth
