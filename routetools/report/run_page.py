"""The report page of a run: what it holds, its outcome and events, the map, compass,
sightings and automaton states, and its routes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

from routetools.errors import ReportError, RouteToolsError
from routetools.io.worldfile import run_world
from routetools.model.words import counted
from routetools.report.html import Page
from routetools.report.page_parts import (
    ReportWriter,
    optional_route,
    read_json,
    route_rows,
    without_broken_world,
)

if TYPE_CHECKING:
    from routetools.model import Route, Run

__all__ = ["run_page"]


def run_page(path: Path, writer: ReportWriter) -> Page:
    """The report of a run directory: what it holds, its outcome and events, its figures
    and routes."""
    from routetools.io.rundir import read_run
    from routetools.report.runseries import plot_compass, plot_sightings, plot_states

    try:
        run = read_run(path)
    except RouteToolsError as err:
        raise ReportError(err) from err
    page = Page(f"Run report: {writer.shown.name}")
    frames = run.frames
    ticks = frames["tick"]
    page.paragraph(
        f"Source: {writer.shown}. {counted(len(frames), 'frame')} (ticks "
        f"{int(ticks.iloc[0])}-{int(ticks.iloc[-1])}), "
        f"{counted(len(run.sightings), 'sighting')} of "
        f"{counted(run.sightings['id'].nunique(), 'object')}, "
        f"{counted(len(run.events), 'event')}; "
        f"tick {run.tick_s:g} s, cell {run.cell_m:g} m."
        if len(frames)
        else f"Source: {writer.shown}. The run has no frames."
    )
    run = without_broken_world(run, writer, page)
    route = optional_route(path / "route.json", writer, page)
    back = optional_route(path / "back.json", writer, page)
    page.heading("What the run holds")
    inventory = _inventory(run, path, route, back)
    page.table(("item", "present", "used for"), inventory)
    missing = [row[0] for row in inventory if row[1] == "no"]
    if missing:
        writer.note(page, "Not in this run (so not shown): " + ", ".join(missing) + ".")
    _outcome_and_events(page, run, path)
    if len(frames) == 0:
        writer.note(page, "The run has no frames, so no figure can be drawn.")
        return page
    _map_section(writer, page, run, route, back)
    page.heading("Compass")
    writer.figure(page, "compass", "Compass reading over time", lambda: plot_compass(run))
    page.heading("Sightings")
    writer.figure(
        page, "sightings", "When each marker was seen (colour: kind)", lambda: plot_sightings(run)
    )
    if "state" in frames.columns and frames["state"].notna().any():
        page.heading("Automaton states")
        writer.figure(
            page,
            "states",
            "Behaviour, meta-automaton and basic automaton over time",
            lambda: plot_states(run),
        )
    else:
        writer.note(page, "No automaton state timeline: the run has no state column.")
    if route is not None:
        page.heading("Route (route.json)")
        page.table(
            ("scene", "t_start", "t_end", "heading", "compass", "reference"), route_rows(route)
        )
    if back is not None:
        page.heading("Reverse route (back.json)")
        page.table(
            ("scene", "t_start", "t_end", "heading", "compass", "reference"), route_rows(back)
        )
    return page


def _inventory(
    run: Run, path: Path, route: Route | None, back: Route | None
) -> list[tuple[str, str, str]]:
    """Which optional parts a run has: a recording has no world, pass or state."""
    from routetools.report.passes import has_passes, has_pose

    columns = set(run.frames.columns)

    def yes(flag: bool) -> str:
        return "yes" if flag else "no"

    states = "state" in columns and bool(run.frames["state"].notna().any())
    world = run_world(run) is not None
    compass = bool(run.frames["compass_deg"].notna().any()) if len(run.frames) else False
    return [
        ("compass readings", yes(compass), "the compass figure; matching scenes"),
        ("pose (x, y)", yes(has_pose(run)), "the map"),
        ("yaw_deg", yes("yaw_deg" in columns), "the compass figure; placing objects"),
        ("pass column", yes(has_passes(run)), "colours by pass (legs)"),
        ("state column", yes(states), "the automaton state timeline"),
        ("events", yes(bool(run.events)), "memorised / matched scenes on the map"),
        ("world in meta.json", yes(world), "field and true object places on the map"),
        ("route.json", yes(route is not None), "memorised scenes and references"),
        ("back.json", yes(back is not None), "the reverse route's references"),
        ("outcome.json", yes((path / "outcome.json").is_file()), "the outcome table"),
    ]


def _outcome_and_events(page: Page, run: Run, path: Path) -> None:
    """The run's outcome (``outcome.json``) and how many events of each type it has."""
    outcome_path = path / "outcome.json"
    if outcome_path.is_file():
        outcome = read_json(outcome_path, "run outcome")
        if isinstance(outcome, dict):
            page.heading("Outcome")
            page.table(
                ("key", "value"),
                [(k, json.dumps(v, ensure_ascii=False)) for k, v in outcome.items()],
            )
    counts: dict[str, int] = {}
    for event in run.events:
        counts[event.type] = counts.get(event.type, 0) + 1
    if counts:
        page.heading("Events")
        page.table(("type", "count"), sorted(counts.items()))


def _map_section(
    writer: ReportWriter, page: Page, run: Run, route: Route | None, back: Route | None
) -> None:
    """The run map, or a note why there is none."""
    from routetools.report.passes import has_pose
    from routetools.report.runmap import plot_run_map

    page.heading("Map")
    if has_pose(run):
        with_world = run_world(run) is not None
        caption = (
            "Field, objects and trajectory by pass"
            if with_world
            else "Trajectory (the run's pose) and objects placed from the sightings"
        )
        if route is not None:
            caption += "; memorised scenes S<i> and their reference landmarks"
        if back is not None:
            caption += "; the reverse route's reference landmarks R<i> (dashed)"
        if not with_world:
            writer.note(
                page,
                "The run's meta has no world (true field and object places), "
                "so the map places each object at the median of where its "
                "sightings put it, from the run's pose.",
            )
        writer.figure(page, "map", caption, lambda: plot_run_map(run, route, back))
    else:
        writer.note(
            page,
            "No map: the run has no pose (x, y), e.g. a recording without "
            "localisation; the other figures follow.",
        )
