"""Pricing played-out plans with the selected cost model, and checking its verdict.

The core asks the cost model for each action's costs in the components the
model declares (:attr:`~physplan.plugin.protocols.CostModel.schema`), sums them per
plan, and asks the model to rank. Everything the model returns is checked at
this boundary: a cost that is NaN or names a component the model did not
declare, or a ranking that names a plan that was not evaluated, prefers an
infeasible plan or leaves one out, is a :class:`~physplan.errors.ComponentError`
naming the cost model instead of a wrong report.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from physplan.errors import ComponentError, PhysplanError
from physplan.models import ActionOutcome, ActionStatus, CostBreakdown, CostSchema, PlanEvaluation, Ranking, TaskPlan
from physplan.models.consistency import ranking_problems
from physplan.plugin.protocols import CostModel

__all__ = ["action_costs", "checked_ranking", "price_plan", "rank_plans"]


def action_costs(model: CostModel, schema: CostSchema, outcome: ActionOutcome, label: str) -> CostBreakdown:
    """The cost model's costs of one executed action, checked.

    An action that was not solved costs infinity in every component the model
    charged for it, whatever values the model returned.

    :raises ComponentError: for a cost model that raises, returns something
        other than a mapping of declared components to numbers, or returns NaN.
    """
    try:
        raw = model.action_cost(outcome)
    except PhysplanError:
        raise
    except Exception as exc:
        raise ComponentError(f"{label} raised pricing {outcome.action}: {type(exc).__name__}: {exc}") from exc
    if not isinstance(raw, Mapping):
        raise ComponentError(f"{label} priced {outcome.action} as a {type(raw).__name__}, not a mapping of components")
    names = schema.names()
    values: dict[str, float] = {}
    for name, value in raw.items():
        if name not in names:
            raise ComponentError(
                f"{label} priced {outcome.action} in {name!r}, which it does not declare ({', '.join(names)})"
            )
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ComponentError(f"{label} priced {outcome.action} {name} as {value!r}, not a number") from None
        if math.isnan(number):
            raise ComponentError(f"{label} priced {outcome.action} {name} as NaN")
        values[name] = number if outcome.status is ActionStatus.SOLVED else math.inf
    ordered = {name: values[name] for name in names if name in values}
    return CostBreakdown.of(ordered)


def price_plan(
    plan_id: int,
    plan: TaskPlan,
    outcomes: Sequence[ActionOutcome],
    model: CostModel,
    schema: CostSchema,
    *,
    label: str = "the cost model",
) -> PlanEvaluation:
    """Price a played-out plan: each action's costs, and each component's total.

    A total is ``None`` (infinite) when one of its actions' values is; a
    component no action was charged in totals 0. ``score`` is left for the ranking.
    """
    costs = [action_costs(model, schema, outcome, label) for outcome in outcomes]
    totals: dict[str, float | None] = {}
    for name in schema.names():
        total = 0.0
        for breakdown in costs:
            if name in breakdown:
                value = breakdown.get(name)
                total = math.inf if value is None else total + value
        totals[name] = total
    return PlanEvaluation(
        plan_id=plan_id, plan=plan, outcomes=tuple(outcomes), costs=tuple(costs), totals=CostBreakdown.of(totals)
    )


def checked_ranking(
    ranking: object, evaluations: Sequence[PlanEvaluation], label: str, *, scored: bool = False
) -> Ranking:
    """``ranking`` if it is a sound verdict over ``evaluations`` (``physplan.models.consistency.ranking_problems``).

    Sound: a :class:`~physplan.Ranking` whose ``order`` lists every evaluated
    plan exactly once, whose ``best`` is the first of the order and feasible
    (or ``None`` when no plan is) and, with a score (``scored``), scores no
    higher than another feasible plan, with scores only for evaluated plans and
    none for an infeasible one, and reasons only about evaluated plans.

    :raises ComponentError: naming the cost model and what is wrong.
    """
    if not isinstance(ranking, Ranking):
        raise ComponentError(f"{label} ranked the plans with a {type(ranking).__name__}, not a Ranking")
    for problem in ranking_problems(ranking, evaluations, scored=scored):
        raise ComponentError(f"{label} {problem}")
    return ranking


def rank_plans(
    model: CostModel, schema: CostSchema, evaluations: Sequence[PlanEvaluation], *, label: str = "the cost model"
) -> tuple[Ranking, tuple[PlanEvaluation, ...]]:
    """The model's checked ranking, and the evaluations with their scores filled in."""
    try:
        raw = model.rank(evaluations)
    except PhysplanError:
        raise
    except Exception as exc:
        raise ComponentError(f"{label} raised ranking the plans: {type(exc).__name__}: {exc}") from exc
    ranking = checked_ranking(raw, evaluations, label, scored=schema.score is not None)
    scored = tuple(
        ev.model_copy(update={"score": ranking.score(ev.plan_id) if schema.score is not None else None})
        for ev in evaluations
    )
    return ranking, scored
