"""physplan plugin 'local' (bundled): the ``local`` executor, this machine's cores.

``--executor local --workers N`` (the default executor) runs the actions of a
run, or the runs of a study, in a pool of ``N`` worker processes; with one
worker it runs them in the calling process. See :mod:`physplan_local.executor`.
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.plugin.protocols import Executor

__all__ = ["physplan_register_executors"]


def _local(workers: int = 1) -> Executor:
    from physplan_local.executor import LocalExecutor

    return LocalExecutor(workers=workers)


@hookimpl
def physplan_register_executors(registry: Registry[Executor]) -> None:
    """Register the ``local`` executor."""
    registry.add(
        "local",
        _local,
        description="this machine: in-process with 1 worker, a pool of worker processes with more",
        capabilities={"processes"},
    )
