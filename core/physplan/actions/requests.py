"""A ground action's kind and roles, resolved from its schema, and the motion request that plays it out."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from physplan.errors import DomainError, PlanningError
from physplan.models import GroundAction, MotionRequest, Scenario, Scene, World

__all__ = ["motion_request", "resolve_roles", "scenario_world"]


def resolve_roles(scenario: Scenario, action: GroundAction) -> tuple[str | None, tuple[tuple[str, str], ...]]:
    """The action kind of ``action`` (None: no motion) and its (role, object) pairs, in schema order.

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
    return schema.kind, tuple((role.role, binding[role.parameter]) for role in schema.roles)


def scenario_world(scenario: Scenario) -> World | Scene:
    """The scenario's physical world.

    :raises PlanningError: for a task-level-only scenario (no world to simulate).
    """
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
    :raises PlanningError: for a scenario without a world or a state of the wrong length.
    """
    world = scenario_world(scenario)
    kind, roles = resolve_roles(scenario, action)
    values = tuple(world.initial_state() if state is None else (float(v) for v in state))
    if len(values) != world.state_size:
        raise PlanningError(f"{action}: state has {len(values)} values, the world needs {world.state_size}")
    given = {key: value for key, value in settings.items() if value is not None}
    return MotionRequest(world=world, state=values, action=action, kind=kind, roles=roles, **given)
