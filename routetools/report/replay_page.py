"""The report pages of a replay (its outcome, scenes, timeline and map) and of a replay
sweep (its rows and figure)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from routetools.errors import ReportError, RouteToolsError
from routetools.io.files import read_text
from routetools.report.html import Page
from routetools.report.page_parts import (
    ReportWriter,
    is_run,
    optional_route,
    read_json,
    route_rows,
    without_broken_world,
)

if TYPE_CHECKING:
    import pandas as pd

    from routetools.io.replayfile import ReplayOutcome
    from routetools.model import Route

__all__ = ["replay_page", "sweep_page"]


def replay_page(path: Path, writer: ReportWriter) -> Page:
    """The report of a replay directory: outcome, scenes, timeline and map."""
    from routetools.io.replayfile import read_replay_dir
    from routetools.report.replayplots import plot_replay

    try:
        replayed = read_replay_dir(path)
    except RouteToolsError as err:
        raise ReportError(err) from err
    outcome, timeline = replayed.outcome, replayed.timeline
    if "next_score" not in timeline.columns:
        raise ReportError(f"{path / 'timeline.parquet'} lacks the column 'next_score'.")
    page = Page(f"Replay report: {writer.shown.name}")
    route = optional_route(path / "route.json", writer, page)
    summary = outcome.route
    page.paragraph(
        f"Source: {writer.shown}. A {summary.kind.value} route to the {summary.goal.value} "
        f"({outcome.scenes} scenes) replayed over {outcome.run}, ticks "
        f"{outcome.first_tick}-{outcome.last_tick}."
    )
    _outcome_section(page, outcome)
    recognised = {r.scene: r.tick for r in outcome.recognised}
    if route is not None:
        page.heading("Scenes")
        page.table(
            ("scene", "reference", "period", "recognised at tick"),
            [
                (i, row[5], s.period_ticks, recognised.get(i, "-"))
                for (i, s), row in zip(enumerate(route.scenes), route_rows(route), strict=True)
            ],
        )
    threshold = outcome.match_threshold
    page.heading("Timeline")
    labels = None
    if route is not None and len(route.scenes) == outcome.scenes:
        from routetools.scene import landmark_label

        labels = [landmark_label(scene.reference) for scene in route.scenes]
    writer.figure(
        page,
        "replay",
        "Active route scene (with its reference landmark) and "
        "match score per tick; the dashed line marks where the route was first "
        "lost. A scene matches when its reference landmark is found, the compass "
        "and left/right order agree and the score reaches the threshold, so a "
        "score above the threshold alone is not a match.",
        lambda: plot_replay(
            timeline,
            outcome,
            threshold,
            scene_labels=labels,
            tick_s=_tick_s(route, path, writer.shown, outcome),
        ),
    )
    counts = timeline["verdict"].astype(str).value_counts()
    page.table(("verdict", "ticks"), sorted((str(k), int(v)) for k, v in counts.items()))
    _replay_map(path, outcome, timeline, route, writer, page)
    return page


def _tick_s(route: Route | None, path: Path, shown: Path, outcome: ReplayOutcome) -> float | None:
    """Seconds per tick of a replay: its route's ``meta.tick_s``, else its run's."""
    value = route.meta.get("tick_s") if route is not None else None
    if not isinstance(value, int | float):
        where = _replayed_run(path, shown, outcome)
        meta = read_json(where / "meta.json", "run meta") if where is not None else {}
        value = meta.get("tick_s") if isinstance(meta, dict) else None
    return float(value) if isinstance(value, int | float) and value > 0 else None


def _replayed_run(path: Path, shown: Path, outcome: ReplayOutcome) -> Path | None:
    """The run a replay was made on: the path in ``outcome.json`` (absolute or relative to
    the working directory; when it lies beside where the replay is ``shown``, the same place
    beside ``path``), else a directory of its name beside the replay."""
    named = outcome.run
    candidates = [Path(named), path.parent / Path(named).name]
    if shown != path and Path(named).is_relative_to(shown.parent):
        candidates[0] = path.parent / Path(named).relative_to(shown.parent)
    for candidate in candidates:
        if is_run(candidate):
            return candidate
    return None


def _replay_map(
    path: Path,
    outcome: ReplayOutcome,
    timeline: pd.DataFrame,
    route: Route | None,
    writer: ReportWriter,
    page: Page,
) -> None:
    from routetools.io.rundir import read_run
    from routetools.report.passes import has_pose
    from routetools.report.replayplots import plot_replay_map

    page.heading("Map")
    where = _replayed_run(path, writer.shown, outcome)
    if where is None:
        writer.note(
            page,
            f"No map: the replayed run {outcome.run!r} named in "
            "outcome.json is not found from here (nor beside the replay).",
        )
        return
    try:
        run = read_run(where)
    except RouteToolsError as err:
        writer.note(page, f"No map: the replayed run {outcome.run} cannot be read: {err}")
        return
    if not has_pose(run):
        writer.note(page, f"No map: the replayed run {outcome.run} has no pose (x, y).")
        return
    run = without_broken_world(run, writer, page)
    writer.figure(
        page,
        "replay_map",
        f"The replayed ticks of {outcome.run} on the map: "
        "scenes where they were recognised, where the route was lost, the goal; "
        "the route's reference landmarks ringed and numbered by scene",
        lambda: plot_replay_map(run, timeline, outcome, route),
    )


def sweep_page(path: Path, writer: ReportWriter) -> Page:
    """The report of a replay sweep: its figure and rows."""
    import csv

    from routetools.report.sweepplots import plot_sweep

    try:
        text = read_text(path / "sweep.csv", "sweep table")
    except RouteToolsError as err:
        raise ReportError(err) from err
    rows = list(csv.DictReader(text.splitlines()))
    if not rows:
        raise ReportError(f"{path / 'sweep.csv'} has no rows; there is nothing to report.")
    header = list(rows[0])
    if any(c not in header for c in ("run", "followed", "recognised", "log_reached_goal")):
        raise ReportError(
            f"{path / 'sweep.csv'} is not a sweep table (it needs the columns run, "
            "followed, recognised and log_reached_goal)."
        )
    keys = header[: header.index("run")]
    page = Page(f"Sweep report: {writer.shown.name}")
    page.paragraph(
        f"Source: {writer.shown}. {len(rows)} replays; swept: {', '.join(keys) or 'nothing'}."
    )
    writer.figure(
        page,
        "sweep",
        "Route followed and scenes recognised per combination",
        lambda: plot_sweep(rows, keys),
    )
    page.heading("Rows")
    page.table(header, [[r[h] for h in header] for r in rows])
    return page


def _outcome_section(page: Page, outcome: ReplayOutcome) -> None:
    """The replay's outcome: followed, recognised, lost where and why, every loss."""
    page.heading("Outcome")
    lost = outcome.lost
    page.table(
        (
            "followed",
            "log reached the goal",
            "scenes recognised",
            "goal tick",
            "lost at scene",
            "lost at tick",
        ),
        [
            (
                "yes" if outcome.followed else "no",
                "yes" if outcome.reached_goal else "no",
                f"{outcome.scenes_recognised} of {outcome.scenes}",
                "-" if outcome.goal_tick is None else outcome.goal_tick,
                "-" if lost is None else lost.scene,
                "-" if lost is None else lost.tick,
            )
        ],
    )
    if lost is not None:
        page.paragraph(f"Why it was lost: {lost.why}")
    losses = outcome.losses
    if len(losses) > 1:
        page.paragraph(
            f"The route was lost {len(losses)} times (the replay goes on after a "
            "loss, as the animat does):"
        )
        page.table(
            ("loss", "scene", "tick"),
            [(i + 1, x.scene, x.tick) for i, x in enumerate(losses)],
        )
