"""The ``routetools.world`` file format, version 1 (YAML): validation, reading, writing.

The records are in :mod:`routetools.model.world` (coordinates in cells, origin at the
bottom-left corner, ``+y`` north, every object a disc). The format is described once in
:data:`WORLD_SPEC`; the validator and the published JSON Schema (``routetools schema
world``) both derive from it. Cross-field rules (objects inside the field, discs that do
not overlap) are checked in :func:`validate_world_document`.
"""

from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.errors import FileFormatError, SimError, ValidationError
from routetools.io.files import parse_as, read_text
from routetools.io.spec import (
    AnyOf,
    Array,
    Const,
    Field,
    Integer,
    Number,
    Object,
    String,
    header_problems,
    items_of,
    join_path,
)
from routetools.model.world import AnimatConfig, Disc, World, WorldLandmark

if TYPE_CHECKING:
    from routetools.model.run import Run

WORLD_FORMAT = "routetools.world"
WORLD_VERSION = 1


ANIMAT_KEYS: dict[str, str] = {
    "fov_deg": "fov_deg",
    "range": "range_cells",
    "speed": "speed_cells_per_tick",
    "turn_deg": "turn_deg_per_tick",
    "radius": "radius_cells",
    "compass_noise_deg": "compass_noise_deg",
    "bearing_noise_deg": "bearing_noise_deg",
    "distance_noise": "distance_noise",
    "odometry_noise": "odometry_noise",
    "odometry_bias": "odometry_bias",
    "odometry_drift_deg": "odometry_drift_deg",
    "odometry_drift_ticks": "odometry_drift_ticks",
}
"""World-file key -> :class:`AnimatConfig` field."""


_POSITIVE = Number(minimum_exclusive=0)
_COORD = Number(minimum=0)

DISC_SPEC = Object(
    {
        "x": Field(_COORD, description="Centre, cells from the left edge."),
        "y": Field(_COORD, description="Centre, cells from the bottom edge."),
        "radius": Field(_POSITIVE, description="Radius in cells."),
    }
)
LANDMARK_SPEC = Object(
    {
        "id": Field(
            AnyOf((Integer(minimum=0), String()), "an integer id >= 0 or a non-empty string"),
            description="Marker id or colour; identical ids are allowed.",
        ),
        "x": Field(_COORD),
        "y": Field(_COORD),
        "radius": Field(_POSITIVE),
    }
)
_DEFAULTS = AnimatConfig()
ANIMAT_SPEC = Object(
    {
        "fov_deg": Field(
            Number(minimum_exclusive=0, maximum=360),
            required=False,
            description=f"Locator sector, degrees (default {_DEFAULTS.fov_deg:g}).",
        ),
        "range": Field(
            _POSITIVE,
            required=False,
            description=f"Locator range, cells (default {_DEFAULTS.range_cells:g}).",
        ),
        "speed": Field(
            _POSITIVE,
            required=False,
            description=f"Cells per tick (default {_DEFAULTS.speed_cells_per_tick:g}).",
        ),
        "turn_deg": Field(
            Number(minimum_exclusive=0, maximum=180),
            required=False,
            description=f"Degrees per tick (default {_DEFAULTS.turn_deg_per_tick:g}).",
        ),
        "radius": Field(
            _POSITIVE,
            required=False,
            description=f"Body radius, cells (default {_DEFAULTS.radius_cells:g}).",
        ),
        "compass_noise_deg": Field(
            _COORD,
            required=False,
            description=(
                "Standard deviation of the compass, degrees, drawn every tick "
                f"(default {_DEFAULTS.compass_noise_deg:g})."
            ),
        ),
        "bearing_noise_deg": Field(
            _COORD,
            required=False,
            description=(
                "Standard deviation of locator bearings, degrees "
                f"(default {_DEFAULTS.bearing_noise_deg:g})."
            ),
        ),
        "distance_noise": Field(
            Number(minimum=0, maximum=0.5),
            required=False,
            description=(
                "Relative standard deviation of locator distances "
                f"(default {_DEFAULTS.distance_noise:g})."
            ),
        ),
        "odometry_noise": Field(
            Number(minimum=0, maximum=0.5),
            required=False,
            description=(
                "Relative standard deviation of the odometer's reading, drawn every tick "
                f"(default {_DEFAULTS.odometry_noise:g})."
            ),
        ),
        "odometry_bias": Field(
            Number(minimum=0, maximum=0.5),
            required=False,
            description=(
                "Relative standard deviation of the odometer's scale error, drawn once per "
                f"run (default {_DEFAULTS.odometry_bias:g})."
            ),
        ),
        "odometry_drift_deg": Field(
            Number(minimum=0, maximum=90),
            required=False,
            description=(
                "Standard deviation of the slowly wandering direction error of path "
                f"integration, degrees (default {_DEFAULTS.odometry_drift_deg:g})."
            ),
        ),
        "odometry_drift_ticks": Field(
            _POSITIVE,
            required=False,
            description=(
                "Correlation time of that direction error, ticks "
                f"(default {_DEFAULTS.odometry_drift_ticks:g})."
            ),
        ),
    }
)
WORLD_SPEC = Object(
    {
        "format": Field(Const(WORLD_FORMAT)),
        "version": Field(Const(WORLD_VERSION)),
        "name": Field(String(), description="Short name used in results."),
        "size": Field(Array(_POSITIVE, exact_items=2), description="[width, height] in cells."),
        "base": Field(DISC_SPEC, description="Where every pass starts and ends."),
        "resource": Field(DISC_SPEC, description="The target of the search."),
        "landmarks": Field(Array(LANDMARK_SPEC), description="Recognisable objects."),
        "obstacles": Field(
            Array(DISC_SPEC), required=False, description="Objects to go around, not recognised."
        ),
        "animat": Field(ANIMAT_SPEC, required=False, description="Body and sensors."),
    },
    title="routetools.world version 1",
)


def world_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the world format, generated from WORLD_SPEC."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://routetools.invalid/schema/routetools.world.v1.json",
        **WORLD_SPEC.schema(),
    }


def _disc_of(value: Any) -> tuple[float, float, float] | None:
    if not isinstance(value, dict):
        return None
    try:
        x, y, r = (value[k] for k in ("x", "y", "radius"))
    except KeyError:
        return None
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in (x, y, r)):
        return float(x), float(y), float(r)
    return None


def validate_world_document(document: Any) -> list[str]:
    """Every problem of a parsed world document, each as ``path: message``."""
    problems = header_problems(document, WORLD_FORMAT, WORLD_VERSION)
    if problems:
        return problems
    WORLD_SPEC.check(document, "", problems)
    if not isinstance(document, dict):
        return problems
    size = document.get("size")
    width = height = None
    if (
        isinstance(size, list)
        and len(size) == 2
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in size)
    ):
        width, height = float(size[0]), float(size[1])
    discs: list[tuple[str, tuple[float, float, float]]] = []
    for key in ("base", "resource"):
        disc = _disc_of(document.get(key))
        if disc is not None:
            discs.append((key, disc))
    for key in ("landmarks", "obstacles"):
        for index, item in enumerate(items_of(document, key)):
            disc = _disc_of(item)
            if disc is not None:
                discs.append((join_path(key, index), disc))
    for path, (x, y, r) in discs:
        if (
            width is not None
            and height is not None
            and (x - r < 0 or y - r < 0 or x + r > width or y + r > height)
        ):
            problems.append(
                f"{path}: expected a disc inside the {width:g} x {height:g} field, "
                f"got centre ({x:g}, {y:g}) radius {r:g}"
            )
    for i, (path_a, (xa, ya, ra)) in enumerate(discs):
        for path_b, (xb, yb, rb) in discs[i + 1 :]:
            if math.hypot(xa - xb, ya - yb) < ra + rb:
                problems.append(f"{path_b}: overlaps {path_a}; move one of them apart")
    return problems


def world_from_document(document: Any, source: str = "the world document") -> World:
    """Validate a parsed world document (a YAML file's or the ``world`` of a run's
    ``meta.json``) and build its :class:`World`.

    Raises:
        ValidationError: every problem of the document, under ``source``.
    """
    problems = validate_world_document(document)
    if problems:
        raise ValidationError(source, problems)

    def disc(d: dict[str, Any]) -> Disc:
        return Disc(float(d["x"]), float(d["y"]), float(d["radius"]))

    animat_doc = document.get("animat") or {}
    animat = AnimatConfig(**{ANIMAT_KEYS[k]: float(v) for k, v in animat_doc.items()})
    return World(
        name=str(document["name"]),
        width_cells=float(document["size"][0]),
        height_cells=float(document["size"][1]),
        base=disc(document["base"]),
        resource=disc(document["resource"]),
        landmarks=tuple(WorldLandmark(id=lm["id"], disc=disc(lm)) for lm in document["landmarks"]),
        obstacles=tuple(disc(o) for o in document.get("obstacles") or ()),
        animat=animat,
    )


def run_world(run: Run) -> World | None:
    """The world of a simulated run (``run.meta["world"]``, a ``routetools.world`` document
    with every default filled in); ``None`` for a run without one (a recording).

    Raises:
        ValidationError: ``meta["world"]`` is there but not a world document.
    """
    document = run.meta.get("world")
    if document is None:
        return None
    where = run.path / "meta.json" if run.path is not None else "the run's meta.json"
    return world_from_document(document, f"the world in {where}")


def parse_world(text: str, source: str) -> World:
    """Parse and validate world YAML text; raise with every problem found.

    Raises:
        ValidationError: the YAML cannot be parsed (with its line) or breaks the format.
    """
    import yaml

    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1} column {mark.column + 1}" if mark is not None else "?"
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        message = f"(document): not valid YAML at {where}: {problem}"
        raise ValidationError(source, [message]) from err
    except (ValueError, TypeError, OverflowError, RecursionError) as err:
        # a scalar that does not convert (2021-13-45, !!int x), or nesting too deep
        raise ValidationError(source, [f"(document): not valid YAML: {err}"]) from err
    return world_from_document(document, source)


def load_world(path: Path) -> World:
    """Read, validate and return the world stored at ``path``."""
    text = read_text(Path(path), "world file")
    if not text.strip():
        raise FileFormatError(
            f"world file {path} is empty; a routetools.world YAML document was expected."
        )
    return parse_as(path, text, WORLD_FORMAT, parse_world)


def _disc_document(d: Disc) -> dict[str, float]:
    return {"x": d.x, "y": d.y, "radius": d.radius_cells}


def world_document(world: World) -> dict[str, Any]:
    """The world as a plain document with every default filled in (for ``meta.json``)."""
    animat = asdict(world.animat)
    return {
        "format": WORLD_FORMAT,
        "version": WORLD_VERSION,
        "name": world.name,
        "size": [world.width_cells, world.height_cells],
        "base": _disc_document(world.base),
        "resource": _disc_document(world.resource),
        "landmarks": [{"id": lm.id, **_disc_document(lm.disc)} for lm in world.landmarks],
        "obstacles": [_disc_document(o) for o in world.obstacles],
        "animat": {key: animat[name] for key, name in ANIMAT_KEYS.items()},
    }


def dumps_world(world: World) -> str:
    """The world as YAML text that :func:`parse_world` reads back."""
    import yaml

    text = yaml.safe_dump(world_document(world), sort_keys=False, default_flow_style=None)
    problems = validate_world_document(yaml.safe_load(text))
    if problems:
        raise ValidationError("the world to be written", problems)
    return text


def check_world(world: World) -> World:
    """Re-validate a world built in code (e.g. by the generator); return it unchanged."""
    problems = validate_world_document(world_document(world))
    if problems:
        raise SimError(f"the world {world.name!r} is not valid: {problems[0]}.")
    return world
