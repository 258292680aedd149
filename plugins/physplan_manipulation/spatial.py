"""``pick`` and ``place`` in a scene in space: an arm picks an object up, carries it and sets it down.

The kinds pose a :class:`~physplan.ManipulationProblem` (family
``manipulation``: a geometric planner for the arm plays it out in physics),
then check the outcome in physics themselves, through the propagator
protocol only (a step's control is the arm's joint targets):

``pick``
    The object must be in the hand: the propagator grasps it where it sits
    (:class:`~physplan.plugin.protocols.Grasping`), the arm holds still for
    :data:`HOLD` seconds and the object must not have dropped (``slipped``).
    The outcome holds a :class:`~physplan.Grip` for the next action.
``transfer``
    A pick, then a place, in one action (the TAMP benchmark's Hanoi ``move``):
    posed as one problem, checked as a place.
``place``
    The hand lets go, the arm holds still and physics settles for
    :data:`SETTLE` seconds (up to :data:`SETTLE_MAX` while it still moves); the object must be at rest (slower than
    :data:`AT_REST`), upright (its up axis within :data:`UPRIGHT` of how it
    stood at the start) and inside the target: an area, or the placement
    region of the surface it was put on (within :data:`PLACE_TOLERANCE` sideways,
    :data:`HEIGHT_TOLERANCE` in height).
    Otherwise ``unstable``, with the reason.

Cost terms, the arm's analogues of the paper's (docs/paper.md, "Pick and place with an arm"):

``drive_effort`` [N·m·s] (quantity ``drive_effort``)
    Σ over the applications i and arm joints j of |τ̄_ij|·Δt_i·Δq_ij: the mean
    torque a joint's motor exerted over one motion, times its duration and the
    joint's path length, as the move's Σ|f|·Δt·ρ.
``lift_power`` [J/s] (quantity ``object_power``)
    m·g·Σ Δz⁺ / T: the work of raising the carried object against gravity
    (the sum of the rises of its centre of mass while in the hand), over the
    time it was carried: the power the action delivered to the object.
``joint_work`` [J] (quantity ``joint_work``)
    Σ|τ·q̇|·Δt over every physics step and arm joint: the joints' mechanical
    work, reported (the paper's model does not price it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

from physplan.errors import PhysicsError, PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    CostTerm,
    Grip,
    KindSpec,
    ManipulationProblem,
    MotionRequest,
    Refusal,
    Role,
    Scene,
)
from physplan.models.scene import Body
from physplan.plugin.protocols import Grasping, Propagator

__all__ = [
    "AT_REST",
    "HEIGHT_TOLERANCE",
    "HOLD",
    "PICK_IN_SPACE",
    "PLACEMENT_TERMS",
    "PLACE_IN_SPACE",
    "PLACE_TOLERANCE",
    "SETTLE",
    "SETTLE_MAX",
    "STILL",
    "TRANSFER_IN_SPACE",
    "UPRIGHT",
    "arm_drive_effort",
    "arm_lift_power",
    "check_pick",
    "check_place",
    "joint_work",
    "measure",
    "pick_problem",
    "place_problem",
    "placement_of",
    "tilt",
    "transfer_problem",
]

HOLD = 0.25
"""How long [s] the arm holds still after a pick, before the object must still be in the hand."""
SETTLE = 1.0
"""How long [s] physics runs after the hand let go, before the object must be at rest in its target."""
STILL = (1e-3, math.radians(1.0))
"""A placed object that stays within 1 mm and 1° of where it was a quarter of :data:`SETTLE` before is at
rest, whatever its speed then (a disc on a peg's tip rocks by a fraction of a degree)."""
SETTLE_MAX = 3.0
"""How long [s] physics may run, in quarters of :data:`SETTLE` after the first, while a placed object still
moves (a disc on its peg rocks for a few seconds) before it counts as not at rest."""
AT_REST = 0.01
"""The speed [m/s] below which a placed object is at rest (and 10× this in rad/s)."""
UPRIGHT = math.radians(10.0)
"""How far [rad] a placed object's up axis may lean from how it stood at the start."""
PLACE_TOLERANCE = 0.01
"""How far [m] a placed object's origin may lie outside its placement region or area, sideways."""
HEIGHT_TOLERANCE = 0.025
"""How far [m] a placed object's origin may lie above or below a placement region's height: the
benchmark's regions stand up to 15 mm above the top of their meshes (its table's 0.78 m over a 0.765 m
top), and the object rests where the surface is."""
DROP = 0.01
"""How far [m] a held object may sink in the hand while the arm holds still after a pick."""

_ROBOT = Role(name="robot", entity="robot", required=False, description="the arm (the scene's only one)")
_OBJECT = Role(name="object", entity="object", description="the body picked or placed")
PLACEMENT_TERMS = (
    CostTerm(
        name="drive_effort",
        quantity="drive_effort",
        unit="N·m·s",
        description="Σ|τ̄|·Δt·Δq over the arm's joints and motions (the move's Σ|f|·Δt·ρ)",
    ),
    CostTerm(
        name="lift_power",
        quantity="object_power",
        unit="J/s",
        description="m·g·ΣΔz⁺/T: raising the carried object against gravity, over the time it was carried",
    ),
    CostTerm(
        name="joint_work",
        quantity="joint_work",
        unit="J",
        description="Σ|τ·q̇|·Δt: the joints' mechanical work (not priced by the paper's model)",
    ),
)
"""The cost terms of ``pick`` and ``place`` in space."""

PICK_IN_SPACE = KindSpec(
    roles=(
        _ROBOT,
        _OBJECT,
        Role(name="from", entity="surface", required=False, description="what the object rests on (task level)"),
    ),
    family="manipulation",
    needs=("3d", "articulated", "grasp"),
    terms=PLACEMENT_TERMS,
)
"""What ``pick`` declares in a scene."""

PLACE_IN_SPACE = KindSpec(
    roles=(
        _ROBOT,
        _OBJECT,
        Role(
            name="to",
            entity="surface",
            description="where it goes: a body whose placement region it must rest on, or an area",
        ),
        Role(name="from", entity="surface", required=False, description="where it came from (task level)"),
    ),
    family="manipulation",
    needs=("3d", "articulated", "grasp"),
    terms=PLACEMENT_TERMS,
)
"""What ``place`` declares in a scene."""

TRANSFER_IN_SPACE = KindSpec(
    roles=(
        _ROBOT,
        _OBJECT,
        Role(name="from", entity="surface", required=False, description="what the object rests on (task level)"),
        Role(
            name="to",
            entity="surface",
            description="where it goes: a body whose placement region it must rest on, or an area",
        ),
    ),
    family="manipulation",
    needs=("3d", "articulated", "grasp"),
    terms=PLACEMENT_TERMS,
)
"""What ``transfer`` declares (it is played in space only)."""


def _object(request: MotionRequest, scene: Scene) -> Body:
    name = request.role("object")
    if name is None:
        raise PlanningError(f"{request.action}: a {request.kind} needs an 'object' role")
    try:
        body = scene.body(name)
    except KeyError:
        raise PlanningError(f"{request.action}: {name!r} is not a body of the scene") from None
    if not body.movable:
        raise PlanningError(f"{request.action}: {name!r} is static (mass 0): it cannot be picked or placed")
    return body


def pick_problem(request: MotionRequest, scene: Scene) -> ManipulationProblem | Refusal:
    """Pick the object with its grasp families; refused (``invalid``) while the hand holds something."""
    body = _object(request, scene)
    if request.held:
        held = ", ".join(g.object for g in request.held)
        return Refusal(status=ActionStatus.INVALID, message=f"the hand already holds {held}", subject=body.name)
    return ManipulationProblem(operation="pick", object=body.name, grasps=body.grasps, subject=body.name)


def placement_of(
    request: MotionRequest, scene: Scene, operation: Literal["place", "transfer"] = "place"
) -> tuple[str, ManipulationProblem]:
    """The target's name and the place problem of ``request`` (its 'to' role: a surface body or an area).

    A body with several placement regions gives its first.

    :raises PlanningError: for a target that is neither an area nor a body with a placement region.
    """
    body = _object(request, scene)
    target = request.role("to")
    if target is None:
        raise PlanningError(f"{request.action}: a place needs a 'to' role (a surface or an area)")
    try:
        area = scene.region(target)
    except KeyError:
        area = None
    grasps = body.grasps if operation == "transfer" else ()
    if area is not None:
        return target, ManipulationProblem(
            operation=operation, object=body.name, grasps=grasps, area=area, subject=body.name
        )
    try:
        surface = scene.body(target)
    except KeyError:
        raise PlanningError(f"{request.action}: {target!r} is neither an area nor a body of the scene") from None
    if not surface.placements:
        raise PlanningError(f"{request.action}: {target!r} has no placement region to put {body.name!r} on")
    return target, ManipulationProblem(
        operation=operation,
        object=body.name,
        grasps=grasps,
        surface=target,
        placement=surface.placements[0],
        subject=body.name,
    )


def transfer_problem(request: MotionRequest, scene: Scene) -> ManipulationProblem | Refusal:
    """Pick the object and place it on its target; refused (``invalid``) while the hand holds something."""
    _, problem = placement_of(request, scene, "transfer")
    if request.held:
        held = ", ".join(g.object for g in request.held)
        return Refusal(status=ActionStatus.INVALID, message=f"the hand already holds {held}", subject=problem.object)
    return problem


def place_problem(request: MotionRequest, scene: Scene) -> ManipulationProblem | Refusal:
    """Place the held object on its target; refused (``invalid``) when the hand does not hold it."""
    _, problem = placement_of(request, scene)
    if problem.object not in {g.object for g in request.held}:
        return Refusal(
            status=ActionStatus.INVALID, message=f"the hand does not hold {problem.object}", subject=problem.object
        )
    return problem


def _grasping(request: MotionRequest, propagator: Propagator) -> Grasping:
    if not isinstance(propagator, Grasping):
        raise PlanningError(f"{request.action}: the propagator cannot grasp (it offers no grasp/release)")
    return propagator


def _hold(propagator: Propagator, scene: Scene, state: Sequence[float], seconds: float) -> tuple[float, ...]:
    """Step with the joints held where ``state`` has them for ``seconds``; the state after."""
    targets = list(state[: scene.joints])
    propagator.step(targets, seconds)
    return tuple(float(v) for v in propagator.get_state())


def check_pick(request: MotionRequest, outcome: ActionOutcome, propagator: Propagator, scene: Scene) -> ActionOutcome:
    """The object in the hand, still there after the arm held still for :data:`HOLD` s; the outcome holds it."""
    body = _object(request, scene)
    hand = _grasping(request, propagator)
    force = scene.robot.gripper.max_force
    try:
        hand.grasp(body.name, force)
    except PhysicsError as exc:
        return outcome.model_copy(
            update={"status": ActionStatus.MISSED, "message": f"{body.name} is not in the hand: {exc}"}
        )
    z0 = outcome.end_state[scene.object_offset(body.name) + 2]
    state = _hold(propagator, scene, outcome.end_state, HOLD)
    z1 = state[scene.object_offset(body.name) + 2]
    held = outcome.model_copy(
        update={"end_state": state, "held": (*outcome.held, Grip(object=body.name, max_force=force, offset=()))}
    )
    if z0 - z1 > DROP:
        return held.model_copy(
            update={
                "status": ActionStatus.SLIPPED,
                "message": f"{body.name} sank {(z0 - z1) * 1000:.0f} mm in the hand ({force:g} N grip) "
                f"while the arm held still",
                "held": outcome.held,
            }
        )
    return held


def tilt(scene: Scene, name: str, state: Sequence[float]) -> float:
    """The angle [rad] between body ``name``'s up axis at the start and in ``state``."""
    start = scene.body(name).pose.quaternion
    k = scene.object_offset(name)
    now = tuple(state[k + 3 : k + 7])
    # The world's up axis seen from the body at the start, turned by its orientation now.
    up = _rotate(_conjugate(start), (0.0, 0.0, 1.0))
    z = _rotate(now, up)[2]
    return math.acos(max(-1.0, min(1.0, z)))


def _conjugate(q: Sequence[float]) -> tuple[float, float, float, float]:
    return (-q[0], -q[1], -q[2], q[3])


def _rotate(q: Sequence[float], v: Sequence[float]) -> tuple[float, float, float]:
    x, y, z, w = q
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return (
        v[0] + w * tx + (y * tz - z * ty),
        v[1] + w * ty + (z * tx - x * tz),
        v[2] + w * tz + (x * ty - y * tx),
    )


def _outside(request: MotionRequest, scene: Scene, problem: ManipulationProblem, state: Sequence[float]) -> float:
    """How far [m] the object's origin lies outside its target (0 inside)."""
    k = scene.object_offset(problem.object)
    point = tuple(state[k : k + 3])
    if problem.area is not None:
        low, high = problem.area.lower, problem.area.upper
    else:
        assert problem.surface is not None
        assert problem.placement is not None
        surface = scene.body(problem.surface)
        position: Sequence[float] = surface.pose.position
        quaternion: Sequence[float] = surface.pose.quaternion
        if surface.movable:  # where it is now: a block or disc placed on another moved with it
            j = scene.object_offset(surface.name)
            position, quaternion = state[j : j + 3], state[j + 3 : j + 7]
        offset = [p - s for p, s in zip(point, position, strict=True)]
        point = _rotate(_conjugate(quaternion), offset)
        low, high = problem.placement.lower, problem.placement.upper
    gaps = [max(lo - p, 0.0, p - hi) for p, lo, hi in zip(point, low, high, strict=True)]
    if problem.area is None:  # a surface's height may be off by HEIGHT_TOLERANCE, not only PLACE_TOLERANCE
        gaps[2] = max(0.0, gaps[2] - (HEIGHT_TOLERANCE - PLACE_TOLERANCE))
    return math.sqrt(sum(g * g for g in gaps))


def _still(before: Sequence[float], after: Sequence[float], k: int) -> bool:
    """Whether the body whose pose starts at ``k`` moved at most :data:`STILL` between the two states."""
    moved = math.dist(before[k : k + 3], after[k : k + 3])
    dot = abs(sum(a * b for a, b in zip(before[k + 3 : k + 7], after[k + 3 : k + 7], strict=True)))
    turned = 2.0 * math.acos(min(1.0, dot))
    return moved <= STILL[0] and turned <= STILL[1]


def check_place(request: MotionRequest, outcome: ActionOutcome, propagator: Propagator, scene: Scene) -> ActionOutcome:
    """Let go, hold still for :data:`SETTLE` s (up to :data:`SETTLE_MAX` s while the object still moves); the
    object must rest upright inside its target (a place's or a transfer's)."""
    target, problem = placement_of(request, scene)
    name = problem.object
    _grasping(request, propagator).release(name)
    k = scene.object_offset(name)
    state = tuple(outcome.end_state)
    waited = 0.0
    steady = False
    while True:  # SETTLE s, then a little longer while the object still rocks, up to SETTLE_MAX s
        step = SETTLE if waited == 0.0 else SETTLE / 4
        before = state
        state = _hold(propagator, scene, state, step)
        waited += step
        speed = math.sqrt(sum(v * v for v in state[k + 7 : k + 10]))
        spin = math.sqrt(sum(v * v for v in state[k + 10 : k + 13]))
        # Still: within STILL of where it was a quarter of SETTLE before (a disc rocking on a peg's tip).
        steady = waited > SETTLE and _still(before, state, k)
        if (speed <= AT_REST and spin <= 10 * AT_REST) or steady or waited >= SETTLE_MAX - 1e-9:
            break
    settled = outcome.model_copy(
        update={"end_state": state, "held": tuple(g for g in outcome.held if g.object != name)}
    )
    leaning = tilt(scene, name, state)
    outside = _outside(request, scene, problem, state)
    why = ""
    if (speed > AT_REST or spin > 10 * AT_REST) and not steady:
        why = f"still moving at {speed:.3g} m/s, {spin:.3g} rad/s"
    elif leaning > UPRIGHT:
        why = f"tilted {math.degrees(leaning):.0f}° from upright"
    elif outside > PLACE_TOLERANCE:
        why = f"{outside * 100:.1f} cm outside"
    if why:
        where = "in" if problem.area is not None else "on"
        return settled.model_copy(
            update={
                "status": ActionStatus.UNSTABLE,
                "message": f"{name} did not come to rest {where} {target} after it was set down ({why})",
            }
        )
    return settled


def arm_drive_effort(applications: Sequence[Application]) -> float:
    """Σ_i Σ_j |τ̄_ij|·Δt_i·Δq_ij [N·m·s] over the arm's applications i and joints j."""
    return sum(sum(t * q for t, q in zip(a.torques, a.joint_travel, strict=False)) * a.duration for a in applications)


def joint_work(applications: Sequence[Application]) -> float:
    """Σ|τ·q̇|·Δt [J] over the arm's applications."""
    return sum(a.work for a in applications)


def arm_lift_power(applications: Sequence[Application], mass: float, gravity: float, name: str) -> float:
    """m·g·ΣΔz⁺ / T [J/s] over the applications that carried ``name``; 0 if none did."""
    carried = [a for a in applications if name in a.carried]
    duration = sum(a.duration for a in carried)
    if duration <= 0:
        return 0.0
    return mass * gravity * sum(a.lift for a in carried) / duration


def measure(request: MotionRequest | None, outcome: ActionOutcome, kind: str) -> dict[str, float]:
    """The terms of :data:`PLACEMENT_TERMS` for a solved pick or place in space.

    :raises PlanningError: without the request (the lift power needs the object's mass and the scene's g).
    """
    if request is None or not isinstance(request.world, Scene):
        raise PlanningError(f"{outcome.action}: a {kind}'s lift power needs the scene (the object's mass)")
    scene = request.world
    body = _object(request, scene)
    apps = outcome.applications
    return {
        "drive_effort": arm_drive_effort(apps),
        "lift_power": arm_lift_power(apps, body.mass, scene.gravity, body.name),
        "joint_work": joint_work(apps),
    }
