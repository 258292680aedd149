"""An example physplan plugin: the ``energy`` cost model (mechanical work Σ|f|·ρ)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan import ActionOutcome, ActionStatus, PlanEvaluation, Ranking, Registry, hookimpl


class EnergyCost:
    """Price an action by the work the robot's force does: Σ |f_i|·ρ_i [J].

    Plans are ranked by their total work; ``mu`` is accepted for interface
    compatibility and ignored (there is a single criterion).
    """

    def action_cost(self, outcome: ActionOutcome) -> float:
        """Work [J] over the action's applications; ``inf`` unless solved."""
        if outcome.status != ActionStatus.SOLVED:
            return math.inf
        return sum(app.magnitude * app.robot_distance for app in outcome.applications)

    def rank(self, evaluations: Sequence[PlanEvaluation], mu: float) -> Ranking:
        """Lowest total work first; infeasible plans last, in plan order."""
        work: dict[int, float] = {}
        for ev in evaluations:
            if all(c is not None for c in ev.costs):
                work[ev.plan_id] = float(sum(c for c in ev.costs if c is not None))
        feasible = sorted(work, key=lambda pid: (work[pid], pid))
        infeasible = [ev.plan_id for ev in evaluations if ev.plan_id not in work]
        best = feasible[0] if feasible else None
        reasons = [(pid, f"more work: {work[pid]:.4g} J vs {work[feasible[0]]:.4g} J") for pid in feasible[1:]]
        reasons += [(pid, "infeasible: an action failed") for pid in infeasible]
        return Ranking(
            alphas=tuple((ev.plan_id, work.get(ev.plan_id)) for ev in evaluations),
            order=tuple(feasible + infeasible),
            best=best,
            reasons=tuple(reasons),
        )


@hookimpl
def physplan_register_cost_models(registry: Registry) -> None:
    """Register the ``energy`` cost model."""
    registry.add("energy", EnergyCost, description="mechanical work Σ|f|·ρ of the robot [J]")
