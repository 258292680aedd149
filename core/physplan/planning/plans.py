"""Task planning through the selected planner: every plan (``physplan.plan_all``), their count, the planning graph.

Planner-agnostic: the count comes from whichever planner declares ``count``
and the planning graph from whichever declares ``graph``.
"""

from __future__ import annotations

from typing import Any

from physplan.errors import ComponentError
from physplan.models import PlanLimits, PlanSet, PlanStatus, Scenario, TaskPlan
from physplan.plugin.lookup import select
from physplan.plugin.protocols import CountingPlanner, GraphPlanner, PlanCount
from physplan.work_limits import work_limit

__all__ = ["bounded_limits", "count_plans", "plan_all", "planning_graph_dot", "required_features"]


def bounded_limits(*, horizon: int | None, extra_levels: int, **fields: Any) -> PlanLimits:
    """The planner's limits, within the documented work limits (:mod:`physplan.work_limits`).

    A horizon or extra levels beyond ``graph_levels`` are refused before any
    planning; the grounding limits are handed to the planner, which refuses a
    task past them while it grounds.

    :raises WorkLimitError: for a horizon or extra levels beyond the limit.
    """
    levels = work_limit("graph_levels")
    if horizon is not None:
        levels.check(horizon, f"--horizon {horizon}")
    levels.check(extra_levels, f"--extra-levels {extra_levels}")
    return PlanLimits(
        horizon=horizon,
        extra_levels=extra_levels,
        max_ground_actions=work_limit("ground_actions").value,
        max_grounding_steps=work_limit("grounding_steps").value,
        **fields,
    )


def required_features(scenario: Scenario) -> set[str]:
    """The planner capabilities this scenario needs."""
    needed = set()
    if len(scenario.problem.goal) > 1:
        needed.add("disjunctive-goals")
    if any(a.negative_preconditions for a in scenario.domain.actions):
        needed.add("negative-preconditions")
    if scenario.domain.types:
        needed.add("typing")
    return needed


def _levels(scenario: Scenario, horizon: int | None, extra_levels: int) -> int:
    """The extra levels a request gets: those given, else those the scenario asks (none with a horizon)."""
    if horizon is not None or extra_levels:
        return extra_levels
    return scenario.extra_levels


def plan_all(
    scenario: Scenario,
    planner: str | None = None,
    *,
    horizon: int | None = None,
    extra_levels: int = 0,
    max_plans: int | None = None,
    mode: str = "all",
) -> PlanSet:
    """Every task plan of ``scenario`` (the planner's trace classes), in planner order.

    :param planner: task planner name (default ``graphplan``).
    :param horizon: number of levels; None uses the planner's default rule.
    :param extra_levels: levels added to the default horizon; 0: the scenario's own
        :attr:`~physplan.Scenario.extra_levels`.
    :param max_plans: stop after this many plans.
    :param mode: ``"all"`` or ``"shortest"``.
    :raises ComponentNotFound: for an unknown planner.
    :raises CapabilityError: if the planner cannot handle the scenario's features.
    """
    # Any planner can give one plan ("shortest" mode); only an all-plans planner gives them all.
    needed = required_features(scenario) | ({"all-plans"} if mode == "all" else set())
    component = select("planner", planner, needs=needed, purpose=f"scenario {scenario.id!r}")
    extra = _levels(scenario, horizon, extra_levels)
    limits = bounded_limits(horizon=horizon, extra_levels=extra, max_plans=max_plans, mode=mode)
    stream = component.create().plans(scenario.domain, scenario.problem, limits)
    plans: list[TaskPlan] = list(stream)
    status = PlanStatus.SOLVED if plans else PlanStatus.UNSOLVABLE
    note = getattr(stream, "note", "")  # a planner may say which plans its horizon covers
    if isinstance(note, str) and note and extra and not extra_levels:
        note += " (asked by the scenario: pp:extraLevels)"
    return PlanSet(
        status=status,
        horizon=stream.horizon,
        plans=tuple(plans),
        planner=component.name,
        note=note if isinstance(note, str) else "",
    )


def planning_graph_dot(
    scenario: Scenario,
    planner: str | None = None,
    *,
    horizon: int | None = None,
    extra_levels: int = 0,
    noops: bool = True,
    mutexes: bool = False,
) -> str:
    """The planner's planning graph of ``scenario`` as Graphviz DOT (the paper's Fig. 2).

    :param planner: task planner name (default ``graphplan``); it must declare ``graph``.
    :param noops: draw the no-op actions.
    :param mutexes: draw mutex pairs.
    :raises CapabilityError: if the planner has no planning graph to show.
    """
    needed = {"graph", *required_features(scenario)}
    component = select("planner", planner, needs=needed, purpose=f"scenario {scenario.id!r}")
    planner_object = component.create()
    if not isinstance(planner_object, GraphPlanner):
        raise ComponentError(f"{component.label} declares graph but has no graph_dot(...)")
    limits = bounded_limits(horizon=horizon, extra_levels=_levels(scenario, horizon, extra_levels))
    return planner_object.graph_dot(scenario.domain, scenario.problem, limits, noops=noops, mutexes=mutexes)


def count_plans(
    scenario: Scenario, planner: str | None = None, *, horizon: int | None = None, extra_levels: int = 0
) -> tuple[PlanCount, str]:
    """How many plans the planner has for ``scenario``, counted without listing them, and the planner's name.

    :param planner: task planner name (default ``graphplan``); it must declare ``all-plans`` and ``count``.
    :raises CapabilityError: if the planner cannot count or cannot handle the scenario.
    """
    needed = {"all-plans", "count", *required_features(scenario)}
    component = select("planner", planner, needs=needed, purpose=f"counting the plans of scenario {scenario.id!r}")
    planner_object = component.create()
    if not isinstance(planner_object, CountingPlanner):
        raise ComponentError(f"{component.label} declares count but has no count(...)")
    limits = bounded_limits(horizon=horizon, extra_levels=_levels(scenario, horizon, extra_levels))
    return planner_object.count(scenario.domain, scenario.problem, limits), component.name
