"""Engine-level properties both bundled propagators must have, beyond the conformance kit.

Each test runs once per engine (pymunk, pybullet), built by name through the
plugin manager.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import physplan
import pytest
from physplan.errors import PhysicsError
from physplan.models import Pose2D
from physplan.plugin.manager import get_plugin_manager
from physplan.testing.propagators import jam_world

Factory = Callable[..., Any]


@pytest.fixture(params=["pymunk", "pybullet"])
def make(request: pytest.FixtureRequest) -> Factory:
    pytest.importorskip(request.param)
    component = get_plugin_manager().component("propagator", request.param)
    return component.create


def test_a_failed_reset_leaves_no_world_behind(make: Factory) -> None:
    from physplan.testing.propagators import push_world

    p = make()
    p.reset(push_world())
    bad = push_world().model_copy(update={"robot": push_world().robot.model_copy(update={"pose": Pose2D(x=0.4, y=0)})})
    with pytest.raises(PhysicsError, match="overlaps"):
        p.reset(bad)
    with pytest.raises(PhysicsError, match="reset"):
        p.step((1.0, 0.0), 0.1)


def test_contact_impulse_is_the_momentum_the_robot_hands_over(make: Factory) -> None:
    # A box pushed straight from rest: what the robot gave it is its momentum plus what friction took.
    from physplan.testing.propagators import push_world

    p = make()
    p.reset(push_world(mass=5.0, friction=0.5))
    given = sum(p.step((60.0, 0.0), 0.1).impulses[0] for _ in range(10))
    box_vx = p.get_state()[7]
    assert box_vx > 1.0
    assert given == pytest.approx(5.0 * box_vx + 0.5 * 5.0 * 9.81 * 1.0, rel=1e-6)


def test_impulses_are_split_when_the_robot_touches_two_objects(make: Factory) -> None:
    from physplan.models import Bounds, Box, Disc, MovableObject, Pose2D, Robot, World

    boxes = tuple(
        MovableObject(name=name, shape=Box(size_x=0.4, size_y=0.4), pose=Pose2D(x=0.4, y=y), mass=3, friction=0.3)
        for name, y in (("upper", 0.201), ("lower", -0.201))
    )
    robot = Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=0.0, y=0.0), mass=10, max_force=100)
    world = World(bounds=Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5), robot=robot, movable=boxes)
    p = make()
    p.reset(world)
    logs = [p.step((80.0, 0.0), 0.1) for _ in range(5)]
    upper = sum(log.impulses[0] for log in logs)
    lower = sum(log.impulses[1] for log in logs)
    assert upper > 0.5
    assert upper == pytest.approx(lower, rel=0.15)  # symmetric set-up; solvers are not exactly


@pytest.mark.parametrize("scenario", ["jam", "two-rooms"])
def test_random_histories_never_change_a_step(make: Factory, scenario: str) -> None:
    # From states met along a random walk (with objects frozen and thawed on the way), one
    # step in the long-lived propagator equals the same step in a fresh one, bit for bit.
    world = jam_world() if scenario == "jam" else physplan.load_scenario("two-rooms").world
    rng = np.random.default_rng(7)
    names = [body.name for body in world.movable]
    p = make()
    p.reset(world)
    seen = [p.get_state()]
    frozen: list[str] = []
    for _ in range(60):
        if rng.random() < 0.1:
            frozen = [name for name in names if rng.random() < 0.4]
            p.freeze(frozen)
        if rng.random() < 0.3:
            p.set_state(seen[int(rng.integers(len(seen)))])
        control, duration = tuple(rng.uniform(-100, 100, 2)), float(rng.choice([0.05, 0.1, 0.3]))
        start = p.get_state()
        log = p.step(control, duration)
        seen.append(p.get_state())
        fresh = make()
        fresh.reset(world)
        fresh.freeze(frozen)
        fresh.set_state(start)
        assert fresh.step(control, duration) == log
        assert np.array_equal(fresh.get_state(), seen[-1])


@pytest.mark.parametrize("name", ["pymunk", "pybullet"])
def test_the_declared_options_are_the_engines_own(name: str) -> None:
    """The options model a propagator is registered with names the engine's keywords, with the same defaults."""
    import inspect

    component = physplan.component("propagator", name)
    assert component.options_model is not None
    engine = type(component.create())
    parameters = inspect.signature(engine.__init__).parameters
    for option in component.options():
        assert option.name in parameters, option.name
        assert parameters[option.name].default == option.default, option.name
    with pytest.raises(physplan.PluginError, match=rf"propagator '{name}' .*option substep: Input should be greater"):
        component.create(substep=0)


# -- links to the robot: grasp and attach (both engines model them alike) --------------------------


def _gripped(make: Factory, mass: float, *, far: bool = False) -> tuple[Any, Any]:
    """A propagator on the grasp kit's world (a 0.4 m box of ``mass`` touching the robot's rim, a 60 N grip),
    with a second box far away when ``far``; the world is returned too."""
    from physplan.models import Box, MovableObject
    from physplan.testing.grasping import planar_grip_world

    world = planar_grip_world(mass)
    if far:
        other = MovableObject(
            name="far", pose=Pose2D(x=-5.0, y=-5.0), shape=Box(size_x=0.4, size_y=0.4), mass=1.0, friction=0.5
        )
        world = world.model_copy(update={"movable": (*world.movable, other)})
    p = make()
    p.reset(world)
    p.set_state(world.initial_state())
    return p, world


@pytest.mark.parametrize("force", [(100.0, 0.0), (0.0, -100.0), (70.0, 70.0)])
def test_a_load_beyond_the_grip_slips_and_the_grip_transmits_its_limit(make: Factory, force: tuple[float, ...]) -> None:
    """A 5.5 kg box (53.9 N of weight) in a 60 N grip: the grip holds √(60² − 53.9²) = 26.4 N in the plane, in
    every direction; the robot's full force asks 35 N of it, so it slips and the box gets exactly the limit."""
    p, world = _gripped(make, 5.5)
    p.grasp("box", 60.0)
    logs = [p.step(force, 0.1) for _ in range(10)]
    limit = np.sqrt(60.0**2 - (5.5 * world.gravity) ** 2)
    assert sum(log.impulses[0] for log in logs) == pytest.approx(limit * 1.0, rel=1e-6)
    state = p.get_state()
    k = world.object_offset("box")
    assert np.hypot(state[k + 3], state[k + 4]) == pytest.approx(limit / 5.5, rel=1e-6)  # along the pull
    assert np.hypot(state[k] - state[0] - 0.451, state[k + 1] - state[1]) > 0.3  # left behind: slipped


def test_a_light_load_stays_in_the_grip_whatever_the_direction(make: Factory) -> None:
    p, world = _gripped(make, 1.0)
    p.grasp("box", 60.0)
    for _ in range(10):
        p.step((70.0, 70.0), 0.1)
    state = p.get_state()
    k = world.object_offset("box")
    assert np.hypot(state[k] - state[0] - 0.451, state[k + 1] - state[1]) < 1e-3


def test_grasp_release_attach_detach_leave_nothing_behind(make: Factory) -> None:
    """Round trips: a released (or detached) box is an ordinary box again — the robot touches it, and a step
    from any state is the step of a propagator that never linked it, bit for bit."""
    p, world = _gripped(make, 1.0)
    p.grasp("box", 60.0)
    for _ in range(5):
        p.step((0.0, 20.0), 0.1)
    with pytest.raises(PhysicsError, match="already joined"):
        p.attach("box", 50.0)
    p.release("box")
    p.release("box")  # nothing held: nothing happens
    p.attach("box", 50.0)
    for _ in range(5):
        p.step((0.0, -20.0), 0.1)
    p.detach("box")
    state = p.get_state()
    k = world.object_offset("box")
    state[k + 3 : k + 6] = 0.0
    state[2:4] = (1.0, 0.0)  # the robot runs into the box
    never, _ = _gripped(make, 1.0)
    logs = []
    for q in (p, never):
        q.set_state(state)
        logs.append([q.step((50.0, 0.0), 0.1) for _ in range(5)])
    assert logs[0] == logs[1]
    assert np.array_equal(p.get_state(), never.get_state())
    assert sum(log.impulses[0] for log in logs[0]) > 0  # contact again


def test_set_state_and_freezing_keep_the_grip(make: Factory) -> None:
    """The grip survives ``set_state`` (a planner's snapshot: the same state gives the same steps) and a
    rebuild for freezing another object; the held object itself cannot be frozen."""
    p, world = _gripped(make, 1.0, far=True)
    p.grasp("box", 60.0)
    for _ in range(3):
        p.step((0.0, 20.0), 0.1)
    snapshot = p.get_state()
    first = [p.step((20.0, 10.0), 0.1) for _ in range(5)]
    end = p.get_state()
    p.set_state(snapshot)
    assert [p.step((20.0, 10.0), 0.1) for _ in range(5)] == first
    assert np.array_equal(p.get_state(), end)
    with pytest.raises(PhysicsError, match="joined to the robot"):
        p.freeze(["box"])
    p.freeze(["far"])
    for _ in range(5):
        p.step((-20.0, 0.0), 0.1)
    state = p.get_state()
    k = world.object_offset("box")
    assert np.hypot(state[k] - state[0] - 0.451, state[k + 1] - state[1]) < 2e-3
    assert state[2] < end[2] - 0.5  # the robot was slowed down westwards, the box with it


def test_a_tow_hook_drags_a_box_over_the_floor_within_its_limit(make: Factory) -> None:
    """``attach``: the box stays on the floor (μ·m·g = 9.8 N for 2 kg at μ 0.5); a 30 N hook drags it at a
    steady speed, a 5 N hook cannot move it and transmits exactly its limit."""
    p, world = _gripped(make, 2.0)
    k = world.object_offset("box")
    p.attach("box", 5.0)
    logs = [p.step((-50.0, 0.0), 0.1) for _ in range(10)]
    assert p.get_state()[k] == pytest.approx(0.451, abs=1e-6)
    assert sum(log.impulses[0] for log in logs) == pytest.approx(5.0, rel=1e-6)
    q, _ = _gripped(make, 2.0)
    q.attach("box", 30.0)
    for _ in range(10):
        q.step((-50.0, 0.0), 0.1)
    state = q.get_state()
    assert state[k] < 0.451 - 0.5
    assert state[k] - state[0] == pytest.approx(0.451, abs=0.02)
