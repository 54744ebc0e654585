"""Where the independent tasks of an experiment, a sweep or a batch ingest run: a local
process pool, or a Dask cluster (``dask.distributed``, an optional extra).

Both sides run ``fn(context, task)`` for every task and hand the results back to the
caller, who writes every output itself (workers never write files). Tasks go out in
batches (:func:`batch_sizes`: few enough that the per-batch cost stays small against the
work, many enough that the workers stay busy); results arrive as batches finish, each with
its task's index in the list, so the caller puts them in task order and the output does not
depend on which worker ran what, nor in which order. ``fn`` must be pure: seeds come from
the task, never from the worker, so a task re-run after a worker died gives the same result.

:func:`open_executor` picks the side: ``scheduler=None`` is the local pool (and Dask is
never imported), ``"local"`` a ``LocalCluster`` on this machine, anything else the address
of a running ``dask scheduler`` (``tcp://10.0.0.5:8786``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, TypeVar, overload

from routetools.errors import ClusterError, Param

Task = TypeVar("Task")
Result = TypeVar("Result")
Context = TypeVar("Context")
Stored = TypeVar("Stored")

CONNECT_TIMEOUT_S = 5.0
"""Longest wait for a scheduler to answer (shorter when Dask's own
``distributed.comm.timeouts.connect`` is)."""
WORKERS_TIMEOUT_S = 10.0
"""Longest wait for a scheduler's first worker."""
BATCHES_PER_WORKER = 4
"""Batches per worker slot aimed at: idle slots at the end of the work are few, and a
worker that dies takes little finished work with it."""


def batch_sizes(count: int, slots: int, min_batch: int = 1) -> list[int]:
    """How ``count`` tasks are cut into batches for ``slots`` parallel workers: about
    :data:`BATCHES_PER_WORKER` batches per slot, never fewer than ``min_batch`` tasks each
    (the caller's bound that keeps the per-batch overhead under 10 % of the work), sizes
    differing by at most one."""
    if count <= 0:
        return []
    size = max(1, min_batch, math.ceil(count / (max(1, slots) * BATCHES_PER_WORKER)))
    batches = math.ceil(count / size)
    base, extra = divmod(count, batches)
    return [base + 1] * extra + [base] * (batches - extra)


def _batches(
    tasks: Sequence[Task], slots: int, min_batch: int, key: Callable[[Task], str] | None
) -> list[list[int]]:
    """Task indices cut into batches; with ``key``, tasks of equal key stay together as
    far as the sizes allow (e.g. the replays of one run, so a worker reads it once)."""
    order = list(range(len(tasks)))
    if key is not None:
        order.sort(key=lambda i: key(tasks[i]))  # stable: task order within a key
    out, start = [], 0
    for size in batch_sizes(len(tasks), slots, min_batch):
        out.append(order[start : start + size])
        start += size
    return out


def run_batch(
    fn: Callable[[Context, Task], Result], context: Context, tasks: Sequence[Task]
) -> list[Result]:
    """Run one batch: ``[fn(context, task) for task in tasks]``."""
    return [fn(context, task) for task in tasks]


class Executor:
    """Runs tasks: :meth:`run` yields ``(index, result, where)`` as batches finish.

    ``where`` names the worker that ran the task (``this process``, ``local process
    PID``, a Dask worker's address). Use it as a context manager: leaving the block (an
    error or an interrupt included) stops and joins every worker it started.
    """

    slots: int = 1
    """How many tasks run at the same time."""

    def run(
        self,
        fn: Callable[[Context, Task], Result],
        context: Context,
        tasks: Sequence[Task],
        min_batch: int = 1,
        key: Callable[[Task], str] | None = None,
    ) -> Iterator[tuple[int, Result, str]]:
        """Run ``fn(context, task)`` for every task; yield ``(index, result, where)`` in
        the order batches finish. ``fn`` is a module-level function (it is pickled by
        name); ``context`` travels once per worker, each task once."""
        raise NotImplementedError

    def describe(self) -> str:
        """What runs the tasks, for messages."""
        raise NotImplementedError

    def close(self) -> None:
        """Stop and join every worker process this executor started."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@overload
def run_ordered(
    executor: Executor,
    fn: Callable[[Context, Task], Result],
    context: Context,
    tasks: Sequence[Task],
    min_batch: int = 1,
    key: Callable[[Task], str] | None = None,
    on_done: Callable[[int], None] | None = None,
    store: None = None,
) -> tuple[list[Result], list[str]]: ...


@overload
def run_ordered(
    executor: Executor,
    fn: Callable[[Context, Task], Result],
    context: Context,
    tasks: Sequence[Task],
    min_batch: int = 1,
    key: Callable[[Task], str] | None = None,
    on_done: Callable[[int], None] | None = None,
    *,
    store: Callable[[int, Result], Stored],
) -> tuple[list[Stored], list[str]]: ...


def run_ordered(
    executor: Executor,
    fn: Callable[[Context, Task], Result],
    context: Context,
    tasks: Sequence[Task],
    min_batch: int = 1,
    key: Callable[[Task], str] | None = None,
    on_done: Callable[[int], None] | None = None,
    store: Callable[[int, Result], Stored] | None = None,
) -> tuple[list[Result], list[str]] | tuple[list[Stored], list[str]]:
    """Every task's result (or what ``store(index, result)`` makes of it, as results
    arrive: e.g. write a large part and keep the rest) and where it ran, in task order;
    ``on_done`` is called with the number of tasks finished so far."""
    results: list[Any] = [None] * len(tasks)  # a Result or a Stored each, filled below
    where: list[str] = [""] * len(tasks)
    runs = executor.run(fn, context, tasks, min_batch, key)
    for done, (index, result, worker) in enumerate(runs, start=1):
        results[index] = result if store is None else store(index, result)
        where[index] = worker
        if on_done is not None:
            on_done(done)
    return results, where


_CONTEXT: dict[str, Any] = {}
"""A local worker's context (of the one ``fn`` its pool runs), set once by its initializer."""


def _set_context(context: object) -> None:
    _CONTEXT["context"] = context


def _local_batch(
    fn: Callable[[Context, Task], Result], tasks: Sequence[Task]
) -> tuple[str, list[Result]]:
    return f"local process {os.getpid()}", run_batch(fn, _CONTEXT["context"], tasks)


class LocalExecutor(Executor):
    """A pool of ``jobs`` worker processes on this machine (``jobs=1``, or a single task:
    this process).

    The workers are forked from this process (they inherit the context), or with
    ``clean=True`` from a fresh forkserver (the context is sent to each): needed when this
    process may have started threads whose locks a fork would copy, such as OpenCV's.
    """

    def __init__(self, jobs: int | None = None, clean: bool = False) -> None:
        self.slots = max(1, jobs or os.cpu_count() or 1)
        self.clean = clean

    def describe(self) -> str:
        """``this process`` or ``N local processes``."""
        return "this process" if self.slots == 1 else f"{self.slots} local processes"

    def run(
        self,
        fn: Callable[[Context, Task], Result],
        context: Context,
        tasks: Sequence[Task],
        min_batch: int = 1,
        key: Callable[[Task], str] | None = None,
    ) -> Iterator[tuple[int, Result, str]]:
        """See :meth:`Executor.run`."""
        batches = _batches(tasks, self.slots, min_batch, key)
        if self.slots == 1 or len(tasks) <= 1:
            for batch in batches:
                for index in batch:
                    yield index, fn(context, tasks[index]), "this process"
            return
        import multiprocessing
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

        from routetools._pools import helpers_running, stop_helper_processes
        from routetools.io.signals import sigint_ignored, worker_init, worker_pool

        helpers = helpers_running()
        if self.clean:
            from multiprocessing import forkserver

            with sigint_ignored():  # no KeyboardInterrupt from the server while it starts
                forkserver.ensure_running()
        pool = ProcessPoolExecutor(
            max_workers=min(self.slots, len(batches)),
            mp_context=multiprocessing.get_context("forkserver" if self.clean else "fork"),
            initializer=worker_init,
            initargs=(_set_context, context),
        )
        try:
            # an error or an interrupt: the batches not started are dropped, workers joined
            with worker_pool(pool):
                pending = {
                    pool.submit(_local_batch, fn, [tasks[i] for i in batch]): batch
                    for batch in batches
                }
                while pending:
                    finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                    for future in finished:
                        batch = pending.pop(future)
                        worker, results = future.result()
                        for index, result in zip(batch, results, strict=True):
                            yield index, result, worker
        except BaseException:
            # the unwinding still holds the pool's semaphores: stop the helpers at exit
            import atexit

            atexit.register(stop_helper_processes, helpers)
            raise
        del pool
        # the forkserver and resource tracker that the pool started end with it
        stop_helper_processes(keep=helpers)


def _dask_batch(
    fn: Callable[[Context, Task], Result], context: Context, tasks: Sequence[Task]
) -> tuple[str, list[Result]]:
    from distributed import get_worker

    return get_worker().address, run_batch(fn, context, tasks)


def _identity(value: Context) -> Context:
    return value


def _worker_version() -> str:
    from routetools._version import __version__

    return __version__


class DaskExecutor(Executor):
    """The workers of a Dask cluster: a running scheduler at ``address``, or with
    ``address="local"`` a ``LocalCluster`` of ``jobs`` one-thread worker processes.

    Connecting checks, before any work starts, that the scheduler answers (within
    :data:`CONNECT_TIMEOUT_S`), that it has a worker, and that its workers run this
    version of routetools; each fails in one sentence (:class:`ClusterError`).
    Workers read inputs by their absolute paths: on a cluster of several machines, the
    inputs must be on a file system that every worker sees at the same path.
    """

    def __init__(self, address: str, jobs: int | None = None) -> None:
        try:
            import distributed
        except ImportError as err:
            raise ClusterError(
                Param("scheduler"),
                " needs Dask, which is not installed; install it with "
                "pip install 'routetools[dask]'.",
            ) from err
        self.address = address
        self._cluster: Any = None
        self._helpers: set[str] | None = None
        self._futures: list[Any] = []
        self.client: Any = None
        timeout_s = _connect_timeout_s()
        try:
            self._connect(distributed, jobs, timeout_s)
        except BaseException as err:  # refused, timed out, a malformed address; interrupted
            self.close()
            if not isinstance(err, Exception):
                raise
            reason = (
                ""
                if isinstance(err, OSError | TimeoutError)
                else f" ({' '.join(str(err).split()).rstrip('.') or type(err).__name__})"
            )
            if address == "local":
                raise ClusterError(f"cannot start a local Dask cluster{reason}.") from err
            raise ClusterError(
                f"cannot reach the Dask scheduler at {address} within {timeout_s:g} s{reason}; "
                "start one with `dask scheduler` or check the address."
            ) from err
        try:
            self._check_workers()
        except BaseException:
            self.close()
            raise

    def _connect(self, distributed: Any, jobs: int | None, timeout_s: float) -> None:
        if self.address != "local":
            self.client = distributed.Client(self.address, timeout=timeout_s, set_as_default=False)
            return
        import logging

        from routetools._pools import helpers_running
        from routetools.io.signals import signals_deferred

        # a signal arriving while the workers start is raised once they can be stopped;
        # the workers leave Ctrl-C (sent to the whole process group) to this process
        self._helpers = helpers_running()
        with signals_deferred():
            self._cluster = distributed.LocalCluster(
                n_workers=max(1, jobs or os.cpu_count() or 1),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.CRITICAL,
                preload=["routetools._dask_worker"],
            )
        self.client = distributed.Client(self._cluster, timeout=timeout_s)

    def _check_workers(self) -> None:
        from routetools._version import __version__

        try:
            self.client.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
        except Exception as err:
            raise ClusterError(
                f"the Dask scheduler at {self.address} has no worker (none connected within "
                f"{WORKERS_TIMEOUT_S:g} s); start some with `dask worker {self.address}`."
            ) from err
        try:
            versions = self.client.run(_worker_version)
        except Exception as err:
            raise ClusterError(
                f"the workers of the Dask scheduler at {self.address} cannot run routetools "
                f"({type(err).__name__}: {err}); install routetools {__version__} on every "
                "worker."
            ) from err
        wrong = sorted(f"{w} has {v}" for w, v in versions.items() if v != __version__)
        if wrong:
            raise ClusterError(
                f"the workers of the Dask scheduler at {self.address} run another version "
                f"of routetools ({', '.join(wrong)}; this is {__version__}); install the same "
                "version on every worker."
            )

    @property
    def slots(self) -> int:  # type: ignore[override]
        """The worker threads the scheduler has now."""
        return max(1, sum(self.client.nthreads().values()))

    def describe(self) -> str:
        """The scheduler's address and its workers."""
        workers = len(self.client.nthreads())
        where = (
            "a local Dask cluster"
            if self._cluster is not None
            else f"the Dask scheduler at {self.address}"
        )
        return f"{where} ({workers} worker{'s' if workers != 1 else ''}, {self.slots} threads)"

    def run(
        self,
        fn: Callable[[Context, Task], Result],
        context: Context,
        tasks: Sequence[Task],
        min_batch: int = 1,
        key: Callable[[Task], str] | None = None,
    ) -> Iterator[tuple[int, Result, str]]:
        """See :meth:`Executor.run`. The context is the result of one task of its own, so
        the scheduler can make it again when every worker holding it has died; a batch
        whose worker died is re-run on another worker."""
        from distributed import KilledWorker, as_completed

        if not tasks:
            return
        batches = _batches(tasks, self.slots, min_batch, key)
        shared = self.client.submit(_identity, context, pure=False)
        futures = {
            self.client.submit(
                _dask_batch, fn, shared, [tasks[i] for i in batch], pure=False
            ): batch
            for batch in batches
        }
        self._futures = [shared, *futures]
        try:
            for future in as_completed(futures, loop=self.client.loop):
                try:
                    worker, results = future.result()
                except KilledWorker as err:
                    raise ClusterError(
                        f"a batch of tasks killed every Dask worker that ran it ({err}); "
                        "the workers may need more memory."
                    ) from err
                for index, result in zip(futures[future], results, strict=True):
                    yield index, result, worker
                future.release()
        finally:
            self._release()

    def _release(self) -> None:
        futures, self._futures = self._futures, []
        if futures:
            import contextlib

            with contextlib.suppress(Exception):
                self.client.cancel(futures)

    def close(self) -> None:
        """Cancel what is still running, disconnect, and stop a ``LocalCluster``."""
        import contextlib

        if self.client is not None:
            self._release()
            with contextlib.suppress(Exception):
                self.client.close()
        if self._cluster is not None:
            with contextlib.suppress(Exception):
                self._cluster.close()
            self._cluster = None
        if self._helpers is not None:
            from routetools._pools import stop_helper_processes

            # the resource tracker that spawning the workers started ends with them (also
            # when starting them failed)
            stop_helper_processes(keep=self._helpers)
            self._helpers = None


def _connect_timeout_s() -> float:
    """:data:`CONNECT_TIMEOUT_S`, or Dask's configured connect timeout when shorter."""
    import dask.config
    from dask.utils import parse_timedelta

    configured = parse_timedelta(dask.config.get("distributed.comm.timeouts.connect"), "s")
    return min(CONNECT_TIMEOUT_S, float(configured or CONNECT_TIMEOUT_S))


@contextmanager
def open_executor(
    scheduler: str | None = None, jobs: int | None = None, clean: bool = False
) -> Iterator[Executor]:
    """The executor of ``--scheduler`` and ``--jobs``: the local pool (``scheduler=None``;
    Dask is not imported; ``clean``: see :class:`LocalExecutor`), a ``LocalCluster`` of
    ``jobs`` workers (``"local"``), or the cluster of a running scheduler (an address).
    Closed on leaving the block."""
    executor: Executor = (
        LocalExecutor(jobs, clean) if scheduler is None else DaskExecutor(scheduler, jobs)
    )
    try:
        yield executor
    finally:
        executor.close()


@contextmanager
def executor_or_local(
    executor: Executor | None, jobs: int | None, clean: bool = False
) -> Iterator[Executor]:
    """``executor`` as given (its owner closes it), or a local pool of ``jobs`` processes
    (``clean``: see :class:`LocalExecutor`), closed on leaving the block."""
    if executor is not None:
        yield executor
        return
    with LocalExecutor(jobs, clean) as local:
        yield local


def count_where(where: Sequence[str]) -> str:
    """``12 on A, 8 on B``: how many tasks each worker ran (most first)."""
    counts: dict[str, int] = {}
    for worker in where:
        counts[worker] = counts.get(worker, 0) + 1
    ranked = sorted(counts.items(), key=lambda item: (-item[1], item[0]))
    return ", ".join(f"{n} on {worker}" for worker, n in ranked)
