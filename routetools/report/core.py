"""``write_report``: detect what a path holds and write its tables, figures and index page."""

from __future__ import annotations

import enum
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.errors import Param, ReportError, RouteToolsError
from routetools.io.files import atomic_directory, dump_json, parse_json, read_text
from routetools.io.worldfile import run_world
from routetools.model.outcome import counted
from routetools.report.html import Page
from routetools.report.style import FORMATS, save_figure

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from routetools.io.replayfile import ReplayOutcome
    from routetools.model import Route, Run, Scene

REPORT_FORMAT = "routetools.report"
"""The format tag of a report's ``meta.json``."""


class ReportKind(enum.StrEnum):
    """What a report is made from."""

    EXPERIMENT = "experiment"
    RUN = "run"
    REPLAY = "replay"
    SWEEP = "sweep"
    SENSITIVITY = "sensitivity"


@dataclass(frozen=True, slots=True)
class ReportSummary:
    """What :func:`write_report` wrote."""

    kind: ReportKind
    out_dir: Path
    files: tuple[str, ...]
    notes: tuple[str, ...]


def detect_kind(path: Path) -> ReportKind:
    """Which kind of directory ``path`` is.

    Raises:
        ReportError: not a directory, or none of the known kinds.
    """
    path = Path(path)
    if not path.is_dir():
        raise ReportError(
            f"{path} is not a directory; give an experiment, sensitivity study, run, replay "
            "or sweep directory."
        )
    if (path / "sensitivity.csv").is_file():
        return ReportKind.SENSITIVITY
    if (path / "results.csv").is_file():
        return ReportKind.EXPERIMENT
    if (path / "timeline.parquet").is_file() and (path / "outcome.json").is_file():
        return ReportKind.REPLAY
    if (path / "sweep.csv").is_file():
        return ReportKind.SWEEP
    if _is_run(path):
        return ReportKind.RUN
    raise ReportError(
        f"{path} holds none of results.csv (experiment), sensitivity.csv (sensitivity "
        "study), timeline.parquet + outcome.json (replay), sweep.csv (sweep) or meta.json + "
        "frames.parquet (run); "
        "give one of those directories."
    )


def _is_run(path: Path) -> bool:
    """Whether ``path`` looks like a run directory (meta.json and frames.parquet)."""
    return (path / "meta.json").is_file() and (path / "frames.parquet").is_file()


def parse_formats(formats: str) -> tuple[str, ...]:
    """``"pdf,svg"`` -> ``("pdf", "svg")``, checked against the supported formats."""
    wanted = tuple(dict.fromkeys(f.strip().lower() for f in formats.split(",") if f.strip()))
    bad = [f for f in wanted if f not in FORMATS]
    if bad or not wanted:
        raise ReportError(
            Param("formats", formats),
            f" is not a list of {', '.join(FORMATS)}; write e.g. ",
            Param("formats", "pdf,png"),
            ".",
        )
    return wanted


class _Writer:
    """Collects the files of one report inside the temporary directory."""

    def __init__(self, tmp: Path, formats: Sequence[str], shown: Path) -> None:
        self.tmp = tmp
        self.shown = shown  # how the pages name the input (where it will be)
        self.formats = tuple(["png", *[f for f in formats if f != "png"]])
        self.files: list[str] = []
        self.notes: list[str] = []

    def text(self, name: str, data: str) -> None:
        (self.tmp / name).write_text(data, encoding="utf-8")
        self.files.append(name)

    def figure(self, page: Page, stem: str, caption: str, make: Callable[[], Figure]) -> None:
        fig = make()
        written = save_figure(fig, self.tmp, stem, self.formats)
        self.files.extend(p.name for p in written)
        page.figure(stem, caption, self.formats)

    def note(self, page: Page, text: str) -> None:
        page.note(text)
        self.notes.append(text)


def write_report(
    path: Path,
    out_dir: Path,
    formats: Sequence[str] = FORMATS,
    force: bool = False,
    located_at: Path | None = None,
) -> ReportSummary:
    """Write the report of an experiment, sensitivity study, run, replay or sweep directory
    into ``out_dir``.

    Figures are written in every format of ``formats`` and always as PNG; ``index.html``
    shows everything. The directory appears only when complete. ``located_at`` is where
    ``path`` will be once its caller moves it into place (``routetools pipeline`` reports
    from a temporary directory): the pages name that place, and paths under its parent
    (a replay's run) are looked up at the same place beside ``path``.

    Raises:
        ReportError: the path is no known kind, or its files are broken.
        OutputExistsError: ``out_dir`` exists and ``force`` is not set.
    """
    path = Path(path)
    kind = detect_kind(path)
    if Path(out_dir).resolve() == path.resolve():
        raise ReportError(f"the report directory {out_dir} is the input; give another one.")
    builders = {
        ReportKind.EXPERIMENT: _experiment,
        ReportKind.RUN: _run,
        ReportKind.REPLAY: _replay,
        ReportKind.SWEEP: _sweep,
        ReportKind.SENSITIVITY: _sensitivity,
    }
    with atomic_directory(Path(out_dir), force=force) as tmp:
        writer = _Writer(tmp, formats, Path(located_at) if located_at is not None else path)
        page = builders[kind](path, writer)
        # the marker that lets --force replace this directory later
        writer.text(
            "meta.json",
            dump_json(
                {
                    "format": REPORT_FORMAT,
                    "version": 1,
                    "kind": kind.value,
                    "source": str(writer.shown),
                }
            ),
        )
        page.heading("Files")
        page.files(sorted(writer.files))
        writer.text("index.html", page.render())
    return ReportSummary(kind, Path(out_dir), tuple(sorted(writer.files)), tuple(writer.notes))


def _read_json(path: Path, what: str) -> Any:
    try:
        return parse_json(read_text(path, what), str(path))
    except RouteToolsError as err:
        raise ReportError(err) from err


# -- experiments -----------------------------------------------------------------------


def _experiment(path: Path, writer: _Writer) -> Page:
    from routetools.model.outcome import (
        CATEGORY_TEXT,
        ablation_csv,
        ablation_markdown,
        ablation_table,
        proportion_text,
        table1,
        table1_markdown,
    )
    from routetools.report.experiment import plot_ablation, plot_success_by_world
    from routetools.report.tables import (
        read_results,
        summary_document,
        table1_csv,
        table1_latex,
    )

    every = read_results(path / "results.csv")
    if not every:
        raise ReportError(f"{path / 'results.csv'} has no runs; there is nothing to report.")
    ablations = ablation_table(every)
    # Table 1 and the headline figures are those of the first combination (as written
    # by sim experiment); the ablation table compares them all
    first = (ablations[0].profile, ablations[0].ablation)
    results = [r for r in every if (r.profile, r.ablation) == first]
    table = table1(results)
    writer.text("ablation.md", ablation_markdown(ablations))
    writer.text("ablation.csv", ablation_csv(ablations))
    writer.text("table1.md", table1_markdown(table))
    writer.text("table1.csv", table1_csv(table))
    writer.text("table1.tex", table1_latex(table))
    summary = summary_document(table, results)
    writer.text("summary.json", dump_json(summary))

    page = Page(f"Experiment report: {writer.shown.name}")
    page.paragraph(
        f"Source: {writer.shown}. {counted(table.experiments, 'run')} in "
        f"{counted(summary['worlds'], 'world')}, profile {first[0]}, ablation {first[1]}"
        + (
            f" (of {len(every)} runs in {len(ablations)} combinations)."
            if len(ablations) > 1
            else "."
        )
    )
    page.heading("Headline figures")
    rows = []
    for name, p in (
        ("return rate", table.return_rate),
        ("full-success rate", table.full_success_rate),
        ("route share", table.route_share),
        ("scenes share", table.scenes_share),
    ):
        value = "n/a" if p.total == 0 else f"{p.value:.1%}"
        interval = "n/a" if p.total == 0 else f"{p.ci_low:.1%} - {p.ci_high:.1%}"
        rows.append((name, value, p.successes, p.total, interval))
    page.table(("figure", "value", "successes", "of", "95% CI (Wilson)"), rows)
    page.paragraph(
        "All leave out never_found runs. Return rate: returned round trips over round "
        "trips that returned or not; full-success rate: runs full or full_late; route "
        "share: returned round trips that came home by the route (no fallback) over "
        "returned round trips; scenes share: returned round trips whose homing matched the "
        "reverse route's last scene before the base came into view, over returned round "
        "trips."
    )
    page.heading("Table 1")
    page.table(
        ("experiments", "outcome", "passes", "round trips", "not returned", "returned round trips"),
        [
            (
                row.experiments,
                f"{CATEGORY_TEXT[row.category]} ({row.category.value})",
                _span(row.passes_min, row.passes_max) if row.experiments else "-",
                _span(row.round_trips_min, row.round_trips_max) if row.experiments else "-",
                row.not_returned,
                row.returned,
            )
            for row in table.rows
        ],
    )
    page.paragraph("Also as table1.md, table1.csv and table1.tex (booktabs, ready to \\input).")
    page.heading("Ablation")
    page.table(
        (
            "profile",
            "ablation",
            "runs",
            "return rate",
            "full success",
            "route share",
            "scenes share",
        ),
        [
            (
                row.profile,
                row.ablation,
                row.runs,
                *(
                    proportion_text(p)
                    for p in (
                        row.return_rate,
                        row.full_success_rate,
                        row.route_share,
                        row.scenes_share,
                    )
                ),
            )
            for row in ablations
        ],
    )
    page.paragraph("Also as ablation.md and ablation.csv; intervals are 95% Wilson.")
    writer.figure(
        page,
        "ablation",
        "Return rate, full success and route share per profile and ablation (95% Wilson intervals)",
        lambda: plot_ablation(ablations),
    )
    page.heading("Success by world")
    writer.figure(
        page,
        "success_by_world",
        "Outcome categories per world",
        lambda: plot_success_by_world(results),
    )
    meta_path = path / "meta.json"
    if meta_path.is_file():
        meta = _read_json(meta_path, "experiment meta")
        page.heading("Experiment settings (meta.json)")
        page.parts.append(
            "<pre>" + _escape(json.dumps(meta, indent=2, ensure_ascii=False)) + "</pre>"
        )
    return page


def _span(low: int, high: int) -> str:
    return str(low) if low == high else f"{low}-{high}"


def _escape(text: str) -> str:
    import html

    return html.escape(text)


# -- runs ------------------------------------------------------------------------------


def _optional_route(path: Path, writer: _Writer, page: Page) -> Route | None:
    from routetools.io.routefile import load_route

    if not path.is_file():
        return None
    try:
        return load_route(path)
    except RouteToolsError as err:
        writer.note(page, f"{path.name} is not used: {err}")
        return None


def _without_broken_world(run: Run, writer: _Writer, page: Page) -> Run:
    """The run, without its ``meta["world"]`` (and with a note saying why) when that is not
    a world document: the figures then place the objects from the sightings."""
    try:
        run_world(run)  # validates the world document
    except RouteToolsError as err:
        writer.note(page, f"The world in meta.json is not used: {err}")
        return replace(run, meta={k: v for k, v in run.meta.items() if k != "world"})
    return run


def _run(path: Path, writer: _Writer) -> Page:
    from routetools.io.rundir import read_run
    from routetools.report.passes import has_pose
    from routetools.report.runmap import plot_run_map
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
    run = _without_broken_world(run, writer, page)
    route = _optional_route(path / "route.json", writer, page)
    back = _optional_route(path / "back.json", writer, page)
    page.heading("What the run holds")
    inventory = _inventory(run, path, route, back)
    page.table(("item", "present", "used for"), inventory)
    missing = [row[0] for row in inventory if row[1] == "no"]
    if missing:
        writer.note(page, "Not in this run (so not shown): " + ", ".join(missing) + ".")
    outcome_path = path / "outcome.json"
    if outcome_path.is_file():
        outcome = _read_json(outcome_path, "run outcome")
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
    if len(frames) == 0:
        writer.note(page, "The run has no frames, so no figure can be drawn.")
        return page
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
            ("scene", "t_start", "t_end", "heading", "compass", "reference"), _route_rows(route)
        )
    if back is not None:
        page.heading("Reverse route (back.json)")
        page.table(
            ("scene", "t_start", "t_end", "heading", "compass", "reference"), _route_rows(back)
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


def _route_rows(route: Route) -> list[tuple[object, ...]]:
    from routetools.scene import landmark_label

    def reference(scene: Scene) -> str:
        bypass = scene.reference.bypass  # never None: the reference is the one with a bypass
        return f"{landmark_label(scene.reference)} ({bypass.value if bypass else '-'})"

    return [
        (
            i,
            s.t_start_tick,
            s.t_end_tick,
            round(s.heading_deg, 1),
            round(s.compass_deg, 1),
            reference(s),
        )
        for i, s in enumerate(route.scenes)
    ]


# -- replays ---------------------------------------------------------------------------


def _replay(path: Path, writer: _Writer) -> Page:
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
    route = _optional_route(path / "route.json", writer, page)
    summary = outcome.route
    page.paragraph(
        f"Source: {writer.shown}. A {summary.kind.value} route to the {summary.goal.value} "
        f"({outcome.scenes} scenes) replayed over {outcome.run}, ticks "
        f"{outcome.first_tick}-{outcome.last_tick}."
    )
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
    recognised = {r.scene: r.tick for r in outcome.recognised}
    if route is not None:
        page.heading("Scenes")
        page.table(
            ("scene", "reference", "period", "recognised at tick"),
            [
                (i, row[5], s.period_ticks, recognised.get(i, "-"))
                for (i, s), row in zip(enumerate(route.scenes), _route_rows(route), strict=True)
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
        meta = _read_json(where / "meta.json", "run meta") if where is not None else {}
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
        if _is_run(candidate):
            return candidate
    return None


def _replay_map(
    path: Path,
    outcome: ReplayOutcome,
    timeline: pd.DataFrame,
    route: Route | None,
    writer: _Writer,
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
    run = _without_broken_world(run, writer, page)
    writer.figure(
        page,
        "replay_map",
        f"The replayed ticks of {outcome.run} on the map: "
        "scenes where they were recognised, where the route was lost, the goal; "
        "the route's reference landmarks ringed and numbered by scene",
        lambda: plot_replay_map(run, timeline, outcome, route),
    )


# -- sensitivity studies ----------------------------------------------------------------


def _sensitivity(path: Path, writer: _Writer) -> Page:
    from routetools.model.outcome import proportion_text
    from routetools.report.sensitivity import plot_sensitivity, proportion_of, read_sensitivity

    keys, rows = read_sensitivity(path / "sensitivity.csv")
    page = Page(f"Sensitivity study {writer.shown}")
    page.paragraph(
        f"{len(rows)} rows: every grid point of {', '.join(keys)} per ablation; each rate "
        "with its 95% Wilson interval and the two-sided Fisher exact p against ablation "
        "none at the same grid point (same worlds and seeds)."
    )

    def rate(row: dict[str, str], stem: str) -> str:
        return proportion_text(proportion_of(row, stem))

    def p(text: str) -> str:
        return f"{float(text):.3g}" if text else "-"

    page.heading("Table")
    page.table(
        (*keys, "ablation", "runs", "return rate", "p", "full success", "p", "scenes share"),
        [
            (
                *(row[k] for k in keys),
                row["ablation"],
                row["runs"],
                rate(row, "return_rate"),
                p(row["return_rate_fisher_p"]),
                rate(row, "full_success"),
                p(row["full_success_fisher_p"]),
                rate(row, "scenes_share"),
            )
            for row in rows
        ],
    )
    page.paragraph("Also as sensitivity.csv and sensitivity.md in the study's directory.")
    writer.figure(
        page,
        "sensitivity",
        f"Return rate and full success against {keys[0]}, one line per ablation (95% "
        "Wilson bands); dashed: the paper's 93% and 84%",
        lambda: plot_sensitivity(keys, rows),
    )
    return page


# -- sweeps ----------------------------------------------------------------------------


def _sweep(path: Path, writer: _Writer) -> Page:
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
