"""The one figure style of routetools reports, and deterministic figure saving.

Everything visual is set inside :func:`figure_style` (a ``matplotlib.rc_context``), so
importing this module changes no global state. Colours are the Okabe-Ito colour-blind-safe
palette.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.axes._secondary_axes import SecondaryAxis
    from matplotlib.axis import Axis
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.typing import RcKeyType
    from numpy.typing import ArrayLike

OKABE_ITO: dict[str, str] = {
    "blue": "#0072B2",
    "orange": "#E69F00",
    "green": "#009E73",
    "vermillion": "#D55E00",
    "purple": "#CC79A7",
    "sky": "#56B4E9",
    "yellow": "#F0E442",
    "black": "#000000",
}
"""The Okabe-Ito palette by name."""

PALETTE: tuple[str, ...] = tuple(OKABE_ITO.values())
"""Series colours in order of use (blue, orange, green, vermillion, purple, sky, yellow, black)."""

GREY = "#999999"
LIGHT_GREY = "#DDDDDD"

FORMATS: tuple[str, ...] = ("pdf", "png", "svg")
"""Figure formats a report can write; PNG is always written."""

SVG_HASHSALT = "routetools"

_RC: dict[RcKeyType, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 8.0,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.4,
    "lines.markersize": 5.0,
    "axes.grid": False,
    "figure.dpi": 100,
    "savefig.dpi": 200,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
    "figure.constrained_layout.use": True,
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "svg.fonttype": "path",
    "svg.hashsalt": SVG_HASHSALT,
    "path.simplify": False,
    "image.cmap": "cividis",
}

_METADATA: dict[str, dict[str, Any]] = {
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": "routetools", "Creator": None},
    "svg": {"Date": None, "Creator": "routetools"},
    "png": {"Software": "routetools"},
}


@contextmanager
def figure_style() -> Iterator[None]:
    """Apply the report style (fonts, palette, Agg-safe settings) within the block only."""
    import matplotlib as mpl
    from cycler import cycler

    rc = dict(_RC)
    rc["axes.prop_cycle"] = cycler(color=list(PALETTE))
    with mpl.rc_context(rc):
        yield


def new_figure(width_in: float = 6.0, height_in: float = 3.5) -> tuple[Figure, Axes]:
    """A new figure with one axes, not registered with pyplot (no global figure state)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in))
    return fig, fig.add_subplot()


def figure_of(
    ax: Axes | None, width_in: float = 6.0, height_in: float = 3.5
) -> tuple[Figure, Axes]:
    """``(figure, axes)``: the given axes and its figure (the whole figure when ``ax`` is in
    a subfigure), or a new figure when ``ax`` is None."""
    if ax is None:
        return new_figure(width_in, height_in)
    return root_figure(ax), ax


def root_figure(ax: Axes) -> Figure:
    """The figure an axes is drawn in (the whole figure, also for an axes in a subfigure)."""
    from matplotlib.figure import Figure

    fig = ax.figure
    return fig if isinstance(fig, Figure) else fig.figure


def integer_ticks(axis: Axis) -> None:
    """Ticks of ``axis`` at whole numbers only (its automatic locator, told so)."""
    from matplotlib.ticker import MaxNLocator

    locator = axis.get_major_locator()
    if isinstance(locator, MaxNLocator):
        locator.set_params(integer=True)


def marker_entry(label: str, **style: Any) -> Line2D:
    """A legend entry for markers drawn without a line (``marker=...``, colours, size)."""
    from matplotlib.lines import Line2D

    return Line2D([], [], linestyle="", label=label, **style)


def readable(slug: str) -> str:
    """A label for a slug: ``reached_goal`` -> ``reached goal``."""
    return slug.replace("_", " ")


def seconds_axis(ax: Axes, tick_s: float | None) -> SecondaryAxis | None:
    """A second x axis on top of ``ax`` in seconds (``tick * tick_s``) for an axis in ticks;
    nothing when ``tick_s`` is unknown. Returns the new axis (or None)."""
    if tick_s is None or not tick_s > 0:
        return None
    import numpy as np

    def to_seconds(ticks: ArrayLike) -> ArrayLike:
        return np.multiply(ticks, tick_s)

    def to_ticks(seconds: ArrayLike) -> ArrayLike:
        return np.divide(seconds, tick_s)

    top = ax.secondary_xaxis("top", functions=(to_seconds, to_ticks))
    top.set_xlabel(f"time (s; {tick_s:g} s per tick)")
    return top


def save_figure(fig: Figure, out_dir: Path, stem: str, formats: Sequence[str]) -> list[Path]:
    """Write ``fig`` as ``stem.<fmt>`` for every format (PNG always), deterministically.

    Dates are left out of the metadata and SVG ids come from a fixed salt, so the same
    figure gives the same bytes. Returns the paths written, PNG first.
    """
    wanted = ["png", *[f for f in formats if f != "png"]]
    written = []
    for fmt in wanted:
        path = out_dir / f"{stem}.{fmt}"
        with figure_style():
            fig.savefig(path, format=fmt, metadata=_METADATA[fmt])
        written.append(path)
    return written
