"""``odometry`` profile: a world where homing needs the reverse route: the base in a nest, poor
path integration.

The base sits inside a ring of touching obstacle discs open by one gap to the north; the
route leaves through the gap, runs north along two landmarks and turns north-east to the
resource. Obstacles hide what is behind them, so from the north-east, where the straight
home vector comes from, the base is out of sight until the animat is inside the ring; the
locator reaches 40 cells and the odometer is the ablations' "6-10x worse". Following the
reverse route brings the animat back to the landmark in front of the gap, where the base is
in view; the home vector alone ends beside the ring, and the spiral search then has to find
the narrow cone from which the base can be seen.

(Seeds 1-12 of this world, 4000 ticks, one trip out and back: with the reverse route 18 of
19 round trips returned, without it 13 of 20; ``docs/sim.md`` has the layout families.)
"""

from __future__ import annotations

import math

from routetools.io.worldfile import check_world
from routetools.model.world import AnimatConfig
from routetools.sim.profiles import profile_automata
from routetools.sim.simulate import simulate
from tests.factories.sim import LEGACY_ANIMAT, make_world, odometry_options


def _ring(bx: float, by: float, radius: float = 12.0, discs: int = 14) -> list[tuple]:
    """Touching discs on a circle around (bx, by), the two facing north left out."""
    r = radius * math.sin(math.pi / discs) * 0.995
    step = 360.0 / discs
    return [
        (
            bx + radius * math.sin(math.radians((k - 0.5) * step)),
            by + radius * math.cos(math.radians((k - 0.5) * step)),
            r,
        )
        for k in range(2, discs)
    ]


def _nest_world():
    animat = AnimatConfig(
        odometry_bias=0.3,
        odometry_drift_deg=30.0,
        odometry_noise=0.1,
        range_cells=40.0,
        **LEGACY_ANIMAT,
    )
    landmarks = [
        (1, 66, 60, 3),
        (2, 54, 90, 3),
        (3, 80, 115, 3),
        (4, 110, 135, 3),
        (5, 140, 150, 3),
    ]
    return check_world(
        make_world(
            landmarks=landmarks,
            obstacles=_ring(60, 30),
            base=(60, 30),
            resource=(170, 170),
            animat=animat,
        )
    )


def test_the_ring_hides_the_base_except_through_the_gap():
    # independent geometry: from the north-east at 30 cells the line to the base centre
    # crosses a ring disc; from the north (through the gap) it crosses none
    ring = _ring(60, 30)

    def blocked(x: float, y: float) -> bool:
        for cx, cy, r in ring:
            dx, dy = 60 - x, 30 - y
            t = max(0.0, min(1.0, ((cx - x) * dx + (cy - y) * dy) / (dx * dx + dy * dy)))
            if math.hypot(x + t * dx - cx, y + t * dy - cy) < r:
                return True
        return False

    assert blocked(60 + 30 / math.sqrt(2), 30 + 30 / math.sqrt(2))
    assert not blocked(60, 60)


def test_homing_by_the_reverse_route_returns_where_the_home_vector_does_not():
    world = _nest_world()
    without = profile_automata("odometry", "no-reverse-route")
    with_route, without_route = [], []
    for seed in range(1, 7):
        options = odometry_options(seed=seed, ticks=4000, passes=2, record=False)
        with_route.append(simulate(world, options).outcome)
        without_route.append(simulate(world, options, automata=without).outcome)
    # with the reverse route every round trip of every run ends on the base ...
    assert all(o.not_returned == 0 and o.returned >= 1 for o in with_route)
    # ... without it, runs end with the animat still looking for its nest
    assert sum(o.not_returned > 0 for o in without_route) >= 2
    assert sum(o.returned for o in without_route) < sum(o.returned for o in with_route)
