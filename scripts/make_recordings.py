"""Regenerate the sample recordings: ``python scripts/make_recordings.py`` (writes them to
``data/samples/recordings/``).

Simulates one run of the sample world ``cfg09_long_diagonal`` with seed 3 and two passes
(``routetools sim run``), checks that the scout's first pass found the resource and the
homing pass reached the base, and renders each pass as a bare ROS 2 MCAP file with
``routetools sim render --pass N``:

- ``out.mcap``: pass 1, the outbound scout leg from the base to the resource;
- ``back.mcap``: pass 2, the homing leg from the resource back to the base.

Frames are 640x480 mono PNG at zlib level 9 (lossless, and smaller than JPEG for these
flat-shaded frames); every other setting is the renderer's default, so
``routetools ingest bag out.mcap`` needs no options.

The same outbound leg is also written for the two other ingest paths:

- ``out.csv``: the simulator's own percepts of pass 1 (pose, compass, and every object the
  locator saw, with its left edge, centre and right edge) as a simulation log in the CSV
  layout of ``routetools ingest log``;
- ``out-images/``: every 10th camera frame of ``out.mcap`` as a PNG file, with
  ``camera.yaml`` (the bag's CameraInfo as a ROS camera_info YAML) and ``timestamps.csv``
  (``file,t_s,compass_deg`` of each frame), for ``routetools ingest images``.

The output is byte-for-byte the same on every run of this script with the same routetools
version (simulator and renderer).
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from routetools.model.run import SIGHTING_GEOMETRY_COLUMNS

HERE = Path(__file__).resolve().parents[1] / "data" / "samples" / "recordings"
WORLD = HERE.parent / "worlds" / "cfg09_long_diagonal.yaml"
SEED = 3
LEGS = {1: "out.mcap", 2: "back.mcap"}
LOG = "out.csv"
IMAGES = "out-images"
IMAGE_EVERY = 10
"""``out-images/`` holds frames 0, 10, 20... of ``out.mcap``."""
LOG_COLUMNS = (
    "tick",
    "t_s",
    "x",
    "y",
    "yaw_deg",
    "compass_deg",
    "id",
    "kind",
    *SIGHTING_GEOMETRY_COLUMNS,
)


def routetools(*args: str) -> None:
    """Run the project's own command line (``routetools ...``) in a fresh interpreter."""
    code = "import sys; from routetools.cli.main import app; sys.exit(app())"
    subprocess.run([sys.executable, "-c", code, *args], check=True)


def _number(value: float) -> str:
    """A log cell: 3 decimals (bearings to 0.001 deg, distances to 0.001 cell), empty if NaN."""
    return "" if math.isnan(value) else f"{value:.3f}"


def write_log(run_dir: Path, path: Path) -> None:
    """Pass 1 of the simulated run as a CSV simulation log (one row per object seen per tick,
    one row with an empty id for a tick that saw nothing)."""
    from routetools.io.rundir import read_run

    run = read_run(run_dir)
    frames = run.frames[run.frames["pass"] == 1]
    seen = run.sightings.groupby("tick")
    lines = [",".join(LOG_COLUMNS)]
    for frame in frames.itertuples(index=False):
        pose = [
            str(frame.tick),
            f"{frame.t_ns / 1e9:.1f}",
            _number(frame.x),
            _number(frame.y),
            _number(frame.yaw_deg),
            _number(frame.compass_deg),
        ]
        if frame.tick not in seen.groups:
            lines.append(",".join(pose + [""] * 8))
            continue
        for obj in seen.get_group(frame.tick).itertuples(index=False):
            lines.append(
                ",".join(
                    pose + [obj.id, obj.kind] + [_number(getattr(obj, c)) for c in LOG_COLUMNS[8:]]
                )
            )
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def write_images(run_dir: Path, bag: Path, folder: Path) -> None:
    """Every ``IMAGE_EVERY``-th camera frame of ``bag`` as a PNG file, with the bag's
    calibration (``camera.yaml``) and the frames' times and compass (``timestamps.csv``)."""
    from rosbags.highlevel import AnyReader

    from routetools.ingest.camera import camera_from_message
    from routetools.io.rundir import read_run
    from routetools.render.core import CAMERA_INFO_TOPIC, IMAGE_TOPIC

    frames = read_run(run_dir).frames
    frames = frames[frames["pass"] == 1].reset_index(drop=True)
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    stamps = ["file,t_s,compass_deg"]
    camera = None
    with AnyReader([bag]) as reader:
        images = [c for c in reader.connections if c.topic == IMAGE_TOPIC]
        infos = [c for c in reader.connections if c.topic == CAMERA_INFO_TOPIC]
        for connection, _, raw in reader.messages(connections=infos):
            camera = camera_from_message(reader.deserialize(raw, connection.msgtype), str(bag))
            break
        for index, (connection, _, raw) in enumerate(reader.messages(connections=images)):
            if index % IMAGE_EVERY:
                continue
            name = f"frame{index:04d}.png"
            (folder / name).write_bytes(bytes(reader.deserialize(raw, connection.msgtype).data))
            frame = frames.iloc[index]
            stamps.append(f"{name},{frame.t_ns / 1e9:.1f},{_number(frame.compass_deg)}")
    if camera is None or index + 1 != len(frames):
        sys.exit(f"{bag}: expected {len(frames)} frames and a CameraInfo message.")
    (folder / "timestamps.csv").write_text("\n".join(stamps) + "\n", encoding="utf-8")
    (folder / "camera.yaml").write_text(
        f"image_width: {camera.width_px}\nimage_height: {camera.height_px}\n"
        f"camera_name: routetools_render\n"
        f"camera_matrix:\n  rows: 3\n  cols: 3\n  data: [{', '.join(map(repr, camera.k))}]\n"
        f"distortion_model: {camera.model}\n"
        f"distortion_coefficients:\n  rows: 1\n  cols: 5\n"
        f"  data: [{', '.join(map(repr, (*camera.d, 0.0, 0.0, 0.0, 0.0, 0.0)[:5]))}]\n",
        encoding="utf-8",
    )


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        routetools(
            "sim",
            "run",
            str(WORLD),
            "-o",
            str(run_dir),
            "--seed",
            str(SEED),
            "--passes",
            "2",
            "--quiet",
        )
        outcome = json.loads((run_dir / "outcome.json").read_text(encoding="utf-8"))
        first = outcome["trips"][0] if outcome.get("trips") else {}
        if not (first.get("found") and first.get("returned")):
            sys.exit(
                f"{WORLD.name} seed {SEED}: the first trip did not find the resource and "
                f"return ({outcome.get('category')}); pick another world or seed."
            )
        for number, name in LEGS.items():
            routetools(
                "sim",
                "render",
                str(run_dir),
                "-o",
                str(HERE / name),
                "--pass",
                str(number),
                "--image-format",
                "png",
                "--png-compression",
                "9",
                "--force",
                "--quiet",
            )
        write_log(run_dir, HERE / LOG)
        write_images(run_dir, HERE / LEGS[1], HERE / IMAGES)
    print(f"{WORLD.name}, seed {SEED}: {outcome['category']} ({outcome['ticks']} ticks)")


if __name__ == "__main__":
    main()
