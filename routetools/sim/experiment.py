"""The paper's experiment: every world, several runs in evenly spaced directions, Table 1."""

from __future__ import annotations

import csv
import io
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from routetools._version import __version__
from routetools.errors import Param, SimError
from routetools.executor import Executor, executor_or_local, run_ordered
from routetools.io.files import atomic_directory, dump_json
from routetools.io.routefile import dumps_route
from routetools.io.rundir import write_run
from routetools.io.worldfile import world_document
from routetools.model import Run
from routetools.model.outcome import (
    RESULT_COLUMNS,
    RunResult,
    ablation_csv,
    ablation_markdown,
    ablation_table,
    table1,
    table1_markdown,
)
from routetools.model.world import World
from routetools.sim.choices import Ablation, Profile
from routetools.sim.config import SimOptions
from routetools.sim.simulate import SimResult, simulate


@dataclass(frozen=True, slots=True)
class RunSpec:
    """One run of an experiment."""

    world_index: int
    run: int
    seed: int
    heading_deg: float


@dataclass(frozen=True, slots=True)
class ExperimentResult:
    """Every run's result row (sorted by combination, world, then run), its outcome document
    and where it ran."""

    results: tuple[RunResult, ...]
    outcomes: tuple[dict[str, Any], ...]
    where: tuple[str, ...] = ()
    """Which worker ran each run (see :meth:`routetools.executor.Executor.run`)."""


def run_seed(seed: int, world_index: int, run: int) -> int:
    """The seed of one run, derived deterministically from the experiment's seed."""
    state = np.random.SeedSequence([seed, world_index, run]).generate_state(1)[0]
    return int(state) % (2**31)


def check_runs(runs: int) -> int:
    """``runs`` when it is a number of runs per world (>= 1): with none, every rate of the
    experiment would be 0 of 0."""
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise SimError(Param("runs"), f" must be an integer >= 1 (runs per world), got {runs!r}.")
    return runs


def run_specs(world_count: int, runs: int, seed: int) -> list[RunSpec]:
    """The runs of an experiment: ``runs`` evenly spaced start headings per world."""
    check_runs(runs)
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


def sim_run_files(
    result: SimResult, world_file: str | None, run: int = 0
) -> tuple[Run, dict[str, str | bytes]]:
    """A recorded run as a ``routetools.run`` and the files beside it: ``outcome.json``,
    and ``route.json`` and ``back.json`` when the scout found the resource (there is no
    direct route otherwise)."""
    extra: dict[str, str | bytes] = {"outcome.json": dump_json(outcome_document(result, run))}
    if result.direct is not None and result.back is not None:
        extra["route.json"] = dumps_route(result.direct)
        extra["back.json"] = dumps_route(result.back)
    return result.to_run(world_file), extra


def write_sim_run(
    path: Path, result: SimResult, world_file: str | None, force: bool = False, run: int = 0
) -> None:
    """Write a recorded run as a ``routetools.run`` directory with route, back and outcome
    (:func:`sim_run_files`)."""
    recorded, extra = sim_run_files(result, world_file, run)
    write_run(path, recorded, extra_files=extra, force=force)


Combination = tuple[Profile, Ablation]
"""A (profile, ablation) pair."""


@dataclass(frozen=True, slots=True)
class _Context:
    """What every run of an experiment shares (sent once to each worker)."""

    worlds: tuple[World, ...]
    files: tuple[str | None, ...]
    options: SimOptions
    record: bool
    combinations: tuple[Combination, ...]


_Outcome = tuple[RunResult, dict[str, Any], "tuple[Run, dict[str, str | bytes]] | None"]


def _simulate_task(context: _Context, task: tuple[int, RunSpec]) -> _Outcome:
    """One run: its result row, its outcome document, and with ``record`` its files (the
    caller writes them: workers write nothing)."""
    combo, spec = task
    profile, ablation = context.combinations[combo]
    options = replace(
        context.options,
        seed=spec.seed,
        heading_deg=spec.heading_deg,
        record=context.record,
        profile=profile,
        ablation=ablation,
    )
    result = simulate(context.worlds[spec.world_index], options)
    files = (
        sim_run_files(result, context.files[spec.world_index], spec.run) if context.record else None
    )
    return result.result_row(spec.run), outcome_document(result, spec.run), files


def run_experiment(
    worlds: Sequence[World],
    options: SimOptions,
    runs: int = 5,
    jobs: int | None = None,
    world_files: Sequence[str | None] | None = None,
    keep_runs_dir: Path | None = None,
    on_done: Callable[[int], None] | None = None,
    combinations: Sequence[Combination] | None = None,
    executor: Executor | None = None,
) -> ExperimentResult:
    """Simulate every world ``runs`` times (evenly spaced headings) on ``executor`` (default:
    a local pool of ``jobs`` processes, all cores when ``None``).

    ``combinations`` lists the (profile, ablation) pairs to run, each over every world and
    run (default: ``options``' own); every combination uses the same run seeds, so they
    are compared on the same worlds, headings and noise seeds. ``options.seed`` seeds the
    whole experiment; each run's seed is derived from it, the world's index and the run
    number, so results depend neither on ``jobs`` nor on the executor. Rows come back in
    task order (combination, world, run). ``on_done`` is called with the number of runs
    finished. With ``keep_runs_dir`` every run directory is written there (by this
    process, as the runs arrive).
    """
    files = tuple(world_files) if world_files is not None else (None,) * len(worlds)
    combos = tuple(combinations or [(options.profile, options.ablation)])
    specs = run_specs(len(worlds), runs, options.seed)
    tasks = [(c, spec) for c in range(len(combos)) for spec in specs]
    context = _Context(tuple(worlds), files, options, keep_runs_dir is not None, combos)

    def store(index: int, outcome: _Outcome) -> tuple[RunResult, dict[str, Any]]:
        row, document, recorded = outcome
        if recorded is not None and keep_runs_dir is not None:
            combo, spec = tasks[index]
            where = Path(keep_runs_dir)
            if len(combos) > 1:
                where = where / f"{combos[combo][0]}-{combos[combo][1]}"
            name = f"{spec.world_index + 1:02d}-{worlds[spec.world_index].name}-run{spec.run}"
            write_run(where / name, recorded[0], extra_files=recorded[1])
        return row, document

    with executor_or_local(executor, jobs) as running:
        rows, where = run_ordered(
            running, _simulate_task, context, tasks, on_done=on_done, store=store
        )
    return ExperimentResult(
        results=tuple(r for r, _ in rows), outcomes=tuple(o for _, o in rows), where=tuple(where)
    )


def results_csv(results: Sequence[RunResult]) -> str:
    """``results.csv`` text, columns exactly :data:`RESULT_COLUMNS`."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(RESULT_COLUMNS)
    for r in results:
        writer.writerow(
            [
                r.world,
                r.run,
                r.seed,
                f"{r.heading_deg:g}",
                r.category.value,
                r.passes,
                r.round_trips,
                r.returned,
                r.not_returned,
                r.ticks,
                r.profile,
                r.ablation,
                r.returned_by_route,
                r.fallback_ticks,
                r.returned_by_scenes,
            ]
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
    executor: Executor | None = None,
) -> ExperimentResult:
    """Run the experiment (on ``executor``, default a local pool of ``jobs``) and write
    ``results.csv``, ``table1.md``, ``ablation.md``, ``ablation.csv``, ``outcomes.json``
    and ``meta.json`` (and ``runs/`` with ``keep_runs``) into ``path``, atomically.

    ``table1.md`` is the paper's Table 1 for the first combination (the headline);
    the ablation files have one row per combination.
    """
    combos = list(combinations or [(options.profile, options.ablation)])
    with atomic_directory(Path(path), force=force) as tmp:
        keep_dir = tmp / "runs" if keep_runs else None
        if keep_dir is not None:
            keep_dir.mkdir()
        result = run_experiment(
            worlds,
            options,
            runs=runs,
            jobs=jobs,
            world_files=world_files,
            keep_runs_dir=keep_dir,
            on_done=on_done,
            combinations=combos,
            executor=executor,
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
