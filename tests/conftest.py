"""Shared fixtures: the real-data folder beside the project, a seeded generator."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.factories.processes import cpu_seconds, group_members

PROJECT_ROOT = Path(__file__).resolve().parents[1]
REALDATA = PROJECT_ROOT.parent / "shared" / "realdata"


@pytest.fixture
def realdata() -> Path:
    """The public recordings of ../shared/realdata; skip when that folder is absent."""
    if not REALDATA.is_dir():
        pytest.skip(f"real-data folder {REALDATA} is absent (it sits beside the project in CI)")
    return REALDATA


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded random generator."""
    return np.random.default_rng(20261213)


@pytest.fixture
def run_in_own_group():
    """``run(args) -> (returncode, most_processes_seen, processes_left)``: run a command as
    the leader of a new process group, count the group's processes while it runs (every
    10 ms) and list those still alive the moment it has exited. With ``interrupt_at=N`` the
    group gets ``signum`` (SIGINT) once N of its processes are seen; with
    ``interrupt_after_cpu_s=S``, once the command has used S seconds of CPU."""
    import contextlib
    import os
    import signal
    import subprocess
    import sys
    import tempfile
    import time

    if not Path("/proc/self/stat").exists():
        pytest.skip("needs Linux /proc to list a process group")

    def run(
        args: list[str],
        timeout_s: float = 120,
        interrupt_at: int | None = None,
        signum: int = signal.SIGINT,
        interrupt_after_cpu_s: float | None = None,
    ) -> tuple[int, int, list[int]]:
        with tempfile.TemporaryFile() as err:
            # not a pipe: reading a pipe to its end would wait for the processes that
            # inherited it, i.e. for the very processes looked for
            proc = subprocess.Popen(
                [sys.executable, "-m", "routetools.cli.main", *args],
                start_new_session=True,
                stdout=subprocess.DEVNULL,
                stderr=err,
            )
            most = 1
            deadline = time.monotonic() + timeout_s
            while proc.poll() is None:
                if time.monotonic() > deadline:
                    proc.kill()
                most = max(most, len(group_members(proc.pid)))
                due = (interrupt_at is not None and most >= interrupt_at) or (
                    interrupt_after_cpu_s is not None
                    and cpu_seconds(proc.pid) >= interrupt_after_cpu_s
                )
                if due:
                    os.killpg(proc.pid, signum)  # as Ctrl-C in a terminal does (SIGINT)
                    interrupt_at = interrupt_after_cpu_s = None
                time.sleep(0.01)
            left = group_members(proc.pid)
            for pid in left:  # do not leave them to other tests
                with contextlib.suppress(OSError):
                    os.kill(pid, signal.SIGKILL)
        return proc.returncode, most, left

    return run
