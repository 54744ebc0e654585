"""The output use cases: reports, comparisons and the exports."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from routetools.api._common import (
    PathLike,
    check_output_path,
    route_of,
    run_of,
)

if TYPE_CHECKING:
    from routetools.export import FoxgloveSummary, FramesSummary
    from routetools.model import Route, Run
    from routetools.report import ReportSummary
    from routetools.report.compare import CompareSummary


def write_report(
    path: PathLike,
    out_dir: PathLike,
    formats: str | Sequence[str] = "pdf,png,svg",
    force: bool = False,
) -> ReportSummary:
    """Write the report (tables, figures, ``index.html``) of an experiment, run, replay or
    sweep directory, as ``routetools report``.

    Args:
        path: the experiment, run, replay or sweep directory.
        out_dir: the report directory to create.
        formats: figure formats (``"pdf,png"`` or a list); PNG always.
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        ReportError: an unknown format (``parameter`` names it), or ``path`` is none of the
            directories a report is made of.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.io.files import check_output
    from routetools.report import parse_formats
    from routetools.report import write_report as write

    wanted = parse_formats(formats if isinstance(formats, str) else ",".join(formats))
    check_output(Path(out_dir), force, [path])
    return write(Path(path), Path(out_dir), wanted, force=force)


def compare(
    inputs: Sequence[PathLike],
    out_dir: PathLike,
    formats: str | Sequence[str] = "pdf,png,svg",
    force: bool = False,
) -> CompareSummary:
    """Compare experiments, sweeps or replays against the first, as ``routetools compare``:
    return rate, full success, route share (or routes followed) with Wilson intervals and
    Fisher exact p-values; writes ``compare.md``, ``compare.csv``, the figure and
    ``index.html`` into ``out_dir``.

    Args:
        inputs: experiment, sweep or replay directories; the first is the reference.
        out_dir: the comparison directory to create.
        formats: figure formats (``"pdf,png"`` or a list); PNG always.
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        ReportError: an unknown format (``parameter`` names it), no input, or an input that
            is no experiment, sweep or replay directory.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.report import parse_formats
    from routetools.report.compare import write_compare

    wanted = parse_formats(formats if isinstance(formats, str) else ",".join(formats))
    check_output_path(out_dir, force, list(inputs))
    return write_compare([Path(i) for i in inputs], Path(out_dir), wanted, force=force)


def _beside(
    run: Run | PathLike, given: Route | PathLike | None, name: str
) -> Route | PathLike | None:
    """``given``, else the route file ``name`` in the run's directory when the run is given
    by a path and the file is there (ingest and sim write ``route.json``, ``back.json``)."""
    if given is None and isinstance(run, str | os.PathLike) and (Path(run) / name).is_file():
        return Path(run) / name
    return given


def export_foxglove(
    run: Run | PathLike,
    out_path: PathLike,
    *,
    bag: PathLike | None = None,
    route: Route | PathLike | None = None,
    back: Route | PathLike | None = None,
    replay: PathLike | None = None,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FoxgloveSummary:
    """Write a run as an MCAP file for Foxglove, as ``routetools export foxglove``: camera
    frames with the sightings drawn, the trajectory, landmarks, the route's scenes and a
    replay's verdicts (the topics in ``docs/export.md``).

    Args:
        run: the run, or the path of its directory.
        out_path: the MCAP file to write.
        bag: the bag the run was ingested from (its camera frames); ``None`` for a
            simulated run, whose frames are rendered.
        route: the memorised (direct) route, or its file; ``None``: ``RUN_DIR/route.json``
            when ``run`` is a directory that has one.
        back: the reverse route, or its file; ``None``: ``RUN_DIR/back.json`` likewise.
        replay: a replay directory whose verdicts become a ``foxglove.Log`` topic.
        force: replace an existing ``out_path`` that routetools wrote.
        progress: called as ``progress(done, total)`` as camera frames are written.

    Raises:
        ExportError: the frames cannot be had (no bag for a recorded run, a bag without
            them), or the run has no frames.
        RunFormatError, FileFormatError, ValidationError: a path to no valid run, route or
            replay directory.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.export import write_foxglove
    from routetools.io.replayfile import read_replay_dir

    route = _beside(run, route, "route.json")
    back = _beside(run, back, "back.json")
    check_output_path(out_path, force, [run, bag, route, back, replay])
    loaded = run_of(run)
    direct = None if route is None else route_of(route)
    reverse = None if back is None else route_of(back)
    replayed = read_replay_dir(Path(replay)) if replay is not None else None
    return write_foxglove(
        loaded,
        Path(out_path),
        bag=None if bag is None else Path(bag),
        route=direct,
        back=reverse,
        replay=replayed,
        force=force,
        progress=progress,
    )


def export_frames(
    run: Run | PathLike,
    out_dir: PathLike,
    *,
    bag: PathLike | None = None,
    every: int = 1,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FramesSummary:
    """Write a run's camera frames as PNG files with the detected markers drawn (outline,
    id, distance, edge and centre bearings), as ``routetools export frames``.

    Args:
        run: the run, or the path of its directory.
        out_dir: the directory to create (``frame_<tick>.png``, ``meta.json``).
        bag: the bag the run was ingested from; ``None`` for a simulated run (rendered).
        every: write every ``every``-th frame.
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are written.

    Raises:
        ExportError: the frames cannot be had (no bag for a recorded run, a bag without
            them).
        RunFormatError: ``run`` is a path that is no readable run directory.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.export import write_frames

    check_output_path(out_dir, force, [run, bag])
    return write_frames(
        run_of(run),
        Path(out_dir),
        bag=None if bag is None else Path(bag),
        every=every,
        force=force,
        progress=progress,
    )


def export_tum(run: Run | PathLike, out_path: PathLike, *, force: bool = False) -> int:
    """Write a run's trajectory in the TUM format (``t x y z qx qy qz qw``: seconds,
    metres, the yaw as a quaternion) for evo, as ``routetools export tum``; returns the
    number of poses written.

    Args:
        run: the run, or the path of its directory.
        out_path: the trajectory file to write.
        force: replace an existing ``out_path`` that routetools wrote.

    Raises:
        ExportError: a run without poses.
        RunFormatError: ``run`` is a path that is no readable run directory.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.export import write_tum

    check_output_path(out_path, force, [run])
    return write_tum(run_of(run), Path(out_path), force=force)
