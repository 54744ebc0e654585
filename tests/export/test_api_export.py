"""``rt.export_foxglove``, ``rt.export_frames``, ``rt.export_tum`` and ``rt.compare``: what
the commands call, given a run by its directory or as a record."""

from __future__ import annotations

import pytest

import routetools as rt
from routetools.errors import OutputExistsError
from tests.export.conftest import FRAMES


def test_foxglove_takes_the_routes_beside_a_run_directory(walk, tmp_path):
    beside = rt.export_foxglove(walk.run_dir, tmp_path / "a.mcap", bag=walk.bag)
    # the hand-built routes beside the run: two scenes out, and one back that starts at
    # tick 30, after the run's last frame (so it is left out)
    assert beside.messages["/route/scenes"] == 2 and beside.back_scenes_left_out == 1
    assert beside.messages["/camera/image"] == FRAMES
    record = rt.export_foxglove(walk.run, tmp_path / "b.mcap", bag=walk.bag)
    assert "/route/scenes" not in record.messages and record.back_scenes_left_out == 0
    given = rt.export_foxglove(walk.run, tmp_path / "c.mcap", bag=walk.bag, back=walk.back)
    assert "/route/scenes" not in given.messages and given.back_scenes_left_out == 1
    with pytest.raises(OutputExistsError):
        rt.export_foxglove(walk.run_dir, tmp_path / "a.mcap", bag=walk.bag)


def test_frames_and_tum(walk, tmp_path):
    frames = rt.export_frames(walk.sim_dir, tmp_path / "frames", every=4)
    assert frames.frames == len(range(0, FRAMES, 4))  # ticks 0, 4, 8
    assert sorted(p.name for p in (tmp_path / "frames").glob("*.png")) == [
        f"frame_{tick:06d}.png" for tick in range(0, FRAMES, 4)
    ]
    poses = rt.export_tum(walk.sim_dir, tmp_path / "traj.txt")
    lines = (tmp_path / "traj.txt").read_text(encoding="utf-8").splitlines()
    assert poses == FRAMES and len([ln for ln in lines if not ln.startswith("#")]) == FRAMES


def test_compare_two_replays(walk, tmp_path):
    summary = rt.compare([walk.replay_dir, walk.replay_dir], tmp_path / "cmp", formats="png")
    assert len(summary.inputs) == 2 and "index.html" in summary.files
    assert (tmp_path / "cmp" / "index.html").is_file()
    with pytest.raises(OutputExistsError):
        rt.compare([walk.replay_dir], tmp_path / "cmp")
