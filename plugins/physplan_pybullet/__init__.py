"""physplan plugin 'pybullet' (bundled): planar jointed multibodies, and a Franka Panda arm in a scene in space.

Registers the propagator ``pybullet`` (a planar :class:`~physplan.World`, every
body a planar jointed multibody; or a :class:`~physplan.Scene`, bodies in space
and the Panda from ``pybullet_data``) and the motion planners ``rrtconnect``
and ``bitstar`` (family ``manipulation``: pick and place for the arm, joint
paths from OMPL's geometric planners, every path played out in physics).

The implementations live in :mod:`physplan_pybullet.propagator`,
:mod:`physplan_pybullet.spatial` and :mod:`physplan_pybullet.manipulation`;
they are imported only when a component is created, so listing plugins
stays fast (and does not import pybullet).
"""

from __future__ import annotations

from functools import partial
from typing import Any

from physplan import Registry, hookimpl
from physplan.plugin.protocols import MotionPlanner, Propagator
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["ArmPlannerOptions", "PybulletOptions", "physplan_register_motion_planners", "physplan_register_propagators"]


class PybulletOptions(BaseModel):
    """The options of the ``pybullet`` propagator (``-o physics.iterations=100``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    substep: float = Field(1.0 / 60.0, gt=0, le=1.0, description="physics sub-step [s] (planar; a scene: 1/240 s)")
    iterations: int = Field(50, ge=1, le=1000, description="Bullet solver iterations per sub-step")
    contact_friction: float = Field(
        0.3, ge=0, le=10, description="friction coefficient of body-body contacts [-] (planar)"
    )
    wall_thickness: float = Field(
        1.0, gt=0, le=100, description="thickness of the walls along the world bounds [m] (planar)"
    )
    exact: bool = Field(True, description="start every step without Bullet's contact manifolds (history independence)")
    engine_parameters: dict[str, float] | None = Field(
        None, description="extra pybullet.setPhysicsEngineParameter keywords (planar)"
    )
    cache_dir: str | None = Field(
        None,
        description="a scene's cache of convex decompositions and the arm's URDF copy "
        "(default: $PHYSPLAN_CACHE_DIR, else ~/.cache/physplan/pybullet)",
    )


class ArmPlannerOptions(BaseModel):
    """The options of the arm's motion planners ``rrtconnect`` and ``bitstar`` (``-o motion.candidates=12``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    candidates: int = Field(8, ge=1, le=1000, description="grasps (pick) or placements (place) tried before giving up")
    ik_restarts: int = Field(8, ge=0, le=1000, description="random restarts of each inverse-kinematics call")
    simplify_checks: int = Field(4000, ge=0, description="collision checks the shortcutting of each path may make")
    sample_every: int = Field(12, ge=1, description="physics steps between two states of the outcome's trajectory")


def _factory(**options: Any) -> Propagator:
    """Build a :class:`physplan_pybullet.propagator.PybulletPropagator` (options: see its constructor)."""
    from physplan_pybullet.propagator import PybulletPropagator

    return PybulletPropagator(**options)


def _arm_planner(planner: str, **options: Any) -> MotionPlanner:
    """Build a :class:`physplan_pybullet.manipulation.ArmPlanner` with OMPL's ``planner``."""
    from physplan_pybullet.manipulation import ArmPlanner

    return ArmPlanner(planner=planner, **options)


@hookimpl
def physplan_register_propagators(registry: Registry[Propagator]) -> None:
    """Register the ``pybullet`` propagator."""
    registry.add(
        "pybullet",
        _factory,
        description="pybullet physics: planar jointed multibodies (prismatic x/y, revolute z), "
        "or a scene in space with the Franka Panda arm",
        capabilities={"planar", "3d", "articulated", "attach", "grasp", "freeze", "exact-state"},
        options=PybulletOptions,
    )


@hookimpl
def physplan_register_motion_planners(registry: Registry[MotionPlanner]) -> None:
    """Register the arm's planners ``rrtconnect`` and ``bitstar``."""
    for name, description in (
        ("rrtconnect", "the arm's pick and place: IK, OMPL RRTConnect joint paths, played out in physics"),
        ("bitstar", "the arm's pick and place: IK, OMPL BIT* joint paths, played out in physics"),
    ):
        registry.add(
            name,
            partial(_arm_planner, name),
            description=description,
            capabilities={"manipulation"},
            options=ArmPlannerOptions,
        )
