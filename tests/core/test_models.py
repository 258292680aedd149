"""The core data models: frozen, strict, with units in their error messages."""

from __future__ import annotations

import dataclasses
import json
import math

import pydantic
import pytest
from physplan import (
    ActionOutcome,
    ActionStatus,
    Application,
    Atom,
    Bounds,
    Box,
    Disc,
    Domain,
    GroundAction,
    MovableObject,
    Path,
    PlanEvaluation,
    Pose2D,
    Problem,
    Ranking,
    Region,
    RegionKind,
    Report,
    Robot,
    TaskPlan,
    World,
)
from physplan.models import (
    ActionSchema,
    ComponentInfo,
    CostBreakdown,
    CostComponent,
    CostSchema,
    Parameter,
    Predicate,
    RunOptions,
    Score,
    footprint,
)


def _robot(**overrides: object) -> Robot:
    values: dict[str, object] = {
        "name": "robot",
        "shape": Disc(radius=0.2),
        "pose": Pose2D(x=1, y=1),
        "mass": 10,
        "max_force": 40,
        "drag": 5,
    }
    values.update(overrides)
    return Robot(**values)  # type: ignore[arg-type]


def _world(**overrides: object) -> World:
    values: dict[str, object] = {
        "bounds": Bounds(x_min=0, x_max=10, y_min=0, y_max=6),
        "robot": _robot(),
        "movable": (
            MovableObject(name="box_a", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=3, y=3), mass=2, friction=0.4),
        ),
        "regions": (
            Region(name="start", kinds=(RegionKind.INITIAL,), shape=Box(size_x=1, size_y=1), pose=Pose2D(x=1, y=1)),
            Region(name="goal", kinds=(RegionKind.GOAL,), shape=Box(size_x=1, size_y=1), pose=Pose2D(x=9, y=5)),
        ),
        "paths": (Path(name="p1", source="start", target="goal"),),
    }
    values.update(overrides)
    return World(**values)  # type: ignore[arg-type]


def test_models_are_frozen() -> None:
    pose = Pose2D(x=1, y=2)
    with pytest.raises(pydantic.ValidationError, match="frozen"):
        pose.x = 3  # type: ignore[misc]
    world = _world()
    assert isinstance(world.movable, tuple)  # no list to mutate in place


def test_unknown_fields_are_rejected() -> None:
    with pytest.raises(pydantic.ValidationError, match="Extra inputs are not permitted"):
        Pose2D(x=1, y=2, z=3)  # type: ignore[call-arg]


@pytest.mark.parametrize(
    ("factory", "needle"),
    [
        (lambda: _robot(mass=-1), "greater than 0"),
        (lambda: _robot(max_force=0), "greater than 0"),
        (lambda: _robot(drag=-0.1), "greater than or equal to 0"),
        (lambda: Box(size_x=-0.5, size_y=1), "greater than 0"),
        (lambda: Pose2D(x=math.nan, y=0), "finite"),
        (lambda: Pose2D(x=0, y=math.inf), "finite"),
    ],
)
def test_bad_values_are_rejected(factory, needle: str) -> None:
    with pytest.raises(pydantic.ValidationError, match=needle):
        factory()


def test_messages_carry_units() -> None:
    with pytest.raises(pydantic.ValidationError, match=r"x_min 5.0 m must be below x_max 1.0 m"):
        Bounds(x_min=5, x_max=1, y_min=0, y_max=1)


def test_field_descriptions_state_units() -> None:
    schema = Robot.model_json_schema()
    assert "[kg]" in schema["properties"]["mass"]["description"]
    assert "[N]" in schema["properties"]["max_force"]["description"]
    assert "[N·s/m]" in schema["properties"]["drag"]["description"]


def test_world_checks_names_and_references() -> None:
    with pytest.raises(pydantic.ValidationError, match="unknown region 'nowhere'"):
        _world(paths=(Path(name="p1", source="start", target="nowhere"),))
    with pytest.raises(pydantic.ValidationError, match="name 'start' is used by a region and a path"):
        _world(paths=(Path(name="start", source="start", target="goal"),))


def test_world_state_layout() -> None:
    world = _world()
    assert world.state_size == 10
    assert world.initial_state() == (1.0, 1.0, 0.0, 0.0, 3.0, 3.0, 0.0, 0.0, 0.0, 0.0)
    assert world.movable[0].sliding_force == pytest.approx(0.4 * 2 * 9.81)


def test_sliding_force_uses_the_worlds_gravity() -> None:
    world = _world()
    box = world.movable[0]
    assert world.sliding_force(box) == pytest.approx(0.4 * 2 * 9.81)
    moon = world.model_copy(update={"gravity": 1.62})
    assert moon.sliding_force(box.name) == pytest.approx(0.4 * 2 * 1.62)
    given = moon.model_copy(update={"movable": (box.model_copy(update={"min_push_force": 3.0}),)})
    assert given.sliding_force(box.name) == 3.0
    with pytest.raises(KeyError):
        world.sliding_force("nothing")


def test_footprint_of_rotated_box() -> None:
    corners = footprint(Box(size_x=2, size_y=1), Pose2D(x=0, y=0, yaw=math.pi / 2))
    xs = sorted(round(x, 9) for x, _ in corners)
    assert xs == [-0.5, -0.5, 0.5, 0.5]


def test_domain_checks_arity_and_parameters() -> None:
    move = ActionSchema(
        name="move",
        parameters=(Parameter(name="?r", type="robot"), Parameter(name="?p", type="path")),
        preconditions=(Atom(predicate="has-access", args=("?r", "?p")),),
        kind="move",
    )
    Domain(name="d", predicates=(Predicate(name="has-access", types=("robot", "path")),), actions=(move,))
    with pytest.raises(pydantic.ValidationError, match="has 2 arguments, predicate 'has-access' takes 1"):
        Domain(name="d", predicates=(Predicate(name="has-access", types=("robot",)),), actions=(move,))
    with pytest.raises(pydantic.ValidationError, match="undeclared parameter '\\?x'"):
        ActionSchema(name="bad", preconditions=(Atom(predicate="p", args=("?x",)),))


def test_problem_needs_ground_facts_and_a_goal() -> None:
    with pytest.raises(pydantic.ValidationError, match="not ground"):
        Problem(name="p", domain="d", init=(Atom(predicate="at", args=("?x",)),), goal=((),))
    with pytest.raises(pydantic.ValidationError, match="at least 1 item"):
        Problem(name="p", domain="d", goal=())


def test_ground_action_text_round_trip() -> None:
    action = GroundAction(name="push", args=("robot", "box_b", "m_b1", "corridor1", "p4", "p2"))
    assert str(action) == "(push robot box_b m_b1 corridor1 p4 p2)"
    assert GroundAction.parse(str(action)) == action
    assert str(GroundAction(name="a1")) == "(a1)"
    with pytest.raises(ValueError, match="not a ground action"):
        GroundAction.parse("push robot")


def test_task_plan_linearisation() -> None:
    a, b, c = (GroundAction(name=n) for n in ("a", "b", "c"))
    plan = TaskPlan(steps=((a, b), (c,)), goal=1)
    assert plan.actions == (a, b, c)
    assert plan.height == 2
    assert str(plan) == "(a) (b) (c)"


def test_report_json_is_stable_and_documented() -> None:
    action = GroundAction(name="move", args=("robot", "goal", "p1"))
    outcome = ActionOutcome(
        action=action,
        kind="move",
        status=ActionStatus.SOLVED,
        applications=(Application(force=(1.0, 0.0), duration=0.5, robot_distance=0.2, displacements=(0.0,)),),
        end_state=(1.0, 1.0, 0.0, 0.0),
        planning_time=0.25,
    )
    evaluation = PlanEvaluation(
        plan_id=1,
        plan=TaskPlan(steps=((action,),)),
        outcomes=(outcome,),
        costs=(CostBreakdown.of({"move": 0.1}),),
        totals=CostBreakdown.of({"move": 0.1, "push": 0.0}),
        score=0.5,
    )
    schema = CostSchema(
        components=(CostComponent(name="move", unit="N·m·s"), CostComponent(name="push", unit="J/s")),
        score=Score(name="alpha", symbol="α", label="task-feasibility α"),
        parameters=(("μ", "0.5"),),
    )
    report = Report(
        scenario="s",
        options=RunOptions(seed=1),
        components=(
            ("cost", ComponentInfo(name="paper", plugin="papercost", version="0.1.0", options=(("mu", 0.5),))),
        ),
        cost=schema,
        evaluations=(evaluation,),
        ranking=Ranking(scores=((1, 0.5),), order=(1,), best=1),
        timings=(("total", 1.5),),
    )
    data = json.loads(report.to_json())
    assert data["best"] == 1
    assert data["schema_version"] == 5
    assert data["plans"][0]["actions"][0] == {
        "action": "(move robot goal p1)",
        "kind": "move",
        "status": "solved",
        "costs": {"move": 0.1},
        "applications": [
            {"force": [1.0, 0.0], "duration": 0.5, "robot_distance": 0.2, "displacements": [0.0], "impulses": []}
        ],
        "propagations": 0,
        "end_state": [1.0, 1.0, 0.0, 0.0],
        "object": None,
        "object_index": None,
        "message": "",
        "trajectory": None,
        "terms": [],
    }
    assert data["plans"][0]["feasible"] is True
    assert data["plans"][0]["score"] == 0.5
    assert data["plans"][0]["costs"] == {"move": 0.1, "push": 0.0}
    assert data["components"]["cost"]["options"] == {"mu": 0.5}
    assert report.cost_option("mu") == 0.5
    assert data["options"]["seed"] == 1
    assert "workers" not in data["options"]
    assert data["execution"] == {"workers": 1, "executor": None, "action_timeout": None, "time_limit": None}
    assert report.to_json() == report.to_json()
    assert report.best is evaluation


def test_convex_pieces_split_concave_polygons_only() -> None:
    from physplan.models import convex_pieces, is_convex

    square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    assert is_convex(square)
    assert convex_pieces(square) == [square]
    notch = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (1.0, 1.0), (0.0, 2.0)]
    pieces = convex_pieces(notch)
    assert len(pieces) == 3
    assert all(is_convex(p) for p in pieces)
    area = sum(
        abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(p, p[1:] + p[:1], strict=True))) / 2 for p in pieces
    )
    assert area == pytest.approx(3.0)


def test_step_logs_are_checked_on_request() -> None:
    from physplan.models import StepLog

    fast = StepLog.unchecked(0.5, (0.1, 0.0), (0.2, 0.0), False)
    slow = StepLog(robot_distance=0.5, displacements=(0.1, 0.0), impulses=(0.2, 0.0), touched_fixed=False)
    assert fast == slow
    assert slow.checked() is slow
    with pytest.raises(ValueError, match="robot_distance must be a finite number"):
        StepLog(math.nan, (), ()).checked()
    with pytest.raises(ValueError, match="robot_distance must be >= 0"):
        StepLog(-1.0, (), ()).checked()
    with pytest.raises(ValueError, match="impulses must be a tuple of finite numbers"):
        StepLog(0.0, (0.0,), (math.inf,)).checked()
    with pytest.raises(dataclasses.FrozenInstanceError):
        slow.robot_distance = 2.0  # type: ignore[misc]


def test_domain_supertypes_walk_up_to_object_through_undeclared_parents_and_cycles() -> None:
    from physplan.models import TypeDeclaration

    domain = Domain(
        name="d",
        types=(
            TypeDeclaration(name="vehicle"),
            TypeDeclaration(name="truck", parent="vehicle"),
            TypeDeclaration(name="drone", parent="aircraft"),  # aircraft is never declared
            TypeDeclaration(name="a", parent="b"),
            TypeDeclaration(name="b", parent="a"),
        ),
    )
    table = domain.supertypes(["unlisted"])
    assert table["truck"] == {"truck", "vehicle", "object"}
    assert table["vehicle"] == {"vehicle", "object"}
    assert table["drone"] == {"drone", "aircraft", "object"}
    assert table["a"] == {"a", "b", "object"}
    assert table["unlisted"] == {"unlisted", "object"}
    assert table["object"] == {"object"}
    assert "aircraft" not in domain.supertypes()  # named only as a parent: not a key unless asked for
