"""Hand-built runs for replay tests, written with the project's own run writer."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import pytest

from routetools.api import sample_path
from routetools.io.routefile import load_route
from routetools.io.rundir import write_run
from routetools.model import Route, Scene
from tests.factories.runs import frames_table, hand_run, sighting

SAMPLE_ROUTE = sample_path("route.json")


def scene_rows(scene: Scene, tick: int) -> list[dict]:
    """The sightings of exactly what a scene memorised, at ``tick``."""
    rows = []
    for landmark in scene.landmarks:
        for obj in landmark.objects:
            if obj.center is None:
                continue
            rows.append(
                {
                    "tick": tick,
                    "id": str(obj.id),
                    "kind": obj.kind.value,
                    "left_dir_deg": obj.left.dir_deg,
                    "left_dist": obj.left.dist_cells,
                    "center_dir_deg": obj.center.dir_deg,
                    "center_dist": obj.center.dist_cells,
                    "right_dir_deg": obj.right.dir_deg,
                    "right_dist": obj.right.dist_cells,
                }
            )
    return rows


def write_hand_run(
    path: Path,
    ticks: Sequence[int],
    compass: Sequence[float],
    rows: list[dict],
    events: Sequence[dict] = (),
    extra: dict[str, Any] | None = None,
) -> Path:
    """Write a run directory with the given frames, sightings and events."""
    frames = frames_table(ticks, list(compass), **(extra or {}))
    write_run(path, hand_run(frames, rows, events, source="hand-built test run"))
    return path


def following_run(
    path: Path,
    route: Route,
    show_ticks: int = 10,
    end_tick: int = 330,
    goal_tick: int | None = 325,
    goal_dist: float = 2.0,
    until_scene: int | None = None,
    elsewhere: bool = False,
) -> Path:
    """A run that sees each scene of ``route`` for ``show_ticks`` ticks from its t_start.

    Scenes after ``until_scene`` are not shown; with ``elsewhere`` landmarks 7 and 8 (not
    on the route) are seen instead from then on. The compass reads each scene's compass
    from its t_start to the next scene's t_start.
    """
    scenes = route.scenes
    ticks = list(range(0, end_tick + 1))
    compass = []
    for t in ticks:
        current = max(i for i, s in enumerate(scenes) if s.t_start_tick <= t or i == 0)
        compass.append(scenes[current].compass_deg)
    rows: list[dict] = []
    last = len(scenes) - 1 if until_scene is None else until_scene
    for index, scene in enumerate(scenes):
        if index > last:
            break
        for t in range(scene.t_start_tick, min(scene.t_start_tick + show_ticks, end_tick + 1)):
            rows.extend(scene_rows(scene, t))
    if elsewhere and last + 1 < len(scenes):
        for t in range(scenes[last + 1].t_start_tick, end_tick + 1):
            rows.append(sighting(t, 7, "landmark", -20.0, 25.0))
            rows.append(sighting(t, 8, "landmark", 25.0, 30.0))
    if goal_tick is not None:
        rows.append(sighting(goal_tick, "resource", "resource", 0.0, goal_dist))
    return write_hand_run(path, ticks, compass, rows)


@pytest.fixture
def sample_route() -> Route:
    """The bundled sample direct route (4 scenes: t_start 0, 120, 150, 260)."""
    return load_route(SAMPLE_ROUTE)


@pytest.fixture
def build_following() -> Callable[..., Path]:
    """The :func:`following_run` builder."""
    return following_run


@pytest.fixture
def build_run() -> Callable[..., Path]:
    """The :func:`write_hand_run` builder."""
    return write_hand_run


@pytest.fixture
def scene_sightings() -> Callable[[Scene, int], list[dict]]:
    """The :func:`scene_rows` builder."""
    return scene_rows


@pytest.fixture
def one_sighting() -> Callable[..., dict]:
    """The :func:`sighting` builder."""
    return sighting


def outcome_document(**fields: Any) -> dict[str, Any]:
    """A whole ``outcome.json`` of a one-scene direct route that was never recognised (the
    keys of ``fields`` replace those of the document)."""
    return {
        "format": "routetools.replay",
        "version": 1,
        "followed": False,
        "reached_goal": False,
        "ending": "run_ended",
        "goal_tick": None,
        "goal_how": None,
        "scenes": 1,
        "scenes_recognised": 0,
        "recognised": [],
        "lost": None,
        "losses": [],
        "ticks_replayed": 1,
        "first_tick": 0,
        "last_tick": 0,
        "route": {
            "path": "route.json",
            "kind": "direct",
            "goal": "resource",
            "scenes": 1,
            "periods_ticks": [10],
        },
        "run": "run",
        "settings": {},
        **fields,
    }
