"""Conformance kit for a propagator's ``grasp`` capability (:class:`~physplan.plugin.protocols.Grasping`).

A simulator that declares ``grasp`` proves here that its grip keeps the
contract of the protocol, in the plane (a mobile robot with a gripper) and in
space (the Franka Panda of ``pybullet_data``, fixed at the origin), or in the
one it simulates. It needs a factory that returns a fresh, un-reset
propagator; the worlds are built here.

Use from pytest, one test per check::

    from physplan.testing.grasping import conformance_tests

    test_my_grip = conformance_tests(MyPropagator, spatial=False)  # a planar engine

The checks (SI units):

``planar_carry``
    A 1 kg box touching a robot's rim (a 60 N grip), grasped, then the robot
    driven sideways with 20 N for 1 s: the box moves with it, within 2 cm of
    its offset from the robot's centre, and the log counts an impulse on it.
``planar_too_heavy``
    An 8 kg box (78 N of weight, more than the 60 N grip holds) is not lifted:
    driven off the same way, the robot leaves it where it was (within 1 cm).
``planar_release``
    A carried box released comes to rest on the floor (1 s), then stays where
    it is while the robot backs away from it (within 1 cm): its floor friction
    is back and nothing holds it to the robot.
``spatial_layout``
    The state vector is the scene's (``2 × joints + 13`` per dynamic body), the
    arm starts at its home configuration, a step's log has one displacement and
    one impulse per dynamic body, joint targets are reached (every joint within
    0.05 rad of its target after 2 s), and a control of the wrong length is a
    :class:`~physplan.errors.PhysicsError`.
``spatial_carry``
    A 0.1 kg cube between the open fingers at the home configuration, grasped
    (100 N) before it can fall, then the base joint turned by 0.5 rad over 2 s:
    the cube turns with the hand about the base's axis (within 0.05 rad, its
    height within 2 cm); the log counts an impulse on it.
``spatial_too_heavy``
    A 20 kg cube (196 N of weight against a 100 N grip) grasped the same way
    is not held: within 1 s it has dropped more than 5 cm.
``spatial_release``
    A cube grasped then released falls (more than 10 cm within 1 s); a cube
    far from the fingers cannot be grasped (a PhysicsError).
``spatial_survives_set_state``
    A grasped cube is still carried after ``set_state(get_state())``.

``planar=False`` or ``spatial=False`` skips the checks of a kind of world the
propagator does not simulate (they raise :class:`unittest.SkipTest`).
"""

from __future__ import annotations

import math
import unittest
from collections.abc import Callable
from typing import Any

import numpy as np

from physplan.errors import PhysicsError
from physplan.models import (
    Arm,
    Body,
    Bounds,
    Box,
    Disc,
    Gripper,
    MovableObject,
    PlanarGripper,
    Pose2D,
    Pose3D,
    Robot,
    Scene,
    World,
)
from physplan.plugin.protocols import Grasping, Propagator
from physplan.testing._kit import ConformanceKit

__all__ = ["CHECKS", "PANDA_HOME", "GraspConformance", "conformance_tests", "hand_scene", "planar_grip_world"]

CHECKS: tuple[str, ...] = (
    "planar_carry",
    "planar_too_heavy",
    "planar_release",
    "spatial_layout",
    "spatial_carry",
    "spatial_too_heavy",
    "spatial_release",
    "spatial_survives_set_state",
)
"""Every check :meth:`GraspConformance.run` knows."""

PANDA_HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.03, 0.03)
"""Franka's ready configuration [rad], each finger open 30 mm [m]."""
HAND_POINT = (0.307, 0.0, 0.4853)
"""Where the Panda's grasp point (between its fingertips) is at :data:`PANDA_HOME`, the base at the origin [m]."""


def planar_grip_world(mass: float = 1.0) -> World:
    """A robot (10 kg, 100 N, a 60 N grip) with a 0.4 m box of ``mass`` [kg] touching its rim, east of it."""
    robot = Robot(
        name="robot",
        pose=Pose2D(x=0.0, y=0.0),
        shape=Disc(radius=0.25),
        mass=10.0,
        max_force=100.0,
        drag=2.0,
        gripper=PlanarGripper(grip_force=60.0),
    )
    box = MovableObject(
        name="box", pose=Pose2D(x=0.451, y=0.0), shape=Box(size_x=0.4, size_y=0.4), mass=mass, friction=0.5
    )
    half = 10.0
    return World(bounds=Bounds(x_min=-half, x_max=half, y_min=-half, y_max=half), robot=robot, movable=(box,))


def hand_scene(mass: float = 0.1, *, at: tuple[float, float, float] = HAND_POINT) -> Scene:
    """The Panda at the origin at :data:`PANDA_HOME`, a 5 cm cube of ``mass`` [kg] at ``at`` (between its fingers)."""
    arm = Arm(
        name="panda",
        base=Pose3D(x=0.0, y=0.0, z=0.0),
        home=PANDA_HOME,
        gripper=Gripper(max_force=100.0, opening=0.05),
        payload=3.0,
    )
    cube = Body(
        name="cube", shape=Box(size_x=0.05, size_y=0.05, size_z=0.05), pose=Pose3D(x=at[0], y=at[1], z=at[2]), mass=mass
    )
    floor = Body(name="floor", shape=Box(size_x=2.0, size_y=2.0, size_z=0.02), pose=Pose3D(x=0.3, y=0.0, z=-0.01))
    return Scene(robot=arm, bodies=(floor, cube))


class GraspConformance(ConformanceKit):
    """The grasp checks for one propagator implementation.

    :param factory: returns a fresh, un-reset propagator (no arguments).
    :param planar: run the checks in the plane.
    :param spatial: run the checks in space.
    """

    CHECKS = CHECKS

    def __init__(self, factory: Callable[[], Any], *, planar: bool = True, spatial: bool = True) -> None:
        self.factory = factory
        self.planar = planar
        self.spatial = spatial

    def _fresh(self, world: World | Scene) -> Any:
        if isinstance(world, World) and not self.planar:
            raise unittest.SkipTest("the propagator does not grasp in the plane")
        if isinstance(world, Scene) and not self.spatial:
            raise unittest.SkipTest("the propagator does not grasp in space")
        propagator = self.factory()
        if not isinstance(propagator, Propagator) or not isinstance(propagator, Grasping):
            raise AssertionError(f"{type(propagator).__name__} is not a Propagator with grasp(name, max_force)")
        propagator.reset(world)
        propagator.set_state(world.initial_state())
        return propagator

    # -- in the plane ------------------------------------------------------------------

    def _drive_off(
        self, propagator: Any, seconds: float = 1.0, force: tuple[float, float] = (0.0, 20.0)
    ) -> tuple[np.ndarray, Any]:
        logs = [propagator.step(force, 0.1) for _ in range(round(seconds / 0.1))]
        return np.asarray(propagator.get_state(), dtype=np.float64), logs

    def check_planar_carry(self) -> None:
        """A grasped box moves with the robot; the grip's force counts in the log."""
        world = planar_grip_world(1.0)
        propagator = self._fresh(world)
        start = np.asarray(propagator.get_state(), dtype=np.float64)
        propagator.grasp("box", 60.0)
        end, logs = self._drive_off(propagator)
        k = world.object_offset("box")
        robot_moved = math.hypot(end[0] - start[0], end[1] - start[1])
        if robot_moved < 0.1:
            raise AssertionError(f"the robot moved {robot_moved:.3f} m under 20 N for 1 s; expected more than 0.1 m")
        drift = math.hypot((end[k] - end[0]) - (start[k] - start[0]), (end[k + 1] - end[1]) - (start[k + 1] - start[1]))
        if drift > 0.02:
            raise AssertionError(f"the grasped box drifted {drift:.3f} m from its offset to the robot (≤ 0.02 m)")
        if sum(log.impulses[0] for log in logs) <= 0:
            raise AssertionError("the logs count no impulse on the carried box (the grip's force must count)")

    def check_planar_too_heavy(self) -> None:
        """A box whose weight exceeds the grip is not lifted: the robot drives off without it."""
        world = planar_grip_world(8.0)
        propagator = self._fresh(world)
        start = np.asarray(propagator.get_state(), dtype=np.float64)
        propagator.grasp("box", 60.0)
        end, _ = self._drive_off(propagator)
        k = world.object_offset("box")
        moved = math.hypot(end[k] - start[k], end[k + 1] - start[k + 1])
        if moved > 0.01:
            raise AssertionError(
                f"an 8 kg box in a 60 N grip moved {moved:.3f} m with the robot; it must stay (≤ 0.01 m)"
            )

    def check_planar_release(self) -> None:
        """A released box stays where it was put."""
        world = planar_grip_world(1.0)
        propagator = self._fresh(world)
        propagator.grasp("box", 60.0)
        self._drive_off(propagator, 0.5)
        propagator.release("box")
        placed, _ = self._drive_off(propagator, 1.0, (0.0, 0.0))  # the box comes to rest on the floor
        end, _ = self._drive_off(propagator, 1.0, (-20.0, 0.0))  # the robot backs away from it
        k = world.object_offset("box")
        moved = math.hypot(end[k] - placed[k], end[k + 1] - placed[k + 1])
        if moved > 0.01:
            raise AssertionError(f"the released box moved {moved:.3f} m as the robot drove off (≤ 0.01 m)")

    # -- in space ------------------------------------------------------------------------

    def check_spatial_layout(self) -> None:
        """The scene's state layout, the arm at home, per-body logs, joint targets reached, bad controls refused."""
        scene = hand_scene()
        propagator = self._fresh(scene)
        state = np.asarray(propagator.get_state(), dtype=np.float64)
        if state.shape != (scene.state_size,):
            raise AssertionError(
                f"the state has shape {state.shape}; the scene's layout has {scene.state_size} entries"
            )
        if not np.allclose(state[: scene.joints], PANDA_HOME, atol=1e-6):
            raise AssertionError(f"the arm starts at {state[: scene.joints].tolist()}, not its home {PANDA_HOME}")
        propagator.grasp("cube", 100.0)
        targets = list(PANDA_HOME)
        targets[0] += 0.3
        targets[3] += 0.2
        log = propagator.step(targets, 2.0)
        if len(log.displacements) != len(scene.movable) or len(log.impulses) != len(scene.movable):
            raise AssertionError(
                f"a step's log has {len(log.displacements)} displacements, {len(log.impulses)} impulses; "
                f"the scene has {len(scene.movable)} dynamic bodies"
            )
        now = np.asarray(propagator.get_state(), dtype=np.float64)[:7]
        error = float(np.abs(now - np.array(targets[:7])).max())
        if error > 0.05:
            raise AssertionError(f"after 2 s the joints are up to {error:.3f} rad from their targets (≤ 0.05 rad)")
        try:
            propagator.step(targets[:3], 0.1)
        except PhysicsError:
            pass
        else:
            raise AssertionError("a control of 3 values for a 9-joint arm was accepted; expected a PhysicsError")

    def _turn(self, propagator: Any, angle: float = 0.5, seconds: float = 2.0) -> Any:
        targets = list(PANDA_HOME)
        targets[0] += angle
        return propagator.step(targets, seconds)

    def check_spatial_carry(self) -> None:
        """A grasped cube turns with the hand about the base's axis."""
        scene = hand_scene()
        propagator = self._fresh(scene)
        propagator.grasp("cube", 100.0)
        log = self._turn(propagator)
        k = scene.object_offset("cube")
        state = np.asarray(propagator.get_state(), dtype=np.float64)
        turned = math.atan2(state[k + 1], state[k]) - math.atan2(HAND_POINT[1], HAND_POINT[0])
        if abs(turned - 0.5) > 0.05:
            raise AssertionError(f"the held cube turned {turned:.3f} rad about the base as the arm turned 0.5 rad")
        if abs(state[k + 2] - HAND_POINT[2]) > 0.02:
            raise AssertionError(f"the held cube's height changed by {state[k + 2] - HAND_POINT[2]:+.3f} m (≤ 0.02 m)")
        if log.impulses[scene.movable_index("cube")] <= 0:
            raise AssertionError("the log counts no impulse on the held cube (the grip's force must count)")

    def check_spatial_too_heavy(self) -> None:
        """A cube heavier than the grip holds drops out of the hand."""
        scene = hand_scene(mass=20.0)
        propagator = self._fresh(scene)
        propagator.grasp("cube", 100.0)
        propagator.step(list(PANDA_HOME), 1.0)
        z = float(propagator.get_state()[scene.object_offset("cube") + 2])
        if HAND_POINT[2] - z < 0.05:
            raise AssertionError(
                f"a 20 kg cube in a 100 N grip sank {HAND_POINT[2] - z:.3f} m in 1 s; expected > 0.05 m"
            )

    def check_spatial_release(self) -> None:
        """A released cube falls; a cube far from the fingers cannot be grasped."""
        scene = hand_scene()
        propagator = self._fresh(scene)
        propagator.grasp("cube", 100.0)
        propagator.step(list(PANDA_HOME), 0.2)
        propagator.release("cube")
        propagator.step(list(PANDA_HOME), 1.0)
        z = float(propagator.get_state()[scene.object_offset("cube") + 2])
        if HAND_POINT[2] - z < 0.1:
            raise AssertionError(f"a released cube fell {HAND_POINT[2] - z:.3f} m in 1 s; expected more than 0.1 m")
        far = self._fresh(hand_scene(at=(0.5, 0.3, 0.025)))
        try:
            far.grasp("cube", 100.0)
        except PhysicsError:
            return
        raise AssertionError("a cube 30 cm from the fingers was grasped; expected a PhysicsError")

    def check_spatial_survives_set_state(self) -> None:
        """The grip holds across ``set_state``."""
        scene = hand_scene()
        propagator = self._fresh(scene)
        propagator.grasp("cube", 100.0)
        propagator.step(list(PANDA_HOME), 0.1)
        propagator.set_state(propagator.get_state())
        self._turn(propagator)
        k = scene.object_offset("cube")
        state = np.asarray(propagator.get_state(), dtype=np.float64)
        turned = math.atan2(state[k + 1], state[k]) - math.atan2(HAND_POINT[1], HAND_POINT[0])
        if abs(turned - 0.5) > 0.05:
            raise AssertionError(
                f"after set_state the held cube turned {turned:.3f} rad with a 0.5 rad turn of the arm"
            )


def conformance_tests(
    factory: Callable[[], Any], *, planar: bool = True, spatial: bool = True
) -> Callable[[str], None]:
    """A pytest test function running every check of :data:`CHECKS`, one test each::

    test_my_grip = conformance_tests(MyPropagator, spatial=False)
    """
    import pytest

    @pytest.mark.parametrize("check", CHECKS)
    def test_grasp_conformance(check: str) -> None:
        GraspConformance(factory, planar=planar, spatial=spatial).run(check)

    return test_grasp_conformance
