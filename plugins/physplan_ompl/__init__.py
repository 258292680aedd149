"""physplan plugin 'ompl' (bundled): kinodynamic motion planners from OMPL's control module.

Registers the motion planners ``kpiece1`` (the default, as in the paper),
``rrt``, ``sst``, ``est`` and ``pdst``. Each plays out ``move`` and ``push``
actions over any registered propagator. ``sst`` and ``pdst`` need OMPL
bindings that can construct them: 2.0.1's cannot, and creating them then
raises :class:`~physplan.NotAvailableError` naming the planners that work. OMPL itself is imported only when a
planner is created, so ``physplan plugins`` stays fast.
"""

from __future__ import annotations

from functools import partial
from typing import Any

from physplan import hookimpl

__all__ = ["physplan_register_motion_planners"]

_PLANNERS = {
    "kpiece1": "OMPL KPIECE1 (kinodynamic, projection cells; the paper's planner)",
    "rrt": "OMPL control RRT",
    "sst": "OMPL SST (stable sparse RRT)",
    "est": "OMPL control EST",
    "pdst": "OMPL PDST (path-directed subdivision tree)",
}


def _create(algorithm: str, **options: Any) -> Any:
    """Build the planner; options go to :class:`physplan_ompl.planner.OmplMotionPlanner`."""
    from physplan_ompl.planner import OmplMotionPlanner

    return OmplMotionPlanner(algorithm, **options)


@hookimpl
def physplan_register_motion_planners(registry: Any) -> None:
    """Register the OMPL control planners."""
    for name, description in _PLANNERS.items():
        registry.add(name, partial(_create, name), description=description, capabilities={"move", "push"})
