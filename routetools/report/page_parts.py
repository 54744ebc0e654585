"""What the report pages share: the writer that collects a report's files, and the parts
that the run and replay pages both show (the routes beside a run, its world checked)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.errors import ReportError, RouteToolsError
from routetools.io.files import parse_json, read_text
from routetools.io.worldfile import run_world
from routetools.report.html import Page
from routetools.report.style import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from routetools.model import Route, Run, Scene

__all__ = [
    "ReportWriter",
    "is_run",
    "optional_route",
    "read_json",
    "route_rows",
    "without_broken_world",
]


def is_run(path: Path) -> bool:
    """Whether ``path`` looks like a run directory (meta.json and frames.parquet)."""
    return (path / "meta.json").is_file() and (path / "frames.parquet").is_file()


class ReportWriter:
    """Collects the files of one report inside the temporary directory."""

    def __init__(self, tmp: Path, formats: Sequence[str], shown: Path) -> None:
        self.tmp = tmp
        self.shown = shown  # how the pages name the input (where it will be)
        self.formats = tuple(["png", *[f for f in formats if f != "png"]])
        self.files: list[str] = []
        self.notes: list[str] = []

    def text(self, name: str, data: str) -> None:
        """Write a text file of the report."""
        (self.tmp / name).write_text(data, encoding="utf-8")
        self.files.append(name)

    def figure(self, page: Page, stem: str, caption: str, make: Callable[[], Figure]) -> None:
        """Save the figure ``make`` draws in every format and show it on ``page``."""
        fig = make()
        written = save_figure(fig, self.tmp, stem, self.formats)
        self.files.extend(p.name for p in written)
        page.figure(stem, caption, self.formats)

    def note(self, page: Page, text: str) -> None:
        """Add a note to ``page`` and to the report's summary."""
        page.note(text)
        self.notes.append(text)


def read_json(path: Path, what: str) -> Any:
    """The JSON document at ``path`` (``what`` names it in messages), a broken one a
    :class:`ReportError`."""
    try:
        return parse_json(read_text(path, what), str(path))
    except RouteToolsError as err:
        raise ReportError(err) from err


def optional_route(path: Path, writer: ReportWriter, page: Page) -> Route | None:
    """The route at ``path``, or None when there is none or it is broken (with a note)."""
    from routetools.io.routefile import load_route

    if not path.is_file():
        return None
    try:
        return load_route(path)
    except RouteToolsError as err:
        writer.note(page, f"{path.name} is not used: {err}")
        return None


def without_broken_world(run: Run, writer: ReportWriter, page: Page) -> Run:
    """The run, without its ``meta["world"]`` (and with a note saying why) when that is not
    a world document: the figures then place the objects from the sightings."""
    try:
        run_world(run)  # validates the world document
    except RouteToolsError as err:
        writer.note(page, f"The world in meta.json is not used: {err}")
        return replace(run, meta={k: v for k, v in run.meta.items() if k != "world"})
    return run


def route_rows(route: Route) -> list[tuple[object, ...]]:
    """A route's table rows: scene, ticks, heading, compass, reference and its bypass."""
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
