"""The physical world: robot, fixed obstacles, movable objects, regions, paths."""

from __future__ import annotations

from enum import StrEnum

from pydantic import Field, model_validator

from physplan.models._base import Finite, FrozenModel
from physplan.models.geometry import Disc, Pose2D, Shape

__all__ = [
    "GRAVITY",
    "OBJECT_STATE",
    "ROBOT_STATE",
    "Bounds",
    "FixedObstacle",
    "MovableObject",
    "Path",
    "PlanarGripper",
    "Region",
    "RegionKind",
    "Robot",
    "World",
    "planar",
]

GRAVITY = 9.81
"""Standard gravity [m/s²]: the default of :attr:`World.gravity`."""

ROBOT_STATE = ("x", "y", "vx", "vy")
"""The robot's entries at the head of the state vector [m, m, m/s, m/s]."""
OBJECT_STATE = ("x", "y", "yaw", "vx", "vy", "wz")
"""Each movable object's entries in the state vector [m, m, rad, m/s, m/s, rad/s]."""


class Bounds(FrozenModel):
    """The rectangle the robot and every object must stay inside [m]."""

    x_min: Finite = Field(description="lower x bound [m]")
    x_max: Finite = Field(description="upper x bound [m]")
    y_min: Finite = Field(description="lower y bound [m]")
    y_max: Finite = Field(description="upper y bound [m]")

    @model_validator(mode="after")
    def _ordered(self) -> Bounds:
        if not self.x_min < self.x_max:
            raise ValueError(f"x_min {self.x_min} m must be below x_max {self.x_max} m")
        if not self.y_min < self.y_max:
            raise ValueError(f"y_min {self.y_min} m must be below y_max {self.y_max} m")
        return self

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) [m] lies inside, at least ``margin`` [m] from the edges."""
        return self.x_min + margin <= x <= self.x_max - margin and self.y_min + margin <= y <= self.y_max - margin


class PlanarGripper(FrozenModel):
    """A mobile robot's gripper: it lifts an object it touches off the floor and carries it.

    The fingers' friction holds at most ``grip_force``; the object's weight
    takes its share of that, the rest holds it in the plane (a friction cone:
    an object whose weight alone exceeds it cannot be lifted, and slips).
    """

    grip_force: Finite = Field(gt=0, description="the most force the grip's friction holds [N]")
    lift_height: Finite = Field(0.1, gt=0, description="how high it lifts an object off the floor [m]")
    lift_speed: Finite = Field(0.1, gt=0, description="how fast it lifts [m/s]")


class Robot(FrozenModel):
    """The mobile robot: a disc driven by a bounded planar force, with an optional gripper."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    shape: Disc = Field(description="footprint of the robot (a disc)")
    pose: Pose2D = Field(description="start pose [m, rad]")
    mass: Finite = Field(gt=0, description="mass [kg]")
    max_force: Finite = Field(gt=0, description="largest planar force the robot can apply [N]")
    drag: Finite = Field(0.0, ge=0, description="viscous floor drag coefficient [N·s/m]")
    gripper: PlanarGripper | None = Field(None, description="its gripper, if it has one")


class FixedObstacle(FrozenModel):
    """A body that never moves and must never be touched (walls)."""

    name: str = Field(min_length=1, description="identifier")
    shape: Shape = Field(description="footprint")
    pose: Pose2D = Field(description="pose [m, rad]")


class MovableObject(FrozenModel):
    """A box the robot may push; it slides on the floor with Coulomb friction."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    shape: Shape = Field(description="footprint")
    pose: Pose2D = Field(description="start pose [m, rad]")
    mass: Finite = Field(gt=0, description="mass [kg]")
    friction: Finite = Field(ge=0, le=10, description="floor friction coefficient μ [-]")
    min_push_force: Finite | None = Field(
        None, ge=0, description="minimum force to start it sliding [N]; μ·m·g when not given"
    )

    @property
    def sliding_force(self) -> float:
        """The force [N] needed to make the object slide at standard gravity: given, or μ·m·:data:`GRAVITY`.

        An object does not know its world: :meth:`World.sliding_force`
        uses the world's gravity and is what physics and planning use.
        """
        if self.min_push_force is not None:
            return self.min_push_force
        return self.friction * self.mass * GRAVITY


class RegionKind(StrEnum):
    """The roles a region plays (a region may have several)."""

    INITIAL = "initial"
    GOAL = "goal"
    MANIPULATABLE = "manipulatable"
    CRITICAL = "critical"
    CORRIDOR = "corridor"
    PLACEMENT = "placement"
    """Where the robot may set a held object down (a shelf)."""


class Region(FrozenModel):
    """A named area of the floor."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    kinds: tuple[RegionKind, ...] = Field(min_length=1, description="roles of the region")
    shape: Shape = Field(description="area")
    pose: Pose2D = Field(description="pose of the area's centre [m, rad]")
    owner: str | None = Field(None, description="for a manipulatable region: the object pushed from it")

    def has(self, kind: RegionKind) -> bool:
        """Whether the region plays role ``kind``."""
        return kind in self.kinds


class Path(FrozenModel):
    """An abstract connection between two regions (the paper's P1…P5)."""

    name: str = Field(min_length=1, description="identifier used in task-level facts")
    source: str = Field(min_length=1, description="region the path leaves")
    target: str = Field(min_length=1, description="region the path reaches")
    via: tuple[str, ...] = Field((), description="regions (corridors) the path passes through")


class World(FrozenModel):
    """Geometry and physics of one scenario, in SI units.

    The dynamic state vector of the world is the robot ``(x, y, vx, vy)``
    followed by each movable object ``(x, y, yaw, vx, vy, wz)`` in the order of
    ``movable``.
    """

    bounds: Bounds = Field(description="workspace limits [m]")
    robot: Robot = Field(description="the robot")
    fixed: tuple[FixedObstacle, ...] = Field((), description="walls and other fixed obstacles")
    movable: tuple[MovableObject, ...] = Field((), description="pushable objects, in state-vector order")
    regions: tuple[Region, ...] = Field((), description="named regions")
    paths: tuple[Path, ...] = Field((), description="abstract paths between regions")
    gravity: Finite = Field(GRAVITY, gt=0, description="gravity for floor friction [m/s²]")

    @model_validator(mode="after")
    def _consistent(self) -> World:
        seen: dict[str, str] = {}
        entries = [(self.robot.name, "robot")]
        entries += [(b.name, "fixed obstacle") for b in self.fixed]
        entries += [(b.name, "movable object") for b in self.movable]
        entries += [(r.name, "region") for r in self.regions]
        entries += [(p.name, "path") for p in self.paths]
        for name, what in entries:
            if name in seen:
                raise ValueError(f"name {name!r} is used by a {seen[name]} and a {what}")
            seen[name] = what
        regions = {r.name for r in self.regions}
        for path in self.paths:
            for end in (path.source, path.target, *path.via):
                if end not in regions:
                    raise ValueError(f"path {path.name!r} refers to unknown region {end!r}")
        movables = {m.name for m in self.movable}
        for region in self.regions:
            if region.owner is not None and region.owner not in movables:
                raise ValueError(f"region {region.name!r} belongs to unknown object {region.owner!r}")
        return self

    @property
    def needs(self) -> tuple[str, ...]:
        """The propagator capabilities simulating this world takes: ``("planar",)`` (bodies on a floor)."""
        return ("planar",)

    @property
    def state_size(self) -> int:
        """Length of the dynamic state vector."""
        return len(ROBOT_STATE) + len(OBJECT_STATE) * len(self.movable)

    def object_offset(self, which: int | str) -> int:
        """Index in the state vector of movable object ``which``'s x (by position or name).

        :raises KeyError: for an unknown name; ``IndexError`` for a position out of range.
        """
        index = self.movable_index(which) if isinstance(which, str) else which
        if not 0 <= index < len(self.movable):
            raise IndexError(f"movable object {index} of {len(self.movable)}")
        return len(ROBOT_STATE) + len(OBJECT_STATE) * index

    def object_slice(self, which: int | str) -> slice:
        """The state-vector slice ``(x, y, yaw, vx, vy, wz)`` of movable object ``which`` (position or name)."""
        start = self.object_offset(which)
        return slice(start, start + len(OBJECT_STATE))

    def state_owner(self, entry: int) -> str:
        """Who state-vector entry ``entry`` belongs to: "robot 'r'" or "movable object 'box'"."""
        if entry < len(ROBOT_STATE):
            return f"robot {self.robot.name!r}"
        return f"movable object {self.movable[(entry - len(ROBOT_STATE)) // len(OBJECT_STATE)].name!r}"

    def initial_state(self) -> tuple[float, ...]:
        """The state vector of the world at rest in its start poses."""
        state = [self.robot.pose.x, self.robot.pose.y, 0.0, 0.0]
        for body in self.movable:
            state += [body.pose.x, body.pose.y, body.pose.yaw, 0.0, 0.0, 0.0]
        return tuple(state)

    def region(self, name: str) -> Region:
        """The region called ``name``; ``KeyError`` if there is none."""
        for region in self.regions:
            if region.name == name:
                return region
        raise KeyError(name)

    def sliding_force(self, body: MovableObject | str) -> float:
        """The force [N] needed to make movable object ``body`` (or the one called so) slide:
        its ``min_push_force`` if given, else μ·m·g with this world's :attr:`gravity`.

        :raises KeyError: for a name that is not a movable object.
        """
        obj = body if isinstance(body, MovableObject) else self.movable[self.movable_index(body)]
        if obj.min_push_force is not None:
            return obj.min_push_force
        return obj.friction * obj.mass * self.gravity

    def movable_index(self, name: str) -> int:
        """Position of movable object ``name`` in ``movable`` (and the state vector)."""
        for i, body in enumerate(self.movable):
            if body.name == name:
                return i
        raise KeyError(name)

    def path(self, name: str) -> Path:
        """The path called ``name``; ``KeyError`` if there is none."""
        for path in self.paths:
            if path.name == name:
                return path
        raise KeyError(name)


def planar(world: object, what: str = "this") -> World:
    """``world`` if it is a planar :class:`World` (a scene in space is not).

    :raises PlanningError: naming ``what`` needs the plane.
    """
    if isinstance(world, World):
        return world
    from physplan.errors import PlanningError

    raise PlanningError(f"{what} needs a planar world, not a {type(world).__name__}")
