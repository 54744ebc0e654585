"""`routetools replay` command."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, TypeVar

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    SCHEDULER_OPTION,
    check_scheduler_jobs,
    counted,
    print_json,
    progress_bar,
    stdout_console,
    usage_errors,
)

if TYPE_CHECKING:  # imported by the command when it runs (start-up time)
    from rich.console import Console

    from routetools.model import Route
    from routetools.replay import Replay, ReplayResult, Sweep


RoutePath = Annotated[
    Path, typer.Argument(metavar="ROUTE", help="The route to follow (routetools.route).")
]
RunDirs = Annotated[
    list[Path], typer.Argument(metavar="RUN_DIR...", help="Run directories to replay on.")
]
ReverseFirst = Annotated[
    bool,
    typer.Option("--reverse", help="Reverse the (direct) route first; min_period is then a key."),
]
PassNumber = Annotated[
    int | None,
    typer.Option("--pass", min=1, help="Replay only this pass (leg, 1-based) of each run."),
]
SceneConfigPath = Annotated[
    Path | None, typer.Option("--config", help="Scene configuration file (.toml or .yaml).")
]
SetItems = Annotated[
    list[str] | None,
    typer.Option("--set", metavar="KEY=VALUE", help="Override a setting (repeatable)."),
]
SweepItems = Annotated[
    list[str] | None,
    typer.Option("--sweep", metavar="KEY=V1,V2,...", help="Sweep a setting (repeatable)."),
]
Jobs = Annotated[
    int | None, typer.Option("--jobs", "-j", min=1, help="Worker processes (default: all cores).")
]
Explain = Annotated[
    bool, typer.Option("--explain", help="Record every relation checked in reasons.")
]

Replayed = TypeVar("Replayed")


def register(app: typer.Typer) -> None:
    """Add the `replay` command to the root app."""
    app.command()(replay)


def replay(
    route_path: RoutePath,
    runs: RunDirs,
    output: Annotated[Path, typer.Option("--output", "-o", help="Output directory.")],
    reverse: ReverseFirst = False,
    pass_number: PassNumber = None,
    from_tick: Annotated[int | None, typer.Option(min=0, help="First tick to replay.")] = None,
    to_tick: Annotated[int | None, typer.Option(min=0, help="Last tick to replay.")] = None,
    scene_config: SceneConfigPath = None,
    set_items: SetItems = None,
    sweep_items: SweepItems = None,
    jobs: Jobs = None,
    explain: Explain = False,
    scheduler: Annotated[str | None, SCHEDULER_OPTION] = None,
    quiet: bool = QUIET_OPTION,
    force: bool = FORCE_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Follow a route over runs' logged observations; with --sweep, tune settings.

    One run and no --sweep: OUT_DIR gets timeline.parquet, outcome.json and route.json,
    and a summary is printed. Several runs or --sweep: OUT_DIR/sweep.csv has one row per
    combination of settings and run.
    """
    from routetools import api
    from routetools.replay import combinations

    check_scheduler_jobs(scheduler, jobs)
    settings, sweeps = _settings(scene_config, set_items, sweep_items, reverse)
    if len(runs) == 1 and not sweeps:
        replayed = _with_bar(
            quiet,
            "ticks",
            "replaying",
            None,
            lambda start, advance: api.replay_route(
                route_path,
                runs[0],
                scene_config=scene_config,
                settings=settings,
                reverse=reverse,
                explain=explain,
                out_dir=output,
                force=force,
                on_start=start,
                progress=advance,
                pass_number=pass_number,
                from_tick=from_tick,
                to_tick=to_tick,
            ),
        )
        _print_replay(replayed, route_path, runs[0], output, json_output)
        return

    from routetools.executor import open_executor

    total = len(runs) * len(combinations(sweeps))
    with open_executor(scheduler, jobs) as executor:
        sweep = _with_bar(
            quiet,
            "replays",
            "sweeping",
            total,
            lambda _, advance: api.replay_sweep(
                route_path,
                runs,
                sweeps,
                output,
                scene_config=scene_config,
                settings=settings,
                reverse=reverse,
                executor=executor,
                force=force,
                progress=advance,
                pass_number=pass_number,
                from_tick=from_tick,
                to_tick=to_tick,
            ),
        )
    _print_sweep(sweep, len(runs), output, json_output)


def _settings(
    scene_config: Path | None,
    set_items: list[str] | None,
    sweep_items: list[str] | None,
    reverse: bool,
) -> tuple[dict[str, str], dict[str, tuple[str, ...]]]:
    """The ``--set`` settings and the ``--sweep`` values, every key and value checked over
    the ``--config`` file (a usage error) before any input is read."""
    from routetools.replay import ReplayConfig, apply_settings, parse_assignments, parse_sweeps
    from routetools.scene import load_scene_config

    base = load_scene_config(scene_config)  # --set and --sweep apply over it
    with usage_errors():
        settings = parse_assignments(set_items or [])
        sweeps = parse_sweeps(sweep_items or [])
        apply_settings(base, ReplayConfig(), settings, sweeps, reverse)
    return settings, sweeps


def _with_bar(
    quiet: bool,
    unit: str,
    description: str,
    total: int | None,
    work: Callable[[Callable[[int], None], Callable[[int], None]], Replayed],
) -> Replayed:
    """``work(on_start, advance)`` with a progress bar on stderr: ``total`` items of
    ``unit`` (or the total that ``on_start`` is given), ``advance`` counting those done."""
    with progress_bar(quiet, unit=unit) as bar:
        task = bar.add_task(description, total=total)
        return work(
            lambda total: bar.update(task, total=total), lambda n: bar.update(task, advance=n)
        )


def _print_replay(
    replayed: Replay, route_path: Path, run: Path, output: Path, json_output: bool
) -> None:
    """One replay's ``--json`` document on stdout, or its summary."""
    if json_output:
        from routetools.replay.files import route_summary

        print_json(
            {
                "output": str(output),
                **replayed.document(),
                "route": route_summary(replayed.route, str(route_path)),
                "run": str(run),
            }
        )
    else:
        _print_summary(stdout_console(), replayed.route, replayed.result, output)


def _print_sweep(sweep: Sweep, runs: int, output: Path, json_output: bool) -> None:
    """A sweep's ``--json`` counts on stdout, or its line."""
    if json_output:
        print_json(
            {
                "output": str(output),
                "rows": len(sweep.rows),
                "combinations": sweep.combinations,
                "runs": runs,
                "followed": sweep.followed,
                "reached_goal": sweep.reached_goal,
            }
        )
        return
    stdout_console().print(
        f"wrote {output}/sweep.csv: {counted(len(sweep.rows), 'row')} "
        f"({counted(sweep.combinations, 'combination')} x "
        f"{counted(runs, 'run')}); route followed to the goal in {sweep.followed}; "
        f"the log reached the goal in {sweep.reached_goal}."
    )


def _print_summary(console: Console, route: Route, result: ReplayResult, output: Path) -> None:
    from rich.table import Table

    from routetools.scene import landmark_label

    recognised = {r.scene: r.tick for r in result.recognised}
    table = Table(title=f"replay of a {route.kind.value} route to the {route.goal.value}")
    table.add_column("scene", justify="right")
    table.add_column("reference")
    table.add_column("period", justify="right")
    table.add_column("recognised at tick", justify="right")
    for index, scene in enumerate(route.scenes):
        mark = str(recognised[index]) if index in recognised else "-"
        if result.lost is not None and result.lost.scene == index:
            mark += f"  lost at {result.lost.tick}"
        table.add_row(str(index), landmark_label(scene.reference), str(scene.period_ticks), mark)
    console.print(table)
    console.print(
        f"followed: {'yes' if result.followed else 'no'} (the route "
        f"{'led' if result.followed else 'did not lead'} to the {route.goal.value})."
    )
    if result.reached_goal:
        console.print(
            f"log reached the goal at tick {result.goal_tick} ({result.goal_how}); "
            f"{result.scenes_recognised} of {result.scene_count} scenes recognised."
        )
        if result.lost is not None:
            console.print(
                f"lost at scene {result.lost.scene}, tick {result.lost.tick}: {result.lost.why}"
            )
    elif result.lost is not None:
        console.print(
            f"lost at scene {result.lost.scene}, tick {result.lost.tick}: {result.lost.why}"
        )
    else:
        console.print(
            f"the run ended before the goal; {result.scenes_recognised} of "
            f"{result.scene_count} scenes recognised."
        )
    console.print(f"wrote {output} (timeline.parquet, outcome.json, route.json)")
