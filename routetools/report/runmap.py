"""The run map (after the paper's Fig. 4): the trajectory coloured by pass on the field,
the memorised scenes and the reverse route's matches, the references ringed.

Draws on ``ax`` (a new figure when ``ax`` is None) and returns the figure; it does not
touch pyplot's global state.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from routetools.model import EventType, Route, Run
from routetools.report.labels import MapLabel, place_labels, scale_bar
from routetools.report.mapobjects import (
    draw_objects,
    position_at,
    ring_references,
    scene_range,
    square_limits,
)
from routetools.report.passes import (
    DIRECT_COLOUR,
    PASS_COLOURS,
    REVERSE_COLOUR,
    equal_runs,
    has_passes,
    pass_colours,
    pass_widths,
)
from routetools.report.style import figure_of, figure_style, marker_entry

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["plot_run_map"]


def _memorised_ticks(run: Run, route: Route | None) -> list[tuple[int, int]]:
    """(scene index, tick) of each memorised direct scene."""
    events = [e for e in run.events if e.type == EventType.SCENE_MEMORISED]
    if events:
        out = []
        for number, event in enumerate(events):
            scene = event.payload.get("scene", number)
            out.append((int(scene) if isinstance(scene, int) else number, event.tick))
        return out
    if route is not None:
        return [(i, scene.t_start_tick) for i, scene in enumerate(route.scenes)]
    return []


def plot_run_map(
    run: Run, route: Route | None = None, back: Route | None = None, ax: Axes | None = None
) -> Figure:
    """The run on its field, in the style of the paper's Fig. 4.

    Base as a hexagon, resource as a circle, landmarks as discs labelled with their ids,
    obstacles hatched, the trajectory coloured by pass, the memorised scenes (``S<i>``,
    from ``scene_memorised`` events or the direct route's ``t_start`` ticks) as triangles on
    the trajectory with their reference landmarks ringed, and the reverse route's reference
    landmarks ringed with dashes (``R<i>``) and where the homing animat matched a reverse
    scene (``scene_matched`` events of route ``back``) as purple triangles, start and end of
    the trajectory as squares.
    Needs a pose (``x``/``y``); the world (``meta["world"]``) is drawn when present, else
    the objects are placed from the sightings
    (:func:`~routetools.report.mapobjects.estimated_objects`, needs ``yaw_deg``) and drawn
    translucent. Without a ``pass`` column the trajectory is one
    colour.
    """

    with figure_style():
        fig, ax = figure_of(ax, 5.6, 5.0)
        labels: list[MapLabel] = []
        handles, landmark_xy, world = draw_objects(ax, run, labels)
        frames = run.frames
        x = frames["x"].to_numpy(dtype=float)
        y = frames["y"].to_numpy(dtype=float)
        handles.extend(_draw_trajectory(ax, run, x, y))
        finite = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
        if len(finite):
            handles.extend(_draw_ends(ax, x, y, finite))
        handles.extend(_draw_memorised(ax, run, route, labels))
        markers: list[tuple[float, float, float]] = []
        handles.extend(_draw_homed(ax, run, markers))
        for routes, reverse in ((route, False), (back, True)):
            if routes is not None:
                handles.extend(ring_references(ax, routes, landmark_xy, reverse, labels))
        if len(finite):
            markers += [(x[i], y[i], 3.0) for i in (finite[0], finite[-1])]
        ax.set_aspect("equal", adjustable="box")
        if world is None:
            square_limits(
                ax, x[finite] if len(finite) else x, y[finite] if len(finite) else y, landmark_xy
            )
        ax.set_xlabel("x (cells)")
        ax.set_ylabel("y (cells)")
        ax.set_title("Run map")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.03, 1.0))
        scale_bar(ax, run.cell_m)
        place_labels(ax, labels, markers)
    return fig


def _draw_trajectory(ax: Axes, run: Run, x: np.ndarray, y: np.ndarray) -> list[Artist]:
    """The trajectory, a line per pass in its colour and width; the legend handles."""
    from matplotlib.lines import Line2D

    handles: list[Artist] = []
    frames = run.frames
    numbered = has_passes(run)
    passes = (
        frames["pass"].to_numpy(dtype=np.int64)
        if numbered
        else np.ones(len(frames), dtype=np.int64)
    )
    numbers = sorted({int(p) for p in passes.tolist()})
    colours, legend = pass_colours(run, numbers)
    widths = pass_widths(numbers)
    for start, stop in equal_runs(passes):
        number = int(passes[start])
        # Overlap one frame so that consecutive legs join; a later pass is drawn over
        # an earlier one, thinner, so that where a route is repeated both show.
        ax.plot(
            x[start : min(stop + 1, len(x))],
            y[start : min(stop + 1, len(y))],
            color=colours[number],
            linewidth=widths[number],
            zorder=4 + 0.001 * numbers.index(number),
            solid_capstyle="butt",
        )
    if numbered:
        by_label = dict(legend)
        label_width = {
            lab: max(w for n, w in widths.items() if colours[n] == colour)
            for lab, colour in by_label.items()
        }
        handles.extend(
            Line2D([], [], color=colour, linewidth=label_width[label], label=label)
            for label, colour in legend
        )
    else:
        handles.append(Line2D([], [], color=PASS_COLOURS[0], label="trajectory"))
    return handles


def _draw_ends(ax: Axes, x: np.ndarray, y: np.ndarray, finite: np.ndarray) -> list[Artist]:
    """The trajectory's first and last known positions as squares; the legend handles."""
    handles: list[Artist] = []
    ax.plot(
        x[finite[0]],
        y[finite[0]],
        marker="s",
        markersize=3.5,
        color="black",
        linestyle="",
        zorder=8,
    )
    ax.plot(
        x[finite[-1]],
        y[finite[-1]],
        marker="s",
        markersize=3.5,
        markerfacecolor="white",
        markeredgecolor="black",
        markeredgewidth=0.8,
        linestyle="",
        zorder=8,
    )
    handles.append(marker_entry("start", marker="s", markersize=4, color="black"))
    handles.append(
        marker_entry(
            "end",
            marker="s",
            markersize=4,
            markerfacecolor="white",
            markeredgecolor="black",
        )
    )
    return handles


def _draw_memorised(
    ax: Axes, run: Run, route: Route | None, labels: list[MapLabel]
) -> list[Artist]:
    """The memorised scenes as triangles on the trajectory, labelled ``S<i>``; the legend
    handle."""
    handles: list[Artist] = []
    frames = run.frames
    memorised = _memorised_ticks(run, route)
    for index, tick in memorised:
        where = position_at(frames, tick)
        if where is None:
            continue
        ax.plot(
            *where,
            marker="^",
            markersize=6,
            markerfacecolor="white",
            markeredgecolor=DIRECT_COLOUR,
            zorder=7,
            linestyle="",
        )
        labels.append(MapLabel(f"S{index}", *where, marker_pt=3.5))
    if memorised:
        handles.append(
            marker_entry(
                f"memorised scene ({scene_range('S', [i for i, _ in memorised])})",
                marker="^",
                markerfacecolor="white",
                markeredgecolor=DIRECT_COLOUR,
            )
        )
    return handles


def _draw_homed(ax: Axes, run: Run, markers: list[tuple[float, float, float]]) -> list[Artist]:
    """Where the homing animat matched a reverse scene, as purple triangles (added to
    ``markers``, for the labels to avoid); the legend handle."""
    handles: list[Artist] = []
    frames = run.frames
    homed = [
        e.tick
        for e in run.events
        if e.type == EventType.SCENE_MATCHED
        and e.payload.get("route") == "back"
        and isinstance(e.payload.get("scene"), int)
    ]
    for tick in homed:
        where = position_at(frames, tick)
        if where is not None:
            markers.append((*where, 3.0))
            ax.plot(
                *where,
                marker="v",
                markersize=5,
                markerfacecolor=REVERSE_COLOUR,
                markeredgecolor="black",
                markeredgewidth=0.4,
                zorder=7,
                linestyle="",
            )
    if homed:
        handles.append(
            marker_entry(
                "reverse route scene matched",
                marker="v",
                markerfacecolor=REVERSE_COLOUR,
                markeredgecolor="black",
            )
        )
    return handles
