"""The pymunk propagator: the conformance kit, plus what is specific to this engine."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from typing import Any

import numpy as np
import physplan
import pytest
from physplan.errors import PhysicsError
from physplan.models import Bounds, Box, Disc, FixedObstacle, MovableObject, Polygon, Pose2D, Robot, World
from physplan.plugin.manager import get_plugin_manager
from physplan.testing.propagators import CHECKS, PropagatorConformance, jam_world, push_world

pytest.importorskip("pymunk")


def make(**options: object) -> object:
    return get_plugin_manager().component("propagator", "pymunk").create(**options)


@pytest.mark.parametrize("check", CHECKS)
def test_conformance(check: str) -> None:
    if check == "agreement":
        pytest.skip("pymunk is the reference engine")
    PropagatorConformance(make, name="pymunk").run(check)


def test_registered_with_capabilities() -> None:
    component = get_plugin_manager().component("propagator", "pymunk")
    component.require("2d", "freeze", "exact-state")
    assert "pymunk" in physplan.components("propagator")


def test_plugin_import_does_not_import_pymunk() -> None:
    code = "import sys, physplan_pymunk; print('pymunk' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_mean_radius_matches_numeric_average() -> None:
    from physplan.models import mean_radius

    sx, sy = 0.5, 0.3
    n = 400
    xs = (np.arange(n) + 0.5) / n * sx - sx / 2
    ys = (np.arange(n) + 0.5) / n * sy - sy / 2
    gx, gy = np.meshgrid(xs, ys)
    assert mean_radius(Box(size_x=sx, size_y=sy)) == pytest.approx(float(np.hypot(gx, gy).mean()), rel=1e-4)
    assert mean_radius(Box(size_x=1.0, size_y=1.0)) == pytest.approx(0.3826, abs=1e-4)
    assert mean_radius(Disc(radius=0.3)) == pytest.approx(0.2)


def _robot(x: float, y: float) -> Robot:
    return Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=x, y=y), mass=10, max_force=100, drag=2)


def test_concave_polygon_obstacle_stops_the_robot() -> None:
    # An L-shaped wall (concave): the robot driven into its inner corner stays out of it.
    ell = Polygon(points=((0, 0), (2, 0), (2, 0.2), (0.2, 0.2), (0.2, 2), (0, 2)))
    world = World(
        bounds=Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5),
        robot=_robot(1.0, 1.0),
        fixed=(FixedObstacle(name="ell", shape=ell, pose=Pose2D(x=0, y=0)),),
    )
    p = make()
    p.reset(world)
    touched = False
    for _ in range(30):
        touched |= p.step((-70.0, -70.0), 0.1).touched_fixed
    x, y = p.get_state()[:2]
    assert touched
    assert x > 0.2 + 0.2 - 5e-3
    assert y > 0.2 + 0.2 - 5e-3


def test_bounds_are_walls_but_not_fixed_contacts() -> None:
    world = World(bounds=Bounds(x_min=0, x_max=2, y_min=0, y_max=2), robot=_robot(1.0, 1.0))
    p = make()
    p.reset(world)
    logs = [p.step((100.0, 0.0), 0.1) for _ in range(20)]
    assert p.get_state()[0] <= 2 - 0.2 + 5e-3
    assert not any(log.touched_fixed for log in logs)


def test_unsupported_and_misplaced_bodies_are_physics_errors() -> None:
    tri = Polygon(points=((0, 0), (0.3, 0), (0, 0.3)))
    base = {"bounds": Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5), "robot": _robot(0, 0)}
    wedge = MovableObject(name="wedge", shape=tri, pose=Pose2D(x=2, y=2), mass=1, friction=0.5)
    with pytest.raises(PhysicsError, match="wedge"):
        make().reset(World(**base, movable=(wedge,)))
    with pytest.raises(PhysicsError, match="robot 'robot' lies outside"):
        make().reset(World(bounds=Bounds(x_min=0.1, x_max=5, y_min=-5, y_max=5), robot=_robot(0, 0)))
    with pytest.raises(PhysicsError, match="reset"):
        make().get_state()


def test_freeze_history_does_not_change_results() -> None:
    world = jam_world()
    p = make()
    p.reset(world)
    for _ in range(6):
        p.step((100.0, 0.0), 0.1)
    s = p.get_state()
    p.freeze(["c"])
    p.freeze([])
    p.freeze(["b", "c"])
    p.freeze(["c"])
    p.set_state(s)
    log = p.step((100.0, 20.0), 0.1)
    after = p.get_state()
    q = make()
    q.reset(world)
    q.freeze(["c"])
    q.set_state(s)
    assert q.step((100.0, 20.0), 0.1) == log
    assert np.array_equal(q.get_state(), after)


def test_frozen_object_moved_by_set_state_is_an_obstacle_there() -> None:
    world = push_world()
    p = make()
    p.reset(world)
    p.freeze(["box"])
    s = p.get_state()
    s[4] = 2.0  # the frozen box now stands at x = 2 (left face at 1.75)
    p.set_state(s)
    for _ in range(30):
        p.step((100.0, 0.0), 0.1)
    state = p.get_state()
    assert state[4] == 2.0
    assert 1.0 < state[0] <= 1.75 - 0.2 + 5e-3


def test_min_push_force_sets_the_friction() -> None:
    world = push_world(mass=5.0, friction=0.5, min_push_force=5.0)
    p = make()
    p.reset(world)
    assert p.sliding_force("box") == 5.0
    for _ in range(10):
        p.step((12.0, 0.0), 0.1)  # below μ·m·g = 24.5 N, above the 5 N given
    assert p.get_state()[4] - 0.45 > 0.05


def test_inexact_mode_is_close_to_exact() -> None:
    world = jam_world()
    exact, fast = make(), make(exact=False)
    for p in (exact, fast):
        p.reset(world)
        for _ in range(10):
            p.step((100.0, 10.0), 0.1)
    # Warm starting changes a jam's contact forces a little: positions stay close.
    positions = [0, 1, 4, 5, 10, 11, 16, 17]
    assert np.max(np.abs(exact.get_state()[positions] - fast.get_state()[positions])) < 2e-2


def test_finer_substep_tracks_the_analytic_solution_closer() -> None:
    world = World(bounds=Bounds(x_min=-50, x_max=50, y_min=-5, y_max=5), robot=_robot(0, 0))
    exact_x = 10 / 2 * (1.0 - 10 / 2 * (1 - math.exp(-2 * 1.0 / 10)))
    errors = []
    for substep in (1 / 60, 1 / 240):
        p = make(substep=substep)
        p.reset(world)
        p.step((10.0, 0.0), 1.0)
        errors.append(abs(p.get_state()[0] - exact_x))
    assert errors[1] < errors[0] / 2


def test_two_rooms_scenario_builds() -> None:
    scenario = physplan.load_scenario("two-rooms")
    p = make()
    p.reset(scenario.world)
    s = p.get_state()
    assert np.array_equal(s, np.array(scenario.world.initial_state()))
    for body in scenario.world.movable:
        assert p.sliding_force(body.name) == pytest.approx(body.sliding_force)
    log = p.step((10.0, 0.0), 0.5)
    assert log.robot_distance > 0


def test_the_internals_the_propagator_reaches_were_found() -> None:
    from physplan_pymunk import chipmunk

    assert chipmunk.problem() == ""
    assert min(dataclasses.astuple(chipmunk.LAYOUT)) >= 0
    assert sorted(chipmunk.FIELDS) == ["angle", "vx", "vy", "w", "x", "y"]


def _random_walk(p: Any, world: World, seed: int, steps: int, check: Any = None) -> list[tuple[Any, np.ndarray]]:
    """Logs and states of a random walk that mostly pushes towards +x (set_state back to earlier states,
    objects frozen and thawed); ``check(p, state)`` after every step."""
    rng = np.random.default_rng(seed)
    names = [body.name for body in world.movable]
    seen = [p.get_state()]
    out = []
    for _ in range(steps):
        if rng.random() < 0.05:
            p.freeze([name for name in names if rng.random() < 0.3])
        if rng.random() < 0.2:
            p.set_state(seen[int(rng.integers(len(seen)))])
        control = (float(rng.uniform(-20, 100)), float(rng.uniform(-40, 40)))
        log = p.step(control, float(rng.choice([0.05, 0.1, 0.3])))
        seen.append(p.get_state())
        out.append((log, seen[-1]))
        if check is not None:
            check(p, seen[-1])
    return out


def test_the_state_is_what_the_bodies_hold() -> None:
    # get_state answers from one batch read after a step: the same as pymunk's own properties.
    def held(p: Any, state: np.ndarray) -> None:
        robot = p._robot
        assert state[:4].tolist() == [*robot.position, *robot.velocity]
        for i in p._moving:
            body = p._bodies[i]
            assert state[4 + 6 * i : 10 + 6 * i].tolist() == [
                *body.position,
                body.angle,
                *body.velocity,
                body.angular_velocity,
            ]

    world = jam_world()
    p: Any = make()
    p.reset(world)
    _random_walk(p, world, 11, 80, held)


@pytest.mark.parametrize("variant", ["pymunk's begin handler", "robot shape always re-added"])
def test_shortcuts_never_change_a_log(monkeypatch: pytest.MonkeyPatch, variant: str) -> None:
    # The begin handler Chipmunk calls straight, and leaving the robot's shape in place when all its
    # contacts go with the objects' shapes, give the very logs of doing without them.
    from physplan_pymunk import chipmunk

    for world in (jam_world(), physplan.load_scenario("two-rooms").world):
        fast: Any = make()
        fast.reset(world)
        with monkeypatch.context() as patch:
            plain: Any = make()
            if variant == "pymunk's begin handler":
                patch.setattr(chipmunk, "direct_begin", lambda *_args: None)
            else:
                patch.setattr(plain, "_reset_plan", _with_robot(plain._reset_plan))
            plain.reset(world)
            walks = [_random_walk(p, world, 5, 150) for p in (fast, plain)]
        for (log, state), (plain_log, plain_state) in zip(*walks, strict=True):
            assert log == plain_log
            assert np.array_equal(state, plain_state)


def _with_robot(plan: Any) -> Any:
    return lambda _robot_too, awake: plan(True, awake)
