"""The report of one run: every plan, priced in the cost model's components, and the verdict."""

from __future__ import annotations

import json
from typing import Any

from pydantic import Field, JsonValue

from physplan.models._base import Finite, FrozenModel
from physplan.models.costs import CostSchema, PlanEvaluation, Ranking
from physplan.models.options import RunOptions

__all__ = ["EXECUTION_OPTIONS", "REPORT_SCHEMA_VERSION", "ComponentInfo", "Report"]

REPORT_SCHEMA_VERSION = 2
"""Version of the JSON report's shape (``schema_version``); bumped when a key changes meaning or goes."""

EXECUTION_OPTIONS = ("workers", "executor", "action_timeout")
"""Run options that say where and how a run executed, not what it computed: the JSON report keeps them
under ``execution``, beside ``timings``, outside the part that is a pure function of the inputs and the seed."""


class ComponentInfo(FrozenModel):
    """Which component did a stage, and its version."""

    name: str = Field(description="component name")
    plugin: str = Field("", description="plugin that registered it")
    version: str = Field("", description="version of the distribution that ships it")
    options: tuple[tuple[str, JsonValue], ...] = Field(
        (), description="(option, value) the component was built with, defaults included"
    )


class Report(FrozenModel):
    """Everything one run produced. ``to_json()`` is stable and, but for
    ``timings``, a pure function of the inputs and the seed."""

    scenario: str = Field(description="scenario id (bundled name or file name)")
    options: RunOptions = Field(RunOptions(), description="the options of the run")
    components: tuple[tuple[str, ComponentInfo], ...] = Field(description="(stage, component)")
    cost: CostSchema = Field(description="what the cost model charges and how it ranks")
    horizon: int | None = Field(None, description="task-planning horizon used")
    evaluations: tuple[PlanEvaluation, ...] = Field(description="every plan with its evaluation")
    ranking: Ranking = Field(description="the order of the plans and the chosen one")
    timings: tuple[tuple[str, Finite], ...] = Field((), description="(phase, wall time [s])")
    message: str = Field("", description="why no plan was evaluated (no task plan reaches the goal), for people")

    @property
    def feasible(self) -> bool:
        """Whether a plan was chosen (some plan is feasible)."""
        return self.ranking.best is not None

    @property
    def seed(self) -> int:
        """The run's seed."""
        return self.options.seed

    def component(self, stage: str) -> ComponentInfo:
        """The component that did ``stage`` (``physics``, ``cost``, ...); ``KeyError`` if none."""
        return dict(self.components)[stage]

    def cost_option(self, name: str) -> JsonValue:
        """The value the cost model was built with for option ``name`` (``None`` if it has none)."""
        return dict(self.component("cost").options).get(name)

    @property
    def best(self) -> PlanEvaluation | None:
        """The chosen plan's evaluation, or None."""
        for evaluation in self.evaluations:
            if evaluation.plan_id == self.ranking.best:
                return evaluation
        return None

    def evaluation(self, plan_id: int) -> PlanEvaluation:
        """The evaluation of plan ``plan_id``; ``KeyError`` if there is none."""
        for evaluation in self.evaluations:
            if evaluation.plan_id == plan_id:
                return evaluation
        raise KeyError(plan_id)

    def to_dict(self) -> dict[str, Any]:
        """The documented JSON form (``docs/report.md``).

        Costs are keyed by the cost model's component names; infinite costs are
        ``None`` (JSON ``null``) next to a non-"solved" status. Everything but
        ``timings`` and ``execution`` is a pure function of the inputs and the seed.
        """
        plans = []
        for ev in self.evaluations:
            actions = [
                {
                    "action": str(outcome.action),
                    "kind": outcome.kind.value,
                    "status": outcome.status.value,
                    "costs": costs.as_dict(),
                    "applications": len(outcome.applications),
                    "propagations": outcome.propagations,
                    "end_state": list(outcome.end_state),
                }
                for outcome, costs in zip(ev.outcomes, ev.costs, strict=True)
            ]
            plans.append(
                {
                    "id": ev.plan_id,
                    "actions": actions,
                    "costs": ev.totals.as_dict(),
                    "feasible": ev.feasible,
                    "score": ev.score,
                }
            )
        return {
            "schema_version": REPORT_SCHEMA_VERSION,
            "scenario": self.scenario,
            "seed": self.seed,
            "options": self.options.model_dump(mode="json", exclude=set(EXECUTION_OPTIONS)),
            "execution": self.options.model_dump(mode="json", include=set(EXECUTION_OPTIONS)),
            "components": {
                stage: {"name": c.name, "plugin": c.plugin, "version": c.version, "options": dict(c.options)}
                for stage, c in self.components
            },
            "cost": self.cost.model_dump(mode="json"),
            "horizon": self.horizon,
            "plans": plans,
            "best": self.ranking.best,
            "message": self.message,
            "order": list(self.ranking.order),
            "reasons": {str(plan_id): why for plan_id, why in self.ranking.reasons},
            "timings": dict(self.timings),
        }

    def to_json(self) -> str:
        """Stable JSON text (sorted keys, 2-space indent, trailing newline)."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True) + "\n"
