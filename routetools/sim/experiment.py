"""The paper's experiment: every world, several runs in evenly spaced directions, Table 1."""

from __future__ import annotations

import csv
import io
import multiprocessing
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from routetools import __version__
from routetools.io.files import atomic_directory, dump_json
from routetools.io.routefile import dumps_route
from routetools.io.rundir import write_run
from routetools.io.signals import worker_init
from routetools.model.outcome import (
    RESULT_COLUMNS,
    RunResult,
    ablation_csv,
    ablation_markdown,
    ablation_table,
    table1,
    table1_markdown,
)
from routetools.sim.config import SimOptions
from routetools.sim.simulate import SimResult, simulate
from routetools.sim.world import World, world_document


@dataclass(frozen=True, slots=True)
class RunSpec:
    """One run of an experiment."""

    world_index: int
    run: int
    seed: int
    heading_deg: float


@dataclass(frozen=True, slots=True)
class ExperimentResult:
    """Every run's result row (sorted by world, then run) and its outcome document."""

    results: tuple[RunResult, ...]
    outcomes: tuple[dict[str, Any], ...]


def run_seed(seed: int, world_index: int, run: int) -> int:
    """The seed of one run, derived deterministically from the experiment's seed."""
    state = np.random.SeedSequence([seed, world_index, run]).generate_state(1)[0]
    return int(state) % (2**31)


def run_specs(world_count: int, runs: int, seed: int) -> list[RunSpec]:
    """The runs of an experiment: ``runs`` evenly spaced start headings per world."""
    return [
        RunSpec(w, r, run_seed(seed, w, r), round(r * 360.0 / runs, 6) % 360.0)
        for w in range(world_count)
        for r in range(runs)
    ]


def outcome_document(result: SimResult, run: int = 0) -> dict[str, Any]:
    """``outcome.json`` of a run: the counts, the category and where it came from."""
    return {
        "world": result.world.name,
        "run": run,
        "seed": result.options.seed,
        "heading_deg": result.options.heading_deg,
        "profile": result.options.profile,
        "ablation": result.options.ablation,
        **result.outcome.document(),
        "route_scenes": len(result.direct.scenes) if result.direct is not None else 0,
    }


def write_sim_run(
    path: Path, result: SimResult, world_file: str | None, force: bool = False, run: int = 0
) -> None:
    """Write a recorded run as a ``routetools.run`` directory with route, back and outcome.

    ``route.json`` and ``back.json`` are written only when the scout found the resource
    (there is no direct route otherwise).
    """
    extra: dict[str, str | bytes] = {"outcome.json": dump_json(outcome_document(result, run))}
    if result.direct is not None and result.back is not None:
        extra["route.json"] = dumps_route(result.direct)
        extra["back.json"] = dumps_route(result.back)
    write_run(path, result.to_run(world_file), extra_files=extra, force=force)


Combination = tuple[str, str]
"""A (profile, ablation) pair."""

_WORKER: dict[str, Any] = {}


def _init(worlds: Sequence[World], files: Sequence[str | None], options: SimOptions,
          keep_dir: str | None, combinations: Sequence[Combination]) -> None:
    _WORKER.update(worlds=worlds, files=files, options=options, keep_dir=keep_dir,
                   combinations=combinations)


def _one(task: tuple[int, RunSpec]) -> tuple[tuple[int, RunSpec], RunResult, dict[str, Any]]:
    combo, spec = task
    world = _WORKER["worlds"][spec.world_index]
    keep_dir = _WORKER["keep_dir"]
    combinations = _WORKER["combinations"]
    profile, ablation = combinations[combo]
    options = replace(
        _WORKER["options"],
        seed=spec.seed,
        heading_deg=spec.heading_deg,
        record=keep_dir is not None,
        profile=profile,
        ablation=ablation,
    )
    result = simulate(world, options)
    if keep_dir is not None:
        name = f"{spec.world_index + 1:02d}-{world.name}-run{spec.run}"
        where = Path(keep_dir)
        if len(combinations) > 1:
            where = where / f"{profile}-{ablation}"
            where.mkdir(exist_ok=True)
        write_sim_run(where / name, result, _WORKER["files"][spec.world_index], run=spec.run)
    return task, result.result_row(spec.run), outcome_document(result, spec.run)


def run_experiment(
    worlds: Sequence[World],
    options: SimOptions,
    runs: int = 5,
    jobs: int | None = None,
    world_files: Sequence[str | None] | None = None,
    keep_runs_dir: Path | None = None,
    on_done: Callable[[int], None] | None = None,
    combinations: Sequence[Combination] | None = None,
) -> ExperimentResult:
    """Simulate every world ``runs`` times (evenly spaced headings) on a pool of processes.

    ``combinations`` lists the (profile, ablation) pairs to run, each over every world and
    run (default: ``options``' own); every combination uses the same run seeds, so they
    are compared on the same worlds, headings and noise seeds. ``options.seed`` seeds the
    whole experiment; each run's seed is derived from it, the world's index and the run
    number, so results do not depend on ``jobs``. Rows come back in task order
    (combination, world, run). ``on_done`` is called with the number of runs finished.
    """
    files = list(world_files) if world_files is not None else [None] * len(worlds)
    combos = list(combinations or [(options.profile, options.ablation)])
    specs = run_specs(len(worlds), runs, options.seed)
    tasks = [(c, spec) for c in range(len(combos)) for spec in specs]
    jobs = max(1, jobs or os.cpu_count() or 1)
    keep = str(keep_runs_dir) if keep_runs_dir is not None else None
    rows: list[tuple[tuple[int, RunSpec], RunResult, dict[str, Any]]] = []
    args = (worlds, files, options, keep, combos)
    if jobs == 1 or len(tasks) <= 1:
        _init(*args)
        for task in tasks:
            rows.append(_one(task))
            if on_done:
                on_done(len(rows))
    else:
        # workers ignore Ctrl-C and end quietly on SIGTERM; the command unwinds and cleans up
        pool = multiprocessing.get_context("fork").Pool(
            jobs, initializer=worker_init, initargs=(_init, *args)
        )
        try:
            for row in pool.imap_unordered(_one, tasks, chunksize=1):
                rows.append(row)
                if on_done:
                    on_done(len(rows))
            pool.close()
        except BaseException:
            pool.terminate()
            raise
        finally:
            # no worker outlives the experiment, whether it succeeded, failed or was stopped
            pool.join()
    rows.sort(key=lambda item: (item[0][0], item[0][1].world_index, item[0][1].run))
    return ExperimentResult(
        results=tuple(r for _, r, _ in rows), outcomes=tuple(o for _, _, o in rows)
    )


def results_csv(results: Sequence[RunResult]) -> str:
    """``results.csv`` text, columns exactly :data:`RESULT_COLUMNS`."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(RESULT_COLUMNS)
    for r in results:
        writer.writerow(
            [r.world, r.run, r.seed, f"{r.heading_deg:g}", r.category.value, r.passes,
             r.round_trips, r.returned, r.not_returned, r.ticks, r.profile, r.ablation,
             r.returned_by_route, r.fallback_ticks]
        )
    return out.getvalue()


def write_experiment(
    path: Path,
    worlds: Sequence[World],
    world_files: Sequence[str | None],
    options: SimOptions,
    runs: int,
    jobs: int | None = None,
    keep_runs: bool = False,
    force: bool = False,
    on_done: Callable[[int], None] | None = None,
    combinations: Sequence[Combination] | None = None,
) -> ExperimentResult:
    """Run the experiment and write ``results.csv``, ``table1.md``, ``ablation.md``,
    ``ablation.csv``, ``outcomes.json`` and ``meta.json`` (and ``runs/`` with
    ``keep_runs``) into ``path``, atomically.

    ``table1.md`` is the paper's Table 1 for the first combination (the headline);
    the ablation files have one row per combination.
    """
    combos = list(combinations or [(options.profile, options.ablation)])
    with atomic_directory(Path(path), force=force) as tmp:
        keep_dir = tmp / "runs" if keep_runs else None
        if keep_dir is not None:
            keep_dir.mkdir()
        result = run_experiment(
            worlds, options, runs=runs, jobs=jobs, world_files=world_files,
            keep_runs_dir=keep_dir, on_done=on_done, combinations=combos,
        )
        headline = [r for r in result.results if (r.profile, r.ablation) == combos[0]]
        ablations = ablation_table(result.results)
        texts = {
            "results.csv": results_csv(result.results),
            "table1.md": f"Profile {combos[0][0]}, ablation {combos[0][1]}.\n\n"
            + table1_markdown(table1(headline)),
            "ablation.md": ablation_markdown(ablations),
            "ablation.csv": ablation_csv(ablations),
            "outcomes.json": dump_json(list(result.outcomes)),
        }
        for name, text in texts.items():
            (tmp / name).write_text(text, encoding="utf-8")
        meta = {
            "format": "routetools.sim.experiment",
            "version": 1,
            "routetools_version": __version__,
            "seed": options.seed,
            "runs": runs,
            "min_period_ticks": options.control.min_period_ticks,
            "combinations": [{"profile": p, "ablation": a} for p, a in combos],
            "options": options.document(),
            "worlds": [
                {"name": w.name, "file": f, "world": world_document(w)}
                for w, f in zip(worlds, world_files, strict=True)
            ],
            "headings_deg": [round(r * 360.0 / runs, 6) % 360.0 for r in range(runs)],
            "files": [*texts, "meta.json"] + (["runs/"] if keep_runs else []),
        }
        (tmp / "meta.json").write_text(dump_json(meta), encoding="utf-8")
    return result
