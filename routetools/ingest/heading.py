"""Heading conventions and interpolation.

ROS uses ENU (REP 103): x east, y north, z up; a yaw is counter-clockwise from east. Routes
use the compass: clockwise from north, in [0, 360). The conversion is its own inverse::

    compass_deg = (90 - yaw_enu_deg) mod 360        yaw_enu_deg = 90 - compass_deg

A ``sensor_msgs/MagneticField`` in the body frame (x forward, y left) gives
``compass_deg = atan2(m_y, m_x)`` (magnetic north, no declination or tilt correction).
A ``std_msgs/Float32``/``Float64`` heading topic is taken as compass degrees already.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import NDArray


def quaternion_yaw_enu_deg(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rotation about z, counter-clockwise from the x axis) of a quaternion, degrees."""
    return math.degrees(math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))


def enu_yaw_to_compass_deg(yaw_enu_deg: float) -> float:
    """ENU yaw (CCW from east) to compass heading (CW from north), in [0, 360)."""
    return (90.0 - yaw_enu_deg) % 360.0


def compass_to_enu_yaw_deg(compass_deg: float) -> float:
    """Compass heading (CW from north) to ENU yaw (CCW from east), in (-180, 180]."""
    yaw = (90.0 - compass_deg) % 360.0
    return yaw - 360.0 if yaw > 180.0 else yaw


def yaw_quaternion(yaw_enu_deg: float) -> tuple[float, float, float, float]:
    """The quaternion ``(x, y, z, w)`` of a pure yaw rotation."""
    half = math.radians(yaw_enu_deg) / 2
    return (0.0, 0.0, math.sin(half), math.cos(half))


def magnetic_compass_deg(mx: float, my: float) -> float:
    """Compass heading from a body-frame magnetic field (x forward, y left)."""
    return math.degrees(math.atan2(my, mx)) % 360.0


def interpolate_angles_deg(
    sample_t_ns: np.ndarray, sample_deg: np.ndarray, query_t_ns: np.ndarray, hold_ns: int
) -> np.ndarray:
    """Angles at ``query_t_ns``: interpolated on the circle between samples, the latest sample
    held for ``hold_ns`` after the last one, NaN before the first sample or without samples."""
    query = np.asarray(query_t_ns, dtype=np.int64)
    if len(sample_t_ns) == 0:
        return np.full(query.shape, np.nan)
    order = np.argsort(sample_t_ns, kind="stable")
    t = np.asarray(sample_t_ns, dtype=np.int64)[order]
    a = np.unwrap(np.radians(np.asarray(sample_deg, dtype=np.float64)[order]))
    tf = (t - t[0]).astype(np.float64)
    qf = (query - t[0]).astype(np.float64)
    out = np.degrees(np.interp(qf, tf, a, left=np.nan, right=np.nan))
    late = (query > t[-1]) & (query - t[-1] <= hold_ns)
    out[late] = math.degrees(a[-1])
    return np.where(np.isnan(out), np.nan, np.mod(out, 360.0))


def interpolate_values(
    sample_t_ns: np.ndarray, values: np.ndarray, query_t_ns: np.ndarray, hold_ns: int
) -> NDArray[np.float64]:
    """Linear interpolation of plain values with the same rules as the angles."""
    query = np.asarray(query_t_ns, dtype=np.int64)
    if len(sample_t_ns) == 0:
        return np.full(query.shape, np.nan)
    order = np.argsort(sample_t_ns, kind="stable")
    t = np.asarray(sample_t_ns, dtype=np.int64)[order]
    v = np.asarray(values, dtype=np.float64)[order]
    tf = (t - t[0]).astype(np.float64)
    out: NDArray[np.float64] = np.interp(
        (query - t[0]).astype(np.float64), tf, v, left=np.nan, right=np.nan
    )
    late = (query > t[-1]) & (query - t[-1] <= hold_ns)
    out[late] = v[-1]
    return out
