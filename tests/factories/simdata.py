"""Simulated inputs for the replay and report tests, made once per test session.

Everything comes from the project's own code with fixed seeds: ``routetools.sim`` runs a
foraging run in the bundled straight world (a few hundred ticks) and a tiny experiment,
with the ``odometry`` profile at the speed and turn rate of before the calibration
(``tests/factories/sim.py``: the replay's tick settings and these tests were made for them);
``routetools.render`` + ``routetools.ingest`` turn the run's first return leg into a
recording and back into a run with no world, no pass, no state and no events.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import pytest

from routetools.api import sample_path
from routetools.io.routefile import load_route
from routetools.io.rundir import read_run, write_run
from routetools.io.worldfile import load_world
from routetools.model import Route, Run
from routetools.model.world import World
from routetools.sim.experiment import write_experiment, write_sim_run
from routetools.sim.simulate import SimResult, simulate
from tests.factories.sim import legacy, odometry_options

WORLDS = sample_path("worlds")
STRAIGHT = WORLDS / "cfg03_straight.yaml"
REPEATED = WORLDS / "cfg05_repeated_ids.yaml"

RUN_SEED = 3
OTHER_SEED = 11
RUN_TICKS = 3000


@dataclass(frozen=True)
class SimData:
    """The simulated inputs (paths under one session temporary directory)."""

    world: World
    result: SimResult
    run_dir: Path
    run: Run
    route: Route
    back: Route
    other_dir: Path
    other: SimResult
    experiment_dir: Path
    ingested_dir: Path
    bare_dir: Path

    def pass_frames(self, number: int) -> tuple[int, int]:
        """First and last tick of a pass of the main run."""
        ticks = self.run.frames.loc[self.run.frames["pass"] == number, "tick"]
        return int(ticks.iloc[0]), int(ticks.iloc[-1])

    def pass_kind(self, number: int) -> str:
        """``scout``, ``homing`` or ``forager``: the kind of a pass of the main run."""
        return self.result.outcome.pass_kinds[number - 1]


_CACHE: dict[str, SimData] = {}


def _ingested(run: Run, root: Path) -> tuple[Path, Path]:
    """The first return leg rendered to a bag and ingested; and a copy without pose."""
    from routetools.ingest import ingest_bag
    from routetools.render import RenderOptions, render_run, select_pass

    leg = select_pass(run, 2)
    bag = root / "leg2.mcap"
    render_run(leg, bag, RenderOptions(width_px=320, height_px=240))
    ingested = ingest_bag(bag)
    ingested_dir = root / "ingested"
    write_run(ingested_dir, ingested)
    frames = ingested.frames.drop(
        columns=[c for c in ("x", "y", "yaw_deg") if c in ingested.frames.columns]
    )
    bare_dir = root / "bare"
    write_run(bare_dir, replace(ingested, frames=frames, path=None))
    return ingested_dir, bare_dir


def make_sim_data(root: Path) -> SimData:
    """Simulate, write and ingest everything (about 3 s)."""
    world = legacy(load_world(STRAIGHT))
    result = simulate(world, odometry_options(seed=RUN_SEED, heading_deg=0.0, ticks=RUN_TICKS))
    run_dir = root / "run"
    write_sim_run(run_dir, result, str(STRAIGHT))
    other = simulate(world, odometry_options(seed=OTHER_SEED, heading_deg=0.0, ticks=RUN_TICKS))
    other_dir = root / "other"
    write_sim_run(other_dir, other, str(STRAIGHT))
    worlds = [world, legacy(load_world(REPEATED))]
    experiment_dir = root / "experiment"
    write_experiment(
        experiment_dir,
        worlds,
        [str(STRAIGHT), str(REPEATED)],
        odometry_options(seed=5, ticks=2000, record=False),
        runs=2,
        jobs=1,
    )
    run = read_run(run_dir)
    ingested_dir, bare_dir = _ingested(run, root)
    return SimData(
        world=world,
        result=result,
        run_dir=run_dir,
        run=run,
        route=load_route(run_dir / "route.json"),
        back=load_route(run_dir / "back.json"),
        other_dir=other_dir,
        other=other,
        experiment_dir=experiment_dir,
        ingested_dir=ingested_dir,
        bare_dir=bare_dir,
    )


def sim_data(factory: pytest.TempPathFactory) -> SimData:
    """The session's simulated inputs, made on first use (shared by tests/replay and
    tests/report)."""
    if "data" not in _CACHE:
        _CACHE["data"] = make_sim_data(factory.mktemp("sim"))
    return _CACHE["data"]


@pytest.fixture(scope="session")
def sim(tmp_path_factory: pytest.TempPathFactory) -> SimData:
    """Simulated run, second run, experiment and ingested leg (see :func:`make_sim_data`)."""
    return sim_data(tmp_path_factory)
