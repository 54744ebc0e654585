"""From the objects seen at one instant to the landmarks of a scene.

An object is seen as three points (left edge, centre, right edge), each a bearing relative
to the heading (clockwise positive) and a distance in cells. The distance between two
objects is the smallest distance between a point of one and a point of the other, each
computed from the two bearings and distances with the law of cosines. Objects of kind
``landmark`` form one landmark when they make a compact group: each member has another
member within Delta (``SceneConfig.delta_cells``). Goal objects (``resource``, ``base``)
are never grouped: each is a landmark of its own. Landmarks, and the objects of each, are
ordered left to right (by the bearing of the centre).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Integral
from typing import TYPE_CHECKING

from routetools.errors import SceneError
from routetools.model import Edge, Landmark, ObjectId, ObjectKind, SceneObject
from routetools.model.run import SIGHTING_GEOMETRY_COLUMNS
from routetools.scene.config import SceneConfig

if TYPE_CHECKING:  # numpy and pandas are imported where used: `scene show` needs neither
    import numpy as np
    import pandas as pd

_KINDS = {kind.value: kind for kind in ObjectKind}


def parse_object_id(raw: object) -> ObjectId:
    """An id as stored in a route: a decimal string such as ``"7"`` becomes ``7``."""
    if isinstance(raw, Integral) and not isinstance(raw, bool):  # numpy integers too
        return int(raw)
    text = str(raw)
    stripped = text.strip()
    if stripped and (stripped.isdigit() or (stripped[0] == "-" and stripped[1:].isdigit())):
        return int(stripped)
    return text


def id_key(object_id: ObjectId) -> str:
    """The comparison key of an id: ``7`` and ``"7"`` are the same marker."""
    return str(object_id)


def _edge(dir_deg: float, dist: float) -> Edge | None:
    if dir_deg != dir_deg or dist != dist:  # NaN
        return None
    return Edge(float(dir_deg), float(dist))


_SIGHTING_FIELDS = ("id", "kind", *SIGHTING_GEOMETRY_COLUMNS)


def _columns(rows: pd.DataFrame) -> list[np.ndarray]:
    import numpy as np

    out = []
    for name in _SIGHTING_FIELDS:
        if name in ("id", "kind"):
            out.append(rows[name].astype(object).to_numpy())
        else:
            out.append(rows[name].to_numpy(dtype=float, na_value=np.nan))
    return out


def _objects_from_columns(
    columns: list[np.ndarray], start: int, end: int
) -> tuple[SceneObject, ...]:
    out: list[SceneObject] = []
    for index in range(start, end):
        raw_id, raw_kind, ld, lr, cd, cr, rd, rr = (column[index] for column in columns)
        kind = _KINDS.get(str(raw_kind))
        if kind is None:
            raise SceneError(
                f"a sighting of object {raw_id!r} has kind {raw_kind!r}; "
                "expected landmark, resource or base."
            )
        left, center, right = _edge(ld, lr), _edge(cd, cr), _edge(rd, rr)
        if center is None and left is not None and right is not None:
            center = Edge(
                (left.dir_deg + right.dir_deg) / 2, (left.dist_cells + right.dist_cells) / 2
            )
        if center is not None:
            left = left or center
            right = right or center
        else:
            left = right = None
        out.append(SceneObject(parse_object_id(raw_id), kind, left, center, right))
    return tuple(sorted(out, key=_object_order))


def objects_from_sightings(rows: pd.DataFrame) -> tuple[SceneObject, ...]:
    """The objects of the sightings rows of ONE tick (columns of ``sightings.parquet``).

    Ids that are decimal strings become integers (``"7"`` -> ``7``). A missing (NaN) edge
    is replaced by the centre; a missing centre by the midpoint of the edges; an object with
    no geometry at all keeps three ``None`` edges. Objects are ordered left to right.

    Raises:
        SceneError: a row's ``kind`` is not landmark, resource or base.
    """
    if len(rows) == 0:
        return ()
    return _objects_from_columns(_columns(rows), 0, len(rows))


def _object_order(obj: SceneObject) -> tuple[int, float, float, str]:
    if obj.center is None:
        return (1, 0.0, 0.0, id_key(obj.id))
    left = obj.left.dir_deg if obj.left is not None else obj.center.dir_deg
    return (0, obj.center.dir_deg, left, id_key(obj.id))


def point_distance_cells(a: Edge, b: Edge) -> float:
    """Distance between two seen points (law of cosines on bearings and distances)."""
    angle = math.radians(a.dir_deg - b.dir_deg)
    squared = a.dist_cells**2 + b.dist_cells**2 - 2 * a.dist_cells * b.dist_cells * math.cos(angle)
    return math.sqrt(max(squared, 0.0))


def object_distance_cells(a: SceneObject, b: SceneObject) -> float:
    """Smallest distance between a point (left, centre, right) of ``a`` and one of ``b``.

    Objects without geometry are infinitely far from everything.
    """
    points_a = [p for p in (a.left, a.center, a.right) if p is not None]
    points_b = [p for p in (b.left, b.center, b.right) if p is not None]
    if not points_a or not points_b:
        return math.inf
    return min(point_distance_cells(p, q) for p in points_a for q in points_b)


def group_landmarks(objects: Sequence[SceneObject], config: SceneConfig) -> tuple[Landmark, ...]:
    """Group the objects seen at one instant into landmarks (compact groups within Delta).

    The groups are the connected components of the relation "within ``delta_cells``", so
    every member of a group of two or more has another member within Delta. Only objects of
    kind ``landmark`` with geometry are grouped. Every landmark has ``bypass=None``.
    """
    ordered = sorted(objects, key=_object_order)
    count = len(ordered)
    parent = list(range(count))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    # the centres of the objects that are grouped (landmarks with geometry), else None
    centres = [obj.center if obj.kind is ObjectKind.LANDMARK else None for obj in ordered]
    # Each object's centre and the largest distance from it to one of its edges: by the
    # triangle inequality, centre distance - both spreads is a lower bound of the object
    # distance, which skips the nine point distances of pairs that are clearly apart.
    spread = [
        max(
            (point_distance_cells(centre, e) for e in (obj.left, obj.right) if e is not None),
            default=0.0,
        )
        if centre is not None
        else 0.0
        for centre, obj in zip(centres, ordered, strict=True)
    ]
    delta = config.delta_cells
    for i in range(count):
        centre_i = centres[i]
        if centre_i is None:
            continue
        a = ordered[i]
        for j in range(i + 1, count):
            centre_j = centres[j]
            if centre_j is None:
                continue
            b = ordered[j]
            bound = point_distance_cells(centre_i, centre_j) - spread[i] - spread[j]
            if bound <= delta and object_distance_cells(a, b) <= delta:
                root_i, root_j = find(i), find(j)
                if root_i != root_j:
                    parent[max(root_i, root_j)] = min(root_i, root_j)
    groups: dict[int, list[SceneObject]] = {}
    for i in range(count):
        groups.setdefault(find(i), []).append(ordered[i])
    # Members keep the left-to-right order of ``ordered``; groups are listed by their
    # leftmost member, which is the order of the roots (the smallest index in each group).
    return tuple(Landmark(objects=tuple(members)) for _, members in sorted(groups.items()))


def observe(rows: pd.DataFrame, config: SceneConfig) -> tuple[Landmark, ...]:
    """The landmarks seen in the sightings rows of one tick (both steps in one call)."""
    return group_landmarks(objects_from_sightings(rows), config)


def landmark_bearing(landmark: Landmark) -> Edge | None:
    """Where a landmark is: the mean bearing of its objects' centres and the nearest
    centre's distance; ``None`` for a landmark without geometry (the base of a base scene)."""
    centers = [obj.center for obj in landmark.objects if obj.center is not None]
    if not centers:
        return None
    return Edge(sum(c.dir_deg for c in centers) / len(centers), min(c.dist_cells for c in centers))


def landmark_label(landmark: Landmark) -> str:
    """A short label such as ``{1,3}`` (the ids, left to right)."""
    return "{" + ",".join(id_key(obj.id) for obj in landmark.objects) + "}"


def landmark_kind(landmark: Landmark) -> ObjectKind:
    """The landmark's kind: a goal kind when it holds a resource or base object."""
    for kind in (ObjectKind.RESOURCE, ObjectKind.BASE):
        if any(obj.kind is kind for obj in landmark.objects):
            return kind
    return ObjectKind.LANDMARK


def objects_by_tick(sightings: pd.DataFrame) -> dict[int, tuple[SceneObject, ...]]:
    """The objects of every tick of a sightings table (one pass over the table)."""
    import numpy as np

    if len(sightings) == 0:
        return {}
    ticks = sightings["tick"].to_numpy()
    order = np.argsort(ticks, kind="stable")
    sorted_ticks = ticks[order]
    columns = [column[order] for column in _columns(sightings)]
    bounds = np.flatnonzero(np.diff(sorted_ticks)) + 1
    starts = np.concatenate(([0], bounds)).tolist()
    ends = np.concatenate((bounds, [len(sorted_ticks)])).tolist()
    return {
        int(sorted_ticks[start]): _objects_from_columns(columns, start, end)
        for start, end in zip(starts, ends, strict=True)
    }
