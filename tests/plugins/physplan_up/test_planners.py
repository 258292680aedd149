"""UP engines as physplan task planners (``up:NAME``): their plans pass physplan's justification and
trace-class filter, so up:symk finds exactly the bundled GraphPlan's classes."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import physplan
import pytest
from click.testing import Result
from physplan.errors import CapabilityError, PlanningError
from physplan.models import PlanLimits, PlanStatus
from unified_planning.engines import PlanGenerationResultStatus as Status

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"


def test_every_installed_engine_is_offered_with_the_capabilities_ups_classes_declare() -> None:
    import physplan_up
    from physplan_up.capabilities import capabilities_of
    from physplan_up.planners import environment

    planners = physplan.get_plugin_manager().registry("planner")
    factory = environment().factory
    for spec in physplan_up.KNOWN_ENGINES:
        assert spec.name in factory.engines, f"{spec.package} is in the test extra, so {spec.name} must be there"
        component = planners.get(f"up:{spec.name}")
        derived = capabilities_of(factory.engine(spec.name)) | ({"all-plans"} if spec.top_k else set())
        assert component.capabilities == derived, spec.name
        assert component.plugin == "up"


def test_up_symk_finds_the_bundled_planners_classes_on_two_rooms() -> None:
    scenario = physplan.load_scenario("two-rooms")
    ours = physplan.plan_all(scenario, "up:symk")
    bundled = physplan.plan_all(scenario)
    assert ours.plans == bundled.plans
    assert ours.horizon == 5
    assert ours.status is PlanStatus.SOLVED
    assert ours.planner == "up:symk"


def test_up_symk_finds_the_24_classes_of_gripper_prob01() -> None:
    scenario = physplan.load_scenario(FIXTURES / "gripper" / "prob01.pddl")
    ours = physplan.plan_all(scenario, "up:symk")
    assert ours.horizon == 11  # the shortest plan's length: a level is one action for a sequential planner
    assert ours.plans == physplan.plan_all(scenario).plans
    assert len(ours.plans) == 24


def test_a_given_horizon_bounds_the_plan_length() -> None:
    scenario = physplan.load_scenario("two-rooms")
    assert [len(p.actions) for p in physplan.plan_all(scenario, "up:symk", horizon=4).plans] == [3]
    assert physplan.plan_all(scenario, "up:symk", horizon=2).status is PlanStatus.UNSOLVABLE
    assert len(physplan.plan_all(scenario, "up:symk", max_plans=1).plans) == 1


@pytest.mark.parametrize("engine", ["up:fast-downward", "up:fast-downward-opt", "up:symk", "up:symk-opt"])
def test_one_plan_engines_give_a_justified_class(engine: str) -> None:
    scenario = physplan.load_scenario("two-rooms")
    found = physplan.plan_all(scenario, engine, mode="shortest")
    assert [str(p) for p in found.plans] == [
        "(move robot m_c p3) (push robot box_c m_c corridor2 p5 p3) (move robot goal p5)"
    ]
    assert found.horizon == 3


def test_one_plan_engines_refuse_all_plans() -> None:
    scenario = physplan.load_scenario("two-rooms")
    with pytest.raises(CapabilityError, match="does not support all-plans"):
        physplan.plan_all(scenario, "up:fast-downward")
    stream = (
        physplan.component("planner", "up:fast-downward")
        .create()
        .plans(scenario.domain, scenario.problem, PlanLimits())
    )
    with pytest.raises(CapabilityError, match="cannot enumerate all plans"):
        list(stream)
    with pytest.raises(PlanningError, match="unknown mode 'best'"):
        physplan.component("planner", "up:symk").create().plans(
            scenario.domain, scenario.problem, PlanLimits(mode="best")
        )


def test_pyperplan_is_refused_where_it_cannot_read_the_goal() -> None:
    scenario = physplan.load_scenario("two-rooms")
    with pytest.raises(CapabilityError, match="does not support disjunctive-goals"):
        physplan.plan_all(scenario, "up:pyperplan", mode="shortest")
    gripper = physplan.load_scenario(FIXTURES / "gripper" / "prob01.pddl")
    (plan,) = physplan.plan_all(gripper, "up:pyperplan-opt", mode="shortest").plans
    assert len(plan.actions) == 11


def test_an_unsolvable_problem_gives_no_plan() -> None:
    scenario = physplan.load_scenario(FIXTURES / "pigeons" / "problem.pddl")
    found = physplan.plan_all(scenario, "up:symk")
    assert found.status is PlanStatus.UNSOLVABLE
    assert found.plans == ()
    assert found.horizon is None


def test_physplan_run_with_up_symk_chooses_the_bundled_planners_plan() -> None:
    bundled = physplan.run("two-rooms", seed=1, budget=20000)
    ours = physplan.run("two-rooms", planner="up:symk", seed=1, budget=20000)
    assert ours.ranking == bundled.ranking
    assert ours.ranking.best == 2  # plan A, as in the paper
    assert dict(ours.components)["planner"].name == "up:symk"
    # everything but the planner's name and the timings is the same report
    mine, theirs = ours.reproducible_dict(), bundled.reproducible_dict()
    for report in (mine, theirs):
        del report["components"]["planner"], report["options"]["planner"]
        del report["search"]["horizon"]  # each planner's own note on what its horizon covers
    assert mine == theirs


def test_the_cli_plans_with_up_symk(physplan_cli: Callable[..., Result]) -> None:
    result = physplan_cli("plans", "two-rooms", "--planner", "up:symk", "--json")
    assert result.exit_code == 0, result.output
    assert [len(p["actions"]) for p in json.loads(result.stdout)["plans"]] == [3, 5]


def test_without_unified_planning_the_plugin_loads_and_registers_nothing() -> None:
    code = (
        "import sys, json; sys.modules['unified_planning'] = None\n"  # as if it were not installed
        "from physplan.plugin.manager import PluginManager\n"
        "info = {i.name: i.as_dict() for i in PluginManager().plugins()}['up']\n"
        "print(json.dumps(info))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    info = json.loads(out.stdout)
    assert info["components"] == {}
    assert info["errors"] == []
    assert info["hooks"] == ["physplan_register_task_planners"]


def test_an_anytime_engine_that_fails_in_its_thread_is_one_error_not_a_hang() -> None:
    # UP runs a PDDL anytime engine in a thread; when building its command raises there (here: the
    # command builder is made to raise, as a missing binary would), UP alone waits forever on its queue.
    import threading

    from physplan_up.convert import to_up
    from physplan_up.planners import _report_failures, environment, quiet_credits

    scenario = physplan.load_scenario("two-rooms")
    up_problem, _ = to_up(scenario.domain, scenario.problem, environment())
    found: list[object] = []

    def broken(*args: object, **kwargs: object) -> None:
        raise OSError("the engine's binary is missing")

    def solve() -> None:
        factory = environment().factory
        with quiet_credits(), factory.AnytimePlanner(name="symk", params={"number_of_plans": None}) as planner:
            _report_failures(planner)
            planner._get_anytime_cmd = broken
            found.extend(planner.get_solutions(up_problem))

    worker = threading.Thread(target=solve, daemon=True)
    worker.start()
    worker.join(120)  # a hang detector, not a time limit: the failure comes back at once
    assert not worker.is_alive(), "get_solutions hung on the engine's failure"
    assert [getattr(r, "status", None) for r in found] == [Status.INTERNAL_ERROR]
    assert "the engine's binary is missing" in found[0].log_messages[0].message  # type: ignore[attr-defined]


@pytest.mark.parametrize("engine", ["symk", "fast-downward"])
def test_fast_downward_engines_keep_their_task_file_in_the_run_s_own_folder(engine: str, tmp_path: Path) -> None:
    # Fast Downward's driver writes output.sas in the working directory unless told otherwise: two runs at
    # once in one folder would read each other's task.
    from physplan_up.planners import _private_files, environment, quiet_credits

    factory = environment().factory
    with quiet_credits(), factory.OneshotPlanner(name=engine) as planner:
        _private_files(planner)
        cmd = planner._get_cmd("domain.pddl", "problem.pddl", str(tmp_path / "plan.txt"))
    assert cmd[cmd.index("--sas-file") + 1] == str(tmp_path / "output.sas")
