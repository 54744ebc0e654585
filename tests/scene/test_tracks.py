"""Landmark tracks from frame to frame (hand-laid sightings)."""

from __future__ import annotations

import numpy as np

from routetools.model import Edge, Landmark, ObjectKind, SceneObject
from routetools.scene.tracks import track_landmarks


def one(object_id: int, dir_deg: float, dist: float) -> Landmark:
    edge = Edge(dir_deg, dist)
    return Landmark(objects=(SceneObject(object_id, ObjectKind.LANDMARK, edge, edge, edge),))


def test_a_landmark_with_the_same_id_farther_off_starts_a_new_track() -> None:
    # Landmark 1 passes at 7 cells, leaving the view at 58 degrees after frame 1; at frame 2
    # another landmark 1, 42 cells off in nearly the same direction (46 degrees), comes into
    # view: 35 cells farther in one frame, so it is not the same landmark.
    seen = {
        0: (one(1, 50.0, 7.5),),
        1: (one(1, 58.0, 7.0),),
        2: (one(1, 46.0, 42.0),),
        3: (one(1, 47.0, 41.5),),
    }
    tracks = track_landmarks([0, 1, 2, 3], np.zeros(4), seen)
    assert [t.frames for t in tracks] == [[0, 1], [2, 3]]
    # Within the distance gate (10 cells a frame) the track goes on.
    near = {**seen, 2: (one(1, 46.0, 12.0),), 3: (one(1, 47.0, 11.5),)}
    assert [t.frames for t in track_landmarks([0, 1, 2, 3], np.zeros(4), near)] == [[0, 1, 2, 3]]
