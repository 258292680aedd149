"""Physics: step logs, motion requests and the outcome of executing one action."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from pydantic import Field, SerializerFunctionWrapHandler, model_serializer

from physplan.models._base import Finite, FrozenModel
from physplan.models.kinds import MeasuredTerm
from physplan.models.scene import AnyWorld
from physplan.models.tasks import GroundAction

__all__ = [
    "ActionOutcome",
    "ActionStatus",
    "Application",
    "Grip",
    "MotionRequest",
    "StepLog",
    "Trajectory",
    "merge_applications",
]


@dataclass(frozen=True, slots=True)
class StepLog:
    """What happened during one propagator step.

    A plain frozen dataclass, not a pydantic model: a propagator builds one per
    step, hundreds of thousands of times per plan, so it is not validated on
    construction. :meth:`checked` validates one (the conformance kit checks
    every propagator's logs with it).

    :param robot_distance: path length the robot travelled [m], ≥ 0.
    :param displacements: straight-line displacement of each movable object [m].
    :param impulses: contact impulse the robot gave each movable object [N·s].
    :param touched_fixed: whether any body touched a fixed obstacle.
    """

    robot_distance: float
    displacements: tuple[float, ...]
    impulses: tuple[float, ...]
    touched_fixed: bool = False

    @classmethod
    def unchecked(
        cls, robot_distance: float, displacements: tuple[float, ...], impulses: tuple[float, ...], touched_fixed: bool
    ) -> StepLog:
        """The same as the constructor (kept for propagators written against physplan 0.1)."""
        return cls(robot_distance, displacements, impulses, touched_fixed)

    def checked(self) -> StepLog:
        """This log, if every value is a finite number in range.

        :raises ValueError: naming the first bad field.
        """
        if not (isinstance(self.robot_distance, int | float) and math.isfinite(self.robot_distance)):
            raise ValueError(f"robot_distance must be a finite number of metres, got {self.robot_distance!r}")
        if self.robot_distance < 0:
            raise ValueError(f"robot_distance must be >= 0 m, got {self.robot_distance!r}")
        for name in ("displacements", "impulses"):
            values = getattr(self, name)
            if not isinstance(values, tuple) or not all(
                isinstance(v, int | float) and math.isfinite(v) for v in values
            ):
                raise ValueError(f"{name} must be a tuple of finite numbers, got {values!r}")
        if not isinstance(self.touched_fixed, bool):
            raise ValueError(f"touched_fixed must be a bool, got {self.touched_fixed!r}")
        return self


_ARM_FIELDS = ("torques", "joint_travel", "work", "carried", "lift")


class Application(FrozenModel):
    """One application of a control: a maximal run of equal consecutive controls.

    For an arm (a scene in space), an application is one motion of its joint
    motors: a straight segment of a joint path played rest to rest, a finger
    motion or a wait holding still. It has no planar force (``force`` is
    (0, 0)); ``torques``, ``joint_travel``, ``work`` and ``lift`` say what the
    joints did, ``robot_distance`` is the path length of the hand's tool frame.
    """

    force: tuple[Finite, Finite] = Field(description="planar force on the robot (fx, fy) [N]; (0, 0) for an arm")
    duration: Finite = Field(gt=0, description="how long it was applied [s]")
    robot_distance: Finite = Field(ge=0, description="distance the robot (an arm: its tool frame) covered [m]")
    displacements: tuple[Finite, ...] = Field(description="displacement of each movable object [m]")
    impulses: tuple[Finite, ...] = Field((), description="contact impulse on each movable object [N·s]")
    torques: tuple[Finite, ...] = Field(
        (), description="an arm's: the mean |τ| of each arm joint's motor over the application [N·m]"
    )
    joint_travel: tuple[Finite, ...] = Field(
        (), description="an arm's: the path length Σ|Δq| of each arm joint over the application [rad]"
    )
    work: Finite = Field(0.0, ge=0, description="an arm's: mechanical work of its joints Σ|τ·q̇|·Δt [J]")
    carried: tuple[str, ...] = Field((), description="an arm's: the objects its hand held during the application")
    lift: Finite = Field(
        0.0, ge=0, description="an arm's: how far the carried objects' centres of mass rose (the sum of rises) [m]"
    )

    @model_serializer(mode="wrap")
    def _only_an_arms_fields(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """A planar application is written without the arm's fields (its JSON is as it always was)."""
        data: dict[str, Any] = handler(self)
        if not self.torques and not self.joint_travel and not self.carried and not self.work and not self.lift:
            for key in _ARM_FIELDS:
                data.pop(key, None)
        return data

    @property
    def magnitude(self) -> float:
        """|f| [N]."""
        fx, fy = self.force
        return float((fx * fx + fy * fy) ** 0.5)


class Trajectory(FrozenModel):
    """A solution path: states[0] is the start; control i takes states[i] to states[i+1]."""

    states: tuple[tuple[Finite, ...], ...] = Field((), description="world state vectors (SI units)")
    controls: tuple[tuple[Finite, ...], ...] = Field(
        (), description="forces (fx, fy) [N]; an arm's: its joints' position targets [rad, m]"
    )
    durations: tuple[Finite, ...] = Field((), description="duration of each control [s]")


class ActionStatus(StrEnum):
    """How the execution of one action ended."""

    SOLVED = "solved"
    NO_PATH = "no-path"
    TOO_HEAVY = "too-heavy"
    TIMEOUT = "timeout"
    INVALID = "invalid"
    SKIPPED = "skipped"
    """Not attempted because an earlier action of the plan failed."""
    SLIPPED = "slipped"
    """An object held by the robot slipped out of the grip."""
    UNSTABLE = "unstable"
    """A placed object did not come to rest where it was put (it toppled, slid off or fell)."""
    MISSED = "missed"
    """The grip did not close on the object."""


class Grip(FrozenModel):
    """An object the robot holds, carried from one action to the next.

    ``offset`` is where the object's centre was, relative to the robot's, when
    it was grasped; a held object more than ``tolerance`` from there has slipped.
    """

    object: str = Field(min_length=1, description="the movable object held")
    max_force: Finite = Field(gt=0, description="the most force the grip's friction holds [N]")
    offset: tuple[Finite, ...] = Field(description="the object's centre relative to the robot's at the grasp [m]")
    tolerance: Finite = Field(0.02, gt=0, description="how far from the offset it may drift before it slipped [m]")


class MotionRequest(FrozenModel):
    """Everything a motion planner needs to play out one ground action."""

    world: AnyWorld = Field(description="the static world: planar, or a scene in space")
    state: tuple[Finite, ...] = Field(description="current world state vector")
    action: GroundAction = Field(description="the ground action")
    kind: str | None = Field(description="the action kind that plays it out; None: no motion (task level only)")
    roles: tuple[tuple[str, str], ...] = Field((), description="(role, object) pairs resolved from the schema")
    seed: int = Field(1, ge=1, description="random seed of the planner and simulator")
    budget: int = Field(50000, ge=1, description="propagation budget (number of propagator calls)")
    time_limit: Finite | None = Field(None, gt=0, description="optional wall-clock cap [s]; breaks reproducibility")
    step_size: Finite = Field(0.1, gt=0, description="propagation step size [s]")
    min_control_steps: int = Field(1, ge=1, description="shortest control duration, in steps")
    max_control_steps: int = Field(20, ge=1, description="longest control duration, in steps")
    held: tuple[Grip, ...] = Field((), description="the objects the robot holds at the start (from earlier actions)")

    def role(self, role: str) -> str | None:
        """The object bound to ``role``, or None."""
        for name, value in self.roles:
            if name == role:
                return value
        return None

    def roles_all(self, role: str) -> tuple[str, ...]:
        """Every object bound to ``role`` (a role may repeat)."""
        return tuple(value for name, value in self.roles if name == role)


class ActionOutcome(FrozenModel):
    """The result of playing out one ground action in physics."""

    action: GroundAction = Field(description="the ground action")
    kind: str | None = Field(description="the action kind that played it out; None: no motion")
    status: ActionStatus = Field(description="how it ended")
    trajectory: Trajectory = Field(Trajectory(), description="the solution path")
    applications: tuple[Application, ...] = Field((), description="physics log per application")
    end_state: tuple[Finite, ...] = Field(description="world state after the action (start of the next)")
    propagations: int = Field(0, ge=0, description="propagator calls spent")
    planning_time: Finite = Field(0.0, ge=0, description="wall time [s] (not part of reproducible output)")
    physics_time: Finite = Field(
        0.0,
        ge=0,
        description="wall time [s] the play-out spent simulating, inside the propagator's calls "
        "(measured by the core; not part of reproducible output)",
    )
    planner_called: bool = Field(
        False,
        description="whether the core called the motion planner for it (False: no motion, skipped, "
        "or decided by its kind without planning)",
    )
    object: str | None = Field(None, description="the object the action manipulates (pushed, pulled...), if any")
    object_index: int | None = Field(
        None,
        ge=0,
        description="position of that object in World.movable, hence in each application's displacements "
        "(the pipeline fills it in from ``object`` when a planner leaves it out)",
    )
    message: str = Field("", description="why it failed, for people")
    terms: tuple[MeasuredTerm, ...] = Field(
        (), description="the cost terms the action's kind measured in its physics log (None values: not solved)"
    )
    held: tuple[Grip, ...] = Field((), description="the objects the robot holds at the end (the next action's start)")

    def term(self, name: str) -> float | None:
        """The value of measured term ``name`` (None if not measured or infinite)."""
        return next((t.value for t in self.terms if t.name == name), None)


def merge_applications(applications: Iterable[Application]) -> tuple[Application, ...]:
    """Merge consecutive applications of the same force into one.

    Durations, robot distances, displacements and impulses add up; an arm's
    applications (with ``torques``) are never merged. A motion planner normally
    hands over merged applications already; merging again
    changes nothing then, and makes a cost independent of the planner's
    segmentation when it did not (docs/architecture.md, "Costs and how a path is cut").
    """
    merged: list[Application] = []
    for app in applications:
        if (
            merged
            and not app.torques  # an arm's motions are applications of their own
            and not merged[-1].torques
            and merged[-1].force == app.force
            and len(merged[-1].displacements) == len(app.displacements)
        ):
            last = merged[-1]
            impulses = last.impulses
            if len(last.impulses) == len(app.impulses):
                impulses = tuple(a + b for a, b in zip(last.impulses, app.impulses, strict=True))
            merged[-1] = Application(
                force=last.force,
                duration=last.duration + app.duration,
                robot_distance=last.robot_distance + app.robot_distance,
                displacements=tuple(a + b for a, b in zip(last.displacements, app.displacements, strict=True)),
                impulses=impulses,
            )
        else:
            merged.append(app)
    return tuple(merged)
