"""``export frames``: a run's camera frames as PNG files with the sightings drawn on them."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from routetools.export.annotate import MarkerMark
from routetools.model.run import Run

FRAMES_FORMAT = "routetools.frames"

KIND_COLOURS_RGB: dict[str, tuple[int, int, int]] = {
    "landmark": (0, 114, 178),
    "resource": (230, 159, 0),
    "base": (0, 158, 115),
}
"""Outline and tick colours per object kind (Okabe-Ito blue, orange, green)."""

TICK_HALF_PX = 14
"""Half the height of an edge tick."""


def kind_colour(kind: str) -> tuple[int, int, int]:
    """The RGB colour of an object kind (landmark colour for an unknown kind)."""
    return KIND_COLOURS_RGB.get(kind, KIND_COLOURS_RGB["landmark"])


def draw_marks(image: np.ndarray, marks: Sequence[MarkerMark]) -> np.ndarray:
    """A colour (BGR) copy of the grayscale ``image`` with every mark drawn: the detected
    outline, the id and distance above it, a tick at the left edge, centre and right edge
    bearings, and the three bearings (``L-40 C-36 R-32``, degrees) below them."""
    import cv2

    out = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR) if image.ndim == 2 else image.copy()
    for mark in marks:
        r, g, b = kind_colour(mark.kind)
        colour = (b, g, r)
        row = round(mark.row_px)
        xs = [round(e.x_px) for e in mark.edges if e.x_px is not None]
        if mark.outline_px is not None:
            quad = np.round(np.asarray(mark.outline_px)).astype(np.int32).reshape(-1, 1, 2)
            cv2.polylines(
                out, [quad], isClosed=True, color=colour, thickness=2, lineType=cv2.LINE_AA
            )
            top = min(int(quad[:, 0, 1].min()), row - TICK_HALF_PX)
            middle = int(quad[:, 0, 0].mean())
        else:
            top = row - TICK_HALF_PX
            middle = xs[len(xs) // 2] if xs else out.shape[1] // 2
        for x in xs:
            cv2.line(out, (x, row - TICK_HALF_PX), (x, row + TICK_HALF_PX), colour, 2, cv2.LINE_AA)
        _label(out, f"{mark.name}  {mark.center_dist_cells:.1f} cells", middle, top - 6, colour)
        _label(out, mark.bearings, middle, row + TICK_HALF_PX + 16, colour)
    return out


def _label(
    image: np.ndarray,
    text: str,
    centre_x: int,
    baseline: int,
    colour: tuple[int, int, int],
    scale: float = 0.42,
) -> None:
    """``text`` centred on ``centre_x`` on a white box, kept inside the image."""
    import cv2

    font = cv2.FONT_HERSHEY_SIMPLEX
    (width, height), below = cv2.getTextSize(text, font, scale, 1)
    x = int(np.clip(centre_x - width // 2, 2, max(2, image.shape[1] - width - 2)))
    y = int(np.clip(baseline, height + 3, max(height + 3, image.shape[0] - below - 2)))
    cv2.rectangle(
        image, (x - 2, y - height - 2), (x + width + 2, y + below), (255, 255, 255), cv2.FILLED
    )
    cv2.putText(image, text, (x, y), font, scale, colour, 1, cv2.LINE_AA)


@dataclass(frozen=True, slots=True)
class FramesSummary:
    """What :func:`write_frames` wrote."""

    out_dir: Path
    frames: int
    marks: int
    outlines: int


def frame_name(tick: int) -> str:
    """The file name of a tick's frame."""
    return f"frame_{tick:06d}.png"


def write_frames(
    run: Run,
    out_dir: Path,
    bag: Path | None = None,
    every: int = 1,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FramesSummary:
    """Write every ``every``-th camera frame of ``run`` (from ``bag``, or rendered for a
    simulated run) as ``frame_<tick>.png`` with the sightings drawn, plus a ``meta.json``;
    the directory appears only when complete."""
    from routetools.export.source import FrameSource, encode_png
    from routetools.io.files import atomic_directory, dump_json

    source = FrameSource(run, bag, every)
    count = marks = outlines = 0
    with atomic_directory(Path(out_dir), force=force) as tmp:
        for frame in source:
            png = encode_png(draw_marks(frame.image, frame.marks))
            (tmp / frame_name(frame.tick)).write_bytes(png)
            count += 1
            marks += len(frame.marks)
            outlines += sum(m.outline_px is not None for m in frame.marks)
            if progress:
                progress(count, source.total)
        meta = {
            "format": FRAMES_FORMAT,
            "version": 1,
            "run": str(run.path) if run.path else None,
            "bag": str(bag) if bag is not None else None,
            "every": every,
            "frames": count,
            "sightings_drawn": marks,
            "outlines": outlines,
        }
        (tmp / "meta.json").write_text(dump_json(meta), encoding="utf-8")
    return FramesSummary(Path(out_dir), count, marks, outlines)
