"""``render_run``: the camera frames of a simulated run, written as a real bag.

Needs the run's world (``meta.world``, a ``routetools.world`` document: its landmarks, goals
and ``animat.fov_deg``/``range``), ``meta.tick_s``, ``meta.cell_m`` and the frames' ``t_ns``,
``x``, ``y``, ``yaw_deg`` (``compass_deg`` feeds the Imu when present). Topics (every message
stamped with the frame's ``t_ns``):

- ``/camera/image/compressed`` sensor_msgs/CompressedImage (PNG, mono8; or JPEG);
- ``/camera/camera_info`` sensor_msgs/CameraInfo (pinhole, no distortion);
- ``/imu/data`` sensor_msgs/Imu: orientation = the compass heading as an ENU yaw quaternion;
- ``/odom`` nav_msgs/Odometry: the true pose in metres, ENU, and its finite-difference twist;
- ``/cmd_vel`` geometry_msgs/Twist: the same velocities as commands;
- ``/routetools/render_info`` std_msgs/String (once): JSON with dictionary, marker size, cell
  size and the goal marker ids, which ingest uses as its defaults.

Besides one marker per landmark, the resource and the base each carry a marker (ids
:data:`~routetools.ingest.defaults.DEFAULT_RESOURCE_MARKER_IDS` /
:data:`~routetools.ingest.defaults.DEFAULT_BASE_MARKER_IDS` by default), so an ingested
recording sees its goals.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any

import numpy as np

from routetools.errors import Param, RouteToolsError, SimError
from routetools.ingest.camera import CameraModel, pinhole_camera
from routetools.ingest.defaults import (
    DEFAULT_BASE_MARKER_IDS,
    DEFAULT_CAMERA_HEIGHT_M,
    DEFAULT_DICTIONARY,
    DEFAULT_IMAGE_SIZE,
    DEFAULT_MARKER_SIZE_M,
    DEFAULT_QUIET_ZONE,
    DEFAULT_RESOURCE_MARKER_IDS,
)
from routetools.ingest.heading import compass_to_enu_yaw_deg, yaw_quaternion
from routetools.io.worldfile import run_world
from routetools.model.run import Run
from routetools.model.world import World
from routetools.render.bagwrite import BagFormat, BagSink, open_bag
from routetools.render.draw import MarkerAtlas, draw_frame, floor_background
from routetools.render.scene import MarkerView, billboards, marker_views

IMAGE_TOPIC = "/camera/image/compressed"
CAMERA_INFO_TOPIC = "/camera/camera_info"
IMU_TOPIC = "/imu/data"
ODOM_TOPIC = "/odom"
CMD_VEL_TOPIC = "/cmd_vel"
RENDER_INFO_TOPIC = "/routetools/render_info"


class ImageFormat(StrEnum):
    """Compression of the rendered frames."""

    PNG = "png"
    JPEG = "jpeg"


@dataclass(frozen=True, slots=True)
class RenderOptions:
    """How to render.

    Attributes:
        width_px, height_px: image size.
        fov_deg: horizontal field of view; ``None`` = the world's ``animat.fov_deg`` (else 120).
        dictionary: ArUco dictionary of the markers.
        marker_size_m: side of the black marker square.
        quiet_zone: white border width as a fraction of the marker side.
        camera_height_m: camera (and marker centre) height above the floor.
        image_format: PNG (lossless, default) or JPEG.
        jpeg_quality: JPEG quality 1..100.
        png_compression: PNG (zlib) compression level 0..9: 1 is fast, 9 is smallest.
        bag_format: ros2-mcap, ros2-sqlite3 or ros1.
        max_range_cells: draw landmarks up to this far; ``None`` = the world's ``animat.range``
            (60 when absent); ``math.inf`` draws every landmark in front of the camera.
        resource_marker_id, base_marker_id: the ArUco id drawn on the resource / the base
            (``None`` = no marker there).
    """

    width_px: int = DEFAULT_IMAGE_SIZE[0]
    height_px: int = DEFAULT_IMAGE_SIZE[1]
    fov_deg: float | None = None
    dictionary: str = DEFAULT_DICTIONARY
    marker_size_m: float = DEFAULT_MARKER_SIZE_M
    quiet_zone: float = DEFAULT_QUIET_ZONE
    camera_height_m: float = DEFAULT_CAMERA_HEIGHT_M
    image_format: ImageFormat = ImageFormat.PNG
    jpeg_quality: int = 95
    png_compression: int = 1
    bag_format: BagFormat = BagFormat.ROS2_MCAP
    max_range_cells: float | None = None
    resource_marker_id: int | None = DEFAULT_RESOURCE_MARKER_IDS[0]
    base_marker_id: int | None = DEFAULT_BASE_MARKER_IDS[0]

    @property
    def goal_marker_ids(self) -> dict[str, int]:
        """``{"resource": id, "base": id}`` for the goals that carry a marker."""
        out = {}
        if self.resource_marker_id is not None:
            out["resource"] = self.resource_marker_id
        if self.base_marker_id is not None:
            out["base"] = self.base_marker_id
        return out

    def __post_init__(self) -> None:
        if self.width_px < 16 or self.height_px < 16:
            raise SimError(
                f"the image size {self.width_px}x{self.height_px} is too small; give at least "
                "16x16 pixels.",
                parameter="width_px" if self.width_px < 16 else "height_px",
            )
        if self.marker_size_m <= 0 or not math.isfinite(self.marker_size_m):
            raise SimError(
                Param("marker_size_m", self.marker_size_m), " must be a positive number of metres."
            )
        if self.fov_deg is not None and not 1 <= self.fov_deg <= 170:
            raise SimError(Param("fov_deg", self.fov_deg), " must be between 1 and 170 degrees.")
        if not 1 <= self.jpeg_quality <= 100:
            raise SimError(Param("jpeg_quality", self.jpeg_quality), " must be between 1 and 100.")
        if not 0 <= self.png_compression <= 9:
            raise SimError(
                Param("png_compression", self.png_compression), " must be between 0 and 9."
            )
        if self.resource_marker_id is not None and self.resource_marker_id == self.base_marker_id:
            raise SimError(
                f"the resource and the base both have marker id "
                f"{self.base_marker_id}; give them different ids."
            )


@dataclass(frozen=True, slots=True)
class RenderSummary:
    """What was written."""

    path: Path
    frames: int
    markers_drawn: int
    camera: CameraModel


def parse_size(size: str) -> tuple[int, int]:
    """Parse an image size ``WxH`` (e.g. ``640x480``) into width and height in pixels."""
    parts = size.lower().replace("*", "x").split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise SimError(Param("size", size), " is not WIDTHxHEIGHT in pixels, e.g. 640x480.")
    return int(parts[0]), int(parts[1])


def select_pass(run: Run, pass_number: int) -> Run:
    """The run restricted to the frames of pass ``pass_number`` (the ``pass`` column).

    Raises:
        SimError: the run has no ``pass`` column, or no frame of that pass.
    """
    frames = run.frames
    if "pass" not in frames.columns:
        raise SimError(
            "the run's frames have no 'pass' column, so ",
            Param("pass_number"),
            " cannot pick a leg; render the whole run (leave out ",
            Param("pass_number"),
            ").",
        )
    passes = frames["pass"].dropna()
    keep = frames["pass"] == pass_number
    if not keep.any():
        have = ", ".join(str(int(p)) for p in sorted(passes.unique()))
        raise SimError(f"the run has no pass {pass_number}; its passes are: {have or 'none'}.")
    chosen = frames[keep.fillna(False).to_numpy(dtype=bool)].reset_index(drop=True)
    ticks = set(chosen["tick"].tolist())
    sightings = run.sightings[run.sightings["tick"].isin(ticks)].reset_index(drop=True)
    return Run(
        meta=run.meta,
        frames=chosen,
        sightings=sightings,
        events=tuple(e for e in run.events if e.tick in ticks),
        path=run.path,
    )


@dataclass(frozen=True, slots=True)
class _Setup:
    world: World
    cell_m: float
    camera: CameraModel
    max_range: float | None
    dictionary_size: int
    carriers: list[tuple[int, int, str, float, float]]


def _setup(run: Run, options: RenderOptions) -> _Setup:
    try:
        world = run_world(run)
    except RouteToolsError as err:
        raise SimError(f"render needs the run's world: {err}") from err
    if world is None:
        raise SimError(
            "the run has no meta.world; render needs a simulated run (or a run whose "
            "meta.world is a world document)."
        )
    for column in ("t_ns", "x", "y", "yaw_deg"):
        if column not in run.frames.columns:
            raise SimError(
                f"the run's frames have no {column!r} column; render needs the "
                "pose (x, y, yaw_deg) and t_ns of every frame."
            )
    if run.frames[["x", "y", "yaw_deg"]].isna().any().any():
        raise SimError(
            "the run's frames have missing x, y or yaw_deg values; render needs "
            "the true pose of every frame."
        )
    fov = options.fov_deg or world.animat.fov_deg
    if options.max_range_cells is not None:
        max_range = None if math.isinf(options.max_range_cells) else options.max_range_cells
    else:
        max_range = world.animat.range_cells
    from routetools.ingest.detect import dictionary_size

    size = dictionary_size(options.dictionary)
    return _Setup(
        world,
        run.cell_m,
        pinhole_camera(options.width_px, options.height_px, fov),
        max_range,
        size,
        billboards(world, size, options.goal_marker_ids),
    )


def _views(
    setup: _Setup, options: RenderOptions, x: float, y: float, yaw: float
) -> list[MarkerView]:
    return marker_views(
        setup.world,
        x,
        y,
        yaw,
        cell_m=setup.cell_m,
        k=setup.camera.matrix,
        width_px=options.width_px,
        height_px=options.height_px,
        marker_size_m=options.marker_size_m,
        quiet_zone=options.quiet_zone,
        camera_height_m=options.camera_height_m,
        dictionary_size=setup.dictionary_size,
        max_range_cells=setup.max_range,
        carriers=setup.carriers,
    )


def frame_views(run: Run, options: RenderOptions | None = None) -> list[list[MarkerView]]:
    """The billboards of every frame (for truth tables in tests and benchmarks)."""
    options = options or RenderOptions()
    setup = _setup(run, options)
    return [
        _views(setup, options, float(x), float(y), float(yaw))
        for x, y, yaw in run.frames[["x", "y", "yaw_deg"]].itertuples(index=False)
    ]


def _encode(image: np.ndarray, options: RenderOptions) -> tuple[bytes, str]:
    import cv2

    if options.image_format is ImageFormat.JPEG:
        ok, buf = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, options.jpeg_quality])
        fmt = "mono8; jpeg compressed mono8"
    else:
        ok, buf = cv2.imencode(
            ".png", image, [cv2.IMWRITE_PNG_COMPRESSION, options.png_compression]
        )
        fmt = "mono8; png compressed mono8"
    if not ok:
        raise SimError("OpenCV could not encode a rendered frame.")
    return buf.tobytes(), fmt


def _write_static(
    sink: BagSink, t_ns: int, camera: CameraModel, options: RenderOptions, cell_m: float
) -> None:
    types = sink.types
    info = {
        "dictionary": options.dictionary,
        "marker_size_m": options.marker_size_m,
        "cell_m": cell_m,
        "quiet_zone": options.quiet_zone,
        "camera_height_m": options.camera_height_m,
        "resource_marker_ids": [options.resource_marker_id]
        if options.resource_marker_id is not None
        else [],
        "base_marker_ids": [options.base_marker_id] if options.base_marker_id is not None else [],
    }
    sink.write(
        RENDER_INFO_TOPIC,
        "std_msgs/msg/String",
        t_ns,
        types["std_msgs/msg/String"](data=json.dumps(info, sort_keys=True)),
    )


def _camera_info(sink: BagSink, t_ns: int, camera: CameraModel) -> Any:
    types = sink.types
    k = np.asarray(camera.k, dtype=np.float64)
    d = np.asarray(camera.d, dtype=np.float64)
    r = np.eye(3).ravel()
    p = np.array([k[0], 0, k[2], 0, 0, k[4], k[5], 0, 0, 0, 1, 0], dtype=np.float64)
    roi = types["sensor_msgs/msg/RegionOfInterest"](
        x_offset=0, y_offset=0, height=0, width=0, do_rectify=False
    )
    fields = {"D": d, "K": k, "R": r, "P": p} if sink.ros1 else {"d": d, "k": k, "r": r, "p": p}
    return types["sensor_msgs/msg/CameraInfo"](
        header=sink.header(CAMERA_INFO_TOPIC, t_ns, "camera_optical"),
        height=camera.height_px,
        width=camera.width_px,
        distortion_model="plumb_bob",
        binning_x=0,
        binning_y=0,
        roi=roi,
        **fields,
    )


def _vec3(types: Any, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Any:
    return types["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)


def _quat(types: Any, yaw_enu_deg: float) -> Any:
    qx, qy, qz, qw = yaw_quaternion(yaw_enu_deg)
    return types["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw)


def render_camera(run: Run, options: RenderOptions | None = None) -> CameraModel:
    """The pinhole camera that :func:`rendered_frames` renders ``run`` with."""
    return _setup(run, options or RenderOptions()).camera


def rendered_frames(
    run: Run, options: RenderOptions | None = None
) -> Iterator[tuple[np.ndarray, list[MarkerView]]]:
    """Every frame of ``run`` rendered in memory, in frame order: the mono8 image and the
    billboards drawn on it."""
    options = options or RenderOptions()
    setup = _setup(run, options)
    from routetools.ingest.detect import get_dictionary

    atlas = MarkerAtlas(get_dictionary(options.dictionary), options.quiet_zone)
    k = setup.camera.matrix
    for x, y, yaw in run.frames[["x", "y", "yaw_deg"]].itertuples(index=False):
        views = _views(setup, options, float(x), float(y), float(yaw))
        eye = (float(x) * setup.cell_m, float(y) * setup.cell_m, options.camera_height_m)
        image = draw_frame(
            views, atlas, floor_background(options.width_px, options.height_px, k, eye, float(yaw))
        )
        yield image, views


def _write_image(sink: BagSink, t: int, image: np.ndarray, options: RenderOptions) -> None:
    """One frame's image on ``IMAGE_TOPIC``, encoded as ``options`` say."""
    types = sink.types
    data, fmt = _encode(image, options)
    sink.write(
        IMAGE_TOPIC,
        "sensor_msgs/msg/CompressedImage",
        t,
        types["sensor_msgs/msg/CompressedImage"](
            header=sink.header(IMAGE_TOPIC, t, "camera_optical"),
            format=fmt,
            data=np.frombuffer(data, dtype=np.uint8),
        ),
    )


def _motion(
    t_ns: np.ndarray, poses: tuple[np.ndarray, np.ndarray, np.ndarray], i: int, cell_m: float
) -> tuple[float, float]:
    """The speed (m/s) and turn rate (rad/s, counter-clockwise) at frame ``i``, from its
    pose and the next one's (the previous one's at the last frame); ``poses`` holds the
    frames' ``x``, ``y`` (cells) and ``yaw_deg``."""
    xs, ys, yaws = poses
    total = len(t_ns)
    j = i + 1 if i + 1 < total else i
    h = i if i + 1 < total else i - 1
    dt = (t_ns[j] - t_ns[h]) / 1e9 if total > 1 and t_ns[j] > t_ns[h] else 0.0
    speed = omega = 0.0
    if dt > 0:
        speed = math.hypot(xs[j] - xs[h], ys[j] - ys[h]) * cell_m / dt
        turn = (yaws[j] - yaws[h] + 180.0) % 360.0 - 180.0
        omega = -math.radians(turn) / dt
    return speed, omega


def render_run(
    run: Run,
    out_path: Path,
    options: RenderOptions | None = None,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> RenderSummary:
    """Render every frame of ``run`` and write the bag to ``out_path`` (atomically)."""
    options = options or RenderOptions()
    setup = _setup(run, options)
    camera = setup.camera
    frames = run.frames
    t_ns = frames["t_ns"].to_numpy(dtype=np.int64)
    xs = frames["x"].to_numpy(dtype=float)
    ys = frames["y"].to_numpy(dtype=float)
    yaws = frames["yaw_deg"].to_numpy(dtype=float)
    compass = (
        frames["compass_deg"].to_numpy(dtype=float)
        if "compass_deg" in frames
        else np.full(len(frames), np.nan)
    )
    cov9 = np.zeros(9)
    cov36 = np.zeros(36)
    drawn = 0
    total = len(frames)
    with open_bag(Path(out_path), options.bag_format, force=force) as sink:
        types = sink.types
        for i, (image, views) in enumerate(rendered_frames(run, options)):
            t = int(t_ns[i])
            if i == 0:
                _write_static(sink, t, camera, options, setup.cell_m)
            drawn += len(views)
            _write_image(sink, t, image, options)
            sink.write(
                CAMERA_INFO_TOPIC, "sensor_msgs/msg/CameraInfo", t, _camera_info(sink, t, camera)
            )
            heading = compass[i] if math.isfinite(compass[i]) else yaws[i]
            speed, omega = _motion(t_ns, (xs, ys, yaws), i, setup.cell_m)
            sink.write(
                IMU_TOPIC,
                "sensor_msgs/msg/Imu",
                t,
                types["sensor_msgs/msg/Imu"](
                    header=sink.header(IMU_TOPIC, t, "base_link"),
                    orientation=_quat(types, compass_to_enu_yaw_deg(heading)),
                    orientation_covariance=cov9 + np.eye(3).ravel() * 1e-3,
                    angular_velocity=_vec3(types, z=omega),
                    angular_velocity_covariance=cov9,
                    linear_acceleration=_vec3(types),
                    linear_acceleration_covariance=cov9,
                ),
            )
            pose = types["geometry_msgs/msg/Pose"](
                position=types["geometry_msgs/msg/Point"](
                    x=xs[i] * setup.cell_m, y=ys[i] * setup.cell_m, z=0.0
                ),
                orientation=_quat(types, compass_to_enu_yaw_deg(yaws[i])),
            )
            twist = types["geometry_msgs/msg/Twist"](
                linear=_vec3(types, x=speed), angular=_vec3(types, z=omega)
            )
            sink.write(
                ODOM_TOPIC,
                "nav_msgs/msg/Odometry",
                t,
                types["nav_msgs/msg/Odometry"](
                    header=sink.header(ODOM_TOPIC, t, "odom"),
                    child_frame_id="base_link",
                    pose=types["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=cov36),
                    twist=types["geometry_msgs/msg/TwistWithCovariance"](
                        twist=twist, covariance=cov36
                    ),
                ),
            )
            sink.write(CMD_VEL_TOPIC, "geometry_msgs/msg/Twist", t, twist)
            if progress:
                progress(i + 1, total)
    return RenderSummary(Path(out_path), total, drawn, camera)
