"""The kind of action ``pull``: the robot hooks an object and drags it out of the regions it blocks.

A third party's kind, written against physplan's public API only: it declares
its roles, what it needs of a propagator (``planar`` bodies and ``attach``
joints), the family of motion problem it poses (``control``, so every control
motion planner plays it out) and its cost term; physplan's core names none of it.

Physics of a pull: when the action starts, a tow hook joins the object to the
robot as they stand (the object's centre held at its offset from the robot's
centre, free to turn about it; the hook transmits at most the robot's maximum
force). The robot drives away; the object follows, sliding on the floor against
μ·m·g. The action is done when the object's footprint overlaps none of the
critical regions; the hook is released with the action.

Cost term ``rope_power`` [J/s], of the quantity ``object_power`` (the power the
robot delivers to the object, the quantity the paper's push cost measures)::

    rope_power = Σ_k |F_k| · d_k / Δt_k

over the pull's applications (maximal runs of equal controls), ``F_k`` the
mean force the robot exerted on the object (the propagator's impulses through
the hook and any contact, over Δt_k) and ``d_k`` the object's displacement.
"""

from __future__ import annotations

from collections.abc import Sequence

from physplan import (
    ActionOutcome,
    ActionStatus,
    ControlProblem,
    CostTerm,
    KindSpec,
    MotionRequest,
    PlanningError,
    Refusal,
    Role,
)
from physplan.models import (
    Application,
    Attachment,
    ConvexShape,
    merge_applications,
    penetration_depth,
    point_polygon_distance,
    shape_at,
)
from physplan.plugin.protocols import Propagator

__all__ = ["HOOK_REACH", "PULL_SPEC", "PullKind", "rope_power"]

HOOK_REACH = 0.5
"""How far [m] from the robot's rim the hook reaches an object's footprint."""

PULL_SPEC = KindSpec(
    roles=(
        Role(name="robot", entity="robot", description="the robot that pulls"),
        Role(name="object", entity="object", description="the object pulled"),
        Role(name="from", entity="region", required=False, description="the region the robot pulls from"),
        Role(name="critical", entity="region", repeated=True, description="a region the object must leave"),
        Role(name="opens", entity="path", required=False, description="the path clearing it opens (task level)"),
        Role(name="path", entity="path", required=False, description="the path the robot came by (task level)"),
    ),
    family="control",
    needs=("planar", "attach"),
    terms=(
        CostTerm(
            name="rope_power",
            quantity="object_power",
            unit="J/s",
            description="Σ|F|·d/Δt, F the robot's mean force on the object through the hook",
        ),
    ),
)
"""What ``pull`` declares."""


def rope_power(applications: Sequence[Application], object_index: int) -> float:
    """Σ_k |F_k| · d_k / Δt_k [J/s] over merged applications, ``F_k`` the force on object ``object_index``."""
    total = 0.0
    for app in merge_applications(applications):
        if not app.impulses:
            raise PlanningError("the pull's applications record no impulses: the force on the object is unknown")
        force = app.impulses[object_index] / app.duration
        total += force * app.displacements[object_index] / app.duration
    return total


class PullKind:
    """``pull``: drag an object out of its critical regions with a tow hook."""

    spec = PULL_SPEC

    def problem(self, request: MotionRequest) -> ControlProblem | Refusal:
        """The object's penetration of the critical regions as the goal distance, the object hooked and moving.

        Refused without planning: an object out of the hook's reach
        (``invalid``), or one that needs more force to slide than the robot has
        (``too-heavy``).
        """
        world = request.world
        obj = request.role("object")
        critical = request.roles_all("critical")
        if obj is None or not critical:
            raise PlanningError(f"{request.action}: a pull needs an 'object' and at least one 'critical' role")
        try:
            body = world.movable[world.movable_index(obj)]
            regions = [world.region(name) for name in critical]
        except KeyError as exc:
            raise PlanningError(f"{request.action}: {exc.args[0]!r} is not an object or region of the world") from None
        offset = world.object_offset(obj)
        x, y, yaw = request.state[offset : offset + 3]
        shape = ConvexShape(body.shape)
        rx, ry = request.state[0], request.state[1]
        gap = point_polygon_distance(rx, ry, shape.placed(x, y, yaw)) - world.robot.shape.radius
        if gap > HOOK_REACH:
            return Refusal(
                status=ActionStatus.INVALID,
                message=f"{obj} is {gap:.3g} m from the robot; the hook reaches {HOOK_REACH:g} m",
                subject=obj,
            )
        needed = world.sliding_force(obj)
        if needed > world.robot.max_force:
            return Refusal(
                status=ActionStatus.TOO_HEAVY,
                message=f"{obj} needs {needed:.3g} N to slide, the robot pulls at most {world.robot.max_force:.3g} N",
                subject=obj,
            )
        footprints = [shape_at(region.shape, region.pose) for region in regions]

        def distance(state: Sequence[float]) -> float:
            placed = shape.placed(state[offset], state[offset + 1], state[offset + 2])
            return sum(penetration_depth(placed, region) for region in footprints)

        return ControlProblem(
            distance=distance,
            moving=(obj,),
            projection=(offset, offset + 1, 0),
            attach=(Attachment(object=obj, max_force=world.robot.max_force),),
            subject=obj,
        )

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """A solved pull needs no further check: the planner's goal is the object out of the regions."""
        return outcome

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """``rope_power`` of the pull's applications."""
        if outcome.object_index is None:
            raise PlanningError(f"{outcome.action}: the outcome does not say which object was pulled")
        return {"rope_power": rope_power(outcome.applications, outcome.object_index)}
