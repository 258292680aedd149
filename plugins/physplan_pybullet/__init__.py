"""physplan plugin 'pybullet' (bundled): bodies as planar jointed multibodies in pybullet.

The implementation lives in :mod:`physplan_pybullet.propagator`; it is imported
only when a propagator is created, so listing plugins stays fast.
"""

from __future__ import annotations

from typing import Any

from physplan import Registry, hookimpl
from physplan.plugin.protocols import Propagator
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["PybulletOptions", "physplan_register_propagators"]


class PybulletOptions(BaseModel):
    """The options of the ``pybullet`` propagator (``-o physics.iterations=100``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    substep: float = Field(1.0 / 60.0, gt=0, le=1.0, description="physics sub-step [s]")
    iterations: int = Field(50, ge=1, le=1000, description="Bullet solver iterations per sub-step")
    contact_friction: float = Field(0.3, ge=0, le=10, description="friction coefficient of body-body contacts [-]")
    wall_thickness: float = Field(1.0, gt=0, le=100, description="thickness of the walls along the world bounds [m]")
    exact: bool = Field(True, description="start every step without Bullet's contact manifolds (history independence)")
    engine_parameters: dict[str, float] | None = Field(
        None, description="extra pybullet.setPhysicsEngineParameter keywords"
    )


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
        options=PybulletOptions,
    )
