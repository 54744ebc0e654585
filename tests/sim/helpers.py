"""Small worlds built in code for the simulator tests."""

from __future__ import annotations

from routetools.sim.world import AnimatConfig, Disc, World, WorldLandmark


def make_world(
    landmarks=(),
    obstacles=(),
    base=(100.0, 20.0),
    resource=(100.0, 180.0),
    name="test",
    animat=None,
) -> World:
    """A 200 x 200 world from (id, x, y, r) landmarks and (x, y, r) obstacles."""
    return World(
        name=name,
        width_cells=200.0,
        height_cells=200.0,
        base=Disc(base[0], base[1], 3.0),
        resource=Disc(resource[0], resource[1], 2.0),
        landmarks=tuple(WorldLandmark(i, Disc(x, y, r)) for i, x, y, r in landmarks),
        obstacles=tuple(Disc(x, y, r) for x, y, r in obstacles),
        animat=animat or AnimatConfig(),
    )


STRAIGHT = dict(
    landmarks=[(1, 106, 50, 3), (2, 94, 80, 3), (3, 106, 110, 3), (4, 94, 140, 3)],
)
