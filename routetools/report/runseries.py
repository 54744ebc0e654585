"""A run's figures over time: the compass, the sightings, the automaton states, each with
the passes tinted.

Every function draws on ``ax`` (a new figure when ``ax`` is None) and returns the
figure; none of them touches pyplot's global state.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from routetools.model import Run
from routetools.report.experiment import natural_key
from routetools.report.mapobjects import KIND_COLOURS
from routetools.report.passes import equal_runs, pass_band_handles, shade_passes
from routetools.report.style import (
    GREY,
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

__all__ = [
    "STATE_LEVELS",
    "plot_compass",
    "plot_sightings",
    "plot_states",
    "state_lanes",
    "state_rows",
]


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
                for a, b in equal_runs(active)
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
