"""A physplan cost model: an action costs the time its forces were applied [s]."""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan import ActionOutcome, ActionStatus, PlanEvaluation, Ranking, Registry, hookimpl


class Duration:
    """Price an action by the time its controls were applied [s]; the quickest plan wins."""

    def action_cost(self, outcome: ActionOutcome) -> float:
        """Seconds of control of a solved action; ``inf`` otherwise."""
        if outcome.status != ActionStatus.SOLVED:
            return math.inf
        return sum(app.duration for app in outcome.applications)

    def rank(self, evaluations: Sequence[PlanEvaluation], mu: float) -> Ranking:
        """Fewest seconds first; infeasible plans (an infinite cost is ``None``) last."""
        seconds = {ev.plan_id: sum(c for c in ev.costs if c is not None) for ev in evaluations if None not in ev.costs}
        order = sorted(seconds, key=lambda plan_id: (seconds[plan_id], plan_id))
        infeasible = [ev.plan_id for ev in evaluations if ev.plan_id not in seconds]
        return Ranking(
            alphas=tuple((ev.plan_id, seconds.get(ev.plan_id)) for ev in evaluations),
            order=tuple(order + infeasible),
            best=order[0] if order else None,
            reasons=tuple((plan_id, f"takes {seconds[plan_id]:.1f} s") for plan_id in order[1:])
            + tuple((plan_id, "infeasible: an action failed") for plan_id in infeasible),
        )


@hookimpl
def physplan_register_cost_models(registry: Registry) -> None:
    """Register the ``duration`` cost model."""
    registry.add("duration", Duration, description="time the robot pushes and drives [s]")
