"""Replay: follow a route over a run's logged observations; parameter sweeps.

Public names: :func:`replay_to_dir` (a route on a run directory -> a replay directory),
:func:`replay_route` / :func:`replay_observations` (pure), the settings
:class:`ReplayConfig` and :func:`apply_settings`, :func:`run_sweep`, the results
:class:`Replay` and :class:`Sweep`, and the writers of the output directories. The use
cases are ``rt.replay_route`` and ``rt.replay_sweep`` (:mod:`routetools.api`).
"""

from routetools.io.replayfile import (
    OUTCOME_FILE,
    REPLAY_FORMAT,
    ROUTE_FILE,
    TIMELINE_FILE,
    write_replay_dir,
)
from routetools.replay.config import (
    ReplayConfig,
    Setting,
    all_keys,
    apply_settings,
    check_min_period_use,
    combinations,
    parse_assignments,
    parse_sweeps,
    replay_config_to_dict,
    split_overrides,
)
from routetools.replay.core import (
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
    Replay,
    replay_document,
    replay_run,
    replay_to_dir,
    settings_document,
    sweep_meta,
    write_sweep_dir,
)
from routetools.replay.records import (
    TIMELINE_COLUMNS,
    Ending,
    Loss,
    Observations,
    Recognition,
    ReplayResult,
    TickRecord,
    Verdict,
)
from routetools.replay.sweep import (
    SWEEP_RESULT_COLUMNS,
    FrameWindow,
    Sweep,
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
    "Replay",
    "ReplayConfig",
    "ReplayResult",
    "Setting",
    "Sweep",
    "SweepRow",
    "TickRecord",
    "Verdict",
    "all_keys",
    "apply_settings",
    "check_min_period_use",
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
    "replay_run",
    "replay_to_dir",
    "run_sweep",
    "select_frames",
    "settings_document",
    "split_overrides",
    "sweep_csv",
    "sweep_meta",
    "write_replay_dir",
    "write_sweep_dir",
]
