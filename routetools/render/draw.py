"""Drawing camera frames: sky and a checker floor, and one warped ArUco billboard per marker."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from routetools.render.scene import MarkerView

if TYPE_CHECKING:
    import cv2

SKY_GRAY = 190
FLOOR_GRAY = 110


class MarkerAtlas:
    """ArUco marker images with their white quiet zone, at power-of-two module sizes
    (a mip-map: the level nearest above the drawn size is warped, which avoids aliasing)."""

    def __init__(self, dictionary: cv2.aruco.Dictionary, quiet_zone: float) -> None:
        self._dictionary = dictionary
        self._quiet = quiet_zone
        self._bits = int(dictionary.markerSize) + 2
        self._cache: dict[tuple[int, int], np.ndarray] = {}

    def image(self, marker_id: int, side_px: float) -> np.ndarray:
        """The padded marker image for a billboard whose black square is ``side_px`` wide."""
        import cv2

        module = 1
        while module * self._bits < side_px and module < 64:
            module *= 2
        key = (marker_id, module)
        if key not in self._cache:
            side = module * self._bits
            marker = cv2.aruco.generateImageMarker(self._dictionary, marker_id, side, borderBits=1)
            pad = max(1, round(side * self._quiet))
            self._cache[key] = cv2.copyMakeBorder(
                marker, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=255
            )
        return self._cache[key]


def floor_background(
    width_px: int,
    height_px: int,
    k: np.ndarray,
    eye_m: tuple[float, float, float],
    yaw_deg: float,
    tile_m: float = 0.5,
) -> np.ndarray:
    """Sky, and a floor of ``tile_m`` checker tiles seen in perspective from ``eye_m``.

    The tiles give the detector what a lab floor gives it (edges and quadrilateral
    candidates that are not markers); their contrast fades with distance, which keeps the
    far floor free of aliasing patterns.
    """
    fx, fy, cx, cy = k[0, 0], k[1, 1], k[0, 2], k[1, 2]
    image = np.full((height_px, width_px), SKY_GRAY, dtype=np.uint8)
    first = max(0, math.floor(cy) + 1)
    if first >= height_px:
        return image
    v = np.arange(first, height_px, dtype=np.float64)[:, None] - cy
    u = np.arange(width_px, dtype=np.float64)[None, :] - cx
    depth = eye_m[2] * fy / v  # metres ahead along the optical axis, per row
    lateral = depth * u / fx  # metres to the right
    h = math.radians(yaw_deg)
    east = eye_m[0] + depth * math.sin(h) + lateral * math.cos(h)
    north = eye_m[1] + depth * math.cos(h) - lateral * math.sin(h)
    checker = (np.floor(east / tile_m) + np.floor(north / tile_m)) % 2
    contrast = 18.0 * np.clip(1.0 - depth / 6.0, 0.0, 1.0)
    image[first:] = np.clip(FLOOR_GRAY + contrast * (2 * checker - 1), 0, 255).astype(np.uint8)
    return image


def draw_frame(views: list[MarkerView], atlas: MarkerAtlas, frame: np.ndarray) -> np.ndarray:
    """Paint the billboards (farthest first) onto ``frame`` (a mono8 background, modified)."""
    import cv2

    height_px, width_px = frame.shape
    for view in views:
        quad = view.quad_px.astype(np.float32)
        x0 = max(0, math.floor(quad[:, 0].min()))
        x1 = min(width_px, math.ceil(quad[:, 0].max()) + 1)
        y0 = max(0, math.floor(quad[:, 1].min()))
        y1 = min(height_px, math.ceil(quad[:, 1].max()) + 1)
        if x1 <= x0 or y1 <= y0:
            continue
        source = atlas.image(view.marker_id, max(view.width_px, 1.0))
        n = source.shape[0]
        # Pixel centres are at integer coordinates: the image's outer corners are at -0.5.
        src = np.array([[0, 0], [n, 0], [n, n], [0, n]], dtype=np.float32) - 0.5
        dst = quad - np.array([x0, y0], dtype=np.float32)
        homography = cv2.getPerspectiveTransform(src, dst)
        size = (x1 - x0, y1 - y0)
        warped = cv2.warpPerspective(
            source,
            homography,
            size,
            flags=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=0,
        )
        mask = cv2.warpPerspective(
            np.full_like(source, 255),
            homography,
            size,
            flags=cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_CONSTANT,
            borderValue=0,
        )
        roi = frame[y0:y1, x0:x1]
        alpha = mask.astype(np.float32) / 255.0
        roi[:] = (warped * alpha + roi * (1.0 - alpha) + 0.5).astype(np.uint8)
    return frame
