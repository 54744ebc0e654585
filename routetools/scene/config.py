"""The ordinal scales, matcher weights and segmentation parameters of scene work.

Everything is in conventional units: distances in cells (the robot's characteristic
length), bearings in degrees relative to the heading (positive clockwise), time in ticks.
Real measurements are converted with :func:`metres_to_cells` and :func:`seconds_to_ticks`,
using the run's ``cell_m`` and ``tick_s``.

Scales (upper bounds are inclusive; see ``docs/scene.md``):

- distance: ``very close`` <= ``delta_cells`` (Delta, the grouping distance) < ``close`` <=
  ``close_max_cells`` < ``medium`` <= ``medium_max_cells`` < ``far``;
- direction, by the absolute bearing ``|dir_deg|`` and its sign (negative = left):
  ``ahead`` <= ``ahead_max_deg`` < ``slightly left/right`` <= ``slight_max_deg`` <
  ``left/right`` <= ``side_max_deg`` < ``far left/right`` <= ``far_side_max_deg`` < ``behind``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from routetools.errors import FileFormatError, Param, SceneError, ValidationError
from routetools.io.files import parse_yaml, read_text
from routetools.model import wrap_dir_deg

DISTANCE_CATEGORIES: tuple[str, ...] = ("very close", "close", "medium", "far")
"""Distance categories, nearest first (their index is the ordinal value)."""

DIRECTION_CATEGORIES: tuple[str, ...] = (
    "behind",
    "far left",
    "left",
    "slightly left",
    "ahead",
    "slightly right",
    "right",
    "far right",
)
"""Direction categories; :meth:`SceneConfig.direction_index` maps them to -4..3 (behind = -4)."""

_DIRECTION_BY_INDEX = {
    -4: "behind",
    -3: "far left",
    -2: "left",
    -1: "slightly left",
    0: "ahead",
    1: "slightly right",
    2: "right",
    3: "far right",
    4: "behind",
}


PASSED_CONE_DEG = 60.0
"""The default of the scout's ``passed_cone_deg`` (:func:`routetools.scene.scout_rules.behind`),
both the animat's (``ControlConfig``) and route building's (:class:`SceneConfig`)."""
LOST_SIGHT_TICKS = 40
"""The default of the scout's ``lost_sight_ticks`` (:func:`routetools.scene.scout_rules.lost`),
both the animat's and route building's."""
TRACK_GATE_DEG = 30.0
"""The default of the scout's ``track_gate_deg`` (:func:`routetools.scene.scout_rules.follow`),
both the animat's and route building's."""
PASS_MARGIN_DEG = 15.0
"""The default of the scout's ``pass_margin_deg`` (:func:`routetools.scene.scout_rules.at_edge`),
both the animat's and route building's."""


@dataclass(frozen=True, slots=True)
class SceneConfig:
    """Ordinal scales, matcher and segmentation parameters (all documented defaults).

    ``passed_cone_deg``, ``lost_sight_ticks``, ``track_gate_deg`` and ``pass_margin_deg``
    are the scout's rules (:mod:`routetools.scene.scout_rules`) as route building replays
    them; the simulated animat has its own four, of the same names and defaults
    (``routetools.sim.config.ControlConfig``, recorded in a run's ``meta.json`` under
    ``control``): changing one here changes route building, not the animat.

    Attributes:
        delta_cells: Delta, the upper bound of "very close" and the grouping distance: two
            objects belong to one landmark when they are at most this far apart.
        close_max_cells: upper bound of "close".
        medium_max_cells: upper bound of "medium"; farther is "far".
        ahead_max_deg: ``|dir|`` up to this is "ahead".
        slight_max_deg: up to this is "slightly left" / "slightly right".
        side_max_deg: up to this is "left" / "right" (60 = the edge of a 120 degree view).
        far_side_max_deg: up to this is "far left" / "far right"; beyond is "behind".
        compass_tolerance_deg: a scene does not match when the compass readings differ more.
        match_threshold: the lowest score, in [0, 1], of a match.
        order_tolerance_deg: two landmarks whose bearings differ less than this are not
            counted as a left-of / right-of violation when they swap (measurement noise).
        max_order_violations: a scene with more left-of / right-of violations (pairs of
            matched landmarks seen in the opposite order) does not match.
        weight_presence, weight_order, weight_relations, weight_categories,
        weight_compass, weight_clutter: weights of the score terms (see
            :func:`routetools.scene.match.match_scene`); they need not sum to 1.
        heading_change_deg: a turn of more than this from the segment's heading starts a
            new segment (segmentation by heading).
        heading_smooth_ticks: headings are smoothed by a running median over this many frames.
        settle_rate_deg_per_tick: a turn is over when the smoothed heading changes by less
            than this per tick.
        min_segment_ticks: shorter segments are merged into the previous one.
        swerve_ticks: a change of course that comes back within this many ticks is an
            obstacle swerve, not a new segment (0: every change counts).
        passed_max_cells: a landmark that came this near and then left the view at a side
            has been gone around (segmentation by passing).
        depart_ticks: after a landmark is gone around, the scout moves clear of it for
            about this many ticks before it memorises the next scene (route building takes
            that scene's view no earlier; 0: at the segment's start).
        fov_deg: the camera's or locator's field of view (for the reference choice).
        reference_max_dir_deg: the scout prefers reference candidates within this bearing.
        passed_cone_deg: the scout takes no landmark for a new reference that shares an id
            with a reference it has gone around and lies within this of the way back to
            it (the compass heading it left that reference on, turned by 180 degrees);
            route building without events follows it (0: off).
        lost_sight_ticks: the scout gives up its reference, or going to the resource,
            when it has been out of view longer than this, and memorises a new scene;
            route building without events makes a resource scene of each stretch of
            frames showing the resource (gaps this long at most), the last one ending the
            route.
        track_gate_deg: the scout follows its reference from frame to frame by its ids and
            its compass direction, within this of where it was last seen (``scout``
            segmentation).
        pass_margin_deg: the reference is gone around when it leaves the view within this
            of the view's edge on its bypass side (``scout`` segmentation).
    """

    delta_cells: float = 8.0
    close_max_cells: float = 20.0
    medium_max_cells: float = 40.0
    ahead_max_deg: float = 10.0
    slight_max_deg: float = 30.0
    side_max_deg: float = 60.0
    far_side_max_deg: float = 135.0
    compass_tolerance_deg: float = 30.0
    match_threshold: float = 0.6
    order_tolerance_deg: float = 5.0
    max_order_violations: int = 0
    weight_presence: float = 0.30
    weight_order: float = 0.20
    weight_relations: float = 0.10
    weight_categories: float = 0.15
    weight_compass: float = 0.10
    weight_clutter: float = 0.15
    heading_change_deg: float = 20.0
    heading_smooth_ticks: int = 5
    settle_rate_deg_per_tick: float = 1.0
    min_segment_ticks: int = 10
    swerve_ticks: int = 20
    passed_max_cells: float = 10.0
    depart_ticks: int = 18
    fov_deg: float = 120.0
    reference_max_dir_deg: float = 45.0
    passed_cone_deg: float = PASSED_CONE_DEG
    lost_sight_ticks: int = LOST_SIGHT_TICKS
    track_gate_deg: float = TRACK_GATE_DEG
    pass_margin_deg: float = PASS_MARGIN_DEG

    def __post_init__(self) -> None:
        problems = config_problems(self)
        if problems:
            raise ValidationError("the scene configuration", problems)

    # -- distance scale -------------------------------------------------------------
    def distance_index(self, dist_cells: float) -> int:
        """Ordinal value of a distance: 0 very close, 1 close, 2 medium, 3 far."""
        if dist_cells <= self.delta_cells:
            return 0
        if dist_cells <= self.close_max_cells:
            return 1
        if dist_cells <= self.medium_max_cells:
            return 2
        return 3

    def distance_category(self, dist_cells: float) -> str:
        """Name of the distance category of ``dist_cells`` (e.g. ``"very close"``)."""
        return DISTANCE_CATEGORIES[self.distance_index(dist_cells)]

    # -- direction scale ------------------------------------------------------------
    def direction_index(self, dir_deg: float) -> int:
        """Ordinal value of a bearing: -3 far left .. 0 ahead .. 3 far right, +-4 behind."""
        value = wrap_dir_deg(dir_deg)
        size = abs(value)
        sign = -1 if value < 0 else 1
        if size <= self.ahead_max_deg:
            return 0
        if size <= self.slight_max_deg:
            return sign
        if size <= self.side_max_deg:
            return 2 * sign
        if size <= self.far_side_max_deg:
            return 3 * sign
        return 4 * sign

    def direction_category(self, dir_deg: float) -> str:
        """Name of the direction category of a bearing (e.g. ``"slightly left"``)."""
        return _DIRECTION_BY_INDEX[self.direction_index(dir_deg)]


_INT_FIELDS = (
    "heading_smooth_ticks",
    "min_segment_ticks",
    "max_order_violations",
    "swerve_ticks",
    "depart_ticks",
    "lost_sight_ticks",
)
_INT_MINIMUM = {
    "max_order_violations": 0,
    "swerve_ticks": 0,
    "depart_ticks": 0,
    "lost_sight_ticks": 0,
}
_WEIGHTS = (
    "weight_presence",
    "weight_order",
    "weight_relations",
    "weight_categories",
    "weight_compass",
    "weight_clutter",
)


def field_names() -> tuple[str, ...]:
    """Names of every setting of :class:`SceneConfig`, in order."""
    return tuple(f.name for f in dataclasses.fields(SceneConfig))


def config_problems(config: SceneConfig) -> list[str]:
    """Every problem of a configuration's values, each as ``key: message``."""
    problems: list[str] = []
    values = {name: getattr(config, name) for name in field_names()}
    for name, value in values.items():
        if name in _INT_FIELDS:
            minimum = _INT_MINIMUM.get(name, 1)
            if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
                problems.append(f"{name}: expected an integer >= {minimum}, got {value!r}")
        elif (
            not isinstance(value, int | float)
            or isinstance(value, bool)
            or not math.isfinite(value)
        ):
            problems.append(f"{name}: expected a finite number, got {value!r}")
    if problems:
        return problems

    def positive(*names: str) -> None:
        for name in names:
            if values[name] <= 0:
                problems.append(f"{name}: expected a number > 0, got {values[name]!r}")

    positive("delta_cells", "settle_rate_deg_per_tick", "heading_change_deg", "passed_max_cells")
    chains = (
        ("delta_cells", "close_max_cells", "medium_max_cells"),
        ("ahead_max_deg", "slight_max_deg", "side_max_deg", "far_side_max_deg"),
    )
    for chain in chains:
        for low, high in itertools.pairwise(chain):
            if values[high] <= values[low]:
                problems.append(
                    f"{high}: expected more than {low} ({values[low]!r}), got {values[high]!r}"
                )
    if values["ahead_max_deg"] < 0:
        problems.append(f"ahead_max_deg: expected a number >= 0, got {values['ahead_max_deg']!r}")
    if values["far_side_max_deg"] >= 180:
        problems.append(
            f"far_side_max_deg: expected a number < 180, got {values['far_side_max_deg']!r}"
        )
    for name, limit in (
        ("compass_tolerance_deg", 180),
        ("reference_max_dir_deg", 180),
        ("fov_deg", 360),
    ):
        if not 0 < values[name] <= limit:
            problems.append(f"{name}: expected a number in (0, {limit}], got {values[name]!r}")
    for name in ("passed_cone_deg", "track_gate_deg"):
        if not 0 <= values[name] <= 180:
            problems.append(f"{name}: expected a number in [0, 180], got {values[name]!r}")
    if not 0 <= values["pass_margin_deg"] <= values["fov_deg"] / 2:
        problems.append(
            "pass_margin_deg: expected a number in [0, fov_deg / 2], "
            f"got {values['pass_margin_deg']!r}"
        )
    if not 0 <= values["match_threshold"] <= 1:
        problems.append(
            f"match_threshold: expected a number in [0, 1], got {values['match_threshold']!r}"
        )
    if values["order_tolerance_deg"] < 0:
        problems.append(
            f"order_tolerance_deg: expected a number >= 0, got {values['order_tolerance_deg']!r}"
        )
    for name in _WEIGHTS:
        if values[name] < 0:
            problems.append(f"{name}: expected a number >= 0, got {values[name]!r}")
    if sum(values[name] for name in _WEIGHTS) <= 0:
        problems.append("weight_*: expected at least one score weight > 0")
    return problems


def default_scene_config() -> SceneConfig:
    """The documented defaults (the same as ``SceneConfig()``)."""
    return SceneConfig()


def config_to_dict(config: SceneConfig) -> dict[str, Any]:
    """Every setting as a plain dict (recorded in a route's ``meta``)."""
    return {name: getattr(config, name) for name in field_names()}


def _coerce(name: str, value: Any, source: str | Param) -> Any:
    """Turn a file or command-line value into the setting's type, or raise."""
    if isinstance(value, bool):
        raise ValidationError(source, [f"{name}: expected a number, got {value!r}"], key=name)
    if name in _INT_FIELDS:
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if isinstance(value, str):
            try:
                return int(value.strip())
            except ValueError:
                raise ValidationError(
                    source, [f"{name}: expected an integer, got {value!r}"]
                ) from None
        if isinstance(value, int):
            return value
        raise ValidationError(source, [f"{name}: expected an integer, got {value!r}"], key=name)
    if isinstance(value, str):
        try:
            number = float(value.strip())
        except ValueError:
            raise ValidationError(
                source, [f"{name}: expected a number, got {value!r}"], key=name
            ) from None
        return number
    if isinstance(value, int | float):
        return float(value)
    raise ValidationError(source, [f"{name}: expected a number, got {value!r}"], key=name)


def config_with_overrides(
    config: SceneConfig,
    overrides: Mapping[str, str | float],
    source: str | Param = Param("settings"),
) -> SceneConfig:
    """A copy of ``config`` with some settings replaced (``KEY=VALUE`` settings and sweeps);
    ``source`` names them in errors.

    Values may be strings (parsed as numbers); key names are checked.

    Raises:
        ValidationError: an unknown key (the message lists the valid ones) or a bad value.
    """
    names = field_names()
    valid = ", ".join(names)
    unknown = [key for key in overrides if key not in names]
    if unknown:
        problems = [f"{key}: unknown setting (valid: {valid})" for key in unknown]
        raise ValidationError(source, problems, key=unknown[0])
    changes: dict[str, Any] = {}
    for key, value in overrides.items():
        changes[key] = _coerce(key, value, source)
    try:
        return dataclasses.replace(config, **changes)
    except ValidationError as err:
        raise ValidationError(source, err.problems, key=err.parameter) from None


def parse_set_options(items: list[str] | tuple[str, ...]) -> dict[str, str]:
    """Parse ``KEY=VALUE`` strings (the ``settings``) into a dict.

    Raises:
        SceneError: an item without ``=``.
    """
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise SceneError(
                Param("settings", item),
                " is not KEY=VALUE; write e.g. ",
                Param("settings", "delta_cells=6"),
                ".",
            )
        out[key.strip()] = value.strip()
    return out


def load_scene_config(path: Path | None) -> SceneConfig:
    """The defaults overridden by a TOML (``.toml``) or YAML (``.yaml``/``.yml``) file.

    The file holds flat ``key = value`` settings named like :class:`SceneConfig`'s
    attributes, optionally inside a ``[scene]`` table (TOML) or ``scene:`` mapping (YAML).
    ``None`` gives the defaults.

    Raises:
        SceneError: the file cannot be read or parsed.
        ValidationError: unknown keys or bad values, each named with the file's path.
    """
    if path is None:
        return default_scene_config()
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in {".toml", ".yaml", ".yml"}:
        raise SceneError(f"{path}: a scene configuration must be a .toml, .yaml or .yml file.")
    try:
        text = read_text(path, "scene configuration")
    except FileFormatError as err:
        raise SceneError(err) from err
    document: Any
    if suffix == ".toml":
        try:
            document = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise SceneError(f"{path} is not valid TOML: {err}.") from err
        except RecursionError as err:
            raise SceneError(f"{path} is not valid TOML: it is nested too deeply.") from err
    else:
        try:
            document = parse_yaml(text, str(path))
        except FileFormatError as err:
            raise SceneError(err) from err
        if document is None:
            document = {}
    if not isinstance(document, dict):
        raise ValidationError(str(path), ["(document): expected a mapping of settings"])
    if set(document) == {"scene"} and isinstance(document["scene"], dict):
        document = document["scene"]
    return config_with_overrides(default_scene_config(), document, source=str(path))


# -- conversion rules: real units -> conventional units --------------------------------


def metres_to_cells(metres: float, cell_m: float) -> float:
    """A real distance in metres in cells (a cell is ``cell_m`` metres)."""
    if cell_m <= 0:
        raise SceneError(Param("cell_m"), f" must be > 0 metres, got {cell_m}.")
    return metres / cell_m


def cells_to_metres(cells: float, cell_m: float) -> float:
    """A distance in cells in metres."""
    return cells * cell_m


def seconds_to_ticks(seconds: float, tick_s: float) -> int:
    """A duration in seconds as a whole number of ticks (rounded to the nearest tick)."""
    if tick_s <= 0:
        raise SceneError(Param("tick_s"), f" must be > 0 seconds, got {tick_s}.")
    return round(seconds / tick_s)


def ticks_to_seconds(ticks: int, tick_s: float) -> float:
    """A number of ticks in seconds."""
    return ticks * tick_s


def radians_to_deg(radians: float) -> float:
    """An angle in radians in degrees."""
    return math.degrees(radians)
