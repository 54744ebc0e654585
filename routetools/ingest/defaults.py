"""The defaults that ingest and the renderer share (one place, so a rendered bag needs no options).

The renderer (:mod:`routetools.render`) draws markers of :data:`DEFAULT_DICTIONARY` with side
:data:`DEFAULT_MARKER_SIZE_M` through a pinhole camera of :data:`DEFAULT_IMAGE_SIZE` pixels and
:data:`DEFAULT_FOV_DEG` horizontal field of view; ingest assumes the same dictionary and marker
size unless told otherwise, and reads the camera from the bag's CameraInfo. The renderer
also puts a marker on the resource (:data:`DEFAULT_RESOURCE_MARKER_IDS`) and on the base
(:data:`DEFAULT_BASE_MARKER_IDS`), and ingest turns sightings of those ids into objects of
kind ``resource`` / ``base`` (ids ``"resource"`` / ``"base"``, as in the simulator's runs).
"""

from __future__ import annotations

DEFAULT_DICTIONARY = "DICT_4X4_50"
"""ArUco dictionary: 4x4 bits leave the largest modules for a given marker size in pixels."""

DEFAULT_RESOURCE_MARKER_IDS: tuple[int, ...] = (48,)
"""ArUco ids that mark the resource (the renderer draws the first).

48 and 49 are the last two ids of :data:`DEFAULT_DICTIONARY` (ids 0..49), far from the low ids
that landmarks use (the paper's robots used 1-9, and so do the sample worlds), so a landmark
numbered from 1 up never takes a goal's id; every predefined dictionary with at least 50 ids
(all 4x4..7x7 ones, ARUCO_ORIGINAL, ARUCO_MIP_36h12, AprilTag 36h10/36h11) has these ids too,
so the same numbers work when a robot uses another dictionary (AprilTag 16h5 and 25h9 have
only 30 and 35 ids: give ``--resource-ids`` / ``--base-ids`` there)."""

DEFAULT_BASE_MARKER_IDS: tuple[int, ...] = (49,)
"""ArUco ids that mark the base (the renderer draws the first); see
:data:`DEFAULT_RESOURCE_MARKER_IDS`."""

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
