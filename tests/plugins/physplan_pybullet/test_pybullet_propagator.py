"""The pybullet propagator: the conformance kit (agreement with pymunk included), plus its specifics."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import physplan
import pytest
from physplan.errors import PhysicsError
from physplan.models import Bounds, Disc, FixedObstacle, MovableObject, Polygon, Pose2D, Robot, World
from physplan.plugin.manager import get_plugin_manager
from physplan.testing.propagators import CHECKS, PropagatorConformance, jam_world

pytest.importorskip("pybullet")


def make(**options: object) -> object:
    return get_plugin_manager().component("propagator", "pybullet").create(**options)


@pytest.mark.parametrize("check", CHECKS)
def test_conformance(check: str) -> None:
    PropagatorConformance(make, name="pybullet").run(check)


def test_registered_with_capabilities() -> None:
    get_plugin_manager().component("propagator", "pybullet").require("2d", "freeze", "exact-state")


def test_plugin_import_does_not_import_pybullet() -> None:
    code = "import sys, physplan_pybullet; print('pybullet' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith("False")


def _robot(x: float, y: float) -> Robot:
    return Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=x, y=y), mass=10, max_force=100, drag=2)


def test_concave_polygon_obstacle_stops_the_robot() -> None:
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
    assert x > 0.4 - 5e-3
    assert y > 0.4 - 5e-3


def test_bounds_are_walls_but_not_fixed_contacts() -> None:
    world = World(bounds=Bounds(x_min=0, x_max=2, y_min=0, y_max=2), robot=_robot(1.0, 1.0))
    p = make()
    p.reset(world)
    logs = [p.step((100.0, 0.0), 0.1) for _ in range(20)]
    assert p.get_state()[0] <= 2 - 0.2 + 5e-3
    assert not any(log.touched_fixed for log in logs)


def test_polygon_movable_is_rejected_by_name() -> None:
    tri = Polygon(points=((0, 0), (0.3, 0), (0, 0.3)))
    wedge = MovableObject(name="wedge", shape=tri, pose=Pose2D(x=2, y=2), mass=1, friction=0.5)
    world = World(bounds=Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5), robot=_robot(0, 0), movable=(wedge,))
    with pytest.raises(PhysicsError, match="wedge"):
        make().reset(world)


def test_freeze_history_does_not_change_results() -> None:
    world = jam_world()
    p = make()
    p.reset(world)
    for _ in range(6):
        p.step((100.0, 0.0), 0.1)
    s = p.get_state()
    p.freeze(["b", "c"])
    p.freeze([])
    p.freeze(["c"])
    p.set_state(s)
    log = p.step((100.0, 20.0), 0.1)
    q = make()
    q.reset(world)
    q.freeze(["c"])
    q.set_state(s)
    assert q.step((100.0, 20.0), 0.1) == log
    assert np.array_equal(q.get_state(), p.get_state())


def test_diagonal_sliding_friction_is_circular() -> None:
    # A box sliding diagonally decelerates at μ·g along its velocity (not √2·μ·g).
    box = MovableObject(name="box", shape=Disc(radius=0.25), pose=Pose2D(x=3, y=3), mass=5, friction=0.5)
    world = World(bounds=Bounds(x_min=-9, x_max=9, y_min=-9, y_max=9), robot=_robot(0, 0), movable=(box,))
    p = make()
    p.reset(world)
    s = p.get_state()
    s[7:9] = (2.0, 2.0)  # 2.83 m/s along the diagonal
    p.set_state(s)
    p.step((0.0, 0.0), 0.5)
    speed = float(np.hypot(*p.get_state()[7:9]))
    expected = 2 * 2**0.5 - 0.5 * 9.81 * 0.5
    assert speed == pytest.approx(expected, abs=0.05)


def test_two_rooms_scenario_builds() -> None:
    scenario = physplan.load_scenario("two-rooms")
    p = make()
    p.reset(scenario.world)
    assert np.array_equal(p.get_state(), np.array(scenario.world.initial_state()))
    assert p.step((10.0, 0.0), 0.5).robot_distance > 0


def test_skipping_contact_queries_never_changes_a_log() -> None:
    # The broad-phase shortcut must give the very logs of asking Bullet every sub-step.
    from physplan.testing.propagators import wall_world

    rng = np.random.default_rng(3)
    skipped = 0
    for world in (jam_world(), wall_world()):
        fast, slow = make(), make()
        fast.reset(world)
        slow.reset(world)
        slow._anything_within_reach = lambda *_args: True
        for _ in range(120):
            control = tuple(rng.uniform(-100, 100, 2))
            duration = float(rng.choice([0.05, 0.1, 0.3]))
            if not fast._touching and not fast._anything_within_reach(duration, float(np.hypot(*control))):
                skipped += 1
            assert fast.step(control, duration) == slow.step(control, duration)
            assert np.array_equal(fast.get_state(), slow.get_state())
    assert skipped > 20
