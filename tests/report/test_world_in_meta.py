"""A run's world in meta.json is read as the typed World; a broken one is noted and left
out (the map then places the objects from the sightings, as for a recording)."""

from __future__ import annotations

import json

from routetools.report import write_report
from tests.factories.report import WORLD, write_sim_like_run


def test_a_broken_world_is_noted_and_the_map_drawn_without_it(tmp_path):
    plain = write_sim_like_run(tmp_path / "plain", with_world=False)
    broken = write_sim_like_run(tmp_path / "broken", with_world=True)
    meta = json.loads((broken / "meta.json").read_text(encoding="utf-8"))
    meta["world"] = {**WORLD, "landmarks": [{"id": 1, "x": 120, "y": 125, "r": 2}]}
    (broken / "meta.json").write_text(json.dumps(meta), encoding="utf-8")
    summary = write_report(broken, tmp_path / "broken-report", formats=("png",))
    write_report(plain, tmp_path / "plain-report", formats=("png",))
    assert summary.notes[0] == (
        f"The world in meta.json is not used: the world in {broken / 'meta.json'} is not "
        "valid (2 problems):\n  landmarks[0].radius: missing\n"
        "  landmarks[0].r: unknown key (allowed: id, x, y, radius)"
    )
    drawn = (tmp_path / "broken-report" / "map.png").read_bytes()
    assert drawn == (tmp_path / "plain-report" / "map.png").read_bytes()
    index = (tmp_path / "broken-report" / "index.html").read_text(encoding="utf-8")
    assert "The world in meta.json is not used" in index
