"""physplan.planning.traces: the planner-agnostic reference of plans, justification and trace classes.

Hand-checked cases on the paper's world, then agreement with the bundled
GraphPlan's own bitset version (its plans, its dependence relation and its
justification verdicts) on the bundled scenarios and on IPC instances.
"""

from __future__ import annotations

import random
import re
from pathlib import Path

import physplan
import pytest
from physplan.errors import DomainError
from physplan.models import ActionSchema, Atom, Domain, GroundAction, Predicate, Problem, TaskPlan
from physplan.planning.traces import PlanTraces

FIXTURES = Path(__file__).parents[1] / "fixtures" / "pddl"

PLAN_A = (
    "(move robot m_a p1)",
    "(push robot box_a m_a m_b1 p2 p1)",
    "(move robot m_b1 p2)",
    "(push robot box_b m_b1 corridor1 p4 p2)",
    "(move robot goal p4)",
)
PLAN_B = ("(move robot m_c p3)", "(push robot box_c m_c corridor2 p5 p3)", "(move robot goal p5)")


def acts(*texts: str) -> tuple[GroundAction, ...]:
    return tuple(GroundAction.parse(t) for t in texts)


@pytest.fixture(scope="module")
def two_rooms() -> PlanTraces:
    scenario = physplan.load_scenario(FIXTURES / "two-rooms" / "problem.pddl")
    return PlanTraces(scenario.domain, scenario.problem)


def test_plans_a_and_b_reach_their_goal_alternatives(two_rooms: PlanTraces) -> None:
    assert two_rooms.goal_reached(acts(*PLAN_A)) == 0
    assert two_rooms.goal_reached(acts(*PLAN_B)) == 1
    assert two_rooms.perfectly_justified(acts(*PLAN_A))
    assert two_rooms.perfectly_justified(acts(*PLAN_B))


def test_a_prefix_is_not_a_plan_and_says_why(two_rooms: PlanTraces) -> None:
    assert not two_rooms.is_plan(acts(*PLAN_B[:2]))
    assert two_rooms.first_failure(acts(*PLAN_B[:2])) == "the plan ends in a state that satisfies no goal alternative"
    why = two_rooms.first_failure(acts(PLAN_B[1]))
    assert why == "action 1 (push robot box_c m_c corridor2 p5 p3) does not apply: needs (at robot m_c p3)"
    with pytest.raises(ValueError, match="not a plan"):
        two_rooms.perfectly_justified(acts(*PLAN_B[:2]))


def test_padded_and_looping_plans_are_not_justified_and_justify_to_b(two_rooms: PlanTraces) -> None:
    padded = acts("(move robot m_a p1)", *PLAN_B)
    looping = acts(PLAN_B[0], PLAN_B[0], *PLAN_B[1:], PLAN_B[2])
    detour = acts(PLAN_A[0], PLAN_A[1], *PLAN_B)
    for plan in (padded, looping, detour):
        assert two_rooms.is_plan(plan)
        assert not two_rooms.perfectly_justified(plan)
        assert two_rooms.justify(plan) == acts(*PLAN_B)
    assert two_rooms.justify(acts(*PLAN_A)) == acts(*PLAN_A)


def test_dependence_and_foata_form(two_rooms: PlanTraces) -> None:
    a, b = acts("(move robot m_a p1)", "(move robot m_c p3)")
    assert two_rooms.depends(a, a)
    assert not two_rooms.depends(a, b)  # moves add different atoms and need none of each other's
    push = GroundAction.parse(PLAN_B[1])
    assert two_rooms.depends(b, push)  # the move adds (at robot m_c p3), which the push needs
    assert two_rooms.foata(acts(PLAN_B[0], PLAN_A[0])) == ((a, b),)
    assert two_rooms.foata(acts(PLAN_A[0], *PLAN_B)) == ((a, b), (push,), (GroundAction.parse(PLAN_B[2]),))


def test_classes_dedupe_order_and_goal(two_rooms: PlanTraces) -> None:
    swapped = acts(PLAN_A[0], PLAN_B[0], *PLAN_B[1:])  # not justified: dropped
    found = two_rooms.classes([acts(*PLAN_A), acts(*PLAN_B), swapped, acts(*PLAN_B)])
    assert [str(p) for p in found] == [" ".join(PLAN_B), " ".join(PLAN_A)]
    assert [p.goal for p in found] == [1, 0]
    assert two_rooms.classes([swapped], justify=True) == [two_rooms.trace_class(acts(*PLAN_B))]


def test_bad_actions_are_domain_errors(two_rooms: PlanTraces) -> None:
    cases = {
        "(fly robot m_a p1)": "no action schema 'fly'",
        "(move robot m_a)": "takes 3 arguments",
        "(move robot nowhere p1)": "'nowhere' is not an object",
        "(move box_a m_a p1)": "'box_a' is a box, parameter ?r needs a robot",
    }
    for text, message in cases.items():
        with pytest.raises(DomainError, match=re.escape(message)):
            two_rooms.ground(GroundAction.parse(text))


def test_negative_preconditions_and_delete_then_add() -> None:
    domain = Domain(
        name="d",
        predicates=(Predicate(name="p"), Predicate(name="q")),
        actions=(
            ActionSchema(name="a", negative_preconditions=(Atom(predicate="q"),), add=(Atom(predicate="p"),)),
            ActionSchema(name="b", add=(Atom(predicate="q"),), delete=(Atom(predicate="q"),)),
        ),
    )
    problem = Problem(name="x", domain="d", goal=((Atom(predicate="p"), Atom(predicate="q")),))
    traces = PlanTraces(domain, problem)
    assert traces.is_plan(acts("(a)", "(b)"))  # b deletes and adds q: q ends up true
    assert not traces.is_plan(acts("(b)", "(a)"))  # a needs q false
    assert traces.depends(*acts("(a)", "(b)"))
    assert traces.trace_class(acts("(a)", "(b)")) == TaskPlan(steps=(acts("(a)"), acts("(b)")))


# -- agreement with the bundled GraphPlan's own version -------------------------------------------------

CASES = [
    ("two-rooms", None),
    ("gripper", "prob01.pddl"),
    ("blocks", "probBLOCKS-4-0.pddl"),
    ("logistics", "probLOGISTICS-4-0.pddl"),
    ("doors", "problem.pddl"),
]


def _scenario(folder: str, problem: str | None) -> physplan.Scenario:
    if problem is None:
        return physplan.load_scenario(folder)
    return physplan.load_scenario(FIXTURES / folder / problem)


@pytest.mark.parametrize(("folder", "problem"), CASES)
def test_graphplans_classes_are_the_references_own(folder: str, problem: str | None) -> None:
    scenario = _scenario(folder, problem)
    traces = PlanTraces(scenario.domain, scenario.problem)
    plans = physplan.plan_all(scenario).plans
    assert plans
    for plan in plans:
        assert traces.perfectly_justified(plan.actions), str(plan)
        assert traces.trace_class(plan.actions) == plan
    assert traces.classes(plans) == sorted(plans, key=TaskPlan.sort_key) == list(plans)


@pytest.mark.parametrize(("folder", "problem"), CASES)
def test_dependence_and_justification_agree_with_graphplans_bitsets(folder: str, problem: str | None) -> None:
    from physplan_graphplan.grounding import ground
    from physplan_graphplan.traces import Traces, depends

    scenario = _scenario(folder, problem)
    task = ground(scenario.domain, scenario.problem)
    theirs = Traces(task)
    ours = PlanTraces(scenario.domain, scenario.problem)
    rng = random.Random(13)
    ops = task.ops
    for _ in range(400):
        a, b = rng.choice(ops), rng.choice(ops)
        assert ours.depends(a.action, b.action) == depends(a, b), (a.text, b.text)
    index = {op.action: i for i, op in enumerate(ops)}
    for plan in physplan.plan_all(scenario).plans[:6]:
        actions = list(plan.actions)
        variants = [actions]
        for _ in range(4):  # pad the plan with applicable actions: a plan still, rarely justified
            padded = list(actions)
            position = rng.randrange(len(padded) + 1)
            state = ours.run(padded[:position])
            assert state is not None
            extra = [op.action for op in ops if ours.ground(op.action).applicable(state)]
            padded.insert(position, rng.choice(extra))
            if ours.is_plan(padded):
                variants.append(padded)
        for variant in variants:
            sequence = [index[a] for a in variant]
            assert ours.perfectly_justified(variant) == theirs.perfectly_justified(sequence)
            expected = tuple(tuple(ops[i].action for i in step) for step in theirs.foata(sequence))
            assert ours.foata(variant) == expected
