"""A run's passes as the figures show them: a colour and a line width per pass, and the
tints of the tick axis (:func:`shade_passes`)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from routetools.model import EventType, Run
from routetools.report.style import GREY, OKABE_ITO

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes

__all__ = [
    "DIRECT_COLOUR",
    "MANY_PASSES",
    "PASS_COLOURS",
    "REVERSE_COLOUR",
    "ROLE_COLOURS",
    "equal_runs",
    "has_passes",
    "has_pose",
    "pass_band_handles",
    "pass_colours",
    "pass_kinds",
    "pass_widths",
    "shade_passes",
]

PASS_COLOURS = (
    OKABE_ITO["blue"],
    OKABE_ITO["orange"],
    OKABE_ITO["green"],
    OKABE_ITO["vermillion"],
    OKABE_ITO["purple"],
    OKABE_ITO["sky"],
    OKABE_ITO["black"],
)

DIRECT_COLOUR = OKABE_ITO["black"]

REVERSE_COLOUR = OKABE_ITO["purple"]

MANY_PASSES = 6
"""With more passes than this, passes are coloured by their kind, not one colour each."""

ROLE_COLOURS = {
    "scout": OKABE_ITO["blue"],
    "homing": OKABE_ITO["orange"],
    "forager": OKABE_ITO["green"],
    "outbound": OKABE_ITO["blue"],
    "return": OKABE_ITO["orange"],
}


def pass_kinds(run: Run) -> dict[int, str]:
    """``{pass number: kind}`` from the run's ``pass_start`` events (simulated runs)."""
    out = {}
    for event in run.events:
        number = event.payload.get("pass")
        if event.type == EventType.PASS_START and isinstance(number, int):
            out[number] = str(event.payload.get("kind", ""))
    return out


def pass_colours(run: Run, numbers: Sequence[int]) -> tuple[dict[int, str], list[tuple[str, str]]]:
    """Colour of each pass and the legend entries ``(label, colour)``.

    Up to :data:`MANY_PASSES` passes get a colour each (labelled with their kind when the
    events tell it); more are coloured by kind (scout / homing / forager), or by direction
    (odd passes outbound, even ones return) when the kinds are unknown.
    """
    kinds = pass_kinds(run)
    numbers = sorted(set(numbers))
    if len(numbers) <= MANY_PASSES:
        colours = {n: PASS_COLOURS[(n - 1) % len(PASS_COLOURS)] for n in numbers}
        legend = [
            (f"pass {n}" + (f" ({kinds[n]})" if kinds.get(n) else ""), colours[n]) for n in numbers
        ]
        return colours, legend
    roles = {n: kinds.get(n) or ("outbound" if n % 2 else "return") for n in numbers}
    colours = {n: ROLE_COLOURS.get(roles[n], GREY) for n in numbers}
    legend = []
    for role in dict.fromkeys(roles[n] for n in numbers):
        count = sum(1 for n in numbers if roles[n] == role)
        legend.append((f"{role} passes ({count})", ROLE_COLOURS.get(role, GREY)))
    return colours, legend


def pass_widths(numbers: Sequence[int]) -> dict[int, float]:
    """Line width of each pass on a map: the first widest (2.6 pt), each later one 0.4 pt
    thinner down to 0.8 pt, so that a later pass drawn over an earlier one leaves it seen;
    a single pass 1.4 pt."""
    ordered = sorted(set(numbers))
    if len(ordered) == 1:
        return {ordered[0]: 1.4}
    return {n: max(0.8, 2.6 - 0.4 * i) for i, n in enumerate(ordered)}


def has_pose(run: Run) -> bool:
    """Whether the run has positions (``x`` and ``y`` with at least one finite value)."""
    frames = run.frames
    if "x" not in frames.columns or "y" not in frames.columns:
        return False
    xy = frames[["x", "y"]].to_numpy(dtype=float)
    return bool(np.isfinite(xy).all(axis=1).any())


def has_passes(run: Run) -> bool:
    """Whether every frame of the run has a pass number (a ``pass`` column without gaps)."""
    frames = run.frames
    return "pass" in frames.columns and bool(frames["pass"].notna().all())


def equal_runs(values: np.ndarray) -> Iterable[tuple[int, int]]:
    """Index ranges [start, stop) of runs of equal values."""
    if len(values) == 0:
        return
    start = 0
    for i in range(1, len(values)):
        if values[i] != values[i - 1]:
            yield start, i
            start = i
    yield start, len(values)


def shade_passes(ax: Axes, run: Run) -> bool:
    """Tint the tick axis by pass (the map's pass colours, :func:`pass_colours`) and, for
    a few passes, number them at the top (returns whether it did).

    Does nothing when the run has no ``pass`` column.
    """
    frames = run.frames
    if not has_passes(run) or len(frames) == 0:
        return False
    from matplotlib.transforms import blended_transform_factory

    ticks = frames["tick"].to_numpy()
    passes = frames["pass"].to_numpy(dtype=np.int64)
    numbers = sorted(set(passes.tolist()))
    colours, _ = pass_colours(run, numbers)
    top = blended_transform_factory(ax.transData, ax.transAxes)
    span = max(float(ticks[-1]) + 1 - float(ticks[0]), 1.0)
    for start, stop in equal_runs(passes):
        number = int(passes[start])
        t0 = float(ticks[start])
        t1 = float(ticks[stop]) if stop < len(ticks) else float(ticks[-1]) + 1
        ax.axvspan(t0, t1, color=colours[number], alpha=0.10, linewidth=0, zorder=0)
        if len(numbers) <= MANY_PASSES and (t1 - t0) / span >= 0.06:
            ax.text(
                (t0 + t1) / 2,
                0.99,
                f"pass {number}",
                transform=top,
                ha="center",
                va="top",
                fontsize=7,
                color="#444444",
                zorder=6,
                bbox={
                    "boxstyle": "square,pad=0.1",
                    "facecolor": "white",
                    "edgecolor": "none",
                    "alpha": 0.7,
                },
            )
    return len(numbers) <= MANY_PASSES


def pass_band_handles(run: Run) -> list[Artist]:
    """Legend entries of the tints :func:`shade_passes` draws (none without passes)."""
    from matplotlib.patches import Patch

    if not has_passes(run) or len(run.frames) == 0:
        return []
    numbers = sorted(set(run.frames["pass"].to_numpy(dtype=np.int64).tolist()))
    _, legend = pass_colours(run, numbers)
    return [Patch(color=colour, alpha=0.25, linewidth=0, label=label) for label, colour in legend]
