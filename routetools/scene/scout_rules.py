"""The scout's rules for its reference landmark, in one place for the animat and route building.

The simulated scout (``routetools.sim.paper``) applies them tick by tick; the ``scout``
segmentation of route building (:mod:`routetools.scene.scout`) replays them on a run's
frames. Each is a pure function of the landmarks in view, the compass and the one setting
it needs, which each caller takes from its own configuration: the animat's
``ControlConfig`` (``routetools.sim.config``) and route building's
:class:`~routetools.scene.config.SceneConfig`, whose defaults are the same constants
(:data:`~routetools.scene.config.PASSED_CONE_DEG`, ``TRACK_GATE_DEG``, ``PASS_MARGIN_DEG``,
``LOST_SIGHT_TICKS``).

- a new reference is not one gone around that lies back the way the scout came
  (:func:`open_indices`, ``passed_cone_deg``);
- the reference is followed from view to view by its ids and compass direction
  (:func:`follow`, ``track_gate_deg``);
- it is gone around when it leaves the view near the edge on its bypass side
  (:func:`at_edge`, ``pass_margin_deg``), on the side ``Bypass.of_bearing`` gives;
- it is lost when out of view too long (:func:`lost`, ``lost_sight_ticks``).
"""

from __future__ import annotations

from collections.abc import Sequence

from routetools.model import Bypass, Edge, Landmark, ObjectKind, wrap_dir_deg, wrap_heading_deg
from routetools.scene.observe import id_key, landmark_bearing, landmark_kind

Passed = tuple[frozenset[str], float]
"""A reference gone around in this search: its ids and the compass direction back to it
(:func:`way_back_deg` of the heading the scout left it on)."""


def landmark_ids(landmark: Landmark) -> frozenset[str]:
    """The ids of a landmark's objects, as compared (:func:`~routetools.scene.observe.id_key`)."""
    return frozenset(id_key(obj.id) for obj in landmark.objects)


def way_back_deg(heading_deg: float) -> float:
    """The compass direction back to a landmark left on ``heading_deg``: turned by 180."""
    return wrap_heading_deg(heading_deg + 180.0)


def behind(
    ids: frozenset[str], azimuth_deg: float, passed: Sequence[Passed], cone_deg: float
) -> bool:
    """Whether the scout takes a landmark (its ids, seen in compass direction
    ``azimuth_deg``) for no new reference: it shares an id with a reference gone around
    (``passed``) and lies within ``cone_deg`` of the way back to it (0: never)."""
    return cone_deg > 0 and any(
        ids & keys and abs(wrap_dir_deg(azimuth_deg - back)) <= cone_deg for keys, back in passed
    )


def open_indices(
    landmarks: Sequence[Landmark], heading_deg: float, passed: Sequence[Passed], cone_deg: float
) -> list[int]:
    """The indices of ``landmarks`` (seen on ``heading_deg``) that are not :func:`behind`:
    those the scout may take for a new reference."""
    keep = []
    for index, landmark in enumerate(landmarks):
        where = landmark_bearing(landmark)
        if where is None or not behind(
            landmark_ids(landmark), heading_deg + where.dir_deg, passed, cone_deg
        ):
            keep.append(index)
    return keep


def follow(
    view: Sequence[Landmark],
    ids: frozenset[str],
    heading_deg: float,
    azimuth_deg: float,
    gate_deg: float,
    *,
    goals_too: bool = False,
) -> tuple[Landmark, Edge] | None:
    """The followed reference in ``view`` (seen on ``heading_deg``) and where it is: the
    landmark-kind landmark sharing an id with ``ids`` whose compass direction is nearest
    ``azimuth_deg`` (where it was last seen), within ``gate_deg``; ``None``: not in view.

    ``goals_too``: a goal object (the resource) sharing an id is a candidate too. That is
    the simulated animat's rule as it has always been; it differs from route building's
    only where a goal object and a landmark share an id (in the simulator: a landmark
    that a world names ``resource``)."""
    best: tuple[float, Landmark, Edge] | None = None  # gap, landmark, where
    for candidate in view:
        where = landmark_bearing(candidate)
        if (
            where is None
            or not (goals_too or landmark_kind(candidate) is ObjectKind.LANDMARK)
            or not ids & landmark_ids(candidate)
        ):
            continue
        gap = abs(wrap_dir_deg(heading_deg + where.dir_deg - azimuth_deg))
        if gap <= gate_deg and (best is None or gap < best[0]):
            best = (gap, candidate, where)
    return None if best is None else best[1:]


def at_edge(dir_deg: float, bypass: Bypass, fov_deg: float, margin_deg: float) -> bool:
    """Whether a landmark last seen at bearing ``dir_deg`` left the view within
    ``margin_deg`` of the edge of a ``fov_deg`` view on the side where the scout passes it
    by ``bypass`` (``left``: the right edge, ``right``: the left edge)."""
    sign = 1.0 if bypass is Bypass.LEFT else -1.0
    return sign * dir_deg >= fov_deg / 2 - margin_deg


def lost(seen_tick: int, tick: int, lost_sight_ticks: int) -> bool:
    """Whether a reference (or goal) last seen at ``seen_tick`` is lost at ``tick``: out of
    view for more than ``lost_sight_ticks``."""
    return tick - seen_tick > lost_sight_ticks
