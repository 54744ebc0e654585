"""Many recordings at once: every bag into ``DIR/<name>/``, and ``DIR/manifest.csv``.

Each input is one task of an :class:`~routetools.executor.Executor` (a local pool or a Dask
cluster): a worker ingests the bag (with one process: the batch is the parallelism) and
returns the run, and this process writes it, atomically. An input that fails is reported in
the manifest and does not stop the others. The batch is resumable: an input whose run is
already complete (a ``routetools.run`` directory, which is only ever written whole) is
skipped, unless ``force`` redoes it.

``manifest.csv`` has one row per input, in the order given: ``input``, ``run`` (the
directory under ``DIR``), ``status`` (``ingested``, ``skipped``: complete from before,
``failed``, or ``pending`` while the batch runs), ``frames`` (camera frames read),
``sightings``, ``seconds`` (the worker's wall time for this input; empty when skipped) and
``error`` (one sentence). It is rewritten, atomically, as inputs finish (at most once a
second) and at the end. ``DIR/meta.json`` (format ``routetools.ingest.batch``) records the
options; resuming with other options is refused, since the runs would then differ in how
they were made (``force`` redoes every input with the new ones).
"""

from __future__ import annotations

import csv
import glob
import io
import os
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from enum import StrEnum
from pathlib import Path
from typing import Any

from routetools._version import __version__
from routetools.errors import IngestError, OutputExistsError, Param, RouteToolsError
from routetools.executor import Executor, executor_or_local
from routetools.ingest.options import IngestOptions
from routetools.io.files import check_output, dump_json, output_format, write_file_atomic

BATCH_FORMAT = "routetools.ingest.batch"
MANIFEST_FILE = "manifest.csv"
MANIFEST_COLUMNS = ("input", "run", "status", "frames", "sightings", "seconds", "error")
WRITE_EVERY_S = 1.0
"""Shortest time between two rewrites of the manifest while the batch runs."""


class BatchStatus(StrEnum):
    """Where an input of a batch stands: the ``status`` column of ``manifest.csv``."""

    INGESTED = "ingested"
    SKIPPED = "skipped"
    """Complete from an earlier batch."""
    FAILED = "failed"
    PENDING = "pending"
    """Not ingested yet, while the batch runs."""


@dataclass(frozen=True, slots=True)
class BatchItem:
    """One row of ``manifest.csv`` (see the module docs), and the warnings of its ingest."""

    input: str
    run: str
    status: BatchStatus
    frames: int | None = None
    sightings: int | None = None
    seconds: float | None = None
    error: str = ""
    warnings: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class IngestBatch:
    """A batch that was ingested: its directory and the rows of its ``manifest.csv``."""

    out_dir: Path
    items: tuple[BatchItem, ...]
    """One row per input, in the order given."""

    @property
    def manifest(self) -> Path:
        """The batch's ``manifest.csv``."""
        return self.out_dir / MANIFEST_FILE

    def count(self, status: BatchStatus) -> int:
        """How many inputs have this status."""
        return sum(item.status is status for item in self.items)


def expand_inputs(items: Sequence[str]) -> list[Path]:
    """The recordings named by ``items``: a path as it is (a missing one is reported by its
    ingest), a glob pattern (``*``, ``?``, ``[``) as its matches in name order; a path met
    twice is kept once.

    Raises:
        IngestError: a pattern that matches nothing.
    """
    out: list[Path] = []
    seen: set[str] = set()
    for item in items:
        if glob.has_magic(item) and not os.path.exists(item):
            matches = sorted(glob.glob(item))
            if not matches:
                raise IngestError(f"no recording matches {item}; check the pattern.")
        else:
            matches = [item]
        for match in matches:
            real = os.path.realpath(match)
            if real not in seen:
                seen.add(real)
                out.append(Path(match))
    return out


def run_name(path: Path) -> str:
    """The run directory's name for a recording: a file's name without its suffix
    (``day1.mcap`` -> ``day1``), a directory's name (a ROS 2 bag)."""
    return path.name if path.is_dir() else path.stem


def _names(inputs: Sequence[Path]) -> list[str]:
    names: dict[str, Path] = {}
    for path in inputs:
        name = run_name(path)
        if name in names:
            raise IngestError(
                f"{names[name]} and {path} would both be ingested into {name}/; rename one "
                "of them, or ingest them into two batches."
            )
        names[name] = path
    return list(names)


def options_document(options: IngestOptions) -> dict[str, Any]:
    """The options as JSON values (``jobs`` left out: it does not change a run)."""

    def plain(value: Any) -> Any:
        if isinstance(value, Path):
            return str(value)
        if isinstance(value, tuple | list):
            return [plain(v) for v in value]
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        return value

    return {k: plain(v) for k, v in asdict(options).items() if k != "jobs"}


def _ingest_task(options: IngestOptions, path: str) -> tuple[Any, float, str, tuple[str, ...]]:
    """One recording (on a worker): the run or ``None``, the seconds it took, the error
    sentence, the warnings. Any failure is this input's, never the batch's."""
    from routetools.ingest.core import ingest_bag

    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            run = ingest_bag(Path(path), options)
            error = ""
        except RouteToolsError as err:
            run, error = None, str(err)
        except Exception as err:  # a recording that breaks a reader in an unforeseen way
            run, error = None, f"{path} could not be ingested ({type(err).__name__}: {err})."
    return (
        run,
        time.perf_counter() - start,
        " ".join(error.split()),
        tuple(str(w.message) for w in caught),
    )


def _complete(run_dir: Path) -> dict[str, Any] | None:
    """The counts of a complete run directory (``None`` when there is none)."""
    import json

    if output_format(run_dir) != "routetools.run":
        return None
    try:
        meta = json.loads((run_dir / "meta.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    counts = meta.get("counts") if isinstance(meta, dict) else None
    return counts if isinstance(counts, dict) else {}


def _check_dir(out_dir: Path, options: IngestOptions, inputs: Sequence[Path], force: bool) -> None:
    """``out_dir`` is new, empty, or an earlier batch with the same options (any options
    with ``force``); it is no input and not inside one."""
    import json

    if not out_dir.exists() or (out_dir.is_dir() and not any(out_dir.iterdir())):
        check_output(out_dir, True, inputs)
        return
    if not out_dir.is_dir():
        raise OutputExistsError(f"{out_dir} is a file; give the name of a directory.")
    meta_path = out_dir / "meta.json"
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        meta = None
    if not isinstance(meta, dict) or meta.get("format") != BATCH_FORMAT:
        raise OutputExistsError(
            f"{out_dir} is a directory that is not a routetools ingest batch (no {BATCH_FORMAT} "
            "meta.json in it); give the name of a new or empty directory."
        )
    check_output(out_dir, True, inputs)
    if not force and meta.get("options") != options_document(options):
        raise IngestError(
            f"{out_dir} was ingested with other options; give the same options to resume it, or ",
            Param("force", True),
            " to ingest every input again with these.",
        )


def manifest_csv(items: Sequence[BatchItem]) -> str:
    """``manifest.csv`` text: :data:`MANIFEST_COLUMNS`, one row per input."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(MANIFEST_COLUMNS)
    for item in items:
        writer.writerow(
            [
                item.input,
                item.run,
                item.status,
                "" if item.frames is None else item.frames,
                "" if item.sightings is None else item.sightings,
                "" if item.seconds is None else f"{item.seconds:.3f}",
                item.error,
            ]
        )
    return out.getvalue()


def ingest_batch(
    inputs: Sequence[Path],
    out_dir: Path,
    options: IngestOptions | None = None,
    force: bool = False,
    executor: Executor | None = None,
    jobs: int | None = None,
    on_done: Callable[[BatchItem], None] | None = None,
) -> list[BatchItem]:
    """Ingest every recording of ``inputs`` into ``out_dir/<name>/`` and write
    ``out_dir/manifest.csv`` (see the module docs); return the manifest's rows.

    Args:
        inputs: bags (see :func:`expand_inputs` for patterns); names must differ.
        out_dir: the batch directory (created; an earlier batch is resumed).
        options: ingest options for every input (``jobs`` is ignored: each input is one
            task of ``executor``).
        force: ingest complete inputs again, and replace their runs.
        executor: where the inputs are ingested (default: a local pool of ``jobs``
            processes); on a cluster, the workers read the inputs at their absolute paths.
        on_done: called with each input's row once it is ingested, skipped or failed.

    Raises:
        IngestError / OutputExistsError: two inputs of one name, an output that must not
            be written, a batch resumed with other options (all before any work starts).
    """
    options = options or IngestOptions()
    out_dir = Path(out_dir)
    inputs = [Path(p) for p in inputs]
    names = _names(inputs)
    camera = options.camera_info
    protected = [*inputs, *([camera] if camera else [])]
    _check_dir(out_dir, options, protected, force)
    for name in names:
        check_output(out_dir / name, True, protected)
    worker_options = replace(
        options, jobs=1, camera_info=Path(os.path.abspath(camera)) if camera else None
    )
    items, todo = _first_items(inputs, names, out_dir, force)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = {
        "format": BATCH_FORMAT,
        "version": 1,
        "routetools_version": __version__,
        "options": options_document(options),
        "files": [MANIFEST_FILE, "meta.json"],
    }
    write_file_atomic(out_dir / "meta.json", dump_json(meta), force=True)
    manifest = out_dir / MANIFEST_FILE
    write_file_atomic(manifest, manifest_csv(items), force=True)
    if on_done is not None:
        for item in items:
            if item.status is BatchStatus.SKIPPED:
                on_done(item)
    written = time.monotonic()
    paths = [os.path.abspath(inputs[i]) for i in todo]
    # OpenCV's threads in this process would hang a forked worker: clean workers
    with executor_or_local(executor, jobs, clean=True) as running:
        for task, (run, seconds, error, caught), _ in running.run(
            _ingest_task, worker_options, paths
        ):
            index = todo[task]
            item = _finish(items[index], out_dir, run, seconds, error, caught, force)
            items[index] = item
            if on_done is not None:
                on_done(item)
            if time.monotonic() - written >= WRITE_EVERY_S:
                write_file_atomic(manifest, manifest_csv(items), force=True)
                written = time.monotonic()
    write_file_atomic(manifest, manifest_csv(items), force=True)
    return items


def _first_items(
    inputs: Sequence[Path], names: Sequence[str], out_dir: Path, force: bool
) -> tuple[list[BatchItem], list[int]]:
    """The manifest's first rows (an input already complete in ``out_dir`` is skipped,
    unless ``force``) and the indices of the inputs still to ingest."""
    items: list[BatchItem] = []
    todo: list[int] = []
    for index, (path, name) in enumerate(zip(inputs, names, strict=True)):
        counts = None if force else _complete(out_dir / name)
        if counts is None:
            items.append(BatchItem(str(path), name, BatchStatus.PENDING))
            todo.append(index)
        else:
            items.append(
                BatchItem(
                    str(path),
                    name,
                    BatchStatus.SKIPPED,
                    counts.get("frames_read"),
                    counts.get("sightings"),
                )
            )
    return items, todo


def _finish(
    item: BatchItem,
    out_dir: Path,
    run: Any,
    seconds: float,
    error: str,
    caught: tuple[str, ...],
    force: bool,
) -> BatchItem:
    """Write an input's run (in this process) and make its manifest row."""
    from routetools.io.rundir import write_run

    if run is not None:
        try:
            write_run(out_dir / item.run, run, force=force)
        except RouteToolsError as err:
            run, error = None, " ".join(str(err).split())
    if run is None:
        return replace(
            item, status=BatchStatus.FAILED, seconds=seconds, error=error, warnings=caught
        )
    counts = run.meta["counts"]
    return replace(
        item,
        status=BatchStatus.INGESTED,
        frames=counts["frames_read"],
        sightings=counts["sightings"],
        seconds=seconds,
        warnings=caught,
    )
