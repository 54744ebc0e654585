"""The stages as functions: ``import routetools as rt`` and call them (the CLI calls these).

Each function takes model objects or paths and returns model objects; those that can write
their output do so only when given ``out_dir`` (atomically, and never over an existing
output without ``force=True``, as the commands do)::

    import routetools as rt

    run = rt.ingest_bag(rt.sample_path("recordings/out.mcap"))
    route = rt.build_route(run)
    back = rt.reverse_route(route)
    result = rt.replay_route(route, run)
    result.followed, result.reached_goal, result.timeline

Heavy libraries (pandas, OpenCV, matplotlib) are imported by the functions that need them,
so importing this module is light. See ``docs/api.md``.
"""

from __future__ import annotations

from routetools.api._common import load_route, load_world, read_run
from routetools.api.ingest import (
    Inspection,
    ingest_bag,
    ingest_batch,
    ingest_images,
    ingest_log,
    inspect_recording,
)
from routetools.api.outputs import compare, export_foxglove, export_frames, export_tum, write_report
from routetools.api.routes import (
    build_route,
    build_routes,
    replay_route,
    replay_sweep,
    reverse_route,
)
from routetools.api.sim import Experiment, render_run, run_experiment, run_sensitivity, simulate
from routetools.io.samples import sample_path
from routetools.pipeline import run_pipeline
from routetools.reverse.method import Method, Mirror, Predicted, ReverseMethod

__all__ = [
    "Experiment",
    "Inspection",
    "Method",
    "Mirror",
    "Predicted",
    "Replay",
    "ReverseMethod",
    "Sweep",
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

_STAGE_RECORDS = {"Replay": "routetools.replay.files", "Sweep": "routetools.replay.sweep"}
"""The results that live with their stage, by the module that defines them."""


def __getattr__(name: str) -> object:
    # a stage's result is imported when first asked for: the replay stage loads pandas
    if name in _STAGE_RECORDS:
        import importlib

        return getattr(importlib.import_module(_STAGE_RECORDS[name]), name)
    raise AttributeError(f"module 'routetools.api' has no attribute {name!r}")
