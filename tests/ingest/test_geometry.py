"""Heading conventions and marker geometry against hand-worked values."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from routetools.ingest.camera import CameraModel, load_camera_file, pinhole_camera
from routetools.ingest.detect import marker_geometry
from routetools.ingest.heading import (
    compass_to_enu_yaw_deg,
    enu_yaw_to_compass_deg,
    interpolate_angles_deg,
    magnetic_compass_deg,
    quaternion_yaw_enu_deg,
    yaw_quaternion,
)


@pytest.mark.parametrize(
    ("yaw_enu", "compass"), [(0, 90), (90, 0), (180, 270), (-90, 180), (45, 45), (135, 315)]
)
def test_enu_yaw_vs_compass(yaw_enu, compass):
    assert enu_yaw_to_compass_deg(yaw_enu) == pytest.approx(compass)
    assert enu_yaw_to_compass_deg(compass_to_enu_yaw_deg(compass)) == pytest.approx(compass)


def test_quaternions():
    # a yaw of +90 deg (facing north in ENU) is q = (0, 0, sin 45, cos 45)
    s = math.sqrt(0.5)
    assert quaternion_yaw_enu_deg(0, 0, s, s) == pytest.approx(90)
    assert enu_yaw_to_compass_deg(quaternion_yaw_enu_deg(*yaw_quaternion(-30.0))) == pytest.approx(
        120
    )


def test_magnetometer_heading():
    # facing north the field points forward; facing east, north is on the left (+y)
    assert magnetic_compass_deg(1.0, 0.0) == pytest.approx(0)
    assert magnetic_compass_deg(0.0, 1.0) == pytest.approx(90)
    assert magnetic_compass_deg(-1.0, 0.0) == pytest.approx(180)


def test_angle_interpolation_wraps_and_holds():
    t = np.array([0, 100, 200])
    deg = np.array([350.0, 10.0, 20.0])
    out = interpolate_angles_deg(t, deg, np.array([-1, 50, 150, 250, 400]), hold_ns=100)
    assert np.isnan(out[0])
    assert out[1] == pytest.approx(0.0) or out[1] == pytest.approx(360.0)
    assert out[2] == pytest.approx(15.0)
    assert out[3] == pytest.approx(20.0)  # held
    assert np.isnan(out[4])  # held too long


def _project(camera: CameraModel, centre, right, size):
    up = np.array([0.0, -1.0, 0.0])  # camera y points down
    h = size / 2
    c = np.asarray(centre, dtype=float)
    r = np.asarray(right, dtype=float)
    pts = np.array([c - r * h + up * h, c + r * h + up * h, c + r * h - up * h, c - r * h - up * h])
    img, _ = cv2.projectPoints(pts, np.zeros(3), np.zeros(3), camera.matrix, camera.dist)
    return img.reshape(4, 2), pts


@pytest.mark.parametrize("bearing_deg", [-40.0, -10.0, 0.0, 25.0])
def test_marker_geometry_with_distortion(bearing_deg):
    camera = CameraModel(
        640, 480, (450.0, 0, 318.0, 0, 455.0, 242.0, 0, 0, 1), (0.12, -0.25, 0.001, -0.0005, 0.05)
    )
    d, size = 2.0, 0.3
    b = math.radians(bearing_deg)
    centre = [d * math.sin(b), 0.05, d * math.cos(b)]
    # a billboard facing the camera: its right axis is perpendicular to the line of sight
    right = [math.cos(b), 0.0, -math.sin(b)]
    corners, _ = _project(camera, centre, right, size)
    geo = marker_geometry(corners, camera, size)
    assert geo is not None
    left_dir, left_dist, c_dir, c_dist, right_dir, right_dist = geo
    half = math.degrees(math.atan(size / 2 / d))
    assert c_dir == pytest.approx(bearing_deg, abs=1e-3)
    assert c_dist == pytest.approx(d, rel=1e-4)
    assert left_dir == pytest.approx(bearing_deg - half, abs=1e-3)
    assert right_dir == pytest.approx(bearing_deg + half, abs=1e-3)
    assert left_dist == pytest.approx(math.hypot(d, size / 2), rel=1e-4)
    assert right_dist == pytest.approx(math.hypot(d, size / 2), rel=1e-4)


def test_pinhole_camera():
    cam = pinhole_camera(640, 480, 120.0)
    assert cam.k[0] == pytest.approx(320 / math.tan(math.radians(60)))
    assert cam.hfov_deg == pytest.approx(120.0)


def test_camera_files(tmp_path, realdata):
    ros = tmp_path / "cam.yaml"
    ros.write_text(
        "image_width: 320\nimage_height: 240\ncamera_name: c\n"
        "camera_matrix: {rows: 3, cols: 3, data: [200, 0, 160, 0, 201, 120, 0, 0, 1]}\n"
        "distortion_model: plumb_bob\n"
        "distortion_coefficients: {rows: 1, cols: 5, data: [0.1, -0.2, 0, 0, 0]}\n",
        encoding="utf-8",
    )
    cam = load_camera_file(ros)
    assert (cam.width_px, cam.height_px, cam.k[0], cam.k[4], cam.d[:2]) == (
        320,
        240,
        200.0,
        201.0,
        (0.1, -0.2),
    )
    cv = load_camera_file(realdata / "opencv_contrib_aruco" / "tutorial_camera_charuco.yml")
    assert cv.k[0] == pytest.approx(452.51072219637672)
    assert cv.k[5] == pytest.approx(277.75155919135995)
    assert len(cv.d) == 5 and (cv.width_px, cv.height_px) == (640, 480)
