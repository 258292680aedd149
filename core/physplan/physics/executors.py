"""Executors the core itself needs: the in-process one, and stopping any executor at once.

Executors are components (kind ``executor``, hook
``physplan_register_executors``): the bundled ``local`` one runs a process pool,
``dask`` a Dask cluster. Both are :class:`concurrent.futures.Executor`-like;
work crosses the boundary as plain data (pydantic models and strings), and
every task builds its simulator and motion planner by name inside the worker,
because OMPL and physics objects cannot be pickled.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Executor, Future
from typing import Any, Protocol, TypeVar, runtime_checkable

__all__ = ["InProcessExecutor", "Terminable", "shutdown_now"]

T = TypeVar("T")


class InProcessExecutor(Executor):
    """Runs each submitted call at once, in the calling process (one worker)."""

    max_workers = 1

    def submit(self, fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        """Call ``fn(*args, **kwargs)`` now; the returned future is already done."""
        future: Future[T] = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except (KeyboardInterrupt, SystemExit):
            raise  # the user's Ctrl-C (or an exit) is not the call's result
        except BaseException as exc:  # handed to the caller through the future, like a pool would
            future.set_exception(exc)
        return future


@runtime_checkable
class Terminable(Protocol):
    """An executor that can stop its running calls (kill its workers)."""

    def terminate(self) -> None:
        """Stop every worker now; running calls are lost."""


def shutdown_now(executor: object) -> None:
    """Drop the queued calls, and stop the running ones when the executor can (:class:`Terminable`)."""
    shutdown = getattr(executor, "shutdown", None)
    if callable(shutdown):
        try:
            shutdown(wait=False, cancel_futures=True)
        except TypeError:  # an executor without cancel_futures
            shutdown(wait=False)
    if isinstance(executor, Terminable):
        executor.terminate()
