"""The ``track`` motion planner: a deterministic tracking controller, KPIECE1 only as a fallback.

:meth:`TrackingPlanner.solve` checks the request, decides ``too-heavy`` and
``invalid`` before moving anything, freezes what the action cannot touch,
and hands the kind-specific work to :mod:`physplan_tracking.move` or
:mod:`physplan_tracking.push`. Their controls are a pure function of the
request: the seed is not used on that path at all.

When the tracker cannot find a route or fails on the way (a fixed obstacle
touched, no progress, the robot stopped short of the goal), it calls the
fallback motion planner (``kpiece1`` by default) through physplan's public
API with the request's state written back into the propagator and what is
left of the budget; the outcome then says so in its ``message`` and counts
both planners' propagations. A fallback brings KPIECE1's randomness (and its
cost scale, see docs/plugins/tracking.md) back for that action.

The outcome has the shape every physplan motion planner gives: one
trajectory entry per propagation step, the applications merged from equal
consecutive controls with each movable object's displacement and the
robot's contact impulses, ``object`` and ``object_index`` for a push, and
``propagations`` counting every propagator step the solve made.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    ControlProblem,
    MotionProblem,
    MotionRequest,
    StepLog,
    Trajectory,
    World,
    planar,
)
from physplan.plugin.protocols import Propagator

from physplan_tracking.controller import STOP_SPEED, Driver, Dynamics, Settings, TrackingFailure, release
from physplan_tracking.goals import MoveGoal, PushGoal
from physplan_tracking.move import route_move, track_move
from physplan_tracking.push import plan_push, track_push
from physplan_tracking.shapes import footprint, overlap

__all__ = ["FALLBACKS", "TrackingPlanner"]


def _planar(request: MotionRequest) -> World:
    """The request's world, which must be planar."""
    return planar(request.world, f"{request.action}: 'track'")


FALLBACKS = ("kpiece1", "none")
"""What a failed tracking falls back to: the ``kpiece1`` motion planner, or nothing."""


class TrackingPlanner:
    """A :class:`~physplan.plugin.protocols.MotionPlanner` that tracks a visibility-graph path with constant
    forces per control period (the options are :class:`~physplan_tracking.TrackingOptions`' fields).

    :param nominal_speed: cruising speed of free travel [m/s].
    :param push_speed: speed of a push [m/s].
    :param control_period: how long each force is held [s]; a whole number of propagation steps.
    :param look_ahead: how far beyond a period's target point the velocity aims [m].
    :param inflation_margin: clearance added to the robot's radius around obstacles [m].
    :param push_margin: how far the pushed footprint must end clear of the critical regions [m].
    :param goal_depth: how far inside its target region a move aims to stop [m].
    :param fallback: ``"kpiece1"`` or ``"none"``.
    :raises PlanningError: for a value out of range.

    The instance holds plain settings only, so it pickles.
    """

    def __init__(
        self,
        *,
        nominal_speed: float = 0.5,
        push_speed: float = 0.3,
        control_period: float = 1.0,
        look_ahead: float = 0.25,
        inflation_margin: float = 0.05,
        push_margin: float = 0.05,
        goal_depth: float = 0.1,
        fallback: str = "kpiece1",
    ) -> None:
        for name, value in (
            ("nominal_speed", nominal_speed),
            ("push_speed", push_speed),
            ("control_period", control_period),
        ):
            if not (math.isfinite(value) and value > 0):
                raise PlanningError(f"{name} must be a positive number, got {value!r}")
        for name, value in (
            ("look_ahead", look_ahead),
            ("inflation_margin", inflation_margin),
            ("push_margin", push_margin),
            ("goal_depth", goal_depth),
        ):
            if not (math.isfinite(value) and value >= 0):
                raise PlanningError(f"{name} must be a number >= 0 m, got {value!r}")
        if fallback not in FALLBACKS:
            raise PlanningError(f"fallback must be one of {', '.join(FALLBACKS)}, got {fallback!r}")
        self.nominal_speed = float(nominal_speed)
        self.push_speed = float(push_speed)
        self.control_period = float(control_period)
        self.look_ahead = float(look_ahead)
        self.inflation_margin = float(inflation_margin)
        self.push_margin = float(push_margin)
        self.goal_depth = float(goal_depth)
        self.fallback = fallback

    # -- the protocol ----------------------------------------------------------

    def solve(self, request: MotionRequest, problem: MotionProblem, propagator: Propagator) -> ActionOutcome:
        """Play ``request.action`` out from ``request.state`` by tracking, falling back if that fails.

        ``move`` and ``push`` actions are tracked (the planner knows what they
        mean: their roles say where to go and what to push); any other kind's
        control problem goes to the fallback planner whole. Never raises for a
        failed motion: invalid start, no path and timeout are statuses.
        :raises PlanningError: for a state of the wrong length, a move without a
        known ``target`` region, a push without a known ``object`` and
        ``critical`` region, another kind with no fallback, or a control period
        that is not a whole number of propagation steps.
        """
        started = time.perf_counter()
        world = _planar(request)
        action = request.action
        if len(request.state) != world.state_size:
            raise PlanningError(f"{action}: state has {len(request.state)} values, the world needs {world.state_size}")
        if not isinstance(problem, ControlProblem):
            raise PlanningError(f"{action}: 'track' solves control problems, not {problem.family or '?'} ones")
        settings = self._settings(request)
        move_goal: MoveGoal | None = None
        push_goal: PushGoal | None = None
        pushed: str | None = None
        if request.kind == "move":
            move_goal = _move_goal(request)
        elif request.kind == "push":
            pushed, push_goal = _push_goal(request)
        else:
            return self._delegate(request, problem, propagator, started)
        result = _Result(request, pushed, started)

        # The push kind refused a box too heavy to slide before this planner was called.
        sliding = 0.0 if pushed is None else world.sliding_force(pushed)
        frozen = [body.name for body in world.movable if body.name != pushed]
        propagator.freeze(frozen)
        start = list(map(float, request.state))
        offsets = [world.object_offset(name) for name in frozen]
        for o in offsets:
            start[o + 3] = start[o + 4] = start[o + 5] = 0.0
        trouble = _start_problem(world, start, pushed)
        if trouble:
            return result.finish(ActionStatus.INVALID, message=trouble)
        if (
            move_goal is not None
            and move_goal.reached(start[0], start[1])
            and math.hypot(start[2], start[3]) <= STOP_SPEED
        ):
            return result.finish(ActionStatus.SOLVED, states=[start], message="already satisfied at the start")
        if push_goal is not None and push_goal.clear(*_pose(world, start, pushed)):
            return result.finish(ActionStatus.SOLVED, states=[start], message="already satisfied at the start")

        driver = Driver(propagator, request, start, offsets)
        try:
            # A robot still moving (after a fallback's action, say) is stopped first, and the route
            # planned from where it stopped: a route from a moving start may be impossible to follow.
            release(driver, Dynamics(world.robot.mass, world.robot.drag), world.robot.max_force)
            if move_goal is not None:
                self._move(driver, world, driver.state, move_goal, settings)
            else:
                assert pushed is not None
                assert push_goal is not None
                self._push(driver, world, driver.state, obj=pushed, goal=push_goal, settings=settings, sliding=sliding)
        except TrackingFailure as failure:
            result.propagations = driver.used
            return self._failed(request, problem, propagator, result, failure)
        result.propagations = driver.used
        return result.finish(
            ActionStatus.SOLVED,
            states=driver.states,
            controls=driver.controls,
            logs=driver.logs,
            step=request.step_size,
        )

    # -- the two kinds -----------------------------------------------------------

    def _move(self, driver: Driver, world: World, start: Sequence[float], goal: MoveGoal, settings: Settings) -> None:
        route = route_move(world, start, goal, margin=self.inflation_margin, depth=self.goal_depth)
        if route is None:
            raise TrackingFailure(f"no visibility path into region {goal.region.name!r}")
        track_move(driver, world, goal, route, settings)

    def _push(
        self,
        driver: Driver,
        world: World,
        start: Sequence[float],
        *,
        obj: str,
        goal: PushGoal,
        settings: Settings,
        sliding: float,
    ) -> None:
        plan = plan_push(world, start, obj, goal, margin=self.inflation_margin, push_margin=self.push_margin)
        if plan is None:
            raise TrackingFailure(f"no face of {obj} can be reached and pushed out of the critical regions")
        track_push(driver, world, obj=obj, goal=goal, plan=plan, settings=settings, sliding_force=sliding)

    # -- pieces ------------------------------------------------------------------

    def _settings(self, request: MotionRequest) -> Settings:
        steps = round(self.control_period / request.step_size)
        if steps < 1 or abs(steps * request.step_size - self.control_period) > 1e-9 * max(1.0, self.control_period):
            raise PlanningError(
                f"{request.action}: control_period {self.control_period:g} s is not a whole number of "
                f"propagation steps of {request.step_size:g} s"
            )
        return Settings(
            nominal_speed=self.nominal_speed,
            push_speed=self.push_speed,
            period_steps=steps,
            step=request.step_size,
            look_ahead=self.look_ahead,
            push_margin=self.push_margin,
        )

    def _delegate(
        self, request: MotionRequest, problem: MotionProblem, propagator: Propagator, started: float
    ) -> ActionOutcome:
        """Another kind's problem, solved by the fallback planner with the whole budget."""
        if self.fallback == "none":
            raise PlanningError(
                f"{request.action}: 'track' tracks move and push; kind {request.kind!r} needs a fallback planner"
            )
        import physplan

        outcome = physplan.component("motion", self.fallback).create().solve(request, problem, propagator)
        return outcome.model_copy(update={"planning_time": time.perf_counter() - started})

    def _failed(
        self,
        request: MotionRequest,
        problem: MotionProblem,
        propagator: Propagator,
        result: _Result,
        failure: TrackingFailure,
    ) -> ActionOutcome:
        """The fallback's outcome, or the failure as a status when there is no fallback or no budget left."""
        used = result.propagations
        if failure.timed_out:
            return result.finish(ActionStatus.TIMEOUT, message=f"tracking: {failure.reason}")
        remaining = request.budget - used
        if self.fallback == "none" or remaining < 1:
            left = "" if self.fallback == "none" else f"; no budget left for the {self.fallback} fallback"
            return result.finish(ActionStatus.NO_PATH, message=f"tracking: {failure.reason}{left}")
        import physplan

        planner = physplan.component("motion", self.fallback).create()
        propagator.set_state(request.state)
        outcome = planner.solve(request.model_copy(update={"budget": remaining}), problem, propagator)
        said = f": {outcome.message}" if outcome.message else ""
        return outcome.model_copy(
            update={
                "propagations": used + outcome.propagations,
                "planning_time": time.perf_counter() - result.started,
                "message": f"tracking failed ({failure.reason}); fell back to {self.fallback}{said}",
            }
        )


def _move_goal(request: MotionRequest) -> MoveGoal:
    target = request.role("target")
    if target is None:
        raise PlanningError(f"{request.action}: a move needs a 'target' role")
    try:
        return MoveGoal(_planar(request).region(target))
    except KeyError:
        raise PlanningError(f"{request.action}: target {target!r} is not a region of the world") from None


def _push_goal(request: MotionRequest) -> tuple[str, PushGoal]:
    obj = request.role("object")
    critical = request.roles_all("critical")
    if obj is None or not critical:
        raise PlanningError(f"{request.action}: a push needs an 'object' and at least one 'critical' role")
    try:
        return obj, PushGoal(_planar(request), obj, critical)
    except KeyError as exc:
        raise PlanningError(f"{request.action}: {exc.args[0]!r} is not an object or region of the world") from None


def _pose(world: World, state: Sequence[float], obj: str | None) -> tuple[float, float, float]:
    assert obj is not None
    o = world.object_offset(obj)
    return float(state[o]), float(state[o + 1]), float(state[o + 2])


def _start_problem(world: World, state: Sequence[float], pushed: str | None) -> str:
    """Why the start state is invalid ('' when it is fine): robot out of bounds or overlapping a fixed
    obstacle, or the pushed object overlapping one."""
    radius = world.robot.shape.radius
    x, y = state[0], state[1]
    b = world.bounds
    if not b.contains(x, y, margin=radius - 1e-6):
        return f"the robot at ({x:.3f}, {y:.3f}) m is out of bounds"
    walls = [(f.name, footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw)) for f in world.fixed]
    for name, polygon in walls:
        if polygon.distance((x, y)) < radius - 1e-3:
            return f"the robot at ({x:.3f}, {y:.3f}) m overlaps {name}"
    if pushed is not None:
        i = world.movable_index(pushed)
        body = footprint(world.movable[i].shape, *_pose(world, state, pushed))
        for name, polygon in walls:
            if overlap(body, polygon, tol=1e-3):
                return f"{pushed} overlaps {name} at the start"
    return ""


class _Result:
    """Collects what an :class:`ActionOutcome` needs while a solve goes on."""

    def __init__(self, request: MotionRequest, pushed: str | None, started: float) -> None:
        self.request = request
        self.pushed = pushed
        self.started = started
        self.propagations = 0

    def finish(
        self,
        status: ActionStatus,
        *,
        states: Sequence[Sequence[float]] = (),
        controls: Sequence[tuple[float, float]] = (),
        logs: Sequence[StepLog] = (),
        step: float = 0.0,
        message: str = "",
    ) -> ActionOutcome:
        request = self.request
        end = tuple(states[-1]) if states else tuple(request.state)
        return ActionOutcome(
            action=request.action,
            kind=request.kind,
            status=status,
            trajectory=Trajectory(
                states=tuple(tuple(s) for s in states),
                controls=tuple(controls),
                durations=(step,) * len(controls),
            ),
            applications=_applications(_planar(request), states, controls, logs, step),
            end_state=end,
            propagations=self.propagations,
            planning_time=time.perf_counter() - self.started,
            object=self.pushed,
            object_index=None if self.pushed is None else _planar(request).movable_index(self.pushed),
            message=message,
        )


def _applications(
    world: World,
    states: Sequence[Sequence[float]],
    controls: Sequence[tuple[float, float]],
    logs: Sequence[StepLog],
    step: float,
) -> tuple[Application, ...]:
    """One application per maximal run of equal consecutive controls: its force and duration, the
    robot's distance, each movable object's straight-line displacement and contact impulse over it."""
    count = len(world.movable)
    offsets = [world.object_offset(i) for i in range(count)]
    out: list[Application] = []
    first = 0
    while first < len(controls):
        last = first
        while last + 1 < len(controls) and controls[last + 1] == controls[first]:
            last += 1
        begin, end = states[first], states[last + 1]
        run = logs[first : last + 1]
        out.append(
            Application(
                force=controls[first],
                duration=step * (last - first + 1),
                robot_distance=sum(log.robot_distance for log in run),
                displacements=tuple(math.hypot(end[o] - begin[o], end[o + 1] - begin[o + 1]) for o in offsets),
                impulses=tuple(sum(log.impulses[i] for log in run if i < len(log.impulses)) for i in range(count)),
            )
        )
        first = last + 1
    return tuple(out)
