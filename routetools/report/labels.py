"""Labels on a map placed so that none covers another label or a marker, and a metre scale.

A small greedy placer of the project's own: each label tries a fixed list of spots around
what it names (right, left, above, below, then the diagonals, at growing distances) and
takes the first that stays inside the axes and covers no label placed before it and no
marker; a label that ends far from its anchor gets a thin leader line. adjustText, the
usual tool, needs scipy (no dependency of routetools) and moves labels iteratively; this
placer gives the same spots for the same figure.

The spots are measured on the figure as it will be saved: :func:`place_labels` runs the
layout first (``draw_without_rendering``) and keeps its labels out of the layout, so call
it last, once the axes' limits, aspect and legend are set.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from routetools.report.style import root_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.backend_bases import RendererBase
    from matplotlib.figure import Figure
    from matplotlib.text import Annotation

LABEL_GID = "routetools-map-label"
"""The ``gid`` of every label the placer draws (the tests find them by it)."""

DIRECTIONS: tuple[tuple[float, float, str, str], ...] = (
    (1.0, 0.0, "left", "center"),
    (-1.0, 0.0, "right", "center"),
    (0.0, 1.0, "center", "bottom"),
    (0.0, -1.0, "center", "top"),
    (0.71, 0.71, "left", "bottom"),
    (-0.71, 0.71, "right", "bottom"),
    (0.71, -0.71, "left", "top"),
    (-0.71, -0.71, "right", "top"),
)
"""The spots tried around an anchor, in order: ``(dx, dy, ha, va)``."""

DISTANCES_PT: tuple[float, ...] = (3.0, 8.0, 14.0, 22.0, 32.0, 44.0)
"""How far from the edge of what a label names (points) its spots are tried, in order."""

LEADER_FROM_PT = 14.0
"""A label placed this far or farther from its anchor's edge gets a leader line."""

PAD_PT = 1.5
"""White space kept around every label's text (points)."""

Box = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class MapLabel:
    """A label to place on a map.

    Attributes:
        text: what it says.
        x, y: the anchor: the place (data units) of what it names.
        radius: the size of what it names around the anchor, in data units (a disc, a
            ring); the label stays outside it.
        marker_pt: the size of the marker drawn at the anchor, in points (its half width);
            the label stays outside it too.
        color, fontsize: the text's colour and size (points).
        inside: put the text on the anchor when it fits inside ``radius`` (a landmark's
            id in its disc); else beside it, as any label.
    """

    text: str
    x: float
    y: float
    radius: float = 0.0
    marker_pt: float = 0.0
    color: str = "black"
    fontsize: float = 7.0
    inside: bool = False


def _renderer(fig: Figure) -> RendererBase:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = fig.canvas
    if not isinstance(canvas, FigureCanvasAgg):
        canvas = FigureCanvasAgg(fig)
    renderer: RendererBase = canvas.get_renderer()
    return renderer


def overlap(a: Box, b: Box) -> float:
    """The area two boxes ``(x0, y0, x1, y1)`` share (0 when they only touch)."""
    width = min(a[2], b[2]) - max(a[0], b[0])
    height = min(a[3], b[3]) - max(a[1], b[1])
    return width * height if width > 0 and height > 0 else 0.0


def _text_size(ax: Axes, renderer: RendererBase, text: str, fontsize: float) -> tuple[float, ...]:
    probe = ax.text(0.0, 0.0, text, fontsize=fontsize)
    extent = probe.get_window_extent(renderer)
    probe.remove()
    return extent.width, extent.height


def _box(x: float, y: float, w: float, h: float, ha: str, va: str) -> Box:
    x0 = {"left": x, "right": x - w, "center": x - w / 2}[ha]
    y0 = {"bottom": y, "top": y - h, "center": y - h / 2}[va]
    return (x0, y0, x0 + w, y0 + h)


def place_labels(
    ax: Axes, labels: Sequence[MapLabel], markers: Sequence[tuple[float, float, float]] = ()
) -> list[Annotation]:
    """Draw ``labels`` on ``ax`` where none covers another, a marker of ``markers``
    (``(x, y, half width in points)``) or the anchor of another label, inside the axes;
    returns the annotations, in the order of ``labels``. A label with no free spot takes
    the one that covers least."""
    fig = root_figure(ax)
    fig.draw_without_rendering()  # the layout, limits and aspect as they will be saved
    renderer = _renderer(fig)
    px_per_pt = fig.dpi / 72.0
    frame = ax.get_window_extent(renderer)
    inner = (frame.x0, frame.y0, frame.x1, frame.y1)
    to_display = ax.transData.transform

    def reach_px(label: MapLabel) -> float:
        """How far from the anchor, in pixels, the thing it names reaches."""
        x0, _ = to_display((label.x, label.y))
        x1, _ = to_display((label.x + label.radius, label.y))
        return max(abs(x1 - x0), label.marker_pt * px_per_pt)

    obstacles: list[Box] = []
    for artist in ax.artists:  # the scale bar
        extent = artist.get_window_extent(renderer)
        obstacles.append((extent.x0, extent.y0, extent.x1, extent.y1))
    for x, y, half_pt in markers:
        cx, cy = to_display((x, y))
        half = half_pt * px_per_pt
        obstacles.append((cx - half, cy - half, cx + half, cy + half))
    for label in labels:
        if label.marker_pt > 0 or (label.radius > 0 and not label.inside):
            cx, cy = to_display((label.x, label.y))
            half = min(reach_px(label), 6.0 * px_per_pt)  # a big ring's inside may hold labels
            obstacles.append((cx - half, cy - half, cx + half, cy + half))
    placed: list[Box] = []
    out = []
    pad = PAD_PT * px_per_pt
    for label in labels:
        w, h = _text_size(ax, renderer, label.text, label.fontsize)
        w, h = w + 2 * pad, h + 2 * pad
        cx, cy = to_display((label.x, label.y))
        reach = reach_px(label)
        if label.inside and 2 * reach >= 1.1 * max(w, h):
            placed.append(_box(cx, cy, w, h, "center", "center"))
            out.append(_annotate(ax, label, (0.0, 0.0), "center", "center", False))
            continue
        best: tuple[float, float, float, str, str] | None = None
        best_cost = math.inf
        for distance in DISTANCES_PT:
            for dx, dy, ha, va in DIRECTIONS:
                gap = reach + distance * px_per_pt
                box = _box(cx + dx * gap, cy + dy * gap, w, h, ha, va)
                outside = (
                    max(0.0, inner[0] - box[0])
                    + max(0.0, box[2] - inner[2])
                    + max(0.0, inner[1] - box[1])
                    + max(0.0, box[3] - inner[3])
                )
                cost = sum(overlap(box, other) for other in placed) + sum(
                    overlap(box, other) for other in obstacles
                )
                cost += outside * h * 10
                if cost < best_cost:
                    best_cost, best = cost, (gap, dx, dy, ha, va)
                if cost == 0:
                    break
            if best_cost == 0:
                break
        assert best is not None
        gap, dx, dy, ha, va = best
        placed.append(_box(cx + dx * gap, cy + dy * gap, w, h, ha, va))
        offset_pt = (dx * gap / px_per_pt, dy * gap / px_per_pt)
        leader = (gap - reach) / px_per_pt >= LEADER_FROM_PT
        out.append(_annotate(ax, label, offset_pt, ha, va, leader))
    return out


def _annotate(
    ax: Axes, label: MapLabel, offset_pt: tuple[float, float], ha: str, va: str, leader: bool
) -> Annotation:
    # the white box is drawn inside the label's measured box: its padding is PAD_PT
    box_pad = PAD_PT / label.fontsize
    annotation = ax.annotate(
        label.text,
        (label.x, label.y),
        xytext=offset_pt,
        textcoords="offset points",
        ha=ha,
        va=va,
        fontsize=label.fontsize,
        color=label.color,
        zorder=9,
        annotation_clip=False,
        gid=LABEL_GID,
        bbox=None
        if label.inside and offset_pt == (0.0, 0.0)
        else {
            "boxstyle": f"square,pad={box_pad:.3f}",
            "facecolor": "white",
            "edgecolor": "none",
            "alpha": 0.8,
        },
        arrowprops={"arrowstyle": "-", "color": label.color, "linewidth": 0.5, "shrinkA": 0}
        if leader
        else None,
    )
    annotation.set_in_layout(False)
    return annotation


NICE_STEPS = (1.0, 2.0, 5.0)


def nice_length(span: float) -> float:
    """The 1, 2 or 5 times a power of ten nearest below a fifth of ``span`` (> 0)."""
    target = span / 5.0
    power = 10.0 ** math.floor(math.log10(target))
    return max(step * power for step in NICE_STEPS if step * power <= target)


def scale_bar(ax: Axes, cell_m: float) -> float:
    """A metre scale bar at the lower right of a map in cells of ``cell_m`` metres: its
    length a round number of metres about a fifth of the map's width. Returns that length
    in metres."""
    from matplotlib.offsetbox import AnchoredOffsetbox, AuxTransformBox, TextArea, VPacker
    from matplotlib.patches import Rectangle

    x0, x1 = ax.get_xlim()
    metres = nice_length(abs(x1 - x0) * cell_m)
    cells = metres / cell_m
    bar = AuxTransformBox(ax.transData)
    bar.add_artist(Rectangle((0, 0), cells, 0, edgecolor="black", linewidth=2.0))
    text = TextArea(f"{metres:g} m", textprops={"fontsize": 7})
    packed = VPacker(children=[text, bar], align="center", pad=0, sep=2)
    box = AnchoredOffsetbox(loc="lower right", child=packed, pad=0.3, borderpad=0.4, frameon=True)
    box.patch.set_facecolor("white")
    box.patch.set_alpha(0.8)
    box.patch.set_edgecolor("none")
    box.set_zorder(9)
    ax.add_artist(box)
    return metres
