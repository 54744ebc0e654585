"""Settings of a replay and their ``--set`` / ``--sweep`` handling.

A replay is configured by two frozen objects: the scene module's
:class:`~routetools.scene.SceneConfig` (scales, compass tolerance, matcher threshold and
weights) and :class:`ReplayConfig` (how a route is followed over time). ``--set`` and
``--sweep`` accept the keys of both; :func:`split_overrides` sends each key to its owner.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from routetools.errors import Param, ReplayError, ValidationError
from routetools.reverse import (
    DEFAULT_MIN_PERIOD_TICKS,
    DEFAULT_SPEED_CELLS_PER_TICK,
    Method,
    ReverseMethod,
    method_named,
)
from routetools.scene import SceneConfig, config_with_overrides
from routetools.scene.config import field_names as scene_field_names


@dataclass(frozen=True, slots=True)
class ReplayConfig:
    """How a route is followed over logged observations (documented defaults).

    Attributes:
        lost_after_ticks: slack, in ticks, after the last tick on which the active or the
            next scene matched (or after the start) before the route counts as lost.
        period_factor: the allowance grows by this times the route's own time from the
            last recognised scene to the next (between the ticks each is expected in
            view: ``t_start``, or ``t_end`` for a ``mirror`` reverse route; for a reverse
            route it includes the periods of skipped scenes): after recognising a scene the animat
            may travel its whole segment before the next scene comes into view. The route
            is lost when neither the active nor the next scene matched for more than
            ``lost_after_ticks + period_factor * gap`` ticks.
        skip_fraction: before the active scene was recognised, the next one may take its
            place only once this fraction of the route's time from the active scene to the
            next has passed since the last progress (0: at once). With 0.5 the predicted
            reverse scenes recognised on the simulator's return legs rose from 77% to 81%
            (tuning runs; see docs/replay.md).
        passed_dist_cells: the active scene's reference landmark counts as *passed* when it
            was seen at most this far away (centre distance) and is then out of sight for
            ``passed_gap_ticks``; the next scene becomes active. 0 disables the rule.
        passed_gap_ticks: see ``passed_dist_cells``.
        goal_dist_cells: the goal counts as reached when an object of the goal's kind
            (resource or base) is seen at most this far away (centre distance), after the
            animat has been farther away. The default, 6 cells, leaves room for a robot
            that stops with its centre a body radius plus the goal's radius away.
        goal_events: also accept the run's ``reached_resource`` / ``reached_base`` event
            (simulated runs log them; the base has no geometry of its own).
        stop_at_loss: end the replay at the first loss instead of going on (then the goal
            can only be reached by following the route without a loss).
        min_period_ticks: with ``--reverse``, the reversal's minimum period (key alias
            ``min_period``); scenes whose assigned period is shorter are skipped.
        reverse_method: with ``--reverse``, how reverse scenes are made: ``mirror`` (the
            paper's) or ``predicted`` (see :func:`routetools.reverse.reverse_route`).
        speed_cells_per_tick: with ``--reverse`` and ``reverse_method=predicted``, the
            animat's speed in cells per tick.
    """

    lost_after_ticks: int = 60
    period_factor: float = 1.5
    skip_fraction: float = 0.5
    passed_dist_cells: float = 4.0
    passed_gap_ticks: int = 5
    goal_dist_cells: float = 6.0
    goal_events: bool = True
    stop_at_loss: bool = False
    min_period_ticks: int = DEFAULT_MIN_PERIOD_TICKS
    reverse_method: str = "mirror"
    speed_cells_per_tick: float = DEFAULT_SPEED_CELLS_PER_TICK

    def __post_init__(self) -> None:
        problems = replay_config_problems(self)
        if problems:
            raise ValidationError("the replay configuration", problems)

    def reversal_method(self) -> Method:
        """How ``--reverse`` makes the reverse scenes: ``reverse_method``, at
        ``speed_cells_per_tick`` when it is ``predicted``."""
        return method_named(self.reverse_method, speed_cells_per_tick=self.speed_cells_per_tick)


_INT_FIELDS = ("lost_after_ticks", "passed_gap_ticks", "min_period_ticks")
_BOOL_FIELDS = ("goal_events", "stop_at_loss")
_CHOICE_FIELDS: dict[str, tuple[str, ...]] = {"reverse_method": tuple(ReverseMethod)}
REVERSE_KEYS = ("min_period_ticks", "reverse_method", "speed_cells_per_tick")
"""Settings that apply only when the replay reverses the route itself (``--reverse``)."""
KEY_ALIASES: dict[str, str] = {"min_period": "min_period_ticks"}
"""Short keys accepted by ``--set``/``--sweep`` for :class:`ReplayConfig` fields."""


def replay_field_names() -> tuple[str, ...]:
    """Names of every setting of :class:`ReplayConfig`, in order."""
    return tuple(f.name for f in dataclasses.fields(ReplayConfig))


def replay_config_problems(config: ReplayConfig) -> list[str]:
    """Every problem of a replay configuration, each as ``key: message``."""
    problems = []
    for name in replay_field_names():
        value = getattr(config, name)
        if name in _BOOL_FIELDS:
            if not isinstance(value, bool):
                problems.append(f"{name}: expected true or false, got {value!r}")
        elif name in _CHOICE_FIELDS:
            if value not in _CHOICE_FIELDS[name]:
                problems.append(
                    f"{name}: expected one of {', '.join(_CHOICE_FIELDS[name])}, got {value!r}"
                )
        elif name in _INT_FIELDS:
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                problems.append(f"{name}: expected an integer >= 0, got {value!r}")
        elif (
            not isinstance(value, int | float)
            or isinstance(value, bool)
            or not math.isfinite(value)
            or value < 0
        ):
            problems.append(f"{name}: expected a number >= 0, got {value!r}")
    return problems


def replay_config_to_dict(config: ReplayConfig) -> dict[str, Any]:
    """Every replay setting as a plain dict (recorded in ``outcome.json``)."""
    return {name: getattr(config, name) for name in replay_field_names()}


def _coerce(name: str, value: Any, source: str | Param) -> Any:
    if name in _CHOICE_FIELDS:
        return str(value).strip()
    if name in _BOOL_FIELDS:
        if isinstance(value, bool):
            return value
        text = str(value).strip().lower()
        if text in {"true", "1", "yes", "on"}:
            return True
        if text in {"false", "0", "no", "off"}:
            return False
        raise ValidationError(source, [f"{name}: expected true or false, got {value!r}"], key=name)
    if isinstance(value, bool):
        raise ValidationError(source, [f"{name}: expected a number, got {value!r}"], key=name)
    if name in _INT_FIELDS:
        if isinstance(value, int):
            return value
        if isinstance(value, float) and value.is_integer():
            return int(value)
        try:
            return int(str(value).strip())
        except ValueError:
            raise ValidationError(
                source, [f"{name}: expected an integer, got {value!r}"], key=name
            ) from None
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValidationError(
            source, [f"{name}: expected a number, got {value!r}"], key=name
        ) from None


def canonical_key(key: str) -> str:
    """The setting a key names (aliases resolved); unknown keys are returned unchanged."""
    return KEY_ALIASES.get(key, key)


def all_keys() -> tuple[str, ...]:
    """Every key ``--set``/``--sweep`` accept: replay settings, aliases, scene settings."""
    return (*replay_field_names(), *KEY_ALIASES, *scene_field_names())


def split_overrides(
    scene: SceneConfig,
    replay: ReplayConfig,
    overrides: Mapping[str, Any],
    source: str | Param = Param("settings"),
) -> tuple[SceneConfig, ReplayConfig]:
    """Apply ``KEY=VALUE`` overrides to whichever configuration owns each key; ``source``
    names them in errors.

    Raises:
        ValidationError: an unknown key (the message lists every valid key) or a bad value.
    """
    replay_names = replay_field_names()
    scene_names = scene_field_names()
    unknown = [
        k for k in overrides if canonical_key(k) not in replay_names and k not in scene_names
    ]
    if unknown:
        raise ValidationError(
            source,
            [f"{k}: unknown setting (valid: {', '.join(all_keys())})" for k in unknown],
            key=unknown[0],
        )
    replay_changes = {
        canonical_key(k): _coerce(canonical_key(k), v, source)
        for k, v in overrides.items()
        if canonical_key(k) in replay_names
    }
    scene_changes = {k: v for k, v in overrides.items() if k in scene_names}
    try:
        new_replay = dataclasses.replace(replay, **replay_changes)
    except ValidationError as err:
        raise ValidationError(source, err.problems, key=err.parameter) from None
    new_scene = config_with_overrides(scene, scene_changes, source) if scene_changes else scene
    return new_scene, new_replay


def check_min_period_use(keys: Sequence[str], reverse: bool) -> None:
    """``min_period``, ``reverse_method`` and ``speed_cells_per_tick`` only mean something
    when the route is reversed here."""
    used = [k for k in keys if canonical_key(k) in REVERSE_KEYS]
    if not reverse and used:
        raise ReplayError(
            f"{used[0]} applies only with ",
            Param("reverse", True),
            " (when the direct route is reversed before the replay); add ",
            Param("reverse", True),
            f" or drop the {used[0]} setting.",
        )


Setting = str | int | float | bool
"""A value of a ``KEY=VALUE`` setting: text as on the command line, or a Python value."""


def apply_settings(
    scene: SceneConfig,
    replay: ReplayConfig,
    settings: Mapping[str, Setting],
    sweeps: Mapping[str, Sequence[str]] | None = None,
    reverse: bool = False,
) -> tuple[SceneConfig, ReplayConfig]:
    """The configurations of a replay or sweep: ``settings`` (``KEY=VALUE``, the keys of
    both configurations) applied over ``scene`` and ``replay``, and every swept value
    checked over them, before any input is read.

    Raises:
        ReplayError: a key both set and swept, or a reversal setting without ``reverse``.
        ValidationError: an unknown key (the message lists every valid key) or a bad value.
    """
    sweeps = sweeps or {}
    clash = sorted(set(settings) & set(sweeps))
    if clash:
        raise ReplayError(
            f"{clash[0]!r} is given with both ",
            Param("settings"),
            " and ",
            Param("sweeps"),
            "; use only one of them.",
        )
    check_min_period_use([*settings, *sweeps], reverse)
    scene, replay = split_overrides(scene, replay, settings, source=Param("settings"))
    for key, values in sweeps.items():
        for value in values:
            split_overrides(scene, replay, {key: value}, source=Param("sweeps"))
    return scene, replay


def parse_assignments(items: Sequence[str], parameter: str = "settings") -> dict[str, str]:
    """``KEY=VALUE`` strings into a dict (later ones win); ``parameter`` names them in errors."""
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise ReplayError(
                Param(parameter, item),
                " is not KEY=VALUE; write e.g. ",
                Param(parameter, "delta_cells=6"),
                ".",
            )
        out[key.strip()] = value.strip()
    return out


def parse_sweeps(items: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """``KEY=V1,V2,...`` strings (the ``sweeps``) into ``{key: values}`` in the given order."""
    out: dict[str, tuple[str, ...]] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        values = tuple(v.strip() for v in raw.split(",") if v.strip())
        if not sep or not key.strip() or not values:
            raise ReplayError(
                Param("sweeps", item),
                " is not KEY=V1,V2,...; write e.g. ",
                Param("sweeps", "delta_cells=4,6,8"),
                ".",
            )
        key = key.strip()
        if key in out:
            raise ReplayError(
                Param("sweeps"), f" names {key!r} twice; give all its values in one option."
            )
        out[key] = values
    return out


def combinations(sweeps: Mapping[str, Sequence[str]]) -> list[dict[str, str]]:
    """Every combination of swept values, the last key varying fastest (deterministic)."""
    keys = list(sweeps)
    return [
        dict(zip(keys, values, strict=True))
        for values in itertools.product(*(sweeps[k] for k in keys))
    ]
