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
from routetools.model.outcome import RESULT_COLUMNS, RunResult, table1, table1_markdown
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


_WORKER: dict[str, Any] = {}


def _init(worlds: Sequence[World], files: Sequence[str | None], options: SimOptions,
          keep_dir: str | None) -> None:
    _WORKER.update(worlds=worlds, files=files, options=options, keep_dir=keep_dir)


def _one(spec: RunSpec) -> tuple[RunSpec, RunResult, dict[str, Any]]:
    world = _WORKER["worlds"][spec.world_index]
    keep_dir = _WORKER["keep_dir"]
    options = replace(
        _WORKER["options"],
        seed=spec.seed,
        heading_deg=spec.heading_deg,
        record=keep_dir is not None,
    )
    result = simulate(world, options)
    if keep_dir is not None:
        name = f"{spec.world_index + 1:02d}-{world.name}-run{spec.run}"
        write_sim_run(Path(keep_dir) / name, result, _WORKER["files"][spec.world_index],
                      run=spec.run)
    return spec, result.result_row(spec.run), outcome_document(result, spec.run)


def run_experiment(
    worlds: Sequence[World],
    options: SimOptions,
    runs: int = 5,
    jobs: int | None = None,
    world_files: Sequence[str | None] | None = None,
    keep_runs_dir: Path | None = None,
    on_done: Callable[[int], None] | None = None,
) -> ExperimentResult:
    """Simulate every world ``runs`` times (evenly spaced headings) on a pool of processes.

    ``options.seed`` seeds the whole experiment; each run's seed is derived from it, the
    world's index and the run number, so results do not depend on ``jobs``. ``on_done`` is
    called with the number of runs finished so far.
    """
    files = list(world_files) if world_files is not None else [None] * len(worlds)
    specs = run_specs(len(worlds), runs, options.seed)
    jobs = max(1, jobs or os.cpu_count() or 1)
    keep = str(keep_runs_dir) if keep_runs_dir is not None else None
    rows: list[tuple[RunSpec, RunResult, dict[str, Any]]] = []
    if jobs == 1 or len(specs) <= 1:
        _init(worlds, files, options, keep)
        for spec in specs:
            rows.append(_one(spec))
            if on_done:
                on_done(len(rows))
    else:
        context = multiprocessing.get_context("fork")
        with context.Pool(jobs, initializer=_init, initargs=(worlds, files, options, keep)) as pool:
            for row in pool.imap_unordered(_one, specs, chunksize=1):
                rows.append(row)
                if on_done:
                    on_done(len(rows))
    rows.sort(key=lambda item: (item[0].world_index, item[0].run))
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
             r.round_trips, r.returned, r.not_returned, r.ticks]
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
) -> ExperimentResult:
    """Run the experiment and write ``results.csv``, ``table1.md``, ``outcomes.json`` and
    ``meta.json`` (and ``runs/`` with ``keep_runs``) into ``path``, atomically."""
    with atomic_directory(Path(path), force=force) as tmp:
        keep_dir = tmp / "runs" if keep_runs else None
        if keep_dir is not None:
            keep_dir.mkdir()
        result = run_experiment(
            worlds, options, runs=runs, jobs=jobs, world_files=world_files,
            keep_runs_dir=keep_dir, on_done=on_done,
        )
        (tmp / "results.csv").write_text(results_csv(result.results), encoding="utf-8")
        (tmp / "table1.md").write_text(table1_markdown(table1(result.results)), encoding="utf-8")
        (tmp / "outcomes.json").write_text(dump_json(list(result.outcomes)), encoding="utf-8")
        meta = {
            "format": "routetools.sim.experiment",
            "version": 1,
            "routetools_version": __version__,
            "seed": options.seed,
            "runs": runs,
            "options": options.document(),
            "worlds": [
                {"name": w.name, "file": f, "world": world_document(w)}
                for w, f in zip(worlds, world_files, strict=True)
            ],
            "headings_deg": [round(r * 360.0 / runs, 6) % 360.0 for r in range(runs)],
            "files": ["results.csv", "table1.md", "outcomes.json", "meta.json"]
            + (["runs/"] if keep_runs else []),
        }
        (tmp / "meta.json").write_text(dump_json(meta), encoding="utf-8")
    return result
