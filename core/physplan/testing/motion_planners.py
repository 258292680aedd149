"""Conformance kit for :class:`~physplan.plugin.protocols.MotionPlanner` implementations.

A motion planner (the bundled OMPL ones, ``kpiece1``, ``rrt``, ``est``, or a
third party's) proves it keeps the contract of "Motion planning per action"
(``docs/plugins/motion-planner.md``) with these checks. They need a factory that returns
a fresh planner; the worlds and requests are built here, their motion problems
are posed by the installed action kinds ``move`` and ``push`` (looked up by
name, as the core does), and the physics is the reference propagator
(``pymunk``, looked up by name) unless another propagator factory is given.

Use from pytest, one test per check::

    from physplan.testing.motion_planners import conformance_tests
    from my_planner import MyMotionPlanner

    test_my_planner = conformance_tests(MyMotionPlanner)

or ``MotionPlannerConformance(MyMotionPlanner).run_all()``. A failed check
raises :class:`AssertionError`; a check that cannot run (no propagator
installed) raises :class:`unittest.SkipTest`, and so does every check of a
planner whose factory raises :class:`~physplan.NotAvailableError` (OMPL
bindings that cannot build SST or PDST).

The worlds (SI units): :func:`move_world`, a free 10 m room with a 1 m
target square 1 m ahead of the robot; :func:`push_world`, a 2 kg box (μ 0.3)
in a 1 m critical square with the robot touching it.

The checks:

``move``
    The move is solved within a 10 000-propagation budget; the trajectory
    starts at the request's state and ends at ``end_state``, has one control
    and duration per step, forces within the robot's ``max_force``; the robot's
    centre ends in the target (1 mm tolerance); the frozen box does not move.
``push``
    The push is solved; the box's footprint ends outside the critical region;
    the outcome names the object and its index.
``invalid_start``
    A start state with the robot inside a wall gives ``invalid``, not an error.
``determinism``
    The same request and seed, twice with fresh planners and propagators,
    give the same outcome (``planning_time`` and ``physics_time`` aside).
``budget``
    A budget of 30 propagations ends in ``no-path`` with the state unchanged,
    and no outcome spends more than its budget plus one control's steps
    (``max_control_steps``: a planner checks its budget between propagations).
``bad_input``
    A state of the wrong length and a problem of a family the planner does not
    solve raise a one-line :class:`~physplan.PhysplanError`.
"""

from __future__ import annotations

import math
import unittest
from collections.abc import Callable
from typing import Any

from physplan.errors import ComponentNotFound, NotAvailableError, PhysplanError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Bounds,
    Box,
    Disc,
    FixedObstacle,
    GroundAction,
    MotionProblem,
    MotionRequest,
    MovableObject,
    Pose2D,
    Region,
    RegionKind,
    Robot,
    World,
    footprint,
    planar,
)
from physplan.plugin.protocols import MotionPlanner, Propagator
from physplan.testing._kit import ConformanceKit

__all__ = [
    "CHECKS",
    "REFERENCE_ENGINE",
    "MotionPlannerConformance",
    "conformance_tests",
    "move_request",
    "move_world",
    "push_request",
    "push_world",
]

REFERENCE_ENGINE = "pymunk"
"""The propagator the checks simulate with when none is given."""

CHECKS: tuple[str, ...] = ("move", "push", "invalid_start", "determinism", "budget", "bad_input")
"""Every check :meth:`MotionPlannerConformance.run` knows."""

BUDGET = 10000
"""Propagations allowed for the move and the push [-]."""


def _robot(x: float, y: float) -> Robot:
    return Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=x, y=y), mass=10.0, max_force=100.0, drag=2.0)


def move_world() -> World:
    """A robot at (−1.5, 0) in a 10 m room, a 1 m target square at the origin (1 m to go), a box out of the way."""
    box = MovableObject(
        name="crate", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=0.0, y=3.0), mass=2.0, friction=0.3
    )
    target = Region(
        name="target", kinds=(RegionKind.GOAL,), shape=Box(size_x=1.0, size_y=1.0), pose=Pose2D(x=0.0, y=0.0)
    )
    return World(
        bounds=Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5),
        robot=_robot(-1.5, 0.0),
        movable=(box,),
        regions=(target,),
    )


def push_world(mass: float = 2.0) -> World:
    """A ``mass`` kg box (μ 0.3) in a 1 m critical square at the origin; the robot touches its west face."""
    box = MovableObject(
        name="crate", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=0.0, y=0.0), mass=mass, friction=0.3
    )
    lane = Region(
        name="lane", kinds=(RegionKind.CRITICAL,), shape=Box(size_x=1.0, size_y=1.0), pose=Pose2D(x=0.0, y=0.0)
    )
    wall = FixedObstacle(name="wall", shape=Box(size_x=0.2, size_y=10.0), pose=Pose2D(x=-4.5, y=0.0))
    return World(
        bounds=Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5),
        robot=_robot(-0.46, 0.0),
        fixed=(wall,),
        movable=(box,),
        regions=(lane,),
    )


def move_request(world: World | None = None, **settings: Any) -> MotionRequest:
    """``(move robot target p1)`` in :func:`move_world` from its initial state."""
    world = world or move_world()
    return MotionRequest(
        world=world,
        state=world.initial_state(),
        action=GroundAction.parse("(move robot target p1)"),
        kind="move",
        roles=(("robot", "robot"), ("target", "target"), ("path", "p1")),
        **settings,
    )


def push_request(world: World | None = None, **settings: Any) -> MotionRequest:
    """``(push robot crate lane)`` in :func:`push_world` from its initial state."""
    world = world or push_world()
    return MotionRequest(
        world=world,
        state=world.initial_state(),
        action=GroundAction.parse("(push robot crate lane)"),
        kind="push",
        roles=(("robot", "robot"), ("object", "crate"), ("critical", "lane")),
        **settings,
    )


class MotionPlannerConformance(ConformanceKit):
    """The conformance checks for one motion planner implementation.

    :param factory: returns a fresh motion planner; called with no arguments, several times.
    :param propagator: returns a fresh propagator (default: the reference engine by name).
    :param seed: the seed of every request (≥ 1).
    """

    CHECKS = CHECKS

    def __init__(
        self,
        factory: Callable[[], MotionPlanner],
        *,
        propagator: Callable[[], Propagator] | None = None,
        seed: int = 1,
    ) -> None:
        self.factory = factory
        self.propagator = propagator
        self.seed = seed

    # -- running --------------------------------------------------------------

    def _planner(self) -> Any:
        try:
            return self.factory()
        except NotAvailableError as exc:
            raise unittest.SkipTest(str(exc)) from None

    def _propagator(self) -> Any:
        if self.propagator is not None:
            return self.propagator()
        from physplan.plugin.manager import get_plugin_manager

        try:
            return get_plugin_manager().component("propagator", REFERENCE_ENGINE).create()
        except ComponentNotFound as exc:
            raise unittest.SkipTest(f"propagator {REFERENCE_ENGINE!r} is not installed: {exc}") from None

    def _ready(self, request: MotionRequest) -> Any:
        """A fresh propagator as the core hands it over: reset with the world, set to the request's state."""
        propagator = self._propagator()
        propagator.reset(planar(request.world))
        if len(request.state) == planar(request.world).state_size:
            propagator.set_state(request.state)
        return propagator

    def _problem(self, request: MotionRequest) -> MotionProblem:
        """The request's motion problem, posed by its installed kind as the core poses it."""
        from physplan.plugin.manager import get_plugin_manager

        try:
            kind = get_plugin_manager().component("action", str(request.kind)).create()
        except ComponentNotFound as exc:
            raise unittest.SkipTest(f"action kind {request.kind!r} is not installed: {exc}") from None
        problem = kind.problem(request)
        if not isinstance(problem, MotionProblem):
            raise unittest.SkipTest(f"kind {request.kind!r} decided {request.action} without planning")
        return problem

    def _solve(self, request: MotionRequest) -> ActionOutcome:
        planner = self._planner()
        problem = self._problem(request)
        propagator = self._ready(request)
        try:
            outcome = planner.solve(request, problem, propagator)
        except Exception as exc:
            raise AssertionError(
                f"{request.action}: solve() raised {type(exc).__name__}: {exc} (a failed search is a status)"
            ) from exc
        if not isinstance(outcome, ActionOutcome):
            raise AssertionError(f"solve() must return an ActionOutcome, got {type(outcome).__name__}")
        if outcome.action != request.action or outcome.kind != request.kind:
            raise AssertionError(f"the outcome is for {outcome.action} ({outcome.kind}), not {request.action}")
        limit = request.budget + request.max_control_steps
        if outcome.propagations > limit:
            raise AssertionError(f"{request.action}: {outcome.propagations} propagations, budget {request.budget}")
        return outcome

    # -- the checks -------------------------------------------------------------

    def check_move(self) -> None:
        """A free move is solved, consistently, into the target."""
        request = move_request(seed=self.seed, budget=BUDGET)
        outcome = self._solve(request)
        if outcome.status is not ActionStatus.SOLVED:
            raise AssertionError(f"a 1 m free move was not solved within {BUDGET} propagations: {outcome.message}")
        _consistent(outcome, request)
        x, y = outcome.end_state[:2]
        target = planar(request.world).region("target").pose
        if not (abs(x - target.x) <= 0.5 + 1e-3 and abs(y - target.y) <= 0.5 + 1e-3):
            raise AssertionError(f"the move ended with the robot at ({x:.3f}, {y:.3f}) m, outside the target")
        if outcome.end_state[4:6] != request.state[4:6]:
            raise AssertionError("a move displaced a box it does not push (boxes are frozen during a move)")

    def check_push(self) -> None:
        """A push is solved and the box leaves the critical region."""
        request = push_request(seed=self.seed, budget=BUDGET)
        outcome = self._solve(request)
        if outcome.status is not ActionStatus.SOLVED:
            raise AssertionError(f"a push of a 2 kg box was not solved within {BUDGET} propagations: {outcome.message}")
        _consistent(outcome, request)
        if outcome.object != "crate" or outcome.object_index != 0:
            raise AssertionError(f"a push must name its object: got {outcome.object!r}, index {outcome.object_index!r}")
        x, y, yaw = outcome.end_state[4:7]
        box = footprint(Box(size_x=0.5, size_y=0.5), Pose2D(x=x, y=y, yaw=yaw))
        lane = footprint(Box(size_x=1.0, size_y=1.0), Pose2D(x=0.0, y=0.0))
        if _overlap(box, lane):
            raise AssertionError(f"after the push the box at ({x:.3f}, {y:.3f}) m still overlaps the critical region")

    def check_invalid_start(self) -> None:
        """A start inside a wall is an invalid outcome, not an error."""
        world = move_world()
        pillar = FixedObstacle(name="pillar", shape=Box(size_x=1.0, size_y=1.0), pose=Pose2D(x=-2.0, y=1.0))
        walled = world.model_copy(update={"fixed": (pillar,)})
        state = list(world.initial_state())
        state[0], state[1] = -2.0, 1.0  # the robot's centre inside the pillar
        request = move_request(walled, seed=self.seed, budget=BUDGET).model_copy(update={"state": tuple(state)})
        outcome = self._solve(request)
        if outcome.status is not ActionStatus.INVALID:
            raise AssertionError(f"a start inside a wall gave {outcome.status.value}, not invalid")

    def check_determinism(self) -> None:
        """The same request and seed give the same outcome."""
        for request in (move_request(seed=self.seed, budget=BUDGET), push_request(seed=self.seed, budget=BUDGET)):
            first, second = (
                self._solve(request).model_copy(update={"planning_time": 0.0, "physics_time": 0.0}) for _ in range(2)
            )
            if first != second:
                raise AssertionError(f"{request.action}: two runs with seed {self.seed} gave different outcomes")

    def check_budget(self) -> None:
        """A tiny budget ends in no-path with the state unchanged."""
        request = move_request(seed=self.seed, budget=30)
        outcome = self._solve(request)
        if outcome.status is not ActionStatus.NO_PATH:
            raise AssertionError(f"a 1 m move within 30 propagations gave {outcome.status.value}, not no-path")
        if outcome.end_state != request.state:
            raise AssertionError("an unsolved move changed the world state")

    def check_bad_input(self) -> None:
        """Impossible requests raise one-line PhysplanErrors."""
        move = move_request()
        problem = self._problem(move)
        cases = [
            ("a state one entry short", move.model_copy(update={"state": move.state[:-1]}), problem),
            ("a problem of no family (MotionProblem itself)", move, MotionProblem()),
        ]
        for label, request, posed in cases:
            try:
                self._planner().solve(request, posed, self._ready(request))
            except PhysplanError as exc:
                if "\n" in str(exc) or not str(exc):
                    raise AssertionError(f"the error for {label} is not one line: {exc!r}") from exc
            except unittest.SkipTest:
                raise
            except Exception as exc:
                raise AssertionError(f"{label} raised {type(exc).__name__} instead of a PhysplanError: {exc}") from exc
            else:
                raise AssertionError(f"{label} was accepted; expected a PhysplanError")


def _consistent(outcome: ActionOutcome, request: MotionRequest) -> None:
    trajectory = outcome.trajectory
    if not trajectory.states:
        raise AssertionError("a solved action has an empty trajectory")
    if not all(math.isclose(a, b, abs_tol=1e-9) for a, b in zip(trajectory.states[0], request.state, strict=True)):
        raise AssertionError("the trajectory does not start at the request's state")
    if tuple(trajectory.states[-1]) != outcome.end_state:
        raise AssertionError("end_state is not the trajectory's last state")
    if not len(trajectory.controls) == len(trajectory.durations) == len(trajectory.states) - 1:
        raise AssertionError("a trajectory needs one control and one duration per step between states")
    limit = planar(request.world).robot.max_force * (1 + 1e-9)
    for fx, fy in trajectory.controls:
        if math.hypot(fx, fy) > limit:
            raise AssertionError(
                f"control ({fx:.3g}, {fy:.3g}) N exceeds max_force {planar(request.world).robot.max_force} N"
            )
    if any(d <= 0 for d in trajectory.durations):
        raise AssertionError("a control duration is not positive")
    applied = sum(a.duration for a in outcome.applications)
    if not math.isclose(applied, sum(trajectory.durations), rel_tol=1e-9, abs_tol=1e-9):
        raise AssertionError(f"applications last {applied} s, the trajectory {sum(trajectory.durations)} s")


def _overlap(a: tuple[tuple[float, float], ...], b: tuple[tuple[float, float], ...]) -> bool:
    """Whether two convex polygons overlap with positive area (separating axis test)."""
    for polygon in (a, b):
        for (x1, y1), (x2, y2) in zip(polygon, polygon[1:] + polygon[:1], strict=True):
            nx, ny = y2 - y1, x1 - x2
            pa = [nx * x + ny * y for x, y in a]
            pb = [nx * x + ny * y for x, y in b]
            if max(pa) <= min(pb) + 1e-9 or max(pb) <= min(pa) + 1e-9:
                return False
    return True


def conformance_tests(
    factory: Callable[[], MotionPlanner], *, propagator: Callable[[], Propagator] | None = None, seed: int = 1
) -> Callable[[str], None]:
    """A pytest test function running every check of :data:`CHECKS`, one test each.

    Assign it to a ``test_*`` name in a test module::

        test_my_motion_planner = conformance_tests(MyMotionPlanner)
    """
    import pytest

    @pytest.mark.parametrize("check", CHECKS)
    def test_motion_planner_conformance(check: str) -> None:
        MotionPlannerConformance(factory, propagator=propagator, seed=seed).run(check)

    return test_motion_planner_conformance
