"""physplan plugin 'pddl' (bundled): PDDL domain + problem files as task-level scenarios.

Registers the knowledge source ``pddl``. Besides ``load(problem)`` it offers
``load_pair(domain, problem)`` (capability ``"domain-problem"``) for the two-file form.
"""

from __future__ import annotations

from typing import Any

from physplan import hookimpl

__all__ = ["physplan_register_knowledge_sources"]


def _factory(**options: Any) -> Any:
    from physplan_pddl.source import PddlKnowledgeSource

    return PddlKnowledgeSource(**options)


@hookimpl
def physplan_register_knowledge_sources(registry: Any) -> None:
    """Register the ``pddl`` knowledge source."""
    registry.add(
        "pddl",
        _factory,
        description="PDDL domain + problem (STRIPS, typing, negative preconditions, or-goals); task level only",
        capabilities={".pddl", "domain-problem"},
    )
