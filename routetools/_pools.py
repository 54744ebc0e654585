"""Process pools that end with the command: a shutdown that joins every worker, even in a pool
broken by a worker that died (workers leave Ctrl-C to their parent: ``io.signals.worker_init``),
and the helper processes of :mod:`multiprocessing` stopped with them."""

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


def _helpers() -> dict[str, object]:
    """multiprocessing's forkserver and resource tracker (private singletons)."""
    from multiprocessing import forkserver, resource_tracker

    return {
        "forkserver": getattr(forkserver, "_forkserver", None),
        "resource_tracker": getattr(resource_tracker, "_resource_tracker", None),
    }


def helpers_running() -> set[str]:
    """Which of them run now (their process id is known)."""
    return {
        name
        for name, helper in _helpers().items()
        if getattr(helper, "_forkserver_pid", None) or getattr(helper, "_pid", None)
    }


def stop_helper_processes(keep: set[str] | frozenset[str] = frozenset()) -> None:
    """Stop (and wait for) the forkserver and resource-tracker processes that
    :mod:`multiprocessing` starts on first use and would otherwise keep until this process
    exits, and then for a moment after it; they start again when next needed. Those named
    in ``keep`` (running before the pool was started: someone else's) are left alone, since
    a stopped resource tracker removes the resources that it tracks."""
    import contextlib
    import gc

    gc.collect()  # the pool's queues and semaphores: unregistered before the tracker stops
    for name, helper in _helpers().items():
        stop = getattr(helper, "_stop", None)
        if stop is not None and name not in keep:
            with contextlib.suppress(OSError):
                stop()
