"""The ``local`` executor: a process pool whose workers never outlive physplan.

With one worker every call runs in the calling process
(:class:`~physplan.physics.executors.InProcessExecutor`). With more, a
:class:`concurrent.futures.ProcessPoolExecutor` (forked on Linux, so workers
start in milliseconds and inherit the loaded plugins; spawned elsewhere)
whose workers

- ignore SIGINT and SIGTERM: a Ctrl-C or a SIGTERM to the terminal's process
  group reaches physplan, which stops them itself
  (:meth:`LocalExecutor.terminate`, with SIGKILL), instead of every worker
  dying in the middle of a call, which would look like a crash;
- die with their parent on Linux (``PR_SET_PDEATHSIG``): a physplan killed
  with SIGKILL leaves no orphan behind;
- report their process ids, so :meth:`LocalExecutor.terminate` kills exactly them.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any, TypeVar

from physplan.errors import PlanningError
from physplan.physics.executors import InProcessExecutor

__all__ = ["LocalExecutor"]

T = TypeVar("T")
_PR_SET_PDEATHSIG = 1


def _start_worker(pids: Any) -> None:
    """Runs first in every worker process (see the module docs)."""
    # physplan itself stops its workers (SIGKILL), whoever got the signal first: a signal to the
    # whole process group must not make a worker's death look like a crash.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
        if os.getppid() == 1:  # the parent died before the call above: do not linger
            os._exit(1)
    pids.put(os.getpid())


class LocalExecutor:
    """``workers`` calls at a time on this machine.

    :param workers: worker processes (1: in the calling process).
    :raises PlanningError: for fewer than one worker.
    """

    def __init__(self, workers: int = 1) -> None:
        if not isinstance(workers, int) or workers < 1:
            raise PlanningError(f"workers must be a positive integer, got {workers!r}")
        self.max_workers = workers
        self._pids: list[int] = []
        self._pool: ProcessPoolExecutor | None = None
        self._inline = InProcessExecutor() if workers == 1 else None
        if workers > 1:
            method = "fork" if sys.platform.startswith("linux") else "spawn"
            context = multiprocessing.get_context(method)
            self._queue = context.SimpleQueue()
            self._pool = ProcessPoolExecutor(
                max_workers=workers, mp_context=context, initializer=_start_worker, initargs=(self._queue,)
            )

    def submit(self, fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        """Schedule ``fn(*args, **kwargs)`` (at once, in this process, with one worker)."""
        if self._inline is not None:
            return self._inline.submit(fn, *args, **kwargs)
        assert self._pool is not None
        return self._pool.submit(fn, *args, **kwargs)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Release the workers (after the running calls when ``wait``)."""
        if self._pool is not None:
            self._pool.shutdown(wait=wait, cancel_futures=cancel_futures)

    def terminate(self) -> None:
        """Kill every worker process now; running calls are lost."""
        if self._pool is None:
            return
        while not self._queue.empty():
            self._pids.append(self._queue.get())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for pid in self._pids:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)
        for child in multiprocessing.active_children():
            if child.pid in self._pids:
                child.join(timeout=2.0)
