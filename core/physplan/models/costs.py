"""The cost contract: what a cost model declares, and the priced plans and ranking it produces.

A cost model names its *cost components* (the paper's: ``move`` [N·m·s] and
``push`` [J/s]) and, when it ranks by a number, its *score* (the paper's
task-feasibility α). The core prices every action into those components,
sums them per plan, asks the model to rank, and the report, the tables and
the plots show exactly what the model declared: its names, its units, its
score or none.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping

from pydantic import Field, model_validator

from physplan.models._base import Finite, FrozenModel
from physplan.models.outcomes import ActionOutcome, ActionStatus
from physplan.models.plans import TaskPlan

__all__ = [
    "CostBreakdown",
    "CostComponent",
    "CostSchema",
    "LinearScore",
    "PlanEvaluation",
    "Ranking",
    "Score",
]

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


class CostComponent(FrozenModel):
    """One named cost a model charges, with its unit."""

    name: str = Field(description="key in reports and tables, e.g. 'push' (lower case, digits, '_')")
    unit: str = Field(description="unit of the values, e.g. 'J/s', 'N·m·s'; '' for dimensionless")
    description: str = Field("", description="what the cost measures, one line")
    quantities: tuple[str, ...] = Field(
        (),
        description="the cost-term quantities it sums (each action kind's terms that measure them), "
        "e.g. ('object_power',); empty for a component the model computes otherwise",
    )

    @model_validator(mode="after")
    def _named(self) -> CostComponent:
        if not _NAME.match(self.name):
            raise ValueError(f"cost component name {self.name!r} must be lower case letters, digits and '_'")
        return self

    @property
    def heading(self) -> str:
        """Column heading: ``push (J/s)``, or just the name when dimensionless."""
        return f"{self.name} ({self.unit})" if self.unit else self.name


class Score(FrozenModel):
    """The number a cost model ranks plans by (lower is better)."""

    name: str = Field(description="key, e.g. 'alpha'")
    symbol: str = Field(description="how the verdict writes it, e.g. 'α'")
    label: str = Field(description="row label in the tables, e.g. 'task-feasibility α'")
    unit: str = Field("", description="unit of the score; '' for dimensionless")
    description: str = Field("", description="what the score is, one line")


class CostSchema(FrozenModel):
    """What a cost model declares: its components, its score, the options that shape the ranking."""

    components: tuple[CostComponent, ...] = Field(min_length=1, description="cost components, in column order")
    score: Score | None = Field(None, description="the ranking score; None when the model ranks without one")
    parameters: tuple[tuple[str, str], ...] = Field(
        (), description="(symbol, value) of the options the verdict states, e.g. (('μ', '0.5'),)"
    )

    @model_validator(mode="after")
    def _unique(self) -> CostSchema:
        names = [c.name for c in self.components]
        if len(set(names)) != len(names):
            raise ValueError(f"cost component names repeat: {names}")
        return self

    def names(self) -> tuple[str, ...]:
        """The component names, in declared order."""
        return tuple(c.name for c in self.components)

    def quantities(self) -> frozenset[str]:
        """Every cost-term quantity the model prices, over all its components."""
        return frozenset(q for c in self.components for q in c.quantities)

    def component(self, name: str) -> CostComponent:
        """The component called ``name``; ``KeyError`` if there is none."""
        for component in self.components:
            if component.name == name:
                return component
        raise KeyError(name)


class CostBreakdown(FrozenModel):
    """Named costs: ``None`` where infinite (a failed or skipped action), components not charged left out."""

    values: tuple[tuple[str, Finite | None], ...] = Field((), description="(component, value or None if infinite)")

    @classmethod
    def of(cls, mapping: Mapping[str, float | None]) -> CostBreakdown:
        """From a mapping; infinite values become ``None``."""
        return cls(
            values=tuple(
                (name, None if value is None or math.isinf(value) else float(value)) for name, value in mapping.items()
            )
        )

    def get(self, name: str) -> float | None:
        """The value of ``name`` (``None`` if infinite or not charged)."""
        for key, value in self.values:
            if key == name:
                return value
        return None

    def __contains__(self, name: object) -> bool:
        return any(key == name for key, _ in self.values)

    def __iter__(self) -> Iterator[tuple[str, float | None]]:  # type: ignore[override]
        return iter(self.values)

    @property
    def finite(self) -> bool:
        """Whether every charged value is finite."""
        return all(value is not None for _, value in self.values)

    def as_dict(self) -> dict[str, float | None]:
        """``{component: value}`` for JSON."""
        return dict(self.values)


class PlanEvaluation(FrozenModel):
    """A task plan played out in physics and priced in the cost model's components."""

    plan_id: int = Field(ge=1, description="1-based position of the plan in the planner's order")
    plan: TaskPlan = Field(description="the task plan")
    outcomes: tuple[ActionOutcome, ...] = Field(description="one per action of the plan's linearisation")
    costs: tuple[CostBreakdown, ...] = Field(description="each action's costs, by component")
    totals: CostBreakdown = Field(description="each component summed over the plan; None where infinite")
    score: Finite | None = Field(None, description="the ranking score (the paper's α); None for infeasible plans")
    floor: CostBreakdown | None = Field(
        None,
        description="each component's floor: a lower bound on its total known before any physics, from the "
        "initial state (None when the run computed none)",
    )
    pruned: str | None = Field(
        None,
        description="why the plan was not played out to its end: the nogood that makes it infeasible or the "
        "bound by which it cannot win (``outcomes`` then holds the actions played before); None otherwise",
    )

    @property
    def feasible(self) -> bool:
        """Whether every action was played out and solved (a pruned plan is not feasible)."""
        return (
            self.pruned is None
            and len(self.outcomes) == len(self.plan.actions)
            and all(o.status is ActionStatus.SOLVED for o in self.outcomes)
        )

    def total(self, name: str) -> float | None:
        """The plan's total of component ``name`` (``None`` if infinite)."""
        return self.totals.get(name)


class Ranking(FrozenModel):
    """The cost model's verdict over all plans."""

    scores: tuple[tuple[int, Finite | None], ...] = Field(
        (), description="(plan id, score or None) for every plan, when the model has a score"
    )
    order: tuple[int, ...] = Field(description="plan ids, best first; infeasible plans last")
    best: int | None = Field(None, description="id of the chosen plan, None if none is feasible")
    reasons: tuple[tuple[int, str], ...] = Field((), description="(plan id, why it lost or failed)")

    def score(self, plan_id: int) -> float | None:
        """The score of plan ``plan_id`` (``None`` if infeasible or the model has no score)."""
        return dict(self.scores).get(plan_id)


class LinearScore(FrozenModel):
    """A ranking score that is a weighted sum of a plan's component totals (what a search can bound).

    ``score = Σ weight_c · total_c`` with every weight ≥ 0, so a lower bound on
    each total bounds the score; scores closer than ``tie`` are equal.
    """

    weights: tuple[tuple[str, Finite], ...] = Field(description="(component, weight ≥ 0 [1/unit of the component])")
    tie: Finite = Field(1e-12, gt=0, description="scores closer than this tie (then fewer actions win)")
    normalisers: tuple[tuple[str, Finite], ...] = Field(
        (), description="(component, value) the weights were normalised by, for the report"
    )

    @model_validator(mode="after")
    def _non_negative(self) -> LinearScore:
        for name, weight in self.weights:
            if weight < 0:
                raise ValueError(f"weight of {name!r} is {weight}: a linear score's weights must be >= 0")
        return self

    def __call__(self, totals: Mapping[str, float | None]) -> float:
        """The score of a plan with these component totals (a missing total counts 0, None is infinite)."""
        score = 0.0
        for name, weight in self.weights:
            value = totals.get(name, 0.0)
            if value is None:
                return math.inf
            if weight:
                score += weight * value
        return score

    def key(self, score: float, plan: TaskPlan) -> tuple[float, int, tuple[str, ...]]:
        """The ranking key: the score on the tie grid, then fewer actions, then the actions in order."""
        grid = math.inf if math.isinf(score) else round(score / self.tie)
        return (grid, *plan.sort_key())
