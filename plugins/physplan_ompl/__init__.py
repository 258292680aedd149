"""physplan plugin 'ompl' (bundled): kinodynamic motion planners from OMPL's control module.

Registers the motion planners ``kpiece1`` (the default, as in the paper),
``rrt``, ``sst``, ``est`` and ``pdst``. Each solves *control* problems (the
family of ``move``, ``push`` and any third-party kind that poses a
:class:`~physplan.ControlProblem`) over any registered propagator, with the
options of :class:`OmplOptions`. A planner that the installed OMPL bindings cannot
construct (2.0.1's have no constructor for SST and PDST) is registered as
unavailable, with the reason, so ``physplan plugins`` says so and nothing
selects it. OMPL itself is imported only when the motion planners are listed
or created, never for task planning.
"""

from __future__ import annotations

from functools import partial
from typing import Any

from physplan import Registry, hookimpl
from physplan.plugin.protocols import MotionPlanner
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["OmplOptions", "physplan_register_motion_planners"]

_PLANNERS = {
    "kpiece1": "OMPL KPIECE1 (kinodynamic, projection cells; the paper's planner)",
    "rrt": "OMPL control RRT",
    "sst": "OMPL SST (stable sparse RRT)",
    "est": "OMPL control EST",
    "pdst": "OMPL PDST (path-directed subdivision tree)",
}


class OmplOptions(BaseModel):
    """The options of every OMPL motion planner (``-o motion.cell_size=0.1``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    goal_tolerance: float = Field(1e-3, gt=0, description="goal threshold on the goal distance [m]")
    cell_size: float = Field(0.05, gt=0, description="KPIECE/EST/PDST projection cell size [m]")
    projection: tuple[str, ...] | None = Field(
        None,
        min_length=1,
        description="state coordinates every projection keeps (robot_x, robot_y, object_x, ...), instead of "
        "those the action's kind names (a move: robot x, y; a push: object x, y, robot x); None: the kind's",
    )
    max_speed: float | None = Field(1.0, gt=0, description="robot speed limit of a valid state [m/s]; None: none")
    quiet: bool = Field(True, description="silence OMPL's informational log lines")


def _create(algorithm: str, **options: Any) -> MotionPlanner:
    """Build the planner; ``options`` are :class:`OmplOptions`' fields, already validated."""
    from physplan_ompl.planner import OmplMotionPlanner

    return OmplMotionPlanner(algorithm, **options)


@hookimpl
def physplan_register_motion_planners(registry: Registry[MotionPlanner]) -> None:
    """Register the OMPL control planners (those the bindings cannot build as unavailable)."""
    from physplan_ompl.planner import unavailable_reason

    for name, description in _PLANNERS.items():
        registry.add(
            name,
            partial(_create, name),
            description=description,
            capabilities={"control"},
            options=OmplOptions,
            unavailable=unavailable_reason(name),
        )
