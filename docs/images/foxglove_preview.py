"""Draw one moment of a ``routetools export foxglove`` file with matplotlib, as Foxglove's
Image panel (the frame with its annotations) and 3D panel seen from above (trajectory,
pose, landmarks and scenes) would show it; the picture of docs/export.md is made with::

    routetools pipeline -o demo --force
    routetools export foxglove demo/out --bag data/samples/recordings/out.mcap \\
        --replay demo/replay-route -o view.mcap
    python docs/images/foxglove_preview.py view.mcap --at 30.0 -o docs/images/foxglove-frame.png

It reads the file with the mcap reader and Foxglove's protobuf classes only (nothing of
routetools), so it also shows what another tool finds in the file.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np
from foxglove_schemas_protobuf.CameraCalibration_pb2 import CameraCalibration
from foxglove_schemas_protobuf.CompressedImage_pb2 import CompressedImage
from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
from foxglove_schemas_protobuf.ImageAnnotations_pb2 import ImageAnnotations
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
from foxglove_schemas_protobuf.PosesInFrame_pb2 import PosesInFrame
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from mcap.reader import make_reader

CLASSES = {
    cls.DESCRIPTOR.full_name: cls
    for cls in (
        CameraCalibration,
        CompressedImage,
        FrameTransform,
        ImageAnnotations,
        Log,
        PoseInFrame,
        PosesInFrame,
        SceneUpdate,
    )
}


def latest(path: Path, at_ns: int) -> dict[str, list]:
    """Per topic, the messages logged up to ``at_ns`` (in order)."""
    out: dict[str, list] = {}
    with path.open("rb") as stream:
        for schema, channel, message in make_reader(stream).iter_messages():
            if message.log_time > at_ns:
                break  # the file is in time order
            out.setdefault(channel.topic, []).append(CLASSES[schema.name].FromString(message.data))
    return out


def rgb(colour) -> tuple[float, float, float]:
    return (colour.r, colour.g, colour.b)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mcap", type=Path)
    parser.add_argument("--at", type=float, default=0.0, help="seconds from the start")
    parser.add_argument("-o", "--output", type=Path, required=True)
    args = parser.parse_args()
    with args.mcap.open("rb") as stream:
        start = make_reader(stream).get_summary().statistics.message_start_time
    messages = latest(args.mcap, start + round(args.at * 1e9))
    fig = Figure(figsize=(11.5, 4.4), layout="constrained")
    image_ax, map_ax = fig.subplots(1, 2, width_ratios=[1.35, 1])
    frame = messages["/camera/image"][-1]
    image = cv2.imdecode(np.frombuffer(frame.data, np.uint8), cv2.IMREAD_GRAYSCALE)
    image_ax.imshow(image, cmap="gray", vmin=0, vmax=255)
    notes = messages["/camera/annotations"][-1]
    for points in notes.points:
        xy = np.array([[p.x, p.y] for p in points.points])
        if points.type == points.LINE_LOOP:
            xy = np.vstack([xy, xy[:1]])
            image_ax.plot(xy[:, 0], xy[:, 1], color=rgb(points.outline_color), linewidth=1.6)
        else:  # LINE_LIST: the left edge, centre and right edge ticks
            for a, b in xy.reshape(-1, 2, 2):
                image_ax.plot(
                    [a[0], b[0]], [a[1], b[1]], color=rgb(points.outline_color), linewidth=1.6
                )
    for text in notes.texts:
        image_ax.text(
            text.position.x,
            text.position.y,
            text.text,
            color=rgb(text.text_color),
            fontsize=7,
            va="bottom",
            bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none", "pad": 1},
        )
    seconds = frame.timestamp.seconds + frame.timestamp.nanos / 1e9
    image_ax.set_title(f"/camera/image + /camera/annotations at {seconds:.1f} s", fontsize=9)
    image_ax.set_axis_off()
    path = messages["/animat/trajectory"][-1]
    xy = np.array([[p.position.x, p.position.y] for p in path.poses])
    map_ax.plot(xy[:, 0], xy[:, 1], color="#0072B2", linewidth=1.0, label="/animat/trajectory")
    for entity in messages["/world"][-1].entities:
        for cylinder in entity.cylinders:
            map_ax.add_patch(
                Circle(
                    (cylinder.pose.position.x, cylinder.pose.position.y),
                    cylinder.size.x / 2,
                    color=rgb(cylinder.color),
                    alpha=0.6,
                )
            )
        label = entity.texts[0]
        map_ax.annotate(
            label.text.split(" (")[0],
            (label.pose.position.x, label.pose.position.y),
            fontsize=6,
            ha="center",
            va="bottom",
            xytext=(0, 4),
            textcoords="offset points",
        )
    for topic, marker in (("/route/scenes", "^"), ("/route/back_scenes", "v")):
        for update in messages.get(topic, []):
            for entity in update.entities:
                sphere = entity.spheres[0]
                map_ax.plot(
                    sphere.pose.position.x,
                    sphere.pose.position.y,
                    marker=marker,
                    color=rgb(sphere.color),
                    markersize=6,
                    linestyle="",
                )
                map_ax.annotate(
                    entity.id,
                    (sphere.pose.position.x, sphere.pose.position.y),
                    fontsize=7,
                    xytext=(5, -8),
                    textcoords="offset points",
                )
    pose = messages["/animat/pose"][-1].pose
    yaw = 2 * np.arctan2(pose.orientation.z, pose.orientation.w)
    map_ax.annotate(
        "",
        (pose.position.x + 0.8 * np.cos(yaw), pose.position.y + 0.8 * np.sin(yaw)),
        (pose.position.x, pose.position.y),
        arrowprops={"arrowstyle": "-|>", "color": "black"},
    )
    map_ax.set_aspect("equal")
    map_ax.set_xlabel("x east (m)")
    map_ax.set_ylabel("y north (m)")
    log = messages.get("/replay/verdicts", [])
    map_ax.set_title(
        "/world, /animat/pose, /route/scenes (top view)"
        + (f"\n/replay/verdicts: {log[-1].message.split(' - ')[0]}" if log else ""),
        fontsize=9,
    )
    fig.savefig(args.output, dpi=110, metadata={"Software": "routetools"})


if __name__ == "__main__":
    main()
