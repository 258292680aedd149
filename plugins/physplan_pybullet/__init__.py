"""physplan plugin 'pybullet' (bundled): bodies as planar jointed multibodies in pybullet.

The implementation lives in :mod:`physplan_pybullet.propagator`; it is imported
only when a propagator is created, so listing plugins stays fast.
"""

from __future__ import annotations

from typing import Any

from physplan import Registry, hookimpl
from physplan.protocols import Propagator


def _factory(**options: Any) -> Propagator:
    """Build a :class:`physplan_pybullet.propagator.PybulletPropagator` (options: see its constructor)."""
    from physplan_pybullet.propagator import PybulletPropagator

    return PybulletPropagator(**options)


@hookimpl
def physplan_register_propagators(registry: Registry[Propagator]) -> None:
    """Register the ``pybullet`` propagator."""
    registry.add(
        "pybullet",
        _factory,
        description="pybullet physics, every body a planar jointed multibody (prismatic x/y, revolute z)",
        capabilities={"2d", "freeze", "exact-state"},
    )
