"""The ``track`` motion planner: a deterministic tracking controller, KPIECE1 only as a fallback.

:meth:`TrackingPlanner.solve` checks the request, decides ``invalid`` before
moving anything, freezes what the action cannot touch (every movable object
its problem does not move), and hands the kind-specific work to
:mod:`physplan_tracking.move`, :mod:`~physplan_tracking.push`,
:mod:`~physplan_tracking.pick` or :mod:`~physplan_tracking.place`. Their
controls are a pure function of the request: the seed is not used on that
path at all.

**Retries and fallback.** When a body touches a fixed obstacle the tracker
starts the action over from the request's state with the route planned at
twice, then four times the margin that failed (the controller's prediction
should keep it off walls; this covers what the model does not know). When
that fails too, or tracking fails otherwise (no route, no progress, the robot
stopped short of the goal), it calls the fallback motion planner
(``kpiece1`` by default) through physplan's public API with the request's
state written back into the propagator and what is left of the budget; the
outcome then says so in its ``message`` and counts every attempt's
propagations. A fallback brings KPIECE1's randomness (and its cost scale, see
docs/plugins/tracking.md) back for that action.

**Broken constraints are physics.** A state that breaks one of the problem's
constraints — the core adds one per held object: it must stay in the grip —
ends the action at once with the constraint's status (``slipped``) and the
trajectory up to that state; there is no retry and no fallback (an object too
heavy for the grip is not lifted, whatever moves the robot).

The outcome has the shape every physplan motion planner gives: one
trajectory entry per propagation step, the applications merged from equal
consecutive controls with each movable object's displacement and the
robot's contact impulses, ``object`` and ``object_index`` for a push, a pick
and a place, and ``propagations`` counting every propagator step the solve made.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    ControlProblem,
    Floor,
    MotionProblem,
    MotionRequest,
    StartEstimate,
    StepLog,
    Trajectory,
    World,
    planar,
)
from physplan.plugin.protocols import Propagator

from physplan_tracking.carrier import Carrier
from physplan_tracking.controller import (
    STOP_SPEED,
    ConstraintBroken,
    Driver,
    Dynamics,
    Settings,
    State,
    TrackingFailure,
    release,
)
from physplan_tracking.goals import MoveGoal, PlaceGoal, PushGoal
from physplan_tracking.move import margins, route_move, track_move
from physplan_tracking.pick import pick_done, plan_pick, reach_of, track_pick
from physplan_tracking.place import carry_dynamics, carry_force, place_done, plan_place, track_place
from physplan_tracking.push import plan_push, track_push
from physplan_tracking.shapes import footprint, overlap

__all__ = ["FALLBACKS", "RETRY_FACTORS", "TRACKED", "TrackingPlanner"]


def _planar(request: MotionRequest) -> World:
    """The request's world, which must be planar."""
    return planar(request.world, f"{request.action}: 'track'")


FALLBACKS = ("kpiece1", "none")
"""What a failed tracking falls back to: the ``kpiece1`` motion planner, or nothing."""

TRACKED = frozenset({"move", "push", "pick", "place"})
"""The kinds the tracker plays itself (their roles say where to go, what to push, pick or place)."""

RETRY_FACTORS = (2.0, 4.0)
"""After a fixed obstacle was touched, the action is tracked again with the margin that failed times these."""


@dataclass(frozen=True)
class _Job:
    """What one kind asks of the tracker.

    ``plan(state, margins)`` plans from ``state`` at the first of ``margins`` [m] that allows it and returns
    something with the ``margin`` it used (or raises :class:`TrackingFailure`); ``track(driver, plan)``
    plays it out; ``satisfied(state)`` is the goal test at the start; ``dynamics`` and ``force`` [N] stop
    a robot still moving at the start.
    """

    subject: str | None
    satisfied: Callable[[State], bool]
    plan: Callable[[State, Sequence[float]], Any]
    track: Callable[[Driver, Any], None]
    dynamics: Dynamics
    force: float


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

        ``move``, ``push``, ``pick`` and ``place`` actions are tracked (the
        planner knows what they mean: their roles say where to go and what to
        push, pick or place); any other kind's control problem, and a push
        while the robot holds something, go to the fallback planner whole.
        Never raises for a failed motion: invalid start, no path, timeout and
        a broken constraint (``slipped``) are statuses.
        :raises PlanningError: for a state of the wrong length, a kind without the roles it needs (a move
            without a known ``target`` region, a push without a known ``object`` and ``critical`` region, a
            pick without a known ``object``, a place without a held ``object`` and a known ``to`` region),
            another kind with no fallback, or a control period that is not a whole number of propagation
            steps.
        """
        started = time.perf_counter()
        world = _planar(request)
        action = request.action
        if len(request.state) != world.state_size:
            raise PlanningError(f"{action}: state has {len(request.state)} values, the world needs {world.state_size}")
        if not isinstance(problem, ControlProblem):
            raise PlanningError(f"{action}: 'track' solves control problems, not {problem.family or '?'} ones")
        settings = self._settings(request)
        if request.kind not in TRACKED or (request.kind == "push" and request.held):
            return self._delegate(request, problem, propagator, started)

        moving = set(problem.moving)
        frozen = [body.name for body in world.movable if body.name not in moving]
        propagator.freeze(frozen)
        start = list(map(float, request.state))
        offsets = [world.object_offset(name) for name in frozen]
        for o in offsets:
            start[o + 3] = start[o + 4] = start[o + 5] = 0.0
        job = self._job(request, problem, world, start, settings)
        result = _Result(request, job.subject, started)
        trouble = _start_problem(world, start, [b.name for b in world.movable if b.name in moving])
        if trouble:
            return result.finish(ActionStatus.INVALID, message=trouble)
        if job.satisfied(start):
            return result.finish(ActionStatus.SOLVED, states=[start], message="already satisfied at the start")

        deadline = None if request.time_limit is None else time.perf_counter() + request.time_limit
        tried = margins(self.inflation_margin)
        retries = list(RETRY_FACTORS)
        failed_at: float | None = None
        reasons: list[str] = []
        used = 0
        while True:
            driver = Driver(
                propagator,
                request,
                start,
                offsets,
                budget=request.budget - used,
                deadline=deadline,
                constraints=problem.constraints,
            )
            margin: float | None = None
            try:
                # A robot still moving (after a fallback's action, say) is stopped first, and the route
                # planned from where it stopped: a route from a moving start may be impossible to follow.
                release(driver, job.dynamics, job.force)
                plan = job.plan(driver.state, tried)
                margin = float(plan.margin)
                job.track(driver, plan)
            except ConstraintBroken as broken:
                result.propagations = used + driver.used
                return result.finish(
                    broken.constraint.status,
                    states=driver.states,
                    controls=driver.controls,
                    logs=driver.logs,
                    step=request.step_size,
                    message=f"tracking: {broken.reason}{_why_slipped(world, request, driver.states[broken.index])}",
                )
            except TrackingFailure as failure:
                used += driver.used
                if failure.touched and margin is not None and failed_at is None:
                    failed_at = margin
                if failure.touched and failed_at and retries and not failure.timed_out:
                    reasons.append(f"{failure.reason} (margin {margin:g} m)")
                    tried = (failed_at * retries.pop(0),)
                    continue
                result.propagations = used
                if reasons:
                    failure.reason = "; ".join([*reasons, f"{failure.reason} (margin {tried[0]:g} m)"])
                return self._failed(request, problem, propagator, result, failure)
            result.propagations = used + driver.used
            message = f"tracked with margin {margin:g} m after: {'; '.join(reasons)}" if reasons else ""
            return result.finish(
                ActionStatus.SOLVED,
                states=driver.states,
                controls=driver.controls,
                logs=driver.logs,
                step=request.step_size,
                message=message,
            )

    # -- the kinds ---------------------------------------------------------------

    def _job(
        self, request: MotionRequest, problem: ControlProblem, world: World, start: State, settings: Settings
    ) -> _Job:
        """What ``request``'s kind asks of the tracker, from ``start``."""
        robot = world.robot
        bare = Dynamics(robot.mass, robot.drag)
        held = [g.object for g in request.held]
        if request.kind == "move":
            goal = _move_goal(request)
            carrier = Carrier.of(world, start, held)
            dynamics = carry_dynamics(world, request.held) if held else bare
            force = carry_force(world, request.held, self.nominal_speed) if held else robot.max_force
            others = [b.name for b in world.movable if b.name not in held]

            def plan_move(state: State, tried: Sequence[float]) -> Any:
                travel = route_move(
                    world, state, goal, margins=tried, depth=self.goal_depth, carrier=carrier, obstacles=others
                )
                if travel is None:
                    raise TrackingFailure(f"no visibility path into region {goal.region.name!r}")
                return travel

            return _Job(
                subject=None,
                satisfied=lambda state: (
                    goal.reached(state[0], state[1]) and math.hypot(state[2], state[3]) <= STOP_SPEED
                ),
                plan=plan_move,
                track=lambda driver, travel: track_move(
                    driver,
                    world,
                    goal,
                    travel,
                    settings,
                    carrier=carrier,
                    dynamics=dynamics,
                    max_force=force,
                    objects=others,
                ),
                dynamics=dynamics,
                force=force,
            )
        if request.kind == "push":
            pushed, push_goal = _push_goal(request)
            # The push kind refused a box too heavy to slide before this planner was called.
            sliding = world.sliding_force(pushed)

            def plan_pushing(state: State, tried: Sequence[float]) -> Any:
                plan = plan_push(world, state, pushed, push_goal, margins=tried, push_margin=self.push_margin)
                if plan is None:
                    raise TrackingFailure(f"no face of {pushed} can be reached and pushed out of the critical regions")
                return plan

            return _Job(
                subject=pushed,
                satisfied=lambda state: push_goal.clear(*_pose(world, state, pushed)),
                plan=plan_pushing,
                track=lambda driver, plan: track_push(
                    driver, world, obj=pushed, goal=push_goal, plan=plan, settings=settings, sliding_force=sliding
                ),
                dynamics=bare,
                force=robot.max_force,
            )
        obj = _object(request)
        if request.kind == "pick":

            def plan_picking(state: State, tried: Sequence[float]) -> Any:
                reach = reach_of(problem, world, state, obj)
                plan = plan_pick(world, state, obj, reach=reach, margins=tried)
                if plan is None:
                    raise TrackingFailure(f"no face of {obj} can be reached")
                return plan

            return _Job(
                subject=obj,
                satisfied=pick_done(problem),
                plan=plan_picking,
                track=lambda driver, plan: track_pick(driver, world, problem, plan, settings, what=obj),
                dynamics=bare,
                force=robot.max_force,
            )
        place_goal = _place_goal(request, obj, held)
        carrier = Carrier.of(world, start, held)
        dynamics = carry_dynamics(world, request.held)
        force = carry_force(world, request.held, self.nominal_speed)
        where = f"{obj} inside region {place_goal.region.name!r}"

        def plan_placing(state: State, tried: Sequence[float]) -> Any:
            travel = plan_place(
                world, state, obj, place_goal, carrier=carrier, held=held, margins=tried, depth=self.goal_depth
            )
            if travel is None:
                raise TrackingFailure(f"no route carries {where}")
            return travel

        return _Job(
            subject=obj,
            satisfied=place_done(problem),
            plan=plan_placing,
            track=lambda driver, travel: track_place(
                driver, world, problem, travel, settings, carrier=carrier, held=request.held, what=where
            ),
            dynamics=dynamics,
            force=force,
        )

    def floor(self, request: MotionRequest, start: StartEstimate) -> Floor:
        """What ``request``'s action costs at least from any state ``start`` allows, and where it ends
        (:class:`~physplan.plugin.protocols.CostFloors`; the bounds are :mod:`physplan_tracking.floors`').

        Only ``move`` and ``push`` have floors (their terms at the nominal speeds and control period);
        any other kind's action is the fallback's, with floor 0 and nothing known of its end.
        """
        from physplan_tracking.floors import move_floor, push_floor

        if request.kind == "move":
            return move_floor(request, start, speed=self.nominal_speed, period=self.control_period)
        if request.kind == "push":
            critical = request.roles_all("critical")
            return push_floor(
                request,
                start,
                period=self.control_period,
                push_margin=self.push_margin,
                margin=self.inflation_margin,
                critical=critical,
            )
        return Floor({}, StartEstimate(state=start.state, exact=False, robot=(), moved=None))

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
                f"{request.action}: 'track' tracks {', '.join(sorted(TRACKED))} (a push with empty hands); "
                f"kind {request.kind!r} needs a fallback planner"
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


def _object(request: MotionRequest) -> str:
    obj = request.role("object")
    if obj is None:
        raise PlanningError(f"{request.action}: a {request.kind} needs an 'object' role")
    try:
        _planar(request).movable_index(obj)
    except KeyError:
        raise PlanningError(f"{request.action}: {obj!r} is not a movable object of the world") from None
    return obj


def _place_goal(request: MotionRequest, obj: str, held: Sequence[str]) -> PlaceGoal:
    target = request.role("to")
    if target is None:
        raise PlanningError(f"{request.action}: a place needs a 'to' role (the placement region)")
    if obj not in held:
        raise PlanningError(f"{request.action}: the robot does not hold {obj}")
    try:
        return PlaceGoal(_planar(request), target)
    except KeyError:
        raise PlanningError(f"{request.action}: {target!r} is not a region of the world") from None


def _why_slipped(world: World, request: MotionRequest, state: Sequence[float]) -> str:
    """What a state that broke a grip says: how far each drifted object is from its grip offset, and whether
    its weight let the grip lift it at all ('' when no held object drifted)."""
    parts = []
    for grip in request.held:
        o = world.object_offset(grip.object)
        drift = math.hypot(state[o] - state[0] - grip.offset[0], state[o + 1] - state[1] - grip.offset[1])
        if drift <= grip.tolerance:
            continue
        weight = world.movable[world.movable_index(grip.object)].mass * world.gravity
        why = (
            f"its weight {weight:.3g} N exceeds the grip's {grip.max_force:.3g} N: it was never lifted"
            if weight >= grip.max_force
            else f"the grip holds {math.sqrt(grip.max_force**2 - weight**2):.3g} N in the plane"
        )
        parts.append(f"{grip.object} {100 * drift:.1f} cm from its grip offset ({why})")
    return f": {'; '.join(parts)}" if parts else ""


def _pose(world: World, state: Sequence[float], obj: str | None) -> tuple[float, float, float]:
    assert obj is not None
    o = world.object_offset(obj)
    return float(state[o]), float(state[o + 1]), float(state[o + 2])


def _start_problem(world: World, state: Sequence[float], moving: Sequence[str]) -> str:
    """Why the start state is invalid ('' when it is fine): robot out of bounds or overlapping a fixed
    obstacle, or an object the action moves overlapping one."""
    radius = world.robot.shape.radius
    x, y = state[0], state[1]
    b = world.bounds
    if not b.contains(x, y, margin=radius - 1e-6):
        return f"the robot at ({x:.3f}, {y:.3f}) m is out of bounds"
    walls = [(f.name, footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw)) for f in world.fixed]
    for name, polygon in walls:
        if polygon.distance((x, y)) < radius - 1e-3:
            return f"the robot at ({x:.3f}, {y:.3f}) m overlaps {name}"
    for obj in moving:
        i = world.movable_index(obj)
        body = footprint(world.movable[i].shape, *_pose(world, state, obj))
        for name, polygon in walls:
            if overlap(body, polygon, tol=1e-3):
                return f"{obj} overlaps {name} at the start"
    return ""


class _Result:
    """Collects what an :class:`ActionOutcome` needs while a solve goes on."""

    def __init__(self, request: MotionRequest, subject: str | None, started: float) -> None:
        self.request = request
        self.subject = subject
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
            object=self.subject,
            object_index=None if self.subject is None else _planar(request).movable_index(self.subject),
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
