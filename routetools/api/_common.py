"""What the use cases share: the path-or-record arguments, the output check, and reading
the formats."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from routetools.model import Route, Run
    from routetools.model.world import World
    from routetools.scene import SceneConfig


PathLike = str | os.PathLike[str]


def write_ingested(run: Run, out_dir: PathLike | None, force: bool) -> Run:
    """``run``, written to ``out_dir`` first when one is given (its ``path`` then that
    directory)."""
    if out_dir is None:
        return run
    from routetools.io.rundir import write_run

    write_run(Path(out_dir), run, force=force)
    return dataclasses.replace(run, path=Path(out_dir))


def check_output_path(out_dir: PathLike | None, force: bool, inputs: Sequence[Any]) -> None:
    """Refuse ``out_dir`` (when given) before any work, as the commands do: it exists and
    ``force`` is not given, it was not written by routetools, or it is one of the
    ``inputs`` given as paths."""
    if out_dir is not None:
        from routetools.io.files import check_output

        check_output(Path(out_dir), force, [i for i in inputs if isinstance(i, str | os.PathLike)])


def read_run(path: PathLike) -> Run:
    """Read a run directory (``routetools.run``).

    Args:
        path: the run directory.

    Raises:
        MissingRunError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        RunFormatError: a missing file or column, a wrong type, an unknown version (the
            message names the file and column).
    """
    from routetools.io.rundir import read_run as read

    return read(Path(path))


def load_route(path: PathLike) -> Route:
    """Read a route file (``routetools.route`` JSON).

    Args:
        path: the route file.

    Raises:
        MissingFileError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        FileFormatError: a file that is not UTF-8 JSON, or too large.
        ValidationError: a document that breaks the format (every problem listed).
    """
    from routetools.io.routefile import load_route as load

    return load(Path(path))


def load_world(path: PathLike) -> World:
    """Read a world file (``routetools.world`` YAML) of the simulator.

    Args:
        path: the world file.

    Raises:
        MissingFileError: ``path`` does not exist (also a :class:`FileNotFoundError`).
        FileFormatError: an empty file, not UTF-8 YAML, or too large.
        ValidationError: a document that breaks the format (every problem listed).
    """
    from routetools.io.worldfile import load_world as load

    return load(Path(path))


def scene_config_of(
    config: SceneConfig | PathLike | None, settings: Mapping[str, str | float] | None = None
) -> SceneConfig:
    """The scene configuration ``config`` gives (a record, an override file or the
    defaults), with ``settings`` (``--set``) over it."""
    from routetools.scene import SceneConfig, config_with_overrides, load_scene_config

    if not isinstance(config, SceneConfig):
        config = load_scene_config(None if config is None else Path(config))
    return config_with_overrides(config, settings) if settings else config


def run_of(run: Run | PathLike) -> Run:
    """``run``, read first when it is the path of a run directory."""
    return read_run(run) if isinstance(run, str | os.PathLike) else run


def route_of(route: Route | PathLike) -> Route:
    """``route``, loaded first when it is the path of a route file."""
    return load_route(route) if isinstance(route, str | os.PathLike) else route
