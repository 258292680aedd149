"""The all-plans GraphPlan on the paper's world and on IPC problems.

Plans are checked with a simulator written here from the models alone (no
grounding or planning graph), so a planner bug cannot hide behind itself.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from functools import cache
from pathlib import Path

import physplan
import pytest
from physplan.errors import PlanningError
from physplan.models import Domain, GroundAction, PlanLimits, PlanStatus, Problem, TaskPlan
from physplan_graphplan.planner import GraphplanPlanner
from physplan_pddl.source import PddlKnowledgeSource

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"

PLAN_A = (
    "(move robot m_a p1)",
    "(push robot box_a m_a m_b1 p2 p1)",
    "(move robot m_b1 p2)",
    "(push robot box_b m_b1 corridor1 p4 p2)",
    "(move robot goal p4)",
)
PLAN_B = ("(move robot m_c p3)", "(push robot box_c m_c corridor2 p5 p3)", "(move robot goal p5)")

Atom = tuple[str, tuple[str, ...]]


def load(folder: str, problem: str = "problem.pddl") -> tuple[Domain, Problem]:
    scenario = PddlKnowledgeSource().load(FIXTURES / folder / problem)
    return scenario.domain, scenario.problem


def run(domain: Domain, problem: Problem, **limits: object) -> tuple[list[TaskPlan], object]:
    stream = GraphplanPlanner().plans(domain, problem, PlanLimits(**limits))  # type: ignore[arg-type]
    return list(stream), stream


# -- an independent simulator --------------------------------------------------------------


def effects(domain: Domain, action: GroundAction) -> tuple[set[Atom], set[Atom], set[Atom], set[Atom]]:
    """(pre, negative pre, add, delete) of a ground action, from its schema."""
    schema = domain.action(action.name)
    binding = action.binding(schema)

    def ground(atoms: Iterable[physplan.Atom]) -> set[Atom]:
        return {(a.predicate, tuple(binding.get(x, x) for x in a.args)) for a in atoms}

    return (
        ground(schema.preconditions),
        ground(schema.negative_preconditions),
        ground(schema.add),
        ground(schema.delete),
    )


def simulate(domain: Domain, problem: Problem, actions: Sequence[GroundAction]) -> frozenset[Atom] | None:
    """The final state, or None if some action is not applicable."""
    state = {(a.predicate, a.args) for a in problem.init}
    for action in actions:
        pre, neg, add, delete = effects(domain, action)
        if not pre <= state or neg & state:
            return None
        state = (state - delete) | add
    return frozenset(state)


def reaches(problem: Problem, state: frozenset[Atom]) -> int | None:
    for i, alternative in enumerate(problem.goal):
        if all((a.predicate, a.args) in state for a in alternative):
            return i
    return None


def assert_valid(domain: Domain, problem: Problem, plan: TaskPlan) -> None:
    state = simulate(domain, problem, plan.actions)
    assert state is not None, f"not applicable: {plan}"
    assert reaches(problem, state) == plan.goal, f"does not reach goal {plan.goal}: {plan}"
    for step in plan.steps:
        assert list(step) == sorted(step, key=str)


def linearisations(domain: Domain, plan: TaskPlan) -> int:
    """Linear extensions of the plan's dependence order (the relation of traces.py), by counting over ideals."""
    actions = plan.actions
    sets = [effects(domain, a) for a in actions]

    def dependent(i: int, j: int) -> bool:
        if actions[i] == actions[j]:
            return True
        (pi, ni, ai, di), (pj, nj, aj, dj) = sets[i], sets[j]
        return bool((ai | di) & (pj | nj) or (aj | dj) & (pi | ni) or di & aj or dj & ai)

    n = len(actions)
    before = [sum(1 << i for i in range(j) if dependent(i, j)) for j in range(n)]

    @cache
    def count(done: int) -> int:
        if done == (1 << n) - 1:
            return 1
        return sum(count(done | 1 << j) for j in range(n) if not done >> j & 1 and before[j] & ~done == 0)

    return count(0)


# -- the paper's world ---------------------------------------------------------------------------


def test_two_rooms_default_horizon_gives_plans_b_then_a() -> None:
    plans, stream = run(*load("two-rooms"))
    assert [tuple(str(a) for a in p.actions) for p in plans] == [PLAN_B, PLAN_A]
    assert [p.goal for p in plans] == [1, 0]
    assert [p.height for p in plans] == [3, 5]
    assert stream.horizon == 5  # type: ignore[attr-defined]
    assert stream.status == PlanStatus.SOLVED  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("horizon", "expected"), [(3, [PLAN_B]), (4, [PLAN_B]), (5, [PLAN_B, PLAN_A]), (8, [PLAN_B, PLAN_A])]
)
def test_two_rooms_explicit_horizon(horizon: int, expected: list[tuple[str, ...]]) -> None:
    plans, stream = run(*load("two-rooms"), horizon=horizon)
    assert [tuple(str(a) for a in p.actions) for p in plans] == expected
    assert stream.horizon == horizon  # type: ignore[attr-defined]


def test_two_rooms_too_short_horizon_is_unsolvable_not_an_error() -> None:
    plans, stream = run(*load("two-rooms"), horizon=2)
    assert plans == []
    assert stream.status == PlanStatus.UNSOLVABLE  # type: ignore[attr-defined]


def test_extra_levels_add_to_the_paper_rule() -> None:
    plans, stream = run(*load("two-rooms"), extra_levels=2)
    assert stream.horizon == 7  # type: ignore[attr-defined]
    assert [tuple(str(a) for a in p.actions) for p in plans] == [PLAN_B, PLAN_A]


def test_max_plans_stops_early_and_shortest_is_classic() -> None:
    plans, _ = run(*load("two-rooms"), max_plans=1)
    assert [tuple(str(a) for a in p.actions) for p in plans] == [PLAN_B]
    plans, stream = run(*load("two-rooms"), mode="shortest")
    assert len(plans) == 1
    assert stream.horizon == 3  # type: ignore[attr-defined]
    assert tuple(str(a) for a in plans[0].actions) == PLAN_B


def test_the_stream_is_lazy() -> None:
    domain, problem = load("two-rooms")
    stream = GraphplanPlanner().plans(domain, problem, PlanLimits())
    assert stream.horizon is None  # nothing computed yet
    iterator = iter(stream)
    first = next(iterator)
    assert tuple(str(a) for a in first.actions) == PLAN_B
    assert stream.horizon == 5
    assert stream.status == PlanStatus.SOLVED


def test_unknown_mode_is_a_planning_error() -> None:
    with pytest.raises(PlanningError, match="unknown mode"):
        GraphplanPlanner().plans(*load("two-rooms"), PlanLimits(mode="best"))


def test_registered_with_its_capabilities() -> None:
    component = physplan.component("planner", "graphplan")
    for capability in ("typing", "negative-preconditions", "disjunctive-goals", "all-plans", "graph"):
        assert capability in component.capabilities
    scenario = PddlKnowledgeSource().load(FIXTURES / "two-rooms" / "problem.pddl")
    found = physplan.plan_all(scenario, horizon=3)
    assert [str(p) for p in found.plans] == [" ".join(PLAN_B)]
    assert found.planner == "graphplan"


# -- unsolvable, negative preconditions, trivial -------------------------------------------------


def test_unsolvable_without_mutexes_ends_through_nogoods() -> None:
    # no two goals are mutex: only the memoised nogoods can prove it
    plans, stream = run(*load("pigeons"))
    assert plans == []
    assert stream.status == PlanStatus.UNSOLVABLE  # type: ignore[attr-defined]
    plans, _ = run(*load("pigeons"), horizon=6)
    assert plans == []


def test_unreachable_goal_atom_is_unsolvable() -> None:
    domain, problem = load("two-rooms")
    problem = problem.model_copy(update={"goal": ((physplan.Atom(predicate="at", args=("robot", "goal", "p1")),),)})
    plans, stream = run(domain, problem)
    assert plans == []
    assert stream.status == PlanStatus.UNSOLVABLE  # type: ignore[attr-defined]


def test_negative_preconditions_and_zero_ary_predicates() -> None:
    domain, problem = load("doors")
    plans, _ = run(domain, problem)
    assert [[[str(a) for a in s] for s in p.steps] for p in plans] == [
        [["(disarm)", "(take-key)"], ["(unlock d1)"], ["(open d1)"]]
    ]
    for plan in plans:
        assert_valid(domain, problem, plan)


def test_goal_true_initially_gives_the_empty_plan() -> None:
    domain, problem = load("two-rooms")
    problem = problem.model_copy(update={"goal": ((physplan.Atom(predicate="in", args=("box_a", "m_b1")),),)})
    plans, stream = run(domain, problem)
    assert [p.actions for p in plans] == [()]
    assert stream.horizon == 0  # type: ignore[attr-defined]


# -- IPC problems -----------------------------------------------------------------------------------


def optimal_plan_count(domain: Domain, problem: Problem) -> tuple[int, int]:
    """(length, number) of the shortest sequential plans, by breadth-first search over brute-force groundings."""
    objects = [o.name for o in (*domain.constants, *problem.objects)]
    actions = [
        GroundAction(name=s.name, args=args)
        for s in domain.actions
        for args in itertools.product(objects, repeat=len(s.parameters))
    ]
    compiled = [(a, *effects(domain, a)) for a in actions]
    start = frozenset((a.predicate, a.args) for a in problem.init)
    ways = {start: 1}
    frontier = [start]
    depth = 0
    while frontier:
        done = [s for s in frontier if reaches(problem, s) is not None]
        if done:
            return depth, sum(ways[s] for s in done)
        counts: dict[frozenset[Atom], int] = {}
        for state in frontier:
            for _, pre, neg, add, delete in compiled:
                if pre <= state and not neg & state:
                    after = frozenset((state - delete) | add)
                    if after not in ways:
                        counts[after] = counts.get(after, 0) + ways[state]
        ways.update(counts)
        frontier = list(counts)
        depth += 1
    return -1, 0


def test_gripper_prob01_has_24_classes_whose_384_linearisations_are_the_optimal_plans() -> None:
    domain, problem = load("gripper", "prob01.pddl")
    plans, stream = run(domain, problem, horizon=7)
    assert len(plans) == 24
    assert len({p.steps for p in plans}) == 24
    for plan in plans:
        assert_valid(domain, problem, plan)
    assert sum(linearisations(domain, p) for p in plans) == 384
    assert optimal_plan_count(domain, problem) == (11, 384)
    # the default horizon is 7 too
    plans_default, stream = run(domain, problem)
    assert stream.horizon == 7  # type: ignore[attr-defined]
    assert [p.steps for p in plans_default] == [p.steps for p in plans]


def test_plans_are_listed_by_length_then_actions() -> None:
    plans, _ = run(*load("gripper", "prob01.pddl"))
    keys = [p.sort_key() for p in plans]
    assert keys == sorted(keys)


@pytest.mark.parametrize(
    ("folder", "problem", "horizon"),
    [
        ("blocks", "probBLOCKS-4-0.pddl", 6),
        ("blocks", "probBLOCKS-6-0.pddl", 12),
        ("logistics", "probLOGISTICS-4-0.pddl", 9),
        ("depot", "p01.pddl", 5),
    ],
)
def test_ipc_problems_parse_and_solve_with_valid_plans(folder: str, problem: str, horizon: int) -> None:
    domain, parsed = load(folder, problem)
    for extra in (0, 1):
        plans, stream = run(domain, parsed, extra_levels=extra)
        assert stream.horizon == horizon + extra  # type: ignore[attr-defined]
        assert plans
        assert len({p.steps for p in plans}) == len(plans)
        for plan in plans:
            assert_valid(domain, parsed, plan)
            assert plan.height <= horizon + extra


def test_shortest_mode_on_ipc() -> None:
    domain, problem = load("logistics", "probLOGISTICS-4-0.pddl")
    plans, stream = run(domain, problem, mode="shortest")
    assert len(plans) == 1
    assert stream.horizon == 9  # type: ignore[attr-defined]
    assert_valid(domain, problem, plans[0])


def test_owl_two_rooms_bundled_scenario() -> None:
    scenario = physplan.load_scenario("two-rooms")
    found = physplan.plan_all(scenario)
    assert [tuple(str(a) for a in p.actions) for p in found.plans] == [PLAN_B, PLAN_A]
    assert found.horizon == 5
    found = physplan.plan_all(scenario, horizon=3)
    assert [tuple(str(a) for a in p.actions) for p in found.plans] == [PLAN_B]


def test_planning_is_deterministic() -> None:
    domain, problem = load("gripper", "prob01.pddl")
    first, _ = run(domain, problem, extra_levels=1)
    again, _ = run(domain, problem, extra_levels=1)
    assert first == again


def test_objects_under_an_undeclared_parent_type_are_objects_as_in_the_reference() -> None:
    """A type whose parent is never declared (possible in a Domain built in code) is still below ``object``."""
    from physplan.models import ActionSchema, Atom, Parameter, Predicate, TypeDeclaration, TypedObject
    from physplan.planning.traces import PlanTraces

    touch = ActionSchema(
        name="touch",
        parameters=(Parameter(name="?o", type="object"),),
        preconditions=(Atom(predicate="free", args=("?o",)),),
        add=(Atom(predicate="touched", args=("?o",)),),
    )
    domain = Domain(
        name="d",
        types=(TypeDeclaration(name="drone", parent="aircraft"), TypeDeclaration(name="box")),
        predicates=(Predicate(name="free", types=("object",)), Predicate(name="touched", types=("object",))),
        actions=(touch,),
    )
    problem = Problem(
        name="p",
        domain="d",
        objects=(TypedObject(name="d1", type="drone"), TypedObject(name="b1", type="box")),
        init=(Atom(predicate="free", args=("d1",)), Atom(predicate="free", args=("b1",))),
        goal=((Atom(predicate="touched", args=("d1",)),),),
    )
    plans = list(GraphplanPlanner().plans(domain, problem, PlanLimits()))
    assert [[str(a) for a in p.actions] for p in plans] == [["(touch d1)"]]
    reference = PlanTraces(domain, problem)
    assert reference.is_plan(plans[0].actions)
    assert reference.perfectly_justified(plans[0].actions)
