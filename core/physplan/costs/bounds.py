"""Bounds on what plans cost: term floors priced by the cost model, and the score a search can bound.

A cost model prices an action from the cost terms its kind measured. Given
*floors* of those terms (lower bounds known before the action is played), the
same pricing gives floors of the action's cost components
(:func:`component_floors`): it is a lower bound when the model's pricing is
non-decreasing in every term and the terms are never negative, which a
:class:`~physplan.plugin.protocols.BoundedRanking` model promises. A plan's
bound is what its played actions cost plus the floors of the rest; its score
bound is the model's :class:`~physplan.LinearScore` of that (the weights are
never negative, so it bounds the score of every way the plan can end).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from physplan.costs.pricing import action_costs
from physplan.errors import ComponentError, PhysplanError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    CostBreakdown,
    CostSchema,
    GroundAction,
    KindSpec,
    LinearScore,
    MeasuredTerm,
)
from physplan.plugin.protocols import BoundedRanking, CostModel

__all__ = ["add_costs", "component_floors", "linear_score"]


def component_floors(
    model: CostModel,
    schema: CostSchema,
    *,
    action: GroundAction,
    kind: str | None,
    spec: KindSpec | None,
    terms: Mapping[str, float],
    label: str = "the cost model",
) -> CostBreakdown:
    """The floors of ``action``'s cost components: the model's price of an outcome whose every term
    of ``spec`` is at its floor (``terms``; a term not named at 0)."""
    measured = (
        ()
        if spec is None
        else tuple(
            MeasuredTerm(name=t.name, quantity=t.quantity, unit=t.unit, value=float(terms.get(t.name, 0.0)))
            for t in spec.terms
        )
    )
    outcome = ActionOutcome(action=action, kind=kind, status=ActionStatus.SOLVED, end_state=(), terms=measured)
    return action_costs(model, schema, outcome, label)


def add_costs(schema: CostSchema, parts: Sequence[CostBreakdown]) -> dict[str, float]:
    """Each component of ``schema`` summed over ``parts`` (infinite where a part is; 0 where none charges)."""
    totals: dict[str, float] = {}
    for name in schema.names():
        total = 0.0
        for part in parts:
            if name in part:
                value = part.get(name)
                total = math.inf if value is None else total + value
        totals[name] = total
    return totals


def linear_score(
    model: CostModel, schema: CostSchema, floors: Sequence[CostBreakdown], *, label: str = "the cost model"
) -> LinearScore | None:
    """The model's bounded score given every plan's floor, or None when its ranking cannot be bounded.

    :raises ComponentError: for a model that returns something other than a
        :class:`~physplan.LinearScore` or None, or weights a component it does not declare.
    """
    if not isinstance(model, BoundedRanking):
        return None
    try:
        score = model.linear_score(floors)
    except PhysplanError:
        raise
    except Exception as exc:
        raise ComponentError(f"{label} raised giving its linear score: {type(exc).__name__}: {exc}") from exc
    if score is None:
        return None
    if not isinstance(score, LinearScore):
        raise ComponentError(f"{label} gave a {type(score).__name__} as its linear score, not a LinearScore")
    names = schema.names()
    for name, _ in score.weights:
        if name not in names:
            raise ComponentError(f"{label}'s linear score weights {name!r}, which it does not declare")
    return score
