"""physplan plugin 'tracking' (bundled): the deterministic tracking motion planner ``track``.

Registers the motion planner ``track`` for ``move``, ``push``, ``pick`` and
``place`` actions: the shortest path in a visibility graph around the
obstacles inflated by the robot's radius plus a margin (for a robot holding
an object, around the configuration-space obstacles of the robot and the
object translating together), followed with a constant force per control
period at a nominal speed, each period's motion predicted on the robot's
model so that it keeps clear of walls; a push goes to the face whose normal
takes the box out of its critical regions by the shortest valid way and
pushes along it at a nominal push speed with μ·m·g feed-forward; a pick
drives to the face the robot comes from and stops with its rim within reach;
a place carries the held object gently until it lies in the placement region.
No random numbers are drawn: the same request gives the same outcome whatever
its seed, so the paper's costs become repeatable. When tracking fails (after
retries with larger margins where a wall was touched), ``kpiece1`` takes over
(option ``fallback``) and the outcome's message says so.

The nominal speeds and the control period are part of what an action costs
(docs/plugins/tracking.md): c_p of a push is about its contact work divided
by the control period, c_m of a move about drag × speed × length × period.

The implementation lives in :mod:`physplan_tracking.planner` and the modules
it uses, imported when the component is created.
"""

from __future__ import annotations

from typing import Any, Literal

from physplan import Registry, hookimpl
from physplan.plugin.protocols import MotionPlanner
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["TrackingOptions", "physplan_register_motion_planners"]


class TrackingOptions(BaseModel):
    """The options of the ``track`` motion planner (``-o motion.nominal_speed=0.4``).

    The speeds and the control period define the costs the tracker's actions
    get: keep them fixed when plans are compared.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    nominal_speed: float = Field(
        0.5,
        gt=0,
        le=5,
        description="cruising speed of the robot's free travel [m/s] (part of the move cost's definition)",
    )
    push_speed: float = Field(
        0.3, gt=0, le=5, description="speed the robot pushes an object at [m/s] (part of the push cost's definition)"
    )
    control_period: float = Field(
        1.0,
        gt=0,
        le=60,
        description="how long each constant force is held [s]; a whole number of propagation steps; "
        "c_p scales with 1/period, c_m with the period",
    )
    look_ahead: float = Field(
        0.25, ge=0, le=5, description="how far beyond each period's target point on the path the velocity aims [m]"
    )
    inflation_margin: float = Field(
        0.05,
        ge=0,
        le=1,
        description="clearance added to the robot's radius around obstacles in the visibility graph [m] "
        "(half and a quarter of it are tried where the full margin leaves no path; twice and four times the "
        "margin that failed after a wall was touched); the controller keeps half of it on its predicted motion",
    )
    push_margin: float = Field(
        0.05, ge=0, le=1, description="how far the pushed footprint must end clear of its critical regions [m]"
    )
    goal_depth: float = Field(
        0.1,
        ge=0,
        le=5,
        description="how far inside its target region a move aims to stop the robot's centre, and a place the held "
        "object's footprint [m]",
    )
    fallback: Literal["kpiece1", "none"] = Field(
        "kpiece1", description="motion planner used when tracking fails ('none': report the failure)"
    )


def _create(**options: Any) -> MotionPlanner:
    """Build the planner; ``options`` are :class:`TrackingOptions`' fields, already validated."""
    from physplan_tracking.planner import TrackingPlanner

    return TrackingPlanner(**options)


@hookimpl
def physplan_register_motion_planners(registry: Registry[MotionPlanner]) -> None:
    """Register ``track``."""
    registry.add(
        "track",
        _create,
        description="deterministic tracking: visibility-graph path, constant force per control period; "
        "kpiece1 as fallback",
        capabilities={"control"},
        options=TrackingOptions,
    )
