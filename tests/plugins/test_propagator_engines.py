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
