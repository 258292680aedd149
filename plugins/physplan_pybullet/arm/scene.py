"""A pybullet world of named rigid bodies: its own DIRECT-mode physics client, 240 Hz, gravity.

Frames: a body's *pose* is the pose of its link frame, the frame its shape is
given in (a mesh file's own coordinates). Bullet places and reports a body by
its centre of mass instead; the scene passes each shape's centroid as the
inertial frame when it builds the body and converts back, so poses are never
off by the centroid.

Shapes of dynamic bodies are convex or compounds of convex pieces: boxes,
cylinders, spheres, compounds of those, and triangle meshes through a cached
convex decomposition (:func:`physplan_pybullet.arm.meshes.convex_decomposition`).
Static meshes keep their exact, possibly concave, triangles.

The scene talks to pybullet through its functional API with an explicit
client id (:attr:`Scene.client`), not through
``pybullet_utils.bullet_client.BulletClient``: that wrapper builds a
``functools.partial`` on every call, measured at 2.8 µs instead of 1.1 µs for
``getAABB``; a collision check of the arm makes 15 to 25 such calls and the
planners make tens of thousands of checks per query.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from physplan.errors import PhysicsError

from physplan_pybullet.arm.meshes import DecompositionSettings, MeshData, convex_decomposition, read_obj
from physplan_pybullet.arm.poses import IDENTITY, Pose, Vector
from physplan_pybullet.engine import pybullet

__all__ = [
    "DEFAULT_TIMESTEP",
    "BodySpec",
    "Box",
    "Compound",
    "Cylinder",
    "Mesh",
    "Part",
    "Scene",
    "SceneState",
    "Shape",
    "Sphere",
]

DEFAULT_TIMESTEP = 1.0 / 240.0
"""Physics step [s] (240 Hz, Bullet's default and the rate its contact model is tuned for)."""


@dataclass(frozen=True)
class Box:
    """A box centred on its frame; ``size`` = full extents along x, y, z [m]."""

    size: Vector

    def __post_init__(self) -> None:
        if len(self.size) != 3 or not all(math.isfinite(s) and s > 0 for s in self.size):
            raise PhysicsError(f"box size must be three positive lengths [m], got {self.size!r}")


@dataclass(frozen=True)
class Cylinder:
    """A cylinder centred on its frame, axis along z: ``radius`` and ``height`` [m]."""

    radius: float
    height: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0 and math.isfinite(self.height) and self.height > 0):
            raise PhysicsError(f"cylinder radius and height must be > 0 m, got {self.radius!r}, {self.height!r}")


@dataclass(frozen=True)
class Sphere:
    """A sphere centred on its frame, ``radius`` [m]."""

    radius: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise PhysicsError(f"sphere radius must be > 0 m, got {self.radius!r}")


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh read from a Wavefront ``.obj`` file, scaled per axis (``scale``, unitless).

    Static: the exact triangles (may be concave). Dynamic: the convex pieces of
    a V-HACD decomposition with ``decomposition`` settings, cached by content hash;
    a mesh known to be ``convex`` is its own hull and needs none (Bullet takes it as it is).
    """

    path: Path
    scale: Vector = (1.0, 1.0, 1.0)
    decomposition: DecompositionSettings = field(default_factory=DecompositionSettings)
    convex: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path))
        if len(self.scale) != 3 or not all(math.isfinite(s) and s > 0 for s in self.scale):
            raise PhysicsError(f"mesh scale must be three positive factors, got {self.scale!r}")


@dataclass(frozen=True)
class Part:
    """One primitive of a :class:`Compound`, at ``pose`` in the compound's frame."""

    shape: Box | Cylinder | Sphere
    pose: Pose = IDENTITY


@dataclass(frozen=True)
class Compound:
    """A rigid union of primitives (a tray: a floor and four walls). Parts may touch but should not overlap:
    the centre of mass is their volume-weighted centroid."""

    parts: tuple[Part, ...]

    def __post_init__(self) -> None:
        if not self.parts:
            raise PhysicsError("a compound shape needs at least one part")


Shape = Box | Cylinder | Sphere | Mesh | Compound
"""Every shape a body can have."""


@dataclass(frozen=True)
class BodySpec:
    """One rigid body of a scene.

    :ivar name: unique within the scene.
    :ivar shape: its geometry, in its link frame.
    :ivar pose: the link frame's pose in the world.
    :ivar mass: [kg]; 0 makes the body static (it never moves).
    :ivar friction: lateral (Coulomb) friction coefficient [-]; Bullet combines two bodies' by product.
    :ivar rolling_friction: rolling resistance [-] (stops cylinders and spheres from rolling for ever).
    :ivar spinning_friction: torsional friction about the contact normal [-].
    :ivar restitution: coefficient of restitution [-] (0: impacts are inelastic).
    """

    name: str
    shape: Shape
    pose: Pose = IDENTITY
    mass: float = 0.0
    friction: float = 0.6
    rolling_friction: float = 1e-4
    spinning_friction: float = 1e-3
    restitution: float = 0.0

    def __post_init__(self) -> None:
        if not self.name:
            raise PhysicsError("a body needs a name")
        for label, value in (
            ("mass [kg]", self.mass),
            ("friction", self.friction),
            ("rolling_friction", self.rolling_friction),
            ("spinning_friction", self.spinning_friction),
            ("restitution", self.restitution),
        ):
            if not (math.isfinite(value) and value >= 0):
                raise PhysicsError(f"body {self.name!r}: {label} must be >= 0, got {value!r}")

    @property
    def is_static(self) -> bool:
        """Whether the body never moves (``mass == 0``)."""
        return self.mass == 0.0


@dataclass(frozen=True)
class SceneState:
    """A snapshot taken by :meth:`Scene.save` (Bullet's in-memory state id)."""

    state_id: int


@dataclass
class _Body:
    spec: BodySpec
    uid: int
    com: Pose  # the centre-of-mass frame in the link frame
    points: npt.NDArray[np.float64]  # points whose convex hull bounds the shape, link frame [m]
    sphere: float  # > 0: the shape is a sphere of this radius (rotation-invariant)


class Scene:
    """A physics world built from body specs, with its own pybullet client in DIRECT mode.

    :param bodies: the bodies; names must be unique.
    :param cache_dir: where convex decompositions of dynamic meshes are kept
        (created when needed).
    :param gravity: magnitude of gravity along −z [m/s²].
    :param timestep: physics step [s].
    :param solver_iterations: Bullet constraint-solver iterations per step.
    :raises PhysicsError: for duplicate names, unreadable meshes or a body Bullet refuses.
    """

    def __init__(
        self,
        bodies: Iterable[BodySpec],
        *,
        cache_dir: Path,
        gravity: float = 9.81,
        timestep: float = DEFAULT_TIMESTEP,
        solver_iterations: int = 50,
    ) -> None:
        if not (math.isfinite(timestep) and timestep > 0):
            raise PhysicsError(f"timestep must be > 0 s, got {timestep!r}")
        self.cache_dir = Path(cache_dir)
        self.gravity = float(gravity)
        self.timestep = float(timestep)
        self.client: int = pybullet.connect(pybullet.DIRECT)
        pybullet.setGravity(0.0, 0.0, -self.gravity, physicsClientId=self.client)
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=self.timestep,
            numSubSteps=0,
            numSolverIterations=int(solver_iterations),
            deterministicOverlappingPairs=1,
            physicsClientId=self.client,
        )
        self._bodies: dict[str, _Body] = {}
        self._by_uid: dict[int, str] = {}
        self._meshes: dict[tuple[Path, Vector], MeshData] = {}
        self.steps = 0
        try:
            for spec in bodies:
                self.add(spec)
        except BaseException:
            self.close()
            raise

    # -- lifetime ----------------------------------------------------------------

    def close(self) -> None:
        """Disconnect the physics client (also done when the scene is garbage collected)."""
        if getattr(self, "client", -1) >= 0:
            with contextlib.suppress(pybullet.error):
                pybullet.disconnect(physicsClientId=self.client)
            self.client = -1

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()

    def __enter__(self) -> Scene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- building ----------------------------------------------------------------

    def add(self, spec: BodySpec) -> int:
        """Add one body; returns its Bullet unique id.

        :raises PhysicsError: for a name already in use or a shape Bullet refuses.
        """
        if spec.name in self._bodies:
            raise PhysicsError(f"body {spec.name!r} is defined twice")
        c = self.client
        shape, com, points, sphere = self._collision_shape(spec)
        if shape < 0:
            raise PhysicsError(f"body {spec.name!r}: pybullet refused its collision shape")
        uid = int(
            pybullet.createMultiBody(
                baseMass=spec.mass,
                baseCollisionShapeIndex=shape,
                baseVisualShapeIndex=-1,
                basePosition=spec.pose.position,
                baseOrientation=spec.pose.orientation,
                baseInertialFramePosition=com.position,
                baseInertialFrameOrientation=com.orientation,
                physicsClientId=c,
            )
        )
        if uid < 0:
            raise PhysicsError(f"body {spec.name!r}: pybullet refused to create it")
        pybullet.changeDynamics(
            uid,
            -1,
            lateralFriction=spec.friction,
            rollingFriction=spec.rolling_friction,
            spinningFriction=spec.spinning_friction,
            restitution=spec.restitution,
            physicsClientId=c,
        )
        self._bodies[spec.name] = _Body(spec, uid, com, points, sphere)
        self._by_uid[uid] = spec.name
        return uid

    def _mesh(self, mesh: Mesh) -> MeshData:
        key = (mesh.path, mesh.scale)
        if key not in self._meshes:
            self._meshes[key] = read_obj(mesh.path, mesh.scale)
        return self._meshes[key]

    def _collision_shape(self, spec: BodySpec) -> tuple[int, Pose, npt.NDArray[np.float64], float]:
        """Bullet collision shape, centre-of-mass frame, bounding points and sphere radius of ``spec``."""
        c = self.client
        shape = spec.shape
        if isinstance(shape, Mesh):
            data = self._mesh(shape)
            if spec.is_static:
                col = pybullet.createCollisionShape(
                    pybullet.GEOM_MESH,
                    fileName=str(shape.path),
                    meshScale=shape.scale,
                    flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH,
                    physicsClientId=c,
                )
            else:
                pieces = (
                    shape.path
                    if shape.convex
                    else convex_decomposition(shape.path, self.cache_dir, shape.decomposition)
                )
                col = pybullet.createCollisionShape(
                    pybullet.GEOM_MESH, fileName=str(pieces), meshScale=shape.scale, physicsClientId=c
                )
            return int(col), Pose(data.centroid), data.vertices, 0.0
        if isinstance(shape, Compound):
            kinds, radii, halves, lengths, positions, orientations = [], [], [], [], [], []
            weighted = np.zeros(3)
            total = 0.0
            clouds = []
            for part in shape.parts:
                kind, radius, half, length = _primitive_args(part.shape)
                kinds.append(kind)
                radii.append(radius)
                halves.append(half)
                lengths.append(length)
                positions.append(part.pose.position)
                orientations.append(part.pose.orientation)
                volume = _volume(part.shape)
                weighted += volume * np.array(part.pose.position)
                total += volume
                local = _points(part.shape)
                clouds.append(np.array([part.pose.apply(p) for p in local]))
            col = pybullet.createCollisionShapeArray(
                shapeTypes=kinds,
                radii=radii,
                halfExtents=halves,
                lengths=lengths,
                collisionFramePositions=positions,
                collisionFrameOrientations=orientations,
                physicsClientId=c,
            )
            centre = weighted / total
            return int(col), Pose((float(centre[0]), float(centre[1]), float(centre[2]))), np.vstack(clouds), 0.0
        kind, radius, half, length = _primitive_args(shape)
        col = pybullet.createCollisionShape(kind, radius=radius, halfExtents=half, height=length, physicsClientId=c)
        sphere = shape.radius if isinstance(shape, Sphere) else 0.0
        return int(col), IDENTITY, _points(shape), sphere

    # -- names and ids -------------------------------------------------------------

    @property
    def names(self) -> tuple[str, ...]:
        """Body names in the order they were added."""
        return tuple(self._bodies)

    def spec(self, name: str) -> BodySpec:
        """The spec ``name`` was built from. :raises PhysicsError: for an unknown name."""
        return self._body(name).spec

    def body_id(self, name: str) -> int:
        """Bullet's unique id of body ``name``. :raises PhysicsError: for an unknown name."""
        return self._body(name).uid

    def name_of(self, uid: int) -> str | None:
        """The name of the body with Bullet id ``uid`` (None for a body the scene did not build, e.g. the arm)."""
        return self._by_uid.get(uid)

    def _body(self, name: str) -> _Body:
        try:
            return self._bodies[name]
        except KeyError:
            known = ", ".join(self._bodies) or "none"
            raise PhysicsError(f"no body named {name!r} in the scene (bodies: {known})") from None

    @property
    def dynamic_names(self) -> tuple[str, ...]:
        """Names of the bodies that can move."""
        return tuple(name for name, body in self._bodies.items() if not body.spec.is_static)

    # -- state ---------------------------------------------------------------------

    def pose(self, name: str) -> Pose:
        """The link-frame pose of body ``name`` now."""
        body = self._body(name)
        position, orientation = pybullet.getBasePositionAndOrientation(body.uid, physicsClientId=self.client)
        return Pose.of(position, orientation) @ body.com.inverse()

    def com_pose(self, name: str) -> Pose:
        """The centre-of-mass frame of body ``name`` now (what Bullet reports)."""
        position, orientation = pybullet.getBasePositionAndOrientation(
            self._body(name).uid, physicsClientId=self.client
        )
        return Pose.of(position, orientation)

    def com_offset(self, name: str) -> Pose:
        """The centre-of-mass frame of body ``name`` in its link frame."""
        return self._body(name).com

    def set_pose(self, name: str, pose: Pose, velocity: Sequence[float] = (0.0,) * 6) -> None:
        """Teleport body ``name``'s link frame to ``pose`` with ``velocity`` = (linear [m/s], angular [rad/s]).

        Teleporting keeps Bullet's contact caches; use it for collision queries
        (inside :meth:`save`/:meth:`restore`), not to set up a simulation.
        """
        body = self._body(name)
        com = pose @ body.com
        c = self.client
        pybullet.resetBasePositionAndOrientation(body.uid, com.position, com.orientation, physicsClientId=c)
        pybullet.resetBaseVelocity(body.uid, list(velocity[:3]), list(velocity[3:]), physicsClientId=c)

    def velocity(self, name: str) -> tuple[Vector, Vector]:
        """(linear [m/s] of the centre of mass, angular [rad/s]) of body ``name``."""
        linear, angular = pybullet.getBaseVelocity(self._body(name).uid, physicsClientId=self.client)
        return (float(linear[0]), float(linear[1]), float(linear[2])), (
            float(angular[0]),
            float(angular[1]),
            float(angular[2]),
        )

    def aabb(self, name: str) -> tuple[Vector, Vector]:
        """Bullet's axis-aligned bounding box of body ``name`` (it includes the collision margin) [m]."""
        low, high = pybullet.getAABB(self._body(name).uid, -1, physicsClientId=self.client)
        return (float(low[0]), float(low[1]), float(low[2])), (float(high[0]), float(high[1]), float(high[2]))

    def mass(self, name: str) -> float:
        """Mass of body ``name`` [kg] (0 for a static body)."""
        return self._body(name).spec.mass

    def depth_below(self, name: str, orientation: Sequence[float]) -> float:
        """How far [m] the lowest point of body ``name`` lies below its link-frame origin when oriented so."""
        body = self._body(name)
        if body.sphere > 0:
            return body.sphere
        rotation = Pose.of((0.0, 0.0, 0.0), orientation).matrix()
        z = body.points @ rotation[2]
        return float(-z.min())

    def extent(self, name: str, axis: Sequence[float]) -> float:
        """The size [m] of body ``name`` along ``axis`` (a unit vector in its link frame): how wide it is there."""
        body = self._body(name)
        if body.sphere > 0:
            return 2.0 * body.sphere
        along = body.points @ np.asarray(axis, dtype=np.float64)
        return float(along.max() - along.min())

    def grip_width(self, name: str, tool_in_object: Pose, reach: tuple[float, float]) -> float:
        """How wide [m] body ``name`` is between the fingers of a hand whose tool frame is at ``tool_in_object``:
        its extent along the tool's y axis (the closing axis) over the vertices that lie between
        ``reach[0]`` and ``reach[1]`` [m] along the tool's z axis (from the palm to the fingertips), so that
        a grasp of a disc's handle from above is as wide as the handle, not the disc under it.
        The whole body's extent when no vertex lies there."""
        body = self._body(name)
        if body.sphere > 0:
            return 2.0 * body.sphere
        rotation = tool_in_object.matrix()
        local = (body.points - np.asarray(tool_in_object.position, dtype=np.float64)) @ rotation
        inside = (local[:, 2] >= reach[0]) & (local[:, 2] <= reach[1])
        closing = local[inside, 1] if inside.any() else local[:, 1]
        return float(closing.max() - closing.min())

    def footprint(self, name: str, orientation: Sequence[float]) -> tuple[float, float, float, float]:
        """The xy extent (x_min, x_max, y_min, y_max) [m] of body ``name`` about its link-frame origin, oriented so."""
        body = self._body(name)
        if body.sphere > 0:
            r = body.sphere
            return (-r, r, -r, r)
        rotation = Pose.of((0.0, 0.0, 0.0), orientation).matrix()
        xy = body.points @ rotation[:2].T
        return (float(xy[:, 0].min()), float(xy[:, 0].max()), float(xy[:, 1].min()), float(xy[:, 1].max()))

    # -- stepping and snapshots --------------------------------------------------------

    def step(self, count: int = 1) -> None:
        """Advance the physics by ``count`` steps of :attr:`timestep`."""
        c = self.client
        for _ in range(count):
            pybullet.stepSimulation(physicsClientId=c)
        self.steps += count

    def save(self) -> SceneState:
        """Snapshot every body's state, contact caches included (a few ms). Free it with :meth:`forget`."""
        return SceneState(int(pybullet.saveState(physicsClientId=self.client)))

    def restore(self, state: SceneState) -> None:
        """Put the world back into ``state`` exactly: a simulation continued from here repeats itself.

        Constraints are not part of a snapshot: whoever made one keeps track of it.
        """
        pybullet.restoreState(stateId=state.state_id, physicsClientId=self.client)

    def forget(self, state: SceneState) -> None:
        """Free a snapshot's memory; it cannot be restored afterwards."""
        with contextlib.suppress(pybullet.error):
            pybullet.removeState(state.state_id, physicsClientId=self.client)

    def contacts(self, name: str, other: str | int | None = None) -> list[tuple[Any, ...]]:
        """Bullet's contact points of body ``name`` after the last step (with ``other``, a name or a Bullet id)."""
        c = self.client
        uid = self._body(name).uid
        if other is None:
            return list(pybullet.getContactPoints(bodyA=uid, physicsClientId=c))
        other_uid = self._body(other).uid if isinstance(other, str) else other
        return list(pybullet.getContactPoints(bodyA=uid, bodyB=other_uid, physicsClientId=c))

    def ray_down(
        self, x: float, y: float, top: float, bottom: float, skip: Iterable[int] = ()
    ) -> tuple[float, int] | None:
        """The first surface below (x, y) between heights ``top`` and ``bottom`` [m], skipping Bullet ids in ``skip``.

        :returns: (height of the hit [m], Bullet id of the body hit), or None if nothing is there.
        """
        skipped = set(skip)
        c = self.client
        start = top
        for _ in range(16):  # at most this many skipped bodies above one another
            if start <= bottom:
                return None
            hit = pybullet.rayTest((x, y, start), (x, y, bottom), physicsClientId=c)[0]
            uid, fraction, position = hit[0], hit[2], hit[3]
            if uid < 0:
                return None
            if uid not in skipped:
                return float(position[2]), int(uid)
            start = start - (start - bottom) * fraction - 1e-4
        return None


def _primitive_args(shape: Box | Cylinder | Sphere) -> tuple[int, float, list[float], float]:
    """(Bullet geometry type, radius, half extents, length) for createCollisionShape(Array)."""
    if isinstance(shape, Box):
        return pybullet.GEOM_BOX, 0.0, [s / 2.0 for s in shape.size], 0.0
    if isinstance(shape, Cylinder):
        return pybullet.GEOM_CYLINDER, shape.radius, [0.0, 0.0, 0.0], shape.height
    return pybullet.GEOM_SPHERE, shape.radius, [0.0, 0.0, 0.0], 0.0


def _volume(shape: Box | Cylinder | Sphere) -> float:
    if isinstance(shape, Box):
        return shape.size[0] * shape.size[1] * shape.size[2]
    if isinstance(shape, Cylinder):
        return math.pi * shape.radius**2 * shape.height
    return 4.0 / 3.0 * math.pi * shape.radius**3


def _points(shape: Box | Cylinder | Sphere) -> npt.NDArray[np.float64]:
    """Points whose convex hull is (boxes) or closely bounds (cylinders: 48-gon rims; spheres: 26 points) the shape."""
    if isinstance(shape, Box):
        hx, hy, hz = (s / 2.0 for s in shape.size)
        return np.array([(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    if isinstance(shape, Cylinder):
        angles = np.linspace(0.0, 2.0 * math.pi, 48, endpoint=False)
        # The 48-gon is inscribed: scale it out so that it contains the circle.
        r = shape.radius / math.cos(math.pi / 48)
        rim = np.stack([r * np.cos(angles), r * np.sin(angles)], axis=1)
        h = shape.height / 2.0
        return np.vstack([np.hstack([rim, np.full((48, 1), -h)]), np.hstack([rim, np.full((48, 1), h)])])
    r = shape.radius
    directions: npt.NDArray[np.float64] = np.array(
        [(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1) if (i, j, k) != (0, 0, 0)]
    )
    unit: npt.NDArray[np.float64] = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    return r * unit
