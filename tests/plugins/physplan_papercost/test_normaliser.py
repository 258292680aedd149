"""The paper's α normalised by the plans' floors: a ranking a search can bound."""

from __future__ import annotations

import physplan
import pytest
from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    CostBreakdown,
    GroundAction,
    LinearScore,
    PlanEvaluation,
    TaskPlan,
)
from physplan.plugin.protocols import BoundedRanking


def _plan(
    plan_id: int, push: float, move: float, floor: tuple[float, float], *, pruned: str | None = None
) -> PlanEvaluation:
    action = GroundAction(name="move", args=("robot", f"r{plan_id}", "p"))
    outcome = ActionOutcome(action=action, kind="move", status=ActionStatus.SOLVED, end_state=(0.0,))
    return PlanEvaluation(
        plan_id=plan_id,
        plan=TaskPlan(steps=((action,),)),
        outcomes=() if pruned else (outcome,),
        costs=() if pruned else (CostBreakdown.of({"move": move}),),
        totals=CostBreakdown.of({"move": move, "push": push}),
        floor=CostBreakdown.of({"move": floor[0], "push": floor[1]}),
        pruned=pruned,
    )


def test_the_default_alpha_cannot_be_bounded_and_the_floor_one_can() -> None:
    paper = physplan.component("cost", "paper").create()
    assert isinstance(paper, BoundedRanking)
    floors = [CostBreakdown.of({"move": 10.0, "push": 4.0}), CostBreakdown.of({"move": 20.0, "push": 2.0})]
    assert paper.linear_score(floors) is None
    bounded = physplan.component("cost", "paper").create(mu=0.25, normaliser="floor")
    score = bounded.linear_score(floors)
    assert isinstance(score, LinearScore)
    assert dict(score.weights) == {"push": pytest.approx(0.25 / 4.0), "move": pytest.approx(0.75 / 20.0)}
    assert dict(score.normalisers) == {"push": 4.0, "move": 20.0}
    assert ("normaliser", "floor") in bounded.schema.parameters


def test_floor_alpha_ranks_by_the_linear_score_over_every_plans_floor() -> None:
    model = physplan.component("cost", "paper").create(mu=0.5, normaliser="floor")
    plans = [
        _plan(1, push=6.0, move=30.0, floor=(20.0, 5.0)),
        _plan(2, push=10.0, move=22.0, floor=(18.0, 8.0)),
        # Pruned: not feasible, but its floor is the largest move floor and so normalises α.
        _plan(3, push=0.0, move=0.0, floor=(40.0, 1.0), pruned="pruned by its bound: ..."),
    ]
    ranking = model.rank(plans)
    score = model.linear_score([p.floor for p in plans if p.floor is not None])
    assert score is not None
    alphas = {p.plan_id: score(p.totals.as_dict()) for p in plans[:2]}
    assert dict(ranking.scores)[1] == pytest.approx(0.5 * 6 / 8 + 0.5 * 30 / 40)
    assert ranking.best == min(alphas, key=alphas.__getitem__)
    assert ranking.order[-1] == 3
    assert ranking.score(3) is None


def test_floors_that_are_all_zero_cannot_normalise() -> None:
    model = physplan.component("cost", "paper").create(normaliser="floor")
    with pytest.raises(PlanningError, match="positive floor"):
        model.rank([_plan(1, push=1.0, move=1.0, floor=(0.0, 0.0))])
