"""The kinds ``pick`` and ``place`` for a mobile robot with a gripper, in the plane.

``pick``
    The robot drives until its rim touches the object (the object frozen, an
    obstacle it may touch), then takes it into its grip: the propagator lifts
    it off the floor and joins it to the robot, with what the grip's friction
    holds (:class:`physplan.plugin.protocols.Grasping`). The outcome holds a
    :class:`physplan.Grip` carried to the next action. Terms: ``drive_effort``
    (Σ|f|·Δt·ρ of the approach, quantity ``drive_effort``) and ``lift_power``
    (m·g·v_lift, the power of lifting the object at the gripper's lift speed,
    quantity ``object_power``: the plane has no vertical, so the lift is
    priced analytically from the object's mass and the gripper's speed).
``place``
    The robot carries the held object until its footprint lies inside the
    placement region, sets it down and lets go (the object's floor friction is
    back), then lets physics settle for :data:`SETTLE` seconds: the object must
    be at rest inside the region, or the outcome is ``unstable``. Terms:
    ``drive_effort`` of the carry.

While the robot holds an object, every action moves it with the robot and the
core checks it stays in the grip: an object whose weight takes more than the
grip holds stays on the floor, and the first action that carries it fails as
``slipped`` — physics, not a rule on the mass.

In a scene in space (an arm) both kinds pose a
:class:`~physplan.ManipulationProblem` instead and check it in 3D:
:mod:`physplan_manipulation.spatial`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    ControlProblem,
    ConvexShape,
    CostTerm,
    Grip,
    KindSpec,
    ManipulationProblem,
    MotionRequest,
    Refusal,
    Role,
    Scene,
    World,
    merge_applications,
    point_polygon_distance,
    shape_at,
)
from physplan.plugin.protocols import Grasping, Propagator

from physplan_manipulation import spatial

__all__ = [
    "PICK_SPEC",
    "PLACE_SPEC",
    "REACH",
    "SETTLE",
    "TRANSFER_SPEC",
    "PickKind",
    "PlaceKind",
    "TransferKind",
    "drive_effort",
]

REACH = 0.01
"""How close [m] the robot's rim must come to the object's footprint to take it into its grip."""

SETTLE = 1.0
"""How long [s] physics runs after an object is set down, before it must be at rest in its region."""

AT_REST = 0.01
"""The speed [m/s] below which a set-down object is at rest."""

_ROBOT = Role(name="robot", entity="robot", description="the robot with the gripper")
_OBJECT = Role(name="object", entity="object", description="the object picked or placed")
_DRIVE = CostTerm(
    name="drive_effort", quantity="drive_effort", unit="N·m·s", description="Σ|f|·Δt·ρ of the robot's drive"
)

PICK_SPEC = KindSpec(
    roles=(
        _ROBOT,
        _OBJECT,
        Role(name="from", entity="region", required=False, description="the region the robot picks from"),
        Role(name="critical", entity="region", repeated=True, required=False, description="regions it leaves"),
        Role(name="opens", entity="path", required=False, description="the path lifting it opens (task level)"),
        Role(name="path", entity="path", required=False, description="the path the robot came by (task level)"),
    ),
    family="control",
    needs=("planar", "grasp"),
    terms=(
        _DRIVE,
        CostTerm(
            name="lift_power",
            quantity="object_power",
            unit="J/s",
            description="m·g·v_lift: the power of lifting the object at the gripper's lift speed",
        ),
    ),
    in_space=spatial.PICK_IN_SPACE,
)
"""What ``pick`` declares (in the plane; ``in_space``: with an arm)."""

PLACE_SPEC = KindSpec(
    roles=(
        _ROBOT,
        _OBJECT,
        Role(name="to", entity="region", description="the placement region the object must end in"),
        Role(name="path", entity="path", required=False, description="the path the robot came by (task level)"),
    ),
    family="control",
    needs=("planar", "grasp"),
    terms=(_DRIVE,),
    in_space=spatial.PLACE_IN_SPACE,
)
"""What ``place`` declares (in the plane; ``in_space``: with an arm)."""


def drive_effort(outcome: ActionOutcome) -> float:
    """Σ_i |f_i| · Δt_i · ρ_i [N·m·s] over the action's merged applications."""
    return sum(a.magnitude * a.duration * a.robot_distance for a in merge_applications(outcome.applications))


def _planar(request: MotionRequest) -> World:
    if not isinstance(request.world, World):
        raise PlanningError(f"{request.action}: a planar {request.kind} needs a planar world")
    return request.world


def _object(request: MotionRequest) -> str:
    obj = request.role("object")
    if obj is None:
        raise PlanningError(f"{request.action}: a {request.kind} needs an 'object' role")
    try:
        _planar(request).movable_index(obj)
    except KeyError:
        raise PlanningError(f"{request.action}: {obj!r} is not a movable object of the world") from None
    return obj


class PickKind:
    """``pick``: drive to the object, take it into the grip."""

    spec = PICK_SPEC

    def problem(self, request: MotionRequest) -> ControlProblem | ManipulationProblem | Refusal:
        """The gap between the robot's rim and the object as the goal distance; nothing moves but the robot.
        In a scene: a :class:`~physplan.ManipulationProblem` picking the object.

        Refused without planning: a robot without a gripper, or one already holding something (``invalid``).
        """
        if isinstance(request.world, Scene):
            return spatial.pick_problem(request, request.world)
        world = _planar(request)
        obj = _object(request)
        robot = world.robot
        if robot.gripper is None:
            return Refusal(status=ActionStatus.INVALID, message=f"robot {robot.name!r} has no gripper", subject=obj)
        if request.held:
            held = ", ".join(g.object for g in request.held)
            return Refusal(status=ActionStatus.INVALID, message=f"the robot already holds {held}", subject=obj)
        offset = world.object_offset(obj)
        shape = ConvexShape(world.movable[world.movable_index(obj)].shape)
        radius = robot.shape.radius

        def distance(state: Sequence[float]) -> float:
            footprint = shape.placed(state[offset], state[offset + 1], state[offset + 2])
            return max(0.0, point_polygon_distance(state[0], state[1], footprint) - radius - REACH)

        return ControlProblem(distance=distance, subject=obj)

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """Take the object into the grip where the robot stands; the outcome holds it (in a scene:
        :func:`physplan_manipulation.spatial.check_pick`)."""
        if isinstance(request.world, Scene):
            return spatial.check_pick(request, outcome, propagator, request.world)
        world = _planar(request)
        obj = _object(request)
        gripper = world.robot.gripper
        if gripper is None or not isinstance(propagator, Grasping):
            raise PlanningError(f"{request.action}: the propagator or the robot cannot grasp")
        propagator.grasp(obj, gripper.grip_force)
        offset = world.object_offset(obj)
        state = outcome.end_state
        grip = Grip(
            object=obj, max_force=gripper.grip_force, offset=(state[offset] - state[0], state[offset + 1] - state[1])
        )
        return outcome.model_copy(update={"held": (*outcome.held, grip)})

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """``drive_effort`` of the approach and ``lift_power`` = m·g·v_lift of the lift (in a scene:
        :func:`physplan_manipulation.spatial.measure`)."""
        if request is not None and isinstance(request.world, Scene):
            return spatial.measure(request, outcome, "pick")
        if request is None:
            raise PlanningError(f"{outcome.action}: the lift power needs the world (the object's mass, the gripper)")
        world = _planar(request)
        obj = _object(request)
        gripper = world.robot.gripper
        if gripper is None:
            raise PlanningError(f"{outcome.action}: robot {world.robot.name!r} has no gripper")
        mass = world.movable[world.movable_index(obj)].mass
        return {"drive_effort": drive_effort(outcome), "lift_power": mass * world.gravity * gripper.lift_speed}


class PlaceKind:
    """``place``: carry the held object into the placement region, set it down, let it settle."""

    spec = PLACE_SPEC

    def problem(self, request: MotionRequest) -> ControlProblem | ManipulationProblem | Refusal:
        """How far the held object's footprint is from lying inside the region, as the goal distance.
        In a scene: a :class:`~physplan.ManipulationProblem` placing the held object on its target.

        Refused without planning: an object the robot does not hold (``invalid``).
        """
        if isinstance(request.world, Scene):
            return spatial.place_problem(request, request.world)
        world = _planar(request)
        obj = _object(request)
        target = request.role("to")
        if target is None:
            raise PlanningError(f"{request.action}: a place needs a 'to' role (the placement region)")
        try:
            region = world.region(target)
        except KeyError:
            raise PlanningError(f"{request.action}: {target!r} is not a region of the world") from None
        if obj not in {g.object for g in request.held}:
            return Refusal(status=ActionStatus.INVALID, message=f"the robot does not hold {obj}", subject=obj)
        offset = world.object_offset(obj)
        shape = ConvexShape(world.movable[world.movable_index(obj)].shape)
        area = shape_at(region.shape, region.pose)

        def distance(state: Sequence[float]) -> float:
            corners = shape.placed(state[offset], state[offset + 1], state[offset + 2])
            return sum(point_polygon_distance(x, y, area) for x, y in corners)

        return ControlProblem(distance=distance, moving=(obj,), projection=(offset, offset + 1, 0), subject=obj)

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """Let go of the object, let physics settle, and require it at rest inside the region (in a scene:
        :func:`physplan_manipulation.spatial.check_place`)."""
        if isinstance(request.world, Scene):
            return spatial.check_place(request, outcome, propagator, request.world)
        world = _planar(request)
        obj = _object(request)
        if not isinstance(propagator, Grasping):
            raise PlanningError(f"{request.action}: the propagator cannot release a held object")
        propagator.release(obj)
        step = request.step_size
        for _ in range(max(1, math.ceil(SETTLE / step - 1e-9))):
            propagator.step((0.0, 0.0), step)
        state = tuple(float(v) for v in propagator.get_state())
        held = tuple(g for g in outcome.held if g.object != obj)
        settled = outcome.model_copy(update={"end_state": state, "held": held})
        offset = world.object_offset(obj)
        speed = math.hypot(state[offset + 3], state[offset + 4])
        region = world.region(str(request.role("to")))
        corners = ConvexShape(world.movable[world.movable_index(obj)].shape).placed(*state[offset : offset + 3])
        outside = max(point_polygon_distance(x, y, shape_at(region.shape, region.pose)) for x, y in corners)
        if speed > AT_REST or outside > 1e-3:
            why = f"still moving at {speed:.3g} m/s" if speed > AT_REST else f"{outside * 100:.1f} cm outside"
            return settled.model_copy(
                update={
                    "status": ActionStatus.UNSTABLE,
                    "message": f"{obj} did not come to rest in {region.name} after it was set down ({why})",
                }
            )
        return settled

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """``drive_effort`` of the carry (in a scene: :func:`physplan_manipulation.spatial.measure`)."""
        if request is not None and isinstance(request.world, Scene):
            return spatial.measure(request, outcome, "place")
        return {"drive_effort": drive_effort(outcome)}


TRANSFER_SPEC = spatial.TRANSFER_IN_SPACE.model_copy(update={"in_space": spatial.TRANSFER_IN_SPACE})
"""What ``transfer`` declares: in space only (in a planar world it refuses to pose a problem)."""


class TransferKind:
    """``transfer``: an arm picks an object and places it on its target in one action (a scene only)."""

    spec = TRANSFER_SPEC

    def problem(self, request: MotionRequest) -> ManipulationProblem | Refusal:
        """A :class:`~physplan.ManipulationProblem` of operation ``transfer``.

        :raises PlanningError: in a planar world (a transfer is an arm's).
        """
        if not isinstance(request.world, Scene):
            raise PlanningError(f"{request.action}: a transfer is played by an arm, in a scene in space")
        return spatial.transfer_problem(request, request.world)

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """As a place: let go, settle, the object at rest upright inside its target."""
        if not isinstance(request.world, Scene):
            raise PlanningError(f"{request.action}: a transfer is played by an arm, in a scene in space")
        return spatial.check_place(request, outcome, propagator, request.world)

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """The arm's terms over the pick and the place (:func:`physplan_manipulation.spatial.measure`)."""
        return spatial.measure(request, outcome, "transfer")
