"""A broken-bag corpus made from real recordings: cut at every 10 %, one flipped byte in a
chunk. Ingest reads what it can and says how many frames failed, or refuses in one sentence
(exit 1); it never crashes and never leaves anything behind."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.cli.main import app

SAMPLES = sample_path()
BAGS = [  # (path under ../shared/realdata, or the bundled sample; the file inside a directory)
    ("fiducials/aruco_marker.bag", None),
    ("fiducials/fiducial_board_611.bag", None),
    ("rosbagjs/example-lz4.bag", None),
    ("robot_localization/test2.bag", None),
    ("rosbag2/sqlite3_talker", ".db3"),
    ("rosbag2/mcap_talker", ".mcap"),
    ("sample:out.mcap", None),
]
runner = CliRunner()


def chunk_middle(path: Path) -> int:
    """The offset of a byte in the middle of the recording's first chunk (ROS 1, MCAP), or
    of the file (sqlite3 pages)."""
    data = path.read_bytes()
    if path.suffix == ".bag":
        from rosbags.rosbag1 import Reader

        reader = Reader(path)
        reader.open()
        try:
            pos = reader.chunk_infos[0].pos
        finally:
            reader.close()
        header_len = int.from_bytes(data[pos : pos + 4], "little")
        start = pos + 4 + header_len + 4
        data_len = int.from_bytes(data[start - 4 : start], "little")
        return start + data_len // 2
    if path.suffix == ".mcap":
        from mcap.reader import make_reader

        with path.open("rb") as handle:
            summary = make_reader(handle).get_summary()
        chunk = summary.chunk_indexes[0]
        return chunk.chunk_start_offset + chunk.chunk_length // 2
    return len(data) // 2


def corpus(realdata: Path, tmp: Path) -> list[tuple[str, Path]]:
    """(what, path) of every broken copy: 10 % .. 90 % of the bytes, and one flipped byte."""
    out = []
    for name, inner in BAGS:
        source = (
            SAMPLES / "recordings" / name[7:] if name.startswith("sample:") else realdata / name
        )
        for case in [*(f"cut {p}%" for p in range(10, 100, 10)), "flipped byte"]:
            target = tmp / f"{len(out):03d}" / source.name
            target.parent.mkdir(parents=True)
            if source.is_dir():
                shutil.copytree(source, target)
                broken = next(p for p in target.iterdir() if p.suffix == inner)
            else:
                shutil.copy(source, target)
                broken = target
            broken.chmod(0o644)
            data = bytearray(broken.read_bytes())
            if case == "flipped byte":
                data[chunk_middle(broken)] ^= 0x10
            else:
                del data[len(data) * int(case[4:-1]) // 100 :]
            broken.write_bytes(bytes(data))
            out.append((f"{name} {case}", target))
    return out


def test_broken_bags_never_crash_ingest(realdata, tmp_path):
    outcomes = []
    for what, bag in corpus(realdata, tmp_path / "corpus"):
        out = tmp_path / "runs" / bag.parent.name
        before = sorted(p.name for p in bag.parent.iterdir())
        result = runner.invoke(app, ["ingest", "bag", str(bag), "-o", str(out), "-q"])
        assert result.exception is None or isinstance(result.exception, SystemExit), (
            what,
            result.exception,
        )
        assert "Traceback" not in result.output, what
        assert result.exit_code in (0, 1), (what, result.output)
        lines = result.stderr.splitlines()
        if result.exit_code == 1:
            assert len(lines) == 1 and lines[0].startswith("error: "), (what, result.stderr)
            assert not out.exists()
        else:
            assert lines[0].startswith(f"wrote {out}: "), (what, result.stderr)
            assert out.is_dir()
        assert sorted(p.name for p in bag.parent.iterdir()) == before  # input untouched
        outcomes.append((what, result.exit_code, result.stderr))
    assert len(outcomes) == 70
    # the rendered sample's flipped byte spoils one PNG frame: the rest is read, and said so
    _, code, said = next(o for o in outcomes if o[0] == "sample:out.mcap flipped byte")
    assert code == 0 and re.search(r": \d+ frames, 1 failed to decode", said), said
    leftovers = [p for p in (tmp_path / "runs").rglob(".*")] if (tmp_path / "runs").exists() else []
    assert leftovers == []


@pytest.mark.parametrize("percent", [30, 70])
def test_cut_rendered_bag_reads_or_refuses_in_a_sentence(tmp_path, percent):
    """The bundled sample (a multi-frame MCAP bag), cut: no half-written run either way."""
    data = (SAMPLES / "recordings" / "out.mcap").read_bytes()
    bag = tmp_path / "cut.mcap"
    bag.write_bytes(data[: len(data) * percent // 100])
    out = tmp_path / "run"
    result = runner.invoke(app, ["ingest", "bag", str(bag), "-o", str(out), "-q"])
    assert result.exit_code in (0, 1) and "Traceback" not in result.output
    assert (result.exit_code == 0) == out.is_dir()
