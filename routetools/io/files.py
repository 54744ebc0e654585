"""Reading documents safely and writing outputs atomically.

Readers never modify their input. Writers put the whole output in a temporary sibling and
rename it into place, so a failed or interrupted write leaves nothing half-written, and they
refuse to replace an existing output unless ``force`` is set.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any, TypeVar

from routetools.errors import (
    FileFormatError,
    MissingFileError,
    OutputExistsError,
    Param,
    RouteToolsError,
)
from routetools.io.signals import signals_deferred

MAX_DOCUMENT_BYTES = 64 * 1024 * 1024
"""Largest route/world/config document accepted (64 MiB)."""


def read_text(path: Path, what: str, max_bytes: int = MAX_DOCUMENT_BYTES) -> str:
    """Read a UTF-8 text file of at most ``max_bytes``, or raise :class:`FileFormatError`."""
    try:
        size = path.stat().st_size
    except FileNotFoundError as err:
        raise MissingFileError(f"{what} {path} does not exist.") from err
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
    if not text.strip():
        raise FileFormatError(f"{source} is empty; a JSON document was expected.")
    try:
        return json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as err:
        hint = " (the file looks truncated)" if err.pos >= len(text.rstrip()) else ""
        # "Unterminated string starting at" already ends in "at"
        what = err.msg.removesuffix(" at")
        raise FileFormatError(
            f"{source} is not valid JSON: {what} at line {err.lineno} column {err.colno}{hint}."
        ) from err
    except ValueError as err:
        raise FileFormatError(f"{source} is not valid JSON: {err}.") from err
    except RecursionError as err:
        raise FileFormatError(f"{source} is not valid JSON: it is nested too deeply.") from err


def parse_yaml(text: str, source: str, loader: Any = None) -> Any:
    """Parse YAML with PyYAML's safe loader (or ``loader``, a subclass of it). Every failure
    is one :class:`FileFormatError` sentence: a syntax error with its line and column, a
    scalar that does not convert (``2021-13-45``, ``!!int x``), nesting too deep."""
    import yaml

    try:
        return yaml.load(text, Loader=loader or yaml.SafeLoader)  # safe loaders only
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1} column {mark.column + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise FileFormatError(f"{source} is not valid YAML{where}: {problem}.") from err
    except (ValueError, TypeError, OverflowError) as err:
        raise FileFormatError(
            f"{source} is not valid YAML: a value does not convert ({err})."
        ) from err
    except RecursionError as err:
        raise FileFormatError(f"{source} is not valid YAML: it is nested too deeply.") from err


KNOWN_FORMATS = {
    "routetools.route": "route",
    "routetools.world": "world",
    "routetools.run": "run",
    "routetools.log": "simulation log",
}
"""Format tags of the documents a user may hand to the wrong command, and what they are."""


def document_format(text: str) -> str | None:
    """The ``format`` tag of a JSON or YAML document's top level, or ``None`` (never
    raises: used to say what a file is when it is not what a command wanted)."""
    try:
        document = json.loads(text)
    except (ValueError, RecursionError):
        try:
            import yaml

            document = yaml.safe_load(text)
        except Exception:  # any unreadable text simply has no tag
            return None
    tag = document.get("format") if isinstance(document, dict) else None
    return tag if isinstance(tag, str) else None


def wrong_document(path: Path | str, text: str, wanted: str) -> FileFormatError | None:
    """An error saying that ``path`` is another routetools format than ``wanted`` (a
    format tag), or ``None`` when its text names no other known format."""
    tag = document_format(text)
    if tag is None or tag == wanted or tag not in KNOWN_FORMATS:
        return None
    return FileFormatError(
        f"{path} is a {KNOWN_FORMATS[tag]} file ({tag}), not a {KNOWN_FORMATS[wanted]}; "
        f"give a {wanted} file."
    )


Parsed = TypeVar("Parsed")


def parse_as(
    path: Path | str, text: str, wanted: str, parse: Callable[[str, str], Parsed]
) -> Parsed:
    """``parse(text, str(path))``; when that fails and the text is another routetools
    format than ``wanted``, the error says so instead (:func:`wrong_document`)."""
    try:
        return parse(text, str(path))
    except RouteToolsError:
        wrong = wrong_document(path, text, wanted)
        if wrong is not None:
            raise wrong from None
        raise


def dump_json(document: Any) -> str:
    """Serialise deterministically: two-space indent, sorted as given, trailing newline."""
    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


OUTPUT_MARKERS = ("meta.json", "outcome.json", "summary.json", "sweep.json")
"""Files whose ``format`` tag (``routetools.*``) marks a directory as a routetools output."""

_REPLACE_RACE = {errno.EEXIST, errno.ENOTEMPTY, errno.ENOTDIR, errno.EISDIR}


def output_format(path: Path) -> str | None:
    """The ``routetools.*`` format tag of the output held by directory ``path``, or ``None``
    when it holds none (only its marker files are read, never more than 1 MiB of each)."""
    for name in OUTPUT_MARKERS:
        marker = path / name
        try:
            if not marker.is_file() or marker.stat().st_size > 1024 * 1024:
                continue
            document = json.loads(marker.read_bytes())
        except (OSError, ValueError):
            continue
        tag = document.get("format") if isinstance(document, dict) else None
        if isinstance(tag, str) and tag.startswith("routetools."):
            return tag
    return _rendered_bag_format(path)


def _rendered_bag_format(path: Path) -> str | None:
    """``routetools.render`` when ``path`` is a rosbag2 directory that routetools rendered."""
    import yaml

    metadata = path / "metadata.yaml"
    try:
        if not metadata.is_file() or metadata.stat().st_size > 1024 * 1024:
            return None
        document = yaml.safe_load(metadata.read_text(encoding="utf-8"))
        custom = document["rosbag2_bagfile_information"]["custom_data"]
        tag = custom.get("routetools") if isinstance(custom, dict) else None
    except (OSError, ValueError, TypeError, KeyError, yaml.YAMLError):
        return None
    return tag if isinstance(tag, str) and tag.startswith("routetools.") else None


def _resolved(path: Path) -> Path:
    try:
        return Path(os.path.realpath(path))
    except OSError:  # a symlink loop: compare the name as given
        return Path(os.path.abspath(path))


def check_output(
    path: Path, force: bool = False, inputs: Iterable[str | os.PathLike[str] | None] = ()
) -> None:
    """Refuse an output that must not be (re)placed, in one sentence.

    Always refused: the working directory or one of its parents, an input, a directory
    holding one, or a path inside an input directory (inputs are never modified). An
    existing output is replaced only with ``force``: a file always, a directory only when
    empty or when it holds a routetools output (:func:`output_format`).
    """
    path = Path(path)
    target = _resolved(path)
    try:
        cwd = Path.cwd().resolve()
    except OSError:
        cwd = None
    if cwd is not None and (target == cwd or target in cwd.parents):
        raise OutputExistsError(
            f"the output {path} is the working directory or one of its parents; "
            "give the name of a new directory."
        )
    for source in inputs:
        if source is None or str(source) == "-":
            continue
        resolved = _resolved(Path(source))
        if resolved == target:
            raise OutputExistsError(f"the output {path} is an input; give another name.")
        if target in resolved.parents:
            raise OutputExistsError(
                f"the output {path} holds the input {source}; give another name."
            )
        if resolved in target.parents and resolved.is_dir():
            raise OutputExistsError(
                f"the output {path} is inside the input {source}, which is never modified; "
                "give a name outside it."
            )
    if not path.exists() and not path.is_symlink():
        return
    if not force:
        raise OutputExistsError(
            f"{path} already exists; use ", Param("force", True), " to replace it."
        )
    foreign = path.is_dir() and not path.is_symlink() and any(path.iterdir())
    if foreign and output_format(path) is None:
        raise OutputExistsError(
            f"{path} is a directory that routetools did not write (no routetools "
            "meta.json, outcome.json or summary.json in it); ",
            Param("force", True),
            " replaces only routetools outputs, so move it away or give another name.",
        )
    added = added_files(path) if foreign else []
    if added:
        shown = ", ".join(added[:5]) + (f" and {len(added) - 5} more" if len(added) > 5 else "")
        raise OutputExistsError(
            f"{path} holds files that routetools did not write: {shown}; ",
            Param("force", True),
            " replaces only what routetools wrote, so move them out of it (or give another name).",
        )


FILE_LIST = ".routetools-files"
"""The list of the files of an output directory, one relative path a line, written into it
when it is committed (:func:`commit_output`): ``force`` replaces the directory only while it
holds no other file."""


def _files_under(path: Path) -> list[str]:
    """Relative POSIX paths of every file (and symbolic link) under ``path``, sorted."""
    found = []
    for root, dirs, files in os.walk(path):
        here = Path(root)
        links = [d for d in dirs if (here / d).is_symlink()]  # listed, never followed
        found += [(here / name).relative_to(path).as_posix() for name in [*files, *links]]
    return sorted(found)


def added_files(path: Path) -> list[str]:
    """The files under output directory ``path`` that its :data:`FILE_LIST` does not name
    (added after routetools wrote it); none for a directory without the list (written
    before routetools kept one)."""
    try:
        listed = set((path / FILE_LIST).read_text(encoding="utf-8").splitlines())
    except (OSError, UnicodeDecodeError):
        return []
    return [name for name in _files_under(path) if name not in listed and name != FILE_LIST]


def _temp_prefix(path: Path) -> str:
    """The start of the name of ``path``'s temporary siblings: ``.NAME.PID.`` (then
    ``tempfile``'s 8 random characters and ``.tmp``, ``.old`` or ``path``'s suffix)."""
    return f".{path.name}.{os.getpid()}."


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # another user's process: alive
        return True
    return True


def remove_stale_temporaries(path: Path) -> list[Path]:
    """Remove the temporary siblings of ``path`` (see :func:`_temp_prefix`) whose process has
    died without removing them (killed by SIGKILL, or a power cut); return them. Only names
    of that exact form are touched, and only when no process of their pid is alive."""
    parent = path.parent if str(path.parent) else Path(".")
    suffixes = "|".join(re.escape(s) for s in sorted({".tmp", ".old", path.suffix}))
    pattern = re.compile(rf"\.{re.escape(path.name)}\.(\d+)\.[a-z0-9_]{{8}}(?:{suffixes})")
    removed: list[Path] = []
    try:
        entries = list(os.scandir(parent))
    except OSError:
        return removed
    for entry in entries:
        match = pattern.fullmatch(entry.name)
        if match is None or int(match.group(1)) == os.getpid() or _alive(int(match.group(1))):
            continue
        stale = Path(entry.path)
        if entry.is_dir(follow_symlinks=False):
            shutil.rmtree(stale, ignore_errors=True)
        else:
            with contextlib.suppress(OSError):
                stale.unlink()
        removed.append(stale)
    return removed


def temporary_sibling(path: Path) -> Path:
    """A new temporary directory beside ``path`` (its parent created), where an output is
    built before :func:`commit_output` renames it; stale ones of dead processes are removed
    first (:func:`remove_stale_temporaries`)."""
    parent = path.parent if str(path.parent) else Path(".")
    parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path)
    return Path(tempfile.mkdtemp(prefix=_temp_prefix(path), suffix=".tmp", dir=parent))


def commit_output(produced: Path, path: Path, force: bool = False) -> None:
    """Move the finished ``produced`` (a file or directory) to ``path`` in one rename.

    Without ``force`` the rename never replaces anything: when another process wrote
    ``path`` meanwhile, this one fails in a sentence and ``path`` stays whole. With
    ``force`` the replaced output is first moved aside, and put back if the move fails.
    A signal arriving meanwhile is raised only once ``path`` is one whole output.
    """
    parent = path.parent if str(path.parent) else Path(".")
    if produced.is_dir() and not produced.is_symlink():
        listing = "".join(f"{name}\n" for name in _files_under(produced) if name != FILE_LIST)
        (produced / FILE_LIST).write_text(listing, encoding="utf-8")
    with signals_deferred():
        if not force or (not path.exists() and not path.is_symlink()):
            try:
                _rename_new(produced, path)
                return
            except OSError as err:
                if err.errno not in _REPLACE_RACE:
                    raise FileFormatError(f"cannot write {path}: {err.strerror}.") from err
                if not force:
                    raise OutputExistsError(
                        f"{path} was written by another process meanwhile; it was not "
                        "replaced (use ",
                        Param("force", True),
                        " to replace it).",
                    ) from err
        check_output(path, force)
        old = Path(tempfile.mkdtemp(prefix=_temp_prefix(path), suffix=".old", dir=parent))
        try:
            try:
                os.rename(path, old / "previous")
            except FileNotFoundError:
                pass  # another process moved it away meanwhile
            except OSError as err:
                raise FileFormatError(f"cannot replace {path}: {err.strerror}.") from err
            try:
                _rename_new(produced, path)
            except OSError as err:
                if (old / "previous").exists() and not path.exists():
                    os.rename(old / "previous", path)
                if err.errno in _REPLACE_RACE:
                    raise OutputExistsError(
                        f"{path} was written by another process meanwhile; it was not replaced."
                    ) from err
                raise FileFormatError(f"cannot write {path}: {err.strerror}.") from err
        finally:
            shutil.rmtree(old, ignore_errors=True)


def _rename_new(produced: Path, path: Path) -> None:
    """Rename that never replaces an existing ``path`` (a file by a hard link)."""
    if produced.is_dir():
        os.rename(produced, path)  # fails on an existing non-empty directory or a file
        return
    try:
        os.link(produced, path)  # fails on any existing path, atomically
    except OSError as err:
        if err.errno in _REPLACE_RACE:
            raise
        os.rename(produced, path)  # a file system without hard links
        return
    produced.unlink()


def write_file_atomic(path: Path, data: bytes | str, force: bool = False) -> None:
    """Write ``data`` to ``path`` via a temporary sibling and a rename."""
    check_output(path, force)
    if path.exists() and path.is_dir():
        raise OutputExistsError(f"{path} is a directory; give a file name.")
    payload = data.encode("utf-8") if isinstance(data, str) else data
    parent = path.parent if str(path.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(path)
        fd, tmp_name = tempfile.mkstemp(prefix=_temp_prefix(path), suffix=".tmp", dir=parent)
    except OSError as err:
        raise FileFormatError(f"cannot write {path}: {err.strerror}.") from err
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
        os.chmod(tmp, 0o644)
        commit_output(tmp, path, force)
    finally:
        tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_directory(path: Path, force: bool = False) -> Iterator[Path]:
    """Yield a temporary directory that becomes ``path`` only if the block succeeds.

    On failure or interrupt the temporary directory is removed and ``path`` is left as it
    was. With ``force`` an existing ``path`` is replaced (when :func:`check_output` allows
    it), but only after the new one is complete.
    """
    path = Path(path)
    check_output(path, force)
    try:
        tmp = temporary_sibling(path)
    except OSError as err:
        raise FileFormatError(f"cannot create {path}: {err.strerror}.") from err
    try:
        yield tmp
        os.chmod(tmp, 0o755)
        commit_output(tmp, path, force)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_path_atomic(path: Path, write: Callable[[Path], None], force: bool = False) -> None:
    """Run ``write(tmp_path)`` (e.g. a library's save function) and rename to ``path``."""
    check_output(path, force)
    parent = path.parent if str(path.parent) else Path(".")
    parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path)
    fd, tmp_name = tempfile.mkstemp(prefix=_temp_prefix(path), suffix=path.suffix, dir=parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        commit_output(tmp, path, force)
    finally:
        tmp.unlink(missing_ok=True)
