"""`routetools ingest batch`: many bags, a manifest, a bad bag among them, resuming."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from tests.factories.bags import small_bag

runner = CliRunner()


@pytest.fixture(scope="module")
def bags(tmp_path_factory) -> Path:
    """A folder with two good bags (one a copy of the other) and a broken one."""
    root = tmp_path_factory.mktemp("bags")
    first = small_bag(root, "day1")
    shutil.copy(first, root / "day2.mcap")
    (root / "broken.mcap").write_bytes(b"\x89MCAP0\r\n but then nothing")
    return root


def camera_frames(bag: Path) -> int:
    """Camera messages in a bag, counted with rosbags directly."""
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:
        return sum(
            c.msgcount
            for c in reader.connections
            if c.msgtype.endswith("/Image") or c.msgtype.endswith("/CompressedImage")
        )


def manifest(out: Path) -> list[dict[str, str]]:
    with open(out / "manifest.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def batch(*args: object) -> tuple[int, str]:
    result = runner.invoke(app, ["ingest", "batch", *map(str, args), "-q"])
    return result.exit_code, result.output


def files(directory: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir())}


def test_a_bad_bag_is_reported_and_the_others_are_ingested(bags, tmp_path):
    out = tmp_path / "batch"
    status, output = batch(bags / "*.mcap", bags / "missing.mcap", "-o", out, "--jobs", "2")
    assert status == 1
    rows = manifest(out)
    # the pattern's matches in name order, then the path as given
    assert [(r["input"], r["run"], r["status"]) for r in rows] == [
        (str(bags / "broken.mcap"), "broken", "failed"),
        (str(bags / "day1.mcap"), "day1", "ingested"),
        (str(bags / "day2.mcap"), "day2", "ingested"),
        (str(bags / "missing.mcap"), "missing", "failed"),
    ]
    frames = camera_frames(bags / "day1.mcap")
    assert frames > 0
    assert [r["frames"] for r in rows] == ["", str(frames), str(frames), ""]
    assert all(float(r["seconds"]) >= 0 for r in rows)
    assert "cannot be read" in rows[0]["error"] and "does not exist" in rows[3]["error"]
    assert rows[1]["error"] == "" and int(rows[1]["sightings"]) > 0
    assert f"failed: {bags / 'broken.mcap'}: " in output
    assert sorted(p.name for p in out.iterdir()) == ["day1", "day2", "manifest.csv", "meta.json"]
    # the same run as `ingest bag` writes for the same (absolute) path
    single = tmp_path / "single"
    result = runner.invoke(app, ["ingest", "bag", str(bags / "day1.mcap"), "-o", str(single), "-q"])
    assert result.exit_code == 0, result.output
    assert files(out / "day1") == files(single)


def test_a_batch_resumes_and_force_redoes_it(bags, tmp_path):
    out = tmp_path / "batch"
    assert batch(bags / "day1.mcap", bags / "broken.mcap", "-o", out)[0] == 1
    before = files(out / "day1")
    stamp = (out / "day1" / "frames.parquet").stat().st_mtime_ns
    # complete inputs are skipped; the failed one is tried again; a new one is added
    status, output = batch(bags / "day1.mcap", bags / "broken.mcap", bags / "day2.mcap", "-o", out)
    assert status == 1
    rows = manifest(out)
    assert [r["status"] for r in rows] == ["skipped", "failed", "ingested"]
    assert rows[0]["frames"] == str(camera_frames(bags / "day1.mcap")) and rows[0]["seconds"] == ""
    assert (out / "day1" / "frames.parquet").stat().st_mtime_ns == stamp
    assert "1 ingested, 1 skipped (complete), 1 failed" in output
    # --force ingests it again, to the same bytes
    status, _ = batch(bags / "day1.mcap", "-o", out, "--force")
    assert status == 0
    assert [r["status"] for r in manifest(out)] == ["ingested"]
    assert files(out / "day1") == before


def test_resuming_with_other_options_is_refused(bags, tmp_path):
    out = tmp_path / "batch"
    assert batch(bags / "day1.mcap", "-o", out)[0] == 0
    status, output = batch(bags / "day1.mcap", "-o", out, "--ids", "1-9")
    assert status == 1
    assert output.strip() == (
        f"error: {out} was ingested with other options; give the same "
        "options to resume it, or --force to ingest every input again "
        "with these."
    )
    assert batch(bags / "day1.mcap", "-o", out, "--ids", "1-9", "--force")[0] == 0


@pytest.mark.parametrize(
    ("inputs", "message"),
    [
        (["{bags}/day1.mcap", "{tmp}/other/day1.mcap"], "would both be ingested into day1/"),
        (["{bags}/*.bag"], "no recording matches"),
    ],
)
def test_inputs_that_cannot_make_a_batch(bags, tmp_path, inputs, message):
    (tmp_path / "other").mkdir()
    shutil.copy(bags / "day1.mcap", tmp_path / "other" / "day1.mcap")
    out = tmp_path / "batch"
    status, output = batch(*[i.format(bags=bags, tmp=tmp_path) for i in inputs], "-o", out)
    assert status == 1
    assert output.startswith("error: ") and message in output
    assert len(output.strip().splitlines()) == 1
    assert not out.exists()


def test_a_directory_that_is_no_batch_is_left_alone(bags, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    status, output = batch(bags / "day1.mcap", "-o", out, "--force")
    assert status == 1 and "is not a routetools ingest batch" in output
    assert [p.name for p in out.iterdir()] == ["notes.txt"]
