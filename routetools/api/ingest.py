"""The ingest use cases: bags, image folders, simulation logs, batches and inspection."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from routetools.api._common import (
    PathLike,
    check_output_path,
    write_ingested,
)

if TYPE_CHECKING:
    from routetools.executor import Executor
    from routetools.ingest import IngestOptions
    from routetools.ingest.batch import BatchItem, IngestBatch
    from routetools.ingest.readers.bag import BagListing
    from routetools.ingest.survey import DictionarySurvey
    from routetools.model import Run


def ingest_bag(
    path: PathLike,
    out_dir: PathLike | None = None,
    *,
    options: IngestOptions | None = None,
    force: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
) -> Run:
    """Ingest a ROS 1 / ROS 2 bag or an MCAP file into a run, as ``routetools ingest bag``.

    Args:
        path: a ROS 1 ``.bag``, a ROS 2 bag directory, a ``.db3`` or an ``.mcap`` file.
        out_dir: write the run there too (the returned run then has that ``path``);
            ``None``: nothing is written.
        options: the ingest options (``IngestOptions(ids=parse_ids("1-9"), end_s=2.0)``:
            :class:`~routetools.ingest.IngestOptions`); ``None``: the defaults.
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are detected.

    Raises:
        MissingRecordingError: ``path`` (or ``camera_info``) does not exist (also a
            :class:`FileNotFoundError`).
        IngestError: a recording that cannot be read (no camera, no calibration, a
            corrupt bag).
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.ingest import IngestOptions
    from routetools.ingest import ingest_bag as ingest

    options = options or IngestOptions()
    check_output_path(out_dir, force, [path, options.camera_info])
    return write_ingested(ingest(Path(path), options, progress), out_dir, force)


def ingest_images(
    path: PathLike,
    camera_info: PathLike,
    out_dir: PathLike | None = None,
    *,
    options: IngestOptions | None = None,
    force: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
) -> Run:
    """Ingest a folder of camera frames (in name order) with its calibration file, as
    ``routetools ingest images``.

    Args:
        path: the folder of images (PNG, JPEG...), taken in name order.
        camera_info: the calibration (a ROS camera_info YAML or an OpenCV file).
        out_dir: write the run there too (the returned run then has that ``path``);
            ``None``: nothing is written.
        options: the ingest options, as :func:`ingest_bag`'s (its ``camera_info`` is
            ``camera_info``); its ``timestamps``, a CSV of ``file,t_s,compass_deg``
            (``None``: frames 0.1 s apart, the compass unknown).
        force: replace an existing ``out_dir`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are detected.

    Raises:
        MissingRecordingError: the folder, the calibration or the timestamps file does not
            exist (also a :class:`FileNotFoundError`).
        IngestError: an unusable calibration or timestamps file, an unreadable image.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.ingest import IngestOptions
    from routetools.ingest import ingest_images as ingest

    settings = dataclasses.replace(options or IngestOptions(), camera_info=Path(camera_info))
    check_output_path(out_dir, force, [path, camera_info, settings.timestamps])
    return write_ingested(ingest(Path(path), settings, progress), out_dir, force)


def ingest_log(
    path: PathLike,
    out_dir: PathLike | None = None,
    *,
    force: bool = False,
    ids: str | Iterable[int] | None = None,
    cell_size: float | None = None,
    tick: float | None = None,
    start: float | None = None,
    end: float | None = None,
) -> Run:
    """Ingest another simulator's CSV / JSONL log, as ``routetools ingest log``.

    Args:
        path: the log (``.csv``, ``.tsv`` or ``.jsonl``; layout in ``docs/ingest.md``).
        out_dir: write the run there too (the returned run then has that ``path``);
            ``None``: nothing is written.
        force: replace an existing ``out_dir`` that routetools wrote.
        ids: the landmark ids kept (``"1-9"``, ``[1, 2]``; default: all).
        cell_size: metres per cell (default: the log's header, else 0.1).
        tick: seconds per tick (default: the log's header, else 0.1).
        start, end: keep the ticks from / up to these seconds after the first.

    Raises:
        MissingRecordingError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        IngestError: a bad option value, or a log that breaks its layout (the message names
            the line and column).
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.ingest import IngestOptions, parse_ids
    from routetools.ingest import ingest_log as ingest

    text = ids if ids is None or isinstance(ids, str) else ",".join(map(str, sorted(ids)))
    settings = IngestOptions(
        ids=parse_ids(text), cell_m=cell_size, tick_s=tick, start_s=start, end_s=end
    )
    check_output_path(out_dir, force, [path])
    return write_ingested(ingest(Path(path), settings), out_dir, force)


def ingest_batch(
    inputs: PathLike | Sequence[PathLike],
    out_dir: PathLike,
    *,
    options: IngestOptions | None = None,
    jobs: int | None = None,
    force: bool = False,
    executor: Executor | None = None,
    on_start: Callable[[int], None] | None = None,
    on_done: Callable[[BatchItem], None] | None = None,
) -> IngestBatch:
    """Ingest many bags into ``out_dir/<name>/`` runs and ``out_dir/manifest.csv``, as
    ``routetools ingest batch``: an input already complete is skipped (unless ``force``), a
    bad one is reported in its row and the others go on (see
    :mod:`routetools.ingest.batch`).

    Args:
        inputs: bags (as :func:`ingest_bag` takes them) or glob patterns of them
            (``"bags/*.mcap"``): one, or several; run names (a file's stem) must differ.
        out_dir: the batch directory (created; an earlier batch is resumed).
        options: the ingest options of every input, as :func:`ingest_bag`'s (its ``jobs``
            is ignored: each input is one task); resuming with other options is refused.
        jobs: worker processes (default: every CPU).
        force: ingest complete inputs again, and replace their runs.
        executor: run on this executor (``routetools.executor``) instead of a local pool.
        on_start: called with the number of inputs, before the first is ingested.
        on_done: called with each input's row once it is ingested, skipped or failed.

    Raises:
        IngestError: a pattern that matches nothing, two inputs of one name, a batch
            resumed with other options (all before any input is ingested).
        OutputExistsError: ``out_dir`` is no batch directory, or it is an input.
    """
    from routetools.ingest.batch import IngestBatch, expand_inputs
    from routetools.ingest.batch import ingest_batch as ingest

    given = [inputs] if isinstance(inputs, str | os.PathLike) else list(inputs)
    paths = expand_inputs([os.fspath(i) for i in given])
    if on_start is not None:
        on_start(len(paths))
    items = ingest(
        paths, Path(out_dir), options, force=force, executor=executor, jobs=jobs, on_done=on_done
    )
    return IngestBatch(Path(out_dir), tuple(items))


@dataclass(frozen=True, slots=True)
class Inspection:
    """What a bag holds: its topics and what ingest would use them for and, when asked
    for, which ArUco dictionary finds its markers."""

    listing: BagListing
    survey: DictionarySurvey | None = None
    """Every dictionary family tried on a few frames (``None``: not asked for)."""


def inspect_recording(path: PathLike, *, detect: bool = False) -> Inspection:
    """List a bag's topics, types, counts and duration, and which topics ingest would use,
    as ``routetools ingest inspect``.

    Args:
        path: a ROS 1 ``.bag``, a ROS 2 bag directory, a ``.db3`` or an ``.mcap`` file.
        detect: also try every predefined ArUco dictionary family on up to 30 frames spread
            over the recording (:func:`routetools.ingest.survey.survey_dictionaries`).

    Raises:
        MissingRecordingError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        IngestError: a bag that cannot be read, or ``detect`` on a bag without a camera.
    """
    from routetools.errors import IngestError
    from routetools.ingest import IngestOptions, inspect_bag
    from routetools.ingest.readers import READERS
    from routetools.ingest.survey import survey_dictionaries

    listing = inspect_bag(Path(path))
    if not detect:
        return Inspection(listing)
    if listing.camera is None:
        raise IngestError(f"{path} has no camera topic, so there is nothing to detect.")
    with READERS["bag"](Path(path), IngestOptions()) as reader:
        total = next(i.count for i in listing.topics if i.topic == listing.camera)
        return Inspection(listing, survey_dictionaries(reader.frames(), total))
