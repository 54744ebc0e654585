"""The ``scout`` segmentation (:mod:`routetools.scene.build`, steps 2-5): the scenes the
scout memorised, its own online rules replayed on the frames."""

from __future__ import annotations

import numpy as np

from routetools.errors import SceneError
from routetools.model import Bypass, Scene
from routetools.scene.config import SceneConfig
from routetools.scene.scout import memorised_at_once, replay_scout
from routetools.scene.segmentation import ReferenceRecord, ReferenceRule
from routetools.scene.window import Window, compass_of, heading_of, running_median, with_reference

__all__ = ["scout_scenes"]


def _steady(ticks: np.ndarray, headings: np.ndarray, config: SceneConfig) -> np.ndarray:
    """Per frame: whether the animat is not turning on the spot there, so the scout may
    look. Turning is the smoothed heading (running median of ``heading_smooth_ticks``)
    changing by more than ``settle_rate_deg_per_tick``: a search that starts turning (to
    its search heading) looks first where that turn is over (the heading then holds to the
    next frame); later the scout looks where the heading held from the frame before (a
    scan stops when it finds a reference; an obstacle swerve is over)."""
    if ticks.size < 2:
        return np.ones(ticks.size, dtype=bool)
    unwrapped = np.degrees(np.unwrap(np.radians(headings)))
    smooth = running_median(unwrapped, config.heading_smooth_ticks)
    held = (
        np.abs(np.diff(smooth)) / np.maximum(1, np.diff(ticks)) <= config.settle_rate_deg_per_tick
    )
    first = int(np.argmax(held)) if held.any() else 0
    steady: np.ndarray = np.r_[False, held]
    steady[: first + 1] = False
    steady[first] = True
    return steady


def scout_scenes(
    window: Window, config: SceneConfig, where: str
) -> tuple[list[Scene], list[ReferenceRecord]]:
    """Steps 2-5 by the ``scout`` segmentation: the scenes the scout memorised, replayed on
    the frames (:func:`routetools.scene.scout.replay_scout`), looking only where the animat
    is not turning on the spot (:func:`_steady`, and at the first frame when the run starts
    turning while it moves, :func:`routetools.scene.scout.memorised_at_once`; anywhere when
    that finds nothing). Each scene is the view at its memorising frame, up to the next
    one."""
    assert window.visits is not None
    ticks, headings = window.ticks, window.headings
    steady = _steady(ticks, headings, config)
    if not steady[0] and memorised_at_once(
        ticks, headings, window.seen, int(np.argmax(steady)), config
    ):
        steady[0] = True
    memorised = replay_scout(ticks, headings, window.seen, window.visits, steady, config)
    if not memorised:
        anywhere = np.ones(ticks.size, dtype=bool)
        memorised = replay_scout(ticks, headings, window.seen, window.visits, anywhere, config)
    if not memorised:
        raise SceneError(
            f"{where} shows no landmark the scout could take for a reference; there is no "
            "scene to memorise."
        )
    scenes: list[Scene] = []
    references: list[ReferenceRecord] = []
    ends = [m.frame for m in memorised[1:]] + [ticks.size - 1]
    for scene, end in zip(memorised, ends, strict=True):
        landmarks = window.view(scene.frame)
        heading = heading_of(headings, scene.frame, end, config)
        references.append(
            ReferenceRecord(
                len(references),
                ReferenceRule.GOAL
                if scene.bypass is Bypass.NONE
                else ReferenceRule.CHOOSE_REFERENCE,
                tuple(obj.id for obj in landmarks[scene.index].objects),
                scene.bypass,
            )
        )
        scenes.append(
            Scene(
                t_start_tick=int(ticks[scene.frame]),
                t_end_tick=int(ticks[end]),
                heading_deg=heading,
                compass_deg=compass_of(window.compass, scene.frame, end + 1, heading),
                landmarks=with_reference(landmarks, scene.index, scene.bypass),
            )
        )
    return scenes, references
