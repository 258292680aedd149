"""physplan-graphplan as a Unified Planning engine: UP's own factory, validator and errors judge it."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan.knowledge.pddl_export import domain_text, problem_text
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.engines import ValidationResultStatus
from unified_planning.exceptions import UPUnsupportedProblemTypeError, UPUsageError
from unified_planning.plans import PartialOrderPlan, SequentialPlan

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"

IPC = [
    ("gripper", "prob01.pddl", 11),
    ("blocks", "probBLOCKS-4-0.pddl", 6),
    ("depot", "p01.pddl", 12),
    ("miconic", "s1-0.pddl", 4),
    ("satellite", "p01-pfile1.pddl", 9),
    ("rovers", "p01.pddl", 10),
    ("driverlog", "p01.pddl", 8),
]
"""(folder, problem, length of classic GraphPlan's plan): small IPC instances UP's reader reads."""


def ipc(read_up: Callable[..., Any], folder: str, problem: str) -> Any:
    return read_up(FIXTURES / folder / "domain.pddl", FIXTURES / folder / problem)


def two_rooms(read_up: Callable[..., Any]) -> Any:
    scenario = physplan.load_scenario("two-rooms")
    return read_up(domain_text(scenario.domain, scenario.problem), problem_text(scenario.problem, scenario.domain))


def valid(env: Any, problem: Any, plan: Any) -> bool:
    with env.factory.PlanValidator(name="sequential_plan_validator") as validator:
        return bool(validator.validate(problem, plan).status == ValidationResultStatus.VALID)


def test_register_is_idempotent_and_names_the_engine(up_env: Any) -> None:
    import physplan_up

    before = list(up_env.factory.engines)
    assert physplan_up.register(up_env) == "physplan-graphplan"
    assert list(up_env.factory.engines) == before
    engine = up_env.factory.engine("physplan-graphplan")
    assert engine.is_oneshot_planner()
    assert engine.is_anytime_planner()


@pytest.mark.parametrize(("folder", "problem", "length"), IPC)
def test_oneshot_plans_are_valid_for_ups_validator(
    up_env: Any, read_up: Callable[..., Any], folder: str, problem: str, length: int
) -> None:
    up_problem = ipc(read_up, folder, problem)
    with up_env.factory.OneshotPlanner(name="physplan-graphplan") as planner:
        result = planner.solve(up_problem)
    assert result.status == Status.SOLVED_SATISFICING
    assert isinstance(result.plan, SequentialPlan)
    assert len(result.plan.actions) == length
    assert valid(up_env, up_problem, result.plan)


def test_anytime_gives_every_class_of_gripper_prob01_as_partial_orders(
    up_env: Any, read_up: Callable[..., Any]
) -> None:
    """24 classes whose 384 linearisations are the 384 optimal plans, each valid for UP."""
    up_problem = ipc(read_up, "gripper", "prob01.pddl")
    with up_env.factory.AnytimePlanner(name="physplan-graphplan") as planner:
        results = list(planner.get_solutions(up_problem))
    assert len(results) == 24
    assert [r.status for r in results] == [Status.INTERMEDIATE] * 23 + [Status.SOLVED_SATISFICING]
    sequences = set()
    for result in results:
        assert isinstance(result.plan, PartialOrderPlan)
        for plan in result.plan.all_sequential_plans():
            assert len(plan.actions) == 11
            assert valid(up_env, up_problem, plan)
            sequences.add(tuple(str(a) for a in plan.actions))
    assert len(sequences) == 384


def test_anytime_two_rooms_gives_plans_b_then_a(up_env: Any, read_up: Callable[..., Any]) -> None:
    up_problem = two_rooms(read_up)
    with up_env.factory.AnytimePlanner(name="physplan-graphplan") as planner:
        results = list(planner.get_solutions(up_problem))
    plans = [r.plan.convert_to(SequentialPlan(()).kind, up_problem) for r in results]
    assert [[str(a) for a in p.actions] for p in plans] == [
        ["move(robot, m_c, p3)", "push(robot, box_c, m_c, corridor2, p5, p3)", "move(robot, goal, p5)"],
        [
            "move(robot, m_a, p1)",
            "push(robot, box_a, m_a, m_b1, p2, p1)",
            "move(robot, m_b1, p2)",
            "push(robot, box_b, m_b1, corridor1, p4, p2)",
            "move(robot, goal, p4)",
        ],
    ]
    assert all(valid(up_env, up_problem, p) for p in plans)
    # a chain: each action depends on the one before it
    assert all(len(list(r.plan.get_neighbors(a))) <= 1 for r in results for a in r.plan.get_adjacency_list)


def test_parameters_reach_the_planner(up_env: Any, read_up: Callable[..., Any]) -> None:
    up_problem = two_rooms(read_up)
    with up_env.factory.AnytimePlanner(name="physplan-graphplan", params={"horizon": 3}) as planner:
        assert len(list(planner.get_solutions(up_problem))) == 1  # plan A needs 5 levels
    with up_env.factory.AnytimePlanner(name="physplan-graphplan", params={"max_plans": 1}) as planner:
        assert len(list(planner.get_solutions(up_problem))) == 1
    with up_env.factory.AnytimePlanner(name="physplan-graphplan", params={"horizon": 2}) as planner:
        (result,) = planner.get_solutions(up_problem)
    assert result.status == Status.UNSOLVABLE_PROVEN
    assert result.plan is None


def test_an_unsolvable_problem_is_proven_so(up_env: Any, read_up: Callable[..., Any]) -> None:
    up_problem = read_up(FIXTURES / "pigeons" / "domain.pddl", FIXTURES / "pigeons" / "problem.pddl")
    with up_env.factory.OneshotPlanner(name="physplan-graphplan") as planner:
        assert planner.solve(up_problem).status == Status.UNSOLVABLE_PROVEN


def test_negative_preconditions_are_supported(up_env: Any, read_up: Callable[..., Any]) -> None:
    up_problem = read_up(FIXTURES / "doors" / "domain.pddl", FIXTURES / "doors" / "problem.pddl")
    with up_env.factory.OneshotPlanner(name="physplan-graphplan") as planner:
        result = planner.solve(up_problem)
    assert result.status == Status.SOLVED_SATISFICING
    assert valid(up_env, up_problem, result.plan)


def test_problems_of_other_kinds_are_refused_by_ups_own_check(up_env: Any) -> None:
    from unified_planning.shortcuts import Fluent, InstantaneousAction, IntType, Problem

    counter = Fluent("counter", IntType(0, 10), environment=up_env)
    bump = InstantaneousAction("bump", _env=up_env)
    bump.add_increase_effect(counter, 1)
    problem = Problem("numeric", environment=up_env)
    problem.add_fluent(counter, default_initial_value=0)
    problem.add_action(bump)
    problem.add_goal(up_env.expression_manager.Equals(counter, 3))
    engine = up_env.factory.engine("physplan-graphplan")
    assert not engine.supports(problem.kind)
    with (
        engine() as planner,
        pytest.raises(UPUsageError, match="cannot establish whether physplan-graphplan can solve"),
    ):
        planner.solve(problem)
    # asked for by name, UP only warns; the engine then refuses with UP's unsupported-problem error
    with (
        up_env.factory.OneshotPlanner(name="physplan-graphplan") as planner,
        pytest.warns(UserWarning, match="cannot establish"),
        pytest.raises(UPUnsupportedProblemTypeError, match="fluent counter is not boolean"),
    ):
        planner.solve(problem)


def test_disjunctive_preconditions_are_refused_with_ups_unsupported_error(
    up_env: Any, read_up: Callable[..., Any]
) -> None:
    domain = textwrap.dedent("""
        (define (domain d) (:requirements :strips :disjunctive-preconditions)
          (:predicates (p) (q) (g))
          (:action a :parameters () :precondition (or (p) (q)) :effect (g)))
    """)
    problem = "(define (problem x) (:domain d) (:init (p)) (:goal (g)))"
    up_problem = read_up(domain, problem)
    with (
        up_env.factory.OneshotPlanner(name="physplan-graphplan") as planner,
        pytest.raises(UPUnsupportedProblemTypeError, match="action a: precondition"),
    ):
        planner.solve(up_problem)


def test_the_up_ini_route(tmp_path: Path) -> None:
    """UP reads an up.ini next to the running script: the documented configuration works as written."""
    (tmp_path / "up.ini").write_text(
        "[engine physplan-graphplan]\nmodule_name: physplan_up.engine\nclass_name: GraphplanEngine\n"
    )
    script = tmp_path / "solve.py"
    script.write_text(
        textwrap.dedent(f"""
            from unified_planning.io import PDDLReader
            from unified_planning.shortcuts import OneshotPlanner, get_environment

            get_environment().credits_stream = None
            problem = PDDLReader().parse_problem({str(FIXTURES / "gripper" / "domain.pddl")!r},
                                                 {str(FIXTURES / "gripper" / "prob01.pddl")!r})
            with OneshotPlanner(name="physplan-graphplan") as planner:
                print(len(planner.solve(problem).plan.actions))
        """)
    )
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=True, cwd=tmp_path)
    assert out.stdout.strip() == "11"
