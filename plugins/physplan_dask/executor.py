"""The ``dask`` executor: ``distributed.Client.get_executor()`` on an embedded LocalCluster or a given scheduler.

The embedded cluster has ``workers`` single-threaded worker processes
(physplan's runs are CPU-bound Python: threads would share one core), no
dashboard, and Dask's own logs kept to errors. On Linux its worker processes
are forked, like the ``local`` executor's, so they start in a fraction of a
second with physplan's plugins and engines already imported (a spawned
worker spends seconds importing them before its first task); ``start_method``
chooses another way. A worker process that dies
is replaced by its nanny and the scheduler reruns the task it held (up to
``distributed.scheduler.allowed-failures`` times); a task whose workers kept
dying fails with :class:`concurrent.futures.BrokenExecutor`, like a broken
process pool. Workers ignore SIGINT (physplan stops them itself on Ctrl-C)
and, on Linux, die with the process that started them.

Workers of a cluster found by ``address`` (and spawned ones) import physplan
and its plugins by entry point: plugins registered only in code in the
calling process do not exist there.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import os
import signal
import sys
from collections.abc import Callable
from concurrent.futures import BrokenExecutor, CancelledError, Future
from typing import Any, TypeVar

from physplan.errors import PluginError

__all__ = ["DaskExecutor"]

T = TypeVar("T")
_PR_SET_PDEATHSIG = 1


def _guard_worker() -> None:
    """Runs in every worker process (see the module docs)."""
    import threading

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)


def _guard_plugin() -> Any:
    """A worker plugin running :func:`_guard_worker` on every worker, restarted ones included."""
    from distributed import WorkerPlugin

    class Guard(WorkerPlugin):  # type: ignore[misc]  # distributed is not type-checked here
        name = "physplan-guard"

        def setup(self, worker: Any) -> None:
            _guard_worker()

    return Guard()


class DaskExecutor:
    """Calls run on a Dask cluster.

    :param workers: worker processes of the embedded cluster (ignored with ``address``).
    :param address: an existing scheduler (``tcp://host:8786``); default: start a LocalCluster.
    :param timeout: seconds to wait for the scheduler.
    :param start_method: ``fork``, ``spawn`` or ``forkserver`` for the embedded
        cluster's worker processes (default: fork on Linux, spawn elsewhere).
    :raises PluginError: if the cluster cannot be started or the scheduler not reached.
    """

    def __init__(
        self, workers: int = 1, address: str | None = None, timeout: float = 30.0, start_method: str | None = None
    ) -> None:
        import dask
        from distributed import Client, LocalCluster

        self._cluster: Any = None
        # Held while the executor lives: a worker the nanny restarts is started the same way.
        method = start_method or ("fork" if sys.platform.startswith("linux") else "spawn")
        # The embedded scheduler hands a task to a worker only when it is free (worker
        # saturation 1.0; dask's default 1.1 queues a second task on each single-threaded
        # worker): physplan's runs take seconds and vary in length, so a task queued behind
        # a long one while another worker idles costs seconds at the end of a study.
        self._config: Any = dask.config.set(
            {"distributed.worker.multiprocessing-method": method, "distributed.scheduler.worker-saturation": 1.0}
        )
        try:
            if address is None:
                self._cluster = LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    silence_logs=logging.ERROR,
                    timeout=timeout,
                )
                self._client = Client(self._cluster, timeout=timeout)
            else:
                self._client = Client(address, timeout=timeout)
        except (OSError, TimeoutError, ValueError) as exc:
            self._close_cluster()
            self._config.__exit__(None, None, None)
            where = f"the scheduler at {address}" if address else "a local cluster"
            raise PluginError(f"executor 'dask': cannot reach {where}: {exc}") from None
        self._client.register_plugin(_guard_plugin())
        self._executor = self._client.get_executor(pure=False)
        if address is None:
            self.max_workers = workers
        else:
            threads = self._client.nthreads()
            self.max_workers = max(1, sum(threads.values()))
        self._closed = False

    def submit(self, fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        """Schedule ``fn(*args, **kwargs)`` on the cluster."""
        inner: Future[T] = self._executor.submit(fn, *args, **kwargs)
        outer: Future[T] = Future()

        def settle(done: Future[T]) -> None:
            if done.cancelled():
                outer.cancel()
                outer.set_running_or_notify_cancel()
                return
            try:
                outer.set_result(done.result())
            except CancelledError:
                outer.cancel()
                outer.set_running_or_notify_cancel()
            except BaseException as exc:
                if type(exc).__name__ == "KilledWorker":  # the task's workers kept dying
                    outer.set_exception(BrokenExecutor(f"dask: {exc}"))
                else:
                    outer.set_exception(exc)

        def forward_cancel(mine: Future[T]) -> None:
            if mine.cancelled():
                inner.cancel()

        outer.add_done_callback(forward_cancel)
        inner.add_done_callback(settle)
        return outer

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Wait for the submitted calls (unless ``cancel_futures`` or not ``wait``), then close client and cluster."""
        if self._closed:
            return
        self._closed = True
        self._executor.shutdown(wait=wait and not cancel_futures)
        with contextlib.suppress(Exception):
            self._client.close()
        self._close_cluster()
        self._config.__exit__(None, None, None)

    def terminate(self) -> None:
        """Cancel every call and, for the embedded cluster, stop its worker processes now."""
        self.shutdown(wait=False, cancel_futures=True)

    def _close_cluster(self) -> None:
        if self._cluster is not None:
            with contextlib.suppress(Exception):
                self._cluster.close()
            self._cluster = None

    def worker_pids(self) -> dict[str, int]:
        """Worker address → process id (for diagnostics and tests)."""
        return dict(self._client.run(os.getpid))
