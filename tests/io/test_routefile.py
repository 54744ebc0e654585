"""The route loader: every kind of bad input is rejected with its path, as our error."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from routetools.api import sample_path
from routetools.errors import FileFormatError, RouteToolsError, ValidationError
from routetools.io.files import MAX_DOCUMENT_BYTES
from routetools.io.routefile import dumps_route, load_route, parse_route, route_schema

SAMPLE = sample_path("route.json")
GOOD = json.loads(SAMPLE.read_text(encoding="utf-8"))


def problems_of(document) -> list[str]:
    with pytest.raises(ValidationError) as info:
        parse_route(json.dumps(document), "t.json")
    return info.value.problems


def mutated(fn):
    doc = copy.deepcopy(GOOD)
    fn(doc)
    return doc


def test_sample_round_trips_byte_for_byte():
    route = load_route(SAMPLE)
    text = dumps_route(route)
    assert json.loads(text) == GOOD
    assert dumps_route(parse_route(text, "again")) == text


def test_bad_dir_deg_is_reported_with_exact_path():
    doc = mutated(
        lambda d: d["scenes"][3]["landmarks"][0]["objects"][0]["left"].update(dir_deg="abc")
    )
    assert problems_of(doc) == [
        "scenes[3].landmarks[0].objects[0].left.dir_deg: expected a number in [-180, 180), "
        'got "abc"'
    ]


def test_every_problem_is_reported():
    def breakit(d):
        d["scenes"][0]["heading_deg"] = 360
        d["scenes"][1]["t_end"] = 5  # < t_start 120
        d["scenes"][2]["landmarks"][0]["objects"][0]["kind"] = "tree"
        d["scenes"][2]["landmarks"][1]["objects"][0]["center"]["dist"] = -1
        d["extra"] = 1

    found = problems_of(mutated(breakit))
    assert found == [
        "scenes[0].heading_deg: expected a number in [0, 360), got 360",
        'scenes[2].landmarks[0].objects[0].kind: expected one of "landmark" | "resource" | '
        '"base", got "tree"',
        "scenes[2].landmarks[1].objects[0].center.dist: expected a number >= 0, got -1",
        "extra: unknown key (allowed: format, version, kind, goal, meta, scenes)",
        "scenes[1].t_end: expected >= t_start (120), got 5",
    ]


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (lambda d: d.update(format="other"), 'format: expected "routetools.route", got "other"'),
        (lambda d: d.update(version=2), "version: expected 1, got 2"),
        (lambda d: d.pop("version"), "version: missing (expected 1)"),
        (
            lambda d: d.update(kind="sideways"),
            'kind: expected one of "direct" | "reverse", got "sideways"',
        ),
        (lambda d: d.update(scenes=[]), "scenes: expected a list of at least 1 item, got []"),
        (lambda d: d["scenes"][0].pop("compass_deg"), "scenes[0].compass_deg: missing"),
        (
            lambda d: d["scenes"][0].update(t_start=1.5),
            "scenes[0].t_start: expected an integer >= 0, got 1.5",
        ),
        (
            lambda d: d["scenes"][0].update(t_start=True),
            "scenes[0].t_start: expected an integer >= 0, got true",
        ),
        (
            lambda d: d["scenes"][2].update(t_start=100),
            "scenes[2].t_start: expected >= the previous scene's t_start (120), got 100",
        ),
        (
            lambda d: d["scenes"][1]["landmarks"][0].update(bypass=None),
            "scenes[1].landmarks: expected exactly one landmark with a bypass (the reference), "
            "got 0",
        ),
        (
            lambda d: d["scenes"][0]["landmarks"][0].update(bypass="left"),
            "scenes[0].landmarks: expected exactly one landmark with a bypass (the reference), "
            "got 2",
        ),
        (
            lambda d: d["scenes"][1]["landmarks"][0]["objects"][0].update(id=None),
            "scenes[1].landmarks[0].objects[0].id: expected an integer marker id or a non-empty "
            "string, got null",
        ),
        (
            lambda d: d["scenes"][1]["landmarks"][0]["objects"][0].update(left=None),
            "scenes[1].landmarks[0].objects[0]: expected left, center and right all given or "
            "all null",
        ),
        (
            lambda d: d["scenes"][1]["landmarks"][0]["objects"][0].update(
                left=None, center=None, right=None
            ),
            "scenes[1].landmarks[0].objects[0]: edges may be null only for the base object of a "
            'base scene (kind "base" in a landmark with bypass "none")',
        ),
        (lambda d: d.update(meta=[]), "meta: expected an object, got []"),
    ],
)
def test_each_bad_field(change, expected):
    assert expected in problems_of(mutated(change))


def test_document_must_be_an_object():
    assert problems_of([1, 2]) == ["(document): expected an object, got [1, 2]"]


@pytest.mark.parametrize("constant", ["NaN", "Infinity", "-Infinity"])
def test_nan_and_infinity_rejected(constant):
    text = SAMPLE.read_text(encoding="utf-8")
    text = text.replace('"heading_deg": 40.0', f'"heading_deg": {constant}')
    with pytest.raises(FileFormatError, match=f"{constant} is not allowed"):
        parse_route(text, "t.json")


def test_truncated_json(tmp_path):
    path = tmp_path / "cut.json"
    data = SAMPLE.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError, match="truncated"):
        load_route(path)


def test_non_utf8(tmp_path):
    path = tmp_path / "latin1.json"
    path.write_bytes(
        SAMPLE.read_text(encoding="utf-8").replace("hand-made", "caf\u00e9").encode("latin-1")
    )
    with pytest.raises(FileFormatError, match="not UTF-8"):
        load_route(path)


def test_duplicate_keys(tmp_path):
    with pytest.raises(FileFormatError, match='duplicate key "kind"'):
        parse_route('{"kind": "direct", "kind": "reverse"}', "dup.json")


def test_too_large(tmp_path):
    path = tmp_path / "big.json"
    with path.open("wb") as handle:
        handle.truncate(MAX_DOCUMENT_BYTES + 1)
    with pytest.raises(FileFormatError, match="more than the limit"):
        load_route(path)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(FileFormatError, match="does not exist"):
        load_route(tmp_path / "nope.json")
    with pytest.raises(FileFormatError, match="is a directory"):
        load_route(tmp_path)


def test_all_errors_share_the_base_class():
    assert issubclass(FileFormatError, RouteToolsError)
    assert issubclass(ValidationError, RouteToolsError)


def test_committed_schema_is_current():
    committed = Path(__file__).resolve().parents[2] / "docs" / "schema" / "routetools.route.v1.json"
    assert json.loads(committed.read_text(encoding="utf-8")) == route_schema()


def test_schema_agrees_with_an_independent_validator():
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.validate(GOOD, route_schema())
    bad = mutated(lambda d: d["scenes"][0].update(heading_deg=400))
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, route_schema())


def test_schema_accepts_sample_structure():
    """Walk the sample with the schema by hand: every key it uses is declared."""
    schema = route_schema()
    assert set(GOOD) == set(schema["properties"])
    scene = schema["properties"]["scenes"]["items"]
    assert set(GOOD["scenes"][0]) == set(scene["properties"])
    landmark = scene["properties"]["landmarks"]["items"]
    obj = landmark["properties"]["objects"]["items"]
    assert set(GOOD["scenes"][0]["landmarks"][0]["objects"][0]) == set(obj["properties"])
    assert scene["properties"]["heading_deg"] == {
        "description": "Movement direction on the segment, clockwise from north.",
        "type": "number",
        "minimum": 0,
        "exclusiveMaximum": 360,
    }
