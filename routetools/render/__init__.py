"""Synthetic recordings: a simulated run's camera frames (ArUco billboards) written as a bag.

Public API::

    render_run(run, out_path, options=None, force=False, progress=None) -> RenderSummary
    frame_views(run, options=None) -> list[list[MarkerView]]   # per-frame truth
    select_pass(run, pass_number) -> Run  # the frames of one pass (leg)
    rendered_frames(run, options=None) -> Iterator[(image, views)]   # in memory
    render_camera(run, options=None) -> CameraModel
    RenderOptions, BagFormat, ImageFormat, parse_size
"""

from routetools.render.bagwrite import BagFormat
from routetools.render.core import (
    ImageFormat,
    RenderOptions,
    RenderSummary,
    frame_views,
    parse_size,
    render_camera,
    render_run,
    rendered_frames,
    select_pass,
)
from routetools.render.scene import MarkerView, marker_views

__all__ = [
    "BagFormat",
    "ImageFormat",
    "MarkerView",
    "RenderOptions",
    "RenderSummary",
    "frame_views",
    "marker_views",
    "parse_size",
    "render_camera",
    "render_run",
    "rendered_frames",
    "select_pass",
]
