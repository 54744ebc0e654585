"""Process pools that end with the command: a shutdown that joins every worker, even in a pool
broken by a worker that died (workers leave Ctrl-C to their parent: ``io.signals.worker_init``)."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor


def shutdown_and_join(executor: ProcessPoolExecutor, timeout_s: float = 10.0) -> None:
    """Shut ``executor`` down (tasks not started are dropped) and join its workers; a worker
    still alive after ``timeout_s`` is terminated (so a pool broken by a dead worker, whose
    shutdown would wait for the others forever on Python 3.11, still ends)."""
    import time

    workers = list((getattr(executor, "_processes", None) or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    deadline = time.monotonic() + timeout_s
    for worker in workers:
        worker.join(max(0.0, deadline - time.monotonic()))
        if worker.is_alive():
            worker.terminate()
            worker.join(5.0)
        if worker.is_alive():
            worker.kill()
            worker.join()
    manager = getattr(executor, "_executor_manager_thread", None)
    if manager is not None:
        manager.join()
