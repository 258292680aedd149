"""Task planning through the selected planner: ``physplan.plan_all``."""

from __future__ import annotations

from physplan.models import PlanLimits, PlanSet, PlanStatus, Scenario, TaskPlan
from physplan.selection import select

__all__ = ["plan_all", "required_features"]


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
    :param extra_levels: levels added to the default horizon.
    :param max_plans: stop after this many plans.
    :param mode: ``"all"`` or ``"shortest"``.
    :raises ComponentNotFound: for an unknown planner.
    :raises CapabilityError: if the planner cannot handle the scenario's features.
    """
    # Any planner can give one plan ("shortest" mode); only an all-plans planner gives them all.
    needed = required_features(scenario) | ({"all-plans"} if mode == "all" else set())
    component = select("planner", planner, needs=needed, purpose=f"scenario {scenario.id!r}")
    limits = PlanLimits(horizon=horizon, extra_levels=extra_levels, max_plans=max_plans, mode=mode)
    stream = component.create().plans(scenario.domain, scenario.problem, limits)
    plans: list[TaskPlan] = list(stream)
    status = PlanStatus.SOLVED if plans else PlanStatus.UNSOLVABLE
    return PlanSet(status=status, horizon=stream.horizon, plans=tuple(plans), planner=component.name)
