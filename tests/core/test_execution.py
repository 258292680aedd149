"""Executing task plans action by action (physplan.physics.playout) with the bundled components."""

from __future__ import annotations

import json

import physplan
import pytest
from physplan.actions.requests import motion_request, resolve_roles
from physplan.errors import DomainError, PlanningError
from physplan.models import ActionOutcome, ActionStatus, GroundAction, MotionRequest, Scenario
from physplan.physics.playout import ProgressEvent, action_seed, execute_plan, with_terms
from physplan.pipeline.execute import execute_task_plan
from physplan.plugin.protocols import Propagator

PLAN_A = (
    "(move robot m_a p1)",
    "(push robot box_a m_a m_b1 p2 p1)",
    "(move robot m_b1 p2)",
    "(push robot box_b m_b1 corridor1 p4 p2)",
    "(move robot goal p4)",
)
PLAN_B = ("(move robot m_c p3)", "(push robot box_c m_c corridor2 p5 p3)", "(move robot goal p5)")


def _actions(texts: tuple[str, ...]) -> list[GroundAction]:
    return [GroundAction.parse(t) for t in texts]


@pytest.fixture(scope="module")
def two_rooms() -> Scenario:
    return physplan.load_scenario("two-rooms")


@pytest.fixture(scope="module")
def too_heavy() -> Scenario:
    return physplan.load_scenario("too-heavy")


def _pymunk() -> Propagator:
    propagator: Propagator = physplan.component("propagator", "pymunk").create()
    return propagator


def test_roles_resolve_from_the_schema(two_rooms: Scenario) -> None:
    kind, roles = resolve_roles(two_rooms, GroundAction.parse("(push robot box_b m_b1 corridor1 p4 p2)"))
    assert kind == "push"
    assert dict(roles) == {
        "robot": "robot",
        "object": "box_b",
        "from": "m_b1",
        "critical": "corridor1",
        "opens": "p4",
        "path": "p2",
    }
    kind, roles = resolve_roles(two_rooms, GroundAction.parse("(move robot goal p4)"))
    assert kind == "move"
    assert dict(roles) == {"robot": "robot", "target": "goal", "path": "p4"}


def test_motion_request_carries_state_and_settings(two_rooms: Scenario) -> None:
    world = two_rooms.world
    assert world is not None
    request = motion_request(two_rooms, GroundAction.parse("(move robot m_a p1)"), None, seed=7, budget=123)
    assert request.state == world.initial_state()
    assert (request.seed, request.budget) == (7, 123)
    assert request.role("target") == "m_a"
    defaults = MotionRequest.model_fields
    kept = motion_request(two_rooms, GroundAction.parse("(move robot m_a p1)"), None, budget=None, step_size=None)
    assert kept.budget == defaults["budget"].default
    assert kept.step_size == defaults["step_size"].default


def test_bad_actions_are_domain_errors(two_rooms: Scenario) -> None:
    with pytest.raises(DomainError, match="fly"):
        motion_request(two_rooms, GroundAction.parse("(fly robot goal)"))
    with pytest.raises(DomainError, match="arguments"):
        motion_request(two_rooms, GroundAction.parse("(move robot goal)"))
    with pytest.raises(PlanningError, match="values"):
        motion_request(two_rooms, GroundAction.parse("(move robot goal p4)"), (0.0, 1.0))


def test_a_scenario_without_world_cannot_be_executed(two_rooms: Scenario) -> None:
    task_only = two_rooms.model_copy(update={"world": None})
    with pytest.raises(PlanningError, match="no world"):
        execute_plan(task_only, _actions(PLAN_B), physics="pymunk", motion="kpiece1")


def test_a_failed_push_skips_the_rest_of_the_plan(too_heavy: Scenario) -> None:
    seen: list[tuple[int | None, ActionStatus]] = []

    def note(event: ProgressEvent) -> None:
        if event.finished is not None:
            seen.append((event.position, event.finished.status))

    outcomes = execute_plan(
        too_heavy, _actions(PLAN_B), physics="pymunk", motion="kpiece1", seed=1, budget=20000, progress=note
    )
    assert [o.status for o in outcomes] == [ActionStatus.SOLVED, ActionStatus.TOO_HEAVY, ActionStatus.SKIPPED]
    assert seen == [(i, o.status) for i, o in enumerate(outcomes)]
    skipped = outcomes[2]
    assert skipped.propagations == 0
    assert skipped.trajectory.states == ()
    assert skipped.end_state == outcomes[0].end_state  # the last state reached
    assert "too-heavy" in skipped.message
    assert outcomes[1].propagations == 0


def test_end_states_carry_over_and_prefixes_repeat(two_rooms: Scenario) -> None:
    prefix = execute_plan(two_rooms, _actions(PLAN_A[:2]), physics="pymunk", motion="kpiece1", seed=3, budget=20000)
    assert [o.status for o in prefix] == [ActionStatus.SOLVED, ActionStatus.SOLVED]
    assert prefix[1].trajectory.states[0] == prefix[0].end_state
    longer = execute_plan(two_rooms, _actions(PLAN_A[:3]), physics="pymunk", motion="kpiece1", seed=3, budget=20000)

    def plain(o: ActionOutcome) -> dict[str, object]:
        return o.model_dump(exclude={"planning_time", "physics_time"})

    assert [plain(o) for o in longer[:2]] == [plain(o) for o in prefix]
    # the seed of each action depends on the run seed and its position only
    request = motion_request(two_rooms, _actions(PLAN_A)[0], None, seed=action_seed(3, 0), budget=20000)
    propagator = _pymunk()
    propagator.reset(request.world)
    propagator.set_state(request.state)
    kind = physplan.component("action", str(request.kind)).create()
    problem = kind.problem(request)
    alone = with_terms(kind, physplan.component("motion", "kpiece1").create().solve(request, problem, propagator))
    assert prefix[0].planner_called  # the core called the planner; here the test did
    assert plain(alone.model_copy(update={"planner_called": True})) == plain(prefix[0])


def test_execute_task_plan_by_id(two_rooms: Scenario) -> None:
    plans = physplan.plan_all(two_rooms).plans
    result = execute_task_plan(two_rooms, 1, seed=1, budget=20000)
    assert result.plan == plans[0]
    assert len(result.outcomes) == len(plans[0].actions)
    assert (result.physics, result.motion) == ("pymunk", "track")
    with pytest.raises(PlanningError, match="no plan 9"):
        execute_task_plan(two_rooms, 9)


def test_execute_reproduces_the_outcomes_of_run(two_rooms: Scenario) -> None:
    report = physplan.run(two_rooms, physics="pymunk", seed=2)
    for evaluation in report.evaluations:
        alone = execute_task_plan(two_rooms, evaluation.plan_id, physics="pymunk", seed=2)
        assert alone.plan == evaluation.plan
        expected = [o.model_dump(exclude={"planning_time", "physics_time"}) for o in evaluation.outcomes]
        assert [o.model_dump(exclude={"planning_time", "physics_time"}) for o in alone.outcomes] == expected


def test_cli_execute_prints_each_outcome(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    result = physplan_cli("execute", "two-rooms", "--plan", "1", "--budget", "20000", "--json")
    assert result.exit_code == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["plan"] == 1
    assert document["physics"] == "pymunk"
    assert len(document["outcomes"]) == len(document["actions"])
    for entry in document["outcomes"]:
        assert entry["status"] in {s.value for s in ActionStatus}
    text = physplan_cli("execute", "two-rooms", "--plan", "1", "--budget", "20000")
    assert text.exit_code == 0
    assert text.stdout.count("(") >= len(document["actions"])


def test_cli_execute_errors_are_one_line(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    missing = physplan_cli("execute", "two-rooms", "--plan", "9")
    assert "there is no plan 9; the task planner found 2 (ids 1..2)" in missing.stderr
    assert missing.exit_code == 2
    assert missing.stderr.startswith("physplan: error:")
    assert len(missing.stderr.strip().splitlines()) == 1
    unknown = physplan_cli("execute", "two-rooms", "--plan", "1", "--physics", "ode")
    assert unknown.exit_code == 2
    assert "ode" in unknown.stderr
