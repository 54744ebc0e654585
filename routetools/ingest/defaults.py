"""The defaults that ingest and the renderer share (one place, so a rendered bag needs no options).

The renderer (:mod:`routetools.render`) draws markers of :data:`DEFAULT_DICTIONARY` with side
:data:`DEFAULT_MARKER_SIZE_M` through a pinhole camera of :data:`DEFAULT_IMAGE_SIZE` pixels and
:data:`DEFAULT_FOV_DEG` horizontal field of view; ingest assumes the same dictionary and marker
size unless told otherwise, and reads the camera from the bag's CameraInfo.
"""

from __future__ import annotations

DEFAULT_DICTIONARY = "DICT_4X4_50"
"""ArUco dictionary: 4x4 bits leave the largest modules for a given marker size in pixels."""

DEFAULT_MARKER_SIZE_M = 0.5
"""Side of the black marker square in metres (without its white quiet zone): at the
simulator's 60-cell (6 m) range a 0.5 m marker is ~15 px wide in the default camera."""

DEFAULT_QUIET_ZONE = 0.25
"""Width of the white quiet zone drawn around a rendered marker, as a fraction of its side."""

DEFAULT_IMAGE_SIZE = (640, 480)
"""Rendered image width and height in pixels."""

DEFAULT_FOV_DEG = 120.0
"""Horizontal field of view of the rendered camera when the world does not give one."""

DEFAULT_CELL_M = 0.1
"""Metres per cell when neither the input nor ``--cell-size`` says otherwise."""

DEFAULT_TICK_S = 0.1
"""Seconds per tick for inputs without time stamps (image folders without a timestamps file)."""

DEFAULT_CAMERA_HEIGHT_M = 0.15
"""Height of the rendered camera above the floor; markers are centred at this height."""

HEADING_HOLD_NS = 1_000_000_000
"""How long the latest heading sample is held after the last one (then the heading is unknown)."""
