"""An example physplan plugin: the ``energy`` cost model (mechanical work Σ|f|·ρ)."""

from __future__ import annotations

import math
from collections.abc import Sequence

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
    registry.add(
        "energy", EnergyCost, description="mechanical work Σ|f|·ρ of the robot [J]", capabilities={"move", "push"}
    )
