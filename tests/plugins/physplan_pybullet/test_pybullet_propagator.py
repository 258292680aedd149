"""The pybullet propagator: the conformance kit (agreement with pymunk included), plus its specifics."""

from __future__ import annotations

import subprocess
import sys
from typing import Any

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
    get_plugin_manager().component("propagator", "pybullet").require("2d", "freeze", "exact-state", "attach", "grasp")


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


def test_the_state_is_what_bullet_holds() -> None:
    # get_state answers from what was written and read (Bullet gives back exactly what it was given).
    from physplan_pybullet.engine import pybullet

    def held(p: Any, state: np.ndarray) -> None:
        c = p._client
        robot = [v for joint in pybullet.getJointStates(p._robot, (0, 1), physicsClientId=c) for v in joint[:2]]
        assert state[[0, 2, 1, 3]].tolist() == robot
        for i in p._moving:
            (x, vx, *_), (y, vy, *_), (a, w, *_) = pybullet.getJointStates(p._ids[i], (0, 1, 2), physicsClientId=c)
            assert state[4 + 6 * i : 10 + 6 * i].tolist() == [x, y, a, vx, vy, w]

    world = jam_world()
    p: Any = make()
    p.reset(world)
    _random_walk(p, world, 11, 80, held)


def test_skipping_objects_at_rest_never_changes_a_log() -> None:
    # Objects at rest are read only once a contact names them: the very logs of reading every object always.
    woken_counts: list[int] = []
    for world in (jam_world(), physplan.load_scenario("two-rooms").world):
        lazy: Any = make()
        eager: Any = make()
        eager._sort_out = _all_active(eager)
        lazy._woken = _counting(lazy._woken, woken_counts)
        for p in (lazy, eager):
            p.reset(world)
        walks = [_random_walk(p, world, 5, 150) for p in (lazy, eager)]
        for (log, state), (eager_log, eager_state) in zip(*walks, strict=True):
            assert log == eager_log
            assert np.array_equal(state, eager_state)
    assert sum(woken_counts) > 5  # objects at rest were struck


def _all_active(p: Any) -> Any:
    return lambda _joints: (list(p._moving), set())


def _counting(wake: Any, counts: list[int]) -> Any:
    def counted(*args: Any) -> list[int]:
        found: list[int] = wake(*args)
        counts.append(len(found))
        return found

    return counted
