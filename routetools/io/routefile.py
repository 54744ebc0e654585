"""The ``routetools.route`` file format, version 1 (JSON): validation, loading, writing.

The format is described once, in :data:`ROUTE_SPEC`; the validator and the published JSON
Schema (``routetools schema route``) are both derived from it. Cross-field rules that a
JSON Schema cannot express (exactly one reference landmark per scene, ticks that never go
back, edges only missing on the base object) are checked in :func:`validate_route_document`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeGuard

from routetools.errors import ValidationError
from routetools.io.files import (
    atomic_directory,
    dump_json,
    parse_as,
    parse_json,
    read_text,
    write_file_atomic,
)
from routetools.io.spec import (
    AnyOf,
    Array,
    Const,
    Field,
    FreeObject,
    Integer,
    Nullable,
    Number,
    Object,
    String,
    header_problems,
    items_of,
    join_path,
)
from routetools.model import (
    Bypass,
    Edge,
    Goal,
    Landmark,
    ObjectKind,
    Route,
    RouteKind,
    Scene,
    SceneObject,
)

ROUTE_FORMAT = "routetools.route"
ROUTE_VERSION = 1

EDGE_SPEC = Object(
    {
        "dir_deg": Field(
            Number(minimum=-180, maximum_exclusive=180),
            description="Bearing relative to the heading, degrees, clockwise positive.",
        ),
        "dist": Field(Number(minimum=0), description="Distance in cells."),
    }
)

OBJECT_SPEC = Object(
    {
        "id": Field(
            AnyOf((Integer(), String()), "an integer marker id or a non-empty string"),
            description='Marker id (integer) or a name such as "base" or "red".',
        ),
        "kind": Field(String(tuple(k.value for k in ObjectKind))),
        "left": Field(Nullable(EDGE_SPEC), description="Left edge as seen."),
        "center": Field(Nullable(EDGE_SPEC), description="Centre."),
        "right": Field(Nullable(EDGE_SPEC), description="Right edge as seen."),
    }
)

LANDMARK_SPEC = Object(
    {
        "bypass": Field(
            Nullable(String(tuple(b.value for b in Bypass))),
            description=(
                'null: not the reference landmark; "left"/"right": the reference, gone '
                'around on that side; "none": the reference is the goal object itself.'
            ),
        ),
        "objects": Field(Array(OBJECT_SPEC, min_items=1), description="Left to right."),
    }
)

SCENE_SPEC = Object(
    {
        "t_start": Field(Integer(minimum=0), description="Tick at the segment's start."),
        "t_end": Field(Integer(minimum=0), description="Tick at its end, >= t_start."),
        "heading_deg": Field(
            Number(minimum=0, maximum_exclusive=360),
            description="Movement direction on the segment, clockwise from north.",
        ),
        "compass_deg": Field(
            Number(minimum=0, maximum_exclusive=360),
            description="Compass reading when the scene was memorised.",
        ),
        "landmarks": Field(Array(LANDMARK_SPEC, min_items=1), description="Left to right."),
    }
)

ROUTE_SPEC = Object(
    {
        "format": Field(Const(ROUTE_FORMAT)),
        "version": Field(Const(ROUTE_VERSION)),
        "kind": Field(String(tuple(k.value for k in RouteKind))),
        "goal": Field(String(tuple(g.value for g in Goal))),
        "meta": Field(FreeObject(), description="Free-form provenance."),
        "scenes": Field(Array(SCENE_SPEC, min_items=1)),
    },
    title="routetools.route version 1",
)


def route_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the route format, generated from ROUTE_SPEC."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://routetools.invalid/schema/routetools.route.v1.json",
        **ROUTE_SPEC.schema(),
    }


def validate_route_document(document: Any) -> list[str]:
    """Every problem of a parsed route document, each as ``path: message``."""
    problems = header_problems(document, ROUTE_FORMAT, ROUTE_VERSION)
    if problems:
        return problems
    ROUTE_SPEC.check(document, "", problems)
    previous_start: int | None = None
    for s_index, scene in enumerate(items_of(document, "scenes")):
        path = join_path("scenes", s_index)
        if not isinstance(scene, dict):
            continue
        start, end = scene.get("t_start"), scene.get("t_end")
        if _is_int(start) and _is_int(end) and end < start:
            problems.append(f"{path}.t_end: expected >= t_start ({start}), got {end}")
        if _is_int(start):
            if previous_start is not None and start < previous_start:
                problems.append(
                    f"{path}.t_start: expected >= the previous scene's t_start "
                    f"({previous_start}), got {start}"
                )
            previous_start = start
        landmarks = items_of(scene, "landmarks")
        references = [
            i for i, lm in enumerate(landmarks) if isinstance(lm, dict) and lm.get("bypass")
        ]
        if landmarks and len(references) != 1:
            problems.append(
                f"{path}.landmarks: expected exactly one landmark with a bypass "
                f"(the reference), got {len(references)}"
            )
        for l_index, landmark in enumerate(landmarks):
            for o_index, obj in enumerate(items_of(landmark, "objects")):
                if not isinstance(obj, dict):
                    continue
                opath = f"{path}.landmarks[{l_index}].objects[{o_index}]"
                edges = [obj.get(k) for k in ("left", "center", "right")]
                missing = [e is None for e in edges]
                if any(missing) and not all(missing):
                    problems.append(
                        f"{opath}: expected left, center and right all given or all null"
                    )
                elif all(missing) and not (
                    obj.get("kind") == "base" and landmark.get("bypass") == "none"
                ):
                    problems.append(
                        f"{opath}: edges may be null only for the base object of a base "
                        'scene (kind "base" in a landmark with bypass "none")'
                    )
    return problems


def _is_int(value: object) -> TypeGuard[int]:
    return isinstance(value, int) and not isinstance(value, bool)


def _edge(data: dict[str, Any] | None) -> Edge | None:
    if data is None:
        return None
    return Edge(float(data["dir_deg"]), float(data["dist"]))


def route_from_document(document: dict[str, Any]) -> Route:
    """Build a :class:`Route` from a document that passed validation."""
    scenes = tuple(
        Scene(
            t_start_tick=s["t_start"],
            t_end_tick=s["t_end"],
            heading_deg=float(s["heading_deg"]),
            compass_deg=float(s["compass_deg"]),
            landmarks=tuple(
                Landmark(
                    objects=tuple(
                        SceneObject(
                            id=o["id"],
                            kind=ObjectKind(o["kind"]),
                            left=_edge(o["left"]),
                            center=_edge(o["center"]),
                            right=_edge(o["right"]),
                        )
                        for o in lm["objects"]
                    ),
                    bypass=Bypass(lm["bypass"]) if lm["bypass"] is not None else None,
                )
                for lm in s["landmarks"]
            ),
        )
        for s in document["scenes"]
    )
    return Route(
        kind=RouteKind(document["kind"]),
        goal=Goal(document["goal"]),
        scenes=scenes,
        meta=dict(document["meta"]),
    )


def _edge_document(edge: Edge | None) -> dict[str, float] | None:
    if edge is None:
        return None
    return {"dir_deg": edge.dir_deg, "dist": edge.dist_cells}


def route_to_document(route: Route) -> dict[str, Any]:
    """The JSON document of a route, keys in the format's order."""
    return {
        "format": ROUTE_FORMAT,
        "version": ROUTE_VERSION,
        "kind": route.kind.value,
        "goal": route.goal.value,
        "meta": route.meta,
        "scenes": [
            {
                "t_start": scene.t_start_tick,
                "t_end": scene.t_end_tick,
                "heading_deg": scene.heading_deg,
                "compass_deg": scene.compass_deg,
                "landmarks": [
                    {
                        "bypass": lm.bypass.value if lm.bypass is not None else None,
                        "objects": [
                            {
                                "id": obj.id,
                                "kind": obj.kind.value,
                                "left": _edge_document(obj.left),
                                "center": _edge_document(obj.center),
                                "right": _edge_document(obj.right),
                            }
                            for obj in lm.objects
                        ],
                    }
                    for lm in scene.landmarks
                ],
            }
            for scene in route.scenes
        ],
    }


def parse_route(text: str, source: str) -> Route:
    """Parse and validate route JSON text; raise with every problem found."""
    document = parse_json(text, source)
    problems = validate_route_document(document)
    if problems:
        raise ValidationError(source, problems)
    return route_from_document(document)


def load_route(path: Path) -> Route:
    """Read, validate and return the route stored at ``path``."""
    return parse_as(path, read_text(path, "route file"), ROUTE_FORMAT, parse_route)


def dumps_route(route: Route) -> str:
    """The route as deterministic JSON text (validated before it is returned)."""
    document = route_to_document(route)
    problems = validate_route_document(document)
    if problems:
        raise ValidationError("the route to be written", problems)
    return dump_json(document)


LEGS_FORMAT = "routetools.legs"
LEGS_VERSION = 1


def leg_file_names(count: int) -> list[str]:
    """The route files of a directory of legs: ``route-1.json``, ``route-2.json``, ..."""
    return [f"route-{k}.json" for k in range(1, count + 1)]


def write_route(path: Path, route: Route, force: bool = False) -> None:
    """Write one route file atomically."""
    write_file_atomic(Path(path), dumps_route(route), force=force)


def write_legs_dir(out_dir: Path, routes: list[Route], force: bool = False) -> None:
    """Write one route file per leg (:func:`leg_file_names`) and ``summary.json`` (each
    file's pass and ticks) into ``out_dir``, atomically."""
    names = leg_file_names(len(routes))
    with atomic_directory(Path(out_dir), force=force) as tmp:
        for name, route in zip(names, routes, strict=True):
            (tmp / name).write_text(dumps_route(route), encoding="utf-8")
        legs = [
            {"route": name, "pass": r.meta["pass"], "ticks": r.meta["window_ticks"]}
            for name, r in zip(names, routes, strict=True)
        ]
        summary = {"format": LEGS_FORMAT, "version": LEGS_VERSION, "legs": legs}
        (tmp / "summary.json").write_text(dump_json(summary), encoding="utf-8")
