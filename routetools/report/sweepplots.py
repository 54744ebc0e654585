"""Figure of a sweep: per combination of settings, routes followed, scenes recognised, losses."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from routetools.report.style import OKABE_ITO, figure_of, figure_style, marker_entry, readable

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def sweep_summary(
    rows: Sequence[Mapping[str, str]], keys: Sequence[str]
) -> list[tuple[tuple[str, ...], float, float, float]]:
    """Per combination (in the sweep's order): the fraction of runs whose route was followed
    to the goal, the mean fraction of the route's scenes recognised, the fraction of runs
    lost at least once."""
    combos: dict[tuple[str, ...], list[Mapping[str, str]]] = {}
    for row in rows:
        combos.setdefault(tuple(row[k] for k in keys), []).append(row)
    out = []
    for combo, members in combos.items():
        n = len(members)
        reached = sum(r["followed"] == "true" for r in members) / n
        recognised = (
            sum(int(r["recognised"]) / max(int(r.get("scenes") or 1), 1) for r in members) / n
        )
        lost = sum(int(r.get("losses") or 0) > 0 or bool(r.get("lost_scene")) for r in members) / n
        out.append((combo, reached, recognised, lost))
    return out


def plot_sweep(
    rows: Sequence[Mapping[str, str]], keys: Sequence[str], ax: Axes | None = None
) -> Figure:
    """One row per combination of settings (the sweep's order, top to bottom): a bar for the
    fraction of runs whose route was followed to the goal, a diamond for the mean fraction of scenes
    recognised, a cross for the fraction of runs lost at least once (none where no run was
    lost)."""
    from matplotlib.patches import Patch

    with figure_style():
        summary = sweep_summary(rows, keys)
        labels = [", ".join(combo) or "(base settings)" for combo, *_ in summary]
        fig, ax = figure_of(ax, 6.5, 0.26 * len(summary) + 1.4)
        positions = list(range(len(summary)))
        ax.barh(positions, [s[1] for s in summary], height=0.6, color=OKABE_ITO["sky"], zorder=2)
        ax.plot(
            [s[2] for s in summary],
            positions,
            linestyle="",
            marker="D",
            markersize=5,
            color=OKABE_ITO["orange"],
            markeredgecolor="black",
            markeredgewidth=0.5,
            zorder=4,
        )
        # a combination never lost gets no cross: a cross at 0 read like a measured point
        lost = [(s[3], y) for s, y in zip(summary, positions, strict=True) if s[3] > 0]
        ax.plot(
            [x for x, _ in lost],
            [y for _, y in lost],
            linestyle="",
            marker="X",
            markersize=6,
            color=OKABE_ITO["vermillion"],
            markeredgecolor="black",
            markeredgewidth=0.5,
            zorder=5,
        )
        ax.set_yticks(positions, labels)
        ax.set_ylim(len(summary) - 0.5, -0.5)
        ax.set_xlim(0, 1.02)
        ax.set_ylabel(", ".join(readable(k) for k in keys) if keys else "settings")
        ax.set_xlabel("fraction of runs (bar, cross) / of the route's scenes (diamond)")
        runs = len(rows) // max(len(summary), 1)
        combos = f"{len(summary)} combination" + ("" if len(summary) == 1 else "s")
        ax.set_title(f"Sweep: {combos} x {runs} run" + ("" if runs == 1 else "s"))
        ax.legend(
            handles=[
                Patch(color=OKABE_ITO["sky"], label="route followed"),
                marker_entry(
                    "scenes recognised (mean)",
                    marker="D",
                    color=OKABE_ITO["orange"],
                    markeredgecolor="black",
                ),
                marker_entry(
                    "lost at least once (none: no cross)",
                    marker="X",
                    color=OKABE_ITO["vermillion"],
                    markeredgecolor="black",
                ),
            ],
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
        )
    return fig
