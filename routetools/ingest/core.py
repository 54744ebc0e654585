"""From frames and samples to a :class:`~routetools.model.run.Run` (the ingest pipeline).

One tick per camera frame (tick = the frame's index in the selected range), unless
``tick_s`` resamples: then tick = floor((t - t_first) / tick_s + 1/2), the last frame of a tick wins
and its ``t_ns`` becomes ``t_first + tick * tick_s``. Frames that do not decode are counted
(``counts.frames_failed``) and leave a gap in the ticks. Compass and pose are interpolated at
each frame time (on the circle for angles), held for one second after the last sample, and
NaN when unknown.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from routetools.errors import FlagOf, IngestError, Param
from routetools.ingest.camera import load_camera_file
from routetools.ingest.defaults import HEADING_HOLD_NS
from routetools.ingest.detect import DetectConfig, check_dictionary
from routetools.ingest.frames import FrameResult, detect_frames
from routetools.ingest.heading import interpolate_angles_deg, interpolate_values
from routetools.ingest.options import IngestOptions, MarkerSizes
from routetools.ingest.readers.base import READERS, FrameReader, Recording
from routetools.model.run import RUN_FORMAT, RUN_VERSION, SIGHTING_COLUMNS, Run

if TYPE_CHECKING:
    import pandas as pd

logger = logging.getLogger(__name__)

ProgressFn = Callable[[int, int | None], None]
"""Called as ``progress(frames_done, frames_total_or_None)`` after every frame."""


def _hint_sizes(hints: dict[str, Any]) -> MarkerSizes | None:
    size = hints.get("marker_size_m")
    if isinstance(size, int | float) and size > 0:
        return MarkerSizes(default_m=float(size))
    return None


def _resample(
    results: list[FrameResult], tick_s: float | None
) -> tuple[np.ndarray, np.ndarray, list[FrameResult]]:
    """Ticks, tick times and the frame kept for each tick."""
    decoded = [r for r in results if r.decoded]
    if tick_s is None:
        ticks = np.asarray([r.index for r in decoded], dtype=np.int64)
        times = np.asarray([r.t_ns for r in decoded], dtype=np.int64)
        return ticks, times, decoded
    tick_ns = round(tick_s * 1e9)
    t0 = results[0].t_ns
    kept: dict[int, FrameResult] = {}
    for r in decoded:
        kept[math.floor((r.t_ns - t0) / tick_ns + 0.5)] = r
    order = sorted(k for k in kept if k >= 0)
    ticks = np.asarray(order, dtype=np.int64)
    times = t0 + ticks * tick_ns
    return ticks, times.astype(np.int64), [kept[k] for k in order]


def sightings_table(rows: list[tuple[Any, ...]]) -> pd.DataFrame:
    """Sightings rows (in :data:`SIGHTING_COLUMNS` order) as a table with the run dtypes.

    An empty table keeps ``object`` columns for the strings: the run validator cannot reduce
    an empty pandas ``string`` column (pandas 3).
    """
    import pandas as pd

    table = pd.DataFrame(rows, columns=list(SIGHTING_COLUMNS))
    for name, dtype in SIGHTING_COLUMNS.items():
        table[name] = table[name].astype(object if dtype == "string" and not rows else dtype)
    return table


def build_run(
    results: list[FrameResult],
    recording: Recording,
    options: IngestOptions,
    config: DetectConfig,
    cell_m: float,
) -> Run:
    """Assemble the run from the per-frame detections and the recording's samples."""
    import pandas as pd

    if not results:
        where: tuple[str | Param, ...] = (
            (" in the selected ", Param("start_s"), "/", Param("end_s"), " range")
            if (options.start_s is not None or options.end_s is not None)
            else ()
        )
        raise IngestError(
            f"{recording.source.get('path')} has no camera frames", *where, "; nothing to ingest."
        )
    failed = sum(1 for r in results if not r.decoded)
    if failed == len(results):
        raise IngestError(
            f"none of the {len(results)} camera frames of {recording.source.get('path')} "
            "could be decoded; the images are corrupt or in an unsupported encoding."
        )
    ticks, times, kept = _resample(results, options.tick_s)
    tick_s = _tick_s(results, options)
    heads = recording.headings
    compass = interpolate_angles_deg(
        heads.t_ns, heads.values.get("compass_deg", np.zeros(0)), times, HEADING_HOLD_NS
    )
    frames = pd.DataFrame({"tick": ticks, "t_ns": times, "compass_deg": compass})
    poses = recording.poses
    if len(poses):
        frames["x"] = (
            interpolate_values(poses.t_ns, poses.values["x_m"], times, HEADING_HOLD_NS) / cell_m
        )
        frames["y"] = (
            interpolate_values(poses.t_ns, poses.values["y_m"], times, HEADING_HOLD_NS) / cell_m
        )
        frames["yaw_deg"] = interpolate_angles_deg(
            poses.t_ns, poses.values["yaw_deg"], times, HEADING_HOLD_NS
        )
    sightings = sightings_table(_sighting_rows(ticks, kept, cell_m))
    _log_what_was_left_out(str(recording.source.get("path")), results, kept, compass)
    source = dict(recording.source)
    source.update(
        {
            "camera": config.camera.describe(),
            "dictionary": config.dictionary,
            "marker_size_m": config.marker_sizes.describe(),
            "ids": config.ids.describe(),
            "goal_marker_ids": config.goals.describe(),
        }
    )
    meta = {
        "format": RUN_FORMAT,
        "version": RUN_VERSION,
        "source": source,
        "tick_s": tick_s,
        "cell_m": cell_m,
        "counts": {
            "frames_read": len(results),
            "frames_decoded": len(results) - failed,
            "frames_failed": failed,
            "sightings": len(sightings),
            "goal_sightings": {
                kind: int((sightings["kind"] == kind).sum()) for kind in ("resource", "base")
            },
        },
    }
    return Run(meta=meta, frames=frames, sightings=sightings)


def _tick_s(results: list[FrameResult], options: IngestOptions) -> float:
    """Seconds per tick: ``options.tick_s``, else the median interval between frames
    (0.1 s when the frames give no interval)."""
    if options.tick_s is not None:
        return float(options.tick_s)
    stamps = np.asarray([r.t_ns for r in results], dtype=np.int64)
    diffs = np.diff(stamps)
    diffs = diffs[diffs > 0]
    return float(np.median(diffs)) / 1e9 if len(diffs) else 0.1


def _sighting_rows(
    ticks: np.ndarray, kept: list[FrameResult], cell_m: float
) -> list[tuple[Any, ...]]:
    """The rows of the sightings table: each kept frame's sightings at its tick, distances
    in cells."""
    rows: list[tuple[Any, ...]] = []
    for tick, result in zip(ticks.tolist(), kept, strict=True):
        for s in result.sightings:
            # a goal marker is the goal object itself: id = kind, as in the simulator's runs
            ident = str(s.marker_id) if s.kind == "landmark" else s.kind
            rows.append(
                (
                    tick,
                    ident,
                    s.kind,
                    s.left_dir_deg,
                    s.left_dist_m / cell_m,
                    s.center_dir_deg,
                    s.center_dist_m / cell_m,
                    s.right_dir_deg,
                    s.right_dist_m / cell_m,
                )
            )
    return rows


def _log_what_was_left_out(
    path: str, results: list[FrameResult], kept: list[FrameResult], compass: np.ndarray
) -> None:
    """Log the frames that did not become ticks, and the ticks without a compass reading."""
    failed = [r.index for r in results if not r.decoded]
    if failed:
        shown = ", ".join(map(str, failed[:10])) + (", ..." if len(failed) > 10 else "")
        logger.warning(
            "%s: %d of %d camera frames could not be decoded and were left out "
            "(their ticks are gaps): frames %s",
            path,
            len(failed),
            len(results),
            shown,
        )
    merged = len(results) - len(failed) - len(kept)
    if merged:
        logger.debug(
            "%s: %d decoded frames were dropped by resampling (a later frame of the "
            "same tick was kept)",
            path,
            merged,
        )
    unknown = int(np.isnan(compass).sum())
    if unknown:
        logger.info(
            "%s: %d of %d ticks have no compass reading (no heading sample near "
            "them): their compass_deg is NaN",
            path,
            unknown,
            len(compass),
        )


def ingest_reader(
    reader: FrameReader,
    options: IngestOptions,
    progress: ProgressFn | None = None,
) -> Run:
    """Run the pipeline on an opened reader: samples, camera, streamed detection, the run."""
    recording = reader.recording()
    dictionary, sizes, cell_m = options.resolved(
        recording.hints.get("dictionary"),
        _hint_sizes(recording.hints),
        recording.hints.get("cell_m"),
    )
    dictionary = check_dictionary(dictionary)
    camera = load_camera_file(options.camera_info) if options.camera_info else recording.camera
    if camera is None:
        raise IngestError(
            f"{reader.path} has no camera calibration (no CameraInfo message); give one with ",
            Param("camera_info"),
            " (a ROS camera_info YAML or an OpenCV calibration file).",
        )
    config = DetectConfig(
        dictionary,
        options.ids,
        sizes,
        camera,
        options.goals(recording.hints),
        options.full_pass_every if reader.video else 1,
    )
    total = recording.frame_count
    done = 0

    def tick(_: FrameResult) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done, total)

    # what assembling and writing the run needs, imported meanwhile on the other core
    # (detection and decoding release the GIL): ~0.3-0.5 s off the serial path
    _import_in_background("pandas", "routetools.io.rundir")
    results = list(
        detect_frames(
            reader.frames(),
            config,
            options.jobs,
            options.chunk_frames,
            on_result=tick,
        )
    )
    return build_run(results, recording, options, config, cell_m)


def _import_in_background(*modules: str) -> None:
    """Import ``modules`` in a thread (a later import of them waits for it; not a daemon, so
    that the interpreter never exits in the middle of an import)."""
    import importlib
    import sys
    import threading

    missing = [m for m in modules if m not in sys.modules]
    if missing:
        threading.Thread(
            target=lambda: [importlib.import_module(m) for m in missing], name="ingest-imports"
        ).start()


def ingest_path(
    kind: str, path: Path, options: IngestOptions, progress: ProgressFn | None = None
) -> Run:
    """Ingest ``path`` with the registered reader of ``kind`` (``bag``, ``images``)."""
    if kind not in READERS:
        raise IngestError(f"unknown input kind {kind!r}; choose one of {', '.join(READERS)}.")
    with READERS[kind](Path(path), options) as reader:
        return ingest_reader(reader, options, progress)


def dictionary_hint(
    kind: str, path: Path, options: IngestOptions, run: Run, flag_of: FlagOf | None = None
) -> str | None:
    """When ``run``, ingested from ``path`` by the reader of ``kind``, has frames but no
    sighting: one line on which predefined ArUco dictionary finds markers in a sample of
    the recording's frames (the parameter named as ``flag_of`` names it); else ``None``."""
    counts = run.meta["counts"]
    if counts["sightings"] or not counts["frames_decoded"]:
        return None
    from routetools.ingest.survey import survey_dictionaries

    with READERS[kind](Path(path), options) as reader:
        survey = survey_dictionaries(reader.frames(), counts["frames_read"])
    hint: str = survey.hint(run.meta["source"]["dictionary"], flag_of=flag_of)
    return hint


def ingest_bag(
    path: Path, options: IngestOptions | None = None, progress: ProgressFn | None = None
) -> Run:
    """Ingest a ROS 1/ROS 2 bag or MCAP file into a run (see the module docs)."""
    return ingest_path("bag", path, options or IngestOptions(), progress)


def ingest_images(
    path: Path, options: IngestOptions | None = None, progress: ProgressFn | None = None
) -> Run:
    """Ingest a folder of images (needs ``options.camera_info``) into a run."""
    return ingest_path("images", path, options or IngestOptions(), progress)
