"""The odometer's errors: exact when switched off, a per-run scale, a wandering direction."""

from __future__ import annotations

import math

import numpy as np
import pytest

from routetools.model.world import AnimatConfig
from routetools.sim.odometry import Odometer

EXACT = AnimatConfig(odometry_noise=0.0, odometry_bias=0.0, odometry_drift_deg=0.0)


def test_without_errors_the_reading_is_the_movement():
    odometer = Odometer(EXACT, np.random.default_rng(1))
    for moved, heading in ((1.0, 0.0), (0.5, 359.0), (0.0, 90.0)):
        assert odometer.read(moved, heading) == pytest.approx((moved, heading))


def test_scale_error_is_drawn_once_per_run():
    animat = AnimatConfig(odometry_noise=0.0, odometry_bias=0.1, odometry_drift_deg=0.0)
    scales = []
    for seed in range(2000):
        odometer = Odometer(animat, np.random.default_rng(seed))
        readings = {round(odometer.read(1.0, 0.0)[0], 12) for _ in range(5)}
        assert len(readings) == 1  # the same scale every tick of the run
        scales.append(readings.pop())
    assert np.mean(scales) == pytest.approx(1.0, abs=0.01)
    assert np.std(scales) == pytest.approx(0.1, rel=0.1)


def test_direction_error_wanders_with_its_deviation_and_correlation_time():
    animat = AnimatConfig(
        odometry_noise=0.0, odometry_bias=0.0, odometry_drift_deg=4.0, odometry_drift_ticks=50.0
    )
    odometer = Odometer(animat, np.random.default_rng(7))
    drift = np.array([(odometer.read(1.0, 180.0)[1] - 180.0) for _ in range(200_000)])
    assert np.std(drift) == pytest.approx(4.0, rel=0.1)
    # an Ornstein-Uhlenbeck process: correlation exp(-lag / tau)
    lag = 50
    corr = np.corrcoef(drift[:-lag], drift[lag:])[0, 1]
    assert corr == pytest.approx(math.exp(-1.0), abs=0.05)
    # and from one tick to the next it moves little
    assert np.std(np.diff(drift)) < 4.0 * math.sqrt(2.0 / 50.0) * 1.1
