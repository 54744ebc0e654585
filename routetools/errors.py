"""The one exception hierarchy of routetools.

Every error that the toolkit raises on purpose derives from :class:`RouteToolsError`; the
CLI turns it into ``error: <message>`` and exit status 1. Third-party errors (json, yaml,
rosbags, mcap, cv2, pyarrow) are re-raised as one of these at the edge, ``from err``.
"""

from __future__ import annotations


class RouteToolsError(Exception):
    """Base class of all routetools errors; the message is one full sentence."""


class ValidationError(RouteToolsError):
    """A document (route, world, config) breaks its format; lists every problem found.

    Attributes:
        source: what was validated (a file name or a description).
        problems: one ``path: message`` line per problem, in document order.
    """

    def __init__(self, source: str, problems: list[str]) -> None:
        self.source = source
        self.problems = list(problems)
        count = len(self.problems)
        head = f"{source} is not valid ({count} problem{'s' if count != 1 else ''}):"
        super().__init__("\n  ".join([head, *self.problems]))


class FileFormatError(RouteToolsError):
    """A file cannot be read at all: missing, too large, not UTF-8, not JSON, truncated."""


class OutputExistsError(RouteToolsError):
    """An output path exists and ``--force`` was not given."""


class ReverseError(RouteToolsError):
    """A route cannot be reversed (empty, already a reverse route, bad parameters)."""


class RunFormatError(RouteToolsError):
    """A ``routetools.run`` directory is missing a file or column or has a wrong type."""


class SceneError(RouteToolsError):
    """Scene building or matching cannot proceed (bad configuration, unusable run)."""


class SimError(RouteToolsError):
    """The simulator was given an unusable world or options."""


class IngestError(RouteToolsError):
    """A recording cannot be ingested (corrupt bag, no camera, missing calibration...)."""


class ReplayError(RouteToolsError):
    """A replay or sweep cannot be run with the given route, runs or settings."""


class ReportError(RouteToolsError):
    """A report cannot be made from the given path."""


class ExportError(RouteToolsError):
    """An export (Foxglove, frames, TUM) or a comparison cannot be made from its inputs."""


class IngestWarning(UserWarning):
    """Part of a recording is left out (e.g. a topic whose schema cannot be parsed) while the
    rest is read; the message is one full sentence."""
