"""physplan plugin 'pymunk' (bundled): a 2-D top-down propagator on pymunk (Chipmunk2D).

The implementation lives in :mod:`physplan_pymunk.propagator`; it is imported
only when a propagator is created, so listing plugins stays fast.
"""

from __future__ import annotations

from typing import Any

from physplan import Registry, hookimpl
from physplan.protocols import Propagator


def _factory(**options: Any) -> Propagator:
    """Build a :class:`physplan_pymunk.propagator.PymunkPropagator` (options: see its constructor)."""
    from physplan_pymunk.propagator import PymunkPropagator

    return PymunkPropagator(**options)


@hookimpl
def physplan_register_propagators(registry: Registry[Propagator]) -> None:
    """Register the ``pymunk`` propagator."""
    from physplan_pymunk.chipmunk import problem

    registry.add(
        "pymunk",
        _factory,
        unavailable=problem(),
        description="pymunk 2-D top-down physics (floor friction by pivot/gear joints)",
        capabilities={"2d", "freeze", "exact-state", "reference"},
    )
