"""physplan plugin 'graphplan' (bundled): the paper's all-plans GraphPlan task planner.

Registers the task planner ``graphplan``: every trace class of perfectly
justified plans up to the horizon (docs/plugins/task-planner.md, "Which plans"), or with
``PlanLimits(mode="shortest")`` the classic first plan. Capability ``graph``:
the planner also has ``graph_dot(domain, problem, limits, noops=, mutexes=)``;
capability ``count``: ``count(domain, problem, limits)`` gives the number of
classes and of their linearisations without listing them.
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.plugin.protocols import TaskPlanner

__all__ = ["physplan_register_task_planners"]


def _factory() -> TaskPlanner:
    from physplan_graphplan.planner import GraphplanPlanner

    return GraphplanPlanner()


@hookimpl
def physplan_register_task_planners(registry: Registry[TaskPlanner]) -> None:
    """Register the ``graphplan`` task planner."""
    registry.add(
        "graphplan",
        _factory,
        description="all-plans GraphPlan: every perfectly justified plan class up to the horizon (Foata form)",
        capabilities={
            "typing",
            "negative-preconditions",
            "disjunctive-goals",
            "all-plans",
            "shortest",
            "graph",
            "count",
        },
    )
