"""Conformance kit for :class:`~physplan.plugin.protocols.Propagator` implementations.

Any physics engine behind physplan's propagator protocol (the bundled
``pymunk`` and ``pybullet`` ones, or a third party's) can prove that it keeps
the propagator contract (docs/architecture.md, "The propagator contract")
with these checks. They need nothing but a factory that returns a fresh,
un-reset propagator; the worlds are built here.

Use from pytest (one test per check, so failures are reported one by one)::

    import pytest
    from physplan.testing.propagators import CHECKS, PropagatorConformance
    from my_engine import MyPropagator

    @pytest.mark.parametrize("check", CHECKS)
    def test_my_propagator_conforms(check):
        PropagatorConformance(MyPropagator).run(check)

or, the same in one line of a test module::

    test_my_propagator = conformance_tests(MyPropagator, name="my-engine")

or everything at once: ``PropagatorConformance(MyPropagator).run_all()``.
A failed check raises :class:`AssertionError` with the measured and the
expected values; a check that cannot run here (the reference engine is not
installed) raises :class:`unittest.SkipTest`, which pytest reports as skipped.

The checks and their tolerances (SI units):

``free_motion``
    A robot (10 kg, drag 2 N·s/m) under a constant 10 N for 2 s, against
    ``v(t) = F/c·(1 − e^(−c·t/m))`` and its integral: velocity within 1 % +
    1e-3 m/s, position within 1 % + one sub-step of travel (``v·substep``),
    robot distance as position; a 1 000 N request is clipped to ``max_force``.
``push_threshold``
    A 5 kg box with μ = 0.5 (μ·m·g = 24.5 N) in front of the robot: pushed
    with 18 N (below μ·m·g) it moves less than 1 mm in 1 s; pushed with 60 N
    it slides more than 0.1 m; the log reports the displacement (within
    1 mm of the state) and a positive contact impulse.
    The floor friction uses the world's g: on a world with g = 1.62 m/s²
    (μ·m·g = 4.05 N) the box slides under 18 N.
``isotropy``
    Floor friction is the same in every direction (one friction circle). A 5 kg
    disc (μ 0.5, radius 0.25 m) touching the robot is pushed along the x axis
    and along the diagonal: the smallest robot force that keeps it sliding
    (found by bisection to 0.2 %: it moves more than 1 mm during the second
    second of a 2 s push) along the diagonal is within 5 % of the one along the
    axis, and pushed with 2·μ·m·g for 2 s it travels as far along the diagonal
    as along the axis, within 5 %, drifting sideways less than 1 cm.
``too_heavy``
    A 100 kg box (μ·m·g = 490 N) pushed with the robot's full 100 N for 2 s
    moves less than 1 mm.
``wall``
    The robot driven into a fixed wall for 3 s stays on its side (its centre
    at least ``radius − 5 mm`` from the wall face) and ``touched_fixed`` is set;
    in free space it is not.
``round_trip``
    ``set_state(get_state())`` and ``set_state(s)`` then ``get_state()`` give
    back exactly (bit for bit) what was written, frozen objects included.
``history_independence``
    A step from one state (the robot pushing a box against another, next to
    a wall) gives bit-identical results after a fresh ``reset``, after a
    different earlier trajectory, and straight after simulating into it.
``determinism``
    Two fresh propagators fed the same world and controls agree bit for bit.
``freeze``
    A frozen box does not move when pushed and keeps its slice of the state
    vector; after ``freeze([])`` it slides again; the vector length never changes;
    an unknown name raises :class:`~physplan.errors.PhysicsError`.
``bad_input``
    Wrong-length or non-finite states, non-finite controls, zero, negative or
    non-finite durations, unknown object names and worlds whose bodies overlap
    raise :class:`~physplan.errors.PhysicsError` (also a ``ValueError``) naming
    the body where there is one.
``agreement``
    The same world and force sequence (a free move, then a straight push of a
    box, 3 s in all) in the engine under test and in the reference engine
    (``pymunk``, looked up by name through physplan's plugin manager): robot
    and box positions within 5 cm plus one sub-step of travel (engines may
    integrate positions before or after velocities), velocities within
    0.1 m/s, box yaw within 0.05 rad, at every 0.5 s. Skipped when the engine under test *is* the
    reference, or the reference is not installed.
"""

from __future__ import annotations

import math
import unittest
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from physplan.errors import ComponentNotFound, PhysicsError
from physplan.models import Bounds, Box, Disc, FixedObstacle, MovableObject, Pose2D, Robot, StepLog, World
from physplan.plugin.protocols import Propagator
from physplan.testing._kit import ConformanceKit

__all__ = [
    "CHECKS",
    "REFERENCE_ENGINE",
    "PropagatorConformance",
    "agreement_world",
    "conformance_tests",
    "free_world",
    "isotropy_world",
    "jam_world",
    "push_world",
    "wall_world",
]

REFERENCE_ENGINE = "pymunk"
"""Name of the propagator other engines are compared with in the ``agreement`` check."""

CHECKS: tuple[str, ...] = (
    "free_motion",
    "push_threshold",
    "too_heavy",
    "isotropy",
    "wall",
    "round_trip",
    "history_independence",
    "determinism",
    "freeze",
    "bad_input",
    "agreement",
)
"""Every check :meth:`PropagatorConformance.run` knows, in a sensible order."""

_STEP = 0.1
"""Duration [s] of each control in the checks (the motion planner's step size)."""


def _robot(x: float = 0.0, y: float = 0.0, *, drag: float = 2.0, max_force: float = 100.0) -> Robot:
    return Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=x, y=y), mass=10.0, max_force=max_force, drag=drag)


def _bounds(half: float = 10.0) -> Bounds:
    return Bounds(x_min=-half, x_max=half, y_min=-half, y_max=half)


def free_world() -> World:
    """A robot alone in a 20 m square: 10 kg, drag 2 N·s/m, max force 100 N."""
    return World(bounds=_bounds(), robot=_robot())


def push_world(
    mass: float = 5.0, friction: float = 0.5, min_push_force: float | None = None, gravity: float = 9.81
) -> World:
    """The robot (radius 0.2 m) touching a 0.5 m box centred at (0.45, 0): ``mass`` kg, μ ``friction``,
    under ``gravity`` [m/s²]."""
    box = MovableObject(
        name="box",
        shape=Box(size_x=0.5, size_y=0.5),
        pose=Pose2D(x=0.45, y=0.0),
        mass=mass,
        friction=friction,
        min_push_force=min_push_force,
    )
    return World(bounds=_bounds(), robot=_robot(), movable=(box,), gravity=gravity)


def isotropy_world(heading: float) -> World:
    """A 5 kg disc (μ 0.5, radius 0.25 m) touching the robot in direction ``heading`` [rad]."""
    reach = 0.2 + 0.25 + 1e-4
    disc = MovableObject(
        name="disc",
        shape=Disc(radius=0.25),
        pose=Pose2D(x=reach * math.cos(heading), y=reach * math.sin(heading)),
        mass=5.0,
        friction=0.5,
    )
    return World(bounds=_bounds(), robot=_robot(), movable=(disc,))


def wall_world() -> World:
    """The robot 1 m left of a fixed wall whose face is at x = 1.0 m."""
    wall = FixedObstacle(name="wall", shape=Box(size_x=0.2, size_y=4.0), pose=Pose2D(x=1.1, y=0.0))
    return World(bounds=_bounds(), robot=_robot(x=0.0), fixed=(wall,))


def jam_world() -> World:
    """The robot, two boxes in a row and a wall beyond them: a step there has several contacts at once."""
    wall = FixedObstacle(name="wall", shape=Box(size_x=0.2, size_y=4.0), pose=Pose2D(x=3.0, y=0.0))
    boxes = (
        MovableObject(name="a", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=0.46, y=0.0), mass=5, friction=0.5),
        MovableObject(
            name="b", shape=Box(size_x=0.5, size_y=0.4), pose=Pose2D(x=1.2, y=0.1, yaw=0.3), mass=4, friction=0.4
        ),
        MovableObject(name="c", shape=Disc(radius=0.25), pose=Pose2D(x=0.0, y=1.5), mass=3, friction=0.3),
    )
    return World(bounds=_bounds(), robot=_robot(), fixed=(wall,), movable=boxes)


def agreement_world() -> World:
    """A box 1.05 m ahead of the robot on the x axis (μ 0.3), and a wall beyond its reach."""
    box = MovableObject(
        name="box", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=1.5, y=0.0), mass=5.0, friction=0.3
    )
    wall = FixedObstacle(name="wall", shape=Box(size_x=0.2, size_y=6.0), pose=Pose2D(x=8.0, y=0.0))
    return World(bounds=_bounds(), robot=_robot(), fixed=(wall,), movable=(box,))


AGREEMENT_CONTROLS: tuple[tuple[float, float], ...] = (
    ((20.0, 0.0),) * 10 + ((50.0, 0.0),) * 5 + ((40.0, 10.0),) * 5 + ((0.0, -20.0),) * 10
)
"""Forces [N] applied for 0.1 s each in the ``agreement`` check: accelerate, push the box, turn, coast."""


class PropagatorConformance(ConformanceKit):
    """The conformance checks for one propagator implementation.

    :param factory: returns a fresh propagator (not yet reset); called with no
        arguments, several times.
    :param reference: the propagator name the ``agreement`` check compares with.
    :param name: the name the engine under test is registered under, if any;
        when it equals ``reference`` the agreement check is skipped.
    """

    CHECKS = CHECKS

    def __init__(
        self,
        factory: Callable[[], Propagator],
        *,
        reference: str = REFERENCE_ENGINE,
        name: str | None = None,
    ) -> None:
        self.factory = factory
        self.reference = reference
        self.name = name

    # -- running ------------------------------------------------------------

    def _fresh(self, world: World) -> Any:
        propagator = self.factory()
        propagator.reset(world)
        return propagator

    @staticmethod
    def _substep(propagator: Any) -> float:
        return float(getattr(propagator, "substep", 1.0 / 60.0))

    # -- physics --------------------------------------------------------------

    def check_free_motion(self) -> None:
        """Constant force on the robot against the analytic solution with drag, and force clipping."""
        world = free_world()
        p = self._fresh(world)
        m, c, force = world.robot.mass, world.robot.drag, 10.0
        duration = 2.0
        distance = 0.0
        for _ in range(round(duration / _STEP)):
            distance += p.step((force, 0.0), _STEP).robot_distance
        s = p.get_state()
        v_exact = force / c * (1 - math.exp(-c * duration / m))
        x_exact = force / c * (duration - m / c * (1 - math.exp(-c * duration / m)))
        v_tol = 0.01 * v_exact + 1e-3
        x_tol = 0.01 * x_exact + v_exact * self._substep(p)
        _close(s[2], v_exact, v_tol, "robot vx after 2 s of 10 N [m/s]")
        _close(s[3], 0.0, 1e-9, "robot vy under a force along x [m/s]")
        _close(s[0], x_exact, x_tol, "robot x after 2 s of 10 N [m]")
        _close(s[1], 0.0, 1e-9, "robot y under a force along x [m]")
        _close(distance, x_exact, x_tol, "robot distance travelled [m]")

        # A request above max_force is clipped to it (keeping its direction).
        clipped, exact = self._fresh(world), self._fresh(world)
        clipped.step((600.0, 800.0), 0.5)
        exact.step((60.0, 80.0), 0.5)
        _close_vec(clipped.get_state(), exact.get_state(), 1e-9, "state after a 1000 N request vs 100 N")

    def check_push_threshold(self) -> None:
        """A box slides only when pushed above μ·m·g; the log reports displacement and impulse."""
        world = push_world()
        p = self._fresh(world)
        needed = world.sliding_force("box")
        moon = push_world(gravity=1.62)
        light = self._fresh(moon)
        before = light.get_state()
        for _ in range(10):
            light.step((18.0, 0.0), _STEP)
        if light.get_state()[4] - before[4] < 0.1:
            raise AssertionError(
                "where g = 1.62 m/s² (μ·m·g = 4.05 N) a 5 kg box pushed with 18 N moved less than 0.1 m in 1 s: "
                "the floor friction ignores World.gravity"
            )

        start = p.get_state()
        for _ in range(10):
            p.step((0.75 * needed, 0.0), _STEP)
        moved = math.hypot(*(p.get_state()[4:6] - start[4:6]))
        if moved > 1e-3:
            raise AssertionError(f"a box pushed with 0.75·μ·m·g moved {moved:.4g} m in 1 s (expected < 1 mm)")

        p = self._fresh(world)
        total, impulse = 0.0, 0.0
        for _ in range(10):
            log = p.step((60.0, 0.0), _STEP)
            _check_log(log, world)
            total += log.displacements[0]
            impulse += log.impulses[0]
        moved = math.hypot(*(p.get_state()[4:6] - start[4:6]))
        if moved < 0.1:
            raise AssertionError(f"a box pushed with 60 N > μ·m·g = {needed:.4g} N moved only {moved:.4g} m in 1 s")
        _close(total, moved, 1e-3, "sum of logged box displacements vs its straight-line displacement [m]")
        if not impulse > 0:
            raise AssertionError(f"the robot pushed the box for 1 s but the logged contact impulse is {impulse!r} N·s")

    def check_too_heavy(self) -> None:
        """A box whose μ·m·g exceeds the robot's max force does not slide."""
        p = self._fresh(push_world(mass=100.0))
        start = p.get_state()
        for _ in range(20):
            p.step((100.0, 0.0), _STEP)
        moved = math.hypot(*(p.get_state()[4:6] - start[4:6]))
        if moved > 1e-3:
            raise AssertionError(f"a 100 kg box (μ·m·g = 490 N) pushed with 100 N moved {moved:.4g} m in 2 s")

    def check_isotropy(self) -> None:
        """Floor friction is the same in every direction: a diagonal push needs the force an axis push needs."""
        needed = 0.5 * 5.0 * 9.81

        def pushed(heading: float, force: float) -> tuple[float, float, float]:
            """(distance along ``heading`` in 2 s, in the second second, sideways in 2 s) [m]."""
            p = self._fresh(isotropy_world(heading))
            ux, uy = math.cos(heading), math.sin(heading)
            start = p.get_state()
            for _ in range(10):
                p.step((force * ux, force * uy), _STEP)
            middle = p.get_state()
            for _ in range(10):
                p.step((force * ux, force * uy), _STEP)
            end = p.get_state()
            dx, dy = end[4] - start[4], end[5] - start[5]
            late = math.hypot(end[4] - middle[4], end[5] - middle[5])
            return dx * ux + dy * uy, late, -dx * uy + dy * ux

        def threshold(heading: float) -> float:
            low, high = 0.5 * needed, 2.0 * needed
            while high - low > 0.002 * needed:
                middle = (low + high) / 2
                if pushed(heading, middle)[1] > 1e-3:
                    high = middle
                else:
                    low = middle
            return high

        axis, diagonal = threshold(0.0), threshold(math.pi / 4)
        if abs(diagonal - axis) > 0.05 * axis:
            raise AssertionError(
                f"a 5 kg disc with μ 0.5 (μ·m·g = {needed:.4g} N) starts sliding under {axis:.4g} N along the x axis "
                f"but needs {diagonal:.4g} N along the diagonal (more than 5 % apart: friction is not isotropic)"
            )
        along_axis, _, _ = pushed(0.0, 2 * needed)
        along_diagonal, _, sideways = pushed(math.pi / 4, 2 * needed)
        _close(along_diagonal, along_axis, 0.05 * along_axis, "distance pushed along the diagonal vs the x axis [m]")
        if abs(sideways) > 0.01:
            raise AssertionError(f"a disc pushed along the diagonal drifted {sideways:.4g} m sideways in 2 s")

    def check_wall(self) -> None:
        """The robot cannot pass a fixed wall, and touching it is reported."""
        world = wall_world()
        p = self._fresh(world)
        touched = False
        for _ in range(30):
            touched |= p.step((100.0, 0.0), _STEP).touched_fixed
        x = p.get_state()[0]
        limit = 1.0 - world.robot.shape.radius + 5e-3
        if x > limit:
            raise AssertionError(f"robot centre reached x = {x:.4g} m, beyond the wall (face 1.0 m, limit {limit} m)")
        if not touched:
            raise AssertionError("the robot was driven into a wall for 3 s but no step reported touched_fixed")
        free = self._fresh(world)
        if free.step((0.0, 50.0), _STEP).touched_fixed:
            raise AssertionError("touched_fixed is set for a robot 0.8 m away from the wall")

    # -- state ----------------------------------------------------------------

    def check_round_trip(self) -> None:
        """get/set state round trips are exact, frozen objects included."""
        world = jam_world()
        p = self._fresh(world)
        for _ in range(5):
            p.step((80.0, 10.0), _STEP)
        s = p.get_state()
        _check_vector(s, world)
        p.set_state(s)
        _same(p.get_state(), s, "get_state() after set_state(get_state())")
        arbitrary = np.array(world.initial_state(), dtype=np.float64)
        arbitrary[:4] = (-1.25, 0.5, 0.3, -0.2)
        arbitrary[world.object_slice(2)] = (0.5, 2.5, 1.0, 0.1, -0.2, 0.3)
        p.set_state(arbitrary)
        _same(p.get_state(), arbitrary, "get_state() after set_state(s)")
        p.set_state(arbitrary.tolist())
        _same(p.get_state(), arbitrary, "get_state() after set_state(list)")
        p.freeze(["b"])
        _same(p.get_state(), arbitrary, "get_state() after freeze(['b'])")
        p.set_state(s)
        _same(p.get_state(), s, "get_state() after set_state with an object frozen")
        p.freeze([])
        _same(p.get_state(), s, "get_state() after freeze([])")

    def check_history_independence(self) -> None:
        """A step from a state does not depend on what was simulated before."""
        world = jam_world()
        p = self._fresh(world)
        for _ in range(8):
            p.step((100.0, 0.0), _STEP)
        s = p.get_state()
        control = (100.0, 15.0)
        results = []
        log = p.step(control, _STEP)
        results.append(("straight after simulating into the state", p.get_state(), log))

        p.set_state(world.initial_state())
        for _ in range(6):
            p.step((-30.0, 60.0), _STEP)
        p.set_state(s)
        log = p.step(control, _STEP)
        results.append(("after another trajectory", p.get_state(), log))

        fresh = self._fresh(world)
        fresh.set_state(s)
        log = fresh.step(control, _STEP)
        results.append(("in a fresh propagator", fresh.get_state(), log))

        p.set_state(s)
        p.step((-80.0, -80.0), 0.05)
        p.set_state(s)
        log = p.step(control, _STEP)
        results.append(("after a different step from the same state", p.get_state(), log))
        _, first, first_log = results[0]
        for label, state, log in results[1:]:
            _same(state, first, f"state after one step {label}")
            if log != first_log:
                raise AssertionError(f"step log {label} differs: {log!r} vs {first_log!r}")

    def check_determinism(self) -> None:
        """Two fresh propagators fed the same world and controls agree bit for bit."""
        world = jam_world()
        controls = [(100.0 * math.cos(0.3 * k), 100.0 * math.sin(0.2 * k)) for k in range(20)]
        runs = []
        for _ in range(2):
            p = self._fresh(world)
            states, logs = [], []
            for u in controls:
                logs.append(p.step(u, _STEP))
                states.append(p.get_state())
            runs.append((states, logs))
        for k, (a, b) in enumerate(zip(runs[0][0], runs[1][0], strict=True)):
            _same(a, b, f"state after control {k} in two fresh propagators")
        if runs[0][1] != runs[1][1]:
            raise AssertionError("step logs of two identical runs differ")

    def check_freeze(self) -> None:
        """Frozen objects hold still and keep their state slice; thawed ones move again."""
        world = push_world()
        p = self._fresh(world)
        start = p.get_state()
        p.freeze(["box"])
        for _ in range(10):
            log = p.step((60.0, 0.0), _STEP)
            if log.displacements[0] != 0.0:
                raise AssertionError(f"a frozen box was displaced by {log.displacements[0]!r} m")
        s = p.get_state()
        if s.shape != start.shape:
            raise AssertionError(f"freeze changed the state vector's shape from {start.shape} to {s.shape}")
        _same(s[4:], start[4:], "frozen box's slice of the state vector")
        if s[0] > start[0] + 5e-3:
            raise AssertionError(f"the robot passed through a frozen box (x from {start[0]} to {s[0]} m)")
        p.freeze([])
        for _ in range(10):
            p.step((60.0, 0.0), _STEP)
        if p.get_state()[4] - start[4] < 0.1:
            raise AssertionError("after freeze([]) a box pushed with 60 N for 1 s moved less than 0.1 m")
        try:
            p.freeze(["no_such_box"])
        except PhysicsError:
            pass
        else:
            raise AssertionError("freeze(['no_such_box']) did not raise PhysicsError")

    def check_bad_input(self) -> None:
        """Bad states, controls, durations, names and overlapping worlds raise PhysicsError."""
        world = push_world()
        p = self._fresh(world)
        n = world.state_size
        good = list(world.initial_state())
        cases: list[tuple[str, Callable[[], object], str | None]] = [
            ("a state one entry short", lambda: p.set_state(good[:-1]), None),
            ("a state one entry long", lambda: p.set_state([*good, 0.0]), None),
            ("a 2-D state array", lambda: p.set_state(np.zeros((2, n))), None),
            ("a state of text", lambda: p.set_state(["x"] * n), None),
            ("a NaN robot x", lambda: p.set_state([math.nan, *good[1:]]), "robot"),
            ("an infinite box velocity", lambda: p.set_state([*good[:7], math.inf, *good[8:]]), "box"),
            ("a NaN control", lambda: p.step((math.nan, 0.0), _STEP), None),
            ("an infinite control", lambda: p.step((0.0, -math.inf), _STEP), None),
            ("a zero duration", lambda: p.step((1.0, 0.0), 0.0), None),
            ("a negative duration", lambda: p.step((1.0, 0.0), -0.1), None),
            ("a NaN duration", lambda: p.step((1.0, 0.0), math.nan), None),
            ("an infinite duration", lambda: p.step((1.0, 0.0), math.inf), None),
        ]
        for label, call, named in cases:
            _expect_physics_error(call, label, named)
        _same(p.get_state(), np.array(good), "state after rejected inputs")

        overlapping = World(
            bounds=_bounds(),
            robot=_robot(),
            movable=(
                MovableObject(
                    name="crate", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=0.3, y=0.0), mass=5, friction=0.5
                ),
            ),
        )
        _expect_physics_error(lambda: self.factory().reset(overlapping), "a box overlapping the robot", "crate")
        into_wall = World(
            bounds=_bounds(),
            robot=_robot(),
            fixed=(FixedObstacle(name="pillar", shape=Disc(radius=0.3), pose=Pose2D(x=3.0, y=0.0)),),
            movable=(
                MovableObject(
                    name="crate", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=3.2, y=0.0), mass=5, friction=0.5
                ),
            ),
        )
        _expect_physics_error(lambda: self.factory().reset(into_wall), "a box overlapping a fixed obstacle", "crate")

    def check_agreement(self) -> None:
        """The engine and the reference engine agree on the same world and force sequence."""
        if self.name is not None and self.name == self.reference:
            raise unittest.SkipTest(f"{self.name!r} is the reference engine")
        from physplan.plugin.manager import get_plugin_manager

        try:
            component = get_plugin_manager().component("propagator", self.reference)
        except ComponentNotFound as exc:
            raise unittest.SkipTest(f"reference engine {self.reference!r} is not installed: {exc}") from None
        world = agreement_world()
        engines = [self._fresh(world), component.create()]
        engines[1].reset(world)
        for k, control in enumerate(AGREEMENT_CONTROLS, start=1):
            a, b = (e.step(control, _STEP) for e in engines)
            for log in (a, b):
                _check_log(log, world)
            if k % 5:
                continue
            s, r = (e.get_state() for e in engines)
            t = f"at t = {k * _STEP:.1f} s"
            # Engines may integrate positions before or after velocities: allow one sub-step of travel.
            lag = max(self._substep(e) for e in engines)
            for index, what, tol in (
                (0, "robot x [m]", 0.05 + abs(r[2]) * lag),
                (1, "robot y [m]", 0.05 + abs(r[3]) * lag),
                (2, "robot vx [m/s]", 0.1),
                (3, "robot vy [m/s]", 0.1),
                (4, "box x [m]", 0.05 + abs(r[7]) * lag),
                (5, "box y [m]", 0.05 + abs(r[8]) * lag),
                (6, "box yaw [rad]", 0.05),
                (7, "box vx [m/s]", 0.1),
                (8, "box vy [m/s]", 0.1),
            ):
                _close(s[index], r[index], tol, f"{what} {t} vs reference {self.reference!r}")


def conformance_tests(
    factory: Callable[[], Propagator], *, name: str | None = None, reference: str = REFERENCE_ENGINE
) -> Callable[[str], None]:
    """A pytest test function running every check of :data:`CHECKS` against ``factory``, one test each.

    Assign it to a ``test_*`` name in a test module (pytest needed)::

        test_my_propagator = conformance_tests(MyPropagator, name="my-engine")
    """
    import pytest

    @pytest.mark.parametrize("check", CHECKS)
    def test_propagator_conformance(check: str) -> None:
        PropagatorConformance(factory, name=name, reference=reference).run(check)

    return test_propagator_conformance


# -- assertions ------------------------------------------------------------------


def _close(value: float, expected: float, tolerance: float, what: str) -> None:
    if not abs(float(value) - float(expected)) <= tolerance:
        raise AssertionError(f"{what}: got {float(value)!r}, expected {float(expected)!r} ± {tolerance:.3g}")


def _close_vec(value: npt.NDArray[np.float64], expected: npt.NDArray[np.float64], tolerance: float, what: str) -> None:
    worst = float(np.max(np.abs(np.asarray(value) - np.asarray(expected))))
    if not worst <= tolerance:
        raise AssertionError(f"{what}: differs by {worst:.3g} (tolerance {tolerance:.3g})")


def _same(value: Any, expected: Any, what: str) -> None:
    a, b = np.asarray(value, dtype=np.float64), np.asarray(expected, dtype=np.float64)
    if a.shape != b.shape or not np.array_equal(a, b):
        diff = float(np.max(np.abs(a - b))) if a.shape == b.shape else math.inf
        raise AssertionError(f"{what}: not bit-identical (largest difference {diff:.3g}; shapes {a.shape}, {b.shape})")


def _check_vector(state: Any, world: World) -> None:
    if not isinstance(state, np.ndarray) or state.dtype != np.float64:
        raise AssertionError(f"get_state() must return a float64 numpy array, got {type(state).__name__}")
    if state.shape != (world.state_size,):
        raise AssertionError(f"get_state() has shape {state.shape}, expected ({world.state_size},)")


def _check_log(log: StepLog, world: World) -> None:
    if not isinstance(log, StepLog):
        raise AssertionError(f"step() must return a StepLog, got {type(log).__name__}")
    try:
        log.checked()
    except ValueError as exc:
        raise AssertionError(f"step() returned a bad StepLog: {exc}") from None
    n = len(world.movable)
    if len(log.displacements) != n or len(log.impulses) != n:
        raise AssertionError(f"step log must have {n} displacements and impulses, got {log!r}")
    values: Sequence[float] = (log.robot_distance, *log.displacements, *log.impulses)
    if not all(math.isfinite(v) and v >= 0 for v in values):
        raise AssertionError(f"step log entries must be finite and non-negative, got {log!r}")


def _expect_physics_error(call: Callable[[], object], label: str, named: str | None) -> None:
    try:
        call()
    except PhysicsError as exc:
        if not isinstance(exc, ValueError):
            raise AssertionError("PhysicsError must also be a ValueError") from exc
        if named is not None and named not in str(exc):
            raise AssertionError(f"the error for {label} does not name {named!r}: {exc}") from exc
        if "\n" in str(exc):
            raise AssertionError(f"the error for {label} is not one line: {exc!r}") from exc
    except Exception as exc:
        raise AssertionError(f"{label} raised {type(exc).__name__} instead of PhysicsError: {exc}") from exc
    else:
        raise AssertionError(f"{label} was accepted; expected PhysicsError")
