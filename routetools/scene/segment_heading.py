"""The ``heading`` segmentation (:mod:`routetools.scene.build`, step 2): a segment starts
where the course changes and settles; and the rule every segmentation's starts keep
(:func:`merge_short`)."""

from __future__ import annotations

import numpy as np

from routetools.scene.config import SceneConfig
from routetools.scene.window import fill_nan, running_median

__all__ = ["merge_short", "segment_starts"]


def segment_starts(ticks: np.ndarray, headings: np.ndarray, config: SceneConfig) -> list[int]:
    """Frame indices where straight segments start, from heading changes (see module doc).

    ``headings`` are degrees clockwise from north, NaN where unknown (filled from the
    neighbours). The first frame always starts a segment.
    """
    n = ticks.size
    if n == 0:
        return []
    filled = fill_nan(headings)
    if np.isnan(filled).all():
        return [0]
    unwrapped = np.degrees(np.unwrap(np.radians(filled)))
    smooth = running_median(unwrapped, config.heading_smooth_ticks)
    starts = [0]
    reference = smooth[0]
    i = 1
    while i < n:
        if abs(smooth[i] - reference) > config.heading_change_deg:
            back = _returns_within(smooth, ticks, i, reference, config)
            if back is not None:  # an obstacle swerve: the course is taken up again
                i = back + 1
                continue
            j = i
            while j + 1 < n:
                rate = abs(smooth[j + 1] - smooth[j]) / max(1, int(ticks[j + 1] - ticks[j]))
                if rate <= config.settle_rate_deg_per_tick:
                    break
                j += 1
            starts.append(j)
            reference = smooth[j]
            i = j + 1
        else:
            i += 1
    return merge_short(ticks, starts, config)


def _returns_within(
    smooth: np.ndarray, ticks: np.ndarray, i: int, reference: float, config: SceneConfig
) -> int | None:
    """The first frame after ``i``, at most ``swerve_ticks`` later, whose heading is back
    within ``heading_change_deg`` of ``reference`` (``None`` when the change is sustained)."""
    if config.swerve_ticks <= 0:
        return None
    j = i + 1
    while j < smooth.size and ticks[j] - ticks[i] <= config.swerve_ticks:
        if abs(smooth[j] - reference) <= config.heading_change_deg:
            return j
        j += 1
    return None


def merge_short(ticks: np.ndarray, starts: list[int], config: SceneConfig) -> list[int]:
    """Drop starts that follow the previous one (or precede the end) by less than
    ``min_segment_ticks``."""
    if not starts:
        return starts
    kept = [starts[0]]
    for start in starts[1:]:
        if ticks[start] - ticks[kept[-1]] >= config.min_segment_ticks:
            kept.append(start)
    if len(kept) > 1 and ticks[-1] - ticks[kept[-1]] < config.min_segment_ticks:
        kept.pop()
    return kept
