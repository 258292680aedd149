"""PDDL pairs: a task-level scenario from a domain file and a problem file.

Format-agnostic: the pair goes to whichever knowledge source declares the
``domain-problem`` capability (:class:`~physplan.plugin.protocols.PairLoader`).
"""

from __future__ import annotations

from pathlib import Path

from physplan.errors import ComponentError, ScenarioError
from physplan.files import check_input
from physplan.models import Scenario
from physplan.plugin.lookup import select
from physplan.plugin.manager import get_plugin_manager
from physplan.plugin.protocols import PairLoader

__all__ = ["load_domain_problem"]


def load_domain_problem(domain: str | Path, problem: str | Path, *, knowledge: str | None = None) -> Scenario:
    """A task-level scenario from a domain file and a problem file.

    The knowledge source must declare ``domain-problem`` and be a
    :class:`~physplan.plugin.protocols.PairLoader`.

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
