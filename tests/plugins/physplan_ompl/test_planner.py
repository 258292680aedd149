"""OMPL motion planners over the real propagators, in the paper's two-rooms world."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from collections.abc import Callable, Sequence

import physplan
import pytest
from physplan.actions.requests import motion_request
from physplan.errors import NotAvailableError, PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    FixedObstacle,
    GroundAction,
    MotionProblem,
    MotionRequest,
    Scenario,
    World,
)
from physplan.plugin.protocols import MotionPlanner, Propagator
from physplan_ompl.planner import ALGORITHMS, OmplMotionPlanner, _constructible

Factory = Callable[[], Propagator]

MOVE_ACROSS = "(move robot m_c p3)"
MOVE_CORRIDOR = "(move robot goal p4)"
PUSH_B = "(push robot box_b m_b1 corridor1 p4 p2)"
PUSH_C = "(push robot box_c m_c corridor2 p5 p3)"


def _planner(name: str = "kpiece1") -> MotionPlanner:
    return physplan.component("motion", name).create()


def _solve(planner: MotionPlanner, request: MotionRequest, propagator: Propagator) -> ActionOutcome:
    """``planner`` solving the problem the request's installed kind poses, as the core has it solve it."""
    problem = physplan.component("action", str(request.kind)).create().problem(request)
    assert isinstance(problem, MotionProblem), problem
    return planner.solve(request, problem, propagator)


def _ready(propagator: Propagator, request: MotionRequest) -> Propagator:
    """``propagator`` as the core hands it to a motion planner: reset with the world, set to the request's state."""
    propagator.reset(request.world)
    propagator.set_state(request.state)
    return propagator


def _placed(world: World, state: Sequence[float], **bodies: tuple[float, float]) -> tuple[float, ...]:
    """``state`` with the robot and named objects moved to new (x, y) positions, at rest."""
    values = list(state)
    for name, (x, y) in bodies.items():
        offset = 0 if name == world.robot.name else 4 + 6 * world.movable_index(name)
        values[offset : offset + 2] = [x, y]
    return tuple(values)


def _request(
    scenario: Scenario, action: str, state: Sequence[float] | None = None, **settings: object
) -> MotionRequest:
    return motion_request(scenario, GroundAction.parse(action), state, **settings)


def _corridor_state(scenario: Scenario) -> tuple[float, ...]:
    """Robot in m_b1, box_a pushed south out of m_b1, box_b out of corridor1 (east room)."""
    world = scenario.world
    assert world is not None
    return _placed(world, world.initial_state(), robot=(4.2, 6.0), box_a=(4.25, 4.9), box_b=(8.0, 2.0))


def _push_b_state(scenario: Scenario) -> tuple[float, ...]:
    """Robot in m_b1 behind box_b, box_a already pushed south out of m_b1."""
    world = scenario.world
    assert world is not None
    return _placed(world, world.initial_state(), robot=(4.0, 6.0), box_a=(4.25, 4.9))


# -- independent geometric re-check of a trajectory ------------------------------------------


def _inside_box(px: float, py: float, body: FixedObstacle, margin: float = 0.0) -> bool:
    """Whether (px, py) lies inside a fixed box grown by ``margin``."""
    shape = body.shape
    assert shape.kind == "box"
    c, s = math.cos(body.pose.yaw), math.sin(body.pose.yaw)
    dx, dy = px - body.pose.x, py - body.pose.y
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    return abs(lx) < shape.size_x / 2 + margin and abs(ly) < shape.size_y / 2 + margin


def _disc_hits_box(px: float, py: float, radius: float, body: FixedObstacle) -> bool:
    shape = body.shape
    assert shape.kind == "box"
    c, s = math.cos(body.pose.yaw), math.sin(body.pose.yaw)
    dx, dy = px - body.pose.x, py - body.pose.y
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    qx = max(abs(lx) - shape.size_x / 2, 0.0)
    qy = max(abs(ly) - shape.size_y / 2, 0.0)
    return math.hypot(qx, qy) < radius - 1e-9


def _outline(
    world: World, name: str, pose: tuple[float, float, float], per_edge: int = 12
) -> list[tuple[float, float]]:
    """Points along the edges of a movable box at pose (x, y, yaw), and its centre."""
    x, y, yaw = pose
    shape = world.movable[world.movable_index(name)].shape
    assert shape.kind == "box"
    hx, hy = shape.size_x / 2, shape.size_y / 2
    corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
    c, s = math.cos(yaw), math.sin(yaw)
    points = [(x, y)]
    for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1], strict=True):
        for k in range(per_edge):
            t = k / per_edge
            lx, ly = ax + t * (bx - ax), ay + t * (by - ay)
            points.append((x + c * lx - s * ly, y + s * lx + c * ly))
    return points


def assert_never_touches_a_wall(outcome: ActionOutcome, world: World) -> None:
    """Every state of the trajectory keeps the robot and the pushed object off every fixed obstacle."""
    radius = world.robot.shape.radius
    b = world.bounds
    assert outcome.trajectory.states, "no trajectory to check"
    for k, state in enumerate(outcome.trajectory.states):
        x, y = state[0], state[1]
        assert b.x_min + radius - 1e-9 <= x <= b.x_max - radius + 1e-9, f"state {k}: robot out of bounds"
        assert b.y_min + radius - 1e-9 <= y <= b.y_max - radius + 1e-9, f"state {k}: robot out of bounds"
        for body in world.fixed:
            assert not _disc_hits_box(x, y, radius, body), f"state {k}: robot at ({x:.3f}, {y:.3f}) hits {body.name}"
        if outcome.object is not None:
            o = 4 + 6 * world.movable_index(outcome.object)
            for px, py in _outline(world, outcome.object, (state[o], state[o + 1], state[o + 2])):
                for body in world.fixed:
                    assert not _inside_box(px, py, body, -1e-9), f"state {k}: {outcome.object} overlaps {body.name}"


def assert_consistent(outcome: ActionOutcome, request: MotionRequest) -> None:
    """The trajectory, applications and end state agree with each other and with the request."""
    trajectory = outcome.trajectory
    assert trajectory.states[0] == pytest.approx(request.state)
    assert len(trajectory.controls) == len(trajectory.durations) == len(trajectory.states) - 1
    assert tuple(trajectory.states[-1]) == outcome.end_state
    assert len(outcome.end_state) == request.world.state_size
    limit = request.world.robot.max_force
    for fx, fy in trajectory.controls:
        assert math.hypot(fx, fy) <= limit * (1 + 1e-9)
    apps = outcome.applications
    assert apps
    assert sum(a.duration for a in apps) == pytest.approx(sum(trajectory.durations))
    for first, second in itertools.pairwise(apps):
        assert first.force != second.force, "equal consecutive controls must be merged"
    chord = sum(
        math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(trajectory.states, trajectory.states[1:], strict=False)
    )
    travelled = sum(a.robot_distance for a in apps)
    assert travelled >= chord * 0.95
    assert travelled <= chord * 1.2 + 1e-6


# -- the tests ---------------------------------------------------------------------------------


def test_every_planner_solves_control_problems_so_plays_move_and_push() -> None:
    from physplan.actions.matching import kind_spec, plays

    components = physplan.components("motion")
    for name in ALGORITHMS:
        assert name in components
        component = physplan.component("motion", name)
        component.require("control")
        assert component.kinds == frozenset()  # no kind is named: move and push pose control problems
        assert plays(component, "move", kind_spec("move"))
        assert plays(component, "push", kind_spec("push"))


def test_move_across_a_room(two_rooms: Scenario, make_propagator: Factory) -> None:
    request = _request(two_rooms, MOVE_ACROSS, seed=3, budget=20000)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.kind == "move"
    assert 0 < outcome.propagations <= 20000 + request.max_control_steps
    target = two_rooms.world.region("m_c")  # type: ignore[union-attr]
    x, y = outcome.end_state[:2]
    assert abs(x - target.pose.x) <= target.shape.size_x / 2 + 1e-3  # type: ignore[union-attr]
    assert abs(y - target.pose.y) <= target.shape.size_y / 2 + 1e-3  # type: ignore[union-attr]
    # a move freezes every box: they end where they started
    assert outcome.end_state[4:] == pytest.approx(request.state[4:])
    assert_consistent(outcome, request)
    assert_never_touches_a_wall(outcome, request.world)


def test_move_through_a_corridor(two_rooms: Scenario, make_propagator: Factory) -> None:
    request = _request(two_rooms, MOVE_CORRIDOR, _corridor_state(two_rooms), seed=2, budget=30000)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    goal = request.world.region("goal")
    x, y = outcome.end_state[:2]
    assert abs(x - goal.pose.x) <= goal.shape.size_x / 2 + 1e-3  # type: ignore[union-attr]
    assert abs(y - goal.pose.y) <= goal.shape.size_y / 2 + 1e-3  # type: ignore[union-attr]
    assert any(state[0] > 5.2 for state in outcome.trajectory.states)  # it did cross the wall's line
    assert_consistent(outcome, request)
    assert_never_touches_a_wall(outcome, request.world)


def test_push_box_b_out_of_corridor1(two_rooms: Scenario, make_propagator: Factory) -> None:
    from physplan.models import penetration_depth, shape_at

    world = two_rooms.world
    assert world is not None
    request = _request(two_rooms, PUSH_B, _push_b_state(two_rooms), seed=1, budget=30000)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.kind == "push"
    assert outcome.object == "box_b"
    assert outcome.object_index == world.movable_index("box_b")
    o = 4 + 6 * world.movable_index("box_b")
    box = world.movable[world.movable_index("box_b")]
    corridor = world.region("corridor1")
    end_pose = box.pose.model_copy(update={"x": outcome.end_state[o], "y": outcome.end_state[o + 1]})
    end_pose = end_pose.model_copy(update={"yaw": outcome.end_state[o + 2]})
    assert penetration_depth(shape_at(box.shape, end_pose), shape_at(corridor.shape, corridor.pose)) < 1e-3
    moved = sum(app.displacements[outcome.object_index] for app in outcome.applications)
    assert moved > 0.5  # it had to travel out of a 1.3 m long corridor
    # the other boxes were frozen
    a = 4 + 6 * world.movable_index("box_a")
    assert outcome.end_state[a : a + 3] == pytest.approx(request.state[a : a + 3])
    assert_consistent(outcome, request)
    assert_never_touches_a_wall(outcome, request.world)


def test_too_heavy_follows_the_worlds_gravity(too_heavy: Scenario, make_propagator: Factory) -> None:
    """box_c needs μ·m·g = 98 N on Earth; where g = 3 m/s² it needs 30 N, within the robot's 40 N."""
    world = too_heavy.world
    assert world is not None
    light = too_heavy.model_copy(update={"world": world.model_copy(update={"gravity": 3.0})})
    assert light.world is not None
    assert light.world.sliding_force("box_c") < world.robot.max_force < world.sliding_force("box_c")
    m_c = world.region("m_c").pose
    state = _placed(world, world.initial_state(), robot=(m_c.x, m_c.y))
    request = _request(light, PUSH_C, state, budget=200)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is not ActionStatus.TOO_HEAVY, outcome.message
    assert outcome.propagations > 0


def test_same_seed_same_result_in_process(two_rooms: Scenario, make_propagator: Factory) -> None:
    request = _request(two_rooms, PUSH_B, _push_b_state(two_rooms), seed=1, budget=30000)
    planner = _planner()
    shared = make_propagator()
    first = _solve(planner, request, _ready(shared, request))
    # something else in between, on the same propagator
    between = _request(two_rooms, MOVE_ACROSS, seed=5, budget=2000)
    _solve(planner, between, _ready(shared, between))
    again = _solve(planner, request, _ready(shared, request))
    fresh = _solve(_planner(), request, _ready(make_propagator(), request))
    dump = first.model_dump(exclude={"planning_time"})
    assert again.model_dump(exclude={"planning_time"}) == dump
    assert fresh.model_dump(exclude={"planning_time"}) == dump
    reseeded = request.model_copy(update={"seed": 4})
    other = _solve(planner, reseeded, _ready(shared, reseeded))
    assert other.trajectory != first.trajectory


_CHILD = """
import json, sys
import physplan
from physplan.actions.requests import motion_request
from physplan.models import GroundAction
scenario = physplan.load_scenario("two-rooms")
state = tuple(json.loads(sys.argv[2]))
request = motion_request(scenario, GroundAction.parse(sys.argv[3]), state, seed=1, budget=30000)
propagator = physplan.component("propagator", sys.argv[1]).create()
propagator.reset(request.world)
propagator.set_state(request.state)
problem = physplan.component("action", request.kind).create().problem(request)
outcome = physplan.component("motion", "kpiece1").create().solve(request, problem, propagator)
sys.stdout.write(outcome.model_dump_json(exclude={"planning_time"}))
sys.stdout.flush()
import os
os._exit(0)  # skip nanobind's leak report at interpreter exit
"""


def test_same_seed_same_result_in_a_fresh_process(two_rooms: Scenario, physics: str) -> None:
    state = _push_b_state(two_rooms)
    request = _request(two_rooms, PUSH_B, state, seed=1, budget=30000)
    here = _solve(_planner(), request, _ready(physplan.component("propagator", physics).create(), request))
    child = subprocess.run(
        [sys.executable, "-c", _CHILD, physics, json.dumps(list(state)), PUSH_B],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    there = ActionOutcome.model_validate_json(child.stdout)
    assert there.model_dump(exclude={"planning_time"}) == here.model_dump(exclude={"planning_time"})


def test_budget_exhausted_is_no_path(two_rooms: Scenario, make_propagator: Factory) -> None:
    request = _request(two_rooms, MOVE_ACROSS, seed=1, budget=30)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.NO_PATH
    assert 30 <= outcome.propagations <= 30 + request.max_control_steps
    assert outcome.end_state == request.state
    assert outcome.trajectory.states == ()


def test_wall_clock_cap_is_timeout(two_rooms: Scenario, make_propagator: Factory) -> None:
    # a cap far below one planner iteration: the outcome does not depend on the machine
    request = _request(two_rooms, MOVE_ACROSS, seed=1, budget=10**9, time_limit=1e-9)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.TIMEOUT
    assert outcome.end_state == request.state


def test_start_inside_a_wall_is_invalid(two_rooms: Scenario, make_propagator: Factory) -> None:
    world = two_rooms.world
    assert world is not None
    state = _placed(world, world.initial_state(), robot=(5.0, 4.0))  # inside wall_middle
    request = _request(two_rooms, MOVE_ACROSS, state)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.INVALID
    assert outcome.propagations == 0


def test_goal_already_reached_costs_nothing(two_rooms: Scenario, make_propagator: Factory) -> None:
    world = two_rooms.world
    assert world is not None
    m_c = world.region("m_c").pose
    state = _placed(world, world.initial_state(), robot=(m_c.x, m_c.y - 0.1))  # inside m_c
    request = _request(two_rooms, MOVE_ACROSS, state)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.SOLVED
    assert outcome.propagations == 0
    assert outcome.applications == ()
    assert outcome.end_state == state


@pytest.mark.parametrize("name", ["rrt", "est"])
def test_other_planners_solve_a_short_move(two_rooms: Scenario, name: str) -> None:
    request = _request(two_rooms, "(move robot m_a p1)", seed=1)  # default budget: EST needs ~20k here
    outcome = _solve(_planner(name), request, _ready(physplan.component("propagator", "pymunk").create(), request))
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert_consistent(outcome, request)
    assert_never_touches_a_wall(outcome, request.world)


@pytest.mark.parametrize("name", ["sst", "pdst"])
def test_planners_the_bindings_lack_say_so(name: str) -> None:
    # OMPL 2.0.1's Python bindings expose SST and PDST without a constructor.
    component = physplan.component("motion", name)
    if name in {n for n in ALGORITHMS if _constructible(n)}:
        assert component.unavailable == ""
        assert component.create().algorithm == name  # type: ignore[attr-defined]
    else:
        assert "cannot construct" in component.unavailable
        with pytest.raises(NotAvailableError, match=rf"motion {name!r} .*is not available on this installation"):
            component.create()
        with pytest.raises(
            NotAvailableError, match=r"is not available here: .*; available: (\w+, )*est, kpiece1, rrt\b"
        ):
            physplan.select("motion", name)
        # The planner class itself still refuses with the planners that work.
        with pytest.raises(NotAvailableError, match=rf"{name}.*kpiece1"):
            OmplMotionPlanner(name)


def test_bad_requests_raise_planning_errors(two_rooms: Scenario) -> None:
    propagator = physplan.component("propagator", "pymunk").create()
    request = _request(two_rooms, MOVE_ACROSS)
    problem = physplan.component("action", "move").create().problem(request)
    with pytest.raises(PlanningError, match="values"):
        _planner().solve(request.model_copy(update={"state": (0.0, 0.0)}), problem, propagator)
    with pytest.raises(PlanningError, match="control problems"):
        _planner().solve(request, MotionProblem(), propagator)
    with pytest.raises(PlanningError, match="names an object"):
        OmplMotionPlanner(projection=("object_x", "robot_x")).solve(request, problem, _ready(propagator, request))
    with pytest.raises(PlanningError, match="unknown OMPL planner"):
        OmplMotionPlanner("prm")


def test_planner_pickles() -> None:
    import pickle

    planner = _planner()
    clone = pickle.loads(pickle.dumps(planner))
    assert vars(clone) == vars(planner)


def test_the_wall_check_catches_contact(two_rooms: Scenario) -> None:
    world = two_rooms.world
    assert world is not None
    start = world.initial_state()
    touching = _placed(world, start, robot=(4.75, 4.0))  # 0.1 m from wall_middle, radius 0.2
    box_in_wall = _placed(world, start, box_b=(5.0, 5.6))  # box_b's south edge in wall_middle
    for state, obj in ((touching, None), (box_in_wall, "box_b")):
        outcome = ActionOutcome(
            action=GroundAction.parse(PUSH_B),
            kind="push",
            status=ActionStatus.SOLVED,
            trajectory={"states": (start, state), "controls": ((0.0, 0.0),), "durations": (0.1,)},
            end_state=state,
            object=obj or "box_b",
        )
        with pytest.raises(AssertionError, match="wall_middle"):
            assert_never_touches_a_wall(outcome, world)


def test_no_path_message_states_the_budget_given(two_rooms: Scenario, make_propagator: Factory) -> None:
    request = _request(two_rooms, MOVE_ACROSS, seed=1, budget=50)
    outcome = _solve(_planner(), request, _ready(make_propagator(), request))
    assert outcome.status is ActionStatus.NO_PATH
    assert outcome.message == "no path within the budget of 50 propagations"
    assert outcome.propagations >= 50  # the search may overshoot the budget by a few calls; the message does not
