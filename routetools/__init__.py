"""routetools: offline analysis and replay of landmark-and-compass robot routes.

``import routetools as rt`` gives the stages as functions (:mod:`routetools.api`):
``rt.ingest_bag``, ``rt.build_route``, ``rt.reverse_route``, ``rt.replay_route``,
``rt.simulate``, ``rt.run_experiment``, ``rt.run_pipeline``, ``rt.write_report``,
``rt.compare``, ``rt.export_foxglove``..., and the records they take (``rt.Mirror()`` and
``rt.Predicted(speed_cells_per_tick=0.5)``, ``rt.reverse_route``'s methods). Each name is
imported when first used, so ``import routetools`` itself costs nothing.
"""

from __future__ import annotations

import logging

TYPE_CHECKING = False  # (not typing's: importing typing alone costs more than this module)

__all__ = [
    "Experiment",
    "Inspection",
    "Method",
    "Mirror",
    "Predicted",
    "Replay",
    "ReverseMethod",
    "Sweep",
    "__version__",
    "build_route",
    "build_routes",
    "compare",
    "export_foxglove",
    "export_frames",
    "export_tum",
    "ingest_bag",
    "ingest_batch",
    "ingest_images",
    "ingest_log",
    "inspect_recording",
    "load_route",
    "load_world",
    "read_run",
    "render_run",
    "replay_route",
    "replay_sweep",
    "reverse_route",
    "run_experiment",
    "run_pipeline",
    "run_sensitivity",
    "sample_path",
    "simulate",
    "write_report",
]

# the library logs (what ingest skips, for one) but shows nothing until the application
# configures logging; ``routetools -v`` does
logging.getLogger(__name__).addHandler(logging.NullHandler())

API_NAMES = frozenset(__all__) - {"__version__"}
"""The functions and records of :mod:`routetools.api` offered here."""

if TYPE_CHECKING:
    from routetools.api import (
        Experiment,
        Inspection,
        Method,
        Mirror,
        Predicted,
        Replay,
        ReverseMethod,
        Sweep,
        build_route,
        build_routes,
        compare,
        export_foxglove,
        export_frames,
        export_tum,
        ingest_bag,
        ingest_batch,
        ingest_images,
        ingest_log,
        inspect_recording,
        load_route,
        load_world,
        read_run,
        render_run,
        replay_route,
        replay_sweep,
        reverse_route,
        run_experiment,
        run_pipeline,
        run_sensitivity,
        sample_path,
        simulate,
        write_report,
    )


def __getattr__(name: str) -> object:
    # imported when asked for: importlib.metadata costs ~40 ms, the API its stages
    if name in API_NAMES:
        from routetools import api

        value: object = getattr(api, name)
    elif name == "__version__":
        from routetools._version import __version__  # importlib.metadata costs ~40 ms

        value = __version__
    else:
        raise AttributeError(f"module 'routetools' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
