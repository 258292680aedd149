"""An example third-party physplan plugin: a kind of action, a scenario that needs it, and a cost model.

- the action kind ``pull`` (:mod:`physplan_example.pull`): the robot hooks an
  object and drags it out of the regions it blocks;
- the scenario ``pull-world``: a box in a dead-end corridor that can be pulled
  out but not pushed out;
- the cost model ``energy``: the mechanical work Σ|f|·ρ of the robot.

Nothing in physplan's core names any of them: they reach it through the
``physplan`` entry point of this package.
"""

from __future__ import annotations

import importlib.resources
import math
from collections.abc import Sequence
from pathlib import Path

from physplan import (
    ActionOutcome,
    ActionStatus,
    CostComponent,
    CostSchema,
    PlanEvaluation,
    Ranking,
    Registry,
    hookimpl,
)
from physplan.plugin.protocols import ActionKind


class EnergyCost:
    """Price an action by the work the robot's force does: Σ |f_i|·ρ_i [J]; the plan with least work wins.

    It declares one cost component, ``work`` in joules, and no score: the
    report and the tables show work [J] and no α.
    """

    schema = CostSchema(
        components=(CostComponent(name="work", unit="J", description="Σ|f|·ρ over the action's applications"),)
    )

    def action_cost(self, outcome: ActionOutcome) -> dict[str, float]:
        """Work [J] over the action's applications; ``inf`` unless solved."""
        if outcome.status != ActionStatus.SOLVED:
            return {"work": math.inf}
        return {"work": sum(app.magnitude * app.robot_distance for app in outcome.applications)}

    def rank(self, evaluations: Sequence[PlanEvaluation]) -> Ranking:
        """Lowest total work first; infeasible plans last, in plan order."""
        work = {ev.plan_id: ev.total("work") for ev in evaluations if ev.feasible}
        feasible = sorted(work, key=lambda pid: (work[pid], pid))
        infeasible = [ev.plan_id for ev in evaluations if ev.plan_id not in work]
        best = feasible[0] if feasible else None
        reasons = [(pid, f"more work: {work[pid]:.4g} J vs {work[feasible[0]]:.4g} J") for pid in feasible[1:]]
        reasons += [(pid, "infeasible: an action failed") for pid in infeasible]
        return Ranking(order=tuple(feasible + infeasible), best=best, reasons=tuple(reasons))


@hookimpl
def physplan_register_cost_models(registry: Registry[EnergyCost]) -> None:
    """Register the ``energy`` cost model."""
    registry.add("energy", EnergyCost, description="mechanical work Σ|f|·ρ of the robot [J]")


def _pull() -> ActionKind:
    from physplan_example.pull import PullKind

    return PullKind()


@hookimpl
def physplan_register_action_kinds(registry: Registry[ActionKind]) -> None:
    """Register the kind of action ``pull``."""
    registry.add("pull", _pull, description="the robot hooks an object and drags it out of the regions it blocks")


@hookimpl
def physplan_register_scenarios(registry: Registry[Path]) -> None:
    """Register the scenario ``pull-world`` (a file shipped in this package)."""
    folder = importlib.resources.files("physplan_example").joinpath("scenarios")
    registry.add(
        "pull-world",
        lambda: Path(str(folder.joinpath("pull-world.ttl"))),
        description="a box in a dead-end corridor: pulled out, it opens the way; pushed, it cannot leave",
    )
