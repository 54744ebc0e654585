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
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from routetools.errors import ExportError
from routetools.export.annotate import MarkerMark, stack_labels
from routetools.export.frames import kind_colour
from routetools.io.worldfile import run_world
from routetools.model.route import Route
from routetools.model.run import Run

if TYPE_CHECKING:
    from routetools.ingest.camera import CameraModel
    from routetools.io.replayfile import ReplayDir

WORLD_FRAME = "world"
BASE_FRAME = "base_link"
CAMERA_FRAME = "camera"
OPTICAL_ROTATION = (-0.5, 0.5, -0.5, 0.5)
"""The quaternion ``(x, y, z, w)`` of ``base_link`` (x forward, y left, z up) ->
``camera``, an optical frame (z forward, x right, y down)."""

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

SCENE_COLOURS: dict[str, tuple[int, int, int]] = {"S": (0, 0, 0), "R": (204, 121, 167)}
"""RGB of the memorised scenes (black) and the reverse route's (Okabe-Ito purple), as on
the report's maps."""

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


# -- protobuf helpers ----------------------------------------------------------------


def _schemas() -> dict[str, Any]:
    """The Foxglove protobuf message classes by schema name."""
    from foxglove_schemas_protobuf.CameraCalibration_pb2 import CameraCalibration
    from foxglove_schemas_protobuf.CompressedImage_pb2 import CompressedImage
    from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
    from foxglove_schemas_protobuf.ImageAnnotations_pb2 import ImageAnnotations
    from foxglove_schemas_protobuf.Log_pb2 import Log
    from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
    from foxglove_schemas_protobuf.PosesInFrame_pb2 import PosesInFrame
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    return {
        cls.DESCRIPTOR.full_name: cls
        for cls in (
            CompressedImage,
            CameraCalibration,
            ImageAnnotations,
            FrameTransform,
            Log,
            PoseInFrame,
            PosesInFrame,
            SceneUpdate,
        )
    }


def file_descriptor_set(message_class: Any) -> bytes:
    """The serialised ``FileDescriptorSet`` of a protobuf message class and everything it
    imports (the MCAP schema data of the ``protobuf`` encoding), dependencies first."""
    from google.protobuf.descriptor_pb2 import FileDescriptorSet

    ordered: list[Any] = []
    seen: set[str] = set()

    def visit(descriptor: Any) -> None:
        if descriptor.name in seen:
            return
        seen.add(descriptor.name)
        for dependency in descriptor.dependencies:
            visit(dependency)
        ordered.append(descriptor)

    visit(message_class.DESCRIPTOR.file)
    out = FileDescriptorSet()
    for descriptor in ordered:
        descriptor.CopyToProto(out.file.add())
    return bytes(out.SerializeToString(deterministic=True))


def _stamp(message: Any, t_ns: int) -> None:
    message.seconds, message.nanos = divmod(int(t_ns), 1_000_000_000)


def _colour(message: Any, rgb: tuple[int, int, int], alpha: float = 1.0) -> None:
    message.r, message.g, message.b = (c / 255.0 for c in rgb)
    message.a = alpha


def _pose(message: Any, x_m: float, y_m: float, yaw_compass_deg: float, z_m: float = 0.0) -> None:
    from routetools.ingest.heading import compass_to_enu_yaw_deg, yaw_quaternion

    message.position.x, message.position.y, message.position.z = x_m, y_m, z_m
    qx, qy, qz, qw = yaw_quaternion(compass_to_enu_yaw_deg(yaw_compass_deg))
    message.orientation.x, message.orientation.y = qx, qy
    message.orientation.z, message.orientation.w = qz, qw


# -- what goes into the file (pure: run -> messages) ------------------------------------


def frame_transform(
    t_ns: int,
    parent: str,
    child: str,
    translation_m: tuple[float, float, float],
    rotation: tuple[float, float, float, float],
    cls: Any,
) -> Any:
    """One ``foxglove.FrameTransform``: ``child``'s pose in ``parent`` (a translation in
    metres, a rotation quaternion ``(x, y, z, w)``)."""
    message = cls()
    _stamp(message.timestamp, t_ns)
    message.parent_frame_id, message.child_frame_id = parent, child
    message.translation.x, message.translation.y, message.translation.z = translation_m
    q = message.rotation
    q.x, q.y, q.z, q.w = rotation
    return message


def base_transform(t_ns: int, x_m: float, y_m: float, yaw_compass_deg: float, cls: Any) -> Any:
    """``world`` -> ``base_link``: the animat's pose (its heading as an ENU yaw)."""
    from routetools.ingest.heading import compass_to_enu_yaw_deg, yaw_quaternion

    rotation = yaw_quaternion(compass_to_enu_yaw_deg(yaw_compass_deg))
    return frame_transform(t_ns, WORLD_FRAME, BASE_FRAME, (x_m, y_m, 0.0), rotation, cls)


def camera_calibration(
    t_ns: int, camera: CameraModel, width_px: int, height_px: int, cls: Any
) -> Any:
    """One ``foxglove.CameraCalibration`` of the pinhole ``camera`` (K, its distortion, R
    the identity, P = [K | 0]) for images of ``width_px`` x ``height_px``."""
    message = cls()
    _stamp(message.timestamp, t_ns)
    message.frame_id = CAMERA_FRAME
    message.width, message.height = width_px, height_px
    message.distortion_model = camera.model
    message.D.extend(camera.d)
    message.K.extend(camera.k)
    message.R.extend((1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
    k = camera.k
    message.P.extend((k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0))
    return message


LABEL_FONT_PX = 16.0
"""The size of the annotations' texts (a 30th of a 480-row frame, as ``export frames``)."""


def image_annotations(
    t_ns: int,
    marks: Sequence[MarkerMark],
    cls: Any,
    cell_m: float,
    size_px: tuple[int, int] = (640, 480),
    tick_half_px: float = 14.0,
) -> Any:
    """One ``foxglove.ImageAnnotations`` of an image of ``size_px`` (width, height): per
    mark its outline (a line loop), the left edge, centre and right edge ticks (a line
    list), and two texts (id and distance in metres above, bearings in degrees below), kept
    apart by :func:`~routetools.export.annotate.stack_labels` (their widths estimated: the
    viewer's font is not known here)."""
    message = cls()
    _stamp(message.timestamp, t_ns)
    texts: list[tuple[str, float, float, bool, tuple[int, int, int]]] = []
    for mark in marks:
        rgb = kind_colour(mark.kind)
        top = mark.row_px - tick_half_px
        if mark.outline_px is not None:
            outline = message.points.add()
            _stamp(outline.timestamp, t_ns)
            outline.type = outline.LINE_LOOP
            outline.thickness = 2.0
            _colour(outline.outline_color, rgb)
            for x, y in mark.outline_px:
                point = outline.points.add()
                point.x, point.y = x, y
            top = min(top, min(y for _, y in mark.outline_px))
        ticks = message.points.add()
        _stamp(ticks.timestamp, t_ns)
        ticks.type = ticks.LINE_LIST
        ticks.thickness = 2.0
        _colour(ticks.outline_color, rgb)
        for edge in mark.edges:
            if edge.x_px is None:
                continue
            for y in (mark.row_px - tick_half_px, mark.row_px + tick_half_px):
                point = ticks.points.add()
                point.x, point.y = edge.x_px, y
        xs = [e.x_px for e in mark.edges if e.x_px is not None]
        middle = (min(xs) + max(xs)) / 2 if xs else size_px[0] / 2
        texts.append((mark.title(cell_m), middle, top - 4.0, True, rgb))
        texts.append((mark.bearings, middle, mark.row_px + tick_half_px + 4.0, False, rgb))
    sizes = [(0.62 * LABEL_FONT_PX * len(t[0]), 1.25 * LABEL_FONT_PX) for t in texts]
    corners = stack_labels(sizes, [(x, y, above) for _, x, y, above, _ in texts], *size_px)
    for (text, *_, rgb), (_, h), (x0, y0) in zip(texts, sizes, corners, strict=True):
        label = message.texts.add()
        _stamp(label.timestamp, t_ns)
        label.position.x, label.position.y = x0, y0 + h  # a text's origin: its bottom left
        label.text = text
        label.font_size = LABEL_FONT_PX
        _colour(label.text_color, rgb)
        _colour(label.background_color, (255, 255, 255), 0.8)
    return message


def world_objects(run: Run) -> list[tuple[str, str, float, float, float]]:
    """``(id, kind, x, y, radius)`` in cells of the landmarks, the base and the resource:
    from the world of a simulated run (:func:`~routetools.io.worldfile.run_world`), else
    placed from the sightings and the pose
    (:func:`routetools.report.mapobjects.estimated_objects`)."""
    world = run_world(run)
    if world is not None:
        out = [
            (str(lm.id), "landmark", lm.disc.x, lm.disc.y, lm.disc.radius_cells)
            for lm in world.landmarks
        ]
        for kind, disc in (("base", world.base), ("resource", world.resource)):
            out.append((kind, kind, disc.x, disc.y, disc.radius_cells))
        return out
    from routetools.report.mapobjects import estimated_objects

    kinds = dict(
        zip(run.sightings["id"].astype(str), run.sightings["kind"].astype(str), strict=True)
    )
    return [
        (ident, kinds.get(ident, "landmark"), x, y, r)
        for ident, (x, y, r) in estimated_objects(run).items()
    ]


def _entity(update: Any, t_ns: int, ident: str, label: str) -> Any:
    entity = update.entities.add()
    _stamp(entity.timestamp, t_ns)
    entity.frame_id = WORLD_FRAME
    entity.id = ident
    text = entity.texts.add()
    text.billboard = True
    text.scale_invariant = True
    text.font_size = 14.0
    text.text = label
    _colour(text.color, (0, 0, 0))
    return entity


def world_update(
    t_ns: int,
    objects: Sequence[tuple[str, str, float, float, float]],
    cell_m: float,
    estimated: bool,
    cls: Any,
) -> Any:
    """One ``foxglove.SceneUpdate`` with a cylinder and a label per object."""
    update = cls()
    for ident, kind, x, y, radius in objects:
        name = kind if ident == kind else f"{kind} {ident}"
        entity = _entity(
            update,
            t_ns,
            f"{kind}:{ident}",
            name + (" (placed from sightings)" if estimated else ""),
        )
        entity.texts[0].pose.position.x = x * cell_m
        entity.texts[0].pose.position.y = y * cell_m
        entity.texts[0].pose.position.z = 0.6
        entity.texts[0].pose.orientation.w = 1.0
        cylinder = entity.cylinders.add()
        cylinder.pose.position.x, cylinder.pose.position.y = x * cell_m, y * cell_m
        cylinder.pose.position.z = 0.25
        cylinder.pose.orientation.w = 1.0
        cylinder.size.x = cylinder.size.y = 2 * radius * cell_m
        cylinder.size.z = 0.5
        cylinder.bottom_scale = cylinder.top_scale = 1.0
        _colour(cylinder.color, kind_colour(kind), 0.8)
    return update


def scene_updates(
    route: Route,
    prefix: str,
    poses: dict[int, tuple[float, float, float]],
    tick_time: Callable[[int], int],
    cell_m: float,
    cls: Any,
    rgb: tuple[int, int, int],
) -> tuple[list[tuple[int, Any]], int]:
    """One ``foxglove.SceneUpdate`` per scene placed at the pose of its start tick (a sphere,
    an arrow along the scene's heading, and a label ``S0: ref {3} left, 68 ticks``, numbered
    from 0 as on the report's maps and in replays); returns ``[(t_ns, message)]`` and how
    many scenes had no frame of the run at their start."""
    from routetools.scene import landmark_label

    out = []
    left_out = 0
    for number, scene in enumerate(route.scenes):
        pose = poses.get(scene.t_start_tick)
        if pose is None:
            left_out += 1
            continue
        x, y, _yaw = pose
        t_ns = tick_time(scene.t_start_tick)
        reference = scene.reference
        bypass = reference.bypass.value if reference.bypass is not None else "none"
        update = cls()
        entity = _entity(
            update,
            t_ns,
            f"{prefix}{number}",
            f"{prefix}{number}: ref {landmark_label(reference)} {bypass}, "
            f"{scene.period_ticks} ticks",
        )
        label = entity.texts[0].pose
        label.position.x, label.position.y, label.position.z = x * cell_m, y * cell_m, 0.9
        label.orientation.w = 1.0
        sphere = entity.spheres.add()
        sphere.pose.position.x, sphere.pose.position.y = x * cell_m, y * cell_m
        sphere.pose.orientation.w = 1.0
        sphere.size.x = sphere.size.y = sphere.size.z = 0.3
        _colour(sphere.color, rgb)
        arrow = entity.arrows.add()
        _pose(arrow.pose, x * cell_m, y * cell_m, scene.heading_deg)
        arrow.shaft_length, arrow.shaft_diameter = 0.6, 0.05
        arrow.head_length, arrow.head_diameter = 0.2, 0.15
        _colour(arrow.color, rgb)
        out.append((t_ns, update))
    return out, left_out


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
        _stamp(trajectory.timestamp, t_first)
        trajectory.frame_id = WORLD_FRAME
        for tick, (x, y, yaw) in poses.items():
            _pose(trajectory.poses.add(), x * cell_m, y * cell_m, yaw)
            pose = schemas["foxglove.PoseInFrame"]()
            t_ns = clock(tick)
            _stamp(pose.timestamp, t_ns)
            pose.frame_id = WORLD_FRAME
            _pose(pose.pose, x * cell_m, y * cell_m, yaw)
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
            _stamp(log.timestamp, t_ns)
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
        _stamp(image.timestamp, frame.t_ns)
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
    schemas = _schemas()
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
