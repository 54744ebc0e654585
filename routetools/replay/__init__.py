"""Replay: follow a route over a run's logged observations; parameter sweeps.

Public names: :func:`replay_to_dir` (a route on a run directory -> a replay directory, as
``routetools replay`` does), :func:`replay_route` / :func:`replay_observations` (pure), the
settings :class:`ReplayConfig`, :func:`run_sweep`, and the writers of the output
directories.

Calling the package, ``routetools.replay(route, run, ...)`` (that is, ``rt.replay``), calls
:func:`routetools.api.replay`.
"""

import sys
import types
from typing import Any

from routetools.io.replayfile import (
    OUTCOME_FILE,
    REPLAY_FORMAT,
    ROUTE_FILE,
    TIMELINE_FILE,
    write_replay_dir,
)
from routetools.replay.config import (
    ReplayConfig,
    all_keys,
    combinations,
    parse_assignments,
    parse_sweeps,
    replay_config_to_dict,
    split_overrides,
)
from routetools.replay.core import (
    TIMELINE_COLUMNS,
    Ending,
    Loss,
    Observations,
    Recognition,
    ReplayResult,
    TickRecord,
    Verdict,
    outcome_document,
    prepare_observations,
    replay_observations,
    replay_route,
    select_frames,
)
from routetools.replay.files import (
    SWEEP_FILE,
    SWEEP_FORMAT,
    SWEEP_META_FILE,
    replay_document,
    replay_to_dir,
    settings_document,
    write_sweep_dir,
)
from routetools.replay.sweep import (
    SWEEP_RESULT_COLUMNS,
    FrameWindow,
    SweepRow,
    prepare_route,
    run_sweep,
    sweep_csv,
)

__all__ = [
    "OUTCOME_FILE",
    "REPLAY_FORMAT",
    "ROUTE_FILE",
    "SWEEP_FILE",
    "SWEEP_FORMAT",
    "SWEEP_META_FILE",
    "SWEEP_RESULT_COLUMNS",
    "TIMELINE_COLUMNS",
    "TIMELINE_FILE",
    "Ending",
    "FrameWindow",
    "Loss",
    "Observations",
    "Recognition",
    "ReplayConfig",
    "ReplayResult",
    "SweepRow",
    "TickRecord",
    "Verdict",
    "all_keys",
    "combinations",
    "outcome_document",
    "parse_assignments",
    "parse_sweeps",
    "prepare_observations",
    "prepare_route",
    "replay_config_to_dict",
    "replay_document",
    "replay_observations",
    "replay_route",
    "replay_to_dir",
    "run_sweep",
    "select_frames",
    "settings_document",
    "split_overrides",
    "sweep_csv",
    "write_replay_dir",
    "write_sweep_dir",
]


class _ReplayPackage(types.ModuleType):
    """``routetools.replay`` is also the API's ``rt.replay``: the package's name is the
    function's, so calling the package calls :func:`routetools.api.replay`."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        from routetools.api import replay

        return replay(*args, **kwargs)


sys.modules[__name__].__class__ = _ReplayPackage
