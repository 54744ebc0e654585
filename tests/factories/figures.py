"""What a figure draws: the figures a report saves (by stem), and their texts and artists."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest


@pytest.fixture
def drawn(monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    """``{stem: Figure}`` of every figure that reports and comparisons written in this test
    save (the files are still written)."""
    import routetools.report.page_parts
    import routetools.report.style

    figures: dict[str, Any] = {}
    save = routetools.report.style.save_figure

    def keep(fig, out_dir, stem, formats):
        figures[stem] = fig
        return save(fig, out_dir, stem, formats)

    monkeypatch.setattr(routetools.report.style, "save_figure", keep)
    monkeypatch.setattr(routetools.report.page_parts, "save_figure", keep)
    return figures


def legend_texts(where: Any) -> list[str]:
    """The legend entries of an axes, or of every axes of a figure, in order."""
    axes = where.axes if hasattr(where, "get_axes") else [where]
    return [
        text.get_text()
        for ax in axes
        if ax.get_legend() is not None
        for text in ax.get_legend().get_texts()
    ]


def legend_title(ax: Any) -> str:
    """The title of an axes' legend."""
    return ax.get_legend().get_title().get_text()


def tick_texts(labels: Any) -> list[str]:
    """The texts of tick labels (``ax.get_xticklabels()`` or ``ax.get_yticklabels()``)."""
    return [label.get_text() for label in labels]


def texts(ax: Any) -> list[str]:
    """The texts drawn in an axes (annotations and labels), in order."""
    return [t.get_text() for t in ax.texts]


def marker_lines(ax: Any, marker: str) -> list[Any]:
    """The lines of an axes drawn as ``marker`` markers only (no line between them)."""
    return [
        line
        for line in ax.get_lines()
        if line.get_marker() == marker and line.get_linestyle() in ("None", "", " ")
    ]


def points(lines: list[Any]) -> np.ndarray:
    """Every (x, y) point of ``lines``, in order, as rows."""
    xy = [
        (float(x), float(y))
        for line in lines
        for x, y in zip(line.get_xdata(), line.get_ydata(), strict=True)
    ]
    return np.array(xy, dtype=float).reshape(-1, 2)


def at(*xy: tuple[float, float]) -> Any:
    """``points(...) == at((x, y), ...)``: the points, to within rounding."""
    return pytest.approx(np.array(xy, dtype=float).reshape(-1, 2))


def spans(collection: Any) -> list[tuple[float, float]]:
    """``(start, width)`` of each bar of a ``broken_barh`` collection."""
    out = []
    for path in collection.get_paths():
        xs = path.vertices[:, 0]
        out.append((float(xs.min()), float(xs.max() - xs.min())))
    return out
