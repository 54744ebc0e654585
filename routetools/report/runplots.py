"""Figures of one run: the map (after the paper's Fig. 4), compass, sightings, automaton states.

Every function draws on ``ax`` (a new figure when ``ax`` is None) and returns the figure;
none of them touches pyplot's global state.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from routetools.model import Route, Run
from routetools.report.experiment import natural_key
from routetools.report.style import GREY, LIGHT_GREY, OKABE_ITO, PALETTE, figure_of, figure_style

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


def has_pose(run: Run) -> bool:
    """Whether the run has positions (``x`` and ``y`` with at least one finite value)."""
    frames = run.frames
    if "x" not in frames.columns or "y" not in frames.columns:
        return False
    xy = frames[["x", "y"]].to_numpy(dtype=float)
    return bool(np.isfinite(xy).all(axis=1).any())


def _world(run: Run) -> dict[str, Any] | None:
    world = run.meta.get("world")
    return world if isinstance(world, dict) else None


def _xy(item: Any) -> tuple[float, float] | None:
    if isinstance(item, dict) and _is_number(item.get("x")) and _is_number(item.get("y")):
        return float(item["x"]), float(item["y"])
    return None


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _radius(item: dict[str, Any], default: float = 1.0) -> float:
    value = item.get("radius", item.get("r", default))
    return float(value) if _is_number(value) else default


def _draw_obstacle(ax: Any, obstacle: Any) -> None:
    from matplotlib.patches import Circle, Polygon, Rectangle

    style = {"facecolor": LIGHT_GREY, "edgecolor": GREY, "linewidth": 0.8, "zorder": 1,
             "hatch": "////"}
    if not isinstance(obstacle, dict):
        return
    points = obstacle.get("points", obstacle.get("polygon", obstacle.get("vertices")))
    if isinstance(points, list) and len(points) >= 3:
        xy = [(float(p[0]), float(p[1])) for p in points]
        ax.add_patch(Polygon(xy, closed=True, **style))
        return
    if all(_is_number(obstacle.get(k)) for k in ("x0", "y0", "x1", "y1")):
        x0, y0 = min(obstacle["x0"], obstacle["x1"]), min(obstacle["y0"], obstacle["y1"])
        width, height = abs(obstacle["x1"] - obstacle["x0"]), abs(obstacle["y1"] - obstacle["y0"])
        ax.add_patch(Rectangle((x0, y0), width, height, **style))
        return
    centre = _xy(obstacle)
    if centre is None:
        return
    if _is_number(obstacle.get("w")) and _is_number(obstacle.get("h")):
        w, h = float(obstacle["w"]), float(obstacle["h"])
        ax.add_patch(Rectangle((centre[0] - w / 2, centre[1] - h / 2), w, h, **style))
    elif _is_number(obstacle.get("width")) and _is_number(obstacle.get("height")):
        w, h = float(obstacle["width"]), float(obstacle["height"])
        ax.add_patch(Rectangle((centre[0] - w / 2, centre[1] - h / 2), w, h, **style))
    else:
        ax.add_patch(Circle(centre, _radius(obstacle), **style))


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


def _landmarks_by_id(world: dict[str, Any] | None) -> dict[str, tuple[float, float, float]]:
    out: dict[str, tuple[float, float, float]] = {}
    for item in (world or {}).get("landmarks", []) or []:
        xy = _xy(item)
        if xy is not None and "id" in item:
            out[str(item["id"])] = (xy[0], xy[1], _radius(item))
    return out


def _reference_ids(route: Route) -> list[list[str]]:
    return [[str(obj.id) for obj in scene.reference.objects] for scene in route.scenes]


def _memorised_ticks(run: Run, route: Route | None) -> list[tuple[int, int]]:
    """(scene index, tick) of each memorised direct scene."""
    events = [e for e in run.events if e.get("type") == "scene_memorised"]
    if events:
        out = []
        for number, event in enumerate(events):
            scene = event.get("scene", number)
            out.append((int(scene) if isinstance(scene, int) else number, int(event["tick"])))
        return out
    if route is not None:
        return [(i, scene.t_start_tick) for i, scene in enumerate(route.scenes)]
    return []


def plot_run_map(
    run: Run, route: Route | None = None, back: Route | None = None, ax: Any = None
) -> Any:
    """The run on its field, in the style of the paper's Fig. 4.

    Base as a hexagon, resource as a circle, landmarks as discs labelled with their ids,
    obstacles hatched, the trajectory coloured by pass, the memorised scenes (``S<i>``,
    from ``scene_memorised`` events or the direct route's ``t_start`` ticks) as triangles on
    the trajectory with their reference landmarks ringed, and the reverse route's reference
    landmarks ringed with dashes (``R<i>``). Needs a pose (``x``/``y``); the world
    (``meta["world"]``) is drawn when present.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, RegularPolygon

    with figure_style():
        fig, ax = figure_of(ax, 5.6, 5.0)
        world = _world(run)
        handles: list[Any] = []
        if world is not None:
            size = world.get("size")
            if isinstance(size, list) and len(size) == 2:
                ax.add_patch(_field_patch(float(size[0]), float(size[1])))
                ax.set_xlim(0, float(size[0]))
                ax.set_ylim(0, float(size[1]))
            for obstacle in world.get("obstacles", []) or []:
                _draw_obstacle(ax, obstacle)
            for item in world.get("landmarks", []) or []:
                xy = _xy(item)
                if xy is None:
                    continue
                ax.add_patch(Circle(xy, _radius(item), facecolor=OKABE_ITO["sky"],
                                    edgecolor=OKABE_ITO["blue"], linewidth=0.8, zorder=2))
                ax.annotate(str(item.get("id", "")), xy, xytext=(0, 0),
                            textcoords="offset points", ha="center", va="center",
                            fontsize=7, zorder=6, color="black")
            base = _xy(world.get("base"))
            if base is not None:
                ax.add_patch(RegularPolygon(base, numVertices=6,
                                            radius=max(_radius(world["base"], 2.0), 1.5),
                                            facecolor=OKABE_ITO["green"], edgecolor="black",
                                            linewidth=0.8, zorder=3))
                handles.append(Line2D([], [], marker="h", linestyle="", markersize=8,
                                      markerfacecolor=OKABE_ITO["green"],
                                      markeredgecolor="black", label="base"))
            resource = _xy(world.get("resource"))
            if resource is not None:
                ax.add_patch(Circle(resource, max(_radius(world["resource"], 2.0), 1.0),
                                    facecolor=OKABE_ITO["vermillion"], edgecolor="black",
                                    linewidth=0.8, zorder=3))
                handles.append(Line2D([], [], marker="o", linestyle="", markersize=7,
                                      markerfacecolor=OKABE_ITO["vermillion"],
                                      markeredgecolor="black", label="resource"))
            handles.append(Line2D([], [], marker="o", linestyle="", markersize=7,
                                  markerfacecolor=OKABE_ITO["sky"],
                                  markeredgecolor=OKABE_ITO["blue"], label="landmark (id)"))
        frames = run.frames
        passes = (
            frames["pass"].to_numpy() if "pass" in frames.columns else np.ones(len(frames), int)
        )
        x = frames["x"].to_numpy(dtype=float)
        y = frames["y"].to_numpy(dtype=float)
        for start, stop in _segments(passes):
            number = int(passes[start])
            colour = PASS_COLOURS[(number - 1) % len(PASS_COLOURS)]
            # Overlap one frame so that consecutive legs join.
            ax.plot(x[start:min(stop + 1, len(x))], y[start:min(stop + 1, len(y))],
                    color=colour, linewidth=1.2, zorder=4)
        for number in sorted({int(p) for p in passes}):
            colour = PASS_COLOURS[(number - 1) % len(PASS_COLOURS)]
            handles.append(Line2D([], [], color=colour, label=f"pass {number}"))
        landmark_xy = _landmarks_by_id(world)
        memorised = _memorised_ticks(run, route)
        for index, tick in memorised:
            where = _position_at(frames, tick)
            if where is None:
                continue
            ax.plot(*where, marker="^", markersize=6, markerfacecolor="white",
                    markeredgecolor=DIRECT_COLOUR, zorder=7, linestyle="")
            ax.annotate(f"S{index}", where, xytext=(4, 4), textcoords="offset points",
                        fontsize=7, zorder=7)
        if memorised:
            handles.append(Line2D([], [], marker="^", linestyle="", markerfacecolor="white",
                                  markeredgecolor=DIRECT_COLOUR, label="memorised scene S<i>"))
        for routes, colour, style, prefix, label in (
            (route, DIRECT_COLOUR, "-", "S", "reference (direct)"),
            (back, REVERSE_COLOUR, "--", "R", "reference (reverse route R<i>)"),
        ):
            if routes is None:
                continue
            drawn = False
            for index, ids in enumerate(_reference_ids(routes)):
                for offset, object_id in enumerate(ids):
                    if object_id not in landmark_xy:
                        continue
                    lx, ly, radius = landmark_xy[object_id]
                    ring = radius + (1.2 if prefix == "S" else 2.4)
                    ax.add_patch(Circle((lx, ly), ring, fill=False, edgecolor=colour,
                                        linestyle=style, linewidth=1.1, zorder=5))
                    if offset == 0 and prefix == "R":
                        ax.annotate(f"R{index}", (lx, ly), xytext=(-6, -10),
                                    textcoords="offset points", fontsize=7, color=colour,
                                    zorder=7, ha="right")
                    drawn = True
            if drawn:
                handles.append(Line2D([], [], marker="o", linestyle="", markersize=8,
                                      markerfacecolor="none", markeredgecolor=colour,
                                      label=label))
        ax.set_aspect("equal", adjustable="box")
        if world is None:
            ax.autoscale_view()
        ax.set_xlabel("x (cells)")
        ax.set_ylabel("y (cells)")
        ax.set_title("Run map")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def _field_patch(width: float, height: float) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle((0.0, 0.0), width, height, facecolor="#F7F7F7", edgecolor="black",
                     linewidth=0.8, zorder=0)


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


def plot_compass(run: Run, ax: Any = None) -> Any:
    """The compass reading over time (and the pose's yaw when the run has one)."""
    with figure_style():
        fig, ax = figure_of(ax, 6.0, 2.6)
        frames = run.frames
        ticks = frames["tick"].to_numpy()
        t, c = _unwrapped_with_breaks(ticks, frames["compass_deg"].to_numpy(dtype=float))
        ax.plot(t, c, color=OKABE_ITO["blue"], label="compass", linewidth=1.1)
        if "yaw_deg" in frames.columns and np.isfinite(frames["yaw_deg"].to_numpy()).any():
            t2, y2 = _unwrapped_with_breaks(ticks, frames["yaw_deg"].to_numpy(dtype=float))
            ax.plot(t2, y2, color=OKABE_ITO["orange"], linestyle="--", linewidth=1.0,
                    label="yaw (pose)")
        ax.set_ylim(0, 360)
        ax.set_yticks([0, 90, 180, 270, 360])
        ax.set_xlabel("tick")
        ax.set_ylabel("heading (deg, clockwise from north)")
        ax.set_title("Compass")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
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


def plot_sightings(run: Run, ax: Any = None) -> Any:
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
            ax.broken_barh(spans, (lane - 0.35, 0.7),
                           facecolors=KIND_COLOURS.get(kind, GREY), linewidth=0)
        ax.set_yticks(range(len(ids)), ids)
        ax.set_ylim(-0.7, max(len(ids), 1) - 0.3)
        if len(ticks):
            ax.set_xlim(float(ticks[0]), float(ticks[-1]) + 1)
        ax.invert_yaxis()
        ax.set_xlabel("tick")
        ax.set_ylabel("object id")
        ax.set_title("Sightings per marker")
        if not ids:
            ax.text(0.5, 0.5, "no sightings in this run", transform=ax.transAxes,
                    ha="center", va="center")
        ax.legend(handles=[Patch(color=KIND_COLOURS.get(k, GREY), label=k) for k in kinds_seen],
                  loc="upper left", bbox_to_anchor=(1.01, 1.0))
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


def plot_states(run: Run, ax: Any = None) -> Any:
    """The automaton state timeline: one lane per level (behaviour / meta / basic)."""
    from matplotlib.patches import Patch

    with figure_style():
        frames = run.frames
        raw = [None if pd.isna(v) else str(v) for v in frames["state"].tolist()]
        lanes = state_lanes(raw)
        fig, ax = figure_of(ax, 6.0, 0.5 * len(lanes) + 1.6)
        ticks = frames["tick"].to_numpy()
        values = sorted({v for lane in lanes for v in lane if v})
        colours = {v: PALETTE[i % len(PALETTE)] for i, v in enumerate(values)}
        hatches = {v: ("" if i < len(PALETTE) else "///") for i, v in enumerate(values)}
        for level, lane in enumerate(lanes):
            array = np.array(lane, dtype=object)
            for start, stop in _segments(array):
                value = array[start]
                if not value:
                    continue
                t0 = float(ticks[start])
                t1 = float(ticks[stop]) if stop < len(ticks) else float(ticks[-1]) + 1
                ax.broken_barh([(t0, t1 - t0)], (level - 0.4, 0.8), facecolors=colours[value],
                               hatch=hatches[value], edgecolor="white", linewidth=0.3)
        names = [STATE_LEVELS[i] if i < len(STATE_LEVELS) else f"level {i + 1}"
                 for i in range(len(lanes))]
        ax.set_yticks(range(len(lanes)), names)
        ax.set_ylim(len(lanes) - 0.5, -0.5)
        if len(ticks):
            ax.set_xlim(float(ticks[0]), float(ticks[-1]) + 1)
        ax.set_xlabel("tick")
        ax.set_title("Automaton states")
        ax.legend(handles=[Patch(facecolor=colours[v], hatch=hatches[v], label=v)
                           for v in values],
                  loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=1 if len(values) <= 12
                  else 2)
    return fig
