"""Task-level helpers behind ``physplan plans`` and ``physplan graph``.

Planner- and format-agnostic: the two-file form (a PDDL domain and problem)
goes to whichever knowledge source declares the ``domain-problem`` capability,
and the planning graph comes from whichever planner declares ``graph``.
"""

from __future__ import annotations

from pathlib import Path

from physplan.config import default_component
from physplan.errors import CapabilityError, ScenarioError
from physplan.models import PlanLimits, Scenario
from physplan.planning import required_features
from physplan.plugins import get_plugin_manager

__all__ = ["load_domain_problem", "planning_graph_dot"]


def load_domain_problem(domain: str | Path, problem: str | Path, *, knowledge: str | None = None) -> Scenario:
    """A task-level scenario from a domain file and a problem file.

    The knowledge source must declare ``domain-problem`` and provide
    ``load_pair(domain, problem) -> Scenario``.

    :param knowledge: force the knowledge source by name.
    :raises ScenarioError: if a file is missing or no installed source reads the pair.
    :raises ComponentNotFound: for an unknown ``knowledge`` name.
    """
    domain, problem = Path(domain), Path(problem)
    for path in (domain, problem):
        if not path.is_file():
            raise ScenarioError("no such file" if not path.exists() else "not a file", source=str(path))
    registry = get_plugin_manager().registry("knowledge")
    candidates = [registry.get(knowledge)] if knowledge else list(registry)
    for component in candidates:
        if "domain-problem" not in component.capabilities:
            continue
        source = component.create()
        if source.can_load(problem) and source.can_load(domain):
            scenario: Scenario = source.load_pair(domain, problem)
            return scenario
    readers = ", ".join(c.name for c in registry if "domain-problem" in c.capabilities) or "none installed"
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
    component = get_plugin_manager().component("planner", planner or default_component("planner"))
    needed = sorted({"graph", *required_features(scenario)})
    try:
        component.require(*needed)
    except CapabilityError as exc:
        raise CapabilityError(f"scenario {scenario.id!r} needs {', '.join(needed)}: {exc}") from None
    limits = PlanLimits(horizon=horizon, extra_levels=extra_levels)
    text: str = component.create().graph_dot(scenario.domain, scenario.problem, limits, noops=noops, mutexes=mutexes)
    return text
