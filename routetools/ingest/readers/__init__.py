"""Input formats: :data:`READERS` maps an input kind to its :class:`FrameReader`."""

from routetools.ingest.readers import bag, images
from routetools.ingest.readers.base import READERS, FrameReader, Recording, Samples

__all__ = ["READERS", "FrameReader", "Recording", "Samples", "bag", "images"]
