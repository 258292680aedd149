"""The one place physplan reaches below pymunk's public API, version-checked.

The pymunk propagator needs two things pymunk does not offer publicly: the
C pointers behind pymunk's objects, and Chipmunk's own C functions (through
pymunk's cffi module ``pymunk._chipmunk``) to reset solver caches in place and
to run the per-sub-step loop without pymunk's Python wrappers, which cost about
as much as the physics itself. Both are pymunk 7's internal layout, so this
module checks, once, that the installed pymunk is a 7.x with every function and
attribute used here; :func:`problem` says why not otherwise, and the
propagator is then listed as unavailable with that reason.

Nothing else in physplan names a private pymunk attribute.
"""

from __future__ import annotations

from typing import Any

import pymunk

__all__ = [
    "FUNCTIONS",
    "SUPPORTED",
    "JointReset",
    "arbiter",
    "body",
    "constraint",
    "ffi",
    "handler",
    "lib",
    "problem",
    "shape",
    "shape_id",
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
    "cpBodyUpdatePosition",
    "cpBodyGetPosition",
    "cpBodySetPosition",
    "cpBodyGetVelocity",
    "cpBodySetVelocity",
    "cpBodyGetAngle",
    "cpBodySetAngle",
    "cpBodyGetAngularVelocity",
    "cpBodySetAngularVelocity",
    "cpBodySetForce",
    "cpArbiterTotalImpulse",
    "cpPivotJointInit",
    "cpGearJointInit",
    "cpConstraintGetUserData",
    "cpConstraintSetUserData",
    "cpConstraintSetMaxForce",
    "cpConstraintSetMaxBias",
    "cpConstraintGetBodyA",
    "cpConstraintGetBodyB",
    "cpConstraintGetImpulse",
)
"""Chipmunk's C functions the propagator calls."""

_ATTRIBUTES = {
    "Body": "_body",
    "Shape": "_shape",
    "Space": "_space",
    "Constraint": "_constraint",
    "Arbiter": "_arbiter",
}


def _find() -> tuple[Any, Any, str]:
    major = str(getattr(pymunk, "version", "0")).split(".")[0]
    if major != "7":
        return None, None, f"pymunk {pymunk.version} is installed; the propagator needs {SUPPORTED}"
    try:
        from pymunk._chipmunk import ffi as found_ffi  # type: ignore[import-not-found]
        from pymunk._chipmunk import lib as found_lib
    except ImportError as exc:
        return None, None, f"pymunk {pymunk.version} has no cffi module pymunk._chipmunk ({exc}); needs {SUPPORTED}"
    missing = [name for name in FUNCTIONS if not hasattr(found_lib, name)]
    if missing:
        return None, None, f"pymunk {pymunk.version} lacks Chipmunk functions {', '.join(missing)}; needs {SUPPORTED}"
    return found_lib, found_ffi, ""


lib, ffi, _problem = _find()


def _check_attributes() -> str:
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
    return ""


_problem = _check_attributes()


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


_ORIGIN = (0.0, 0.0)


class JointReset:
    """Puts one floor joint back to a zero accumulated impulse, in place (same object, same settings)."""

    __slots__ = ("a", "b", "constraint", "data", "limit", "typed")

    def __init__(self, joint: pymunk.Constraint, limit: float) -> None:
        self.constraint = constraint(joint)
        kind = "cpPivotJoint *" if isinstance(joint, pymunk.PivotJoint) else "cpGearJoint *"
        self.typed = ffi.cast(kind, self.constraint)
        self.a = lib.cpConstraintGetBodyA(self.constraint)
        self.b = lib.cpConstraintGetBodyB(self.constraint)
        self.data = lib.cpConstraintGetUserData(self.constraint)
        self.limit = limit

    def pivot(self, space_pointer: Any) -> None:
        """Re-initialise a pivot joint at the bodies' centres."""
        lib.cpSpaceRemoveConstraint(space_pointer, self.constraint)
        lib.cpPivotJointInit(self.typed, self.a, self.b, _ORIGIN, _ORIGIN)
        self._restore(space_pointer)

    def gear(self, space_pointer: Any) -> None:
        """Re-initialise a gear joint with phase 0 and ratio 1."""
        lib.cpSpaceRemoveConstraint(space_pointer, self.constraint)
        lib.cpGearJointInit(self.typed, self.a, self.b, 0.0, 1.0)
        self._restore(space_pointer)

    def _restore(self, space_pointer: Any) -> None:
        c = self.constraint
        lib.cpConstraintSetMaxForce(c, self.limit)
        lib.cpConstraintSetMaxBias(c, 0.0)
        lib.cpConstraintSetUserData(c, self.data)
        lib.cpSpaceAddConstraint(space_pointer, c)
