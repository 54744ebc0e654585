"""The scout's online rule for choosing the reference landmark of a new scene."""

from __future__ import annotations

from collections.abc import Collection, Sequence

from routetools.model import Landmark, ObjectId, ObjectKind
from routetools.scene.config import SceneConfig
from routetools.scene.observe import id_key, landmark_bearing, landmark_kind


def choose_reference(
    landmarks: Sequence[Landmark],
    config: SceneConfig,
    exclude: Collection[ObjectId] = (),
    goal_kind: ObjectKind | None = ObjectKind.RESOURCE,
) -> int | None:
    """Index of the landmark the scout takes as the reference of a new scene.

    The rule (documented in ``docs/scene.md``):

    1. a visible goal object (``goal_kind``, the resource by default) is the reference;
    2. otherwise the candidates are the ``landmark``-kind landmarks with geometry none of
       whose object ids is in ``exclude`` (e.g. the ids of the references already used,
       so the scout does not circle one landmark);
    3. candidates within ``reference_max_dir_deg`` of straight ahead are preferred, when
       there are any;
    4. among them: the nearest distance category first, then the most central direction
       category, then the smallest exact distance, then the smallest ``|bearing|``, then
       the leftmost.

    Returns ``None`` when there is no candidate (the scout has seen no usable landmark).
    """
    excluded = {id_key(object_id) for object_id in exclude}
    if goal_kind is not None:
        for index, landmark in enumerate(landmarks):
            if landmark_kind(landmark) is goal_kind and landmark_bearing(landmark) is not None:
                return index
    candidates: list[tuple[tuple[int, int, float, float, int], int, bool]] = []
    for index, landmark in enumerate(landmarks):
        if landmark_kind(landmark) is not ObjectKind.LANDMARK:
            continue
        where = landmark_bearing(landmark)
        if where is None:
            continue
        if any(id_key(obj.id) in excluded for obj in landmark.objects):
            continue
        key = (
            config.distance_index(where.dist_cells),
            abs(config.direction_index(where.dir_deg)),
            where.dist_cells,
            abs(where.dir_deg),
            index,
        )
        central = abs(where.dir_deg) <= config.reference_max_dir_deg
        candidates.append((key, index, central))
    if not candidates:
        return None
    if any(central for _, _, central in candidates):
        candidates = [c for c in candidates if c[2]]
    return min(candidates)[1]
