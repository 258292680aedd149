"""The kinds ``move`` and ``push``: the paper's two actions, as a plugin registers any kind of action.

``move`` brings the robot into a target region through a path; ``push`` slides an
object out of the critical regions it blocks. Both pose *control* problems (a
goal over the state of the force-driven robot), so every control motion planner
(KPIECE1, RRT, EST...) plays them out; their cost terms are the paper's.
"""

from __future__ import annotations

from collections.abc import Sequence

from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    ControlProblem,
    CostTerm,
    KindSpec,
    MotionRequest,
    Refusal,
    Role,
    planar,
)
from physplan.plugin.protocols import Propagator

from physplan_pushing.goals import MoveGoal, PushGoal
from physplan_pushing.terms import contact_power, control_power, drive_effort

__all__ = ["MOVE_SPEC", "PUSH_SPEC", "MoveKind", "PushKind"]

_ROBOT = Role(name="robot", entity="robot", description="the robot that moves")

MOVE_SPEC = KindSpec(
    roles=(
        _ROBOT,
        Role(name="target", entity="region", description="the region the robot's centre must enter"),
        Role(name="path", entity="path", required=False, task_level=True, description="the abstract path taken"),
    ),
    family="control",
    needs=("planar",),
    terms=(
        CostTerm(
            name="drive_effort",
            quantity="drive_effort",
            unit="N·m·s",
            description="Σ|f|·Δt·ρ over the move's applications (the paper's eq. 2)",
        ),
    ),
)
"""What ``move`` declares."""

PUSH_SPEC = KindSpec(
    roles=(
        _ROBOT,
        Role(name="object", entity="object", description="the object pushed"),
        Role(name="from", entity="region", required=False, description="the region the robot pushes from"),
        Role(
            name="critical",
            entity="region",
            repeated=True,
            description="a region the object must leave (it blocks a path)",
        ),
        Role(name="opens", entity="path", required=False, task_level=True, description="the path clearing it opens"),
        Role(name="path", entity="path", required=False, task_level=True, description="the path the robot came by"),
    ),
    family="control",
    needs=("planar",),
    terms=(
        CostTerm(
            name="contact_power",
            quantity="object_power",
            unit="J/s",
            description="Σ|F|·d/Δt, F the robot's mean force on the object (contact impulse / Δt; eq. 1)",
        ),
        CostTerm(
            name="control_power",
            quantity="control_power",
            unit="J/s",
            description="Σ|f|·d/Δt, f the robot's control force (the literal reading of eq. 1)",
        ),
    ),
)
"""What ``push`` declares."""


def _role(request: MotionRequest, role: str) -> str:
    value = request.role(role)
    if value is None:
        raise PlanningError(f"{request.action}: a {request.kind} needs a {role!r} role")
    return value


def _object_index(outcome: ActionOutcome, count: int) -> int:
    if outcome.object_index is not None:
        return outcome.object_index
    if count == 1:  # a world with one movable object: nothing to choose
        return 0
    raise PlanningError(f"{outcome.action}: the outcome does not say which object was pushed (object_index unset)")


class MoveKind:
    """``move``: the robot's centre into the target region (the paper's Move)."""

    spec = MOVE_SPEC

    def problem(self, request: MotionRequest) -> ControlProblem:
        """The goal distance to the target region; no object moves (every box is an obstacle)."""
        target = _role(request, "target")
        world = planar(request.world, f"{request.action}: a move")
        try:
            goal = MoveGoal(world.region(target))
        except KeyError:
            raise PlanningError(f"{request.action}: target {target!r} is not a region of the world") from None

        def distance(state: Sequence[float]) -> float:
            return goal.distance(state[0], state[1])

        return ControlProblem(distance=distance)

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """A solved move needs no further check: the planner reached the goal region."""
        return outcome

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """``drive_effort`` of the move's applications."""
        return {"drive_effort": drive_effort(outcome.applications)}


class PushKind:
    """``push``: the object's footprint out of every critical region (the paper's Push)."""

    spec = PUSH_SPEC

    def problem(self, request: MotionRequest) -> ControlProblem | Refusal:
        """The object's penetration of the critical regions as the goal distance, the object moving.

        An object that needs more force to slide than the robot has (μ·m·g with
        the world's g, or its given minimum push force) is refused as too heavy:
        impacts could still nudge it in a simulation, which is not a push.
        """
        world = planar(request.world, f"{request.action}: a push")
        obj = _role(request, "object")
        critical = request.roles_all("critical")
        if not critical:
            raise PlanningError(f"{request.action}: a push needs at least one 'critical' role")
        try:
            goal = PushGoal(world, obj, critical)
        except KeyError as exc:
            raise PlanningError(f"{request.action}: {exc.args[0]!r} is not an object or region of the world") from None
        needed = world.sliding_force(obj)
        if needed > world.robot.max_force:
            return Refusal(
                status=ActionStatus.TOO_HEAVY,
                message=f"{obj} needs {needed:.3g} N to slide, the robot pushes at most {world.robot.max_force:.3g} N",
                subject=obj,
                static=True,  # μ·m·g against the robot's force: the same from every state
            )
        offset = world.object_offset(obj)

        def distance(state: Sequence[float]) -> float:
            return goal.distance(state[offset], state[offset + 1], state[offset + 2])

        return ControlProblem(distance=distance, moving=(obj,), projection=(offset, offset + 1, 0), subject=obj)

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        """A solved push needs no further check: the planner's goal is the object out of the regions."""
        return outcome

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        """``contact_power`` and ``control_power`` of the push's applications."""
        count = len(outcome.applications[0].displacements) if outcome.applications else 0
        index = _object_index(outcome, count)
        return {
            "contact_power": contact_power(outcome.applications, index),
            "control_power": control_power(outcome.applications, index),
        }
