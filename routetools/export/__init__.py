"""Exports for other tools: Foxglove MCAP, annotated PNG frames, TUM trajectories for evo.

Public API::

    write_foxglove(run, out_path, bag=None, route=None, back=None, replay=None) -> FoxgloveSummary
    write_frames(run, out_dir, bag=None, every=1) -> FramesSummary
    tum_text(run) -> str;  write_tum(run, out_path) -> int
    FrameSource(run, bag=None, every=1)   # camera frames with their marks
    frame_marks(sightings, detections, camera, goal_ids) -> tuple[MarkerMark, ...]

Heavy libraries (OpenCV, mcap, protobuf) are imported by the functions that use them.
"""

from routetools.export.annotate import EdgeMark, MarkerMark, bearing_columns, frame_marks
from routetools.export.foxglove import TOPICS, FoxgloveSummary, write_foxglove
from routetools.export.frames import FramesSummary, draw_marks, write_frames
from routetools.export.source import CameraFrame, FrameSource
from routetools.export.tum import tum_text, write_tum

__all__ = [
    "TOPICS",
    "CameraFrame",
    "EdgeMark",
    "FoxgloveSummary",
    "FrameSource",
    "FramesSummary",
    "MarkerMark",
    "bearing_columns",
    "draw_marks",
    "frame_marks",
    "tum_text",
    "write_foxglove",
    "write_frames",
    "write_tum",
]
