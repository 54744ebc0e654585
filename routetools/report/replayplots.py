"""Figures of a replay: the route's scenes along the timeline, match scores, the loss point."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from routetools.report.style import (
    GREY,
    OKABE_ITO,
    figure_of,
    figure_style,
    integer_ticks,
    marker_entry,
    readable,
    root_figure,
    seconds_axis,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    from routetools.io.replayfile import LostAt, ReplayOutcome, SceneTick
    from routetools.model import Route, Run
    from routetools.report.labels import MapLabel

VERDICT_COLOURS: dict[str, str] = {
    "matched": OKABE_ITO["green"],
    "advanced": OKABE_ITO["blue"],
    "passed": OKABE_ITO["sky"],
    "searching": GREY,
    "lost": OKABE_ITO["vermillion"],
    "reached_goal": OKABE_ITO["orange"],
}
"""One colour per replay verdict."""

VERDICT_MARKERS: dict[str, str] = {
    "matched": "o",
    "advanced": "D",
    "passed": "v",
    "searching": ".",
    "lost": "X",
    "reached_goal": "*",
}


def plot_replay_scenes(
    timeline: pd.DataFrame,
    outcome: ReplayOutcome,
    ax: Axes | None = None,
    scene_labels: Sequence[str] | None = None,
) -> Figure:
    """The active route scene over time: recognitions as dots, the first loss as a cross
    (later losses as open crosses), the goal as a star; ``scene_labels`` (e.g. the
    reference landmarks, ``{4}``) go next to the scene numbers."""
    from matplotlib.lines import Line2D

    with figure_style():
        fig, ax = figure_of(ax, 6.5, 2.6)
        ticks = timeline["tick"].to_numpy(dtype=float)
        scenes = timeline["scene"].to_numpy(dtype=float)
        count = int(outcome.scenes or (scenes.max() + 1 if len(scenes) else 1))
        ax.step(
            ticks,
            scenes,
            where="post",
            color=OKABE_ITO["blue"],
            linewidth=1.3,
            label="active scene",
        )
        handles = [Line2D([], [], color=OKABE_ITO["blue"], label="active scene")]
        recognised = outcome.recognised
        if recognised:
            handles.append(_draw_recognitions(ax, recognised))
        lost = outcome.lost
        later = outcome.losses[1:]
        if later:
            handles.append(_draw_later_losses(ax, later))
        if lost is not None:
            handles.insert(2 if recognised else 1, _draw_first_loss(ax, lost, ticks))
        if outcome.reached_goal and outcome.goal_tick is not None:
            ax.plot(
                [outcome.goal_tick],
                [count - 1],
                linestyle="",
                marker="*",
                markersize=12,
                color=OKABE_ITO["orange"],
                markeredgecolor="black",
                zorder=6,
            )
            handles.append(
                marker_entry(
                    "log reached the goal",
                    marker="*",
                    markersize=10,
                    color=OKABE_ITO["orange"],
                    markeredgecolor="black",
                )
            )
        labels = [
            f"{i} {scene_labels[i]}" if scene_labels and i < len(scene_labels) else str(i)
            for i in range(count)
        ]
        ax.set_yticks(range(count), labels)
        ax.set_ylim(-0.5, count - 0.5)
        ax.set_ylabel("route scene")
        ax.set_xlabel("tick")
        integer_ticks(ax.xaxis)
        ax.set_title("Route scenes along the replay")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def _draw_recognitions(ax: Axes, recognised: Sequence[SceneTick]) -> Line2D:
    """The recognitions as dots; their legend handle."""
    ax.plot(
        [r.tick for r in recognised],
        [r.scene for r in recognised],
        linestyle="",
        marker="o",
        markersize=5,
        color=OKABE_ITO["green"],
        markeredgecolor="black",
        markeredgewidth=0.5,
        zorder=5,
    )
    return marker_entry(
        "scene recognised",
        marker="o",
        color=OKABE_ITO["green"],
        markeredgecolor="black",
    )


def _draw_later_losses(ax: Axes, later: Sequence[SceneTick]) -> Line2D:
    """The losses after the first as open crosses; their legend handle."""
    ax.plot(
        [x.tick for x in later],
        [x.scene for x in later],
        linestyle="",
        marker="X",
        markersize=6,
        color="white",
        markeredgecolor=OKABE_ITO["vermillion"],
        zorder=6,
    )
    return marker_entry(
        "lost again",
        marker="X",
        markersize=6,
        color="white",
        markeredgecolor=OKABE_ITO["vermillion"],
    )


def _draw_first_loss(ax: Axes, lost: LostAt, ticks: np.ndarray) -> Line2D:
    """The first loss: a dashed line, a cross and its note; its legend handle."""
    ax.axvline(lost.tick, color=OKABE_ITO["vermillion"], linestyle="--", linewidth=1.0)
    ax.plot(
        [lost.tick],
        [lost.scene],
        linestyle="",
        marker="X",
        markersize=9,
        color=OKABE_ITO["vermillion"],
        markeredgecolor="black",
        zorder=7,
    )
    left = len(ticks) and lost.tick > (ticks[0] + ticks[-1]) / 2
    ax.annotate(
        f"lost: scene {lost.scene}, tick {lost.tick}",
        (lost.tick, lost.scene),
        xytext=(-6 if left else 6, 8),
        textcoords="offset points",
        ha="right" if left else "left",
        fontsize=7,
        color=OKABE_ITO["vermillion"],
        zorder=8,
        bbox={
            "boxstyle": "square,pad=0.1",
            "facecolor": "white",
            "edgecolor": "none",
            "alpha": 0.8,
        },
    )
    return marker_entry(
        "route lost (first)",
        marker="X",
        markersize=8,
        color=OKABE_ITO["vermillion"],
        markeredgecolor="black",
    )


def plot_replay_scores(
    timeline: pd.DataFrame,
    outcome: ReplayOutcome,
    threshold: float | None = None,
    ax: Axes | None = None,
    tick_s: float | None = None,
) -> Figure:
    """The active scene's match score per tick, coloured by verdict, with the threshold;
    with ``tick_s``, a seconds axis on top."""
    from matplotlib.lines import Line2D

    with figure_style():
        fig, ax = figure_of(ax, 6.5, 2.6)
        ticks = timeline["tick"].to_numpy(dtype=float)
        score = timeline["score"].to_numpy(dtype=float)
        next_score = timeline["next_score"].to_numpy(dtype=float)
        verdicts = timeline["verdict"].astype(str).to_numpy()
        if np.isfinite(next_score).any():
            ax.plot(
                ticks,
                next_score,
                color=GREY,
                linewidth=0.8,
                linestyle=":",
                label="next scene's score",
            )
        ax.plot(ticks, score, color=OKABE_ITO["black"], linewidth=0.6, alpha=0.5)
        handles = []
        for verdict, colour in VERDICT_COLOURS.items():
            chosen = verdicts == verdict
            if not chosen.any():
                continue
            big = verdict in ("lost", "reached_goal")
            ax.plot(
                ticks[chosen],
                np.nan_to_num(score[chosen], nan=0.0),
                linestyle="",
                marker=VERDICT_MARKERS[verdict],
                markersize=8 if big else 3.5,
                color=colour,
                markeredgecolor="black" if big else colour,
                markeredgewidth=0.5,
                zorder=5 if big else 3,
            )
            handles.append(
                marker_entry(readable(verdict), marker=VERDICT_MARKERS[verdict], color=colour)
            )
        if threshold is not None:
            ax.axhline(threshold, color=OKABE_ITO["purple"], linestyle="--", linewidth=1.0)
            handles.append(
                Line2D(
                    [],
                    [],
                    color=OKABE_ITO["purple"],
                    linestyle="--",
                    label=f"match threshold {threshold:g}",
                )
            )
        if np.isfinite(next_score).any():
            handles.append(Line2D([], [], color=GREY, linestyle=":", label="next scene"))
        lost = outcome.lost
        if lost is not None:
            ax.axvline(lost.tick, color=OKABE_ITO["vermillion"], linestyle="--", linewidth=1.0)
        ax.set_ylim(-0.03, 1.05)
        ax.set_ylabel("match score")
        ax.set_xlabel("tick")
        integer_ticks(ax.xaxis)
        ax.set_title("Match scores (active scene)")
        seconds_axis(ax, tick_s)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def plot_replay(
    timeline: pd.DataFrame,
    outcome: ReplayOutcome,
    threshold: float | None = None,
    axes: tuple[Axes, Axes] | None = None,
    scene_labels: Sequence[str] | None = None,
    tick_s: float | None = None,
) -> Figure:
    """Scenes (top) and scores (bottom) on a shared tick axis; ``axes`` = a pair or None;
    with ``tick_s`` (seconds per tick), the same axis in seconds above the scenes."""
    from matplotlib.figure import Figure

    with figure_style():
        if axes is None:
            fig = Figure(figsize=(6.5, 4.6))
            top, bottom = fig.subplots(2, 1, sharex=True)
        else:
            top, bottom = axes
            fig = root_figure(top)
        plot_replay_scenes(timeline, outcome, ax=top, scene_labels=scene_labels)
        plot_replay_scores(timeline, outcome, threshold, ax=bottom)
        top.set_xlabel("")
        seconds_axis(top, tick_s)
    return fig


def plot_replay_map(
    run: Run,
    timeline: pd.DataFrame,
    outcome: ReplayOutcome,
    route: Route | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Where the replay happened: the replayed ticks' trajectory on the run's field (or
    among the objects placed from its sightings), each scene where it was first recognised
    (numbered dots), the first loss (cross and label), later losses (open crosses), the goal
    (star), and the route's reference landmarks ringed and labelled with their scene.

    ``run`` is the replayed run (it needs a pose, ``x``/``y``); the ticks of ``timeline``
    choose its frames. Returns the figure.
    """
    from matplotlib.lines import Line2D

    from routetools.model import RouteKind
    from routetools.report.labels import place_labels, scale_bar
    from routetools.report.mapobjects import (
        draw_objects,
        ring_references,
        square_limits,
    )

    with figure_style():
        fig, ax = figure_of(ax, 5.6, 5.0)
        labels: list[MapLabel] = []
        markers: list[tuple[float, float, float]] = []
        handles, places, world = draw_objects(ax, run, labels)
        frames = run.frames
        ticks = timeline["tick"].to_numpy()
        chosen = frames[frames["tick"].isin(ticks.tolist())]
        x = chosen["x"].to_numpy(dtype=float)
        y = chosen["y"].to_numpy(dtype=float)
        ax.plot(x, y, color=OKABE_ITO["blue"], linewidth=1.2, zorder=4)
        handles.append(Line2D([], [], color=OKABE_ITO["blue"], label="replayed ticks"))
        if route is not None:
            handles.extend(
                ring_references(
                    ax,
                    route,
                    places,
                    reverse=route.kind is RouteKind.REVERSE,
                    labels=labels,
                    label_scenes=True,
                )
            )
        handles.extend(_draw_recognised(ax, frames, outcome, markers))
        handles.extend(_draw_losses(ax, frames, outcome, labels, markers))
        handles.extend(_draw_goal(ax, frames, outcome, markers))
        ax.set_aspect("equal", adjustable="box")
        if world is None:
            finite = np.isfinite(x) & np.isfinite(y)
            square_limits(ax, x[finite], y[finite], places)
        ax.set_xlabel("x (cells)")
        ax.set_ylabel("y (cells)")
        ax.set_title("Replay on the map")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        scale_bar(ax, run.cell_m)
        place_labels(ax, labels, markers)
    return fig


def _draw_recognised(
    ax: Axes,
    frames: pd.DataFrame,
    outcome: ReplayOutcome,
    markers: list[tuple[float, float, float]],
) -> list[Line2D]:
    """Each scene where it was first recognised, a numbered dot; the legend handle."""
    from routetools.report.mapobjects import position_at

    handles: list[Line2D] = []
    recognised = outcome.recognised
    for item in recognised:
        where = position_at(frames, int(item.tick))
        if where is None:
            continue
        markers.append((*where, 4.5))
        ax.plot(
            *where,
            linestyle="",
            marker="o",
            markersize=9,
            color=OKABE_ITO["green"],
            markeredgecolor="black",
            markeredgewidth=0.5,
            zorder=7,
        )
        ax.annotate(
            str(item.scene),
            where,
            ha="center",
            va="center",
            fontsize=6.5,
            color="white",
            zorder=8,
        )
    if recognised:
        handles.append(
            marker_entry(
                "scene recognised here",
                marker="o",
                markersize=8,
                color=OKABE_ITO["green"],
                markeredgecolor="black",
            )
        )
    return handles


def _draw_losses(
    ax: Axes,
    frames: pd.DataFrame,
    outcome: ReplayOutcome,
    labels: list[MapLabel],
    markers: list[tuple[float, float, float]],
) -> list[Line2D]:
    """The first loss (a cross and its label) and the later ones (open crosses); the
    legend handles."""
    from routetools.report.labels import MapLabel
    from routetools.report.mapobjects import position_at

    handles: list[Line2D] = []
    losses = outcome.losses
    for item in losses[1:]:
        where = position_at(frames, int(item.tick))
        if where is not None:
            markers.append((*where, 3.5))
            ax.plot(
                *where,
                linestyle="",
                marker="X",
                markersize=7,
                color="white",
                markeredgecolor=OKABE_ITO["vermillion"],
                zorder=8,
            )
    lost = outcome.lost
    if lost is not None:
        where = position_at(frames, int(lost.tick))
        if where is not None:
            ax.plot(
                *where,
                linestyle="",
                marker="X",
                markersize=11,
                color=OKABE_ITO["vermillion"],
                markeredgecolor="black",
                zorder=9,
            )
            labels.insert(  # first: the other labels keep clear of it
                0,
                MapLabel(
                    f"lost: scene {lost.scene}, tick {lost.tick}",
                    *where,
                    marker_pt=5.5,
                    color=OKABE_ITO["vermillion"],
                ),
            )
            handles.append(
                marker_entry(
                    "route lost (first)",
                    marker="X",
                    markersize=9,
                    color=OKABE_ITO["vermillion"],
                    markeredgecolor="black",
                )
            )
        if len(losses) > 1:
            handles.append(
                marker_entry(
                    "lost again",
                    marker="X",
                    markersize=7,
                    color="white",
                    markeredgecolor=OKABE_ITO["vermillion"],
                )
            )
    return handles


def _draw_goal(
    ax: Axes,
    frames: pd.DataFrame,
    outcome: ReplayOutcome,
    markers: list[tuple[float, float, float]],
) -> list[Line2D]:
    """Where the log reached the goal, a star; the legend handle."""
    from routetools.report.mapobjects import position_at

    handles: list[Line2D] = []
    if outcome.reached_goal and outcome.goal_tick is not None:
        where = position_at(frames, int(outcome.goal_tick))
        if where is not None:
            markers.append((*where, 7.0))
            ax.plot(
                *where,
                linestyle="",
                marker="*",
                markersize=14,
                color=OKABE_ITO["orange"],
                markeredgecolor="black",
                zorder=9,
            )
            handles.append(
                marker_entry(
                    "log reached the goal",
                    marker="*",
                    markersize=11,
                    color=OKABE_ITO["orange"],
                    markeredgecolor="black",
                )
            )
    return handles
