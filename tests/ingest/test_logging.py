"""What ingest leaves out is logged: a library user sees it through ``logging`` (the package
logs to a NullHandler until the application configures logging), ``routetools -v`` on
stderr."""

from __future__ import annotations

import logging
import shutil

import pytest
from typer.testing import CliRunner

import routetools as rt
from routetools.cli.main import app
from routetools.ingest import IngestOptions, ingest_images, ingest_log, parse_ids


@pytest.fixture
def images(tmp_path):
    """Five images of the bundled folder, the third not an image at all, and timestamps
    without a compass reading for the first."""
    source = rt.sample_path("recordings/out-images")
    folder = tmp_path / "images"
    folder.mkdir()
    names = [f"frame{10 * k:04d}.png" for k in range(5)]
    for name in names:
        shutil.copy(source / name, folder / name)
    (folder / names[2]).write_bytes(b"not an image")
    shutil.copy(source / "camera.yaml", folder / "camera.yaml")
    compass = ["", "13.0", "29.0", "39.0", "40.0"]
    (folder / "timestamps.csv").write_text(
        "file,t_s,compass_deg\n"
        + "".join(
            f"{n},{k * 1.0},{c}\n" for k, (n, c) in enumerate(zip(names, compass, strict=True))
        ),
        encoding="utf-8",
    )
    return folder


def _options(folder):
    return IngestOptions(camera_info=folder / "camera.yaml", timestamps=folder / "timestamps.csv")


def test_a_library_user_sees_what_ingest_left_out(images, caplog):
    caplog.set_level(logging.DEBUG, logger="routetools")
    run = ingest_images(images, _options(images))
    assert run.meta["counts"]["frames_failed"] == 1  # frame 2
    records = {(r.name, r.levelname, r.getMessage()) for r in caplog.records}
    assert (
        "routetools.ingest.core",
        "WARNING",
        f"{images}: 1 of 5 camera frames could not be decoded and were left out (their "
        "ticks are gaps): frames 2",
    ) in records
    # frame 0 has no compass reading, and none is before it
    assert (
        "routetools.ingest.core",
        "INFO",
        f"{images}: 1 of 4 ticks have no compass reading (no heading sample near them): "
        "their compass_deg is NaN",
    ) in records
    assert (
        "routetools.ingest.readers.images",
        "DEBUG",
        f"{images}: 2 entries are not images (.png, .jpg, .jpeg, .bmp, .tif, .tiff, .webp) "
        "and were skipped",
    ) in records


def test_nothing_is_shown_without_logging_configured(images, capfd):
    # the package's NullHandler keeps Python's last-resort handler from printing warnings
    assert any(isinstance(h, logging.NullHandler) for h in logging.getLogger("routetools").handlers)
    ingest_images(images, _options(images))
    assert capfd.readouterr().err == ""


def test_log_ingest_logs_the_ticks_without_compass_and_the_ids_left_out(tmp_path, caplog):
    path = tmp_path / "sim.csv"
    path.write_text(
        "tick,t_s,compass_deg,id,kind,center_dir_deg,center_dist\n"
        "0,0.0,10,3,landmark,-8,8\n"
        "0,0.0,10,7,landmark,5,4\n"
        "1,0.1,,,,,\n",
        encoding="utf-8",
    )
    caplog.set_level(logging.DEBUG, logger="routetools")
    ingest_log(path, IngestOptions(ids=parse_ids("1-5")))
    messages = [(r.levelname, r.getMessage()) for r in caplog.records]
    assert (
        "DEBUG",
        f"log {path} line 3: object 7 is not among the accepted ids; left out",
    ) in messages
    assert (
        "INFO",
        f"log {path}: 1 of 2 ticks have no compass reading (compass_deg is NaN)",
    ) in messages


@pytest.mark.parametrize(
    ("flags", "debug"), [(["-v"], False), (["-vv"], True), (["--verbose", "--verbose"], True)]
)
def test_verbose_shows_the_records_on_stderr(images, tmp_path, flags, debug):
    out = tmp_path / "run"
    # -v may stand after the command too, like --debug
    args = [
        "ingest",
        "images",
        str(images),
        "-o",
        str(out),
        "--camera-info",
        str(images / "camera.yaml"),
        "--timestamps",
        str(images / "timestamps.csv"),
        "-q",
    ]
    result = CliRunner().invoke(app, [*flags[:1], *args, *flags[1:]])
    assert result.exit_code == 0, result.output
    lines = result.stderr.splitlines()
    assert (
        "WARNING routetools.ingest.core: "
        f"{images}: 1 of 5 camera frames could not be decoded and were left out (their "
        "ticks are gaps): frames 2"
    ) in lines
    assert any(
        line.startswith("INFO routetools.ingest.core: ") and "no compass reading" in line
        for line in lines
    )
    assert any(line.startswith("DEBUG ") for line in lines) is debug
    # the handler goes with the command: the next one without -v shows nothing
    again = CliRunner().invoke(app, [*args, "--force"])
    assert again.exit_code == 0 and "routetools.ingest" not in again.stderr
