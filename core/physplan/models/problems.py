"""The motion problems an action kind poses, and the refusal of one it cannot pose.

:meth:`ActionKind.problem <physplan.plugin.protocols.ActionKind.problem>` turns
a :class:`~physplan.MotionRequest` into a problem of the kind's *family*; motion
planners declare the families they solve (capability ``control``), so a
third-party kind whose problem is a :class:`ControlProblem` is played out by
every control planner without either naming the other.

These are built inside the worker that plays the action out (they hold
functions), never sent between processes: the request is what travels.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import ClassVar, Literal

from physplan.models.outcomes import ActionStatus
from physplan.models.scene import Area, GraspFamily, Placement

__all__ = ["Attachment", "Constraint", "ControlProblem", "ManipulationProblem", "MotionProblem", "Refusal"]


@dataclass(frozen=True, kw_only=True)
class Attachment:
    """A joint the propagator holds between the robot and an object while the action is played out.

    :param object: the movable object attached.
    :param max_force: the joint's force limit [N]: a pull beyond it is not transmitted.
    """

    object: str
    max_force: float


@dataclass(frozen=True, kw_only=True)
class Constraint:
    """A condition every state of a motion must keep (an object must stay in the grip).

    :param name: what breaking it means, for people ("crate slipped out of the grip").
    :param valid: whether a full state vector keeps it.
    :param status: the outcome's status when breaking it is what kept the search from the goal.
    """

    name: str
    valid: Callable[[Sequence[float]], bool]
    status: ActionStatus = ActionStatus.NO_PATH


@dataclass(frozen=True, kw_only=True)
class MotionProblem:
    """What a kind asks of a motion planner; subclasses are the families (:attr:`family`).

    :param subject: the object the action manipulates, if any (the outcome's ``object``).
    """

    family: ClassVar[str] = ""
    subject: str | None = None


@dataclass(frozen=True, kw_only=True)
class ControlProblem(MotionProblem):
    """Family ``control``: bring the world into a goal set by forces on a mobile robot, over a propagator.

    :param distance: the goal distance [m] of a full state vector (the world's
        layout, :meth:`physplan.World.object_slice`): 0 exactly when the goal
        is reached, a real distance elsewhere, so a planner can rank its states.
    :param moving: the movable objects the action may move, simulated; every
        other movable object is frozen (an obstacle). Each must stay inside the
        world's bounds and clear of fixed obstacles, as the robot must.
    :param projection: full-state indices a projection-based planner (KPIECE1)
        should project on, most significant first; the default is the robot's (x, y).
    :param attach: joints the propagator holds between the robot and objects
        during the action (a tow hook); the propagator must offer ``attach``.
    :param constraints: conditions every state must keep besides bounds and
        walls (the core adds one per object the robot holds: it must stay in the grip).
    """

    family: ClassVar[str] = "control"
    distance: Callable[[Sequence[float]], float]
    moving: tuple[str, ...] = ()
    projection: tuple[int, ...] = (0, 1)
    attach: tuple[Attachment, ...] = ()
    constraints: tuple[Constraint, ...] = ()


@dataclass(frozen=True, kw_only=True)
class ManipulationProblem(MotionProblem):
    """Family ``manipulation``: an arm takes an object into its hand, or sets the object it holds down.

    :param operation: ``"pick"`` (reach a grasp of one of ``grasps``, close the
        hand on the object, lift it clear of its support), ``"place"`` (carry
        the held object until it rests, upright, inside ``area`` or on
        ``surface``'s ``placement``, and let go) or ``"transfer"`` (a pick,
        then a place, in one action).
    :param object: the dynamic body.
    :param grasps: the grasp families a pick may use (empty: the planner's own, e.g. top grasps).
    :param area: for a place: the box of space the object must end in.
    :param surface: for a place: the body whose ``placement`` region the object must rest on.
    :param placement: for a place on a surface: which of the surface's placement regions.
    :param lift: how far a pick lifts the object above where it rested [m].
    """

    family: ClassVar[str] = "manipulation"
    operation: Literal["pick", "place", "transfer"]
    object: str
    grasps: tuple[GraspFamily, ...] = ()
    area: Area | None = None
    surface: str | None = None
    placement: Placement | None = None
    lift: float = 0.05

    def __post_init__(self) -> None:
        if self.operation != "pick" and self.area is None and self.placement is None:
            raise ValueError(f"a {self.operation} needs an area or a surface's placement region")


@dataclass(frozen=True, kw_only=True)
class Refusal:
    """A problem the kind will not pose: the action's outcome is decided before any planning.

    For instance ``too-heavy``: an object that needs more force to slide than
    the robot has (impacts could still nudge it in a simulation, which must not
    count as a push).

    :param status: the outcome's status (not ``solved``).
    :param message: why, for people, with the numbers and units.
    :param subject: the object concerned, if any.
    :param static: the refusal depends only on the world and the action's roles, never on the state
        (too heavy: μ·m·g against the robot's force), so the same action is refused from every state;
        a search may then prune every plan that contains it without playing any of them.
    """

    status: ActionStatus
    message: str
    subject: str | None = None
    static: bool = False

    def __post_init__(self) -> None:
        if self.status is ActionStatus.SOLVED:
            raise ValueError("a refusal cannot be 'solved'")
