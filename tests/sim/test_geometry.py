"""The locator and the range finder against plain trigonometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from routetools.sim.geometry import LOOKAHEAD_CELLS, Field
from tests.factories.sim import make_world


def expected(px, py, heading, lx, ly, r):
    """Bearing (clockwise from the heading) and distance of centre and edges, by hand."""
    dx, dy = lx - px, ly - py
    d = math.hypot(dx, dy)
    az = math.degrees(math.atan2(dx, dy))
    centre = (az - heading + 180) % 360 - 180
    half = math.degrees(math.asin(r / d))
    return centre, d, centre - half, centre + half, math.sqrt(d * d - r * r)


def seen_ids(field, seen):
    return [field.ids[int(i)] for i in seen.index]


def test_bearings_and_distances_of_centre_and_edges():
    world = make_world(landmarks=[(7, 110, 120, 2), (8, 95, 115, 3)])
    field = Field(world)
    seen = field.sense(100.0, 100.0, 30.0)
    assert seen_ids(field, seen) == [8, 7]  # left to right
    for k, (lx, ly, r) in enumerate(((95, 115, 3), (110, 120, 2))):
        centre, d, left, right, tangent = expected(100, 100, 30, lx, ly, r)
        assert seen.center_dir[k] == pytest.approx(centre, abs=1e-9)
        assert seen.center_dist[k] == pytest.approx(d, abs=1e-9)
        assert seen.left_dir[k] == pytest.approx(left, abs=1e-9)
        assert seen.right_dir[k] == pytest.approx(right, abs=1e-9)
        assert seen.left_dist[k] == pytest.approx(tangent, abs=1e-9)
        assert seen.right_dist[k] == pytest.approx(tangent, abs=1e-9)


def test_field_of_view_and_range_limits():
    # heading north from (100, 100); fov 120 = +-60 degrees, range 60
    inside = (1, 100 + 40 * math.sin(math.radians(58)), 100 + 40 * math.cos(math.radians(58)), 1)
    outside = (2, 100 + 40 * math.sin(math.radians(-63)), 100 + 40 * math.cos(math.radians(-63)), 1)
    near = (3, 100, 159, 1)
    far = (4, 100 - 30, 100 + 54, 1)  # distance hypot(30, 54) = 61.8 > 60
    world = make_world(landmarks=[inside, outside, near, far])
    field = Field(world)
    assert sorted(seen_ids(field, field.sense(100.0, 100.0, 0.0))) == [1, 3]


def test_nearer_objects_hide_what_they_cover_obstacles_hide_unreported():
    world = make_world(
        landmarks=[(1, 100, 120, 3), (2, 100, 150, 3), (3, 112, 150, 3), (4, 70, 150, 2)],
        obstacles=[(85, 125, 4)],
    )
    field = Field(world)
    ids = seen_ids(field, field.sense(100.0, 100.0, 0.0))
    # 2 is straight behind 1; 4 lies behind the obstacle: bearing of 4 vs obstacle interval
    b4 = math.degrees(math.atan2(-30, 50))
    b_ob = math.degrees(math.atan2(-15, 25))
    half_ob = math.degrees(math.asin(4 / math.hypot(15, 25)))
    assert abs(b4 - b_ob) < half_ob  # hand check that 4 is covered
    b3 = math.degrees(math.atan2(12, 50))
    assert b3 > math.degrees(math.asin(3 / 20))  # 3 is outside 1's interval
    assert ids == [1, 3]
    assert "obstacle" not in ids


def test_range_finder_free_distance_and_side():
    world = make_world(landmarks=[(1, 100, 110, 2)], base=(30, 30))
    field = Field(world)
    free, side = field.clearance_ahead(100.0, 100.0, 0.0, margin=0.5)
    # corridor half-width 1 + 0.5; disc reach 2 + 1.5 = 3.5 straight ahead at 10
    assert free == pytest.approx(10 - 3.5)
    assert side == pytest.approx(0.0)
    free, side = field.clearance_ahead(102.0, 100.0, 0.0, margin=0.5)
    assert free == pytest.approx(10 - math.sqrt(3.5**2 - 2**2))
    assert side < 0  # the disc is on the left
    free, _ = field.clearance_ahead(100.0, 100.0, 90.0, margin=0.5)
    assert free == LOOKAHEAD_CELLS
    free, _ = field.clearance_ahead(195.0, 50.0, 90.0, margin=0.5)
    assert free == pytest.approx(200 - 1.5 - 195)


def test_collisions_with_discs_and_edges():
    world = make_world(landmarks=[(1, 100, 110, 2)], obstacles=[(50, 50, 5)])
    field = Field(world)
    assert field.collides(100.0, 107.5)  # 2.5 from the centre < 2 + 1
    assert not field.collides(100.0, 106.9)
    assert field.collides(50.0, 44.5)
    assert field.collides(0.5, 100.0)
    assert not field.collides(100.0, 20.0)  # the base is not solid


def test_noise_is_drawn_from_the_generator():
    world = make_world(landmarks=[(1, 100, 130, 2)])
    field = Field(world)
    a = field.sense(100.0, 100.0, 0.0, np.random.default_rng(1), 0.5, 0.02)
    b = field.sense(100.0, 100.0, 0.0, np.random.default_rng(1), 0.5, 0.02)
    clean = field.sense(100.0, 100.0, 0.0)
    assert a.center_dir[0] == b.center_dir[0] != clean.center_dir[0]


def test_culling_changes_nothing_on_a_large_dense_field():
    """Bucket culling gives what a plain loop over every disc gives, anywhere on the field."""
    from routetools.sim.generate import generate_world

    world = generate_world(3, landmarks=300, obstacles=30, size_cells=400.0)
    field = Field(world)
    discs = [(lm.disc.x, lm.disc.y, lm.disc.radius_cells, True, True) for lm in world.landmarks]
    discs += [(o.x, o.y, o.radius_cells, True, False) for o in world.obstacles]
    discs += [(d.x, d.y, d.radius_cells, False, True) for d in (world.resource, world.base)]
    rng = np.random.default_rng(5)
    total = collisions = 0
    for _ in range(150):
        x, y, yaw = (
            float(v) for v in (rng.uniform(2, 398), rng.uniform(2, 398), rng.uniform(0, 360))
        )
        want = []
        for k, (cx, cy, _r, _, reported) in enumerate(discs):
            d = math.hypot(cx - x, cy - y)
            bearing = (math.degrees(math.atan2(cx - x, cy - y)) - yaw + 180) % 360 - 180
            if not reported or d > 60.0 or abs(bearing) > 60.0:
                continue
            hidden = False
            for j, (ox, oy, orad, solid, _) in enumerate(discs):
                od = math.hypot(ox - x, oy - y)
                if j == k or not solid or od >= d:
                    continue
                ob = (math.degrees(math.atan2(ox - x, oy - y)) - yaw + 180) % 360 - 180
                half = math.degrees(math.asin(min(1.0, orad / od)))
                if abs((bearing - ob + 180) % 360 - 180) < half:
                    hidden = True
            if not hidden:
                want.append((round(bearing, 9), round(d, 9)))
        seen = field.sense(x, y, yaw)
        got = [
            (round(float(b), 9), round(float(d), 9))
            for b, d in zip(seen.center_dir, seen.center_dist, strict=True)
        ]
        assert sorted(got) == sorted(want)
        total += len(want)
        inside = any(math.hypot(cx - x, cy - y) < r + 1.0 for cx, cy, r, solid, _ in discs if solid)
        outside = not (1.0 <= x <= 399.0 and 1.0 <= y <= 399.0)
        assert field.collides(x, y) == (inside or outside)
        collisions += inside
    assert total > 300 and collisions > 0  # the poses saw plenty and hit something
