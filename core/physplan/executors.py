"""Where plan evaluations run: in this process or in a local process pool.

Both are :class:`concurrent.futures.Executor` objects, so a distributed engine
with the same interface (Ray's or Dask's executors) can take their place. Work
crosses the boundary as plain data (pydantic models and strings); every task
builds its simulator and motion planner *by name* inside the worker, because
OMPL and physics objects cannot be pickled (NOTES.md).
"""

from __future__ import annotations

import multiprocessing
import sys
from collections.abc import Callable
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any, TypeVar

__all__ = ["InProcessExecutor", "make_executor"]

T = TypeVar("T")


class InProcessExecutor(Executor):
    """Runs each submitted call at once, in the calling process (``--workers 1``)."""

    def submit(self, fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        """Call ``fn(*args, **kwargs)`` now; the returned future is already done."""
        future: Future[T] = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # handed to the caller through the future, like a pool would
            future.set_exception(exc)
        return future


def make_executor(workers: int) -> Executor:
    """An executor with ``workers`` processes (1: in-process, no pool).

    On Linux the pool forks: workers start in milliseconds, inherit the loaded
    plugins (including ones registered programmatically), and leave through
    ``os._exit``, so OMPL's exit-time "leaked" messages stay quiet. Elsewhere
    it spawns fresh interpreters that discover plugins through entry points.

    :raises ValueError: if ``workers`` < 1.
    """
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    if workers == 1:
        return InProcessExecutor()
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method))
