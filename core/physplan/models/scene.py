"""Worlds in space: bodies with 3D poses and shapes, placement surfaces, and an arm loaded from a URDF file.

A :class:`Scene` is the 3D counterpart of the planar :class:`~physplan.World`:
rigid bodies (boxes, cylinders, spheres, triangle meshes) with a position and an
orientation, static (``mass`` 0: tables, pegs, trays) or dynamic; regions of
their surfaces where objects may rest (:class:`Placement`); and a fixed-base
arm (:class:`Arm`: a URDF file, its base pose, its gripper). Units are SI
(metres, radians, kilograms, newtons); orientations are unit quaternions
``(qx, qy, qz, qw)``.

The state vector of a scene is the arm's joint positions (``Arm.home`` gives
their number and start values), then their velocities, then each dynamic body
``(x, y, z, qx, qy, qz, qw, vx, vy, vz, wx, wy, wz)`` in the order of
:attr:`Scene.movable`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Annotated, Literal

from pydantic import Field, ValidatorFunctionWrapHandler, WrapValidator, model_validator

from physplan.models._base import Finite, FrozenModel
from physplan.models.geometry import Box
from physplan.models.world import World

__all__ = [
    "BODY_STATE",
    "Area",
    "Arm",
    "Body",
    "Cylinder",
    "GraspFamily",
    "Gripper",
    "Mesh",
    "Placement",
    "Pose3D",
    "Scene",
    "Solid",
    "Sphere",
]

BODY_STATE = ("x", "y", "z", "qx", "qy", "qz", "qw", "vx", "vy", "vz", "wx", "wy", "wz")
"""Each dynamic body's entries in a scene's state vector [m, -, m/s, rad/s]."""

Vector3 = tuple[Finite, Finite, Finite]


class Pose3D(FrozenModel):
    """A position and an orientation (unit quaternion) in space."""

    x: Finite = Field(description="x position [m]")
    y: Finite = Field(description="y position [m]")
    z: Finite = Field(0.0, description="z position [m]")
    qx: Finite = Field(0.0, description="quaternion x [-]")
    qy: Finite = Field(0.0, description="quaternion y [-]")
    qz: Finite = Field(0.0, description="quaternion z [-]")
    qw: Finite = Field(1.0, description="quaternion w (the scalar part) [-]")

    @model_validator(mode="after")
    def _unit(self) -> Pose3D:
        norm = math.sqrt(self.qx**2 + self.qy**2 + self.qz**2 + self.qw**2)
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(
                f"orientation ({self.qx}, {self.qy}, {self.qz}, {self.qw}) is not a unit quaternion (norm {norm:.6g})"
            )
        return self

    @classmethod
    def from_matrix(cls, rows: Sequence[Sequence[float]]) -> Pose3D:
        """The pose of a 3×4 or 4×4 row-major transform ``R | t``.

        :raises ValueError: if it is not 3 or 4 rows of 4 numbers, or ``R`` is not a rotation (orthonormal, det 1).
        """
        if len(rows) not in (3, 4) or any(len(row) != 4 for row in rows[:3]):
            raise ValueError(f"a pose matrix is 3 or 4 rows of 4 numbers, got {[len(r) for r in rows]}")
        r = [[float(v) for v in row[:3]] for row in rows[:3]]
        for i in range(3):
            for j in range(3):
                dot = sum(r[k][i] * r[k][j] for k in range(3))
                if abs(dot - (1.0 if i == j else 0.0)) > 1e-4:
                    raise ValueError(f"the rotation part {r} is not orthonormal")
        det = (
            r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
            - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
            + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])
        )
        if det < 0:
            raise ValueError(f"the rotation part {r} is a reflection (determinant {det:.3g})")
        qx, qy, qz, qw = _quaternion(r)
        return cls(x=float(rows[0][3]), y=float(rows[1][3]), z=float(rows[2][3]), qx=qx, qy=qy, qz=qz, qw=qw)

    @classmethod
    def from_euler(
        cls, x: float, y: float, z: float = 0.0, *, roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0
    ) -> Pose3D:
        """The pose at (x, y, z) [m] turned by roll, pitch and yaw [rad] (about x, then y, then z, fixed axes)."""
        cr, sr = math.cos(roll / 2), math.sin(roll / 2)
        cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
        cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
        return cls(
            x=x,
            y=y,
            z=z,
            qx=sr * cp * cy - cr * sp * sy,
            qy=cr * sp * cy + sr * cp * sy,
            qz=cr * cp * sy - sr * sp * cy,
            qw=cr * cp * cy + sr * sp * sy,
        )

    @property
    def position(self) -> tuple[float, float, float]:
        """(x, y, z) [m]."""
        return (self.x, self.y, self.z)

    @property
    def quaternion(self) -> tuple[float, float, float, float]:
        """(qx, qy, qz, qw), the order pybullet takes."""
        return (self.qx, self.qy, self.qz, self.qw)

    @property
    def yaw(self) -> float:
        """The heading about the vertical axis [rad] (of the orientation's x axis projected on the floor)."""
        return math.atan2(2 * (self.qw * self.qz + self.qx * self.qy), 1 - 2 * (self.qy * self.qy + self.qz * self.qz))

    def matrix(self) -> tuple[tuple[float, float, float, float], ...]:
        """The 4×4 row-major transform."""
        x, y, z, w = self.qx, self.qy, self.qz, self.qw
        return (
            (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), self.x),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), self.y),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), self.z),
            (0.0, 0.0, 0.0, 1.0),
        )


def _quaternion(r: list[list[float]]) -> tuple[float, float, float, float]:
    """(qx, qy, qz, qw) of a rotation matrix (Shepperd's method, the largest pivot first)."""
    trace = r[0][0] + r[1][1] + r[2][2]
    if trace > 0:
        s = math.sqrt(trace + 1.0) * 2
        q = ((r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, s / 4)
    elif r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2
        q = (s / 4, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s, (r[2][1] - r[1][2]) / s)
    elif r[1][1] > r[2][2]:
        s = math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2
        q = ((r[0][1] + r[1][0]) / s, s / 4, (r[1][2] + r[2][1]) / s, (r[0][2] - r[2][0]) / s)
    else:
        s = math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2
        q = ((r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, s / 4, (r[1][0] - r[0][1]) / s)
    norm = math.sqrt(sum(v * v for v in q))
    qx, qy, qz, qw = (v / norm for v in q)
    return (qx, qy, qz, qw) if qw >= 0 else (-qx, -qy, -qz, -qw)


class Cylinder(FrozenModel):
    """A cylinder along the body's z axis, centred on its pose."""

    kind: Literal["cylinder"] = "cylinder"
    radius: Finite = Field(gt=0, description="radius [m]")
    height: Finite = Field(gt=0, description="height along z [m]")


class Sphere(FrozenModel):
    """A sphere centred on its pose."""

    kind: Literal["sphere"] = "sphere"
    radius: Finite = Field(gt=0, description="radius [m]")


class Mesh(FrozenModel):
    """A triangle mesh read from a file (Wavefront ``.obj``), in the body's frame.

    Physics engines take convex shapes: a static mesh may stay concave, a
    dynamic one is simulated through a convex decomposition (never its hull),
    unless it is ``convex`` (then it is its own hull, simulated as it is).
    """

    kind: Literal["mesh"] = "mesh"
    file: str = Field(min_length=1, description="the mesh file (an absolute path once the scenario is read)")
    scale: Finite = Field(1.0, gt=0, description="scale of the mesh's coordinates to metres [-]")
    extents: Vector3 = Field(description="the mesh's bounding box sizes in its frame, scaled [m]")
    centre: Vector3 = Field((0.0, 0.0, 0.0), description="the bounding box's centre in the body's frame [m]")
    convex: bool = Field(False, description="whether the mesh is convex (no decomposition needed)")


Solid = Annotated[Box | Cylinder | Sphere | Mesh, Field(discriminator="kind")]
"""Any shape a body in a scene may have (a :class:`~physplan.Box` uses its three sizes)."""


class GraspFamily(FrozenModel):
    """A continuous family of grasps: a template gripper frame in the object's frame, turned about an axis.

    ``template`` is the gripper's frame relative to the object (4×4 row
    major). ``convention`` says whose gripper frame it is: ``"panda"`` (the
    Franka hand's: z approach, y closing) or ``"pr2"`` (x approach, y closing;
    the TAMP benchmark's), which an arm converts.
    """

    name: str = Field(min_length=1, description="identifier, e.g. 'side'")
    template: tuple[tuple[Finite, Finite, Finite, Finite], ...] = Field(
        min_length=3, max_length=4, description="the gripper frame in the object's frame, row major [m]"
    )
    axis: Vector3 = Field((0.0, 0.0, 1.0), description="the object axis the template turns about (unit) [-]")
    convention: Literal["panda", "pr2"] = Field("panda", description="whose gripper frame the template is")

    @model_validator(mode="after")
    def _checked(self) -> GraspFamily:
        Pose3D.from_matrix(self.template)
        norm = math.sqrt(sum(v * v for v in self.axis))
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(f"grasp axis {self.axis} is not a unit vector (norm {norm:.6g})")
        return self


class Placement(FrozenModel):
    """A region of a body where objects may rest, in the body's frame: a box ``lower``–``upper`` [m].

    The benchmark's stable placement regions (``sssp``); a point where lower = upper.
    """

    name: str = Field(min_length=1, description="identifier, used in task-level facts")
    lower: Vector3 = Field(description="the region's lower corner in the body's frame [m]")
    upper: Vector3 = Field(description="the region's upper corner in the body's frame [m]")

    @model_validator(mode="after")
    def _ordered(self) -> Placement:
        if any(lo > hi for lo, hi in zip(self.lower, self.upper, strict=True)):
            raise ValueError(f"placement {self.name!r}: lower {self.lower} m is above upper {self.upper} m")
        return self


class Body(FrozenModel):
    """A rigid body of a scene: static (mass 0) or dynamic, with its grasp families and placement regions."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    shape: Solid = Field(description="the body's shape in its frame")
    pose: Pose3D = Field(description="start pose [m, -]")
    mass: Finite = Field(0.0, ge=0, description="mass [kg]; 0 for a static body")
    friction: Finite = Field(0.6, ge=0, le=10, description="contact friction coefficient μ [-]")
    grasps: tuple[GraspFamily, ...] = Field((), description="how a gripper may hold it")
    placements: tuple[Placement, ...] = Field((), description="regions on it where objects may rest")

    @property
    def movable(self) -> bool:
        """Whether it moves (a positive mass)."""
        return self.mass > 0


class Gripper(FrozenModel):
    """The arm's hand: fingers that close on an object, or a suction cup."""

    kind: Literal["fingers", "suction"] = Field("fingers", description="how it holds")
    max_force: Finite = Field(gt=0, description="the most force the grip holds before the object slips [N]")
    opening: Finite = Field(0.05, gt=0, description="how far each finger opens from the centre [m]")


class Arm(FrozenModel):
    """A fixed-base arm from a URDF file, with its gripper."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    urdf: str = Field(
        "franka_panda/panda.urdf", min_length=1, description="the URDF: a file, or a path inside pybullet_data"
    )
    base: Pose3D = Field(description="the base's pose [m, -]")
    home: tuple[Finite, ...] = Field(min_length=1, description="start positions of its moving joints [rad, m]")
    gripper: Gripper = Field(description="its hand")
    payload: Finite = Field(gt=0, description="the mass it is rated to carry [kg]")
    base_source: str = Field(
        "", description="how the base pose was chosen (given in the file, set by the user, found by a reach search)"
    )


class Area(FrozenModel):
    """A named box of space in world coordinates (where an object must end up) [m]."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    lower: Vector3 = Field(description="lower corner [m]")
    upper: Vector3 = Field(description="upper corner [m]")

    @model_validator(mode="after")
    def _ordered(self) -> Area:
        if any(lo > hi for lo, hi in zip(self.lower, self.upper, strict=True)):
            raise ValueError(f"area {self.name!r}: lower {self.lower} m is above upper {self.upper} m")
        return self

    def contains(self, x: float, y: float, z: float) -> bool:
        """Whether the point (x, y, z) [m] is inside."""
        return all(lo <= v <= hi for v, lo, hi in zip((x, y, z), self.lower, self.upper, strict=True))


class Scene(FrozenModel):
    """Geometry and physics of a scenario in space: an arm, bodies, areas (SI units)."""

    kind: Literal["scene"] = Field("scene", description="tells a scene from a planar world in a report file")
    robot: Arm = Field(description="the arm")
    bodies: tuple[Body, ...] = Field(min_length=1, description="static and dynamic bodies; dynamic ones in state order")
    areas: tuple[Area, ...] = Field((), description="named boxes of space")
    gravity: Finite = Field(9.81, gt=0, description="gravity along −z [m/s²]")

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
        seen: dict[str, str] = {self.robot.name: "arm"}
        for name, what in [*((b.name, "body") for b in self.bodies), *((a.name, "area") for a in self.areas)]:
            if name in seen:
                raise ValueError(f"name {name!r} is used by a {seen[name]} and a {what}")
            seen[name] = what
        return self

    # -- what the pipeline asks every world ------------------------------------------------

    @property
    def needs(self) -> tuple[str, ...]:
        """The propagator capabilities simulating this scene takes: bodies in space, an arm, a grasp."""
        return ("3d", "articulated", "grasp")

    @property
    def movable(self) -> tuple[Body, ...]:
        """The dynamic bodies, in state-vector order."""
        return tuple(b for b in self.bodies if b.movable)

    @property
    def fixed(self) -> tuple[Body, ...]:
        """The static bodies."""
        return tuple(b for b in self.bodies if not b.movable)

    @property
    def regions(self) -> tuple[Area, ...]:
        """The areas (what roles name as regions)."""
        return self.areas

    @property
    def paths(self) -> tuple[()]:
        """A scene has no abstract paths."""
        return ()

    @property
    def joints(self) -> int:
        """The arm's moving joints."""
        return len(self.robot.home)

    @property
    def state_size(self) -> int:
        """Length of the dynamic state vector."""
        return 2 * self.joints + len(BODY_STATE) * len(self.movable)

    def movable_index(self, name: str) -> int:
        """Position of dynamic body ``name`` in :attr:`movable`; ``KeyError`` if there is none."""
        for i, body in enumerate(self.movable):
            if body.name == name:
                return i
        raise KeyError(name)

    def object_offset(self, which: int | str) -> int:
        """Index in the state vector of dynamic body ``which``'s x (by position or name)."""
        index = self.movable_index(which) if isinstance(which, str) else which
        if not 0 <= index < len(self.movable):
            raise IndexError(f"dynamic body {index} of {len(self.movable)}")
        return 2 * self.joints + len(BODY_STATE) * index

    def object_slice(self, which: int | str) -> slice:
        """The state-vector slice of dynamic body ``which`` (:data:`BODY_STATE`)."""
        start = self.object_offset(which)
        return slice(start, start + len(BODY_STATE))

    def state_owner(self, entry: int) -> str:
        """Who state-vector entry ``entry`` belongs to: "arm 'panda'" or "body 'cube'"."""
        if entry < 2 * self.joints:
            return f"arm {self.robot.name!r}"
        return f"body {self.movable[(entry - 2 * self.joints) // len(BODY_STATE)].name!r}"

    def initial_state(self) -> tuple[float, ...]:
        """The arm at home, at rest, and every dynamic body at rest in its start pose."""
        state = [*self.robot.home, *([0.0] * self.joints)]
        for body in self.movable:
            state += [*body.pose.position, *body.pose.quaternion, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        return tuple(state)

    def body(self, name: str) -> Body:
        """The body called ``name``; ``KeyError`` if there is none."""
        for body in self.bodies:
            if body.name == name:
                return body
        raise KeyError(name)

    def region(self, name: str) -> Area:
        """The area called ``name``; ``KeyError`` if there is none."""
        for area in self.areas:
            if area.name == name:
                return area
        raise KeyError(name)


def _world_by_kind(value: object, handler: ValidatorFunctionWrapHandler) -> object:
    # A plain `World | Scene` union would try both models and report the errors of both,
    # under locations naming the models ("world.function-after[...].movable.0.mass").
    # A file says which one it holds (a scene has kind "scene"): validate that one only,
    # so an error's location is the path in the file ("world.movable.0.mass").
    if isinstance(value, dict):
        model: type[World] | type[Scene] = Scene if value.get("kind") == "scene" else World
        return model.model_validate(value)
    return handler(value)


AnyWorld = Annotated[World | Scene, WrapValidator(_world_by_kind)]
"""A planar world or a scene, validated as the one its data says it is."""
