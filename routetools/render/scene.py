"""Pure camera geometry of a rendered frame: where each landmark's marker billboard appears.

World: cells, origin bottom-left, +y north; metres = cells * cell_m (ENU: x east, y north).
The animat's heading ``yaw_deg`` is clockwise from north and is the camera's optical axis; the
camera is level at ``camera_height_m``, and each marker is a square billboard of side
``marker_size_m`` (plus a white quiet zone) centred on its landmark's centre at camera height,
facing the camera (its plane is perpendicular to the line of sight). The resource and the
base carry one too (their goal marker ids), centred on their centres. Camera coordinates
follow OpenCV: x right, y down, z forward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from routetools.errors import SimError
from routetools.model.world import World, WorldLandmark


@dataclass(frozen=True, slots=True)
class MarkerView:
    """One landmark's billboard seen from one pose.

    Attributes:
        landmark_index: position of the landmark in the world's list (-1 for a goal).
        marker_id: the ArUco id drawn.
        depth_m: distance of the centre along the optical axis.
        center_dir_deg, center_dist_cells: true bearing (clockwise from the heading) and
            planar distance of the landmark centre.
        quad_px: the quiet-zone square's corners in pixels (TL, TR, BR, BL), shape (4, 2).
        marker_px: the black marker square's corners in pixels, shape (4, 2).
        width_px: horizontal extent of the black square in pixels.
        inside: the whole quiet zone is in the image.
    """

    landmark_index: int
    marker_id: int
    depth_m: float
    center_dir_deg: float
    center_dist_cells: float
    quad_px: np.ndarray
    marker_px: np.ndarray
    width_px: float
    inside: bool
    kind: str = "landmark"
    """``landmark``, ``resource`` or ``base``."""


def landmark_marker_id(landmark: WorldLandmark, dictionary_size: int) -> int | None:
    """The ArUco id of a landmark: its id when that is an integer the dictionary has."""
    value = landmark.id
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        ident = value
    elif isinstance(value, str) and value.strip().isdigit():
        ident = int(value.strip())
    else:
        return None
    return ident if 0 <= ident < dictionary_size else None


def billboards(
    world: World, dictionary_size: int, goal_marker_ids: dict[str, int] | None = None
) -> list[tuple[int, int, str, float, float]]:
    """What carries a marker: ``(landmark_index, marker_id, kind, x, y)`` for every landmark
    with a usable id, and for the resource / base when ``goal_marker_ids`` gives them an id.

    Raises:
        SimError: a goal id is not in the dictionary, or a landmark uses a goal's id.
    """
    out = []
    goals = goal_marker_ids or {}
    for kind, goal_id in goals.items():
        if not 0 <= goal_id < dictionary_size:
            raise SimError(
                f"the {kind} marker id {goal_id} is not in the dictionary "
                f"(ids 0..{dictionary_size - 1}); choose another --{kind}-id."
            )
    for index, landmark in enumerate(world.landmarks):
        marker_id = landmark_marker_id(landmark, dictionary_size)
        if marker_id is None:
            continue
        for kind, goal_id in goals.items():
            if goal_id == marker_id:
                raise SimError(
                    f"landmark {landmark.id!r} of the world has ArUco id {marker_id}, "
                    f"which marks the {kind}; give the {kind} another id (--{kind}-id) or "
                    "renumber the landmark."
                )
        out.append((index, marker_id, "landmark", landmark.disc.x, landmark.disc.y))
    discs = {"resource": world.resource, "base": world.base}
    for kind, marker_id in goals.items():
        disc = discs.get(kind)
        if disc is not None:
            out.append((-1, marker_id, kind, disc.x, disc.y))
    return out


def _square(centre: np.ndarray, right: np.ndarray, side: float) -> np.ndarray:
    """3D corners (TL, TR, BR, BL) of a vertical square; ``right`` horizontal unit vector."""
    up = np.array([0.0, 0.0, 1.0])
    h = side / 2
    return np.array(
        [
            centre - right * h + up * h,
            centre + right * h + up * h,
            centre + right * h - up * h,
            centre - right * h - up * h,
        ]
    )


def _corners(
    centre: np.ndarray,
    across: np.ndarray,
    eye: np.ndarray,
    axes: tuple[np.ndarray, np.ndarray],
    k: np.ndarray,
    marker_size_m: float,
    quiet_zone: float,
) -> dict[str, np.ndarray]:
    """The image corners of a billboard's square with its quiet zone (``quad``) and of its
    marker (``marker``), seen from ``eye`` with the camera's ``(right, forward)`` axes and
    intrinsics ``k``; none when a corner is not in front of the camera."""
    right, forward = axes
    fx, fy, cx, cy = k[0, 0], k[1, 1], k[0, 2], k[1, 2]
    corners: dict[str, np.ndarray] = {}
    for name, side in (
        ("quad", marker_size_m * (1 + 2 * quiet_zone)),
        ("marker", marker_size_m),
    ):
        pts = _square(centre, across, side) - eye
        cam_x = pts[:, :2] @ right
        cam_z = pts[:, :2] @ forward
        cam_y = -pts[:, 2]
        if (cam_z <= 0.05).any():
            return {}
        corners[name] = np.stack([fx * cam_x / cam_z + cx, fy * cam_y / cam_z + cy], axis=1)
    return corners


def marker_views(
    world: World,
    x_cells: float,
    y_cells: float,
    yaw_deg: float,
    *,
    cell_m: float,
    k: np.ndarray,
    width_px: int,
    height_px: int,
    marker_size_m: float,
    quiet_zone: float,
    camera_height_m: float,
    dictionary_size: int,
    max_range_cells: float | None,
    goal_marker_ids: dict[str, int] | None = None,
    carriers: list[tuple[int, int, str, float, float]] | None = None,
) -> list[MarkerView]:
    """The billboards in front of the camera, farthest first (the order to paint them).

    ``goal_marker_ids`` maps ``resource`` / ``base`` to the id drawn on them (absent = none);
    ``carriers`` (from :func:`billboards`) saves working them out again for every frame.
    """
    if carriers is None:
        carriers = billboards(world, dictionary_size, goal_marker_ids)
    heading = math.radians(yaw_deg)
    forward = np.array([math.sin(heading), math.cos(heading)])
    right = np.array([math.cos(heading), -math.sin(heading)])
    eye = np.array([x_cells * cell_m, y_cells * cell_m, camera_height_m])
    views = []
    for index, marker_id, kind, x_lm, y_lm in carriers:
        centre = np.array([x_lm * cell_m, y_lm * cell_m, camera_height_m])
        rel = centre[:2] - eye[:2]
        dist_m = float(np.hypot(*rel))
        if dist_m < 1e-9:
            continue
        if max_range_cells is not None and dist_m / cell_m > max_range_cells:
            continue
        sight = rel / dist_m
        across = np.array([sight[1], -sight[0], 0.0])
        corners = _corners(centre, across, eye, (right, forward), k, marker_size_m, quiet_zone)
        if not corners:
            continue
        depth = float(rel @ forward)
        bearing = math.degrees(math.atan2(float(rel @ right), depth))
        quad = corners["quad"]
        inside = bool(
            (quad[:, 0] >= 0).all()
            and (quad[:, 0] <= width_px - 1).all()
            and (quad[:, 1] >= 0).all()
            and (quad[:, 1] <= height_px - 1).all()
        )
        marker = corners["marker"]
        views.append(
            MarkerView(
                index,
                marker_id,
                depth,
                bearing,
                dist_m / cell_m,
                quad,
                marker,
                float(marker[:, 0].max() - marker[:, 0].min()),
                inside,
                kind,
            )
        )
    views.sort(key=lambda v: -v.depth_m)
    return views


def occluded(views: list[MarkerView]) -> set[int]:
    """Indices (into ``views``) of billboards whose marker square is overlapped by a nearer
    billboard's quiet zone (painted later), by bounding boxes."""
    hidden = set()
    for i, far in enumerate(views):
        fx0, fx1 = far.marker_px[:, 0].min(), far.marker_px[:, 0].max()
        fy0, fy1 = far.marker_px[:, 1].min(), far.marker_px[:, 1].max()
        for near in views[i + 1 :]:
            nx0, nx1 = near.quad_px[:, 0].min(), near.quad_px[:, 0].max()
            ny0, ny1 = near.quad_px[:, 1].min(), near.quad_px[:, 1].max()
            if nx0 < fx1 and fx0 < nx1 and ny0 < fy1 and fy0 < ny1:
                hidden.add(i)
                break
    return hidden
