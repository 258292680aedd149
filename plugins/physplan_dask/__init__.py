"""physplan plugin 'dask' (bundled): the ``dask`` executor, runs on a Dask distributed cluster.

``--executor dask --workers N`` starts an embedded ``distributed.LocalCluster``
of ``N`` single-threaded worker processes on this machine;
``--address tcp://HOST:PORT`` (option ``address``) uses an existing cluster's
scheduler instead. Work goes through ``Client.get_executor()``, a
:class:`concurrent.futures.Executor`, so the core treats it like any other.
Needs the extra ``physplan[dask]`` (``dask`` and ``distributed``); without
them the component is listed as unavailable, with the reason.
See :mod:`physplan_dask.executor`.
"""

from __future__ import annotations

import importlib.util
from typing import Any, Literal

from physplan import Registry, hookimpl
from physplan.plugin.protocols import Executor
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["DaskOptions", "physplan_register_executors"]


class DaskOptions(BaseModel):
    """The options of the ``dask`` executor."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    workers: int = Field(1, ge=1, description="worker processes of the embedded LocalCluster (not used with address)")
    address: str | None = Field(
        None, min_length=1, description="scheduler of an existing cluster, e.g. tcp://10.0.0.5:8786 (default: embedded)"
    )
    timeout: float = Field(30.0, gt=0, description="how long to wait for the scheduler and workers to come up [s]")
    start_method: Literal["fork", "spawn", "forkserver"] | None = Field(
        None, description="how the embedded cluster starts worker processes (default: fork on Linux, else spawn)"
    )


def _missing() -> str:
    absent = [name for name in ("dask", "distributed") if importlib.util.find_spec(name) is None]
    if not absent:
        return ""
    return f"needs {' and '.join(absent)} (pip install 'physplan[dask]')"


def _dask(**options: Any) -> Executor:
    from physplan_dask.executor import DaskExecutor

    return DaskExecutor(**options)


@hookimpl
def physplan_register_executors(registry: Registry[Executor]) -> None:
    """Register the ``dask`` executor (unavailable, with the reason, when dask is not installed)."""
    registry.add(
        "dask",
        _dask,
        description="a Dask distributed cluster: an embedded LocalCluster, or an existing scheduler (address)",
        capabilities={"processes", "distributed"},
        options=DaskOptions,
        unavailable=_missing(),
    )
