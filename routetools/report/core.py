"""``write_report``: detect what a path holds and write its tables, figures and index page
(one module per kind of page: :mod:`~routetools.report.experiment_page`,
:mod:`~routetools.report.run_page`, :mod:`~routetools.report.replay_page`)."""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from routetools.errors import Param, ReportError
from routetools.io.files import atomic_directory, dump_json
from routetools.report.experiment_page import experiment_page, sensitivity_page
from routetools.report.page_parts import ReportWriter, is_run
from routetools.report.replay_page import replay_page, sweep_page
from routetools.report.run_page import run_page
from routetools.report.style import FORMATS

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
    if is_run(path):
        return ReportKind.RUN
    raise ReportError(
        f"{path} holds none of results.csv (experiment), sensitivity.csv (sensitivity "
        "study), timeline.parquet + outcome.json (replay), sweep.csv (sweep) or meta.json + "
        "frames.parquet (run); "
        "give one of those directories."
    )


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
        ReportKind.EXPERIMENT: experiment_page,
        ReportKind.RUN: run_page,
        ReportKind.REPLAY: replay_page,
        ReportKind.SWEEP: sweep_page,
        ReportKind.SENSITIVITY: sensitivity_page,
    }
    with atomic_directory(Path(out_dir), force=force) as tmp:
        writer = ReportWriter(tmp, formats, Path(located_at) if located_at is not None else path)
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
