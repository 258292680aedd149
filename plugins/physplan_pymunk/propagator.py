"""The pymunk propagator: a :class:`~physplan.plugin.protocols.Propagator` on Chipmunk2D, seen from above.

Model (shared with the pybullet propagator, so a World behaves alike in both):

- Gravity is zero in the plane; the floor acts only through friction.
- The robot is a disc of the robot's mass with infinite moment (it never spins),
  driven by the control force, clipped to ``max_force`` [N], minus the floor
  drag ``drag·v`` [N], applied at every sub-step.
- Every movable object slides with Coulomb floor friction: a pivot joint to the
  static world with ``max_bias = 0`` and ``max_force = F`` (``F`` = the object's
  required push force, μ·m·g with the world's g unless ``min_push_force`` is given)
  holds the object's centre still unless pushed harder than ``F`` (Chipmunk
  clamps the joint's impulse vector by its length: one friction circle, the
  same in every direction); a gear joint limited to ``F·r̄`` [N·m] (``r̄`` the
  mean distance of the footprint from its centre: uniform pressure) does the
  same for rotation.
- Contacts between bodies are inelastic with friction ``contact_friction``.
- Fixed obstacles are static shapes (boxes, discs, polygons; concave polygons
  are split into convex pieces).
- The world bounds are modelled as four static walls just outside the bounds
  rectangle: bodies cannot leave, and touching them is *not* reported as a
  fixed-obstacle contact (the motion planner checks bounds on the state).

- A frozen object is rebuilt as a static body: no joints, no integration, still
  an obstacle. :meth:`PymunkPropagator.freeze` rebuilds the space.
- Links (capabilities ``attach`` and ``grasp``): a pivot joint between the
  robot and an object holds the object's centre at its offset from the
  robot's centre (the robot never turns, so the offset is fixed), free to turn
  about it, up to a force limit; robot and object do not collide while linked.
  ``attach`` (a tow hook) leaves the object on the floor, with its friction;
  ``grasp`` lifts it: its floor joints go slack and the joint holds what the
  grip's friction leaves once the weight is held, √(F² − (m·g)²) (a friction
  cone; an object whose weight exceeds F is not lifted and gets no joint: it
  stays on the floor, and the grip has slipped). A linked object is never
  quiet; its joint's impulse counts in the step log's ``impulses`` and its
  accumulated impulse is zeroed before each step (history independence).
- The contact impulse the robot gives an object is, sub-step by sub-step, the
  robot's own momentum balance ``|m·Δv − f·dt|`` when the robot touched that one
  object and nothing else during the step; when it touched an object and any
  other body, the step is rerun from the same start with per-contact callbacks
  that split it (same physics, bit for bit).

History independence (``exact=True``, the default): a step's result is a
function of the state vector and the frozen set only, bit for bit. Chipmunk
carries four kinds of state besides positions and velocities, and each is
neutralised:

- warm-started joint impulses: a floor joint that carries an impulse, or whose
  object moved at all in its last step (Chipmunk reports an impulse below
  ~1e-154 N·s as 0), has its accumulated impulse zeroed in place before the
  step (which steps exactly like a re-initialised joint: checked at import);
- cached contacts and their impulses: every moving shape with contacts is
  taken out of the space and put back (contacts are dropped with the shape);
  the robot's is left in place when all its contacts were with objects whose
  shapes go out anyway;
- pending position corrections (``v_bias``, applied at the start of the next
  sub-step): integrated away over a zero time step;
- the order in which the broad phase reports contacts (which decides the
  solver's order, and so its rounding): a spatial hash instead of Chipmunk's
  default tree, with every shape re-added under its original id, reports
  contacts in an order that depends on ids and positions only.

An object that is exactly at rest, with idle joints and no contacts, and that
nothing touches during a step, cannot change in it: it is neither reset nor
read (contact ``begin`` handlers tell which objects were touched), so idle
objects cost next to nothing even when they are not frozen.

pymunk's Python wrappers cost about as much as the physics itself, so the hot
path goes below them: Chipmunk's C functions for the resets, one batch call to
write or read every body's state (a step's final read also answers the
``get_state`` that follows it), the robot's position, velocity and force read
and written in place in the sub-step loop, and the begin handler of robot-object
contacts called straight from C. Every such access lives in
:mod:`physplan_pymunk.chipmunk`, checked against the installed pymunk.
"""

from __future__ import annotations

import math
import operator
import struct
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import pymunk
from physplan.errors import PhysicsError
from physplan.models import Box, Disc, Polygon, Scene, StepLog, World, convex_pieces, mean_radius, planar
from physplan.models.limits import integration_problems
from physplan.physics.checks import checked_state, checked_step

from physplan_pymunk import chipmunk

__all__ = ["PymunkPropagator", "mean_radius"]

_ROBOT, _FIXED, _BOUND, _MOVABLE = 1, 2, 3, 100
"""Collision types; movable object i has type ``_MOVABLE + i``."""
_IMPULSE_FLOOR = 1e-9
"""Robot momentum changes below this [N·s] are rounding, not contact."""
_OVERLAP_TOLERANCE = 1e-4
"""Penetration [m] tolerated between bodies at reset (touching is fine)."""


class PymunkPropagator:
    """Top-down 2-D physics of a :class:`~physplan.World` with pymunk.

    :param substep: physics sub-step [s]; a step of ``duration`` runs
        ``ceil(duration / substep)`` equal sub-steps.
    :param iterations: Chipmunk solver iterations per sub-step.
    :param contact_friction: friction coefficient of body-body contacts [-].
    :param exact: start every step from empty solver caches (history independence,
        see the module docs); ``False`` is faster while bodies touch, and lets a
        step depend on earlier ones by about 1e-6.
    :param collision_slop: penetration Chipmunk allows between touching bodies [m].
    :param wall_thickness: thickness of the bound walls [m].
    :param seed: accepted for interface compatibility; the simulation is deterministic.
    """

    def __init__(
        self,
        *,
        substep: float = 1.0 / 60.0,
        iterations: int = 10,
        contact_friction: float = 0.3,
        exact: bool = True,
        collision_slop: float = 1e-3,
        wall_thickness: float = 1.0,
        seed: int | None = None,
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
        self.exact = bool(exact)
        self.collision_slop = float(collision_slop)
        self.wall_thickness = float(wall_thickness)
        self.seed = seed
        self._world: World | None = None

    # -- building -----------------------------------------------------------

    def reset(self, world: World | Scene) -> None:
        """Build the simulation of ``world`` at its start state; nothing is frozen.

        :raises PhysicsError: for an unsupported shape, a body outside the bounds,
            or bodies that overlap, naming the body.
        """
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
        self._robot_name = robot.name
        self._max_force = robot.max_force
        self._drag = robot.drag
        self._names = [obj.name for obj in world.movable]
        self._index = {name: i for i, name in enumerate(self._names)}
        self._offsets = [world.object_offset(i) for i in range(len(world.movable))]
        self._push_force = [world.sliding_force(obj) for obj in world.movable]
        self._push_torque = [
            f * mean_radius(obj.shape)  # type: ignore[arg-type]
            for f, obj in zip(self._push_force, world.movable, strict=True)
        ]
        self._frozen: set[int] = set()
        self._frozen_state: dict[int, npt.NDArray[np.float64]] = {}
        # Links to the robot: object index -> (kind, joint force limit or None when not lifted, offset).
        self._link_specs: dict[int, tuple[str, float | None, tuple[float, float]]] = {}
        try:
            self._build(np.array(world.initial_state(), dtype=np.float64))
            self._check_placement(world)
        except PhysicsError:
            self._world = None  # unusable until a good reset
            raise

    def _build(self, state: npt.NDArray[np.float64]) -> None:
        """A fresh space for the current world, frozen set and ``state``.

        Static shapes go in first, in a fixed order (fixed obstacles, bound walls,
        frozen objects), then the robot and the moving objects: the space's
        internal structure is a function of the state and the frozen set only.
        """
        world = self._require_world()
        values = state.tolist()
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.damping = 1.0
        space.iterations = self.iterations
        space.collision_slop = self.collision_slop
        # Drop contact caches one step after a contact ends, so that only current
        # contacts carry impulses (and ``exact`` can clear them).
        space.collision_persistence = 1
        # A spatial hash, not Chipmunk's default tree: it finds contacts in an order
        # that depends on the shapes' ids and positions only, not on their past.
        space.use_spatial_hash(self._hash_cell(world), 4096)
        self._space = space
        # Friction of a contact is the product of both shapes' values.
        friction = math.sqrt(self.contact_friction)

        self._add_fixed_obstacles(world, friction)
        self._add_movables(world, values, friction)
        self._add_robot(world, values, friction)
        self._track_moving(values)
        self._links: dict[int, tuple[pymunk.Constraint, Any, Any]] = {}
        for i in sorted(self._link_specs):
            self._make_link(i)

    def _add_fixed_obstacles(self, world: World, friction: float) -> None:
        """Fixed obstacles and the bound walls: static shapes, added first and in a fixed order."""
        space = self._space
        self._fixed_bodies: list[pymunk.Body] = []
        for obstacle in world.fixed:
            body = pymunk.Body(body_type=pymunk.Body.STATIC)
            body.position = (obstacle.pose.x, obstacle.pose.y)
            body.angle = obstacle.pose.yaw
            shapes = self._static_shapes(body, obstacle.shape, obstacle.name)
            for piece in shapes:
                piece.collision_type = _FIXED
                piece.friction = friction
                piece.elasticity = 0.0
            space.add(body, *shapes)
            self._fixed_bodies.append(body)
        self._add_bound_walls(world, friction)

    def _add_movables(self, world: World, values: list[float], friction: float) -> None:
        """A body and shape per movable object; the frozen ones (static bodies) go into the space now."""
        space = self._space
        self._bodies: list[pymunk.Body] = []
        self._shapes: list[pymunk.Shape] = []
        for i, obj in enumerate(world.movable):
            k = self._offsets[i]
            frozen = i in self._frozen
            if frozen:
                body = pymunk.Body(body_type=pymunk.Body.STATIC)
            else:
                # Mass and moment on the body, not the shape: Chipmunk would recompute a
                # shape-derived centre of gravity (off zero by rounding) at every re-add,
                # and an off-centre floor joint would couple its pivot and gear.
                if isinstance(obj.shape, Box):
                    moment = pymunk.moment_for_box(obj.mass, (obj.shape.size_x, obj.shape.size_y))
                else:
                    moment = pymunk.moment_for_circle(obj.mass, 0.0, _disc(obj.shape).radius)
                body = pymunk.Body(obj.mass, moment)
            body.position = (values[k], values[k + 1])
            body.angle = values[k + 2]
            if isinstance(obj.shape, Box):
                shape: pymunk.Shape = pymunk.Poly.create_box(body, (obj.shape.size_x, obj.shape.size_y))
            else:
                shape = pymunk.Circle(body, _disc(obj.shape).radius)
            if not frozen:
                body.velocity = (values[k + 3], values[k + 4])
                body.angular_velocity = values[k + 5]
            # One collision type per object, so contact handlers know the object cheaply.
            shape.collision_type = _MOVABLE + i
            shape.friction = friction
            shape.elasticity = 0.0
            self._bodies.append(body)
            self._shapes.append(shape)
        for i in sorted(self._frozen):
            space.add(self._bodies[i], self._shapes[i])

    def _add_robot(self, world: World, values: list[float], friction: float) -> None:
        """The robot, then the moving objects, go into the space."""
        space = self._space
        robot = world.robot
        rbody = pymunk.Body(robot.mass, math.inf)
        rbody.position = (values[0], values[1])
        rbody.velocity = (values[2], values[3])
        rshape = pymunk.Circle(rbody, robot.shape.radius)
        rshape.collision_type = _ROBOT
        rshape.friction = friction
        rshape.elasticity = 0.0
        space.add(rbody, rshape)
        self._robot = rbody
        self._robot_shape = rshape
        self._moving = [i for i in range(len(self._bodies)) if i not in self._frozen]
        for i in self._moving:
            space.add(self._bodies[i], self._shapes[i])

    def _track_moving(self, values: list[float]) -> None:
        """Bookkeeping of the moving objects: their ids, floor joints, last motion and contacts."""
        space = self._space
        rshape = self._robot_shape
        # Whether each moving object's last step may have left an impulse in its floor joints.
        self._stirred = dict.fromkeys(self._moving, False)
        # A *quiet* object is exactly at rest, untouched, with idle floor joints and
        # no contacts: a step cannot change it unless something touches it, so
        # step() neither resets nor reads it (a large saving with many objects).
        self._quiet = {
            i: self.exact and not any(values[self._offsets[i] + 3 : self._offsets[i] + 6]) for i in self._moving
        }
        self._touched_now: set[int] = set()
        # _clear_caches re-adds moving shapes with these ids, so the broad phase
        # keeps finding contacts in the same order: (shape, body, id) pointers, robot first.
        self._robot_reset = (chipmunk.shape(rshape), chipmunk.body(self._robot), chipmunk.shape_id(rshape))
        self._object_resets = {
            i: (chipmunk.shape(self._shapes[i]), chipmunk.body(self._bodies[i]), chipmunk.shape_id(self._shapes[i]))
            for i in self._moving
        }
        self._next_shape_id = chipmunk.shape_id_counter(space)
        self._space_pointer = chipmunk.space(space)
        layout = chipmunk.LAYOUT
        self._joint_fields = (layout.pivot_impulse, layout.gear_impulse)
        # What the sub-step loop needs, in one attribute: the step function, the
        # space, the robot's fields (see chipmunk.LAYOUT), its mass and where x,
        # y, vx, vy, fx and fy sit among its fields.
        p, v, f = layout.body_position, layout.body_velocity, layout.body_force
        self._loop = (
            chipmunk.lib.cpSpaceStep,
            self._space_pointer,
            chipmunk.body_fields(self._robot),
            self._robot.mass,
            p,
            p + 1,
            v,
            v + 1,
            f,
            f + 1,
        )
        # The moving objects that are not quiet, in index order (None: to be listed again; see _awake_objects).
        self._awake: list[int] | None = None
        self._awake_set: frozenset[int] = frozenset()
        self._resting_speeds: Callable[[Sequence[float]], tuple[float, ...]] | None = None
        # Each moving object's floor joints: (pivot, gear) C pointers and their memory (see _clear_caches).
        self._joints: dict[int, tuple[Any, Any, Any, Any]] = {}
        self._pivots: list[pymunk.Constraint | None] = [None] * len(self._bodies)
        self._gears: list[pymunk.Constraint | None] = [None] * len(self._bodies)
        for i in self._moving:
            self._add_joints(i)

        self._fixed_contacts = 0
        self._touched_fixed = False
        self._impulses = [0.0] * len(self._bodies)
        self._no_impulses = [0.0] * len(self._bodies)
        self._robot_hits: set[int] = set()
        # The momentum shortcut needs every contact to begin anew in each step, as
        # it does when exact mode clears the caches (and pymunk's handler objects).
        self._momentum = self.exact
        self._install_handlers()
        self._index_states()

    def _index_states(self) -> None:
        """Where each entry of the state vector lives among the space's body records (one C call reads them all).

        Reading the state is one batch read and one gather. Writing it is one
        gather of the entries in record order (``operator.itemgetter``), one
        ``struct`` pack into the records of the dynamic bodies (which come first,
        robot and moving objects) and one batch write: the static bodies' records
        keep the values read here, so writing them changes nothing.
        """
        world = self._require_world()
        size = world.state_size
        states = chipmunk.BodyStates(self._space)
        dynamic = [self._robot, *(self._bodies[i] for i in self._moving)]
        if {body.id for body in dynamic} != set(states.ids[: len(dynamic)]):
            raise PhysicsError(f"pymunk {pymunk.version} lists the space's bodies in an unexpected order")
        field = chipmunk.FIELDS
        by_offset = sorted(field, key=field.__getitem__)
        entries = {self._robot.id: {"x": 0, "y": 1, "vx": 2, "vy": 3}}
        for i in self._moving:
            k = self._offsets[i]
            entries[self._bodies[i].id] = {name: k + j for j, name in enumerate(("x", "y", "angle", "vx", "vy", "w"))}
        # The robot never spins: its angle and spin are written as zero bytes (0.0).
        pack, source = ["="], []
        for body_id in states.ids[: len(dynamic)]:
            for name in by_offset:
                entry = entries[body_id].get(name)
                pack.append("8x" if entry is None else "d")
                if entry is not None:
                    source.append(entry)
        self._size = size
        self._pack = struct.Struct("".join(pack))
        self._gather = operator.itemgetter(*source)
        self._records = states.records.data
        record = {body_id: 6 * k for k, body_id in enumerate(states.ids)}
        read = [0] * size  # a frozen object's entries are taken from its kept slice instead (see _read)
        for body_id, names in entries.items():
            for name, entry in names.items():
                read[entry] = record[body_id] + field[name]
        frozen = [k for i in sorted(self._frozen) for k in range(self._offsets[i], self._offsets[i] + 6)]
        states.records[:] = states.read()
        self._states = states
        self._read_index = np.array(read, dtype=np.intp)
        self._frozen_index = np.array(frozen, dtype=np.intp) if frozen else None
        self._refresh_frozen()
        # The state at the start of the next step (a list after set_state, the
        # engine's vector after a step), and the engine's state as last read.
        self._current: npt.NDArray[np.float64] | None = self._read()
        self._start: list[float] | npt.NDArray[np.float64] = self._current

    def _refresh_frozen(self) -> None:
        """The frozen objects' slices of the state vector, in the order of ``_frozen_index``."""
        if self._frozen_state:
            self._frozen_values = np.concatenate([self._frozen_state[i] for i in sorted(self._frozen_state)])

    def _read(self) -> npt.NDArray[np.float64]:
        """The state vector as the engine holds it now (frozen objects from their kept slices)."""
        state = self._states.read()[self._read_index]
        if self._frozen_index is not None:
            state[self._frozen_index] = self._frozen_values
        return state

    def _add_joints(self, i: int) -> None:
        """Fresh floor-friction joints (no cached impulse) for movable object ``i``."""
        body = self._bodies[i]
        static = self._space.static_body
        pivot = pymunk.PivotJoint(static, body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0
        pivot.max_force = self._push_force[i]
        gear = pymunk.GearJoint(static, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = self._push_torque[i]
        self._space.add(pivot, gear)
        self._pivots[i] = pivot
        self._gears[i] = gear
        pivot_pointer, gear_pointer = chipmunk.constraint(pivot), chipmunk.constraint(gear)
        self._joints[i] = (pivot_pointer, chipmunk.floats(pivot_pointer), gear_pointer, chipmunk.floats(gear_pointer))

    @staticmethod
    def _static_shapes(body: pymunk.Body, shape: Box | Disc | Polygon, name: str) -> list[pymunk.Shape]:
        if isinstance(shape, Box):
            return [pymunk.Poly.create_box(body, (shape.size_x, shape.size_y))]
        if isinstance(shape, Disc):
            return [pymunk.Circle(body, shape.radius)]
        # pymunk would take the convex hull of a concave polygon: split it instead.
        try:
            pieces = convex_pieces(shape.points)
        except ValueError as exc:
            raise PhysicsError(f"fixed obstacle {name!r}: {exc}") from None
        return [pymunk.Poly(body, piece) for piece in pieces]

    def _add_bound_walls(self, world: World, friction: float) -> None:
        b, t = world.bounds, self.wall_thickness
        w, h = b.x_max - b.x_min, b.y_max - b.y_min
        walls = [
            ((b.x_min - t / 2, (b.y_min + b.y_max) / 2), (t, h + 2 * t)),
            ((b.x_max + t / 2, (b.y_min + b.y_max) / 2), (t, h + 2 * t)),
            (((b.x_min + b.x_max) / 2, b.y_min - t / 2), (w + 2 * t, t)),
            (((b.x_min + b.x_max) / 2, b.y_max + t / 2), (w + 2 * t, t)),
        ]
        for centre, size in walls:
            body = pymunk.Body(body_type=pymunk.Body.STATIC)
            body.position = centre
            shape = pymunk.Poly.create_box(body, size)
            shape.collision_type = _BOUND
            shape.friction = friction
            shape.elasticity = 0.0
            self._space.add(body, shape)

    def _install_handlers(self) -> None:
        space = self._space

        # Fixed-obstacle contacts that exist now: a contact that persists from an
        # earlier step gets no new ``begin`` (in inexact mode).
        def begin_fixed(_arbiter: pymunk.Arbiter, _space: Any, _data: Any) -> None:
            self._fixed_contacts += 1
            self._touched_fixed = True

        def separate_fixed(_arbiter: pymunk.Arbiter, _space: Any, _data: Any) -> None:
            self._fixed_contacts -= 1

        impulses = self._impulses
        hypot = math.hypot
        total_impulse = chipmunk.lib.cpArbiterTotalImpulse

        def pusher(i: int) -> Any:
            def post_solve(arbiter: pymunk.Arbiter, _space: Any, _data: Any) -> None:
                j = total_impulse(chipmunk.arbiter(arbiter))
                impulses[i] += hypot(j.x, j.y)

            return post_solve

        # Which bodies the robot touched this step. When it touched one object and
        # nothing else, that object's impulse is the robot's momentum balance, and
        # the per-contact callbacks (six per step) are not needed (see step()).
        hits = self._robot_hits

        # Which objects anything touched this step (see _quiet); robot contacts count too.
        touched_now = self._touched_now

        def toucher(i: int) -> Any:
            # Called by pymunk or straight from Chipmunk (see chipmunk.direct_begin).
            def begin(_arbiter: Any, _space: Any, _data: Any) -> None:
                hits.add(i)
                touched_now.add(i)

            return begin

        def begin_robot_fixed(arbiter: pymunk.Arbiter, space_: Any, data: Any) -> None:
            begin_fixed(arbiter, space_, data)
            hits.add(-1)

        def begin_robot_bound(_arbiter: pymunk.Arbiter, _space: Any, _data: Any) -> None:
            hits.add(-1)

        def wall_toucher(i: int) -> Any:
            def begin(arbiter: pymunk.Arbiter, space_: Any, data: Any) -> None:
                begin_fixed(arbiter, space_, data)
                touched_now.add(i)

            return begin

        def pair_toucher(*objects: int) -> Any:
            def begin(_arbiter: pymunk.Arbiter, _space: Any, _data: Any) -> None:
                touched_now.update(objects)

            return begin

        space.on_collision(_ROBOT, _FIXED, begin=begin_robot_fixed, separate=separate_fixed)
        space.on_collision(_ROBOT, _BOUND, begin=begin_robot_bound)
        n = len(self._bodies)
        self._pushers = [pusher(i) for i in range(n)]
        self._push_handlers = []
        self._direct: list[Any] = []
        for i in range(n):
            if self._momentum:
                # This begin runs at every push: straight from Chipmunk.
                space.on_collision(_MOVABLE + i, _ROBOT, begin=toucher(i))
                self._direct.append(chipmunk.direct_begin(space, _MOVABLE + i, _ROBOT, toucher(i)))
            else:
                space.on_collision(_MOVABLE + i, _ROBOT, begin=toucher(i), post_solve=self._pushers[i])
            space.on_collision(_MOVABLE + i, _FIXED, begin=wall_toucher(i), separate=separate_fixed)
            space.on_collision(_MOVABLE + i, _BOUND, begin=pair_toucher(i))
            if self._momentum:
                handler = chipmunk.handler(space, _MOVABLE + i, _ROBOT)
                handler.data.setdefault("post_solve", None)  # pymunk passes it to the callback
                self._push_handlers.append(handler)
        # Object-object pairs (frozen-frozen ones never touch).
        moving = set(self._moving)
        for i in range(n):
            for j in range(i + 1, n):
                if i in moving or j in moving:
                    space.on_collision(_MOVABLE + i, _MOVABLE + j, begin=pair_toucher(i, j))

    def _use_callbacks(self, on: bool) -> None:
        """Switch the per-contact impulse callbacks of the robot-object pairs on or off."""
        for handler, pusher in zip(self._push_handlers, self._pushers, strict=True):
            handler.post_solve = pusher if on else None

    @staticmethod
    def _hash_cell(world: World) -> float:
        """Spatial-hash cell size [m]: about the size of a moving body."""
        sizes = [2 * world.robot.shape.radius]
        for obj in world.movable:
            shape = obj.shape
            sizes.append(max(shape.size_x, shape.size_y) if isinstance(shape, Box) else 2 * _disc(shape).radius)
        return max(0.05, float(np.median(sizes)))

    def _check_placement(self, world: World) -> None:
        bounds = world.bounds
        names: dict[pymunk.Shape, str] = {self._robot_shape: f"robot {self._robot_name!r}"}
        names.update({s: f"movable object {n!r}" for s, n in zip(self._shapes, self._names, strict=True)})
        for body in self._space.bodies:
            if body.body_type == pymunk.Body.STATIC:
                continue
            for shape in body.shapes:
                bb = shape.cache_bb()
                inside = (
                    bb.left >= bounds.x_min - _OVERLAP_TOLERANCE
                    and bb.right <= bounds.x_max + _OVERLAP_TOLERANCE
                    and bb.bottom >= bounds.y_min - _OVERLAP_TOLERANCE
                    and bb.top <= bounds.y_max + _OVERLAP_TOLERANCE
                )
                if not inside:
                    raise PhysicsError(f"{names[shape]} lies outside the world bounds")
        fixed_names: dict[pymunk.Shape, str] = {}
        for obstacle, body in zip(world.fixed, self._fixed_bodies, strict=True):
            for shape in body.shapes:
                fixed_names[shape] = f"fixed obstacle {obstacle.name!r}"
        for shape, label in names.items():
            for hit in self._space.shape_query(shape):
                # Chipmunk flips the sign of the distance for some shape pairs: a hit is an overlap.
                depth = max((abs(p.distance) for p in hit.contact_point_set.points), default=0.0)
                if depth > _OVERLAP_TOLERANCE and hit.shape is not None:
                    other = names.get(hit.shape) or fixed_names.get(hit.shape, "a world bound")
                    raise PhysicsError(f"{label} overlaps {other} by {depth:.4g} m at its start pose")

    def _require_world(self) -> World:
        if self._world is None:
            raise PhysicsError("the propagator has no world yet: call reset(world) first")
        return self._world

    # -- state --------------------------------------------------------------

    @property
    def state_size(self) -> int:
        """Length of the state vector: 4 + 6 per movable object."""
        return self._require_world().state_size

    def get_state(self) -> npt.NDArray[np.float64]:
        """The state vector: robot (x, y, vx, vy), then each object (x, y, yaw, vx, vy, wz) [SI]."""
        if self._world is None:
            self._require_world()
        if self._current is None:
            self._current = self._read()
        return self._current.copy()

    def set_state(self, state: Sequence[float] | npt.NDArray[np.float64]) -> None:
        """Write a state vector (layout of :meth:`get_state`).

        A frozen object takes the pose given and keeps its slice of the vector
        verbatim (it does not move, whatever velocity it is given).

        :raises PhysicsError: for a wrong length or a non-finite entry, naming the body.
        """
        world = self._require_world() if self._world is None else self._world
        values: Any = state
        if type(values) is not list:  # a motion planner's vectors are lists
            values = state.tolist() if isinstance(state, np.ndarray) and state.ndim == 1 else state
        try:
            # The common case in one pass of C: numbers, packed into the body
            # records in their order (struct refuses what is not a number).
            if len(values) != self._size or not isinstance(values, list | tuple):
                raise TypeError
            self._pack.pack_into(self._records, 0, *self._gather(values))
            good = math.isfinite(sum(values))
        except (struct.error, TypeError):
            good = False
        if not good:
            # The shared check says what is wrong (or converts what it accepts).
            values = checked_state(world, state)
            self._pack.pack_into(self._records, 0, *self._gather(values))
        self._states.write()
        self._start = values = list(values)
        self._current = None
        if self._awake is None:
            self._awake_objects()
        # A quiet object given a velocity is not quiet any more.
        if self._resting_speeds is not None and any(self._resting_speeds(values)):
            quiet, offsets = self._quiet, self._offsets
            for i in self._moving:
                k = offsets[i]
                if quiet[i] and (values[k + 3] or values[k + 4] or values[k + 5]):
                    quiet[i] = False
            self._awake = None
        if self._frozen:
            self._set_frozen(values)

    def _set_frozen(self, values: list[float]) -> None:
        moved = False
        for i, old in self._frozen_state.items():
            k = self._offsets[i]
            new = values[k : k + 6]
            if new[:3] != old.tolist()[:3]:
                moved = True
            self._frozen_state[i] = np.array(new, dtype=np.float64)
        self._refresh_frozen()
        if moved:
            # A frozen object is part of the static scenery: rebuild, so the space's
            # structure stays a function of the state (see _build).
            self._build(np.array(values, dtype=np.float64))

    # -- freezing -----------------------------------------------------------

    def freeze(self, names: Iterable[str]) -> None:
        """Hold exactly the named movable objects still; every other object moves.

        A frozen object becomes a static body: it costs nothing to simulate and
        stays an obstacle. Its slice of the state vector is kept as it was.
        ``freeze([])`` thaws everything. It rebuilds the space (about as costly as
        :meth:`reset`), so call it once per action, not per step.

        :raises PhysicsError: for a name that is not a movable object.
        """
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
            self._frozen_state[i] = state[self._require_world().object_slice(i)].copy()
        self._frozen = wanted
        self._build(state)

    @property
    def frozen(self) -> frozenset[str]:
        """Names of the frozen objects."""
        return frozenset(self._names[i] for i in self._frozen)

    # -- links to the robot -------------------------------------------------

    def attach(self, name: str, max_force: float) -> None:
        """Join object ``name`` to the robot as they stand now (a tow hook), transmitting at most ``max_force`` [N].

        :raises PhysicsError: for an unknown or frozen object, a non-positive force, or an object already linked.
        """
        self._link(name, "attach", max_force)

    def detach(self, name: str) -> None:
        """Remove the tow hook to ``name`` (nothing if there is none)."""
        self._unlink(name, "attach")

    def grasp(self, name: str, max_force: float) -> None:
        """Take object ``name`` into the robot's grip, as they stand now, the grip's friction holding ``max_force`` [N].

        The object is lifted off the floor (its floor friction goes slack) and
        held with what the grip leaves once its weight is held,
        √(F² − (m·g)²); an object whose weight exceeds ``max_force`` is not
        lifted and stays where it is, on the floor.

        :raises PhysicsError: for an unknown or frozen object, a non-positive force, or an object already linked.
        """
        self._link(name, "grasp", max_force)

    def release(self, name: str) -> None:
        """Put object ``name`` down where it is (its floor friction back); nothing if it is not held."""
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
        state = self.get_state()
        k = self._offsets[i]
        offset = (float(state[k] - state[0]), float(state[k + 1] - state[1]))
        limit: float | None = max_force
        if kind == "grasp":
            weight = world.movable[i].mass * world.gravity
            limit = math.sqrt(max_force * max_force - weight * weight) if max_force > weight else None
        self._link_specs[i] = (kind, limit, offset)
        self._make_link(i)

    def _make_link(self, i: int) -> None:
        """The joint of link ``i`` in the current space (a lifted object's floor joints go slack)."""
        kind, limit, offset = self._link_specs[i]
        lifted = kind == "grasp" and limit is not None
        pivot, gear = self._pivots[i], self._gears[i]
        if pivot is not None and gear is not None:
            pivot.max_force = 0.0 if lifted else self._push_force[i]
            gear.max_force = 0.0 if lifted else self._push_torque[i]
        self._quiet[i] = False
        self._awake = None
        if limit is None:
            return  # too heavy to lift: the grip holds nothing, the object stays on the floor
        joint = pymunk.PivotJoint(self._robot, self._bodies[i], offset, (0.0, 0.0))
        joint.max_force = limit
        joint.collide_bodies = False
        self._space.add(joint)
        pointer = chipmunk.constraint(joint)
        self._links[i] = (joint, pointer, chipmunk.floats(pointer))

    def _unlink(self, name: str, kind: str) -> None:
        self._require_world()
        i = self._index.get(name)
        if i is None or i not in self._link_specs or self._link_specs[i][0] != kind:
            return
        del self._link_specs[i]
        link = self._links.pop(i, None)
        if link is not None:
            self._space.remove(link[0])
        pivot, gear = self._pivots[i], self._gears[i]
        if pivot is not None and gear is not None:
            pivot.max_force = self._push_force[i]
            gear.max_force = self._push_torque[i]

    # -- stepping -----------------------------------------------------------

    def _clear_caches(self, awake: list[int]) -> None:
        """Drop every solver cache of the robot and the ``awake`` objects (see the module docs).

        Each of their shapes with contacts is taken out of the space (which
        drops its contacts and their cached impulses) and put back under its old
        id; each body's pending position correction is cleared; a floor joint
        that carries an impulse is reset. Done with Chipmunk's C API (through
        pymunk's cffi module) because pymunk's wrappers cost several
        microseconds each.
        """
        # Every contact now began in the last step (whose begin handlers noted
        # it): the robot's contacts all go with the awake objects' shapes unless
        # it also touched something else.
        robot_too = not self._robot_hits <= self._awake_set
        plan = self._reset_plans[robot_too]
        if plan is None:
            plan = self._reset_plans[robot_too] = self._reset_plan(robot_too, awake)
        for call, first, second in plan:
            call(first, second)
        # A joint's impulse is zeroed when it may be non-zero: when Chipmunk reports
        # one, or when the object moved at all in its last step (an impulse below
        # ~1e-154 N·s reads as 0: Chipmunk squares it to get its length). Zeroing
        # it in place steps exactly like a re-initialised joint (checked at import).
        impulse = chipmunk.lib.cpConstraintGetImpulse
        stirred = self._stirred
        joints = self._joints
        at_pivot, at_gear = self._joint_fields
        for i in awake:
            pivot, pivot_memory, gear, gear_memory = joints[i]
            if stirred[i] or impulse(pivot) != 0.0:
                pivot_memory[at_pivot] = pivot_memory[at_pivot + 1] = 0.0
            if stirred[i] or impulse(gear) != 0.0:
                gear_memory[at_gear] = 0.0
            stirred[i] = False

    def _reset_plan(self, robot_too: bool, awake: list[int]) -> list[tuple[Any, Any, Any]]:
        """The C calls of _clear_caches's shape resets, as ``(function, argument, argument)``.

        The robot's shape goes out and back in only with ``robot_too``; the
        awake objects' always; the robot's and their bodies lose their position
        correction. Chipmunk gives a re-added shape the id counter's value and
        increments it: the counter is set only where it does not already hold
        the value wanted, and put back to the next free id. Removing the shapes
        first and re-adding them in index order keeps the broad phase's order
        of contacts (see the module docs); leaving out a shape without contacts
        changes nothing there, as every moving shape has a bucket of its own in
        Chipmunk's shape set (consecutive ids, fewer than its size).
        """
        cp = chipmunk.lib
        space = self._space_pointer
        objects = [self._object_resets[i] for i in awake]
        resets = [self._robot_reset, *objects] if robot_too else objects
        calls: list[tuple[Any, Any, Any]] = [(cp.cpSpaceRemoveShape, space, shape) for shape, _, _ in resets]
        # Contacts leave a position-correction velocity that Chipmunk applies at
        # the start of the next step; integrating over dt = 0 clears it.
        calls += [(cp.cpBodyUpdatePosition, body, 0.0) for _, body, _ in [self._robot_reset, *objects]]
        counter = self._next_shape_id
        for shape, _, shape_id in resets:
            if shape_id != counter:
                calls.append((cp.cpSpaceSetShapeIDCounter, space, shape_id))
            calls.append((cp.cpSpaceAddShape, space, shape))
            counter = shape_id + 1
        if counter != self._next_shape_id:
            calls.append((cp.cpSpaceSetShapeIDCounter, space, self._next_shape_id))
        return calls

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
            self._require_world()
        fx, fy, n, dt = checked_step(control, duration, self._max_force, self.substep)
        if self._links:  # linked objects are never quiet: the awake list is built afresh
            return self._linked_step(fx, fy, n, dt, self._awake_objects())
        awake = self._awake if self._awake is not None else self._awake_objects()
        if not self.exact:
            return self._run(fx, fy, n, dt, awake, momentum=False)
        start = self._start
        self._clear_caches(awake)
        if not self._momentum:
            return self._run(fx, fy, n, dt, awake, momentum=False)
        log = self._run(fx, fy, n, dt, awake, momentum=True)
        hits = self._robot_hits
        if len(hits) > 1 and any(h >= 0 for h in hits):
            # The robot touched an object and something else: split its impulse
            # contact by contact. Rerun the very same step (from the same start)
            # with the callbacks.
            self.set_state(start)
            awake = self._awake_objects()
            self._clear_caches(awake)
            self._use_callbacks(True)
            try:
                log = self._run(fx, fy, n, dt, awake, momentum=False)
            finally:
                self._use_callbacks(False)
        return log

    def _linked_step(self, fx: float, fy: float, n: int, dt: float, awake: list[int]) -> StepLog:
        """A step with links to the robot: contact impulses by callback, the joints' read after each sub-step."""
        if self.exact:
            self._clear_caches(awake)
        at_pivot = self._joint_fields[0]
        for _, _, memory in self._links.values():
            memory[at_pivot] = memory[at_pivot + 1] = 0.0
        if self._momentum:
            self._use_callbacks(True)
        try:
            return self._run(fx, fy, n, dt, awake, momentum=False)
        finally:
            if self._momentum:
                self._use_callbacks(False)

    def _awake_objects(self) -> list[int]:
        """The moving objects that are not quiet, in index order (listed again after a quiet object woke up)."""
        if self._awake is None:
            quiet = self._quiet
            self._awake = [i for i in self._moving if not quiet[i]]
            self._awake_set = frozenset(self._awake)
            # _clear_caches's C calls for these objects, without and with the robot's shape.
            self._reset_plans: list[list[tuple[Any, Any, Any]] | None] = [None, None]
            # The velocity entries of the quiet objects (set_state checks them at once).
            speeds = [k for i in self._moving if quiet[i] for k in range(self._offsets[i] + 3, self._offsets[i] + 6)]
            self._resting_speeds = operator.itemgetter(*speeds) if speeds else None
        return self._awake

    def _run(self, fx: float, fy: float, n: int, dt: float, awake: list[int], *, momentum: bool) -> StepLog:
        """Run ``n`` sub-steps of ``dt`` [s] with the robot force (fx, fy) [N].

        With ``momentum``, the robot's contact impulse in each sub-step is read off
        its momentum balance, ``m·Δv − f·dt`` (the robot feels only the control,
        the drag and its contacts), and summed for the one object it touched;
        otherwise the contact callbacks add it up contact by contact. Afterwards
        the ``awake`` objects and those anything touched are compared with their
        start (one batch read of every body).
        """
        impulses = self._impulses
        impulses[:] = self._no_impulses
        hits = self._robot_hits
        hits.clear()
        touched_now = self._touched_now
        touched_now.clear()
        self._touched_fixed = self._fixed_contacts > 0
        # The hot loop reads and writes the robot's body in place (see
        # chipmunk.LAYOUT): pymunk's property wrappers cost about as much as the
        # physics, and even a C call per access several times the arithmetic here.
        space_step, space, robot, mass, at_x, at_y, at_vx, at_vy, at_fx, at_fy = self._loop
        drag = self._drag
        # Chipmunk's position of a body is its transform's translation: the same
        # value up to the sign of a zero, which a path length does not see.
        px, py = robot[at_x], robot[at_y]
        vx, vy = robot[at_vx], robot[at_vy]
        distance = 0.0
        pushed = 0.0
        floor = _IMPULSE_FLOOR
        hypot = math.hypot
        links = [(i, pointer) for i, (_, pointer, _) in self._links.items()]
        joint_impulse = chipmunk.lib.cpConstraintGetImpulse
        for _ in range(n):
            # Chipmunk clears the force after every step.
            robot[at_fx] = ax = fx - drag * vx
            robot[at_fy] = ay = fy - drag * vy
            space_step(space, dt)
            for i, pointer in links:
                impulses[i] += joint_impulse(pointer)
            x, y = robot[at_x], robot[at_y]
            distance += hypot(x - px, y - py)
            px, py = x, y
            wx, wy = robot[at_vx], robot[at_vy]
            if momentum:
                # Chipmunk adds f/m·dt to the velocity, then the contact impulses over m.
                j = hypot(mass * (wx - vx - ax / mass * dt), mass * (wy - vy - ay / mass * dt))
                if j > floor:
                    pushed += j
            vx, vy = wx, wy
        if momentum and len(hits) == 1:
            (touched,) = hits
            if touched >= 0:
                impulses[touched] = pushed
        state = self._states.read()[self._read_index]
        if self._frozen_index is not None:
            state[self._frozen_index] = self._frozen_values
        start = self._start
        displacements = [0.0] * len(impulses)
        stirred, quiet, offsets = self._stirred, self._quiet, self._offsets
        exact = self.exact
        # Quiet objects nothing touched are where they were, at rest: skipped.
        if touched_now <= self._awake_set:
            objects = awake
        else:
            objects = [*awake, *(i for i in touched_now if quiet.get(i, False))]
        for i in objects:
            k = offsets[i]
            end = state[k : k + 6].tolist()
            begin = start[k : k + 6]
            if not isinstance(begin, list):
                begin = begin.tolist()
            displacements[i] = hypot(end[0] - begin[0], end[1] - begin[1])
            if end != begin or begin[3] or begin[4] or begin[5]:
                stirred[i] = True
            # (Without the exact mode's cache resets a lasting contact begins only once.)
            still = exact and not (stirred[i] or i in touched_now or i in self._link_specs)
            if still != quiet[i]:
                quiet[i] = still
                self._awake = None
        self._start = self._current = state
        if not math.isfinite(px + py + distance):
            raise PhysicsError("the simulation diverged (non-finite robot position); use a smaller substep")
        # Values are finite floats computed here: a StepLog is not validated on construction.
        return StepLog(distance, tuple(displacements), tuple(impulses), self._touched_fixed)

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


def _disc(shape: Box | Disc | Polygon) -> Disc:
    """``shape`` as a disc (movable objects are boxes or discs; reset refuses anything else)."""
    if not isinstance(shape, Disc):
        raise PhysicsError(f"expected a disc, got a {type(shape).__name__}")
    return shape
