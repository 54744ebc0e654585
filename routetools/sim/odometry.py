"""The animat's odometer: what path integration gets to integrate, with its errors.

A real animat's path integration drifts: an ant's step counter and a robot's wheel
encoders misjudge distance by a few percent, and the direction integrated in is off by an
error that wanders slowly. The odometer reports, for each tick, the distance moved and
the direction of the movement as the animat believes them:

- distance = true distance x ``scale`` x (1 + e), with ``scale`` = 1 + N(0, ``bias``) drawn
  once per run (kept >= 0.5) and e ~ N(0, ``noise``) drawn every tick;
- direction = the compass reading + the commanded turn + ``drift``, where ``drift`` is an
  Ornstein-Uhlenbeck process: stationary standard deviation ``drift_deg``, correlation time
  ``drift_ticks`` (it starts from its stationary distribution).
"""

from __future__ import annotations

import math

import numpy as np

from routetools.model.world import AnimatConfig


class Odometer:
    """Odometry errors of one run, drawn from the run's generator."""

    __slots__ = ("_keep", "_rng", "_step", "drift_deg", "noise", "scale")

    def __init__(self, animat: AnimatConfig, rng: np.random.Generator) -> None:
        self._rng = rng
        self.noise = animat.odometry_noise
        self.scale = max(0.5, 1.0 + float(rng.normal(0.0, animat.odometry_bias)))
        self._keep = math.exp(-1.0 / animat.odometry_drift_ticks)
        self._step = animat.odometry_drift_deg * math.sqrt(1.0 - self._keep * self._keep)
        self.drift_deg = float(rng.normal(0.0, animat.odometry_drift_deg))

    def read(self, moved_cells: float, heading_deg: float) -> tuple[float, float]:
        """One tick: ``(distance, direction)`` as reported for a true movement."""
        distance = moved_cells * self.scale * (1.0 + float(self._rng.normal(0.0, self.noise)))
        self.drift_deg = self._keep * self.drift_deg + self._step * float(self._rng.normal())
        return distance, (heading_deg + self.drift_deg) % 360.0
