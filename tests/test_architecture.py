"""The package map of docs/architecture.md, kept: which modules import which.

Four rules, read from the source with ``ast``:

- layering: what each part imports when it is loaded (the module's top level, outside
  ``if TYPE_CHECKING:``) is beneath it in the map; imports inside functions are how a
  command loads only what it needs, and may go sideways;
- no cycles: counting imports inside functions too, the modules' import graph has no cycle,
  and the model (the bottom) imports no other part even inside a function;
- no stage imports the front end (the package ``routetools``, its API, the pipeline or the
  CLI), even inside a function or for typing only;
- small parts: no module is over 600 lines and no function over 80, but the ones named in
  ``LONG_MODULES`` and ``LONG_FUNCTIONS``, each with its reason.

An import is an ``import`` or ``from ... import`` statement (relative ones resolved), a
``from P import name`` of a lazy package's name (counted as an import of the module the
name comes from, ``_EXPORTS``), or ``importlib.import_module("...")`` of a constant name.
"""

from __future__ import annotations

import ast
import importlib
from collections.abc import Iterator, Mapping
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

FRONT_END = {"api", "cli", "pipeline"}


Graph = dict[str, dict[str, int]]
"""module -> {module it imports: the line of the first such import}."""


def module_names(root: Path) -> dict[str, Path]:
    """Every module of the package at ``root`` by its dotted name (a package by its own)."""
    names = {}
    for path in sorted(root.rglob("*.py")):
        parts = (root.name, *path.relative_to(root).with_suffix("").parts)
        names[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return names


class _Imports(ast.NodeVisitor):
    """The package's modules one module imports (see the module docstring)."""

    def __init__(
        self,
        module: str,
        is_package: bool,
        modules: Mapping[str, Path],
        lazy_names: Mapping[str, Mapping[str, str]],
        *,
        in_functions: bool,
        for_typing: bool,
    ) -> None:
        self.package = module if is_package else module.rpartition(".")[0]
        self.modules = modules
        self.lazy_names = lazy_names
        self.in_functions = in_functions
        self.for_typing = for_typing
        self.found: dict[str, int] = {}

    def add(self, name: str, line: int) -> None:
        while name and name not in self.modules:  # a name in a module: the module
            name = name.rpartition(".")[0]
        if name:
            self.found.setdefault(name, line)

    def visit_If(self, node: ast.If) -> None:
        if not self.for_typing and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.orelse:
                self.visit(sub)
        else:
            self.generic_visit(node)

    def visit_FunctionDef(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> None:
        if self.in_functions:
            self.generic_visit(node)

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_Lambda(self, node: ast.Lambda) -> None:
        if self.in_functions:
            self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            self.add(alias.name, node.lineno)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.level:
            base = self.package.split(".")[: len(self.package.split(".")) - node.level + 1]
            source = ".".join([*base, node.module] if node.module else base)
        else:
            source = node.module or ""
        for alias in node.names:
            name = f"{source}.{alias.name}"
            lazy = self.lazy_names.get(source, {}).get(alias.name)
            self.add(name if name in self.modules else lazy or source, node.lineno)

    def visit_Call(self, node: ast.Call) -> None:
        called = ast.unparse(node.func)
        if called in ("importlib.import_module", "import_module") and node.args:
            first = node.args[0]
            if isinstance(first, ast.Constant) and isinstance(first.value, str):
                self.add(first.value, node.lineno)
        self.generic_visit(node)


def import_graph(
    root: Path,
    lazy_names: Mapping[str, Mapping[str, str]] | None = None,
    *,
    in_functions: bool = True,
    for_typing: bool = False,
) -> Graph:
    """The import graph of the package at ``root`` (itself and one module's own package
    left out). ``lazy_names``: package -> {name: the module it is imported from}."""
    modules = module_names(root)
    graph: Graph = {}
    for module, path in modules.items():
        visitor = _Imports(
            module,
            path.name == "__init__.py",
            modules,
            lazy_names or {},
            in_functions=in_functions,
            for_typing=for_typing,
        )
        visitor.visit(ast.parse(path.read_text(encoding="utf-8")))
        graph[module] = {
            name: line
            for name, line in visitor.found.items()
            if name != module and not module.startswith(f"{name}.")
        }
    return graph


def lazy_packages() -> dict[str, dict[str, str]]:
    """Each lazy package of routetools -> its ``{name: module}`` (PEP 562, ``_lazy``)."""
    tables = {}
    for module, path in module_names(PACKAGE).items():
        if path.name == "__init__.py" and "lazy_module(" in path.read_text(encoding="utf-8"):
            tables[module] = dict(importlib.import_module(module)._EXPORTS)
    return tables


def cycles(graph: Graph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for target in graph.get(node, {}):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = [stack.pop()]
            while component[-1] != node:
                component.append(stack.pop())
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return sorted(found)


def cycle_edges(graph: Graph) -> Iterator[str]:
    """``a:line -> b`` for every import inside a cycle."""
    for component in cycles(graph):
        for source in component:
            for target, line in sorted(graph[source].items()):
                if target in component:
                    yield f"{source}:{line} -> {target}"


def part_of(module: str) -> str:
    return module.split(".")[1] if "." in module else ""


def test_each_part_loads_only_the_parts_beneath_it() -> None:
    graph = import_graph(PACKAGE, lazy_packages(), in_functions=False)
    found: dict[str, set[str]] = {}
    for module, imported in sorted(graph.items()):
        if module == "routetools":
            continue  # the package itself (next test)
        part = part_of(module)
        parts = {part_of(name) for name in imported} - {part}
        found.setdefault(part, set()).update(parts)
        allowed = ALLOWED.get(part, BASE)
        assert parts <= allowed, f"{module} loads {parts - allowed}"
    assert set(ALLOWED) <= set(found), "the map names a part that is gone"
    assert set(found) - set(ALLOWED) <= BASE, "a new part needs its place in the map"


def test_the_package_itself_loads_nothing() -> None:
    assert import_graph(PACKAGE, in_functions=False)["routetools"] == {}


def test_no_import_cycle_even_through_imports_inside_functions() -> None:
    graph = import_graph(PACKAGE, lazy_packages())
    edges = list(cycle_edges(graph))
    assert not edges, "import cycles:\n" + "\n".join(edges)


def test_the_model_imports_no_other_part_even_inside_a_function() -> None:
    graph = import_graph(PACKAGE, lazy_packages())
    found = {
        f"{module}:{line} imports {name}"
        for module, imported in graph.items()
        if part_of(module) == "model"
        for name, line in imported.items()
        if part_of(name) not in ALLOWED["model"] | {"model"}
    }
    assert not found, f"the model is pure: {sorted(found)}"


def test_a_cycle_through_an_import_inside_a_function_is_found(tmp_path: Path) -> None:
    root = tmp_path / "pkg"
    (root / "low").mkdir(parents=True)
    (root / "__init__.py").write_text("")
    (root / "low" / "__init__.py").write_text("")
    (root / "low" / "base.py").write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n"
        "    from pkg import top\n"  # for typing only: no edge
        "def late():\n"
        "    from ..top import run\n"  # lazy and relative: base -> top
    )
    (root / "top.py").write_text("from pkg.low import base\nrun = 1\n")
    graph = import_graph(root)
    assert graph["pkg.low.base"] == {"pkg.top": 5}
    assert list(cycle_edges(graph)) == ["pkg.low.base:5 -> pkg.top", "pkg.top:1 -> pkg.low.base"]
    assert cycles(import_graph(root, in_functions=False)) == []


def test_no_stage_imports_the_front_end() -> None:
    """Not even inside a function or for typing: a stage that imports ``routetools`` (the
    package, whose names are the API), the API, the pipeline or the CLI depends on the
    front end above it."""
    graph = import_graph(PACKAGE, lazy_packages(), for_typing=True)
    offenders = [
        f"{module}:{line} imports {name}"
        for module, imported in sorted(graph.items())
        if module != "routetools" and part_of(module) not in FRONT_END
        for name, line in imported.items()
        if name == "routetools" or part_of(name) in FRONT_END
    ]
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


# -- small parts (issue 23 item 7) ------------------------------------------------------

MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 80

LONG_MODULES = {
    "sim/tables.py": "table data: the automata's transition tables",
}
"""Modules (relative to the package) that may be longer than :data:`MAX_MODULE_LINES`."""

LONG_FUNCTIONS: dict[str, str] = {}
"""Functions (``module:qualified name``) that may be longer than :data:`MAX_FUNCTION_LINES`."""


def function_lengths(source: str) -> dict[str, int]:
    """Lines of every function and method of a module's source (from its ``def`` line to
    its last line, nested functions included), by qualified name (``Class.method``,
    ``outer.inner``)."""
    lengths: dict[str, int] = {}

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                name = f"{prefix}{child.name}"
                if not isinstance(child, ast.ClassDef):
                    assert child.end_lineno is not None
                    lengths[name] = child.end_lineno - child.lineno + 1
                visit(child, f"{name}.")
            else:
                visit(child, prefix)

    visit(ast.parse(source), "")
    return lengths


def _sources() -> Iterator[tuple[str, str]]:
    for path in sorted(PACKAGE.rglob("*.py")):
        yield path.relative_to(PACKAGE).as_posix(), path.read_text(encoding="utf-8")


def test_function_lengths_count_each_def_to_its_last_line() -> None:
    source = (
        "class A:\n"
        "    def method(self):\n"  # 2 lines
        "        return 1\n"
        "def outer():\n"  # 5 lines, its inner function's 3 with them
        "    def inner():\n"
        "        x = 1\n"
        "        return x\n"
        "    return inner\n"
    )
    assert function_lengths(source) == {"A.method": 2, "outer": 5, "outer.inner": 3}


def test_no_module_is_over_600_lines_but_the_named_ones() -> None:
    lengths = {name: len(source.splitlines()) for name, source in _sources()}
    too_long = sorted(
        f"{name}: {n} lines"
        for name, n in lengths.items()
        if n > MAX_MODULE_LINES and name not in LONG_MODULES
    )
    assert not too_long, f"split these modules (at most {MAX_MODULE_LINES} lines): {too_long}"
    stale = sorted(name for name in LONG_MODULES if lengths.get(name, 0) <= MAX_MODULE_LINES)
    assert not stale, f"no longer too long (or gone), drop them from LONG_MODULES: {stale}"


def test_no_function_is_over_80_lines_but_the_named_ones() -> None:
    lengths = {
        f"{module}:{name}": n
        for module, source in _sources()
        for name, n in function_lengths(source).items()
    }
    too_long = sorted(
        f"{name}: {n} lines"
        for name, n in lengths.items()
        if n > MAX_FUNCTION_LINES and name not in LONG_FUNCTIONS
    )
    assert not too_long, f"split these functions (at most {MAX_FUNCTION_LINES} lines): {too_long}"
    stale = sorted(name for name in LONG_FUNCTIONS if lengths.get(name, 0) <= MAX_FUNCTION_LINES)
    assert not stale, f"no longer too long (or gone), drop them from LONG_FUNCTIONS: {stale}"
