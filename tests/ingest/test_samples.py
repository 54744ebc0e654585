"""The bundled sample recordings ingest with no options and see their goals; the log and
the image folder of the outbound leg ingest too, to what the bag gives."""

from __future__ import annotations

import csv
import functools
from importlib.resources import as_file
from pathlib import Path

import numpy as np

from routetools.api import sample_path
from routetools.ingest import IngestOptions, ingest_bag, ingest_images, ingest_log

RECORDINGS = sample_path("recordings")


@functools.cache
def _ingest(name: str):
    with as_file(RECORDINGS / name) as path:
        return ingest_bag(path)


def _csv(path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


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


def test_log_sample_is_the_outbound_leg():
    with as_file(RECORDINGS / "out.csv") as path:
        run = ingest_log(path)
        rows = _csv(path)
    compass = {int(r["tick"]): float(r["compass_deg"]) for r in rows}
    assert run.frames["tick"].tolist() == sorted(compass)
    np.testing.assert_allclose(run.frames["compass_deg"], [compass[t] for t in sorted(compass)])
    assert len(run.frames) == len(_ingest("out.mcap").frames)  # one log tick per camera frame
    s = run.sightings
    assert len(s) == sum(1 for r in rows if r["id"])
    assert set(s["kind"]) == {"landmark", "resource", "base"}  # it starts on the base
    last = s[(s["kind"] == "resource") & (s["tick"] == run.frames["tick"].max())]
    assert len(last) == 1 and last["center_dist"].iloc[0] < 10


def test_image_sample_detects_what_the_bag_detects():
    """Image k of the folder is frame 10 k of out.mcap. Ingest gives a bag's frames 0, 4,
    8... OpenCV's full detection, and every image of a folder: so for even k (frame 10 k, a
    multiple of 20) the image must give exactly the bag's sightings of that frame."""
    with as_file(RECORDINGS / "out-images") as folder:
        stamps = _csv(folder / "timestamps.csv")
        options = IngestOptions(
            camera_info=folder / "camera.yaml", timestamps=folder / "timestamps.csv"
        )
        run = ingest_images(folder, options)
        images = sorted(p.name for p in folder.iterdir() if p.suffix == ".png")
    assert [r["file"] for r in stamps] == images
    assert len(run.frames) == len(images)
    np.testing.assert_array_equal(
        run.frames["t_ns"], [round(float(r["t_s"]) * 1e9) for r in stamps]
    )
    np.testing.assert_allclose(run.frames["compass_deg"], [float(r["compass_deg"]) for r in stamps])
    bag = _ingest("out.mcap").sightings
    columns = ["id", "kind", "left_dir_deg", "center_dir_deg", "right_dir_deg", "center_dist"]
    compared = 0
    for k in range(0, len(images), 2):
        mine = run.sightings[run.sightings["tick"] == k].sort_values("id")[columns]
        theirs = bag[bag["tick"] == 10 * k].sort_values("id")[columns]
        assert mine["id"].tolist() == theirs["id"].tolist(), k
        np.testing.assert_allclose(
            mine.iloc[:, 2:].to_numpy(float), theirs.iloc[:, 2:].to_numpy(float), atol=1e-9
        )
        compared += len(mine)
    assert compared >= 20
    assert "resource" in set(run.sightings["kind"])


def test_samples_are_what_the_simulator_makes_now(tmp_path):
    """The bundled bags go stale when the simulator changes: their true pose (/odom) must be
    the pose ``sim run`` gives today for make_recordings.py's world and seed. If this fails,
    run ``python scripts/make_recordings.py`` and commit."""
    import importlib.util

    from typer.testing import CliRunner

    from routetools.cli.main import app
    from routetools.io.rundir import read_run

    script = Path(__file__).resolve().parents[2] / "scripts" / "make_recordings.py"
    spec = importlib.util.spec_from_file_location("make_recordings", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    args = [
        "sim",
        "run",
        str(module.WORLD),
        "-o",
        str(tmp_path / "run"),
        "--seed",
        str(module.SEED),
        "--passes",
        "2",
        "--quiet",
    ]
    assert CliRunner().invoke(app, args).exit_code == 0
    frames = read_run(tmp_path / "run").frames
    for number, name in module.LEGS.items():
        leg = frames[frames["pass"] == number]
        run = _ingest(name)
        assert len(run.frames) == len(leg), name
        np.testing.assert_allclose(run.frames["x"], leg["x"], atol=1e-3, err_msg=name)
        np.testing.assert_allclose(run.frames["y"], leg["y"], atol=1e-3, err_msg=name)
    # the log and the image folder are the outbound leg too
    out = frames[frames["pass"] == 1]
    with as_file(RECORDINGS / module.LOG) as log, as_file(RECORDINGS / module.IMAGES) as folder:
        rows = _csv(log)
        stamps = _csv(folder / "timestamps.csv")
    pose = {int(r["tick"]): (float(r["x"]), float(r["y"])) for r in rows}
    assert sorted(pose) == out["tick"].tolist()
    np.testing.assert_allclose([pose[t] for t in sorted(pose)], out[["x", "y"]], atol=1e-3)
    np.testing.assert_allclose(
        [float(r["compass_deg"]) for r in stamps],
        out["compass_deg"].iloc[:: module.IMAGE_EVERY],
        atol=1e-3,
    )
