"""A small declarative description of document formats.

One description serves two purposes: :meth:`Spec.check` validates a parsed document and
collects *every* problem with its exact path (``scenes[3].landmarks[0].id: ...``), and
:meth:`Spec.schema` emits the equivalent JSON Schema, so the published schema is generated
from the same source of truth as the validator.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any


def describe(value: Any) -> str:
    """Render a received value for an error message (JSON spelling, shortened)."""
    try:
        text = json.dumps(value, ensure_ascii=False, allow_nan=True)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def join_path(path: str, key: str | int) -> str:
    """Extend a document path with a key or an index."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


class Spec:
    """Base of all format descriptions."""

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Append ``path: message`` for every problem of ``value``."""
        raise NotImplementedError

    def schema(self) -> dict[str, Any]:
        """The JSON Schema fragment equivalent to this description."""
        raise NotImplementedError

    def _fail(self, problems: list[str], path: str, expected: str, value: Any) -> None:
        problems.append(f"{path or '(document)'}: expected {expected}, got {describe(value)}")


@dataclass(frozen=True)
class Number(Spec):
    """A finite number, optionally bounded (``maximum_exclusive`` for half-open ranges)."""

    minimum: float | None = None
    maximum: float | None = None
    maximum_exclusive: float | None = None
    minimum_exclusive: float | None = None

    def expected(self) -> str:
        """Human-readable description of the accepted values."""
        low = self.minimum
        if self.minimum_exclusive is not None:
            return f"a number > {_fmt(self.minimum_exclusive)}"
        if self.maximum_exclusive is not None:
            return f"a number in [{_fmt(low)}, {_fmt(self.maximum_exclusive)})"
        if self.maximum is not None:
            return f"a number in [{_fmt(low)}, {_fmt(self.maximum)}]"
        if low is not None:
            return f"a number >= {_fmt(low)}"
        return "a finite number"

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that ``value`` is a finite number in range."""
        ok = _is_number(value) and math.isfinite(value)
        if ok and self.minimum is not None and value < self.minimum:
            ok = False
        if ok and self.minimum_exclusive is not None and value <= self.minimum_exclusive:
            ok = False
        if ok and self.maximum is not None and value > self.maximum:
            ok = False
        if ok and self.maximum_exclusive is not None and value >= self.maximum_exclusive:
            ok = False
        if not ok:
            self._fail(problems, path, self.expected(), value)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of a bounded number."""
        out: dict[str, Any] = {"type": "number"}
        if self.minimum is not None:
            out["minimum"] = self.minimum
        if self.maximum is not None:
            out["maximum"] = self.maximum
        if self.maximum_exclusive is not None:
            out["exclusiveMaximum"] = self.maximum_exclusive
        if self.minimum_exclusive is not None:
            out["exclusiveMinimum"] = self.minimum_exclusive
        return out


def _fmt(value: float | None) -> str:
    if value is None:
        return "-inf"
    return str(int(value)) if float(value).is_integer() else str(value)


@dataclass(frozen=True)
class Integer(Spec):
    """An integer (booleans are not integers here)."""

    minimum: int | None = None

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that ``value`` is an integer in range."""
        wrong_type = not isinstance(value, int) or isinstance(value, bool)
        if wrong_type or (self.minimum is not None and value < self.minimum):
            self._fail(problems, path, self._expected(), value)

    def _expected(self) -> str:
        return "an integer" if self.minimum is None else f"an integer >= {self.minimum}"

    def schema(self) -> dict[str, Any]:
        """JSON Schema of an integer."""
        out: dict[str, Any] = {"type": "integer"}
        if self.minimum is not None:
            out["minimum"] = self.minimum
        return out


@dataclass(frozen=True)
class String(Spec):
    """A non-empty string, optionally one of ``choices``."""

    choices: tuple[str, ...] = ()

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that ``value`` is an accepted string."""
        if self.choices:
            if value not in self.choices or not isinstance(value, str):
                options = " | ".join(f'"{c}"' for c in self.choices)
                self._fail(problems, path, f"one of {options}", value)
        elif not isinstance(value, str) or not value:
            self._fail(problems, path, "a non-empty string", value)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of a string."""
        if self.choices:
            return {"type": "string", "enum": list(self.choices)}
        return {"type": "string", "minLength": 1}


@dataclass(frozen=True)
class Boolean(Spec):
    """``true`` or ``false``."""

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that ``value`` is a boolean."""
        if not isinstance(value, bool):
            self._fail(problems, path, "true or false", value)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of a boolean."""
        return {"type": "boolean"}


@dataclass(frozen=True)
class Const(Spec):
    """Exactly one value (used for ``format`` and ``version`` tags)."""

    value: Any

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that ``value`` is the constant."""
        if value != self.value or type(value) is not type(self.value):
            self._fail(problems, path, describe(self.value), value)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of a constant."""
        return {"const": self.value}


def header_problems(document: Any, format_tag: str, version: int) -> list[str]:
    """The problems of a document's ``format`` and ``version`` tags (none when it is not an
    object: its spec reports that). A wrong tag makes every other message noise, so a
    format's validator reports just these when there are any."""
    problems: list[str] = []
    if isinstance(document, dict):
        for key, expected in (("format", format_tag), ("version", version)):
            if key not in document:
                problems.append(f"{key}: missing (expected {expected!r})")
            else:
                Const(expected).check(document[key], key, problems)
    return problems


@dataclass(frozen=True)
class AnyOf(Spec):
    """One of several alternatives (e.g. an integer or a string id)."""

    options: tuple[Spec, ...]
    expected: str

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that one alternative accepts ``value``."""
        for option in self.options:
            trial: list[str] = []
            option.check(value, path, trial)
            if not trial:
                return
        self._fail(problems, path, self.expected, value)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of the alternatives."""
        return {"anyOf": [option.schema() for option in self.options]}


@dataclass(frozen=True)
class Nullable(Spec):
    """``null`` or what ``inner`` accepts."""

    inner: Spec

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check ``value`` unless it is null."""
        if value is not None:
            self.inner.check(value, path, problems)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of a nullable value."""
        return {"anyOf": [{"type": "null"}, self.inner.schema()]}


@dataclass(frozen=True)
class Array(Spec):
    """A list whose items all match ``item``."""

    item: Spec
    min_items: int = 0
    exact_items: int | None = None

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check the list and each of its items."""
        if not isinstance(value, list):
            self._fail(problems, path, "a list", value)
            return
        if self.exact_items is not None and len(value) != self.exact_items:
            self._fail(problems, path, f"a list of {self.exact_items} items", value)
            return
        if len(value) < self.min_items:
            plural = "s" if self.min_items != 1 else ""
            self._fail(problems, path, f"a list of at least {self.min_items} item{plural}", value)
        for index, item in enumerate(value):
            self.item.check(item, join_path(path, index), problems)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of the list."""
        out: dict[str, Any] = {"type": "array", "items": self.item.schema()}
        if self.exact_items is not None:
            out["minItems"] = out["maxItems"] = self.exact_items
        elif self.min_items:
            out["minItems"] = self.min_items
        return out


@dataclass(frozen=True)
class FreeObject(Spec):
    """Any JSON object (free-form ``meta``)."""

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check that ``value`` is an object."""
        if not isinstance(value, Mapping):
            self._fail(problems, path, "an object", value)

    def schema(self) -> dict[str, Any]:
        """JSON Schema of an object."""
        return {"type": "object"}


@dataclass(frozen=True)
class Field:
    """One key of an :class:`Object`."""

    spec: Spec
    required: bool = True
    description: str = ""


@dataclass(frozen=True)
class Object(Spec):
    """An object with known keys; unknown keys are problems unless ``open`` is set."""

    fields: Mapping[str, Field] = field(default_factory=dict)
    title: str = ""
    open: bool = False

    def check(self, value: Any, path: str, problems: list[str]) -> None:
        """Check every known key and report missing and unknown ones."""
        if not isinstance(value, Mapping):
            self._fail(problems, path, "an object", value)
            return
        for name, spec_field in self.fields.items():
            if name in value:
                spec_field.spec.check(value[name], join_path(path, name), problems)
            elif spec_field.required:
                problems.append(f"{join_path(path, name)}: missing")
        for name in () if self.open else value:
            if name not in self.fields:
                allowed = ", ".join(self.fields)
                problems.append(f"{join_path(path, str(name))}: unknown key (allowed: {allowed})")

    def schema(self) -> dict[str, Any]:
        """JSON Schema of the object."""
        properties: dict[str, Any] = {}
        for name, spec_field in self.fields.items():
            prop = spec_field.spec.schema()
            if spec_field.description:
                prop = {"description": spec_field.description, **prop}
            properties[name] = prop
        out: dict[str, Any] = {"type": "object"}
        if self.title:
            out["title"] = self.title
        out["properties"] = properties
        out["required"] = [n for n, f in self.fields.items() if f.required]
        out["additionalProperties"] = self.open
        return out


def items_of(value: Any, key: str) -> Sequence[Any]:
    """``value[key]`` when it is a list, else an empty list (for cross-field checks)."""
    items = value.get(key) if isinstance(value, Mapping) else None
    return items if isinstance(items, list) else []
