"""The paper's action costs (Akbari et al., ETFA 2015, Section IV-B, eqs. 1–2).

Push cost, per push action (eq. 1 generalised to unequal applications)::

    c_p = Σ_k |F_k| · d_k / Δt_k        [N·m/s = J/s]

Move cost, per move action (eq. 2)::

    c_m = Σ_i |f_i| · Δt_i · ρ_i        [N·m·s]

where the sums run over the *applications* of the action: maximal runs of
equal consecutive controls. ``d_k`` is the displacement of the pushed object
and ``ρ_i`` the distance the robot covers during application ``k``/``i``;
``f_i`` is the control force on the robot.

Which force is "the force applied by the robot" in eq. 1? Two readings:

- ``"contact"`` (the default, :func:`push_cost`): ``F_k`` is the mean force
  the robot exerted **on the pushed object** during application ``k``, its
  contact impulse over the duration (``Application.impulses[i] / Δt_k``).
  It is what a push costs physically: pushing a box that needs μ·m·g to slide
  takes at least μ·m·g, so c_p grows with the box's mass and friction.
- ``"control"`` (:func:`control_push_cost`): ``F_k`` is the control force
  ``f_k`` the motion planner applied to the robot, the literal reading. The
  planner samples controls with the same distribution whatever the box
  weighs, so this c_p does not follow the box's mass.

Why applications and not raw controls: KPIECE returns one control split into
pieces of identical value, and a cost summed over those pieces depends on how
the planner happened to cut the path (docs/paper.md, "Segmentation into
applications"). :func:`merge_applications` fixes one segmentation, so two outcomes
that apply the same forces for the same times cost the same.

An action that was not solved (no path, too heavy, timeout, invalid,
skipped) costs ``math.inf``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Literal

from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    CostComponent,
    CostSchema,
    MotionKind,
    PlanEvaluation,
    Ranking,
    Score,
)

from physplan_papercost.ranking import MOVE, PUSH, rank

__all__ = [
    "PUSH_FORCES",
    "PaperCost",
    "action_cost",
    "contact_force",
    "control_push_cost",
    "merge_applications",
    "move_cost",
    "push_cost",
]

PushForce = Literal["contact", "control"]
PUSH_FORCES: tuple[PushForce, ...] = ("contact", "control")
"""The readings of the force in eq. 1: on the pushed object (default), or the robot's control."""


def merge_applications(applications: Iterable[Application]) -> tuple[Application, ...]:
    """Merge consecutive applications of the same force into one.

    Durations, robot distances, displacements and impulses add up. A motion
    planner normally hands over merged applications already; merging again
    changes nothing then, and makes the cost independent of the planner's
    segmentation when it did not.
    """
    merged: list[Application] = []
    for app in applications:
        if merged and merged[-1].force == app.force and len(merged[-1].displacements) == len(app.displacements):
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


def contact_force(application: Application, object_index: int) -> float:
    """|F| [N]: the mean force the robot exerted on object ``object_index`` during ``application``
    (its contact impulse [N·s] over the duration [s]).

    :raises ValueError: if the application records no contact impulses (a
        motion planner that does not pass the propagator's impulses on).
    """
    if not application.impulses:
        raise ValueError(
            "the push's applications record no contact impulses, so the force on the object is unknown; "
            "price it with the control force instead (cost model 'paper-control')"
        )
    return application.impulses[object_index] / application.duration


def push_cost(applications: Sequence[Application], object_index: int) -> float:
    """c_p = Σ_k |F_k| · d_k / Δt_k [J/s] over merged applications, ``F_k`` the force on the object.

    :param applications: the push's applications, in order.
    :param object_index: position of the pushed object in each application's
        ``displacements`` and ``impulses`` (its index in ``World.movable``).
    :raises IndexError: if an application has no displacement or impulse at that index.
    :raises ValueError: if the applications record no contact impulses.
    """
    total = 0.0
    for app in merge_applications(applications):
        total += contact_force(app, object_index) * app.displacements[object_index] / app.duration
    return total


def control_push_cost(applications: Sequence[Application], object_index: int) -> float:
    """c_p = Σ_k |f_k| · d_k / Δt_k [J/s] over merged applications, ``f_k`` the control force on the robot.

    :param applications: the push's applications, in order.
    :param object_index: position of the pushed object in each application's ``displacements``.
    :raises IndexError: if an application has no displacement at that index.
    """
    total = 0.0
    for app in merge_applications(applications):
        total += app.magnitude * app.displacements[object_index] / app.duration
    return total


def move_cost(applications: Sequence[Application]) -> float:
    """c_m = Σ_i |f_i| · Δt_i · ρ_i [N·m·s] over merged applications."""
    total = 0.0
    for app in merge_applications(applications):
        total += app.magnitude * app.duration * app.robot_distance
    return total


def _pushed_index(outcome: ActionOutcome) -> int:
    if outcome.object_index is not None:
        return outcome.object_index
    widths = {len(app.displacements) for app in outcome.applications}
    if widths <= {1}:
        # A world with one movable object: nothing to choose.
        return 0
    raise ValueError(
        f"{outcome.action}: push outcome does not say which object was pushed (object_index is unset); "
        "physplan.run fills it in from the scenario"
    )


def action_cost(outcome: ActionOutcome, push_force: PushForce = "contact") -> float:
    """The paper's cost of one executed action: c_p for a push, c_m for a move.

    ``math.inf`` unless the action was solved; 0 for an action without motion.

    :param push_force: the reading of eq. 1's force: ``"contact"`` (on the
        object, :func:`push_cost`) or ``"control"`` (:func:`control_push_cost`).
    """
    if outcome.status is not ActionStatus.SOLVED:
        return math.inf
    if outcome.kind is MotionKind.PUSH:
        if push_force == "control":
            return control_push_cost(outcome.applications, _pushed_index(outcome))
        return push_cost(outcome.applications, _pushed_index(outcome))
    if outcome.kind is MotionKind.MOVE:
        return move_cost(outcome.applications)
    return 0.0


_COMPONENTS = (
    CostComponent(name=MOVE, unit="N·m·s", description="c_m = Σ|f|·Δt·ρ over a move's applications (eq. 2)"),
    CostComponent(name=PUSH, unit="J/s", description="c_p = Σ|f|·d/Δt over a push's applications (eq. 1)"),
)
_ALPHA = Score(
    name="alpha",
    symbol="α",
    label="task-feasibility α",
    description="μ·C_p/max C_p + (1−μ)·C_m/max C_m over the feasible plans (eq. 4); lowest wins",
)


class PaperCost:
    """The cost models registered as ``paper`` and ``paper-control``: eqs. 1–2 per action, α (eq. 4) to rank.

    :param mu: weight μ of the push cost in α, in [0, 1].
    :param push_force: the force of eq. 1: ``"contact"`` (``paper``: the force
        on the pushed object) or ``"control"`` (``paper-control``: the robot's
        control force).
    :raises PlanningError: for another push force.
    """

    def __init__(self, mu: float = 0.5, push_force: PushForce = "contact") -> None:
        if push_force not in PUSH_FORCES:
            raise PlanningError(
                f"push_force must be one of {', '.join(PUSH_FORCES)} (the force of the paper's eq. 1), "
                f"got {push_force!r}"
            )
        self.mu = float(mu)
        self.push_force: PushForce = push_force
        self.schema = CostSchema(components=_COMPONENTS, score=_ALPHA, parameters=(("μ", str(mu)),))

    def action_cost(self, outcome: ActionOutcome) -> dict[str, float]:
        """``{"push": c_p}`` for a push, ``{"move": c_m}`` for a move (see :func:`action_cost`), ``{}`` otherwise."""
        if outcome.kind is MotionKind.PUSH:
            return {PUSH: action_cost(outcome, self.push_force)}
        if outcome.kind is MotionKind.MOVE:
            return {MOVE: action_cost(outcome, self.push_force)}
        return {}

    def rank(self, evaluations: Sequence[PlanEvaluation]) -> Ranking:
        """Rank by the task-feasibility parameter α; see :func:`physplan_papercost.ranking.rank`."""
        return rank(evaluations, self.mu)
