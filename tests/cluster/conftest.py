"""A real Dask cluster for the tests: one ``dask scheduler`` and two ``dask worker``
processes on 127.0.0.1, started from this environment's ``dask`` command, each the leader
of its own process group, all killed (and waited for) afterwards."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from tests.factories.processes import group_members

WORKERS = 2
START_TIMEOUT_S = 60.0


@dataclass
class Cluster:
    """A running cluster: its scheduler's address, a client of the test's own, and the
    processes (their logs in ``logs``)."""

    address: str
    client: Any
    processes: list[subprocess.Popen]
    logs: Path

    def worker_pids(self) -> dict[str, int]:
        """Worker address -> process id (the worker process itself, not its nanny)."""
        return self.client.run(os.getpid)

    def wait_for_workers(self, count: int = WORKERS) -> None:
        """Until ``count`` workers are connected."""
        self.client.wait_for_workers(count, timeout=START_TIMEOUT_S)


def _dask_command() -> list[str]:
    """This environment's ``dask`` entry point (``python -m dask`` without it)."""
    script = Path(sys.executable).with_name("dask")
    return [str(script)] if script.exists() else [sys.executable, "-m", "dask"]


def _start(args: list[str], log: Path) -> subprocess.Popen:
    with open(log, "wb") as out:
        return subprocess.Popen(
            [*_dask_command(), *args],
            stdout=out,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )


def _stop(processes: list[subprocess.Popen]) -> list[int]:
    """Kill every process group (a worker's nanny and its worker alike); the processes
    still alive afterwards (none, unless something is wrong)."""
    for proc in processes:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    for proc in processes:
        proc.wait(timeout=30)
    deadline = time.monotonic() + 10
    left = [pid for proc in processes for pid in group_members(proc.pid)]
    while left and time.monotonic() < deadline:
        time.sleep(0.1)
        left = [pid for proc in processes for pid in group_members(proc.pid)]
    return left


@pytest.fixture(scope="package")
def cluster(tmp_path_factory: pytest.TempPathFactory):
    """A scheduler on a free port of 127.0.0.1 (``--port 0``: the scheduler picks it and
    writes its address to a scheduler file) and two one-thread workers, each under a nanny
    (which restarts a worker that was killed); yields once both workers are connected."""
    distributed = pytest.importorskip(
        "distributed", reason="the cluster tests need Dask: pip install 'routetools[dask]'"
    )
    if not Path("/proc/self/stat").exists():
        pytest.skip("needs Linux /proc to check that no process is left")
    root = tmp_path_factory.mktemp("cluster")
    info = root / "scheduler.json"
    processes = [
        _start(
            [
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(info),
            ],
            root / "scheduler.log",
        )
    ]
    client = None
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        while not info.exists() or not info.read_text().strip():
            if time.monotonic() > deadline or processes[0].poll() is not None:
                pytest.fail(f"the scheduler did not start: {(root / 'scheduler.log').read_text()}")
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        for n in range(WORKERS):
            processes.append(
                _start(
                    [
                        "worker",
                        address,
                        "--nthreads",
                        "1",
                        "--host",
                        "127.0.0.1",
                        "--no-dashboard",
                        "--memory-limit",
                        "0",
                        "--death-timeout",
                        "30",
                        "--local-directory",
                        str(root / f"worker{n}"),
                    ],
                    root / f"worker{n}.log",
                )
            )
        client = distributed.Client(address, timeout=30, set_as_default=False)
        found = Cluster(address, client, processes, root)
        found.wait_for_workers()
        yield found
    finally:
        if client is not None:
            client.close()
        left = _stop(processes)
    assert not left, f"processes left after the cluster was stopped: {left}"
