"""Preloaded by the workers of ``--scheduler local`` (a ``LocalCluster``): Ctrl-C reaches
the whole process group, and it is the command's to handle (it stops the workers)."""

from __future__ import annotations

import signal
from typing import Any


def dask_setup(worker: Any) -> None:
    """Ignore SIGINT in this worker process (Dask calls this once the worker starts)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
