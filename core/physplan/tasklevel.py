"""Task-level helpers behind ``physplan plans`` and ``physplan graph``.

Planner- and format-agnostic: the two-file form (a PDDL domain and problem)
goes to whichever knowledge source declares the ``domain-problem`` capability,
and the planning graph comes from whichever planner declares ``graph``.
"""

from __future__ import annotations

from pathlib import Path

from physplan.errors import ComponentError, ScenarioError
from physplan.files import check_input
from physplan.models import PlanLimits, Scenario
from physplan.planning import required_features
from physplan.plugins import get_plugin_manager
from physplan.protocols import CountingPlanner, GraphPlanner, PairLoader, PlanCount
from physplan.selection import select

__all__ = ["count_plans", "load_domain_problem", "planning_graph_dot"]


def load_domain_problem(domain: str | Path, problem: str | Path, *, knowledge: str | None = None) -> Scenario:
    """A task-level scenario from a domain file and a problem file.

    The knowledge source must declare ``domain-problem`` and be a
    :class:`~physplan.protocols.PairLoader`.

    :param knowledge: force the knowledge source by name.
    :raises ScenarioError: if a file is missing or no installed source reads the pair.
    :raises ComponentNotFound: for an unknown ``knowledge`` name.
    """
    domain, problem = Path(domain), Path(problem)
    for path in (domain, problem):
        check_input(path, what="PDDL file", max_bytes=None)  # the reader checks the size
    registry = get_plugin_manager().registry("knowledge")
    if knowledge:
        candidates = [select("knowledge", knowledge, needs={"domain-problem"}, purpose="a domain + problem pair")]
    else:
        candidates = [c for c in registry if c.supports("domain-problem") and not c.unavailable]
    for component in candidates:
        source = component.create()
        if not isinstance(source, PairLoader):
            raise ComponentError(f"{component.label} declares domain-problem but has no load_pair(domain, problem)")
        if source.can_load(problem) and source.can_load(domain):
            return source.load_pair(domain, problem)
    readers = ", ".join(c.name for c in registry if c.supports("domain-problem")) or "none installed"
    raise ScenarioError(
        f"no knowledge source reads a domain + problem pair like {domain.name} + {problem.name}; "
        f"domain-problem readers: {readers}",
        source=str(problem),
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
    limits = PlanLimits(horizon=horizon, extra_levels=extra_levels)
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
    limits = PlanLimits(horizon=horizon, extra_levels=extra_levels)
    return planner_object.count(scenario.domain, scenario.problem, limits), component.name
