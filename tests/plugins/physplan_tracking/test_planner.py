"""The ``track`` motion planner over the real propagators, in the paper's two-rooms world."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import physplan
import pytest
from physplan.actions.requests import motion_request
from physplan.errors import PlanningError, PluginError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Box,
    FixedObstacle,
    GroundAction,
    MotionRequest,
    Pose2D,
    Refusal,
    Scenario,
    World,
)
from physplan.plugin.protocols import MotionPlanner, Propagator
from physplan.testing.motion_planners import conformance_tests
from physplan_tracking.goals import MoveGoal, PushGoal

MOVE_TO_C = "(move robot m_c p3)"
PUSH_B = "(push robot box_b m_b1 corridor1 p4 p2)"
PUSH_C = "(push robot box_c m_c corridor2 p5 p3)"
PERIOD = 1.0
PUSH_MARGIN = 0.05


def _posed(planner: Any, request: MotionRequest, propagator: Any) -> ActionOutcome:
    """``planner`` solving the problem the request's kind poses, its terms measured: what the core does."""
    from physplan.physics.playout import with_terms

    kind = physplan.component("action", str(request.kind)).create()
    problem = kind.problem(request)
    if isinstance(problem, Refusal):
        raise AssertionError(f"the kind refused {request.action}: {problem.message}")
    return with_terms(kind, planner.solve(request, problem, propagator))


def _planner(**options: object) -> MotionPlanner:
    planner: MotionPlanner = physplan.component("motion", "track").create(**options)
    return planner


def _propagator(physics: str, world: World, state: Sequence[float]) -> Propagator:
    """A fresh propagator as the core hands it to a motion planner: reset with the world, set to the state."""
    propagator: Propagator = physplan.component("propagator", physics).create()
    propagator.reset(world)
    propagator.set_state(state)
    return propagator


def _solve(physics: str, request: MotionRequest, **options: object) -> ActionOutcome:
    return _posed(_planner(**options), request, _propagator(physics, request.world, request.state))


def _placed(world: World, state: Sequence[float], **bodies: tuple[float, float]) -> tuple[float, ...]:
    """``state`` with the robot and named objects moved to new (x, y) positions, at rest."""
    values = list(state)
    for name, (x, y) in bodies.items():
        offset = 0 if name == world.robot.name else world.object_offset(name)
        values[offset : offset + 2] = [x, y]
    return tuple(values)


def _request(
    scenario: Scenario, action: str, state: Sequence[float] | None = None, **settings: object
) -> MotionRequest:
    return motion_request(scenario, GroundAction.parse(action), state, **settings)


def _world(scenario: Scenario) -> World:
    assert scenario.world is not None
    return scenario.world


def _push_c_request(scenario: Scenario, **settings: object) -> MotionRequest:
    """Push box_c out of corridor2 with the robot at rest in m_c."""
    world = _world(scenario)
    return _request(scenario, PUSH_C, _placed(world, world.initial_state(), robot=(4.1, 2.0)), **settings)


def _push_b_request(scenario: Scenario) -> MotionRequest:
    """Push box_b out of corridor1 with box_a already out of m_b1 and the robot at rest in m_b1."""
    world = _world(scenario)
    return _request(scenario, PUSH_B, _placed(world, world.initial_state(), robot=(4.2, 5.8), box_a=(4.25, 5.15)))


def assert_never_touches_a_wall(outcome: ActionOutcome, world: World) -> None:
    """Every state keeps the robot's disc off every fixed obstacle (an independent box-distance test)."""
    radius = world.robot.shape.radius
    for k, state in enumerate(outcome.trajectory.states):
        for body in world.fixed:
            shape = body.shape
            assert isinstance(shape, Box)
            qx = max(abs(state[0] - body.pose.x) - shape.size_x / 2, 0.0)
            qy = max(abs(state[1] - body.pose.y) - shape.size_y / 2, 0.0)
            assert math.hypot(qx, qy) >= radius - 1e-6, f"state {k}: the robot touches {body.name}"


def assert_shaped_like_every_planner(outcome: ActionOutcome, request: MotionRequest) -> None:
    """One trajectory entry per propagation step; applications that add up; every step counted."""
    trajectory = outcome.trajectory
    assert trajectory.states[0] == pytest.approx(request.state)
    assert tuple(trajectory.states[-1]) == outcome.end_state
    assert len(trajectory.controls) == len(trajectory.durations) == len(trajectory.states) - 1
    assert set(trajectory.durations) == {request.step_size}
    assert outcome.propagations == len(trajectory.controls)  # nothing is searched: every step is in the path
    for fx, fy in trajectory.controls:
        assert math.hypot(fx, fy) <= request.world.robot.max_force * (1 + 1e-9)
    apps = outcome.applications
    assert sum(a.duration for a in apps) == pytest.approx(sum(trajectory.durations))
    # Whole control periods, except the one-step release that may stop the robot after a push.
    assert all(a.duration == pytest.approx(PERIOD) or a.duration == pytest.approx(request.step_size) for a in apps)
    for a, b in itertools.pairwise(apps):
        assert a.force != b.force
    for app in apps:
        assert len(app.displacements) == len(app.impulses) == len(request.world.movable)


# -- moves and pushes, on both engines ---------------------------------------------------------


def test_a_move_stops_in_its_region(two_rooms: Scenario, physics: str) -> None:
    request = _request(two_rooms, MOVE_TO_C)
    outcome = _solve(physics, request)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.message == ""
    x, y, vx, vy = outcome.end_state[:4]
    assert MoveGoal(_world(two_rooms).region("m_c")).reached(x, y)
    assert math.hypot(vx, vy) <= 0.05
    assert outcome.end_state[4:] == request.state[4:]  # a move touches no box
    assert outcome.object is None
    assert_shaped_like_every_planner(outcome, request)
    assert_never_touches_a_wall(outcome, request.world)


@pytest.mark.parametrize("which", ["box_c", "box_b"])
def test_a_push_clears_its_corridor(two_rooms: Scenario, physics: str, which: str) -> None:
    request = _push_c_request(two_rooms) if which == "box_c" else _push_b_request(two_rooms)
    outcome = _solve(physics, request)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    world = request.world
    assert outcome.object == which
    assert outcome.object_index == world.movable_index(which)
    o = world.object_offset(which)
    x, y, yaw = outcome.end_state[o : o + 3]
    corridor = "corridor2" if which == "box_c" else "corridor1"
    goal = PushGoal(world, which, [corridor])
    assert goal.clear(x, y, yaw, margin=PUSH_MARGIN - 1e-3)
    assert x > 5.65  # pushed east, out of the gap, the only way the robot can reach
    assert abs(y - world.movable[world.movable_index(which)].pose.y) < 0.05
    assert_shaped_like_every_planner(outcome, request)
    assert_never_touches_a_wall(outcome, world)


def test_a_push_is_physical_and_priced_by_the_paper_model(two_rooms: Scenario, physics: str) -> None:
    """Contact work Σ F·d equals μ·m·g·d within 5 %, and c_p is that work over the control period."""
    request = _push_c_request(two_rooms)
    outcome = _solve(physics, request)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    i = outcome.object_index
    assert i is not None
    work = sum(a.impulses[i] / a.duration * a.displacements[i] for a in outcome.applications)
    pushed = sum(a.displacements[i] for a in outcome.applications)
    needed = request.world.sliding_force("box_c")
    assert work == pytest.approx(needed * pushed, rel=0.05)
    assert 0.95 <= pushed <= 1.2  # 0.95 m out of the corridor, the push margin, a little overshoot
    cost = physplan.component("cost", "paper").create()
    priced = cost.action_cost(outcome)
    assert set(priced) == {"push"}
    assert priced["push"] == pytest.approx(work / PERIOD, rel=0.05)
    move = _solve(physics, _request(two_rooms, MOVE_TO_C))
    assert set(cost.action_cost(move)) == {"move"}
    assert 0 < cost.action_cost(move)["move"] < math.inf


def test_the_engines_agree_on_the_push_of_box_c(two_rooms: Scenario) -> None:
    cost = physplan.component("cost", "paper").create()
    request = _push_c_request(two_rooms)
    pushes = {physics: cost.action_cost(_solve(physics, request))["push"] for physics in ("pymunk", "pybullet")}
    assert pushes["pymunk"] == pytest.approx(pushes["pybullet"], rel=0.05)


def test_too_heavy_is_decided_before_moving(too_heavy: Scenario, physics: str) -> None:
    """The push kind refuses box_c before 'track' is called; the core's play-out reports it."""
    from physplan.physics.playout import play_action

    request = _push_c_request(too_heavy)
    outcome = play_action(
        physplan.component("action", "push").create(),
        request,
        physics=physplan.component("propagator", physics),
        motion=physplan.component("motion", "track"),
    )
    assert outcome.status is ActionStatus.TOO_HEAVY
    assert outcome.propagations == 0
    assert outcome.end_state == request.state
    assert "needs" in outcome.message


# -- determinism -------------------------------------------------------------------------------


@pytest.mark.parametrize("action", [MOVE_TO_C, PUSH_C])
def test_two_solves_are_identical_whatever_the_seed(two_rooms: Scenario, physics: str, action: str) -> None:
    make = _push_c_request if action == PUSH_C else (lambda s, **kw: _request(s, MOVE_TO_C, **kw))
    outcomes = [
        _solve(physics, make(two_rooms, seed=seed)).model_copy(update={"planning_time": 0.0, "physics_time": 0.0})
        for seed in (1, 1, 4242)
    ]
    assert outcomes[0] == outcomes[1] == outcomes[2]
    assert outcomes[0].status is ActionStatus.SOLVED


# -- fallback ----------------------------------------------------------------------------------


def _hidden_wall(world: World) -> World:
    """``world`` with a bar across the straight route from start to m_c that the request does not know of."""
    bar = FixedObstacle(name="hidden", shape=Box(size_x=1.6, size_y=0.2), pose=Pose2D(x=2.8, y=4.0, yaw=0.6))
    return world.model_copy(update={"fixed": (*world.fixed, bar)})


def test_the_fallback_takes_over_when_something_unmodelled_blocks_the_path(two_rooms: Scenario, physics: str) -> None:
    request = _request(two_rooms, MOVE_TO_C, budget=20000)
    propagator = _propagator(physics, _hidden_wall(request.world), request.state)
    outcome = _posed(_planner(), request, propagator)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert "touched a fixed obstacle" in outcome.message
    assert "fell back to kpiece1" in outcome.message
    assert MoveGoal(request.world.region("m_c")).reached(*outcome.end_state[:2])
    assert outcome.trajectory.states[0] == pytest.approx(request.state)  # the fallback starts over
    assert outcome.propagations > len(outcome.trajectory.controls)  # the tracking attempt counts too


def test_without_a_fallback_the_failure_is_a_status(two_rooms: Scenario, physics: str) -> None:
    request = _request(two_rooms, MOVE_TO_C)
    propagator = _propagator(physics, _hidden_wall(request.world), request.state)
    outcome = _posed(_planner(fallback="none"), request, propagator)
    assert outcome.status is ActionStatus.NO_PATH
    assert outcome.message.startswith("tracking: touched a fixed obstacle")
    assert outcome.end_state == request.state
    assert outcome.propagations > 0


def test_a_spent_budget_leaves_nothing_for_the_fallback(two_rooms: Scenario) -> None:
    request = _request(two_rooms, MOVE_TO_C, budget=25)
    outcome = _solve("pymunk", request)
    assert outcome.status is ActionStatus.NO_PATH
    assert "budget" in outcome.message
    assert outcome.propagations == 25


# -- options -----------------------------------------------------------------------------------


def test_the_control_period_must_be_whole_steps(two_rooms: Scenario) -> None:
    request = _request(two_rooms, MOVE_TO_C)
    with pytest.raises(PlanningError, match="whole number of propagation steps"):
        _posed(_planner(control_period=0.25), request, _propagator("pymunk", request.world, request.state))


def test_options_are_validated_with_units() -> None:
    with pytest.raises(PluginError, match="nominal_speed"):
        _planner(nominal_speed=-1.0)
    with pytest.raises(PluginError, match="fallback"):
        _planner(fallback="rrt")


def test_a_shorter_period_raises_the_push_cost(two_rooms: Scenario) -> None:
    """c_p is about the contact work over the period: half the period, about twice the cost."""
    cost = physplan.component("cost", "paper").create()
    request = _push_c_request(two_rooms)
    whole = cost.action_cost(_solve("pymunk", request))["push"]
    half = cost.action_cost(_solve("pymunk", request, control_period=0.5))["push"]
    assert half == pytest.approx(2 * whole, rel=0.15)


# -- the conformance kit -----------------------------------------------------------------------

test_track_conformance_pymunk = conformance_tests(_planner)
test_track_conformance_pybullet = conformance_tests(
    _planner, propagator=lambda: physplan.component("propagator", "pybullet").create()
)


def test_a_move_already_done_takes_no_step(two_rooms: Scenario) -> None:
    world = _world(two_rooms)
    request = _request(two_rooms, MOVE_TO_C, _placed(world, world.initial_state(), robot=(4.1, 2.0)))
    outcome = _solve("pymunk", request)
    assert outcome.status is ActionStatus.SOLVED
    assert outcome.propagations == 0
    assert outcome.trajectory.states == (request.state,)
    assert outcome.message == "already satisfied at the start"


def test_a_spent_time_limit_is_a_timeout(two_rooms: Scenario) -> None:
    request = _request(two_rooms, MOVE_TO_C, time_limit=1e-6)
    outcome = _solve("pymunk", request)
    assert outcome.status is ActionStatus.TIMEOUT
    assert outcome.end_state == request.state
