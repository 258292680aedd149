"""physplan plugin 'pymunk' (bundled): a 2-D top-down propagator on pymunk (Chipmunk2D).

The implementation lives in :mod:`physplan_pymunk.propagator`; it is imported
only when a propagator is created, so listing plugins stays fast.
"""

from __future__ import annotations

from typing import Any

from physplan import Registry, hookimpl
from physplan.plugin.protocols import Propagator
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["PymunkOptions", "physplan_register_propagators"]


class PymunkOptions(BaseModel):
    """The options of the ``pymunk`` propagator (``-o physics.substep=0.01``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    substep: float = Field(1.0 / 60.0, gt=0, le=1.0, description="physics sub-step [s]")
    iterations: int = Field(10, ge=1, le=1000, description="Chipmunk solver iterations per sub-step")
    contact_friction: float = Field(0.3, ge=0, le=10, description="friction coefficient of body-body contacts [-]")
    exact: bool = Field(True, description="reset Chipmunk's solver caches before every step (history independence)")
    collision_slop: float = Field(1e-3, ge=0, le=0.1, description="penetration allowed between touching bodies [m]")
    wall_thickness: float = Field(1.0, gt=0, le=100, description="thickness of the walls along the world bounds [m]")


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
        options=PymunkOptions,
        description="pymunk 2-D top-down physics (floor friction by pivot/gear joints)",
        capabilities={"planar", "attach", "grasp", "freeze", "exact-state", "reference"},
    )
