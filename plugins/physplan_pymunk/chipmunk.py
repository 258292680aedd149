"""The one place physplan reaches below pymunk's public API, version-checked.

The pymunk propagator needs what pymunk does not offer publicly: the C pointers
behind pymunk's objects, and Chipmunk's own C functions (through pymunk's cffi
module ``pymunk._chipmunk``), whose Python wrappers in pymunk cost about as
much as the physics itself:

- shape removal and re-insertion under a chosen id, to drop contact caches;
- every body's state read or written in one call (:class:`BodyStates`, on the C
  functions behind ``pymunk.batch``);
- a few fields of Chipmunk's structs read and written in place
  (:data:`LAYOUT`): a body's position, velocity and force, which the sub-step
  loop touches six times per propagate (a C call per access costs ten times as
  much), and a floor joint's accumulated impulse, which the history-independent
  step puts back to zero.

All of it is pymunk 7's internal layout, so this module checks, once, that the
installed pymunk is a 7.x with every function and attribute used here, finds
the struct fields by probing (values written through Chipmunk's setters are
looked for in the struct's memory, and writes are checked back through its
getters), and checks that zeroing a joint's impulse steps exactly like
re-initialising the joint. :func:`problem` says why not otherwise, and the
propagator is then listed as unavailable with that reason.

Nothing else in physplan names a private pymunk attribute.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import pymunk
import pymunk.batch

__all__ = [
    "FIELDS",
    "FUNCTIONS",
    "LAYOUT",
    "SUPPORTED",
    "BodyStates",
    "Layout",
    "arbiter",
    "body",
    "body_fields",
    "constraint",
    "direct_begin",
    "ffi",
    "floats",
    "handler",
    "lib",
    "problem",
    "shape",
    "shape_id",
    "shape_id_counter",
    "space",
]

SUPPORTED = "pymunk>=7,<8"
"""The pymunk releases whose internals this module is written against."""

FUNCTIONS = (
    "cpSpaceRemoveShape",
    "cpSpaceAddShape",
    "cpSpaceGetShapeIDCounter",
    "cpSpaceSetShapeIDCounter",
    "cpSpaceStep",
    "cpSpaceRemoveConstraint",
    "cpSpaceAddConstraint",
    "cpSpaceEachBody",
    "cpBodyUpdatePosition",
    "cpBodyGetPosition",
    "cpBodyGetVelocity",
    "cpBodyGetForce",
    "cpArbiterTotalImpulse",
    "cpPivotJointInit",
    "cpGearJointInit",
    "cpConstraintGetUserData",
    "cpConstraintSetMaxForce",
    "cpConstraintSetMaxBias",
    "cpConstraintGetImpulse",
    "pmSpaceBodyGetIteratorFuncBatched",
    "pmSpaceBodySetIteratorFuncBatched",
    "pmFloatArrayNew",
    "pmFloatArrayFree",
    "pmIntArrayNew",
    "pmIntArrayFree",
)
"""Chipmunk's C functions (and pymunk's batch helpers) the propagator and the probes call."""

_ATTRIBUTES = {
    "Body": "_body",
    "Shape": "_shape",
    "Space": "_space",
    "Constraint": "_constraint",
    "Arbiter": "_arbiter",
}

_FLAGS = ("POSITION", "ANGLE", "VELOCITY", "ANGULAR_VELOCITY")
"""pymunk's batch field flags the body records are made of."""


def _find() -> tuple[Any, Any, str]:
    major = str(getattr(pymunk, "version", "0")).split(".")[0]
    if major != "7":
        return None, None, f"pymunk {pymunk.version} is installed; the propagator needs {SUPPORTED}"
    try:
        from pymunk._chipmunk import ffi as found_ffi  # type: ignore[import-not-found]
        from pymunk._chipmunk import lib as found_lib
    except ImportError as exc:
        return None, None, f"pymunk {pymunk.version} has no cffi module pymunk._chipmunk ({exc}); needs {SUPPORTED}"
    missing = [name for name in FUNCTIONS + _FLAGS if not hasattr(found_lib, name)]
    if missing:
        return None, None, f"pymunk {pymunk.version} lacks Chipmunk functions {', '.join(missing)}; needs {SUPPORTED}"
    return found_lib, found_ffi, ""


lib, ffi, _problem = _find()


def problem() -> str:
    """Why the installed pymunk cannot run the propagator ('' when it can)."""
    return _problem


def body(value: pymunk.Body) -> Any:
    """The ``cpBody *`` behind a pymunk body."""
    return value._body


def shape(value: pymunk.Shape) -> Any:
    """The ``cpShape *`` behind a pymunk shape."""
    return value._shape


def space(value: pymunk.Space) -> Any:
    """The ``cpSpace *`` behind a pymunk space."""
    return value._space


def constraint(value: pymunk.Constraint) -> Any:
    """The ``cpConstraint *`` behind a pymunk constraint."""
    return value._constraint


def arbiter(value: pymunk.Arbiter) -> Any:
    """The ``cpArbiter *`` behind a pymunk arbiter (valid inside a collision callback only)."""
    return value._arbiter


def shape_id(value: pymunk.Shape) -> int:
    """The id Chipmunk's broad phase orders the shape by."""
    return int(value._hashid)


def shape_id_counter(value: pymunk.Space) -> int:
    """Chipmunk's next shape id in the space."""
    return int(lib.cpSpaceGetShapeIDCounter(space(value)))


def handler(value: pymunk.Space, first: int, second: int) -> Any:
    """The collision handler object pymunk keeps for the pair of collision types (after ``on_collision``)."""
    return value._handlers[(first, second)]


def direct_begin(value: pymunk.Space, first: int, second: int, begin: Callable[[Any, Any, Any], None]) -> Any:
    """Have Chipmunk call ``begin(arbiter, space, data)`` (C pointers) straight for the pair of collision types.

    pymunk's handler (after ``on_collision``) would wrap every call in Python
    objects first. Returns the cffi callback, to be kept alive as long as the
    space, or None where cffi cannot make one (then pymunk's handler stays).
    """
    try:
        callback = ffi.callback("cpCollisionBeginFunc", begin)
    except MemoryError:  # no executable memory for callbacks on this system
        return None
    handler(value, first, second)._handler.beginFunc = callback
    return callback


def floats(pointer: Any) -> Any:
    """A Chipmunk struct's memory as an array of ``cpFloat``, indexed by the offsets of :data:`LAYOUT`."""
    return ffi.cast("cpFloat *", pointer)


def body_fields(value: pymunk.Body) -> memoryview[float]:
    """The fields of a body that :data:`LAYOUT` locates, as a memoryview of floats (faster to index than cffi's)."""
    words = max(LAYOUT.body_position, LAYOUT.body_velocity, LAYOUT.body_force) + 2
    return memoryview(ffi.buffer(body(value), 8 * words)).cast("d")


@dataclass(frozen=True)
class Layout:
    """Where the fields the propagator touches in place sit in Chipmunk's structs, in ``cpFloat`` units.

    Each vector is two consecutive floats (x, y).
    """

    body_position: int
    body_velocity: int
    body_force: int
    pivot_impulse: int
    """A pivot joint's accumulated impulse (a vector)."""
    gear_impulse: int
    """A gear joint's accumulated impulse (a scalar)."""


LAYOUT = Layout(-1, -1, -1, -1, -1)
"""The field offsets found by the probes at import (all -1 when :func:`problem` is not empty)."""

FIELDS: dict[str, int] = {}
"""Where each of a body's ``x, y, angle, vx, vy, w`` sits in a :class:`BodyStates` record (found by a probe)."""


class BodyStates:
    """Every body of a space read or written in one C call (Chipmunk's body iterator with pymunk's batch functions).

    A record per body, in Chipmunk's order (:attr:`ids`, pymunk body ids: the
    dynamic bodies in the order they were added, then the static ones), holds
    ``x, y, angle, vx, vy, w`` at the offsets :data:`FIELDS`. :meth:`read`
    fills :attr:`view`; :meth:`write` sets every body from :attr:`records`
    (through the same setters as pymunk's properties). Bodies must not be added
    to or removed from the space afterwards.
    """

    __slots__ = ("_keep", "_read", "_read_array", "_space", "_write", "_write_array", "ids", "records", "view")

    def __init__(self, value: pymunk.Space) -> None:
        self._space = space(value)
        batch = pymunk.batch.Buffer()
        pymunk.batch.get_space_bodies(value, pymunk.batch.BodyFields.BODY_ID, batch)
        self.ids: list[int] = memoryview(batch.int_buf()).cast("P").tolist()
        size = 6 * len(self.ids)
        fields = lib.POSITION | lib.ANGLE | lib.VELOCITY | lib.ANGULAR_VELOCITY
        # Reads push into a C array that grows when nearly full: room to spare
        # keeps it (and the view on it) where it is.
        self._read_array = ffi.gc(lib.pmFloatArrayNew(size + 8), lib.pmFloatArrayFree)
        self._read = ffi.new("pmBatchedData *")
        self._read.fields = fields
        self._read.floatArray = self._read_array
        self._read.intArray = ffi.gc(lib.pmIntArrayNew(4), lib.pmIntArrayFree)
        self.view: npt.NDArray[np.float64] = np.frombuffer(ffi.buffer(self._read_array.arr, 8 * size), dtype=np.float64)
        # Writes pop from an array of ours (cffi-owned, never freed by C).
        self.records: npt.NDArray[np.float64] = np.zeros(size)
        memory = ffi.from_buffer("cpFloat[]", self.records)
        self._write_array = ffi.new("pmFloatArray *")
        self._write_array.arr = memory
        self._write_array.max = self._write_array.num = size
        self._write = ffi.new("pmBatchedData *")
        self._write.fields = fields
        self._write.floatArray = self._write_array
        self._write.intArray = self._read.intArray
        self._keep = memory

    def read(self) -> npt.NDArray[np.float64]:
        """Every body's record, now (:attr:`view`, overwritten by the next read)."""
        self._read_array.num = 0
        lib.cpSpaceEachBody(self._space, _GET, self._read)
        return self.view

    def write(self) -> None:
        """Set every body from :attr:`records`."""
        self._write_array.num = 0
        lib.cpSpaceEachBody(self._space, _SET, self._write)


_GET = ffi.addressof(lib, "pmSpaceBodyGetIteratorFuncBatched") if lib is not None else None
_SET = ffi.addressof(lib, "pmSpaceBodySetIteratorFuncBatched") if lib is not None else None

# How far into a struct the probes look for a field, in cpFloat units: within
# the structs as Chipmunk 7 declares them (cpBody has 33, cpPivotJoint 29 and
# cpGearJoint 19), so a probe never reads past one.
_BODY_WORDS = 24
_PIVOT_WORDS = 29
_GEAR_WORDS = 19


def _unique(found: list[int], what: str) -> int:
    if len(found) != 1:
        raise LookupError(f"{what} found at {len(found)} places in its struct")
    return found[0]


def _probe_body() -> tuple[int, int, int]:
    """Find a body's position, velocity and force by the values the setters wrote."""
    probe = pymunk.Body(1.25, 2.5)
    probe.position = (11.125, 12.375)
    probe.velocity = (13.625, 14.875)
    probe.force = (15.5, 16.25)
    probe.angle = 17.75
    probe.angular_velocity = 18.5
    memory = floats(body(probe))

    def places(x: float, y: float) -> list[int]:
        return [k for k in range(_BODY_WORDS - 1) if (memory[k], memory[k + 1]) == (x, y)]

    def rotation(k: int) -> bool:
        # A transform (cos, sin, -sin, cos, tx, ty) ends in the position too.
        return k >= 4 and memory[k - 4] == memory[k - 1] and memory[k - 3] == -memory[k - 2] != 0.0

    position = _unique([k for k in places(11.125, 12.375) if not rotation(k)], "a body's position")
    velocity = _unique(places(13.625, 14.875), "a body's velocity")
    force = _unique(places(15.5, 16.25), "a body's force")
    memory[force] = -3.0
    memory[force + 1] = 4.0
    written = lib.cpBodyGetForce(body(probe))
    if (written.x, written.y) != (-3.0, 4.0):
        raise LookupError("a force written in place does not read back")
    return position, velocity, force


def _joint_world() -> tuple[pymunk.Space, pymunk.Body, pymunk.PivotJoint, pymunk.GearJoint]:
    """A sliding, spinning body held by saturated floor joints (as the propagator's), after one step."""
    world = pymunk.Space()
    world.gravity = (0.0, 0.0)
    probe = pymunk.Body(2.0, 0.3)
    probe.velocity = (1.0, -0.5)
    probe.angular_velocity = 2.0
    world.add(probe, pymunk.Circle(probe, 0.2))
    pivot = pymunk.PivotJoint(world.static_body, probe, (0.0, 0.0), (0.0, 0.0))
    pivot.max_bias = 0.0
    pivot.max_force = 3.0
    gear = pymunk.GearJoint(world.static_body, probe, 0.0, 1.0)
    gear.max_bias = 0.0
    gear.max_force = 0.4
    world.add(pivot, gear)
    world.step(0.01)
    return world, probe, pivot, gear


def _probe_joints() -> tuple[int, int]:
    """Find the joints' accumulated impulses, and check that zeroing them equals re-initialising the joints."""
    _, _, pivot, gear = _joint_world()
    pointers = constraint(pivot), constraint(gear)
    impulses = [lib.cpConstraintGetImpulse(c) for c in pointers]
    if not all(j > 0.0 for j in impulses):
        raise LookupError("the probe's floor joints carry no impulse")
    pivot_memory, gear_memory = (floats(c) for c in pointers)
    # Chipmunk reports |jAcc|, the pivot's as sqrt(x·x + y·y).
    pivot_at = _unique(
        [
            k
            for k in range(_PIVOT_WORDS - 1)
            if math.sqrt(pivot_memory[k] * pivot_memory[k] + pivot_memory[k + 1] * pivot_memory[k + 1]) == impulses[0]
        ],
        "a pivot joint's impulse",
    )
    gear_at = _unique([k for k in range(_GEAR_WORDS) if abs(gear_memory[k]) == impulses[1]], "a gear joint's impulse")
    pivot_memory[pivot_at] = pivot_memory[pivot_at + 1] = 0.0
    gear_memory[gear_at] = 0.0
    if any(lib.cpConstraintGetImpulse(c) != 0.0 for c in pointers):
        raise LookupError("zeroing the joints' impulses in place does not read back")

    # The same step after either reset, bit for bit.
    outcomes = []
    for in_place in (False, True):
        world, probe, pivot, gear = _joint_world()
        c_pivot, c_gear = constraint(pivot), constraint(gear)
        if in_place:
            floats(c_pivot)[pivot_at] = floats(c_pivot)[pivot_at + 1] = 0.0
            floats(c_gear)[gear_at] = 0.0
        else:
            pointer = space(world)
            a, b = body(world.static_body), body(probe)
            lib.cpSpaceRemoveConstraint(pointer, c_pivot)
            lib.cpPivotJointInit(ffi.cast("cpPivotJoint *", c_pivot), a, b, (0.0, 0.0), (0.0, 0.0))
            lib.cpConstraintSetMaxForce(c_pivot, 3.0)
            lib.cpConstraintSetMaxBias(c_pivot, 0.0)
            lib.cpSpaceAddConstraint(pointer, c_pivot)
            lib.cpSpaceRemoveConstraint(pointer, c_gear)
            lib.cpGearJointInit(ffi.cast("cpGearJoint *", c_gear), a, b, 0.0, 1.0)
            lib.cpConstraintSetMaxForce(c_gear, 0.4)
            lib.cpConstraintSetMaxBias(c_gear, 0.0)
            lib.cpSpaceAddConstraint(pointer, c_gear)
        probe.velocity = (-0.75, 0.25)
        probe.angular_velocity = -1.5
        for _ in range(3):
            world.step(0.01)
        outcomes.append((*probe.position, probe.angle, *probe.velocity, probe.angular_velocity))
    if outcomes[0] != outcomes[1]:
        raise LookupError("a joint with its impulse zeroed in place steps differently from a re-initialised one")
    return pivot_at, gear_at


def _probe_batch() -> None:
    """Find the layout of the batch records, and check the body order and that a write reads back."""
    world = pymunk.Space()
    static = pymunk.Body(body_type=pymunk.Body.STATIC)
    world.add(static, pymunk.Circle(static, 1.0))
    probe = pymunk.Body(1.0, 1.0)
    world.add(probe, pymunk.Circle(probe, 1.0))
    names = ("x", "y", "angle", "vx", "vy", "w")
    marks = (1.5, 2.5, 3.5, 4.5, 5.5, 6.5)
    probe.position = marks[0:2]
    probe.angle = marks[2]
    probe.velocity = marks[3:5]
    probe.angular_velocity = marks[5]
    states = BodyStates(world)
    # The propagator writes the moving bodies' records and keeps the static
    # ones: it relies on this order.
    if states.ids != [probe.id, static.id]:
        raise LookupError("dynamic bodies are not iterated before static ones")
    record = states.read()[:6].tolist()
    if sorted(record) != sorted(marks):
        raise LookupError("a batch body record is not (x, y, angle, vx, vy, w)")
    FIELDS.update({name: record.index(mark) for name, mark in zip(names, marks, strict=True)})
    states.records[:] = states.read()
    states.records[FIELDS["x"]] = -7.25
    states.records[FIELDS["w"]] = 0.125
    states.write()
    if (probe.position.x, probe.angular_velocity, static.position.x) != (-7.25, 0.125, 0.0):
        FIELDS.clear()
        raise LookupError("batch body writes do not read back")


def _check() -> str:
    global LAYOUT
    if _problem:
        return _problem
    probe_space = pymunk.Space()
    probe_body = pymunk.Body(1.0, 1.0)
    probe_shape = pymunk.Circle(probe_body, 1.0)
    probe_joint = pymunk.PivotJoint(probe_space.static_body, probe_body, (0.0, 0.0))
    objects = {"Body": probe_body, "Shape": probe_shape, "Space": probe_space, "Constraint": probe_joint}
    for kind, attribute in _ATTRIBUTES.items():
        if kind in objects and not hasattr(objects[kind], attribute):
            return f"pymunk {pymunk.version}'s {kind} has no {attribute}; needs {SUPPORTED}"
    if not hasattr(probe_shape, "_hashid") or not hasattr(probe_space, "_handlers"):
        return f"pymunk {pymunk.version}'s shapes or spaces lack _hashid/_handlers; needs {SUPPORTED}"
    probe_space.on_collision(1, 2)
    if not hasattr(getattr(handler(probe_space, 1, 2), "_handler", None), "beginFunc"):
        return f"pymunk {pymunk.version}'s collision handlers lack _handler.beginFunc; needs {SUPPORTED}"
    try:
        position, velocity, force = _probe_body()
        pivot, gear = _probe_joints()
        _probe_batch()
    except LookupError as exc:
        return f"pymunk {pymunk.version}: {exc}; needs {SUPPORTED}"
    LAYOUT = Layout(position, velocity, force, pivot, gear)
    return ""


_problem = _check()
