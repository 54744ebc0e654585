"""``export foxglove``: a run as an MCAP file for Foxglove, with Foxglove's protobuf schemas.

Topics (every message stamped with the run's own time, ``t_ns`` of the tick it belongs to;
nothing in the file depends on the clock of the export):

========================  ==========================  ====================================
topic                     schema                      messages
========================  ==========================  ====================================
``/camera/image``         ``foxglove.CompressedImage``  one per frame (the bag's PNG/JPEG,
                                                        or the rendered frame as PNG)
``/camera/calibration``   ``foxglove.CameraCalibration`` one per frame: the intrinsics
                                                        (the bag's CameraInfo or calibration
                                                        file, or the rendered camera's)
``/camera/annotations``   ``foxglove.ImageAnnotations`` one per frame: each sighting's
                                                        outline, id and distance in metres,
                                                        left edge / centre / right edge
                                                        ticks, bearings
``/tf``                   ``foxglove.FrameTransform``   ``world`` -> ``base_link`` per frame
                                                        with a pose; ``base_link`` ->
                                                        ``camera`` per camera frame
``/animat/pose``          ``foxglove.PoseInFrame``      one per frame with a pose
``/animat/trajectory``    ``foxglove.PosesInFrame``     one, at the first frame: the path
``/world``                ``foxglove.SceneUpdate``      one, at the first frame: landmarks,
                                                        base and resource as entities
``/route/scenes``         ``foxglove.SceneUpdate``      one per memorised scene, at its start
``/route/back_scenes``    ``foxglove.SceneUpdate``      one per reverse-route scene
``/replay/verdicts``      ``foxglove.Log``              one per replayed tick (``--replay``)
========================  ==========================  ====================================

Positions are in metres (cells times ``cell_m``) in frame ``world``: x east, y north, z up;
orientations are the yaw (ENU, counter-clockwise from east) as a quaternion. ``base_link``
is the animat (x forward, y left, z up); ``camera``, the frame of the images and of the
calibration, is its optical frame (z forward, x right, y down), looking along the heading
from ``camera_height_m`` above the floor for a rendered run (the renderer's), from the
animat's origin for a recorded one (its mount is not in the run). Scenes are placed at the
pose of the run's frame at their start tick; a scene whose start tick is not a frame of the
run is left out (and counted in the summary): a reverse route's ticks continue after its
direct route's end, so they are frames only of a run that went on home.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from routetools.errors import ExportError
from routetools.export.foxglove_messages import (
    BASE_FRAME,
    CAMERA_FRAME,
    OPTICAL_ROTATION,
    SCENE_COLOURS,
    WORLD_FRAME,
    base_transform,
    camera_calibration,
    file_descriptor_set,
    frame_transform,
    image_annotations,
    message_classes,
    scene_updates,
    set_pose,
    stamp,
    world_objects,
    world_update,
)
from routetools.io.worldfile import run_world
from routetools.model.route import Route
from routetools.model.run import Run

if TYPE_CHECKING:
    from routetools.ingest.camera import CameraModel
    from routetools.io.replayfile import ReplayDir


TOPICS: dict[str, str] = {
    "/camera/image": "foxglove.CompressedImage",
    "/camera/calibration": "foxglove.CameraCalibration",
    "/camera/annotations": "foxglove.ImageAnnotations",
    "/tf": "foxglove.FrameTransform",
    "/animat/pose": "foxglove.PoseInFrame",
    "/animat/trajectory": "foxglove.PosesInFrame",
    "/world": "foxglove.SceneUpdate",
    "/route/scenes": "foxglove.SceneUpdate",
    "/route/back_scenes": "foxglove.SceneUpdate",
    "/replay/verdicts": "foxglove.Log",
}
"""Every topic the export can write and its schema, in channel order."""


LOG_LEVELS = {
    "lost": "WARNING",
    "reached_goal": "INFO",
    "matched": "INFO",
    "advanced": "INFO",
    "passed": "INFO",
    "searching": "DEBUG",
}
"""``foxglove.Log`` level of each replay verdict (unknown verdicts: INFO)."""


@dataclass(frozen=True, slots=True)
class FoxgloveSummary:
    """What :func:`write_foxglove` wrote: messages per topic, and what was left out.

    Attributes:
        scenes_left_out: scenes of the memorised route whose start tick is no frame of
            the run.
        back_scenes_left_out: the same, of the reverse route.
    """

    path: Path
    messages: dict[str, int]
    scenes_left_out: int
    back_scenes_left_out: int = 0


def _tick_clock(run: Run) -> Callable[[int], int]:
    """tick -> t_ns: the frame's ``t_ns``, else extrapolated with ``tick_s`` from the first."""
    frames = run.frames
    known = dict(zip(frames["tick"].tolist(), frames["t_ns"].tolist(), strict=True))
    tick0 = int(frames["tick"].iloc[0]) if len(frames) else 0
    t0 = int(frames["t_ns"].iloc[0]) if len(frames) else 0
    tick_ns = run.tick_s * 1e9

    def clock(tick: int) -> int:
        value = known.get(tick)
        return int(value) if value is not None else max(0, t0 + round((tick - tick0) * tick_ns))

    return clock


def _poses(run: Run) -> dict[int, tuple[float, float, float]]:
    frames = run.frames
    if not {"x", "y", "yaw_deg"} <= set(frames.columns):
        return {}
    table = frames[["tick", "x", "y", "yaw_deg"]].to_numpy(dtype=float)
    return {int(t): (x, y, yaw) for t, x, y, yaw in table if np.isfinite([x, y, yaw]).all()}


def _small_messages(
    run: Run,
    route: Route | None,
    back: Route | None,
    replay: ReplayDir | None,
    schemas: dict[str, Any],
) -> tuple[list[tuple[int, str, Any]], dict[str, int]]:
    """Every message but the camera's, as ``(t_ns, topic, message)``, and per scene prefix
    (``S``, ``R``) how many scenes were left out."""
    clock = _tick_clock(run)
    poses = _poses(run)
    cell_m = run.cell_m
    t_first = clock(int(run.frames["tick"].iloc[0]))
    out: list[tuple[int, str, Any]] = []
    if poses:
        trajectory = schemas["foxglove.PosesInFrame"]()
        stamp(trajectory.timestamp, t_first)
        trajectory.frame_id = WORLD_FRAME
        for tick, (x, y, yaw) in poses.items():
            set_pose(trajectory.poses.add(), x * cell_m, y * cell_m, yaw)
            pose = schemas["foxglove.PoseInFrame"]()
            t_ns = clock(tick)
            stamp(pose.timestamp, t_ns)
            pose.frame_id = WORLD_FRAME
            set_pose(pose.pose, x * cell_m, y * cell_m, yaw)
            out.append((t_ns, "/animat/pose", pose))
            tf = base_transform(
                t_ns, x * cell_m, y * cell_m, yaw, schemas["foxglove.FrameTransform"]
            )
            out.append((t_ns, "/tf", tf))
        out.append((t_first, "/animat/trajectory", trajectory))
    objects = world_objects(run)
    if objects:
        out.append(
            (
                t_first,
                "/world",
                world_update(
                    t_first,
                    objects,
                    cell_m,
                    run_world(run) is None,
                    schemas["foxglove.SceneUpdate"],
                ),
            )
        )
    left_out = {"S": 0, "R": 0}
    for topic, prefix, given in (("/route/scenes", "S", route), ("/route/back_scenes", "R", back)):
        if given is None:
            continue
        updates, missed = scene_updates(
            given,
            prefix,
            poses,
            clock,
            cell_m,
            schemas["foxglove.SceneUpdate"],
            SCENE_COLOURS[prefix],
        )
        left_out[prefix] = missed
        out.extend((t_ns, topic, update) for t_ns, update in updates)
    if replay is not None:
        cls = schemas["foxglove.Log"]
        for row in replay.timeline.to_dict("records"):
            log = cls()
            t_ns = clock(int(row["tick"]))
            stamp(log.timestamp, t_ns)
            verdict = str(row["verdict"])
            log.level = cls.Level.Value(LOG_LEVELS.get(verdict, "INFO"))
            score = float(row["score"])
            log.message = (
                f"tick {int(row['tick'])}: scene {int(row['scene'])} {verdict}"
                + (f", score {score:.2f}" if math.isfinite(score) else "")
                + (f" - {row['reasons']}" if row.get("reasons") else "")
            )
            log.name = "routetools.replay"
            out.append((t_ns, "/replay/verdicts", log))
    return out, left_out


def _camera_messages(
    frames: Iterator[Any],
    schemas: dict[str, Any],
    camera: CameraModel,
    mount_z_m: float,
    cell_m: float,
) -> Iterator[tuple[int, str, Any]]:
    """Per frame, in the order of :data:`TOPICS`: the image, its calibration, its
    annotations and where the camera sits on the animat (``mount_z_m`` above its origin)."""
    image_cls = schemas["foxglove.CompressedImage"]
    for frame in frames:
        image = image_cls()
        stamp(image.timestamp, frame.t_ns)
        image.frame_id = CAMERA_FRAME
        image.data = frame.data
        image.format = frame.format
        yield frame.t_ns, "/camera/image", image
        height_px, width_px = frame.image.shape[:2]
        yield (
            frame.t_ns,
            "/camera/calibration",
            camera_calibration(
                frame.t_ns, camera, width_px, height_px, schemas["foxglove.CameraCalibration"]
            ),
        )
        yield (
            frame.t_ns,
            "/camera/annotations",
            image_annotations(
                frame.t_ns,
                frame.marks,
                schemas["foxglove.ImageAnnotations"],
                cell_m,
                (width_px, height_px),
            ),
        )
        yield (
            frame.t_ns,
            "/tf",
            frame_transform(
                frame.t_ns,
                BASE_FRAME,
                CAMERA_FRAME,
                (0.0, 0.0, mount_z_m),
                OPTICAL_ROTATION,
                schemas["foxglove.FrameTransform"],
            ),
        )


def write_foxglove(
    run: Run,
    out_path: Path,
    bag: Path | None = None,
    route: Route | None = None,
    back: Route | None = None,
    replay: ReplayDir | None = None,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FoxgloveSummary:
    """Write ``run`` (camera frames from ``bag``, or rendered for a simulated run) with its
    memorised ``route``, the reverse route ``back`` and a ``replay``'s verdicts as one MCAP
    file for Foxglove, atomically (see the module's table of topics).

    Raises:
        ExportError: the frames cannot be had (see
            :class:`~routetools.export.source.FrameSource`), or the run has no frames.
    """
    from routetools.export.source import FrameSource
    from routetools.io.files import write_path_atomic
    from routetools.render import RenderOptions

    if len(run.frames) == 0:
        raise ExportError(f"the run {run.path} has no frames; there is nothing to export.")
    schemas = message_classes()
    source = FrameSource(run, bag)
    mount_z_m = 0.0 if bag is not None else RenderOptions().camera_height_m
    small, left_out = _small_messages(run, route, back, replay, schemas)
    order = {topic: i for i, topic in enumerate(TOPICS)}
    small.sort(key=lambda item: (item[0], order[item[1]]))
    counts = dict.fromkeys(TOPICS, 0)
    done = [0]

    def camera() -> Iterator[tuple[int, str, Any]]:
        for item in _camera_messages(iter(source), schemas, source.camera, mount_z_m, run.cell_m):
            if item[1] == "/camera/image":
                done[0] += 1
                if progress:
                    progress(done[0], source.total)
            yield item

    def write(path: Path) -> None:
        from mcap.writer import CompressionType, Writer

        with path.open("wb") as stream:
            writer = Writer(stream, compression=CompressionType.ZSTD)
            writer.start(profile="", library="routetools")
            schema_ids = {
                name: writer.register_schema(
                    name=name, encoding="protobuf", data=file_descriptor_set(cls)
                )
                for name, cls in schemas.items()
            }
            channels: dict[str, int] = {}
            merged = heapq.merge(camera(), small, key=lambda item: (item[0], order[item[1]]))
            for t_ns, topic, message in merged:
                if topic not in channels:
                    channels[topic] = writer.register_channel(
                        topic=topic,
                        message_encoding="protobuf",
                        schema_id=schema_ids[TOPICS[topic]],
                    )
                writer.add_message(
                    channel_id=channels[topic],
                    log_time=t_ns,
                    publish_time=t_ns,
                    sequence=counts[topic],
                    data=message.SerializeToString(deterministic=True),
                )
                counts[topic] += 1
            writer.finish()

    write_path_atomic(Path(out_path), write, force=force)
    return FoxgloveSummary(
        Path(out_path), {t: n for t, n in counts.items() if n}, left_out["S"], left_out["R"]
    )
