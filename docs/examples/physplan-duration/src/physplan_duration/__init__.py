"""A physplan cost model: an action costs the time its forces were applied [s]."""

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
    Score,
    hookimpl,
)


class Duration:
    """Price an action by the time its controls were applied [s]; the quickest plan wins."""

    schema = CostSchema(
        components=(CostComponent(name="time", unit="s", description="seconds of control"),),
        score=Score(name="seconds", symbol="t", label="plan duration (s)", unit="s"),
    )

    def action_cost(self, outcome: ActionOutcome) -> dict[str, float]:
        """Seconds of control of a solved action; ``inf`` otherwise."""
        if outcome.status != ActionStatus.SOLVED:
            return {"time": math.inf}
        return {"time": sum(app.duration for app in outcome.applications)}

    def rank(self, evaluations: Sequence[PlanEvaluation]) -> Ranking:
        """Fewest seconds first; infeasible plans (an infinite total is ``None``) last."""
        seconds = {ev.plan_id: ev.total("time") for ev in evaluations if ev.feasible}
        order = sorted(seconds, key=lambda plan_id: (seconds[plan_id], plan_id))
        infeasible = [ev.plan_id for ev in evaluations if ev.plan_id not in seconds]
        return Ranking(
            scores=tuple((ev.plan_id, seconds.get(ev.plan_id)) for ev in evaluations),
            order=tuple(order + infeasible),
            best=order[0] if order else None,
            reasons=tuple((plan_id, f"takes {seconds[plan_id]:.1f} s") for plan_id in order[1:])
            + tuple((plan_id, "infeasible: an action failed") for plan_id in infeasible),
        )


@hookimpl
def physplan_register_cost_models(registry: Registry[Duration]) -> None:
    """Register the ``duration`` cost model."""
    registry.add("duration", Duration, description="time the robot pushes and drives [s]")
