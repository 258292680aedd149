"""Playing a task plan out in physics, action by action (planner-agnostic).

:func:`motion_request` turns one ground action and the current world state
into a :class:`~physplan.MotionRequest` by resolving its schema's role
bindings (robot, target, path, object, from, critical, opens) to objects.
:func:`execute_plan` runs a whole plan through any motion planner and
propagator, carrying each action's end state into the next action; after the
first failure the remaining actions are :attr:`~physplan.ActionStatus.SKIPPED`.

Seeds: action ``i`` (0-based) of a plan run with seed ``s`` is planned with
:func:`~physplan.evaluation.action_seed` ``(s, i)`` -- the same derivation
``physplan.run`` uses, so ``physplan execute`` reproduces a run's outcomes --
which depends on nothing else: two plans that share a prefix of actions get
identical outcomes for that prefix.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from physplan.config import default_component
from physplan.errors import DomainError, PlanningError
from physplan.evaluation import action_seed
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    GroundAction,
    MotionKind,
    MotionRequest,
    Scenario,
    TaskPlan,
    World,
)
from physplan.plugins import get_plugin_manager
from physplan.protocols import MotionPlanner, Propagator

__all__ = [
    "PlanExecution",
    "action_seed",
    "execute_plan",
    "execute_task_plan",
    "motion_request",
    "resolve_roles",
]

Progress = Callable[[int, ActionOutcome], None]
"""Called as ``progress(position, outcome)`` after each action (0-based position)."""


def resolve_roles(scenario: Scenario, action: GroundAction) -> tuple[MotionKind, tuple[tuple[str, str], ...]]:
    """The motion kind of ``action`` and its (role, object) pairs, in schema order.

    :raises DomainError: if the action names no schema of the domain or has the wrong arity.
    """
    try:
        schema = scenario.domain.action(action.name)
    except KeyError:
        raise DomainError(f"{scenario.source}: {action}: the domain has no action {action.name!r}") from None
    try:
        binding = action.binding(schema)
    except ValueError as exc:
        raise DomainError(f"{scenario.source}: {exc}") from None
    return schema.motion, tuple((role.role, binding[role.parameter]) for role in schema.roles)


def _world(scenario: Scenario) -> World:
    if scenario.world is None:
        raise PlanningError(f"{scenario.source}: scenario {scenario.id!r} has no world to simulate (task level only)")
    return scenario.world


def motion_request(
    scenario: Scenario,
    action: GroundAction,
    state: Sequence[float] | None = None,
    **settings: Any,
) -> MotionRequest:
    """The motion request for ``action`` from ``state`` (default: the world's initial state).

    :param settings: :class:`~physplan.MotionRequest` fields (``seed``,
        ``budget``, ``time_limit``, ``step_size``, ``min_control_steps``,
        ``max_control_steps``); ``None`` values keep the model's defaults.
    :raises DomainError: for an action the domain does not define.
    :raises PlanningError: for a scenario without a world or an action without motion.
    """
    world = _world(scenario)
    kind, roles = resolve_roles(scenario, action)
    if kind == MotionKind.NONE:
        raise PlanningError(f"{scenario.source}: {action}: the action has no motion kind (move or push)")
    values = tuple(world.initial_state() if state is None else (float(v) for v in state))
    if len(values) != world.state_size:
        raise PlanningError(f"{action}: state has {len(values)} values, the world needs {world.state_size}")
    given = {key: value for key, value in settings.items() if value is not None}
    return MotionRequest(world=world, state=values, action=action, kind=kind, roles=roles, **given)


def execute_plan(
    scenario: Scenario,
    plan_actions: Sequence[GroundAction],
    propagator: Propagator,
    motion_planner: MotionPlanner,
    *,
    seed: int = 1,
    budget: int | None = None,
    time_limit: float | None = None,
    step_size: float | None = None,
    min_control_steps: int | None = None,
    max_control_steps: int | None = None,
    start_state: Sequence[float] | None = None,
    progress: Progress | None = None,
) -> tuple[ActionOutcome, ...]:
    """Play ``plan_actions`` out one after the other; one outcome per action.

    Each action starts from the previous action's ``end_state`` (the first
    from ``start_state``, default the world's initial state). After an action
    that is not solved, every later action is returned as
    :attr:`~physplan.ActionStatus.SKIPPED` (not attempted, no propagations,
    ``end_state`` = the last state reached). An action whose schema has no
    motion (kind ``none``) is solved without simulation and changes no state.

    :param seed: run seed; action ``i`` uses ``action_seed(seed, i)``.
    :param budget: propagations per action (default: the MotionRequest default).
    :param time_limit: optional wall-clock cap per action [s] (breaks reproducibility).
    :param step_size: propagation step [s].
    :param min_control_steps: shortest control, in steps.
    :param max_control_steps: longest control, in steps.
    :param progress: called after each action with its position and outcome.
    :raises DomainError: for an action the domain does not define.
    :raises PlanningError: for a scenario without a world.
    """
    world = _world(scenario)
    state: tuple[float, ...] = tuple(world.initial_state() if start_state is None else start_state)
    outcomes: list[ActionOutcome] = []
    failed: ActionOutcome | None = None
    for position, action in enumerate(plan_actions):
        kind, _ = resolve_roles(scenario, action)
        if failed is None and kind == MotionKind.NONE:
            # A task-level action without motion changes nothing physical.
            outcome = ActionOutcome(action=action, kind=kind, status=ActionStatus.SOLVED, end_state=state)
        elif failed is not None:
            outcome = ActionOutcome(
                action=action,
                kind=kind,
                status=ActionStatus.SKIPPED,
                end_state=state,
                message=f"not attempted: {failed.action} ended {failed.status.value}",
            )
        else:
            request = motion_request(
                scenario,
                action,
                state,
                seed=action_seed(seed, position),
                budget=budget,
                time_limit=time_limit,
                step_size=step_size,
                min_control_steps=min_control_steps,
                max_control_steps=max_control_steps,
            )
            outcome = motion_planner.solve(request, propagator)
            if outcome.status == ActionStatus.SOLVED:
                state = tuple(outcome.end_state)
            else:
                failed = outcome
        outcomes.append(outcome)
        if progress is not None:
            progress(position, outcome)
    return tuple(outcomes)


@dataclass(frozen=True)
class PlanExecution:
    """One task plan of a scenario played out with named components."""

    scenario: Scenario
    plan_id: int
    plan: TaskPlan
    physics: str
    motion: str
    seed: int
    outcomes: tuple[ActionOutcome, ...]

    @property
    def solved(self) -> bool:
        """Whether every action was solved."""
        return all(o.status == ActionStatus.SOLVED for o in self.outcomes)


def execute_task_plan(
    scenario: Scenario,
    plan_id: int,
    *,
    physics: str | None = None,
    motion: str | None = None,
    planner: str | None = None,
    seed: int = 1,
    budget: int | None = None,
    time_limit: float | None = None,
    progress: Progress | None = None,
) -> PlanExecution:
    """Plan ``scenario`` with the task planner and play out plan ``plan_id`` (1-based, planner order).

    :raises PlanningError: if the scenario has no such plan or no world.
    :raises ComponentNotFound: for an unknown propagator, motion planner or task planner.
    :raises CapabilityError: if the motion planner cannot execute a motion kind of the plan.
    """
    from physplan.planning import plan_all

    _world(scenario)
    plans = plan_all(scenario, planner).plans
    if not 1 <= plan_id <= len(plans):
        raise PlanningError(
            f"{scenario.source}: there is no plan {plan_id}; the task planner found {len(plans)} (ids 1..{len(plans)})"
            if plans
            else f"{scenario.source}: the task planner found no plan"
        )
    plan = plans[plan_id - 1]
    manager = get_plugin_manager()
    physics_name = physics or default_component("propagator")
    motion_name = motion or default_component("motion")
    propagator_component = manager.component("propagator", physics_name)
    motion_component = manager.component("motion", motion_name)
    kinds = sorted({resolve_roles(scenario, action)[0].value for action in plan.actions} - {MotionKind.NONE.value})
    motion_component.require(*kinds)
    outcomes = execute_plan(
        scenario,
        plan.actions,
        propagator_component.create(),
        motion_component.create(),
        seed=seed,
        budget=budget,
        time_limit=time_limit,
        progress=progress,
    )
    return PlanExecution(
        scenario=scenario,
        plan_id=plan_id,
        plan=plan,
        physics=propagator_component.name,
        motion=motion_component.name,
        seed=seed,
        outcomes=outcomes,
    )
