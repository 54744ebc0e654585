"""The world the animat lives in: its field, objects and body (pure records, no I/O).

Coordinates are in cells, origin at the bottom-left corner, ``+y`` is north; every object
is a disc. On disk a world is a ``routetools.world`` YAML document, read and written by
:mod:`routetools.io.worldfile`; a simulated run's ``meta.json`` holds the same document
with every default filled in (:func:`routetools.io.worldfile.run_world` reads it back).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from routetools.model.route import ObjectId


@dataclass(frozen=True, slots=True)
class AnimatConfig:
    """The animat's body and sensors (defaults follow the paper; units in the names).

    The cell is the robot's characteristic length, so the body radius is 1 cell. The
    locator's 120 degree sector matches the robots' camera; its 60 cell range is 30% of
    the 200 cell field (the paper gives no number; this keeps a few landmarks in view).

    Path integration is imperfect, as an ant's or a wheeled robot's is: the odometer has a
    scale error drawn once per run (``odometry_bias``) and noise drawn every tick
    (``odometry_noise``), and the direction it integrates in is off from the compass by a
    slowly wandering error (an Ornstein-Uhlenbeck process with standard deviation
    ``odometry_drift_deg`` and correlation time ``odometry_drift_ticks``).
    """

    fov_deg: float = 120.0
    range_cells: float = 60.0
    speed_cells_per_tick: float = 0.5
    turn_deg_per_tick: float = 1.5
    radius_cells: float = 1.0
    compass_noise_deg: float = 2.0
    bearing_noise_deg: float = 0.5
    distance_noise: float = 0.02
    odometry_noise: float = 0.02
    odometry_bias: float = 0.05
    odometry_drift_deg: float = 3.0
    odometry_drift_ticks: float = 500.0


@dataclass(frozen=True, slots=True)
class Disc:
    """A round object on the field."""

    x: float
    y: float
    radius_cells: float


@dataclass(frozen=True, slots=True)
class WorldLandmark:
    """A recognisable object; ids need not be unique."""

    id: ObjectId
    disc: Disc


@dataclass(frozen=True, slots=True)
class World:
    """A validated world."""

    name: str
    width_cells: float
    height_cells: float
    base: Disc
    resource: Disc
    landmarks: tuple[WorldLandmark, ...]
    obstacles: tuple[Disc, ...] = ()
    animat: AnimatConfig = field(default_factory=AnimatConfig)
