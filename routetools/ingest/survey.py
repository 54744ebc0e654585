"""Which ArUco dictionary a recording's markers belong to: a survey on a few sampled frames.

Ingest runs it when the chosen dictionary finds no marker at all, and ``ingest inspect
--detect`` prints it. The predefined dictionaries of one marker size are prefixes of each
other (``DICT_5X5_50`` is the first 50 markers of ``DICT_5X5_1000``), so one detector per
family finds what every member would: the survey tries the largest of each family (4x4,
5x5, 6x6, 7x7 with 1000 markers, the four AprilTag families, ARUCO_MIP_36h12, the original
ArUco), which is also the dictionary it names, the one that misses none of the ids seen.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from routetools.errors import FlagOf, Param, render
from routetools.ingest.frames import FramePayload, decode_gray

SURVEY_DICTIONARIES = (
    "DICT_4X4_1000",
    "DICT_5X5_1000",
    "DICT_6X6_1000",
    "DICT_7X7_1000",
    "DICT_APRILTAG_16H5",
    "DICT_APRILTAG_25H9",
    "DICT_APRILTAG_36H10",
    "DICT_APRILTAG_36H11",
    "DICT_ARUCO_MIP_36H12",
    "DICT_ARUCO_ORIGINAL",
)
"""The largest predefined dictionary of each family."""

MAX_SURVEY_FRAMES = 30


@dataclass(frozen=True, slots=True)
class DictionaryCount:
    """What one dictionary found in the sampled frames."""

    dictionary: str
    frames_with_markers: int
    ids: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class DictionarySurvey:
    """The survey: how many frames were sampled and what each dictionary found there."""

    sampled_frames: int
    counts: tuple[DictionaryCount, ...]

    @property
    def best(self) -> DictionaryCount | None:
        """The dictionary that finds markers in most frames (then most ids), or ``None``."""
        found = [c for c in self.counts if c.frames_with_markers]
        if not found:
            return None
        return max(found, key=lambda c: (c.frames_with_markers, len(c.ids)))

    def hint(self, chosen: str, what: str = "0 sightings", flag_of: FlagOf | None = None) -> str:
        """One line: ``0 sightings with DICT_4X4_50; DICT_5X5_1000 finds markers in 1 of 1
        sampled frames: rerun with dictionary='DICT_5X5_1000'`` (the parameter as ``flag_of``
        names it, see :func:`routetools.errors.render`)."""
        best = self.best
        if best is None:
            plural = "" if self.sampled_frames == 1 else "s"
            return (
                f"{what} with {chosen}; no predefined ArUco dictionary finds a marker in "
                f"the {self.sampled_frames} sampled frame{plural} either."
            )
        advice = (
            f"{what} with {chosen}; {best.dictionary} finds markers in "
            f"{best.frames_with_markers} of {self.sampled_frames} sampled frames: rerun with ",
            Param("dictionary", best.dictionary),
        )
        return render(advice, flag_of)


def sample_indices(total: int, count: int = MAX_SURVEY_FRAMES) -> list[int]:
    """``count`` frame indices spread evenly over ``total`` frames (all when fewer)."""
    if total <= count:
        return list(range(total))
    return sorted({round(i * (total - 1) / (count - 1)) for i in range(count)})


def survey_dictionaries(
    frames: Iterable[FramePayload], total: int, dictionaries: Sequence[str] = SURVEY_DICTIONARIES
) -> DictionarySurvey:
    """Detect with every dictionary on at most :data:`MAX_SURVEY_FRAMES` frames spread
    evenly over the ``total`` frames of ``frames`` (frames that do not decode are skipped)."""
    import cv2

    from routetools.ingest.detect import get_dictionary

    wanted = set(sample_indices(total))
    images = []
    for position, frame in enumerate(frames):
        if position in wanted:
            gray = decode_gray(frame)
            if gray is not None and gray.size:
                images.append(gray)
        if position >= max(wanted, default=-1):
            break
    counts = []
    for name in dictionaries:
        detector = cv2.aruco.ArucoDetector(get_dictionary(name), cv2.aruco.DetectorParameters())
        with_markers = 0
        ids: set[int] = set()
        for gray in images:
            _, found, _ = detector.detectMarkers(gray)
            if found is not None and len(found):
                with_markers += 1
                ids.update(int(i) for i in found.ravel())
        counts.append(DictionaryCount(name, with_markers, tuple(sorted(ids))))
    return DictionarySurvey(len(images), tuple(counts))
