"""Clean interrupts: SIGINT and SIGTERM unwind like an exception, and pools stop with them.

Inside :func:`catch_signals` both signals raise :class:`Interrupted` in the main thread.
It is a ``BaseException`` (``except Exception`` does not swallow it), so every atomic writer
removes its temporary output on the way out, as it does for any error. Worker pools take
part in two ways:

- their processes start with :func:`worker_init` (directly, or wrapping the pool's own
  initializer): a worker ignores SIGINT (the terminal sends Ctrl-C to the whole process
  group; the parent decides), dies quietly on SIGTERM, so no worker prints a traceback,
  and dies with its parent, even a parent killed by SIGKILL (:func:`die_with_parent`);
- the parent holds a ``ProcessPoolExecutor`` in :func:`worker_pool`, which terminates and
  joins the workers when the block is left by an error or an interrupt (a
  ``multiprocessing.Pool`` used as a context manager does this itself).

A block that must not be cut in two (renaming an output into place) runs in
:func:`signals_deferred`: a signal arriving inside it is raised when the block ends.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, TypeVar

if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor
    from types import FrameType

CAUGHT = (signal.SIGINT, signal.SIGTERM)
INTERRUPTED_MESSAGE = "interrupted; nothing was written"

_deferring = 0
_pending: list[int] = []

Executor = TypeVar("Executor", bound="ProcessPoolExecutor")


class Interrupted(BaseException):
    """SIGINT or SIGTERM arrived; :attr:`exit_status` is ``128 + signum`` (130, 143)."""

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        self.message: str | None = None
        """What the command says on stderr instead of the default sentence (e.g. which
        parts it kept)."""
        super().__init__(f"interrupted by {signal.Signals(signum).name}")

    @property
    def exit_status(self) -> int:
        """The shell's exit status of a process ended by this signal."""
        return 128 + self.signum


def _raise(signum: int, frame: FrameType | None) -> None:
    if _deferring:
        _pending.append(signum)
        return
    raise Interrupted(signum)


@contextmanager
def catch_signals() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM raise :class:`Interrupted`; the previous
    handlers come back afterwards. Outside the main thread this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {signum: signal.signal(signum, _raise) for signum in CAUGHT}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def ignore_signals() -> None:
    """Ignore SIGINT and SIGTERM from now on (while an interrupted process winds up)."""
    if threading.current_thread() is threading.main_thread():
        for signum in CAUGHT:
            signal.signal(signum, signal.SIG_IGN)


@contextmanager
def signals_deferred() -> Iterator[None]:
    """Run the block whole: a signal arriving inside it is raised once it has ended."""
    global _deferring
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
        if not _deferring and _pending:
            signum = _pending[0]
            _pending.clear()
            raise Interrupted(signum)


@contextmanager
def sigint_ignored() -> Iterator[None]:
    """Processes spawned in the block start with SIGINT ignored (a fresh interpreter keeps
    that), e.g. a ``forkserver`` that would otherwise print a ``KeyboardInterrupt`` while it
    imports. Outside the main thread this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def worker_init(initializer: Callable[..., object] | None = None, *initargs: object) -> None:
    """The initializer of a pool's worker processes: SIGINT ignored, SIGTERM ends the
    worker quietly; then ``initializer(*initargs)``, the pool's own set-up, if given.

    ``Pool(jobs, initializer=worker_init, initargs=(own_init, *own_args))``.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent()
    if initializer is not None:
        initializer(*initargs)


_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


def die_with_parent() -> None:
    """Have the kernel kill this process when its parent dies, even by SIGKILL (Linux's
    ``prctl(PR_SET_PDEATHSIG, SIGKILL)``); a parent already gone ends it at once. Elsewhere
    this does nothing (a killed parent's workers then finish their task and stay idle).

    Linux sends the signal when the parent's *thread* that started the worker ends: the
    pools start their workers from the thread that submits the tasks, which waits for them.
    """
    import os
    import sys

    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) != 0:
            return
    except (OSError, AttributeError):
        return
    if os.getppid() == 1:  # the parent died before the request was made
        os._exit(1)


def stop_workers(executor: ProcessPoolExecutor) -> None:
    """Cancel what a ``ProcessPoolExecutor`` has not started, terminate its workers and
    join them (they are never left running)."""
    # the executor has no public way to stop running tasks before Python 3.14
    processes = list((getattr(executor, "_processes", None) or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)
        if process.is_alive():
            process.kill()
            process.join()
    # the pool's manager thread notices the dead workers and ends; left running, it could
    # still touch the pool's pipes while the interpreter closes them (once seen under load:
    # a stray "OSError: Bad file descriptor" from a thread beside the interrupt's one line)
    manager = getattr(executor, "_executor_manager_thread", None)
    if manager is not None:
        manager.join(timeout=5)


@contextmanager
def worker_pool(executor: Executor) -> Iterator[Executor]:
    """Use a ``ProcessPoolExecutor`` (made with ``initializer=worker_init``): shut down
    normally when the block succeeds; after an error or an interrupt, its workers are
    terminated and joined before the exception goes on."""
    from routetools._pools import shutdown_and_join

    try:
        yield executor
    except BaseException:
        stop_workers(executor)
        raise
    shutdown_and_join(executor)
