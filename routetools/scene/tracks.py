"""Landmarks followed from frame to frame of a run (for route building without events).

A landmark seen at one frame continues a *track* when a landmark sharing one of its ids is
seen at most ``gap_frames`` frames later in nearly the same compass direction (heading +
bearing within ``gate_deg``: the animat's own turns do not break a track). A track ends when
its landmark stays unseen for more than ``gap_frames`` frames; if it comes back it starts a
new track. The last sighting of a track is where its landmark left the view.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from routetools.model import Landmark, ObjectKind, wrap_dir_deg
from routetools.scene.observe import id_key, landmark_bearing, landmark_kind

GATE_DEG = 25.0
"""Largest change of a landmark's compass direction from one sighting to the next."""

GATE_CELLS = 10.0
"""Largest change of a landmark's distance per frame from one sighting to the next."""

GAP_FRAMES = 1
"""Frames a landmark may go unseen without ending its track."""


_Sighting = tuple[int, frozenset[str], float, float, float]
"""A landmark seen in a frame: its index there, its keys, bearing, distance, compass direction."""


@dataclass(slots=True)
class LandmarkTrack:
    """One landmark followed through consecutive frames.

    Attributes:
        keys: the ids of its objects (comparison keys), as first seen.
        frames: frame indices (increasing) where it was seen.
        members: at each of those frames, its index in that frame's landmarks.
        dirs: its bearing (relative to the heading) at each of those frames.
        dists: its distance in cells at each of those frames.
    """

    keys: frozenset[str]
    frames: list[int] = field(default_factory=list)
    members: list[int] = field(default_factory=list)
    dirs: list[float] = field(default_factory=list)
    dists: list[float] = field(default_factory=list)
    azimuths: list[float] = field(default_factory=list)

    def span(self, first: int, last: int) -> list[int]:
        """Positions (into the lists) of the sightings in frames ``first..last``."""
        return [k for k, f in enumerate(self.frames) if first <= f <= last]


def track_landmarks(
    ticks: Sequence[int],
    headings: np.ndarray,
    seen: Mapping[int, tuple[Landmark, ...]],
    gate_deg: float = GATE_DEG,
    gap_frames: int = GAP_FRAMES,
    gate_cells: float = GATE_CELLS,
) -> list[LandmarkTrack]:
    """Every track of the ``landmark``-kind landmarks seen at the frames ``ticks``.

    ``headings`` (degrees, one per frame, no NaN) turn bearings into compass directions.
    Tracks are listed by their first frame; within a frame, sightings are assigned to the
    open tracks greedily, the smallest change of direction first.
    """
    tracks: list[LandmarkTrack] = []
    open_tracks: list[LandmarkTrack] = []
    for index, tick in enumerate(ticks):
        open_tracks = [t for t in open_tracks if index - t.frames[-1] <= gap_frames + 1]
        sightings: list[_Sighting] = []
        for member, landmark in enumerate(seen.get(int(tick), ())):
            if landmark_kind(landmark) is not ObjectKind.LANDMARK:
                continue
            where = landmark_bearing(landmark)
            if where is None:
                continue
            keys = frozenset(id_key(obj.id) for obj in landmark.objects)
            azimuth = float(headings[index]) + where.dir_deg
            sightings.append((member, keys, where.dir_deg, where.dist_cells, azimuth))
        pairs = []
        for s_index, (_, keys, _, dist, azimuth) in enumerate(sightings):
            for t_index, track in enumerate(open_tracks):
                if keys & track.keys:
                    change = abs(wrap_dir_deg(azimuth - track.azimuths[-1]))
                    jump = abs(dist - track.dists[-1])
                    if change <= gate_deg and jump <= gate_cells * (index - track.frames[-1]):
                        pairs.append((change, s_index, t_index))
        used_sightings: set[int] = set()
        used_tracks: set[int] = set()
        for _, s_index, t_index in sorted(pairs):
            if s_index in used_sightings or t_index in used_tracks:
                continue
            used_sightings.add(s_index)
            used_tracks.add(t_index)
            _extend(open_tracks[t_index], index, sightings[s_index])
        for s_index, sighting in enumerate(sightings):
            if s_index not in used_sightings:
                track = LandmarkTrack(keys=sighting[1])
                _extend(track, index, sighting)
                tracks.append(track)
                open_tracks.append(track)
    return tracks


def _extend(track: LandmarkTrack, index: int, sighting: _Sighting) -> None:
    member, _, dir_deg, dist, azimuth = sighting
    track.frames.append(index)
    track.members.append(member)
    track.dirs.append(dir_deg)
    track.dists.append(dist)
    track.azimuths.append(azimuth)
