"""The paper's costs and α ranking (Section IV-B, Table I)."""

from __future__ import annotations

import math

import physplan
import pytest
from physplan.costs.pricing import price_plan
from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    GroundAction,
    PlanEvaluation,
    TaskPlan,
)
from physplan.physics.playout import with_terms
from physplan.plugin.protocols import CostModel
from physplan_papercost.cost import PaperCost
from physplan_papercost.ranking import rank, task_feasibility

PLAN_A = (
    "(move robot m_a p1)",
    "(push robot box_a m_a m_b1 p2 p1)",
    "(move robot m_b1 p2)",
    "(push robot box_b m_b1 corridor1 p4 p2)",
    "(move robot goal p4)",
)
PLAN_B = (
    "(move robot m_c p3)",
    "(push robot box_c m_c corridor2 p5 p3)",
    "(move robot goal p5)",
)
# Table I of the paper, per action in plan order.
TABLE_A = (0.07903, 7.46064, 0.01401, 9.46279, 0.03955)
TABLE_B = (0.05736, 17.73759, 0.09372)


def _outcome(text: str, cost: float | None, status: ActionStatus = ActionStatus.SOLVED) -> ActionOutcome:
    """An outcome whose one application costs exactly ``cost`` under the paper's formulas."""
    action = GroundAction.parse(text)
    kind = action.name
    apps: tuple[Application, ...] = ()
    if status is ActionStatus.SOLVED:
        assert cost is not None
        # |f| = |F| = cost, Δt = 1 s, ρ = 1 m, d = 1 m for the one object: c_m = c_p = cost.
        apps = (
            Application(force=(cost, 0.0), duration=1.0, robot_distance=1.0, displacements=(1.0,), impulses=(cost,)),
        )
    outcome = ActionOutcome(
        action=action,
        kind=kind,
        status=status,
        applications=apps,
        end_state=(0.0, 0.0, 0.0, 0.0),
        object=action.args[1] if kind == "push" else None,
        object_index=0 if kind == "push" else None,
    )
    return _measured(outcome)


def _measured(outcome: ActionOutcome) -> ActionOutcome:
    """``outcome`` with the cost terms its installed kind measures, as the core adds them."""
    return with_terms(physplan.component("action", str(outcome.kind)).create(), outcome)


def _evaluation(plan_id: int, outcomes: list[ActionOutcome], model: PaperCost) -> PlanEvaluation:
    """The plan priced by the core, exactly as ``physplan.run`` prices it."""
    plan = TaskPlan(steps=tuple((o.action,) for o in outcomes))
    return price_plan(plan_id, plan, outcomes, model, model.schema)


def _plan(plan_id: int, texts: tuple[str, ...], costs: tuple[float, ...], model: PaperCost) -> PlanEvaluation:
    return _evaluation(plan_id, [_outcome(t, c) for t, c in zip(texts, costs, strict=True)], model)


@pytest.fixture
def model() -> PaperCost:
    return physplan.component("cost", "paper").create()


def test_registered_component_is_a_cost_model(model: PaperCost) -> None:
    assert isinstance(model, PaperCost)
    assert isinstance(model, CostModel)
    # It prices cost-term quantities, not named kinds: move's drive_effort and push's object_power.
    assert model.schema.quantities() == {"drive_effort", "object_power"}
    assert PaperCost(push_force="control").schema.quantities() == {"drive_effort", "control_power"}
    assert [c.heading for c in model.schema.components] == ["move (N·m·s)", "push (J/s)"]
    assert model.schema.score is not None
    assert model.schema.score.label == "task-feasibility α"
    assert model.schema.parameters == (("μ", "0.5"),)
    assert physplan.component("cost", "paper").create(mu=0.8).schema.parameters == (("μ", "0.8"),)


def test_mu_is_an_option_of_the_paper_model() -> None:
    component = physplan.component("cost", "paper")
    assert [(o.name, o.default) for o in component.options()] == [
        ("mu", 0.5),
        ("push_force", "contact"),
        ("normaliser", "max"),
    ]
    with pytest.raises(physplan.PluginError, match=r"cost 'paper' \(plugin 'papercost'\): option mu: Input should be"):
        component.create(mu=1.5)
    with pytest.raises(physplan.PluginError, match="no option 'nu'; its options: mu, push_force"):
        component.create(nu=0.5)


def test_table_one_alpha(model: PaperCost) -> None:
    # plan id 1 = B, plan id 2 = A (plans are listed by (length, actions)).
    plan_b = _plan(1, PLAN_B, TABLE_B, model)
    plan_a = _plan(2, PLAN_A, TABLE_A, model)
    assert plan_a.total("push") == pytest.approx(16.92343)
    assert plan_a.total("move") == pytest.approx(0.13259)
    assert plan_b.total("push") == pytest.approx(17.73759)
    assert plan_b.total("move") == pytest.approx(0.15108)
    ranking = model.rank([plan_b, plan_a])
    assert ranking.score(2) == pytest.approx(0.91585, abs=1e-5)
    assert ranking.score(1) == pytest.approx(1.0)
    assert ranking.best == 2
    assert ranking.order == (2, 1)
    ((lost_id, why),) = ranking.reasons
    assert lost_id == 1
    assert "plan 2" in why
    assert "1.00000 > 0.91586" in why


def test_mu_weights_push_against_move(model: PaperCost) -> None:
    plan_b = _plan(1, PLAN_B, (0.01, 10.0, 0.01), model)  # cheap moves, dear push
    plan_a = _plan(2, PLAN_A, (1.0, 1.0, 1.0, 1.0, 1.0), model)  # dear moves, cheap pushes
    assert PaperCost(mu=1.0).rank([plan_b, plan_a]).best == 2  # only pushes count
    assert PaperCost(mu=0.0).rank([plan_b, plan_a]).best == 1  # only moves count
    alphas = task_feasibility([plan_b, plan_a], 0.0)
    assert alphas[2] == pytest.approx(1.0)
    assert alphas[1] == pytest.approx(0.02 / 3.0)


def test_zero_maximum_contributes_nothing(model: PaperCost) -> None:
    moves_only = _evaluation(1, [_outcome("(move robot goal p1)", 2.0)], model)
    other = _evaluation(2, [_outcome("(move robot goal p2)", 4.0)], model)
    alphas = task_feasibility([moves_only, other], 0.5)
    assert alphas == {1: pytest.approx(0.25), 2: pytest.approx(0.5)}


@pytest.mark.parametrize(
    "status",
    [ActionStatus.NO_PATH, ActionStatus.TOO_HEAVY, ActionStatus.TIMEOUT, ActionStatus.INVALID, ActionStatus.SKIPPED],
)
def test_unsolved_actions_cost_infinity(status: ActionStatus, model: PaperCost) -> None:
    assert model.action_cost(_outcome("(push robot box_c m_c corridor2 p5 p3)", None, status)) == {"push": math.inf}
    assert model.action_cost(_outcome("(move robot m_c p3)", None, status)) == {"move": math.inf}


def test_infeasible_plan_is_last_and_explained(model: PaperCost) -> None:
    heavy = _evaluation(
        1,
        [
            _outcome(PLAN_B[0], 0.05),
            _outcome(PLAN_B[1], None, ActionStatus.TOO_HEAVY).model_copy(update={"message": "needs 300 N > 50 N"}),
            _outcome(PLAN_B[2], None, ActionStatus.SKIPPED),
        ],
        model,
    )
    assert not heavy.feasible
    plan_a = _plan(2, PLAN_A, TABLE_A, model)
    ranking = rank([heavy, plan_a], 0.5)
    assert ranking.best == 2
    assert ranking.order == (2, 1)
    assert ranking.score(1) is None
    # The only feasible plan is its own maximum.
    assert ranking.score(2) == pytest.approx(1.0)
    why = dict(ranking.reasons)[1]
    assert "infeasible" in why
    assert "action 2 of 3" in why
    assert "too-heavy" in why
    assert "300 N" in why
    assert "1 action after it was skipped" in why


def test_no_feasible_plan_has_no_best(model: PaperCost) -> None:
    failed = _evaluation(1, [_outcome(PLAN_B[0], None, ActionStatus.NO_PATH)], model)
    ranking = rank([failed], 0.5)
    assert ranking.best is None
    assert ranking.order == (1,)
    assert "no-path" in dict(ranking.reasons)[1]


def test_ties_go_to_fewer_actions_then_actions_text(model: PaperCost) -> None:
    long_plan = _plan(1, PLAN_A, (1.0, 1.0, 1.0, 1.0, 1.0), model)
    short_plan = _plan(2, PLAN_B, (1.5, 2.0, 1.5), model)  # same C_p = 2 and C_m = 3
    ranking = rank([long_plan, short_plan], 0.5)
    assert ranking.score(1) == ranking.score(2) == pytest.approx(1.0)
    assert ranking.best == 2
    assert "fewer actions" in dict(ranking.reasons)[1]

    first = _plan(3, ("(move robot a p1)",), (1.0,), model)
    second = _plan(4, ("(move robot b p1)",), (1.0,), model)
    ranking = rank([second, first], 0.5)
    assert ranking.best == 3
    assert ranking.order == (3, 4)
    assert "come first" in dict(ranking.reasons)[4]


@pytest.mark.parametrize("mu", [-0.1, 1.5, math.nan])
def test_mu_outside_unit_interval_is_an_error(model: PaperCost, mu: float) -> None:
    with pytest.raises(PlanningError, match="mu must be between 0 and 1"):
        PaperCost(mu=mu).rank([_plan(1, PLAN_B, TABLE_B, model)])


def test_push_cost_reads_the_force_on_the_object_or_the_control() -> None:
    """c_p = Σ|F|·d/Δt with F the contact impulse over Δt ('paper'), or the control force ('paper-control')."""
    app = Application(force=(6.0, 8.0), duration=2.0, robot_distance=1.5, displacements=(0.5, 1.0), impulses=(3.0, 8.0))
    outcome = ActionOutcome(
        action=GroundAction.parse("(push robot box_b m_b1 corridor1 p4 p2)"),
        kind="push",
        status=ActionStatus.SOLVED,
        applications=(app,),
        end_state=(0.0,) * 16,
        object="box_b",
        object_index=1,
    )
    outcome = _measured(outcome)
    paper = physplan.component("cost", "paper").create()
    control = physplan.component("cost", "paper-control").create()
    assert paper.push_force == "contact"
    assert control.push_force == "control"
    assert paper.action_cost(outcome) == {"push": pytest.approx(2.0)}
    assert control.action_cost(outcome) == {"push": pytest.approx(5.0)}
    assert PaperCost(push_force="control").action_cost(outcome) == {"push": pytest.approx(5.0)}
    # The move cost is the same in both readings.
    move = _measured(
        outcome.model_copy(update={"action": GroundAction.parse("(move robot goal p4)"), "kind": "move", "terms": ()})
    )
    assert paper.action_cost(move) == control.action_cost(move) == {"move": pytest.approx(10.0 * 2.0 * 1.5)}


def test_unknown_push_force_reading_is_refused() -> None:
    with pytest.raises(PlanningError, match="push_force must be one of contact, control"):
        PaperCost(push_force="robot")  # type: ignore[arg-type]
