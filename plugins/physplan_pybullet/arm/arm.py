"""The Franka Emika Panda arm of ``pybullet_data``: a fixed base, limits from its URDF, inverse kinematics.

The stock URDF opens each finger 40 mm (80 mm between the fingers); the
benchmark's 80 mm blocks need more, so the arm loads a copy written into the
cache directory with a wider finger limit and the mesh paths made absolute
(the copy no longer lives next to its meshes).

Link inertias are computed by Bullet from the collision shapes: the URDF's
own tensors are a placeholder 0.1 kg·m² on every link, fingers included.
"""

from __future__ import annotations

import hashlib
import math
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pybullet_data  # type: ignore[import-untyped]
from physplan.errors import PhysicsError

from physplan_pybullet.arm.poses import IDENTITY, Pose
from physplan_pybullet.arm.scene import Scene
from physplan_pybullet.engine import pybullet

__all__ = [
    "ARM_JOINTS",
    "HOME",
    "IkSolution",
    "JointLimits",
    "PandaArm",
    "panda_urdf",
]

ARM_JOINTS = 7
"""Revolute joints of the arm (the two finger joints come after them)."""
HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
"""Franka's "ready" configuration [rad]: elbow up, hand pointing down."""
_FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
_TOOL_LINK = "panda_grasptarget"
_HAND_LINK = "panda_hand"


def panda_urdf(cache_dir: Path, finger_travel: float = 0.05) -> Path:
    """Write (once) a copy of pybullet_data's Panda URDF whose fingers each open ``finger_travel`` [m].

    Mesh references become absolute paths into ``pybullet_data``. The file name
    carries a hash of the content, so different settings never share a file.

    :raises PhysicsError: for a travel outside (0, 0.1] m.
    """
    if not (math.isfinite(finger_travel) and 0.0 < finger_travel <= 0.1):
        raise PhysicsError(f"finger_travel must be in (0, 0.1] m per finger, got {finger_travel!r}")
    source = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
    tree = ET.parse(source)
    meshes = (source.parent / "meshes").as_posix()
    for mesh in tree.iter("mesh"):
        name = mesh.get("filename", "")
        if name.startswith("package://meshes/"):
            mesh.set("filename", meshes + "/" + name.removeprefix("package://meshes/"))
    found = 0
    for joint in tree.iter("joint"):
        if joint.get("name") in _FINGER_JOINTS:
            limit = joint.find("limit")
            if limit is not None:
                limit.set("upper", f"{finger_travel:.6g}")
                found += 1
    if found != len(_FINGER_JOINTS):
        raise PhysicsError(f"{source}: expected the finger joints {_FINGER_JOINTS}, found {found}")
    text = ET.tostring(tree.getroot(), encoding="unicode")
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    cache_dir = Path(cache_dir)
    cache_dir.mkdir(parents=True, exist_ok=True)
    target = cache_dir / f"panda-fingers-{finger_travel * 1000:.0f}mm-{digest}.urdf"
    if not target.exists():
        partial = target.with_suffix(".tmp")
        partial.write_text(text, encoding="utf-8")
        partial.replace(target)
    return target


@dataclass(frozen=True)
class JointLimits:
    """Limits of the arm's joints, read from the URDF.

    :ivar names: joint names.
    :ivar lower: lower position limits [rad, or m for fingers].
    :ivar upper: upper position limits.
    :ivar velocity: velocity limits [rad/s or m/s].
    :ivar effort: torque [N·m] (force [N] for fingers) limits.
    """

    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]

    def contains(self, q: Sequence[float], tolerance: float = 1e-6) -> bool:
        """Whether every joint of ``q`` lies within its limits (± ``tolerance``)."""
        return all(lo - tolerance <= v <= hi + tolerance for v, lo, hi in zip(q, self.lower, self.upper, strict=True))


@dataclass(frozen=True)
class IkSolution:
    """An inverse-kinematics answer.

    :ivar q: the arm's joint positions [rad] (7), or None when no attempt passed every check.
    :ivar attempts: how many starts were tried (the first from the caller's seed configuration).
    :ivar position_error: distance [m] from the tool to the target of the best accepted (or last) attempt.
    :ivar orientation_error: angle [rad] between the tool's and the target's orientation, likewise.
    :ivar reason: why the last rejected attempt failed ('' when solved).
    """

    q: tuple[float, ...] | None
    attempts: int
    position_error: float
    orientation_error: float
    reason: str = ""


class PandaArm:
    """The Panda in a :class:`~physplan_pybullet.arm.scene.Scene`, fixed at ``base``.

    :param scene: the scene to load it into (the arm shares its physics client).
    :param base: pose of the arm's base link in the world.
    :param finger_travel: how far each finger opens [m] (the stock URDF: 0.04).
    :param home: the configuration the arm starts in [rad] (7 values); fingers start open.
    """

    def __init__(
        self,
        scene: Scene,
        base: Pose = IDENTITY,
        *,
        finger_travel: float = 0.05,
        home: Sequence[float] = HOME,
    ) -> None:
        self.scene = scene
        self.base = base
        self.urdf = panda_urdf(scene.cache_dir, finger_travel)
        c = scene.client
        self.uid = int(
            pybullet.loadURDF(str(self.urdf), base.position, base.orientation, useFixedBase=True, physicsClientId=c)
        )
        if self.uid < 0:
            raise PhysicsError(f"pybullet could not load {self.urdf}")
        joints: list[int] = []
        fingers: list[int] = []
        names, lower, upper, velocity, effort = [], [], [], [], []
        links: dict[str, int] = {}
        for j in range(pybullet.getNumJoints(self.uid, physicsClientId=c)):
            info = pybullet.getJointInfo(self.uid, j, physicsClientId=c)
            links[info[12].decode()] = j
            if info[2] == pybullet.JOINT_FIXED:
                continue
            name = info[1].decode()
            (fingers if name in _FINGER_JOINTS else joints).append(j)
            names.append(name)
            lower.append(float(info[8]))
            upper.append(float(info[9]))
            effort.append(float(info[10]))
            velocity.append(float(info[11]))
        if len(joints) != ARM_JOINTS or len(fingers) != len(_FINGER_JOINTS):
            raise PhysicsError(f"{self.urdf}: expected 7 arm joints and 2 finger joints")
        self.joints = tuple(joints)
        self.fingers = tuple(fingers)
        self.movable = self.joints + self.fingers
        self.limits = JointLimits(
            tuple(names[:ARM_JOINTS]),
            tuple(lower[:ARM_JOINTS]),
            tuple(upper[:ARM_JOINTS]),
            tuple(velocity[:ARM_JOINTS]),
            tuple(effort[:ARM_JOINTS]),
        )
        self.finger_limits = JointLimits(
            tuple(names[ARM_JOINTS:]),
            tuple(lower[ARM_JOINTS:]),
            tuple(upper[ARM_JOINTS:]),
            tuple(velocity[ARM_JOINTS:]),
            tuple(effort[ARM_JOINTS:]),
        )
        self.finger_travel = self.finger_limits.upper[0]
        self.tool_link = links[_TOOL_LINK]
        self.hand_link = links[_HAND_LINK]
        self.finger_links = tuple(fingers)  # a joint's child link has the joint's index
        self.link_names = {index: name for name, index in links.items()}
        self.link_names[-1] = "panda_link0"
        self._lower = np.array(self.limits.lower)
        self._upper = np.array(self.limits.upper)
        self.home = tuple(float(v) for v in home)
        if len(self.home) != ARM_JOINTS or not self.limits.contains(self.home):
            raise PhysicsError(f"home configuration {tuple(home)!r} is not 7 angles within the joint limits")
        self.set_configuration(self.home, (self.finger_travel, self.finger_travel))

    # -- configuration ----------------------------------------------------------

    def set_configuration(self, q: Sequence[float], fingers: Sequence[float] | None = None) -> None:
        """Teleport the arm to joint positions ``q`` [rad] (and the fingers to ``fingers`` [m]) at rest.

        Meant for collision queries and set-up; a running simulation moves the arm with motors.
        """
        c = self.scene.client
        values = [[float(v)] for v in q]
        indices = list(self.joints)
        if fingers is not None:
            values += [[float(v)] for v in fingers]
            indices += list(self.fingers)
        pybullet.resetJointStatesMultiDof(self.uid, indices, values, physicsClientId=c)

    def configuration(self) -> tuple[float, ...]:
        """The arm's joint positions now [rad] (7)."""
        states = pybullet.getJointStates(self.uid, self.joints, physicsClientId=self.scene.client)
        return tuple(float(s[0]) for s in states)

    def finger_positions(self) -> tuple[float, float]:
        """Each finger's opening now [m]."""
        a, b = pybullet.getJointStates(self.uid, self.fingers, physicsClientId=self.scene.client)
        return float(a[0]), float(b[0])

    def link_pose(self, link: int) -> Pose:
        """The URDF frame of ``link`` in the world, for the joint positions now."""
        state = pybullet.getLinkState(self.uid, link, computeForwardKinematics=True, physicsClientId=self.scene.client)
        return Pose.of(state[4], state[5])

    def tool_pose(self) -> Pose:
        """The grasp-target frame (between the fingertips; z: approach, y: finger closing axis) in the world."""
        return self.link_pose(self.tool_link)

    def hand_pose(self) -> Pose:
        """The hand link's frame in the world."""
        return self.link_pose(self.hand_link)

    def random_configuration(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Joint positions drawn uniformly within the limits [rad]."""
        return tuple(float(v) for v in rng.uniform(self._lower, self._upper))

    # -- inverse kinematics -------------------------------------------------------

    def inverse_kinematics(
        self,
        target: Pose,
        rng: np.random.Generator,
        *,
        start: Sequence[float] | None = None,
        restarts: int = 8,
        accept: Callable[[tuple[float, ...]], str] | None = None,
        position_tolerance: float = 1e-3,
        orientation_tolerance: float = 1e-2,
    ) -> IkSolution:
        """Joint positions that put the tool frame at ``target``.

        The first attempt starts from ``start`` (the configuration now when
        None), the others from configurations drawn with ``rng``; each is
        refined with Bullet's damped least squares, then checked: tool within
        ``position_tolerance`` [m] and ``orientation_tolerance`` [rad] of the
        target, joints within limits, and ``accept(q)`` returning '' (it
        returns a reason otherwise, e.g. a collision). The arm is left at
        the last configuration tried: call it inside a scene snapshot.

        :param restarts: random starts after the first (the budget of this call).
        """
        lower, upper = list(self.limits.lower), list(self.limits.upper)
        finger_lower, finger_upper = list(self.finger_limits.lower), list(self.finger_limits.upper)
        lows = lower + finger_lower
        highs = upper + finger_upper
        ranges = [hi - lo for lo, hi in zip(lows, highs, strict=True)]
        fingers = list(self.finger_positions())
        first = tuple(start) if start is not None else self.configuration()
        c = self.scene.client
        # The reason reported is that of the attempt that came closest: a collision of a pose that
        # was reached says more than a random restart that went nowhere.
        reason = "no attempt"
        best = (math.inf, math.inf)
        error = (math.inf, math.inf)
        attempts = 0
        for attempt in range(1 + max(0, restarts)):
            attempts += 1
            seed = first if attempt == 0 else self.random_configuration(rng)
            q = list(seed)
            # Bullet's solver starts from the body's joint state (its currentPositions argument gave
            # answers 5-40 cm off when it differed from that state), so the start is set first.
            self.set_configuration(q)
            for _ in range(3):
                answer = pybullet.calculateInverseKinematics(
                    self.uid,
                    self.tool_link,
                    target.position,
                    target.orientation,
                    lowerLimits=lows,
                    upperLimits=highs,
                    jointRanges=ranges,
                    restPoses=q + fingers,
                    maxNumIterations=100,
                    residualThreshold=1e-6,
                    physicsClientId=c,
                )
                q = [float(v) for v in answer[:ARM_JOINTS]]
                self.set_configuration(q)
                error = self.tool_pose().distance(target)
                if error[0] <= position_tolerance and error[1] <= orientation_tolerance:
                    break
            solution = self._wrapped(q)
            reached = error[0] <= position_tolerance and error[1] <= orientation_tolerance
            if not reached:
                why = f"tool {error[0] * 1000:.1f} mm / {math.degrees(error[1]):.1f}° from the target"
            elif not self.limits.contains(solution):
                why = "a joint beyond its limit"
            else:
                why = accept(solution) if accept is not None else ""
                if not why:
                    return IkSolution(solution, attempts, error[0], error[1])
            if error < best or reason == "no attempt":
                best, reason = error, why
        return IkSolution(None, attempts, best[0], best[1], reason)

    def _wrapped(self, q: Sequence[float]) -> tuple[float, ...]:
        """``q`` with each angle beyond its limits replaced by the same angle ± 2π where that is within them."""
        out = []
        for v, lo, hi in zip(q, self.limits.lower, self.limits.upper, strict=True):
            value = float(v)
            if not lo <= value <= hi:
                value = next(
                    (value + turn for turn in (-2.0 * math.pi, 2.0 * math.pi) if lo <= value + turn <= hi), value
                )
            out.append(value)
        return tuple(out)

    # -- statics --------------------------------------------------------------------

    def gravity_torques(
        self,
        q: Sequence[float],
        payload_mass: float = 0.0,
        payload_point: Sequence[float] | None = None,
    ) -> npt.NDArray[np.float64]:
        """Joint torques [N·m] (7) that hold the arm still at ``q`` against gravity, carrying a point mass.

        :param payload_mass: [kg] held at ``payload_point`` (world coordinates [m],
            computed at ``q``); the tool frame's origin when None.
        """
        c = self.scene.client
        self.set_configuration(q)
        fingers = list(self.finger_positions())
        positions = [float(v) for v in q] + fingers
        zeros = [0.0] * len(positions)
        torques = np.array(
            pybullet.calculateInverseDynamics(self.uid, positions, zeros, zeros, physicsClientId=c)[:ARM_JOINTS]
        )
        if payload_mass > 0:
            point = tuple(payload_point) if payload_point is not None else self.tool_pose().position
            state = pybullet.getLinkState(self.uid, self.hand_link, computeForwardKinematics=True, physicsClientId=c)
            # calculateJacobian wants the point in the link's centre-of-mass frame.
            local = Pose.of(state[0], state[1]).inverse().apply(point)
            linear, _ = pybullet.calculateJacobian(
                self.uid, self.hand_link, list(local), positions, zeros, zeros, physicsClientId=c
            )
            jacobian = np.array(linear)[:, :ARM_JOINTS]
            torques = torques + jacobian.T @ np.array([0.0, 0.0, payload_mass * self.scene.gravity])
        return torques
