"""Plan evaluations, rankings and the report of one run."""

from __future__ import annotations

import json
from typing import Any

from pydantic import Field

from physplan.models._base import Finite, FrozenModel
from physplan.models.outcomes import ActionOutcome
from physplan.models.plans import TaskPlan
from physplan.models.scenario import Override

__all__ = ["ComponentInfo", "PlanEvaluation", "Ranking", "Report"]


class PlanEvaluation(FrozenModel):
    """A task plan played out in physics and priced.

    Costs are ``None`` where infinite (an action failed or was not attempted).
    """

    plan_id: int = Field(ge=1, description="1-based position of the plan in the planner's order")
    plan: TaskPlan = Field(description="the task plan")
    outcomes: tuple[ActionOutcome, ...] = Field(description="one per action of the plan's linearisation")
    costs: tuple[Finite | None, ...] = Field(description="cost of each action; None where infinite")
    push_cost: Finite | None = Field(None, ge=0, description="C_p: total push cost [J/s]; None where infinite")
    move_cost: Finite | None = Field(None, ge=0, description="C_m: total move cost [N·m·s]; None where infinite")
    alpha: Finite | None = Field(None, ge=0, description="task-feasibility α; None for infeasible plans")

    @property
    def feasible(self) -> bool:
        """Whether every action was solved."""
        return self.push_cost is not None and self.move_cost is not None


class Ranking(FrozenModel):
    """The cost model's verdict over all plans."""

    alphas: tuple[tuple[int, Finite | None], ...] = Field(description="(plan id, α or None) for every plan")
    order: tuple[int, ...] = Field(description="plan ids, best first; infeasible plans last")
    best: int | None = Field(None, description="id of the chosen plan, None if none is feasible")
    reasons: tuple[tuple[int, str], ...] = Field((), description="(plan id, why it lost or failed)")

    def alpha(self, plan_id: int) -> float | None:
        """α of plan ``plan_id``."""
        return dict(self.alphas)[plan_id]


class ComponentInfo(FrozenModel):
    """Which component did a stage, and its version."""

    name: str = Field(description="component name")
    plugin: str = Field("", description="plugin that registered it")
    version: str = Field("", description="version of the distribution that ships it")


class Report(FrozenModel):
    """Everything one run produced. ``to_json()`` is stable and, but for
    ``timings``, a pure function of the inputs and the seed."""

    scenario: str = Field(description="scenario id (bundled name or file name)")
    seed: int = Field(description="the one seed")
    mu: Finite = Field(ge=0, le=1, description="weight μ of the push cost in α")
    components: tuple[tuple[str, ComponentInfo], ...] = Field(description="(stage, component)")
    horizon: int | None = Field(None, description="task-planning horizon used")
    evaluations: tuple[PlanEvaluation, ...] = Field(description="every plan with its evaluation")
    ranking: Ranking = Field(description="α and the order of the plans")
    timings: tuple[tuple[str, Finite], ...] = Field((), description="(phase, wall time [s])")
    overrides: tuple[Override, ...] = Field((), description="the what-if overrides the scenario was read with")

    @property
    def best(self) -> PlanEvaluation | None:
        """The chosen plan's evaluation, or None."""
        for evaluation in self.evaluations:
            if evaluation.plan_id == self.ranking.best:
                return evaluation
        return None

    def to_dict(self) -> dict[str, Any]:
        """The report as documented in DESIGN.md ("The report"), plus each
        action's ``propagations`` (the budget it spent) and the what-if
        ``overrides`` (``{"box_c.mass": 1.0}``; empty when none).

        Infinite costs are ``None`` (JSON ``null``) next to a non-"solved"
        status. Everything but ``timings`` is a pure function of the inputs and
        the seed.
        """
        alphas = dict(self.ranking.alphas)
        plans = []
        for ev in self.evaluations:
            actions = [
                {
                    "action": str(outcome.action),
                    "kind": outcome.kind.value,
                    "status": outcome.status.value,
                    "cost": cost,
                    "applications": len(outcome.applications),
                    "propagations": outcome.propagations,
                    "end_state": list(outcome.end_state),
                }
                for outcome, cost in zip(ev.outcomes, ev.costs, strict=True)
            ]
            plans.append(
                {
                    "id": ev.plan_id,
                    "actions": actions,
                    "push_cost": ev.push_cost,
                    "move_cost": ev.move_cost,
                    "feasible": ev.feasible,
                    "alpha": alphas.get(ev.plan_id),
                }
            )
        return {
            "scenario": self.scenario,
            "overrides": {o.key: o.value for o in self.overrides},
            "seed": self.seed,
            "mu": self.mu,
            "components": {stage: {"name": c.name, "version": c.version} for stage, c in self.components},
            "plans": plans,
            "best": self.ranking.best,
            "timings": dict(self.timings),
        }

    def to_json(self) -> str:
        """Stable JSON text (sorted keys, 2-space indent, trailing newline)."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True) + "\n"
