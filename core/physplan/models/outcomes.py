"""Physics: step logs, motion requests and the outcome of executing one action."""

from __future__ import annotations

from collections.abc import Callable
from enum import StrEnum

from pydantic import Field

from physplan.models._base import Finite, FrozenModel
from physplan.models.tasks import GroundAction, MotionKind
from physplan.models.world import World

__all__ = [
    "ActionOutcome",
    "ActionStatus",
    "Application",
    "MotionRequest",
    "StepLog",
    "Trajectory",
]


class StepLog(FrozenModel):
    """What happened during one propagator step."""

    robot_distance: Finite = Field(ge=0, description="path length the robot travelled [m]")
    displacements: tuple[Finite, ...] = Field(description="straight-line displacement of each movable object [m]")
    impulses: tuple[Finite, ...] = Field(description="contact impulse the robot gave each movable object [N·s]")
    touched_fixed: bool = Field(False, description="whether any body touched a fixed obstacle")

    @classmethod
    def unchecked(
        cls, robot_distance: float, displacements: tuple[float, ...], impulses: tuple[float, ...], touched_fixed: bool
    ) -> StepLog:
        """Build a log from values the caller guarantees valid, skipping validation.

        For a propagator's hot loop (a step is called hundreds of thousands of
        times per plan). The result equals what the validating constructor builds.
        """
        return _build_step_log(robot_distance, displacements, impulses, touched_fixed)


def _fast_step_log_builder() -> Callable[[float, tuple[float, ...], tuple[float, ...], bool], StepLog]:
    """The quickest way to build a valid StepLog that this pydantic version accepts.

    Writing the instance dict directly is several times cheaper than
    ``model_construct``; it is used only if it builds exactly what the
    validating constructor builds, checked once here.
    """
    fields = frozenset(StepLog.model_fields)
    setattr_ = object.__setattr__

    def direct(
        robot_distance: float, displacements: tuple[float, ...], impulses: tuple[float, ...], touched_fixed: bool
    ) -> StepLog:
        log = object.__new__(StepLog)
        setattr_(
            log,
            "__dict__",
            {
                "robot_distance": robot_distance,
                "displacements": displacements,
                "impulses": impulses,
                "touched_fixed": touched_fixed,
            },
        )
        setattr_(log, "__pydantic_fields_set__", fields)
        setattr_(log, "__pydantic_extra__", None)
        setattr_(log, "__pydantic_private__", None)
        return log

    def constructed(
        robot_distance: float, displacements: tuple[float, ...], impulses: tuple[float, ...], touched_fixed: bool
    ) -> StepLog:
        return StepLog.model_construct(
            robot_distance=robot_distance, displacements=displacements, impulses=impulses, touched_fixed=touched_fixed
        )

    reference = StepLog(robot_distance=1.5, displacements=(0.25,), impulses=(0.5,), touched_fixed=True)
    try:
        probe = direct(1.5, (0.25,), (0.5,), True)
        if probe == reference and repr(probe) == repr(reference) and probe.model_dump() == reference.model_dump():
            return direct
    except Exception:  # a pydantic whose internals differ: fall back to its public fast path
        pass
    return constructed


class Application(FrozenModel):
    """One application of a control: a maximal run of equal consecutive controls."""

    force: tuple[Finite, Finite] = Field(description="planar force on the robot (fx, fy) [N]")
    duration: Finite = Field(gt=0, description="how long it was applied [s]")
    robot_distance: Finite = Field(ge=0, description="distance the robot covered [m]")
    displacements: tuple[Finite, ...] = Field(description="displacement of each movable object [m]")
    impulses: tuple[Finite, ...] = Field((), description="contact impulse on each movable object [N·s]")

    @property
    def magnitude(self) -> float:
        """|f| [N]."""
        fx, fy = self.force
        return float((fx * fx + fy * fy) ** 0.5)


class Trajectory(FrozenModel):
    """A solution path: states[0] is the start; control i takes states[i] to states[i+1]."""

    states: tuple[tuple[Finite, ...], ...] = Field((), description="world state vectors (SI units)")
    controls: tuple[tuple[Finite, Finite], ...] = Field((), description="forces (fx, fy) [N]")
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


class MotionRequest(FrozenModel):
    """Everything a motion planner needs to play out one ground action."""

    world: World = Field(description="the static world description")
    state: tuple[Finite, ...] = Field(description="current world state vector")
    action: GroundAction = Field(description="the ground action")
    kind: MotionKind = Field(description="move or push")
    roles: tuple[tuple[str, str], ...] = Field((), description="(role, object) pairs resolved from the schema")
    seed: int = Field(1, ge=1, description="random seed of the planner and simulator")
    budget: int = Field(50000, ge=1, description="propagation budget (number of propagator calls)")
    time_limit: Finite | None = Field(None, gt=0, description="optional wall-clock cap [s]; breaks reproducibility")
    step_size: Finite = Field(0.1, gt=0, description="propagation step size [s]")
    min_control_steps: int = Field(1, ge=1, description="shortest control duration, in steps")
    max_control_steps: int = Field(20, ge=1, description="longest control duration, in steps")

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
    kind: MotionKind = Field(description="move or push")
    status: ActionStatus = Field(description="how it ended")
    trajectory: Trajectory = Field(Trajectory(), description="the solution path")
    applications: tuple[Application, ...] = Field((), description="physics log per application")
    end_state: tuple[Finite, ...] = Field(description="world state after the action (start of the next)")
    propagations: int = Field(0, ge=0, description="propagator calls spent")
    planning_time: Finite = Field(0.0, ge=0, description="wall time [s] (not part of reproducible output)")
    object: str | None = Field(None, description="for a push: the object pushed")
    object_index: int | None = Field(
        None,
        ge=0,
        description="for a push: position of the pushed object in World.movable, hence in each "
        "application's displacements (the pipeline fills it in from ``object`` when a planner leaves it out)",
    )
    message: str = Field("", description="why it failed, for people")


_build_step_log = _fast_step_log_builder()
