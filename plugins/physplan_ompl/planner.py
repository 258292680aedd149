"""Kinodynamic planning of one action's control problem with OMPL's control planners over a propagator.

One :meth:`OmplMotionPlanner.solve` call turns the
:class:`~physplan.ControlProblem` an action kind posed (``move``, ``push``, a
third party's ``pull``: the planner names none of them) into an OMPL control
problem, solves it under a propagation budget, and plays the solution back
through the propagator to log the physics of every control.

The problem (docs/architecture.md, "Motion planning per action"):

* **State space**: the robot ``(x, y, vx, vy)`` plus each object the problem
  moves, ``(x, y, yaw, vx, vy, wz)``; every other movable object is frozen by
  the propagator and stays an obstacle. One extra coordinate, a 0/1 *contact
  flag*, records that the propagate which produced the state touched a fixed
  obstacle: OMPL copies states freely, so the flag has to live in the state for
  the validity checker to see it. Valid states all have flag 0, so it does not
  affect distances between them.
* **Control space**: a planar force (fx, fy) [N], sampled in the square
  ±max_force and clipped to the disc |f| <= max_force before it is applied; the
  clipped force is what the trajectory records.
* **Goal**: the problem's goal distance with threshold ``goal_tolerance``.
* **Validity**: contact flag clear, robot speed at most ``max_speed``, robot
  disc and every moving object's footprint inside the world bounds and clear
  of every fixed obstacle (the propagator's ``touched_fixed`` covers the
  sub-steps, the geometric test the state itself).
* **Projection** (KPIECE1, EST, PDST): C++ orthogonal projection on the
  coordinates the problem names (a move: robot (x, y); a push: object x,
  object y, robot x), with cells of ``cell_size`` (a Python projection would
  silently be replaced); the ``projection`` option overrides them.
* **Termination**: after ``request.budget`` propagator calls (reproducible), or
  at ``request.time_limit`` seconds of wall time when one is given.

The outcome's trajectory has one entry per propagation step (``step_size``
seconds): each piece of the solution path restarts from the planner's stored
state (the truth; an open-loop replay of pushes drifts), the steps inside it
come from re-running the piece's control, and each piece ends on the
planner's next stored state. Its applications merge maximal runs of equal
consecutive controls (docs/architecture.md, "Costs and how a path is cut"). Frozen objects keep their positions
with zero velocity in every state of the outcome. ``propagations`` counts the search's propagator calls only, not the
play-back.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from physplan.errors import NotAvailableError, PhysicsError, PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    Constraint,
    ControlProblem,
    ConvexShape,
    MotionProblem,
    MotionRequest,
    StepLog,
    Trajectory,
    World,
    disc_polygon_clearance,
    penetration_depth,
    planar,
    shape_at,
)
from physplan.plugin.protocols import Propagator

__all__ = ["ALGORITHMS", "COORDINATES", "OmplMotionPlanner"]


def _planar(request: MotionRequest) -> World:
    """The request's world, which must be planar."""
    return planar(request.world, f"{request.action}: OMPL's control planners")


ALGORITHMS: dict[str, str] = {
    "kpiece1": "KPIECE1",
    "rrt": "RRT",
    "sst": "SST",
    "est": "EST",
    "pdst": "PDST",
}
"""physplan name → OMPL control planner class."""

COORDINATES: dict[str, int] = {
    "robot_x": 0,
    "robot_y": 1,
    "robot_vx": 2,
    "robot_vy": 3,
    "object_x": 4,
    "object_y": 5,
    "object_yaw": 6,
}
"""Coordinates of the planner's state a projection may keep → their index in it (``object_*``: the first
object the problem moves)."""

_ROBOT_SLOTS = (0, 1, 2, 3)
_FLAG_INVALID = 1.0


@dataclass(frozen=True)
class _Obstacle:
    polygon: tuple[tuple[float, float], ...]
    cx: float
    cy: float
    radius: float


class _Geometry:
    """Bounds and fixed-obstacle tests for the robot and the objects the problem moves."""

    def __init__(self, world: World, moving: Sequence[str], max_speed: float | None) -> None:
        self.bounds = world.bounds
        self.max_speed = math.inf if max_speed is None else max_speed
        self.radius = world.robot.shape.radius
        self.obstacles: list[_Obstacle] = []
        for body in world.fixed:
            polygon = shape_at(body.shape, body.pose)
            cx = sum(p[0] for p in polygon) / len(polygon)
            cy = sum(p[1] for p in polygon) / len(polygon)
            radius = max(math.hypot(px - cx, py - cy) for px, py in polygon)
            self.obstacles.append(_Obstacle(polygon, cx, cy, radius))
        self.moving = tuple(ConvexShape(world.movable[world.movable_index(name)].shape) for name in moving)

    def robot_ok(self, x: float, y: float) -> bool:
        """Robot disc at (x, y) [m] inside the bounds and clear of every fixed obstacle."""
        r = self.radius
        b = self.bounds
        if not (b.x_min + r <= x <= b.x_max - r and b.y_min + r <= y <= b.y_max - r):
            return False
        for ob in self.obstacles:
            if math.hypot(x - ob.cx, y - ob.cy) > ob.radius + r:
                continue
            if disc_polygon_clearance(x, y, r, ob.polygon) < 0.0:
                return False
        return True

    def object_ok(self, k: int, x: float, y: float, yaw: float) -> bool:
        """Moving object ``k``'s footprint at (x, y, yaw) inside the bounds and not overlapping a fixed obstacle."""
        shape = self.moving[k]
        corners = shape.placed(x, y, yaw)
        b = self.bounds
        for px, py in corners:
            if not (b.x_min <= px <= b.x_max and b.y_min <= py <= b.y_max):
                return False
        reach = shape.bounding_radius
        for ob in self.obstacles:
            if math.hypot(x - ob.cx, y - ob.cy) > ob.radius + reach:
                continue
            if penetration_depth(corners, ob.polygon) > 0.0:
                return False
        return True


class _Layout:
    """Maps the planner's reduced state onto the propagator's full state vector.

    The reduced state is the robot's four entries, then six per moving object;
    ``object_offsets[k]`` is where moving object ``k`` starts in it.
    """

    def __init__(self, request: MotionRequest, moving: Sequence[str]) -> None:
        world = _planar(request)
        slots = list(_ROBOT_SLOTS)
        self.object_offsets: tuple[int, ...] = ()
        for name in moving:
            offset = world.object_offset(name)
            self.object_offsets = (*self.object_offsets, len(slots))
            slots.extend(range(offset, offset + 6))
        self.slots: tuple[int, ...] = tuple(slots)
        base = [float(v) for v in request.state]
        # Frozen bodies do not move during the action: their velocities are zero.
        for i in range(len(world.movable)):
            if world.movable[i].name not in moving:
                o = world.object_offset(i)
                base[o + 3] = base[o + 4] = base[o + 5] = 0.0
        self.base = base
        self.dim = len(self.slots)

    def reduced_index(self, full: int) -> int:
        """Where full-state entry ``full`` is in the reduced state; ``ValueError`` if it is not in it."""
        return self.slots.index(full)

    def reduce(self, full: Sequence[float]) -> list[float]:
        return [float(full[i]) for i in self.slots]

    def expand(self, reduced: Sequence[float]) -> list[float]:
        full = list(self.base)
        for k, i in enumerate(self.slots):
            full[i] = float(reduced[k])
        return full


def _clip(fx: float, fy: float, limit: float) -> tuple[float, float]:
    norm = math.hypot(fx, fy)
    if norm > limit:
        scale = limit / norm
        return fx * scale, fy * scale
    return fx, fy


class OmplMotionPlanner:
    """A :class:`~physplan.plugin.protocols.MotionPlanner` over one OMPL control planner.

    :param algorithm: one of :data:`ALGORITHMS` (``kpiece1``, ``rrt``, ``sst``, ``est``, ``pdst``).
    :param goal_tolerance: goal threshold [m] on the goal distance (must be > 0).
    :param cell_size: KPIECE/EST/PDST projection cell size [m].
    :param projection: coordinates every projection keeps (names of :data:`COORDINATES`), instead of those
        the problem names; None (the default): the problem's.
    :param max_speed: robot speed limit [m/s] of a valid state, None for none.
        Without it the robot ends a move at up to its terminal speed (8 m/s in
        two-rooms) and the next action often starts too fast to avoid a wall.
    :param quiet: silence OMPL's informational log lines.

    The defaults (0.05 m cells, 1 m/s) were tuned on two-rooms plans A and B
    with both bundled propagators (``benchmarks/motion.py``): coarser cells
    left some pushes unsolved within 20k propagations.

    The instance holds plain settings only, so it pickles; OMPL objects live
    inside one :meth:`solve` call.
    """

    def __init__(
        self,
        algorithm: str = "kpiece1",
        *,
        goal_tolerance: float = 1e-3,
        cell_size: float = 0.05,
        projection: Sequence[str] | None = None,
        max_speed: float | None = 1.0,
        quiet: bool = True,
    ) -> None:
        if algorithm not in ALGORITHMS:
            raise PlanningError(f"unknown OMPL planner {algorithm!r}; known: {', '.join(ALGORITHMS)}")
        if not goal_tolerance > 0:
            raise PlanningError(f"goal_tolerance must be > 0 m, got {goal_tolerance!r}")
        if not cell_size > 0:
            raise PlanningError(f"cell_size must be > 0 m, got {cell_size!r}")
        if max_speed is not None and not max_speed > 0:
            raise PlanningError(f"max_speed must be > 0 m/s or None, got {max_speed!r}")
        _require_constructor(algorithm)
        self.algorithm = algorithm
        self.goal_tolerance = goal_tolerance
        self.cell_size = cell_size
        for name in projection or ():
            if name not in COORDINATES:
                raise PlanningError(f"unknown projection coordinate {name!r}; known: {', '.join(COORDINATES)}")
        self.projection = None if projection is None else tuple(projection)
        self.max_speed = max_speed
        self.quiet = quiet

    # -- the protocol ----------------------------------------------------------

    def solve(self, request: MotionRequest, problem: MotionProblem, propagator: Propagator) -> ActionOutcome:
        """Solve ``problem`` (a :class:`~physplan.ControlProblem`) from ``request.state`` with ``propagator``.

        Never raises for a failed search: an invalid start, no path and a
        timeout are statuses. :raises PlanningError: for a problem of another
        family, or a projection that names an object when the problem moves none.
        """
        started = time.perf_counter()
        world = _planar(request)
        if not isinstance(problem, ControlProblem):
            raise PlanningError(
                f"{request.action}: OMPL's control planners solve control problems, not {problem.family or '?'} ones"
            )
        if len(request.state) != world.state_size:
            raise PlanningError(
                f"{request.action}: state has {len(request.state)} values, the world needs {world.state_size}"
            )
        outcome = _Outcome(request, problem.subject, started)
        moving = tuple(problem.moving)
        propagator.freeze([body.name for body in world.movable if body.name not in moving])

        layout = _Layout(request, moving)
        geometry = _Geometry(world, moving, self.max_speed)
        projection = self._projection(request, problem, layout)

        def goal_distance(reduced: Sequence[float]) -> float:
            return float(problem.distance(layout.expand(reduced)))

        start = layout.reduce(layout.base)
        if not _state_ok(start, geometry, layout):
            return outcome.finish(ActionStatus.INVALID, message="the start state is out of bounds or touches a wall")
        if goal_distance(start) < self.goal_tolerance:
            return outcome.finish(ActionStatus.SOLVED, states=[layout.base], message="already satisfied at the start")
        return self._search(
            request,
            propagator=propagator,
            layout=layout,
            geometry=geometry,
            goal_distance=goal_distance,
            projection=projection,
            constraints=problem.constraints,
            outcome=outcome,
        )

    # -- pieces ----------------------------------------------------------------

    def _projection(self, request: MotionRequest, problem: ControlProblem, layout: _Layout) -> list[int]:
        """The reduced-state coordinates to project on: the option's names, else the problem's entries."""
        if self.projection is not None:
            if not layout.object_offsets and any(name.startswith("object") for name in self.projection):
                raise PlanningError(
                    f"{request.action}: projection {list(self.projection)} names an object, but the problem moves none"
                )
            return [COORDINATES[name] for name in self.projection]
        try:
            return [layout.reduced_index(entry) for entry in problem.projection]
        except ValueError:
            raise PlanningError(
                f"{request.action}: the problem projects on state entries {list(problem.projection)}, "
                "some of which it does not move"
            ) from None

    def _search(
        self,
        request: MotionRequest,
        *,
        propagator: Propagator,
        layout: _Layout,
        geometry: _Geometry,
        goal_distance: Callable[[Sequence[float]], float],
        projection: Sequence[int],
        constraints: Sequence[Constraint],
        outcome: _Outcome,
    ) -> ActionOutcome:
        import ompl.base as ob

        problem = _ControlProblem(
            self,
            request,
            propagator=propagator,
            layout=layout,
            geometry=geometry,
            goal_distance=goal_distance,
            projection=projection,
            constraints=constraints,
        )
        budget = request.budget
        time_limit = request.time_limit
        began = time.perf_counter()
        timed_out = False

        def stop() -> bool:
            nonlocal timed_out
            if problem.calls >= budget:
                return True
            if time_limit is not None and time.perf_counter() - began >= time_limit:
                timed_out = True
                return True
            return False

        status = problem.setup.solve(ob.PlannerTerminationCondition(stop))
        outcome.propagations = problem.calls
        exact = status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION and problem.setup.haveExactSolutionPath()
        if not exact:
            if timed_out:
                message = f"no path within {time_limit:g} s ({problem.calls} propagations){problem.diverged()}"
                return outcome.finish(ActionStatus.TIMEOUT, message=message)
            failed, why = problem.blame()
            message = f"no path within the budget of {budget} propagations{problem.diverged()}{why}"
            return outcome.finish(failed, message=message)
        states, pieces = problem.solution()
        if goal_distance(states[-1]) >= self.goal_tolerance:  # defensive: OMPL said exact
            return outcome.finish(ActionStatus.NO_PATH, message="the planner's path does not reach the goal")
        return _play_back(request, propagator=propagator, layout=layout, states=states, pieces=pieces, outcome=outcome)


class _ControlProblem:
    """One action as an OMPL control problem: spaces, propagation, validity, goal, start and planner.

    The propagation callback counts its calls (the budget) and writes the
    contact flag of the state it produces (see the module docs).
    """

    def __init__(
        self,
        planner: OmplMotionPlanner,
        request: MotionRequest,
        *,
        propagator: Propagator,
        layout: _Layout,
        geometry: _Geometry,
        goal_distance: Callable[[Sequence[float]], float],
        projection: Sequence[int],
        constraints: Sequence[Constraint] = (),
    ) -> None:
        import ompl.base as ob
        import ompl.control as oc
        import ompl.util as ou

        self.constraints = tuple(constraints)
        self.rejected = 0
        """States the validity checker refused, for any reason."""
        self.broken = [0] * len(self.constraints)
        """States each constraint refused."""

        if planner.quiet:
            ou.setLogLevel(ou.LOG_ERROR)
        # Re-seeding makes OMPL complain that sampling already started; it is
        # still deterministic (seeding per action is what makes runs repeat), so hide that one message.
        level = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_NONE)
        ou.RNG.setSeed(request.seed)
        ou.setLogLevel(level)
        self.request = request
        self.calls = 0
        self.non_finite = 0
        self.first_non_finite = ""
        self.limit = _planar(request).robot.max_force
        dim = self.dim = layout.dim
        space = ob.RealVectorStateSpace(dim + 1)
        space.setBounds(_state_bounds(ob, _planar(request), layout, planner.max_speed))
        controls = oc.RealVectorControlSpace(space, 2)
        force_bounds = ob.RealVectorBounds(2)
        force_bounds.setLow(-self.limit)
        force_bounds.setHigh(self.limit)
        controls.setBounds(force_bounds)
        projected = list(projection)
        space.registerDefaultProjection(
            ob.RealVectorOrthogonalProjectionEvaluator(space, [planner.cell_size] * len(projected), projected)
        )
        setup = self.setup = oc.SimpleSetup(controls)
        info = setup.getSpaceInformation()
        info.setPropagationStepSize(request.step_size)
        shortest = request.min_control_steps
        info.setMinMaxControlDuration(shortest, max(shortest, request.max_control_steps))
        setup.setStatePropagator(self._propagator(propagator, layout))
        setup.setStateValidityChecker(lambda state: self._valid(state, geometry, layout))

        class _Goal(ob.GoalRegion):  # type: ignore[misc]
            def distanceGoal(self, state: object) -> float:  # OMPL's name
                return float(goal_distance([state[i] for i in range(dim)]))  # type: ignore[index]

        goal = _Goal(info)
        goal.setThreshold(planner.goal_tolerance)
        setup.setGoal(goal)
        start = space.allocState()
        for i, value in enumerate(layout.reduce(layout.base)):
            start[i] = value
        start[dim] = 0.0
        setup.setStartState(start)
        setup.setPlanner(getattr(oc, ALGORITHMS[planner.algorithm])(info))

    def _propagator(self, propagator: Propagator, layout: _Layout) -> Callable[[object, object, float, object], None]:
        dim, limit = self.dim, self.limit

        def propagate(start: object, control: object, duration: float, result: object) -> None:
            self.calls += 1
            reduced = [start[i] for i in range(dim)]  # type: ignore[index]  # read all before writing
            fx, fy = _clip(control[0], control[1], limit)  # type: ignore[index]
            propagator.set_state(layout.expand(reduced))
            try:
                log = propagator.step((fx, fy), duration)
            except PhysicsError as exc:  # the engine diverged from this state: an invalid state, named later
                self.note_non_finite((), layout, str(exc))
                for i in range(dim):
                    result[i] = reduced[i]  # type: ignore[index]
                result[dim] = _FLAG_INVALID  # type: ignore[index]
                return
            full = propagator.get_state()
            values = [float(full[i]) for i in layout.slots]
            finite = all(math.isfinite(v) for v in values)
            if not finite:
                self.note_non_finite(values, layout)
            if log.touched_fixed or not finite:
                for i in range(dim):
                    result[i] = reduced[i]  # type: ignore[index]
                result[dim] = _FLAG_INVALID  # type: ignore[index]
                return
            for i in range(dim):
                result[i] = values[i]  # type: ignore[index]
            result[dim] = 0.0  # type: ignore[index]

        return propagate

    def note_non_finite(self, values: Sequence[float], layout: _Layout, why: str = "") -> None:
        """Count a propagate that produced a non-finite state (or whose step failed, ``why``); remember the first."""
        self.non_finite += 1
        if self.first_non_finite:
            return
        if why:
            self.first_non_finite = why
            return
        k = next(i for i, v in enumerate(values) if not math.isfinite(v))
        entry = layout.slots[k]
        self.first_non_finite = f"entry {entry} ({_planar(self.request).state_owner(entry)}) = {values[k]!r}"

    def diverged(self) -> str:
        """A sentence for a failure message when the propagator produced non-finite states ('' if it never did)."""
        if not self.non_finite:
            return ""
        return (
            f"; the propagator returned a non-finite state in {self.non_finite} of {self.calls} propagations "
            f"(first: {self.first_non_finite})"
        )

    def _valid(self, state: object, geometry: _Geometry, layout: _Layout) -> bool:
        dim = self.dim
        reduced = [state[i] for i in range(dim)]  # type: ignore[index]
        if state[dim] > 0.5 or not _state_ok(reduced, geometry, layout):  # type: ignore[index]
            self.rejected += 1
            return False
        if self.constraints:
            full = layout.expand(reduced)
            for k, constraint in enumerate(self.constraints):
                if not constraint.valid(full):
                    self.broken[k] += 1
                    self.rejected += 1
                    return False
        return True

    def blame(self) -> tuple[ActionStatus, str]:
        """The status of a failed search and a sentence for its message: a constraint that refused at least half
        the states the search refused is what kept it from the goal (a held object slipped)."""
        if not self.rejected or not self.constraints:
            return ActionStatus.NO_PATH, ""
        k = max(range(len(self.constraints)), key=self.broken.__getitem__)
        if 2 * self.broken[k] < self.rejected:
            return ActionStatus.NO_PATH, ""
        constraint = self.constraints[k]
        share = 100 * self.broken[k] / self.rejected
        return constraint.status, f"; {constraint.name} in {share:.0f} % of the states the search refused"

    def solution(self) -> tuple[list[list[float]], list[tuple[tuple[float, float], int]]]:
        """The solution path's states (reduced) and its pieces: (clipped force, number of steps)."""
        path = self.setup.getSolutionPath()
        dim, limit, step = self.dim, self.limit, self.request.step_size
        states = [[path.getState(k)[i] for i in range(dim)] for k in range(path.getStateCount())]
        pieces = [
            (
                _clip(path.getControl(k)[0], path.getControl(k)[1], limit),
                max(1, round(path.getControlDuration(k) / step)),
            )
            for k in range(path.getControlCount())
        ]
        return states, pieces


_CONSTRUCTIBLE: dict[str, bool] = {}


def _constructible(algorithm: str) -> bool:
    """Whether the installed OMPL bindings can build the control planner ``algorithm`` (cached)."""
    if algorithm not in _CONSTRUCTIBLE:
        import ompl.base as ob
        import ompl.control as oc

        space = ob.RealVectorStateSpace(1)
        bounds = ob.RealVectorBounds(1)
        bounds.setLow(0.0)
        bounds.setHigh(1.0)
        space.setBounds(bounds)
        controls = oc.RealVectorControlSpace(space, 1)
        controls.setBounds(bounds)
        try:
            getattr(oc, ALGORITHMS[algorithm])(oc.SpaceInformation(space, controls))
            _CONSTRUCTIBLE[algorithm] = True
        except (TypeError, AttributeError):
            _CONSTRUCTIBLE[algorithm] = False
    return _CONSTRUCTIBLE[algorithm]


def unavailable_reason(algorithm: str) -> str:
    """Why the installed OMPL bindings cannot build the control planner ``algorithm`` ('' when they can).

    OMPL 2.0.1's Python bindings declare ``SST`` and ``PDST`` without a
    constructor; a later release may add them, so this is probed, not assumed.
    """
    if _constructible(algorithm):
        return ""
    return f"the installed OMPL Python bindings cannot construct ompl.control.{ALGORITHMS[algorithm]}"


def _require_constructor(algorithm: str) -> None:
    """Raise :class:`NotAvailableError` when the installed OMPL bindings cannot build ``algorithm``."""
    reason = unavailable_reason(algorithm)
    if reason:
        working = ", ".join(name for name in ALGORITHMS if _constructible(name))
        raise NotAvailableError(f"motion planner {algorithm!r}: {reason}; use one of: {working}")


def _state_ok(reduced: Sequence[float], geometry: _Geometry, layout: _Layout) -> bool:
    if math.hypot(reduced[2], reduced[3]) > geometry.max_speed:
        return False
    if not geometry.robot_ok(reduced[0], reduced[1]):
        return False
    for k, o in enumerate(layout.object_offsets):
        if not geometry.object_ok(k, reduced[o], reduced[o + 1], reduced[o + 2]):
            return False
    return True


def _state_bounds(ob: object, world: World, layout: _Layout, max_speed: float | None) -> object:
    """Bounds of every coordinate: positions from the world, speeds (the robot's capped by
    ``max_speed``), the flag in [0, 1]."""
    robot = world.robot
    # Terminal speed under full force and drag, or 5 s of full thrust without drag.
    speed = robot.max_force / robot.drag if robot.drag > 0 else 5.0 * robot.max_force / robot.mass
    speed = max(1.0, 2.0 * speed)
    robot_speed = min(speed, max_speed) if max_speed is not None else speed
    b = world.bounds
    low = [b.x_min, b.y_min, -robot_speed, -robot_speed]
    high = [b.x_max, b.y_max, robot_speed, robot_speed]
    for o in layout.object_offsets:
        yaw = layout.base[layout.slots[o + 2]]
        low += [b.x_min, b.y_min, yaw - 4 * math.pi, -speed, -speed, -50.0]
        high += [b.x_max, b.y_max, yaw + 4 * math.pi, speed, speed, 50.0]
    low.append(0.0)
    high.append(1.0)
    bounds = ob.RealVectorBounds(len(low))  # type: ignore[attr-defined]
    for i, (lo, hi) in enumerate(zip(low, high, strict=True)):
        bounds.setLow(i, lo)
        bounds.setHigh(i, hi)
    return bounds


class _Outcome:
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
        durations: Sequence[float] = (),
        applications: Sequence[Application] = (),
        message: str = "",
    ) -> ActionOutcome:
        request = self.request
        end = tuple(states[-1]) if states else tuple(request.state)
        return ActionOutcome(
            action=request.action,
            kind=request.kind,
            status=status,
            trajectory=Trajectory(
                states=tuple(tuple(s) for s in states), controls=tuple(controls), durations=tuple(durations)
            ),
            applications=tuple(applications),
            end_state=end,
            propagations=self.propagations,
            planning_time=time.perf_counter() - self.started,
            object=self.subject,
            object_index=None if self.subject is None else _planar(request).movable_index(self.subject),
            message=message,
        )


def _play_back(
    request: MotionRequest,
    *,
    propagator: Propagator,
    layout: _Layout,
    states: Sequence[Sequence[float]],
    pieces: Sequence[tuple[tuple[float, float], int]],
    outcome: _Outcome,
) -> ActionOutcome:
    """Re-run each piece of the solution from the planner's own state, one step at a time.

    The planner's states are the truth (pushing is chaotic: an open-loop replay
    drifts), so each piece restarts from its stored state and ends on the next
    stored state; the steps in between come from the propagator, with their logs.
    """
    step = request.step_size
    full_states = [layout.expand(states[0])]
    controls: list[tuple[float, float]] = []
    logs: list[StepLog] = []
    for k, (force, steps) in enumerate(pieces):
        propagator.set_state(layout.expand(states[k]))
        for j in range(steps):
            logs.append(propagator.step(force, step))
            if j == steps - 1:
                full_states.append(layout.expand(states[k + 1]))
            else:
                full_states.append(layout.expand(layout.reduce(propagator.get_state().tolist())))
            controls.append(force)
    applications = _applications(_planar(request), full_states, controls, logs, step)
    return outcome.finish(
        ActionStatus.SOLVED,
        states=full_states,
        controls=controls,
        durations=[step] * len(controls),
        applications=applications,
    )


def _applications(
    world: World,
    states: Sequence[Sequence[float]],
    controls: Sequence[tuple[float, float]],
    logs: Sequence[StepLog],
    step: float,
) -> list[Application]:
    """Merge maximal runs of equal consecutive controls into applications (docs/architecture.md, "Costs")."""
    count = len(world.movable)
    result: list[Application] = []
    first = 0
    while first < len(controls):
        last = first
        while last + 1 < len(controls) and controls[last + 1] == controls[first]:
            last += 1
        run = logs[first : last + 1]
        begin, end = states[first], states[last + 1]
        displacements = tuple(
            math.hypot(end[o] - begin[o], end[o + 1] - begin[o + 1])
            for o in (world.object_offset(i) for i in range(count))
        )
        impulses = tuple(sum(log.impulses[i] for log in run if i < len(log.impulses)) for i in range(count))
        result.append(
            Application(
                force=controls[first],
                duration=step * (last - first + 1),
                robot_distance=sum(log.robot_distance for log in run),
                displacements=displacements,
                impulses=impulses,
            )
        )
        first = last + 1
    return result
