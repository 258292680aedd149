"""The task-level helpers hold a planner to the optional protocols its capabilities promise."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import physplan
import pytest
from physplan import ComponentError
from physplan.planning.plans import count_plans, planning_graph_dot


class _Promises:
    """A task planner that declares ``graph`` and ``count`` but has neither method."""

    def plans(self, domain: Any, problem: Any, limits: Any) -> Any:
        raise AssertionError("not called")


@pytest.fixture
def promising_planner(plugin_sandbox: Any) -> None:
    sandbox = plugin_sandbox(entry_points=True)

    @physplan.hookimpl
    def physplan_register_task_planners(registry: Any) -> None:
        registry.add(
            "promises",
            _Promises,
            capabilities={"typing", "disjunctive-goals", "all-plans", "graph", "count"},
        )

    sandbox.register(SimpleNamespace(physplan_register_task_planners=physplan_register_task_planners), "promises")


def test_a_planner_that_declares_count_without_count_is_named(promising_planner: None) -> None:
    scenario = physplan.load_scenario("two-rooms")
    with pytest.raises(
        ComponentError, match=r"planner 'promises' \(plugin 'promises'\) declares count but has no count"
    ):
        count_plans(scenario, "promises")


def test_a_planner_that_declares_graph_without_graph_dot_is_named(promising_planner: None) -> None:
    scenario = physplan.load_scenario("two-rooms")
    with pytest.raises(
        ComponentError, match=r"planner 'promises' \(plugin 'promises'\) declares graph but has no graph_dot"
    ):
        planning_graph_dot(scenario, "promises")


def test_the_bundled_planner_counts_the_paper_s_two_plans() -> None:
    counted, name = count_plans(physplan.load_scenario("two-rooms"))
    assert name == "graphplan"
    assert (counted.horizon, counted.classes, counted.linearisations) == (5, 2, 2)
