"""``track`` playing pick and place (on both engines where it matters: both have ``grasp``), and the corner of
pick-or-push."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import physplan
import pytest
from physplan.actions.requests import motion_request
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Bounds,
    Box,
    Disc,
    Grip,
    GroundAction,
    MotionRequest,
    MovableObject,
    PlanarGripper,
    Pose2D,
    Region,
    RegionKind,
    Robot,
    Scenario,
    World,
)
from physplan.physics.playout import play_action
from physplan_tracking.shapes import footprint, overlap

PICK = "(pick robot crate m_crate corridor p2 p1)"
PLACE = "(place robot crate shelf)"
TO_GOAL = "(move robot goal p2)"
REACH = 0.01  # physplan_manipulation.kinds.REACH: the plugins do not import each other
PERIOD = 1.0


def _scenario(mass: float) -> Scenario:
    return physplan.load_scenario("pick-or-push", overrides=[f"crate.mass={mass}"])


def _world(scenario: Scenario) -> World:
    assert isinstance(scenario.world, World)
    return scenario.world


def _play(request: MotionRequest, physics: str = "pymunk", **options: object) -> ActionOutcome:
    """``request`` played out as the core plays it: the kind poses and checks, ``track`` solves."""
    return play_action(
        physplan.component("action", str(request.kind)).create(),
        request,
        physics=physplan.component("propagator", physics),
        motion=physplan.component("motion", "track"),
        motion_options=options,
    )


def _at_m_crate(scenario: Scenario) -> tuple[float, ...]:
    """The state after the plans' first action: the robot at rest in m_crate, where track stops it."""
    values = list(_world(scenario).initial_state())
    values[0:2] = [3.9027, 3.0]
    return tuple(values)


def _picked(scenario: Scenario, physics: str = "pymunk") -> ActionOutcome:
    outcome = _play(motion_request(scenario, GroundAction.parse(PICK), _at_m_crate(scenario)), physics)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    return outcome


def _placed(scenario: Scenario, physics: str = "pymunk") -> tuple[ActionOutcome, ActionOutcome]:
    picked = _picked(scenario, physics)
    request = motion_request(scenario, GroundAction.parse(PLACE), picked.end_state, held=picked.held)
    return picked, _play(request, physics)


def _rim_gap(world: World, state: Sequence[float], name: str) -> float:
    o = world.object_offset(name)
    body = footprint(world.movable[world.movable_index(name)].shape, state[o], state[o + 1], state[o + 2])
    return body.distance((state[0], state[1])) - world.robot.shape.radius


def _wall_gaps(world: World, states: Sequence[Sequence[float]], carried: str | None = None) -> float:
    """The least distance [m] from the robot's disc (and the carried object's footprint) to a fixed obstacle."""
    walls = [footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw) for f in world.fixed]
    least = math.inf
    for s in states:
        least = min(least, min(w.distance((s[0], s[1])) for w in walls) - world.robot.shape.radius)
        if carried is not None:
            o = world.object_offset(carried)
            body = footprint(world.movable[world.movable_index(carried)].shape, s[o], s[o + 1], s[o + 2])
            for w in walls:
                if overlap(body, w):
                    return -1.0
                least = min(least, *(w.distance(p) for p in body.vertices), *(body.distance(p) for p in w.vertices))
    return least


def _whole_periods(outcome: ActionOutcome, step: float) -> None:
    assert outcome.applications
    assert all(a.duration == pytest.approx(PERIOD) or a.duration == pytest.approx(step) for a in outcome.applications)
    assert outcome.propagations == len(outcome.trajectory.controls)


# -- pick ---------------------------------------------------------------------------------------


def test_a_pick_stops_at_rest_with_the_rim_within_reach() -> None:
    scenario = _scenario(1)
    world = _world(scenario)
    outcome = _picked(scenario)
    assert outcome.message == ""
    state = outcome.end_state
    assert 0.0 <= _rim_gap(world, state, "crate") <= REACH
    assert math.hypot(state[2], state[3]) <= 0.05
    assert state[1] == pytest.approx(3.0, abs=1e-3)  # across the crate's centre, on its west face
    o = world.object_offset("crate")
    assert state[o : o + 3] == _at_m_crate(scenario)[o : o + 3]  # frozen during the pick
    (grip,) = outcome.held
    assert grip.object == "crate"
    assert grip.offset[0] == pytest.approx(0.25 + 0.2 + REACH / 2, abs=2e-3)
    _whole_periods(outcome, 0.1)


def test_a_picks_drive_effort_is_on_the_moves_scale() -> None:
    """The approach is a move of the same controller: c_m about drag·v·L·T plus starting and stopping."""
    scenario = _scenario(1)
    outcome = _picked(scenario)
    (term,) = [t for t in outcome.terms if t.name == "drive_effort"]
    assert term.value is not None
    travel = sum(a.robot_distance for a in outcome.applications)
    assert 0.6 <= travel <= 0.7  # from x 3.90 to the crate's face at 4.75 less the radius and the gap
    drag = _world(scenario).robot.drag
    assert 0.5 * drag * 0.5 * travel * PERIOD <= term.value <= 4 * drag * 0.5 * travel * PERIOD
    cost = physplan.component("cost", "paper").create().action_cost(outcome)
    assert cost["move"] == pytest.approx(term.value)


def _open_world() -> World:
    """A box in an open room; the robot has a gripper."""
    return World(
        bounds=Bounds(x_min=0, x_max=6, y_min=0, y_max=6),
        robot=Robot(
            name="robot",
            shape=Disc(radius=0.2),
            pose=Pose2D(x=1, y=1),
            mass=10,
            max_force=40,
            drag=5,
            gripper=PlanarGripper(grip_force=60),
        ),
        movable=(
            MovableObject(name="box", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=3, y=3), mass=1, friction=0.4),
        ),
        regions=(
            Region(name="shelf", kinds=(RegionKind.PLACEMENT,), shape=Box(size_x=1, size_y=1), pose=Pose2D(x=5, y=5)),
        ),
    )


@pytest.mark.parametrize(
    ("start", "face"),
    [((3.0, 5.5), (0.0, 1.0)), ((0.5, 3.2), (-1.0, 0.0)), ((5.5, 2.9), (1.0, 0.0)), ((3.1, 0.5), (0.0, -1.0))],
)
def test_a_pick_stops_at_the_face_the_robot_comes_from(start: tuple[float, float], face: tuple[float, float]) -> None:
    world = _open_world()
    values = list(world.initial_state())
    values[0:2] = start
    request = MotionRequest(
        world=world,
        state=tuple(values),
        action=GroundAction.parse("(pick robot box)"),
        kind="pick",
        roles=(("robot", "robot"), ("object", "box")),
    )
    outcome = _play(request)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    x, y = outcome.end_state[:2]
    assert (x - 3, y - 3) == pytest.approx((face[0] * 0.455, face[1] * 0.455), abs=3e-3)


# -- place --------------------------------------------------------------------------------------


def test_a_light_crate_is_carried_onto_the_shelf_and_set_down_at_rest(physics: str) -> None:
    scenario = _scenario(1)
    world = _world(scenario)
    picked, placed = _placed(scenario, physics)
    assert placed.status is ActionStatus.SOLVED, placed.message
    assert placed.message == ""
    assert placed.held == ()  # the kind let go
    o = world.object_offset("crate")
    x, y, yaw, vx, vy = placed.end_state[o : o + 5]
    assert 3.35 <= x <= 3.85
    assert 4.35 <= y <= 4.85  # the crate (0.5 m) inside the shelf (x 3.1..4.1, y 4.1..5.1)
    assert math.hypot(vx, vy) <= 0.01
    assert abs(yaw) < 0.01  # carried without turning
    states = placed.trajectory.states
    (grip,) = picked.held
    for s in states:  # in the grip all the way (the core checks it too: the outcome would be slipped)
        assert math.hypot(s[o] - s[0] - grip.offset[0], s[o + 1] - s[1] - grip.offset[1]) <= grip.tolerance
    assert _wall_gaps(world, states, carried="crate") >= 0.02  # neither the robot nor the crate comes near a wall
    _whole_periods(placed, 0.1)


def test_a_crate_too_heavy_to_lift_slips_at_once_without_a_fallback(physics: str) -> None:
    _, placed = _placed(_scenario(8), physics)
    assert placed.status is ActionStatus.SLIPPED
    assert "never lifted" in placed.message
    assert "fell back" not in placed.message
    assert placed.propagations <= 10  # stopped at the first state out of the grip


def test_the_carry_is_gentle_for_a_crate_the_grip_barely_lifts(monkeypatch: pytest.MonkeyPatch) -> None:
    """A 6.11 kg crate: its weight (59.9 N) leaves 2.7 N of the 60 N grip in the plane. The carry asks at
    most half of that of the grip (m·a ≤ 1.35 N), so the crate stays in the grip and is placed; carried
    with the robot's full force it slips at the start."""
    from physplan_tracking import place

    scenario = _scenario(6.11)
    world = _world(scenario)
    _, placed = _placed(scenario)
    assert placed.status is ActionStatus.SOLVED, placed.message
    assert placed.message == ""
    holds = math.sqrt(60**2 - (6.11 * world.gravity) ** 2)
    o = world.object_offset("crate")
    states = placed.trajectory.states
    for b, c in itertools.pairwise(states):
        acceleration = math.hypot(c[o + 3] - b[o + 3], c[o + 4] - b[o + 4]) / 0.1
        assert 6.11 * acceleration <= 0.5 * holds
    monkeypatch.setattr(place, "GRIP_SHARE", 1e6)  # no cap: the robot's 40 N
    _, rough = _placed(scenario)
    assert rough.status is ActionStatus.SLIPPED


@pytest.mark.parametrize("mass", [1, 4])
def test_pick_and_place_are_repeatable_whatever_the_seed(mass: float) -> None:
    scenario = _scenario(mass)
    picked = _picked(scenario)
    outcomes = []
    for seed in (1, 7, 4242):
        request = motion_request(scenario, GroundAction.parse(PLACE), picked.end_state, held=picked.held, seed=seed)
        outcomes.append(_play(request).model_copy(update={"planning_time": 0.0, "physics_time": 0.0}))
    assert outcomes[0] == outcomes[1] == outcomes[2]
    assert outcomes[0].status is ActionStatus.SOLVED


# -- the corner of the corridor's mouth ------------------------------------------------------------


def _from_the_shelf(scenario: Scenario) -> MotionRequest:
    """The final move of the pick plan from where KPIECE1 had set the crate down (the robot still moving):
    the move that used to touch wall_north's corner at the corridor's mouth."""
    world = _world(scenario)
    values = list(world.initial_state())
    values[0:4] = [2.942, 4.695, -0.003, 0.259]
    o = world.object_offset("crate")
    values[o : o + 3] = [3.393, 4.524, 0.006]
    return motion_request(scenario, GroundAction.parse(TO_GOAL), tuple(values))


def test_the_corner_of_the_corridors_mouth_is_passed_without_touching(physics: str) -> None:
    scenario = _scenario(1)
    outcome = _play(_from_the_shelf(scenario), physics)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.message == ""  # no retry, no fallback
    assert _wall_gaps(_world(scenario), outcome.trajectory.states) >= 0.02  # half the 5 cm margin, less model error


def test_a_touched_wall_is_retried_with_a_larger_margin(physics: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Without the clearance prediction the controller cuts the corner and touches; the retry with twice the
    margin gets through, by tracking, before any fallback."""
    from physplan_tracking import controller

    monkeypatch.setattr(controller, "predicted_gap", lambda *_args, **_kwargs: math.inf)
    outcome = _play(_from_the_shelf(_scenario(1)), physics)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.message.startswith("tracked with margin 0.1 m after: touched a fixed obstacle")
    assert "fell back" not in outcome.message
    assert outcome.propagations > len(outcome.trajectory.controls)  # the first attempt counts too
    assert outcome.trajectory.states[0] == pytest.approx(_from_the_shelf(_scenario(1)).state)


# -- the scenario --------------------------------------------------------------------------------


@pytest.mark.parametrize(("mass", "chosen"), [(1, "pick"), (8, "push")])
def test_the_crates_mass_decides_with_every_action_tracked(mass: float, chosen: str, physics: str) -> None:
    report = physplan.run(_scenario(mass), seed=1, physics=physics)
    outcomes = [o for ev in report.evaluations for o in ev.outcomes]
    assert not any("fell back" in o.message for o in outcomes)
    best = report.best
    assert best is not None
    assert any(o.kind == chosen for o in best.outcomes)
    if chosen == "push":
        (pick_plan,) = [ev for ev in report.evaluations if any(o.kind == "pick" for o in ev.outcomes)]
        assert [o.status for o in pick_plan.outcomes][2] is ActionStatus.SLIPPED


def test_a_carried_object_keeps_clear_of_the_other_objects(physics: str) -> None:
    """three-routes with a gripper: box_c (6 kg; the grip holds 11.6 N in the plane) carried from the north-west
    past box_a. Cutting the corner of box_a's configuration-space obstacle, the held box used to clip box_a and
    slip out of the grip; the clearance prediction counts the other objects for a robot holding something."""
    scenario = physplan.load_scenario("three-routes")
    world = _world(scenario)
    world = world.model_copy(update={"robot": world.robot.model_copy(update={"gripper": PlanarGripper(grip_force=60)})})
    values = list(world.initial_state())
    values[0:4] = [3.8588, 9.6013, 0.0611, -0.0976]
    o = world.object_offset("box_c")
    values[o : o + 5] = [4.3638, 9.6013, 0.0, 0.0611, -0.0976]
    request = MotionRequest(
        world=world,
        state=tuple(values),
        action=GroundAction.parse("(place robot box_c goal)"),
        kind="place",
        roles=(("robot", "robot"), ("object", "box_c"), ("to", "goal")),
        held=(Grip(object="box_c", max_force=60, offset=(0.505, 0.0)),),
    )
    outcome = _play(request, physics)
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.message == ""
    assert max(abs(s[o + 2]) for s in outcome.trajectory.states) < 1e-6  # never turned: nothing touched it
