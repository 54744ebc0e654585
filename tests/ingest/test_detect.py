"""Detection at the edges of the image: rendered frames against trigonometry (conftest.truth)."""

from __future__ import annotations

import math

import numpy as np

from routetools.ingest import ingest_bag
from routetools.model.run import Run
from routetools.render import render_run
from tests.factories.ingest import CELL_M, FX, MARKER_M, QUIET, WIDTH, WORLD, truth
from tests.factories.runs import frames_table, hand_run

LANDMARK = WORLD["landmarks"][0]  # id 1 at (40, 60)


def _yaw_putting_edge_at(u_px: float, half_m: float, dist_cells: float, side: int) -> float:
    """Heading (compass degrees) of a camera due south of landmark 1 that puts the landmark's
    right (side 1) or left (side -1) extent of half-width ``half_m`` at image column ``u_px``."""
    bearing = math.atan((u_px - WIDTH / 2) / FX) - side * math.atan(half_m / (dist_cells * CELL_M))
    return math.degrees(-bearing) % 360


def _run(poses: list[tuple[float, float]]) -> Run:
    """Frames at ``(distance south of landmark 1 in cells, yaw)``."""
    n = len(poses)
    yaw = [yaw for _, yaw in poses]
    frames = frames_table(
        range(n),
        yaw,
        t0_ns=1_000_000_000,
        x=np.full(n, float(LANDMARK["x"])),
        y=[LANDMARK["y"] - d for d, _ in poses],
        yaw_deg=yaw,
    )
    return hand_run(frames, source="sim", cell_m=CELL_M, world=WORLD)


def test_markers_whose_quiet_zone_ends_at_the_image_edge_are_detected(tmp_path):
    # Landmark 1 (black square 92, 49 and 25 px wide) with its white quiet zone ending 0.6,
    # 1.5 and 2.5 px from the left or right edge, and one close-up whose quiet zone ends ~2 px
    # below the top edge. OpenCV used to drop these (the quiet zone's outline was too near
    # the border, and the marker went with it); markers whose black square runs past the
    # edge (the last 30 frames) must still give nothing.
    quiet_half = MARKER_M * (1 + 2 * QUIET) / 2
    edge = [
        (d, _yaw_putting_edge_at(WIDTH - 1 - m if side > 0 else m, quiet_half, d, side))
        for d in (8.0, 15.0, 30.0)
        for m in (0.6, 1.5, 2.5)
        for side in (1, -1)
    ]
    top = [(2.91, 0.0)]  # top of the quiet zone at 240 - FX * 0.375 / 0.291 = 1.9 px
    cut = [
        (d, _yaw_putting_edge_at(WIDTH - 1 + k if side > 0 else -k, MARKER_M / 2, d, side))
        for d in (8.0, 15.0, 30.0)
        for k in (0.5, 1.0, 2.0, 4.0, 8.0)
        for side in (1, -1)
    ]
    run = _run(edge + top + cut)
    bag = tmp_path / "edges.mcap"
    render_run(run, bag)
    sightings = ingest_bag(bag).sightings

    expected = truth(run)
    near_edge = [
        e
        for e in expected
        if e["id"] == "1"
        and e["tick"] < len(edge)
        and min(
            WIDTH / 2 + FX * math.tan(e["lq"]), WIDTH - 1 - (WIDTH / 2 + FX * math.tan(e["rq"]))
        )
        < 3
    ]
    assert len(near_edge) == len(edge)
    assert any(e["tick"] == len(edge) and e["id"] == "1" for e in expected)
    for e in expected:
        rows = sightings[(sightings["tick"] == e["tick"]) & (sightings["id"] == e["id"])]
        assert len(rows) == 1, f"frame {e['tick']}: marker {e['id']} not detected"
        assert abs(rows["center_dir_deg"].iloc[0] - e["dir_deg"]) < 0.5
        assert abs(rows["center_dist"].iloc[0] / e["dist_cells"] - 1) < 0.05
    first_cut = len(edge) + len(top)
    cut_seen = sightings[(sightings["tick"] >= first_cut) & (sightings["id"] == "1")]
    assert cut_seen.empty
