"""Ingest: ROS bags, MCAP files, image folders and simulation logs into ``routetools.run``s.

Public API::

    ingest_bag(path, options=None, progress=None) -> Run
    ingest_images(path, options=None, progress=None) -> Run   # options.camera_info needed
    ingest_log(path, options=None) -> Run
    inspect_bag(path) -> BagListing
    IngestOptions, parse_ids, parse_marker_size, load_camera_file, CameraModel

Importing this package is light; OpenCV and rosbags are imported when used.
"""

from routetools.ingest.camera import CameraModel, load_camera_file, pinhole_camera
from routetools.ingest.core import ingest_bag, ingest_images, ingest_path, ingest_reader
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

__all__ = [
    "BagListing",
    "CameraModel",
    "IdFilter",
    "IngestOptions",
    "MarkerSizes",
    "TopicChoice",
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
