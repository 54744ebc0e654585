"""The package map of docs/architecture.md, kept: what each part imports when it is loaded.

Only imports that run when a module is loaded count (the module's top level, outside
``if TYPE_CHECKING:``); imports inside functions are how a command loads only what it
needs, and are not layering. The allowed sets are written here by hand from the map.
"""

from __future__ import annotations

import ast
from pathlib import Path

import routetools

PACKAGE = Path(routetools.__file__).resolve().parent

BASE = {"errors", "_lazy", "_pools", "executor", "_dask_worker", "_version"}
ALLOWED: dict[str, set[str]] = {
    "model": {"errors", "_lazy"},
    "io": BASE | {"model"},
    "reverse": BASE | {"model"},
    "scene": BASE | {"model", "io"},
    "ingest": BASE | {"model", "io"},
    "render": BASE | {"model", "io", "ingest"},
    "replay": BASE | {"model", "io", "scene", "reverse"},
    "sim": BASE | {"model", "io", "scene", "reverse"},
    "report": BASE | {"model", "io", "scene"},
    "export": BASE | {"model", "io", "scene", "ingest", "render", "replay", "report"},
    "pipeline": BASE | {"model", "io", "scene", "reverse", "ingest", "replay", "report"},
    "api": BASE
    | {"model", "io", "scene", "reverse", "ingest", "replay", "report", "sim", "pipeline"},
    "cli": BASE
    | {
        "model",
        "io",
        "scene",
        "reverse",
        "ingest",
        "replay",
        "report",
        "sim",
        "render",
        "export",
        "pipeline",
        "api",
    },
}


def loaded_imports(tree: ast.Module) -> set[str]:
    """The ``routetools.<part>`` names imported when the module is loaded."""
    names: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        for sub in ast.walk(node) if isinstance(node, ast.If | ast.Try) else [node]:
            if isinstance(sub, ast.ImportFrom) and sub.module and sub.level == 0:
                modules = [sub.module]
            elif isinstance(sub, ast.Import):
                modules = [alias.name for alias in sub.names]
            else:
                continue
            names.update(m.split(".")[1] for m in modules if m.startswith("routetools."))
    return names


def part_of(path: Path) -> str:
    return path.relative_to(PACKAGE).with_suffix("").parts[0]


def test_each_part_loads_only_the_parts_beneath_it() -> None:
    found: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        if path == PACKAGE / "__init__.py":
            continue  # the package itself (next test)
        part = part_of(path)
        imported = loaded_imports(ast.parse(path.read_text(encoding="utf-8"))) - {part}
        found.setdefault(part, set()).update(imported)
        allowed = ALLOWED.get(part, BASE)
        assert imported <= allowed, f"{path.relative_to(PACKAGE)} loads {imported - allowed}"
    assert set(ALLOWED) <= set(found), "the map names a part that is gone"
    assert set(found) - set(ALLOWED) <= BASE, "a new part needs its place in the map"


def test_the_package_itself_loads_nothing() -> None:
    tree = ast.parse((PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    assert loaded_imports(tree) == set()


def test_no_stage_imports_the_front_end() -> None:
    """Not even inside a function: a stage (the pipeline too) that imports ``routetools``
    (the package, whose names are the API) or ``routetools.api`` depends on the front end
    above it, and makes a cycle with it (the API calls the stages)."""
    front = {"api", "cli"}
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path == PACKAGE / "__init__.py" or part_of(path) in front:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            else:
                continue
            where = path.relative_to(PACKAGE).as_posix()
            if any(name in ("routetools", "routetools.api") for name in names):
                offenders.append(f"{where}:{node.lineno}")
    assert offenders == []


def test_no_private_typer_imports():
    """The CLI uses typer's public names (``typer.BadParameter``, ``typer.Exit``...): typer
    bundles its own click as ``typer._click``, whose layout is typer's to change."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            else:
                continue
            if any(name.startswith("typer._") or name == "click" for name in names):
                offenders.append(f"{path.relative_to(PACKAGE).as_posix()}:{node.lineno}")
    assert offenders == []
