"""The pybullet propagator in space: a :class:`~physplan.Scene` with its arm, built by :mod:`physplan_pybullet.arm`.

What the propagator protocol means for a scene (docs/plugins/propagator.md):

- **State**: the arm's joint positions (the seven arm joints, then the two
  fingers [rad, m]), their velocities, then each dynamic body's link-frame
  pose and velocity ``(x, y, z, qx, qy, qz, qw, vx, vy, vz, wx, wy, wz)``
  (the velocity of the link frame's origin, not of the centre of mass).
- **History independence**: a world that has been stepped is rebuilt from the
  scene when a state is written (Bullet keeps contact caches and solver state
  that a written pose does not reset); writing into a world that has not been
  stepped since it was built writes the state directly. A step from a state
  is therefore the same whatever was simulated before (about 0.1 s per rebuild
  with the Panda; the motion planners write a state once per action).
- **Step**: ``control`` is the arm's joint position targets (9 values); the
  joint motors (Bullet's ``POSITION_CONTROL``, torque capped at the URDF's
  effort limits; the fingers at the cell's finger force, both towards the
  mean of their two targets) drive towards them for ``duration``, cut into
  the fewest equal sub-steps of at most 1/240 s. The log has the tool
  frame's path length, each dynamic body's displacement, the impulse the arm
  gave each (contact normal forces and the grip constraint's force, times the
  sub-step) and whether an arm link above the base touched a static body.
- **Grasp**: a fixed constraint between the hand and the object where it
  sits now, force limit ``max_force`` (the engine's grip, :class:`~physplan_pybullet.arm.Workcell`);
  the fingers stop colliding with the held object. The object must be within
  :data:`GRASP_REACH` of a finger. The hand holds one object at a time. A
  state written with the object still in the hand keeps the grip (remade where
  the object sits); one that puts it out of reach lets it go.
- **Freeze**: a frozen body is rebuilt static where it stands; its slice of
  the state vector is kept as it was.
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt
from physplan.errors import PhysicsError
from physplan.models import Box as CoreBox
from physplan.models import Cylinder as CoreCylinder
from physplan.models import Mesh as CoreMesh
from physplan.models import Scene, StepLog
from physplan.models import Sphere as CoreSphere
from physplan.models.scene import BODY_STATE, Body

from physplan_pybullet.arm.arm import ARM_JOINTS, PandaArm
from physplan_pybullet.arm.grasps import Grasp
from physplan_pybullet.arm.poses import Pose
from physplan_pybullet.arm.scene import DEFAULT_TIMESTEP, BodySpec, Box, Cylinder, Mesh, Shape, Sphere
from physplan_pybullet.arm.scene import Scene as EngineScene
from physplan_pybullet.arm.workcell import Workcell
from physplan_pybullet.engine import pybullet

__all__ = ["GRASP_REACH", "PANDA_URDF", "SpatialPhysics", "default_cache_dir"]

PANDA_URDF = "franka_panda/panda.urdf"
"""The arm this propagator simulates (pybullet_data's Franka Panda)."""
GRASP_REACH = 0.01
"""How close [m] an object must be to a finger for the hand to take it into its grip."""
_OVERLAP = 0.03
"""Penetration [m] between bodies at the start beyond which a scene is refused (a convex decomposition may
overlap a neighbour by a few millimetres; Bullet pushes that apart)."""
_TOUCH = 1e-3
"""Contact points farther apart than this [m] are Bullet's look-ahead, not touching."""
_HIGHLIGHT = (0.95, 0.45, 0.1, 1.0)
_DYNAMIC = (0.25, 0.45, 0.8, 1.0)


def default_cache_dir() -> Path:
    """Where convex decompositions and the arm's URDF copy are kept: ``$PHYSPLAN_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/physplan/pybullet`` (``~/.cache/physplan/pybullet``)."""
    explicit = os.environ.get("PHYSPLAN_CACHE_DIR")
    if explicit:
        return Path(explicit).expanduser()
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base.expanduser() / "physplan" / "pybullet"


def _pose(position: Sequence[float], quaternion: Sequence[float]) -> Pose:
    return Pose.of(position, quaternion)


def engine_shape(body: Body) -> Shape:
    """The arm engine's shape of a scene body."""
    shape = body.shape
    if isinstance(shape, CoreBox):
        return Box((shape.size_x, shape.size_y, shape.size_z))
    if isinstance(shape, CoreCylinder):
        return Cylinder(shape.radius, shape.height)
    if isinstance(shape, CoreSphere):
        return Sphere(shape.radius)
    if isinstance(shape, CoreMesh):
        return Mesh(Path(shape.file), (shape.scale,) * 3, convex=shape.convex)
    raise PhysicsError(f"body {body.name!r}: the pybullet propagator cannot simulate a {type(shape).__name__}")


class SpatialPhysics:
    """A scene simulated by the arm engine: what :class:`~physplan_pybullet.propagator.PybulletPropagator`
    does once reset with a :class:`~physplan.Scene`.

    :param scene: the scene.
    :param cache_dir: where the engine keeps convex decompositions and the arm's URDF copy.
    :param iterations: Bullet solver iterations per step.
    :param finger_force: the force [N] each finger closes with.
    :raises PhysicsError: for an arm other than the Panda, a shape the engine cannot build, or bodies
        that overlap at the start, naming them.
    """

    def __init__(
        self, scene: Scene, *, cache_dir: Path | None = None, iterations: int = 50, finger_force: float = 20.0
    ) -> None:
        arm = scene.robot
        if not arm.urdf.replace("\\", "/").endswith(PANDA_URDF):
            raise PhysicsError(
                f"arm {arm.name!r}: the pybullet propagator simulates the Franka Panda ({PANDA_URDF}), not {arm.urdf!r}"
            )
        if len(arm.home) != ARM_JOINTS + 2:
            raise PhysicsError(
                f"arm {arm.name!r}: the Panda has {ARM_JOINTS} arm joints and 2 fingers, so home needs "
                f"{ARM_JOINTS + 2} values, got {len(arm.home)}"
            )
        if arm.gripper.kind != "fingers":
            raise PhysicsError(f"arm {arm.name!r}: the Panda's hand has fingers, not a {arm.gripper.kind} gripper")
        if arm.gripper.opening > 0.1:
            raise PhysicsError(f"arm {arm.name!r}: a finger opens at most 0.1 m, got {arm.gripper.opening:g} m")
        self.scene = scene
        self.cache_dir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        self.iterations = int(iterations)
        self.finger_force = float(finger_force)
        self._names = [b.name for b in scene.movable]
        self._index = {name: i for i, name in enumerate(self._names)}
        self._frozen: set[str] = set()
        self._frozen_state: dict[str, list[float]] = {}
        self._grips: dict[str, float] = {}
        self._cell: Workcell | None = None
        self._written: list[float] | None = None
        self._dirty = False
        self._dt = DEFAULT_TIMESTEP
        self._build(list(scene.initial_state()))
        self._check_overlaps()

    # -- building -----------------------------------------------------------------------

    @property
    def cell(self) -> Workcell:
        """The engine's work cell (the scene, the arm, the grip), at the engine's 240 Hz step."""
        cell = self._require()
        if self._dt != DEFAULT_TIMESTEP:
            pybullet.setPhysicsEngineParameter(fixedTimeStep=DEFAULT_TIMESTEP, physicsClientId=cell.scene.client)
            self._dt = DEFAULT_TIMESTEP
        return cell

    def _require(self) -> Workcell:
        if self._cell is None:
            raise PhysicsError("the scene's simulation is closed")
        return self._cell

    def _spec(self, body: Body, state: Sequence[float]) -> BodySpec:
        pose = _pose(body.pose.position, body.pose.quaternion)
        mass = body.mass
        if body.movable and body.name in self._frozen:
            values = self._frozen_state[body.name]
            pose = _pose(values[0:3], values[3:7])
            mass = 0.0
        elif body.movable:
            k = self.scene.object_offset(body.name)
            pose = _pose(state[k : k + 3], state[k + 3 : k + 7])
        return BodySpec(body.name, engine_shape(body), pose, mass=mass, friction=body.friction)

    def _build(self, state: list[float]) -> None:
        """A fresh simulation of the scene at ``state`` (frozen bodies static), with the grips remade."""
        if self._cell is not None:
            self._cell.scene.close()
            self._cell = None
        scene = self.scene
        arm = scene.robot
        engine = EngineScene(
            [self._spec(body, state) for body in scene.bodies],
            cache_dir=self.cache_dir,
            gravity=scene.gravity,
            solver_iterations=self.iterations,
        )
        try:
            base = _pose(arm.base.position, arm.base.quaternion)
            # Built at home (within the joint limits), then set to the state.
            panda = PandaArm(engine, base, finger_travel=arm.gripper.opening, home=arm.home[:ARM_JOINTS])
            cell = Workcell(engine, panda, grip_force_limit=arm.gripper.max_force, finger_force=self.finger_force)
        except BaseException:
            engine.close()
            raise
        self._cell = cell
        self._dt = DEFAULT_TIMESTEP
        self._write(state)
        self._regrasp()
        self._dirty = False

    def _regrasp(self) -> None:
        """Make the grips again where the objects sit now; one no longer in the hand is let go."""
        grips, self._grips = self._grips, {}
        for name, force in grips.items():
            with contextlib.suppress(PhysicsError):
                self.grasp(name, force)

    def _write(self, values: list[float]) -> None:
        cell = self._require()
        arm, engine = cell.arm, cell.scene
        c = engine.client
        n = self.scene.joints
        for joint, q, qd in zip(arm.movable, values[:n], values[n : 2 * n], strict=True):
            pybullet.resetJointState(arm.uid, joint, q, qd, physicsClientId=c)
        for name in self._names:
            if name in self._frozen:
                continue
            k = self.scene.object_offset(name)
            pose = _pose(values[k : k + 3], values[k + 3 : k + 7])
            linear, angular = values[k + 7 : k + 10], values[k + 10 : k + 13]
            # The state has the link frame's velocity; Bullet's base velocity is the centre of mass's.
            com = pose @ engine.com_offset(name)
            r = np.subtract(com.position, pose.position)
            v = np.add(linear, np.cross(angular, r))
            engine.set_pose(name, pose, (*v.tolist(), *angular))
        cell.command_arm(values[:ARM_JOINTS])
        cell.command_fingers(0.5 * (values[ARM_JOINTS] + values[ARM_JOINTS + 1]))
        self._written = list(values)

    def _check_overlaps(self) -> None:
        cell = self._require()
        engine = cell.scene
        c = engine.client
        pybullet.performCollisionDetection(physicsClientId=c)
        dynamic = {engine.body_id(name) for name in self._names}
        for point in pybullet.getContactPoints(physicsClientId=c):
            a, b, depth = point[1], point[2], -point[8]
            if depth <= _OVERLAP:
                continue
            if cell.arm.uid in (a, b):
                body = b if a == cell.arm.uid else a
                link = point[3] if a == cell.arm.uid else point[4]
                if link < 1:
                    continue  # the base stands on something
                raise PhysicsError(
                    f"arm {self.scene.robot.name!r} ({cell.arm.link_names.get(link, link)}) overlaps "
                    f"{engine.name_of(body)!r} by {depth * 1000:.0f} mm at its start"
                )
            if a in dynamic or b in dynamic:
                raise PhysicsError(
                    f"body {engine.name_of(a)!r} overlaps {engine.name_of(b)!r} by {depth * 1000:.0f} mm at its start"
                )

    def close(self) -> None:
        """Disconnect the engine's physics client."""
        if self._cell is not None:
            self._cell.scene.close()
            self._cell = None

    # -- state ------------------------------------------------------------------------------

    def get_state(self) -> npt.NDArray[np.float64]:
        """The scene's state vector (see the module docstring)."""
        if not self._dirty and self._written is not None:
            return np.array(self._written, dtype=np.float64)
        cell = self._require()
        arm, engine = cell.arm, cell.scene
        states = pybullet.getJointStates(arm.uid, arm.movable, physicsClientId=engine.client)
        out = [float(s[0]) for s in states] + [float(s[1]) for s in states]
        for name in self._names:
            if name in self._frozen:
                out.extend(self._frozen_state[name])
                continue
            pose = engine.pose(name)
            com = engine.com_pose(name)
            v, w = engine.velocity(name)
            r = np.subtract(pose.position, com.position)
            linear = np.add(v, np.cross(w, r))
            out.extend((*pose.position, *pose.orientation, *linear.tolist(), *w))
        return np.array(out, dtype=np.float64)

    def set_state(self, state: Sequence[float] | npt.NDArray[np.float64]) -> None:
        """Write ``state``; a world stepped since it was built is rebuilt first (history independence).

        :raises PhysicsError: for a wrong length or a non-finite entry, naming its owner.
        """
        values = self._checked(state)
        for name in self._frozen:
            k = self.scene.object_offset(name)
            self._frozen_state[name] = values[k : k + len(BODY_STATE)]
        if self._dirty:
            self._build(values)
        else:
            self._write(values)
            if self._require().held is not None:  # the constraint keeps the grip where the object is now
                self._require().detach()
                self._regrasp()

    def _checked(self, state: Sequence[float] | npt.NDArray[np.float64]) -> list[float]:
        try:
            values = [float(v) for v in np.asarray(state, dtype=np.float64).reshape(-1)]
        except (TypeError, ValueError):
            raise PhysicsError(f"state vector entries must be numbers, got {state!r}"[:200]) from None
        size = self.scene.state_size
        if len(values) != size:
            raise PhysicsError(
                f"state vector must have {size} entries (2 × {self.scene.joints} joints + 13 per dynamic body), "
                f"got {len(values)}"
            )
        for entry, value in enumerate(values):
            if not math.isfinite(value):
                raise PhysicsError(
                    f"state vector entry {entry} ({self.scene.state_owner(entry)}) is not finite: {value!r}"
                )
        return values

    # -- stepping ----------------------------------------------------------------------------

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        """Drive the joint motors towards the targets ``control`` [rad, m] for ``duration`` [s].

        :raises PhysicsError: for a control that is not one finite target per joint, or a duration that
            is not a positive finite number.
        """
        n_joints = self.scene.joints
        try:
            targets = [float(v) for v in control]
            duration = float(duration)
        except (TypeError, ValueError):
            raise PhysicsError(
                f"control must be {n_joints} joint targets [rad, m] and duration a number, got {control!r}"
            ) from None
        if len(targets) != n_joints or not all(math.isfinite(v) for v in targets):
            raise PhysicsError(f"control must be {n_joints} finite joint targets [rad, m], got {control!r}"[:200])
        if not (duration > 0.0 and math.isfinite(duration)):
            raise PhysicsError(f"duration must be a positive finite number of seconds, got {duration!r}")
        cell = self._require()
        arm, engine = cell.arm, cell.scene
        c = engine.client
        n = max(1, math.ceil(duration / DEFAULT_TIMESTEP - 1e-9))
        dt = duration / n
        if dt != self._dt:
            pybullet.setPhysicsEngineParameter(fixedTimeStep=dt, physicsClientId=c)
            self._dt = dt
        cell.command_arm(targets[:ARM_JOINTS])
        cell.command_fingers(0.5 * (targets[ARM_JOINTS] + targets[ARM_JOINTS + 1]))
        ids = [engine.body_id(name) for name in self._names]
        index = {uid: i for i, uid in enumerate(ids)}
        static = {engine.body_id(name) for name in engine.names} - set(ids)
        static |= {engine.body_id(name) for name in self._frozen}
        moving = [i for i, name in enumerate(self._names) if name not in self._frozen]
        starts = {i: engine.pose(self._names[i]).position for i in moving}
        impulses = [0.0] * len(ids)
        held = cell.held
        grip = (index[engine.body_id(held.body)], held.constraint) if held is not None else None
        touched = False
        tool = arm.tool_pose().position
        distance = 0.0
        for _ in range(n):
            pybullet.stepSimulation(physicsClientId=c)
            for point in pybullet.getContactPoints(bodyA=arm.uid, physicsClientId=c):
                if point[8] > _TOUCH:
                    continue
                other = point[2]
                if other in static:
                    touched = touched or point[3] >= 1
                elif other in index:
                    impulses[index[other]] += abs(point[9]) * dt
            if grip is not None:
                force = pybullet.getConstraintState(grip[1], physicsClientId=c)
                impulses[grip[0]] += math.sqrt(sum(float(f) * float(f) for f in force[:3])) * dt
            now = arm.tool_pose().position
            distance += math.dist(now, tool)
            tool = now
        engine.steps += n
        self._dirty = True
        displacements = [0.0] * len(ids)
        for i in moving:
            displacements[i] = math.dist(engine.pose(self._names[i]).position, starts[i])
        if not math.isfinite(distance + sum(displacements)):
            raise PhysicsError("the simulation diverged (a non-finite pose)")
        return StepLog(distance, tuple(displacements), tuple(impulses), touched)

    def mark_stepped(self) -> None:
        """Note that the engine was stepped by someone else (a motion planner through :attr:`cell`)."""
        self._dirty = True
        held = self._require().held
        self._grips = {held.body: self._require().grip_force_limit} if held is not None else {}

    # -- freezing and grasping ------------------------------------------------------------------

    def freeze(self, names: Iterable[str]) -> None:
        """Hold exactly the named dynamic bodies still (rebuilt static where they stand); ``[]`` thaws all.

        :raises PhysicsError: for a name that is not a dynamic body.
        """
        wanted = set()
        for name in names:
            if name not in self._index:
                raise PhysicsError(
                    f"cannot freeze {name!r}: not a dynamic body (dynamic: {', '.join(self._names) or 'none'})"
                )
            wanted.add(name)
        if wanted == self._frozen:
            return
        state = self.get_state().tolist()
        for name in wanted - self._frozen:
            k = self.scene.object_offset(name)
            self._frozen_state[name] = state[k : k + len(BODY_STATE)]
            self._grips.pop(name, None)
        for name in self._frozen - wanted:
            del self._frozen_state[name]
        self._frozen = wanted
        self._build(state)

    @property
    def frozen(self) -> frozenset[str]:
        """Names of the frozen bodies."""
        return frozenset(self._frozen)

    def grasp(self, name: str, max_force: float) -> None:
        """Fix dynamic body ``name`` to the hand where it sits now, the constraint's limit ``max_force`` [N].

        :raises PhysicsError: for an unknown or frozen body, a non-positive force, a body no finger
            touches (within :data:`GRASP_REACH`), or a hand that holds another body.
        """
        if name not in self._index or name in self._frozen:
            raise PhysicsError(f"cannot grasp {name!r}: not a dynamic body that moves")
        if not (math.isfinite(max_force) and max_force > 0):
            raise PhysicsError(f"grip force limit must be > 0 N, got {max_force!r}")
        cell = self._require()
        arm, engine = cell.arm, cell.scene
        if cell.held is not None:
            if cell.held.body != name:
                raise PhysicsError(f"cannot grasp {name!r}: the hand holds {cell.held.body!r}")
            cell.grip_force_limit = float(max_force)
            pybullet.changeConstraint(cell.held.constraint, maxForce=float(max_force), physicsClientId=engine.client)
            self._grips[name] = float(max_force)
            return
        uid = engine.body_id(name)
        gap = min(
            (
                p[8]
                for finger in arm.finger_links
                for p in pybullet.getClosestPoints(
                    arm.uid, uid, GRASP_REACH, linkIndexA=finger, physicsClientId=engine.client
                )
            ),
            default=None,
        )
        if gap is None:
            raise PhysicsError(
                f"cannot grasp {name!r}: no finger is within {GRASP_REACH * 1000:.0f} mm of it "
                "(the hand takes what it touches)"
            )
        object_in_tool = arm.tool_pose().inverse() @ engine.pose(name)
        closing = object_in_tool.inverse().rotate((0.0, 1.0, 0.0))
        grasp = Grasp(object_in_tool.inverse(), width=engine.extent(name, closing), family="held")
        start = self.scene.body(name).pose
        upright = Pose(orientation=start.quaternion)
        cell.grip_force_limit = float(max_force)
        cell.attach(
            name,
            grasp,
            up=upright.inverse().rotate((0.0, 0.0, 1.0)),
            picked_from=Pose(engine.pose(name).position, upright.orientation),
        )
        cell.command_fingers(max(arm.finger_positions()))
        self._grips[name] = float(max_force)

    def release(self, name: str) -> None:
        """Let go of ``name`` where it is (nothing if the hand does not hold it)."""
        cell = self._require()
        if cell.held is not None and cell.held.body == name:
            cell.detach()
        self._grips.pop(name, None)

    @property
    def held(self) -> tuple[str, ...]:
        """The bodies the hand holds."""
        return tuple(self._grips)

    # -- pictures -----------------------------------------------------------------------------------

    def render(self, width: int, height: int, *, highlight: Sequence[str] = ()) -> npt.NDArray[np.uint8]:
        """An RGB picture (``height`` × ``width`` × 3) of the scene now, by pybullet's TinyRenderer (no display).

        The camera looks down at 30° from the front left on the arm's base and the bodies' start; bodies in
        ``highlight`` are orange, the other dynamic bodies blue, static bodies grey.

        :raises PhysicsError: for a size that is not positive, or above 4096 pixels.
        """
        if not (0 < width <= 4096 and 0 < height <= 4096):
            raise PhysicsError(f"a picture is 1 to 4096 pixels wide and high, got {width} × {height}")
        cell = self._require()
        engine = cell.scene
        c = engine.client
        for name in self._names:
            colour = _HIGHLIGHT if name in highlight else _DYNAMIC
            pybullet.changeVisualShape(engine.body_id(name), -1, rgbaColor=colour, physicsClientId=c)
        # Framed on where things start (the same camera for every picture of a scene): the arm's base and
        # the bodies, the arm's reach above its base.
        base = self.scene.robot.base.position
        points = [base, (base[0], base[1], base[2] + 0.9), *(b.pose.position for b in self.scene.bodies)]
        points = [p for p in points if math.dist(p, base) < 1.5]
        low, high = np.min(points, axis=0), np.max(points, axis=0)
        target = ((low + high) / 2).tolist()
        target[2] = float(low[2] + 0.35 * (high[2] - low[2]))
        spread = float(np.linalg.norm(high - low))
        view = pybullet.computeViewMatrixFromYawPitchRoll(target, max(1.2, 1.2 * spread), 40.0, -30.0, 0.0, 2)
        projection = pybullet.computeProjectionMatrixFOV(45.0, width / height, 0.05, 10.0)
        _, _, rgb, _, _ = pybullet.getCameraImage(
            width, height, view, projection, renderer=pybullet.ER_TINY_RENDERER, physicsClientId=c
        )
        image = np.reshape(np.asarray(rgb, dtype=np.uint8), (height, width, 4))[:, :, :3]
        return np.ascontiguousarray(image)
