"""Reading documents safely and writing outputs atomically.

Readers never modify their input. Writers put the whole output in a temporary sibling and
rename it into place, so a failed or interrupted write leaves nothing half-written, and they
refuse to replace an existing output unless ``force`` is set.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from routetools.errors import FileFormatError, OutputExistsError

MAX_DOCUMENT_BYTES = 64 * 1024 * 1024
"""Largest route/world/config document accepted (64 MiB)."""


def read_text(path: Path, what: str, max_bytes: int = MAX_DOCUMENT_BYTES) -> str:
    """Read a UTF-8 text file of at most ``max_bytes``, or raise :class:`FileFormatError`."""
    try:
        size = path.stat().st_size
    except FileNotFoundError as err:
        raise FileFormatError(f"{what} {path} does not exist.") from err
    except OSError as err:
        raise FileFormatError(f"{what} {path} cannot be read: {err.strerror}.") from err
    if path.is_dir():
        raise FileFormatError(f"{what} {path} is a directory, not a file.")
    if size > max_bytes:
        raise FileFormatError(
            f"{what} {path} is {size} bytes, more than the limit of {max_bytes} bytes."
        )
    try:
        data = path.read_bytes()
    except OSError as err:
        raise FileFormatError(f"{what} {path} cannot be read: {err.strerror}.") from err
    return decode_utf8(data, f"{what} {path}")


def decode_utf8(data: bytes, source: str) -> str:
    """Decode UTF-8 (a leading byte-order mark is tolerated) or raise a clear error."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise FileFormatError(
            f"{source} is not UTF-8 text (invalid byte at offset {err.start})."
        ) from err


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f'duplicate key "{key}"')
        out[key] = value
    return out


def parse_json(text: str, source: str) -> Any:
    """Parse strict JSON: no NaN/Infinity, no duplicate keys; errors name line and column."""
    try:
        return json.loads(
            text, parse_constant=_reject_constant, object_pairs_hook=_no_duplicates
        )
    except json.JSONDecodeError as err:
        hint = " (the file looks truncated)" if err.pos >= len(text.rstrip()) else ""
        raise FileFormatError(
            f"{source} is not valid JSON: {err.msg} at line {err.lineno} column {err.colno}"
            f"{hint}."
        ) from err
    except ValueError as err:
        raise FileFormatError(f"{source} is not valid JSON: {err}.") from err


def dump_json(document: Any) -> str:
    """Serialise deterministically: two-space indent, sorted as given, trailing newline."""
    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def check_output(path: Path, force: bool) -> None:
    """Refuse to replace an existing output without ``force``."""
    if path.exists() and not force:
        raise OutputExistsError(f"{path} already exists; use --force to replace it.")


def write_file_atomic(path: Path, data: bytes | str, force: bool = False) -> None:
    """Write ``data`` to ``path`` via a temporary sibling and a rename."""
    check_output(path, force)
    if path.exists() and path.is_dir():
        raise OutputExistsError(f"{path} is a directory; give a file name.")
    payload = data.encode("utf-8") if isinstance(data, str) else data
    parent = path.parent if str(path.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent)
    except OSError as err:
        raise FileFormatError(f"cannot write {path}: {err.strerror}.") from err
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_output(target: str, data: str, force: bool = False) -> None:
    """Write text to a file atomically, or to standard output when ``target`` is ``-``."""
    if target == "-":
        sys.stdout.write(data)
        sys.stdout.flush()
        return
    write_file_atomic(Path(target), data, force=force)


@contextlib.contextmanager
def atomic_directory(path: Path, force: bool = False) -> Iterator[Path]:
    """Yield a temporary directory that becomes ``path`` only if the block succeeds.

    On failure the temporary directory is removed and ``path`` is left as it was. With
    ``force`` an existing ``path`` is replaced, but only after the new one is complete.
    """
    check_output(path, force)
    parent = path.parent if str(path.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent))
    except OSError as err:
        raise FileFormatError(f"cannot create {path}: {err.strerror}.") from err
    try:
        yield tmp
        os.chmod(tmp, 0o755)
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=parent))
            os.replace(path, old / "previous") if path.is_dir() else os.replace(path, old / "f")
            os.replace(tmp, path)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def write_path_atomic(path: Path, write: Callable[[Path], None], force: bool = False) -> None:
    """Run ``write(tmp_path)`` (e.g. a library's save function) and rename to ``path``."""
    check_output(path, force)
    parent = path.parent if str(path.parent) else Path(".")
    parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
