"""docs/api.md runs as it stands: its ```python blocks, in order, in one namespace, in an
empty working directory."""

from __future__ import annotations

import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "api.md"


def python_blocks(text: str) -> list[str]:
    """The bodies of the page's fenced ```python blocks, in order."""
    return re.findall(r"^```python\n(.*?)^```$", text, flags=re.DOTALL | re.MULTILINE)


def test_block_extraction():
    text = "a\n```python\nx = 1\n```\n```sh\nls\n```\n```python\ny = 2\nz = 3\n```\n"
    assert python_blocks(text) == ["x = 1\n", "y = 2\nz = 3\n"]


def test_the_worked_example_runs(tmp_path, monkeypatch, capsys):
    blocks = python_blocks(DOC.read_text(encoding="utf-8"))
    assert len(blocks) >= 5
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "api_doc"}
    for number, block in enumerate(blocks, start=1):
        exec(compile(block, f"{DOC.name} block {number}", "exec"), namespace)
    printed = capsys.readouterr().out
    assert "reached the goal at tick" in printed
    # what the page says it wrote
    assert (tmp_path / "replay" / "outcome.json").is_file()
    assert (tmp_path / "report" / "index.html").is_file()


def test_the_readme_example_runs(tmp_path, monkeypatch):
    """README.md's Python example runs as it stands and gives what its comments say."""
    readme = DOC.parents[1] / "README.md"
    (block,) = python_blocks(readme.read_text(encoding="utf-8"))
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "readme"}
    exec(compile(block, "README.md", "exec"), namespace)
    result, back = namespace["result"], namespace["back"]
    assert result.reached_goal and result.followed  # type: ignore[attr-defined]
    assert back.kind.value == "reverse" and back.goal.value == "base"  # type: ignore[attr-defined]
    assert list(tmp_path.iterdir()) == []  # it writes nothing


def _section(doc: str, title: str) -> list[str]:
    """The names of a Google-style docstring section's entries (``a, b: text`` -> a, b)."""
    lines = doc.splitlines()
    if f"{title}:" not in (line.strip() for line in lines):
        return []
    start = [line.strip() for line in lines].index(f"{title}:") + 1
    names: list[str] = []
    for line in lines[start:]:
        if line.strip() and not line.startswith(" " * 4):
            break  # the next section (docstrings are dedented by inspect.getdoc)
        entry = re.match(r"^    (\w+(?:, \w+)*):", line)
        if entry:
            names += [name.strip() for name in entry.group(1).split(",")]
    return names


def test_section_reading():
    doc = "Do it.\n\nArgs:\n    a: one,\n        more.\n    b, c: two.\n\nRaises:\n    E: x."
    assert _section(doc, "Args") == ["a", "b", "c"] and _section(doc, "Raises") == ["E"]
    assert _section("Do it.", "Args") == []


def test_every_api_function_documents_its_parameters_and_errors():
    import builtins
    import inspect

    import routetools.api as api
    from routetools import errors

    functions = [getattr(api, n) for n in api.__all__ if inspect.isfunction(getattr(api, n))]
    assert len(functions) >= 12
    for function in functions:
        doc = inspect.getdoc(function) or ""
        parameters = list(inspect.signature(function).parameters)
        assert _section(doc, "Args") == parameters, function.__name__
        raised = _section(doc, "Raises")
        assert raised, f"{function.__name__} says what it raises"
        for name in raised:
            kind = getattr(errors, name, None) or getattr(builtins, name, None)
            assert isinstance(kind, type) and issubclass(kind, Exception), (function, name)
