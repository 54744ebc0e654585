"""Figure of a sweep: per combination of settings, goals reached and scenes recognised."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from routetools.report.style import OKABE_ITO, figure_of, figure_style


def plot_sweep(rows: Sequence[Mapping[str, str]], keys: Sequence[str], ax: Any = None) -> Any:
    """Bars: fraction of runs that reached the goal per combination; dots: mean recognised
    scenes as a fraction of the route's scenes. Combinations keep the sweep's order."""
    with figure_style():
        combos: dict[tuple[str, ...], list[Mapping[str, str]]] = {}
        for row in rows:
            combos.setdefault(tuple(row[k] for k in keys), []).append(row)
        labels = [", ".join(f"{k}={v}" for k, v in zip(keys, combo, strict=True)) or "(base)"
                  for combo in combos]
        fig, ax = figure_of(ax, max(4.5, 0.5 * len(combos) + 2.5), 3.4)
        positions = list(range(len(combos)))
        reached = [sum(r["reached_goal"] == "true" for r in rs) / len(rs)
                   for rs in combos.values()]
        recognised = [
            sum(int(r["recognised"]) / max(int(r.get("scenes") or 1), 1) for r in rs) / len(rs)
            for rs in combos.values()
        ]
        ax.bar(positions, reached, color=OKABE_ITO["blue"], label="goal reached (fraction)")
        ax.plot(positions, recognised, linestyle="", marker="D", color=OKABE_ITO["orange"],
                markeredgecolor="black", markeredgewidth=0.5,
                label="scenes recognised (mean fraction)")
        ax.set_xticks(positions, labels, rotation=45 if len(combos) > 3 else 0,
                      ha="right" if len(combos) > 3 else "center")
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("fraction of runs / scenes")
        ax.set_title("Sweep")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig
