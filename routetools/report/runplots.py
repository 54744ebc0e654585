"""Figures of one run: the map (after the paper's Fig. 4), compass, sightings, automaton states.

Every function draws on ``ax`` (a new figure when ``ax`` is None) and returns the figure;
none of them touches pyplot's global state.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from routetools.io.worldfile import run_world
from routetools.model import Disc, Route, Run, World
from routetools.report.experiment import natural_key
from routetools.report.labels import MapLabel, place_labels, scale_bar
from routetools.report.style import (
    GREY,
    LIGHT_GREY,
    OKABE_ITO,
    figure_of,
    figure_style,
    integer_ticks,
    marker_entry,
    readable,
    seconds_axis,
)

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

PASS_COLOURS = (
    OKABE_ITO["blue"],
    OKABE_ITO["orange"],
    OKABE_ITO["green"],
    OKABE_ITO["vermillion"],
    OKABE_ITO["purple"],
    OKABE_ITO["sky"],
    OKABE_ITO["black"],
)
KIND_COLOURS = {
    "landmark": OKABE_ITO["blue"],
    "resource": OKABE_ITO["vermillion"],
    "base": OKABE_ITO["green"],
}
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
        if event.type == "pass_start" and isinstance(number, int):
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


def _draw_obstacle(ax: Axes, obstacle: Disc) -> None:
    from matplotlib.patches import Circle

    ax.add_patch(
        Circle(
            (obstacle.x, obstacle.y),
            obstacle.radius_cells,
            facecolor=LIGHT_GREY,
            edgecolor=GREY,
            linewidth=0.8,
            zorder=1,
            hatch="////",
        )
    )


def _segments(values: np.ndarray) -> Iterable[tuple[int, int]]:
    """Index ranges [start, stop) of runs of equal values."""
    if len(values) == 0:
        return
    start = 0
    for i in range(1, len(values)):
        if values[i] != values[i - 1]:
            yield start, i
            start = i
    yield start, len(values)


def _position_at(frames: pd.DataFrame, tick: int) -> tuple[float, float] | None:
    ticks = frames["tick"].to_numpy()
    index = int(np.searchsorted(ticks, tick, side="right")) - 1
    if index < 0:
        index = 0
    x, y = float(frames["x"].iloc[index]), float(frames["y"].iloc[index])
    if not (math.isfinite(x) and math.isfinite(y)):
        return None
    return x, y


def _places(world: World) -> dict[str, tuple[float, float, float]]:
    """Places ``(x, y, radius)`` of the world's objects by id (the resource and the base as
    ``resource`` and ``base``, the ids the simulator gives them)."""
    out = {str(lm.id): (lm.disc.x, lm.disc.y, lm.disc.radius_cells) for lm in world.landmarks}
    for kind, disc in (("resource", world.resource), ("base", world.base)):
        out[kind] = (disc.x, disc.y, disc.radius_cells)
    return out


def scene_range(prefix: str, numbers: Sequence[int]) -> str:
    """How the legend names the scene labels on a map: ``S0-S5`` for scenes 0 to 5, ``S0``
    for one scene, ``R0, R2`` for scenes that are not consecutive."""
    ordered = sorted(set(numbers)) or [0]
    low, high = ordered[0], ordered[-1]
    if ordered != list(range(low, high + 1)):
        return ", ".join(f"{prefix}{n}" for n in ordered)
    return f"{prefix}{low}" if low == high else f"{prefix}{low}-{prefix}{high}"


def _reference_ids(route: Route) -> list[list[str]]:
    return [[str(obj.id) for obj in scene.reference.objects] for scene in route.scenes]


def _memorised_ticks(run: Run, route: Route | None) -> list[tuple[int, int]]:
    """(scene index, tick) of each memorised direct scene."""
    events = [e for e in run.events if e.type == "scene_memorised"]
    if events:
        out = []
        for number, event in enumerate(events):
            scene = event.payload.get("scene", number)
            out.append((int(scene) if isinstance(scene, int) else number, event.tick))
        return out
    if route is not None:
        return [(i, scene.t_start_tick) for i, scene in enumerate(route.scenes)]
    return []


def draw_objects(
    ax: Axes, run: Run, labels: list[MapLabel]
) -> tuple[list[Artist], dict[str, tuple[float, float, float]], World | None]:
    """Draw the run's field and objects: its world
    (:func:`~routetools.io.worldfile.run_world`) when it has one, else the objects placed
    from the sightings (translucent). Their labels (a landmark's id in its disc, or beside
    it when the disc is too small to hold it; a goal's kind) are added to ``labels``, for
    :func:`~routetools.report.labels.place_labels`. Returns the legend handles, the place
    ``(x, y, radius)`` of each object id, and the world (or None).

    Raises:
        ValidationError: the run's ``meta["world"]`` is not a world document.
    """
    from matplotlib.patches import Circle, RegularPolygon

    world = run_world(run)
    handles: list[Artist] = []
    if world is not None:
        width, height = world.width_cells, world.height_cells
        ax.add_patch(_field_patch(width, height))
        ax.set_xlim(0, width)
        ax.set_ylim(0, height)
        for obstacle in world.obstacles:
            _draw_obstacle(ax, obstacle)
        if world.obstacles:
            from matplotlib.patches import Patch

            handles.append(
                Patch(facecolor=LIGHT_GREY, edgecolor=GREY, hatch="////", label="obstacle")
            )
        for landmark in world.landmarks:
            xy = (landmark.disc.x, landmark.disc.y)
            ax.add_patch(
                Circle(
                    xy,
                    landmark.disc.radius_cells,
                    facecolor=OKABE_ITO["sky"],
                    edgecolor=OKABE_ITO["blue"],
                    linewidth=0.8,
                    zorder=2,
                )
            )
            labels.append(MapLabel(str(landmark.id), *xy, landmark.disc.radius_cells, inside=True))
        # above the trajectory, S0 and the rings that meet there (zorder 7.5), below the
        # start and end squares (8) and large enough to show around them
        ax.add_patch(
            RegularPolygon(
                (world.base.x, world.base.y),
                numVertices=6,
                radius=max(world.base.radius_cells, 0.025 * max(width, height)),
                facecolor=OKABE_ITO["green"],
                edgecolor="black",
                linewidth=0.8,
                zorder=7.5,
            )
        )
        handles.append(
            marker_entry(
                "base",
                marker="h",
                markersize=8,
                markerfacecolor=OKABE_ITO["green"],
                markeredgecolor="black",
            )
        )
        ax.add_patch(
            Circle(
                (world.resource.x, world.resource.y),
                max(world.resource.radius_cells, 1.0),
                facecolor=OKABE_ITO["vermillion"],
                edgecolor="black",
                linewidth=0.8,
                zorder=3,
            )
        )
        handles.append(
            marker_entry(
                "resource",
                marker="o",
                markersize=7,
                markerfacecolor=OKABE_ITO["vermillion"],
                markeredgecolor="black",
            )
        )
        handles.append(
            marker_entry(
                "landmark (id)",
                marker="o",
                markersize=7,
                markerfacecolor=OKABE_ITO["sky"],
                markeredgecolor=OKABE_ITO["blue"],
            )
        )
    estimated: dict[str, tuple[float, float, float]] = {}
    if world is None:
        estimated = estimated_objects(run)
        kinds = _kinds_by_id(run)
        for object_id, (ex, ey, er) in sorted(
            estimated.items(), key=lambda item: natural_key(item[0])
        ):
            kind = kinds.get(object_id, "landmark")
            style: dict[str, Any] = {
                "facecolor": KIND_COLOURS.get(kind, GREY),
                "edgecolor": "black",
                "linewidth": 0.6,
                "alpha": 0.45,
                "zorder": 2,
            }
            if kind == "base":
                ax.add_patch(RegularPolygon((ex, ey), numVertices=6, radius=er, **style))
            else:
                ax.add_patch(Circle((ex, ey), er, **style))
            if kind == "landmark":
                labels.append(MapLabel(object_id, ex, ey, er, inside=True))
            else:
                labels.append(MapLabel(kind, ex, ey, er))
        if estimated:
            handles.append(
                marker_entry(
                    "object (id), placed from sightings",
                    marker="o",
                    markersize=8,
                    markerfacecolor=KIND_COLOURS["landmark"],
                    alpha=0.45,
                    markeredgecolor="black",
                )
            )
    places = _places(world) if world is not None else estimated
    return handles, places, world


def ring_references(
    ax: Axes,
    route: Route,
    places: dict[str, tuple[float, float, float]],
    reverse: bool,
    labels: list[MapLabel],
    label_scenes: bool | None = None,
) -> list[Artist]:
    """Ring each scene's reference landmark (solid black for a direct route, dashed purple
    for a reverse one) where ``places`` knows it; label them ``R<i>`` (reverse) or, with
    ``label_scenes``, ``S<i>`` (one label per landmark: ``R0, R3`` when two scenes share
    it), added to ``labels``. Returns the legend handle, naming the scenes drawn (none if
    nothing was drawn)."""
    from matplotlib.patches import Circle

    colour, style = (REVERSE_COLOUR, "--") if reverse else (DIRECT_COLOUR, "-")
    prefix = "R" if reverse else "S"
    label_scenes = reverse if label_scenes is None else label_scenes
    numbers: list[int] = []
    named: dict[str, list[int]] = {}
    for index, ids in enumerate(_reference_ids(route)):
        for offset, object_id in enumerate(ids):
            if object_id not in places:
                continue
            lx, ly, radius = places[object_id]
            ring = radius + (2.4 if reverse else 1.2)
            ax.add_patch(
                Circle(
                    (lx, ly),
                    ring,
                    fill=False,
                    edgecolor=colour,
                    linestyle=style,
                    linewidth=1.1,
                    zorder=5,
                )
            )
            if offset == 0:
                named.setdefault(object_id, []).append(index)
            if not numbers or numbers[-1] != index:
                numbers.append(index)
    if label_scenes:
        for object_id, scenes in named.items():
            lx, ly, radius = places[object_id]
            text = ", ".join(f"{prefix}{i}" for i in scenes)
            ring = radius + (2.4 if reverse else 1.2)
            labels.append(MapLabel(text, lx, ly, ring, color=colour))
    if not numbers:
        return []
    label = (
        f"reference (reverse route, {scene_range('R', numbers)})"
        if reverse
        else "reference (direct)"
    )
    if label_scenes and not reverse:
        label = f"reference (scenes {scene_range('S', numbers)})"
    return [
        marker_entry(
            label, marker="o", markersize=8, markerfacecolor="none", markeredgecolor=colour
        )
    ]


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
    the objects are placed from the sightings (:func:`estimated_objects`, needs
    ``yaw_deg``) and drawn translucent. Without a ``pass`` column the trajectory is one
    colour.
    """
    from matplotlib.lines import Line2D

    with figure_style():
        fig, ax = figure_of(ax, 5.6, 5.0)
        labels: list[MapLabel] = []
        handles, landmark_xy, world = draw_objects(ax, run, labels)
        frames = run.frames
        numbered = has_passes(run)
        passes = (
            frames["pass"].to_numpy(dtype=np.int64)
            if numbered
            else np.ones(len(frames), dtype=np.int64)
        )
        x = frames["x"].to_numpy(dtype=float)
        y = frames["y"].to_numpy(dtype=float)
        numbers = sorted({int(p) for p in passes.tolist()})
        colours, legend = pass_colours(run, numbers)
        widths = pass_widths(numbers)
        for start, stop in _segments(passes):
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
        finite = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
        if len(finite):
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
        memorised = _memorised_ticks(run, route)
        for index, tick in memorised:
            where = _position_at(frames, tick)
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
        homed = [
            e.tick
            for e in run.events
            if e.type == "scene_matched"
            and e.payload.get("route") == "back"
            and isinstance(e.payload.get("scene"), int)
        ]
        markers = []
        for tick in homed:
            where = _position_at(frames, tick)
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
        for routes, reverse in ((route, False), (back, True)):
            if routes is not None:
                handles.extend(ring_references(ax, routes, landmark_xy, reverse, labels))
        if len(finite):
            markers += [(x[i], y[i], 3.0) for i in (finite[0], finite[-1])]
        ax.set_aspect("equal", adjustable="box")
        if world is None:
            _square_limits(
                ax, x[finite] if len(finite) else x, y[finite] if len(finite) else y, landmark_xy
            )
        ax.set_xlabel("x (cells)")
        ax.set_ylabel("y (cells)")
        ax.set_title("Run map")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.03, 1.0))
        scale_bar(ax, run.cell_m)
        place_labels(ax, labels, markers)
    return fig


def estimated_objects(run: Run) -> dict[str, tuple[float, float, float]]:
    """Where each object id was, placed from the pose and its sightings (runs without a world).

    Each sighting puts the object at ``(x + d sin(yaw + dir), y + d cos(yaw + dir))`` (bearings
    clockwise from the heading, headings clockwise from north, as the simulator and ingest
    write them); the median over an id's sightings is its place. Its radius is the median of
    ``d sin(w / 2)`` over the sightings, ``w`` the angle between its left and right edges (at
    least 1 cell). Ids seen at several places (repeated markers) are merged. Needs ``x``,
    ``y`` and ``yaw_deg``; returns ``{id: (x, y, radius)}``.
    """
    frames = run.frames
    sightings = run.sightings
    if len(sightings) == 0 or not {"x", "y", "yaw_deg"} <= set(frames.columns):
        return {}
    pose = frames.set_index("tick")[["x", "y", "yaw_deg"]]
    joined = sightings.join(pose, on="tick", how="inner")
    joined = joined[
        np.isfinite(
            joined[["x", "y", "yaw_deg", "center_dir_deg", "center_dist"]].to_numpy(dtype=float)
        ).all(axis=1)
    ]
    if len(joined) == 0:
        return {}
    bearing = np.radians(
        joined["yaw_deg"].to_numpy(dtype=float) + joined["center_dir_deg"].to_numpy(dtype=float)
    )
    dist = joined["center_dist"].to_numpy(dtype=float)
    ox = joined["x"].to_numpy(dtype=float) + dist * np.sin(bearing)
    oy = joined["y"].to_numpy(dtype=float) + dist * np.cos(bearing)
    width = (
        joined["right_dir_deg"].to_numpy(dtype=float)
        - joined["left_dir_deg"].to_numpy(dtype=float)
        + 180.0
    ) % 360.0 - 180.0
    radius = dist * np.sin(np.radians(np.abs(width)) / 2)
    ids = joined["id"].astype(str).to_numpy()
    out = {}
    for object_id in sorted(set(ids.tolist()), key=natural_key):
        chosen = ids == object_id
        known = radius[chosen][np.isfinite(radius[chosen])]
        r = max(float(np.median(known)), 1.0) if known.size else 1.0
        out[object_id] = (float(np.median(ox[chosen])), float(np.median(oy[chosen])), r)
    return out


def _kinds_by_id(run: Run) -> dict[str, str]:
    """The kind of each object id, from its first sighting (one pass over the table)."""
    ids = run.sightings["id"].astype(str)
    first = ~ids.duplicated()
    return dict(zip(ids[first], run.sightings["kind"][first].astype(str), strict=True))


def _square_limits(
    ax: Axes, x: np.ndarray, y: np.ndarray, objects: dict[str, tuple[float, float, float]]
) -> None:
    """Limits around the trajectory and objects, at least 30% as wide as they are high."""
    xs = np.concatenate([x, [v[0] for v in objects.values()]]) if objects else x
    ys = np.concatenate([y, [v[1] for v in objects.values()]]) if objects else y
    if len(xs) == 0 or not np.isfinite(xs).any():
        return
    x0, x1 = float(np.nanmin(xs)), float(np.nanmax(xs))
    y0, y1 = float(np.nanmin(ys)), float(np.nanmax(ys))
    span = max(x1 - x0, y1 - y0, 1.0)
    half_x = max(x1 - x0, 0.3 * span) / 2 + 0.05 * span
    half_y = max(y1 - y0, 0.3 * span) / 2 + 0.05 * span
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    ax.set_xlim(cx - half_x, cx + half_x)
    ax.set_ylim(cy - half_y, cy + half_y)


def _field_patch(width: float, height: float) -> Rectangle:
    from matplotlib.patches import Rectangle

    return Rectangle(
        (0.0, 0.0), width, height, facecolor="#F7F7F7", edgecolor="black", linewidth=0.8, zorder=0
    )


def _unwrapped_with_breaks(ticks: np.ndarray, degrees: np.ndarray) -> tuple[np.ndarray, ...]:
    """Insert NaN between samples that wrap around 0/360 so lines do not jump across."""
    jumps = np.abs(np.diff(degrees)) > 180.0
    if not jumps.any():
        return ticks.astype(float), degrees
    cut = np.flatnonzero(jumps) + 1
    return (
        np.insert(ticks.astype(float), cut, np.nan),
        np.insert(degrees, cut, np.nan),
    )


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
    for start, stop in _segments(passes):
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


def plot_compass(run: Run, ax: Axes | None = None) -> Figure:
    """The compass reading over time (dots: a heading wraps at 0/360 without false jumps),
    the pose's yaw as a thin line over them where the run has one, the passes tinted."""
    from matplotlib.lines import Line2D

    with figure_style():
        fig, ax = figure_of(ax, 6.5, 2.6)
        frames = run.frames
        ticks = frames["tick"].to_numpy()
        shade_passes(ax, run)
        handles: list[Artist] = []
        if "yaw_deg" in frames.columns and np.isfinite(frames["yaw_deg"].to_numpy(float)).any():
            yaw = np.mod(frames["yaw_deg"].to_numpy(dtype=float), 360.0)
            t2, y2 = _unwrapped_with_breaks(ticks, yaw)
            # over the compass dots (under them it was hidden where the two agree)
            ax.plot(t2, y2, color=OKABE_ITO["vermillion"], linewidth=0.8, zorder=4)
            handles.append(Line2D([], [], color=OKABE_ITO["vermillion"], label="yaw (pose)"))
        compass = frames["compass_deg"].to_numpy(dtype=float)
        ax.plot(
            ticks,
            compass,
            linestyle="",
            marker=".",
            markersize=1.6,
            color=OKABE_ITO["blue"],
            zorder=3,
        )
        handles.insert(
            0,
            marker_entry("compass", marker=".", markersize=6, color=OKABE_ITO["blue"]),
        )
        if not np.isfinite(compass).any():
            ax.text(
                0.5,
                0.5,
                "no compass readings in this run",
                transform=ax.transAxes,
                ha="center",
                va="center",
            )
        ax.set_ylim(0, 360)
        ax.set_yticks([0, 90, 180, 270, 360], ["0 N", "90 E", "180 S", "270 W", "360 N"])
        if len(ticks):
            ax.set_xlim(float(ticks[0]), float(ticks[-1]) + 1)
        ax.set_xlabel("tick")
        integer_ticks(ax.xaxis)
        ax.set_ylabel("heading (deg)")
        ax.set_title("Compass")
        seconds_axis(ax, run.tick_s)
        handles += pass_band_handles(run)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def _frame_runs(frame_index: np.ndarray) -> list[tuple[int, int]]:
    """[first, last] frame indices of runs of consecutive frames."""
    if len(frame_index) == 0:
        return []
    order = np.sort(frame_index)
    breaks = np.flatnonzero(np.diff(order) != 1)
    starts = np.concatenate([[order[0]], order[breaks + 1]])
    ends = np.concatenate([order[breaks], [order[-1]]])
    return list(zip(starts.tolist(), ends.tolist(), strict=True))


def plot_sightings(run: Run, ax: Axes | None = None) -> Figure:
    """When each object was seen: one lane per marker id, a bar per run of frames seen."""
    from matplotlib.patches import Patch

    with figure_style():
        sightings = run.sightings
        ids = sorted({str(i) for i in sightings["id"].tolist()}, key=natural_key)
        fig, ax = figure_of(ax, 6.0, max(1.8, 0.28 * len(ids) + 1.2))
        ticks = run.frames["tick"].to_numpy()
        kinds_seen: list[str] = []
        for lane, object_id in enumerate(ids):
            rows = sightings[sightings["id"].astype(str) == object_id]
            kind = str(rows["kind"].iloc[0])
            if kind not in kinds_seen:
                kinds_seen.append(kind)
            index = np.searchsorted(ticks, rows["tick"].to_numpy())
            spans = []
            for first, last in _frame_runs(np.unique(index)):
                start = float(ticks[first])
                end = float(ticks[last + 1]) if last + 1 < len(ticks) else float(ticks[last]) + 1
                spans.append((start, end - start))
            ax.broken_barh(
                spans, (lane - 0.35, 0.7), facecolors=KIND_COLOURS.get(kind, GREY), linewidth=0
            )
        ax.set_yticks(range(len(ids)), ids)
        ax.set_ylim(max(len(ids), 1) - 0.3, -0.7)
        if len(ticks):
            ax.set_xlim(float(ticks[0]), float(ticks[-1]) + 1)
        shade_passes(ax, run)
        ax.set_xlabel("tick")
        integer_ticks(ax.xaxis)
        ax.set_ylabel("object id")
        ax.set_title("Sightings per marker")
        seconds_axis(ax, run.tick_s)
        if not ids:
            ax.text(
                0.5,
                0.5,
                "no sightings in this run",
                transform=ax.transAxes,
                ha="center",
                va="center",
            )
        ax.legend(
            handles=[Patch(color=KIND_COLOURS.get(k, GREY), label=k) for k in kinds_seen]
            + pass_band_handles(run),
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
        )
    return fig


STATE_LEVELS = ("behaviour", "meta-automaton", "basic automaton")


def state_lanes(states: Sequence[str | None]) -> list[list[str]]:
    """Split ``"forager/move_on_bearing/move"`` states into one value list per level."""
    depth = max((len(s.split("/")) for s in states if s), default=1)
    lanes: list[list[str]] = [[] for _ in range(depth)]
    for state in states:
        parts = state.split("/") if state else []
        for level in range(depth):
            lanes[level].append(parts[level] if level < len(parts) else "")
    return lanes


LEVEL_COLOURS = (
    OKABE_ITO["blue"],
    OKABE_ITO["vermillion"],
    OKABE_ITO["green"],
    OKABE_ITO["purple"],
)


def state_rows(lanes: Sequence[Sequence[str]]) -> list[tuple[int, str]]:
    """``(level, state)`` rows of the state timeline: each level's states in order of first
    appearance."""
    rows: list[tuple[int, str]] = []
    for level, lane in enumerate(lanes):
        seen: dict[str, None] = {}
        for value in lane:
            if value:
                seen.setdefault(value, None)
        rows.extend((level, value) for value in seen)
    return rows


def plot_states(run: Run, ax: Axes | None = None) -> Figure:
    """The automaton state timeline: one row per state, grouped by level (behaviour =
    meta-meta-automaton, meta-automaton, basic automaton), a bar while the state is active,
    the passes tinted."""
    from matplotlib.patches import Patch

    with figure_style():
        frames = run.frames
        raw = [None if pd.isna(v) else str(v) for v in frames["state"].tolist()]
        lanes = state_lanes(raw)
        rows = state_rows(lanes)
        fig, ax = figure_of(ax, 6.5, 0.17 * max(len(rows), 1) + 1.3)
        ticks = frames["tick"].to_numpy()
        ends = np.append(ticks[1:], ticks[-1] + 1) if len(ticks) else ticks
        for index, (level, value) in enumerate(rows):
            active = np.array([v == value for v in lanes[level]], dtype=bool)
            spans = [
                (float(ticks[a]), float(ends[b - 1] - ticks[a]))
                for a, b in _segments(active)
                if active[a]
            ]
            ax.broken_barh(
                spans,
                (index - 0.4, 0.8),
                facecolors=LEVEL_COLOURS[level % len(LEVEL_COLOURS)],
                linewidth=0,
            )
        for index in range(1, len(rows)):
            if rows[index][0] != rows[index - 1][0]:
                ax.axhline(index - 0.5, color=GREY, linewidth=0.6)
        ax.set_yticks(range(len(rows)), [readable(value) for _, value in rows], fontsize=6.5)
        ax.set_ylim(len(rows) - 0.5, -0.5)
        if len(ticks):
            ax.set_xlim(float(ticks[0]), float(ticks[-1]) + 1)
        shade_passes(ax, run)
        ax.set_xlabel("tick")
        integer_ticks(ax.xaxis)
        ax.set_title("Automaton states")
        seconds_axis(ax, run.tick_s)
        levels = sorted({level for level, _ in rows})
        level_legend = ax.legend(
            handles=[
                Patch(
                    color=LEVEL_COLOURS[lv % len(LEVEL_COLOURS)],
                    label=STATE_LEVELS[lv] if lv < len(STATE_LEVELS) else f"level {lv + 1}",
                )
                for lv in levels
            ],
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            title="level",
        )
        bands = pass_band_handles(run)
        if bands:  # the tinted bands behind the bars: which pass each is
            ax.add_artist(level_legend)
            ax.legend(
                handles=bands,
                loc="upper left",
                bbox_to_anchor=(1.01, 0.62),
                title="background: pass",
            )
    return fig
