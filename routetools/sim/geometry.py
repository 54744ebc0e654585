"""Geometry of the field: the locator, collisions and the range finder, vectorised.

All discs of a world (landmarks, obstacles, base, resource) sit in flat numpy arrays. A
uniform grid of buckets holds, for each bucket, the indices of the discs that can matter to
an animat standing anywhere in it (within the locator's range, or within the collision
look-ahead), so the per-tick cost does not grow with the number of objects on the field.

Conventions: positions in cells (origin bottom-left, +y north); headings clockwise from
north in [0, 360); bearings relative to the heading, clockwise positive, in [-180, 180).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from routetools.model import ObjectId
from routetools.model.world import World

if TYPE_CHECKING:
    from numpy.typing import NDArray


class DiscKind(enum.IntEnum):
    """What a disc of the field is."""

    LANDMARK = 0
    RESOURCE = 1
    BASE = 2
    OBSTACLE = 3


KIND_NAMES = {DiscKind.LANDMARK: "landmark", DiscKind.RESOURCE: "resource", DiscKind.BASE: "base"}

BUCKET_CELLS = 10.0
"""Side of one culling bucket."""

LOOKAHEAD_CELLS = 12.0
"""How far ahead the range finder and the collision check look."""


def wrap_dir(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap bearings (degrees) into [-180, 180)."""
    return (values + 180.0) % 360.0 - 180.0


def azimuth_deg(dx: float, dy: float) -> float:
    """Compass direction of the vector (dx, dy), clockwise from north, in [0, 360)."""
    return math.degrees(math.atan2(dx, dy)) % 360.0


@dataclass(frozen=True, slots=True)
class Seen:
    """What the locator reports at one instant; arrays aligned, ordered left to right.

    ``index`` points into :attr:`Field.ids` / :attr:`Field.kinds`; bearings in degrees,
    distances in cells (centre = disc centre; left/right = tangent points).
    """

    index: np.ndarray
    center_dir: np.ndarray
    center_dist: np.ndarray
    left_dir: np.ndarray
    left_dist: np.ndarray
    right_dir: np.ndarray
    right_dist: np.ndarray
    ids: tuple[ObjectId, ...] | None = None
    """The ids as the camera read them, when they may differ from the discs' own
    (:class:`~routetools.sim.robot.Robot`'s wrong ids); ``None``: the discs' ids."""

    def __len__(self) -> int:
        return int(self.index.shape[0])

    def id_of(self, k: int, field_: Field) -> ObjectId:
        """The id reported for sighting ``k``."""
        return self.ids[k] if self.ids is not None else field_.ids[int(self.index[k])]

    def subset(self, keep: np.ndarray) -> Seen:
        """The sightings where ``keep`` (a boolean array) is true, in the same order."""
        return Seen(
            index=self.index[keep],
            center_dir=self.center_dir[keep],
            center_dist=self.center_dist[keep],
            left_dir=self.left_dir[keep],
            left_dist=self.left_dist[keep],
            right_dir=self.right_dir[keep],
            right_dist=self.right_dist[keep],
            ids=None
            if self.ids is None
            else tuple(i for i, k in zip(self.ids, keep, strict=True) if k),
        )


_NONE = np.empty(0, dtype=float)
EMPTY_SEEN = Seen(_NONE, _NONE, _NONE, _NONE, _NONE, _NONE, _NONE)


class Field:
    """The world's discs as arrays, with bucket culling; the locator and collisions."""

    def __init__(self, world: World) -> None:
        animat = world.animat
        xs, ys, rs, kinds, ids = [], [], [], [], []
        for lm in world.landmarks:
            xs.append(lm.disc.x)
            ys.append(lm.disc.y)
            rs.append(lm.disc.radius_cells)
            kinds.append(DiscKind.LANDMARK)
            ids.append(lm.id)
        for ob in world.obstacles:
            xs.append(ob.x)
            ys.append(ob.y)
            rs.append(ob.radius_cells)
            kinds.append(DiscKind.OBSTACLE)
            ids.append("obstacle")
        for disc, kind, name in (
            (world.resource, DiscKind.RESOURCE, "resource"),
            (world.base, DiscKind.BASE, "base"),
        ):
            xs.append(disc.x)
            ys.append(disc.y)
            rs.append(disc.radius_cells)
            kinds.append(kind)
            ids.append(name)
        self.x = np.asarray(xs, dtype=float)
        self.y = np.asarray(ys, dtype=float)
        self.r = np.asarray(rs, dtype=float)
        self.kinds = np.asarray(kinds, dtype=np.int8)
        self.ids: tuple[ObjectId, ...] = tuple(ids)
        self.id_strings: tuple[str, ...] = tuple(str(i) for i in ids)
        self.kind_names: tuple[str, ...] = tuple(
            KIND_NAMES.get(DiscKind(k), "obstacle") for k in kinds
        )
        self.solid = self.kinds != DiscKind.BASE
        self.solid &= self.kinds != DiscKind.RESOURCE
        self.reported = self.kinds != DiscKind.OBSTACLE
        self.width = world.width_cells
        self.height = world.height_cells
        self.fov_half_deg = animat.fov_deg / 2.0
        self.range_cells = animat.range_cells
        self.body_cells = animat.radius_cells
        self.nx = max(1, math.ceil(self.width / BUCKET_CELLS))
        self.ny = max(1, math.ceil(self.height / BUCKET_CELLS))
        half_diag = BUCKET_CELLS * math.sqrt(0.5)
        self._sense_cand = self._buckets(self.range_cells + half_diag, np.ones_like(self.solid))
        self._near_cand = self._buckets(LOOKAHEAD_CELLS + self.body_cells + half_diag, self.solid)

    def _buckets(self, reach: float, mask: np.ndarray) -> list[np.ndarray]:
        out: list[np.ndarray] = []
        keep = np.flatnonzero(mask)
        xs, ys, rs = self.x[keep], self.y[keep], self.r[keep]
        cx = (np.arange(self.nx) + 0.5) * BUCKET_CELLS
        rmax = float(rs.max()) if rs.size else 0.0
        for by in range(self.ny):  # one row of buckets at a time, over the discs near it
            cy = (by + 0.5) * BUCKET_CELLS
            band = np.flatnonzero(np.abs(ys - cy) <= reach + rmax)
            near = (
                np.hypot(xs[band][None, :] - cx[:, None], ys[band] - cy) - rs[band][None, :]
                <= reach
            )
            rows, cols = np.nonzero(near)
            out.extend(np.split(keep[band][cols], np.searchsorted(rows, np.arange(1, self.nx))))
        return out

    def _bucket(self, x: float, y: float) -> int:
        bx = min(self.nx - 1, max(0, int(x // BUCKET_CELLS)))
        by = min(self.ny - 1, max(0, int(y // BUCKET_CELLS)))
        return by * self.nx + bx

    def sense(
        self,
        x: float,
        y: float,
        yaw_deg: float,
        rng: np.random.Generator | None = None,
        bearing_noise_deg: float = 0.0,
        distance_noise: float = 0.0,
    ) -> Seen:
        """The locator: discs whose centre lies in the sector and range and is not hidden.

        A disc is hidden when its centre direction falls inside the angular interval of a
        nearer solid disc (a landmark or an obstacle; obstacles hide but are never reported;
        the flat base and resource hide nothing). Noise, when asked for, is
        drawn from ``rng`` for every reported value, in a fixed order.
        """
        cand = self._sense_cand[self._bucket(x, y)]
        if cand.size == 0:
            return EMPTY_SEEN
        dx = self.x[cand] - x
        dy = self.y[cand] - y
        dist = np.hypot(dx, dy)
        r = self.r[cand]
        near = dist - r <= self.range_cells
        if not near.any():
            return EMPTY_SEEN
        cand, dx, dy, dist, r = cand[near], dx[near], dy[near], dist[near], r[near]
        bearing = wrap_dir(np.degrees(np.arctan2(dx, dy)) - yaw_deg)
        ratio = np.minimum(1.0, r / np.maximum(dist, 1e-9))
        half = np.degrees(np.arcsin(ratio))
        inside = (np.abs(bearing) <= self.fov_half_deg) & (dist <= self.range_cells)
        inside &= self.reported[cand]
        if not inside.any():
            return EMPTY_SEEN
        # occlusion: nearer solid discs whose interval covers the centre direction
        targets = np.flatnonzero(inside)
        diff = np.abs(wrap_dir(bearing[targets, None] - bearing[None, :]))
        covers = (diff < half[None, :]) & (dist[None, :] < dist[targets, None])
        covers &= self.solid[cand][None, :]
        visible = targets[~covers.any(axis=1)]
        if visible.size == 0:
            return EMPTY_SEEN
        b = bearing[visible]
        d = dist[visible]
        h = half[visible]
        tangent = np.sqrt(np.maximum(d * d - r[visible] ** 2, 0.0))
        n = visible.size
        if rng is not None and (bearing_noise_deg > 0 or distance_noise > 0):
            nb = rng.normal(0.0, 1.0, size=(3, n)) * bearing_noise_deg
            nd = 1.0 + rng.normal(0.0, 1.0, size=(2, n)) * distance_noise
        else:
            nb = np.zeros((3, n))
            nd = np.ones((2, n))
        order = np.argsort(b, kind="stable")
        center = b + nb[0]
        return Seen(
            index=cand[visible][order],
            center_dir=wrap_dir(center)[order],
            center_dist=(d * nd[0])[order],
            left_dir=wrap_dir(center - h + nb[1])[order],
            left_dist=(tangent * nd[1])[order],
            right_dir=wrap_dir(center + h + nb[2])[order],
            right_dist=(tangent * nd[1])[order],
        )

    def collides(self, x: float, y: float) -> bool:
        """Whether the body at (x, y) overlaps a solid disc or leaves the field."""
        b = self.body_cells
        if x < b or y < b or x > self.width - b or y > self.height - b:
            return True
        cand = self._near_cand[self._bucket(x, y)]
        if cand.size == 0:
            return False
        dx = self.x[cand] - x
        dy = self.y[cand] - y
        reach = self.r[cand] + b
        return bool((dx * dx + dy * dy < reach * reach).any())

    def clearance_ahead(
        self, x: float, y: float, yaw_deg: float, margin: float
    ) -> tuple[float, float]:
        """The range finder: free distance along the body's corridor ahead, and the side.

        Returns ``(free_cells, side)``: how far the body (widened by ``margin``) can go
        straight before touching a solid disc or the field edge (``LOOKAHEAD_CELLS`` when
        nothing is near), and the bearing of the blocking disc's centre (negative = on the
        left; 0 for the field edge, or when free).
        """
        rad = math.radians(yaw_deg)
        ux, uy = math.sin(rad), math.cos(rad)
        free = LOOKAHEAD_CELLS
        side = 0.0
        # field edges
        half = self.body_cells + margin
        for dist in _edge_distances(x, y, ux, uy, self.width, self.height, half):
            if dist < free:
                free, side = dist, 0.0
        cand = self._near_cand[self._bucket(x, y)]
        if cand.size:
            dx = self.x[cand] - x
            dy = self.y[cand] - y
            along = dx * ux + dy * uy
            cross = dx * uy - dy * ux  # positive = to the right
            reach = self.r[cand] + half
            hit = (np.abs(cross) < reach) & (along > 0)
            if hit.any():
                a = along[hit]
                c = cross[hit]
                rr = reach[hit]
                entry = a - np.sqrt(np.maximum(rr * rr - c * c, 0.0))
                k = int(np.argmin(entry))
                if entry[k] < free:
                    free = max(0.0, float(entry[k]))
                    side = math.degrees(math.atan2(float(c[k]), float(a[k])))
        return free, side


def _edge_distances(
    x: float, y: float, ux: float, uy: float, w: float, h: float, half: float
) -> list[float]:
    out = []
    if ux > 1e-9:
        out.append((w - half - x) / ux)
    elif ux < -1e-9:
        out.append((x - half) / -ux)
    if uy > 1e-9:
        out.append((h - half - y) / uy)
    elif uy < -1e-9:
        out.append((y - half) / -uy)
    return [max(0.0, d) for d in out]
