"""Ingest: ROS bags, MCAP files, image folders and simulation logs into ``routetools.run``s.

Public API::

    ingest_bag(path, options=None, progress=None) -> Run
    ingest_images(path, options=None, progress=None) -> Run   # options.camera_info needed
    ingest_log(path, options=None) -> Run
    inspect_bag(path) -> BagListing
    IngestOptions, parse_ids, parse_marker_size, load_camera_file, CameraModel

Importing this package is light: its names are loaded on first use (PEP 562), so a worker
process that only needs :mod:`routetools.ingest.frames` never imports pandas; OpenCV and
rosbags are imported when used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from routetools._lazy import lazy_module

_EXPORTS = {
    "BagListing": "routetools.ingest.readers.bag",
    "CameraModel": "routetools.ingest.camera",
    "IdFilter": "routetools.ingest.options",
    "IngestOptions": "routetools.ingest.options",
    "MarkerSizes": "routetools.ingest.options",
    "TopicChoice": "routetools.ingest.options",
    "ingest_bag": "routetools.ingest.core",
    "dictionary_hint": "routetools.ingest.core",
    "ingest_images": "routetools.ingest.core",
    "ingest_log": "routetools.ingest.log",
    "ingest_path": "routetools.ingest.core",
    "ingest_reader": "routetools.ingest.core",
    "inspect_bag": "routetools.ingest.readers.bag",
    "load_camera_file": "routetools.ingest.camera",
    "parse_ids": "routetools.ingest.options",
    "parse_marker_size": "routetools.ingest.options",
    "pinhole_camera": "routetools.ingest.camera",
}

__all__ = [
    "BagListing",
    "CameraModel",
    "IdFilter",
    "IngestOptions",
    "MarkerSizes",
    "TopicChoice",
    "dictionary_hint",
    "ingest_bag",
    "ingest_images",
    "ingest_log",
    "ingest_path",
    "ingest_reader",
    "inspect_bag",
    "load_camera_file",
    "parse_ids",
    "parse_marker_size",
    "pinhole_camera",
]

if TYPE_CHECKING:
    from routetools.ingest.camera import CameraModel, load_camera_file, pinhole_camera
    from routetools.ingest.core import (
        dictionary_hint,
        ingest_bag,
        ingest_images,
        ingest_path,
        ingest_reader,
    )
    from routetools.ingest.log import ingest_log
    from routetools.ingest.options import (
        IdFilter,
        IngestOptions,
        MarkerSizes,
        TopicChoice,
        parse_ids,
        parse_marker_size,
    )
    from routetools.ingest.readers.bag import BagListing, inspect_bag


__getattr__, __dir__ = lazy_module(__name__, _EXPORTS)
