"""The pymunk propagator: the conformance kit, plus what is specific to this engine."""

from __future__ import annotations

import math
import subprocess
import sys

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
