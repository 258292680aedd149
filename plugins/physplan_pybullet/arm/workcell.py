"""The simulated work cell: a scene, the arm in it, and what the hand holds.

A held object is attached by a fixed constraint between the hand and the
object whose ``maxForce`` is the grip's force limit: a load beyond it pulls
the object out of place in the hand, which play-out detects as a slip. While
it is held, the fingers do not collide with it (they closed on it first), so
the constraint alone decides how much the grip holds.

Bullet's snapshots do not include constraints: :meth:`Workcell.save` and
:meth:`Workcell.restore` keep the grasp with the snapshot.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from physplan.errors import PhysicsError

from physplan_pybullet.arm.arm import PandaArm
from physplan_pybullet.arm.grasps import Grasp
from physplan_pybullet.arm.poses import Pose, Vector
from physplan_pybullet.arm.scene import Scene, SceneState
from physplan_pybullet.engine import pybullet

__all__ = ["Held", "Workcell", "WorkcellState"]


@dataclass(frozen=True)
class Held:
    """An object in the hand.

    :ivar body: its name.
    :ivar grasp: the grasp it was picked with.
    :ivar object_in_tool: its link frame in the tool frame when the constraint was made
        (the measured pose, not the planned one).
    :ivar up: the world's up direction at pick time, in the object's frame (to tell upright from toppled).
    :ivar picked_from: the object's link-frame pose before the pick.
    :ivar constraint: Bullet's id of the fixed constraint.
    """

    body: str
    grasp: Grasp
    object_in_tool: Pose
    up: Vector
    picked_from: Pose
    constraint: int


@dataclass(frozen=True)
class WorkcellState:
    """A snapshot of the world, of the grasp and of the motor commands (see :meth:`Workcell.save`)."""

    scene: SceneState
    held: Held | None
    arm_command: tuple[tuple[float, ...], tuple[float, ...]] | None
    finger_command: tuple[float, float] | None


class Workcell:
    """A scene with the Panda in it.

    :param scene: the world.
    :param arm: the arm, loaded into ``scene``.
    :param grip_force_limit: the most force [N] (and torque [N·m]) the grasp
        constraint transmits; heavier loads slip. The default is about what
        the Panda hand's two fingers hold by friction (70 N continuous grip
        force each, friction coefficient 0.7).
    :param finger_force: the force [N] each finger closes with.
    :param position_gain: Bullet's position gain of the joint motors (0, 1].
    :param velocity_gain: Bullet's velocity gain of the joint motors.

    Motor commands go through :meth:`command_arm` and :meth:`command_fingers`:
    Bullet keeps a motor's last command across snapshots, so the cell
    remembers them and :meth:`restore` sends them again.
    """

    def __init__(
        self,
        scene: Scene,
        arm: PandaArm,
        *,
        grip_force_limit: float = 100.0,
        finger_force: float = 20.0,
        position_gain: float = 0.3,
        velocity_gain: float = 1.0,
    ) -> None:
        if arm.scene is not scene:
            raise PhysicsError("the arm belongs to another scene")
        if not (math.isfinite(grip_force_limit) and grip_force_limit > 0):
            raise PhysicsError(f"grip_force_limit must be > 0 N, got {grip_force_limit!r}")
        self.scene = scene
        self.arm = arm
        self.grip_force_limit = float(grip_force_limit)
        self.finger_force = float(finger_force)
        self.position_gain = float(position_gain)
        self.velocity_gain = float(velocity_gain)
        self.held: Held | None = None
        self._arm_command: tuple[tuple[float, ...], tuple[float, ...]] | None = None
        self._finger_command: tuple[float, float] | None = None
        # Hold everything where it is, so that every snapshot carries a motor command to restore
        # (Bullet's default motors would otherwise drive the arm until the first command).
        self.command_arm(arm.configuration())
        self.command_fingers(max(arm.finger_positions()))

    # -- motors -----------------------------------------------------------------

    def command_arm(self, positions: Sequence[float], velocities: Sequence[float] | None = None) -> None:
        """Position-control the arm's joints towards ``positions`` [rad] at ``velocities`` [rad/s] (0 when None),
        each motor's torque capped at the joint's effort limit."""
        arm = self.arm
        target = tuple(float(v) for v in positions)
        speed = tuple(float(v) for v in velocities) if velocities is not None else (0.0,) * len(target)
        pybullet.setJointMotorControlArray(
            arm.uid,
            arm.joints,
            pybullet.POSITION_CONTROL,
            targetPositions=target,
            targetVelocities=speed,
            forces=arm.limits.effort,
            positionGains=(self.position_gain,) * len(target),
            velocityGains=(self.velocity_gain,) * len(target),
            physicsClientId=self.scene.client,
        )
        self._arm_command = (target, speed)

    def command_fingers(self, opening: float, force: float | None = None) -> None:
        """Position-control both fingers towards ``opening`` [m each] with at most ``force`` [N each]
        (the cell's finger force when None)."""
        arm = self.arm
        push = self.finger_force if force is None else float(force)
        target = min(max(float(opening), 0.0), arm.finger_travel)
        pybullet.setJointMotorControlArray(
            arm.uid,
            arm.fingers,
            pybullet.POSITION_CONTROL,
            targetPositions=(target, target),
            forces=(push, push),
            positionGains=(self.position_gain, self.position_gain),
            physicsClientId=self.scene.client,
        )
        self._finger_command = (target, push)

    @property
    def finger_target(self) -> float:
        """The opening [m] the fingers are being driven to now."""
        return self._finger_command[0] if self._finger_command is not None else max(self.arm.finger_positions())

    # -- grasping -------------------------------------------------------------

    def attach(self, body: str, grasp: Grasp, *, up: Vector, picked_from: Pose) -> Held:
        """Fix ``body`` to the hand where it is now; fingers stop colliding with it.

        :raises PhysicsError: when something is already held or ``body`` is static.
        """
        if self.held is not None:
            raise PhysicsError(f"the hand already holds {self.held.body!r}")
        if self.scene.spec(body).is_static:
            raise PhysicsError(f"{body!r} is static and cannot be picked")
        object_in_tool = self.arm.tool_pose().inverse() @ self.scene.pose(body)
        held = Held(body, grasp, object_in_tool, up, picked_from, -1)
        held = Held(body, grasp, object_in_tool, up, picked_from, self._constrain(held))
        self.held = held
        return held

    def _constrain(self, held: Held) -> int:
        """Make the fixed constraint that keeps ``held.body`` at ``held.object_in_tool``."""
        scene, arm = self.scene, self.arm
        c = scene.client
        uid = scene.body_id(held.body)
        hand = pybullet.getLinkState(arm.uid, arm.hand_link, computeForwardKinematics=True, physicsClientId=c)
        hand_com = Pose.of(hand[0], hand[1])
        # The object's centre-of-mass frame where the grasp puts it, in the hand's centre-of-mass frame.
        target = hand_com.inverse() @ arm.tool_pose() @ held.object_in_tool @ scene.com_offset(held.body)
        constraint = int(
            pybullet.createConstraint(
                arm.uid,
                arm.hand_link,
                uid,
                -1,
                pybullet.JOINT_FIXED,
                (0.0, 0.0, 0.0),
                target.position,
                (0.0, 0.0, 0.0),
                target.orientation,
                (0.0, 0.0, 0.0, 1.0),
                physicsClientId=c,
            )
        )
        pybullet.changeConstraint(constraint, maxForce=self.grip_force_limit, physicsClientId=c)
        for finger in arm.finger_links:
            pybullet.setCollisionFilterPair(arm.uid, uid, finger, -1, 0, physicsClientId=c)
        return constraint

    def detach(self) -> Held | None:
        """Remove the grasp constraint and let the fingers collide with the object again; returns what was held."""
        held = self.held
        if held is None:
            return None
        c = self.scene.client
        pybullet.removeConstraint(held.constraint, physicsClientId=c)
        uid = self.scene.body_id(held.body)
        for finger in self.arm.finger_links:
            pybullet.setCollisionFilterPair(self.arm.uid, uid, finger, -1, 1, physicsClientId=c)
        self.held = None
        return held

    def drift(self) -> tuple[float, float]:
        """How far the held object has moved in the hand since the grasp: (distance [m], angle [rad])."""
        if self.held is None:
            return (0.0, 0.0)
        now = self.arm.tool_pose().inverse() @ self.scene.pose(self.held.body)
        return now.distance(self.held.object_in_tool)

    # -- snapshots ------------------------------------------------------------------

    def save(self) -> WorkcellState:
        """Snapshot the world, the grasp and the motor commands."""
        return WorkcellState(self.scene.save(), self.held, self._arm_command, self._finger_command)

    def restore(self, state: WorkcellState) -> None:
        """Return to ``state``: bodies, joints, contacts, the grasp constraint and the motor commands."""
        if self.held is not None:
            self.detach()
        self.scene.restore(state.scene)
        if state.held is not None:
            held = state.held
            self.held = Held(
                held.body, held.grasp, held.object_in_tool, held.up, held.picked_from, self._constrain(held)
            )
        if state.arm_command is not None:
            self.command_arm(*state.arm_command)
        if state.finger_command is not None:
            self.command_fingers(*state.finger_command)
