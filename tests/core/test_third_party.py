"""A third-party propagator, motion planner and cost model written from the guides work under run and execute alike.

The motion planner here relies on exactly what the motion-planner guide
promises: the propagator it gets has been reset with the request's world and
set to the request's state. It never calls ``reset`` or ``set_state`` itself.
The cost model declares its own component and no score. ``physplan run`` and
``physplan execute`` must give the same outcomes with them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import physplan
import pytest
from physplan import (
    ActionOutcome,
    ActionStatus,
    Application,
    CostComponent,
    CostSchema,
    PlanEvaluation,
    Ranking,
    StepLog,
    World,
    hookimpl,
)
from physplan.pipeline.execute import execute_task_plan


class Kinematic:
    """A propagator: the robot moves at force/drag (overdamped), boxes never move."""

    def __init__(self) -> None:
        self.world: World | None = None
        self.state: list[float] = []

    def reset(self, world: World) -> None:
        self.world = world
        self.state = list(world.initial_state())

    def get_state(self) -> Any:
        if self.world is None:
            raise physplan.PhysicsError("the propagator has no world yet: call reset(world) first")
        return list(self.state)

    def set_state(self, state: Sequence[float]) -> None:
        self.state = [float(v) for v in state]

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        assert self.world is not None
        drag = max(self.world.robot.drag, 1.0)
        vx, vy = control[0] / drag, control[1] / drag
        self.state[0] += vx * duration
        self.state[1] += vy * duration
        self.state[2], self.state[3] = vx, vy
        n = len(self.world.movable)
        return StepLog(math.hypot(vx, vy) * duration, (0.0,) * n, (0.0,) * n, False)

    def sliding_force(self, name: str) -> float:
        assert self.world is not None
        return self.world.sliding_force(name)

    def freeze(self, names: Any) -> None:
        return None


class Beeline:
    """A motion planner for moves: drive at the target's centre in steps of 0.5 s."""

    def solve(self, request: physplan.MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        # The guide: the propagator is reset and at request.state already.
        start = tuple(float(v) for v in propagator.get_state())
        assert start == tuple(request.state), "the core did not set the propagator to the request's state"
        target = request.world.region(request.role("target") or "")
        applications = []
        for _ in range(40):
            x, y = propagator.get_state()[:2]
            dx, dy = target.pose.x - x, target.pose.y - y
            if math.hypot(dx, dy) < 0.05:
                break
            scale = min(1.0, request.world.robot.max_force / max(1e-9, math.hypot(dx, dy) * 10))
            force = (dx * 10 * scale, dy * 10 * scale)
            log = propagator.step(force, 0.5)
            applications.append(
                Application(
                    force=force, duration=0.5, robot_distance=log.robot_distance, displacements=log.displacements
                )
            )
        end = tuple(float(v) for v in propagator.get_state())
        return ActionOutcome(
            action=request.action,
            kind=request.kind,
            status=ActionStatus.SOLVED,
            applications=tuple(applications),
            end_state=end,
            propagations=len(applications),
        )


class Seconds:
    """A cost model: seconds of control; no score."""

    schema = CostSchema(components=(CostComponent(name="time", unit="s"),))

    def action_cost(self, outcome: ActionOutcome) -> dict[str, float]:
        return {"time": sum(a.duration for a in outcome.applications) if outcome.status == "solved" else math.inf}

    def rank(self, evaluations: Sequence[PlanEvaluation]) -> Ranking:
        feasible = sorted((ev for ev in evaluations if ev.feasible), key=lambda ev: (ev.total("time"), ev.plan_id))
        order = [ev.plan_id for ev in feasible] + [ev.plan_id for ev in evaluations if not ev.feasible]
        return Ranking(order=tuple(order), best=feasible[0].plan_id if feasible else None)


class ThirdParty:
    @hookimpl
    def physplan_register_propagators(self, registry: Any) -> None:
        registry.add("kinematic", Kinematic, capabilities={"planar"})

    @hookimpl
    def physplan_register_motion_planners(self, registry: Any) -> None:
        registry.add("beeline", Beeline, kinds={"move"})

    @hookimpl
    def physplan_register_cost_models(self, registry: Any) -> None:
        registry.add("seconds", Seconds)


@pytest.fixture
def moves_only() -> physplan.Scenario:
    """The bundled detour scenario's short plan is moves only: plan it with horizon 1 (one move to the goal)."""
    return physplan.load_scenario("docs/examples/detour.ttl")


def test_run_and_execute_agree_with_a_third_party_planner(plugin_sandbox: Any, moves_only: physplan.Scenario) -> None:
    sandbox = plugin_sandbox(entry_points=True)
    sandbox.register(ThirdParty(), "third-party")
    options = {"physics": "kinematic", "motion": "beeline", "cost": "seconds", "max_plans": 1}
    report = physplan.run(moves_only, **options)
    (evaluation,) = report.evaluations
    assert [o.kind for o in evaluation.outcomes] == ["move"]
    assert evaluation.feasible
    assert [c.heading for c in report.cost.components] == ["time (s)"]
    assert report.cost.score is None
    assert evaluation.score is None
    alone = execute_task_plan(moves_only, 1, physics="kinematic", motion="beeline")
    drop = {"planning_time", "physics_time"}
    assert [o.model_dump(exclude=drop) for o in alone.outcomes] == [
        o.model_dump(exclude=drop) for o in evaluation.outcomes
    ]
    # The capability check comes first: the plan with a push is refused with the reason before any physics.
    with pytest.raises(
        physplan.CapabilityError,
        match=r"action kind 'push' poses control problems; motion 'beeline' .* plays kinds move; motion planners "
        r"that play 'push': est, kpiece1, rrt, track",
    ):
        physplan.run(moves_only, physics="kinematic", motion="beeline", cost="seconds")
