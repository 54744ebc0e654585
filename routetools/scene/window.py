"""Step 1 of route building (:mod:`routetools.scene.build`): the window of frames a route
is built from and what was seen at each, and what a scene takes from the window (its
heading, its compass reading, its landmarks with the reference marked)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from routetools.errors import SceneError
from routetools.model import Bypass, Landmark, ObjectKind, Run, wrap_heading_deg
from routetools.scene.config import SceneConfig
from routetools.scene.legs import Leg, route_leg
from routetools.scene.observe import group_landmarks, objects_by_tick
from routetools.scene.scout import Visits

__all__ = [
    "Window",
    "compass_of",
    "fill_nan",
    "frame_range",
    "heading_of",
    "observe_window",
    "route_window",
    "run_headings",
    "running_median",
    "with_reference",
]


def fill_nan(values: np.ndarray) -> np.ndarray:
    """Forward-fill NaN, then back-fill the leading ones."""
    out = values.astype(float).copy()
    known = ~np.isnan(out)
    if not known.any():
        return out
    index = np.where(known, np.arange(out.size), 0)
    np.maximum.accumulate(index, out=index)
    out = out[index]
    first = int(np.argmax(known))
    out[:first] = out[first]
    return out


def running_median(values: np.ndarray, window: int) -> np.ndarray:
    """The running median of ``values`` over ``window`` frames (the ends padded with their own
    values)."""
    if window <= 1 or values.size < 2:
        return values.copy()
    half = window // 2
    padded = np.pad(values, (half, window - 1 - half), mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, window)
    medians: np.ndarray = np.median(windows, axis=1)
    return medians


def run_headings(run: Run) -> tuple[np.ndarray, str]:
    """Per-frame heading in degrees (NaN where unknown) and where it came from."""
    frames = run.frames
    if "yaw_deg" in frames.columns:
        yaw = frames["yaw_deg"].to_numpy(dtype=float, na_value=np.nan)
        if not np.isnan(yaw).all():
            compass = frames["compass_deg"].to_numpy(dtype=float, na_value=np.nan)
            return np.where(np.isnan(yaw), compass, yaw), "yaw_deg"
    return frames["compass_deg"].to_numpy(dtype=float, na_value=np.nan), "compass_deg"


def route_window(
    run: Run, config: SceneConfig | None = None, pass_number: int | None = None
) -> tuple[int, int]:
    """Frame index range ``[first, last]`` (inclusive) of the outbound leg a route is built
    from (:func:`routetools.scene.legs.route_leg`)."""
    return frame_range(run, route_leg(run, config or SceneConfig(), pass_number))


def frame_range(run: Run, leg: Leg) -> tuple[int, int]:
    """Frame index range ``[first, last]`` (inclusive) of ``leg``'s ticks."""
    ticks = run.frames["tick"].to_numpy()
    first = int(np.searchsorted(ticks, leg.first_tick, side="left"))
    last = int(np.searchsorted(ticks, leg.last_tick, side="right")) - 1
    first = min(first, ticks.size - 1)
    return first, max(last, first)


@dataclass(frozen=True, slots=True)
class Window:
    """The frames of the outbound search (step 1) and what was seen at them."""

    ticks: np.ndarray
    headings: np.ndarray  # NaN filled from the neighbours
    compass: np.ndarray  # NaN where unknown
    seen: dict[int, tuple[Landmark, ...]]  # the landmarks seen at each tick (no base)
    heading_source: str
    visits: Visits | None = None  # without events: the resource as the scout meets it

    def view(self, index: int) -> tuple[Landmark, ...]:
        """The landmarks seen at frame ``index``."""
        return self.seen.get(int(self.ticks[index]), ())

    def resumed(self, index: int) -> bool:
        """Whether a segment starting at frame ``index`` follows the resource lost or
        glimpsed (:meth:`Visits.resumed`)."""
        return self.visits is not None and self.visits.resumed(index)


def observe_window(run: Run, config: SceneConfig, where: str, leg: Leg) -> Window:
    """The landmarks of every frame of the leg's window (raises when unusable)."""
    frames = run.frames
    headings_all, heading_source = run_headings(run)
    first, last = frame_range(run, leg)
    ticks = frames["tick"].to_numpy().astype(np.int64)[first : last + 1]
    headings = headings_all[first : last + 1]
    compass = frames["compass_deg"].to_numpy(dtype=float, na_value=np.nan)[first : last + 1]
    if np.isnan(headings).all():
        raise SceneError(
            f"{where} has no compass_deg or yaw_deg reading in ticks {ticks[0]}..{ticks[-1]}; "
            "a route needs headings, so ingest or simulate the run with a compass."
        )
    window_sightings = run.sightings[
        (run.sightings["tick"] >= ticks[0]) & (run.sightings["tick"] <= ticks[-1])
    ]
    # The base is where a direct route starts, not a landmark of its scenes.
    seen: dict[int, tuple[Landmark, ...]] = {
        tick: group_landmarks([o for o in objs if o.kind is not ObjectKind.BASE], config)
        for tick, objs in objects_by_tick(window_sightings).items()
    }
    if not any(seen.values()):
        raise SceneError(
            f"{where} shows no landmark or resource in ticks {ticks[0]}..{ticks[-1]}; "
            "there is no scene to memorise."
        )
    return Window(ticks, fill_nan(headings), compass, seen, heading_source)


def heading_of(headings: np.ndarray, start: int, end: int, config: SceneConfig) -> float:
    """The segment's movement direction: the dominant heading of its frames.

    The heading held by the most frames (within ``ahead_max_deg``, found on one-degree
    bins around the circle) is refined to the median of those frames, so the turns
    at the ends of a segment (towards the movement direction, around the reference) do not
    bend it.
    """
    part = headings[start : max(end, start + 1)]
    known = np.mod(part[~np.isnan(part)], 360.0)
    if known.size == 0:
        return math.nan
    width = max(1, round(config.ahead_max_deg))
    counts = np.bincount(np.floor(known).astype(int) % 360, minlength=360)
    tiled = np.concatenate((counts[-width:], counts, counts[:width]))
    window = np.convolve(tiled, np.ones(2 * width + 1, dtype=int), mode="valid")
    centre = float(np.argmax(window)) + 0.5
    deviation = (known - centre + 180.0) % 360.0 - 180.0
    near = deviation[np.abs(deviation) <= width + 0.5]
    return wrap_heading_deg(centre + float(np.median(near)))


def compass_of(compass: np.ndarray, memorise: int, end: int, heading_deg: float) -> float:
    """A scene's compass reading: the one at its memorised frame, else the first known one
    before ``end``, else ``heading_deg``."""
    if not math.isnan(compass[memorise]):
        return wrap_heading_deg(float(compass[memorise]))
    later = compass[memorise : max(end, memorise + 1)]
    later = later[~np.isnan(later)]
    if later.size:
        return wrap_heading_deg(float(later[0]))
    return heading_deg


def with_reference(
    landmarks: tuple[Landmark, ...], index: int, bypass: Bypass
) -> tuple[Landmark, ...]:
    """``landmarks`` with the one at ``index`` the reference (``bypass``) and no other with a
    bypass."""
    return tuple(
        dataclasses.replace(lm, bypass=bypass if i == index else None)
        for i, lm in enumerate(landmarks)
    )
