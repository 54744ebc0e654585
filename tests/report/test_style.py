"""The figure helpers: an axes given by the caller, also one inside a subfigure."""

from __future__ import annotations

from matplotlib.figure import Figure

from routetools.model.outcome import Category, RunResult
from routetools.report import save_figure
from routetools.report.experiment import plot_success_by_world


def test_a_plot_on_an_axes_in_a_subfigure_returns_the_whole_figure(tmp_path):
    # the axes' .figure is the subfigure, which cannot be saved: the plot returns the figure
    fig = Figure(figsize=(8, 3))
    _left, right = fig.subfigures(1, 2)
    ax = right.add_subplot()
    results = [
        RunResult("w1", 0, 0, 0.0, Category.FULL, 4, 2, 2, 0, 10),
        RunResult("w2", 1, 1, 0.0, Category.NOT_RETURNED, 2, 1, 0, 1, 10),
    ]
    returned = plot_success_by_world(results, ax=ax)
    assert returned is fig
    # a bar per world and category present (2 x 2): each world has one run, of one category
    assert sorted(p.get_height() for p in ax.patches) == [0, 0, 1, 1]
    assert [p.name for p in save_figure(returned, tmp_path, "success", ["png"])] == ["success.png"]
