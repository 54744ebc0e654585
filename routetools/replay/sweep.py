"""Replaying one route with many settings over many runs, on a process pool or a Dask
cluster (:mod:`routetools.executor`).

Rows come out in a fixed order: combinations in the order of
:func:`routetools.replay.config.combinations` (the last swept key varying fastest), and
within a combination the runs in the order given; neither the number of worker processes
nor the executor changes the result.
"""

from __future__ import annotations

import csv
import functools
import io
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from routetools.errors import Param, ReplayError, RouteToolsError
from routetools.executor import Executor, executor_or_local, run_ordered
from routetools.io.rundir import read_run
from routetools.model import Route, RouteKind
from routetools.replay.config import (
    ReplayConfig,
    check_min_period_use,
    combinations,
    split_overrides,
)
from routetools.replay.core import prepare_observations, replay_observations, select_frames
from routetools.replay.records import Observations
from routetools.reverse import reverse_route
from routetools.scene import SceneConfig


@dataclass(frozen=True, slots=True)
class FrameWindow:
    """Which frames of each run are replayed (``None`` = no limit)."""

    pass_number: int | None = None
    from_tick: int | None = None
    to_tick: int | None = None


@dataclass(frozen=True, slots=True)
class SweepRow:
    """One row of ``sweep.csv``: one combination of settings on one run."""

    values: tuple[str, ...]
    run: str
    scenes: int
    recognised: int
    followed: bool
    reached_goal: bool
    ending: str
    lost_scene: int | None
    lost_tick: int | None
    losses: int
    goal_tick: int | None


@dataclass(frozen=True, slots=True)
class Sweep:
    """A route replayed for every combination of swept settings on every run: the rows of
    ``sweep.csv``, and where the sweep was written (if it was)."""

    keys: tuple[str, ...]
    """The swept keys, in order (the first columns of ``sweep.csv``)."""
    rows: tuple[SweepRow, ...]
    """One row per combination and run: combinations in order, the runs within each."""
    runs: tuple[str, ...]
    """The run directories, as given (the ``run`` column)."""
    combinations: int
    """How many combinations of swept values were replayed (1 when nothing is swept)."""
    out_dir: Path | None = None

    @property
    def followed(self) -> int:
        """In how many rows the route was followed to the goal."""
        return sum(r.followed for r in self.rows)

    @property
    def reached_goal(self) -> int:
        """In how many rows the log reached the goal (``log_reached_goal``)."""
        return sum(r.reached_goal for r in self.rows)

    def csv(self) -> str:
        """``sweep.csv``'s text."""
        return sweep_csv(self.keys, self.rows)


SWEEP_RESULT_COLUMNS = (
    "run",
    "followed",
    "scenes",
    "recognised",
    "log_reached_goal",
    "ending",
    "lost_scene",
    "lost_tick",
    "losses",
    "goal_tick",
)
"""Columns of ``sweep.csv`` after the swept keys."""


MIN_REPLAYS_PER_BATCH = 8
"""Replays sent to a worker together, at least: one replay of a few thousand ticks costs
tens of milliseconds, a batch a few milliseconds on a Dask cluster (docs/scale.md)."""


@dataclass(frozen=True, slots=True)
class _Task:
    route: Route
    run: str
    path: str
    window: FrameWindow
    scene_config: SceneConfig
    config: ReplayConfig
    values: tuple[str, ...]


def prepare_route(route: Route, reverse: bool, config: ReplayConfig) -> Route:
    """The route to follow: ``route`` itself, or its reverse route when ``reverse`` is set."""
    if not reverse:
        return route
    if route.kind is not RouteKind.DIRECT:
        raise ReplayError(
            Param("reverse", True),
            " needs a direct route, but this route is already a reverse route; drop ",
            Param("reverse", True),
            " to replay it as it is.",
        )
    return reverse_route(route, config.min_period_ticks, method=config.reversal_method())


@functools.lru_cache(maxsize=4)
def _observations(run: str, window: FrameWindow) -> Observations:
    loaded = read_run(Path(run))
    chosen = select_frames(loaded, window.pass_number, window.from_tick, window.to_tick)
    return prepare_observations(chosen)


def _run_task(context: None, task: _Task) -> SweepRow:
    try:
        observations = _observations(task.path, task.window)
        result = replay_observations(task.route, observations, task.scene_config, task.config)
    except RouteToolsError as err:
        # Re-raised as a plain ReplayError so it crosses the process boundary intact.
        raise ReplayError(*err.parts, parameter=err.parameter) from None
    return SweepRow(
        values=task.values,
        run=task.run,
        scenes=result.scene_count,
        recognised=result.scenes_recognised,
        followed=result.followed,
        reached_goal=result.reached_goal,
        ending=result.ending.value,
        lost_scene=None if result.lost is None else result.lost.scene,
        lost_tick=None if result.lost is None else result.lost.tick,
        losses=len(result.losses),
        goal_tick=result.goal_tick,
    )


def run_sweep(
    route: Route,
    runs: Sequence[str],
    scene_config: SceneConfig,
    config: ReplayConfig,
    sweeps: Mapping[str, Sequence[str]],
    reverse: bool = False,
    window: FrameWindow = FrameWindow(),
    jobs: int | None = None,
    progress: Callable[[int], None] | None = None,
    executor: Executor | None = None,
) -> list[SweepRow]:
    """Replay ``route`` for every combination of ``sweeps`` on every run.

    Args:
        route: the route (a direct route when ``reverse``; it is reversed per combination,
            so ``min_period`` can be swept).
        runs: run directories, as given (the ``run`` column repeats them).
        scene_config, config: the base settings (the ``settings`` already applied).
        sweeps: key -> values (strings, as on the command line); empty = one combination.
        reverse: reverse the direct route before replaying.
        window: which frames of each run to replay.
        jobs: worker processes (default: all cores); 1 runs in this process.
        progress: called with 1 after each finished row.
        executor: where the replays run (default: a local pool of ``jobs`` processes);
            on a cluster, the workers read the runs at their absolute paths.

    Raises:
        ReplayError / ValidationError: a bad key or value (checked before any work starts),
            or an unreadable run.
    """
    check_min_period_use(list(sweeps), reverse)
    for run in runs:  # fail early, in this process, with the reader's message
        read_run(Path(run))
    tasks = []
    for combo in combinations(sweeps) if sweeps else [{}]:
        scene_c, replay_c = split_overrides(scene_config, config, combo, source=Param("sweeps"))
        followed = prepare_route(route, reverse, replay_c)
        values = tuple(combo[k] for k in sweeps)
        for run in runs:
            tasks.append(
                _Task(followed, str(run), os.path.abspath(run), window, scene_c, replay_c, values)
            )
    with executor_or_local(executor, jobs) as running:
        rows, _ = run_ordered(
            running,
            _run_task,
            None,
            tasks,
            min_batch=MIN_REPLAYS_PER_BATCH,
            # a batch holds replays of one run where it can: a worker reads it once
            key=lambda task: task.path,
            on_done=None if progress is None else lambda _: progress(1),
        )
    return rows


def _cell(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def sweep_csv(keys: Sequence[str], rows: Sequence[SweepRow]) -> str:
    """``sweep.csv``: the swept keys, then :data:`SWEEP_RESULT_COLUMNS`; empty cell = none."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([*keys, *SWEEP_RESULT_COLUMNS])
    for row in rows:
        writer.writerow(
            [
                *row.values,
                row.run,
                _cell(row.followed),
                row.scenes,
                row.recognised,
                _cell(row.reached_goal),
                row.ending,
                _cell(row.lost_scene),
                _cell(row.lost_tick),
                row.losses,
                _cell(row.goal_tick),
            ]
        )
    return out.getvalue()
