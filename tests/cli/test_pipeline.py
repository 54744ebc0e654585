"""`routetools pipeline` on the bundled sample recordings: the whole chain, and its edges.

The sample is a simulated foraging run rendered to two bags (see
data/samples/recordings/README.md): in ``out.mcap`` the scout reaches the
resource, in ``back.mcap`` the animat gets home to the base. Those are facts of the
simulation, so a working chain must report both goals reached.
"""

from __future__ import annotations

import html
import json
import os
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.cli.main import app

SAMPLES = sample_path("recordings")
runner = CliRunner()


def _pipeline(out: Path, *args: str) -> object:
    return runner.invoke(app, ["pipeline", *args, "-o", str(out), "--quiet", "--format", "png"])


@pytest.fixture(scope="module")
def done(tmp_path_factory) -> Path:
    """The pipeline on the bundled sample, written to ``result`` (a relative name, as a user
    gives it) from its own working directory."""
    place = tmp_path_factory.mktemp("pipeline")
    previous = Path.cwd()
    os.chdir(place)
    try:
        result = _pipeline(Path("result"))
    finally:
        os.chdir(previous)
    assert result.exit_code == 0, result.output
    return place / "result"


def test_sample_recordings_are_bundled():
    for name in ("out.mcap", "back.mcap"):
        assert (SAMPLES / name).stat().st_size > 0


def test_both_goals_reached_on_the_sample(done):
    summary = json.loads((done / "summary.json").read_text(encoding="utf-8"))
    assert summary["format"] == "routetools.pipeline"
    route = summary["replays"]["replay-route"]
    back = summary["replays"]["replay-back"]
    assert list(route)[:2] == ["followed", "reached_goal"]
    assert route["reached_goal"] is True and route["followed"] is True
    # (whether the mirrored reverse route is followed depends on the bundled recording)
    assert back["reached_goal"] is True and isinstance(back["followed"], bool)
    assert route["scenes"] == summary["route_scenes"] >= 2
    assert back["scenes"] == summary["back_scenes"]
    for name in ("replay-route", "replay-back", "replay-back-predicted"):
        outcome = json.loads((done / name / "outcome.json").read_text(encoding="utf-8"))
        assert outcome["reached_goal"] is True


def test_both_reverse_methods_are_replayed_on_the_return_leg(done):
    summary = json.loads((done / "summary.json").read_text(encoding="utf-8"))
    replays = summary["replays"]
    kinds = {name: (r["route_kind"], r["method"]) for name, r in replays.items()}
    assert kinds == {
        "replay-route": ("direct", None),
        "replay-back": ("reverse", "mirror"),
        "replay-back-predicted": ("reverse", "predicted"),
    }
    assert replays["replay-back-predicted"]["followed"] is True
    assert summary["back_predicted_scenes"] == replays["replay-back-predicted"]["scenes"]
    back = json.loads((done / "back.json").read_text(encoding="utf-8"))
    predicted = json.loads((done / "back-predicted.json").read_text(encoding="utf-8"))
    assert back["meta"]["reverse"]["method"] == "mirror"
    assert predicted["meta"]["reverse"]["method"] == "predicted"
    # the index leads with the two methods, then the sentence taken from the replays
    index = (done / "report" / "index.html").read_text(encoding="utf-8")
    table = index.index("<table")
    assert table < index.index("<ul>")
    for cell in ("mirror (the paper)", "predicted", "scenes recognised", "where lost"):
        assert cell in index[table:]
    mirror = replays["replay-back"]
    recognised = f"{mirror['scenes_recognised']} of {mirror['scenes']}"
    assert recognised in index
    sentence = summary["methods_sentence"]
    assert sentence.startswith("The mirror route (the paper's) was ")
    assert html.escape(sentence, quote=False) in index or html.escape(sentence) in index


def test_chain_equals_the_stage_commands(done, tmp_path, monkeypatch):
    """route.json is what `scene build` makes of out/, back.json what `reverse` makes of it
    (run where the pipeline ran: the route records the run's path as given)."""
    route = tmp_path / "route.json"
    back = tmp_path / "back.json"
    monkeypatch.chdir(done.parent)
    built = runner.invoke(app, ["scene", "build", f"{done.name}/out", "-o", str(route)])
    assert built.exit_code == 0
    assert runner.invoke(app, ["reverse", str(route), "-o", str(back)]).exit_code == 0
    assert route.read_bytes() == (done / "route.json").read_bytes()
    assert back.read_bytes() == (done / "back.json").read_bytes()
    direct = json.loads(route.read_text(encoding="utf-8"))
    assert direct["kind"] == "direct" and direct["goal"] == "resource"
    assert direct["scenes"][-1]["landmarks"][-1]["objects"][-1]["kind"] in {"resource", "landmark"}


def test_report_pages_link_to_files_that_exist(done):
    index = done / "report" / "index.html"
    text = index.read_text(encoding="utf-8")
    links = re.findall(r'href="([^"]+)"', text)
    assert sorted(links) == sorted(
        f"{part}/index.html"
        for part in ("out", "back", "replay-route", "replay-back", "replay-back-predicted")
    )
    for link in links:
        page = (index.parent / link).read_text(encoding="utf-8")
        assert "http://" not in page and "https://" not in page
        for target in re.findall(r'(?:href|src)="([^"]+)"', page):
            assert ((index.parent / link).parent / target).stat().st_size > 0, target


def test_same_input_same_bytes(done, tmp_path, monkeypatch):
    """A second run into ``result`` (as the user names it) from another place gives the
    module's output byte for byte."""
    monkeypatch.chdir(tmp_path)
    assert _pipeline(Path("result")).exit_code == 0
    again = tmp_path / "result"
    files = sorted(p.relative_to(done) for p in done.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(again) for p in again.rglob("*") if p.is_file())
    assert len(files) > 30
    for name in files:
        data = (done / name).read_bytes()
        assert (again / name).read_bytes() == data, name
        # nothing names the temporary directory the output was built in
        assert b".result." not in data and b".tmp" not in data, name


def test_a_run_directory_is_taken_as_it_is(done, tmp_path):
    out = tmp_path / "from-run"
    result = _pipeline(out, str(done / "out"))
    assert result.exit_code == 0, result.output
    scenes = [
        json.loads((d / "route.json").read_text(encoding="utf-8"))["scenes"] for d in (out, done)
    ]
    assert scenes[0] == scenes[1]
    assert not (out / "replay-back").exists()
    assert "reverse route was not replayed" in result.stdout


def test_truncated_bag_leaves_nothing_behind(tmp_path):
    """Cut before its first whole message (a bag cut later is read up to the cut: see
    tests/ingest/test_broken_bags.py)."""
    broken = tmp_path / "broken.mcap"
    data = (SAMPLES / "out.mcap").read_bytes()
    broken.write_bytes(data[:1000])
    out = tmp_path / "result"
    result = _pipeline(out, str(broken))
    assert result.exit_code == 1
    assert result.stderr.startswith("error: ") and result.stderr.count("\n") == 1
    assert "truncated at byte 1000, before its first whole camera frame" in result.stderr
    assert "Traceback" not in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.mcap"]
    assert broken.read_bytes() == data[:1000]


def test_missing_recording_and_existing_output(tmp_path):
    missing = _pipeline(tmp_path / "x", str(tmp_path / "nothing.mcap"))
    assert missing.exit_code == 1
    assert "does not exist" in missing.stderr
    existing = tmp_path / "exists"
    existing.mkdir()
    (existing / "keep.txt").write_text("mine", encoding="utf-8")
    refused = _pipeline(existing)
    assert refused.exit_code == 1
    assert "--force" in refused.stderr
    assert [p.name for p in existing.iterdir()] == ["keep.txt"]


def test_help_shows_the_recordings_defaults():
    """Rich markup must not swallow the arguments' ``[default: ...]`` (it did, unescaped)."""
    result = runner.invoke(app, ["pipeline", "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    text = " ".join(result.output.split())
    assert "[default: the bundled sample out.mcap]" in text
    assert "[default with the bundled sample: its back.mcap]" in text
    assert "[OUT_RECORDING] [BACK_RECORDING]" in text


def _result(followed: bool, losses: tuple[tuple[int, int], ...]) -> object:
    from routetools.replay.records import Ending, Loss, ReplayResult

    return ReplayResult(
        scene_count=5,
        timeline=(),
        recognised=(),
        ending=Ending.REACHED_GOAL,
        goal_tick=678,
        goal_how="event",
        losses=tuple(Loss(scene, tick, "why") for scene, tick in losses),
        followed=followed,
    )


def test_a_verdict_says_whether_a_lost_route_was_found_again():
    """The demo's predicted route, lost at scene 0 and recognised again up to the base, once
    read "followed; ... lost on the way at scene 0": the words now say which it was."""
    from routetools.model import Goal, Route, RouteKind
    from routetools.pipeline import verdict, where_lost

    back = Route(kind=RouteKind.REVERSE, goal=Goal.BASE, scenes=())
    again = _result(True, ((0, 61),))
    assert verdict(back, again) == (
        "followed; the log reached the base at tick 678 (the route was lost at scene 0, "
        "tick 61 and found again)"
    )
    assert where_lost(again) == "scene 0, tick 61 (found again)"
    lost = _result(False, ((2, 674),))
    assert verdict(back, lost) == (
        "not followed; the log reached the base at tick 678, but the route was lost at "
        "scene 2, tick 674"
    )
    assert where_lost(lost) == "scene 2, tick 674"
    clean = _result(True, ())
    assert verdict(back, clean) == "followed; the log reached the base at tick 678"
    assert where_lost(clean) == "-"
