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


def test_samples_are_what_the_simulator_makes_now(tmp_path):
    """The bundled bags go stale when the simulator changes: their true pose (/odom) must be
    the pose ``sim run`` gives today for make_recordings.py's world and seed. If this fails,
    run ``python routetools/data/samples/recordings/make_recordings.py`` and commit."""
    import importlib.util

    import numpy as np
    from typer.testing import CliRunner

    from routetools.cli.main import app
    from routetools.io.rundir import read_run

    with as_file(RECORDINGS / "make_recordings.py") as script:
        spec = importlib.util.spec_from_file_location("make_recordings", script)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    args = ["sim", "run", str(module.WORLD), "-o", str(tmp_path / "run"), "--seed",
            str(module.SEED), "--passes", "2", "--quiet"]
    assert CliRunner().invoke(app, args).exit_code == 0
    frames = read_run(tmp_path / "run").frames
    for number, name in module.LEGS.items():
        leg = frames[frames["pass"] == number]
        run = _ingest(name)
        assert len(run.frames) == len(leg), name
        np.testing.assert_allclose(run.frames["x"], leg["x"], atol=1e-3, err_msg=name)
        np.testing.assert_allclose(run.frames["y"], leg["y"], atol=1e-3, err_msg=name)
