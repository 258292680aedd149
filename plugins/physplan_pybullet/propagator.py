"""The pybullet propagator: every body a planar jointed multibody (docs/architecture.md says why).

Reset with a :class:`~physplan.Scene` (bodies in space and an arm), the
propagator hands everything to :class:`physplan_pybullet.spatial.SpatialPhysics`
instead: this module's model is the plane's.

Model (the same as the pymunk propagator's, so a World behaves alike in both):

- No gravity and no ground plane. The robot is a fixed-base multibody with a
  prismatic x and a prismatic y joint carrying a cylinder of the robot's mass;
  each movable object adds a revolute z joint (its yaw) and carries a box or
  cylinder. Joint positions and velocities are then the whole dynamic state.
- The control force, clipped to ``max_force`` [N], minus the floor drag
  ``drag·v`` [N], is a ``TORQUE_CONTROL`` command on the robot's joints at every
  sub-step (their default velocity motors are switched off).
- Floor friction is a ``VELOCITY_CONTROL`` motor with target velocity 0 on each
  object joint, with one friction circle: the x and y motors together never
  exert more than ``F`` [N] (``F`` = the required push force, μ·m·g with the
  world's g unless ``min_push_force`` is given), in any direction. Each motor's
  limit is a box, so the circle is kept by splitting ``F`` between the axes at
  every sub-step: along the object's velocity while it slides (then both motors
  saturate and the friction is ``F`` against the motion, Coulomb's law); and for
  an object at rest or about to stop (slower than friction stops in one
  sub-step), each axis first gets all of ``F``, and if the two motors together
  needed more than ``F`` the sub-step is redone from its start with ``F`` split
  along the friction they needed (the object then slides, as it must). The
  yaw motor may use at most ``F·r̄`` [N·m] (``r̄`` the mean distance of the
  footprint from its centre).
- Body-body contacts are inelastic, with friction ``contact_friction``.
- Fixed obstacles (boxes, discs, convex or concave polygons) and the four walls
  that model the world bounds are static bodies; touching a bound wall is *not*
  reported as a fixed-obstacle contact.
- A frozen object is rebuilt as a static body (no joints to solve).
- Links (capabilities ``attach`` and ``grasp``, the pymunk propagator's model):
  a ``JOINT_POINT2POINT`` constraint between the robot's link and the object's
  holds the object's centre at its offset from the robot's centre (the robot
  never turns, so the offset is fixed; the pivot sits at the object's height,
  so the vertical row carries nothing), free to turn about it, up to a force
  limit; robot and object do not collide while linked. ``attach`` (a tow
  hook) leaves the object on the floor, with its friction, and a limit of
  ``max_force``; ``grasp`` lifts it: its friction motors go slack and the
  limit is what the grip's friction leaves once the weight is held,
  √(F² − (m·g)²) (a friction cone; an object whose weight exceeds F is not
  lifted and gets no constraint: it stays on the floor). The limit is one
  circle, as Chipmunk's pivot clamps it: Bullet clamps each of the
  constraint's rows on its own, so the constraint may use √2 times the limit
  per axis (the box around the circle), its force is read back after every
  sub-step (``getConstraintState``), and when it exceeds the limit in the
  plane the sub-step is redone from its start with the constraint slack and
  the limit applied along that force to the object and against it to the
  robot (the grip slips: Coulomb's law, as for the floor). The force counts
  in the step log's ``impulses``. A linked object is always read. Links
  survive ``set_state`` and the rebuilds of ``freeze``.

Each Bullet query costs a few microseconds (it copies the server's state), so
a step asks only for what can change: an object at rest, with its friction
split for rest, that no contact point names cannot move and its motors exert
nothing, so it is read only once a contact names it; and the joint states
written and read are kept, so ``get_state`` asks Bullet nothing (it gives back
exactly what it was given).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from physplan.errors import PhysicsError
from physplan.models import (
    Box,
    Disc,
    Polygon,
    Scene,
    StepLog,
    World,
    bounding_radius,
    convex_pieces,
    footprint,
    mean_radius,
    planar,
)
from physplan.models.limits import integration_problems
from physplan.physics.checks import checked_state, checked_step

from physplan_pybullet.engine import pybullet

if TYPE_CHECKING:
    from physplan_pybullet.spatial import SpatialPhysics

__all__ = ["PybulletPropagator", "mean_radius"]

_OVERLAP_TOLERANCE = 1e-4
"""Penetration [m] tolerated between bodies at reset (touching is fine)."""
_TOUCH_DISTANCE = 1e-3
"""Contact points farther apart than this [m] are Bullet's look-ahead, not touching."""
_AT_REST = (1.0, 1.0)
"""Friction split of an object at rest: each of its x and y motors may first use all of ``F``."""
_OBJECT_JOINTS = (0, 1, 2)
"""An object's joints: prismatic x, prismatic y, revolute z."""
_ROBOT_JOINTS = (0, 1)
"""The robot's joints: prismatic x, prismatic y."""
_ALL_CONTACTS = (-1, -1, -2, -2)
"""getContactPoints's bodyA, bodyB, linkIndexA, linkIndexB for every contact (its defaults)."""
_STILL = (0.0, 0.0, 0.0)
"""Target velocities of an object's friction motors."""
_CIRCLE_TOLERANCE = 1e-6
"""Relative excess over ``F`` the x and y friction motors may use together before a sub-step is redone."""
_BOX = math.sqrt(2.0)
"""A link's constraint may first use this times its limit on each axis: the box around the limit's circle."""


class PybulletPropagator:
    """Planar physics of a :class:`~physplan.World` with pybullet (DIRECT mode, one client each).

    :param substep: physics sub-step [s]; a step of ``duration`` runs
        ``ceil(duration / substep)`` equal sub-steps.
    :param iterations: Bullet solver iterations per sub-step.
    :param contact_friction: friction coefficient of body-body contacts [-].
    :param wall_thickness: thickness of the bound walls [m].
    :param exact: start every step without Bullet's contact manifolds, so that a
        step depends on the state vector only (history independence).
    :param engine_parameters: extra ``pybullet.setPhysicsEngineParameter`` keywords.
    :param seed: accepted for interface compatibility; the simulation is deterministic.
    :param cache_dir: for a scene: where the arm engine keeps convex decompositions and its URDF copy
        (default: :func:`physplan_pybullet.spatial.default_cache_dir`).
    """

    def __init__(
        self,
        *,
        substep: float = 1.0 / 60.0,
        iterations: int = 50,
        contact_friction: float = 0.3,
        wall_thickness: float = 1.0,
        exact: bool = True,
        engine_parameters: dict[str, float] | None = None,
        seed: int | None = None,
        cache_dir: str | None = None,
    ) -> None:
        if not (math.isfinite(substep) and substep > 0):
            raise PhysicsError(f"substep must be a positive number of seconds, got {substep!r}")
        if iterations < 1:
            raise PhysicsError(f"iterations must be at least 1, got {iterations!r}")
        if not (math.isfinite(contact_friction) and contact_friction >= 0):
            raise PhysicsError(f"contact_friction must be >= 0, got {contact_friction!r}")
        self.substep = float(substep)
        self.iterations = int(iterations)
        self.contact_friction = float(contact_friction)
        self.wall_thickness = float(wall_thickness)
        self.exact = bool(exact)
        self.engine_parameters = dict(engine_parameters or {})
        self.seed = seed
        self.cache_dir = cache_dir
        self._world: World | None = None
        self._spatial: SpatialPhysics | None = None
        self._client = pybullet.connect(pybullet.DIRECT)
        self._dt_set = -1.0

    def close(self) -> None:
        """Disconnect from the pybullet server (also done when garbage collected)."""
        self._close_spatial()
        if self._client is not None and self._client >= 0:
            with contextlib.suppress(pybullet.error):  # already gone at interpreter shutdown
                pybullet.disconnect(physicsClientId=self._client)
            self._client = -1

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()

    # -- building -----------------------------------------------------------

    def reset(self, world: World | Scene) -> None:
        """Build the simulation of ``world`` at its start state; nothing is frozen.

        A scene in space goes to :class:`~physplan_pybullet.spatial.SpatialPhysics`.

        :raises PhysicsError: for an unsupported shape, a body outside the bounds,
            or bodies that overlap, naming the body.
        """
        self._close_spatial()
        if isinstance(world, Scene):
            from physplan_pybullet.spatial import SpatialPhysics

            self._world = None
            self._spatial = SpatialPhysics(
                world,
                cache_dir=None if self.cache_dir is None else Path(self.cache_dir),
                iterations=self.iterations,
            )
            return
        world = planar(world, f"propagator {type(self).__name__}")
        problems = integration_problems(world, substep=self.substep)
        if problems:
            raise PhysicsError(str(problems[0]))
        robot = world.robot
        if not isinstance(robot.shape, Disc):
            raise PhysicsError(f"robot {robot.name!r}: the robot must be a disc")
        for obj in world.movable:
            if not isinstance(obj.shape, Box | Disc):
                raise PhysicsError(f"movable object {obj.name!r}: only box and disc shapes can move, got a polygon")
        self._world = world
        self._size = world.state_size
        self._robot_name = robot.name
        self._max_force = robot.max_force
        self._drag = robot.drag
        self._names = [obj.name for obj in world.movable]
        self._index = {name: i for i, name in enumerate(self._names)}
        self._push_force = [world.sliding_force(obj) for obj in world.movable]
        self._push_torque = [
            f * mean_radius(obj.shape)  # type: ignore[arg-type]
            for f, obj in zip(self._push_force, world.movable, strict=True)
        ]
        self._frozen: set[int] = set()
        self._frozen_state: dict[int, npt.NDArray[np.float64]] = {}
        # Links to the robot: object index -> (kind, joint force limit or None when not lifted, offset).
        self._link_specs: dict[int, tuple[str, float | None, tuple[float, float]]] = {}
        self._centre_z = [_height(_movable_shape(o.shape)) / 2 for o in world.movable]
        try:
            self._build(np.array(world.initial_state(), dtype=np.float64))
            self._check_placement(world)
        except PhysicsError:
            self._world = None  # unusable until a good reset
            raise

    def _build(self, state: npt.NDArray[np.float64]) -> None:
        """A fresh simulation of the world with the current frozen set, at ``state``."""
        world = self._require_world()
        c = self._client
        pybullet.resetSimulation(physicsClientId=c)
        pybullet.setGravity(0, 0, 0, physicsClientId=c)
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=self.substep,
            numSubSteps=0,
            numSolverIterations=self.iterations,
            deterministicOverlappingPairs=1,
            # A step must not depend on the impulses of earlier ones.
            warmStartingFactor=0.0,
            physicsClientId=c,
        )
        if self.engine_parameters:
            pybullet.setPhysicsEngineParameter(**self.engine_parameters, physicsClientId=c)
        self._dt_set = self.substep
        friction = math.sqrt(self.contact_friction)
        self._fixed_ids: set[int] = set()
        self._labels: dict[int, str] = {}
        for obstacle in world.fixed:
            pose = (obstacle.pose.x, obstacle.pose.y, obstacle.pose.yaw)
            for body in self._static_bodies(obstacle.shape, pose, obstacle.name, friction):
                self._fixed_ids.add(body)
                self._labels[body] = f"fixed obstacle {obstacle.name!r}"
        self._bound_ids: set[int] = set()
        self._add_bound_walls(world, friction)
        self._reach = [bounding_radius(o.shape) for o in world.movable]
        self._touching = True

        values = state.tolist()
        self._ids: list[int] = []
        for i, obj in enumerate(world.movable):
            k = 4 + 6 * i
            if i in self._frozen:
                pose = (values[k], values[k + 1], values[k + 2])
                (body,) = self._static_bodies(obj.shape, pose, obj.name, friction)
            else:
                body = self._planar_body(_movable_shape(obj.shape), obj.mass, friction, yaw=True)
                self._set_joint_friction(body, self._push_force[i], self._push_force[i], self._push_torque[i])
            self._ids.append(body)
            self._labels[body] = f"movable object {obj.name!r}"
        self._robot = self._planar_body(world.robot.shape, world.robot.mass, friction, yaw=False)
        self._labels[self._robot] = f"robot {self._robot_name!r}"
        # Switch the robot's default velocity motors off so that torque commands act.
        pybullet.setJointMotorControlArray(
            self._robot, [0, 1], pybullet.VELOCITY_CONTROL, forces=[0.0, 0.0], physicsClientId=c
        )
        self._moving = [i for i in range(len(self._ids)) if i not in self._frozen]
        self._moving_ids = [self._ids[i] for i in self._moving]
        self._id_index = {body: i for i, body in enumerate(self._ids)}
        self._friction_split = dict.fromkeys(self._moving, _AT_REST)
        self._mass = {i: world.movable[i].mass for i in self._moving}
        self._write_state(values)
        # The joints of the links to the robot (object index -> (constraint id, force limit)) and
        # the lifted objects (no floor friction); resetSimulation removed the old ones.
        self._links: dict[int, tuple[int, float]] = {}
        self._lifted: set[int] = set()
        for i in sorted(self._link_specs):
            self._make_link(i)

    def _shape(self, shape: Box | Disc, friction: float) -> int:
        c = self._client
        if isinstance(shape, Box):
            return int(
                pybullet.createCollisionShape(
                    pybullet.GEOM_BOX,
                    halfExtents=[shape.size_x / 2, shape.size_y / 2, shape.size_z / 2],
                    physicsClientId=c,
                )
            )
        return int(
            pybullet.createCollisionShape(
                pybullet.GEOM_CYLINDER, radius=shape.radius, height=shape.height, physicsClientId=c
            )
        )

    def _planar_body(self, shape: Box | Disc, mass: float, friction: float, *, yaw: bool) -> int:
        """A fixed-base multibody: prismatic x, prismatic y (, revolute z) carrying ``shape``."""
        c = self._client
        col = self._shape(shape, friction)
        height = shape.size_z if isinstance(shape, Box) else shape.height
        n = 3 if yaw else 2
        masses = [0.0] * (n - 1) + [mass]
        shapes = [-1] * (n - 1) + [col]
        axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]][:n]
        types = [pybullet.JOINT_PRISMATIC, pybullet.JOINT_PRISMATIC, pybullet.JOINT_REVOLUTE][:n]
        body = pybullet.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=-1,
            basePosition=[0.0, 0.0, height / 2],
            linkMasses=masses,
            linkCollisionShapeIndices=shapes,
            linkVisualShapeIndices=[-1] * n,
            linkPositions=[[0, 0, 0]] * n,
            linkOrientations=[[0, 0, 0, 1]] * n,
            linkInertialFramePositions=[[0, 0, 0]] * n,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
            linkParentIndices=list(range(n)),
            linkJointTypes=types,
            linkJointAxis=axes,
            useMaximalCoordinates=0,
            physicsClientId=c,
        )
        for link in range(-1, n):
            pybullet.changeDynamics(
                body,
                link,
                lateralFriction=friction,
                restitution=0.0,
                spinningFriction=0.0,
                rollingFriction=0.0,
                linearDamping=0.0,
                angularDamping=0.0,
                jointDamping=0.0,
                maxJointVelocity=1e4,
                physicsClientId=c,
            )
        return int(body)

    def _set_joint_friction(self, body: int, fx: float, fy: float, torque: float) -> None:
        pybullet.setJointMotorControlArray(
            body,
            _OBJECT_JOINTS,
            pybullet.VELOCITY_CONTROL,
            targetVelocities=_STILL,
            forces=(fx, fy, torque),
            physicsClientId=self._client,
        )

    def _static_bodies(
        self, shape: Box | Disc | Polygon, pose: tuple[float, float, float], name: str, friction: float
    ) -> list[int]:
        c = self._client
        if isinstance(shape, Polygon):
            points = [(float(p[0]), float(p[1])) for p in shape.points]
            try:
                pieces = convex_pieces(points)
            except ValueError as exc:
                raise PhysicsError(f"fixed obstacle {name!r}: {exc}") from None
            height = shape.height
            cols = [
                pybullet.createCollisionShape(
                    pybullet.GEOM_MESH,
                    vertices=[[px, py, z] for px, py in piece for z in (-height / 2, height / 2)],
                    physicsClientId=c,
                )
                for piece in pieces
            ]
        else:
            cols = [self._shape(shape, friction)]
            height = shape.size_z if isinstance(shape, Box) else shape.height
        x, y, yaw = pose
        orientation = pybullet.getQuaternionFromEuler([0.0, 0.0, yaw])
        bodies = []
        for col in cols:
            body = pybullet.createMultiBody(
                baseMass=0.0,
                baseCollisionShapeIndex=col,
                basePosition=[x, y, height / 2],
                baseOrientation=orientation,
                physicsClientId=c,
            )
            pybullet.changeDynamics(body, -1, lateralFriction=friction, restitution=0.0, physicsClientId=c)
            bodies.append(int(body))
        return bodies

    def _add_bound_walls(self, world: World, friction: float) -> None:
        b, t = world.bounds, self.wall_thickness
        w, h = b.x_max - b.x_min, b.y_max - b.y_min
        walls = [
            ((b.x_min - t / 2, (b.y_min + b.y_max) / 2), (t, h + 2 * t)),
            ((b.x_max + t / 2, (b.y_min + b.y_max) / 2), (t, h + 2 * t)),
            (((b.x_min + b.x_max) / 2, b.y_min - t / 2), (w + 2 * t, t)),
            (((b.x_min + b.x_max) / 2, b.y_max + t / 2), (w + 2 * t, t)),
        ]
        height = 10.0
        for (x, y), (sx, sy) in walls:
            for body in self._static_bodies(Box(size_x=sx, size_y=sy, size_z=height), (x, y, 0.0), "bound", friction):
                self._labels[body] = "a world bound"
                self._bound_ids.add(body)

    def _check_placement(self, world: World) -> None:
        bounds = world.bounds
        c = self._client
        dynamic = [self._robot, *self._ids]
        robot = world.robot
        outlines = [footprint(robot.shape, robot.pose, segments=64)]
        outlines += [footprint(obj.shape, obj.pose, segments=64) for obj in world.movable]
        for body, outline in zip(dynamic, outlines, strict=True):
            xs, ys = [p[0] for p in outline], [p[1] for p in outline]
            if (
                min(xs) < bounds.x_min - _OVERLAP_TOLERANCE
                or max(xs) > bounds.x_max + _OVERLAP_TOLERANCE
                or min(ys) < bounds.y_min - _OVERLAP_TOLERANCE
                or max(ys) > bounds.y_max + _OVERLAP_TOLERANCE
            ):
                raise PhysicsError(f"{self._labels[body]} lies outside the world bounds")
        pybullet.performCollisionDetection(physicsClientId=c)
        for point in pybullet.getContactPoints(physicsClientId=c):
            a, b, depth = point[1], point[2], -point[8]
            if depth > _OVERLAP_TOLERANCE:
                first, second = (a, b) if a in dynamic else (b, a)
                raise PhysicsError(
                    f"{self._labels[first]} overlaps {self._labels.get(second, 'a body')} by {depth:.4g} m "
                    "at its start pose"
                )

    def _require_world(self) -> World:
        if self._world is None:
            raise PhysicsError("the propagator has no world yet: call reset(world) first")
        return self._world

    # -- a scene in space -----------------------------------------------------

    @property
    def spatial(self) -> SpatialPhysics:
        """The simulation of the scene this propagator was reset with (for the arm's motion planners).

        :raises PhysicsError: when it was reset with a planar world, or not at all.
        """
        if self._spatial is None:
            raise PhysicsError("the propagator simulates no scene in space (reset it with a Scene)")
        return self._spatial

    def _close_spatial(self) -> None:
        if self._spatial is not None:
            self._spatial.close()
            self._spatial = None

    # -- links to the robot -------------------------------------------------

    def attach(self, name: str, max_force: float) -> None:
        """Join object ``name`` to the robot as they stand now (a tow hook), transmitting at most ``max_force`` [N].

        :raises PhysicsError: for a scene in space, an unknown or frozen object, a non-positive force, or an
            object already linked.
        """
        if self._spatial is not None:
            raise PhysicsError("the pybullet propagator attaches tow hooks in the plane only (a scene: grasp)")
        self._link(name, "attach", max_force)

    def detach(self, name: str) -> None:
        """Remove the tow hook to ``name`` (nothing if there is none)."""
        if self._spatial is None:
            self._unlink(name, "attach")

    def grasp(self, name: str, max_force: float) -> None:
        """Take object ``name`` into the robot's grip, as they stand now, the grip's friction holding ``max_force`` [N].

        In the plane the object is lifted off the floor (its friction motors go
        slack) and held with what the grip leaves once its weight is held,
        √(F² − (m·g)²); an object whose weight exceeds ``max_force`` is not
        lifted and stays where it is, on the floor. In a scene, the arm's hand
        takes dynamic body ``name`` where it sits (:meth:`SpatialPhysics.grasp
        <physplan_pybullet.spatial.SpatialPhysics.grasp>`).

        :raises PhysicsError: for an unknown or frozen object, a non-positive force, or an object already linked
            (in a scene: what ``SpatialPhysics.grasp`` refuses).
        """
        if self._spatial is not None:
            self._spatial.grasp(name, max_force)
            return
        self._link(name, "grasp", max_force)

    def release(self, name: str) -> None:
        """Put object ``name`` down where it is (its floor friction back); nothing if it is not held."""
        if self._spatial is not None:
            self._spatial.release(name)
            return
        self._unlink(name, "grasp")

    def _link(self, name: str, kind: str, max_force: float) -> None:
        world = self._require_world()
        i = self._index.get(name)
        if i is None:
            raise PhysicsError(f"cannot {kind} {name!r}: not a movable object (movable: {', '.join(self._names)})")
        if i in self._frozen:
            raise PhysicsError(f"cannot {kind} {name!r}: it is frozen")
        if not (math.isfinite(max_force) and max_force > 0):
            raise PhysicsError(f"cannot {kind} {name!r}: the force limit must be a positive number of newtons")
        if i in self._link_specs:
            raise PhysicsError(f"cannot {kind} {name!r}: it is already joined to the robot")
        (x, *_), (y, *_), _ = self._joints_now[i]
        rx, _, ry, _ = self._robot_now
        limit: float | None = max_force
        if kind == "grasp":
            weight = world.movable[i].mass * world.gravity
            limit = math.sqrt(max_force * max_force - weight * weight) if max_force > weight else None
        self._link_specs[i] = (kind, limit, (x - rx, y - ry))
        self._make_link(i)

    def _make_link(self, i: int) -> None:
        """The joint of link ``i`` in the current simulation (a lifted object's friction motors go slack).

        A point-to-point constraint holds the object's centre at its offset from
        the robot's (the pivot at the object's height, so that its vertical row
        carries nothing), free to turn about it; robot and object do not collide
        while linked. Bullet clamps each row of the constraint on its own (a
        box), so it may use up to √2 times the limit; :meth:`step` keeps the
        force within the limit's circle (see :meth:`_slips`).
        """
        kind, limit, (dx, dy) = self._link_specs[i]
        c = self._client
        body = self._ids[i]
        self._touching = True  # a linked object moves with the robot: ask for contacts
        if kind == "grasp" and limit is not None:
            self._lifted.add(i)
            self._set_joint_friction(body, 0.0, 0.0, 0.0)
        if limit is None:
            return  # too heavy to lift: the grip holds nothing, the object stays on the floor
        world = self._require_world()
        rise = self._centre_z[i] - _height(world.robot.shape) / 2
        joint = int(
            pybullet.createConstraint(
                self._robot,
                1,
                body,
                2,
                pybullet.JOINT_POINT2POINT,
                [0.0, 0.0, 0.0],
                [dx, dy, rise],
                [0.0, 0.0, 0.0],
                physicsClientId=c,
            )
        )
        pybullet.changeConstraint(joint, maxForce=_BOX * limit, physicsClientId=c)
        pybullet.setCollisionFilterPair(self._robot, body, 1, 2, 0, physicsClientId=c)
        self._links[i] = (joint, limit)

    def _unlink(self, name: str, kind: str) -> None:
        self._require_world()
        i = self._index.get(name)
        if i is None or i not in self._link_specs or self._link_specs[i][0] != kind:
            return
        del self._link_specs[i]
        c = self._client
        body = self._ids[i]
        link = self._links.pop(i, None)
        if link is not None:
            pybullet.removeConstraint(link[0], physicsClientId=c)
            pybullet.setCollisionFilterPair(self._robot, body, 1, 2, 1, physicsClientId=c)
        if i in self._lifted:
            self._lifted.discard(i)
            self._friction_split[i] = _AT_REST
            self._set_joint_friction(body, self._push_force[i], self._push_force[i], self._push_torque[i])

    def render(self, width: int, height: int, *, highlight: Sequence[str] = ()) -> npt.NDArray[np.uint8]:
        """An RGB picture of the scene as it stands (:meth:`SpatialPhysics.render
        <physplan_pybullet.spatial.SpatialPhysics.render>`).

        :raises PhysicsError: for a planar world (its pictures are physplan's own plots).
        """
        if self._spatial is None:
            raise PhysicsError("the pybullet propagator renders a scene in space only")
        return self._spatial.render(width, height, highlight=highlight)

    # -- state --------------------------------------------------------------

    @property
    def state_size(self) -> int:
        """Length of the state vector: 4 + 6 per movable object."""
        if self._spatial is not None:
            return self._spatial.scene.state_size
        return self._require_world().state_size

    def get_state(self) -> npt.NDArray[np.float64]:
        """The state vector: robot (x, y, vx, vy), then each object (x, y, yaw, vx, vy, wz) [SI]."""
        if self._world is None and self._spatial is not None:
            return self._spatial.get_state()
        self._require_world()
        # The joint states as Bullet holds them (see _write_state and step): asking
        # Bullet costs a state query per body.
        x, vx, y, vy = self._robot_now
        out = [x, y, vx, vy]
        frozen, joints = self._frozen_state, self._joints_now
        for i in range(len(self._ids)):
            if i in frozen:
                out.extend(frozen[i].tolist())
                continue
            (x, vx, *_), (y, vy, *_), (a, w, *_) = joints[i]
            out.extend((x, y, a, vx, vy, w))
        return np.array(out, dtype=np.float64)

    def set_state(self, state: Sequence[float] | npt.NDArray[np.float64]) -> None:
        """Write a state vector (layout of :meth:`get_state`).

        A frozen object takes the pose given and keeps its slice of the vector
        verbatim (it does not move, whatever velocity it is given).

        :raises PhysicsError: for a wrong length or a non-finite entry, naming the body.
        """
        if self._world is None and self._spatial is not None:
            self._spatial.set_state(state)
            return
        world = self._require_world() if self._world is None else self._world
        values: list[float] | None = None
        if type(state) is list and len(state) == self._size:
            # A motion planner's vectors: the shared check's own conversion, and its
            # check only when the numbers are not all finite (it then says which).
            try:
                values = [*map(float, state)]
            except (TypeError, ValueError):
                values = None
            if values is not None and not math.isfinite(sum(values)):
                values = None
        if values is None:
            values = checked_state(world, state)
        moved = False
        for i, old in self._frozen_state.items():
            k = 4 + 6 * i
            if values[k : k + 3] != old.tolist()[:3]:
                moved = True
            self._frozen_state[i] = np.array(values[k : k + 6], dtype=np.float64)
        if moved:
            self._build(np.array(values, dtype=np.float64))
        else:
            self._write_state(values)

    def _write_state(self, values: list[float]) -> None:
        c = self._client
        reset = pybullet.resetJointState
        robot = self._robot
        reset(robot, 0, values[0], values[2], c)
        reset(robot, 1, values[1], values[3], c)
        ids = self._ids
        # What Bullet now holds (it gives back exactly what was written): step()
        # and get_state() start from these instead of asking again.
        self._robot_now = (values[0], values[2], values[1], values[3])
        now: dict[int, Any] = {}
        self._joints_now = now
        for i in self._moving:
            k = 4 + 6 * i
            body = ids[i]
            reset(body, 0, values[k], values[k + 3], c)
            reset(body, 1, values[k + 1], values[k + 4], c)
            reset(body, 2, values[k + 2], values[k + 5], c)
            now[i] = ((values[k], values[k + 3]), (values[k + 1], values[k + 4]), (values[k + 2], values[k + 5]))

    def _set_split(self, i: int, new: tuple[float, float]) -> None:
        if new != self._friction_split[i]:
            self._friction_split[i] = new
            force = self._push_force[i]
            self._set_joint_friction(self._ids[i], force * new[0], force * new[1], self._push_torque[i])

    def _project_friction(self, resting: Sequence[int], joints: dict[int, Any]) -> bool:
        """After a sub-step: whether an object given all of ``F`` on each axis used more than ``F`` in all.

        Its motors are then limited to ``F·|m_x|/|m|`` and ``F·|m_y|/|m|``, (m_x, m_y)
        the forces they exerted (read off ``joints``, Bullet's joint states after
        the sub-step): the friction reaches ``F`` along the direction it was
        needed in and exceeds it in none; the sub-step must be redone.
        """
        redo = False
        for i in resting:
            (*_, mx), (*_, my), _ = joints[i]
            need = math.hypot(mx, my)
            if need > self._push_force[i] * (1.0 + _CIRCLE_TOLERANCE):
                self._set_split(i, (abs(mx) / need, abs(my) / need))
                redo = True
        return redo

    def _joint_restore(self, robot: tuple[float, float, float, float], joints: dict[int, Any]) -> None:
        """Put the robot (x, vx, y, vy) and the moving objects' ``joints`` states back, without contact manifolds."""
        c = self._client
        self._clear_caches()
        reset = pybullet.resetJointState
        x, vx, y, vy = robot
        reset(self._robot, 0, x, vx, physicsClientId=c)
        reset(self._robot, 1, y, vy, physicsClientId=c)
        for i, states in joints.items():
            body = self._ids[i]
            for joint, (q, v, *_) in enumerate(states):
                reset(body, joint, q, v, physicsClientId=c)

    # -- freezing -----------------------------------------------------------

    def freeze(self, names: Iterable[str]) -> None:
        """Hold exactly the named movable objects still; every other object moves.

        A frozen object is rebuilt as a static body: it costs nothing to
        simulate and stays an obstacle. Its slice of the state vector is kept as
        it was. ``freeze([])`` thaws everything. It rebuilds the simulation
        (about as costly as :meth:`reset`), so call it once per action.

        :raises PhysicsError: for a name that is not a movable object.
        """
        if self._world is None and self._spatial is not None:
            self._spatial.freeze(names)
            return
        self._require_world()
        wanted: set[int] = set()
        for name in names:
            try:
                wanted.add(self._index[name])
            except KeyError:
                raise PhysicsError(
                    f"cannot freeze {name!r}: not a movable object (movable: {', '.join(self._names) or 'none'})"
                ) from None
        linked = sorted(self._names[i] for i in wanted & set(self._link_specs))
        if linked:
            raise PhysicsError(f"cannot freeze {', '.join(linked)}: joined to the robot")
        if wanted == self._frozen:
            return
        state = self.get_state()
        for i in self._frozen - wanted:
            del self._frozen_state[i]
        for i in wanted - self._frozen:
            self._frozen_state[i] = state[4 + 6 * i : 10 + 6 * i].copy()
        self._frozen = wanted
        self._build(state)

    @property
    def frozen(self) -> frozenset[str]:
        """Names of the frozen objects."""
        if self._world is None and self._spatial is not None:
            return self._spatial.frozen
        return frozenset(self._names[i] for i in self._frozen)

    # -- stepping -----------------------------------------------------------

    def _anything_within_reach(self, duration: float, force: float) -> bool:
        """Whether a moving body could touch another body (bound walls aside) within ``duration``.

        Bounds the robot's travel by ``|v|·T + |F|·T²/(2m)`` and an object's by
        ``|v|·T`` (it only speeds up when something touches it, and that something
        is then within reach too), and asks Bullet's broad phase.
        """
        c = self._client
        overlapping = pybullet.getOverlappingObjects
        pad = 0.05  # more than Bullet's collision margin and our touch distance
        world = self._require_world()
        x, vx, y, vy = self._robot_now
        reach = world.robot.shape.radius + math.hypot(vx, vy) * duration
        reach += force * duration * duration / (2 * world.robot.mass) + pad
        bodies = [(self._robot, x, y, reach)]
        for i, ((bx, bvx, *_), (by, bvy, *_), _) in self._joints_now.items():
            bodies.append((self._ids[i], bx, by, self._reach[i] + math.hypot(bvx, bvy) * duration + pad))
        ignore = self._bound_ids
        for body, bx, by, r in bodies:
            found = overlapping([bx - r, by - r, -1.0], [bx + r, by + r, 100.0], physicsClientId=c) or ()
            if any(uid != body and uid not in ignore for uid, _link in found):
                return True
        return False

    def _clear_caches(self) -> None:
        """Drop Bullet's contact manifolds of the moving bodies (they persist contact points).

        Re-setting a collider's filter makes Bullet rebuild its broad-phase proxy,
        which releases every contact manifold it is part of.
        """
        c = self._client
        mask = pybullet.setCollisionFilterGroupMask
        mask(self._robot, 1, 1, -1, c)
        for body in self._moving_ids:
            mask(body, 2, 1, -1, c)

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        """Push the robot with ``control`` = (fx, fy) [N] for ``duration`` [s].

        The force is clipped to the robot's ``max_force`` (keeping its direction)
        and the floor drag ``-drag·v`` is added at every sub-step.

        :returns: the robot's path length [m], each object's straight-line
            displacement [m], the contact impulse the robot gave each object
            [N·s] and whether any body touched a fixed obstacle.
        :raises PhysicsError: for a non-finite control or a duration that is not
            a positive finite number.
        """
        if self._world is None:
            if self._spatial is not None:
                return self._spatial.step(control, duration)
            self._require_world()
        fx, fy, n, dt = checked_step(control, duration, self._max_force, self.substep)
        c = self._client
        if dt != self._dt_set:
            pybullet.setPhysicsEngineParameter(fixedTimeStep=dt, physicsClientId=c)
            self._dt_set = dt

        # Bullet queries take the client id positionally on the hot path: pybullet
        # parses keyword arguments more slowly than some of its queries run.
        get_states = pybullet.getJointStates
        control_array = pybullet.setJointMotorControlArray
        torque = pybullet.TORQUE_CONTROL
        step_simulation = pybullet.stepSimulation
        contact_points = pybullet.getContactPoints
        hypot = math.hypot
        robot = self._robot
        ids = self._ids
        id_index = self._id_index
        fixed = self._fixed_ids
        drag = self._drag
        if self.exact:
            self._clear_caches()
        impulses = [0.0] * len(ids)
        touched_fixed = False
        # Each moving object's joints (x, y, yaw): position, velocity (and, once
        # read after a sub-step, reaction and motor force), as Bullet holds them.
        starts = self._joints_now
        joints = dict(starts)
        active, dormant = self._sort_out(joints)
        px, vx, py, vy = self._robot_now
        # The links to the robot (their joints' forces are read after every
        # sub-step) and the objects whose floor friction is split: all but the lifted.
        links = self._links
        lifted = self._lifted
        sliding = [i for i in active if i not in lifted] if lifted else active
        # Asking Bullet for contacts after every sub-step costs more than the rest
        # of our work: skip it when no moving body can reach anything this step
        # (a link can set an object going without any contact: then never).
        query = self._touching or bool(links) or self._anything_within_reach(duration, hypot(fx, fy))
        touching = False
        distance = 0.0
        split, mass, push, spin = self._friction_split, self._mass, self._push_force, self._push_torque
        set_friction = self._set_joint_friction
        touch = _TOUCH_DISTANCE
        every_contact = (*_ALL_CONTACTS, c)
        for _ in range(n):
            # The friction circle: each active object's friction is split between its
            # x and y motors along its velocity while it slides faster than friction
            # alone stops in dt; otherwise each axis first gets all of F, checked after
            # the sub-step (_project_friction): the object is *resting*.
            resting = []
            for i in sliding:
                along_x, along_y, _ = joints[i]
                ux, uy = along_x[1], along_y[1]
                speed = hypot(ux, uy)
                if speed * mass[i] > push[i] * dt:
                    new = (abs(ux) / speed, abs(uy) / speed)
                else:
                    new = _AT_REST
                    resting.append(i)
                if new != split[i]:
                    split[i] = new
                    set_friction(ids[i], push[i] * new[0], push[i] * new[1], spin[i])
            control_array(robot, (0, 1), torque, forces=(fx - drag * vx, fy - drag * vy), physicsClientId=c)
            step_simulation(c)
            after = {}
            for i in active:
                after[i] = get_states(ids[i], _OBJECT_JOINTS, c)
            points = contact_points(*every_contact) if query else ()
            # Objects at rest that a contact touched in this sub-step are active from
            # now on; for this sub-step they are at rest, to be checked as such.
            woken = self._woken(points, after, dormant) if dormant else None
            if woken:
                resting += woken
                active += woken
                if sliding is not active:
                    sliding += woken
            # An object at rest can only be set sliding by a contact or a link: without
            # one in reach its friction stays within the circle.
            redo = bool(resting) and query and self._project_friction(resting, after)
            slips: dict[int, tuple[float, float]] = {}
            if links:
                held = self._link_forces()
                slips = self._slips(held)
                redo = redo or bool(slips)
            if redo:
                self._joint_restore((px, vx, py, vy), joints)
                gx, gy = fx - drag * vx, fy - drag * vy
                for i, (sx, sy) in slips.items():
                    # The grip slips: it transmits its limit along the force it needed, both ways.
                    (x, *_), (y, *_), _ = joints[i]
                    pybullet.changeConstraint(links[i][0], maxForce=0.0, physicsClientId=c)
                    pybullet.applyExternalForce(
                        ids[i], 2, (sx, sy, 0.0), (x, y, self._centre_z[i]), pybullet.WORLD_FRAME, physicsClientId=c
                    )
                    gx, gy = gx - sx, gy - sy
                control_array(robot, (0, 1), torque, forces=(gx, gy), physicsClientId=c)
                step_simulation(c)
                after = {i: get_states(ids[i], _OBJECT_JOINTS, c) for i in active}
                points = contact_points(*every_contact) if query else ()
                if dormant:
                    woken = self._woken(points, after, dormant)
                    active += woken
                    if sliding is not active:
                        sliding += woken
                if links:
                    for i in slips:
                        pybullet.changeConstraint(links[i][0], maxForce=_BOX * links[i][1], physicsClientId=c)
                    held = self._link_forces()
                    held.update({i: (sx, sy, 0.0) for i, (sx, sy) in slips.items()})
            if links:
                for i, force in held.items():
                    impulses[i] += hypot(*force) * dt
            joints.update(after)
            along_x, along_y = get_states(robot, _ROBOT_JOINTS, c)
            x, vx, y, vy = along_x[0], along_x[1], along_y[0], along_y[1]
            distance += hypot(x - px, y - py)
            px, py = x, y
            if points:
                touching = True
            for _, a, b, _, _, _, _, _, gap, normal, lateral, _, crosswise, _ in points:
                if gap > touch:
                    continue
                if a in fixed or b in fixed:
                    touched_fixed = True
                elif a == robot and b in id_index:
                    impulses[id_index[b]] += hypot(normal, lateral, crosswise) * dt
                elif b == robot and a in id_index:
                    impulses[id_index[a]] += hypot(normal, lateral, crosswise) * dt
        displacements = [0.0] * len(ids)
        for i in active:
            (x, *_), (y, *_), _ = joints[i]
            (x0, *_), (y0, *_), _ = starts[i]
            displacements[i] = hypot(x - x0, y - y0)
        self._joints_now = joints
        self._robot_now = (px, vx, py, vy)
        self._touching = touching
        if not math.isfinite(px + py + distance):
            raise PhysicsError("the simulation diverged (non-finite robot position); use a smaller substep")
        return StepLog(distance, tuple(displacements), tuple(impulses), touched_fixed)

    def _link_forces(self) -> dict[int, tuple[float, float, float]]:
        """The force [N] each link's joint exerted on its object in the last sub-step (Bullet's constraint state)."""
        state, c = pybullet.getConstraintState, self._client
        return {i: tuple(state(joint, c)) for i, (joint, _) in self._links.items()}

    def _slips(self, held: dict[int, tuple[float, float, float]]) -> dict[int, tuple[float, float]]:
        """The links whose joints needed more than their limit in the plane, with the force each transmits instead.

        The grip (or hook) then slips, Coulomb's law as for the floor: it
        transmits its limit along the force it needed. Bullet clamped each axis
        to √2 times the limit, so that direction is exact unless an axis hit
        that box.
        """
        slips = {}
        for i, (fx, fy, _) in held.items():
            limit = self._links[i][1]
            need = math.hypot(fx, fy)
            if need > limit * (1.0 + _CIRCLE_TOLERANCE):
                slips[i] = (limit * fx / need, limit * fy / need)
        return slips

    def _sort_out(self, joints: dict[int, Any]) -> tuple[list[int], set[int]]:
        """The moving objects a step reads after every sub-step (*active*), and the body ids of the others.

        An object at rest, with its friction split for rest, that no contact
        touches stays exactly as it is (its motors exert nothing): it is not read
        until a contact point names it (see :meth:`_woken`).
        """
        active: list[int] = []
        dormant: set[int] = set()
        split, ids = self._friction_split, self._ids
        for i in self._moving:
            along_x, along_y, around_z = joints[i]
            if along_x[1] or along_y[1] or around_z[1] or split[i] != _AT_REST or i in self._link_specs:
                active.append(i)
            else:
                dormant.add(ids[i])
        return active, dormant

    def _woken(self, points: Sequence[Any], after: dict[int, Any], dormant: set[int]) -> list[int]:
        """The ``dormant`` objects (body ids) the contact ``points`` name, read into ``after`` and woken (sorted)."""
        named = []
        for point in points:
            if point[1] in dormant:
                named.append(point[1])
            if point[2] in dormant:
                named.append(point[2])
        if not named:
            return []
        dormant.difference_update(named)
        woken = sorted({self._id_index[body] for body in named})
        c = self._client
        for i in woken:
            after[i] = pybullet.getJointStates(self._ids[i], _OBJECT_JOINTS, c)
        return woken

    # -- queries ------------------------------------------------------------

    def sliding_force(self, name: str) -> float:
        """Force [N] needed to slide movable object ``name``: ``min_push_force`` or μ·m·g (the world's g).

        :raises PhysicsError: if ``name`` is not a movable object.
        """
        self._require_world()
        try:
            return self._push_force[self._index[name]]
        except KeyError:
            raise PhysicsError(f"{name!r} is not a movable object") from None

    @property
    def world(self) -> World:
        """The world the simulation was built from."""
        return self._require_world()


def _height(shape: Box | Disc) -> float:
    """The height [m] of a body's box or cylinder."""
    return shape.size_z if isinstance(shape, Box) else shape.height


def _movable_shape(shape: Box | Disc | Polygon) -> Box | Disc:
    """``shape`` as a box or disc (reset refuses polygons for movable objects)."""
    if isinstance(shape, Polygon):
        raise PhysicsError("only box and disc shapes can move, got a polygon")
    return shape
