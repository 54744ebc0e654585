"""`routetools sim ...` commands."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Literal, TypeVar

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    SCHEDULER_OPTION,
    check_scheduler_jobs,
    checked_by,
    command_group,
    counted,
    print_json,
    progress_bar,
)
from routetools.reverse.method import ReverseMethod
from routetools.sim.choices import Ablation, Profile

if TYPE_CHECKING:  # imported by the commands when they run (start-up time)
    from routetools.executor import Executor

app = command_group("The animat simulator: runs, experiments, automata, rendered recordings.")

TICKS_OPTION = typer.Option(
    min=1, help="Ticks per run (the run ends earlier when its passes are done)."
)
PASSES_OPTION = typer.Option(min=1, help="Passes of the task: out, back, out by the route, back.")
SEED_OPTION = typer.Option(min=0, help="Seed of everything random (compass, locator, odometry).")
REVERSE_METHOD_OPTION = typer.Option(
    "--reverse-method",
    help="Homing's reverse route: mirror (the paper's) or predicted (beyond the paper: the "
    "views expected where each reverse segment starts).",
)
NOISE_SCALE_OPTION = typer.Option(
    "--noise-scale",
    min=0.0,
    help="K: multiplies every error of the robot error model (1: the default model, 0: the "
    "ideal animat; docs/sim.md).",
)
DISPLACE_OPTION = typer.Option(
    "--displace-cells",
    min=0.0,
    help="At the resource, before homing, carry the animat this far in a random direction "
    "(seeded); it is not told.",
)
BASE_VIEW_OPTION = typer.Option(
    "--base-view-cells",
    min=0.0,
    help="See the base only from this near (cells; default: as its marker through the camera "
    "model).",
)
PROFILE_HELP = (
    "Which animat: paper (the paper's sensors: locator, compass, timer, range finders; no "
    "odometer) or odometry (the extension with path integration)."
)


def _profiles(text: str) -> None:
    from routetools.sim.profiles import choices_of

    choices_of("profile", text, Profile)


def _ablations(text: str) -> None:
    from routetools.sim.profiles import choices_of

    choices_of("ablation", text, Ablation)


def _runs(runs: int) -> None:
    from routetools.sim.experiment import check_runs

    check_runs(runs)


RUNS_OPTION = typer.Option(
    help="Runs per world, evenly spaced headings.", callback=checked_by(_runs)
)
Workers = Annotated[
    int | None, typer.Option(min=1, help="Worker processes (default: the number of CPUs).")
]
"""``--jobs`` of the commands that simulate many runs."""
ABLATIONS_HELP = "none, no-reverse-route, no-fallback."
ExperimentProfiles = Annotated[
    str,
    typer.Option(
        help=PROFILE_HELP + " A comma-separated list runs each.", callback=checked_by(_profiles)
    ),
]
ExperimentAblations = Annotated[
    str,
    typer.Option(
        help="Comma-separated ablations of homing to run for every profile: " + ABLATIONS_HELP,
        callback=checked_by(_ablations),
    ),
]
SensitivityAblations = Annotated[
    str,
    typer.Option(
        help="Comma-separated ablations to run at every grid point: " + ABLATIONS_HELP,
        callback=checked_by(_ablations),
    ),
]
SettingSweeps = Annotated[
    list[str],
    typer.Option(
        "--sweep",
        metavar="KEY=V1,V2,...",
        help="A run setting and its values (repeatable; the grid is their product): "
        "noise_scale, displace_cells, base_view_cells, a robot error, a control or an "
        "animat setting.",
    ),
]
KeepRuns = Annotated[
    bool, typer.Option("--keep-runs", help="Also write every run directory under runs/.")
]

Study = TypeVar("Study")


def _simulate_many(
    scheduler: str | None,
    jobs: int | None,
    quiet: bool,
    study: Callable[[Executor, Callable[[int, int], None]], Study],
) -> tuple[Study, str, float]:
    """``study(executor, on_progress)`` on the executor of ``--scheduler`` and ``--jobs``,
    with a bar of the runs done: its result, where it ran, and its seconds."""
    from routetools.executor import open_executor

    check_scheduler_jobs(scheduler, jobs)
    start = time.monotonic()
    with (
        open_executor(scheduler, jobs or os.cpu_count() or 1) as executor,
        progress_bar(quiet, unit="runs") as bar,
    ):
        task = bar.add_task("simulating", total=None)

        def done(count: int, total: int) -> None:
            bar.update(task, completed=count, total=total)

        result = study(executor, done)
        ran_on = executor.describe()
    return result, ran_on, time.monotonic() - start


def _heading(heading_deg: float) -> None:
    from routetools.sim.config import SimOptions

    SimOptions(heading_deg=heading_deg)  # refuses what the library refuses (400, not 40)


@app.command("run")
def run_command(
    world: Annotated[Path, typer.Argument(help="A world file (routetools.world YAML).")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Run directory to write.")],
    seed: Annotated[int, SEED_OPTION] = 0,
    heading: Annotated[
        float,
        typer.Option(
            help="Start heading, degrees from north, [0, 360).", callback=checked_by(_heading)
        ),
    ] = 0.0,
    ticks: Annotated[int, TICKS_OPTION] = 20000,
    passes: Annotated[int, PASSES_OPTION] = 4,
    profile: Annotated[Profile, typer.Option(help=PROFILE_HELP)] = Profile.PAPER,
    ablate: Annotated[
        Ablation, typer.Option(help="Leave out of homing: none, no-reverse-route or no-fallback.")
    ] = Ablation.NONE,
    reverse_method: Annotated[ReverseMethod, REVERSE_METHOD_OPTION] = ReverseMethod.MIRROR,
    noise_scale: Annotated[float, NOISE_SCALE_OPTION] = 1.0,
    displace_cells: Annotated[float, DISPLACE_OPTION] = 0.0,
    base_view_cells: Annotated[float | None, BASE_VIEW_OPTION] = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Simulate one foraging run and write it as a routetools.run directory."""
    from routetools.api import simulate

    with progress_bar(quiet, unit="runs") as bar:
        task = bar.add_task(f"simulating {world.stem}", total=1)
        result = simulate(
            world,
            seed,
            profile,
            heading_deg=heading,
            ticks=ticks,
            passes=passes,
            ablation=ablate,
            reverse_method=reverse_method,
            noise_scale=noise_scale,
            displace_cells=displace_cells,
            base_view_cells=base_view_cells,
            out_dir=output,
            force=force,
        )
        bar.update(task, advance=1)
    o = result.outcome
    typer.echo(
        f"wrote {output}: {o.category.value}, {counted(o.passes, 'pass')} in all (--passes "
        f"counts them from the search that found the resource on), "
        f"{counted(o.round_trips, 'round trip')} ({o.returned} returned), {o.ticks} ticks",
        err=True,
    )
    if json_output:
        from routetools.sim.experiment import outcome_document

        print_json({"output": str(output), **outcome_document(result)})


@app.command("experiment")
def experiment_command(
    worlds: Annotated[list[Path], typer.Argument(help="World files.")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Experiment directory.")],
    runs: Annotated[int, RUNS_OPTION] = 5,
    ticks: Annotated[int, TICKS_OPTION] = 20000,
    passes: Annotated[int, PASSES_OPTION] = 4,
    seed: Annotated[int, SEED_OPTION] = 0,
    jobs: Workers = None,
    keep_runs: KeepRuns = False,
    profile: ExperimentProfiles = "paper",
    ablate: ExperimentAblations = "none",
    reverse_method: Annotated[ReverseMethod, REVERSE_METHOD_OPTION] = ReverseMethod.MIRROR,
    noise_scale: Annotated[float, NOISE_SCALE_OPTION] = 1.0,
    displace_cells: Annotated[float, DISPLACE_OPTION] = 0.0,
    base_view_cells: Annotated[float | None, BASE_VIEW_OPTION] = None,
    scheduler: Annotated[str | None, SCHEDULER_OPTION] = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Run the paper's experiment: every world --runs times per profile and ablation; write
    results.csv, table1.md (the first combination) and ablation.md / ablation.csv."""
    from routetools import api
    from routetools.executor import count_where
    from routetools.model.outcome import ablation_table

    experiment, ran_on, seconds = _simulate_many(
        scheduler,
        jobs,
        quiet,
        lambda executor, done: api.run_experiment(
            worlds,
            runs,
            profile,
            ablation=ablate,
            seed=seed,
            ticks=ticks,
            passes=passes,
            reverse_method=reverse_method,
            noise_scale=noise_scale,
            displace_cells=displace_cells,
            base_view_cells=base_view_cells,
            out_dir=output,
            keep_runs=keep_runs,
            force=force,
            on_progress=done,
            executor=executor,
        ),
    )
    typer.echo(
        f"wrote {output}: {counted(len(experiment.rows), 'run')} in {seconds:.1f} s", err=True
    )
    typer.echo(f"  ran on {ran_on}: {count_where(experiment.where)}", err=True)
    for row in ablation_table(experiment.rows):
        figures = ", ".join(
            f"{name} {p.value:.1%} ({p.successes}/{p.total})" if p.total else f"{name} n/a"
            for name, p in (
                ("return rate", row.return_rate),
                ("full-success rate", row.full_success_rate),
                ("route share", row.route_share),
                ("scenes share", row.scenes_share),
            )
        )
        typer.echo(f"  {row.profile}, {row.ablation}: {figures}", err=True)
    if json_output:
        print_json({"output": str(output), "runs": len(experiment.rows), **experiment.summary()})


@app.command("sensitivity")
def sensitivity_command(
    worlds: Annotated[list[Path], typer.Argument(help="World files.")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Study directory.")],
    sweep: SettingSweeps,
    ablate: SensitivityAblations = "none",
    runs: Annotated[int, RUNS_OPTION] = 5,
    ticks: Annotated[int, TICKS_OPTION] = 20000,
    passes: Annotated[int, PASSES_OPTION] = 4,
    seed: Annotated[int, SEED_OPTION] = 0,
    profile: Annotated[Profile, typer.Option(help=PROFILE_HELP)] = Profile.PAPER,
    reverse_method: Annotated[ReverseMethod, REVERSE_METHOD_OPTION] = ReverseMethod.MIRROR,
    noise_scale: Annotated[float, NOISE_SCALE_OPTION] = 1.0,
    displace_cells: Annotated[float, DISPLACE_OPTION] = 0.0,
    base_view_cells: Annotated[float | None, BASE_VIEW_OPTION] = None,
    jobs: Workers = None,
    scheduler: Annotated[str | None, SCHEDULER_OPTION] = None,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Run the experiment over a grid of run settings, per ablation; write results.csv,
    sensitivity.csv / .md (rates, Wilson intervals, Fisher p against none) and the
    sensitivity figure."""
    from routetools.api import run_sensitivity
    from routetools.executor import count_where

    study, ran_on, seconds = _simulate_many(
        scheduler,
        jobs,
        quiet,
        lambda executor, done: run_sensitivity(
            worlds,
            output,
            sweep,
            ablation=ablate,
            runs=runs,
            ticks=ticks,
            passes=passes,
            seed=seed,
            profile=profile,
            reverse_method=reverse_method,
            noise_scale=noise_scale,
            displace_cells=displace_cells,
            base_view_cells=base_view_cells,
            force=force,
            on_progress=done,
            executor=executor,
        ),
    )
    typer.echo(
        f"wrote {output}: {len(study.runs)} runs over {len(study.points)} grid points in "
        f"{seconds:.1f} s",
        err=True,
    )
    typer.echo(f"  ran on {ran_on}: {count_where(study.where)}", err=True)
    if json_output:
        print_json(
            {
                "output": str(output),
                "runs": len(study.runs),
                "grid_points": len(study.points),
                "keys": list(study.keys),
            }
        )


@app.command("automata")
def automata_command(
    format: Annotated[
        Literal["table", "dot", "mermaid"],
        typer.Option("--format", help="Output: table, dot or mermaid."),
    ] = "table",
    profile: Annotated[Profile, typer.Option(help=PROFILE_HELP)] = Profile.PAPER,
    automaton: Annotated[
        str | None,
        typer.Option(
            help="Only this automaton (e.g. forage); with --format mermaid one bare diagram, "
            "as a .mmd file holds it."
        ),
    ] = None,
) -> None:
    """Print the controller's automata (transition tables) as text, dot or mermaid
    (Markdown: one fenced diagram per automaton)."""
    from routetools.sim.automata import to_dot, to_mermaid, to_mermaid_diagram
    from routetools.sim.profiles import profile_automata

    automata = profile_automata(profile)
    if automaton is not None:
        if automaton not in automata:
            from routetools.cli.common import UsageProblem

            raise UsageProblem(
                f"--automaton {automaton!r} is not an automaton of the {profile} "
                f"profile; choose one of {', '.join(automata)}."
            )
        automata = {automaton: automata[automaton]}

    if format == "dot":
        typer.echo(to_dot(automata), nl=False)
    elif format == "mermaid" and automaton is not None:
        typer.echo(to_mermaid_diagram(automata[automaton]), nl=False)
    elif format == "mermaid":
        typer.echo(to_mermaid(automata), nl=False)
    else:
        for table in automata.values():
            typer.echo(f"# {table.name} (level {int(table.level)}): {table.description}")
            typer.echo(f"initial: {table.initial}; final: {', '.join(table.finals) or '-'}")
            for tag in dict.fromkeys(t for _, t in table.state_tags):
                tagged = [state for state, t in table.state_tags if t is tag]
                typer.echo(f"{tag.value}: {', '.join(tagged)}")
            for row in table.transitions:
                actions = ", ".join(row.actions) or "-"
                typer.echo(
                    f"  {row.state:<18} {row.condition:<28} -> {row.next_state:<18} / {actions}"
                )
            typer.echo("")


from routetools.cli import render as render_cli  # noqa: E402

render_cli.register(app)
