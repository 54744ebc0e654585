"""The bundled sample recordings ingest with no options and see their goals."""

from __future__ import annotations

from importlib.resources import as_file, files

from routetools.ingest import ingest_bag

RECORDINGS = files("routetools") / "data" / "samples" / "recordings"


def _ingest(name: str):
    with as_file(RECORDINGS / name) as path:
        return ingest_bag(path)


def test_outbound_sample_sees_landmarks_and_the_resource():
    run = _ingest("out.mcap")
    counts = run.meta["counts"]
    assert counts["frames_read"] == counts["frames_decoded"] > 100
    s = run.sightings
    assert set(s["kind"]) == {"landmark", "resource"}
    assert set(s.loc[s["kind"] == "resource", "id"]) == {"resource"}
    assert s.loc[s["kind"] == "landmark", "id"].nunique() >= 3
    # the scout ends at the resource: it is seen, close and ahead, in the last frames
    last = s[(s["kind"] == "resource") & (s["tick"] >= run.frames["tick"].max() - 5)]
    assert len(last) >= 5
    assert (last["center_dist"] < 10).all() and (last["center_dir_deg"].abs() < 15).all()
    assert run.frames["compass_deg"].notna().all() and {"x", "y"} <= set(run.frames)


def test_homing_sample_ends_at_the_base():
    run = _ingest("back.mcap")
    s = run.sightings
    base = s[s["kind"] == "base"]
    assert set(base["id"]) == {"base"} and len(base) > 20
    assert base["center_dist"].min() < 4.5  # within the replay's default goal reach + a bit
    assert (s["kind"] == "landmark").any()
