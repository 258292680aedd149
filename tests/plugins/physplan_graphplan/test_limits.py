"""Bounded work: the stream is lazy, --max-plans stops the search, no recursion limit is reachable, counting.

Work is measured by the planner's own counters (heap entries taken by the walk,
DAG nodes), never by the clock, so these tests pass the same way on any machine.
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from physplan.models import Domain, PlanLimits, PlanStatus, Problem
from physplan_graphplan.planner import GraphplanPlanner
from physplan_pddl.reader import parse_domain, parse_problem
from physplan_pddl.source import PddlKnowledgeSource

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"
CHAIN = FIXTURES / "chain"


def chain(n: int) -> tuple[Domain, Problem]:
    """The chain domain with ``n`` spots to pass (2^n plans of ``n`` actions)."""
    domain = parse_domain((CHAIN / "domain.pddl").read_text(), "chain/domain.pddl")
    objects = " ".join(f"s{i}" for i in range(n + 1))
    nexts = " ".join(f"(next s{i} s{i + 1})" for i in range(n))
    text = f"(define (problem c) (:domain chain) (:objects {objects} - spot) (:init (at s0) {nexts}) (:goal (at s{n})))"
    return domain, parse_problem(text, "c.pddl", domain)


def chain_plan(choices: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(f"(push-{side} s{i} s{i + 1})" for i, side in enumerate(choices))


def test_max_plans_on_a_chain_of_20_stops_after_five_in_order() -> None:
    scenario = PddlKnowledgeSource().load_pair(CHAIN / "domain.pddl", CHAIN / "chain20.pddl")
    stream = GraphplanPlanner().plans(scenario.domain, scenario.problem, PlanLimits(max_plans=5))
    plans = [tuple(str(a) for a in plan.actions) for plan in stream]
    # the five smallest of 2^20 plans by their actions: binary counting from the last step
    left, right = "left", "right"
    assert plans == [
        chain_plan((left,) * 20),
        chain_plan((left,) * 19 + (right,)),
        chain_plan((left,) * 18 + (right, left)),
        chain_plan((left,) * 18 + (right, right)),
        chain_plan((left,) * 17 + (right, left, left)),
    ]
    solver = stream.solver  # type: ignore[attr-defined]
    # the DAG has two nodes per spot; the walk took a few entries per plan, not 2^20
    assert len(solver.search.nodes) < 100
    assert solver.search.walked < 500


@settings(max_examples=25, deadline=None, derandomize=True)
@given(n=st.integers(1, 7), limit=st.integers(1, 40))
def test_max_plans_gives_the_first_plans_of_the_full_list(n: int, limit: int) -> None:
    domain, problem = chain(n)
    everything = [p.steps for p in GraphplanPlanner().plans(domain, problem, PlanLimits())]
    assert len(everything) == 2**n
    assert everything == sorted(everything, key=lambda steps: tuple(str(a) for s in steps for a in s))
    first = [p.steps for p in GraphplanPlanner().plans(domain, problem, PlanLimits(max_plans=limit))]
    assert first == everything[:limit]


@pytest.mark.parametrize("horizon", [990, 1500])
def test_long_horizons_do_not_reach_the_recursion_limit(horizon: int) -> None:
    scenario = PddlKnowledgeSource().load(FIXTURES / "two-rooms" / "problem.pddl")
    stream = GraphplanPlanner().plans(scenario.domain, scenario.problem, PlanLimits(horizon=horizon))
    plans = list(stream)
    assert [len(p.actions) for p in plans] == [3, 5]  # the paper's plans B and A, nothing more
    assert stream.horizon == horizon  # type: ignore[attr-defined]


def test_no_recursion_depth_grows_with_the_plan() -> None:
    # a plan of 150 steps under a recursion limit of 60: grounding, graph, extraction, the
    # all-plans search, the walk, Foata form, perfect justification and counting are iterative
    code = f"""
import sys
sys.path.insert(0, {str(Path(__file__).parent)!r})
from test_limits import chain
from physplan.models import PlanLimits
from physplan_graphplan.planner import GraphplanPlanner
long = chain(150)
short = chain(9)
sys.setrecursionlimit(60)
plans = list(GraphplanPlanner().plans(*long, PlanLimits(max_plans=2)))
counted = GraphplanPlanner().count(*short, PlanLimits())
print(len(plans), len(plans[0].actions), plans[0].height, counted.classes)
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.split() == ["2", "150", "150", "512"]


def test_count_gives_classes_and_linearisations() -> None:
    scenario = PddlKnowledgeSource().load(FIXTURES / "gripper" / "prob01.pddl")
    counted = GraphplanPlanner().count(scenario.domain, scenario.problem, PlanLimits())
    assert (counted.horizon, counted.status, counted.classes, counted.linearisations) == (
        7,
        PlanStatus.SOLVED,
        24,
        384,
    )
    domain, problem = chain(6)
    counted = GraphplanPlanner().count(domain, problem, PlanLimits())
    assert (counted.classes, counted.linearisations) == (64, 64)


def test_count_of_an_unsolvable_problem_is_zero() -> None:
    scenario = PddlKnowledgeSource().load(FIXTURES / "pigeons" / "problem.pddl")
    counted = GraphplanPlanner().count(scenario.domain, scenario.problem, PlanLimits())
    assert (counted.status, counted.classes, counted.linearisations) == (PlanStatus.UNSOLVABLE, 0, 0)


@pytest.mark.parametrize("folder", ["gripper", "two-rooms", "doors"])
def test_count_agrees_with_the_stream(folder: str) -> None:
    problem = "prob01.pddl" if folder == "gripper" else "problem.pddl"
    scenario = PddlKnowledgeSource().load(FIXTURES / folder / problem)
    for extra in (0, 1):
        limits = PlanLimits(extra_levels=extra)
        plans = list(GraphplanPlanner().plans(scenario.domain, scenario.problem, limits))
        counted = GraphplanPlanner().count(scenario.domain, scenario.problem, limits)
        assert counted.classes == len(plans)


def test_count_weights_symmetric_classes_exactly() -> None:
    # gripper prob02 (6 balls): 720 = 6! classes, a single orbit under the ball and gripper symmetries
    gripper = Path(__file__).parents[2] / "fixtures" / "pddl" / "gripper"
    domain = parse_domain((gripper / "domain.pddl").read_text(), "gripper/domain.pddl")
    balls = " ".join(f"ball{i}" for i in range(1, 7))
    text = (
        f"(define (problem g) (:domain gripper-strips) (:objects rooma roomb {balls} left right)"
        "(:init (room rooma) (room roomb) (at-robby rooma) (free left) (free right) (gripper left) (gripper right)"
        + "".join(f" (ball ball{i}) (at ball{i} rooma)" for i in range(1, 7))
        + ") (:goal (and"
        + "".join(f" (at ball{i} roomb)" for i in range(1, 7))
        + ")))"
    )
    problem = parse_problem(text, "g.pddl", domain)
    counted = GraphplanPlanner().count(domain, problem, PlanLimits())
    plans = list(GraphplanPlanner().plans(domain, problem, PlanLimits()))
    assert counted.classes == len(plans) == 720
    assert counted.linearisations == 720 * 64  # each class: 2 orders per pair of picks and of drops


def test_plans_imports_no_physics_plotting_or_rdf() -> None:
    domain, problem = FIXTURES / "gripper" / "domain.pddl", FIXTURES / "gripper" / "prob01.pddl"
    code = (
        "import sys\n"
        "from physplan.cli import cli\n"
        f"sys.argv = ['physplan', 'plans', {str(domain)!r}, {str(problem)!r}]\n"
        "try:\n"
        "    cli.main(prog_name='physplan', standalone_mode=False)\n"
        "except SystemExit:\n"
        "    pass\n"
        "heavy = ['pymunk', 'pybullet', 'ompl', 'matplotlib', 'rdflib', 'pyshacl']\n"
        "print(' '.join(m for m in heavy if m in sys.modules) or 'none')\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "24 plans" in result.stdout
    assert result.stdout.strip().splitlines()[-1] == "none"


def test_the_chain_fixture_has_the_documented_number_of_plans() -> None:
    domain, problem = chain(3)
    plans = [tuple(str(a) for a in p.actions) for p in GraphplanPlanner().plans(domain, problem, PlanLimits())]
    assert plans == [chain_plan(c) for c in itertools.product(("left", "right"), repeat=3)]
