"""`routetools scene ...` commands."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from routetools.cli.common import (
    FORCE_OPTION,
    JSON_OPTION,
    QUIET_OPTION,
    checked_by,
    command_group,
    counted,
    json_to_stdout,
    print_json,
    stderr_console,
    usage_errors,
)

if TYPE_CHECKING:
    from routetools.model import Route
    from routetools.scene import SceneConfig

app = command_group("Scenes: build a direct route from a run, show a route.")

CONFIG_OPTION = typer.Option(
    "--config", "-c", help="Scene configuration override file (.toml, .yaml or .yml)."
)
SET_OPTION = typer.Option(
    "--set", help="Override one setting, KEY=VALUE (repeatable), after --config."
)


def _config(config: Path | None, settings: list[str] | None) -> SceneConfig:
    from routetools.scene import config_with_overrides, load_scene_config, parse_set_options

    loaded = load_scene_config(config)
    if settings:
        with usage_errors():
            loaded = config_with_overrides(loaded, parse_set_options(settings))
    return loaded


def _segmentation(name: str) -> None:
    from routetools.scene.segmentation import check_segmentation

    check_segmentation(name)


RouteOutput = Annotated[
    str,
    typer.Option(
        "--output", "-o", help="Route file, or - for stdout (with --all-legs: a directory)."
    ),
]
SegmentationChoice = Annotated[
    str,
    typer.Option(
        "--segmentation",
        help="Without scene_memorised events: replay the scout's own rules on the "
        "frames (scout), start segments where a landmark was gone around (passing), at "
        "sustained changes of course (heading), or both of the last two (both).",
        callback=checked_by(_segmentation),
    ),
]
BuiltPass = Annotated[
    int | None,
    typer.Option(
        "--pass",
        min=1,
        help="Build the route from this pass (leg, 1-based) of a simulated run; by "
        "default the first pass that reaches the resource.",
    ),
]
AllLegs = Annotated[
    bool,
    typer.Option(
        "--all-legs",
        help="One route per outbound leg that reaches the resource: -o is a directory "
        "and gets route-1.json, route-2.json, ...",
    ),
]


@app.command("build")
def build(
    run_dir: Annotated[Path, typer.Argument(help="A routetools.run directory.")],
    output: RouteOutput,
    config: Annotated[Path | None, CONFIG_OPTION] = None,
    settings: Annotated[list[str] | None, SET_OPTION] = None,
    segmentation: SegmentationChoice = "scout",
    pass_number: BuiltPass = None,
    all_legs: AllLegs = False,
    force: bool = FORCE_OPTION,
    quiet: bool = QUIET_OPTION,
    json_output: bool = JSON_OPTION,
) -> None:
    """Build the direct route a run shows: segments, scenes, references, bypass sides."""
    from routetools import api
    from routetools.cli.common import print_text
    from routetools.io.routefile import dumps_route
    from routetools.scene import parse_set_options

    json_to_stdout(json_output, output)
    _config(config, settings)  # a bad --set is a usage error, before any input is read
    if all_legs and output == "-":
        from routetools.cli.common import UsageProblem

        raise UsageProblem("--all-legs writes a directory of routes; give -o DIR, not -o -.")
    given = parse_set_options(settings or [])
    written = None if output == "-" else Path(output)
    status = stderr_console().status("building the route", spinner="dots")
    with contextlib.nullcontext() if quiet or output == "-" else status:
        if all_legs:
            routes = api.build_routes(
                run_dir,
                config,
                segmentation,
                pass_number,
                settings=given,
                out_dir=written,
                force=force,
            )
        else:
            routes = [
                api.build_route(
                    run_dir,
                    config,
                    segmentation,
                    pass_number,
                    settings=given,
                    out_path=written,
                    force=force,
                )
            ]
    if output == "-":
        print_text(dumps_route(routes[0]))
    else:
        _print_built(routes, output, all_legs)
    if json_output:
        documents = [
            {
                "scenes": len(route.scenes),
                "pass": route.meta.get("pass"),
                "window_ticks": route.meta["window_ticks"],
                "segmentation": route.meta["segmentation"],
                "references": route.meta["references"],
            }
            for route in routes
        ]
        # one route: its fields beside output; --all-legs: a list of them
        print_json(
            {"output": output, "routes": documents}
            if all_legs
            else {"output": output, **documents[0]}
        )


def _print_built(routes: list[Route], output: str, all_legs: bool) -> None:
    """A line on stderr per route written to ``output``: its scenes, ticks and references."""
    from routetools.io.routefile import leg_file_names

    for name, route in zip(leg_file_names(len(routes)), routes, strict=True):
        refs = ", ".join(
            f"{'{' + ','.join(str(i) for i in r['ids']) + '}'} {r['bypass']}"
            for r in route.meta["references"]
        )
        first, last = route.meta["window_ticks"]
        where = f"{output}/{name}" if all_legs else output
        typer.echo(
            f"wrote {where}: {counted(len(route.scenes), 'scene')}, ticks {first}..{last} "
            f"(segments from {route.meta['segmentation']}); references: {refs}",
            err=True,
        )


@app.command("show")
def show(
    route_file: Annotated[Path, typer.Argument(help="A routetools.route file.")],
    config: Annotated[Path | None, CONFIG_OPTION] = None,
    settings: Annotated[list[str] | None, SET_OPTION] = None,
    plain: Annotated[
        bool, typer.Option("--plain", help="Tab-separated text instead of a table.")
    ] = False,
) -> None:
    """Print a route as a table: scene, ticks, heading, landmarks, categories, reference."""
    from routetools.cli.common import stdout_console
    from routetools.io.routefile import load_route
    from routetools.scene.show import format_route_table, format_route_text

    scene_config = _config(config, settings)
    route = load_route(route_file)
    if plain:
        typer.echo(format_route_text(route, scene_config), nl=False)
    else:
        stdout_console().print(format_route_table(route, scene_config))


@app.command("config")
def show_config(
    config: Annotated[Path | None, CONFIG_OPTION] = None,
    settings: Annotated[list[str] | None, SET_OPTION] = None,
) -> None:
    """Print the effective scene configuration as a TOML override file."""
    from routetools.scene import config_to_dict

    for key, value in config_to_dict(_config(config, settings)).items():
        typer.echo(f"{key} = {value!r}")
