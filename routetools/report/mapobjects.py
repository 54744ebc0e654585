"""What a map of a run shows besides the trajectory: the field and its objects (the
world's, or placed from the sightings) and the routes' reference landmarks ringed; the
run map and the replay map draw them."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from routetools.io.worldfile import run_world
from routetools.model import Disc, Route, Run, World
from routetools.report.experiment import natural_key
from routetools.report.labels import MapLabel
from routetools.report.passes import DIRECT_COLOUR, REVERSE_COLOUR
from routetools.report.style import GREY, LIGHT_GREY, OKABE_ITO, marker_entry

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.patches import Rectangle

__all__ = [
    "KIND_COLOURS",
    "draw_objects",
    "estimated_objects",
    "position_at",
    "ring_references",
    "scene_range",
    "square_limits",
]

KIND_COLOURS = {
    "landmark": OKABE_ITO["blue"],
    "resource": OKABE_ITO["vermillion"],
    "base": OKABE_ITO["green"],
}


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


def position_at(frames: pd.DataFrame, tick: int) -> tuple[float, float] | None:
    """The run's position at ``tick`` (the last frame at or before it; the first before
    any), None when unknown."""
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
    world = run_world(run)
    if world is not None:
        return _draw_world(ax, world, labels), _places(world), world
    handles, estimated = _draw_estimated(ax, run, labels)
    return handles, estimated, None


def _draw_world(ax: Axes, world: World, labels: list[MapLabel]) -> list[Artist]:
    """The world's field, obstacles, landmarks, base and resource; their legend handles."""
    from matplotlib.patches import Circle, RegularPolygon

    handles: list[Artist] = []
    width, height = world.width_cells, world.height_cells
    ax.add_patch(_field_patch(width, height))
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    for obstacle in world.obstacles:
        _draw_obstacle(ax, obstacle)
    if world.obstacles:
        from matplotlib.patches import Patch

        handles.append(Patch(facecolor=LIGHT_GREY, edgecolor=GREY, hatch="////", label="obstacle"))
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
    return handles


def _draw_estimated(
    ax: Axes, run: Run, labels: list[MapLabel]
) -> tuple[list[Artist], dict[str, tuple[float, float, float]]]:
    """The objects placed from the sightings, translucent (a run without a world); their
    legend handles and places."""
    from matplotlib.patches import Circle, RegularPolygon

    handles: list[Artist] = []
    estimated = estimated_objects(run)
    kinds = _kinds_by_id(run)
    for object_id, (ex, ey, er) in sorted(estimated.items(), key=lambda item: natural_key(item[0])):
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
    return handles, estimated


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


def square_limits(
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
