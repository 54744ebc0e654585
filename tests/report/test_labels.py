"""Map labels (issue 24): none covers another or leaves the axes, small discs get their id
beside them, a metre scale bar, legends that name what is drawn."""

from __future__ import annotations

import io
import itertools

import numpy as np
import pytest
from matplotlib.text import Text

from routetools.io.worldfile import run_world
from routetools.model.route import (
    Bypass,
    Edge,
    Goal,
    Landmark,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
)
from routetools.model.run import Event
from routetools.report import plot_run_map
from routetools.report.labels import nice_length, overlap
from routetools.report.replayplots import plot_replay_map
from tests.factories.figures import legend_texts
from tests.factories.replay import outcome_document
from tests.factories.runs import frames_table, hand_run, world_doc

# a base at (30, 30) with four small landmarks around it, on a 200-cell field (the sample
# worlds' size), where the labels of the paper's runs piled up
LANDMARKS = [(1, 33, 34, 1.5), (2, 27, 35, 1.5), (3, 35, 28, 1.5), (4, 26, 27, 1.5)]
WORLD = world_doc(LANDMARKS, size=(200, 200), base=(30, 30, 2), resource=(160, 150, 2))


def _scene(t0: int, t1: int, object_id: int | str) -> Scene:
    kind = ObjectKind.BASE if object_id == "base" else ObjectKind.LANDMARK
    edge = Edge(0.0, 10.0)
    obj = SceneObject(object_id, kind, edge, edge, edge)  # type: ignore[arg-type]
    return Scene(t0, t1, 0.0, 0.0, (Landmark((obj,), Bypass.LEFT),))


def _crowded_run():
    ticks = np.arange(400)
    out = np.minimum(ticks, 200) / 200.0
    back = np.clip((ticks - 200) / 200.0, 0.0, 1.0)
    x = 30 + 130 * (out - back)
    y = 30 + 120 * (out - back)
    frames = frames_table(ticks, np.full(400, 45.0), x=x, y=y, yaw_deg=np.full(400, 45.0))
    frames["pass"] = np.where(ticks < 200, 1, 2)
    events = [
        Event(t, "scene_memorised", {"scene": i, "pass": 1}) for i, t in enumerate([0, 1, 2, 3])
    ]
    run = hand_run(frames, events=events, source="sim", world=WORLD)
    route = Route(
        RouteKind.DIRECT,
        Goal.RESOURCE,
        tuple(_scene(i, i + 1, lm[0]) for i, lm in enumerate(LANDMARKS)),
    )
    back_route = Route(
        RouteKind.REVERSE,
        Goal.BASE,
        (
            *(_scene(300 + i, 301 + i, lm[0]) for i, lm in enumerate(LANDMARKS)),
            _scene(310, 320, "base"),
        ),
    )
    return run, route, back_route


def _label_boxes(fig):
    """The window extents of every text drawn in the map's axes, as saved."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    texts = [t for t in ax.texts if t.get_text() and t.get_visible()]
    # the text's own extent (an annotation's also takes in its leader line)
    return ax, [(t.get_text(), Text.get_window_extent(t, renderer)) for t in texts], renderer


def _assert_apart(ax, boxes, renderer):
    frame = ax.get_window_extent(renderer)
    for text, box in boxes:
        assert frame.x0 - 1 <= box.x0 and box.x1 <= frame.x1 + 1, text
        assert frame.y0 - 1 <= box.y0 and box.y1 <= frame.y1 + 1, text
    for (a, box_a), (b, box_b) in itertools.combinations(boxes, 2):
        shared = overlap(
            (box_a.x0, box_a.y0, box_a.x1, box_a.y1), (box_b.x0, box_b.y0, box_b.x1, box_b.y1)
        )
        assert shared == 0, f"{a!r} and {b!r} overlap"


def test_overlap_by_hand():
    assert overlap((0, 0, 2, 2), (1, 1, 3, 3)) == 1
    assert overlap((0, 0, 2, 2), (2, 0, 4, 2)) == 0  # touching is not covering
    assert overlap((0, 0, 2, 2), (5, 5, 6, 6)) == 0


def test_run_map_labels_do_not_overlap():
    run, route, back = _crowded_run()
    ax, boxes, renderer = _label_boxes(plot_run_map(run, route, back))
    texts = [text for text, _ in boxes]
    # four memorised scenes, four landmark ids, the reverse route's five references
    assert {"S0", "S1", "S2", "S3", "1", "2", "3", "4", "R4"} <= set(texts)
    _assert_apart(ax, boxes, renderer)


def test_replay_map_labels_do_not_overlap():
    import pandas as pd

    from routetools.io.replayfile import outcome_from_document

    run, route, _ = _crowded_run()
    timeline = pd.DataFrame({"tick": np.arange(200, dtype=np.int64)})
    outcome = outcome_from_document(
        outcome_document(
            ending="lost",
            scenes_recognised=2,
            recognised=[{"scene": 0, "tick": 1}, {"scene": 1, "tick": 60}],
            lost={"scene": 2, "tick": 4, "why": "nothing matched"},
            losses=[{"scene": 2, "tick": 4}],
            ticks_replayed=200,
            last_tick=199,
        ),
        "test",
    )
    ax, boxes, renderer = _label_boxes(plot_replay_map(run, timeline, outcome, route))
    assert "lost: scene 2, tick 4" in [text for text, _ in boxes]
    _assert_apart(ax, boxes, renderer)


def test_small_discs_have_their_id_beside_them():
    """A landmark of radius 1.5 cells on a 200-cell map is a few points wide: its id is
    beside the disc, not in it; a landmark that is large on the map keeps its id inside."""
    run, _, _ = _crowded_run()
    ax = plot_run_map(run).axes[0]
    ids = {t.get_text(): t for t in ax.texts if t.get_text() in {"1", "2", "3", "4"}}
    assert len(ids) == 4 and all(t.xyann != (0.0, 0.0) for t in ids.values())
    big = hand_run(run.frames, source="sim", world=world_doc([(1, 50, 50, 20)], size=(100, 100)))
    (inside,) = [t for t in plot_run_map(big).axes[0].texts if t.get_text() == "1"]
    assert tuple(inside.xyann) == (0.0, 0.0) and inside.get_ha() == "center"


@pytest.mark.parametrize(("span", "length"), [(20.0, 2.0), (10.0, 2.0), (4.0, 0.5), (100, 20)])
def test_scale_bar_length_by_hand(span, length):
    assert nice_length(span) == length


def test_maps_have_a_metre_scale_bar():
    from matplotlib.offsetbox import AnchoredOffsetbox, TextArea

    run, route, back = _crowded_run()  # 200 cells of 0.1 m: 20 m wide, a 2 m bar
    ax = plot_run_map(run, route, back).axes[0]
    (bar,) = [a for a in ax.artists if isinstance(a, AnchoredOffsetbox)]
    texts = [c.get_text() for c in bar.get_child().get_children() if isinstance(c, TextArea)]
    assert texts == ["2 m"]


def test_the_legend_names_only_the_references_drawn():
    """The reverse route's last scene is the base's: a run placed from its sightings that
    never saw the base draws no ring there, and the legend says R0-R3, not R0-R4."""
    run, route, back = _crowded_run()
    assert any(
        t == "reference (reverse route, R0-R4)"
        for t in legend_texts(plot_run_map(run, route, back))
    )
    places_without_base = hand_run(
        run.frames, source="sim", world=world_doc(LANDMARKS, size=(200, 200), base=(30, 30, 2))
    )
    import matplotlib.figure

    from routetools.report.mapobjects import ring_references

    ax = matplotlib.figure.Figure().add_subplot()
    labels: list = []
    places = {str(i): (x, y, r) for i, x, y, r in LANDMARKS}
    (handle,) = ring_references(ax, back, places, True, labels)
    assert handle.get_label() == "reference (reverse route, R0-R3)"
    assert [label.text for label in labels] == ["R0", "R1", "R2", "R3"]
    assert run_world(places_without_base) is not None
