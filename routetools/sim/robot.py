"""The robot's own errors: how the body moves, what the compass reads, what the camera sees.

The animat knows only its nominal speed and turn rate; the body it drives is a small
differential-drive robot (the paper's YARP-132/133) whose errors are drawn from the run's
seed. :class:`RobotErrors` holds the size of each error at noise scale 1 (the default
model; ``docs/sim.md`` gives each figure's source), and ``noise_scale`` K multiplies every
one of them: K = 0 is the ideal animat of before (bit for bit: nothing here is drawn from
the run's main generator, and nothing is applied), K = 2 doubles every error.

- **Motion**: the distance moved is the commanded step x a per-run scale (1 + N(0, K
  ``speed_scale_sd``)) x per-tick noise (1 + N(0, K ``speed_noise_sd``)); the turn made is
  the commanded turn x a per-run gain (1 + N(0, K ``turn_gain_sd``)); a move blocked by an
  obstacle or a wall slips the body round by N(0, K ``slip_deg``) degrees.
- **Compass** (a gyro integrated from the start of the run, corrected by a magnetometer):
  reading = true yaw + the world's per-tick noise (``compass_noise_deg``, as before) + a
  per-run bias N(0, K ``compass_bias_deg``) + the gyro's drift, a random walk with steps
  N(0, K ``compass_walk_deg``) a tick, + a heading-dependent error of the magnetometer
  (hard iron: ``A1 sin(yaw + phi1)``, soft iron: ``A2 sin(2 yaw + phi2)``, with
  ``A1 ~ |N(0, K compass_iron_deg)|``, ``A2 ~ |N(0, K compass_soft_iron_deg)|`` and
  uniform phases, per run).
- **Camera**: each object in the locator's sector is detected with probability
  ``1 - min(1, K (1 - p))``, where ``p`` is the product of a logistic curve in the marker's
  side in pixels (50% at ``marker_px50``, spread ``marker_px_spread``) and a fall-off
  towards the edge of the view (``edge_miss`` lost at the edge, none within
  ``edge_start`` of the half-view); a detected landmark marker is read as another id of the
  dictionary with probability K ``wrong_id_rate``; the centre bearing gets the corner
  noise ``corner_noise_px`` turned into degrees and the distance a relative error of
  ``sqrt(2) corner_noise_px / side_px`` (distance from marker size: it grows with
  distance). A landmark's marker covers its diameter, and so does the resource's; the
  base, a patch of floor, carries a marker of ``base_marker_m`` metres, so it is seen from
  near only (half the time at about 18 cells with the defaults, where its marker is
  ``marker_px50`` pixels wide).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from routetools.errors import SimError
from routetools.model.world import AnimatConfig
from routetools.sim.geometry import EMPTY_SEEN, DiscKind, Field, Seen, wrap_dir

if TYPE_CHECKING:
    from numpy.typing import NDArray

ERROR_STREAM = 0x0E77
"""Second word of the seed of the errors' own generator: ``[seed, ERROR_STREAM]``."""

DISPLACE_STREAM = 0xD15
"""Second word of the seed of the displacements' generator: ``[seed, DISPLACE_STREAM]``."""


@dataclass(frozen=True, slots=True)
class RobotErrors:
    """Size of each error of the robot at noise scale 1 (see the module's doc and
    ``docs/sim.md`` for the sources)."""

    speed_scale_sd: float = 0.03
    """Per-run scale error of the distance moved (fraction of the nominal speed)."""
    speed_noise_sd: float = 0.05
    """Per-tick noise of the distance moved (fraction of the step)."""
    turn_gain_sd: float = 0.03
    """Per-run error of the turn rate (fraction of the commanded turn)."""
    slip_deg: float = 5.0
    """Standard deviation of the body's slip round on a blocked move (degrees)."""
    compass_bias_deg: float = 2.0
    """Per-run bias of the compass (standard deviation, degrees)."""
    compass_walk_deg: float = 0.02
    """The gyro's drift: standard deviation of the random walk's step a tick (degrees)."""
    compass_iron_deg: float = 4.0
    """Hard-iron (once per turn) heading-dependent error: standard deviation of its
    amplitude (degrees)."""
    compass_soft_iron_deg: float = 2.0
    """Soft-iron (twice per turn) heading-dependent error: standard deviation of its
    amplitude (degrees)."""
    image_width_px: float = 640.0
    """Width of the camera image; with the animat's field of view it gives the focal
    length ``(width / 2) / tan(fov / 2)``."""
    marker_px50: float = 15.0
    """Side of a marker in pixels at which half the detections succeed."""
    marker_px_spread: float = 2.0
    """Spread of the logistic detection curve (pixels)."""
    edge_start: float = 0.7
    """Share of the half-view within which the edge does not cost detections."""
    edge_miss: float = 0.3
    """Share of detections lost at the very edge of the view (linear from ``edge_start``)."""
    wrong_id_rate: float = 0.001
    """Probability that a detected landmark marker is read as another id."""
    dictionary_ids: int = 50
    """Ids of the marker dictionary (DICT_4X4_50: 0-49); a wrong id is one of them."""
    corner_noise_px: float = 0.5
    """Standard deviation of a marker corner's position in the image (pixels)."""
    base_marker_m: float = 0.15
    """Side of the marker on the base (metres): the base is a patch of floor with a marker
    of the size the camera estimate of ``docs/sim.md`` takes."""
    resource_marker_m: float | None = None
    """Side of the marker on the resource (metres); ``None``: its diameter, as a
    landmark's (the resource is an object standing on the field)."""

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if value is None and name == "resource_marker_m":
                continue
            if not isinstance(value, int | float) or isinstance(value, bool) or value < 0:
                raise SimError(
                    f"robot error {name} must be a number >= 0, got {value!r}.", parameter=name
                )
        for name in ("image_width_px", "marker_px_spread", "base_marker_m", "dictionary_ids"):
            if getattr(self, name) <= 0:
                raise SimError(f"robot error {name} must be > 0.", parameter=name)
        if self.edge_start > 1 or self.edge_miss > 1 or self.wrong_id_rate > 1:
            raise SimError(
                "robot errors edge_start, edge_miss and wrong_id_rate must be at most 1.",
                parameter="edge_start",
            )

    def focal_px(self, fov_deg: float) -> float:
        """The camera's focal length in pixels for a horizontal field of view ``fov_deg``."""
        return (self.image_width_px / 2.0) / math.tan(math.radians(min(fov_deg, 179.0)) / 2.0)

    def detection_probability(self, side_px: np.ndarray | float) -> NDArray[np.float64]:
        """The chance (at noise scale 1, in the centre of the view) that a marker whose side
        spans ``side_px`` pixels is detected."""
        side = np.asarray(side_px, dtype=np.float64)
        return 1.0 / (1.0 + np.exp(-(side - self.marker_px50) / self.marker_px_spread))

    def edge_factor(self, bearing_deg: np.ndarray, half_fov_deg: float) -> NDArray[np.float64]:
        """The share of detections kept at ``bearing_deg`` (noise scale 1)."""
        where = np.abs(np.asarray(bearing_deg, dtype=np.float64)) / max(half_fov_deg, 1e-9)
        beyond = np.clip((where - self.edge_start) / max(1.0 - self.edge_start, 1e-9), 0.0, 1.0)
        return 1.0 - self.edge_miss * beyond

    def half_range_cells(self, marker_m: float, fov_deg: float, cell_m: float) -> float:
        """Distance (cells) at which a marker of side ``marker_m`` spans ``marker_px50``
        pixels: where it is seen half the time, in the centre of the view."""
        return self.focal_px(fov_deg) * marker_m / (self.marker_px50 * cell_m)


class Robot:
    """One run's body and sensors with their errors (drawn once per run, then per tick),
    from generators of their own, so that the run's main generator is untouched."""

    __slots__ = (
        "bias_deg",
        "errors",
        "focal_px",
        "half_fov_deg",
        "iron",
        "k",
        "marker_m",
        "rng",
        "speed_scale",
        "turn_gain",
        "walk_deg",
    )

    def __init__(
        self,
        errors: RobotErrors,
        noise_scale: float,
        animat: AnimatConfig,
        field_: Field,
        cell_m: float,
        seed: int,
    ) -> None:
        self.errors = errors
        self.k = noise_scale
        rng = np.random.default_rng([seed, ERROR_STREAM])
        k = noise_scale
        # per-run draws, always in this order
        self.speed_scale = max(0.5, 1.0 + k * errors.speed_scale_sd * float(rng.normal()))
        self.turn_gain = max(0.5, 1.0 + k * errors.turn_gain_sd * float(rng.normal()))
        self.bias_deg = k * errors.compass_bias_deg * float(rng.normal())
        a1 = abs(k * errors.compass_iron_deg * float(rng.normal()))
        a2 = abs(k * errors.compass_soft_iron_deg * float(rng.normal()))
        p1, p2 = (float(v) for v in rng.uniform(0.0, 2.0 * math.pi, size=2))
        self.iron = (a1, p1, a2, p2)
        self.walk_deg = 0.0
        self.rng = rng
        self.focal_px = errors.focal_px(animat.fov_deg)
        self.half_fov_deg = animat.fov_deg / 2.0
        # marker side of every disc of the field (metres): a landmark's covers its diameter
        marker = 2.0 * field_.r * cell_m
        marker[field_.kinds == DiscKind.BASE] = errors.base_marker_m
        if errors.resource_marker_m is not None:
            marker[field_.kinds == DiscKind.RESOURCE] = errors.resource_marker_m
        self.marker_m = marker

    # -- motion ----------------------------------------------------------------------------
    def step_cells(self, commanded_cells: float) -> float:
        """The distance the body moves for a commanded step."""
        if commanded_cells <= 0:
            return 0.0
        noise = self.k * self.errors.speed_noise_sd * float(self.rng.normal())
        return max(0.0, commanded_cells * self.speed_scale * (1.0 + noise))

    def turn_deg(self, commanded_deg: float) -> float:
        """The turn the body makes for a commanded turn."""
        return commanded_deg * self.turn_gain

    def slip_deg(self) -> float:
        """How far a blocked move turns the body round (degrees)."""
        return self.k * self.errors.slip_deg * float(self.rng.normal())

    # -- compass ---------------------------------------------------------------------------
    def compass_error_deg(self, yaw_deg: float) -> float:
        """This tick's compass error at true yaw ``yaw_deg`` (the drift walks on a step)."""
        self.walk_deg += self.k * self.errors.compass_walk_deg * float(self.rng.normal())
        a1, p1, a2, p2 = self.iron
        yaw = math.radians(yaw_deg)
        return self.bias_deg + self.walk_deg + a1 * math.sin(yaw + p1) + a2 * math.sin(2 * yaw + p2)

    # -- camera ----------------------------------------------------------------------------
    def detect(self, seen: Seen, field_: Field, cell_m: float) -> Seen:
        """What the camera reports of what the locator's geometry would show: misses,
        wrong ids and the pixel noise of bearings and distances."""
        n = len(seen)
        if n == 0:
            return seen
        e = self.errors
        index = seen.index.astype(int)
        side_px = self.focal_px * self.marker_m[index] / np.maximum(seen.center_dist * cell_m, 1e-9)
        p = e.detection_probability(side_px) * e.edge_factor(seen.center_dir, self.half_fov_deg)
        miss = np.minimum(1.0, self.k * (1.0 - p))
        draws = self.rng.random(size=(3, n))
        keep = draws[0] >= miss
        bearing_sd = self.k * math.degrees(e.corner_noise_px / self.focal_px)
        dist_sd = self.k * math.sqrt(2.0) * e.corner_noise_px / np.maximum(side_px, 1e-9)
        shift = bearing_sd * self.rng.normal(size=n)
        scale = 1.0 + dist_sd * self.rng.normal(size=n)
        wrong = (draws[1] < self.k * e.wrong_id_rate) & (field_.kinds[index] == DiscKind.LANDMARK)
        if not keep.any():
            return EMPTY_SEEN
        ids = seen.ids
        misread = np.flatnonzero(wrong & keep)
        if misread.size:  # the ids are listed only when one of them is read wrong
            read = [seen.id_of(k, field_) for k in range(n)]
            for k in misread:
                true = read[k]
                if isinstance(true, int):  # only a marker id has neighbours in the dictionary
                    other = int(draws[2, k] * (e.dictionary_ids - 1))
                    read[k] = other if other < true else other + 1
            ids = tuple(read)
        moved = replace(
            seen,
            center_dir=wrap_dir(seen.center_dir + shift),
            left_dir=wrap_dir(seen.left_dir + shift),
            right_dir=wrap_dir(seen.right_dir + shift),
            center_dist=seen.center_dist * scale,
            left_dist=seen.left_dist * scale,
            right_dist=seen.right_dist * scale,
            ids=ids,
        )
        return moved.subset(keep)


def displaced(
    field_: Field, x: float, y: float, distance_cells: float, rng: np.random.Generator
) -> tuple[float, float]:
    """Where the animat is carried: ``distance_cells`` from (x, y) in a random direction,
    the first of 36 directions (from the drawn one on, clockwise in 10 degree steps) that
    lands the body clear of every solid disc and inside the field; nearer (in tenths) when
    none does; (x, y) itself when nowhere is clear."""
    start = float(rng.uniform(0.0, 360.0))
    for tenth in range(10, 0, -1):
        reach = distance_cells * tenth / 10.0
        for step in range(36):
            rad = math.radians(start + 10.0 * step)
            nx, ny = x + reach * math.sin(rad), y + reach * math.cos(rad)
            if not field_.collides(nx, ny):
                return nx, ny
    return x, y
