"""``sim sensitivity``: the experiment over a grid of run settings, per ablation.

Each ``--sweep KEY=V1,V2,...`` names a run setting and its values; the grid is their
product (the last key varying fastest). Every grid point runs every ablation over every
world and run, on the same run seeds (a paired design: only the settings differ). A key
is a setting of the run (``noise_scale``, ``displace_cells``, ``base_view_cells``), of the
robot error model (:class:`~routetools.sim.robot.RobotErrors`: ``compass_iron_deg``...),
of the controller (:class:`~routetools.sim.config.ControlConfig`) or of the animat
(:class:`~routetools.model.world.AnimatConfig`, set in every world).

Each grid point and ablation gives a row: return rate, full success, route share and
scenes share, each with its 95% Wilson interval, and the two-sided Fisher exact p of the
return rate and of full success against the ablation ``none`` at the same point.
"""

from __future__ import annotations

import csv
import enum
import io
import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from routetools.errors import Param, SimError
from routetools.executor import Executor, executor_or_local, run_ordered
from routetools.io.files import atomic_directory, dump_json
from routetools.io.worldfile import world_document
from routetools.model.outcome import (
    HEADLINE_COLUMNS,
    AblationRow,
    RunResult,
    ablation_table,
    headline_cells,
    proportion_text,
)
from routetools.model.world import AnimatConfig, World
from routetools.sim.choices import Ablation
from routetools.sim.config import ControlConfig, SimOptions
from routetools.sim.experiment import RunSpec, results_csv, run_specs
from routetools.sim.robot import RobotErrors
from routetools.sim.simulate import simulate

SENSITIVITY_FORMAT = "routetools.sim.sensitivity"

RUN_KEYS = ("noise_scale", "displace_cells", "base_view_cells")
"""The settings of :class:`SimOptions` that can be swept."""

Point = tuple[tuple[str, float], ...]
"""A grid point: ``(key, value)`` pairs in the order of the sweeps."""


class SettingPlace(enum.StrEnum):
    """Where a key a sweep names is set: the run's options, the robot error model, the
    control settings or the world's animat."""

    RUN = "run"
    ROBOT = "robot"
    CONTROL = "control"
    ANIMAT = "animat"


def setting_keys() -> dict[str, SettingPlace]:
    """Every key a sweep may name, with where it is set."""
    keys = dict.fromkeys(RUN_KEYS, SettingPlace.RUN)
    for where, record in ((SettingPlace.ROBOT, RobotErrors), (SettingPlace.CONTROL, ControlConfig)):
        keys.update({f.name: where for f in fields(record)})
    keys.update(dict.fromkeys((f.name for f in fields(AnimatConfig)), SettingPlace.ANIMAT))
    return keys


def parse_sweeps(items: Sequence[str]) -> dict[str, tuple[float, ...]]:
    """``KEY=V1,V2,...`` strings into ``{key: values}`` in the given order (numbers only;
    every key a run setting of :func:`setting_keys`)."""
    known = setting_keys()
    out: dict[str, tuple[float, ...]] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        parts = [v.strip() for v in raw.split(",") if v.strip()]
        if not sep or not key or not parts:
            raise SimError(
                Param("sweeps", item),
                " is not KEY=V1,V2,...; write e.g. ",
                Param("sweeps", "displace_cells=0,15,30"),
                ".",
            )
        if key not in known:
            raise SimError(
                Param("sweeps", item),
                f": {key!r} is not a run setting; sweep one of {', '.join(sorted(known))}.",
            )
        if key in out:
            raise SimError(
                Param("sweeps"), f" names {key!r} twice; give all its values in one option."
            )
        try:
            values = tuple(float(v) for v in parts)
        except ValueError:
            raise SimError(
                Param("sweeps", item), f": every value of {key!r} must be a number."
            ) from None
        if any(not math.isfinite(v) for v in values) or len(set(values)) != len(values):
            raise SimError(
                Param("sweeps", item), f": the values of {key!r} must be finite and distinct."
            )
        out[key] = values
    return out


def grid(sweeps: Mapping[str, Sequence[float]]) -> list[Point]:
    """Every combination of swept values, the last key varying fastest."""
    keys = list(sweeps)
    return [tuple(zip(keys, vs, strict=True)) for vs in itertools.product(*sweeps.values())]


def _typed(record: object, key: str, value: float) -> float:
    current = getattr(record, key)
    return int(value) if isinstance(current, int) and float(value).is_integer() else value


def apply_point(world: World, options: SimOptions, point: Point) -> tuple[World, SimOptions]:
    """The world and options of one grid point (each setting checked as it is set)."""
    where = setting_keys()
    for key, value in point:
        changes: dict[str, Any] = {key: value}
        if where[key] is SettingPlace.RUN:
            options = replace(options, **changes)
        elif where[key] is SettingPlace.ROBOT:
            changes = {key: _typed(options.errors, key, value)}
            options = replace(options, errors=replace(options.errors, **changes))
        elif where[key] is SettingPlace.CONTROL:
            changes = {key: _typed(options.control, key, value)}
            options = replace(options, control=replace(options.control, **changes))
        else:
            world = replace(world, animat=replace(world.animat, **changes))
    return world, options


@dataclass(frozen=True, slots=True)
class SensitivityRow:
    """One grid point and ablation: the headline figures (counted as the ablation table
    counts them), and the Fisher p of return rate and full success against ablation
    ``none`` at the same point (``None`` for ``none`` itself, or when it was not run)."""

    point: Point
    figures: AblationRow
    return_p: float | None
    full_success_p: float | None


@dataclass(frozen=True, slots=True)
class SensitivityStudy:
    """Every run of a study (with its grid point) and the rows of ``sensitivity.csv``."""

    keys: tuple[str, ...]
    points: tuple[Point, ...]
    ablations: tuple[Ablation, ...]
    runs: tuple[tuple[int, RunResult], ...]
    """``(index of the grid point, result)``, by point, ablation, world and run."""
    where: tuple[str, ...] = ()

    def rows(self) -> tuple[SensitivityRow, ...]:
        """One row per grid point and ablation (in grid order, ablations as given)."""
        from routetools.report.compare import p_value

        out = []
        for index, point in enumerate(self.points):
            # runs come by ablation within a point, so the table's rows are in their order
            figures = ablation_table([r for i, r in self.runs if i == index])
            none = next((f for f in figures if f.ablation == Ablation.NONE), None)
            for row in figures:
                if none is None or row is none:
                    out.append(SensitivityRow(point, row, None, None))
                    continue
                out.append(
                    SensitivityRow(
                        point,
                        row,
                        p_value(row.return_rate, none.return_rate),
                        p_value(row.full_success_rate, none.full_success_rate),
                    )
                )
        return tuple(out)


@dataclass(frozen=True, slots=True)
class _Context:
    worlds: tuple[World, ...]
    options: SimOptions
    points: tuple[Point, ...]
    ablations: tuple[Ablation, ...]


_Task = tuple[int, int, RunSpec]
"""(grid point index, ablation index, run)."""


def _run_task(context: _Context, task: _Task) -> RunResult:
    point, ablation, spec = task
    world, options = apply_point(
        context.worlds[spec.world_index], context.options, context.points[point]
    )
    options = replace(
        options,
        seed=spec.seed,
        heading_deg=spec.heading_deg,
        record=False,
        ablation=context.ablations[ablation],
    )
    return simulate(world, options).result_row(spec.run)


def run_sensitivity(
    worlds: Sequence[World],
    options: SimOptions,
    sweeps: Mapping[str, Sequence[float]],
    ablations: Sequence[Ablation] = (Ablation.NONE,),
    runs: int = 5,
    jobs: int | None = None,
    on_done: Callable[[int], None] | None = None,
    executor: Executor | None = None,
) -> SensitivityStudy:
    """Run every world ``runs`` times (evenly spaced headings, seeds from ``options.seed``
    as in an experiment) for every grid point of ``sweeps`` and every ablation, on
    ``executor`` (default: a local pool of ``jobs`` processes). Every setting of every grid
    point is checked before the first run starts."""
    if not worlds:
        raise SimError("a sensitivity study needs at least one world.")
    if runs < 1:
        raise SimError(Param("runs"), f" must be at least 1, got {runs}.")
    if not ablations:
        raise SimError("a sensitivity study needs at least one ablation.")
    points = tuple(grid(sweeps))
    for point in points:
        for world in worlds:
            apply_point(world, options, point)
    specs = run_specs(len(worlds), runs, options.seed)
    tasks: list[_Task] = [
        (p, a, spec) for p in range(len(points)) for a in range(len(ablations)) for spec in specs
    ]
    context = _Context(tuple(worlds), options, points, tuple(ablations))
    with executor_or_local(executor, jobs) as running:
        rows, where = run_ordered(running, _run_task, context, tasks, on_done=on_done)
    return SensitivityStudy(
        keys=tuple(sweeps),
        points=points,
        ablations=tuple(ablations),
        runs=tuple((task[0], row) for task, row in zip(tasks, rows, strict=True)),
        where=tuple(where),
    )


def _value(value: float) -> str:
    return f"{value:g}"


def study_results_csv(study: SensitivityStudy) -> str:
    """``results.csv`` of a study: an experiment's columns, then one per swept key."""
    base = results_csv([row for _, row in study.runs]).splitlines()
    lines = [base[0] + "".join(f",{k}" for k in study.keys)]
    for line, (index, _) in zip(base[1:], study.runs, strict=True):
        lines.append(line + "".join(f",{_value(v)}" for _, v in study.points[index]))
    return "\n".join(lines) + "\n"


def sensitivity_columns(keys: Sequence[str]) -> list[str]:
    """Columns of ``sensitivity.csv``."""
    return [
        *keys,
        "ablation",
        "runs",
        *HEADLINE_COLUMNS,
        "return_rate_fisher_p",
        "full_success_fisher_p",
    ]


def sensitivity_csv(keys: Sequence[str], rows: Sequence[SensitivityRow]) -> str:
    """``sensitivity.csv``: a row per grid point and ablation (p-values in full precision,
    empty where not tested)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(sensitivity_columns(keys))
    for row in rows:
        writer.writerow(
            [
                *(_value(v) for _, v in row.point),
                row.figures.ablation,
                row.figures.runs,
                *headline_cells(row.figures),
                "" if row.return_p is None else repr(row.return_p),
                "" if row.full_success_p is None else repr(row.full_success_p),
            ]
        )
    return out.getvalue()


def _p(value: float | None) -> str:
    return "-" if value is None else f"{value:.3g}"


def sensitivity_markdown(keys: Sequence[str], rows: Sequence[SensitivityRow]) -> str:
    """``sensitivity.md``: the rows as a Markdown table, with what the columns count."""
    head = [
        *keys,
        "ablation",
        "runs",
        "return rate",
        "p",
        "full success",
        "p",
        "route share",
        "scenes share",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        f = row.figures
        cells = [
            *(_value(v) for _, v in row.point),
            f.ablation,
            str(f.runs),
            proportion_text(f.return_rate),
            _p(row.return_p),
            proportion_text(f.full_success_rate),
            _p(row.full_success_p),
            proportion_text(f.route_share),
            proportion_text(f.scenes_share),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    lines += [
        "",
        "Return rate: returned / all round trips; full success: `full` or `full_late` runs; "
        "route share: returned round trips with no fallback, of those returned; scenes share: "
        "returned round trips whose homing matched the reverse route's last scene before the "
        "base came into view, of those returned. All over the runs not `never_found`; "
        "intervals are 95% Wilson; p: two-sided Fisher exact test against ablation `none` at "
        "the same grid point (same worlds and seeds).",
    ]
    return "\n".join(lines) + "\n"


def write_sensitivity(
    path: Path,
    worlds: Sequence[World],
    world_files: Sequence[str | None],
    options: SimOptions,
    sweeps: Mapping[str, Sequence[float]],
    ablations: Sequence[Ablation] = (Ablation.NONE,),
    runs: int = 5,
    jobs: int | None = None,
    force: bool = False,
    on_done: Callable[[int], None] | None = None,
    executor: Executor | None = None,
) -> SensitivityStudy:
    """Run the study and write ``results.csv``, ``sensitivity.csv``, ``sensitivity.md``,
    ``sensitivity.{png,pdf,svg}`` and ``meta.json`` into ``path``, atomically."""
    from routetools.report.sensitivity import save_sensitivity_figure

    with atomic_directory(Path(path), force=force) as tmp:
        study = run_sensitivity(worlds, options, sweeps, ablations, runs, jobs, on_done, executor)
        rows = study.rows()
        texts = {
            "results.csv": study_results_csv(study),
            "sensitivity.csv": sensitivity_csv(study.keys, rows),
            "sensitivity.md": sensitivity_markdown(study.keys, rows),
        }
        for name, text in texts.items():
            (tmp / name).write_text(text, encoding="utf-8")
        figures = save_sensitivity_figure(tmp / "sensitivity.csv", tmp, ("png", "pdf", "svg"))
        meta = {
            "format": SENSITIVITY_FORMAT,
            "version": 1,
            "seed": options.seed,
            "runs": runs,
            "sweeps": {k: list(v) for k, v in sweeps.items()},
            "ablations": list(ablations),
            "options": options.document(),
            "worlds": [
                {"name": w.name, "file": f, "world": world_document(w)}
                for w, f in zip(worlds, world_files, strict=True)
            ],
            "files": [*texts, *figures, "meta.json"],
        }
        (tmp / "meta.json").write_text(dump_json(meta), encoding="utf-8")
    return study
