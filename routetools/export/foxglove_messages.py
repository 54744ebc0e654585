"""The messages of ``export foxglove`` (:mod:`routetools.export.foxglove` writes them): the
Foxglove protobuf classes, and each message made from a run (pure: run -> messages).

Positions are in metres in frame ``world`` (x east, y north, z up); orientations are the
yaw (ENU, counter-clockwise from east) as a quaternion.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from routetools.export.annotate import MarkerMark, stack_labels
from routetools.export.frames import kind_colour
from routetools.io.worldfile import run_world
from routetools.model.route import Route
from routetools.model.run import Run

if TYPE_CHECKING:
    from routetools.ingest.camera import CameraModel

__all__ = [
    "BASE_FRAME",
    "CAMERA_FRAME",
    "LABEL_FONT_PX",
    "OPTICAL_ROTATION",
    "SCENE_COLOURS",
    "WORLD_FRAME",
    "base_transform",
    "camera_calibration",
    "file_descriptor_set",
    "frame_transform",
    "image_annotations",
    "message_classes",
    "scene_updates",
    "set_pose",
    "stamp",
    "world_objects",
    "world_update",
]


WORLD_FRAME = "world"

BASE_FRAME = "base_link"

CAMERA_FRAME = "camera"

OPTICAL_ROTATION = (-0.5, 0.5, -0.5, 0.5)
"""The quaternion ``(x, y, z, w)`` of ``base_link`` (x forward, y left, z up) ->
``camera``, an optical frame (z forward, x right, y down)."""

SCENE_COLOURS: dict[str, tuple[int, int, int]] = {"S": (0, 0, 0), "R": (204, 121, 167)}
"""RGB of the memorised scenes (black) and the reverse route's (Okabe-Ito purple), as on
the report's maps."""


def message_classes() -> dict[str, Any]:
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


def stamp(message: Any, t_ns: int) -> None:
    """Set a timestamp message (seconds, nanos) to ``t_ns``."""
    message.seconds, message.nanos = divmod(int(t_ns), 1_000_000_000)


def _set_colour(message: Any, rgb: tuple[int, int, int], alpha: float = 1.0) -> None:
    message.r, message.g, message.b = (c / 255.0 for c in rgb)
    message.a = alpha


def set_pose(
    message: Any, x_m: float, y_m: float, yaw_compass_deg: float, z_m: float = 0.0
) -> None:
    """Set a pose message's position (metres) and orientation (from a compass yaw)."""
    from routetools.ingest.heading import compass_to_enu_yaw_deg, yaw_quaternion

    message.position.x, message.position.y, message.position.z = x_m, y_m, z_m
    qx, qy, qz, qw = yaw_quaternion(compass_to_enu_yaw_deg(yaw_compass_deg))
    message.orientation.x, message.orientation.y = qx, qy
    message.orientation.z, message.orientation.w = qz, qw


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
    stamp(message.timestamp, t_ns)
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
    stamp(message.timestamp, t_ns)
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
    stamp(message.timestamp, t_ns)
    texts: list[tuple[str, float, float, bool, tuple[int, int, int]]] = []
    for mark in marks:
        rgb = kind_colour(mark.kind)
        top = mark.row_px - tick_half_px
        if mark.outline_px is not None:
            outline = message.points.add()
            stamp(outline.timestamp, t_ns)
            outline.type = outline.LINE_LOOP
            outline.thickness = 2.0
            _set_colour(outline.outline_color, rgb)
            for x, y in mark.outline_px:
                point = outline.points.add()
                point.x, point.y = x, y
            top = min(top, min(y for _, y in mark.outline_px))
        ticks = message.points.add()
        stamp(ticks.timestamp, t_ns)
        ticks.type = ticks.LINE_LIST
        ticks.thickness = 2.0
        _set_colour(ticks.outline_color, rgb)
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
        stamp(label.timestamp, t_ns)
        label.position.x, label.position.y = x0, y0 + h  # a text's origin: its bottom left
        label.text = text
        label.font_size = LABEL_FONT_PX
        _set_colour(label.text_color, rgb)
        _set_colour(label.background_color, (255, 255, 255), 0.8)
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
    stamp(entity.timestamp, t_ns)
    entity.frame_id = WORLD_FRAME
    entity.id = ident
    text = entity.texts.add()
    text.billboard = True
    text.scale_invariant = True
    text.font_size = 14.0
    text.text = label
    _set_colour(text.color, (0, 0, 0))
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
        _set_colour(cylinder.color, kind_colour(kind), 0.8)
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
        _set_colour(sphere.color, rgb)
        arrow = entity.arrows.add()
        set_pose(arrow.pose, x * cell_m, y * cell_m, scene.heading_deg)
        arrow.shaft_length, arrow.shaft_diameter = 0.6, 0.05
        arrow.head_length, arrow.head_diameter = 0.2, 0.15
        _set_colour(arrow.color, rgb)
        out.append((t_ns, update))
    return out, left_out
