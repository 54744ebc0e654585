"""A rendered walk past two markers, ingested from its bag, with a route and a replay."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from routetools.io.files import dump_json
from routetools.io.routefile import dumps_route
from routetools.io.rundir import read_run, write_run
from routetools.model.route import (
    Bypass,
    Edge,
    Goal,
    Landmark,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
)
from routetools.model.run import Run
from tests.factories.replay import outcome_document
from tests.factories.runs import ANIMAT, frames_table, hand_run, world_doc

WORLD = world_doc([(3, 45, 70, 2), (7, 58, 74, 2)], animat=ANIMAT)
FRAMES = 12


def walk_run() -> Run:
    """Walking north at x = 50 from y = 40; the last frame turns east (yaw 90)."""
    t = np.arange(FRAMES)
    yaw = np.zeros(FRAMES)
    yaw[-1] = 90.0
    frames = frames_table(
        t, yaw, t0_ns=2_000_000_000, x=np.full(FRAMES, 50.0), y=40.0 + t, yaw_deg=yaw
    )
    return hand_run(frames, source="sim", world=WORLD)


def _scene(t0: int, t1: int, object_id: int) -> Scene:
    edge = Edge(-3.0, 30.0)
    obj = SceneObject(object_id, ObjectKind.LANDMARK, edge, Edge(0.0, 30.0), Edge(3.0, 30.0))
    return Scene(t0, t1, 0.0, 0.0, (Landmark((obj,), Bypass.LEFT),))


@dataclass(frozen=True)
class Walk:
    sim_dir: Path
    bag: Path
    run_dir: Path
    run: Run
    route: Route
    back: Route
    replay_dir: Path
    timeline: pd.DataFrame


@pytest.fixture(scope="session")
def walk(tmp_path_factory: pytest.TempPathFactory) -> Walk:
    from routetools.ingest import ingest_bag
    from routetools.render import render_run

    root = tmp_path_factory.mktemp("export")
    sim = walk_run()
    write_run(root / "sim", sim)
    render_run(sim, root / "walk.mcap")
    ingested = ingest_bag(root / "walk.mcap")
    route = Route(RouteKind.DIRECT, Goal.RESOURCE, (_scene(0, 5, 3), _scene(5, 11, 7)))
    back = Route(RouteKind.REVERSE, Goal.BASE, (_scene(30, 40, 7),))
    write_run(
        root / "run",
        ingested,
        extra_files={"route.json": dumps_route(route), "back.json": dumps_route(back)},
    )
    timeline = pd.DataFrame(
        {
            "tick": np.arange(FRAMES, dtype=np.int64),
            "scene": np.zeros(FRAMES, dtype=np.int64),
            "score": np.linspace(0.5, 1.0, FRAMES),
            "next_score": np.full(FRAMES, np.nan),
            "verdict": pd.Series(["matched"] * (FRAMES - 1) + ["lost"], dtype="string"),
            "reasons": pd.Series(["scene 0: matched"] * FRAMES, dtype="string"),
        }
    )
    replay = root / "replay"
    replay.mkdir()
    pq.write_table(
        pa.Table.from_pandas(timeline, preserve_index=False), replay / "timeline.parquet"
    )
    (replay / "outcome.json").write_text(
        dump_json(
            outcome_document(
                ending="lost",
                scenes_recognised=1,
                recognised=[{"scene": 0, "tick": 0}],
                lost={"scene": 0, "tick": FRAMES - 1, "why": "nothing matched"},
                losses=[{"scene": 0, "tick": FRAMES - 1}],
                ticks_replayed=FRAMES,
                last_tick=FRAMES - 1,
            )
        ),
        encoding="utf-8",
    )
    return Walk(
        root / "sim",
        root / "walk.mcap",
        root / "run",
        read_run(root / "run"),
        route,
        back,
        replay,
        timeline,
    )
